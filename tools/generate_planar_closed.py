"""Generate the closed-form planar kernels, src/adaptarm/robots/planar_closed/n<N>.py.

Usage: ``python tools/generate_planar_closed.py [--check]`` (SymPy, pinned in the ``dev`` extra).
``--check`` writes nothing and exits 1 if a committed module differs from what this
script generates (``tests/test_planar_closed.py`` runs it).

The dynamics of an n-joint planar arm (:mod:`adaptarm.robots.planar`'s geometry and
standard parameters), derived symbolically for n = 1 .. :data:`MAX_JOINTS`:

- kinetic energy from the link velocities, written with the relative angles
  ``c_ab = cos(phi_b - phi_a)``, ``s_ab = sin(phi_b - phi_a)`` (no trigonometric
  simplification needed): ``T_k = m_k |v_k|^2 / 2 + w_k v_k . (z x h_k) + J_k w_k^2 / 2``;
- ``M(q)``: the Hessian of T in the joint rates;
- ``C(q, qd) qd_r``: Christoffel symbols of M (``M_dot - 2C`` skew), with
  ``d c_ab / d q_i = -s_ab``, ``d s_ab / d q_i = c_ab`` for ``a < i <= b``;
- ``G(q)``: the gradient of ``U = g sum_k (m_k y_k + (h_k)_y)``;
- the regressor ``Y``: the coefficients of the standard parameters in
  ``M qdd + C qd_r + G + F``.

Each module computes the absolute angles' cos and sin with ``math`` (n of each) and
the relative ones from them; SymPy's ``cse`` shares the rest. Powers are written as
products and everything is scalar arithmetic in a fixed order, so that the Python and
Numba versions round alike (:mod:`adaptarm.jit`).
"""

from __future__ import annotations

import argparse
import sys
import textwrap
from pathlib import Path

import sympy as sp
from sympy.printing.pycode import PythonCodePrinter

MAX_JOINTS = 6
OUT = Path(__file__).resolve().parents[1] / "src" / "adaptarm" / "robots" / "planar_closed"
COMMAND = "python tools/generate_planar_closed.py"


class Arm:
    """The symbols and the derived dynamics of an n-joint planar arm."""

    def __init__(self, n: int):
        self.n = n
        sym = sp.symbols
        self.lengths = sym(f"l0:{n}", real=True)
        self.g = sym("g", real=True)
        self.q = sym(f"q0:{n}", real=True)
        self.qd = sym(f"qd0:{n}", real=True)
        self.qdr = sym(f"qdr0:{n}", real=True)
        self.qdd = sym(f"qdd0:{n}", real=True)
        self.pi = sym(f"pi0:{6 * n}", real=True)
        self.ca = sym(f"c0:{n}", real=True)  # cos(phi_k), absolute
        self.sa = sym(f"s0:{n}", real=True)
        self.cr = {(a, b): sp.Symbol(f"c{a}_{b}", real=True)
                   for a in range(n) for b in range(a + 1, n)}
        self.sr = {(a, b): sp.Symbol(f"s{a}_{b}", real=True)
                   for a in range(n) for b in range(a + 1, n)}

    def cosrel(self, a, b):
        """cos(phi_b - phi_a)."""
        return sp.Integer(1) if a == b else self.cr[(min(a, b), max(a, b))]

    def sinrel(self, a, b):
        """sin(phi_b - phi_a)."""
        if a == b:
            return sp.Integer(0)
        return self.sr[(a, b)] if a < b else -self.sr[(b, a)]

    def dq(self, expr, i):
        """The derivative of ``expr`` in q_i through the relative and absolute angles."""
        out = sp.Integer(0)
        for (a, b), c in self.cr.items():
            if a < i <= b:
                out += sp.diff(expr, c) * (-self.sr[(a, b)])
                out += sp.diff(expr, self.sr[(a, b)]) * c
        for k in range(i, self.n):
            out += sp.diff(expr, self.sa[k]) * self.ca[k]
            out += sp.diff(expr, self.ca[k]) * (-self.sa[k])
        return out

    def kinetic(self):
        """Kinetic energy of the arm."""
        n, ln, pi = self.n, self.lengths, self.pi
        w = [sum(self.qd[:k + 1]) for k in range(n)]
        total = sp.Integer(0)
        for k in range(n):
            m, hx, hy, jk = pi[4 * k:4 * k + 4]
            vv = sum(ln[a] * ln[b] * w[a] * w[b] * self.cosrel(a, b)
                     for a in range(k) for b in range(k))
            vh = sum(ln[a] * w[a] * (hx * self.cosrel(a, k) - hy * self.sinrel(a, k))
                     for a in range(k))
            total += m * vv / 2 + w[k] * vh + jk * w[k] * w[k] / 2
        return sp.expand(total)

    def mass_matrix(self):
        """M(q), the Hessian of the kinetic energy in the joint rates."""
        t = self.kinetic()
        n = self.n
        return [[sp.expand(sp.diff(t, self.qd[i], self.qd[j])) for j in range(n)]
                for i in range(n)]

    def coriolis(self, m, qd_r):
        """C(q, qd) qd_r from the Christoffel symbols of ``m``."""
        n = self.n
        dm = [[[self.dq(m[i][j], k) for k in range(n)] for j in range(n)] for i in range(n)]
        out = []
        for i in range(n):
            acc = sp.Integer(0)
            for j in range(n):
                for k in range(n):
                    acc += (dm[i][j][k] + dm[i][k][j] - dm[j][k][i]) * self.qd[k] * qd_r[j] / 2
            out.append(sp.expand(acc))
        return out

    def gravity(self):
        """G(q), the gradient of the potential energy."""
        n, ln, pi = self.n, self.lengths, self.pi
        u = sp.Integer(0)
        for k in range(n):
            y = sum(ln[m] * self.sa[m] for m in range(k))
            u += self.g * (pi[4 * k] * y + pi[4 * k + 1] * self.sa[k] + pi[4 * k + 2] * self.ca[k])
        return [sp.expand(self.dq(u, i)) for i in range(n)]


class Printer(PythonCodePrinter):
    """Python source that Numba compiles alike: powers as products, floats as literals."""

    def _print_Pow(self, expr, rational=False):
        base, exp = expr.args
        if exp.is_Integer and 0 < exp <= 4:
            b = self.parenthesize(base, 100)
            return "(" + "*".join([b] * int(exp)) + ")"
        if exp.is_Integer and -4 <= exp < 0:
            b = self.parenthesize(base, 100)
            return "(1.0/(" + "*".join([b] * int(-exp)) + "))"
        raise ValueError(f"unexpected power {expr}")

    def _print_Rational(self, expr):
        return repr(float(expr))

    def _print_Integer(self, expr):
        return repr(float(expr))


def _body(arm: Arm, outputs, lines, from_ws):
    """CSE over ``outputs`` (list of (target, expr)); append the statements to ``lines``."""
    pr = Printer()
    exprs = [e for _, e in outputs]
    subs, reduced = sp.cse(exprs, symbols=sp.numbered_symbols("x"), optimizations="basic")
    used = set().union(*(e.free_symbols for e in reduced), *(e.free_symbols for _, e in subs))
    _trig_lines(arm, used, lines, from_ws)
    for s, e in subs:
        lines.append(_statement(str(s), pr.doprint(e)))
    for (target, _), e in zip(outputs, reduced, strict=True):
        lines.append(_statement(target, pr.doprint(e)))


def _statement(target, expr):
    """``target = expr``, wrapped inside parentheses to the project's line length."""
    line = f"    {target} = {expr}"
    if len(line) <= 99:
        return line
    return textwrap.fill(f"{target} = ({expr})", width=99, initial_indent="    ",
                         subsequent_indent="        ", break_long_words=False,
                         break_on_hyphens=False)


def _trig_lines(arm: Arm, used, lines, from_ws):
    """The cos and sin the expressions use, relative ones from the absolute ones.

    The absolute ones by ``math`` or (``from_ws``) read from rows 0 and 1 of ``ws``
    (``planar.frames``).
    """
    n = arm.n
    need_abs = set()
    for (a, b) in arm.cr:
        if arm.cr[(a, b)] in used or arm.sr[(a, b)] in used:
            need_abs |= {a, b}
    for k in range(n):
        if arm.ca[k] in used or arm.sa[k] in used:
            need_abs.add(k)
    if from_ws:
        for k in sorted(need_abs):
            lines.append(f"    c{k} = ws[0, {k}]")
            lines.append(f"    s{k} = ws[1, {k}]")
    elif need_abs:
        lines.append("    phi = 0.0")
    for k in range(n if need_abs and not from_ws else 0):
        lines.append(f"    phi += q[{k}]")
        if k in need_abs:
            lines.append(f"    c{k} = math.cos(phi)")
            lines.append(f"    s{k} = math.sin(phi)")
        if k == max(need_abs, default=-1):
            break
    for (a, b) in arm.cr:
        if arm.cr[(a, b)] in used:
            lines.append(f"    c{a}_{b} = c{a}*c{b} + s{a}*s{b}")
        if arm.sr[(a, b)] in used:
            lines.append(f"    s{a}_{b} = s{b}*c{a} - c{b}*s{a}")


def _unpack(names, symbols, source, lines):
    for i, s in enumerate(symbols):
        if s in names:
            lines.append(f"    {s} = {source}[{i}]")


def generate(n: int) -> str:
    """The source of the module for n joints."""
    arm = Arm(n)
    m = arm.mass_matrix()
    bias = [c + g for c, g in zip(arm.coriolis(m, arm.qd), arm.gravity(), strict=True)]
    tau = [sp.expand(sum(m[i][j] * arm.qdd[j] for j in range(n))
                     + c + g) for i, (c, g) in enumerate(
        zip(arm.coriolis(m, arm.qdr), arm.gravity(), strict=True))]
    out = [HEADER.format(n=n, command=COMMAND)]

    def function(signature, doc, outputs, extra=(), from_ws=False):
        lines = [f"@inline_kernel\ndef {signature}:", f'    """{doc}"""']
        free = set().union(*(e.free_symbols for _, e in outputs))
        _unpack(free, arm.lengths, "lengths", lines)
        if arm.g in free:
            lines.append("    g = gravity")
        for syms, src in ((arm.pi, "pi"), (arm.qd, "qd"), (arm.qdr, "qd_r"), (arm.qdd, "qdd")):
            _unpack(free, syms, src, lines)
        _body(arm, outputs, lines, from_ws)
        lines.extend(extra)
        out.append("\n".join(lines) + "\n")

    upper = [(f"out[{i}, {j}]", m[i][j]) for i in range(n) for j in range(i, n)]
    mirror = [f"    out[{j}, {i}] = out[{i}, {j}]" for i in range(n) for j in range(i + 1, n)]
    function("mass_matrix_frames(lengths, pi, ws, out)",
             f"Fill ``out`` ({n}, {n}) with M(q) of ``pi``; ``ws`` holds ``planar.frames`` of q.",
             upper, mirror, from_ws=True)
    function("bias(lengths, gravity, pi, q, qd, out)",
             f"Fill ``out`` ({n},) with ``C(q, qd) qd + G(q)`` of ``pi`` (no friction).",
             [(f"out[{i}]", bias[i]) for i in range(n)])
    rows = []
    for i in range(n):
        for k in range(6 * n - 2 * n):
            rows.append((f"out[{i}, {k}]", sp.expand(sp.diff(tau[i], arm.pi[k]))))
    function("regressor_rigid(lengths, gravity, q, qd, qd_r, qdd, out)",
             f"Columns 0 .. {4 * n - 1} of the regressor ``Y(q, qd, qd_r, qdd)``, "
             f"into ``out`` ({n}, {6 * n}).", rows)
    out.append(WRAPPERS.format(n=n, s=6 * n, f=4 * n))
    return "\n\n".join(out)


WRAPPERS = '''@inline_kernel
def mass_matrix_ws(lengths, pi, q, ws, out):
    """Fill ``out`` ({n}, {n}) with M(q) of ``pi``; ``ws`` from ``planar.workspace``."""
    frames(lengths, q, ws)
    mass_matrix_frames(lengths, pi, ws, out)


@inline_kernel
def forward_dynamics_ws(lengths, gravity, mode, eps, pi, q, qd, tau, ws, out):
    """Fill ``out`` ({n},) with ``M^-1 (tau - V - G - F)``; ``ws`` from ``planar.workspace``.

    M(q) in closed form, the bias torques by Newton-Euler (cheaper than their closed
    form, :func:`bias`: ``benchmarks/bench_kernels.py``).
    """
    frames(lengths, q, ws)
    first_moments(lengths, pi, ws)
    m = ws[9:9 + {n}]
    mass_matrix_frames(lengths, pi, ws, m)
    inverse_dynamics_ws(lengths, gravity, mode, eps, pi, qd, None, ws, out)
    for i in range({n}):
        out[i] = tau[i] - out[i]
    cholesky_solve_inplace(m, out, out, {n})


@inline_kernel
def regressor_ws(lengths, gravity, mode, eps, q, qd, qd_r, qdd, ws, out):
    """Fill ``out`` ({n}, {s}) with ``Y(q, qd, qd_r, qdd)`` (``ws`` unused)."""
    regressor_rigid(lengths, gravity, q, qd, qd_r, qdd, out)
    for i in range({n}):
        for j in range({f}, {s}):
            out[i, j] = 0.0
        out[i, {f} + i] = qd[i]
        out[i, {f} + {n} + i] = coulomb(qd[i], mode, eps)
'''


HEADER = '''"""Closed-form dynamics of the {n}-joint planar arm. GENERATED: do not edit.

Regenerate with ``{command}`` (SymPy); the generic kernels of
:mod:`adaptarm.robots.planar` are the reference (``tests/test_planar_closed.py``).
"""

import math

from adaptarm.jit import inline_kernel
from adaptarm.robots.planar import (
    cholesky_solve_inplace,
    coulomb,
    first_moments,
    frames,
    inverse_dynamics_ws,
)
'''


def main(argv=None) -> int:
    """Write (or with --check, compare) every module; the exit status."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true")
    args = ap.parse_args(argv)
    stale = []
    for n in range(1, MAX_JOINTS + 1):
        path = OUT / f"n{n}.py"
        text = generate(n)
        if args.check:
            if not path.exists() or path.read_text() != text:
                stale.append(str(path))
        else:
            path.write_text(text)
            print(f"wrote {path}")
    if stale:
        print("stale, regenerate with " + COMMAND + ": " + ", ".join(stale))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
