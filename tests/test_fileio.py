"""The atomic writer and the output checks (adaptarm.fileio, adaptarm.outpaths)."""

import errno
import os
import stat
from pathlib import Path

import pytest
from faults import full_disk, read_only, refused

from adaptarm.fileio import (
    atomic_file,
    atomic_path,
    check_output_dir,
    check_output_file,
    is_temp,
    remove_temps,
    write_json,
    write_text,
)


def test_a_failed_write_leaves_the_old_file_and_no_temp(tmp_path):
    target = tmp_path / "t.json"
    target.write_text("old")
    with pytest.raises(RuntimeError), atomic_file(target, "w") as f:
        f.write("half of the new")
        raise RuntimeError("killed mid-write")
    assert target.read_text() == "old" and os.listdir(tmp_path) == ["t.json"]
    with pytest.raises(RuntimeError), atomic_path(target) as tmp:
        tmp.write_text("half")
        assert is_temp(tmp) and tmp.parent == tmp_path and tmp.suffix == ".json"
        raise RuntimeError
    assert target.read_text() == "old" and os.listdir(tmp_path) == ["t.json"]


def test_a_symlink_at_the_target_is_replaced_not_followed(tmp_path):
    victim = tmp_path / "victim"
    victim.write_text("precious")
    target = tmp_path / "out.txt"
    target.symlink_to(victim)
    write_text(target, "new")
    assert victim.read_text() == "precious"
    assert not target.is_symlink() and target.read_text() == "new"


def test_written_files_have_the_usual_permissions(tmp_path):
    mask = os.umask(0o022)
    try:
        write_json(tmp_path / "m.json", {"a": 1})
    finally:
        os.umask(mask)
    assert stat.S_IMODE((tmp_path / "m.json").stat().st_mode) == 0o644


def test_remove_temps_touches_only_temp_names_and_never_follows(tmp_path):
    victim = tmp_path / "victim"
    victim.write_text("precious")
    (tmp_path / "d").mkdir()
    keep = tmp_path / "d" / "chunk-00001.parquet"
    keep.write_text("data")
    stale = tmp_path / "d" / ".chunk-00002.parquet.ab_3x9kq.tmp.parquet"
    stale.write_text("half")
    link = tmp_path / "d" / ".metrics.parquet.zzzzzzzz.tmp.parquet"
    link.symlink_to(victim)
    assert sorted(p.name for p in remove_temps(tmp_path / "d")) == sorted([stale.name,
                                                                          link.name])
    assert os.listdir(tmp_path / "d") == [keep.name] and victim.read_text() == "precious"


def test_check_output_dir(tmp_path):
    (tmp_path / "f").write_text("x")
    for path, needle in ((tmp_path / "f", "is a file"),
                         (tmp_path / "f" / "sub", "is a file, not a folder"),
                         ("/proc/x", "cannot write there"),
                         (tmp_path / ("n" * 300), "cannot use this path")):
        with pytest.raises(ValueError, match=needle) as exc:
            check_output_dir(path, option="--out")
        assert str(exc.value).startswith(f"--out {path}: ")
    assert check_output_dir(tmp_path / "a" / "b").is_dir()
    with pytest.raises(ValueError, match="needs up to 8e\\+03 GiB") as exc:
        check_output_dir(tmp_path / "big" / "er", need_bytes=8e3 * 2**30, what="the record")
    assert "the record" in str(exc.value) and not (tmp_path / "big").exists()
    with pytest.raises(ValueError, match="need_bytes"):
        check_output_dir(tmp_path, need_bytes=float("nan"))


def test_check_output_file(tmp_path):
    (tmp_path / "f").write_text("x")
    with pytest.raises(ValueError, match="is a folder; allowed: a file path"):
        check_output_file(tmp_path, option="--csv")
    with pytest.raises(ValueError, match="f is a file, not a folder"):
        check_output_file(tmp_path / "f" / "x.csv", option="--csv")
    with pytest.raises(ValueError, match="suffix '.png'; allowed: .gif"):
        check_output_file(tmp_path / "a.png", suffixes=(".gif",))
    with pytest.raises(ValueError, match="--out /proc/x.gif: cannot write there"):
        check_output_file("/proc/x.gif", suffixes=(".gif",))
    assert check_output_file(tmp_path / "new" / "x.GIF", suffixes=(".gif",)).parent.is_dir()
    assert check_output_file(tmp_path / "f") == tmp_path / "f"  # replaced when written


@pytest.mark.parametrize("check", [check_output_dir, check_output_file])
def test_a_path_that_is_not_utf8_is_refused_before_the_work(tmp_path, check):
    """A name with a byte that is not UTF-8 (a lone surrogate in Python) is refused at the
    check, shown escaped, instead of failing in the NetCDF library after the run."""
    bad = tmp_path / os.fsdecode(b"out\x80") / "run.nc"
    with pytest.raises(ValueError, match=r"--out .*out\\udc80.*not UTF-8 text"):
        check(bad)
    assert not os.path.lexists(bad.parent)


def test_the_write_probe_survives_a_sweep_cleaning_the_folder(tmp_path, monkeypatch):
    # A sweep holding the folder's lock removes temporary names (the probe's is one)
    # while another process checks the same folder: that check must still pass.
    import tempfile
    import types

    from adaptarm import outpaths

    def mkstemp(**kw):
        fd, name = tempfile.mkstemp(**kw)
        assert remove_temps(kw["dir"]) == [Path(name)]  # the other sweep's clean()
        return fd, name

    monkeypatch.setattr(outpaths, "tempfile", types.SimpleNamespace(mkstemp=mkstemp))
    assert check_output_dir(tmp_path / "shared") == tmp_path / "shared"
    assert list((tmp_path / "shared").iterdir()) == []


def test_a_ctrl_c_during_a_held_write_is_raised_after_it(tmp_path):
    # xarray's NetCDF writer interrupted half-way deadlocks in its own clean-up: the
    # record's write holds a Ctrl-C until the file is complete, then raises it.
    import signal

    import xarray as xr

    from adaptarm.netcdf_io import write_netcdf

    class Interrupting(xr.Dataset):
        __slots__ = ()

        def to_netcdf(self, path, **kw):
            signal.raise_signal(signal.SIGINT)  # arrives inside the write
            return super().to_netcdf(path, **kw)

    ds = Interrupting({"x": ("t", [1.0, 2.0])})
    # Python's own handler, as in a terminal: a process started in the background
    # inherits SIGINT ignored, and then a Ctrl-C interrupts nothing (the case below)
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        with pytest.raises(KeyboardInterrupt):
            write_netcdf(ds, tmp_path / "r.nc")
        assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        write_netcdf(ds, tmp_path / "ignored.nc")  # nothing to hold, nothing raised
        assert signal.getsignal(signal.SIGINT) is signal.SIG_IGN
    finally:
        signal.signal(signal.SIGINT, previous)
    for name in ("r.nc", "ignored.nc"):
        assert xr.load_dataset(tmp_path / name)["x"].values.tolist() == [1.0, 2.0]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["ignored.nc", "r.nc"]


def test_a_netcdf_record_in_a_folder_with_a_backslash_lands_there(tmp_path):
    """The NetCDF library reads a backslash as a folder separator: ``a\\b/run.nc`` went to
    ``a/b/run.nc`` (or next to the folder), leaving an empty file behind. Written and read
    through the file's descriptor, the record is where it was asked for and reads back."""
    import numpy as np
    import xarray as xr

    from adaptarm.netcdf_io import netcdf_name, write_netcdf

    folder = tmp_path / "a\\b"
    folder.mkdir()
    ds = xr.Dataset({"x": ("t", np.arange(5.0))})
    write_netcdf(ds, folder / "r\\un.nc")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a\\b"]
    assert [p.name for p in folder.iterdir()] == ["r\\un.nc"]
    with netcdf_name(folder / "r\\un.nc") as name, xr.open_dataset(name) as back:
        assert np.array_equal(back["x"].values, np.arange(5.0))


def test_without_descriptor_names_a_backslash_is_refused_naming_the_path(tmp_path,
                                                                          monkeypatch):
    import numpy as np
    import pytest
    import xarray as xr

    from adaptarm import fileio, netcdf_io, outpaths

    monkeypatch.setattr(outpaths, "FD_NAMES", tmp_path / "no-such")
    folder = tmp_path / "a\\b"
    folder.mkdir()
    with pytest.raises(OSError, match="backslash") as caught:
        netcdf_io.write_netcdf(xr.Dataset({"x": ("t", np.arange(2.0))}), folder / "run.nc")
    assert caught.value.filename == str(folder / "run.nc")
    assert list(folder.iterdir()) == [] and sorted(tmp_path.iterdir()) == [folder]
    with pytest.raises(ValueError, match=r"^--out .*c\\d: the NetCDF library reads a "
                       "backslash"):
        fileio.check_output_dir(tmp_path / "c\\d")
    assert sorted(tmp_path.iterdir()) == [folder]


# ------------------------------------------------------------------ the system refusing

def test_a_refused_fsync_names_the_target_keeps_the_old_file_and_no_temp(tmp_path,
                                                                        monkeypatch):

    target = tmp_path / "m.json"
    target.write_text("old")
    full_disk(monkeypatch)
    with pytest.raises(OSError) as exc:
        write_json(target, {"a": 1})
    assert exc.value.errno == errno.ENOSPC and exc.value.filename == str(target)
    assert target.read_text() == "old" and os.listdir(tmp_path) == ["m.json"]


def test_a_read_only_folder_names_the_target(tmp_path):

    (tmp_path / "t.txt").write_text("old")
    with read_only(tmp_path) as ro, pytest.raises(OSError) as exc:
        write_text(tmp_path / "t.txt", "new")
    assert ro.how in ("chmod", "stub")
    assert exc.value.errno in (errno.EROFS, errno.EACCES)
    assert exc.value.filename == str(tmp_path / "t.txt")  # not the temporary name
    assert (tmp_path / "t.txt").read_text() == "old" and os.listdir(tmp_path) == ["t.txt"]


def test_a_failed_netcdf_write_is_an_oserror_naming_the_record(tmp_path, monkeypatch):
    """The NetCDF library's ``RuntimeError: NetCDF: HDF error`` on a full disk."""
    import xarray as xr

    from adaptarm.fileio import describe
    from adaptarm.netcdf_io import write_netcdf

    (tmp_path / "run.nc").write_bytes(b"the earlier record")
    full_disk(monkeypatch)
    with pytest.raises(OSError) as exc:
        write_netcdf(xr.Dataset({"x": ("t", [1.0])}), tmp_path / "run.nc")
    assert exc.value.filename == str(tmp_path / "run.nc")
    assert "the NetCDF library could not write it (NetCDF: HDF error; " in describe(exc.value)
    assert "free there" in str(exc.value)
    assert (tmp_path / "run.nc").read_bytes() == b"the earlier record"
    assert os.listdir(tmp_path) == ["run.nc"]


def test_describe_says_what_an_errno_means():
    from adaptarm.fileio import describe

    assert describe(refused(errno.ENOSPC)) == "No space left on device: the disk is full"
    assert describe(refused(errno.EROFS)) == \
        "Read-only file system: the file system is read-only"
    assert describe(refused(errno.EPIPE)) == "Broken pipe: the reader went away"
    assert describe(OSError("pyarrow: no room")) == "pyarrow: no room"


def test_claim_without_hard_links_leaves_nothing_half_written(tmp_path, monkeypatch):
    from adaptarm.fileio import claim

    def no_links(*a, **k):
        raise refused(errno.EPERM)

    monkeypatch.setattr(os, "link", no_links)
    real = os.fsync
    calls = []

    def fsync(fd):  # the temporary copy syncs; the file made in place does not
        calls.append(fd)
        if len(calls) > 1:
            raise refused(errno.ENOSPC)
        return real(fd)

    monkeypatch.setattr(os, "fsync", fsync)
    with pytest.raises(OSError) as exc:
        claim(tmp_path / "sweep.json", b"{}")
    assert exc.value.filename == str(tmp_path / "sweep.json")
    assert os.listdir(tmp_path) == []


@pytest.mark.parametrize("free", [0, 2**40])
def test_the_netcdf_librarys_own_errno_on_a_full_disk_says_the_disk_is_full(tmp_path,
                                                                            monkeypatch,
                                                                            free):
    """On a full disk the NetCDF library raised PermissionError (errno 13): the message
    said "Permission denied". Where the disk is full the error says so; elsewhere the
    library's errno stays, naming the record, not the library's name of the temporary."""
    import collections
    import shutil

    import xarray as xr

    from adaptarm.netcdf_io import write_netcdf

    def refused(self, path=None, *args, **kwargs):
        Path(path).write_bytes(b"\x89HDF")
        raise PermissionError(errno.EACCES, "Permission denied", str(path))

    usage = collections.namedtuple("usage", "total used free")
    monkeypatch.setattr(xr.Dataset, "to_netcdf", refused)
    monkeypatch.setattr(shutil, "disk_usage", lambda p: usage(2**41, 2**41 - free, free))
    (tmp_path / "run.nc").write_bytes(b"the earlier record")
    with pytest.raises(OSError) as exc:
        write_netcdf(xr.Dataset({"x": ("t", [1.0])}), tmp_path / "run.nc")
    assert exc.value.filename == str(tmp_path / "run.nc")
    if free == 0:
        assert exc.value.errno == errno.ENOSPC and "the disk is full" in str(exc.value)
    else:
        assert exc.value.errno == errno.EACCES and "disk" not in str(exc.value)
    assert (tmp_path / "run.nc").read_bytes() == b"the earlier record"
    assert os.listdir(tmp_path) == ["run.nc"]
