"""Closed-form dynamics of the 6-joint planar arm. GENERATED: do not edit.

Regenerate with ``python tools/generate_planar_closed.py`` (SymPy); the generic kernels of
:mod:`adaptarm.robots.planar` are the reference (``tests/test_planar_closed.py``).
"""

import math

from adaptarm.jit import inline_kernel
from adaptarm.robots.planar import coulomb, same_number


@inline_kernel
def mass_matrix_ws(lengths, pi, q, ws, out):
    """Fill ``out`` (6, 6) with M(q) of ``pi`` (``ws`` unused).

    Each link angle's cos and sin once (those M needs), M's upper triangle in closed
    form, mirrored. A last link without mass or first moment (a rotor: the paper's arm,
    and its estimate) takes a branch without the terms they multiply: the same sums less
    exact zeros, so the same numbers for finite inputs.
    """
    pi20 = pi[20]
    pi21 = pi[21]
    pi22 = pi[22]
    if pi20 != 0.0 or pi21 != 0.0 or pi22 != 0.0:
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
        phi += q[5]
        c5 = math.cos(phi)
        s5 = math.sin(phi)
        c0_1 = c0*c1 + s0*s1
        s0_1 = s1*c0 - c1*s0
        c0_2 = c0*c2 + s0*s2
        s0_2 = s2*c0 - c2*s0
        c0_3 = c0*c3 + s0*s3
        s0_3 = s3*c0 - c3*s0
        c0_4 = c0*c4 + s0*s4
        s0_4 = s4*c0 - c4*s0
        c0_5 = c0*c5 + s0*s5
        s0_5 = s5*c0 - c5*s0
        c1_2 = c1*c2 + s1*s2
        s1_2 = s2*c1 - c2*s1
        c1_3 = c1*c3 + s1*s3
        s1_3 = s3*c1 - c3*s1
        c1_4 = c1*c4 + s1*s4
        s1_4 = s4*c1 - c4*s1
        c1_5 = c1*c5 + s1*s5
        s1_5 = s5*c1 - c5*s1
        c2_3 = c2*c3 + s2*s3
        s2_3 = s3*c2 - c3*s2
        c2_4 = c2*c4 + s2*s4
        s2_4 = s4*c2 - c4*s2
        c2_5 = c2*c5 + s2*s5
        s2_5 = s5*c2 - c5*s2
        c3_4 = c3*c4 + s3*s4
        s3_4 = s4*c3 - c4*s3
        c3_5 = c3*c5 + s3*s5
        s3_5 = s5*c3 - c5*s3
        c4_5 = c4*c5 + s4*s5
        s4_5 = s5*c4 - c5*s4
        l0 = lengths[0]
        l1 = lengths[1]
        l2 = lengths[2]
        l3 = lengths[3]
        l4 = lengths[4]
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
        pi16 = pi[16]
        pi17 = pi[17]
        pi18 = pi[18]
        pi19 = pi[19]
        pi23 = pi[23]
        x0 = (l0*l0)
        x1 = l0*pi10*s0_2
        x2 = l0*pi14*s0_3
        x3 = l0*pi18*s0_4
        x4 = l0*pi22*s0_5
        x5 = l0*pi6*s0_1
        x6 = c0_1*l0
        x7 = pi5*x6
        x8 = c0_2*l0
        x9 = pi9*x8
        x10 = c0_3*l0
        x11 = pi13*x10
        x12 = c0_4*l0
        x13 = pi17*x12
        x14 = c0_5*l0*pi21
        x15 = l1*x6
        x16 = pi12*x15
        x17 = pi16*x15
        x18 = pi20*x15
        x19 = pi8*x15
        x20 = l2*x8
        x21 = pi12*x20
        x22 = pi16*x20
        x23 = pi20*x20
        x24 = l3*x10
        x25 = pi16*x24
        x26 = pi20*x24
        x27 = l4*pi20
        x28 = x12*x27
        x29 = (l1*l1)
        x30 = l1*pi10*s1_2
        x31 = l1*pi14*s1_3
        x32 = l1*pi18*s1_4
        x33 = l1*pi22*s1_5
        x34 = c1_2*l1
        x35 = pi9*x34
        x36 = c1_3*l1
        x37 = pi13*x36
        x38 = c1_4*l1
        x39 = pi17*x38
        x40 = c1_5*l1*pi21
        x41 = l2*x34
        x42 = pi12*x41
        x43 = pi16*x41
        x44 = pi20*x41
        x45 = l3*x36
        x46 = pi16*x45
        x47 = pi20*x45
        x48 = x27*x38
        x49 = (l2*l2)
        x50 = l2*pi14*s2_3
        x51 = l2*pi18*s2_4
        x52 = l2*pi22*s2_5
        x53 = c2_3*l2
        x54 = pi13*x53
        x55 = c2_4*l2
        x56 = pi17*x55
        x57 = c2_5*l2*pi21
        x58 = l3*x53
        x59 = pi16*x58
        x60 = pi20*x58
        x61 = x27*x55
        x62 = (l3*l3)
        x63 = l3*pi18*s3_4
        x64 = l3*pi22*s3_5
        x65 = c3_4*l3
        x66 = pi17*x65
        x67 = c3_5*l3*pi21
        x68 = x27*x65
        x69 = c4_5*l4*pi21
        x70 = l4*pi22*s4_5
        x71 = (l4*l4)*pi20 + pi19 + pi23 + 2.0*x69 - 2.0*x70
        x72 = pi15 + pi16*x62 + pi20*x62 - 2.0*x63 - 2.0*x64 + 2.0*x66 + 2.0*x67 + 2.0*x68 + x71
        x73 = (pi11 + pi12*x49 + pi16*x49 + pi20*x49 - 2.0*x50 - 2.0*x51 - 2.0*x52 + 2.0*x54 +
            2.0*x56 + 2.0*x57 + 2.0*x59 + 2.0*x60 + 2.0*x61 + x72)
        x74 = (pi12*x29 + pi16*x29 + pi20*x29 + pi7 + pi8*x29 - 2.0*x30 - 2.0*x31 - 2.0*x32 -
            2.0*x33 + 2.0*x35 + 2.0*x37 + 2.0*x39 + 2.0*x40 + 2.0*x42 + 2.0*x43 + 2.0*x44 + 2.0*x46
            + 2.0*x47 + 2.0*x48 + x73)
        x75 = x14 - x4
        x76 = x13 + x28 - x3 + x75
        x77 = x11 - x2 + x25 + x26 + x76
        x78 = -x1 + x21 + x22 + x23 + x77 + x9
        x79 = -x33 + x40
        x80 = -x32 + x39 + x48 + x79
        x81 = -x31 + x37 + x46 + x47 + x80
        x82 = -x30 + x35 + x42 + x43 + x44 + x73 + x81
        x83 = -x52 + x57
        x84 = -x51 + x56 + x61 + x83
        x85 = -x50 + x54 + x59 + x60 + x72 + x84
        x86 = x81 + x85
        x87 = -x64 + x67
        x88 = -x63 + x66 + x68 + x71 + x87
        x89 = x84 + x88
        x90 = x80 + x89
        x91 = pi23 + x69 - x70
        x92 = x87 + x91
        x93 = x83 + x92
        x94 = x79 + x93
        out[0, 0] = (pi12*x0 + pi16*x0 + pi20*x0 + pi3 + pi4*x0 + pi8*x0 - 2.0*x1 + 2.0*x11 +
            2.0*x13 + 2.0*x14 + 2.0*x16 + 2.0*x17 + 2.0*x18 + 2.0*x19 - 2.0*x2 + 2.0*x21 + 2.0*x22
            + 2.0*x23 + 2.0*x25 + 2.0*x26 + 2.0*x28 - 2.0*x3 - 2.0*x4 - 2.0*x5 + 2.0*x7 + x74 +
            2.0*x9)
        out[0, 1] = x16 + x17 + x18 + x19 - x5 + x7 + x74 + x78
        out[0, 2] = x78 + x82
        out[0, 3] = x77 + x86
        out[0, 4] = x76 + x90
        out[0, 5] = x75 + x94
        out[1, 1] = x74
        out[1, 2] = x82
        out[1, 3] = x86
        out[1, 4] = x90
        out[1, 5] = x94
        out[2, 2] = x73
        out[2, 3] = x85
        out[2, 4] = x89
        out[2, 5] = x93
        out[3, 3] = x72
        out[3, 4] = x88
        out[3, 5] = x92
        out[4, 4] = x71
        out[4, 5] = x91
        out[5, 5] = pi23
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
        l4 = lengths[4]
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
        pi16 = pi[16]
        pi17 = pi[17]
        pi18 = pi[18]
        pi19 = pi[19]
        pi23 = pi[23]
        x0 = (l0*l0)
        x1 = l0*pi10*s0_2
        x2 = l0*pi14*s0_3
        x3 = l0*pi18*s0_4
        x5 = l0*pi6*s0_1
        x6 = c0_1*l0
        x7 = pi5*x6
        x8 = c0_2*l0
        x9 = pi9*x8
        x10 = c0_3*l0
        x11 = pi13*x10
        x12 = c0_4*l0
        x13 = pi17*x12
        x15 = l1*x6
        x16 = pi12*x15
        x17 = pi16*x15
        x19 = pi8*x15
        x20 = l2*x8
        x21 = pi12*x20
        x22 = pi16*x20
        x24 = l3*x10
        x25 = pi16*x24
        x29 = (l1*l1)
        x30 = l1*pi10*s1_2
        x31 = l1*pi14*s1_3
        x32 = l1*pi18*s1_4
        x34 = c1_2*l1
        x35 = pi9*x34
        x36 = c1_3*l1
        x37 = pi13*x36
        x38 = c1_4*l1
        x39 = pi17*x38
        x41 = l2*x34
        x42 = pi12*x41
        x43 = pi16*x41
        x45 = l3*x36
        x46 = pi16*x45
        x49 = (l2*l2)
        x50 = l2*pi14*s2_3
        x51 = l2*pi18*s2_4
        x53 = c2_3*l2
        x54 = pi13*x53
        x55 = c2_4*l2
        x56 = pi17*x55
        x58 = l3*x53
        x59 = pi16*x58
        x62 = (l3*l3)
        x63 = l3*pi18*s3_4
        x65 = c3_4*l3
        x66 = pi17*x65
        x71 = pi19 + pi23
        x72 = pi15 + pi16*x62 - 2.0*x63 + 2.0*x66 + x71
        x73 = pi11 + pi12*x49 + pi16*x49 - 2.0*x50 - 2.0*x51 + 2.0*x54 + 2.0*x56 + 2.0*x59 + x72
        x74 = (pi12*x29 + pi16*x29 + pi7 + pi8*x29 - 2.0*x30 - 2.0*x31 - 2.0*x32 + 2.0*x35 +
            2.0*x37 + 2.0*x39 + 2.0*x42 + 2.0*x43 + 2.0*x46 + x73)
        x76 = x13 - x3
        x77 = x11 - x2 + x25 + x76
        x78 = -x1 + x21 + x22 + x77 + x9
        x80 = -x32 + x39
        x81 = -x31 + x37 + x46 + x80
        x82 = -x30 + x35 + x42 + x43 + x73 + x81
        x84 = -x51 + x56
        x85 = -x50 + x54 + x59 + x72 + x84
        x86 = x81 + x85
        x88 = -x63 + x66 + x71
        x89 = x84 + x88
        x90 = x80 + x89
        x91 = pi23
        x92 = x91
        x93 = x92
        x94 = x93
        out[0, 0] = (pi12*x0 + pi16*x0 + pi3 + pi4*x0 + pi8*x0 - 2.0*x1 + 2.0*x11 + 2.0*x13 +
            2.0*x16 + 2.0*x17 + 2.0*x19 - 2.0*x2 + 2.0*x21 + 2.0*x22 + 2.0*x25 - 2.0*x3 - 2.0*x5 +
            2.0*x7 + x74 + 2.0*x9)
        out[0, 1] = x16 + x17 + x19 - x5 + x7 + x74 + x78
        out[0, 2] = x78 + x82
        out[0, 3] = x77 + x86
        out[0, 4] = x76 + x90
        out[0, 5] = x94
        out[1, 1] = x74
        out[1, 2] = x82
        out[1, 3] = x86
        out[1, 4] = x90
        out[1, 5] = x94
        out[2, 2] = x73
        out[2, 3] = x85
        out[2, 4] = x89
        out[2, 5] = x93
        out[3, 3] = x72
        out[3, 4] = x88
        out[3, 5] = x92
        out[4, 4] = x71
        out[4, 5] = x91
        out[5, 5] = pi23
    out[1, 0] = out[0, 1]
    out[2, 0] = out[0, 2]
    out[3, 0] = out[0, 3]
    out[4, 0] = out[0, 4]
    out[5, 0] = out[0, 5]
    out[2, 1] = out[1, 2]
    out[3, 1] = out[1, 3]
    out[4, 1] = out[1, 4]
    out[5, 1] = out[1, 5]
    out[3, 2] = out[2, 3]
    out[4, 2] = out[2, 4]
    out[5, 2] = out[2, 5]
    out[4, 3] = out[3, 4]
    out[5, 3] = out[3, 5]
    out[5, 4] = out[4, 5]


@inline_kernel
def bias(lengths, gravity, pi, q, qd, out):
    """Fill ``out`` (6,) with ``C(q, qd) qd + G(q)`` of ``pi`` (no friction)."""
    l0 = lengths[0]
    l1 = lengths[1]
    l2 = lengths[2]
    l3 = lengths[3]
    l4 = lengths[4]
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
    pi20 = pi[20]
    pi21 = pi[21]
    pi22 = pi[22]
    qd0 = qd[0]
    qd1 = qd[1]
    qd2 = qd[2]
    qd3 = qd[3]
    qd4 = qd[4]
    qd5 = qd[5]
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
    phi += q[5]
    c5 = math.cos(phi)
    s5 = math.sin(phi)
    c0_1 = c0*c1 + s0*s1
    s0_1 = s1*c0 - c1*s0
    c0_2 = c0*c2 + s0*s2
    s0_2 = s2*c0 - c2*s0
    c0_3 = c0*c3 + s0*s3
    s0_3 = s3*c0 - c3*s0
    c0_4 = c0*c4 + s0*s4
    s0_4 = s4*c0 - c4*s0
    c0_5 = c0*c5 + s0*s5
    s0_5 = s5*c0 - c5*s0
    c1_2 = c1*c2 + s1*s2
    s1_2 = s2*c1 - c2*s1
    c1_3 = c1*c3 + s1*s3
    s1_3 = s3*c1 - c3*s1
    c1_4 = c1*c4 + s1*s4
    s1_4 = s4*c1 - c4*s1
    c1_5 = c1*c5 + s1*s5
    s1_5 = s5*c1 - c5*s1
    c2_3 = c2*c3 + s2*s3
    s2_3 = s3*c2 - c3*s2
    c2_4 = c2*c4 + s2*s4
    s2_4 = s4*c2 - c4*s2
    c2_5 = c2*c5 + s2*s5
    s2_5 = s5*c2 - c5*s2
    c3_4 = c3*c4 + s3*s4
    s3_4 = s4*c3 - c4*s3
    c3_5 = c3*c5 + s3*s5
    s3_5 = s5*c3 - c5*s3
    c4_5 = c4*c5 + s4*s5
    s4_5 = s5*c4 - c5*s4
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
    x12 = c0_5*pi22
    x13 = (qd5*qd5)
    x14 = l0*x13
    x15 = pi13*s0_3
    x16 = pi17*s0_4
    x17 = pi21*s0_5
    x18 = pi5*s0_1
    x19 = pi9*s0_2
    x20 = pi12*x1
    x21 = l1*s0_1
    x22 = x1*x21
    x23 = l2*s0_2
    x24 = x23*x5
    x25 = x1*x23
    x26 = l3*s0_3
    x27 = pi16*x26
    x28 = pi20*x26
    x29 = l4*pi20
    x30 = s0_4*x29
    x31 = 2.0*l0
    x32 = qd0*x31
    x33 = qd1*x32
    x34 = qd2*x3
    x35 = qd1*x31
    x36 = x32*x6
    x37 = x35*x6
    x38 = qd2*x31
    x39 = qd3*x38
    x40 = x32*x9
    x41 = x35*x9
    x42 = qd4*x9
    x43 = qd3*x31
    x44 = x12*x32
    x45 = x12*x35
    x46 = x12*x38
    x47 = x12*x43
    x48 = qd4*qd5
    x49 = x31*x48
    x50 = x15*x32
    x51 = x15*x35
    x52 = x16*x32
    x53 = x16*x35
    x54 = qd4*x16
    x55 = x17*x32
    x56 = x17*x35
    x57 = x17*x38
    x58 = x17*x43
    x59 = qd2*x19
    x60 = x21*x33
    x61 = pi12*x23
    x62 = qd2*x61
    x63 = pi16*x23
    x64 = qd2*x63
    x65 = pi20*x23
    x66 = qd2*x65
    x67 = x27*x32
    x68 = x27*x35
    x69 = x28*x32
    x70 = x28*x35
    x71 = x30*x32
    x72 = x30*x35
    x73 = qd4*x30
    x74 = g*pi14*s3
    x75 = g*pi18*s4
    x76 = g*pi22*s5
    x77 = l2*x7
    x78 = c2_3*pi14
    x79 = c2_4*pi18
    x80 = l2*x10
    x81 = c2_5*pi22
    x82 = l2*x13
    x83 = l3*x10
    x84 = c3_4*pi18
    x85 = x83*x84
    x86 = c3_5*pi22
    x87 = x83*x86
    x88 = l3*x13
    x89 = x86*x88
    x90 = l4*x13
    x91 = c4_5*pi22
    x92 = x90*x91
    x93 = pi13*s2_3
    x94 = pi17*s2_4
    x95 = pi21*s2_5
    x96 = pi17*s3_4
    x97 = x83*x96
    x98 = pi21*s3_5
    x99 = x83*x98
    x100 = x88*x98
    x101 = pi21*s4_5
    x102 = x101*x90
    x103 = l3*s2_3
    x104 = x103*x77
    x105 = s2_4*x29
    x106 = s3_4*x29
    x107 = x106*x83
    x108 = 2.0*qd0
    x109 = l2*x78
    x110 = qd3*x109
    x111 = 2.0*qd1
    x112 = 2.0*qd2
    x113 = qd3*x112
    x114 = l2*x79
    x115 = x108*x114
    x116 = x111*x114
    x117 = qd4*x114
    x118 = 2.0*qd3
    x119 = l2*x81
    x120 = x108*x119
    x121 = x111*x119
    x122 = x112*x119
    x123 = x118*x119
    x124 = 2.0*x48
    x125 = l3*x84
    x126 = qd4*x125
    x127 = x108*x126
    x128 = x111*x126
    x129 = x112*x126
    x130 = x118*x126
    x131 = l3*x86
    x132 = x108*x131
    x133 = qd4*x132
    x134 = qd5*x132
    x135 = x111*x131
    x136 = qd4*x135
    x137 = qd5*x135
    x138 = x112*x131
    x139 = qd4*x138
    x140 = qd5*x138
    x141 = x118*x131
    x142 = qd4*x141
    x143 = qd5*x141
    x144 = x124*x131
    x145 = l4*x91
    x146 = qd5*x145
    x147 = x108*x146
    x148 = x111*x146
    x149 = x112*x146
    x150 = x118*x146
    x151 = x124*x145
    x152 = l2*x93
    x153 = qd3*x152
    x154 = l2*x94
    x155 = x108*x154
    x156 = x111*x154
    x157 = qd4*x154
    x158 = l2*x95
    x159 = x108*x158
    x160 = x111*x158
    x161 = x112*x158
    x162 = x118*x158
    x163 = l3*x96
    x164 = qd4*x163
    x165 = x108*x164
    x166 = x111*x164
    x167 = x112*x164
    x168 = x118*x164
    x169 = l3*x98
    x170 = x108*x169
    x171 = qd4*x170
    x172 = qd5*x170
    x173 = x111*x169
    x174 = qd4*x173
    x175 = qd5*x173
    x176 = x112*x169
    x177 = qd4*x176
    x178 = qd5*x176
    x179 = x118*x169
    x180 = qd4*x179
    x181 = qd5*x179
    x182 = x124*x169
    x183 = l4*x101
    x184 = qd5*x183
    x185 = x108*x184
    x186 = x111*x184
    x187 = x112*x184
    x188 = x118*x184
    x189 = x124*x183
    x190 = l2*x103
    x191 = pi16*x190
    x192 = qd3*x191
    x193 = pi20*x190
    x194 = qd3*x193
    x195 = l2*x105
    x196 = x108*x195
    x197 = x111*x195
    x198 = qd4*x195
    x199 = l3*x106
    x200 = qd4*x199
    x201 = x108*x200
    x202 = x111*x200
    x203 = x112*x200
    x204 = x118*x200
    x205 = (-c2*g*l2*pi12 - c2*g*l2*pi16 - c2*g*l2*pi20 - c2*g*pi9 - c3*g*l3*pi16 - c3*g*l3*pi20 -
        c3*g*pi13 - c4*g*l4*pi20 - c4*g*pi17 - c5*g*pi21 + g*pi10*s2 + pi16*x104 + pi20*x104 +
        qd3*x115 + qd3*x116 + qd3*x120 + qd3*x121 + qd3*x155 + qd3*x156 + qd3*x159 + qd3*x160 +
        qd3*x196 + qd3*x197 + qd4*x115 + qd4*x116 + qd4*x120 + qd4*x121 + qd4*x122 + qd4*x123 +
        qd4*x155 + qd4*x156 + qd4*x159 + qd4*x160 + qd4*x161 + qd4*x162 + qd4*x196 + qd4*x197 +
        qd5*x120 + qd5*x121 + qd5*x122 + qd5*x123 + qd5*x159 + qd5*x160 + qd5*x161 + qd5*x162 +
        x100 + x102 + x105*x77 + x105*x80 + x107 + x108*x110 + x108*x153 + x108*x192 + x108*x194 +
        x109*x113 + x110*x111 + x111*x153 + x111*x192 + x111*x194 + x112*x117 + x112*x157 +
        x112*x198 + x113*x114 + x113*x119 + x113*x152 + x113*x154 + x113*x158 + x113*x191 +
        x113*x193 + x113*x195 + x117*x118 + x118*x157 + x118*x198 + x119*x124 + x124*x158 + x127 +
        x128 + x129 + x130 + x133 + x134 + x136 + x137 + x139 + x140 + x142 + x143 + x144 + x147 +
        x148 + x149 + x150 + x151 + x165 + x166 + x167 + x168 + x171 + x172 + x174 + x175 + x177 +
        x178 + x180 + x181 + x182 + x185 + x186 + x187 + x188 + x189 + x201 + x202 + x203 + x204 +
        x74 + x75 + x76 + x77*x78 + x77*x79 + x77*x81 + x77*x93 + x77*x94 + x77*x95 + x79*x80 +
        x80*x81 + x80*x94 + x80*x95 + x81*x82 + x82*x95 + x85 + x87 + x89 + x92 + x97 + x99)
    x206 = l1*x4
    x207 = c1_2*pi10
    x208 = c1_3*pi14
    x209 = l1*x7
    x210 = c1_4*pi18
    x211 = l1*x10
    x212 = c1_5*pi22
    x213 = l1*x13
    x214 = pi13*s1_3
    x215 = pi17*s1_4
    x216 = pi21*s1_5
    x217 = pi9*s1_2
    x218 = l2*s1_2
    x219 = x206*x218
    x220 = l3*s1_3
    x221 = pi16*x220
    x222 = pi20*x220
    x223 = s1_4*x29
    x224 = l1*qd2*x207
    x225 = l1*x208
    x226 = x108*x225
    x227 = x111*x225
    x228 = l1*x210
    x229 = x108*x228
    x230 = x111*x228
    x231 = qd4*x228
    x232 = l1*x212
    x233 = x108*x232
    x234 = x111*x232
    x235 = x112*x232
    x236 = x118*x232
    x237 = l1*x214
    x238 = x108*x237
    x239 = x111*x237
    x240 = l1*x215
    x241 = x108*x240
    x242 = x111*x240
    x243 = qd4*x240
    x244 = l1*x216
    x245 = x108*x244
    x246 = x111*x244
    x247 = x112*x244
    x248 = x118*x244
    x249 = l1*qd2*x217
    x250 = l1*x218
    x251 = pi12*qd2*x250
    x252 = pi16*qd2*x250
    x253 = pi20*qd2*x250
    x254 = l1*x221
    x255 = x108*x254
    x256 = x111*x254
    x257 = l1*x222
    x258 = x108*x257
    x259 = x111*x257
    x260 = l1*x223
    x261 = x108*x260
    x262 = x111*x260
    x263 = qd4*x260
    x264 = (-c1*g*l1*pi12 - c1*g*l1*pi16 - c1*g*l1*pi20 - c1*g*l1*pi8 - c1*g*pi5 + g*pi6*s1 +
        pi12*x219 + pi16*x219 + pi20*x219 + qd2*x226 + qd2*x227 + qd2*x229 + qd2*x230 + qd2*x233 +
        qd2*x234 + qd2*x238 + qd2*x239 + qd2*x241 + qd2*x242 + qd2*x245 + qd2*x246 + qd2*x255 +
        qd2*x256 + qd2*x258 + qd2*x259 + qd2*x261 + qd2*x262 + qd3*x226 + qd3*x227 + qd3*x229 +
        qd3*x230 + qd3*x233 + qd3*x234 + qd3*x238 + qd3*x239 + qd3*x241 + qd3*x242 + qd3*x245 +
        qd3*x246 + qd3*x255 + qd3*x256 + qd3*x258 + qd3*x259 + qd3*x261 + qd3*x262 + qd4*x229 +
        qd4*x230 + qd4*x233 + qd4*x234 + qd4*x235 + qd4*x236 + qd4*x241 + qd4*x242 + qd4*x245 +
        qd4*x246 + qd4*x247 + qd4*x248 + qd4*x261 + qd4*x262 + qd5*x233 + qd5*x234 + qd5*x235 +
        qd5*x236 + qd5*x245 + qd5*x246 + qd5*x247 + qd5*x248 + x108*x224 + x108*x249 + x108*x251 +
        x108*x252 + x108*x253 + x111*x224 + x111*x249 + x111*x251 + x111*x252 + x111*x253 +
        x112*x231 + x112*x243 + x112*x263 + x113*x225 + x113*x228 + x113*x232 + x113*x237 +
        x113*x240 + x113*x244 + x113*x254 + x113*x257 + x113*x260 + x118*x231 + x118*x243 +
        x118*x263 + x124*x232 + x124*x244 + x206*x207 + x206*x208 + x206*x210 + x206*x212 +
        x206*x214 + x206*x215 + x206*x216 + x206*x217 + x206*x221 + x206*x222 + x206*x223 +
        x208*x209 + x209*x210 + x209*x212 + x209*x214 + x209*x215 + x209*x216 + x209*x221 +
        x209*x222 + x209*x223 + x210*x211 + x211*x212 + x211*x215 + x211*x216 + x211*x223 +
        x212*x213 + x213*x216)
    x265 = (qd0*qd0)
    x266 = (-c0_2*l0*pi10*x265 - c0_3*l0*pi14*x265 - c0_4*l0*pi18*x265 - c0_5*l0*pi22*x265 -
        l0*l2*pi12*s0_2*x265 - l0*l2*pi16*s0_2*x265 - l0*l2*pi20*s0_2*x265 - l0*l3*pi16*s0_3*x265 -
        l0*l3*pi20*s0_3*x265 - l0*l4*pi20*s0_4*x265 - l0*pi13*s0_3*x265 - l0*pi17*s0_4*x265 -
        l0*pi21*s0_5*x265 - l0*pi9*s0_2*x265 + x205)
    x267 = c3*g
    x268 = l0*x265
    x269 = l3*x267
    x270 = qd1*x108
    x271 = qd2*x109
    x272 = qd2*x152
    x273 = qd2*x191
    x274 = qd2*x193
    x275 = (c5*g*pi21 + qd1*x120 + qd1*x159 + qd1*x233 + qd1*x245 + qd2*x120 + qd2*x121 + qd2*x159
        + qd2*x160 + x0*x119 + x0*x158 + x0*x232 + x0*x244 + x119*x265 + x119*x4 + x12*x268 +
        x158*x265 + x158*x4 + x17*x268 + x232*x265 + x244*x265 - x76)
    x276 = c4*g
    x277 = (pi17*x276 + qd1*x115 + qd1*x155 + qd1*x229 + qd1*x241 + qd2*x115 + qd2*x116 + qd2*x155
        + qd2*x156 + qd2*x196 + qd2*x197 + x0*x114 + x0*x154 + x0*x195 + x0*x228 + x0*x240 +
        x0*x260 - x102 + x114*x265 + x114*x4 - x147 - x148 - x149 - x150 - x151 + x154*x265 +
        x154*x4 + x16*x268 - x185 - x186 - x187 - x188 - x189 + x195*x265 + x195*x270 + x195*x4 +
        x228*x265 + x240*x265 + x260*x265 + x260*x270 + x268*x30 + x268*x9 + x276*x29 - x75 - x92)
    x278 = x108*x125
    x279 = x111*x125
    x280 = x108*x163
    x281 = x111*x163
    x282 = x108*x199
    x283 = x111*x199
    x284 = (qd1*x132 + qd1*x170 + qd2*x132 + qd2*x135 + qd2*x170 + qd2*x173 + qd3*x132 + qd3*x135 +
        qd3*x170 + qd3*x173 + x0*x131 + x0*x169 + x113*x131 + x113*x169 + x131*x265 + x131*x4 +
        x131*x7 + x169*x265 + x169*x4 + x169*x7 + x275)
    x285 = x108*x145
    x286 = x111*x145
    x287 = qd4*x145
    x288 = x108*x183
    x289 = x111*x183
    x290 = qd4*x183
    out[0] = (c0*g*l0*pi12 + c0*g*l0*pi16 + c0*g*l0*pi20 + c0*g*l0*pi4 + c0*g*l0*pi8 + c0*g*pi1 -
        g*pi2*s0 - pi12*x24 - pi12*x60 - pi16*x22 - pi16*x24 - pi16*x25 - pi16*x60 - pi20*x22 -
        pi20*x24 - pi20*x25 - pi20*x60 - pi8*x22 - pi8*x60 - qd2*x36 - qd2*x37 - qd2*x40 - qd2*x41
        - qd2*x44 - qd2*x45 - qd2*x50 - qd2*x51 - qd2*x52 - qd2*x53 - qd2*x55 - qd2*x56 - qd2*x67 -
        qd2*x68 - qd2*x69 - qd2*x70 - qd2*x71 - qd2*x72 - qd3*x36 - qd3*x37 - qd3*x40 - qd3*x41 -
        qd3*x44 - qd3*x45 - qd3*x50 - qd3*x51 - qd3*x52 - qd3*x53 - qd3*x55 - qd3*x56 - qd3*x67 -
        qd3*x68 - qd3*x69 - qd3*x70 - qd3*x71 - qd3*x72 - qd4*x40 - qd4*x41 - qd4*x44 - qd4*x45 -
        qd4*x46 - qd4*x47 - qd4*x52 - qd4*x53 - qd4*x55 - qd4*x56 - qd4*x57 - qd4*x58 - qd4*x71 -
        qd4*x72 - qd5*x44 - qd5*x45 - qd5*x46 - qd5*x47 - qd5*x55 - qd5*x56 - qd5*x57 - qd5*x58 -
        x1*x12 - x1*x15 - x1*x16 - x1*x17 - x1*x18 - x1*x19 - x1*x2 - x1*x27 - x1*x28 - x1*x3 -
        x1*x30 - x1*x6 - x1*x9 - x11*x12 - x11*x16 - x11*x17 - x11*x30 - x11*x9 - x12*x14 - x12*x33
        - x12*x39 - x12*x49 - x12*x5 - x12*x8 - x14*x17 - x15*x33 - x15*x39 - x15*x5 - x15*x8 -
        x16*x33 - x16*x39 - x16*x5 - x16*x8 - x17*x33 - x17*x39 - x17*x49 - x17*x5 - x17*x8 -
        x18*x33 - x19*x33 - x19*x5 - x2*x33 - x20*x21 - x20*x23 - x205 - x264 - x27*x33 - x27*x39 -
        x27*x5 - x27*x8 - x28*x33 - x28*x39 - x28*x5 - x28*x8 - x3*x33 - x3*x5 - x30*x33 - x30*x39
        - x30*x5 - x30*x8 - x32*x34 - x32*x59 - x32*x62 - x32*x64 - x32*x66 - x33*x6 - x33*x61 -
        x33*x63 - x33*x65 - x33*x9 - x34*x35 - x35*x59 - x35*x62 - x35*x64 - x35*x66 - x38*x42 -
        x38*x54 - x38*x73 - x39*x6 - x39*x9 - x42*x43 - x43*x54 - x43*x73 - x5*x6 - x5*x9 - x6*x8 -
        x8*x9)
    out[1] = (c0_1*l0*pi6*x265 + l0*l1*pi12*s0_1*x265 + l0*l1*pi16*s0_1*x265 + l0*l1*pi20*s0_1*x265
        + l0*l1*pi8*s0_1*x265 + l0*pi5*s0_1*x265 - x264 - x266)
    out[2] = (2.0*c1_2*l1*pi10*qd0*qd1 + c1_2*l1*pi10*x0 + c1_2*l1*pi10*x265 +
        2.0*c1_3*l1*pi14*qd0*qd1 + c1_3*l1*pi14*x0 + c1_3*l1*pi14*x265 + 2.0*c1_4*l1*pi18*qd0*qd1 +
        c1_4*l1*pi18*x0 + c1_4*l1*pi18*x265 + 2.0*c1_5*l1*pi22*qd0*qd1 + c1_5*l1*pi22*x0 +
        c1_5*l1*pi22*x265 + 2.0*l1*l2*pi12*qd0*qd1*s1_2 + l1*l2*pi12*s1_2*x0 + l1*l2*pi12*s1_2*x265
        + 2.0*l1*l2*pi16*qd0*qd1*s1_2 + l1*l2*pi16*s1_2*x0 + l1*l2*pi16*s1_2*x265 +
        2.0*l1*l2*pi20*qd0*qd1*s1_2 + l1*l2*pi20*s1_2*x0 + l1*l2*pi20*s1_2*x265 +
        2.0*l1*l3*pi16*qd0*qd1*s1_3 + l1*l3*pi16*s1_3*x0 + l1*l3*pi16*s1_3*x265 +
        2.0*l1*l3*pi20*qd0*qd1*s1_3 + l1*l3*pi20*s1_3*x0 + l1*l3*pi20*s1_3*x265 +
        2.0*l1*l4*pi20*qd0*qd1*s1_4 + l1*l4*pi20*s1_4*x0 + l1*l4*pi20*s1_4*x265 +
        2.0*l1*pi13*qd0*qd1*s1_3 + l1*pi13*s1_3*x0 + l1*pi13*s1_3*x265 + 2.0*l1*pi17*qd0*qd1*s1_4 +
        l1*pi17*s1_4*x0 + l1*pi17*s1_4*x265 + 2.0*l1*pi21*qd0*qd1*s1_5 + l1*pi21*s1_5*x0 +
        l1*pi21*s1_5*x265 + 2.0*l1*pi9*qd0*qd1*s1_2 + l1*pi9*s1_2*x0 + l1*pi9*s1_2*x265 - x266)
    out[3] = (pi13*x267 + pi16*x269 + pi20*x269 + qd1*x226 + qd1*x238 + x0*x109 + x0*x152 + x0*x191
        + x0*x193 + x0*x225 + x0*x237 + x0*x254 + x0*x257 - x100 - x107 + x108*x271 + x108*x272 +
        x108*x273 + x108*x274 + x109*x265 + x109*x270 + x109*x4 + x111*x271 + x111*x272 + x111*x273
        + x111*x274 - x127 - x128 - x129 - x130 - x133 - x134 - x136 - x137 - x139 - x140 - x142 -
        x143 - x144 + x15*x268 + x152*x265 + x152*x270 + x152*x4 - x165 - x166 - x167 - x168 - x171
        - x172 - x174 - x175 - x177 - x178 - x180 - x181 - x182 + x191*x265 + x191*x270 + x191*x4 +
        x193*x265 + x193*x270 + x193*x4 - x201 - x202 - x203 - x204 + x225*x265 + x237*x265 +
        x254*x265 + x254*x270 + x257*x265 + x257*x270 + x268*x27 + x268*x28 + x268*x6 + x275 + x277
        - x74 - x85 - x87 - x89 - x97 - x99)
    out[4] = (qd2*x278 + qd2*x279 + qd2*x280 + qd2*x281 + qd2*x282 + qd2*x283 + qd3*x278 + qd3*x279
        + qd3*x280 + qd3*x281 + qd3*x282 + qd3*x283 + x0*x125 + x0*x163 + x0*x199 + x113*x125 +
        x113*x163 + x113*x199 + x125*x265 + x125*x270 + x125*x4 + x125*x7 + x163*x265 + x163*x270 +
        x163*x4 + x163*x7 + x199*x265 + x199*x270 + x199*x4 + x199*x7 + x277 + x284)
    out[5] = (qd2*x285 + qd2*x286 + qd2*x288 + qd2*x289 + qd3*x285 + qd3*x286 + qd3*x288 + qd3*x289
        + qd4*x285 + qd4*x286 + qd4*x288 + qd4*x289 + x0*x145 + x0*x183 + x10*x145 + x10*x183 +
        x112*x287 + x112*x290 + x113*x145 + x113*x183 + x118*x287 + x118*x290 + x145*x265 +
        x145*x270 + x145*x4 + x145*x7 + x183*x265 + x183*x270 + x183*x4 + x183*x7 + x284)


@inline_kernel
def regressor_rigid(lengths, gravity, q, qd, qd_r, qdd, out):
    """Columns 0 .. 23 of the regressor ``Y(q, qd, qd_r, qdd)``, into ``out`` (6, 36)."""
    l0 = lengths[0]
    l1 = lengths[1]
    l2 = lengths[2]
    l3 = lengths[3]
    l4 = lengths[4]
    g = gravity
    qd0 = qd[0]
    qd1 = qd[1]
    qd2 = qd[2]
    qd3 = qd[3]
    qd4 = qd[4]
    qd5 = qd[5]
    qdr0 = qd_r[0]
    qdr1 = qd_r[1]
    qdr2 = qd_r[2]
    qdr3 = qd_r[3]
    qdr4 = qd_r[4]
    qdr5 = qd_r[5]
    qdd0 = qdd[0]
    qdd1 = qdd[1]
    qdd2 = qdd[2]
    qdd3 = qdd[3]
    qdd4 = qdd[4]
    qdd5 = qdd[5]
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
    phi += q[5]
    c5 = math.cos(phi)
    s5 = math.sin(phi)
    c0_1 = c0*c1 + s0*s1
    s0_1 = s1*c0 - c1*s0
    c0_2 = c0*c2 + s0*s2
    s0_2 = s2*c0 - c2*s0
    c0_3 = c0*c3 + s0*s3
    s0_3 = s3*c0 - c3*s0
    c0_4 = c0*c4 + s0*s4
    s0_4 = s4*c0 - c4*s0
    c0_5 = c0*c5 + s0*s5
    s0_5 = s5*c0 - c5*s0
    c1_2 = c1*c2 + s1*s2
    s1_2 = s2*c1 - c2*s1
    c1_3 = c1*c3 + s1*s3
    s1_3 = s3*c1 - c3*s1
    c1_4 = c1*c4 + s1*s4
    s1_4 = s4*c1 - c4*s1
    c1_5 = c1*c5 + s1*s5
    s1_5 = s5*c1 - c5*s1
    c2_3 = c2*c3 + s2*s3
    s2_3 = s3*c2 - c3*s2
    c2_4 = c2*c4 + s2*s4
    s2_4 = s4*c2 - c4*s2
    c2_5 = c2*c5 + s2*s5
    s2_5 = s5*c2 - c5*s2
    c3_4 = c3*c4 + s3*s4
    s3_4 = s4*c3 - c4*s3
    c3_5 = c3*c5 + s3*s5
    s3_5 = s5*c3 - c5*s3
    c4_5 = c4*c5 + s4*s5
    s4_5 = s5*c4 - c5*s4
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
    x182 = (-c1*g*l1 - 2.0*c1_2*l1*l2*qdd0 - 2.0*c1_2*l1*l2*qdd1 - c1_2*l1*l2*qdd2 -
        2.0*c1_3*l1*l3*qdd0 - 2.0*c1_3*l1*l3*qdd1 - c1_3*l1*l3*qdd2 - c1_3*l1*l3*qdd3 - c2*g*l2 -
        2.0*c2_3*l2*l3*qdd0 - 2.0*c2_3*l2*l3*qdd1 - 2.0*c2_3*l2*l3*qdd2 - c2_3*l2*l3*qdd3 - c3*g*l3
        - qdd0*x162 - qdd0*x22 - qdd0*x61 - qdd1*x162 - qdd1*x22 - qdd1*x61 - qdd2*x162 - qdd2*x61
        - qdd3*x162 + x163 + x164 + x165 + x166 + x167 + x168 + x169 + x170 + x171 + x172 + x173 +
        x174 + x175 + x176 + x177 + x178 + x179 + x180 + x181 + x82 + x83 + x84 + x85 + x86)
    x183 = (-c0*g*l0 - 2.0*c0_1*l0*l1*qdd0 - c0_1*l0*l1*qdd1 - 2.0*c0_2*l0*l2*qdd0 -
        c0_2*l0*l2*qdd1 - c0_2*l0*l2*qdd2 - 2.0*c0_3*l0*l3*qdd0 - c0_3*l0*l3*qdd1 - c0_3*l0*l3*qdd2
        - c0_3*l0*l3*qdd3 + l3*x100 + l3*x101 + l3*x102 + l3*x104 + l3*x105 + l3*x106 + l3*x107 +
        l3*x89 + l3*x90 + l3*x92 + l3*x94 + l3*x95 + l3*x96 + l3*x97 + l3*x99 - qdd0*x17 + x182 +
        x19 + x20 + x21 + x70 + x71 + x72 + x73 + x74 + x75 + x76 + x77)
    x184 = l0*s0_4
    x185 = x184*x7
    x186 = x184*x38
    x187 = x126*x184
    x188 = qdr4*x184
    x189 = qd0*x188
    x190 = qd1*x184
    x191 = qdr0*x190
    x192 = qdr1*x190
    x193 = qdr2*x190
    x194 = qdr3*x190
    x195 = qd1*x188
    x196 = qd2*x184
    x197 = qdr0*x196
    x198 = qdr1*x196
    x199 = qdr2*x196
    x200 = qdr3*x196
    x201 = qd2*x188
    x202 = qd3*x184
    x203 = qdr0*x202
    x204 = qdr1*x202
    x205 = qdr2*x202
    x206 = qdr3*x202
    x207 = qd3*x188
    x208 = qd4*x184
    x209 = qdr0*x208
    x210 = qdr1*x208
    x211 = qdr2*x208
    x212 = qdr3*x208
    x213 = qd4*x188
    x214 = l2*s2_4
    x215 = x126*x214
    x216 = qdr4*x214
    x217 = qd0*x216
    x218 = qdr3*x214
    x219 = qd1*x218
    x220 = qd1*x216
    x221 = qd2*x218
    x222 = qd2*x216
    x223 = qd3*x214
    x224 = qdr0*x223
    x225 = qdr1*x223
    x226 = qdr2*x223
    x227 = qd3*x218
    x228 = qd3*x216
    x229 = qd4*x214
    x230 = qdr0*x229
    x231 = qdr1*x229
    x232 = qdr2*x229
    x233 = qd4*x218
    x234 = qd4*x216
    x235 = l3*s3_4
    x236 = qd0*qdr4
    x237 = x235*x236
    x238 = qdr4*x235
    x239 = qd1*x238
    x240 = qd2*x238
    x241 = qd3*x238
    x242 = qd4*x235
    x243 = qdr0*x242
    x244 = qdr1*x242
    x245 = qdr2*x242
    x246 = qdr3*x242
    x247 = qd4*x238
    x248 = (-2.0*c2_4*l2*qdd0 - 2.0*c2_4*l2*qdd1 - 2.0*c2_4*l2*qdd2 - c2_4*l2*qdd3 - c2_4*l2*qdd4 -
        2.0*c3_4*l3*qdd0 - 2.0*c3_4*l3*qdd1 - 2.0*c3_4*l3*qdd2 - 2.0*c3_4*l3*qdd3 - c3_4*l3*qdd4 -
        c4*g + x215 + x217 + x219 + x220 + x221 + x222 + x224 + x225 + x226 + x227 + x228 + x230 +
        x231 + x232 + x233 + x234 + x237 + x239 + x240 + x241 + x243 + x244 + x245 + x246 + x247)
    x249 = l1*s1_4
    x250 = x249*x38
    x251 = x126*x249
    x252 = qdr4*x249
    x253 = qd0*x252
    x254 = qd1*x249
    x255 = qdr2*x254
    x256 = qdr3*x254
    x257 = qd1*x252
    x258 = qd2*x249
    x259 = qdr0*x258
    x260 = qdr1*x258
    x261 = qdr2*x258
    x262 = qdr3*x258
    x263 = qd2*x252
    x264 = qd3*x249
    x265 = qdr0*x264
    x266 = qdr1*x264
    x267 = qdr2*x264
    x268 = qdr3*x264
    x269 = qd3*x252
    x270 = qd4*x249
    x271 = qdr0*x270
    x272 = qdr1*x270
    x273 = qdr2*x270
    x274 = qdr3*x270
    x275 = qd4*x252
    x276 = (-2.0*c1_4*l1*qdd0 - 2.0*c1_4*l1*qdd1 - c1_4*l1*qdd2 - c1_4*l1*qdd3 - c1_4*l1*qdd4 +
        x250 + x251 + x253 + x255 + x256 + x257 + x259 + x260 + x261 + x262 + x263 + x265 + x266 +
        x267 + x268 + x269 + x271 + x272 + x273 + x274 + x275)
    x277 = l0*qdd4
    x278 = s0_4*x1
    x279 = c0_4*l0
    x280 = qd1*x279
    x281 = qd2*x279
    x282 = qd3*x279
    x283 = qd4*x279
    x284 = g*s4
    x285 = l3*qdd4
    x286 = l3*qdd0
    x287 = s3_4*x286
    x288 = l3*qdd1
    x289 = s3_4*x288
    x290 = l3*qdd2
    x291 = s3_4*x290
    x292 = l3*qdd3
    x293 = s3_4*x292
    x294 = c3_4*l3
    x295 = qdr4*x294
    x296 = qd4*x294
    x297 = (qd1*x295 + qd2*x295 + qd3*x295 + qd4*x295 + qdr0*x296 + qdr1*x296 + qdr2*x296 +
        qdr3*x296 + s3_4*x285 + x236*x294 + x284 + 2.0*x287 + 2.0*x289 + 2.0*x291 + 2.0*x293)
    x298 = l1*qdd4
    x299 = s1_4*x53
    x300 = s1_4*x18
    x301 = c1_4*l1
    x302 = qd1*x301
    x303 = qd2*x301
    x304 = qd3*x301
    x305 = qd4*x301
    x306 = l2*qdd4
    x307 = s2_4*x145
    x308 = s2_4*x67
    x309 = s2_4*x68
    x310 = c2_4*l2
    x311 = qd1*x310
    x312 = qd2*x310
    x313 = qd3*x310
    x314 = qd4*x310
    x315 = (qdr0*x313 + qdr0*x314 + qdr1*x313 + qdr1*x314 + qdr2*x313 + qdr2*x314 + qdr3*x311 +
        qdr3*x312 + qdr3*x313 + qdr3*x314 + qdr4*x311 + qdr4*x312 + qdr4*x313 + qdr4*x314 +
        s2_4*x144 + s2_4*x306 + x126*x310 + x236*x310 + 2.0*x307 + 2.0*x308 + 2.0*x309)
    x316 = (qdr0*x303 + qdr0*x304 + qdr0*x305 + qdr1*x303 + qdr1*x304 + qdr1*x305 + qdr2*x302 +
        qdr2*x303 + qdr2*x304 + qdr2*x305 + qdr3*x302 + qdr3*x303 + qdr3*x304 + qdr3*x305 +
        qdr4*x302 + qdr4*x303 + qdr4*x304 + qdr4*x305 + s1_4*x153 + s1_4*x298 + s1_4*x52 +
        x126*x301 + x236*x301 + 2.0*x299 + 2.0*x300 + x301*x38 + x315)
    x317 = qdd4 + x161
    x318 = (l4*l4)
    x319 = l4*x215
    x320 = l4*x217
    x321 = l4*x219
    x322 = l4*x220
    x323 = l4*x221
    x324 = l4*x222
    x325 = l4*x224
    x326 = l4*x225
    x327 = l4*x226
    x328 = l4*x227
    x329 = l4*x228
    x330 = l4*x230
    x331 = l4*x231
    x332 = l4*x232
    x333 = l4*x233
    x334 = l4*x234
    x335 = l4*x237
    x336 = l4*x239
    x337 = l4*x240
    x338 = l4*x241
    x339 = l4*x243
    x340 = l4*x244
    x341 = l4*x245
    x342 = l4*x246
    x343 = l4*x247
    x344 = (-2.0*c1_4*l1*l4*qdd0 - 2.0*c1_4*l1*l4*qdd1 - c1_4*l1*l4*qdd2 - c1_4*l1*l4*qdd3 -
        c1_4*l1*l4*qdd4 - 2.0*c2_4*l2*l4*qdd0 - 2.0*c2_4*l2*l4*qdd1 - 2.0*c2_4*l2*l4*qdd2 -
        c2_4*l2*l4*qdd3 - c2_4*l2*l4*qdd4 - 2.0*c3_4*l3*l4*qdd0 - 2.0*c3_4*l3*l4*qdd1 -
        2.0*c3_4*l3*l4*qdd2 - 2.0*c3_4*l3*l4*qdd3 - c3_4*l3*l4*qdd4 - c4*g*l4 + l4*x250 + l4*x251 +
        l4*x253 + l4*x255 + l4*x256 + l4*x257 + l4*x259 + l4*x260 + l4*x261 + l4*x262 + l4*x263 +
        l4*x265 + l4*x266 + l4*x267 + l4*x268 + l4*x269 + l4*x271 + l4*x272 + l4*x273 + l4*x274 +
        l4*x275 - qdd0*x318 - qdd1*x318 - qdd2*x318 - qdd3*x318 - qdd4*x318 + x319 + x320 + x321 +
        x322 + x323 + x324 + x325 + x326 + x327 + x328 + x329 + x330 + x331 + x332 + x333 + x334 +
        x335 + x336 + x337 + x338 + x339 + x340 + x341 + x342 + x343)
    x345 = l0*s0_5
    x346 = qdr5*x345
    x347 = qd1*x345
    x348 = qd2*x345
    x349 = qd3*x345
    x350 = qd4*x345
    x351 = qd5*x345
    x352 = l2*s2_5
    x353 = qdr5*x352
    x354 = qd1*x352
    x355 = qd2*x352
    x356 = qd3*x352
    x357 = qd4*x352
    x358 = qd5*x352
    x359 = l3*s3_5
    x360 = x236*x359
    x361 = qdr5*x359
    x362 = qd0*x361
    x363 = qdr4*x359
    x364 = qd1*x363
    x365 = qd1*x361
    x366 = qd2*x363
    x367 = qd2*x361
    x368 = qd3*x363
    x369 = qd3*x361
    x370 = qd4*x359
    x371 = qdr0*x370
    x372 = qdr1*x370
    x373 = qdr2*x370
    x374 = qdr3*x370
    x375 = qd4*x363
    x376 = qd4*x361
    x377 = qd5*x359
    x378 = qdr0*x377
    x379 = qdr1*x377
    x380 = qdr2*x377
    x381 = qdr3*x377
    x382 = qd5*x363
    x383 = qd5*x361
    x384 = l4*s4_5
    x385 = qd0*qdr5
    x386 = x384*x385
    x387 = qdr5*x384
    x388 = qd1*x387
    x389 = qd2*x387
    x390 = qd3*x387
    x391 = qd4*x387
    x392 = qd5*x384
    x393 = qdr0*x392
    x394 = qdr1*x392
    x395 = qdr2*x392
    x396 = qdr3*x392
    x397 = qdr4*x392
    x398 = qd5*x387
    x399 = (-2.0*c2_5*l2*qdd0 - 2.0*c2_5*l2*qdd1 - 2.0*c2_5*l2*qdd2 - c2_5*l2*qdd3 - c2_5*l2*qdd4 -
        c2_5*l2*qdd5 - 2.0*c3_5*l3*qdd0 - 2.0*c3_5*l3*qdd1 - 2.0*c3_5*l3*qdd2 - 2.0*c3_5*l3*qdd3 -
        c3_5*l3*qdd4 - c3_5*l3*qdd5 - 2.0*c4_5*l4*qdd0 - 2.0*c4_5*l4*qdd1 - 2.0*c4_5*l4*qdd2 -
        2.0*c4_5*l4*qdd3 - 2.0*c4_5*l4*qdd4 - c4_5*l4*qdd5 - c5*g + qd0*x353 + qd1*x353 + qd2*x353
        + qd3*x353 + qd4*x353 + qd5*x353 + qdr0*x356 + qdr0*x357 + qdr0*x358 + qdr1*x356 +
        qdr1*x357 + qdr1*x358 + qdr2*x356 + qdr2*x357 + qdr2*x358 + qdr3*x354 + qdr3*x355 +
        qdr3*x356 + qdr3*x357 + qdr3*x358 + qdr4*x354 + qdr4*x355 + qdr4*x356 + qdr4*x357 +
        qdr4*x358 + x126*x352 + x236*x352 + x360 + x362 + x364 + x365 + x366 + x367 + x368 + x369 +
        x371 + x372 + x373 + x374 + x375 + x376 + x378 + x379 + x380 + x381 + x382 + x383 + x386 +
        x388 + x389 + x390 + x391 + x393 + x394 + x395 + x396 + x397 + x398)
    x400 = l1*s1_5
    x401 = qdr5*x400
    x402 = qd1*x400
    x403 = qd2*x400
    x404 = qd3*x400
    x405 = qd4*x400
    x406 = qd5*x400
    x407 = (-2.0*c1_5*l1*qdd0 - 2.0*c1_5*l1*qdd1 - c1_5*l1*qdd2 - c1_5*l1*qdd3 - c1_5*l1*qdd4 -
        c1_5*l1*qdd5 + qd0*x401 + qd1*x401 + qd2*x401 + qd3*x401 + qd4*x401 + qd5*x401 + qdr0*x403
        + qdr0*x404 + qdr0*x405 + qdr0*x406 + qdr1*x403 + qdr1*x404 + qdr1*x405 + qdr1*x406 +
        qdr2*x402 + qdr2*x403 + qdr2*x404 + qdr2*x405 + qdr2*x406 + qdr3*x402 + qdr3*x403 +
        qdr3*x404 + qdr3*x405 + qdr3*x406 + qdr4*x402 + qdr4*x403 + qdr4*x404 + qdr4*x405 +
        qdr4*x406 + x126*x400 + x236*x400 + x38*x400)
    x408 = s0_5*x1
    x409 = c0_5*l0
    x410 = qd1*x409
    x411 = qd2*x409
    x412 = qd3*x409
    x413 = qd4*x409
    x414 = qd5*x409
    x415 = g*s5
    x416 = l3*qdd5
    x417 = l4*qdd5
    x418 = s4_5*x417
    x419 = s3_5*x286
    x420 = s3_5*x288
    x421 = s3_5*x290
    x422 = s3_5*x292
    x423 = l4*qdd0
    x424 = s4_5*x423
    x425 = 2.0*x424
    x426 = l4*qdd1
    x427 = s4_5*x426
    x428 = 2.0*x427
    x429 = l4*qdd2
    x430 = s4_5*x429
    x431 = 2.0*x430
    x432 = l4*qdd3
    x433 = s4_5*x432
    x434 = 2.0*x433
    x435 = l4*qdd4
    x436 = s4_5*x435
    x437 = 2.0*x436
    x438 = c3_5*l3
    x439 = qd1*x438
    x440 = qd2*x438
    x441 = qd3*x438
    x442 = qd4*x438
    x443 = qd5*x438
    x444 = c4_5*l4
    x445 = x385*x444
    x446 = qdr5*x444
    x447 = qd1*x446
    x448 = qd2*x446
    x449 = qd3*x446
    x450 = qd4*x446
    x451 = qd5*x444
    x452 = qdr0*x451
    x453 = qdr1*x451
    x454 = qdr2*x451
    x455 = qdr3*x451
    x456 = qdr4*x451
    x457 = qd5*x446
    x458 = (qdr0*x442 + qdr0*x443 + qdr1*x442 + qdr1*x443 + qdr2*x442 + qdr2*x443 + qdr3*x442 +
        qdr3*x443 + qdr4*x439 + qdr4*x440 + qdr4*x441 + qdr4*x442 + qdr4*x443 + qdr5*x439 +
        qdr5*x440 + qdr5*x441 + qdr5*x442 + qdr5*x443 + s3_5*x285 + s3_5*x416 + x236*x438 +
        x385*x438 + x415 + x418 + 2.0*x419 + 2.0*x420 + 2.0*x421 + 2.0*x422 + x425 + x428 + x431 +
        x434 + x437 + x445 + x447 + x448 + x449 + x450 + x452 + x453 + x454 + x455 + x456 + x457)
    x459 = s1_5*x53
    x460 = s1_5*x18
    x461 = c1_5*l1
    x462 = qd1*x461
    x463 = qd2*x461
    x464 = qd3*x461
    x465 = qd4*x461
    x466 = qd5*x461
    x467 = s2_5*x145
    x468 = s2_5*x67
    x469 = s2_5*x68
    x470 = c2_5*l2
    x471 = qd1*x470
    x472 = qd2*x470
    x473 = qd3*x470
    x474 = qd4*x470
    x475 = qd5*x470
    x476 = (l2*qdd5*s2_5 + qdr0*x473 + qdr0*x474 + qdr0*x475 + qdr1*x473 + qdr1*x474 + qdr1*x475 +
        qdr2*x473 + qdr2*x474 + qdr2*x475 + qdr3*x471 + qdr3*x472 + qdr3*x473 + qdr3*x474 +
        qdr3*x475 + qdr4*x471 + qdr4*x472 + qdr4*x473 + qdr4*x474 + qdr4*x475 + qdr5*x471 +
        qdr5*x472 + qdr5*x473 + qdr5*x474 + qdr5*x475 + s2_5*x144 + s2_5*x306 + x126*x470 +
        x236*x470 + x385*x470 + 2.0*x467 + 2.0*x468 + 2.0*x469)
    x477 = (l1*qdd5*s1_5 + qdr0*x463 + qdr0*x464 + qdr0*x465 + qdr0*x466 + qdr1*x463 + qdr1*x464 +
        qdr1*x465 + qdr1*x466 + qdr2*x462 + qdr2*x463 + qdr2*x464 + qdr2*x465 + qdr2*x466 +
        qdr3*x462 + qdr3*x463 + qdr3*x464 + qdr3*x465 + qdr3*x466 + qdr4*x462 + qdr4*x463 +
        qdr4*x464 + qdr4*x465 + qdr4*x466 + qdr5*x462 + qdr5*x463 + qdr5*x464 + qdr5*x465 +
        qdr5*x466 + s1_5*x153 + s1_5*x298 + s1_5*x52 + x126*x461 + x236*x461 + x38*x461 + x385*x461
        + 2.0*x459 + 2.0*x460 + x476)
    x478 = qdd5 + x317
    x479 = qd0*qdr0
    x480 = x479*x6
    x481 = x2 + x4 + x480
    x482 = x25*x479
    x483 = x482 + x65 + x69
    x484 = l2*x482 + l2*x69 + x62 + x63 + x64 + x66
    x485 = l1*x4 + l1*x480 + x23 + x484 + x87
    x486 = -c0_3*l0*qd0*qdr0 + x138 + x152
    x487 = qdd0*x162
    x488 = qdd1*x162
    x489 = qdd2*x162
    x490 = qdd3*x162
    x491 = c3*g
    x492 = l3*x491
    x493 = c0_3*x1
    x494 = l3*x493
    x495 = x479*x88
    x496 = l3*x495
    x497 = c1_3*x53
    x498 = c1_3*x18
    x499 = c2_3*x145
    x500 = 2.0*x499
    x501 = c2_3*x67
    x502 = 2.0*x501
    x503 = c2_3*x68
    x504 = 2.0*x503
    x505 = l3*x500 + l3*x502 + l3*x504 + x149*x292 - x175 - x176 - x177 - x178 - x179 - x180 - x181
    x506 = -c0_4*l0*qdd0 - l0*qd0*qdr0*s0_4 + x248
    x507 = -c0_4*l0*qd0*qdr0 + x278 + x297
    x508 = -c0_5*l0*qdd0 - l0*qd0*qdr0*s0_5 + x399
    x509 = -c0_5*l0*qd0*qdr0 + x408 + x458
    x510 = x37*x479
    x511 = x37*x7
    x512 = qd1*x37
    x513 = qdr0*x512
    x514 = qdr1*x512
    x515 = x483 + x510 + x511 + x513 + x514 + x78 + x80
    x516 = qd1*x56
    x517 = x108*x479
    x518 = x108*x7
    x519 = qd1*x108
    x520 = qdr0*x519
    x521 = qdr1*x519
    x522 = x491 + x493 + x495 + x497 + x498 + x517 + x518 + x520 + x521
    x523 = (l3*x497 + l3*x498 + l3*x517 + l3*x518 + l3*x520 + l3*x521 + x487 + x488 + x489 + x490 +
        x492 + x494 + x496)
    x524 = l2*x510 + l2*x511 + l2*x513 + l2*x514 + l2*x78 + l2*x80 + x484 + x505 + x523
    x525 = (-c1_4*l1*qd0*qdr0 - c1_4*l1*qd0*qdr1 - c1_4*l1*qd1*qdr0 - c1_4*l1*qd1*qdr1 + x299 +
        x300 + x507)
    x526 = c2_4*x145
    x527 = c2_4*x67
    x528 = c2_4*x68
    x529 = c4*g
    x530 = c0_4*x1
    x531 = c1_4*x53
    x532 = c1_4*x18
    x533 = c3_4*x286
    x534 = 2.0*x533
    x535 = c3_4*x288
    x536 = 2.0*x535
    x537 = c3_4*x290
    x538 = 2.0*x537
    x539 = c3_4*x292
    x540 = 2.0*x539
    x541 = x184*x479
    x542 = x249*x479
    x543 = x249*x7
    x544 = qdr0*x254
    x545 = qdr1*x254
    x546 = (l4*x529 + l4*x530 + l4*x531 + l4*x532 + l4*x534 + l4*x536 + l4*x538 + l4*x540 + l4*x541
        + l4*x542 + l4*x543 + l4*x544 + l4*x545 + qdd0*x318 + qdd1*x318 + qdd2*x318 + qdd3*x318 +
        qdd4*x318 + x294*x435 - x335 - x336 - x337 - x338 - x339 - x340 - x341 - x342 - x343)
    x547 = (-c1_5*l1*qd0*qdr0 - c1_5*l1*qd0*qdr1 - c1_5*l1*qd1*qdr0 - c1_5*l1*qd1*qdr1 + x459 +
        x460 + x509)
    x548 = x125*x479
    x549 = x125*x7
    x550 = x125*x38
    x551 = qd1*x125
    x552 = qdr0*x551
    x553 = qdr1*x551
    x554 = qdr2*x551
    x555 = qd2*x125
    x556 = qdr0*x555
    x557 = qdr1*x555
    x558 = qdr2*x555
    x559 = x499 + x501 + x503 + x522 + x548 + x549 + x550 + x552 + x553 + x554 + x556 + x557 + x558
    x560 = qd1*x149
    x561 = qd2*x149
    x562 = x214*x479
    x563 = x214*x7
    x564 = x214*x38
    x565 = qd1*x214
    x566 = qdr0*x565
    x567 = qdr1*x565
    x568 = qdr2*x565
    x569 = qd2*x214
    x570 = qdr0*x569
    x571 = qdr1*x569
    x572 = qdr2*x569
    x573 = (x526 + x527 + x528 + x529 + x530 + x531 + x532 + x541 + x542 + x543 + x544 + x545 +
        x562 + x563 + x564 + x566 + x567 + x568 + x570 + x571 + x572)
    x574 = c3_5*x286
    x575 = c3_5*x288
    x576 = c3_5*x290
    x577 = c3_5*x292
    x578 = c5*g
    x579 = c0_5*x1
    x580 = c1_5*x53
    x581 = c1_5*x18
    x582 = c2_5*x145
    x583 = c2_5*x67
    x584 = c2_5*x68
    x585 = c4_5*x423
    x586 = c4_5*x426
    x587 = c4_5*x429
    x588 = c4_5*x432
    x589 = c4_5*x435
    x590 = x345*x479
    x591 = x400*x479
    x592 = x400*x7
    x593 = qdr0*x402
    x594 = qdr1*x402
    x595 = x352*x479
    x596 = x352*x7
    x597 = x352*x38
    x598 = qdr0*x354
    x599 = qdr1*x354
    x600 = qdr2*x354
    x601 = qdr0*x355
    x602 = qdr1*x355
    x603 = qdr2*x355
    x604 = (c4_5*x417 - x386 - x388 - x389 - x390 - x391 - x393 - x394 - x395 - x396 - x397 - x398
        + x578 + x579 + x580 + x581 + x582 + x583 + x584 + 2.0*x585 + 2.0*x586 + 2.0*x587 +
        2.0*x588 + 2.0*x589 + x590 + x591 + x592 + x593 + x594 + x595 + x596 + x597 + x598 + x599 +
        x600 + x601 + x602 + x603)
    x605 = qd1*x235
    x606 = qd2*x235
    x607 = qd3*x235
    x608 = (qdr0*x605 + qdr0*x606 + qdr0*x607 + qdr1*x605 + qdr1*x606 + qdr1*x607 + qdr2*x605 +
        qdr2*x606 + qdr2*x607 + qdr3*x605 + qdr3*x606 + qdr3*x607 + x126*x235 + x235*x38 +
        x235*x479 + x235*x7 + x533 + x535 + x537 + x539 + x573)
    x609 = qd1*x294
    x610 = qd2*x294
    x611 = qd3*x294
    x612 = qd1*x359
    x613 = qd2*x359
    x614 = qd3*x359
    x615 = (qdr0*x612 + qdr0*x613 + qdr0*x614 + qdr1*x612 + qdr1*x613 + qdr1*x614 + qdr2*x612 +
        qdr2*x613 + qdr2*x614 + qdr3*x612 + qdr3*x613 + qdr3*x614 + x126*x359 + x359*x38 +
        x359*x479 + x359*x7 + x574 + x575 + x576 + x577)
    x616 = (qdr0*x439 + qdr0*x440 + qdr0*x441 + qdr0*x462 + qdr0*x471 + qdr0*x472 + qdr1*x439 +
        qdr1*x440 + qdr1*x441 + qdr1*x462 + qdr1*x471 + qdr1*x472 + qdr2*x439 + qdr2*x440 +
        qdr2*x441 + qdr2*x471 + qdr2*x472 + qdr3*x439 + qdr3*x440 + qdr3*x441 + x126*x438 +
        x38*x438 + x38*x470 - x408 + x409*x479 - x415 - x419 - x420 - x421 - x422 + x438*x479 +
        x438*x7 - x459 - x460 + x461*x479 + x461*x7 - x467 - x468 - x469 + x470*x479 + x470*x7)
    x617 = qd1*x384
    x618 = qd2*x384
    x619 = qd3*x384
    x620 = qd4*x384
    x621 = qd1*x444
    x622 = qd2*x444
    x623 = qd3*x444
    x624 = qd4*x444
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
    out[0, 16] = -x183
    out[0, 17] = (2.0*c0_4*l0*qdd0 + c0_4*l0*qdd1 + c0_4*l0*qdd2 + c0_4*l0*qdd3 + c0_4*l0*qdd4 -
        x185 - x186 - x187 - x189 - x191 - x192 - x193 - x194 - x195 - x197 - x198 - x199 - x200 -
        x201 - x203 - x204 - x205 - x206 - x207 - x209 - x210 - x211 - x212 - x213 - x248 - x276)
    out[0, 18] = (-qdr0*x280 - qdr0*x281 - qdr0*x282 - qdr0*x283 - qdr1*x280 - qdr1*x281 -
        qdr1*x282 - qdr1*x283 - qdr2*x280 - qdr2*x281 - qdr2*x282 - qdr2*x283 - qdr3*x280 -
        qdr3*x281 - qdr3*x282 - qdr3*x283 - qdr4*x280 - qdr4*x281 - qdr4*x282 - qdr4*x283 -
        s0_4*x137 - s0_4*x277 - s0_4*x3 - s0_4*x46 - x126*x279 - x236*x279 - 2.0*x278 - x279*x38 -
        x279*x7 - x297 - x316)
    out[0, 19] = x317
    out[0, 20] = (2.0*c0_4*l0*l4*qdd0 + c0_4*l0*l4*qdd1 + c0_4*l0*l4*qdd2 + c0_4*l0*l4*qdd3 +
        c0_4*l0*l4*qdd4 - l4*x185 - l4*x186 - l4*x187 - l4*x189 - l4*x191 - l4*x192 - l4*x193 -
        l4*x194 - l4*x195 - l4*x197 - l4*x198 - l4*x199 - l4*x200 - l4*x201 - l4*x203 - l4*x204 -
        l4*x205 - l4*x206 - l4*x207 - l4*x209 - l4*x210 - l4*x211 - l4*x212 - l4*x213 - x183 -
        x344)
    out[0, 21] = (2.0*c0_5*l0*qdd0 + c0_5*l0*qdd1 + c0_5*l0*qdd2 + c0_5*l0*qdd3 + c0_5*l0*qdd4 +
        c0_5*l0*qdd5 - qd0*x346 - qd1*x346 - qd2*x346 - qd3*x346 - qd4*x346 - qd5*x346 - qdr0*x347
        - qdr0*x348 - qdr0*x349 - qdr0*x350 - qdr0*x351 - qdr1*x347 - qdr1*x348 - qdr1*x349 -
        qdr1*x350 - qdr1*x351 - qdr2*x347 - qdr2*x348 - qdr2*x349 - qdr2*x350 - qdr2*x351 -
        qdr3*x347 - qdr3*x348 - qdr3*x349 - qdr3*x350 - qdr3*x351 - qdr4*x347 - qdr4*x348 -
        qdr4*x349 - qdr4*x350 - qdr4*x351 - x126*x345 - x236*x345 - x345*x38 - x345*x7 - x399 -
        x407)
    out[0, 22] = (-l0*qdd5*s0_5 - qdr0*x410 - qdr0*x411 - qdr0*x412 - qdr0*x413 - qdr0*x414 -
        qdr1*x410 - qdr1*x411 - qdr1*x412 - qdr1*x413 - qdr1*x414 - qdr2*x410 - qdr2*x411 -
        qdr2*x412 - qdr2*x413 - qdr2*x414 - qdr3*x410 - qdr3*x411 - qdr3*x412 - qdr3*x413 -
        qdr3*x414 - qdr4*x410 - qdr4*x411 - qdr4*x412 - qdr4*x413 - qdr4*x414 - qdr5*x410 -
        qdr5*x411 - qdr5*x412 - qdr5*x413 - qdr5*x414 - s0_5*x137 - s0_5*x277 - s0_5*x3 - s0_5*x46
        - x126*x409 - x236*x409 - x38*x409 - x385*x409 - 2.0*x408 - x409*x7 - x458 - x477)
    out[0, 23] = x478
    out[1, 0] = 0.0
    out[1, 1] = 0.0
    out[1, 2] = 0.0
    out[1, 3] = 0.0
    out[1, 4] = 0.0
    out[1, 5] = x481
    out[1, 6] = c0_1*l0*qd0*qdr0 - x12 - x13
    out[1, 7] = x16
    out[1, 8] = l1*(x18 + x481 + x53)
    out[1, 9] = c1_2*x52 - x39 - x41 - x43 - x44 - x45 + x483 + x79 + x81
    out[1, 10] = c0_2*l0*qd0*qdr0 - x47 - x59
    out[1, 11] = x60
    out[1, 12] = x485
    out[1, 13] = c0_3*l0*qdd0 + l0*qd0*qdr0*s0_3 - x136
    out[1, 14] = -x160 - x486
    out[1, 15] = x161
    out[1, 16] = (2.0*l3*x497 + 2.0*l3*x498 + x156*x290 + x156*x292 - x163 - x164 - x165 - x166 -
        x167 - x168 - x169 - x170 - x171 - x172 - x173 - x174 + x485 + x487 + x488 + x489 + x490 +
        x492 + x494 + x496 + x505)
    out[1, 17] = -x276 - x506
    out[1, 18] = -x316 - x507
    out[1, 19] = x317
    out[1, 20] = (c0_1*l0*l1*qdd0 + c0_2*l0*l2*qdd0 + c0_3*l0*l3*qdd0 + c0_4*l0*l4*qdd0 +
        l0*l1*qd0*qdr0*s0_1 + l0*l2*qd0*qdr0*s0_2 + l0*l3*qd0*qdr0*s0_3 + l0*l4*qd0*qdr0*s0_4 -
        x182 - x344)
    out[1, 21] = -x407 - x508
    out[1, 22] = -x477 - x509
    out[1, 23] = x478
    out[2, 0] = 0.0
    out[2, 1] = 0.0
    out[2, 2] = 0.0
    out[2, 3] = 0.0
    out[2, 4] = 0.0
    out[2, 5] = 0.0
    out[2, 6] = 0.0
    out[2, 7] = 0.0
    out[2, 8] = 0.0
    out[2, 9] = x515
    out[2, 10] = qdr0*x516 + qdr1*x516 - x47 + x479*x48 + x479*x56 - x51 - x54 - x55 + x56*x7
    out[2, 11] = x60
    out[2, 12] = l2*(x145 + x515 + x67 + x68)
    out[2, 13] = (c2_3*x144 - x127 - x129 - x130 - x132 - x133 - x134 - x135 + x500 + x502 + x504 +
        x522)
    out[2, 14] = (c1_3*l1*qd0*qdr0 + c1_3*l1*qd0*qdr1 + c1_3*l1*qd1*qdr0 + c1_3*l1*qd1*qdr1 - x154
        - x155 - x486)
    out[2, 15] = x161
    out[2, 16] = x524
    out[2, 17] = (c1_4*l1*qdd0 + c1_4*l1*qdd1 + l1*qd0*qdr0*s1_4 + l1*qd0*qdr1*s1_4 +
        l1*qd1*qdr0*s1_4 + l1*qd1*qdr1*s1_4 - x506)
    out[2, 18] = -x315 - x525
    out[2, 19] = x317
    out[2, 20] = (2.0*l4*x526 + 2.0*l4*x527 + 2.0*l4*x528 + x310*x432 + x310*x435 - x319 - x320 -
        x321 - x322 - x323 - x324 - x325 - x326 - x327 - x328 - x329 - x330 - x331 - x332 - x333 -
        x334 + x524 + x546)
    out[2, 21] = (c1_5*l1*qdd0 + c1_5*l1*qdd1 + l1*qd0*qdr0*s1_5 + l1*qd0*qdr1*s1_5 +
        l1*qd1*qdr0*s1_5 + l1*qd1*qdr1*s1_5 - x508)
    out[2, 22] = -x476 - x547
    out[2, 23] = x478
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
    out[3, 13] = x559
    out[3, 14] = (qdr0*x157 + qdr0*x560 + qdr0*x561 + qdr1*x157 + qdr1*x560 + qdr1*x561 + qdr2*x560
        + qdr2*x561 - x138 + x139*x479 - x143 - x146 - x147 - x148 + x149*x38 + x149*x479 + x149*x7
        - x154 - x155 + x156*x479 + x156*x7)
    out[3, 15] = x161
    out[3, 16] = l3*(x286 + x288 + x290 + x292 + x559)
    out[3, 17] = (c3_4*x285 - x237 - x239 - x240 - x241 - x243 - x244 - x245 - x246 - x247 + x534 +
        x536 + x538 + x540 + x573)
    out[3, 18] = (c2_4*l2*qd0*qdr0 + c2_4*l2*qd0*qdr1 + c2_4*l2*qd0*qdr2 + c2_4*l2*qd1*qdr0 +
        c2_4*l2*qd1*qdr1 + c2_4*l2*qd1*qdr2 + c2_4*l2*qd2*qdr0 + c2_4*l2*qd2*qdr1 +
        c2_4*l2*qd2*qdr2 - x307 - x308 - x309 - x525)
    out[3, 19] = x317
    out[3, 20] = (l3*x499 + l3*x501 + l3*x503 + l3*x548 + l3*x549 + l3*x550 + l3*x552 + l3*x553 +
        l3*x554 + l3*x556 + l3*x557 + l3*x558 + l4*x526 + l4*x527 + l4*x528 + l4*x562 + l4*x563 +
        l4*x564 + l4*x566 + l4*x567 + l4*x568 + l4*x570 + l4*x571 + l4*x572 + x523 + x546)
    out[3, 21] = (c3_5*x285 + c3_5*x416 - x360 - x362 - x364 - x365 - x366 - x367 - x368 - x369 -
        x371 - x372 - x373 - x374 - x375 - x376 - x378 - x379 - x380 - x381 - x382 - x383 +
        2.0*x574 + 2.0*x575 + 2.0*x576 + 2.0*x577 + x604)
    out[3, 22] = (c2_5*l2*qd0*qdr0 + c2_5*l2*qd0*qdr1 + c2_5*l2*qd0*qdr2 + c2_5*l2*qd1*qdr0 +
        c2_5*l2*qd1*qdr1 + c2_5*l2*qd1*qdr2 + c2_5*l2*qd2*qdr0 + c2_5*l2*qd2*qdr1 +
        c2_5*l2*qd2*qdr2 - x467 - x468 - x469 - x547)
    out[3, 23] = x478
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
    out[4, 17] = x608
    out[4, 18] = (qdr0*x302 + qdr0*x311 + qdr0*x312 + qdr0*x609 + qdr0*x610 + qdr0*x611 + qdr1*x302
        + qdr1*x311 + qdr1*x312 + qdr1*x609 + qdr1*x610 + qdr1*x611 + qdr2*x311 + qdr2*x312 +
        qdr2*x609 + qdr2*x610 + qdr2*x611 + qdr3*x609 + qdr3*x610 + qdr3*x611 + x126*x294 - x278 +
        x279*x479 - x284 - x287 - x289 - x291 - x293 + x294*x38 + x294*x479 + x294*x7 - x299 - x300
        + x301*x479 + x301*x7 - x307 - x308 - x309 + x310*x38 + x310*x479 + x310*x7)
    out[4, 19] = x317
    out[4, 20] = l4*(x423 + x426 + x429 + x432 + x435 + x608)
    out[4, 21] = x604 + x615
    out[4, 22] = (-x418 - x425 - x428 - x431 - x434 - x437 - x445 - x447 - x448 - x449 - x450 -
        x452 - x453 - x454 - x455 - x456 - x457 + x616)
    out[4, 23] = x478
    out[5, 0] = 0.0
    out[5, 1] = 0.0
    out[5, 2] = 0.0
    out[5, 3] = 0.0
    out[5, 4] = 0.0
    out[5, 5] = 0.0
    out[5, 6] = 0.0
    out[5, 7] = 0.0
    out[5, 8] = 0.0
    out[5, 9] = 0.0
    out[5, 10] = 0.0
    out[5, 11] = 0.0
    out[5, 12] = 0.0
    out[5, 13] = 0.0
    out[5, 14] = 0.0
    out[5, 15] = 0.0
    out[5, 16] = 0.0
    out[5, 17] = 0.0
    out[5, 18] = 0.0
    out[5, 19] = 0.0
    out[5, 20] = 0.0
    out[5, 21] = (qdr0*x617 + qdr0*x618 + qdr0*x619 + qdr0*x620 + qdr1*x617 + qdr1*x618 + qdr1*x619
        + qdr1*x620 + qdr2*x617 + qdr2*x618 + qdr2*x619 + qdr2*x620 + qdr3*x617 + qdr3*x618 +
        qdr3*x619 + qdr3*x620 + qdr4*x617 + qdr4*x618 + qdr4*x619 + qdr4*x620 + x126*x384 +
        x236*x384 + x38*x384 + x384*x479 + x384*x7 + x578 + x579 + x580 + x581 + x582 + x583 + x584
        + x585 + x586 + x587 + x588 + x589 + x590 + x591 + x592 + x593 + x594 + x595 + x596 + x597
        + x598 + x599 + x600 + x601 + x602 + x603 + x615)
    out[5, 22] = (qdr0*x621 + qdr0*x622 + qdr0*x623 + qdr0*x624 + qdr1*x621 + qdr1*x622 + qdr1*x623
        + qdr1*x624 + qdr2*x621 + qdr2*x622 + qdr2*x623 + qdr2*x624 + qdr3*x621 + qdr3*x622 +
        qdr3*x623 + qdr3*x624 + qdr4*x621 + qdr4*x622 + qdr4*x623 + qdr4*x624 + x126*x444 +
        x236*x444 + x38*x444 - x424 - x427 - x430 - x433 - x436 + x444*x479 + x444*x7 + x616)
    out[5, 23] = x478


@inline_kernel
def regressor_ws(lengths, gravity, mode, eps, q, qd, qd_r, qdd, ws, out):
    """Fill ``out`` (6, 36) with ``Y(q, qd, qd_r, qdd)`` (``ws`` unused)."""
    regressor_rigid(lengths, gravity, q, qd, qd_r, qdd, out)
    for i in range(6):
        for j in range(24, 36):
            out[i, j] = 0.0
        out[i, 24 + i] = qd[i]
        out[i, 24 + 6 + i] = coulomb(qd[i], mode, eps)


@inline_kernel
def forward_dynamics_terms(lengths, gravity, mode, eps, pi, q, qd):
    """M(q)'s upper triangle and ``h = V + G + F`` at (q, qd): ``m0_0, ..., h5``.

    Straight-line code on scalars, no workspace round-trips: each link angle's cos and
    sin once (the last link's only if it has a first moment), M(q) in closed form, the
    bias torques by Newton-Euler unrolled (``planar.inverse_dynamics_ws``'s roundings).
    A last link without mass or first moment (a rotor: the paper's arm) takes a branch
    without the terms they multiply: the same sums less exact zeros, so the same numbers
    for finite inputs, and that link's angle is not needed.
    """
    g = gravity
    pi20 = pi[20]
    pi21 = pi[21]
    pi22 = pi[22]
    qd0 = qd[0]
    qd1 = qd[1]
    qd2 = qd[2]
    qd3 = qd[3]
    qd4 = qd[4]
    qd5 = qd[5]
    fv0 = pi[24]*qd0
    fc0 = pi[30]*coulomb(qd0, mode, eps)
    fv1 = pi[25]*qd1
    fc1 = pi[31]*coulomb(qd1, mode, eps)
    fv2 = pi[26]*qd2
    fc2 = pi[32]*coulomb(qd2, mode, eps)
    fv3 = pi[27]*qd3
    fc3 = pi[33]*coulomb(qd3, mode, eps)
    fv4 = pi[28]*qd4
    fc4 = pi[34]*coulomb(qd4, mode, eps)
    fv5 = pi[29]*qd5
    fc5 = pi[35]*coulomb(qd5, mode, eps)
    if pi20 != 0.0 or pi21 != 0.0 or pi22 != 0.0:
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
        phi += q[5]
        if pi21 != 0.0 or pi22 != 0.0:
            c5 = math.cos(phi)
            s5 = math.sin(phi)
        else:  # no first moment: its angle multiplies only zeros
            c5 = 0.0
            s5 = 0.0
        c0_1 = c0*c1 + s0*s1
        s0_1 = s1*c0 - c1*s0
        c0_2 = c0*c2 + s0*s2
        s0_2 = s2*c0 - c2*s0
        c0_3 = c0*c3 + s0*s3
        s0_3 = s3*c0 - c3*s0
        c0_4 = c0*c4 + s0*s4
        s0_4 = s4*c0 - c4*s0
        c0_5 = c0*c5 + s0*s5
        s0_5 = s5*c0 - c5*s0
        c1_2 = c1*c2 + s1*s2
        s1_2 = s2*c1 - c2*s1
        c1_3 = c1*c3 + s1*s3
        s1_3 = s3*c1 - c3*s1
        c1_4 = c1*c4 + s1*s4
        s1_4 = s4*c1 - c4*s1
        c1_5 = c1*c5 + s1*s5
        s1_5 = s5*c1 - c5*s1
        c2_3 = c2*c3 + s2*s3
        s2_3 = s3*c2 - c3*s2
        c2_4 = c2*c4 + s2*s4
        s2_4 = s4*c2 - c4*s2
        c2_5 = c2*c5 + s2*s5
        s2_5 = s5*c2 - c5*s2
        c3_4 = c3*c4 + s3*s4
        s3_4 = s4*c3 - c4*s3
        c3_5 = c3*c5 + s3*s5
        s3_5 = s5*c3 - c5*s3
        c4_5 = c4*c5 + s4*s5
        s4_5 = s5*c4 - c5*s4
        l0 = lengths[0]
        l1 = lengths[1]
        l2 = lengths[2]
        l3 = lengths[3]
        l4 = lengths[4]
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
        pi16 = pi[16]
        pi17 = pi[17]
        pi18 = pi[18]
        pi19 = pi[19]
        pi23 = pi[23]
        x0 = (l0*l0)
        x1 = l0*pi10*s0_2
        x2 = l0*pi14*s0_3
        x3 = l0*pi18*s0_4
        x4 = l0*pi22*s0_5
        x5 = l0*pi6*s0_1
        x6 = c0_1*l0
        x7 = pi5*x6
        x8 = c0_2*l0
        x9 = pi9*x8
        x10 = c0_3*l0
        x11 = pi13*x10
        x12 = c0_4*l0
        x13 = pi17*x12
        x14 = c0_5*l0*pi21
        x15 = l1*x6
        x16 = pi12*x15
        x17 = pi16*x15
        x18 = pi20*x15
        x19 = pi8*x15
        x20 = l2*x8
        x21 = pi12*x20
        x22 = pi16*x20
        x23 = pi20*x20
        x24 = l3*x10
        x25 = pi16*x24
        x26 = pi20*x24
        x27 = l4*pi20
        x28 = x12*x27
        x29 = (l1*l1)
        x30 = l1*pi10*s1_2
        x31 = l1*pi14*s1_3
        x32 = l1*pi18*s1_4
        x33 = l1*pi22*s1_5
        x34 = c1_2*l1
        x35 = pi9*x34
        x36 = c1_3*l1
        x37 = pi13*x36
        x38 = c1_4*l1
        x39 = pi17*x38
        x40 = c1_5*l1*pi21
        x41 = l2*x34
        x42 = pi12*x41
        x43 = pi16*x41
        x44 = pi20*x41
        x45 = l3*x36
        x46 = pi16*x45
        x47 = pi20*x45
        x48 = x27*x38
        x49 = (l2*l2)
        x50 = l2*pi14*s2_3
        x51 = l2*pi18*s2_4
        x52 = l2*pi22*s2_5
        x53 = c2_3*l2
        x54 = pi13*x53
        x55 = c2_4*l2
        x56 = pi17*x55
        x57 = c2_5*l2*pi21
        x58 = l3*x53
        x59 = pi16*x58
        x60 = pi20*x58
        x61 = x27*x55
        x62 = (l3*l3)
        x63 = l3*pi18*s3_4
        x64 = l3*pi22*s3_5
        x65 = c3_4*l3
        x66 = pi17*x65
        x67 = c3_5*l3*pi21
        x68 = x27*x65
        x69 = c4_5*l4*pi21
        x70 = l4*pi22*s4_5
        x71 = (l4*l4)*pi20 + pi19 + pi23 + 2.0*x69 - 2.0*x70
        x72 = pi15 + pi16*x62 + pi20*x62 - 2.0*x63 - 2.0*x64 + 2.0*x66 + 2.0*x67 + 2.0*x68 + x71
        x73 = (pi11 + pi12*x49 + pi16*x49 + pi20*x49 - 2.0*x50 - 2.0*x51 - 2.0*x52 + 2.0*x54 +
            2.0*x56 + 2.0*x57 + 2.0*x59 + 2.0*x60 + 2.0*x61 + x72)
        x74 = (pi12*x29 + pi16*x29 + pi20*x29 + pi7 + pi8*x29 - 2.0*x30 - 2.0*x31 - 2.0*x32 -
            2.0*x33 + 2.0*x35 + 2.0*x37 + 2.0*x39 + 2.0*x40 + 2.0*x42 + 2.0*x43 + 2.0*x44 + 2.0*x46
            + 2.0*x47 + 2.0*x48 + x73)
        x75 = x14 - x4
        x76 = x13 + x28 - x3 + x75
        x77 = x11 - x2 + x25 + x26 + x76
        x78 = -x1 + x21 + x22 + x23 + x77 + x9
        x79 = -x33 + x40
        x80 = -x32 + x39 + x48 + x79
        x81 = -x31 + x37 + x46 + x47 + x80
        x82 = -x30 + x35 + x42 + x43 + x44 + x73 + x81
        x83 = -x52 + x57
        x84 = -x51 + x56 + x61 + x83
        x85 = -x50 + x54 + x59 + x60 + x72 + x84
        x86 = x81 + x85
        x87 = -x64 + x67
        x88 = -x63 + x66 + x68 + x71 + x87
        x89 = x84 + x88
        x90 = x80 + x89
        x91 = pi23 + x69 - x70
        x92 = x87 + x91
        x93 = x83 + x92
        x94 = x79 + x93
        m0_0 = (pi12*x0 + pi16*x0 + pi20*x0 + pi3 + pi4*x0 + pi8*x0 - 2.0*x1 + 2.0*x11 + 2.0*x13 +
            2.0*x14 + 2.0*x16 + 2.0*x17 + 2.0*x18 + 2.0*x19 - 2.0*x2 + 2.0*x21 + 2.0*x22 + 2.0*x23
            + 2.0*x25 + 2.0*x26 + 2.0*x28 - 2.0*x3 - 2.0*x4 - 2.0*x5 + 2.0*x7 + x74 + 2.0*x9)
        m0_1 = x16 + x17 + x18 + x19 - x5 + x7 + x74 + x78
        m0_2 = x78 + x82
        m0_3 = x77 + x86
        m0_4 = x76 + x90
        m0_5 = x75 + x94
        m1_1 = x74
        m1_2 = x82
        m1_3 = x86
        m1_4 = x90
        m1_5 = x94
        m2_2 = x73
        m2_3 = x85
        m2_4 = x89
        m2_5 = x93
        m3_3 = x72
        m3_4 = x88
        m3_5 = x92
        m4_4 = x71
        m4_5 = x91
        m5_5 = pi23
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
        ax5 = ax4 - l4*(v4*c4)
        ay5 = ay4 - l4*(v4*s4)
        w5 = w4 + qd5
        v5 = w5*w5
        rx5 = pi21*c5 - pi22*s5
        ry5 = pi21*s5 + pi22*c5
        fx5 = pi20*ax5 - v5*rx5
        fy5 = pi20*ay5 - v5*ry5
        nn5 = rx5*ay5 - ry5*ax5
        b5 = nn5
        gx5 = fx5
        gy5 = fy5
        b4 = nn4 + b5 + l4*(c4*gy5 - s4*gx5)
        gx4 = gx5 + fx4
        gy4 = gy5 + fy4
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
        h5 = b5 + fv5 + fc5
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
        l4 = lengths[4]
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
        pi16 = pi[16]
        pi17 = pi[17]
        pi18 = pi[18]
        pi19 = pi[19]
        pi23 = pi[23]
        x0 = (l0*l0)
        x1 = l0*pi10*s0_2
        x2 = l0*pi14*s0_3
        x3 = l0*pi18*s0_4
        x5 = l0*pi6*s0_1
        x6 = c0_1*l0
        x7 = pi5*x6
        x8 = c0_2*l0
        x9 = pi9*x8
        x10 = c0_3*l0
        x11 = pi13*x10
        x12 = c0_4*l0
        x13 = pi17*x12
        x15 = l1*x6
        x16 = pi12*x15
        x17 = pi16*x15
        x19 = pi8*x15
        x20 = l2*x8
        x21 = pi12*x20
        x22 = pi16*x20
        x24 = l3*x10
        x25 = pi16*x24
        x29 = (l1*l1)
        x30 = l1*pi10*s1_2
        x31 = l1*pi14*s1_3
        x32 = l1*pi18*s1_4
        x34 = c1_2*l1
        x35 = pi9*x34
        x36 = c1_3*l1
        x37 = pi13*x36
        x38 = c1_4*l1
        x39 = pi17*x38
        x41 = l2*x34
        x42 = pi12*x41
        x43 = pi16*x41
        x45 = l3*x36
        x46 = pi16*x45
        x49 = (l2*l2)
        x50 = l2*pi14*s2_3
        x51 = l2*pi18*s2_4
        x53 = c2_3*l2
        x54 = pi13*x53
        x55 = c2_4*l2
        x56 = pi17*x55
        x58 = l3*x53
        x59 = pi16*x58
        x62 = (l3*l3)
        x63 = l3*pi18*s3_4
        x65 = c3_4*l3
        x66 = pi17*x65
        x71 = pi19 + pi23
        x72 = pi15 + pi16*x62 - 2.0*x63 + 2.0*x66 + x71
        x73 = pi11 + pi12*x49 + pi16*x49 - 2.0*x50 - 2.0*x51 + 2.0*x54 + 2.0*x56 + 2.0*x59 + x72
        x74 = (pi12*x29 + pi16*x29 + pi7 + pi8*x29 - 2.0*x30 - 2.0*x31 - 2.0*x32 + 2.0*x35 +
            2.0*x37 + 2.0*x39 + 2.0*x42 + 2.0*x43 + 2.0*x46 + x73)
        x76 = x13 - x3
        x77 = x11 - x2 + x25 + x76
        x78 = -x1 + x21 + x22 + x77 + x9
        x80 = -x32 + x39
        x81 = -x31 + x37 + x46 + x80
        x82 = -x30 + x35 + x42 + x43 + x73 + x81
        x84 = -x51 + x56
        x85 = -x50 + x54 + x59 + x72 + x84
        x86 = x81 + x85
        x88 = -x63 + x66 + x71
        x89 = x84 + x88
        x90 = x80 + x89
        x91 = pi23
        x92 = x91
        x93 = x92
        x94 = x93
        m0_0 = (pi12*x0 + pi16*x0 + pi3 + pi4*x0 + pi8*x0 - 2.0*x1 + 2.0*x11 + 2.0*x13 + 2.0*x16 +
            2.0*x17 + 2.0*x19 - 2.0*x2 + 2.0*x21 + 2.0*x22 + 2.0*x25 - 2.0*x3 - 2.0*x5 + 2.0*x7 +
            x74 + 2.0*x9)
        m0_1 = x16 + x17 + x19 - x5 + x7 + x74 + x78
        m0_2 = x78 + x82
        m0_3 = x77 + x86
        m0_4 = x76 + x90
        m0_5 = x94
        m1_1 = x74
        m1_2 = x82
        m1_3 = x86
        m1_4 = x90
        m1_5 = x94
        m2_2 = x73
        m2_3 = x85
        m2_4 = x89
        m2_5 = x93
        m3_3 = x72
        m3_4 = x88
        m3_5 = x92
        m4_4 = x71
        m4_5 = x91
        m5_5 = pi23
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
        b5 = 0.0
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
        h5 = b5 + fv5 + fc5
    return (m0_0, m0_1, m0_2, m0_3, m0_4, m0_5, m1_1, m1_2, m1_3, m1_4, m1_5, m2_2, m2_3, m2_4,
            m2_5, m3_3, m3_4, m3_5, m4_4, m4_5, m5_5, h0, h1, h2, h3, h4, h5)


@inline_kernel
def forward_dynamics_solve(terms, tau, out):
    """Fill ``out`` (6,) with ``M^-1 (tau - h)`` from ``forward_dynamics_terms``.

    By LDL^T without square roots; an M whose last column is one number I (a rotor last
    link: the paper's arm) by the reduced system of the other joints, (A - I 1 1^T) x =
    r - r_last, and x_last = r_last / I - sum(x), its Schur complement. M not positive
    definite (NaN included) gives NaN, as the generic kernel's Cholesky does.
    """
    (m0_0, m0_1, m0_2, m0_3, m0_4, m0_5, m1_1, m1_2, m1_3, m1_4, m1_5, m2_2, m2_3, m2_4, m2_5,
     m3_3, m3_4, m3_5, m4_4, m4_5, m5_5, h0, h1, h2, h3, h4, h5) = terms
    r0 = tau[0] - h0
    r1 = tau[1] - h1
    r2 = tau[2] - h2
    r3 = tau[3] - h3
    r4 = tau[4] - h4
    r5 = tau[5] - h5
    # the last link a rotor: reduce to the first 5 joints
    if m0_5 == m5_5 and m1_5 == m5_5 and m2_5 == m5_5 and m3_5 == m5_5 and m4_5 == m5_5:
        if not m5_5 > 0.0:
            out[:] = math.nan
            return
        b0_0 = m0_0 - m5_5
        b0_1 = m0_1 - m5_5
        b0_2 = m0_2 - m5_5
        b0_3 = m0_3 - m5_5
        b0_4 = m0_4 - m5_5
        b1_1 = m1_1 - m5_5
        b1_2 = m1_2 - m5_5
        b1_3 = m1_3 - m5_5
        b1_4 = m1_4 - m5_5
        b2_2 = m2_2 - m5_5
        b2_3 = m2_3 - m5_5
        b2_4 = m2_4 - m5_5
        b3_3 = m3_3 - m5_5
        b3_4 = m3_4 - m5_5
        b4_4 = m4_4 - m5_5
        s0 = r0 - r5
        s1 = r1 - r5
        s2 = r2 - r5
        s3 = r3 - r5
        s4 = r4 - r5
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
        e4_0 = b0_4
        L4_0 = e4_0*u0
        d1 = b1_1 - L1_0*e1_0
        if not d1 > 0.0:
            out[:] = math.nan
            return
        u1 = 1.0/d1
        e2_1 = b1_2 - L2_0*e1_0
        L2_1 = e2_1*u1
        e3_1 = b1_3 - L3_0*e1_0
        L3_1 = e3_1*u1
        e4_1 = b1_4 - L4_0*e1_0
        L4_1 = e4_1*u1
        d2 = b2_2 - L2_0*e2_0 - L2_1*e2_1
        if not d2 > 0.0:
            out[:] = math.nan
            return
        u2 = 1.0/d2
        e3_2 = b2_3 - L3_0*e2_0 - L3_1*e2_1
        L3_2 = e3_2*u2
        e4_2 = b2_4 - L4_0*e2_0 - L4_1*e2_1
        L4_2 = e4_2*u2
        d3 = b3_3 - L3_0*e3_0 - L3_1*e3_1 - L3_2*e3_2
        if not d3 > 0.0:
            out[:] = math.nan
            return
        u3 = 1.0/d3
        e4_3 = b3_4 - L4_0*e3_0 - L4_1*e3_1 - L4_2*e3_2
        L4_3 = e4_3*u3
        d4 = b4_4 - L4_0*e4_0 - L4_1*e4_1 - L4_2*e4_2 - L4_3*e4_3
        if not d4 > 0.0:
            out[:] = math.nan
            return
        u4 = 1.0/d4
        y0 = s0
        y1 = s1 - L1_0*y0
        y2 = s2 - L2_0*y0 - L2_1*y1
        y3 = s3 - L3_0*y0 - L3_1*y1 - L3_2*y2
        y4 = s4 - L4_0*y0 - L4_1*y1 - L4_2*y2 - L4_3*y3
        z4 = y4*u4
        z3 = y3*u3 - L4_3*z4
        z2 = y2*u2 - L3_2*z3 - L4_2*z4
        z1 = y1*u1 - L2_1*z2 - L3_1*z3 - L4_1*z4
        z0 = y0*u0 - L1_0*z1 - L2_0*z2 - L3_0*z3 - L4_0*z4
        x0 = z0
        x1 = z1
        x2 = z2
        x3 = z3
        x4 = z4
        out[0] = x0
        out[1] = x1
        out[2] = x2
        out[3] = x3
        out[4] = x4
        out[5] = r5/m5_5 - x0 - x1 - x2 - x3 - x4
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
    e5_0 = m0_5
    L5_0 = e5_0*u0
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
    e5_1 = m1_5 - L5_0*e1_0
    L5_1 = e5_1*u1
    d2 = m2_2 - L2_0*e2_0 - L2_1*e2_1
    if not d2 > 0.0:
        out[:] = math.nan
        return
    u2 = 1.0/d2
    e3_2 = m2_3 - L3_0*e2_0 - L3_1*e2_1
    L3_2 = e3_2*u2
    e4_2 = m2_4 - L4_0*e2_0 - L4_1*e2_1
    L4_2 = e4_2*u2
    e5_2 = m2_5 - L5_0*e2_0 - L5_1*e2_1
    L5_2 = e5_2*u2
    d3 = m3_3 - L3_0*e3_0 - L3_1*e3_1 - L3_2*e3_2
    if not d3 > 0.0:
        out[:] = math.nan
        return
    u3 = 1.0/d3
    e4_3 = m3_4 - L4_0*e3_0 - L4_1*e3_1 - L4_2*e3_2
    L4_3 = e4_3*u3
    e5_3 = m3_5 - L5_0*e3_0 - L5_1*e3_1 - L5_2*e3_2
    L5_3 = e5_3*u3
    d4 = m4_4 - L4_0*e4_0 - L4_1*e4_1 - L4_2*e4_2 - L4_3*e4_3
    if not d4 > 0.0:
        out[:] = math.nan
        return
    u4 = 1.0/d4
    e5_4 = m4_5 - L5_0*e4_0 - L5_1*e4_1 - L5_2*e4_2 - L5_3*e4_3
    L5_4 = e5_4*u4
    d5 = m5_5 - L5_0*e5_0 - L5_1*e5_1 - L5_2*e5_2 - L5_3*e5_3 - L5_4*e5_4
    if not d5 > 0.0:
        out[:] = math.nan
        return
    u5 = 1.0/d5
    y0 = r0
    y1 = r1 - L1_0*y0
    y2 = r2 - L2_0*y0 - L2_1*y1
    y3 = r3 - L3_0*y0 - L3_1*y1 - L3_2*y2
    y4 = r4 - L4_0*y0 - L4_1*y1 - L4_2*y2 - L4_3*y3
    y5 = r5 - L5_0*y0 - L5_1*y1 - L5_2*y2 - L5_3*y3 - L5_4*y4
    z5 = y5*u5
    z4 = y4*u4 - L5_4*z5
    z3 = y3*u3 - L4_3*z4 - L5_3*z5
    z2 = y2*u2 - L3_2*z3 - L4_2*z4 - L5_2*z5
    z1 = y1*u1 - L2_1*z2 - L3_1*z3 - L4_1*z4 - L5_1*z5
    z0 = y0*u0 - L1_0*z1 - L2_0*z2 - L3_0*z3 - L4_0*z4 - L5_0*z5
    out[0] = z0
    out[1] = z1
    out[2] = z2
    out[3] = z3
    out[4] = z4
    out[5] = z5


@inline_kernel
def forward_dynamics_ws(lengths, gravity, mode, eps, pi, q, qd, tau, ws, out):
    """Fill ``out`` (6,) with ``M^-1 (tau - V - G - F)`` (``ws`` unused)."""
    forward_dynamics_solve(forward_dynamics_terms(lengths, gravity, mode, eps, pi, q, qd), tau,
                           out)


@inline_kernel
def forward_dynamics_keep_ws(lengths, gravity, mode, eps, pi, q, qd, tau, ws, out, keep):
    """:func:`forward_dynamics_ws`, keeping its terms and (q, qd) in ``keep`` (8, 6).

    Rows 0-1 the state, row 2 a flag (1.0: kept), rows 3 on the terms.
    """
    terms = forward_dynamics_terms(lengths, gravity, mode, eps, pi, q, qd)
    for i in range(6):
        keep[0, i] = q[i]
        keep[1, i] = qd[i]
    keep[2, 0] = 1.0
    keep[3, 0] = terms[0]
    keep[3, 1] = terms[1]
    keep[3, 2] = terms[2]
    keep[3, 3] = terms[3]
    keep[3, 4] = terms[4]
    keep[3, 5] = terms[5]
    keep[4, 0] = terms[6]
    keep[4, 1] = terms[7]
    keep[4, 2] = terms[8]
    keep[4, 3] = terms[9]
    keep[4, 4] = terms[10]
    keep[4, 5] = terms[11]
    keep[5, 0] = terms[12]
    keep[5, 1] = terms[13]
    keep[5, 2] = terms[14]
    keep[5, 3] = terms[15]
    keep[5, 4] = terms[16]
    keep[5, 5] = terms[17]
    keep[6, 0] = terms[18]
    keep[6, 1] = terms[19]
    keep[6, 2] = terms[20]
    keep[6, 3] = terms[21]
    keep[6, 4] = terms[22]
    keep[6, 5] = terms[23]
    keep[7, 0] = terms[24]
    keep[7, 1] = terms[25]
    keep[7, 2] = terms[26]
    forward_dynamics_solve(terms, tau, out)


@inline_kernel
def forward_dynamics_reuse_ws(lengths, q, qd, tau, out, keep):
    """Fill ``out`` (6,) from the terms in ``keep`` if they are of (q, qd): True if so.

    Those of :func:`forward_dynamics_keep_ws`, bit for bit; else False, ``out``
    untouched (the caller computes them; ``lengths`` unused). The caller keeps them of
    the parameters it runs: it clears the flag when they change.
    """
    if keep[2, 0] != 1.0:
        return False
    for i in range(6):
        if not (same_number(keep[0, i], q[i]) and same_number(keep[1, i], qd[i])):
            return False
    forward_dynamics_solve((
                keep[3, 0], keep[3, 1], keep[3, 2], keep[3, 3], keep[3, 4], keep[3, 5],
                keep[4, 0], keep[4, 1], keep[4, 2], keep[4, 3], keep[4, 4], keep[4, 5],
                keep[5, 0], keep[5, 1], keep[5, 2], keep[5, 3], keep[5, 4], keep[5, 5],
                keep[6, 0], keep[6, 1], keep[6, 2], keep[6, 3], keep[6, 4], keep[6, 5],
                keep[7, 0], keep[7, 1], keep[7, 2]), tau, out)
    return True

