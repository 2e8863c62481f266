"""run_batch and sweep: summaries equal to single runs and to the CLI's sweep, progress,
and the GIL released while they simulate."""
import threading
import time

import numpy as np
import pytest

import rendezvous
from conftest import SMALL, cli, csv_column, read_csv, scenario_path


@pytest.fixture(scope="module")
def seeds():
    base = rendezvous.Scenario.from_dict(SMALL)
    return [base.with_seed(s) for s in range(6)]


def test_run_batch_equals_single_runs(seeds):
    table = rendezvous.run_batch(seeds, threads=2, chunk=4, progress=None)
    assert len(table) == 6
    for k, sc in enumerate(seeds):
        one = rendezvous.run(sc, record=False).summary
        assert table["status"][k] == one["status"]
        assert table["final_total_distance"][k] == one["final_total_distance_m"]
        assert table["final_spread"][k] == one["final_spread_m"]
        t = one["rendezvous_time_s"]
        assert (np.isnan(table["rendezvous_time"][k]) if t is None
                else table["rendezvous_time"][k] == t)
        np.testing.assert_array_equal(table["peak_speed"][k], one["peak_speed_mps"])
    assert table["peak_speed"].shape == (6, 3)


def test_run_batch_does_not_depend_on_threads_or_chunk(seeds):
    a = rendezvous.run_batch(seeds, threads=1, chunk=32, progress=None)
    b = rendezvous.run_batch(seeds, threads=3, chunk=1, progress=None)
    for k in a.keys():
        if k != "wall_time":
            np.testing.assert_array_equal(a[k], b[k], err_msg=k)


def test_run_batch_progress_and_pandas(seeds):
    seen = []
    table = rendezvous.run_batch(seeds, threads=1, chunk=2,
                                 progress=lambda done, total: seen.append((done, total)))
    assert seen[-1] == (6, 6)
    assert all(total == 6 and 0 < done <= 6 for done, total in seen)
    pd = pytest.importorskip("pandas")
    df = table.to_pandas()
    assert isinstance(df, pd.DataFrame) and len(df) == 6
    assert list(df["peak_speed_2"]) == list(table["peak_speed"][:, 2])


def test_run_batch_error_names_the_engine_option(seeds):
    with pytest.raises(ValueError, match="engine: expected auto"):
        rendezvous.run_batch(seeds, engine="fastest", progress=None)


def _count_while(busy):
    """Pure-Python iterations of this thread while `busy` is alive."""
    n = 0
    while busy.is_alive():
        n += 1
    return n


def test_gil_is_released_during_run_batch(seeds):
    # While a batch simulates in another thread, this thread keeps executing
    # Python bytecode. With the GIL held it would get only switch-interval slices
    # between progress callbacks, i.e. next to nothing.
    batch = seeds * 4
    worker = threading.Thread(target=rendezvous.run_batch, args=(batch,),
                              kwargs={"threads": 1, "progress": None, "engine": "reference"})
    t0 = time.perf_counter()
    worker.start()
    n = _count_while(worker)
    elapsed = time.perf_counter() - t0
    assert elapsed > 0.05, "batch too short to judge"
    # Measured on the loaded 2-core machine: 1.8e5-2.4e5 iterations/s; with the
    # GIL held in run_batch (mutation), 7.8e3/s.
    assert n / elapsed > 5e4, "%d Python iterations in %.2f s" % (n, elapsed)


def test_two_threads_run_batches_in_parallel(seeds):
    # Each thread's progress reports (one per run) are timestamped: the two
    # batches' reporting windows overlap only if both simulate at the same time.
    batch = seeds * 3
    stamps = {0: [], 1: []}

    def go(k):
        rendezvous.run_batch(batch, threads=1, chunk=1, engine="reference",
                             progress=lambda d, t: stamps[k].append(time.perf_counter()))
    threads = [threading.Thread(target=go, args=(k,)) for k in (0, 1)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    a, b = stamps[0], stamps[1]
    assert a and b
    assert a[0] < b[-1] and b[0] < a[-1], "the two batches ran one after the other"


SWEEP = dict(SMALL, sweep={"seeds": 3, "grid": {"controller.k_c": [2, 5]}})


def test_sweep_equals_the_cli_sweep(tmp_path):
    import json
    path = tmp_path / "sweep.yaml"
    path.write_text(json.dumps(SWEEP))
    cli("sweep", path, "--out", tmp_path / "cli", "--threads", "2", "--no-plots", "-q")
    seen = []
    table = rendezvous.sweep(path, out_dir=tmp_path / "py", threads=2,
                             progress=lambda d, t: seen.append((d, t)))
    assert table.complete and table.total == 6 and len(table) == 6
    assert seen[-1] == (6, 6)
    assert table.grid_keys == ["controller.k_c"]
    h, rows = read_csv(tmp_path / "cli" / "runs.csv")
    rows.sort(key=lambda r: int(r[0]))
    for col, name in (("run_id", "run_id"), ("seed", "seed"),
                      ("final_total_distance_m", "final_total_distance"),
                      ("rendezvous_time_s", "rendezvous_time"),
                      ("peak_head_speed_mps", "peak_head_speed")):
        np.testing.assert_array_equal(csv_column(h, rows, col), table[name].astype(float),
                                      err_msg=col)
    assert list(table["controller.k_c"]) == [r[h.index("controller.k_c")] for r in rows]
    # Every runs.csv column is a column of the table, its name without the unit.
    import re
    names = [re.sub(r"_(s|m|mps|radps|N2s)$", "", c) for c in h]
    assert sorted(names) == sorted(table.keys()), set(names) ^ set(table.keys())
    assert (tmp_path / "py" / "summary.csv").read_text() == (
        tmp_path / "cli" / "summary.csv").read_text()


def test_sweep_from_a_dict_in_a_temporary_folder():
    table = rendezvous.sweep(SWEEP, threads=1, progress=None, max_runs=2)
    assert table.done == 2 and not table.complete
    assert list(table["run_id"]) == [0, 1]


def test_sweep_error_is_the_cli_line(tmp_path):
    import json
    from conftest import cli_error_line
    bad = dict(SMALL, sweep={"seeds": 0})
    path = tmp_path / "bad.yaml"
    path.write_text(json.dumps(bad))
    expected = cli_error_line("sweep", path, "--out", tmp_path / "o", "-q")
    with pytest.raises(rendezvous.SweepError) as e:
        rendezvous.sweep(path, out_dir=tmp_path / "p", progress=None)
    assert str(e.value) == expected
