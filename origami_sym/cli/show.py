"""``origami-sym show DESIGN QUANTITY``: the derived closed form of a quantity."""

from __future__ import annotations

from origami_sym.cli import interval as interval_command
from origami_sym.cli.common import add_design, add_json, print_json


def add_parser(sub):
    p = sub.add_parser("show", help="print the derived closed form of a quantity (or the interval)")
    add_design(p)
    p.add_argument("quantity", metavar="QUANTITY", help="a quantity name of `eval --help`, or interval")
    p.add_argument("--latex", action="store_true", help="LaTeX instead of plain text")
    add_json(p, "the closed form and its radicals")
    p.set_defaults(run=run)


def run(args) -> int:
    import sympy as sp

    from origami_sym import api

    api.check_quantity_names([args.quantity])
    if args.quantity == "interval":  # its closed forms are the interval's ends: print as `interval` does
        return interval_command.run(args)
    d = api.design(args.design)
    expr, radicals = api.closed_form(d, args.quantity)
    fmt = sp.latex if args.latex else sp.sstr
    if args.json:
        print_json({"design": api.design_summary(d), "quantity": args.quantity, "expression": fmt(expr),
                    "radicals": [[fmt(s), fmt(v)] for s, v in radicals], "variable": "s = tan(theta/2)"})
        return 0
    print(f"{args.quantity} = {fmt(expr)}")
    for symbol, definition in radicals:
        print(f"  where {fmt(symbol)} = {fmt(definition)}")
    print("  with s = tan(theta/2)")
    return 0
