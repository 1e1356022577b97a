"""The one Numba decorator of the package, and the loop's borrowed-array helper.

``cache=True``: a second process loads machine code from ``__pycache__`` instead of
compiling. ``error_model="numpy"``: division follows IEEE (inf/NaN) instead of
raising, which removes a branch from every division in the hot path; the loop
checks for non-finite states itself. No ``fastmath``: results stay bit-reproducible.
"""

from numba import njit, types
from numba.core import cgutils
from numba.extending import intrinsic, overload

kernel = njit(cache=True, error_model="numpy")

#: For small kernels called in the hot loop: inlined at Numba IR level, which removes
#: the call and the reference counting of every array argument.
inline_kernel = njit(cache=True, error_model="numpy", inline="always")


def unowned(x):
    """``x`` (an array, or a tuple of arrays and scalars, nested) without its owner.

    Compiled, the arrays come back as views whose memory owner is NULL, so Numba's
    reference counting of every local array, view and tuple item becomes a no-op:
    no atomic increment and decrement each time a kernel takes an argument, unpacks
    a tuple or slices a row (measured: about 220 of each a sample in the paper-5.2
    loop, a third of its time). The caller must keep the owners alive while the
    views are used (arguments are; see :func:`keep_alive` for arrays made inside a
    kernel), and no view may be returned or stored. In Python: ``x`` itself.
    """
    return x


def keep_alive(x):
    """Use ``x`` here, so that its arrays outlive the :func:`unowned` views of them."""


def _strip(context, builder, ty, val):
    if isinstance(ty, types.Array):
        ary = context.make_array(ty)(context, builder, value=val)
        ary.meminfo = cgutils.get_null_value(ary.meminfo.type)
        ary.parent = cgutils.get_null_value(ary.parent.type)
        return ary._getvalue()
    if isinstance(ty, types.BaseTuple):
        for i, item in enumerate(ty):
            val = builder.insert_value(
                val, _strip(context, builder, item, builder.extract_value(val, i)), i)
    return val


@intrinsic
def _unowned(typingctx, x):
    def codegen(context, builder, sig, args):
        return _strip(context, builder, sig.args[0], args[0])

    return x(x), codegen


@overload(unowned, jit_options={"cache": True})
def _unowned_impl(x):
    return lambda x: _unowned(x)


@overload(keep_alive, jit_options={"cache": True})
def _keep_alive_impl(x):
    return lambda x: None
