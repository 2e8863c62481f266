"""rendezvous.run: arrays, summary and files equal to the CLI's for the same scenario."""
import json
import os

import numpy as np
import pytest

import rendezvous
from conftest import cli, csv_column, read_csv, scenario_path


@pytest.fixture(scope="module")
def built_in_python(tmp_path_factory):
    """A scenario built in Python, saved, rerun with the CLI; and its Python run."""
    from conftest import SMALL
    d = tmp_path_factory.mktemp("roundtrip")
    sc = rendezvous.Scenario.from_dict(SMALL)
    sc.to_yaml(d / "scenario.yaml")
    cli("run", d / "scenario.yaml", "--out", d / "cli", "--no-plots", "--no-timing", "-q")
    return sc, rendezvous.run(sc), d


def test_shapes(built_in_python):
    sc, r, _ = built_in_python
    T = len(r.t)
    assert T == 51  # 2 s at 25 Hz, both ends
    assert r.q.shape == r.qd.shape == r.tau.shape == (T, 3, 2)
    assert r.u.shape == (T, 3, 2)
    assert r.theta_hat.shape == (T, 3, 1)  # theta = [m]
    assert r.x.shape == (T, 3, 4)
    assert r.speed.shape == r.v.shape == (T, 3)
    for name in ("V", "V_distance", "V_kinetic", "V_estimation", "V_dot", "total_distance",
                 "spread", "rendezvous_flag", "active_edges"):
        assert getattr(r, name).shape == (T,), name
    assert r.rendezvous_flag.dtype == np.bool_
    assert r.theta.shape == (3, 1) and np.all(r.theta == 1.5)
    assert np.all(np.isnan(r.heading))  # a point mass has no heading
    assert not r.q.flags.writeable


def test_arrays_equal_the_cli_csv_bit_for_bit(built_in_python):
    sc, r, d = built_in_python
    h, rows = read_csv(d / "cli" / "timeseries.csv")
    for col, attr in rendezvous.result.TIMESERIES_COLUMNS:
        np.testing.assert_array_equal(csv_column(h, rows, col), getattr(r, attr).astype(float),
                                      err_msg=col)
    h, rows = read_csv(d / "cli" / "robots.csv")
    N = sc.num_robots
    for k in range(2):
        for prefix, attr in (("q", r.q), ("qd", r.qd), ("tau", r.tau), ("u", r.u)):
            col = csv_column(h, rows, "%s_%d" % (prefix, k)).reshape(-1, N)
            np.testing.assert_array_equal(col, attr[:, :, k], err_msg=prefix)
    np.testing.assert_array_equal(csv_column(h, rows, "theta_hat_0").reshape(-1, N),
                                  r.theta_hat[:, :, 0])
    np.testing.assert_array_equal(csv_column(h, rows, "speed_mps").reshape(-1, N), r.speed)


def test_summary_equals_the_cli_summary_json(built_in_python):
    _, r, d = built_in_python
    with open(d / "cli" / "summary.json") as f:
        cli_summary = json.load(f)
    mine = dict(r.summary)
    assert mine.pop("wall_time_s") > 0
    assert cli_summary.pop("wall_time_s") is None
    # summary.json also names the engine; the result carries it as attributes
    assert cli_summary.pop("engine") == r.engine
    assert cli_summary.pop("engine_note") == r.engine_note
    assert mine == cli_summary
    assert r.status == "ok"


def test_save_writes_the_cli_files_byte_for_byte(built_in_python, tmp_path):
    _, r, d = built_in_python
    r.save(tmp_path, timing=False)
    for f in ("timeseries.csv", "robots.csv", "scenario.yaml", "summary.json"):
        assert (tmp_path / f).read_bytes() == (d / "cli" / f).read_bytes(), f


def test_to_pandas_equals_the_cli_csv(built_in_python):
    pd = pytest.importorskip("pandas")
    _, r, d = built_in_python
    for table, name in (("timeseries", "timeseries.csv"), ("robots", "robots.csv")):
        mine = r.to_pandas(table)
        theirs = pd.read_csv(d / "cli" / name, keep_default_na=False, na_values=[""],
                             float_precision="round_trip")
        assert list(mine.columns) == list(theirs.columns), table
        for c in theirs.columns:
            a, b = mine[c].to_numpy(), theirs[c].to_numpy()
            if a.dtype == object or b.dtype == object:
                assert list(a) == list(b), c
            else:
                np.testing.assert_array_equal(a.astype(float), b.astype(float), err_msg=c)


def test_engine_is_named_and_reference_matches_auto(built_in_python):
    sc, r, _ = built_in_python
    assert r.engine in ("optimised", "reference")
    if r.engine == "reference":
        assert r.engine_note  # why not the optimised one
    ref = rendezvous.run(sc, engine="reference")
    assert ref.engine == "reference" and ref.engine_note == ""
    if r.engine == "reference":
        np.testing.assert_array_equal(ref.q, r.q)


def test_record_false_keeps_the_summary_only(built_in_python):
    sc, r, _ = built_in_python
    s = rendezvous.run(sc, record=False)
    assert s.q.shape == (0, 3, 2) and len(s.t) == 0
    assert s.summary["final_total_distance_m"] == pytest.approx(
        r.summary["final_total_distance_m"], rel=1e-9, abs=1e-12)


def test_run_accepts_a_path_and_a_dict(small):
    a = rendezvous.run(small)
    b = rendezvous.run(rendezvous.Scenario.from_dict(small))
    np.testing.assert_array_equal(a.q, b.q)
    with pytest.raises(TypeError):
        rendezvous.run(42)


def test_bad_engine_and_threads_are_value_errors(small):
    with pytest.raises(rendezvous.InvalidArgument,
                       match="engine: expected auto, optimised or reference, got 'warp'"):
        rendezvous.run(small, engine="warp")
    with pytest.raises(ValueError, match="threads: must be >= 1, got 0"):
        rendezvous.run(small, threads=0)


def test_progress_callback_sees_simulated_time(small):
    seen = []
    rendezvous.run(small, progress=lambda t, duration: seen.append((t, duration)))
    assert seen, "no progress reported"
    assert seen[-1] == (2.0, 2.0)
    assert all(b[0] >= a[0] for a, b in zip(seen, seen[1:]))


def test_progress_callback_error_is_raised_after_the_run(small):
    def fail(t, duration):
        raise RuntimeError("stop here")
    with pytest.raises(RuntimeError, match="stop here"):
        rendezvous.run(small, progress=fail)


def test_total_distance_is_the_sum_over_edges(built_in_python):
    # Independent of the engine: a ring of 3 has the edges 0-1, 1-2, 2-0.
    _, r, _ = built_in_python
    q = r.q
    expected = sum(np.linalg.norm(q[:, i] - q[:, j], axis=1) for i, j in ((0, 1), (1, 2), (2, 0)))
    np.testing.assert_allclose(r.total_distance, expected, rtol=1e-12)
    np.testing.assert_array_equal(r.rendezvous_flag, np.all(
        [np.linalg.norm(q[:, i] - q[:, j], axis=1) <= 0.3 for i, j in ((0, 1), (1, 2), (2, 0))],
        axis=0))
