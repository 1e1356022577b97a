"""Closed-form dynamics of the 4-joint planar arm. GENERATED: do not edit.

Regenerate with ``python tools/generate_planar_closed.py`` (SymPy); the generic kernels of
:mod:`adaptarm.robots.planar` are the reference (``tests/test_planar_closed.py``).
"""

import math

from adaptarm.jit import inline_kernel
from adaptarm.robots.planar import coulomb, same_number


@inline_kernel
def mass_matrix_ws(lengths, pi, q, ws, out):
    """Fill ``out`` (4, 4) with M(q) of ``pi`` (``ws`` unused).

    Each link angle's cos and sin once (those M needs), M's upper triangle in closed
    form, mirrored. A last link without mass or first moment (a rotor: the paper's arm,
    and its estimate) takes a branch without the terms they multiply: the same sums less
    exact zeros, so the same numbers for finite inputs.
    """
    pi12 = pi[12]
    pi13 = pi[13]
    pi14 = pi[14]
    if pi12 != 0.0 or pi13 != 0.0 or pi14 != 0.0:
        phi = 0.0
        phi += q[0]
        c0 = math.cos(phi)
        s0 = math.sin(phi)
        phi += q[1]
        c1 = math.cos(phi)
        s1 = math.sin(phi)
        phi += q[2]
        c2 = math.cos(phi)
        s2 = math.sin(phi)
        phi += q[3]
        c3 = math.cos(phi)
        s3 = math.sin(phi)
        c0_1 = c0*c1 + s0*s1
        s0_1 = s1*c0 - c1*s0
        c0_2 = c0*c2 + s0*s2
        s0_2 = s2*c0 - c2*s0
        c0_3 = c0*c3 + s0*s3
        s0_3 = s3*c0 - c3*s0
        c1_2 = c1*c2 + s1*s2
        s1_2 = s2*c1 - c2*s1
        c1_3 = c1*c3 + s1*s3
        s1_3 = s3*c1 - c3*s1
        c2_3 = c2*c3 + s2*s3
        s2_3 = s3*c2 - c3*s2
        l0 = lengths[0]
        l1 = lengths[1]
        l2 = lengths[2]
        pi3 = pi[3]
        pi4 = pi[4]
        pi5 = pi[5]
        pi6 = pi[6]
        pi7 = pi[7]
        pi8 = pi[8]
        pi9 = pi[9]
        pi10 = pi[10]
        pi11 = pi[11]
        pi15 = pi[15]
        x0 = (l0*l0)
        x1 = l0*pi10*s0_2
        x2 = l0*pi14*s0_3
        x3 = l0*pi6*s0_1
        x4 = c0_1*l0
        x5 = pi5*x4
        x6 = c0_2*l0
        x7 = pi9*x6
        x8 = c0_3*l0*pi13
        x9 = l1*x4
        x10 = pi12*x9
        x11 = pi8*x9
        x12 = l2*pi12
        x13 = x12*x6
        x14 = (l1*l1)
        x15 = l1*pi10*s1_2
        x16 = l1*pi14*s1_3
        x17 = c1_2*l1
        x18 = pi9*x17
        x19 = c1_3*l1*pi13
        x20 = x12*x17
        x21 = c2_3*l2*pi13
        x22 = l2*pi14*s2_3
        x23 = (l2*l2)*pi12 + pi11 + pi15 + 2.0*x21 - 2.0*x22
        x24 = pi12*x14 + pi7 + pi8*x14 - 2.0*x15 - 2.0*x16 + 2.0*x18 + 2.0*x19 + 2.0*x20 + x23
        x25 = -x2 + x8
        x26 = -x1 + x13 + x25 + x7
        x27 = -x16 + x19
        x28 = -x15 + x18 + x20 + x23 + x27
        x29 = pi15 + x21 - x22
        x30 = x27 + x29
        out[0, 0] = (pi12*x0 + pi3 + pi4*x0 + pi8*x0 - 2.0*x1 + 2.0*x10 + 2.0*x11 + 2.0*x13 -
            2.0*x2 + x24 - 2.0*x3 + 2.0*x5 + 2.0*x7 + 2.0*x8)
        out[0, 1] = x10 + x11 + x24 + x26 - x3 + x5
        out[0, 2] = x26 + x28
        out[0, 3] = x25 + x30
        out[1, 1] = x24
        out[1, 2] = x28
        out[1, 3] = x30
        out[2, 2] = x23
        out[2, 3] = x29
        out[3, 3] = pi15
    else:  # the last link a rotor: the terms of its mass and moment are zeros
        phi = 0.0
        phi += q[0]
        c0 = math.cos(phi)
        s0 = math.sin(phi)
        phi += q[1]
        c1 = math.cos(phi)
        s1 = math.sin(phi)
        phi += q[2]
        c2 = math.cos(phi)
        s2 = math.sin(phi)
        c0_1 = c0*c1 + s0*s1
        s0_1 = s1*c0 - c1*s0
        c0_2 = c0*c2 + s0*s2
        s0_2 = s2*c0 - c2*s0
        c1_2 = c1*c2 + s1*s2
        s1_2 = s2*c1 - c2*s1
        l0 = lengths[0]
        l1 = lengths[1]
        l2 = lengths[2]
        pi3 = pi[3]
        pi4 = pi[4]
        pi5 = pi[5]
        pi6 = pi[6]
        pi7 = pi[7]
        pi8 = pi[8]
        pi9 = pi[9]
        pi10 = pi[10]
        pi11 = pi[11]
        pi15 = pi[15]
        x0 = (l0*l0)
        x1 = l0*pi10*s0_2
        x3 = l0*pi6*s0_1
        x4 = c0_1*l0
        x5 = pi5*x4
        x6 = c0_2*l0
        x7 = pi9*x6
        x9 = l1*x4
        x11 = pi8*x9
        x14 = (l1*l1)
        x15 = l1*pi10*s1_2
        x17 = c1_2*l1
        x18 = pi9*x17
        x23 = pi11 + pi15
        x24 = pi7 + pi8*x14 - 2.0*x15 + 2.0*x18 + x23
        x26 = -x1 + x7
        x28 = -x15 + x18 + x23
        x29 = pi15
        x30 = x29
        out[0, 0] = pi3 + pi4*x0 + pi8*x0 - 2.0*x1 + 2.0*x11 + x24 - 2.0*x3 + 2.0*x5 + 2.0*x7
        out[0, 1] = x11 + x24 + x26 - x3 + x5
        out[0, 2] = x26 + x28
        out[0, 3] = x30
        out[1, 1] = x24
        out[1, 2] = x28
        out[1, 3] = x30
        out[2, 2] = x23
        out[2, 3] = x29
        out[3, 3] = pi15
    out[1, 0] = out[0, 1]
    out[2, 0] = out[0, 2]
    out[3, 0] = out[0, 3]
    out[2, 1] = out[1, 2]
    out[3, 1] = out[1, 3]
    out[3, 2] = out[2, 3]


@inline_kernel
def bias(lengths, gravity, pi, q, qd, out):
    """Fill ``out`` (4,) with ``C(q, qd) qd + G(q)`` of ``pi`` (no friction)."""
    l0 = lengths[0]
    l1 = lengths[1]
    l2 = lengths[2]
    g = gravity
    pi1 = pi[1]
    pi2 = pi[2]
    pi4 = pi[4]
    pi5 = pi[5]
    pi6 = pi[6]
    pi8 = pi[8]
    pi9 = pi[9]
    pi10 = pi[10]
    pi12 = pi[12]
    pi13 = pi[13]
    pi14 = pi[14]
    qd0 = qd[0]
    qd1 = qd[1]
    qd2 = qd[2]
    qd3 = qd[3]
    phi = 0.0
    phi += q[0]
    c0 = math.cos(phi)
    s0 = math.sin(phi)
    phi += q[1]
    c1 = math.cos(phi)
    s1 = math.sin(phi)
    phi += q[2]
    c2 = math.cos(phi)
    s2 = math.sin(phi)
    phi += q[3]
    c3 = math.cos(phi)
    s3 = math.sin(phi)
    c0_1 = c0*c1 + s0*s1
    s0_1 = s1*c0 - c1*s0
    c0_2 = c0*c2 + s0*s2
    s0_2 = s2*c0 - c2*s0
    c0_3 = c0*c3 + s0*s3
    s0_3 = s3*c0 - c3*s0
    c1_2 = c1*c2 + s1*s2
    s1_2 = s2*c1 - c2*s1
    c1_3 = c1*c3 + s1*s3
    s1_3 = s3*c1 - c3*s1
    c2_3 = c2*c3 + s2*s3
    s2_3 = s3*c2 - c3*s2
    x0 = (qd1*qd1)
    x1 = l0*x0
    x2 = c0_1*pi6
    x3 = c0_2*pi10
    x4 = (qd2*qd2)
    x5 = l0*x4
    x6 = c0_3*pi14
    x7 = (qd3*qd3)
    x8 = l0*x7
    x9 = pi13*s0_3
    x10 = pi5*s0_1
    x11 = pi9*s0_2
    x12 = l1*s0_1
    x13 = x1*x12
    x14 = l2*pi12
    x15 = s0_2*x14
    x16 = 2.0*l0
    x17 = qd0*x16
    x18 = qd1*x17
    x19 = qd2*x3
    x20 = qd1*x16
    x21 = x17*x6
    x22 = x20*x6
    x23 = qd2*qd3
    x24 = x16*x23
    x25 = x17*x9
    x26 = x20*x9
    x27 = qd2*x11
    x28 = x12*x18
    x29 = qd2*x15
    x30 = g*pi10*s2
    x31 = g*pi14*s3
    x32 = l1*x4
    x33 = c1_2*pi10
    x34 = c1_3*pi14
    x35 = l1*x7
    x36 = l2*x7
    x37 = c2_3*pi14
    x38 = x36*x37
    x39 = pi13*s1_3
    x40 = pi9*s1_2
    x41 = pi13*s2_3
    x42 = x36*x41
    x43 = s1_2*x14
    x44 = 2.0*qd0
    x45 = l1*x33
    x46 = qd2*x45
    x47 = 2.0*qd1
    x48 = l1*x34
    x49 = x44*x48
    x50 = x47*x48
    x51 = 2.0*x23
    x52 = l2*x37
    x53 = qd3*x52
    x54 = x44*x53
    x55 = x47*x53
    x56 = x51*x52
    x57 = l1*x39
    x58 = x44*x57
    x59 = x47*x57
    x60 = l1*x40
    x61 = qd2*x60
    x62 = l2*x41
    x63 = qd3*x62
    x64 = x44*x63
    x65 = x47*x63
    x66 = x51*x62
    x67 = l1*x43
    x68 = qd2*x67
    x69 = (-c1*g*l1*pi12 - c1*g*l1*pi8 - c1*g*pi5 - c2*g*l2*pi12 - c2*g*pi9 - c3*g*pi13 + g*pi6*s1
        + qd2*x49 + qd2*x50 + qd2*x58 + qd2*x59 + qd3*x49 + qd3*x50 + qd3*x58 + qd3*x59 + x30 + x31
        + x32*x33 + x32*x34 + x32*x39 + x32*x40 + x32*x43 + x34*x35 + x35*x39 + x38 + x42 + x44*x46
        + x44*x61 + x44*x68 + x46*x47 + x47*x61 + x47*x68 + x48*x51 + x51*x57 + x54 + x55 + x56 +
        x64 + x65 + x66)
    x70 = (qd0*qd0)
    x71 = c2*g
    x72 = l0*x70
    x73 = qd1*x44
    x74 = (c3*g*pi13 + qd1*x49 + qd1*x58 + x0*x48 + x0*x57 - x31 + x48*x70 + x57*x70 + x6*x72 +
        x72*x9)
    x75 = qd2*x52
    x76 = qd2*x62
    out[0] = (c0*g*l0*pi12 + c0*g*l0*pi4 + c0*g*l0*pi8 + c0*g*pi1 - g*pi2*s0 - pi12*x13 - pi12*x28
        - pi8*x13 - pi8*x28 - qd2*x21 - qd2*x22 - qd2*x25 - qd2*x26 - qd3*x21 - qd3*x22 - qd3*x25 -
        qd3*x26 - x1*x10 - x1*x11 - x1*x15 - x1*x2 - x1*x3 - x1*x6 - x1*x9 - x10*x18 - x11*x18 -
        x11*x5 - x15*x18 - x15*x5 - x17*x19 - x17*x27 - x17*x29 - x18*x2 - x18*x3 - x18*x6 - x18*x9
        - x19*x20 - x20*x27 - x20*x29 - x24*x6 - x24*x9 - x3*x5 - x5*x6 - x5*x9 - x6*x8 - x69 -
        x8*x9)
    out[1] = (c0_1*l0*pi6*x70 + c0_2*l0*pi10*x70 + c0_3*l0*pi14*x70 + l0*l1*pi12*s0_1*x70 +
        l0*l1*pi8*s0_1*x70 + l0*l2*pi12*s0_2*x70 + l0*pi13*s0_3*x70 + l0*pi5*s0_1*x70 +
        l0*pi9*s0_2*x70 - x69)
    out[2] = (pi9*x71 + x0*x45 + x0*x60 + x0*x67 + x11*x72 + x14*x71 + x15*x72 + x3*x72 - x30 - x38
        - x42 + x45*x70 + x45*x73 - x54 - x55 - x56 + x60*x70 + x60*x73 - x64 - x65 - x66 + x67*x70
        + x67*x73 + x74)
    out[3] = (x0*x52 + x0*x62 + x4*x52 + x4*x62 + x44*x75 + x44*x76 + x47*x75 + x47*x76 + x52*x70 +
        x52*x73 + x62*x70 + x62*x73 + x74)


@inline_kernel
def regressor_rigid(lengths, gravity, q, qd, qd_r, qdd, out):
    """Columns 0 .. 15 of the regressor ``Y(q, qd, qd_r, qdd)``, into ``out`` (4, 24)."""
    l0 = lengths[0]
    l1 = lengths[1]
    l2 = lengths[2]
    g = gravity
    qd0 = qd[0]
    qd1 = qd[1]
    qd2 = qd[2]
    qd3 = qd[3]
    qdr0 = qd_r[0]
    qdr1 = qd_r[1]
    qdr2 = qd_r[2]
    qdr3 = qd_r[3]
    qdd0 = qdd[0]
    qdd1 = qdd[1]
    qdd2 = qdd[2]
    qdd3 = qdd[3]
    phi = 0.0
    phi += q[0]
    c0 = math.cos(phi)
    s0 = math.sin(phi)
    phi += q[1]
    c1 = math.cos(phi)
    s1 = math.sin(phi)
    phi += q[2]
    c2 = math.cos(phi)
    s2 = math.sin(phi)
    phi += q[3]
    c3 = math.cos(phi)
    s3 = math.sin(phi)
    c0_1 = c0*c1 + s0*s1
    s0_1 = s1*c0 - c1*s0
    c0_2 = c0*c2 + s0*s2
    s0_2 = s2*c0 - c2*s0
    c0_3 = c0*c3 + s0*s3
    s0_3 = s3*c0 - c3*s0
    c1_2 = c1*c2 + s1*s2
    s1_2 = s2*c1 - c2*s1
    c1_3 = c1*c3 + s1*s3
    s1_3 = s3*c1 - c3*s1
    c2_3 = c2*c3 + s2*s3
    s2_3 = s3*c2 - c3*s2
    x0 = c0*g
    x1 = l0*qdd0
    x2 = c1*g
    x3 = l0*qdd1
    x4 = c0_1*x1
    x5 = 2.0*x4
    x6 = l0*s0_1
    x7 = qd0*qdr1
    x8 = x6*x7
    x9 = qd1*x6
    x10 = qdr0*x9
    x11 = qdr1*x9
    x12 = g*s1
    x13 = s0_1*x1
    x14 = c0_1*l0
    x15 = qd1*x14
    x16 = qdd0 + qdd1
    x17 = l1*qdd1
    x18 = (l1*l1)
    x19 = l1*x2 + qdd0*x18 + qdd1*x18
    x20 = (l0*l0)*qdd0 + l0*x0 - l1*x10 - l1*x11 + l1*x5 - l1*x8 + x14*x17 + x19
    x21 = l0*s0_2
    x22 = x21*x7
    x23 = qdr2*x21
    x24 = qd0*x23
    x25 = qd1*x21
    x26 = qdr0*x25
    x27 = qdr1*x25
    x28 = qd1*x23
    x29 = qd2*x21
    x30 = qdr0*x29
    x31 = qdr1*x29
    x32 = qd2*x23
    x33 = l1*s1_2
    x34 = qd0*qdr2
    x35 = x33*x34
    x36 = qdr2*x33
    x37 = qd1*x36
    x38 = qd2*x33
    x39 = qdr0*x38
    x40 = qdr1*x38
    x41 = qd2*x36
    x42 = l0*qdd2
    x43 = s0_2*x1
    x44 = c0_2*l0
    x45 = qd1*x44
    x46 = qd2*x44
    x47 = g*s2
    x48 = l1*qdd2
    x49 = l1*qdd0
    x50 = s1_2*x49
    x51 = s1_2*x17
    x52 = c1_2*l1
    x53 = qdr2*x52
    x54 = qd2*x52
    x55 = qd1*x53 + qd2*x53 + qdr0*x54 + qdr1*x54 + s1_2*x48 + x34*x52 + x47 + 2.0*x50 + 2.0*x51
    x56 = qdd2 + x16
    x57 = l2*qdd1
    x58 = l2*qdd2
    x59 = c0_2*x1
    x60 = (l2*l2)
    x61 = c2*g
    x62 = c1_2*x49
    x63 = 2.0*x62
    x64 = c1_2*x17
    x65 = 2.0*x64
    x66 = (-l2*x35 - l2*x37 - l2*x39 - l2*x40 - l2*x41 + l2*x61 + l2*x63 + l2*x65 + qdd0*x60 +
        qdd1*x60 + qdd2*x60 + x52*x58)
    x67 = l0*s0_3
    x68 = qdr3*x67
    x69 = qd1*x67
    x70 = qd2*x67
    x71 = qd3*x67
    x72 = l1*s1_3
    x73 = qdr3*x72
    x74 = qdr2*x72
    x75 = qd2*x72
    x76 = qd3*x72
    x77 = l2*s2_3
    x78 = qd0*qdr3
    x79 = x77*x78
    x80 = qdr3*x77
    x81 = qd1*x80
    x82 = qd2*x80
    x83 = qd3*x77
    x84 = qdr0*x83
    x85 = qdr1*x83
    x86 = qdr2*x83
    x87 = qd3*x80
    x88 = (-2.0*c1_3*l1*qdd0 - 2.0*c1_3*l1*qdd1 - c1_3*l1*qdd2 - c1_3*l1*qdd3 - 2.0*c2_3*l2*qdd0 -
        2.0*c2_3*l2*qdd1 - 2.0*c2_3*l2*qdd2 - c2_3*l2*qdd3 - c3*g + qd0*x73 + qd1*x73 + qd1*x74 +
        qd2*x73 + qd2*x74 + qd3*x73 + qd3*x74 + qdr0*x75 + qdr0*x76 + qdr1*x75 + qdr1*x76 + x34*x72
        + x79 + x81 + x82 + x84 + x85 + x86 + x87)
    x89 = s0_3*x1
    x90 = c0_3*l0
    x91 = qd1*x90
    x92 = qd2*x90
    x93 = qd3*x90
    x94 = g*s3
    x95 = l2*qdd3
    x96 = l2*qdd0
    x97 = s2_3*x96
    x98 = s2_3*x57
    x99 = s2_3*x58
    x100 = c2_3*l2
    x101 = qdr3*x100
    x102 = qd3*x100
    x103 = (qd1*x101 + qd2*x101 + qd3*x101 + qdr0*x102 + qdr1*x102 + qdr2*x102 + s2_3*x95 +
        x100*x78 + x94 + 2.0*x97 + 2.0*x98 + 2.0*x99)
    x104 = s1_3*x49
    x105 = s1_3*x17
    x106 = c1_3*l1
    x107 = qd1*x106
    x108 = qd2*x106
    x109 = qd3*x106
    x110 = (l1*qdd3*s1_3 + qdr0*x108 + qdr0*x109 + qdr1*x108 + qdr1*x109 + qdr2*x107 + qdr2*x108 +
        qdr2*x109 + qdr3*x107 + qdr3*x108 + qdr3*x109 + s1_3*x48 + 2.0*x104 + 2.0*x105 + x106*x34 +
        x106*x78)
    x111 = qdd3 + x56
    x112 = qd0*qdr0
    x113 = x112*x6
    x114 = x113 + x2 + x4
    x115 = x112*x21
    x116 = x115 + x59 + x61
    x117 = -c0_3*l0*qd0*qdr0 + x103 + x89
    x118 = qd1*x33
    x119 = qdr0*x118 + qdr1*x118 + x112*x33 + x116 + x33*x7 + x62 + x64
    x120 = qd1*x52
    x121 = c2_3*x96
    x122 = c2_3*x57
    x123 = c2_3*x58
    x124 = qd1*x72
    x125 = (c0_3*x1 + c1_3*x17 + c1_3*x49 + c3*g + qdr0*x124 + qdr1*x124 + x112*x67 + x112*x72 +
        x7*x72)
    x126 = qd1*x77
    x127 = qd2*x77
    x128 = qd1*x100
    x129 = qd2*x100
    out[0, 0] = 0.0
    out[0, 1] = x0
    out[0, 2] = -g*s0
    out[0, 3] = qdd0
    out[0, 4] = l0*(x0 + x1)
    out[0, 5] = c0_1*x3 - x10 - x11 + x2 + x5 - x8
    out[0, 6] = -qdr0*x15 - qdr1*x15 - s0_1*x3 - x12 - 2.0*x13 - x14*x7
    out[0, 7] = x16
    out[0, 8] = x20
    out[0, 9] = (2.0*c0_2*l0*qdd0 + c0_2*l0*qdd1 + c0_2*l0*qdd2 + 2.0*c1_2*l1*qdd0 +
        2.0*c1_2*l1*qdd1 + c1_2*l1*qdd2 + c2*g - x22 - x24 - x26 - x27 - x28 - x30 - x31 - x32 -
        x35 - x37 - x39 - x40 - x41)
    out[0, 10] = (-qdr0*x45 - qdr0*x46 - qdr1*x45 - qdr1*x46 - qdr2*x45 - qdr2*x46 - s0_2*x3 -
        s0_2*x42 - x34*x44 - 2.0*x43 - x44*x7 - x55)
    out[0, 11] = x56
    out[0, 12] = (-l2*x22 - l2*x24 - l2*x26 - l2*x27 - l2*x28 - l2*x30 - l2*x31 - l2*x32 +
        2.0*l2*x59 + x20 + x44*x57 + x44*x58 + x66)
    out[0, 13] = (2.0*c0_3*l0*qdd0 + c0_3*l0*qdd1 + c0_3*l0*qdd2 + c0_3*l0*qdd3 - qd0*x68 - qd1*x68
        - qd2*x68 - qd3*x68 - qdr0*x69 - qdr0*x70 - qdr0*x71 - qdr1*x69 - qdr1*x70 - qdr1*x71 -
        qdr2*x69 - qdr2*x70 - qdr2*x71 - x34*x67 - x67*x7 - x88)
    out[0, 14] = (-l0*qdd3*s0_3 - qdr0*x91 - qdr0*x92 - qdr0*x93 - qdr1*x91 - qdr1*x92 - qdr1*x93 -
        qdr2*x91 - qdr2*x92 - qdr2*x93 - qdr3*x91 - qdr3*x92 - qdr3*x93 - s0_3*x3 - s0_3*x42 - x103
        - x110 - x34*x90 - x7*x90 - x78*x90 - 2.0*x89)
    out[0, 15] = x111
    out[1, 0] = 0.0
    out[1, 1] = 0.0
    out[1, 2] = 0.0
    out[1, 3] = 0.0
    out[1, 4] = 0.0
    out[1, 5] = x114
    out[1, 6] = c0_1*l0*qd0*qdr0 - x12 - x13
    out[1, 7] = x16
    out[1, 8] = l1*(x114 + x17 + x49)
    out[1, 9] = c1_2*x48 + x116 - x35 - x37 - x39 - x40 - x41 + x63 + x65
    out[1, 10] = c0_2*l0*qd0*qdr0 - x43 - x55
    out[1, 11] = x56
    out[1, 12] = l1*x113 + l1*x4 + l2*x115 + l2*x59 + x19 + x66
    out[1, 13] = c0_3*l0*qdd0 + l0*qd0*qdr0*s0_3 - x88
    out[1, 14] = -x110 - x117
    out[1, 15] = x111
    out[2, 0] = 0.0
    out[2, 1] = 0.0
    out[2, 2] = 0.0
    out[2, 3] = 0.0
    out[2, 4] = 0.0
    out[2, 5] = 0.0
    out[2, 6] = 0.0
    out[2, 7] = 0.0
    out[2, 8] = 0.0
    out[2, 9] = x119
    out[2, 10] = qdr0*x120 + qdr1*x120 + x112*x44 + x112*x52 - x43 - x47 - x50 - x51 + x52*x7
    out[2, 11] = x56
    out[2, 12] = l2*(x119 + x57 + x58 + x96)
    out[2, 13] = (c2_3*x95 + 2.0*x121 + 2.0*x122 + 2.0*x123 + x125 - x79 - x81 - x82 - x84 - x85 -
        x86 - x87)
    out[2, 14] = (c1_3*l1*qd0*qdr0 + c1_3*l1*qd0*qdr1 + c1_3*l1*qd1*qdr0 + c1_3*l1*qd1*qdr1 - x104
        - x105 - x117)
    out[2, 15] = x111
    out[3, 0] = 0.0
    out[3, 1] = 0.0
    out[3, 2] = 0.0
    out[3, 3] = 0.0
    out[3, 4] = 0.0
    out[3, 5] = 0.0
    out[3, 6] = 0.0
    out[3, 7] = 0.0
    out[3, 8] = 0.0
    out[3, 9] = 0.0
    out[3, 10] = 0.0
    out[3, 11] = 0.0
    out[3, 12] = 0.0
    out[3, 13] = (qdr0*x126 + qdr0*x127 + qdr1*x126 + qdr1*x127 + qdr2*x126 + qdr2*x127 + x112*x77
        + x121 + x122 + x123 + x125 + x34*x77 + x7*x77)
    out[3, 14] = (qdr0*x107 + qdr0*x128 + qdr0*x129 + qdr1*x107 + qdr1*x128 + qdr1*x129 + qdr2*x128
        + qdr2*x129 + x100*x112 + x100*x34 + x100*x7 - x104 - x105 + x106*x112 + x106*x7 + x112*x90
        - x89 - x94 - x97 - x98 - x99)
    out[3, 15] = x111


@inline_kernel
def regressor_ws(lengths, gravity, mode, eps, q, qd, qd_r, qdd, ws, out):
    """Fill ``out`` (4, 24) with ``Y(q, qd, qd_r, qdd)`` (``ws`` unused)."""
    regressor_rigid(lengths, gravity, q, qd, qd_r, qdd, out)
    for i in range(4):
        for j in range(16, 24):
            out[i, j] = 0.0
        out[i, 16 + i] = qd[i]
        out[i, 16 + 4 + i] = coulomb(qd[i], mode, eps)


@inline_kernel
def forward_dynamics_terms(lengths, gravity, mode, eps, pi, q, qd):
    """M(q)'s upper triangle and ``h = V + G + F`` at (q, qd): ``m0_0, ..., h3``.

    Straight-line code on scalars, no workspace round-trips: each link angle's cos and
    sin once (the last link's only if it has a first moment), M(q) in closed form, the
    bias torques by Newton-Euler unrolled (``planar.inverse_dynamics_ws``'s roundings).
    A last link without mass or first moment (a rotor: the paper's arm) takes a branch
    without the terms they multiply: the same sums less exact zeros, so the same numbers
    for finite inputs, and that link's angle is not needed.
    """
    g = gravity
    pi12 = pi[12]
    pi13 = pi[13]
    pi14 = pi[14]
    qd0 = qd[0]
    qd1 = qd[1]
    qd2 = qd[2]
    qd3 = qd[3]
    fv0 = pi[16]*qd0
    fc0 = pi[20]*coulomb(qd0, mode, eps)
    fv1 = pi[17]*qd1
    fc1 = pi[21]*coulomb(qd1, mode, eps)
    fv2 = pi[18]*qd2
    fc2 = pi[22]*coulomb(qd2, mode, eps)
    fv3 = pi[19]*qd3
    fc3 = pi[23]*coulomb(qd3, mode, eps)
    if pi12 != 0.0 or pi13 != 0.0 or pi14 != 0.0:
        phi = 0.0
        phi += q[0]
        c0 = math.cos(phi)
        s0 = math.sin(phi)
        phi += q[1]
        c1 = math.cos(phi)
        s1 = math.sin(phi)
        phi += q[2]
        c2 = math.cos(phi)
        s2 = math.sin(phi)
        phi += q[3]
        if pi13 != 0.0 or pi14 != 0.0:
            c3 = math.cos(phi)
            s3 = math.sin(phi)
        else:  # no first moment: its angle multiplies only zeros
            c3 = 0.0
            s3 = 0.0
        c0_1 = c0*c1 + s0*s1
        s0_1 = s1*c0 - c1*s0
        c0_2 = c0*c2 + s0*s2
        s0_2 = s2*c0 - c2*s0
        c0_3 = c0*c3 + s0*s3
        s0_3 = s3*c0 - c3*s0
        c1_2 = c1*c2 + s1*s2
        s1_2 = s2*c1 - c2*s1
        c1_3 = c1*c3 + s1*s3
        s1_3 = s3*c1 - c3*s1
        c2_3 = c2*c3 + s2*s3
        s2_3 = s3*c2 - c3*s2
        l0 = lengths[0]
        l1 = lengths[1]
        l2 = lengths[2]
        pi1 = pi[1]
        pi2 = pi[2]
        pi3 = pi[3]
        pi4 = pi[4]
        pi5 = pi[5]
        pi6 = pi[6]
        pi7 = pi[7]
        pi8 = pi[8]
        pi9 = pi[9]
        pi10 = pi[10]
        pi11 = pi[11]
        pi15 = pi[15]
        x0 = (l0*l0)
        x1 = l0*pi10*s0_2
        x2 = l0*pi14*s0_3
        x3 = l0*pi6*s0_1
        x4 = c0_1*l0
        x5 = pi5*x4
        x6 = c0_2*l0
        x7 = pi9*x6
        x8 = c0_3*l0*pi13
        x9 = l1*x4
        x10 = pi12*x9
        x11 = pi8*x9
        x12 = l2*pi12
        x13 = x12*x6
        x14 = (l1*l1)
        x15 = l1*pi10*s1_2
        x16 = l1*pi14*s1_3
        x17 = c1_2*l1
        x18 = pi9*x17
        x19 = c1_3*l1*pi13
        x20 = x12*x17
        x21 = c2_3*l2*pi13
        x22 = l2*pi14*s2_3
        x23 = (l2*l2)*pi12 + pi11 + pi15 + 2.0*x21 - 2.0*x22
        x24 = pi12*x14 + pi7 + pi8*x14 - 2.0*x15 - 2.0*x16 + 2.0*x18 + 2.0*x19 + 2.0*x20 + x23
        x25 = -x2 + x8
        x26 = -x1 + x13 + x25 + x7
        x27 = -x16 + x19
        x28 = -x15 + x18 + x20 + x23 + x27
        x29 = pi15 + x21 - x22
        x30 = x27 + x29
        m0_0 = (pi12*x0 + pi3 + pi4*x0 + pi8*x0 - 2.0*x1 + 2.0*x10 + 2.0*x11 + 2.0*x13 - 2.0*x2 +
            x24 - 2.0*x3 + 2.0*x5 + 2.0*x7 + 2.0*x8)
        m0_1 = x10 + x11 + x24 + x26 - x3 + x5
        m0_2 = x26 + x28
        m0_3 = x25 + x30
        m1_1 = x24
        m1_2 = x28
        m1_3 = x30
        m2_2 = x23
        m2_3 = x29
        m3_3 = pi15
        w0 = qd0
        v0 = w0*w0
        rx0 = pi1*c0 - pi2*s0
        nn0 = rx0*g
        ax1 = -(l0*(v0*c0))
        ay1 = g - l0*(v0*s0)
        w1 = w0 + qd1
        v1 = w1*w1
        rx1 = pi5*c1 - pi6*s1
        ry1 = pi5*s1 + pi6*c1
        fx1 = pi4*ax1 - v1*rx1
        fy1 = pi4*ay1 - v1*ry1
        nn1 = rx1*ay1 - ry1*ax1
        ax2 = ax1 - l1*(v1*c1)
        ay2 = ay1 - l1*(v1*s1)
        w2 = w1 + qd2
        v2 = w2*w2
        rx2 = pi9*c2 - pi10*s2
        ry2 = pi9*s2 + pi10*c2
        fx2 = pi8*ax2 - v2*rx2
        fy2 = pi8*ay2 - v2*ry2
        nn2 = rx2*ay2 - ry2*ax2
        ax3 = ax2 - l2*(v2*c2)
        ay3 = ay2 - l2*(v2*s2)
        w3 = w2 + qd3
        v3 = w3*w3
        rx3 = pi13*c3 - pi14*s3
        ry3 = pi13*s3 + pi14*c3
        fx3 = pi12*ax3 - v3*rx3
        fy3 = pi12*ay3 - v3*ry3
        nn3 = rx3*ay3 - ry3*ax3
        b3 = nn3
        gx3 = fx3
        gy3 = fy3
        b2 = nn2 + b3 + l2*(c2*gy3 - s2*gx3)
        gx2 = gx3 + fx2
        gy2 = gy3 + fy2
        b1 = nn1 + b2 + l1*(c1*gy2 - s1*gx2)
        gx1 = gx2 + fx1
        gy1 = gy2 + fy1
        b0 = nn0 + b1 + l0*(c0*gy1 - s0*gx1)
        h0 = b0 + fv0 + fc0
        h1 = b1 + fv1 + fc1
        h2 = b2 + fv2 + fc2
        h3 = b3 + fv3 + fc3
    else:  # the last link a rotor: the terms of its mass and moment are zeros
        phi = 0.0
        phi += q[0]
        c0 = math.cos(phi)
        s0 = math.sin(phi)
        phi += q[1]
        c1 = math.cos(phi)
        s1 = math.sin(phi)
        phi += q[2]
        c2 = math.cos(phi)
        s2 = math.sin(phi)
        c0_1 = c0*c1 + s0*s1
        s0_1 = s1*c0 - c1*s0
        c0_2 = c0*c2 + s0*s2
        s0_2 = s2*c0 - c2*s0
        c1_2 = c1*c2 + s1*s2
        s1_2 = s2*c1 - c2*s1
        l0 = lengths[0]
        l1 = lengths[1]
        l2 = lengths[2]
        pi1 = pi[1]
        pi2 = pi[2]
        pi3 = pi[3]
        pi4 = pi[4]
        pi5 = pi[5]
        pi6 = pi[6]
        pi7 = pi[7]
        pi8 = pi[8]
        pi9 = pi[9]
        pi10 = pi[10]
        pi11 = pi[11]
        pi15 = pi[15]
        x0 = (l0*l0)
        x1 = l0*pi10*s0_2
        x3 = l0*pi6*s0_1
        x4 = c0_1*l0
        x5 = pi5*x4
        x6 = c0_2*l0
        x7 = pi9*x6
        x9 = l1*x4
        x11 = pi8*x9
        x14 = (l1*l1)
        x15 = l1*pi10*s1_2
        x17 = c1_2*l1
        x18 = pi9*x17
        x23 = pi11 + pi15
        x24 = pi7 + pi8*x14 - 2.0*x15 + 2.0*x18 + x23
        x26 = -x1 + x7
        x28 = -x15 + x18 + x23
        x29 = pi15
        x30 = x29
        m0_0 = pi3 + pi4*x0 + pi8*x0 - 2.0*x1 + 2.0*x11 + x24 - 2.0*x3 + 2.0*x5 + 2.0*x7
        m0_1 = x11 + x24 + x26 - x3 + x5
        m0_2 = x26 + x28
        m0_3 = x30
        m1_1 = x24
        m1_2 = x28
        m1_3 = x30
        m2_2 = x23
        m2_3 = x29
        m3_3 = pi15
        w0 = qd0
        v0 = w0*w0
        rx0 = pi1*c0 - pi2*s0
        nn0 = rx0*g
        ax1 = -(l0*(v0*c0))
        ay1 = g - l0*(v0*s0)
        w1 = w0 + qd1
        v1 = w1*w1
        rx1 = pi5*c1 - pi6*s1
        ry1 = pi5*s1 + pi6*c1
        fx1 = pi4*ax1 - v1*rx1
        fy1 = pi4*ay1 - v1*ry1
        nn1 = rx1*ay1 - ry1*ax1
        ax2 = ax1 - l1*(v1*c1)
        ay2 = ay1 - l1*(v1*s1)
        w2 = w1 + qd2
        v2 = w2*w2
        rx2 = pi9*c2 - pi10*s2
        ry2 = pi9*s2 + pi10*c2
        fx2 = pi8*ax2 - v2*rx2
        fy2 = pi8*ay2 - v2*ry2
        nn2 = rx2*ay2 - ry2*ax2
        b3 = 0.0
        b2 = nn2
        gx2 = fx2
        gy2 = fy2
        b1 = nn1 + b2 + l1*(c1*gy2 - s1*gx2)
        gx1 = gx2 + fx1
        gy1 = gy2 + fy1
        b0 = nn0 + b1 + l0*(c0*gy1 - s0*gx1)
        h0 = b0 + fv0 + fc0
        h1 = b1 + fv1 + fc1
        h2 = b2 + fv2 + fc2
        h3 = b3 + fv3 + fc3
    return (m0_0, m0_1, m0_2, m0_3, m1_1, m1_2, m1_3, m2_2, m2_3, m3_3, h0, h1, h2, h3)


@inline_kernel
def forward_dynamics_solve(terms, tau, out):
    """Fill ``out`` (4,) with ``M^-1 (tau - h)`` from ``forward_dynamics_terms``.

    By LDL^T without square roots; an M whose last column is one number I (a rotor last
    link: the paper's arm) by the reduced system of the other joints, (A - I 1 1^T) x =
    r - r_last, and x_last = r_last / I - sum(x), its Schur complement. M not positive
    definite (NaN included) gives NaN, as the generic kernel's Cholesky does.
    """
    (m0_0, m0_1, m0_2, m0_3, m1_1, m1_2, m1_3, m2_2, m2_3, m3_3, h0, h1, h2, h3) = terms
    r0 = tau[0] - h0
    r1 = tau[1] - h1
    r2 = tau[2] - h2
    r3 = tau[3] - h3
    # the last link a rotor: reduce to the first 3 joints
    if m0_3 == m3_3 and m1_3 == m3_3 and m2_3 == m3_3:
        if not m3_3 > 0.0:
            out[:] = math.nan
            return
        b0_0 = m0_0 - m3_3
        b0_1 = m0_1 - m3_3
        b0_2 = m0_2 - m3_3
        b1_1 = m1_1 - m3_3
        b1_2 = m1_2 - m3_3
        b2_2 = m2_2 - m3_3
        s0 = r0 - r3
        s1 = r1 - r3
        s2 = r2 - r3
        a0_0 = b1_1*b2_2 - b1_2*b1_2
        a0_1 = b0_2*b1_2 - b0_1*b2_2
        a0_2 = b0_1*b1_2 - b0_2*b1_1
        a1_1 = b0_0*b2_2 - b0_2*b0_2
        a1_2 = b0_1*b0_2 - b0_0*b1_2
        a2_2 = b0_0*b1_1 - b0_1*b0_1
        det = b0_0*a0_0 + b0_1*a0_1 + b0_2*a0_2
        if not (b0_0 > 0.0 and a2_2 > 0.0 and det > 0.0):
            out[:] = math.nan
            return
        inv = 1.0/det
        x0 = (a0_0*s0 + a0_1*s1 + a0_2*s2)*inv
        x1 = (a0_1*s0 + a1_1*s1 + a1_2*s2)*inv
        x2 = (a0_2*s0 + a1_2*s1 + a2_2*s2)*inv
        out[0] = x0
        out[1] = x1
        out[2] = x2
        out[3] = r3/m3_3 - x0 - x1 - x2
        return
    d0 = m0_0
    if not d0 > 0.0:
        out[:] = math.nan
        return
    u0 = 1.0/d0
    e1_0 = m0_1
    L1_0 = e1_0*u0
    e2_0 = m0_2
    L2_0 = e2_0*u0
    e3_0 = m0_3
    L3_0 = e3_0*u0
    d1 = m1_1 - L1_0*e1_0
    if not d1 > 0.0:
        out[:] = math.nan
        return
    u1 = 1.0/d1
    e2_1 = m1_2 - L2_0*e1_0
    L2_1 = e2_1*u1
    e3_1 = m1_3 - L3_0*e1_0
    L3_1 = e3_1*u1
    d2 = m2_2 - L2_0*e2_0 - L2_1*e2_1
    if not d2 > 0.0:
        out[:] = math.nan
        return
    u2 = 1.0/d2
    e3_2 = m2_3 - L3_0*e2_0 - L3_1*e2_1
    L3_2 = e3_2*u2
    d3 = m3_3 - L3_0*e3_0 - L3_1*e3_1 - L3_2*e3_2
    if not d3 > 0.0:
        out[:] = math.nan
        return
    u3 = 1.0/d3
    y0 = r0
    y1 = r1 - L1_0*y0
    y2 = r2 - L2_0*y0 - L2_1*y1
    y3 = r3 - L3_0*y0 - L3_1*y1 - L3_2*y2
    z3 = y3*u3
    z2 = y2*u2 - L3_2*z3
    z1 = y1*u1 - L2_1*z2 - L3_1*z3
    z0 = y0*u0 - L1_0*z1 - L2_0*z2 - L3_0*z3
    out[0] = z0
    out[1] = z1
    out[2] = z2
    out[3] = z3


@inline_kernel
def forward_dynamics_ws(lengths, gravity, mode, eps, pi, q, qd, tau, ws, out):
    """Fill ``out`` (4,) with ``M^-1 (tau - V - G - F)`` (``ws`` unused)."""
    forward_dynamics_solve(forward_dynamics_terms(lengths, gravity, mode, eps, pi, q, qd), tau,
                           out)


@inline_kernel
def forward_dynamics_keep_ws(lengths, gravity, mode, eps, pi, q, qd, tau, ws, out, keep):
    """:func:`forward_dynamics_ws`, keeping its terms and (q, qd) in ``keep`` (7, 4).

    Rows 0-1 the state, row 2 a flag (1.0: kept), rows 3 on the terms.
    """
    terms = forward_dynamics_terms(lengths, gravity, mode, eps, pi, q, qd)
    for i in range(4):
        keep[0, i] = q[i]
        keep[1, i] = qd[i]
    keep[2, 0] = 1.0
    keep[3, 0] = terms[0]
    keep[3, 1] = terms[1]
    keep[3, 2] = terms[2]
    keep[3, 3] = terms[3]
    keep[4, 0] = terms[4]
    keep[4, 1] = terms[5]
    keep[4, 2] = terms[6]
    keep[4, 3] = terms[7]
    keep[5, 0] = terms[8]
    keep[5, 1] = terms[9]
    keep[5, 2] = terms[10]
    keep[5, 3] = terms[11]
    keep[6, 0] = terms[12]
    keep[6, 1] = terms[13]
    forward_dynamics_solve(terms, tau, out)


@inline_kernel
def forward_dynamics_reuse_ws(lengths, q, qd, tau, out, keep):
    """Fill ``out`` (4,) from the terms in ``keep`` if they are of (q, qd): True if so.

    Those of :func:`forward_dynamics_keep_ws`, bit for bit; else False, ``out``
    untouched (the caller computes them; ``lengths`` unused). The caller keeps them of
    the parameters it runs: it clears the flag when they change.
    """
    if keep[2, 0] != 1.0:
        return False
    for i in range(4):
        if not (same_number(keep[0, i], q[i]) and same_number(keep[1, i], qd[i])):
            return False
    forward_dynamics_solve((
                keep[3, 0], keep[3, 1], keep[3, 2], keep[3, 3], keep[4, 0], keep[4, 1],
                keep[4, 2], keep[4, 3], keep[5, 0], keep[5, 1], keep[5, 2], keep[5, 3],
                keep[6, 0], keep[6, 1]), tau, out)
    return True

