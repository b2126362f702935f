"""``origami-sym run [SCENE]``: a scene (default: the paper's Miura and Eggbox)."""

from __future__ import annotations


def add_parser(sub):
    p = sub.add_parser("run", help="run a scene (default: the paper's Miura and Eggbox)")
    p.add_argument("scene", nargs="?", default="default", help="scene name (default: %(default)s)")
    p.add_argument("--json", action="store_true", help="print the scene's results as one JSON object")
    p.set_defaults(run=run)


def run(args) -> int:
    from origami_sym.scenes import run_scene

    return run_scene(args.scene, as_json=args.json)
