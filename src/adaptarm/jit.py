"""The package's Numba decorators, and the loop's borrowed-array helpers.

Four decorators:

- :data:`kernel`: compiled, for every caller (entry points, and the allocating forms
  users call); :data:`loop_kernel`, the loop's, also releases the GIL.
- :func:`inline_kernel`: the pieces of the loop. Each is compiled once (per argument
  types) as its own function, marked LLVM ``alwaysinline`` (Numba's ``forceinline``),
  so LLVM inlines it into its compiled callers: no call at run time, and one Numba
  compilation shared by every caller (the loop, the step API) instead of one copy of
  its Numba IR per call site, which is what Numba's ``inline="always"`` does (the
  loop's build took 205-218 s of CPU that way, 96 s this way, with the same speed:
  ``docs/benchmarks.md``). Python callers run the Python function itself. So the
  loop's code, run as Python, compiles nothing: that is the interpreted engine (a
  Python plant, or the first run while the compiled loop builds), and it gives the
  compiled loop's numbers bit for bit (tested).
- :func:`call_kernel`: as :func:`inline_kernel`, but compiled callers call it instead:
  for the loop's cold paths (the comparators), which would make it slower to compile.

Entry points (:data:`kernel`, :data:`loop_kernel`) are built without LLVM's loop
vectorizer (``NUMBA_LOOP_VECTORIZE=0`` for that build only; the pieces they compile
on the way are built the same way): the loops here run over 3 to 10 joints, where
vectorized copies only cost build time. Measured on paper-5.2's loop: 96 -> 60 s of CPU
to build, and 0-2 % faster; the ur5-payload loop 155 -> 97 s, 1-2 % faster (112 s
in a later measurement, after ABA's scratch joined its workspace; ``docs/benchmarks.md``).

``cache=True``: a second process loads machine code from ``__pycache__`` instead of
compiling. ``error_model="numpy"``: division follows IEEE (inf/NaN) instead of
raising, which removes a branch from every division in the hot path; the loop
checks for non-finite states itself (the interpreted engine runs under
``numpy.errstate(all="ignore")`` to match). No ``fastmath``: results stay
bit-reproducible.
"""

import contextlib

from numba import njit, types
from numba.core import cgutils, config, ir, ir_utils
from numba.core.compiler_lock import global_compiler_lock
from numba.core.registry import CPUDispatcher
from numba.extending import intrinsic, overload


def _as(disp, cls):
    """``disp``, a Numba dispatcher, made a ``cls`` (a subclass of its own class)."""
    if isinstance(disp, CPUDispatcher):  # not under NUMBA_DISABLE_JIT
        disp.__class__ = cls
    return disp


@contextlib.contextmanager
def _llvm_settings(**settings):
    """Numba's LLVM settings (``numba.core.config``) changed while a build runs, then restored."""
    saved = {k: getattr(config, k) for k in settings}
    try:
        for k, v in settings.items():
            setattr(config, k, v)
        yield
    finally:
        for k, v in saved.items():
            setattr(config, k, v)


class _EntryDispatcher(CPUDispatcher):
    """An entry point's dispatcher: built without LLVM's loop vectorizer."""

    def compile(self, sig):
        with global_compiler_lock, _llvm_settings(LOOP_VECTORIZE=False):  # one build at a time
            return super().compile(sig)


def _entry(decorator):
    return lambda fn: _as(decorator(fn), _EntryDispatcher)


kernel = _entry(njit(cache=True, error_model="numpy"))
#: The loop's entry point: a :data:`kernel` that releases the GIL while it runs, so that
#: threads run several loops at once (:func:`adaptarm.batch.simulate_batch`).
loop_kernel = _entry(njit(cache=True, error_model="numpy", nogil=True))
_inlined = njit(cache=True, error_model="numpy", forceinline=True,  # LLVM alwaysinline
               no_cpython_wrapper=True, no_cfunc_wrapper=True)  # never called from Python
_called = njit(cache=True, error_model="numpy", no_cpython_wrapper=True, no_cfunc_wrapper=True)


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
    them always (and a tuple unpacking's iterator to its tuple).
    """
    if not isinstance(instr, ir.Assign) or not isinstance(instr.value, ir.Expr):
        return
    expr = instr.value
    if expr.op in ("getattr", "exhaust_iter") and typemap is not None and isinstance(
            typemap.get(expr.value.name), types.BaseTuple):
        ir_utils._add_alias(instr.target.name, expr.value.name, alias_map, arg_aliases)


ir_utils.alias_analysis_extensions[ir.Assign] = _tuple_field_aliases


@overload(keep_alive, jit_options={"cache": True})
def _keep_alive_impl(x):
    return lambda x: None



class _DualDispatcher(CPUDispatcher):
    """A Numba dispatcher whose Python callers run the Python function itself."""

    def __call__(self, *args, **kwargs):
        return self.py_func(*args, **kwargs)




def inline_kernel(fn):
    """A piece of the loop: inlined into compiled callers, Python for Python callers."""
    return _as(_inlined(fn), _DualDispatcher)


def call_kernel(fn):
    """A cold path of the loop: called (not inlined) by compiled callers, Python for Python."""
    return _as(_called(fn), _DualDispatcher)
