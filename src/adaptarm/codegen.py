"""Numba code libraries that leave their optimization and machine code to their callers.

Numba compiles each function into a code library, optimizes it as a module and makes
its machine code when the library is finalized. The loop's pieces are nested
(:func:`adaptarm.jit.inline_kernel`): each is linked, as LLVM code, into its callers,
and the loop's library holds them all, optimized again there as one module and made
into machine code there. A piece's own module optimization and machine code, each its
whole inlined body once more, were a third of the UR5 loop's LLVM time, and nothing
ran them (``docs/benchmarks.md``, 2026-12-22).
Inside this package's builds (:func:`lazy_code`, entered by :mod:`adaptarm.jit`'s
dispatchers) a library without a Python or C wrapper skips both (but Numba's cheap
module pass); its machine code is made only if a pointer into it is asked for.
"""

import contextlib
import threading
import weakref

import llvmlite.binding as ll
import llvmlite.ir as llvmir
from numba.core.codegen import JITCodeLibrary, RuntimeLinker


class LazyCodeLibrary(JITCodeLibrary):
    """A Numba code library that, called only from compiled code, leaves its code to them.

    A function without a Python or C wrapper (every piece of the loop, and the Numba
    implementations they use) is never called through its own machine code: its LLVM
    module is linked into each caller's, optimized and made into machine code there.
    Such a library here gets Numba's function passes and its cheap module pass (the
    inlining of its own callees, which spares its callers that work), not the full
    module optimization; it makes machine code only when a pointer into it is asked for,
    and until then is cached as LLVM bitcode (which callers link from either way). Any
    other library is Numba's own.
    """

    _deferred = False  # finalized without machine code
    _numba_way = False  # recursion involved: Numba's own handling

    def _defines(self, name) -> bool:
        return any(fn.name == name and not fn.is_declaration for fn in self._final_module.functions)

    def finalize(self):
        """Numba's; as Numba does it (machine code for all) where recursion is involved."""
        if any(_recursive(lib._final_module) for lib in self._linking_libraries) or \
                _recursive(self._final_module):
            # a recursive call goes through a slot Numba's runtime linker fills when the
            # modules reach the engine: give it every module, as Numba does
            self._numba_way = True
            for lib in self._linking_libraries:
                if isinstance(lib, LazyCodeLibrary):
                    lib._make_code()
        super().finalize()

    def _linked_only(self) -> bool:
        if self._numba_way:
            return False
        defined = [fn.name for fn in self._final_module.functions if not fn.is_declaration]
        return bool(defined) and not any(name.startswith(("cpython.", "cfunc."))
                                         for name in defined)

    def _optimize_final_module(self):
        if not self._linked_only():
            return super()._optimize_final_module()
        cg = self._codegen
        pm, pb = cg._module_pass_manager(loop_vectorize=cg._loopvect, slp_vectorize=False,
                                         opt=cg._opt_level, cost="cheap")
        pm.run(self._final_module, pb)

    def _finalize_final_module(self):
        if not self._linked_only():
            # callable from Python or C, or machine code loaded from a cache: as Numba does
            return super()._finalize_final_module()
        self._finalize_dynamic_globals()
        self._verify_declare_only_symbols()
        self._final_module._CPUCodeLibrary__library = weakref.proxy(self)  # Numba's hooks
        self._finalized = True
        self._deferred = True

    def _make_code(self):
        if self._deferred:
            self._deferred = False
            self._finalized = False
            super()._finalize_final_module()

    def get_pointer_to_function(self, name):
        """The address of ``name``'s machine code (made now if it is not yet), or 0."""
        self._ensure_finalized()
        if self._deferred:
            if not self._defines(name):
                return 0  # as Numba's answer for a name it does not define
            self._make_code()
        return super().get_pointer_to_function(name)

    def serialize_using_object_code(self):
        """The cache's form of this library: its machine code, or its bitcode until it has some."""
        self._ensure_finalized()
        return self.serialize_using_bitcode() if self._deferred else \
            super().serialize_using_object_code()


_depth = threading.local()


def _recursive(module) -> bool:
    """Whether ``module`` calls through one of Numba's slots for recursive calls."""
    return any(gv.name.startswith(RuntimeLinker.PREFIX) for gv in module.global_variables)


def _define_env(codegen, env_name) -> None:
    """Give the JIT engine the global ``env_name``, as the function's own module would.

    Numba points each function's environment global at its environment when it is
    lowered; the callers that inline the function read that global (its dynamic
    exceptions' arguments are built from it, for one). Its own module, whose machine
    code is not made, would have been the global's first definition in the engine: this
    one-global module is that definition instead.
    """
    module = llvmir.Module(name=f"env.{env_name}")
    module.triple = ll.get_process_triple()
    gv = llvmir.GlobalVariable(module, llvmir.IntType(8).as_pointer(), name=env_name)
    gv.linkage = "common"  # as Numba declares it
    gv.initializer = llvmir.Constant(gv.type.pointee, None)
    parsed = ll.parse_assembly(str(module))
    parsed.data_layout = codegen._data_layout
    codegen._engine.add_module(parsed)
    codegen._engine.finalize_object()


@contextlib.contextmanager
def lazy_code():
    """Libraries created meanwhile (this package's builds) are :class:`LazyCodeLibrary`'s.

    Numba sets the environment global of each function it lowers, which has no address
    in a library whose machine code is not made yet: :func:`_define_env` defines it.
    """
    from numba.core.registry import cpu_target

    codegen = cpu_target.target_context.codegen()
    depth = getattr(_depth, "n", 0)
    if depth == 0:
        set_env = codegen.set_env

        def lazy_set_env(env_name, env):
            if not codegen._engine.get_global_value_address(env_name):
                _define_env(codegen, env_name)
            set_env(env_name, env)

        codegen._library_class, codegen.set_env = LazyCodeLibrary, lazy_set_env
    _depth.n = depth + 1
    try:
        yield
    finally:
        _depth.n = depth
        if depth == 0:
            del codegen._library_class, codegen.set_env
