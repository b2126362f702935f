"""Three-address kernel code with reused buffers (the float64 speed path).

After the common-subexpression elimination every kernel is a list of assignments
``x_k = expr``. Printed as ordinary Python expressions, each NumPy operation would allocate
a fresh temporary; here every expression is linearized into calls ``y = mul(a, b, B3)``
of the functions in F, where B3 is a preallocated chunk-sized buffer reused once its
value is dead (linear-scan allocation). With NumPy, F = (np.add, np.subtract, ...) and the
third argument is the ufunc's ``out``; with mpmath, F holds plain scalar functions that
ignore it - so the float64 path and the mpmath twin run the SAME lines, hence the same
expressions. theta-free operands (constants) are combined as plain scalars.

Operations: add sub mul div neg sqr sqrt sin pos (pos(x) = max(x, 0)).
"""

from __future__ import annotations

from origami_sym.codegen.printer import is_dyadic
from origami_sym.kinematics.symbolic import THETA, HalfCos, HalfSin, SqrtPos

FUNCTIONS = ("add", "sub", "mul", "div", "neg", "sqr", "sqrt", "sin", "pos")
_PYOP = {"add": "+", "sub": "-", "mul": "*", "div": "/"}


class Linearizer:
    """Linearize the body and outputs of one kernel.

    ``angles``: angle Symbol -> (sign, h, l, sign_pi, h_pi, l_pi) names (see printer);
    ``scalars``: names of theta-free symbols (constants and prelude intermediates).
    """

    def __init__(self, angles, scalars, rationals=None):
        self.angles = angles
        self.scalars = scalars
        self.rationals = rationals or {}  # non-dyadic Rational -> constant name
        self.ops = []  # (fname, args, rid) or ("out", slot, j, value)
        self.env = {}  # Symbol -> value
        self._memo = {}
        self._n = 0

    # values: ("a", rid) array (rid -1 = theta), ("s", text) scalar
    def _new(self, fname, *args):
        # value numbering: values are immutable (SSA), so an operation already computed is
        # reused (e.g. the squares of one sine needed by x**2, x**3 and x**4)
        key = (fname, tuple(sorted(args)) if fname in ("add", "mul") else args)
        hit = self._memo.get(key)
        if hit is not None:
            return hit
        rid = self._n
        self._n += 1
        self.ops.append((fname, args, rid))
        self._memo[key] = ("a", rid)
        return ("a", rid)

    def _bin(self, fname, a, b):
        if a[0] == "s" and b[0] == "s":
            return ("s", f"({a[1]} {_PYOP[fname]} {b[1]})")
        return self._new(fname, a, b)

    def _un(self, fname, a):
        if a[0] == "s":
            if fname == "neg":
                return ("s", f"(-{a[1]})")
            if fname == "sqr":
                return ("s", f"({a[1]}**2)")
            return ("s", f"{fname}({a[1]})")  # sqrt/sin of a constant (scalar call)
        return self._new(fname, a)

    def number(self, q):
        if q.is_Integer:
            return ("s", str(int(q)))
        if is_dyadic(q):
            return ("s", repr(float(q)))
        if abs(q) in self.rationals:
            name = self.rationals[abs(q)]
            return ("s", name if q > 0 else f"(-{name})")
        raise TypeError(f"non-dyadic rational {q} reached the linearizer")

    def value(self, e):
        if e.is_Symbol:
            if e is THETA:
                return ("a", -1)
            if e in self.env:
                return self.env[e]
            if e.name in self.scalars:
                return ("s", e.name)
            raise KeyError(f"undefined symbol {e}")
        if e.is_Rational:
            return self.number(e)
        if e.is_Add:
            return self._add(e)
        if e.is_Mul:
            return self._mul(e)
        if e.is_Pow:
            return self._pow(e.args[0], e.args[1])
        if isinstance(e, (HalfSin, HalfCos)):
            th, a = e.args
            info = self.angles[a]
            sign, h, lo = (info[0], info[1], info[2]) if isinstance(e, HalfSin) else (info[3], info[4], info[5])
            u = self._bin("sub", self.value(th), ("s", h))
            u = self._bin("sub", u, ("s", lo))  # (theta - h) - l: exact near the angle
            u = self._bin("mul", u, ("s", "0.5"))
            s = self._un("sin", u)
            return s if sign > 0 else self._un("neg", s)
        if isinstance(e, SqrtPos):
            return self._un("sqrt", self._un("pos", self.value(e.args[0])))
        raise TypeError(f"cannot linearize {type(e).__name__}: {e}")

    def _power(self, base, n):
        """base**n for an integer n >= 1 (squarings)."""
        if n == 1:
            return base
        if n == 2:
            return self._un("sqr", base)
        if n == 3:
            return self._bin("mul", self._un("sqr", base), base)
        if n == 4:
            return self._un("sqr", self._un("sqr", base))
        half = self._power(base, n // 2)
        sq = self._un("sqr", half)
        return sq if n % 2 == 0 else self._bin("mul", sq, base)

    def _pos_pow(self, b, x):
        """b**x for a positive exponent x in (1/2)Z or Z."""
        if x.q == 2:
            r = self._un("sqrt", self.value(b))
            n = int(x.p)
            return r if n == 1 else self._bin("mul", self._power(self.value(b), n // 2), r)
        return self._power(self.value(b), int(x))

    def _pow(self, b, x):
        if not (x.is_Rational and x.q in (1, 2)) or x == 0:
            raise TypeError(f"unsupported power {b}**{x}")
        if x > 0:
            return self._pos_pow(b, x)
        return self._bin("div", ("s", "1"), self._pos_pow(b, -x))

    def _mul(self, e):
        coeff, factors = e.as_coeff_mul()
        num, den, scal = [], [], []
        for f in factors:
            if f.is_Pow and f.args[1].is_Rational and f.args[1] < 0:
                v = self._pos_pow(f.args[0], -f.args[1])
                if v[0] == "s":
                    scal.append(self._bin("div", ("s", "1"), v))
                else:
                    den.append(v)
            else:
                v = self.value(f)
                (scal if v[0] == "s" else num).append(v)
        sign = 1
        if coeff < 0:
            sign, coeff = -1, -coeff
        if coeff != 1:
            scal.insert(0, self.number(coeff))
        s = None
        for v in scal:
            s = v if s is None else self._bin("mul", s, v)
        acc = None
        for v in num:
            acc = v if acc is None else self._bin("mul", acc, v)
        if acc is None and not den:
            out = s if s is not None else ("s", "1")
        else:
            if den:
                d = None
                for v in den:
                    d = v if d is None else self._bin("mul", d, v)
                top = acc if acc is not None else (s if s is not None else ("s", "1"))
                if acc is not None and s is not None:
                    top = self._bin("mul", s, acc)
                out = self._bin("div", top, d)
            else:
                out = acc if s is None else self._bin("mul", s, acc)
        return out if sign > 0 else self._un("neg", out)

    def _add(self, e):
        pos, neg = [], []
        for t in e.args:
            if t.could_extract_minus_sign():
                neg.append(-t)
            else:
                pos.append(t)
        acc = None
        for t in pos:
            v = self.value(t)
            acc = v if acc is None else self._bin("add", acc, v)
        for t in neg:
            v = self.value(t)
            acc = self._un("neg", v) if acc is None else self._bin("sub", acc, v)
        return acc

    # -- assembly ---------------------------------------------------------------------------
    def assign(self, sym, expr):
        self.env[sym] = self.value(expr)

    def output(self, slot, j, expr):
        self.ops.append(("out", slot, j, self.value(expr)))

    def lines(self, indent="    "):
        """(code lines, number of buffers, number of array operations)."""
        last = {}
        for i, op in enumerate(self.ops):
            for v in (op[1] if op[0] != "out" else (op[3],)):
                if v[0] == "a" and v[1] >= 0:
                    last[v[1]] = i
        buf_of, free, nbuf, out, nops = {}, [], 0, [], 0

        def text(v):
            return v[1] if v[0] == "s" else ("theta" if v[1] < 0 else f"y{v[1]}")

        for i, op in enumerate(self.ops):
            if op[0] == "out":
                _, slot, j, v = op
                out.append(f"{indent}o{slot}[..., {j}] = {text(v)}")
                args = (v,)
            else:
                fname, args, rid = op
            for v in args:  # free dead operands first: the result may reuse their buffer
                if v[0] == "a" and v[1] >= 0 and last.get(v[1]) == i and v[1] in buf_of:
                    free.append(buf_of.pop(v[1]))
            if op[0] == "out":
                continue
            if rid not in last:  # dead value (cannot happen for CSE output, but be safe)
                last[rid] = i
            if free:
                b = free.pop()
            else:
                b, nbuf = nbuf, nbuf + 1
            if last[rid] > i:
                buf_of[rid] = b
            else:
                free.append(b)
            out.append(f"{indent}y{rid} = {fname}({', '.join(text(v) for v in args)}, B{b})")
            nops += 1
        return out, nbuf, nops
