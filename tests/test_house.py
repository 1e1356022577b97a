"""The code's own rules: named structures, small files and functions, problems in one go."""

import ast
import re
from pathlib import Path

from typer.testing import CliRunner

ROOT = Path(__file__).resolve().parents[1]
SRC = ROOT / "src" / "adaptarm"

#: The loop's structures were positional tuples under these names; none may come back.
POSITIONAL = re.compile(r"(?<![.\w`])(state|buf|timing|sup|ctrl|safety|traj|rec|model|data|"
                        r"record|ints|scal|sup_state)\[-?\d+\]|(?<![.\w`])args\[-\d+\]")


def _python_files():
    for folder in (SRC, ROOT / "examples", ROOT / "tests", ROOT / "benchmarks"):
        yield from sorted(folder.rglob("*.py"))


def test_no_positional_index_into_the_loops_structures():
    found = []
    for path in _python_files():
        for i, line in enumerate(path.read_text().splitlines(), 1):
            if POSITIONAL.search(line.split("#")[0]):
                found.append(f"{path.relative_to(ROOT)}:{i}: {line.strip()}")
    assert not found, "\n".join(found)


#: First-line marker of a generated module (robots/planar_closed: tools/generate_planar_closed.py).
GENERATED = "GENERATED: do not edit"


def test_files_and_functions_within_the_limits():
    """No file in src/ over 400 lines, no function over 80 (a compiled kernel whose split
    would cost measured speed says so with a comment ``# one kernel: <why>``); generated
    modules excepted."""
    too_long = []
    for path in sorted(SRC.rglob("*.py")):
        text = path.read_text()
        if GENERATED in text.split("\n", 1)[0]:
            continue  # generated straight-line code (its generator is tested to reproduce it)
        if text.count("\n") > 400:
            too_long.append(f"{path.relative_to(ROOT)}: {text.count(chr(10))} lines")
        lines = text.splitlines()
        for node in ast.walk(ast.parse(text)):
            if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
                size = node.end_lineno - node.lineno + 1
                body = "\n".join(lines[node.lineno - 1:node.end_lineno])
                if size > 80 and "# one kernel:" not in body:
                    too_long.append(f"{path.relative_to(ROOT)}:{node.lineno} {node.name}: "
                                    f"{size} lines")
    assert not too_long, "\n".join(too_long)


def test_no_private_name_imported_across_modules():
    found = []
    for path in sorted(SRC.rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and node.module and \
                    node.module.startswith("adaptarm"):
                for alias in node.names:
                    if alias.name.startswith("_") and alias.name != "__version__":
                        found.append(f"{path.relative_to(ROOT)}: {node.module}.{alias.name}")
                if any(part.startswith("_") for part in node.module.split(".")):
                    found.append(f"{path.relative_to(ROOT)}: module {node.module}")
    assert not found, "\n".join(found)


def test_three_unrelated_cross_field_mistakes_are_three_lines():
    """A supervisor bound, a per-joint gain and a sampling period, all wrong at once."""
    from adaptarm.cli import app

    result = CliRunner().invoke(app, [
        "run", "--scenario", "paper-5.2", "--out", "never-written",
        "--set", "supervisor.k_bound=1", "--set", "controller.kp=[1.0, 2.0]",
        "--set", "sampling.t0=0.1"])
    assert result.exit_code == 2, result.output
    errors = [line for line in result.output.splitlines() if line.startswith("error:")]
    assert len(errors) == 3, result.output
    for field, line in zip(("supervisor.k_bound", "sampling.t0", "controller.kp"), errors,
                           strict=True):
        assert field in line, line
    assert not (Path.cwd() / "never-written").exists()


def test_config_problems_come_from_one_robot_build():
    """Validation and the loop's inputs use the same (cached) build of the robot section."""
    import adaptarm
    from adaptarm.build import build_robot
    from adaptarm.inputs import prepare

    cfg = adaptarm.load_scenario("ur5-payload")
    model, _, _, meta = prepare(cfg)
    assert build_robot(cfg.robot).arm is meta["arm"]
    assert model.controller.a_unknown.shape == build_robot(cfg.robot).a_unknown.shape


def _bound(path) -> set:
    """The names a module binds at its top level (a package's __init__: a submodule's
    name it rebinds, as ``adaptarm`` does ``simulate``, is a name of the package)."""
    if path is None:
        return set()
    out = set()
    for node in ast.parse(path.read_text()).body:
        if isinstance(node, (ast.Import, ast.ImportFrom)):
            out |= {(a.asname or a.name).split(".")[0] for a in node.names}
        elif isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            out.add(node.name)
        elif isinstance(node, ast.Assign):
            out |= {t.id for t in node.targets if isinstance(t, ast.Name)}
    return out


def _imports_of(path: Path, modules: dict) -> set:
    """The package's modules ``path`` imports, at any level of the file."""
    out = set()
    for node in ast.walk(ast.parse(path.read_text())):
        names = []
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            # ``from package import submodule`` depends on the submodule (the package's
            # __init__ runs, but none of its names is used); a name from the package's
            # __init__ depends on it
            names = [f"{node.module}.{a.name}" for a in node.names]
            if any(name not in modules or a.name in _bound(modules.get(node.module))
                   for name, a in zip(names, node.names, strict=True)):
                names.append(node.module)
        for name in names:
            while name and name not in modules:  # a name in a module: that module
                name = name.rpartition(".")[0]
            if name.startswith("adaptarm."):
                out.add(name)
    return out


def _import_circles() -> list[frozenset]:
    """The package's import circles: the strongly connected sets of modules, two or more."""
    import numpy as np
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    modules = {}
    for path in SRC.rglob("*.py"):
        parts = list(path.relative_to(SRC.parent).with_suffix("").parts)
        modules[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = path
    names = sorted(modules)
    at = {name: i for i, name in enumerate(names)}
    edges = [(at[name], at[m]) for name in names
             for m in _imports_of(modules[name], modules) if m != name]
    rows, cols = zip(*edges, strict=True)
    graph = coo_matrix((np.ones(len(edges)), (rows, cols)), shape=(len(names),) * 2)
    _, label = connected_components(graph, directed=True, connection="strong")
    groups = {}
    for name, k in zip(names, label, strict=True):
        groups.setdefault(k, set()).add(name)
    return [frozenset(g) for g in groups.values() if len(g) > 1]


def test_no_import_circle():
    """No two modules of the package import each other, at any level of the files (a
    function-level import counts: it is a circle put off, not one gone)."""
    circles = [sorted(c) for c in _import_circles()]
    assert not circles, f"import circles: {circles}"
