"""The compiled code's disk cache (:mod:`adaptarm.jit`): valid only for the sources it was
built from, every file of the compiled core, not only the function's own file.

Numba keys a function's cache by that function's file. The loop inlines pieces from a
dozen files, so an upgrade that changed one of them (and not ``simulate.py``) loaded the
old loop: CI's interpreted-equals-compiled test caught it.
"""

import ast
import os
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

import adaptarm
from adaptarm import jit

PACKAGE = Path(adaptarm.__file__).parent
#: Decorators that make compiled code (adaptarm.jit's, and Numba's own extension points).
COMPILING = {"kernel", "loop_kernel", "inline_kernel", "call_kernel", "overload",
             "intrinsic", "register_jitable", "njit", "jit"}
ADAPTARM_DECORATORS = {"kernel", "loop_kernel", "inline_kernel", "call_kernel"}
#: Modules of the package that modules of the core import for Python-side work only
#: (building a run's inputs, its result, the engine choice, the plant it moves), never
#: from compiled code.
PYTHON_SIDE = {"adaptarm.results", "adaptarm.run_result", "adaptarm.inputs", "adaptarm.engine",
               "adaptarm.simulator"}


def _module(path: Path) -> str:
    parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _file_of(module: str):
    base = PACKAGE.parent.joinpath(*module.split("."))
    for path in (base.with_suffix(".py"), base / "__init__.py"):
        if path.is_file():
            return path
    return None


def _imported(path: Path) -> set:
    """The package's modules that ``path`` imports anywhere (functions included)."""
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.level == 0 and \
                (node.module or "").startswith("adaptarm"):
            found.add(node.module)
            found |= {f"{node.module}.{a.name}" for a in node.names
                      if _file_of(f"{node.module}.{a.name}")}
        elif isinstance(node, ast.Import):
            found |= {a.name for a in node.names if a.name.startswith("adaptarm")}
    return found


def _name(node):
    return node.attr if isinstance(node, ast.Attribute) else getattr(node, "id", None)


def _compiles(path: Path) -> bool:
    """Whether ``path`` makes compiled code: a compiling decorator, or a call of one of
    adaptarm's on a function (``kernel(_step)``)."""
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            for dec in node.decorator_list:
                if _name(dec.func if isinstance(dec, ast.Call) else dec) in COMPILING:
                    return True
        elif isinstance(node, ast.Call) and _name(node.func) in ADAPTARM_DECORATORS and \
                node.args and isinstance(node.args[0], ast.Name):
            return True
    return False


def test_every_module_with_compiled_code_and_what_it_imports_is_in_the_core():
    core = set(jit.kernel_source_files(PACKAGE))
    holders = [p for p in PACKAGE.rglob("*.py") if _compiles(p)]
    assert len(holders) >= 20  # the parse found the kernels
    assert not [str(p) for p in holders if p not in core], \
        "compiled code outside adaptarm.jit.KERNEL_SOURCES"
    outside = sorted({(p.relative_to(PACKAGE).as_posix(), m)
                      for p in core for m in _imported(p)
                      if m not in PYTHON_SIDE and m != "adaptarm"
                      and _file_of(m) is not None and _file_of(m) not in core})
    assert not outside, f"the core imports modules outside KERNEL_SOURCES: {outside}"


def _copy_package(dest: Path) -> Path:
    shutil.copytree(PACKAGE, dest / "adaptarm",
                    ignore=shutil.ignore_patterns("__pycache__", "*.nbi", "*.nbc"))
    return dest / "adaptarm"


def test_the_digest_changes_with_every_core_file_and_with_no_other(tmp_path):
    root = _copy_package(tmp_path)
    before = jit.kernel_sources_digest(root)
    core = jit.kernel_source_files(root)
    assert root / "robots" / "planar_closed" / "n3.py" in core
    assert root / "enums.py" in core
    for path in core:
        text = path.read_bytes()
        path.write_bytes(text + b"\n")
        assert jit.kernel_sources_digest(root) != before, path
        path.write_bytes(text)
    assert jit.kernel_sources_digest(root) == before
    (root / "robots" / "new_family.py").write_text("X = 1\n")
    assert jit.kernel_sources_digest(root) != before
    (root / "robots" / "new_family.py").unlink()
    for path in (root / "cli" / "run.py", root / "config" / "settings.py"):
        path.write_text(path.read_text() + "\n# a comment\n")
    assert jit.kernel_sources_digest(root) == before


_PROBE = textwrap.dedent('''
    from adaptarm.enums import Coulomb
    from adaptarm.jit import kernel
    from adaptarm.robots.planar import coulomb


    @kernel
    def probe(x):
        return coulomb(x, Coulomb.TANH, 0.5)
''')
_CALL = ("from adaptarm.control._probe import probe; v = probe(0.3); "
         "print(repr(v), probe.stats.cache_hits.get(probe.signatures[0], 0))")


@pytest.mark.slow
def test_a_kernel_is_built_anew_when_a_piece_it_inlines_changes_in_another_file(tmp_path):
    """The failure CI met, in small: a kernel whose own file did not change, inlining a
    piece (``coulomb``) from a file that did, run from Numba's disk cache."""
    root = _copy_package(tmp_path / "src")
    (root / "control" / "_probe.py").write_text(_PROBE)
    env = {**os.environ, "PYTHONPATH": str(tmp_path / "src"),
           "NUMBA_CACHE_DIR": str(tmp_path / "cache"), "PYTHONDONTWRITEBYTECODE": "1"}

    def run():
        out = subprocess.run([sys.executable, "-c", _CALL], env=env, capture_output=True,
                             text=True, timeout=300, cwd=tmp_path)
        assert out.returncode == 0, out.stderr
        value, hits = out.stdout.split()
        return float(value), int(hits)

    first = run()
    assert first[1] == 0 and first[0] == pytest.approx(0.5370495669980353, rel=1e-15)
    assert run() == (first[0], 1)  # nothing changed: loaded from the cache
    planar = root / "robots" / "planar.py"
    text = planar.read_text()
    assert text.count("return em / (em + 2.0)") == 1
    planar.write_text(text.replace("return em / (em + 2.0)", "return 0.5 * em / (em + 2.0)"))
    changed = run()
    assert changed == (pytest.approx(0.5 * first[0], rel=1e-15), 0)  # built anew
    assert run() == (changed[0], 1)


def test_the_cpu_model_rule_never_overrides_a_users_choice():
    assert jit.llvm_cpu_model("znver3", None, None) == "znver2"
    assert jit.llvm_cpu_model("znver3", "haswell", None) is None
    assert jit.llvm_cpu_model("znver3", None, "+avx2,+fma") is None
    assert jit.llvm_cpu_model("an-unmeasured-cpu", None, None) is None


def _fresh(code, tmp_path, **env):
    base = {k: v for k, v in os.environ.items() if k != "NUMBA_CPU_NAME"}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=300, cwd=tmp_path,
                         env={**base, "NUMBA_CACHE_DIR": str(tmp_path / "cache"), **env})
    assert out.returncode == 0, out.stderr
    return out.stdout.split()


_MODELS = ("import os, numba\n"
           "from numba.core.registry import cpu_target\n"
           "def models():\n"
           "    return [str(numba.config.CPU_NAME), os.environ.get('NUMBA_CPU_NAME', '-'),"
           " cpu_target.target_context.codegen().magic_tuple()[1]]\n")


def test_importing_adaptarm_sets_numbas_cpu_model_by_the_rule(tmp_path):
    """The model chosen is Numba's, its code generator's (the cache key), and the one the
    processes adaptarm starts inherit; it survives Numba reloading its settings."""
    from llvmlite import binding

    host = binding.get_host_cpu_name()
    rule = jit.llvm_cpu_model(host, None, None)
    got = _fresh(_MODELS + "import adaptarm\nprint(*models())\n"
                 "os.environ['NUMBA_OPT'] = '3'\n"  # a NUMBA_* change: Numba reloads
                 "numba.njit(lambda x: x + 1)(1)\nprint(*models())", tmp_path)
    want = [rule, rule, rule] if rule else ["None", "-", host]
    assert got == want + want
    assert _fresh(_MODELS + "import adaptarm\nprint(*models())", tmp_path,
                  NUMBA_CPU_NAME="haswell") == ["haswell", "haswell", "haswell"]


def test_after_numba_compiled_first_the_started_processes_get_its_model(tmp_path):
    """A process that compiled with Numba before importing adaptarm keeps its model, and
    hands that model to the processes it starts (the background build's cache entries
    must be the ones it looks up)."""
    from llvmlite import binding

    host = binding.get_host_cpu_name()
    got = _fresh(_MODELS + "numba.njit(lambda x: x + 1)(1)\nimport adaptarm\n"
                 "print(*models())\n"
                 "import subprocess, sys\n"
                 "print(subprocess.run([sys.executable, '-c', 'import adaptarm, numba; "
                 "print(numba.config.CPU_NAME)'], capture_output=True, text=True).stdout)",
                 tmp_path)
    assert got == [host, host, host, host]


_FD = ("import numpy as np, adaptarm\n"
       "from adaptarm.robots import planar\n"
       "from adaptarm.enums import Coulomb\n"
       "rng = np.random.default_rng(7)\n"
       "out = []\n"
       "for _ in range(50):\n"
       "    q, qd, tau = rng.normal(size=(3, 4))\n"
       "    pi = np.abs(rng.normal(size=24)) + 0.1\n"
       "    out.append(planar.forward_dynamics(np.array([1.0, 0.8, 0.6, 0.4]), 9.81,"
       " Coulomb.TANH, 0.05, pi, q, qd, tau))\n"
       "print(np.array(out).tobytes().hex())")


@pytest.mark.slow
def test_the_cpu_model_changes_no_number(tmp_path):
    """Numba's code for the host's own CPU model and for the one the rule picks give the
    same numbers bit for bit (no fastmath: the model changes scheduling, not arithmetic)."""
    from llvmlite import binding

    host = binding.get_host_cpu_name()
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    picked = _fresh(_FD, tmp_path / "a",
                    NUMBA_CPU_NAME=jit.llvm_cpu_model(host, None, None) or "generic")
    own = _fresh(_FD, tmp_path / "b", NUMBA_CPU_NAME=host)
    assert picked == own


def test_an_index_of_the_package_written_by_another_version_is_a_miss(tmp_path):
    """An index naming a class the package no longer has (moved, renamed: an upgrade) is
    a cache miss, the function built anew; another library's unreadable index still
    fails as Numba makes it fail."""
    import pickle

    import numba
    from numba.core.caching import IndexDataCacheFile

    def index(folder, payload):
        folder.mkdir(parents=True, exist_ok=True)
        cache = IndexDataCacheFile(str(folder), "f-1.py311", ("stamp", 1))
        with open(cache._index_path, "wb") as f:
            pickle.dump(numba.__version__, f, protocol=-1)
            f.write(payload)
        return cache

    # a pickle of a global that adaptarm.structures does not define (Scratch moved out)
    gone = b"cadaptarm.structures\nScratch\n."
    with pytest.raises(AttributeError):
        pickle.loads(gone)
    assert index(tmp_path / "anywhere", gone)._load_index() == {}
    core = Path(jit.__file__).resolve().parent / "__pycache__" / "test-stale-index"
    try:
        assert index(core, b"not a pickle")._load_index() == {}
    finally:
        shutil.rmtree(core, ignore_errors=True)
    other = b"csomewhere_else\nCls\n."
    with pytest.raises(ModuleNotFoundError):
        index(tmp_path / "other", other)._load_index()
