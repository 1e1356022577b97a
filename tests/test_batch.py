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
        {"simulation.duration": 1e4, "sampling.t0": 1e-6, "sampling.t_min": 1e-6})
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
                                          ({"chunk": 0}, "chunk")])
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
