"""cos and sin of one angle together, in plain arithmetic (the planar forward dynamics').

:func:`cos_sin` reduces the angle by pi/2 in two parts (Cody and Waite: the first 33
bits of pi/2, whose products with the quadrant number are exact, then the rest) and
evaluates the minimax polynomials of fdlibm's ``__kernel_sin`` and ``__kernel_cos``
(Sun Microsystems, 1993; the forms of musl's ``__sin``, ``__cos``) on the reduced
angle. For ``|x| < 1e5`` it agrees with ``math.cos`` and ``math.sin`` to 2^-53 absolute
(``tests/test_planar_closed.py``); beyond, and for inf and NaN, it returns theirs.
Scalar arithmetic in a fixed order, so that the Python and Numba versions round alike
(:mod:`adaptarm.jit`), and cheaper compiled than libm's ``sincos`` (no call, three
angles evaluated side by side: ``docs/benchmarks.md``, issue 21).
"""

from __future__ import annotations

import math

from adaptarm.jit import inline_kernel

S1 = -1.66666666666666324348e-01
S2 = 8.33333333332248946124e-03
S3 = -1.98412698298579493134e-04
S4 = 2.75573137070700676789e-06
S5 = -2.50507602534068634195e-08
S6 = 1.58969099521155010221e-10
C1 = 4.16666666666666019037e-02
C2 = -1.38888888888741095749e-03
C3 = 2.48015872894767294178e-05
C4 = -2.75573143513906633035e-07
C5 = 2.08757232129817482790e-09
C6 = -1.13596475577881948265e-11
#: 1.5 * 2^52: adding then subtracting it rounds to the nearest integer
TO_INT = 6755399441055744.0
INV_PIO2 = 6.36619772367581382433e-01
PIO2_HI = 1.57079632673412561417e+00  # the first 33 bits of pi/2
PIO2_LO = 6.07710050650619224932e-11  # pi/2 - PIO2_HI
#: below this |x| the two-part reduction is exact enough (quadrant numbers < 2^17)
LIMIT = 1.0e5


@inline_kernel
def cos_sin(x):
    """``(cos(x), sin(x))`` of a float ``x`` [rad]."""
    if not abs(x) < LIMIT:
        return math.cos(x), math.sin(x)
    fn = x * INV_PIO2 + TO_INT - TO_INT
    y = (x - fn * PIO2_HI) - fn * PIO2_LO
    z = y * y
    w = z * z
    r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6)
    s = y + z * y * (S1 + z * r)
    r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6))
    hz = 0.5 * z
    w = 1.0 - hz
    c = w + (((1.0 - w) - hz) + z * r)
    quadrant = int(fn) & 3
    if quadrant == 0:
        return c, s
    if quadrant == 1:
        return -s, c
    if quadrant == 2:
        return -c, -s
    return s, -c
