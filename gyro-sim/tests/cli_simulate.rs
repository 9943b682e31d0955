//! End-to-end tests of `gyro-sim simulate`: outputs, summaries, every bad flag value, spec
//! errors, and a failing run.

use std::fs;

use serde_json::Value;

mod common;
use common::*;

#[test]
fn csv_header_row_count_and_exact_times() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("run.csv");
    let o = run(&[
        "simulate",
        "--duration",
        "2",
        "--dt-out",
        "0.01",
        "--c-pto",
        "4000",
        "--out",
        s(&csv),
    ]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let text = fs::read_to_string(&csv).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "t,eps,eps_dot,power_w,roll,pitch,yaw,c_pto");
    assert_eq!(lines.len(), 1 + 201);
    for (k, line) in lines[1..].iter().enumerate() {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        assert_eq!(v.len(), 8, "{line}");
        assert_eq!(v[0], k as f64 * 0.01, "row {k}");
        // power_w = c_PTO ε̇², pitch in radians (8° cos(t)), c_PTO constant.
        assert!((v[3] - 4000.0 * v[2] * v[2]).abs() <= 1e-9 * v[3].max(1.0));
        assert!((v[5] - 8f64.to_radians() * v[0].cos()).abs() < 1e-15);
        assert_eq!((v[4], v[6], v[7]), (0.0, 0.0, 4000.0));
    }
    // Nothing else is left in the directory (the temporary file was renamed), but for the
    // CSV's provenance beside it.
    assert_eq!(entries(dir.path()), ["run.csv", "run.csv.json"]);
    assert!(o.stderr.contains("201 rows"), "{}", o.stderr);

    // Row counts for other grids: floor(duration/dt_out + 1e-9) + 1.
    for (duration, dt, rows) in [("0.3", "0.1", 4), ("1.1", "0.25", 5), ("1", "7", 1)] {
        let o = run(&[
            "simulate",
            "--duration",
            duration,
            "--dt-out",
            dt,
            "--out",
            s(&csv),
            "--quiet",
        ]);
        assert_eq!(o.code, 0, "{}", o.stderr);
        assert!(o.stderr.is_empty(), "--quiet: {}", o.stderr);
        let n = fs::read_to_string(&csv).unwrap().lines().count();
        assert_eq!(n, 1 + rows, "duration {duration}, dt-out {dt}");
    }
}

#[test]
fn json_summary_fields() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("x.csv");
    let o = run(&[
        "simulate",
        "--duration",
        "5",
        "--c-pto",
        "4000",
        "--json",
        "--out",
        s(&csv),
    ]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let v: Value = serde_json::from_str(o.stdout.trim()).expect("one JSON object on stdout");
    assert_eq!(o.stdout.trim().lines().count(), 1);
    assert_eq!(v["model"], "full");
    assert_eq!(v["flavour"], "specialised");
    assert_eq!(v["integrator"], "dop853");
    assert_eq!(v["excitation"]["kind"], "harmonic");
    assert_eq!(v["final"]["t"], 5.0);
    for key in ["eps", "eps_dot"] {
        assert!(v["final"][key].is_f64(), "final.{key}");
    }
    let mean = v["mean_power_w"].as_f64().unwrap();
    let max = v["max_power_w"].as_f64().unwrap();
    assert!(mean > 0.0 && max > mean, "mean {mean}, max {max}");
    assert!(v["steps_accepted"].as_u64().unwrap() > 10);
    assert!(v["steps_rejected"].as_u64().is_some());
    assert!(v["rhs_evaluations"].as_u64().unwrap() > 12 * v["steps_accepted"].as_u64().unwrap());
    assert!(v["wall_time_s"].as_f64().unwrap() > 0.0);
    assert_eq!(v["rows_written"], 501);
    assert_eq!(v["out"], s(&csv));
    assert!(v["plot"].is_null());

    // The mean power agrees with the CSV's (trapezoid over 0.01 s rows).
    let text = fs::read_to_string(&csv).unwrap();
    let p: Vec<f64> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(3).unwrap().parse().unwrap())
        .collect();
    let trapezoid = p
        .windows(2)
        .map(|w| 0.5 * (w[0] + w[1]) * 0.01)
        .sum::<f64>()
        / 5.0;
    assert!(
        (trapezoid - mean).abs() < 1e-3 * mean,
        "{trapezoid} vs {mean}"
    );
    // Without --out no rows are written.
    let o = run(&["simulate", "--duration", "1", "--json"]);
    let v: Value = serde_json::from_str(o.stdout.trim()).unwrap();
    assert_eq!(v["rows_written"], 0);
    assert!(v["out"].is_null());
}

#[test]
fn flavours_models_integrators_and_chirps() {
    let dir = tempfile::tempdir().unwrap();
    let json = |args: &[&str]| -> Value {
        let mut all = vec!["simulate", "--json"];
        all.extend_from_slice(args);
        let o = run(&all);
        assert_eq!(o.code, 0, "{args:?}: {}", o.stderr);
        serde_json::from_str(o.stdout.trim()).unwrap()
    };
    let v = json(&["--duration", "2", "--model", "handwritten"]);
    assert_eq!(
        (&v["model"], &v["flavour"]),
        (&"handwritten".into(), &"handwritten".into())
    );
    for m in ["linear", "mathieu"] {
        let v = json(&["--duration", "2", "--model", m]);
        assert_eq!(
            (&v["model"], &v["flavour"]),
            (&m.into(), &"specialised".into())
        );
    }
    // A spec with other numbers runs the parametric flavour.
    let spec = dir.path().join("heavier.toml");
    let text = model_spec::DEFAULT_SPEC_TOML.replacen("friction = 2000.0", "friction = 2500.0", 1);
    assert_ne!(text, model_spec::DEFAULT_SPEC_TOML);
    fs::write(&spec, text).unwrap();
    let v = json(&["--duration", "2", "--spec", s(&spec)]);
    assert_eq!(v["flavour"], "parametric");
    assert_eq!(v["spec"], s(&spec));
    // The spec of another structure runs with the hand-written model only.
    let vertical = workspace_file("model-spec/specs/vertical-flywheel.toml");
    let v = json(&[
        "--duration",
        "2",
        "--model",
        "handwritten",
        "--spec",
        s(&vertical),
    ]);
    assert_eq!(v["model"], "handwritten");
    // RK4.
    let v = json(&["--duration", "5", "--integrator", "rk4", "--step", "0.01"]);
    assert_eq!(v["integrator"], "rk4");
    assert_eq!(v["steps_accepted"], 500);
    assert_eq!(v["steps_rejected"], 0);
    // A chirp, and a PTO ramp over the run.
    let v = json(&[
        "--duration",
        "60",
        "--chirp",
        "down",
        "--period-range",
        "4:10",
        "--sweep",
        "period",
        "--c-pto-ramp",
        "0:8000",
    ]);
    assert_eq!(v["excitation"]["kind"], "chirp");
    assert_eq!(v["excitation"]["direction"], "down");
    assert_eq!(v["excitation"]["sweep"], "period");
    assert_eq!(
        v["excitation"]["period_range_s"],
        serde_json::json!([4.0, 10.0])
    );
    assert_eq!(v["c_pto"], serde_json::json!([0.0, 8000.0]));
    // The initial state is honoured.
    let v = json(&["--duration", "1e-9", "--eps0", "1.5", "--eps-dot0", "-0.25"]);
    assert!((v["final"]["eps"].as_f64().unwrap() - 1.5).abs() < 1e-9);
    assert!((v["final"]["eps_dot"].as_f64().unwrap() + 0.25).abs() < 1e-6);
}

#[test]
fn ramp_goes_from_c0_to_c1_in_the_csv() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("ramp.csv");
    let o = run(&[
        "simulate",
        "--duration",
        "10",
        "--dt-out",
        "0.5",
        "--c-pto-ramp",
        "1000:9000",
        "--out",
        s(&csv),
    ]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let text = fs::read_to_string(&csv).unwrap();
    let c: Vec<f64> = text
        .lines()
        .skip(1)
        .map(|l| l.rsplit(',').next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(c.len(), 21);
    assert_eq!(c[0], 1000.0);
    assert_eq!(c[10], 5000.0);
    assert_eq!(c[20], 9000.0);
}

#[test]
fn human_summary_without_outputs() {
    let o = run(&["simulate", "--duration", "3"]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    for needle in [
        "full model (specialised)",
        "final",
        "mean",
        "steps accepted",
    ] {
        assert!(o.stdout.contains(needle), "{needle}: {}", o.stdout);
    }
}

/// The PNG signature, and the IHDR chunk's width and height (big-endian, bytes 16..24).
fn png_size(bytes: &[u8]) -> (u32, u32) {
    assert!(bytes.len() > 33, "too short for a PNG");
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "PNG signature");
    assert_eq!(&bytes[8..12], &13u32.to_be_bytes(), "IHDR length");
    assert_eq!(&bytes[12..16], b"IHDR");
    let w = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
    let h = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
    assert_eq!(bytes[24], 8, "bit depth");
    assert_eq!(&bytes[bytes.len() - 8..bytes.len() - 4], b"IEND");
    (w, h)
}

#[test]
fn png_plot_is_a_valid_image() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("fig.png");
    let csv = dir.path().join("fig.csv");
    let o = run(&[
        "simulate",
        "--duration",
        "20",
        "--c-pto",
        "4000",
        "--plot",
        s(&png),
        "--out",
        s(&csv),
        "--json",
    ]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let bytes = fs::read(&png).unwrap();
    assert_eq!(png_size(&bytes), (1800, 1050));
    // A real figure, not a blank canvas: compressed size well above an empty image's.
    assert!(bytes.len() > 50_000, "{} bytes", bytes.len());
    assert_eq!(entries(dir.path()), ["fig.csv", "fig.csv.json", "fig.png"]);
    let v: Value = serde_json::from_str(o.stdout.trim()).unwrap();
    assert_eq!(v["plot"], s(&png));
}

/// Runs with a bad flag and checks: exit 2, the message names the flag and the value,
/// and no output file appears.
fn rejects(args: &[&str], flag: &str, value: &str) {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("out.csv");
    let png = dir.path().join("out.png");
    let mut all = vec!["simulate"];
    all.extend_from_slice(args);
    all.extend_from_slice(&["--out", s(&csv), "--plot", s(&png)]);
    assert_usage_error(&run(&all), args, flag, value);
    assert!(
        entries(dir.path()).is_empty(),
        "{args:?}: {:?}",
        entries(dir.path())
    );
}

#[test]
fn bad_numbers_exit_2_naming_flag_and_value() {
    let cases: &[(&[&str], &str, &str)] = &[
        (&["--period", "-1"], "--period", "-1"),
        (&["--period", "0"], "--period", "0"),
        (&["--period", "inf"], "--period", "inf"),
        (&["--period", "abc"], "--period", "abc"),
        (&["--duration", "-5"], "--duration", "-5"),
        (&["--duration", "0"], "--duration", "0"),
        (&["--duration", "nan"], "--duration", "nan"),
        (&["--dt-out", "0"], "--dt-out", "0"),
        (&["--dt-out", "-0.01"], "--dt-out", "-0.01"),
        (&["--dt-out", "1e-9"], "--dt-out", "1e-9"),
        (&["--rtol", "0"], "--rtol", "0"),
        (&["--rtol", "-1e-9"], "--rtol", "-1e-9"),
        (&["--rtol", "1e-16"], "--rtol", "1e-16"),
        (&["--atol", "0"], "--atol", "0"),
        (&["--atol", "-1e-9"], "--atol", "-1e-9"),
        (&["--pitch-deg", "95"], "--pitch-deg", "95"),
        (&["--pitch-deg", "90.5"], "--pitch-deg", "90.5"),
        (&["--roll-deg", "-91"], "--roll-deg", "-91"),
        (&["--yaw-deg", "180"], "--yaw-deg", "180"),
        (
            &["--chirp", "up", "--period-range", "15:3"],
            "--period-range",
            "15:3",
        ),
        (
            &["--chirp", "up", "--period-range", "5:5"],
            "--period-range",
            "5:5",
        ),
        (
            &["--chirp", "up", "--period-range", "-3:15"],
            "--period-range",
            "-3:15",
        ),
        (
            &["--chirp", "up", "--period-range", "3"],
            "--period-range",
            "3",
        ),
        (&["--c-pto", "-1"], "--c-pto", "-1"),
        (&["--c-pto-ramp", "-1:5"], "--c-pto-ramp", "-1:5"),
        (&["--c-pto-ramp", "5:-1"], "--c-pto-ramp", "5:-1"),
        (&["--eps0", "nan"], "--eps0", "nan"),
        (&["--eps-dot0", "-inf"], "--eps-dot0", "-inf"),
        (&["--rtol", "--json"], "--rtol", "--json"),
        (&["--integrator", "rk4", "--step", "0"], "--step", "0"),
        (&["--max-steps", "0"], "--max-steps", "0"),
        (&["--model", "fancy"], "--model", "fancy"),
        (&["--chirp", "sideways"], "--chirp", "sideways"),
        (&["--sweep", "time", "--chirp", "up"], "--sweep", "time"),
    ];
    for (args, flag, value) in cases {
        rejects(args, flag, value);
    }
}

#[test]
fn unknown_model_lists_the_valid_names() {
    let o = run(&["simulate", "--model", "fancy"]);
    assert_eq!(o.code, 2);
    assert!(
        o.stderr.contains("full, linear, mathieu, handwritten"),
        "{}",
        o.stderr
    );
}

#[test]
fn conflicting_and_incomplete_flags_exit_2() {
    for args in [
        &["--chirp", "up", "--period", "5"][..],
        &["--c-pto", "1000", "--c-pto-ramp", "0:1000"],
        &["--sweep", "period"],
        &["--period-range", "3:15"],
        &["--integrator", "rk4"],
        &["--step", "0.01"],
        &["--integrator", "rk4", "--step", "0.01", "--rtol", "1e-6"],
        &["--no-such-flag"],
    ] {
        let dir = tempfile::tempdir().unwrap();
        let csv = dir.path().join("out.csv");
        let mut all = vec!["simulate"];
        all.extend_from_slice(args);
        all.extend_from_slice(&["--out", s(&csv)]);
        let o = run(&all);
        assert_eq!(o.code, 2, "{args:?}: {}", o.stderr);
        assert!(o.stderr.contains("error"), "{args:?}: {}", o.stderr);
        assert!(entries(dir.path()).is_empty());
    }
}

#[test]
fn bad_output_paths_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("no/such/dir/x.csv");
    let o = run(&["simulate", "--out", s(&missing)]);
    assert_eq!(o.code, 2, "{}", o.stderr);
    assert!(
        o.stderr.contains("--out") && o.stderr.contains(s(&missing)),
        "{}",
        o.stderr
    );
    let missing_png = dir.path().join("no/such/dir/x.png");
    let o = run(&["simulate", "--plot", s(&missing_png)]);
    assert_eq!(o.code, 2, "{}", o.stderr);
    assert!(
        o.stderr.contains("--plot") && o.stderr.contains(s(&missing_png)),
        "{}",
        o.stderr
    );
    let o = run(&["simulate", "--plot", s(&dir.path().join("fig.jpg"))]);
    assert_eq!(o.code, 2);
    assert!(
        o.stderr.contains("--plot") && o.stderr.contains("fig.jpg"),
        "{}",
        o.stderr
    );
    let same = dir.path().join("same.png");
    let o = run(&["simulate", "--plot", s(&same), "--out", s(&same)]);
    assert_eq!(o.code, 2);
    assert!(entries(dir.path()).is_empty());
}

#[test]
fn spec_errors_exit_2_with_file_line_column() {
    let dir = tempfile::tempdir().unwrap();
    // A missing spec names the path.
    let missing = dir.path().join("missing.toml");
    rejects(&["--spec", s(&missing)], "missing.toml", "No such file");
    // A spec with an error: file:line:col: field: expected …, found ….
    let bad = dir.path().join("bad.toml");
    let text = model_spec::DEFAULT_SPEC_TOML.replacen("friction = 2000.0", "friction = -1.0", 1);
    fs::write(&bad, &text).unwrap();
    let line = text
        .lines()
        .position(|l| l.contains("friction = -1.0"))
        .unwrap()
        + 1;
    let o = run(&["simulate", "--spec", s(&bad)]);
    assert_eq!(o.code, 2, "{}", o.stderr);
    let expected_start = format!("error: {}:{line}:", s(&bad));
    assert!(o.stderr.starts_with(&expected_start), "{}", o.stderr);
    assert!(
        o.stderr
            .contains("pto.friction: expected a number ≥ 0, found -1"),
        "{}",
        o.stderr
    );
    rejects(&["--spec", s(&bad)], s(&bad), "pto.friction");
    // TOML syntax errors too.
    let broken = dir.path().join("broken.toml");
    fs::write(&broken, "[model\nname = 1\n").unwrap();
    rejects(&["--spec", s(&broken)], "broken.toml:1:", "expected");
}

#[test]
fn structure_mismatch_exits_2_naming_the_regeneration_command() {
    // The default spec with the gimbal turned to platform x: a structure no module was
    // generated for.
    let dir = tempfile::tempdir().unwrap();
    let tilted = dir.path().join("tilted.toml");
    let text = fs::read_to_string(workspace_file("model-spec/specs/horizontal-flywheel.toml"))
        .unwrap()
        .replace("axis = [0.0, 0.0, 1.0]", "axis = [1.0, 0.0, 0.0]")
        .replace("spin = { axis = [1.0, 0.0, 0.0], rate = 100.0 }", "");
    fs::write(&tilted, text).unwrap();
    let o = run(&["simulate", "--spec", s(&tilted), "--model", "full"]);
    assert_eq!(o.code, 2, "{}", o.stderr);
    assert!(o.stderr.contains("cargo xtask gen --spec"), "{}", o.stderr);
    assert!(o.stderr.contains("tilted.toml"), "{}", o.stderr);
}

/// Every shipped one-joint spec runs with the shipped binary (its module is in the
/// registry).
#[test]
fn the_vertical_flywheel_runs() {
    let vertical = workspace_file("model-spec/specs/vertical-flywheel.toml");
    let o = run(&[
        "simulate",
        "--spec",
        s(&vertical),
        "--roll-deg",
        "8",
        "--duration",
        "20",
        "--json",
    ]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let v: Value = serde_json::from_str(o.stdout.trim()).unwrap();
    assert_eq!(v["flavour"], "specialised");
    assert!(v["final"]["eps"].as_f64().unwrap().abs() > 1e-3, "{v}");
}

/// The shipped specs of other structures (two joints, a free hull) run in `simulate` and
/// the studies (tests/cli_tree.rs) with their full model; the reduced models are one
/// gimbal's and are refused for them, naming the flag.
#[test]
fn a_reduced_model_of_a_tree_spec_exits_2_naming_the_model() {
    for spec in ["twin-gyro.toml", "hull-pitch.toml", "gyro-2dof.toml"] {
        let path = workspace_file(&format!("model-spec/specs/{spec}"));
        for cmd in ["simulate", "regime"] {
            for model in ["linear", "mathieu"] {
                let o = run(&[cmd, "--spec", s(&path), "--model", model]);
                assert_eq!(o.code, 2, "{spec} {model}: {}", o.stderr);
                assert!(
                    o.stderr.contains(
                        "--model: expected full or handwritten for a spec of several coordinates"
                    ),
                    "{spec} {model}: {}",
                    o.stderr
                );
            }
        }
    }
}

#[test]
fn a_failed_run_exits_1_with_time_and_state_and_leaves_no_output() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("run.csv");
    let png = dir.path().join("run.png");
    // The step budget: the run needs ~800 steps for 140 s.
    let o = run(&[
        "simulate",
        "--max-steps",
        "200",
        "--out",
        s(&csv),
        "--plot",
        s(&png),
        "--json",
    ]);
    assert_eq!(o.code, 1, "{}", o.stderr);
    assert!(
        o.stderr.contains("step budget exceeded at t = "),
        "{}",
        o.stderr
    );
    assert!(
        o.stderr.contains("ε = ") && o.stderr.contains("ε̇ = "),
        "{}",
        o.stderr
    );
    assert!(
        o.stdout.is_empty(),
        "no JSON for a failed run: {}",
        o.stdout
    );
    assert!(entries(dir.path()).is_empty(), "{:?}", entries(dir.path()));

    // A file already at the requested path is left as it was (not replaced by a partial
    // one).
    fs::write(&csv, "previous\n").unwrap();
    let o = run(&["simulate", "--max-steps", "200", "--out", s(&csv)]);
    assert_eq!(o.code, 1);
    assert_eq!(fs::read_to_string(&csv).unwrap(), "previous\n");
    assert_eq!(entries(dir.path()), ["run.csv"]);
}

#[test]
fn help_lists_every_flag_of_the_contract() {
    let o = run(&["simulate", "--help"]);
    assert_eq!(o.code, 0);
    for flag in [
        "--spec",
        "--model",
        "--roll-deg",
        "--pitch-deg",
        "--yaw-deg",
        "--period",
        "--chirp",
        "--period-range",
        "--sweep",
        "--c-pto",
        "--c-pto-ramp",
        "--duration",
        "--dt-out",
        "--eps0",
        "--eps-dot0",
        "--rtol",
        "--atol",
        "--out",
        "--plot",
        "--json",
        "--quiet",
    ] {
        assert!(o.stdout.contains(flag), "{flag} missing from --help");
    }
}

/// Every JSON output and every CSV (beside it, as `NAME.csv.json`) says what made it: the
/// version, the spec and the hash of its bytes, the model and flavour, the command line.
/// Without `--spec` the spec is the embedded default — not the file in the repository,
/// which may have been edited since the build.
#[test]
fn results_record_their_provenance() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("run.csv");
    let o = run(&["simulate", "--duration", "1", "--json", "--out", s(&csv)]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let printed: Value = serde_json::from_str(o.stdout.trim()).unwrap();
    let beside: Value =
        serde_json::from_str(&fs::read_to_string(dir.path().join("run.csv.json")).unwrap())
            .unwrap();
    for v in [&printed, &beside] {
        let p = &v["provenance"];
        assert_eq!(p["gyro_version"], env!("CARGO_PKG_VERSION"), "{v}");
        assert_eq!(p["spec"]["path"], "embedded default", "{v}");
        assert_eq!(p["spec"]["sha256"].as_str().unwrap().len(), 64, "{v}");
        assert_eq!(
            (p["model"].as_str(), p["flavour"].as_str()),
            (Some("full"), Some("specialised"))
        );
        let cmd: Vec<&str> = p["command_line"]
            .as_array()
            .unwrap()
            .iter()
            .map(|a| a.as_str().unwrap())
            .collect();
        assert_eq!(
            &cmd[1..],
            ["simulate", "--duration", "1", "--json", "--out", s(&csv)]
        );
        assert_eq!(v["spec"], "embedded default");
    }
    // A spec file is named as given and hashed as it is on disk.
    let spec = workspace_file("model-spec/specs/horizontal-flywheel.toml");
    let o = run(&[
        "regime",
        "--spec",
        s(&spec),
        "--period",
        "5",
        "--lyapunov-periods",
        "0",
        "--json",
    ]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let v: Value = serde_json::from_str(o.stdout.trim()).unwrap();
    let sum = std::process::Command::new("sha256sum")
        .arg(&spec)
        .output()
        .unwrap();
    let want = String::from_utf8_lossy(&sum.stdout);
    assert_eq!(v["provenance"]["spec"]["path"], s(&spec));
    assert_eq!(
        v["provenance"]["spec"]["sha256"],
        want.split_whitespace().next().unwrap()
    );
}
