"""The loop's copies, as explicit loops over arrays of one shape.

Numba compiles a slice assignment (``out[:] = src``, ``record.q[row] = x[:n]``) as
NumPy's: a run-time test of whether the two arrays overlap (a copy of the source
first if they do), broadcasting, general strides. That is tens of instructions and
branches for a copy of three numbers; with some 25 such copies a sample they were
3 % of the paper arm's loop (``docs/benchmarks.md``). These loops do the copy alone:
the two arrays must not overlap (or be the same array), as none of the loop's do.
"""

from adaptarm.jit import inline_kernel


@inline_kernel
def copy_into(src, out):
    """``out[:] = src`` for two 1-d arrays of one length that do not overlap."""
    copy_sized(src, out, out.shape[0])


@inline_kernel
def copy_sized(src, out, n):
    """``out[:n] = src[:n]``, ``n`` given (a constant where the caller knows it)."""
    for i in range(n):
        out[i] = src[i]


@inline_kernel
def copy_matrix_into(src, out):
    """``out[:, :] = src`` for two 2-d arrays of one shape that do not overlap."""
    for i in range(out.shape[0]):
        for j in range(out.shape[1]):
            out[i, j] = src[i, j]
