"""URDF files: read from the config file's folder, and bad robots refused in one line.

Each bad robot goes through the CLI in a process of its own (so that anything a C++
library prints to the terminal counts too): exit 2, one line naming robot.urdf, the
file's resolved path and the URDF element.
"""

import os
import subprocess
import sys
from pathlib import Path

import pytest

import adaptarm
from adaptarm.config import Config, anchored

ROOT = Path(__file__).resolve().parents[1]


def _link(name, mass=1.0, inertia="ixx='0.02' ixy='0' ixz='0' iyy='0.03' iyz='0' izz='0.01'"):
    return (f"<link name='{name}'><inertial><origin xyz='0.05 0 0.1'/><mass value='{mass}'/>"
            f"<inertia {inertia}/></inertial></link>")


def _mesh_link(name):
    return (f"<link name='{name}'><visual><geometry><box size='0.1 0.1 0.1'/></geometry>"
            "</visual><collision><geometry><box size='0.1 0.1 0.1'/></geometry></collision>"
            "</link>")


def _joint(name, kind, parent, child):
    return (f"<joint name='{name}' type='{kind}'><parent link='{parent}'/>"
            f"<child link='{child}'/><origin xyz='0 0 0.2'/><axis xyz='0 1 0'/>"
            "<limit lower='-2' upper='2' effort='100' velocity='10'/></joint>")


def _robot(body):
    return f"<?xml version='1.0'?><robot name='arm'><link name='base'/>{body}</robot>"


GOOD = _link("a") + _joint("j1", "revolute", "base", "a") + _link("b", 0.5) \
    + _joint("j2", "revolute", "a", "b")


def _cli(cwd, *args):
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src")}
    return subprocess.run([sys.executable, "-m", "adaptarm", *map(str, args)], cwd=cwd,
                          env=env, capture_output=True, text=True, timeout=300)


def _files(tmp_path, urdf_text, urdf_name="arm.urdf"):
    """``sub/dir/x.toml`` naming ``urdf_name`` relatively, the URDF beside it, and a
    working directory elsewhere; returns (cwd, the config path from there, the URDF)."""
    folder = tmp_path / "sub" / "dir"
    folder.mkdir(parents=True)
    if urdf_text is not None:
        (folder / urdf_name).write_text(urdf_text)
    (folder / "x.toml").write_text(
        f'[robot]\nmodel = "urdf"\nurdf = "{urdf_name}"\n'
        '[simulation]\nduration = 0.01\nengine = "python"\n')
    cwd = tmp_path / "elsewhere"
    cwd.mkdir()
    return cwd, Path("..") / "sub" / "dir" / "x.toml", (folder / urdf_name).resolve()


@pytest.mark.parametrize("case,text,element", [
    ("mesh-only link", _robot(_link("a") + _joint("j1", "revolute", "base", "a")
                              + _mesh_link("b") + _joint("j2", "revolute", "a", "b")),
     "joint 'j2' moves no mass: its link 'b' has no <inertial> (a mesh-only link"),
    ("zero mass and inertia", _robot(
        _link("a") + _joint("j1", "revolute", "base", "a")
        + _link("b", 0.0, "ixx='0' ixy='0' ixz='0' iyy='0' iyz='0' izz='0'")
        + _joint("j2", "revolute", "a", "b")),
     "joint 'j2' moves no mass: its link 'b' has zero mass and inertia"),
    ("inertia not positive semi-definite", _robot(
        _link("a") + _joint("j1", "revolute", "base", "a")
        + _link("b", 1.0, "ixx='0.02' ixy='0' ixz='0' iyy='-0.03' iyz='0' izz='0.01'")
        + _joint("j2", "revolute", "a", "b")),
     "link 'b': <inertia> not positive semi-definite"),
    ("negative mass", _robot(_link("a") + _joint("j1", "revolute", "base", "a")
                             + _link("b", -1.0) + _joint("j2", "revolute", "a", "b")),
     "link 'b': <mass value=-1>; allowed: >= 0"),
    ("floating base", _robot(_link("a") + _joint("free", "floating", "base", "a")),
     "joint 'free' is floating (a floating base)"),
    ("planar joint", _robot(_link("a") + _joint("flat", "planar", "base", "a")),
     "joint 'flat' is planar (a floating base)"),
    ("branched tree", _robot(_link("a") + _joint("j1", "revolute", "base", "a")
                             + _link("b") + _joint("j2", "revolute", "base", "b")),
     "joint 'j2' hangs from 'universe', not from the previous joint 'j1': the model is a "
     "branched tree"),
    ("not XML", "<robot name='arm'><link name='base'>", "is not XML: "),
    ("root not robot", "<?xml version='1.0'?><sdf/>", "the root element is <sdf>"),
])
def test_bad_robots_exit_2_with_one_line_naming_the_element(tmp_path, case, text, element):
    cwd, config, urdf = _files(tmp_path, text)
    r = _cli(cwd, "run", config, "--out", "o", "--no-plots")
    lines = (r.stdout + r.stderr).strip().splitlines()
    assert r.returncode == 2, (case, r.stdout, r.stderr)
    assert len(lines) == 1, (case, lines)
    assert lines[0].startswith(f"error: robot.urdf: {str(urdf)!r}"), (case, lines[0])
    assert element in lines[0], (case, lines[0])


MIMIC = GOOD + _link("c", 0.2) + _joint("j3", "revolute", "b", "c").replace(
    "</joint>", "<mimic joint='j2' multiplier='-1'/></joint>")


@pytest.mark.parametrize("case,text,robot,start", [
    ("tip not a link", _robot(GOOD), 'tip = "bb"',
     "robot.tip: 'bb' is not a link or joint of {urdf!r}; allowed: near matches: 'b'"),
    ("mimic of a moving joint", _robot(MIMIC), "",
     "robot.urdf: {urdf!r}: joint 'j3' mimics joint 'j2' (<mimic multiplier=-1 offset=0>), "
     "which moves on the arm"),
    ("link defined twice", _robot(GOOD + _link("b")), "",
     "robot.urdf: {urdf!r}: link 'b' is defined twice"),
    ("locked pose beyond the limits", _robot(GOOD), 'tip = "a"\nlocked_pose = { j2 = 200.0 }',
     "robot.locked_pose: joint 'j2': 200 deg; allowed: within its limits [-114.592, 114.592] "
     "deg"),
])
def test_a_bad_selection_exits_2_with_one_line(tmp_path, case, text, robot, start):
    cwd, config, urdf = _files(tmp_path, text)
    path = cwd / config
    path.write_text(path.read_text().replace("[simulation]", robot + "\n[simulation]"))
    r = _cli(cwd, "run", config, "--out", "o", "--no-plots")
    lines = (r.stdout + r.stderr).strip().splitlines()
    assert r.returncode == 2, (case, r.stdout, r.stderr)
    assert len(lines) == 1, (case, lines)
    assert lines[0].startswith("error: " + start.format(urdf=str(urdf))), (case, lines[0])


def test_a_missing_urdf_names_its_resolved_path_in_one_line(tmp_path):
    cwd, config, urdf = _files(tmp_path, None, "nothere.urdf")
    r = _cli(cwd, "run", config, "--out", "o", "--no-plots")
    assert r.returncode == 2
    assert (r.stdout + r.stderr).strip().splitlines() == [
        f"error: robot.urdf: no file at {str(urdf)!r} (a relative path in a config file is "
        "read from that file's folder)"]


def test_a_massless_link_with_mass_beyond_it_is_allowed(tmp_path):
    """An intermediate frame with no <inertial> (mesh-only) between two joints is fine
    when the next link carries the motion of its joint."""
    path = tmp_path / "mid.urdf"
    path.write_text(_robot(_link("a") + _joint("j1", "revolute", "base", "a")
                           + _mesh_link("mid") + _joint("j2", "revolute", "a", "mid")
                           + _link("c") + _joint("j3", "revolute", "mid", "c")))
    cfg = Config.model_validate({"robot": {"model": "urdf", "urdf": str(path)}})
    assert cfg.resolved().trajectory.start_deg == [0.0, 0.0, 0.0]


@pytest.mark.slow
def test_a_relative_urdf_is_read_from_the_config_files_folder(tmp_path):
    """`adaptarm run ../sub/dir/x.toml` from another folder finds arm.urdf beside x.toml,
    and the run's record names the absolute path (so it reloads from anywhere)."""
    cwd, config, urdf = _files(tmp_path, _robot(GOOD))
    r = _cli(cwd, "run", config, "--out", "o", "--no-plots")
    assert r.returncode == 0, r.stderr
    res = adaptarm.SimulationResult.load(cwd / "o" / "run.nc")
    assert res.config.robot.urdf == str(urdf) and res.status == "ok"
    r = _cli(cwd, "config", "show", "--config", config)
    assert r.returncode == 0, r.stderr
    shown = Config.from_toml(r.stdout.split("\n", 1)[1])
    assert shown.robot.urdf == str(urdf) and shown.trajectory.start_deg == [0.0, 0.0]


def test_relative_urdf_paths_in_python_sweeps_and_tunes(tmp_path, monkeypatch):
    """A config built in Python reads a relative path from the working directory; a
    sweep's or tune's config file from its own folder; absolute paths are unchanged."""
    from adaptarm.sweep import load_spec
    from adaptarm.tune.load import parse_tune

    cwd, _, urdf = _files(tmp_path, _robot(GOOD))
    assert anchored({"robot": {"urdf": str(urdf)}}, cwd) == {"robot": {"urdf": str(urdf)}}
    assert anchored({"robot": {"model": "ur5"}}, cwd) == {"robot": {"model": "ur5"}}
    monkeypatch.chdir(urdf.parent)
    assert Config.model_validate({"robot": {"model": "urdf", "urdf": "arm.urdf"}})
    monkeypatch.chdir(cwd)
    with pytest.raises(ValueError, match="robot.urdf: no file at"):
        Config.model_validate({"robot": {"model": "urdf", "urdf": "arm.urdf"}})
    sweep = tmp_path / "sub" / "sweep.toml"
    sweep.write_text('config = "dir/x.toml"\n[[grid]]\nfield = "estimator.c0"\n'
                     "values = [1e3, 1e4]\n")
    spec, _, base = load_spec(sweep)
    assert base.robot.urdf == str(urdf) and spec.n_runs == 2
    _, tuned = parse_tune({"config": "dir/x.toml", "search": [
        {"field": "estimator.c0", "low": 1e2, "high": 1e4}],
        "objective": [{"metric": "ise"}]}, tmp_path / "sub")
    assert tuned.robot.urdf == str(urdf)
