"""The studies from Python against gyro-sim's --json: the same dicts."""

import pytest

import gyro
from conftest import optional, spec_file, without_run_details


STUDIES = [
    (gyro.regime, dict(period=5, c_pto=4000, transient_periods=20, window_periods=48, lyapunov_periods=20),
     ["regime", "--period", "5", "--c-pto", "4000", "--transient-periods", "20", "--window-periods", "48", "--lyapunov-periods", "20"]),
    (gyro.attractors, dict(period=5, c_pto=4000, samples=6, seed=3, transient_periods=40, window_periods=32, lyapunov_periods=10),
     ["attractors", "--period", "5", "--c-pto", "4000", "--samples", "6", "--seed", "3", "--transient-periods", "40", "--window-periods", "32", "--lyapunov-periods", "10"]),
    (gyro.continuation, dict(period=5, from_=5000, to=7000, max_branches=1),
     ["continuation", "--period", "5", "--from", "5000", "--to", "7000", "--max-branches", "1"]),
    (gyro.optimize, dict(period=5, vary={"c_pto": (3000, 7000)}, transient_periods=20, window_periods=12, max_iters=8),
     ["optimize", "--period", "5", "--vary", "c_pto:3000:7000", "--transient-periods", "20", "--window-periods", "12", "--max-iters", "8"]),
    (gyro.heading_sweep, dict(headings="0:90:45", period=5, duration=40, transient=20, c_pto=4000),
     ["heading-sweep", "--headings", "0:90:45", "--period", "5", "--duration", "40", "--transient", "20", "--c-pto", "4000"]),
    (gyro.sweep_pto, dict(period=5, c_range=(0, 8000), steps=3, ramp=True, ramp_periods=60, transient_periods=10, lyapunov_periods=0),
     ["sweep-pto", "--period", "5", "--c-range", "0:8000", "--steps", "3", "--ramp", "--ramp-periods", "60", "--transient-periods", "10", "--lyapunov-periods", "0"]),
    (gyro.chirp_map, dict(amplitudes_deg=[6, 10], duration=600, window_cycles=12, series=True),
     ["chirp-map", "--amplitudes-deg", "6,10", "--duration", "600", "--window-cycles", "12", "--series"]),
    (gyro.power_map, dict(periods="4:6:1", amplitudes_deg=[6, 8], ramp_periods=60, c_max=12000),
     ["power-map", "--periods", "4:6:1", "--amplitudes-deg", "6,8", "--ramp-periods", "60", "--c-max", "12000"]),
]


@pytest.mark.parametrize("fn,kw,argv", STUDIES, ids=[s[2][0] for s in STUDIES])
def test_every_study_dict_equals_the_cli_json(fn, kw, argv, cli_json):
    ours = fn(**kw)
    theirs = cli_json(*argv)
    assert without_run_details(ours) == without_run_details(theirs)
    assert ours["provenance"]["command_line"][:2] == ["gyro-sim", argv[0]]


def test_a_study_of_a_tree_coordinate(cli_json):
    path = spec_file("twin-gyro.toml")
    kw = dict(period=5, c_pto=3000, transient_periods=10, lyapunov_periods=0, coordinate="gimbal_b", q0={"gimbal_a": 0.2})
    ours = gyro.regime(path, **kw)
    theirs = cli_json("regime", "--spec", path, "--period", "5", "--c-pto", "3000", "--transient-periods", "10",
                      "--lyapunov-periods", "0", "--coordinate", "gimbal_b", "--q0", "gimbal_a=0.2")
    assert ours["coordinate"] == "gimbal_b"
    assert without_run_details(ours) == without_run_details(theirs)


def test_bad_study_keywords_name_the_keyword():
    with pytest.raises(ValueError, match="^amplitudes_deg: expected pitch amplitudes"):
        gyro.power_map(amplitudes_deg=[0, 5])
    with pytest.raises(ValueError, match="ramp_periods"):
        gyro.power_map(ramp_periods=10)
    with pytest.raises(ValueError, match="^window_cycles: expected from 1 to"):
        gyro.chirp_map(duration=100, window_cycles=1000)
    with pytest.raises(ValueError, match="^steps: expected values"):
        gyro.sweep_pto(steps=1)
    with pytest.raises(ValueError, match="lyapunov_periods"):
        gyro.regime(lyapunov_periods=1)
    with pytest.raises(ValueError, match="coordinate: expected one of the spec's coordinates"):
        gyro.regime(spec_file("twin-gyro.toml"), coordinate="nope")


def test_a_hull_power_map_is_over_wave_heights(cli_json):
    path = spec_file("iswec-like.toml")
    kw = dict(waves="regular", periods=[5, 7], wave_heights=[0.4, 0.8], ramp_periods=60, c_max=12000)
    ours = gyro.power_map(path, **kw)
    theirs = cli_json("power-map", "--spec", path, "--waves", "regular", "--periods", "5,7", "--wave-heights", "0.4,0.8", "--ramp-periods", "60", "--c-max", "12000")
    assert without_run_details(ours) == without_run_details(theirs)
    optional("xarray")
    ds = ours.to_xarray()
    assert dict(ds.sizes) == {"period_s": 2, "wave_height_m": 2}
    assert float(ds["best_mean_power_w"].sel(period_s=5, wave_height_m=0.8)) == ours["points"][1]["best_mean_power_w"]


def test_the_maps_as_xarray():
    xarray = optional("xarray")
    pm = gyro.power_map(periods=[4, 5, 6], amplitudes_deg=[6, 8], ramp_periods=60)
    ds = pm.to_xarray()
    assert isinstance(ds, xarray.Dataset)
    assert ds["best_mean_power_w"].dims == ("period_s", "amplitude_deg")
    assert ds["best_mean_power_w"].shape == (3, 2)
    point = pm["points"][3]  # period-major: T = 5 s, 8°
    assert ds["best_mean_power_w"].sel(period_s=5.0, amplitude_deg=8.0).item() == point["best_mean_power_w"]
    assert ds["optimal_c_pto"].sel(period_s=point["period_s"], amplitude_deg=point["amplitude_deg"]).item() == point["optimal_c_pto"]
    assert ds.attrs["ramp_periods"] == 60

    cm = gyro.chirp_map(amplitudes_deg=[6, 10], duration=600, window_cycles=12)
    ds = cm.to_xarray()
    assert ds["frequency_hz"].dims == ("amplitude_deg", "direction", "window")
    assert list(ds["direction"].values) == ["up", "down"]
    w = cm["responses"][1]["windows"][0]  # 6°, down
    assert ds["frequency_hz"].sel(amplitude_deg=6.0, direction="down", window=0).item() == w["frequency_hz"]
    assert bool(ds["rotation"].sel(amplitude_deg=6.0, direction="down", window=0)) == w["rotation"]

    sw = gyro.sweep_pto(period=5, c_range=(0, 8000), steps=3, transient_periods=10, lyapunov_periods=0)
    ds = sw.to_xarray()
    assert list(ds["c_pto"].values) == [0.0, 4000.0, 8000.0]
    assert ds["mean_power_w"].values[1] == sw["points"][1]["mean_power_w"]


def test_optimize_over_a_sea(cli_json, tmp_path):
    sea = tmp_path / "sea.csv"
    sea.write_text("amplitude_deg,period_s,probability\n8,5,0.7\n5,8,0.3\n")
    kw = dict(model="linear", vary={"c_pto": (500, 20000)}, transient_periods=20, window_periods=4, max_iters=10, scan=2)
    ours = gyro.optimize(sea=sea, **kw)
    theirs = cli_json("optimize", "--model", "linear", "--sea", str(sea), "--vary", "c_pto:500:20000",
                      "--transient-periods", "20", "--window-periods", "4", "--max-iters", "10", "--scan", "2")
    assert without_run_details(ours) == without_run_details(theirs)
    assert [c["period_s"] for c in ours["sea"]] == [5, 8]
    with pytest.raises(ValueError, match="^period: expected nothing with sea"):
        gyro.optimize(sea=sea, period=5, **kw)


def test_optimize_over_irregular_seeds(cli_json):
    kw = dict(model="linear", objective="seeds", hs_deg=8, tp=5, seeds=2, kappa=1, vary={"c_pto": (500, 20000)},
              transient_periods=10, window_periods=8, max_iters=3)
    ours = gyro.optimize(**kw)
    theirs = cli_json("optimize", "--model", "linear", "--objective", "seeds", "--hs-deg", "8", "--tp", "5", "--seeds", "2",
                      "--kappa", "1", "--vary", "c_pto:500:20000", "--transient-periods", "10", "--window-periods", "8",
                      "--max-iters", "3")
    assert without_run_details(ours) == without_run_details(theirs)
    assert ours["spectrum"]["seeds"] == 2
    with pytest.raises(ValueError, match="^seeds: expected from 2 to 1000"):
        gyro.optimize(**{**kw, "seeds": 1})


def test_optimize_on_a_hull(cli_json, tmp_path):
    path = spec_file("iswec-like.toml")
    kw = dict(waves="regular", wave_height=0.1, period=5, vary={"c_pto": (2000, 60000)}, transient_periods=10,
              window_periods=4, max_iters=3)
    ours = gyro.optimize(path, **kw)
    theirs = cli_json("optimize", "--spec", str(path), "--waves", "regular", "--wave-height", "0.1", "--period", "5",
                      "--vary", "c_pto:2000:60000", "--transient-periods", "10", "--window-periods", "4",
                      "--max-iters", "3")
    assert without_run_details(ours) == without_run_details(theirs)
    assert ours["platform"] == "hull" and ours["units"] == ["gimbal_a", "gimbal_b"]
    sea = tmp_path / "scatter.csv"
    sea.write_text("hs,tp,probability\n1,6,0.5\n2,8,0.5\n")
    scatter = gyro.optimize(path, sea=sea, components=10, vary={"c_pto": (2000, 20000)}, transient_periods=2,
                            window_periods=2, max_iters=1)
    assert [c["tp"] for c in scatter["sea"]] == [6, 8]
    assert len(scatter["cases_mean_power_w"]) == 2
    with pytest.raises(ValueError, match="^vary: expected c_pto and k_pto only"):
        gyro.optimize(path, **{**kw, "vary": {"c_pto": (0, 1000), "spin_rate": (100, 200)}})
    with pytest.raises(ValueError, match="^vary: expected c_pto:LO:HI, found none"):
        gyro.optimize(path, **{**kw, "vary": {"k_pto": (0, 1000)}})
