"""Closed-form dynamics of the 5-joint planar arm. GENERATED: do not edit.

Regenerate with ``python tools/generate_planar_closed.py`` (SymPy); the generic kernels of
:mod:`adaptarm.robots.planar` are the reference (``tests/test_planar_closed.py``).
"""

import math

from adaptarm.jit import inline_kernel
from adaptarm.robots.planar import coulomb, same_number


@inline_kernel
def mass_matrix_ws(lengths, pi, q, ws, out):
    """Fill ``out`` (5, 5) with M(q) of ``pi`` (``ws`` unused).

    Each link angle's cos and sin once (those M needs), M's upper triangle in closed
    form, mirrored. A last link without mass or first moment (a rotor: the paper's arm,
    and its estimate) takes a branch without the terms they multiply: the same sums less
    exact zeros, so the same numbers for finite inputs.
    """
    pi16 = pi[16]
    pi17 = pi[17]
    pi18 = pi[18]
    if pi16 != 0.0 or pi17 != 0.0 or pi18 != 0.0:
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
        phi += q[4]
        c4 = math.cos(phi)
        s4 = math.sin(phi)
        c0_1 = c0*c1 + s0*s1
        s0_1 = s1*c0 - c1*s0
        c0_2 = c0*c2 + s0*s2
        s0_2 = s2*c0 - c2*s0
        c0_3 = c0*c3 + s0*s3
        s0_3 = s3*c0 - c3*s0
        c0_4 = c0*c4 + s0*s4
        s0_4 = s4*c0 - c4*s0
        c1_2 = c1*c2 + s1*s2
        s1_2 = s2*c1 - c2*s1
        c1_3 = c1*c3 + s1*s3
        s1_3 = s3*c1 - c3*s1
        c1_4 = c1*c4 + s1*s4
        s1_4 = s4*c1 - c4*s1
        c2_3 = c2*c3 + s2*s3
        s2_3 = s3*c2 - c3*s2
        c2_4 = c2*c4 + s2*s4
        s2_4 = s4*c2 - c4*s2
        c3_4 = c3*c4 + s3*s4
        s3_4 = s4*c3 - c4*s3
        l0 = lengths[0]
        l1 = lengths[1]
        l2 = lengths[2]
        l3 = lengths[3]
        pi3 = pi[3]
        pi4 = pi[4]
        pi5 = pi[5]
        pi6 = pi[6]
        pi7 = pi[7]
        pi8 = pi[8]
        pi9 = pi[9]
        pi10 = pi[10]
        pi11 = pi[11]
        pi12 = pi[12]
        pi13 = pi[13]
        pi14 = pi[14]
        pi15 = pi[15]
        pi19 = pi[19]
        x0 = (l0*l0)
        x1 = l0*pi10*s0_2
        x2 = l0*pi14*s0_3
        x3 = l0*pi18*s0_4
        x4 = l0*pi6*s0_1
        x5 = c0_1*l0
        x6 = pi5*x5
        x7 = c0_2*l0
        x8 = pi9*x7
        x9 = c0_3*l0
        x10 = pi13*x9
        x11 = c0_4*l0*pi17
        x12 = l1*x5
        x13 = pi12*x12
        x14 = pi16*x12
        x15 = pi8*x12
        x16 = l2*x7
        x17 = pi12*x16
        x18 = pi16*x16
        x19 = l3*pi16
        x20 = x19*x9
        x21 = (l1*l1)
        x22 = l1*pi10*s1_2
        x23 = l1*pi14*s1_3
        x24 = l1*pi18*s1_4
        x25 = c1_2*l1
        x26 = pi9*x25
        x27 = c1_3*l1
        x28 = pi13*x27
        x29 = c1_4*l1*pi17
        x30 = l2*x25
        x31 = pi12*x30
        x32 = pi16*x30
        x33 = x19*x27
        x34 = (l2*l2)
        x35 = l2*pi14*s2_3
        x36 = l2*pi18*s2_4
        x37 = c2_3*l2
        x38 = pi13*x37
        x39 = c2_4*l2*pi17
        x40 = x19*x37
        x41 = c3_4*l3*pi17
        x42 = l3*pi18*s3_4
        x43 = (l3*l3)*pi16 + pi15 + pi19 + 2.0*x41 - 2.0*x42
        x44 = pi11 + pi12*x34 + pi16*x34 - 2.0*x35 - 2.0*x36 + 2.0*x38 + 2.0*x39 + 2.0*x40 + x43
        x45 = (pi12*x21 + pi16*x21 + pi7 + pi8*x21 - 2.0*x22 - 2.0*x23 - 2.0*x24 + 2.0*x26 +
            2.0*x28 + 2.0*x29 + 2.0*x31 + 2.0*x32 + 2.0*x33 + x44)
        x46 = x11 - x3
        x47 = x10 - x2 + x20 + x46
        x48 = -x1 + x17 + x18 + x47 + x8
        x49 = -x24 + x29
        x50 = -x23 + x28 + x33 + x49
        x51 = -x22 + x26 + x31 + x32 + x44 + x50
        x52 = -x36 + x39
        x53 = -x35 + x38 + x40 + x43 + x52
        x54 = x50 + x53
        x55 = pi19 + x41 - x42
        x56 = x52 + x55
        x57 = x49 + x56
        out[0, 0] = (pi12*x0 + pi16*x0 + pi3 + pi4*x0 + pi8*x0 - 2.0*x1 + 2.0*x10 + 2.0*x11 +
            2.0*x13 + 2.0*x14 + 2.0*x15 + 2.0*x17 + 2.0*x18 - 2.0*x2 + 2.0*x20 - 2.0*x3 - 2.0*x4 +
            x45 + 2.0*x6 + 2.0*x8)
        out[0, 1] = x13 + x14 + x15 - x4 + x45 + x48 + x6
        out[0, 2] = x48 + x51
        out[0, 3] = x47 + x54
        out[0, 4] = x46 + x57
        out[1, 1] = x45
        out[1, 2] = x51
        out[1, 3] = x54
        out[1, 4] = x57
        out[2, 2] = x44
        out[2, 3] = x53
        out[2, 4] = x56
        out[3, 3] = x43
        out[3, 4] = x55
        out[4, 4] = pi19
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
        l3 = lengths[3]
        pi3 = pi[3]
        pi4 = pi[4]
        pi5 = pi[5]
        pi6 = pi[6]
        pi7 = pi[7]
        pi8 = pi[8]
        pi9 = pi[9]
        pi10 = pi[10]
        pi11 = pi[11]
        pi12 = pi[12]
        pi13 = pi[13]
        pi14 = pi[14]
        pi15 = pi[15]
        pi19 = pi[19]
        x0 = (l0*l0)
        x1 = l0*pi10*s0_2
        x2 = l0*pi14*s0_3
        x4 = l0*pi6*s0_1
        x5 = c0_1*l0
        x6 = pi5*x5
        x7 = c0_2*l0
        x8 = pi9*x7
        x9 = c0_3*l0
        x10 = pi13*x9
        x12 = l1*x5
        x13 = pi12*x12
        x15 = pi8*x12
        x16 = l2*x7
        x17 = pi12*x16
        x21 = (l1*l1)
        x22 = l1*pi10*s1_2
        x23 = l1*pi14*s1_3
        x25 = c1_2*l1
        x26 = pi9*x25
        x27 = c1_3*l1
        x28 = pi13*x27
        x30 = l2*x25
        x31 = pi12*x30
        x34 = (l2*l2)
        x35 = l2*pi14*s2_3
        x37 = c2_3*l2
        x38 = pi13*x37
        x43 = pi15 + pi19
        x44 = pi11 + pi12*x34 - 2.0*x35 + 2.0*x38 + x43
        x45 = pi12*x21 + pi7 + pi8*x21 - 2.0*x22 - 2.0*x23 + 2.0*x26 + 2.0*x28 + 2.0*x31 + x44
        x47 = x10 - x2
        x48 = -x1 + x17 + x47 + x8
        x50 = -x23 + x28
        x51 = -x22 + x26 + x31 + x44 + x50
        x53 = -x35 + x38 + x43
        x54 = x50 + x53
        x55 = pi19
        x56 = x55
        x57 = x56
        out[0, 0] = (pi12*x0 + pi3 + pi4*x0 + pi8*x0 - 2.0*x1 + 2.0*x10 + 2.0*x13 + 2.0*x15 +
            2.0*x17 - 2.0*x2 - 2.0*x4 + x45 + 2.0*x6 + 2.0*x8)
        out[0, 1] = x13 + x15 - x4 + x45 + x48 + x6
        out[0, 2] = x48 + x51
        out[0, 3] = x47 + x54
        out[0, 4] = x57
        out[1, 1] = x45
        out[1, 2] = x51
        out[1, 3] = x54
        out[1, 4] = x57
        out[2, 2] = x44
        out[2, 3] = x53
        out[2, 4] = x56
        out[3, 3] = x43
        out[3, 4] = x55
        out[4, 4] = pi19
    out[1, 0] = out[0, 1]
    out[2, 0] = out[0, 2]
    out[3, 0] = out[0, 3]
    out[4, 0] = out[0, 4]
    out[2, 1] = out[1, 2]
    out[3, 1] = out[1, 3]
    out[4, 1] = out[1, 4]
    out[3, 2] = out[2, 3]
    out[4, 2] = out[2, 4]
    out[4, 3] = out[3, 4]


@inline_kernel
def bias(lengths, gravity, pi, q, qd, out):
    """Fill ``out`` (5,) with ``C(q, qd) qd + G(q)`` of ``pi`` (no friction)."""
    l0 = lengths[0]
    l1 = lengths[1]
    l2 = lengths[2]
    l3 = lengths[3]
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
    pi16 = pi[16]
    pi17 = pi[17]
    pi18 = pi[18]
    qd0 = qd[0]
    qd1 = qd[1]
    qd2 = qd[2]
    qd3 = qd[3]
    qd4 = qd[4]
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
    phi += q[4]
    c4 = math.cos(phi)
    s4 = math.sin(phi)
    c0_1 = c0*c1 + s0*s1
    s0_1 = s1*c0 - c1*s0
    c0_2 = c0*c2 + s0*s2
    s0_2 = s2*c0 - c2*s0
    c0_3 = c0*c3 + s0*s3
    s0_3 = s3*c0 - c3*s0
    c0_4 = c0*c4 + s0*s4
    s0_4 = s4*c0 - c4*s0
    c1_2 = c1*c2 + s1*s2
    s1_2 = s2*c1 - c2*s1
    c1_3 = c1*c3 + s1*s3
    s1_3 = s3*c1 - c3*s1
    c1_4 = c1*c4 + s1*s4
    s1_4 = s4*c1 - c4*s1
    c2_3 = c2*c3 + s2*s3
    s2_3 = s3*c2 - c3*s2
    c2_4 = c2*c4 + s2*s4
    s2_4 = s4*c2 - c4*s2
    c3_4 = c3*c4 + s3*s4
    s3_4 = s4*c3 - c4*s3
    x0 = (qd1*qd1)
    x1 = l0*x0
    x2 = c0_1*pi6
    x3 = c0_2*pi10
    x4 = (qd2*qd2)
    x5 = l0*x4
    x6 = c0_3*pi14
    x7 = (qd3*qd3)
    x8 = l0*x7
    x9 = c0_4*pi18
    x10 = (qd4*qd4)
    x11 = l0*x10
    x12 = pi13*s0_3
    x13 = pi17*s0_4
    x14 = pi5*s0_1
    x15 = pi9*s0_2
    x16 = pi12*x1
    x17 = l1*s0_1
    x18 = x1*x17
    x19 = l2*s0_2
    x20 = x19*x5
    x21 = pi16*x19
    x22 = l3*pi16
    x23 = s0_3*x22
    x24 = 2.0*l0
    x25 = qd0*x24
    x26 = qd1*x25
    x27 = qd2*x3
    x28 = qd1*x24
    x29 = x25*x6
    x30 = x28*x6
    x31 = qd2*x24
    x32 = qd3*x31
    x33 = x25*x9
    x34 = x28*x9
    x35 = qd4*x9
    x36 = qd3*x24
    x37 = x12*x25
    x38 = x12*x28
    x39 = x13*x25
    x40 = x13*x28
    x41 = qd4*x13
    x42 = qd2*x15
    x43 = x17*x26
    x44 = pi12*x19
    x45 = qd2*x44
    x46 = qd2*x21
    x47 = x23*x25
    x48 = x23*x28
    x49 = g*pi14*s3
    x50 = g*pi18*s4
    x51 = l2*x7
    x52 = c2_3*pi14
    x53 = c2_4*pi18
    x54 = l2*x10
    x55 = l3*x10
    x56 = c3_4*pi18
    x57 = x55*x56
    x58 = pi13*s2_3
    x59 = pi17*s2_4
    x60 = pi17*s3_4
    x61 = x55*x60
    x62 = s2_3*x22
    x63 = 2.0*qd0
    x64 = l2*x52
    x65 = qd3*x64
    x66 = 2.0*qd1
    x67 = 2.0*qd2
    x68 = qd3*x67
    x69 = l2*x53
    x70 = x63*x69
    x71 = x66*x69
    x72 = qd4*x69
    x73 = 2.0*qd3
    x74 = l3*x56
    x75 = qd4*x74
    x76 = x63*x75
    x77 = x66*x75
    x78 = x67*x75
    x79 = x73*x75
    x80 = l2*x58
    x81 = qd3*x80
    x82 = l2*x59
    x83 = x63*x82
    x84 = x66*x82
    x85 = qd4*x82
    x86 = l3*x60
    x87 = qd4*x86
    x88 = x63*x87
    x89 = x66*x87
    x90 = x67*x87
    x91 = x73*x87
    x92 = l2*x62
    x93 = qd3*x92
    x94 = (-c2*g*l2*pi12 - c2*g*l2*pi16 - c2*g*pi9 - c3*g*l3*pi16 - c3*g*pi13 - c4*g*pi17 +
        g*pi10*s2 + qd3*x70 + qd3*x71 + qd3*x83 + qd3*x84 + qd4*x70 + qd4*x71 + qd4*x83 + qd4*x84 +
        x49 + x50 + x51*x52 + x51*x53 + x51*x58 + x51*x59 + x51*x62 + x53*x54 + x54*x59 + x57 + x61
        + x63*x65 + x63*x81 + x63*x93 + x64*x68 + x65*x66 + x66*x81 + x66*x93 + x67*x72 + x67*x85 +
        x68*x69 + x68*x80 + x68*x82 + x68*x92 + x72*x73 + x73*x85 + x76 + x77 + x78 + x79 + x88 +
        x89 + x90 + x91)
    x95 = l1*x4
    x96 = c1_2*pi10
    x97 = c1_3*pi14
    x98 = l1*x7
    x99 = c1_4*pi18
    x100 = l1*x10
    x101 = pi13*s1_3
    x102 = pi17*s1_4
    x103 = pi9*s1_2
    x104 = l2*s1_2
    x105 = x104*x95
    x106 = s1_3*x22
    x107 = l1*qd2*x96
    x108 = l1*x97
    x109 = x108*x63
    x110 = x108*x66
    x111 = l1*x99
    x112 = x111*x63
    x113 = x111*x66
    x114 = qd4*x111
    x115 = l1*x101
    x116 = x115*x63
    x117 = x115*x66
    x118 = l1*x102
    x119 = x118*x63
    x120 = x118*x66
    x121 = qd4*x118
    x122 = l1*qd2*x103
    x123 = l1*x104
    x124 = pi12*qd2*x123
    x125 = pi16*qd2*x123
    x126 = l1*x106
    x127 = x126*x63
    x128 = x126*x66
    x129 = (-c1*g*l1*pi12 - c1*g*l1*pi16 - c1*g*l1*pi8 - c1*g*pi5 + g*pi6*s1 + pi12*x105 +
        pi16*x105 + qd2*x109 + qd2*x110 + qd2*x112 + qd2*x113 + qd2*x116 + qd2*x117 + qd2*x119 +
        qd2*x120 + qd2*x127 + qd2*x128 + qd3*x109 + qd3*x110 + qd3*x112 + qd3*x113 + qd3*x116 +
        qd3*x117 + qd3*x119 + qd3*x120 + qd3*x127 + qd3*x128 + qd4*x112 + qd4*x113 + qd4*x119 +
        qd4*x120 + x100*x102 + x100*x99 + x101*x95 + x101*x98 + x102*x95 + x102*x98 + x103*x95 +
        x106*x95 + x106*x98 + x107*x63 + x107*x66 + x108*x68 + x111*x68 + x114*x67 + x114*x73 +
        x115*x68 + x118*x68 + x121*x67 + x121*x73 + x122*x63 + x122*x66 + x124*x63 + x124*x66 +
        x125*x63 + x125*x66 + x126*x68 + x95*x96 + x95*x97 + x95*x99 + x97*x98 + x98*x99)
    x130 = (qd0*qd0)
    x131 = (-c0_2*l0*pi10*x130 - c0_3*l0*pi14*x130 - c0_4*l0*pi18*x130 - l0*l2*pi12*s0_2*x130 -
        l0*l2*pi16*s0_2*x130 - l0*l3*pi16*s0_3*x130 - l0*pi13*s0_3*x130 - l0*pi17*s0_4*x130 -
        l0*pi9*s0_2*x130 + x94)
    x132 = c3*g
    x133 = l0*x130
    x134 = qd1*x63
    x135 = qd2*x64
    x136 = qd2*x80
    x137 = qd2*x92
    x138 = (c4*g*pi17 + qd1*x112 + qd1*x119 + qd1*x70 + qd1*x83 + qd2*x70 + qd2*x71 + qd2*x83 +
        qd2*x84 + x0*x111 + x0*x118 + x0*x69 + x0*x82 + x111*x130 + x118*x130 + x13*x133 + x130*x69
        + x130*x82 + x133*x9 + x4*x69 + x4*x82 - x50)
    x139 = x63*x74
    x140 = x66*x74
    x141 = x63*x86
    x142 = x66*x86
    out[0] = (c0*g*l0*pi12 + c0*g*l0*pi16 + c0*g*l0*pi4 + c0*g*l0*pi8 + c0*g*pi1 - g*pi2*s0 -
        pi12*x20 - pi12*x43 - pi16*x18 - pi16*x20 - pi16*x43 - pi8*x18 - pi8*x43 - qd2*x29 -
        qd2*x30 - qd2*x33 - qd2*x34 - qd2*x37 - qd2*x38 - qd2*x39 - qd2*x40 - qd2*x47 - qd2*x48 -
        qd3*x29 - qd3*x30 - qd3*x33 - qd3*x34 - qd3*x37 - qd3*x38 - qd3*x39 - qd3*x40 - qd3*x47 -
        qd3*x48 - qd4*x33 - qd4*x34 - qd4*x39 - qd4*x40 - x1*x12 - x1*x13 - x1*x14 - x1*x15 - x1*x2
        - x1*x21 - x1*x23 - x1*x3 - x1*x6 - x1*x9 - x11*x13 - x11*x9 - x12*x26 - x12*x32 - x12*x5 -
        x12*x8 - x129 - x13*x26 - x13*x32 - x13*x5 - x13*x8 - x14*x26 - x15*x26 - x15*x5 - x16*x17
        - x16*x19 - x2*x26 - x21*x26 - x23*x26 - x23*x32 - x23*x5 - x23*x8 - x25*x27 - x25*x42 -
        x25*x45 - x25*x46 - x26*x3 - x26*x44 - x26*x6 - x26*x9 - x27*x28 - x28*x42 - x28*x45 -
        x28*x46 - x3*x5 - x31*x35 - x31*x41 - x32*x6 - x32*x9 - x35*x36 - x36*x41 - x5*x6 - x5*x9 -
        x6*x8 - x8*x9 - x94)
    out[1] = (c0_1*l0*pi6*x130 + l0*l1*pi12*s0_1*x130 + l0*l1*pi16*s0_1*x130 + l0*l1*pi8*s0_1*x130
        + l0*pi5*s0_1*x130 - x129 - x131)
    out[2] = (2.0*c1_2*l1*pi10*qd0*qd1 + c1_2*l1*pi10*x0 + c1_2*l1*pi10*x130 +
        2.0*c1_3*l1*pi14*qd0*qd1 + c1_3*l1*pi14*x0 + c1_3*l1*pi14*x130 + 2.0*c1_4*l1*pi18*qd0*qd1 +
        c1_4*l1*pi18*x0 + c1_4*l1*pi18*x130 + 2.0*l1*l2*pi12*qd0*qd1*s1_2 + l1*l2*pi12*s1_2*x0 +
        l1*l2*pi12*s1_2*x130 + 2.0*l1*l2*pi16*qd0*qd1*s1_2 + l1*l2*pi16*s1_2*x0 +
        l1*l2*pi16*s1_2*x130 + 2.0*l1*l3*pi16*qd0*qd1*s1_3 + l1*l3*pi16*s1_3*x0 +
        l1*l3*pi16*s1_3*x130 + 2.0*l1*pi13*qd0*qd1*s1_3 + l1*pi13*s1_3*x0 + l1*pi13*s1_3*x130 +
        2.0*l1*pi17*qd0*qd1*s1_4 + l1*pi17*s1_4*x0 + l1*pi17*s1_4*x130 + 2.0*l1*pi9*qd0*qd1*s1_2 +
        l1*pi9*s1_2*x0 + l1*pi9*s1_2*x130 - x131)
    out[3] = (pi13*x132 + qd1*x109 + qd1*x116 + x0*x108 + x0*x115 + x0*x126 + x0*x64 + x0*x80 +
        x0*x92 + x108*x130 + x115*x130 + x12*x133 + x126*x130 + x126*x134 + x130*x64 + x130*x80 +
        x130*x92 + x132*x22 + x133*x23 + x133*x6 + x134*x64 + x134*x80 + x134*x92 + x135*x63 +
        x135*x66 + x136*x63 + x136*x66 + x137*x63 + x137*x66 + x138 + x4*x64 + x4*x80 + x4*x92 -
        x49 - x57 - x61 - x76 - x77 - x78 - x79 - x88 - x89 - x90 - x91)
    out[4] = (qd2*x139 + qd2*x140 + qd2*x141 + qd2*x142 + qd3*x139 + qd3*x140 + qd3*x141 + qd3*x142
        + x0*x74 + x0*x86 + x130*x74 + x130*x86 + x134*x74 + x134*x86 + x138 + x4*x74 + x4*x86 +
        x68*x74 + x68*x86 + x7*x74 + x7*x86)


@inline_kernel
def regressor_rigid(lengths, gravity, q, qd, qd_r, qdd, out):
    """Columns 0 .. 19 of the regressor ``Y(q, qd, qd_r, qdd)``, into ``out`` (5, 30)."""
    l0 = lengths[0]
    l1 = lengths[1]
    l2 = lengths[2]
    l3 = lengths[3]
    g = gravity
    qd0 = qd[0]
    qd1 = qd[1]
    qd2 = qd[2]
    qd3 = qd[3]
    qd4 = qd[4]
    qdr0 = qd_r[0]
    qdr1 = qd_r[1]
    qdr2 = qd_r[2]
    qdr3 = qd_r[3]
    qdr4 = qd_r[4]
    qdd0 = qdd[0]
    qdd1 = qdd[1]
    qdd2 = qdd[2]
    qdd3 = qdd[3]
    qdd4 = qdd[4]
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
    phi += q[4]
    c4 = math.cos(phi)
    s4 = math.sin(phi)
    c0_1 = c0*c1 + s0*s1
    s0_1 = s1*c0 - c1*s0
    c0_2 = c0*c2 + s0*s2
    s0_2 = s2*c0 - c2*s0
    c0_3 = c0*c3 + s0*s3
    s0_3 = s3*c0 - c3*s0
    c0_4 = c0*c4 + s0*s4
    s0_4 = s4*c0 - c4*s0
    c1_2 = c1*c2 + s1*s2
    s1_2 = s2*c1 - c2*s1
    c1_3 = c1*c3 + s1*s3
    s1_3 = s3*c1 - c3*s1
    c1_4 = c1*c4 + s1*s4
    s1_4 = s4*c1 - c4*s1
    c2_3 = c2*c3 + s2*s3
    s2_3 = s3*c2 - c3*s2
    c2_4 = c2*c4 + s2*s4
    s2_4 = s4*c2 - c4*s2
    c3_4 = c3*c4 + s3*s4
    s3_4 = s4*c3 - c4*s3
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
    x17 = (l0*l0)
    x18 = l1*qdd1
    x19 = l1*x8
    x20 = l1*x10
    x21 = l1*x11
    x22 = (l1*l1)
    x23 = l1*x2 + qdd0*x22 + qdd1*x22
    x24 = l0*x0 + l1*x5 + qdd0*x17 + x14*x18 - x19 - x20 - x21 + x23
    x25 = l0*s0_2
    x26 = x25*x7
    x27 = qdr2*x25
    x28 = qd0*x27
    x29 = qd1*x25
    x30 = qdr0*x29
    x31 = qdr1*x29
    x32 = qd1*x27
    x33 = qd2*x25
    x34 = qdr0*x33
    x35 = qdr1*x33
    x36 = qd2*x27
    x37 = l1*s1_2
    x38 = qd0*qdr2
    x39 = x37*x38
    x40 = qdr2*x37
    x41 = qd1*x40
    x42 = qd2*x37
    x43 = qdr0*x42
    x44 = qdr1*x42
    x45 = qd2*x40
    x46 = l0*qdd2
    x47 = s0_2*x1
    x48 = c0_2*l0
    x49 = qd1*x48
    x50 = qd2*x48
    x51 = g*s2
    x52 = l1*qdd2
    x53 = l1*qdd0
    x54 = s1_2*x53
    x55 = s1_2*x18
    x56 = c1_2*l1
    x57 = qdr2*x56
    x58 = qd2*x56
    x59 = qd1*x57 + qd2*x57 + qdr0*x58 + qdr1*x58 + s1_2*x52 + x38*x56 + x51 + 2.0*x54 + 2.0*x55
    x60 = qdd2 + x16
    x61 = (l2*l2)
    x62 = qdd0*x61
    x63 = qdd1*x61
    x64 = qdd2*x61
    x65 = c2*g
    x66 = l2*x65
    x67 = l2*qdd1
    x68 = l2*qdd2
    x69 = c0_2*x1
    x70 = l2*x26
    x71 = l2*x28
    x72 = l2*x30
    x73 = l2*x31
    x74 = l2*x32
    x75 = l2*x34
    x76 = l2*x35
    x77 = l2*x36
    x78 = c1_2*x53
    x79 = 2.0*x78
    x80 = c1_2*x18
    x81 = 2.0*x80
    x82 = l2*x39
    x83 = l2*x41
    x84 = l2*x43
    x85 = l2*x44
    x86 = l2*x45
    x87 = l2*x79 + l2*x81 + x56*x68 - x82 - x83 - x84 - x85 - x86
    x88 = l0*s0_3
    x89 = x7*x88
    x90 = x38*x88
    x91 = qdr3*x88
    x92 = qd0*x91
    x93 = qd1*x88
    x94 = qdr0*x93
    x95 = qdr1*x93
    x96 = qdr2*x93
    x97 = qd1*x91
    x98 = qd2*x88
    x99 = qdr0*x98
    x100 = qdr1*x98
    x101 = qdr2*x98
    x102 = qd2*x91
    x103 = qd3*x88
    x104 = qdr0*x103
    x105 = qdr1*x103
    x106 = qdr2*x103
    x107 = qd3*x91
    x108 = l1*s1_3
    x109 = x108*x38
    x110 = qdr3*x108
    x111 = qd0*x110
    x112 = qdr2*x108
    x113 = qd1*x112
    x114 = qd1*x110
    x115 = qd2*x108
    x116 = qdr0*x115
    x117 = qdr1*x115
    x118 = qd2*x112
    x119 = qd2*x110
    x120 = qd3*x108
    x121 = qdr0*x120
    x122 = qdr1*x120
    x123 = qd3*x112
    x124 = qd3*x110
    x125 = l2*s2_3
    x126 = qd0*qdr3
    x127 = x125*x126
    x128 = qdr3*x125
    x129 = qd1*x128
    x130 = qd2*x128
    x131 = qd3*x125
    x132 = qdr0*x131
    x133 = qdr1*x131
    x134 = qdr2*x131
    x135 = qd3*x128
    x136 = (-2.0*c1_3*l1*qdd0 - 2.0*c1_3*l1*qdd1 - c1_3*l1*qdd2 - c1_3*l1*qdd3 - 2.0*c2_3*l2*qdd0 -
        2.0*c2_3*l2*qdd1 - 2.0*c2_3*l2*qdd2 - c2_3*l2*qdd3 - c3*g + x109 + x111 + x113 + x114 +
        x116 + x117 + x118 + x119 + x121 + x122 + x123 + x124 + x127 + x129 + x130 + x132 + x133 +
        x134 + x135)
    x137 = l0*qdd3
    x138 = s0_3*x1
    x139 = c0_3*l0
    x140 = qd1*x139
    x141 = qd2*x139
    x142 = qd3*x139
    x143 = g*s3
    x144 = l2*qdd3
    x145 = l2*qdd0
    x146 = s2_3*x145
    x147 = s2_3*x67
    x148 = s2_3*x68
    x149 = c2_3*l2
    x150 = qdr3*x149
    x151 = qd3*x149
    x152 = (qd1*x150 + qd2*x150 + qd3*x150 + qdr0*x151 + qdr1*x151 + qdr2*x151 + s2_3*x144 +
        x126*x149 + x143 + 2.0*x146 + 2.0*x147 + 2.0*x148)
    x153 = l1*qdd3
    x154 = s1_3*x53
    x155 = s1_3*x18
    x156 = c1_3*l1
    x157 = qd1*x156
    x158 = qd2*x156
    x159 = qd3*x156
    x160 = (qdr0*x158 + qdr0*x159 + qdr1*x158 + qdr1*x159 + qdr2*x157 + qdr2*x158 + qdr2*x159 +
        qdr3*x157 + qdr3*x158 + qdr3*x159 + s1_3*x153 + s1_3*x52 + x126*x156 + 2.0*x154 + 2.0*x155
        + x156*x38)
    x161 = qdd3 + x60
    x162 = (l3*l3)
    x163 = l3*x109
    x164 = l3*x111
    x165 = l3*x113
    x166 = l3*x114
    x167 = l3*x116
    x168 = l3*x117
    x169 = l3*x118
    x170 = l3*x119
    x171 = l3*x121
    x172 = l3*x122
    x173 = l3*x123
    x174 = l3*x124
    x175 = l3*x127
    x176 = l3*x129
    x177 = l3*x130
    x178 = l3*x132
    x179 = l3*x133
    x180 = l3*x134
    x181 = l3*x135
    x182 = l0*s0_4
    x183 = qdr4*x182
    x184 = qd1*x182
    x185 = qd2*x182
    x186 = qd3*x182
    x187 = qd4*x182
    x188 = l2*s2_4
    x189 = qdr4*x188
    x190 = qdr3*x188
    x191 = qd3*x188
    x192 = qd4*x188
    x193 = l3*s3_4
    x194 = qd0*qdr4
    x195 = x193*x194
    x196 = qdr4*x193
    x197 = qd1*x196
    x198 = qd2*x196
    x199 = qd3*x196
    x200 = qd4*x193
    x201 = qdr0*x200
    x202 = qdr1*x200
    x203 = qdr2*x200
    x204 = qdr3*x200
    x205 = qd4*x196
    x206 = (-2.0*c2_4*l2*qdd0 - 2.0*c2_4*l2*qdd1 - 2.0*c2_4*l2*qdd2 - c2_4*l2*qdd3 - c2_4*l2*qdd4 -
        2.0*c3_4*l3*qdd0 - 2.0*c3_4*l3*qdd1 - 2.0*c3_4*l3*qdd2 - 2.0*c3_4*l3*qdd3 - c3_4*l3*qdd4 -
        c4*g + qd0*x189 + qd1*x189 + qd1*x190 + qd2*x189 + qd2*x190 + qd3*x189 + qd3*x190 +
        qd4*x189 + qd4*x190 + qdr0*x191 + qdr0*x192 + qdr1*x191 + qdr1*x192 + qdr2*x191 + qdr2*x192
        + x126*x188 + x195 + x197 + x198 + x199 + x201 + x202 + x203 + x204 + x205)
    x207 = l1*s1_4
    x208 = qdr4*x207
    x209 = qd1*x207
    x210 = qd2*x207
    x211 = qd3*x207
    x212 = qd4*x207
    x213 = (-2.0*c1_4*l1*qdd0 - 2.0*c1_4*l1*qdd1 - c1_4*l1*qdd2 - c1_4*l1*qdd3 - c1_4*l1*qdd4 +
        qd0*x208 + qd1*x208 + qd2*x208 + qd3*x208 + qd4*x208 + qdr0*x210 + qdr0*x211 + qdr0*x212 +
        qdr1*x210 + qdr1*x211 + qdr1*x212 + qdr2*x209 + qdr2*x210 + qdr2*x211 + qdr2*x212 +
        qdr3*x209 + qdr3*x210 + qdr3*x211 + qdr3*x212 + x126*x207 + x207*x38)
    x214 = s0_4*x1
    x215 = c0_4*l0
    x216 = qd1*x215
    x217 = qd2*x215
    x218 = qd3*x215
    x219 = qd4*x215
    x220 = g*s4
    x221 = l3*qdd4
    x222 = l3*qdd0
    x223 = s3_4*x222
    x224 = l3*qdd1
    x225 = s3_4*x224
    x226 = l3*qdd2
    x227 = s3_4*x226
    x228 = l3*qdd3
    x229 = s3_4*x228
    x230 = c3_4*l3
    x231 = qdr4*x230
    x232 = qd4*x230
    x233 = (qd1*x231 + qd2*x231 + qd3*x231 + qd4*x231 + qdr0*x232 + qdr1*x232 + qdr2*x232 +
        qdr3*x232 + s3_4*x221 + x194*x230 + x220 + 2.0*x223 + 2.0*x225 + 2.0*x227 + 2.0*x229)
    x234 = s1_4*x53
    x235 = s1_4*x18
    x236 = c1_4*l1
    x237 = qd1*x236
    x238 = qd2*x236
    x239 = qd3*x236
    x240 = qd4*x236
    x241 = s2_4*x145
    x242 = s2_4*x67
    x243 = s2_4*x68
    x244 = c2_4*l2
    x245 = qd1*x244
    x246 = qd2*x244
    x247 = qd3*x244
    x248 = qd4*x244
    x249 = (l2*qdd4*s2_4 + qdr0*x247 + qdr0*x248 + qdr1*x247 + qdr1*x248 + qdr2*x247 + qdr2*x248 +
        qdr3*x245 + qdr3*x246 + qdr3*x247 + qdr3*x248 + qdr4*x245 + qdr4*x246 + qdr4*x247 +
        qdr4*x248 + s2_4*x144 + x126*x244 + x194*x244 + 2.0*x241 + 2.0*x242 + 2.0*x243)
    x250 = (l1*qdd4*s1_4 + qdr0*x238 + qdr0*x239 + qdr0*x240 + qdr1*x238 + qdr1*x239 + qdr1*x240 +
        qdr2*x237 + qdr2*x238 + qdr2*x239 + qdr2*x240 + qdr3*x237 + qdr3*x238 + qdr3*x239 +
        qdr3*x240 + qdr4*x237 + qdr4*x238 + qdr4*x239 + qdr4*x240 + s1_4*x153 + s1_4*x52 +
        x126*x236 + x194*x236 + 2.0*x234 + 2.0*x235 + x236*x38 + x249)
    x251 = qdd4 + x161
    x252 = qd0*qdr0
    x253 = x252*x6
    x254 = x2 + x253 + x4
    x255 = x25*x252
    x256 = x255 + x65 + x69
    x257 = l2*x255 + l2*x69 + x62 + x63 + x64 + x66
    x258 = l1*x253 + l1*x4 + x23 + x257 + x87
    x259 = -c0_3*l0*qd0*qdr0 + x138 + x152
    x260 = c1_3*x53
    x261 = c1_3*x18
    x262 = c3*g
    x263 = c0_3*x1
    x264 = c2_3*x145
    x265 = 2.0*x264
    x266 = c2_3*x67
    x267 = 2.0*x266
    x268 = c2_3*x68
    x269 = 2.0*x268
    x270 = x252*x88
    x271 = (l3*x262 + l3*x263 + l3*x265 + l3*x267 + l3*x269 + l3*x270 + qdd0*x162 + qdd1*x162 +
        qdd2*x162 + qdd3*x162 + x149*x228 - x175 - x176 - x177 - x178 - x179 - x180 - x181)
    x272 = -c0_4*l0*qdd0 - l0*qd0*qdr0*s0_4 + x206
    x273 = -c0_4*l0*qd0*qdr0 + x214 + x233
    x274 = x252*x37
    x275 = x37*x7
    x276 = qd1*x37
    x277 = qdr0*x276
    x278 = qdr1*x276
    x279 = x256 + x274 + x275 + x277 + x278 + x78 + x80
    x280 = qd1*x56
    x281 = x108*x252
    x282 = x108*x7
    x283 = qd1*x108
    x284 = qdr0*x283
    x285 = qdr1*x283
    x286 = x260 + x261 + x262 + x263 + x270 + x281 + x282 + x284 + x285
    x287 = (-c1_4*l1*qd0*qdr0 - c1_4*l1*qd0*qdr1 - c1_4*l1*qd1*qdr0 - c1_4*l1*qd1*qdr1 + x234 +
        x235 + x273)
    x288 = qd1*x125
    x289 = qd2*x125
    x290 = (qdr0*x288 + qdr0*x289 + qdr1*x288 + qdr1*x289 + qdr2*x288 + qdr2*x289 + x125*x252 +
        x125*x38 + x125*x7 + x264 + x266 + x268 + x286)
    x291 = qd1*x149
    x292 = qd2*x149
    x293 = c3_4*x222
    x294 = c3_4*x224
    x295 = c3_4*x226
    x296 = c3_4*x228
    x297 = qd1*x188
    x298 = qd2*x188
    x299 = (c0_4*x1 + c1_4*x18 + c1_4*x53 + c2_4*x145 + c2_4*x67 + c2_4*x68 + c4*g + qdr0*x209 +
        qdr0*x297 + qdr0*x298 + qdr1*x209 + qdr1*x297 + qdr1*x298 + qdr2*x297 + qdr2*x298 +
        x182*x252 + x188*x252 + x188*x38 + x188*x7 + x207*x252 + x207*x7)
    x300 = qd1*x193
    x301 = qd2*x193
    x302 = qd3*x193
    x303 = qd1*x230
    x304 = qd2*x230
    x305 = qd3*x230
    out[0, 0] = 0.0
    out[0, 1] = x0
    out[0, 2] = -g*s0
    out[0, 3] = qdd0
    out[0, 4] = l0*(x0 + x1)
    out[0, 5] = c0_1*x3 - x10 - x11 + x2 + x5 - x8
    out[0, 6] = -qdr0*x15 - qdr1*x15 - s0_1*x3 - x12 - 2.0*x13 - x14*x7
    out[0, 7] = x16
    out[0, 8] = x24
    out[0, 9] = (2.0*c0_2*l0*qdd0 + c0_2*l0*qdd1 + c0_2*l0*qdd2 + 2.0*c1_2*l1*qdd0 +
        2.0*c1_2*l1*qdd1 + c1_2*l1*qdd2 + c2*g - x26 - x28 - x30 - x31 - x32 - x34 - x35 - x36 -
        x39 - x41 - x43 - x44 - x45)
    out[0, 10] = (-qdr0*x49 - qdr0*x50 - qdr1*x49 - qdr1*x50 - qdr2*x49 - qdr2*x50 - s0_2*x3 -
        s0_2*x46 - x38*x48 - 2.0*x47 - x48*x7 - x59)
    out[0, 11] = x60
    out[0, 12] = (2.0*l2*x69 + x24 + x48*x67 + x48*x68 + x62 + x63 + x64 + x66 - x70 - x71 - x72 -
        x73 - x74 - x75 - x76 - x77 + x87)
    out[0, 13] = (2.0*c0_3*l0*qdd0 + c0_3*l0*qdd1 + c0_3*l0*qdd2 + c0_3*l0*qdd3 - x100 - x101 -
        x102 - x104 - x105 - x106 - x107 - x136 - x89 - x90 - x92 - x94 - x95 - x96 - x97 - x99)
    out[0, 14] = (-qdr0*x140 - qdr0*x141 - qdr0*x142 - qdr1*x140 - qdr1*x141 - qdr1*x142 -
        qdr2*x140 - qdr2*x141 - qdr2*x142 - qdr3*x140 - qdr3*x141 - qdr3*x142 - s0_3*x137 - s0_3*x3
        - s0_3*x46 - x126*x139 - 2.0*x138 - x139*x38 - x139*x7 - x152 - x160)
    out[0, 15] = x161
    out[0, 16] = (c0*g*l0 + 2.0*c0_1*l0*l1*qdd0 + c0_1*l0*l1*qdd1 + 2.0*c0_2*l0*l2*qdd0 +
        c0_2*l0*l2*qdd1 + c0_2*l0*l2*qdd2 + 2.0*c0_3*l0*l3*qdd0 + c0_3*l0*l3*qdd1 + c0_3*l0*l3*qdd2
        + c0_3*l0*l3*qdd3 + c1*g*l1 + 2.0*c1_2*l1*l2*qdd0 + 2.0*c1_2*l1*l2*qdd1 + c1_2*l1*l2*qdd2 +
        2.0*c1_3*l1*l3*qdd0 + 2.0*c1_3*l1*l3*qdd1 + c1_3*l1*l3*qdd2 + c1_3*l1*l3*qdd3 + c2*g*l2 +
        2.0*c2_3*l2*l3*qdd0 + 2.0*c2_3*l2*l3*qdd1 + 2.0*c2_3*l2*l3*qdd2 + c2_3*l2*l3*qdd3 + c3*g*l3
        - l3*x100 - l3*x101 - l3*x102 - l3*x104 - l3*x105 - l3*x106 - l3*x107 - l3*x89 - l3*x90 -
        l3*x92 - l3*x94 - l3*x95 - l3*x96 - l3*x97 - l3*x99 + qdd0*x162 + qdd0*x17 + qdd0*x22 +
        qdd0*x61 + qdd1*x162 + qdd1*x22 + qdd1*x61 + qdd2*x162 + qdd2*x61 + qdd3*x162 - x163 - x164
        - x165 - x166 - x167 - x168 - x169 - x170 - x171 - x172 - x173 - x174 - x175 - x176 - x177
        - x178 - x179 - x180 - x181 - x19 - x20 - x21 - x70 - x71 - x72 - x73 - x74 - x75 - x76 -
        x77 - x82 - x83 - x84 - x85 - x86)
    out[0, 17] = (2.0*c0_4*l0*qdd0 + c0_4*l0*qdd1 + c0_4*l0*qdd2 + c0_4*l0*qdd3 + c0_4*l0*qdd4 -
        qd0*x183 - qd1*x183 - qd2*x183 - qd3*x183 - qd4*x183 - qdr0*x184 - qdr0*x185 - qdr0*x186 -
        qdr0*x187 - qdr1*x184 - qdr1*x185 - qdr1*x186 - qdr1*x187 - qdr2*x184 - qdr2*x185 -
        qdr2*x186 - qdr2*x187 - qdr3*x184 - qdr3*x185 - qdr3*x186 - qdr3*x187 - x126*x182 -
        x182*x38 - x182*x7 - x206 - x213)
    out[0, 18] = (-l0*qdd4*s0_4 - qdr0*x216 - qdr0*x217 - qdr0*x218 - qdr0*x219 - qdr1*x216 -
        qdr1*x217 - qdr1*x218 - qdr1*x219 - qdr2*x216 - qdr2*x217 - qdr2*x218 - qdr2*x219 -
        qdr3*x216 - qdr3*x217 - qdr3*x218 - qdr3*x219 - qdr4*x216 - qdr4*x217 - qdr4*x218 -
        qdr4*x219 - s0_4*x137 - s0_4*x3 - s0_4*x46 - x126*x215 - x194*x215 - 2.0*x214 - x215*x38 -
        x215*x7 - x233 - x250)
    out[0, 19] = x251
    out[1, 0] = 0.0
    out[1, 1] = 0.0
    out[1, 2] = 0.0
    out[1, 3] = 0.0
    out[1, 4] = 0.0
    out[1, 5] = x254
    out[1, 6] = c0_1*l0*qd0*qdr0 - x12 - x13
    out[1, 7] = x16
    out[1, 8] = l1*(x18 + x254 + x53)
    out[1, 9] = c1_2*x52 + x256 - x39 - x41 - x43 - x44 - x45 + x79 + x81
    out[1, 10] = c0_2*l0*qd0*qdr0 - x47 - x59
    out[1, 11] = x60
    out[1, 12] = x258
    out[1, 13] = c0_3*l0*qdd0 + l0*qd0*qdr0*s0_3 - x136
    out[1, 14] = -x160 - x259
    out[1, 15] = x161
    out[1, 16] = (2.0*l3*x260 + 2.0*l3*x261 + x156*x226 + x156*x228 - x163 - x164 - x165 - x166 -
        x167 - x168 - x169 - x170 - x171 - x172 - x173 - x174 + x258 + x271)
    out[1, 17] = -x213 - x272
    out[1, 18] = -x250 - x273
    out[1, 19] = x251
    out[2, 0] = 0.0
    out[2, 1] = 0.0
    out[2, 2] = 0.0
    out[2, 3] = 0.0
    out[2, 4] = 0.0
    out[2, 5] = 0.0
    out[2, 6] = 0.0
    out[2, 7] = 0.0
    out[2, 8] = 0.0
    out[2, 9] = x279
    out[2, 10] = qdr0*x280 + qdr1*x280 + x252*x48 + x252*x56 - x47 - x51 - x54 - x55 + x56*x7
    out[2, 11] = x60
    out[2, 12] = l2*(x145 + x279 + x67 + x68)
    out[2, 13] = (c2_3*x144 - x127 - x129 - x130 - x132 - x133 - x134 - x135 + x265 + x267 + x269 +
        x286)
    out[2, 14] = (c1_3*l1*qd0*qdr0 + c1_3*l1*qd0*qdr1 + c1_3*l1*qd1*qdr0 + c1_3*l1*qd1*qdr1 - x154
        - x155 - x259)
    out[2, 15] = x161
    out[2, 16] = (l2*x274 + l2*x275 + l2*x277 + l2*x278 + l2*x78 + l2*x80 + l3*x260 + l3*x261 +
        l3*x281 + l3*x282 + l3*x284 + l3*x285 + x257 + x271)
    out[2, 17] = (c1_4*l1*qdd0 + c1_4*l1*qdd1 + l1*qd0*qdr0*s1_4 + l1*qd0*qdr1*s1_4 +
        l1*qd1*qdr0*s1_4 + l1*qd1*qdr1*s1_4 - x272)
    out[2, 18] = -x249 - x287
    out[2, 19] = x251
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
    out[3, 13] = x290
    out[3, 14] = (qdr0*x157 + qdr0*x291 + qdr0*x292 + qdr1*x157 + qdr1*x291 + qdr1*x292 + qdr2*x291
        + qdr2*x292 - x138 + x139*x252 - x143 - x146 - x147 - x148 + x149*x252 + x149*x38 + x149*x7
        - x154 - x155 + x156*x252 + x156*x7)
    out[3, 15] = x161
    out[3, 16] = l3*(x222 + x224 + x226 + x228 + x290)
    out[3, 17] = (c3_4*x221 - x195 - x197 - x198 - x199 - x201 - x202 - x203 - x204 - x205 +
        2.0*x293 + 2.0*x294 + 2.0*x295 + 2.0*x296 + x299)
    out[3, 18] = (c2_4*l2*qd0*qdr0 + c2_4*l2*qd0*qdr1 + c2_4*l2*qd0*qdr2 + c2_4*l2*qd1*qdr0 +
        c2_4*l2*qd1*qdr1 + c2_4*l2*qd1*qdr2 + c2_4*l2*qd2*qdr0 + c2_4*l2*qd2*qdr1 +
        c2_4*l2*qd2*qdr2 - x241 - x242 - x243 - x287)
    out[3, 19] = x251
    out[4, 0] = 0.0
    out[4, 1] = 0.0
    out[4, 2] = 0.0
    out[4, 3] = 0.0
    out[4, 4] = 0.0
    out[4, 5] = 0.0
    out[4, 6] = 0.0
    out[4, 7] = 0.0
    out[4, 8] = 0.0
    out[4, 9] = 0.0
    out[4, 10] = 0.0
    out[4, 11] = 0.0
    out[4, 12] = 0.0
    out[4, 13] = 0.0
    out[4, 14] = 0.0
    out[4, 15] = 0.0
    out[4, 16] = 0.0
    out[4, 17] = (qdr0*x300 + qdr0*x301 + qdr0*x302 + qdr1*x300 + qdr1*x301 + qdr1*x302 + qdr2*x300
        + qdr2*x301 + qdr2*x302 + qdr3*x300 + qdr3*x301 + qdr3*x302 + x126*x193 + x193*x252 +
        x193*x38 + x193*x7 + x293 + x294 + x295 + x296 + x299)
    out[4, 18] = (qdr0*x237 + qdr0*x245 + qdr0*x246 + qdr0*x303 + qdr0*x304 + qdr0*x305 + qdr1*x237
        + qdr1*x245 + qdr1*x246 + qdr1*x303 + qdr1*x304 + qdr1*x305 + qdr2*x245 + qdr2*x246 +
        qdr2*x303 + qdr2*x304 + qdr2*x305 + qdr3*x303 + qdr3*x304 + qdr3*x305 + x126*x230 - x214 +
        x215*x252 - x220 - x223 - x225 - x227 - x229 + x230*x252 + x230*x38 + x230*x7 - x234 - x235
        + x236*x252 + x236*x7 - x241 - x242 - x243 + x244*x252 + x244*x38 + x244*x7)
    out[4, 19] = x251


@inline_kernel
def regressor_ws(lengths, gravity, mode, eps, q, qd, qd_r, qdd, ws, out):
    """Fill ``out`` (5, 30) with ``Y(q, qd, qd_r, qdd)`` (``ws`` unused)."""
    regressor_rigid(lengths, gravity, q, qd, qd_r, qdd, out)
    for i in range(5):
        for j in range(20, 30):
            out[i, j] = 0.0
        out[i, 20 + i] = qd[i]
        out[i, 20 + 5 + i] = coulomb(qd[i], mode, eps)


@inline_kernel
def forward_dynamics_terms(lengths, gravity, mode, eps, pi, q, qd):
    """M(q)'s upper triangle and ``h = V + G + F`` at (q, qd): ``m0_0, ..., h4``.

    Straight-line code on scalars, no workspace round-trips: each link angle's cos and
    sin once (the last link's only if it has a first moment), M(q) in closed form, the
    bias torques by Newton-Euler unrolled (``planar.inverse_dynamics_ws``'s roundings).
    A last link without mass or first moment (a rotor: the paper's arm) takes a branch
    without the terms they multiply: the same sums less exact zeros, so the same numbers
    for finite inputs, and that link's angle is not needed.
    """
    g = gravity
    pi16 = pi[16]
    pi17 = pi[17]
    pi18 = pi[18]
    qd0 = qd[0]
    qd1 = qd[1]
    qd2 = qd[2]
    qd3 = qd[3]
    qd4 = qd[4]
    fv0 = pi[20]*qd0
    fc0 = pi[25]*coulomb(qd0, mode, eps)
    fv1 = pi[21]*qd1
    fc1 = pi[26]*coulomb(qd1, mode, eps)
    fv2 = pi[22]*qd2
    fc2 = pi[27]*coulomb(qd2, mode, eps)
    fv3 = pi[23]*qd3
    fc3 = pi[28]*coulomb(qd3, mode, eps)
    fv4 = pi[24]*qd4
    fc4 = pi[29]*coulomb(qd4, mode, eps)
    if pi16 != 0.0 or pi17 != 0.0 or pi18 != 0.0:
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
        phi += q[4]
        if pi17 != 0.0 or pi18 != 0.0:
            c4 = math.cos(phi)
            s4 = math.sin(phi)
        else:  # no first moment: its angle multiplies only zeros
            c4 = 0.0
            s4 = 0.0
        c0_1 = c0*c1 + s0*s1
        s0_1 = s1*c0 - c1*s0
        c0_2 = c0*c2 + s0*s2
        s0_2 = s2*c0 - c2*s0
        c0_3 = c0*c3 + s0*s3
        s0_3 = s3*c0 - c3*s0
        c0_4 = c0*c4 + s0*s4
        s0_4 = s4*c0 - c4*s0
        c1_2 = c1*c2 + s1*s2
        s1_2 = s2*c1 - c2*s1
        c1_3 = c1*c3 + s1*s3
        s1_3 = s3*c1 - c3*s1
        c1_4 = c1*c4 + s1*s4
        s1_4 = s4*c1 - c4*s1
        c2_3 = c2*c3 + s2*s3
        s2_3 = s3*c2 - c3*s2
        c2_4 = c2*c4 + s2*s4
        s2_4 = s4*c2 - c4*s2
        c3_4 = c3*c4 + s3*s4
        s3_4 = s4*c3 - c4*s3
        l0 = lengths[0]
        l1 = lengths[1]
        l2 = lengths[2]
        l3 = lengths[3]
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
        pi12 = pi[12]
        pi13 = pi[13]
        pi14 = pi[14]
        pi15 = pi[15]
        pi19 = pi[19]
        x0 = (l0*l0)
        x1 = l0*pi10*s0_2
        x2 = l0*pi14*s0_3
        x3 = l0*pi18*s0_4
        x4 = l0*pi6*s0_1
        x5 = c0_1*l0
        x6 = pi5*x5
        x7 = c0_2*l0
        x8 = pi9*x7
        x9 = c0_3*l0
        x10 = pi13*x9
        x11 = c0_4*l0*pi17
        x12 = l1*x5
        x13 = pi12*x12
        x14 = pi16*x12
        x15 = pi8*x12
        x16 = l2*x7
        x17 = pi12*x16
        x18 = pi16*x16
        x19 = l3*pi16
        x20 = x19*x9
        x21 = (l1*l1)
        x22 = l1*pi10*s1_2
        x23 = l1*pi14*s1_3
        x24 = l1*pi18*s1_4
        x25 = c1_2*l1
        x26 = pi9*x25
        x27 = c1_3*l1
        x28 = pi13*x27
        x29 = c1_4*l1*pi17
        x30 = l2*x25
        x31 = pi12*x30
        x32 = pi16*x30
        x33 = x19*x27
        x34 = (l2*l2)
        x35 = l2*pi14*s2_3
        x36 = l2*pi18*s2_4
        x37 = c2_3*l2
        x38 = pi13*x37
        x39 = c2_4*l2*pi17
        x40 = x19*x37
        x41 = c3_4*l3*pi17
        x42 = l3*pi18*s3_4
        x43 = (l3*l3)*pi16 + pi15 + pi19 + 2.0*x41 - 2.0*x42
        x44 = pi11 + pi12*x34 + pi16*x34 - 2.0*x35 - 2.0*x36 + 2.0*x38 + 2.0*x39 + 2.0*x40 + x43
        x45 = (pi12*x21 + pi16*x21 + pi7 + pi8*x21 - 2.0*x22 - 2.0*x23 - 2.0*x24 + 2.0*x26 +
            2.0*x28 + 2.0*x29 + 2.0*x31 + 2.0*x32 + 2.0*x33 + x44)
        x46 = x11 - x3
        x47 = x10 - x2 + x20 + x46
        x48 = -x1 + x17 + x18 + x47 + x8
        x49 = -x24 + x29
        x50 = -x23 + x28 + x33 + x49
        x51 = -x22 + x26 + x31 + x32 + x44 + x50
        x52 = -x36 + x39
        x53 = -x35 + x38 + x40 + x43 + x52
        x54 = x50 + x53
        x55 = pi19 + x41 - x42
        x56 = x52 + x55
        x57 = x49 + x56
        m0_0 = (pi12*x0 + pi16*x0 + pi3 + pi4*x0 + pi8*x0 - 2.0*x1 + 2.0*x10 + 2.0*x11 + 2.0*x13 +
            2.0*x14 + 2.0*x15 + 2.0*x17 + 2.0*x18 - 2.0*x2 + 2.0*x20 - 2.0*x3 - 2.0*x4 + x45 +
            2.0*x6 + 2.0*x8)
        m0_1 = x13 + x14 + x15 - x4 + x45 + x48 + x6
        m0_2 = x48 + x51
        m0_3 = x47 + x54
        m0_4 = x46 + x57
        m1_1 = x45
        m1_2 = x51
        m1_3 = x54
        m1_4 = x57
        m2_2 = x44
        m2_3 = x53
        m2_4 = x56
        m3_3 = x43
        m3_4 = x55
        m4_4 = pi19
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
        ax4 = ax3 - l3*(v3*c3)
        ay4 = ay3 - l3*(v3*s3)
        w4 = w3 + qd4
        v4 = w4*w4
        rx4 = pi17*c4 - pi18*s4
        ry4 = pi17*s4 + pi18*c4
        fx4 = pi16*ax4 - v4*rx4
        fy4 = pi16*ay4 - v4*ry4
        nn4 = rx4*ay4 - ry4*ax4
        b4 = nn4
        gx4 = fx4
        gy4 = fy4
        b3 = nn3 + b4 + l3*(c3*gy4 - s3*gx4)
        gx3 = gx4 + fx3
        gy3 = gy4 + fy3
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
        h4 = b4 + fv4 + fc4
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
        l3 = lengths[3]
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
        pi12 = pi[12]
        pi13 = pi[13]
        pi14 = pi[14]
        pi15 = pi[15]
        pi19 = pi[19]
        x0 = (l0*l0)
        x1 = l0*pi10*s0_2
        x2 = l0*pi14*s0_3
        x4 = l0*pi6*s0_1
        x5 = c0_1*l0
        x6 = pi5*x5
        x7 = c0_2*l0
        x8 = pi9*x7
        x9 = c0_3*l0
        x10 = pi13*x9
        x12 = l1*x5
        x13 = pi12*x12
        x15 = pi8*x12
        x16 = l2*x7
        x17 = pi12*x16
        x21 = (l1*l1)
        x22 = l1*pi10*s1_2
        x23 = l1*pi14*s1_3
        x25 = c1_2*l1
        x26 = pi9*x25
        x27 = c1_3*l1
        x28 = pi13*x27
        x30 = l2*x25
        x31 = pi12*x30
        x34 = (l2*l2)
        x35 = l2*pi14*s2_3
        x37 = c2_3*l2
        x38 = pi13*x37
        x43 = pi15 + pi19
        x44 = pi11 + pi12*x34 - 2.0*x35 + 2.0*x38 + x43
        x45 = pi12*x21 + pi7 + pi8*x21 - 2.0*x22 - 2.0*x23 + 2.0*x26 + 2.0*x28 + 2.0*x31 + x44
        x47 = x10 - x2
        x48 = -x1 + x17 + x47 + x8
        x50 = -x23 + x28
        x51 = -x22 + x26 + x31 + x44 + x50
        x53 = -x35 + x38 + x43
        x54 = x50 + x53
        x55 = pi19
        x56 = x55
        x57 = x56
        m0_0 = (pi12*x0 + pi3 + pi4*x0 + pi8*x0 - 2.0*x1 + 2.0*x10 + 2.0*x13 + 2.0*x15 + 2.0*x17 -
            2.0*x2 - 2.0*x4 + x45 + 2.0*x6 + 2.0*x8)
        m0_1 = x13 + x15 - x4 + x45 + x48 + x6
        m0_2 = x48 + x51
        m0_3 = x47 + x54
        m0_4 = x57
        m1_1 = x45
        m1_2 = x51
        m1_3 = x54
        m1_4 = x57
        m2_2 = x44
        m2_3 = x53
        m2_4 = x56
        m3_3 = x43
        m3_4 = x55
        m4_4 = pi19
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
        b4 = 0.0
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
        h4 = b4 + fv4 + fc4
    return (m0_0, m0_1, m0_2, m0_3, m0_4, m1_1, m1_2, m1_3, m1_4, m2_2, m2_3, m2_4, m3_3, m3_4,
            m4_4, h0, h1, h2, h3, h4)


@inline_kernel
def forward_dynamics_solve(terms, tau, out):
    """Fill ``out`` (5,) with ``M^-1 (tau - h)`` from ``forward_dynamics_terms``.

    By LDL^T without square roots; an M whose last column is one number I (a rotor last
    link: the paper's arm) by the reduced system of the other joints, (A - I 1 1^T) x =
    r - r_last, and x_last = r_last / I - sum(x), its Schur complement. M not positive
    definite (NaN included) gives NaN, as the generic kernel's Cholesky does.
    """
    (m0_0, m0_1, m0_2, m0_3, m0_4, m1_1, m1_2, m1_3, m1_4, m2_2, m2_3, m2_4, m3_3, m3_4, m4_4,
     h0, h1, h2, h3, h4) = terms
    r0 = tau[0] - h0
    r1 = tau[1] - h1
    r2 = tau[2] - h2
    r3 = tau[3] - h3
    r4 = tau[4] - h4
    # the last link a rotor: reduce to the first 4 joints
    if m0_4 == m4_4 and m1_4 == m4_4 and m2_4 == m4_4 and m3_4 == m4_4:
        if not m4_4 > 0.0:
            out[:] = math.nan
            return
        b0_0 = m0_0 - m4_4
        b0_1 = m0_1 - m4_4
        b0_2 = m0_2 - m4_4
        b0_3 = m0_3 - m4_4
        b1_1 = m1_1 - m4_4
        b1_2 = m1_2 - m4_4
        b1_3 = m1_3 - m4_4
        b2_2 = m2_2 - m4_4
        b2_3 = m2_3 - m4_4
        b3_3 = m3_3 - m4_4
        s0 = r0 - r4
        s1 = r1 - r4
        s2 = r2 - r4
        s3 = r3 - r4
        d0 = b0_0
        if not d0 > 0.0:
            out[:] = math.nan
            return
        u0 = 1.0/d0
        e1_0 = b0_1
        L1_0 = e1_0*u0
        e2_0 = b0_2
        L2_0 = e2_0*u0
        e3_0 = b0_3
        L3_0 = e3_0*u0
        d1 = b1_1 - L1_0*e1_0
        if not d1 > 0.0:
            out[:] = math.nan
            return
        u1 = 1.0/d1
        e2_1 = b1_2 - L2_0*e1_0
        L2_1 = e2_1*u1
        e3_1 = b1_3 - L3_0*e1_0
        L3_1 = e3_1*u1
        d2 = b2_2 - L2_0*e2_0 - L2_1*e2_1
        if not d2 > 0.0:
            out[:] = math.nan
            return
        u2 = 1.0/d2
        e3_2 = b2_3 - L3_0*e2_0 - L3_1*e2_1
        L3_2 = e3_2*u2
        d3 = b3_3 - L3_0*e3_0 - L3_1*e3_1 - L3_2*e3_2
        if not d3 > 0.0:
            out[:] = math.nan
            return
        u3 = 1.0/d3
        y0 = s0
        y1 = s1 - L1_0*y0
        y2 = s2 - L2_0*y0 - L2_1*y1
        y3 = s3 - L3_0*y0 - L3_1*y1 - L3_2*y2
        z3 = y3*u3
        z2 = y2*u2 - L3_2*z3
        z1 = y1*u1 - L2_1*z2 - L3_1*z3
        z0 = y0*u0 - L1_0*z1 - L2_0*z2 - L3_0*z3
        x0 = z0
        x1 = z1
        x2 = z2
        x3 = z3
        out[0] = x0
        out[1] = x1
        out[2] = x2
        out[3] = x3
        out[4] = r4/m4_4 - x0 - x1 - x2 - x3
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
    e4_0 = m0_4
    L4_0 = e4_0*u0
    d1 = m1_1 - L1_0*e1_0
    if not d1 > 0.0:
        out[:] = math.nan
        return
    u1 = 1.0/d1
    e2_1 = m1_2 - L2_0*e1_0
    L2_1 = e2_1*u1
    e3_1 = m1_3 - L3_0*e1_0
    L3_1 = e3_1*u1
    e4_1 = m1_4 - L4_0*e1_0
    L4_1 = e4_1*u1
    d2 = m2_2 - L2_0*e2_0 - L2_1*e2_1
    if not d2 > 0.0:
        out[:] = math.nan
        return
    u2 = 1.0/d2
    e3_2 = m2_3 - L3_0*e2_0 - L3_1*e2_1
    L3_2 = e3_2*u2
    e4_2 = m2_4 - L4_0*e2_0 - L4_1*e2_1
    L4_2 = e4_2*u2
    d3 = m3_3 - L3_0*e3_0 - L3_1*e3_1 - L3_2*e3_2
    if not d3 > 0.0:
        out[:] = math.nan
        return
    u3 = 1.0/d3
    e4_3 = m3_4 - L4_0*e3_0 - L4_1*e3_1 - L4_2*e3_2
    L4_3 = e4_3*u3
    d4 = m4_4 - L4_0*e4_0 - L4_1*e4_1 - L4_2*e4_2 - L4_3*e4_3
    if not d4 > 0.0:
        out[:] = math.nan
        return
    u4 = 1.0/d4
    y0 = r0
    y1 = r1 - L1_0*y0
    y2 = r2 - L2_0*y0 - L2_1*y1
    y3 = r3 - L3_0*y0 - L3_1*y1 - L3_2*y2
    y4 = r4 - L4_0*y0 - L4_1*y1 - L4_2*y2 - L4_3*y3
    z4 = y4*u4
    z3 = y3*u3 - L4_3*z4
    z2 = y2*u2 - L3_2*z3 - L4_2*z4
    z1 = y1*u1 - L2_1*z2 - L3_1*z3 - L4_1*z4
    z0 = y0*u0 - L1_0*z1 - L2_0*z2 - L3_0*z3 - L4_0*z4
    out[0] = z0
    out[1] = z1
    out[2] = z2
    out[3] = z3
    out[4] = z4


@inline_kernel
def forward_dynamics_ws(lengths, gravity, mode, eps, pi, q, qd, tau, ws, out):
    """Fill ``out`` (5,) with ``M^-1 (tau - V - G - F)`` (``ws`` unused)."""
    forward_dynamics_solve(forward_dynamics_terms(lengths, gravity, mode, eps, pi, q, qd), tau,
                           out)


@inline_kernel
def forward_dynamics_keep_ws(lengths, gravity, mode, eps, pi, q, qd, tau, ws, out, keep):
    """:func:`forward_dynamics_ws`, keeping its terms and (q, qd) in ``keep`` (7, 5).

    Rows 0-1 the state, row 2 a flag (1.0: kept), rows 3 on the terms.
    """
    terms = forward_dynamics_terms(lengths, gravity, mode, eps, pi, q, qd)
    for i in range(5):
        keep[0, i] = q[i]
        keep[1, i] = qd[i]
    keep[2, 0] = 1.0
    keep[3, 0] = terms[0]
    keep[3, 1] = terms[1]
    keep[3, 2] = terms[2]
    keep[3, 3] = terms[3]
    keep[3, 4] = terms[4]
    keep[4, 0] = terms[5]
    keep[4, 1] = terms[6]
    keep[4, 2] = terms[7]
    keep[4, 3] = terms[8]
    keep[4, 4] = terms[9]
    keep[5, 0] = terms[10]
    keep[5, 1] = terms[11]
    keep[5, 2] = terms[12]
    keep[5, 3] = terms[13]
    keep[5, 4] = terms[14]
    keep[6, 0] = terms[15]
    keep[6, 1] = terms[16]
    keep[6, 2] = terms[17]
    keep[6, 3] = terms[18]
    keep[6, 4] = terms[19]
    forward_dynamics_solve(terms, tau, out)


@inline_kernel
def forward_dynamics_reuse_ws(lengths, q, qd, tau, out, keep):
    """Fill ``out`` (5,) from the terms in ``keep`` if they are of (q, qd): True if so.

    Those of :func:`forward_dynamics_keep_ws`, bit for bit; else False, ``out``
    untouched (the caller computes them; ``lengths`` unused). The caller keeps them of
    the parameters it runs: it clears the flag when they change.
    """
    if keep[2, 0] != 1.0:
        return False
    for i in range(5):
        if not (same_number(keep[0, i], q[i]) and same_number(keep[1, i], qd[i])):
            return False
    forward_dynamics_solve((
                keep[3, 0], keep[3, 1], keep[3, 2], keep[3, 3], keep[3, 4], keep[4, 0],
                keep[4, 1], keep[4, 2], keep[4, 3], keep[4, 4], keep[5, 0], keep[5, 1],
                keep[5, 2], keep[5, 3], keep[5, 4], keep[6, 0], keep[6, 1], keep[6, 2],
                keep[6, 3], keep[6, 4]), tau, out)
    return True

