"""The one Numba decorator of the package.

``cache=True``: a second process loads machine code from ``__pycache__`` instead of
compiling. ``error_model="numpy"``: division follows IEEE (inf/NaN) instead of
raising, which removes a branch from every division in the hot path; the loop
checks for non-finite states itself. No ``fastmath``: results stay bit-reproducible.
"""

from numba import njit

kernel = njit(cache=True, error_model="numpy")

#: For small kernels called in the hot loop: inlined at Numba IR level, which removes
#: the call and the reference counting of every array argument.
inline_kernel = njit(cache=True, error_model="numpy", inline="always")
