"""Machine code made only when needed (:mod:`adaptarm.codegen`): the loop's pieces, which
only their callers run, get none of their own; what is called still works, from a fresh
build and from the disk cache."""

import importlib.util
import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest
from numba import njit
from numba.core.codegen import JITCodeLibrary

from adaptarm.codegen import LazyCodeLibrary
from adaptarm.jit import inline_kernel, kernel

_MODULE = textwrap.dedent('''
    import numpy as np
    from adaptarm.jit import inline_kernel, kernel

    @inline_kernel
    def inner(x, out):
        for i in range(x.shape[0]):
            out[i] = np.sin(x[i]) * x[i]

    @inline_kernel
    def middle(x, out):
        inner(x, out)
        out[0] += 1.0

    @kernel
    def entry(x):
        out = np.empty_like(x)
        middle(x, out)
        return out
    ''')


def _library(dispatcher):
    return next(iter(dispatcher.overloads.values())).library


def test_pieces_get_no_machine_code_and_the_entry_that_inlines_them_runs(tmp_path):
    (tmp_path / "probe_here.py").write_text(_MODULE)
    spec = importlib.util.spec_from_file_location("probe_here", tmp_path / "probe_here.py")
    probe = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(probe)
    inner, middle, entry = probe.inner, probe.middle, probe.entry

    x = np.linspace(-2.0, 3.0, 7)
    want = np.empty_like(x)
    middle(x, want)  # Python callers run the Python function
    np.testing.assert_array_equal(entry(x), want)
    for piece in (inner, middle):
        lib = _library(piece)
        assert isinstance(lib, LazyCodeLibrary) and lib._deferred, piece
    lib = _library(entry)
    assert isinstance(lib, LazyCodeLibrary) and not lib._deferred  # callable: it has code


def test_a_deferred_library_makes_its_code_when_a_pointer_is_asked_for():
    @inline_kernel
    def piece(a, b):
        return a * b + 1.0

    @kernel
    def entry(a):
        return piece(a, 2.0)

    assert entry(3.0) == 7.0
    overload = next(iter(piece.overloads.values()))
    lib = overload.library
    assert lib._deferred
    assert lib.get_pointer_to_function("no such function") == 0
    assert lib._deferred  # a name it does not define makes nothing
    assert lib.get_pointer_to_function(overload.fndesc.llvm_func_name) != 0
    assert not lib._deferred


def test_outside_the_packages_builds_numba_is_left_as_it_is():
    @njit
    def plain(a):
        return a + 1.0

    assert plain(1.0) == 2.0
    assert type(_library(plain)) is JITCodeLibrary


def test_a_cached_build_loads_and_gives_the_same_numbers(tmp_path):
    """The pieces cached as bitcode, the entry as machine code: a second process loads
    the entry; a third, whose entry is new, builds it from the cached pieces."""
    (tmp_path / "probe.py").write_text(_MODULE)
    (tmp_path / "probe2.py").write_text(textwrap.dedent('''
        import numpy as np
        from adaptarm.jit import kernel
        from probe import middle

        @kernel
        def entry2(x):
            out = np.empty_like(x)
            middle(x, out)
            return out
        '''))
    env = {**os.environ, "PYTHONPATH": str(tmp_path), "NUMBA_CACHE_DIR": str(tmp_path / "c")}
    code = ("import numpy as np, probe, {mod}\n"
            "x = np.linspace(-2.0, 3.0, 7)\n"
            "f = {mod}.{fn}\n"
            "print(repr(f(x).tolist()), sum(f.stats.cache_hits.values()),"
            " sum(probe.middle.stats.cache_hits.values()))")

    def run(mod, fn):
        out = subprocess.run([sys.executable, "-c", code.format(mod=mod, fn=fn)], env=env,
                             capture_output=True, text=True, timeout=300, cwd=tmp_path)
        assert out.returncode == 0, out.stderr
        return out.stdout.split(" ", 1)[0], out.stdout

    first, text = run("probe", "entry")
    assert text.split()[-2:] == ["0", "0"]
    again, text = run("probe", "entry")
    assert again == first and text.split()[-2:] == ["1", "0"]  # the entry from the cache
    third, text = run("probe2", "entry2")
    assert third == first and text.split()[-2:] == ["0", "1"]  # built on the cached pieces


_RAISING = textwrap.dedent('''
    import numpy as np
    from numba import njit
    from adaptarm.jit import inline_kernel, kernel

    @inline_kernel
    def piece(x, out):
        if x.shape[0] != out.shape[0]:
            raise ValueError("sizes differ:", x.shape[0], out.shape[0])
        out[:] = x

    @kernel
    def entry(x, n):
        out = np.empty(n)
        piece(x, out)
        return out

    @njit
    def users(x, n):  # a user's own function inlining the piece
        out = np.empty(n)
        piece(x, out)
        return out

    for f in (entry, users):
        try:
            f(np.ones(3), 4)
        except ValueError as e:
            print(repr(e))
    ''')


def test_a_pieces_exception_with_run_time_arguments_reaches_python(tmp_path):
    """Its arguments are built from the piece's environment, which its callers read: the
    piece has no machine code of its own, but its environment is set all the same."""
    (tmp_path / "raising.py").write_text(_RAISING)
    env = {**os.environ, "PYTHONPATH": str(tmp_path), "NUMBA_CACHE_DIR": str(tmp_path / "c")}
    for _ in range(2):  # built, then from the cache
        out = subprocess.run([sys.executable, "-c", "import raising"], env=env,
                             capture_output=True, text=True, timeout=300, cwd=tmp_path)
        assert out.returncode == 0, out.stderr
        assert out.stdout.split("\n")[:2] == ["ValueError('sizes differ:', 3, 4)"] * 2


_RECURSIVE = textwrap.dedent('''
    import sys
    from adaptarm.jit import call_kernel, inline_kernel, kernel

    deco = {"call": call_kernel, "inline": inline_kernel}[sys.argv[1]]

    @deco
    def outer(n):
        return 1 if n < 1 else n * inner(n - 1)

    @deco
    def inner(n):
        return 1 if n < 1 else n * outer(n - 1)

    @kernel
    def entry(n):
        return outer(n)

    print(entry(5))
    ''')


@pytest.mark.parametrize("kind", ["call", "inline"])
def test_mutually_recursive_pieces_build_and_run(tmp_path, kind):
    """Their calls go through slots Numba's runtime linker fills as modules reach the
    engine, so where recursion is involved every module does, as Numba does it (found by
    a review: the process crashed). Loading such functions from Numba's disk cache
    crashes with Numba's own libraries too (not adaptarm's to fix; no piece recurses)."""
    (tmp_path / "recursive.py").write_text(_RECURSIVE)
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "c")}
    out = subprocess.run([sys.executable, str(tmp_path / "recursive.py"), kind], env=env,
                         capture_output=True, text=True, timeout=300, cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["120"]
