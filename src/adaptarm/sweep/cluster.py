"""Dask for sweeps: the scheduler address checked fast, chunks streamed and released.

Chunks are submitted a window at a time and each result is handed over as it
completes, then released on the cluster, so a worker that dies later costs only the
chunks it was running (a finished chunk is never recomputed: nothing holds it). A chunk
whose task keeps killing workers (Dask's ``KilledWorker``, after
``distributed.scheduler.allowed-failures`` deaths, twice: a chunk that only ran beside
the culprit gets a second chance) or raises comes back as a failure with its reason;
the sweep goes on. A local cluster gives each worker one task at a time, so a death
takes only the chunk it was running.

**A remote scheduler** (``--scheduler``) is checked before any work, within fixed
times: a TCP connection within :data:`CONNECT_TIMEOUT` (3 s), then the scheduler's
answer within :data:`HANDSHAKE_TIMEOUT` (10 s); anything else is one line naming the
address. Its workers run what this process sends them, pickled (Python code and
data), and anyone who can reach that scheduler can do the same: :func:`remote_code_notice`
says so once a process. ``tls://`` addresses use Dask's TLS settings
(``distributed.comm.tls.ca-file``, ``client.cert``, ``client.key``: a Dask config file
or ``DASK_DISTRIBUTED__COMM__TLS__CA_FILE`` ...); ``require_tls`` (``--require-tls``)
refuses a plain ``tcp://`` address and has Dask require encryption on every connection.
"""

from __future__ import annotations

import logging
import re
import socket
import uuid

_ADDRESS = re.compile(r"^(?:(tcp|tls)://)?(\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9._-]+):(\d{1,5})$")
#: Seconds to wait for a TCP connection, then for the scheduler's answer.
CONNECT_TIMEOUT, HANDSHAKE_TIMEOUT = 3.0, 10.0


_NOTICED: set[str] = set()
#: Where Dask reads its TLS settings, for the messages.
TLS_SETTINGS = ("Dask's TLS settings: distributed.comm.tls.ca-file, client.cert and "
                "client.key (a Dask config file, or DASK_DISTRIBUTED__COMM__TLS__CA_FILE ...)")


def remote_code_notice(address: str) -> str | None:
    """The warning about a remote scheduler, the first time a process asks; else None."""
    if _NOTICED:
        return None
    _NOTICED.add(address)
    plain = " over unencrypted TCP" if address.startswith("tcp://") else ""
    return (f"--scheduler {address}: its workers run the code and data this process "
            f"sends them, pickled{plain}, and so can anyone who reaches that scheduler: "
            "use only a cluster you trust (--require-tls refuses plain tcp://)")


def check_address(address: str, *, require_tls: bool = False) -> str:
    """Check a scheduler address's form and that something listens there.

    Parameters
    ----------
    address : str
        ``tcp://HOST:PORT``, ``tls://HOST:PORT`` or ``HOST:PORT`` (TCP).
    require_tls : bool
        Refuse an address that is not ``tls://``.

    Returns
    -------
    str
        The address, with ``tcp://`` added when no scheme was given.

    Raises
    ------
    ValueError
        One line naming ``--scheduler``: malformed, plain TCP where TLS is required,
        unknown host, or nothing answering within :data:`CONNECT_TIMEOUT` seconds.
    """
    m = _ADDRESS.match(address.strip()) if isinstance(address, str) else None
    if m is None or not 1 <= int(m.group(3)) <= 65535:
        raise ValueError(f"--scheduler {address!r}: not a scheduler address; allowed: "
                         "tcp://HOST:PORT (or tls://HOST:PORT), port 1-65535")
    scheme, host, port = m.group(1) or "tcp", m.group(2).strip("[]"), int(m.group(3))
    if require_tls and scheme != "tls":
        raise ValueError(f"--scheduler {address}: plain TCP (unencrypted, anyone on the "
                         "way can read or change the pickled tasks), and --require-tls "
                         f"is given; allowed: tls://{m.group(2)}:{port}, with {TLS_SETTINGS}")
    try:
        with socket.create_connection((host, port), timeout=CONNECT_TIMEOUT):
            pass
    except socket.gaierror as exc:
        raise ValueError(f"--scheduler {address}: unknown host {host!r} "
                         f"({exc.strerror or exc})") from None
    except OSError as exc:
        why = "no answer" if isinstance(exc, TimeoutError) else (exc.strerror or str(exc))
        raise ValueError(f"--scheduler {address}: no Dask scheduler reachable there "
                         f"({why}); start one (dask scheduler) or check the address") from None
    return f"{scheme}://{m.group(2)}:{port}"


def _identity(address: str, connection_args: dict) -> dict:
    """Ask ``address`` who it is, within :data:`HANDSHAKE_TIMEOUT`.

    (A Client may wait for ever on a listener that never answers.)
    """
    import asyncio

    from distributed.core import rpc

    async def ask():
        r = rpc(address, timeout=HANDSHAKE_TIMEOUT, connection_args=connection_args)
        try:
            return await r.identity()
        finally:
            await r.close_rpc()

    async def bounded():
        return await asyncio.wait_for(ask(), HANDSHAKE_TIMEOUT)

    who = asyncio.run(bounded())
    if not isinstance(who, dict) or who.get("type") != "Scheduler":
        raise ValueError(f"not a scheduler: {str(who)[:80]}")
    return who


def _security(address: str, require_tls: bool):
    """Dask's :class:`~distributed.security.Security` for ``address`` (its config's)."""
    from distributed.security import Security

    security = Security(require_encryption=True) if require_tls else Security()
    if address.startswith("tls://") and security.get_connection_args(
            "client").get("ssl_context") is None:
        raise ValueError(f"--scheduler {address}: TLS is not configured here; set "
                         f"{TLS_SETTINGS}")
    return security


def _no_answer(scheduler: str, exc: Exception) -> ValueError:
    """One line for a handshake that failed: silence, or an answer that is not Dask's."""
    import asyncio

    if isinstance(exc, (TimeoutError, asyncio.TimeoutError)):
        return ValueError(f"--scheduler {scheduler}: something listens there but no Dask "
                          f"scheduler answered within {HANDSHAKE_TIMEOUT:g} s")
    if isinstance(exc, (MemoryError, OverflowError)):  # a frame length read from garbage
        why = "its answer is not in Dask's protocol"
    else:
        first = (str(exc).strip().splitlines() or [""])[0][:160]
        why = f"{type(exc).__name__}{': ' + first if first else ''}"
    return ValueError(f"--scheduler {scheduler}: what answers there is not a Dask "
                      f"scheduler ({why}); allowed: the address of a running Dask scheduler")


def probe(scheduler: str, *, require_tls: bool = False):
    """Check that a Dask scheduler answers at ``scheduler``; its Dask ``Security``.

    Raises
    ------
    ValueError
        As :func:`connect`.
    """
    security = _security(scheduler, require_tls)
    try:
        _identity(scheduler, security.get_connection_args("client"))
    except Exception as exc:  # noqa: BLE001 - whatever another service's bytes make of it
        raise _no_answer(scheduler, exc) from None
    return security


def connect(*, scheduler: str | None, dask_local: int | None, require_tls: bool = False):
    """``(client, cluster)``: a client of ``scheduler`` or of a new local cluster.

    Give ``scheduler`` as :func:`check_address` returned it. The first remote
    scheduler of a process warns (:func:`remote_code_notice`, a ``UserWarning``)
    unless the caller has shown that notice itself.

    Raises
    ------
    ValueError
        One line naming the address: TLS not configured, or no Dask scheduler answering
        within :data:`HANDSHAKE_TIMEOUT` seconds (a listener that never answers, a TLS
        handshake refused, another service).
    """
    from dask.distributed import Client, LocalCluster

    if scheduler:
        import warnings

        notice = remote_code_notice(scheduler)
        if notice is not None:
            warnings.warn(notice, UserWarning, stacklevel=2)
        security = probe(scheduler, require_tls=require_tls)
        try:
            return Client(scheduler, timeout=HANDSHAKE_TIMEOUT, security=security), None
        except Exception as exc:  # noqa: BLE001 - as probe's
            raise _no_answer(scheduler, exc) from None
    import dask

    # one task on a worker at a time: a worker that dies takes only its running chunk
    with dask.config.set({"distributed.scheduler.worker-saturation": 1.0}):
        cluster = LocalCluster(n_workers=dask_local, threads_per_worker=1, processes=True,
                               dashboard_address=None, silence_logs=logging.CRITICAL)
    return Client(cluster), cluster


def _reason(fut) -> str:
    from dask.distributed import KilledWorker

    if fut.status == "cancelled":
        return "cancelled by the Dask scheduler (lost)"
    exc = fut.exception()
    if isinstance(exc, KilledWorker):
        return ("KilledWorker: every Dask worker that ran this chunk died (a crash or "
                "out of memory in one of its runs)")
    first = str(exc).strip().splitlines()[0] if str(exc).strip() else ""
    return f"{type(exc).__name__}: {first}"[:500]


def stream(client, task, args_of, todo, *, window: int | None = None):
    """Run ``task(*args_of(ci, ids))`` for each chunk on the cluster, yielding as they end.

    Parameters
    ----------
    client : dask.distributed.Client
        The cluster.
    task : callable
        The chunk function (pickled to the workers).
    args_of : callable
        ``args_of(ci, ids)``: the task's arguments.
    todo : iterable of (int, range)
        Chunks to run (consumed lazily).
    window : int, optional
        Chunks in flight at once (default: twice the cluster's threads, at least 4).

    Yields
    ------
    (ci, ids, DataFrame or None, reason or None)
    """
    from dask.distributed import as_completed

    if window is not None and not (isinstance(window, int) and window >= 1):
        raise ValueError(f"window: {window!r}; allowed: an integer >= 1")
    window = window or max(4, 2 * sum(client.nthreads().values()))
    token = uuid.uuid4().hex[:8]
    pending = iter(todo)
    owner = {}
    ac = as_completed()

    def submit(item=None, again: bool = False) -> None:
        item = item or next(pending, None)
        if item is not None:
            ci, ids = item
            fut = client.submit(task, *args_of(ci, ids), pure=False,
                                key=f"adaptarm-chunk-{token}-{ci}{'-again' * again}")
            owner[fut.key] = (ci, ids)
            ac.add(fut)

    for _ in range(window):
        submit()
    retried = set()
    for fut in ac:
        if fut.status not in ("finished", "error", "cancelled"):
            ac.add(fut)  # its result was lost with a worker: wait for the recompute
            continue
        ci, ids = owner.pop(fut.key)
        if fut.status == "finished":
            df, reason = fut.result(), None
        else:
            df, reason = None, _reason(fut)
        fut.release()  # nothing keeps the result on the cluster: never recomputed
        del fut
        if reason is not None and reason.startswith("KilledWorker") and ci not in retried:
            retried.add(ci)  # once more, alone: it may have died beside the culprit
            submit((ci, ids), again=True)
            continue
        submit()
        yield ci, ids, df, reason
