"""A Dask scheduler at the command line of sweep, tune and compare: failures one line
naming the address within seconds, nothing written before; the remote-code warning
once; TLS required on request."""

import contextlib
import socket
import threading
import time

import pytest
from typer.testing import CliRunner

from adaptarm.cli import app
from adaptarm.sweep import cluster

SWEEP = 'base = "paper-5.2"\n[set]\n"simulation.duration" = 0.01\n'
TUNE = """base = "paper-5.2-unsupervised"
trials = 2
[set]
"simulation.duration" = 0.01
[scenarios]
train = 1
holdout = 1
[[objective]]
metric = "ise"
"""
COMPARE = TUNE + '[[family]]\nname = "as is"\n'
FILES = {"sweep": SWEEP, "tune": TUNE, "compare": COMPARE}


def invoke(*args, env=None):
    r = CliRunner(env=env).invoke(app, [str(a) for a in args])
    assert r.exception is None or isinstance(r.exception, SystemExit), repr(r.exception)
    assert "Traceback" not in r.output
    return r


def errors(r) -> list[str]:
    return [ln for ln in r.stderr.splitlines() if ln.startswith("error:")]


def warnings_of(r) -> list[str]:
    return [ln for ln in r.stderr.splitlines() if ln.startswith("warning: --scheduler")]


@pytest.fixture(autouse=True)
def _fresh_notice(monkeypatch):
    """The remote-code warning is once a process: each test is a process of its own."""
    monkeypatch.setattr(cluster, "_NOTICED", set())


@contextlib.contextmanager
def silent_listener():
    """A TCP port that accepts connections and never answers; yields its port."""
    server = socket.socket()
    server.bind(("127.0.0.1", 0))
    server.listen(16)
    held = []

    def accept():
        with contextlib.suppress(OSError):
            while True:
                held.append(server.accept()[0])

    threading.Thread(target=accept, daemon=True).start()
    try:
        yield server.getsockname()[1]
    finally:
        server.close()
        for conn in held:
            conn.close()


def command(tmp_path, which):
    path = tmp_path / f"{which}.toml"
    path.write_text(FILES[which])
    return [which, path, "--out", tmp_path / "o"]


@pytest.mark.parametrize("which", ["tune", "compare"])
def test_a_closed_port_is_one_line_at_once_and_nothing_written(tmp_path, which):
    t0 = time.perf_counter()
    r = invoke(*command(tmp_path, which), "--scheduler", "tcp://127.0.0.1:9")
    assert time.perf_counter() - t0 < 8  # (was a traceback after 30 s)
    assert r.exit_code == 2, r.output
    assert errors(r) == ["error: --scheduler tcp://127.0.0.1:9: no Dask scheduler reachable "
                         "there (Connection refused); start one (dask scheduler) or check "
                         "the address"]
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize("which", ["tune", "compare"])
def test_a_listener_that_never_answers_is_one_line_after_the_timeout(tmp_path, monkeypatch,
                                                                      which):
    monkeypatch.setattr(cluster, "HANDSHAKE_TIMEOUT", 0.5)
    with silent_listener() as port:
        t0 = time.perf_counter()
        r = invoke(*command(tmp_path, which), "--scheduler", f"tcp://127.0.0.1:{port}")
        assert time.perf_counter() - t0 < 10  # (was a hang)
    assert r.exit_code == 2, r.output
    assert errors(r) == [f"error: --scheduler tcp://127.0.0.1:{port}: something listens "
                         "there but no Dask scheduler answered within 0.5 s"]
    assert len(warnings_of(r)) == 1  # the remote-code warning, once, before any work
    assert not (tmp_path / "o").exists()


@contextlib.contextmanager
def http_listener():
    """A TCP port that answers every connection with an HTTP 400 (a proxy, another
    service): bytes that Dask's protocol reads as a frame length of exabytes."""
    server = socket.socket()
    server.bind(("127.0.0.1", 0))
    server.listen(16)

    def serve():
        with contextlib.suppress(OSError):
            while True:
                conn = server.accept()[0]
                with contextlib.suppress(OSError):
                    conn.sendall(b"HTTP/1.1 400 Bad Request\r\nconnection: close\r\n"
                                 b"content-length: 0\r\n\r\n")
                conn.close()

    threading.Thread(target=serve, daemon=True).start()
    try:
        yield server.getsockname()[1]
    finally:
        server.close()


@pytest.mark.parametrize("which", ["sweep", "tune", "compare"])
def test_a_service_that_is_not_dask_is_one_line_and_nothing_written(tmp_path, which):
    """(Was a traceback: numpy's MemoryError for 3.07 EiB, and a sweep's folder made.)"""
    with http_listener() as port:
        r = invoke(*command(tmp_path, which), "--scheduler", f"tcp://127.0.0.1:{port}")
    assert r.exit_code == 2, r.output
    assert errors(r) == [f"error: --scheduler tcp://127.0.0.1:{port}: what answers there "
                         "is not a Dask scheduler (its answer is not in Dask's protocol); "
                         "allowed: the address of a running Dask scheduler"]
    assert "Traceback" not in r.output
    assert not (tmp_path / "o").exists()


def test_the_remote_code_warning_says_what_a_scheduler_can_do(tmp_path, monkeypatch):
    monkeypatch.setattr(cluster, "HANDSHAKE_TIMEOUT", 0.3)
    with silent_listener() as port:
        r = invoke(*command(tmp_path, "sweep"), "--scheduler", f"tcp://127.0.0.1:{port}",
                   "--dry-run")
    assert r.exit_code == 2
    assert warnings_of(r) == [
        f"warning: --scheduler tcp://127.0.0.1:{port}: its workers run the code and data "
        "this process sends them, pickled over unencrypted TCP, and so can anyone who "
        "reaches that scheduler: use only a cluster you trust (--require-tls refuses plain "
        "tcp://)"]
    assert cluster.remote_code_notice("tcp://127.0.0.1:1") is None  # once a process


def test_the_library_warns_once_where_no_command_line_did(monkeypatch):
    monkeypatch.setattr(cluster, "HANDSHAKE_TIMEOUT", 0.3)
    with silent_listener() as port, pytest.warns(UserWarning, match="pickled") as seen:
        for _ in range(2):
            with pytest.raises(ValueError, match="no Dask scheduler answered"):
                cluster.connect(scheduler=f"tcp://127.0.0.1:{port}", dask_local=None)
    assert len([w for w in seen if "pickled" in str(w.message)]) == 1


@pytest.mark.parametrize("which", ["sweep", "tune", "compare"])
def test_require_tls_refuses_plain_tcp_before_anything(tmp_path, which):
    r = invoke(*command(tmp_path, which), "--scheduler", "tcp://127.0.0.1:9",
               "--require-tls")
    assert r.exit_code == 2, r.output
    (line,) = errors(r)
    assert line.startswith("error: --scheduler tcp://127.0.0.1:9: plain TCP (unencrypted")
    assert "allowed: tls://127.0.0.1:9, with Dask's TLS settings: distributed.comm.tls." in line
    assert not warnings_of(r) and not (tmp_path / "o").exists()
    r = invoke(*command(tmp_path, which), "--scheduler", "127.0.0.1:9",
               env={"ADAPTARM_REQUIRE_TLS": "1"})
    assert r.exit_code == 2 and "plain TCP" in errors(r)[0]


def test_tls_without_certificates_is_one_line(tmp_path):
    with silent_listener() as port:
        r = invoke(*command(tmp_path, "tune"), "--scheduler", f"tls://127.0.0.1:{port}",
                   "--require-tls")
    assert r.exit_code == 2, r.output
    assert errors(r) == [f"error: --scheduler tls://127.0.0.1:{port}: TLS is not configured "
                         f"here; set {cluster.TLS_SETTINGS}"]
    assert not (tmp_path / "o").exists()


@pytest.mark.slow
def test_a_real_scheduler_runs_the_tune_with_one_warning(tmp_path):
    from dask.distributed import LocalCluster

    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                      dashboard_address=None) as local:
        r = invoke(*command(tmp_path, "tune"), "--scheduler", local.scheduler_address)
    assert r.exit_code == 0, r.output
    assert len(warnings_of(r)) == 1 and "1 trials computed now" in r.stdout
