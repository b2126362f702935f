"""``origami-sym interval DESIGN``: the mechanism interval and why each end ends it."""

from __future__ import annotations

from origami_sym.cli.common import add_design, add_json, print_json


def add_parser(sub):
    p = sub.add_parser("interval", help="the mechanism interval and why each end ends it",
                       description="(theta-, theta+) of Lemma A.1 / eq:MVPreserve, certified, with closed forms.")
    add_design(p)
    add_json(p)
    p.set_defaults(run=run)


def run(args) -> int:
    from origami_sym import api

    d = api.design(args.design)
    interval = api.interval(d)
    if args.json:
        print_json({"design": api.design_summary(d), "interval": interval.as_dict()})
    else:
        print(interval.text())
    return 0
