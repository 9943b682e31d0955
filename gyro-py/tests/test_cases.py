"""Case lists from Python, and on a real Dask cluster: the same results as the serial
run and as gyro-sim."""

import json

import pytest

import gyro
from conftest import optional, spec_file, without_run_details

MAP = dict(periods="4:6:1", amplitudes_deg="6:8:2", ramp_periods=60)
MAP_FLAGS = ["--periods", "4:6:1", "--amplitudes-deg", "6:8:2", "--ramp-periods", "60"]


def test_cases_are_the_cli_case_list(cli):
    ours = gyro.cases("power-map", **MAP)
    theirs = [json.loads(l) for l in cli("cases", "power-map", *MAP_FLAGS).stdout.splitlines()]
    assert ours == theirs
    assert [c["index"] for c in ours] == list(range(6))
    assert len({c["id"] for c in ours}) == 6
    # The id depends on the parameters, not on how they were spelled.
    same = gyro.cases("power-map", periods=[4, 5, 6], amplitudes_deg=[6, 8], ramp_periods=60, c_max=20000)
    assert [c["id"] for c in same] == [c["id"] for c in ours]


def test_run_and_merge_in_process_equal_the_cli(cli_json):
    results = gyro.run_cases(gyro.cases("power-map", **MAP))
    assert [r["id"] for r in results] == [c["id"] for c in gyro.cases("power-map", **MAP)]
    assert all(r["seed"] is None and r["gyro_version"] == gyro.__version__ for r in results)
    merged = gyro.merge(results[::-1])
    assert without_run_details(merged) == without_run_details(cli_json("power-map", *MAP_FLAGS))
    with pytest.raises(ValueError, match=r"found 1 missing: [0-9a-f]{16} \(index 2\)"):
        gyro.merge(results[:2] + results[3:])


def test_sweep_and_chirp_case_lists_merge_to_the_cli_output(cli_json):
    sweep = dict(period=5, c_range=(0, 8000), steps=3, ramp=True, ramp_periods=60, transient_periods=10, lyapunov_periods=0)
    flags = ["--period", "5", "--c-range", "0:8000", "--steps", "3", "--ramp", "--ramp-periods", "60", "--transient-periods", "10", "--lyapunov-periods", "0"]
    cases = gyro.cases("sweep-pto", **sweep)
    assert [c["params"]["case"] for c in cases] == ["fixed"] * 3 + ["ramp"]
    merged = gyro.merge(gyro.run_cases(cases))
    assert without_run_details(merged) == without_run_details(cli_json("sweep-pto", *flags))
    chirp = dict(amplitudes_deg=[6, 10], duration=600, window_cycles=12, direction="up")
    merged = gyro.merge(gyro.run_cases(gyro.cases("chirp-map", **chirp)))
    theirs = cli_json("chirp-map", "--amplitudes-deg", "6,10", "--duration", "600", "--window-cycles", "12", "--direction", "up")
    assert without_run_details(merged) == without_run_details(theirs)


def test_an_attractors_census_in_shards_merges_to_the_cli_output(cli_json):
    census = dict(period=5, c_pto=4000, samples=6, seed=1, transient_periods=40, window_periods=32, lyapunov_periods=10)
    flags = ["--period", "5", "--c-pto", "4000", "--samples", "6", "--seed", "1", "--transient-periods", "40", "--window-periods", "32", "--lyapunov-periods", "10"]
    cases = gyro.cases("attractors", **census)
    assert len(cases) == 6 and len({c["id"] for c in cases}) == 6
    # Each case is one initial state of the quasi-random sequence.
    assert len({tuple(c["params"]["initial_state"]) for c in cases}) == 6
    halves = [gyro.run_cases(cases[:3]), gyro.run_cases(cases[3:])]
    assert all(r["seed"] == 1 for h in halves for r in h)
    merged = gyro.merge(halves[1] + halves[0])
    theirs = cli_json("attractors", *flags)
    assert without_run_details(merged) == without_run_details(theirs)
    assert abs(sum(a["basin_fraction"] for a in merged["attractors"]) - 1) < 1e-12


def test_a_case_of_a_changed_spec_is_refused(tmp_path):
    path = tmp_path / "mine.toml"
    path.write_text(spec_file("horizontal-flywheel.toml").read_text())
    cases = gyro.cases("power-map", gyro.Spec.load(path), periods="5", amplitudes_deg="8", ramp_periods=60)
    path.write_text(path.read_text().replace("7439.0", "7440.0"))
    with pytest.raises(ValueError, match="has changed since the case was written"):
        gyro.run_cases(cases)


def test_a_dask_local_cluster_runs_a_power_map_as_the_cli(cli_json):
    distributed = optional("distributed")
    import gyro.dask

    cases = gyro.cases("power-map", **MAP)
    assert len(cases) == 6  # 3 periods × 2 amplitudes
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            assert len(client.scheduler_info()["workers"]) == 2
            merged = gyro.dask.run_cases(client, cases, batch_size=2)
    theirs = cli_json("power-map", *MAP_FLAGS)
    assert merged["points"] == theirs["points"]
    assert without_run_details(merged) == without_run_details(theirs)
    assert merged.to_xarray()["best_mean_power_w"].shape == (3, 2)


def test_a_dask_run_of_a_tree_spec_coordinate(tmp_path, cli_json):
    distributed = optional("distributed")
    import gyro.dask

    path = spec_file("twin-gyro.toml")
    kw = dict(periods="5", amplitudes_deg="6,8", ramp_periods=60, coordinate="gimbal_b")
    cases = gyro.cases("power-map", gyro.Spec.load(path), **kw)
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            merged = gyro.dask.run_cases(client, cases, batch_size=1)
    theirs = cli_json("power-map", "--spec", path, "--periods", "5", "--amplitudes-deg", "6,8", "--ramp-periods", "60", "--coordinate", "gimbal_b")
    assert without_run_details(merged) == without_run_details(theirs)


def test_a_dask_worker_killed_mid_task_is_replaced_and_the_result_is_the_serial_one():
    distributed = optional("distributed")
    import os
    import signal
    import threading
    import time

    import gyro.dask

    # Two tasks of 25 cases each (a second or more per task), one on each worker.
    cases = gyro.cases("power-map", periods="3:15:0.5", amplitudes_deg="6,10", ramp_periods=400)
    serial = gyro.merge(gyro.run_cases(cases))
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            before = set(client.scheduler_info()["workers"])
            pids = client.run(os.getpid)
            killed = []

            def kill_a_busy_worker():
                deadline = time.monotonic() + 60
                while time.monotonic() < deadline:
                    busy = [w for w, tasks in client.processing().items() if tasks]
                    if len(busy) == 2:
                        time.sleep(0.2)
                        os.kill(pids[busy[0]], signal.SIGKILL)  # as a node failure would
                        killed.append(busy[0])
                        return
                    time.sleep(0.02)

            killer = threading.Thread(target=kill_a_busy_worker)
            killer.start()
            merged = gyro.dask.run_cases(client, cases, batch_size=25)
            killer.join()
            client.wait_for_workers(2, timeout=60)
            after = set(client.scheduler_info()["workers"])
    assert killed and killed[0] not in after and after != before
    assert merged["points"] == serial["points"]
    assert without_run_details(merged) == without_run_details(serial)


def test_a_failing_case_on_dask_raises_its_error(tmp_path):
    distributed = optional("distributed")
    import gyro.dask

    path = tmp_path / "mine.toml"
    path.write_text(spec_file("horizontal-flywheel.toml").read_text())
    cases = gyro.cases("power-map", gyro.Spec.load(path), periods="5", amplitudes_deg="8", ramp_periods=60)
    path.write_text(path.read_text().replace("7439.0", "7440.0"))
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            with pytest.raises(ValueError, match="has changed since the case was written"):
                gyro.dask.run_cases(client, cases)
