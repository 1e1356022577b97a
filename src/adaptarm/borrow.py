"""Arrays without their owners: Numba's reference counting taken out of the hot paths.

- :func:`unowned`: a structure's arrays as views whose owner is NULL, so that taking an
  argument, unpacking a tuple or slicing a row costs no atomic increment and decrement.
- :func:`held` and :func:`borrowed`: a structure stored once as bytes (its native value,
  the owners removed) and read back from their address: how the step API enters
  compiled code without unboxing the controller's structures at every call.
- :func:`keep_alive`: arrays made inside a kernel outlive the unowned views of them.

Each comes with what Numba's alias analysis must know of it (what it returns is memory
the caller owns), or dead-code elimination would drop writes made through it.
"""

from numba import types
from numba.core import cgutils, ir, ir_utils
from numba.extending import intrinsic, overload

from adaptarm.jit import LINKED_ONLY

_LINKED = {"cache": True, **LINKED_ONLY}  # the overloads' below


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


@overload(unowned, jit_options=_LINKED)
def _unowned_impl(x):
    return lambda x: _unowned(x)


def _unowned_aliases(lhs, args, alias_map, arg_aliases):
    """Numba's alias analysis: ``unowned(x)`` is ``x`` (its arrays are the same memory).

    Without this, dead-code elimination (run after an overload is inlined) would take
    a write into an argument's array, reached through ``unowned``, for a write into a
    fresh local array that nothing reads, and drop it.
    """
    arg_aliases.add(lhs)  # conservative: whatever it returns is memory the caller owns


ir_utils.alias_func_extensions[("unowned", __name__)] = _unowned_aliases


def _tuple_field_aliases(instr, args, typemap, func_ir, alias_map, arg_aliases):
    """Numba's alias analysis: a field of a tuple is memory of the tuple.

    ``s.e[i] = v`` writes into an array that ``s`` (a named tuple) holds. Numba relates
    ``getattr(s, "e")`` to ``s`` only when ``s`` is (an alias of) an argument, so after
    an overload is inlined its dead-code elimination drops writes into the fields of a
    locally made tuple that is read later only through another ``getattr``. Relate
    them always (and a tuple unpacking's iterator to its tuple). Numba keeps one such
    extension a statement kind, process-wide: one registered before this module's
    import (another library's) runs too.
    """
    if _OTHER_ASSIGN_ALIASES is not None:
        _OTHER_ASSIGN_ALIASES(instr, args, typemap, func_ir, alias_map, arg_aliases)
    if not isinstance(instr, ir.Assign) or not isinstance(instr.value, ir.Expr):
        return
    expr = instr.value
    if expr.op in ("getattr", "exhaust_iter") and typemap is not None and isinstance(
            typemap.get(expr.value.name), types.BaseTuple):
        ir_utils._add_alias(instr.target.name, expr.value.name, alias_map, arg_aliases)


_registered = ir_utils.alias_analysis_extensions.get(ir.Assign)
_OTHER_ASSIGN_ALIASES = (globals().get("_OTHER_ASSIGN_ALIASES")  # reloaded: what it chained
                         if getattr(_registered, "__module__", None) == __name__
                         else _registered)
ir_utils.alias_analysis_extensions[ir.Assign] = _tuple_field_aliases


def held(x):
    """``x`` (a tuple of arrays and scalars, nested), stored in a new byte array.

    Compiled only. The bytes are ``x``'s native value with its arrays' owners removed
    (:func:`unowned`): :func:`borrowed` reads back the fields a kernel uses, one load
    each, where entering compiled code with ``x`` itself types and unboxes every array
    of it (tens of microseconds for the controller's structures). The caller keeps ``x``'s
    arrays alive (and unresized) for as long as the bytes are read.
    """
    raise TypeError("held() runs compiled only")


def borrowed(address, ty):
    """The value :func:`held` stored at ``address`` (its bytes' data), of type ``ty``.

    Compiled only; ``ty`` is the held value's Numba type, passed as an argument (a
    ``TypeRef``: nothing to unbox). Its arrays have no owner (:func:`unowned`).
    """
    raise TypeError("borrowed() runs compiled only")


@intrinsic
def _sizeof(typingctx, x):
    def codegen(context, builder, sig, args):
        size = context.get_abi_sizeof(context.get_value_type(sig.args[0]))
        return context.get_constant(types.intp, size)

    return types.intp(x), codegen


@intrinsic
def _store_unowned(typingctx, x, buf):
    def codegen(context, builder, sig, args):
        ty = sig.args[0]
        data = context.make_array(sig.args[1])(context, builder, value=args[1]).data
        ptr = builder.bitcast(data, context.get_value_type(ty).as_pointer())
        builder.store(_strip(context, builder, ty, args[0]), ptr)
        return context.get_dummy_value()

    return types.none(x, buf), codegen


def _load_leaves(builder, ptr):
    """The aggregate at ``ptr``, loaded a scalar field at a time.

    One load of the whole aggregate (thousands of bytes for the controller's structures)
    copies all of it each call; loads of its scalar fields, inserted into the value,
    are each removed by LLVM where nothing reads that field.
    """
    from llvmlite import ir as llvm_ir

    ty = ptr.type.pointee
    if not isinstance(ty, llvm_ir.BaseStructType | llvm_ir.ArrayType):
        return builder.load(ptr)
    value = llvm_ir.Constant(ty, llvm_ir.Undefined)
    count = len(ty.elements) if isinstance(ty, llvm_ir.BaseStructType) else ty.count
    zero = llvm_ir.Constant(llvm_ir.IntType(32), 0)
    for i in range(count):
        leaf = _load_leaves(builder, builder.gep(ptr, [zero, llvm_ir.Constant(
            llvm_ir.IntType(32), i)], inbounds=True))
        value = builder.insert_value(value, leaf, i)
    return value


@intrinsic
def _load_unowned(typingctx, address, ty):
    held_ty = ty.instance_type

    def codegen(context, builder, sig, args):
        ptr = builder.inttoptr(args[0], context.get_value_type(held_ty).as_pointer())
        return _load_leaves(builder, ptr)

    return held_ty(address, ty), codegen


@overload(held, jit_options=_LINKED)
def _held_impl(x):
    import numpy as np

    def impl(x):
        buf = np.empty(_sizeof(x), np.uint8)  # NRT's allocations: aligned for any field
        _store_unowned(x, buf)
        return buf

    return impl


@overload(borrowed, jit_options=_LINKED)
def _borrowed_impl(address, ty):
    return lambda address, ty: _load_unowned(address, ty)


# Numba's alias analysis: what borrowed() returns is memory the caller owns (as unowned())
ir_utils.alias_func_extensions[("borrowed", __name__)] = _unowned_aliases


@overload(keep_alive, jit_options=_LINKED)
def _keep_alive_impl(x):
    return lambda x: None
