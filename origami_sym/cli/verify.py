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
    p.set_defaults(run=run)


def run(args) -> int:
    from origami_sym import api

    d = api.design(args.design)
    report = api.verify(d, tier=args.tier, printed=args.printed, bending_hessian=args.bending_hessian)
    if args.json:
        print_json(report.as_dict())
        return 0 if report.passed else EXIT_FAILED
    print(f"design: {d.label} {d.parameters}")
    print(f"{'identity':<28} {'label':<34} {'tier':<8} {'status':<7} {'time':>8}")
    for r in report.results:
        print(f"{r.key:<28} {r.label[:34]:<34} {r.tier:<8} {r.status:<7} {r.seconds:8.3f}s")
        if r.status != "proved":
            print(f"    {r.detail}")
    for r in report.printed_forms:
        print(f"printed form of {r.erratum} ({r.key}, {r.tier}): {r.status}"
              + ("  (the paper's formula as printed is wrong)" if r.status == "false" else ""))
    total = sum(r.seconds for r in report.results)
    n_ok = sum(r.status == "proved" for r in report.results)
    n_na = sum(r.status == "n/a" for r in report.results)
    print(f"{n_ok}/{len(report.results) - n_na} proved in {total:.2f} s" + (f" ({n_na} not applicable)" if n_na else ""))
    return 0 if report.passed else EXIT_FAILED
