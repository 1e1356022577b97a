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


def _body(arm: Arm, outputs, lines, from_ws, every_angle=False, zero=(), indent="    ",
          prelude=()):
    """CSE over ``outputs`` (list of (target, expr)); append the statements to ``lines``.

    ``every_angle``: the cos and sin of every absolute angle, used or not (the code
    that follows reads them), the last one only where needed (``_trig_lines``'s
    ``last_moment``). ``zero``: symbols taken as zero in the statements CSE made
    (:func:`_without`), so that what is left rounds as the full statements do.
    ``prelude``: lines between the angles and the statements (the parameters' reads:
    read after the calls to ``math``, they are not live across them, so not spilled).
    """
    pr = Printer()
    exprs = [e for _, e in outputs]
    subs, reduced = sp.cse(exprs, symbols=sp.numbered_symbols("x"), optimizations="basic")
    if zero:
        subs, reduced = _without(subs, reduced, zero)
    used = set().union(*(e.free_symbols for e in reduced), *(e.free_symbols for _, e in subs))
    if every_angle:
        used |= set(arm.ca[:arm.n - 1] if zero else arm.ca)
    trig = []
    _trig_lines(arm, used, trig, from_ws, last_moment=every_angle and not zero)
    lines += [indent + line[4:] for line in trig]
    lines += list(prelude)
    for s, e in subs:
        lines.append(_statement(str(s), pr.doprint(e), indent))
    for (target, _), e in zip(outputs, reduced, strict=True):
        lines.append(_statement(target, pr.doprint(e), indent))


def _without(subs, reduced, zero):
    """CSE's statements with the symbols ``zero`` set to zero, the zeros propagated.

    A temporary that becomes zero is dropped and taken as zero where it is used. The
    statements keep CSE's grouping, so each remaining sum is the full one less terms
    that are exact zeros (for finite inputs): the same numbers.
    """
    zeros = {z: sp.Integer(0) for z in zero}
    kept = []
    for s, e in subs:
        e = e.subs(zeros)
        if e == 0:
            zeros[s] = sp.Integer(0)
        else:
            kept.append((s, e))
    return kept, [e.subs(zeros) for e in reduced]


def _statement(target, expr, indent="    "):
    """``target = expr``, wrapped inside parentheses to the project's line length."""
    line = f"{indent}{target} = {expr}"
    if len(line) <= 99:
        return line
    return textwrap.fill(f"{target} = ({expr})", width=99, initial_indent=indent,
                         subsequent_indent=indent + "    ", break_long_words=False,
                         break_on_hyphens=False)


def _trig_lines(arm: Arm, used, lines, from_ws, last_moment=False):
    """The cos and sin the expressions use, relative ones from the absolute ones.

    The absolute ones by ``math`` or (``from_ws``) read from rows 0 and 1 of ``ws``
    (``planar.frames``). ``last_moment``: the last link's angle only where that link
    has a first moment (``pi<hx>``, ``pi<hy>`` defined): every term with it is a
    product with one of the two, so without one (the paper's arm) it is zero either way,
    and its cos and sin are not computed.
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
        if k in need_abs and last_moment and k == n - 1:
            lines += [f"    if pi{4 * k + 1} != 0.0 or pi{4 * k + 2} != 0.0:",
                      f"        c{k} = math.cos(phi)", f"        s{k} = math.sin(phi)",
                      "    else:  # no first moment: its angle multiplies only zeros",
                      f"        c{k} = 0.0", f"        s{k} = 0.0"]
        elif k in need_abs:
            lines.append(f"    c{k} = math.cos(phi)")
            lines.append(f"    s{k} = math.sin(phi)")
        if k == max(need_abs, default=-1):
            break
    for (a, b) in arm.cr:
        if arm.cr[(a, b)] in used:
            lines.append(f"    c{a}_{b} = c{a}*c{b} + s{a}*s{b}")
        if arm.sr[(a, b)] in used:
            lines.append(f"    s{a}_{b} = s{b}*c{a} - c{b}*s{a}")


def _newton_euler_lines(n, rotor=False):
    """Friction and the bias torques ``V + G`` by Newton-Euler, unrolled into scalars.

    The recursion of ``planar.inverse_dynamics_ws`` at zero acceleration, term for term
    (the same roundings), with every link quantity a local variable instead of a
    workspace entry: ``h_k = (V + G + F)_k``. Needs ``c<k>``,
    ``s<k>``, ``l<k>``, ``g``, ``pi<j>`` and ``qd<k>`` defined.

    ``rotor``: the last link has no mass and no first moment (its inertia only), so its
    force, moment and acceleration are zero and the terms they enter are left out:
    sums less exact zeros, so the same numbers for finite inputs.
    """
    lines = []
    for k in range(n):
        lines.append(f"    fv{k} = pi[{4 * n + k}]*qd{k}")
        lines.append(f"    fc{k} = pi[{5 * n + k}]*coulomb(qd{k}, mode, eps)")
    for k in range(n - 1 if rotor else n):
        m, hx, hy = 4 * k, 4 * k + 1, 4 * k + 2
        if k or n > 1:  # one link: its rates move no joint's torque
            lines.append(f"    w{k} = " + (f"w{k - 1} + qd{k}" if k else "qd0"))
            lines.append(f"    v{k} = w{k}*w{k}")
        lines.append(f"    rx{k} = pi{hx}*c{k} - pi{hy}*s{k}")
        if k == 0:  # the base: no acceleration but gravity's (ay = g); its force acts on no joint
            lines.append("    nn0 = rx0*g")
        else:
            lines += [f"    ry{k} = pi{hx}*s{k} + pi{hy}*c{k}",
                      f"    fx{k} = pi{m}*ax{k} - v{k}*rx{k}",
                      f"    fy{k} = pi{m}*ay{k} - v{k}*ry{k}",
                      f"    nn{k} = rx{k}*ay{k} - ry{k}*ax{k}"]
        if k < n - (2 if rotor else 1):
            lines.append(f"    ax{k + 1} = " + (f"ax{k} - " if k else "-(") + f"l{k}*(v{k}*c{k})"
                         + ("" if k else ")"))
            lines.append(f"    ay{k + 1} = " + (f"ay{k}" if k else "g") + f" - l{k}*(v{k}*s{k})")
    last = n - 1
    if rotor:  # the last link's force and moment are zero
        lines.append(f"    b{last} = 0.0")
    else:
        lines.append(f"    b{last} = nn{last}")
        if last:
            lines += [f"    gx{last} = fx{last}", f"    gy{last} = fy{last}"]
    for k in range(n - 2, -1, -1):
        if rotor and k == n - 2:
            lines.append(f"    b{k} = nn{k}")
            if k:
                lines += [f"    gx{k} = fx{k}", f"    gy{k} = fy{k}"]
            continue
        lines.append(f"    b{k} = nn{k} + b{k + 1} + l{k}*(c{k}*gy{k + 1} - s{k}*gx{k + 1})")
        if k:
            lines += [f"    gx{k} = gx{k + 1} + fx{k}", f"    gy{k} = gy{k + 1} + fy{k}"]
    for k in range(n):
        lines.append(f"    h{k} = b{k} + fv{k} + fc{k}")
    return lines


NAN = ["out[:] = math.nan", "return"]


def _solve_lines(n, m="m", r="r", out="out[{}]", indent="    "):
    """``out = M^-1 r`` from the scalars ``<m><i>_<j>`` (i <= j) and ``<r><k>``.

    Up to 3 joints the adjugate over the determinant (one division); from 4 on
    LDL^T without square roots (a division a pivot). A matrix that is not positive
    definite (a leading minor, or a pivot, not > 0; NaN included) gives NaN, as the
    generic kernel's Cholesky does. ``out``: where the solution's entries go.
    """
    def mm(i, j):
        return f"{m}{min(i, j)}_{max(i, j)}"

    def nan(cond):
        return [f"if not {cond}:", *("    " + x for x in NAN)]

    o = out.format
    if n == 1:
        lines = [*nan(f"{m}0_0 > 0.0"), f"{o(0)} = {r}0/{m}0_0"]
    elif n == 2:
        lines = [f"det = {m}0_0*{m}1_1 - {m}0_1*{m}0_1",
                 *nan(f"({m}0_0 > 0.0 and det > 0.0)"), "inv = 1.0/det",
                 f"{o(0)} = ({m}1_1*{r}0 - {m}0_1*{r}1)*inv",
                 f"{o(1)} = ({m}0_0*{r}1 - {m}0_1*{r}0)*inv"]
    elif n == 3:
        lines = [f"a0_0 = {m}1_1*{m}2_2 - {m}1_2*{m}1_2", f"a0_1 = {m}0_2*{m}1_2 - {m}0_1*{m}2_2",
                 f"a0_2 = {m}0_1*{m}1_2 - {m}0_2*{m}1_1", f"a1_1 = {m}0_0*{m}2_2 - {m}0_2*{m}0_2",
                 f"a1_2 = {m}0_1*{m}0_2 - {m}0_0*{m}1_2", f"a2_2 = {m}0_0*{m}1_1 - {m}0_1*{m}0_1",
                 f"det = {m}0_0*a0_0 + {m}0_1*a0_1 + {m}0_2*a0_2",
                 *nan(f"({m}0_0 > 0.0 and a2_2 > 0.0 and det > 0.0)"), "inv = 1.0/det",
                 f"{o(0)} = (a0_0*{r}0 + a0_1*{r}1 + a0_2*{r}2)*inv",
                 f"{o(1)} = (a0_1*{r}0 + a1_1*{r}1 + a1_2*{r}2)*inv",
                 f"{o(2)} = (a0_2*{r}0 + a1_2*{r}1 + a2_2*{r}2)*inv"]
    else:
        lines = []
        for j in range(n):  # e<i>_<j> = L_ij d_j, L<i>_<j> = L_ij, d<j>, u<j> = 1/d_j
            lines.append(f"d{j} = {mm(j, j)}" + "".join(f" - L{j}_{k}*e{j}_{k}" for k in range(j)))
            lines += [*nan(f"d{j} > 0.0"), f"u{j} = 1.0/d{j}"]
            for i in range(j + 1, n):
                lines.append(f"e{i}_{j} = {mm(i, j)}"
                             + "".join(f" - L{i}_{k}*e{j}_{k}" for k in range(j)))
                lines.append(f"L{i}_{j} = e{i}_{j}*u{j}")
        for i in range(n):
            lines.append(f"y{i} = {r}{i}" + "".join(f" - L{i}_{k}*y{k}" for k in range(i)))
        for i in range(n - 1, -1, -1):
            lines.append(f"z{i} = y{i}*u{i}"
                         + "".join(f" - L{k}_{i}*z{k}" for k in range(i + 1, n)))
        lines += [f"{o(i)} = z{i}" for i in range(n)]
    return [indent + x for x in lines]


def _rotor_solve_lines(n):
    """The solve, first for an M whose last column is one number ``I`` (a rotor last link).

    Then ``M x = r`` is ``(A - I 1 1^T) x' = r' - r_last 1`` on the first n - 1 joints
    (A: M's leading block) and ``x_last = r_last / I - sum(x')``; M is positive definite
    if and only if I > 0 and that reduced matrix is (its Schur complement).
    """
    if n == 1:
        return _solve_lines(1)
    k, last = n - 1, n - 1
    big = f"m{last}_{last}"
    same = " and ".join(f"m{i}_{last} == {big}" for i in range(k))
    first = "the first joint" if k == 1 else f"the first {k} joints"
    lines = [f"    # the last link a rotor: reduce to {first}", f"    if {same}:",
             f"        if not {big} > 0.0:", *("            " + x for x in NAN)]
    lines += [f"        b{i}_{j} = m{i}_{j} - {big}" for i in range(k) for j in range(i, k)]
    lines += [f"        s{i} = r{i} - r{last}" for i in range(k)]
    lines += _solve_lines(k, m="b", r="s", out="x{}", indent="        ")
    lines += [f"        out[{i}] = x{i}" for i in range(k)]
    lines.append(f"        out[{last}] = r{last}/{big}" + "".join(f" - x{i}" for i in range(k)))
    lines.append("        return")
    return lines + _solve_lines(n)


def _terms(n):
    """The names of forward dynamics' terms: M's upper triangle, then the bias ``h``."""
    return [f"m{i}_{j}" for i in range(n) for j in range(i, n)] + [f"h{k}" for k in range(n)]


def _forward_dynamics(arm: Arm, m):
    """The source of the forward dynamics: its terms, their solve, and the entry points.

    ``forward_dynamics_terms``: straight-line code on scalars, M's upper triangle and the
    bias ``h = V + G + F`` as a tuple; ``forward_dynamics_solve``: ``M^-1 (tau - h)``
    from them. ``forward_dynamics_ws`` is the two; ``forward_dynamics_keep_ws`` also keeps
    the terms, with the state they are of, and ``forward_dynamics_reuse_ws`` solves with
    kept terms of the same state (another torque), else computes them: the same
    operations either way, so the same numbers.
    """
    n = arm.n
    lines = ["@inline_kernel\ndef forward_dynamics_terms(lengths, gravity, mode, eps, pi, q, qd):",
             f'    """M(q)\'s upper triangle and ``h = V + G + F`` at (q, qd): ``{_terms(n)[0]}, '
             f'..., h{n - 1}``.', "",
             textwrap.fill(FD_DOC, width=88, initial_indent="    ",
                           subsequent_indent="    "), '    """']
    outputs = [(f"m{i}_{j}", m[i][j]) for i in range(n) for j in range(i, n)]
    last = _last_link(arm)
    free = set().union(*(e.free_symbols for _, e in outputs), arm.lengths[:n - 1], arm.qd,
                       *(arm.pi[4 * k + 1:4 * k + 3] for k in range(n)),
                       arm.pi[4:4 * n:4], last)
    lines.append("    g = gravity")
    _unpack(set(last), arm.pi, "pi", lines)
    _unpack(free, arm.qd, "qd", lines)
    fric = _newton_euler_lines(n)
    lines += fric[:2 * n]  # the Coulomb terms first: no trigonometry live across their calls
    _rotor_branches(arm, outputs, lines, free, every_angle=True, full_tail=fric[2 * n:],
                    rotor_tail=_newton_euler_lines(n, rotor=True)[2 * n:])
    lines.append(_wrapped("    return (", ", ".join(_terms(n)) + ")"))
    lines += ["", "", "@inline_kernel\ndef forward_dynamics_solve(terms, tau, out):",
              f'    """Fill ``out`` ({n},) with ``M^-1 (tau - h)`` from '
              f'``forward_dynamics_terms``.', "",
              textwrap.fill(SOLVE_DOC.format(solve=SOLVES[n <= 3],
                                             rotor=ROTOR_DOC if n > 1 else ""),
                            width=88, initial_indent="    ", subsequent_indent="    "),
              '    """',
              _wrapped("    (", ", ".join(_terms(n)) + ") = terms")]
    lines += [f"    r{k} = tau[{k}] - h{k}" for k in range(n)]
    lines += _rotor_solve_lines(n)
    count = len(_terms(n))
    keep = [f"keep[{3 + e // n}, {e % n}]" for e in range(count)]
    lines.append(ENTRY_POINTS.format(
        n=n, rows=3 + -(-count // n),
        store="\n".join(f"    {k} = terms[{e}]" for e, k in enumerate(keep)),
        kept=textwrap.fill(", ".join(keep), width=92, initial_indent=" " * 16,
                           subsequent_indent=" " * 16)))
    return "\n".join(lines) + "\n"


def _wrapped(head, text):
    """``head + text`` in lines of at most 96 characters, continued under the parenthesis."""
    return textwrap.fill(text, width=96, initial_indent=head,
                         subsequent_indent=" " * len(head), break_on_hyphens=False)


SOLVE_DOC = """By {solve}{rotor}. M not positive definite (NaN included) gives NaN, as
the generic kernel's Cholesky does."""
ROTOR_DOC = """; an M whose last column is one number I (a rotor last link: the paper's
arm) by the reduced system of the other joints, (A - I 1 1^T) x = r - r_last, and
x_last = r_last / I - sum(x), its Schur complement"""
ENTRY_POINTS = '''

@inline_kernel
def forward_dynamics_ws(lengths, gravity, mode, eps, pi, q, qd, tau, ws, out):
    """Fill ``out`` ({n},) with ``M^-1 (tau - V - G - F)`` (``ws`` unused)."""
    forward_dynamics_solve(forward_dynamics_terms(lengths, gravity, mode, eps, pi, q, qd), tau,
                           out)


@inline_kernel
def forward_dynamics_keep_ws(lengths, gravity, mode, eps, pi, q, qd, tau, ws, out, keep):
    """:func:`forward_dynamics_ws`, keeping its terms and (q, qd) in ``keep`` ({rows}, {n}).

    Rows 0-1 the state, row 2 a flag (1.0: kept), rows 3 on the terms.
    """
    terms = forward_dynamics_terms(lengths, gravity, mode, eps, pi, q, qd)
    for i in range({n}):
        keep[0, i] = q[i]
        keep[1, i] = qd[i]
    keep[2, 0] = 1.0
{store}
    forward_dynamics_solve(terms, tau, out)


@inline_kernel
def forward_dynamics_reuse_ws(lengths, q, qd, tau, out, keep):
    """Fill ``out`` ({n},) from the terms in ``keep`` if they are of (q, qd): True if so.

    Those of :func:`forward_dynamics_keep_ws`, bit for bit; else False, ``out``
    untouched (the caller computes them; ``lengths`` unused). The caller keeps them of
    the parameters it runs: it clears the flag when they change.
    """
    if keep[2, 0] != 1.0:
        return False
    for i in range({n}):
        if not (same_number(keep[0, i], q[i]) and same_number(keep[1, i], qd[i])):
            return False
    forward_dynamics_solve((
{kept}), tau, out)
    return True
'''


def _last_link(arm: Arm):
    """The last link's mass and first moment (their symbols)."""
    n = arm.n
    return arm.pi[4 * (n - 1):4 * (n - 1) + 3]


def _rotor_branches(arm: Arm, outputs, lines, free, every_angle=False, full_tail=(),
                    rotor_tail=()):
    """A kernel's two branches on its last link's mass and first moment (read already).

    The full statements where the link has either, else the same statements without
    them (a rotor: :func:`_body`'s ``zero``). ``free``: the symbols the statements use;
    the lengths and parameters among them are read after the angles' calls to math.
    ``full_tail``, ``rotor_tail``: lines after each branch's statements.
    """
    last = _last_link(arm)
    values = []  # read after the calls to math (see _body)
    _unpack(free, arm.lengths, "lengths", values)
    _unpack(free - set(last), arm.pi, "pi", values)
    values = ["    " + line for line in values]
    lines.append(f"    if {last[0]} != 0.0 or {last[1]} != 0.0 or {last[2]} != 0.0:")
    _body(arm, outputs, lines, False, every_angle=every_angle, indent="        ",
          prelude=values)
    lines += ["    " + line for line in full_tail]
    lines.append("    else:  # the last link a rotor: the terms of its mass and moment are zeros")
    _body(arm, outputs, lines, False, every_angle=every_angle, zero=last, indent="        ",
          prelude=values)
    lines += ["    " + line for line in rotor_tail]


def _mass_matrix(arm: Arm, m):
    """The source of ``mass_matrix_ws``: its own angles, a branch for a last-link rotor."""
    n = arm.n
    lines = ["@inline_kernel\ndef mass_matrix_ws(lengths, pi, q, ws, out):",
             f'    """Fill ``out`` ({n}, {n}) with M(q) of ``pi`` (``ws`` unused).', "",
             textwrap.fill(MM_DOC, width=88, initial_indent="    ", subsequent_indent="    "),
             '    """']
    upper = [(f"out[{i}, {j}]", m[i][j]) for i in range(n) for j in range(i, n)]
    last = _last_link(arm)
    free = set().union(*(e.free_symbols for _, e in upper), last)
    _unpack(set(last), arm.pi, "pi", lines)
    _rotor_branches(arm, upper, lines, free)
    lines += [f"    out[{j}, {i}] = out[{i}, {j}]" for i in range(n) for j in range(i + 1, n)]
    return "\n".join(lines) + "\n"


MM_DOC = """Each link angle's cos and sin once (those M needs), M's upper triangle in closed
form, mirrored. A last link without mass or first moment (a rotor: the paper's arm, and
its estimate) takes a branch without the terms they multiply: the same sums less exact
zeros, so the same numbers for finite inputs."""
FD_DOC = """Straight-line code on scalars, no workspace round-trips: each link angle's cos
and sin once (the last link's only if it has a first moment), M(q) in closed form, the
bias torques by Newton-Euler unrolled (``planar.inverse_dynamics_ws``'s roundings). A
last link without mass or first moment (a rotor: the paper's arm) takes a branch
without the terms they multiply: the same sums less exact zeros, so the same numbers
for finite inputs, and that link's angle is not needed."""
SOLVES = {True: "the adjugate over the determinant (one division; Sylvester's criterion)",
          False: "LDL^T without square roots"}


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

    out.append(_mass_matrix(arm, m))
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
    out.append(_forward_dynamics(arm, m))
    return "\n\n".join(out)


WRAPPERS = '''@inline_kernel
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
from adaptarm.robots.planar import coulomb, same_number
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
