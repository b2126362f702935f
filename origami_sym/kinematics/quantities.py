"""Named first-derived quantities of the mechanism, with their paper labels.

The registry is the single list the CLI (`origami-sym eval --quantity NAME`)
and the default scene draw from. Each entry evaluates a numeric mechanism
state (see :mod:`origami_sym.kinematics.numeric`) to an array whose trailing
shape is given.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np


@dataclass(frozen=True)
class Quantity:
    name: str
    label: str  # paper equation label(s)
    description: str
    shape: tuple
    get: Callable


def _t(i):
    return lambda st: st.t[..., i, :]


def _dt(i):
    return lambda st: st.dt[..., i, :]


def _V(k):
    return lambda st: st.V[..., k]


QUANTITIES = {q.name: q for q in [
    *[Quantity(f"t{i + 1}", "eq:MechConstruct1", f"deformed crease vector t{i + 1}(theta)", (3,), _t(i))
      for i in range(4)],
    *[Quantity(f"dt{i + 1}", "eq:MechConstruct1", f"d t{i + 1}/d theta", (3,), _dt(i)) for i in range(4)],
    Quantity("u", "eq:shapeTensor", "lattice vector u(theta) = t1 - t3", (3,), lambda st: st.u),
    Quantity("v", "eq:shapeTensor", "lattice vector v(theta) = t2 - t4", (3,), lambda st: st.v),
    Quantity("du", "Lemma 3.2 (SignsLemma)", "u'(theta)", (3,), lambda st: st.du),
    Quantity("dv", "Lemma 3.2 (SignsLemma)", "v'(theta)", (3,), lambda st: st.dv),
    Quantity("u_sq", "Sec. 2.1", "|u(theta)|^2", (), lambda st: st.u_sq),
    Quantity("v_sq", "Sec. 2.1", "|v(theta)|^2", (), lambda st: st.v_sq),
    Quantity("norm_u", "eq:ExamplesBravParam", "|u(theta)| (lambda_u for Miura/Eggbox)", (), lambda st: st.norm_u),
    Quantity("norm_v", "eq:ExamplesBravParam", "|v(theta)| (lambda_v for Miura/Eggbox)", (), lambda st: st.norm_v),
    Quantity("u_dot_v", "Sec. 2.1", "u(theta).v(theta) (= u0.v0)", (), lambda st: st.u_dot_v),
    Quantity("u_dot_du", "SignsLemma", "u'(theta).u(theta)", (), lambda st: np.einsum("...i,...i->...", st.du, st.u)),
    Quantity("v_dot_dv", "SignsLemma", "v'(theta).v(theta)", (), lambda st: np.einsum("...i,...i->...", st.dv, st.v)),
    Quantity("A", "eq:GenPDESurf", "A(theta) = e3.(u x v), area of the deformed cell", (), lambda st: st.A),
    Quantity("A_eff", "eq:shapeTensor", "shape tensor A_eff(theta), A_eff u0~ = u, A_eff v0~ = v", (3, 2),
             lambda st: st.A_eff),
    Quantity("nu", "eq:PoissonsRatioDesign", "Poisson ratio nu(theta)", (), lambda st: st.nu),
    Quantity("gamma", "eq:getDefCreases", "rotation angle gamma(theta) of t2 about t1r", (), lambda st: st.gamma),
    *[Quantity(f"V_{ijk}", "eq:MVPreserve", f"V_{ijk}(theta) = t{ijk[0]}.(t{ijk[1]} x t{ijk[2]})", (), _V(k))
      for k, ijk in enumerate(("123", "234", "341", "412"))],
]}

DEFAULT_EVAL = ("t1", "t2", "t3", "t4", "u", "v", "du", "dv", "nu")


def unknown_quantity_message(name):
    import difflib

    close = difflib.get_close_matches(name, list(QUANTITIES) + ["interval"], n=3)
    hint = f"; did you mean {', '.join(close)}?" if close else ""
    return f"unknown quantity '{name}'{hint} Known: interval, {', '.join(QUANTITIES)}"
