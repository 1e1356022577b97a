"""The package's Numba decorators (the borrowed-array helpers: :mod:`adaptarm.borrow`).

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
compiling. Numba keys a function's cache by its own source file only, but the loop's
machine code holds every piece inlined into it, from a dozen files: after an upgrade
that changed only ``robots/planar_closed/n3.py``, Numba would load the old loop (it
did, on CI: the interpreted engine then disagreed with it). So every cache of this
package is keyed by the contents of all its compiled core too (:data:`KERNEL_SOURCES`,
:func:`kernel_sources_digest`): any change there builds everything anew.

``error_model="numpy"``: division follows IEEE (inf/NaN) instead of raising, which
removes a branch from every division in the hot path; the loop checks for non-finite
states itself (the interpreted engine runs under ``numpy.errstate(all="ignore")`` to
match). No ``fastmath``: results stay bit-reproducible.
"""

import contextlib
import functools
import hashlib
import os
import pickle
from pathlib import Path

from numba import njit
from numba.core import config
from numba.core.caching import CompileResultCacheImpl, FunctionCache, IndexDataCacheFile
from numba.core.compiler_lock import global_compiler_lock
from numba.core.registry import CPUDispatcher

from adaptarm.codegen import lazy_code

#: LLVM CPU models measured to build the same code faster than the host's own model: the
#: host's name -> the model Numba gives LLVM instead (the host's instruction set is kept:
#: Numba passes the host's features either way, and without ``fastmath`` the numbers
#: are the same bit for bit; a ``fastmath`` kernel of the user's may round differently).
#: The choice is the process's: it applies to every Numba function built in it.
#: znver3 -> znver2, on the project's 2-core AMD EPYC
#: (``docs/benchmarks.md``, 2026-12-22): the paper arm's loop 91 -> 42 s of CPU to
#: build, the UR5's 140 -> 62 s, and the paper loop 6 % faster a sample. Other hosts keep
#: LLVM's model for them (not measured).
LLVM_CPU_MODELS = {"znver3": "znver2"}


def llvm_cpu_model(host: str, name, features) -> str | None:
    """The CPU model to give Numba for the CPU ``host`` (LLVM's name), or None to leave it.

    ``name`` and ``features`` are Numba's ``config.CPU_NAME`` and ``config.CPU_FEATURES``
    (``NUMBA_CPU_NAME``, ``NUMBA_CPU_FEATURES``): a user's choice is never overridden.
    """
    if name is not None or features is not None:
        return None
    return LLVM_CPU_MODELS.get(host)


def _choose_cpu_model() -> None:
    """Set Numba's CPU model per :func:`llvm_cpu_model`, before its CPU target exists.

    The model goes into ``NUMBA_CPU_NAME`` (and Numba's config reloaded from it), so that
    Numba keeps it when it reloads its settings and the processes adaptarm starts (the
    background build, figure and Dask workers) build and look up the same cache entries
    as this one. Where Numba has already compiled in this process (with its host
    model), that model is what goes into ``NUMBA_CPU_NAME``, for the same reason.
    """
    from llvmlite import binding
    from numba.core.registry import cpu_target

    if "NUMBA_CPU_NAME" in os.environ or config.CPU_NAME is not None:
        return  # the user's
    if "_toplevel_target_context" in vars(cpu_target):
        model = cpu_target.target_context.codegen()._get_host_cpu_name()
    else:
        model = llvm_cpu_model(binding.get_host_cpu_name(), config.CPU_NAME,
                               config.CPU_FEATURES)
        if model is None:
            return
    os.environ["NUMBA_CPU_NAME"] = model
    config.reload_config()


_choose_cpu_model()


#: The package's compiled core, relative to the package: every file whose code the
#: compiled functions hold (the kernels, and the enumerations and structures they use).
#: Folders stand for every ``.py`` file under them. ``tests/test_jit.py`` checks that
#: every module with a kernel, and every module of the package such a module imports
#: (but for the Python-side ones it lists), is covered.
KERNEL_SOURCES = ("control", "plants", "robots", "arrays.py", "borrow.py", "codegen.py",
                  "controller.py",
                  "enums.py", "jit.py", "loop.py", "metrics.py", "packed.py", "scratch.py",
                  "structures.py", "trajectories.py")


def kernel_source_files(root) -> list:
    """The files :data:`KERNEL_SOURCES` names under ``root`` (a copy of the package), sorted."""
    root = Path(root)
    files = []
    for name in KERNEL_SOURCES:
        path = root / name
        files += sorted(path.rglob("*.py")) if path.is_dir() else [path]
    return sorted(files)


def kernel_sources_digest(root) -> str:
    """SHA-256 of the compiled core's files under ``root`` (their names and contents).

    A file that cannot be read counts as different each time: no cache is then reused,
    so nothing stale is loaded.
    """
    root = Path(root)
    digest = hashlib.sha256()
    for path in kernel_source_files(root):
        try:
            body = path.read_bytes()
        except OSError:
            body = os.urandom(32)
        digest.update(path.relative_to(root).as_posix().encode() + b"\0")
        digest.update(hashlib.sha256(body).digest())
    return digest.hexdigest()


@functools.cache
def _this_core() -> str:
    """:func:`kernel_sources_digest` of this package, once a process."""
    return kernel_sources_digest(Path(__file__).parent)


class _CoreStampedLocator:
    """A Numba cache locator whose source stamp is also the compiled core's digest."""

    def __init__(self, inner):
        self._inner = inner

    def __getattr__(self, name):
        return getattr(self._inner, name)

    def get_source_stamp(self):
        return (self._inner.get_source_stamp(), _this_core())


class _CoreStampedImpl(CompileResultCacheImpl):
    def __init__(self, py_func):
        super().__init__(py_func)
        self._locator = _CoreStampedLocator(self._locator)


#: What unpickling an index written by another version of the package raises.
_STALE_INDEX = (AttributeError, ImportError, EOFError, IndexError, TypeError, ValueError,
                pickle.UnpicklingError)


def _lenient(load_index):
    """Numba's index loader, where an unreadable index of this package is a miss.

    A miss: the function is built anew, where Numba raised.

    An index written by another version of the package names the classes of that
    version (the loop's named tuples, in the signatures it holds): after an upgrade
    that renamed or moved one, Numba's own ``pickle.loads`` raised ``AttributeError``
    from every run instead of building anew (seen when
    :class:`~adaptarm.plants.integrators.OdeWorkspace` moved, and again when
    :class:`~adaptarm.scratch.Scratch` did: the overloads of :mod:`adaptarm.borrow`,
    cached by Numba's own cache, hold it in their signatures). Set on Numba's index
    class, so that it covers every cache that holds the package's types; an index that
    is not the package's (not under its folder, naming none of its modules) fails as
    Numba makes it fail.
    """
    def _load_index(self):
        try:
            return load_index(self)
        except _STALE_INDEX as exc:
            if "adaptarm" in str(exc) or Path(self._index_path).resolve().is_relative_to(
                    Path(__file__).resolve().parent):
                return {}
            raise

    return _load_index


IndexDataCacheFile._load_index = _lenient(IndexDataCacheFile._load_index)


class _CoreStampedCache(FunctionCache):
    """Numba's function cache, valid only for the compiled core it was built from."""

    _impl_class = _CoreStampedImpl


def _core_cached(decorator):
    """``decorator`` (``njit(cache=True, ...)``) with its cache keyed by the whole core."""
    def wrap(fn):
        disp = decorator(fn)
        if isinstance(disp, CPUDispatcher):  # not under NUMBA_DISABLE_JIT
            disp._cache = _CoreStampedCache(disp.py_func)
        return disp
    return wrap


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
        with global_compiler_lock, _llvm_settings(LOOP_VECTORIZE=False), lazy_code():
            return super().compile(sig)  # one build at a time


def _entry(decorator):
    return lambda fn: _as(decorator(fn), _EntryDispatcher)


kernel = _entry(_core_cached(njit(cache=True, error_model="numpy")))
#: The loop's entry point: a :data:`kernel` that releases the GIL while it runs, so that
#: threads run several loops at once (:func:`adaptarm.batch.simulate_batch`).
loop_kernel = _entry(_core_cached(njit(cache=True, error_model="numpy", nogil=True)))
#: The sizes that run unrolled: the paper arm's joint count (n = 3) and its estimate's
#: (r = 4, P = [m1, m23, Izz, v1]). The estimator's matrix kernels test for them and
#: run a copy of their loops with these as constants (inlined, so LLVM unrolls the
#: loops); other sizes run the same code with the sizes read at run time: the same
#: operations in the same order, so the same numbers (``tests/test_sized.py``).
#: Measured on paper-5.2-unsupervised in ``docs/benchmarks.md``.
UNROLLED_N = 3
UNROLLED_R = 4
#: Numba options of a function only compiled callers run: no wrapper to call it from
#: Python or C, so no machine code of its own either (:mod:`adaptarm.codegen`).
LINKED_ONLY = {"no_cpython_wrapper": True, "no_cfunc_wrapper": True}
_inlined = _core_cached(njit(cache=True, error_model="numpy", forceinline=True,  # alwaysinline
                             **LINKED_ONLY))
_called = _core_cached(njit(cache=True, error_model="numpy", **LINKED_ONLY))


class _DualDispatcher(CPUDispatcher):
    """A Numba dispatcher whose Python callers run the Python function itself."""

    def __call__(self, *args, **kwargs):
        return self.py_func(*args, **kwargs)

    def compile(self, sig):
        with global_compiler_lock, lazy_code():
            return super().compile(sig)




def inline_kernel(fn):
    """A piece of the loop: inlined into compiled callers, Python for Python callers."""
    return _as(_inlined(fn), _DualDispatcher)


def call_kernel(fn):
    """A cold path of the loop: called (not inlined) by compiled callers, Python for Python."""
    return _as(_called(fn), _DualDispatcher)
