"""The compiled loop's first build: in the background, while the first runs are interpreted.

Compiling the loop for a robot family takes one to three minutes on 2 cores (once;
Numba caches it on disk). A run that finds no compiled loop for its structures
(:func:`available`) need not wait: :func:`adaptarm.simulate` runs the same code
interpreted (the same numbers, bit for bit, about 2 ms a sample) and :func:`start`
builds the compiled loop in a detached process (``python -m adaptarm.precompile``,
the run's config on its stdin), which fills the cache; later runs, in this process or
another, load it.

One build at a time per loop signature: the process holds an ``flock`` on a lock file in
the system's temporary folder for its life; the OS releases it when the process ends,
killed or not, so a file left behind (or planted, whatever pid it names) stops nothing.
``ADAPTARM_BACKGROUND_COMPILE=0`` switches this off (the first run then compiles in its
own process, as ``simulation.engine = "compiled"`` always does).
"""

from __future__ import annotations

import fcntl
import hashlib
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from numba._dispatcher import compute_fingerprint

#: How long a first compile of the loop takes on the project's 2-core machine, for the
#: messages, rounded up: the planar arms' 36 s and the URDF chains' 44 s of CPU on its
#: AMD EPYC alone, 2026-12-22 (benchmarks/bench_compile.py; docs/benchmarks.md).
TYPICAL_SECONDS = {"planar": 40, "urdf": 50}


def typical_seconds(config) -> int:
    """:data:`TYPICAL_SECONDS` for the robot family of ``config``."""
    from adaptarm.robots import is_urdf

    return TYPICAL_SECONDS["urdf" if is_urdf(config.robot.model) else "planar"]


#: Signatures already worked out, by the arguments' fingerprints (:func:`signature`),
#: and the fingerprints whose machine code the dispatcher holds (:func:`available`).
_SIGNATURES: dict = {}
_HELD: set = set()


def _key(dispatcher, args):
    """The dispatcher and the arguments' C fingerprints, or None where one has none."""
    try:
        return (id(dispatcher), *(compute_fingerprint(a) for a in args))
    except (TypeError, ValueError, NotImplementedError):
        return None


def signature(dispatcher, args) -> tuple:
    """The argument types ``dispatcher`` compiles ``args`` for.

    Numba's Python ``typeof`` of the loop's structures (some 60 arrays in nested named
    tuples) took 2.8 ms, twice a 1 s paper run's loop; the C fingerprint Numba's own
    dispatch uses takes a few tens of µs, and the signature of a fingerprint seen
    before is the one worked out then (per dispatcher). Arguments that have no
    fingerprint (Python objects: the interpreted plants) are typed every time.
    """
    key = _key(dispatcher, args)
    if key is None:
        return tuple(dispatcher.typeof_pyval(a) for a in args)
    sig = _SIGNATURES.get(key)
    if sig is None:
        sig = _SIGNATURES[key] = tuple(dispatcher.typeof_pyval(a) for a in args)
    return sig


def available(dispatcher, args) -> bool:
    """Whether ``dispatcher`` has machine code for ``args`` here or in its disk cache.

    Numba has no public call for "is it cached": this asks the dispatcher's cache as
    :meth:`numba.core.dispatcher.Dispatcher.compile` does before compiling, and keeps
    what it loaded as that method does on a hit, so the call itself does not load the
    machine code a second time (a URDF loop's load was 0.26 s, paid twice).
    """
    from numba.core.compiler_lock import global_compiler_lock

    # under Numba's compiler lock, as Dispatcher.compile loads: the cache's load refreshes
    # the target context, whose first refresh from two threads at once left its typing
    # registries broken for the process (every later run failed to type the loop)
    key = _key(dispatcher, args)
    if key is not None and key in _HELD:  # hashing the signature's types costs 0.2 ms
        return True
    with global_compiler_lock:
        sig = signature(dispatcher, args)
        if sig in dispatcher.overloads:
            if key is not None:
                _HELD.add(key)
            return True
        cache = getattr(dispatcher, "_cache", None)
        if cache is None:
            return False
        try:
            cres = cache.load_overload(sig, dispatcher.targetctx)
        except Exception:  # noqa: BLE001 - an unreadable cache is a miss, never an error
            return False
        if cres is None:
            return False
        dispatcher._cache_hits[sig] += 1  # Dispatcher.compile's cache hit
        dispatcher.targetctx.insert_user_function(cres.entry_point, cres.fndesc,
                                                  [cres.library])
        dispatcher.add_overload(cres)
        if key is not None:
            _HELD.add(key)
        return True


def enabled() -> bool:
    """Whether background builds are allowed (``ADAPTARM_BACKGROUND_COMPILE``)."""
    return os.environ.get("ADAPTARM_BACKGROUND_COMPILE", "1") != "0"


def _lock_path(sig) -> Path:
    import numba

    import adaptarm

    # one build per cache: a build into another NUMBA_CACHE_DIR does not fill this one
    key = f"{adaptarm.__file__}|{numba.__version__}|{numba.config.CACHE_DIR}|{sig!r}"
    return Path(tempfile.gettempdir()) / (
        f"adaptarm-compile-{hashlib.sha256(key.encode()).hexdigest()[:16]}.lock")


def _open_lock(lock: Path) -> int:
    """A descriptor of the lock file (made if missing, never through a link)."""
    return os.open(lock, os.O_RDWR | os.O_CREAT | os.O_NOFOLLOW, 0o644)


def _held(fd: int) -> bool:
    """Whether another process holds the lock on ``fd``.

    ``flock``: the OS releases it when its holder exits, killed or not, so a lock file
    left behind says nothing.
    """
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        return True
    fcntl.flock(fd, fcntl.LOCK_UN)
    return False


def running(sig) -> bool:
    """Whether a background build of this signature is under way.

    Its process holds the lock; the file's contents (a pid, for the curious) are not read.
    """
    try:
        fd = _open_lock(_lock_path(sig))
    except OSError:
        return False
    try:
        return _held(fd)
    finally:
        os.close(fd)


def start(config, sig) -> bool:
    """Start building the compiled loop for ``config`` in a detached process.

    Returns True if a build is under way (started now or already running), False if
    none could be started (switched off, or the process could not be spawned).
    """
    if not enabled():
        return False
    if running(sig):
        return True
    lock = _lock_path(sig)
    try:
        proc = subprocess.Popen(
            [sys.executable, "-m", "adaptarm.precompile", str(lock)],
            stdin=subprocess.PIPE, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
            start_new_session=True)
        proc.stdin.write(config.to_toml().encode())
        proc.stdin.close()
    except OSError:
        return False
    return True


def wait(sig, timeout: float) -> bool:
    """Wait until no background build of ``sig`` runs (or ``timeout`` s); True if done."""
    end = time.monotonic() + timeout
    while running(sig):
        if time.monotonic() > end:
            return False
        time.sleep(0.5)
    return True


def main(argv=None) -> int:
    """The background process: build the loop for the config on stdin, then exit."""
    argv = sys.argv[1:] if argv is None else argv
    lock = Path(argv[0])
    try:
        fd = _open_lock(lock)
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        return 0  # another build holds it (or no lock can be had: no build from here)
    try:
        os.ftruncate(fd, 0)
        os.write(fd, str(os.getpid()).encode())
        from adaptarm.config import Config
        from adaptarm.inputs import prepare
        from adaptarm.loop import compiled_loop

        cfg = Config.from_toml(sys.stdin.read())
        model, data, record, _ = prepare(cfg, lean=True)
        compiled_loop(model, data, record, 0.0)  # compiles (and caches); runs no sample
        return 0
    finally:
        os.close(fd)  # releases the lock; the file stays, unlocked


if __name__ == "__main__":
    raise SystemExit(main())
