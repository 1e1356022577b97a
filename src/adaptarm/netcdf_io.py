"""NetCDF files written atomically and named so the NetCDF library reads them literally.

:func:`write_netcdf` is :func:`adaptarm.fileio.atomic_path` with a Ctrl-C held until the
file is complete (:func:`adaptarm.fileio.interrupts_held`), the library's failed write an
``OSError`` naming the file; :func:`netcdf_name` names a file whose path holds a
backslash (which the library reads as a folder separator) by its descriptor.
"""

from __future__ import annotations

import contextlib
import errno
import os
import shutil
from collections.abc import Iterator
from pathlib import Path

from adaptarm.fileio import atomic_path, interrupts_held
from adaptarm.outpaths import FD_NAMES, netcdf_refusal

__all__ = ["netcdf_name", "write_netcdf"]


def write_netcdf(dataset, target) -> Path:
    """Write an xarray Dataset as NetCDF (netCDF4) atomically, a Ctrl-C held until done.

    Raises
    ------
    OSError
        Naming ``target``: the system refused, or the NetCDF library failed to write
        (its ``RuntimeError``, e.g. ``NetCDF: HDF error``, or an ``OSError`` whose errno
        it chose: ``Permission denied`` on a full disk; where the disk is full, the error
        says so, with the free space left). The file there before, if any, is untouched.
    """
    refused = netcdf_refusal(target)
    if refused:  # before a temporary file is made, naming the file asked for
        raise OSError(errno.EINVAL, refused, os.fspath(target))
    with interrupts_held(), atomic_path(target) as tmp, netcdf_name(tmp) as name:
        try:
            dataset.to_netcdf(name, engine="netcdf4")
        except RuntimeError as exc:  # the library's failed write: an OSError of ours
            raise _library_failure(exc, target) from exc
        except OSError as exc:  # the library's errno: on a full disk, "Permission denied"
            failure = _library_failure(exc, target)
            if failure.errno == errno.ENOSPC:
                raise failure from exc
            raise OSError(exc.errno, exc.strerror or str(exc), os.fspath(target)) from exc
    return Path(target)


def _library_failure(exc: Exception, target) -> OSError:
    if isinstance(exc, OSError) and exc.strerror:
        first = exc.strerror  # (its file name is the library's name of the temporary)
    else:
        first = (str(exc).strip().splitlines() or [type(exc).__name__])[0]
    try:
        free = shutil.disk_usage(Path(target).parent).free
    except OSError:
        return OSError(errno.EIO, f"the NetCDF library could not write it ({first})",
                       str(target))
    full = free < 2**20
    shown = f"{free / 2**10:.0f} KiB" if free < 2**30 else f"{free / 2**30:.3g} GiB"
    return OSError(errno.ENOSPC if full else errno.EIO,
                   f"the NetCDF library could not write it ({first}; {shown} free there"
                   + ("; the disk is full)" if full else ")"), str(target))


@contextlib.contextmanager
def netcdf_name(path) -> Iterator[str]:
    r"""A name of the existing file ``path`` that the NetCDF library reads literally.

    The NetCDF-C library reads a backslash in a path as a folder separator (its Windows
    path conversion, on every system): ``out\x/run.nc`` would be written as
    ``out/x/run.nc``. A path without one is yielded as it is; one with a backslash is
    named through its open descriptor (``/proc/self/fd/N``), so the library opens this
    very file.

    Raises
    ------
    OSError
        Naming ``path``: it holds a backslash and the system names no descriptors
        (:func:`adaptarm.outpaths.netcdf_refusal`).
    """
    text = os.fspath(path)
    if "\\" not in text:
        yield text
        return
    refused = netcdf_refusal(text)
    if refused:
        raise OSError(errno.EINVAL, refused, text)
    fd = os.open(text, os.O_RDONLY)
    try:
        yield str(FD_NAMES / str(fd))
    finally:
        os.close(fd)

