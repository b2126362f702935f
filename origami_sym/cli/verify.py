"""``origami-sym verify DESIGN``: prove the paper's identities (exit 1 if any fails)."""

from __future__ import annotations

from origami_sym.cli.common import EXIT_FAILED, add_design, add_hessian, add_json, print_json


def add_parser(sub):
    p = sub.add_parser("verify", help="prove the paper's identities for a design (exit 1 if any fails)")
    add_design(p)
    p.add_argument("--tier", choices=("exact", "sampled", "all"), default="exact",
                   help="exact: canonical forms in a quadratic tower; sampled: 60-digit samples")
    add_json(p)
    p.add_argument("--printed", action="store_true",
                   help="also evaluate the paper's printed forms of the errata (expected: false)")
    add_hessian(p)
    p.add_argument("--no-cache", action="store_true",
                   help="recompute everything: neither read nor write the cache ($ORIGAMI_SYM_CACHE, "
                        "default ~/.cache/origami-sym) of exact-tier verdicts and derived nodes")
    p.set_defaults(run=run)


def run(args) -> int:
    from origami_sym import api
    from origami_sym.identities.runner import selected
    from origami_sym.progress import Progress

    d = api.design(args.design)
    total = len(selected(None)) * (2 if args.tier == "all" else 1)
    with Progress(total, "verify", quiet=args.json) as bar:
        report = api.verify(d, tier=args.tier, printed=args.printed, bending_hessian=args.bending_hessian,
                            cache=not args.no_cache, progress=lambda r: bar.step(r.key))
    if args.json:
        print_json(report.as_dict())
        return 0 if report.passed else EXIT_FAILED
    print(f"design: {d.label} {d.parameters}")
    print(f"{'identity':<28} {'label':<34} {'tier':<8} {'status':<7} {'time':>8}")
    shown = set()  # a reason shared by many rows (no exact tier for this design) is printed once
    for r in report.results:
        print(f"{r.key:<28} {r.label[:34]:<34} {r.tier:<8} {r.status:<7} {r.seconds:8.3f}s")
        if r.status != "proved" and r.detail not in shown:
            print(f"    {r.detail}")
            shown.add(r.detail)
    for r in report.printed_forms:
        print(f"printed form of {r.erratum} ({r.key}, {r.tier}): {r.status}"
              + ("  (the paper's formula as printed is wrong)" if r.status == "false" else ""))
    total = sum(r.seconds for r in report.results)
    n_ok = sum(r.status == "proved" for r in report.results)
    n_na = sum(r.status == "n/a" for r in report.results)
    print(f"{n_ok}/{len(report.results) - n_na} proved in {total:.2f} s" + (f" ({n_na} not applicable)" if n_na else ""))
    n_cached = sum(r.cached for r in report.results)
    if n_cached:
        print(f"{n_cached} exact-tier verdicts read from the cache (same engine, same design); --no-cache re-proves")
    return 0 if report.passed else EXIT_FAILED
