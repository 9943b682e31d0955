"""gyro.simulate against gyro-sim simulate: the same arrays, the same summary, the same
checks; SpecError; the GIL and Ctrl-C."""

import csv
import json
import subprocess
import sys
import textwrap
import threading
import time
from pathlib import Path

import numpy as np
import pytest

import gyro
from conftest import optional, spec_file, without_run_details


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    # The CSV holds the shortest text that reads back as the same float: exact.
    cols = list(zip(*[[float(x) for x in r] for r in body]))
    return header, {h: np.array(c) for h, c in zip(header, cols)}


CASES = [
    # (keywords, flags)
    (dict(pitch_deg=8, period=5, c_pto=4000, duration=30), ["--pitch-deg", "8", "--period", "5", "--c-pto", "4000", "--duration", "30"]),
    (
        dict(roll_deg=2, pitch_deg=6.5, chirp="down", period_range=(4, 9), c_pto_ramp=(0, 6000), duration=60, dt_out=0.05, eps0=0.3),
        ["--roll-deg", "2", "--pitch-deg", "6.5", "--chirp", "down", "--period-range", "4:9", "--c-pto-ramp", "0:6000", "--duration", "60", "--dt-out", "0.05", "--eps0", "0.3"],
    ),
    (dict(integrator="rk4", step=0.005, duration=10, model="handwritten"), ["--integrator", "rk4", "--step", "0.005", "--duration", "10", "--model", "handwritten"]),
    # A switching law (docs/pto.md §1.3): the arrays and the switch count as the CLI's.
    (
        dict(period=5, c_pto=20000, duration=30, pto_law="latching", latch_hold=0.4),
        ["--period", "5", "--c-pto", "20000", "--duration", "30", "--pto-law", "latching", "--latch-hold", "0.4"],
    ),
    (
        dict(period=5, c_pto=20000, duration=30, pto_law="declutching", declutch_time=0.5),
        ["--period", "5", "--c-pto", "20000", "--duration", "30", "--pto-law", "declutching", "--declutch-time", "0.5"],
    ),
    (
        dict(period=5, c_pto=3000, duration=60, pto_law="mppt", mppt_window=10, mppt_step=100),
        ["--period", "5", "--c-pto", "3000", "--duration", "60", "--pto-law", "mppt", "--mppt-window", "10", "--mppt-step", "100"],
    ),
]


@pytest.mark.parametrize("kw,flags", CASES)
def test_arrays_equal_the_csv_and_the_summary_the_json(kw, flags, cli, cli_json, tmp_path):
    out = tmp_path / "run.csv"
    cli("simulate", *flags, "--out", out)
    header, cols = read_csv(out)
    run = gyro.simulate(**kw)
    assert list(run.columns) == header
    for name in header:
        a = getattr(run, name)
        assert a.dtype == np.float64
        assert np.array_equal(a, cols[name]), name
    assert len(run) == len(cols["t"])
    assert_same_summary(run.summary, out)


def assert_same_summary(ours, csv_path):
    """The summary equals the CLI's of the same run with --out (its sidecar NAME.csv.json:
    sampling the dense output costs right-hand-side evaluations, so the run without
    --out counts fewer), but for what only the CSV run has."""
    theirs = json.loads(Path(f"{csv_path}.json").read_text())
    a, b = without_run_details(ours), without_run_details(theirs)
    assert a.pop("rows_written") == 0 and a.pop("out") is None
    b.pop("rows_written"), b.pop("out")
    assert a == b


def test_a_spec_of_several_coordinates_has_its_extra_columns(cli, cli_json, tmp_path):
    path = spec_file("hull-pitch.toml")
    flags = ["--spec", path, "--wave-moment", "pitch=3e6", "--period", "5", "--c-pto", "4750", "--duration", "20", "--q0", "gimbal_dot=0.1"]
    out = tmp_path / "hull.csv"
    cli("simulate", *flags, "--out", out)
    header, cols = read_csv(out)
    run = gyro.simulate(gyro.Spec.load(path), wave_moment={"pitch": 3e6}, period=5, c_pto=4750, duration=20, q0={"gimbal_dot": 0.1})
    assert list(run.columns) == header
    assert "q_pitch" in header and "power_gimbal_w" in header
    for name in header:
        assert np.array_equal(run[name], cols[name]), name
    assert_same_summary(run.summary, out)
    assert [c["name"] for c in run.summary["coordinates"]] == ["pitch", "gimbal"]
    # The provenance names the spec as given and records the equivalent command line.
    assert run.summary["provenance"]["spec"]["path"] == str(path)
    assert run.summary["provenance"]["command_line"][:3] == ["gyro-sim", "simulate", f"--spec={path}"]


def test_a_hull_in_a_jonswap_sea_is_the_cli_run(cli, tmp_path):
    path = spec_file("iswec-like.toml")
    flags = ["--spec", path, "--waves", "jonswap", "--hs", "1.5", "--tp", "6", "--heading", "20", "--spreading", "10", "--seed", "7", "--components", "40", "--duration", "30", "--c-pto", "4750"]
    out = tmp_path / "sea.csv"
    cli("simulate", *flags, "--out", out)
    header, cols = read_csv(out)
    run = gyro.simulate(path, waves="jonswap", hs=1.5, tp=6, heading=20, spreading=10, seed=7, components=40, duration=30, c_pto=4750)
    assert list(run.columns) == header
    assert "eta" in header
    for name in header:
        assert np.array_equal(run[name], cols[name]), name
    assert_same_summary(run.summary, out)
    with pytest.raises(ValueError, match=r"\bhs\b"):
        gyro.simulate(path, waves="jonswap", hs=-1, tp=6, duration=10)


def test_to_pandas_is_what_read_csv_makes_of_the_csv(cli, tmp_path):
    pandas = optional("pandas")
    out = tmp_path / "run.csv"
    cli("simulate", "--duration", "5", "--out", out)
    df = gyro.simulate(duration=5).to_pandas()
    pandas.testing.assert_frame_equal(df, pandas.read_csv(out), check_exact=True)


@pytest.mark.parametrize(
    "kw,named",
    [
        (dict(pitch_deg=100), "pitch_deg: expected an amplitude in degrees with |A| ≤ 90, found 100"),
        (dict(period=-1), "period: expected a period in seconds"),
        (dict(duration=0), "duration: expected a positive number of seconds, found 0"),
        (dict(rtol=0.0), "rtol: expected a relative tolerance"),
        (dict(chirp="sideways"), "chirp"),
        (dict(chirp="up", period=5), "chirp"),
        (dict(pitch_deg="abc"), "pitch_deg"),
        (dict(q0={"gimbal": 0.1}), "q0: expected a spec of several coordinates"),
        (dict(integrator="rk4"), "step"),
        (dict(c_pto=float("nan")), "c_pto: expected a damping ≥ 0 (N m s/rad), found nan"),
    ],
)
def test_bad_keywords_raise_value_error_naming_them(kw, named):
    with pytest.raises(ValueError) as e:
        gyro.simulate(**kw)
    assert named in str(e.value)
    assert "--" not in str(e.value), "messages name keywords, not flags"


def test_unknown_keywords_and_wrong_types_raise_type_error():
    with pytest.raises(TypeError, match="pitch"):
        gyro.simulate(pitch=8)
    with pytest.raises(TypeError, match="q0"):
        gyro.simulate(q0=0.3)
    with pytest.raises(TypeError, match="ramp"):
        gyro.sweep_pto(ramp="yes")


def test_a_free_rotation_refuses_an_explicit_amplitude_but_not_the_default():
    hull = gyro.Spec.load(spec_file("hull-pitch.toml"))
    with pytest.raises(ValueError, match="pitch_deg: expected 0 or nothing"):
        gyro.simulate(hull, pitch_deg=8, duration=1)
    assert gyro.simulate(hull, duration=1).summary["excitation"]["amplitude_deg"] == [0.0, 0.0, 0.0]


def test_a_bad_spec_raises_spec_error_with_its_line(tmp_path, cli):
    path = tmp_path / "bad.toml"
    good = spec_file("horizontal-flywheel.toml").read_text()
    # A negative mass on a known line of a valid spec.
    lines = good.splitlines()
    i = next(k for k, l in enumerate(lines) if l.strip().startswith("mass"))
    lines[i] = lines[i].split("=")[0] + "= -3.0"
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(gyro.SpecError) as e:
        gyro.Spec.load(path)
    err = e.value
    assert isinstance(err, ValueError)
    assert err.line == i + 1
    assert err.path == str(path)
    assert err.column >= 1 and "mass" in err.field
    p = cli("simulate", "--spec", path, check=False)
    assert p.returncode == 2
    assert p.stderr.strip() == f"error: {err}"
    with pytest.raises(gyro.SpecError) as e:
        gyro.simulate(str(path))
    assert e.value.line == i + 1
    with pytest.raises(gyro.SpecError) as e:
        gyro.Spec.from_toml("[gimbal\n", name="inline")
    assert e.value.path == "inline" and e.value.line == 1
    with pytest.raises(gyro.SpecError) as e:
        gyro.Spec.load(tmp_path / "missing.toml")
    assert e.value.line is None and "readable" in str(e.value)


def test_spec_objects():
    d = gyro.Spec.default()
    assert d.path == "embedded default" and d.single_gimbal and d.coordinates == ["gimbal"]
    twin = gyro.Spec.load(spec_file("twin-gyro.toml"))
    assert not twin.single_gimbal and len(twin.coordinates) == 2
    text = spec_file("horizontal-flywheel.toml").read_text()
    s = gyro.Spec.from_toml(text, name="mine")
    run = gyro.simulate(s, duration=2)
    assert run.summary["spec"] == "mine" and run.summary["provenance"]["spec"]["sha256"] == s.sha256


def test_the_gil_is_released_during_a_run():
    ticks = 0
    t = threading.Thread(target=lambda: gyro.simulate(duration=3000, dt_out=1.0))
    t.start()
    while t.is_alive():
        ticks += 1
        time.sleep(0.001)
    t.join()
    # With the GIL held for the whole run the loop would not have turned at all.
    assert ticks > 10
