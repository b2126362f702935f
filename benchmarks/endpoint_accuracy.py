"""Accuracy of the float64 NumericMechanism near the ends of (theta-, theta+): the table.

The measurement itself (designs, exact references at 50 digits, the naive textbook forms) is
:mod:`origami_sym.testing.endpoints`, shared with tests/test_numeric_mechanism.py.

Run:  PYTHONPATH=. python3 benchmarks/endpoint_accuracy.py [--designs miura eggbox ...]
"""

from __future__ import annotations

import argparse
import sys

import mpmath

from origami_sym.testing.endpoints import DELTAS, DESIGNS, EPS, QUANTITIES, REF_DPS, interval, measure


def _fmt(x):
    return f"{x:.1e}" if x > 0 else "0"


def markdown(names=tuple(DESIGNS), deltas=DELTAS):
    out = ["| design | end | delta | abs(u) | abs(v) | nu | u | v | naive abs(u) | naive abs(v) | naive nu |",
           "|---|---|---|---|---|---|---|---|---|---|---|"]
    for name in names:
        iv = interval(name)
        for side, delta, _th, e, nv in measure(name, deltas, naive=True):
            end = f"{side} = {mpmath.nstr(iv[0] if side == 'theta-' else iv[1], 12)}"
            cells = [_fmt(e[q]) for q in QUANTITIES] + [_fmt(nv[q]) for q in ("norm_u", "norm_v", "nu")]
            out.append(f"| {name} | {end} | {delta:.0e} | " + " | ".join(cells) + " |")
    return "\n".join(out)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--designs", nargs="*", default=list(DESIGNS))
    args = ap.parse_args(argv)
    print(f"float64 NumericMechanism vs exact tower at {REF_DPS} digits; eps = {EPS:.2e}\n")
    print(markdown(tuple(args.designs)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
