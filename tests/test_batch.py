"""The batch engine and lean mode give the same numbers as single full runs."""

import numpy as np
import pytest

import adaptarm


@pytest.fixture(scope="module")
def configs():
    base = adaptarm.load_scenario("paper-5.2").with_changes({"simulation.duration": 0.3})
    return [base,
            base.with_changes({"supervisor.n1": 2, "supervisor.n2": 0}),
            base.with_changes({"faults.drop_rate": 0.05, "faults.nonfinite_rate": 0.02,
                               "faults.seed": 3}),
            adaptarm.load_scenario("paper-5.1-unsupervised").with_changes(
                {"simulation.duration": 0.3}),
            base.with_changes({"controller.kind": "slotine-li", "supervisor.parameter": "none",
                               "sampling.law": "constant"}),
            base.with_changes({"controller.kp": [1e9] * 3, "controller.kv": [1e9] * 3,
                               "simulation.substeps": 1})]  # diverges


def test_batch_equals_single_runs_bit_for_bit(configs):
    batch = adaptarm.simulate_batch(configs, threads=2)
    for cfg, b in zip(configs, batch, strict=True):
        single = adaptarm.simulate(cfg)
        assert b.status == single.status
        for key, arr in single.arrays.items():
            if arr is not None:
                assert np.array_equal(arr, b.arrays[key], equal_nan=True), (cfg.name, key)
        np.testing.assert_array_equal(b.final_p_hat, single.final_p_hat)


def test_lean_metrics_equal_full_record_metrics(configs):
    lean = adaptarm.simulate_batch(configs, lean=True)
    for cfg, lr in zip(configs, lean, strict=True):
        full = adaptarm.simulate(cfg)
        assert lr.arrays is None and lr.status == full.status
        lm, fm = lr.metrics, full.metrics
        for key, value in fm.items():
            if key in ("wall_time_s", "compile_time_s", "engine", "name", "status"):  # not numbers
                continue
            if isinstance(value, float) and np.isnan(value):
                assert np.isnan(lm[key]), key
            elif key.startswith(("max_abs", "peak_torque", "n_samples", "p_hat", "param_error",
                                 "final")):
                assert lm[key] == value, key  # same values, no summation involved
            else:
                assert lm[key] == pytest.approx(value, rel=1e-12, abs=1e-300), key
    with pytest.raises(ValueError, match="lean"):
        lean[0].to_dataset()


def test_lean_single_run_and_batch_agree(configs):
    one = adaptarm.simulate(configs[2], lean=True)
    many = adaptarm.simulate_batch([configs[2]], lean=True)[0]
    assert one.metrics["ise"] == many.metrics["ise"]


def test_lean_memory_does_not_grow_with_duration():
    from adaptarm.inputs import prepare
    from adaptarm.structures import arrays

    cfg = adaptarm.load_scenario("paper-5.2")
    sizes = []
    for duration in (1.0, 100.0):
        _, data, record, _ = prepare(cfg.with_changes({"simulation.duration": duration}),
                                     lean=True)
        sizes.append(sum(a.nbytes for _, a in arrays(data)) +
                     sum(a.nbytes for _, a in arrays(record)))
    assert sizes[0] == sizes[1] < 20_000


def test_a_full_record_too_large_for_the_machine_is_refused_naming_the_fields():
    """10^10 samples of record (TiB) cannot be allocated: a ValueError naming the
    duration, the periods and the lean mode, before anything is allocated."""
    cfg = adaptarm.load_scenario("paper-5.2").with_changes(
        {"simulation.duration": 1e4, "sampling.t0": 1e-6, "sampling.t_min": 1e-6,
         "simulation.max_samples": 10**11})  # asked for: past the work's own limit
    with pytest.raises(ValueError, match=r"simulation\.duration.*sampling\.t0.*lean"):
        adaptarm.simulate(cfg)


def test_the_robot_inputs_cache_gives_each_run_its_own_arrays():
    """A sweep over seeds splits the arm once, yet no two runs share an array, and a
    -0.0 true value is a setting of its own (not the cached 0.0)."""
    from adaptarm.inputs import prepare
    from adaptarm.structures import arrays

    base = adaptarm.load_scenario("paper-5.2")
    *structs_a, meta_a = prepare(base.with_changes({"faults.seed": 1}))
    *structs_b, meta_b = prepare(base.with_changes({"faults.seed": 2}))
    for part_a, part_b in zip(structs_a, structs_b, strict=True):
        for (name, x), (_, y) in zip(arrays(part_a), arrays(part_b), strict=True):
            assert not np.shares_memory(x, y), name
    assert not np.shares_memory(meta_a["p_true"], meta_b["p_true"])
    model_a, model_b = structs_a[0], structs_b[0]
    model_a.controller.a_unknown[:] = np.nan  # run b's, and a new run's, are intact
    assert np.isfinite(model_b.controller.a_unknown).all()
    model_new, *_ = prepare(base)
    assert np.isfinite(model_new.controller.a_unknown).all()
    (*_, zero), (*_, minus) = (
        prepare(base.with_changes({"robot.true_values": {"m_payload": v}})) for v in (0.0, -0.0))
    assert str(zero["arm"].values()["m_payload"]) == "0.0"
    assert str(minus["arm"].values()["m_payload"]) == "-0.0"


@pytest.mark.parametrize("kwargs,field", [({"threads": 0}, "threads"),
                                          ({"threads": 10**6}, "threads"),
                                          ({"threads": True}, "threads"),
                                          ({"chunk": 0}, "chunk"),
                                          ({"chunk": True}, "chunk")])
def test_batch_arguments_out_of_range_name_the_argument(configs, kwargs, field):
    with pytest.raises(ValueError, match=rf"^{field}: .*allowed"):
        adaptarm.simulate_batch(configs[:1], **kwargs)


def test_batch_takes_numpy_integers_for_threads_and_chunk(configs):
    (res,) = adaptarm.simulate_batch(configs[:1], threads=np.int64(1), chunk=np.int64(4))
    assert res.status == "ok"


def test_batch_arguments_of_the_wrong_kind_name_the_argument(configs):
    with pytest.raises(ValueError, match=r"^configs\[1\]: "):
        adaptarm.simulate_batch([configs[0], "paper-5.2"])
    with pytest.raises(ValueError, match="^configs: "):
        adaptarm.simulate_batch(5)
    with pytest.raises(ValueError, match="^lean: "):
        adaptarm.simulate_batch(configs[:1], lean=1)
    for one in (configs[0], {"name": "x"}, "paper-5.2"):  # not iterated into nonsense
        with pytest.raises(ValueError, match=r"^configs: a \w+; allowed: a sequence"):
            adaptarm.simulate_batch(one)
    with pytest.raises(ValueError, match=r"^progress: .*progress\(done, total\)"):
        adaptarm.simulate_batch(configs[:1], progress=lambda done: None)  # before any run
    (res,) = adaptarm.simulate_batch(configs[:1], lean=np.True_)  # numpy's bool is a bool
    assert res.arrays is None


def test_memo_gives_the_structures_prepare_makes(configs):
    """A batch's Memo: each run's structures equal fresh ones array for array (names,
    types, dtypes, values); the model's pieces of equal sections are shared, the data
    never; a section that differs only by the sign of a zero is not the same section."""
    from adaptarm.inputs import Memo, prepare
    from adaptarm.structures import arrays

    seeds = [configs[2].with_changes({"faults.seed": s}) for s in (4, 5)]
    signed = configs[0].with_changes({"trajectory.start_deg": [-0.0, 30.0, 20.0]})
    runs = [*configs, *seeds, configs[0], signed, configs[0]]
    memo, before = Memo(), None
    for cfg in runs:
        for lean in (False, True):
            fresh, kept = prepare(cfg, lean=lean), prepare(cfg, lean=lean, memo=memo)
            for a, b in zip(fresh[:3], kept[:3], strict=True):
                pairs = list(zip(arrays(a), arrays(b), strict=True))
                for (name_a, va), (name_b, vb) in pairs:
                    assert name_a == name_b and type(va) is type(vb) and va.dtype == vb.dtype
                    assert va.tobytes() == vb.tobytes(), (cfg.name, name_a)  # -0.0 too
                assert [v for v in a if not hasattr(v, "_fields")
                        and not isinstance(v, np.ndarray)] == \
                    [v for v in b if not hasattr(v, "_fields") and not isinstance(v, np.ndarray)]
            if before is not None:
                for (_, v1), (_, v2) in zip(arrays(before[1]), arrays(kept[1]), strict=True):
                    assert not np.shares_memory(v1, v2)
            before = kept
    model_a = prepare(seeds[0], lean=True, memo=memo)[0]
    model_b = prepare(seeds[1], lean=True, memo=memo)[0]
    assert model_a.controller is model_b.controller and model_a.faults is not model_b.faults


def test_a_memo_s_lean_data_follow_every_setting_they_read(configs):
    """Lean runs one after another, each changing one setting of the simulation section
    (a lean run's data read its initial state only: the memo's key is narrower there):
    the memo's data equal fresh ones, array for array."""
    from adaptarm.inputs import Memo, prepare
    from adaptarm.structures import arrays

    changes = ({}, {"simulation.duration": 0.07}, {"simulation.initial_q_deg": [1.0, 2.0, 3.0]},
               {}, {"simulation.initial_qd": [0.1, 0.0, 0.0]},
               {"simulation.initial_qd": [0.1, 0.0, 0.0], "simulation.record_covariance": True},
               {}, {"simulation.integrator": "rk4"}, {"sampling.t0": 0.0006}, {})
    memo = Memo()
    for change in changes:
        cfg = configs[0].with_changes(change)
        fresh, kept = prepare(cfg, lean=True)[1], prepare(cfg, lean=True, memo=memo)[1]
        for (name, va), (_, vb) in zip(arrays(fresh), arrays(kept), strict=True):
            assert va.tobytes() == vb.tobytes(), (change, name)


def test_a_released_lean_run_s_structures_come_back_equal_to_fresh_ones(configs):
    """Memo.release: the next lean run of the same sections takes the same buffer, reset:
    every array equal to a fresh one in bytes, type and Numba type (no second build of
    the compiled loop), and a run of other sections never gets it."""
    import numba

    from adaptarm.inputs import Memo, prepare
    from adaptarm.loop import compiled_loop
    from adaptarm.structures import arrays

    memo = Memo(lend=True)
    cfg = configs[2]
    model, data, record, _ = prepare(cfg, lean=True, memo=memo)
    compiled_loop(model, data, record, cfg.simulation.duration)
    builds = len(compiled_loop.signatures)
    memo.release(data)
    again = prepare(cfg.with_changes({"faults.seed": 9}), lean=True, memo=memo)
    fresh = prepare(cfg.with_changes({"faults.seed": 9}), lean=True)
    assert again[1] is data
    for a, b in zip(fresh[1:3], again[1:3], strict=True):
        for (name, va), (_, vb) in zip(arrays(a), arrays(b), strict=True):
            assert type(va) is type(vb) and va.dtype == vb.dtype and va.shape == vb.shape
            assert va.tobytes() == vb.tobytes(), name
            assert numba.typeof(va) == numba.typeof(vb), name
    compiled_loop(*again[:3], cfg.simulation.duration)
    assert len(compiled_loop.signatures) == builds
    memo.release(again[1])
    memo.release(again[1])  # twice: the second is nothing (one buffer, one run)
    first, second = (prepare(cfg, lean=True, memo=memo)[1] for _ in range(2))
    assert first is data and second is not data
    memo.release(first)
    other = prepare(configs[4], lean=True, memo=memo)  # other sections: their own
    assert other[1] is not data
    keeping = Memo()  # not lending: each run's own copy, nothing held for it
    made = [prepare(cfg, lean=True, memo=keeping)[1] for _ in range(3)]
    assert len({id(d) for d in made}) == 3 and not keeping._lent


def test_a_lean_batch_reusing_structures_equals_single_runs(configs):
    """Forty lean runs of few templates on two threads (each run takes the buffer of one
    before, a diverged one's too): each run's metrics are its single run's, exactly."""
    base = configs[2]
    runs = [base.with_changes({"faults.seed": s}) for s in range(16)] + \
        [configs[5], configs[0]] * 4 + [base.with_changes({"faults.seed": s}) for s in range(16)]
    batch = adaptarm.simulate_batch(runs, lean=True, threads=2)
    for cfg, b in zip(runs, batch, strict=True):
        one = adaptarm.simulate(cfg, lean=True)
        assert b.status == one.status
        for key, value in one.metrics.items():
            if key not in ("wall_time_s", "compile_time_s"):
                assert b.metrics[key] == value or (np.isnan(value)
                                                   and np.isnan(b.metrics[key])), key
        np.testing.assert_array_equal(b.final_p_hat, one.final_p_hat)


def test_batch_progress_goes_up_by_chunks_to_the_total(configs):
    calls = []
    adaptarm.simulate_batch(configs * 2, lean=True, chunk=5,
                            progress=lambda d, t: calls.append((d, t)))
    assert calls == [(5, 12), (10, 12), (12, 12)]
    python = [c.with_changes({"simulation.engine": "python", "simulation.duration": 0.02})
              for c in configs[:2]]
    calls.clear()
    adaptarm.simulate_batch(python, lean=True, progress=lambda d, t: calls.append((d, t)))
    assert calls == [(2, 2)]  # runs the compiled loop cannot take report too


def test_a_failing_run_or_progress_stops_the_batch_and_comes_out(configs, monkeypatch):
    """The exception of a run (or of the progress callback, Ctrl-C's KeyboardInterrupt
    included) comes out of simulate_batch; the runs not begun are not run, and no
    thread of the batch is left running."""
    import threading

    import adaptarm.batch as batch

    real, ran = batch._run, []

    def failing(config, lean, memo):
        ran.append(config)
        if len(ran) == 3:
            raise RuntimeError("run 3 failed")
        return real(config, lean, memo)

    monkeypatch.setattr(batch, "_run", failing)
    with pytest.raises(RuntimeError, match="run 3 failed") as failed:
        adaptarm.simulate_batch(configs * 10, lean=True, threads=2)
    assert len(ran) <= 4
    index = next(i for i, c in enumerate(configs * 10) if c is ran[2])
    assert failed.value.__notes__[0] == (f"in simulate_batch's run configs[{index}] "
                                         f"(name {ran[2].name!r})")

    both = threading.Barrier(2, timeout=10)

    def both_failing(config, lean, memo):
        both.wait()  # both runs begun, so both fail
        raise RuntimeError(f"seed {config.faults.seed}")

    monkeypatch.setattr(batch, "_run", both_failing)  # one comes out, the other noted
    with pytest.raises(RuntimeError, match="seed") as failed:
        adaptarm.simulate_batch([configs[0].with_changes({"faults.seed": s}) for s in (1, 2)],
                                lean=True, threads=2)
    assert len(failed.value.__notes__) == 2  # its run, and the other failure
    assert "another run failed too: RuntimeError: seed" in failed.value.__notes__[1]
    monkeypatch.setattr(batch, "_Pool", type("Quiet", (batch._Pool,), {"work": lambda self: None}))
    with pytest.raises(RuntimeError, match="threads ended with runs not done"):
        adaptarm.simulate_batch(configs[:2], lean=True, threads=2)  # no hang
    monkeypatch.undo()

    def interrupt(done, total):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        adaptarm.simulate_batch(configs * 10, lean=True, threads=2, chunk=2, progress=interrupt)
    assert not [t for t in threading.enumerate() if t.name.startswith("adaptarm-batch")]
