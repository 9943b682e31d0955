//! `simulate --pto-law …`: the torque laws through the command line and the spec, their
//! metrics in `--json`, and the usage errors of their flags.

use std::fs;

use serde_json::Value;

mod common;
use common::*;

fn json(args: &[&str]) -> Value {
    let mut all = vec!["simulate", "--duration", "30", "--period", "5", "--json"];
    all.extend_from_slice(args);
    let o = run(&all);
    assert_eq!(o.code, 0, "{args:?}: {}", o.stderr);
    serde_json::from_str(o.stdout.trim()).unwrap()
}

#[test]
fn every_law_reports_its_metrics_with_both_integrators() {
    let laws: &[&[&str]] = &[
        &["--pto-law", "damper"],
        &["--pto-law", "spring-damper", "--k-pto", "3e4"],
        &[
            "--pto-law",
            "saturated",
            "--k-pto",
            "2e4",
            "--max-torque",
            "4000",
        ],
        &["--pto-law", "rated", "--max-power", "5000"],
        &[
            "--pto-law",
            "coulomb",
            "--coulomb-torque",
            "1500",
            "--coulomb-rate",
            "0.01",
        ],
        &["--pto-law", "latching", "--latch-hold", "0.3"],
        &["--pto-law", "declutching", "--declutch-time", "0.5"],
        &[
            "--pto-law",
            "mppt",
            "--mppt-window",
            "10",
            "--mppt-step",
            "200",
        ],
    ];
    for law in laws {
        for integrator in [
            &["--integrator", "dop853"][..],
            &["--integrator", "rk4", "--step", "1e-3"],
        ] {
            // At 8°, T = 5 s and c_PTO = 4000 the gyro ends up rotating (ε̇ < 0 throughout:
            // nothing to latch after the start); at 20,000 it oscillates and stops twice a
            // period.
            let switching = matches!(law[1], "latching" | "declutching");
            let mut args = vec!["--c-pto", if switching { "20000" } else { "4000" }];
            args.extend_from_slice(law);
            args.extend_from_slice(integrator);
            let v = json(&args);
            let m = &v["pto_metrics"];
            assert_eq!(m["law"], law[1], "{args:?}");
            let mean = m["mean_power_w"].as_f64().unwrap();
            let summary_mean = v["mean_power_w"].as_f64().unwrap();
            assert!(
                (mean / summary_mean - 1.0).abs() < 1e-4,
                "{args:?}: {mean} vs {summary_mean}"
            );
            let peak = m["peak_power_w"].as_f64().unwrap();
            assert!((m["peak_to_mean"].as_f64().unwrap() - peak / mean).abs() < 1e-9 * peak / mean);
            for key in ["rms_torque_nm", "peak_torque_nm", "max_eps_dot"] {
                assert!(m[key].as_f64().unwrap() > 0.0, "{args:?}: {key}");
            }
            let reactive = m["reactive_fraction"].as_f64().unwrap();
            match law[1] {
                "spring-damper" | "saturated" => assert!(reactive > 0.0, "{args:?}"),
                _ => assert_eq!(reactive, 0.0, "{args:?}"),
            }
            if law[1] == "saturated" {
                assert!(m["peak_torque_nm"].as_f64().unwrap() <= 4000.0);
            }
            if law[1] == "rated" {
                assert!(peak <= 5000.0 * (1.0 + 1e-12));
            }
            // The switching laws count their switches (two stops per 5 s period over
            // 30 s, each with its end: about 24); the others have none.
            match law[1] {
                "latching" | "declutching" => {
                    let n = m["switches"].as_u64().unwrap();
                    assert!((20..=26).contains(&n), "{args:?}: {n}");
                }
                _ => assert!(m.get("switches").is_none(), "{args:?}"),
            }
        }
    }
}

/// MPPT through the command: on the linear model (8°, T = 5 s) from c_PTO = 3000 with
/// 10 s windows and 100 N m s/rad steps, the last window's c_PTO (the summary's
/// `c_pto[1]`) is within 3 steps of c* = √(c_f² + (ω I_ζ)²) (Table 1's I_ζ, c_f = 2000),
/// and the CSV's c_pto column is each window's, changing by one step at window ends.
#[test]
fn mppt_tracks_the_linear_models_optimal_damping() {
    let i_zeta = 1113.04 + 2525.21 + 0.625 + 120.0;
    let c_star = 2000f64.hypot(std::f64::consts::TAU / 5.0 * i_zeta);
    let o = run(&[
        "simulate",
        "--model",
        "linear",
        "--period",
        "5",
        "--c-pto",
        "3000",
        "--pto-law",
        "mppt",
        "--mppt-window",
        "10",
        "--mppt-step",
        "100",
        "--duration",
        "600",
        "--dt-out",
        "0.5",
        "--out",
        "-",
        "--quiet",
    ]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let cs: Vec<f64> = o
        .stdout
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with('t'))
        .map(|l| l.split(',').nth(7).unwrap().parse().unwrap())
        .collect();
    assert_eq!(cs[0], 3000.0);
    for w in cs.windows(2) {
        assert!(
            w[0] == w[1] || ((w[1] - w[0]).abs() - 100.0).abs() < 1e-9,
            "{w:?}"
        );
    }
    let o = run(&[
        "simulate",
        "--model",
        "linear",
        "--period",
        "5",
        "--c-pto",
        "3000",
        "--pto-law",
        "mppt",
        "--mppt-window",
        "10",
        "--mppt-step",
        "100",
        "--duration",
        "600",
        "--json",
    ]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let v: Value = serde_json::from_str(o.stdout.trim()).unwrap();
    let last = v["c_pto"][1].as_f64().unwrap();
    assert_eq!(v["c_pto"][0], 3000.0);
    assert!((last - c_star).abs() <= 300.0, "{last} vs {c_star}");
    assert_eq!(v["pto_metrics"]["law"], "mppt");
}

/// The CSV of a switching law: latched rows hold ε with ε̇ = 0 exactly; declutched rows
/// absorb nothing (power_w = 0) while the gyro moves.
#[test]
fn latched_and_declutched_rows() {
    let csv = |law: &[&str]| {
        let mut all = vec![
            "simulate",
            "--duration",
            "30",
            "--period",
            "5",
            "--c-pto",
            "20000",
            "--dt-out",
            "0.01",
            "--out",
            "-",
            "--quiet",
        ];
        all.extend_from_slice(law);
        let o = run(&all);
        assert_eq!(o.code, 0, "{law:?}: {}", o.stderr);
        let rows: Vec<Vec<f64>> = o
            .stdout
            .lines()
            .filter(|l| !l.starts_with('#') && !l.starts_with('t'))
            .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
            .collect();
        assert_eq!(rows.len(), 3001);
        rows
    };
    // Columns t,eps,eps_dot,power_w,...
    let latched = csv(&["--pto-law", "latching", "--latch-hold", "0.5"]);
    let held = latched.iter().filter(|r| r[2] == 0.0).count();
    // About 12 holds of 0.5 s at 100 rows/s.
    assert!(held > 400, "{held}");
    let declutched = csv(&["--pto-law", "declutching", "--declutch-time", "0.5"]);
    let idle = declutched
        .iter()
        .filter(|r| r[3] == 0.0 && r[2] != 0.0)
        .count();
    assert!(idle > 400, "{idle}");
    let damper = csv(&[]);
    assert_eq!(
        damper.iter().filter(|r| r[3] == 0.0 && r[2] != 0.0).count(),
        0
    );
}

#[test]
fn the_damper_by_default_and_the_spec_law_when_no_flag() {
    let plain = json(&["--c-pto", "4000"]);
    assert_eq!(plain["pto_metrics"]["law"], "damper");
    let dir = tempfile::tempdir().unwrap();
    let spec = dir.path().join("reactive.toml");
    let text = fs::read_to_string(workspace_file("model-spec/specs/horizontal-flywheel.toml"))
        .unwrap()
        .replacen(
            "[pto]\n",
            "[pto]\nlaw = \"spring-damper\"\nstiffness = 3e4\n",
            1,
        );
    fs::write(&spec, text).unwrap();
    let from_spec = json(&["--spec", s(&spec), "--c-pto", "4000"]);
    let flags = json(&[
        "--c-pto",
        "4000",
        "--pto-law",
        "spring-damper",
        "--k-pto",
        "3e4",
    ]);
    assert_eq!(from_spec["pto_metrics"]["law"], "spring-damper");
    assert_eq!(from_spec["mean_power_w"], flags["mean_power_w"]);
    assert_ne!(from_spec["mean_power_w"], plain["mean_power_w"]);
    // The flags override the spec's law.
    let over = json(&["--spec", s(&spec), "--c-pto", "4000", "--pto-law", "damper"]);
    assert_eq!(over["mean_power_w"], plain["mean_power_w"]);
    // A switching law from the spec: `latch_hold` as `--latch-hold`.
    let latched = dir.path().join("latched.toml");
    let text = fs::read_to_string(workspace_file("model-spec/specs/horizontal-flywheel.toml"))
        .unwrap()
        .replacen(
            "[pto]\n",
            "[pto]\nlaw = \"latching\"\nlatch_hold = 0.4\n",
            1,
        );
    fs::write(&latched, text).unwrap();
    let from_spec = json(&["--spec", s(&latched), "--c-pto", "20000"]);
    let flags = json(&[
        "--c-pto",
        "20000",
        "--pto-law",
        "latching",
        "--latch-hold",
        "0.4",
    ]);
    assert_eq!(from_spec["pto_metrics"]["law"], "latching");
    assert!(from_spec["pto_metrics"]["switches"].as_u64().unwrap() > 0);
    assert_eq!(from_spec["mean_power_w"], flags["mean_power_w"]);
}

#[test]
fn bad_law_flags_exit_2_naming_the_flag() {
    let cases: &[(&[&str], &str, &str)] = &[
        (&["--k-pto", "3"], "--k-pto", "no --pto-law"),
        (
            &["--pto-law", "damper", "--k-pto", "3"],
            "--k-pto",
            "--pto-law damper",
        ),
        (&["--pto-law", "spring-damper"], "--k-pto", "none"),
        (
            &["--pto-law", "spring-damper", "--k-pto", "nan"],
            "--k-pto",
            "nan",
        ),
        (
            &["--pto-law", "saturated", "--max-torque", "0"],
            "--max-torque",
            "0",
        ),
        (
            &["--pto-law", "rated", "--max-power", "-5"],
            "--max-power",
            "-5",
        ),
        (
            &[
                "--pto-law",
                "coulomb",
                "--coulomb-torque",
                "1",
                "--coulomb-rate",
                "0",
            ],
            "--coulomb-rate",
            "0",
        ),
        (
            &[
                "--pto-law",
                "rated",
                "--max-torque",
                "1",
                "--max-power",
                "1",
            ],
            "--max-torque",
            "--pto-law rated",
        ),
    ];
    for (args, flag, value) in cases {
        let mut all = vec!["simulate", "--duration", "1"];
        all.extend_from_slice(args);
        assert_usage_error(&run(&all), args, flag, value);
    }
    let o = run(&[
        "simulate",
        "--spec",
        s(&workspace_file("model-spec/specs/twin-gyro.toml")),
        "--pto-law",
        "latching",
        "--latch-hold",
        "0.3",
    ]);
    assert_eq!(o.code, 2, "{}", o.stderr);
    assert!(
        o.stderr
            .contains("--pto-law: expected a law the joints of a spec of several coordinates take")
            && o.stderr.contains("found law latching"),
        "{}",
        o.stderr
    );
}

/// A tree's joints report their metrics, under the damper and a torque law (`--pto-law`
/// for every joint): each joint's mean power as its meter measured it (another
/// quadrature), the saturated law's torque at its limit and never past it.
#[test]
fn a_tree_run_reports_each_joints_metrics() {
    let spec = workspace_file("model-spec/specs/twin-gyro.toml");
    for (law, name) in [
        (&[][..], "damper"),
        (
            &["--pto-law", "saturated", "--max-torque", "800"][..],
            "saturated",
        ),
    ] {
        let mut args = vec![
            "simulate",
            "--spec",
            s(&spec),
            "--duration",
            "20",
            "--period",
            "5",
            "--c-pto",
            "4000",
            "--json",
        ];
        args.extend_from_slice(law);
        let o = run(&args);
        assert_eq!(o.code, 0, "{}", o.stderr);
        let v: Value = serde_json::from_str(o.stdout.trim()).unwrap();
        let mut with_pto = 0;
        for c in v["coordinates"].as_array().unwrap() {
            let Some(pto) = c["pto"].as_object() else {
                continue;
            };
            with_pto += 1;
            let m = &pto["metrics"];
            let (metric, meter) = (
                m["mean_power_w"].as_f64().unwrap(),
                pto["mean_power_w"].as_f64().unwrap(),
            );
            assert!((metric / meter - 1.0).abs() < 1e-6, "{c}");
            assert_eq!(m["law"], name);
            if name == "saturated" {
                let peak = m["peak_torque_nm"].as_f64().unwrap();
                assert!(peak <= 800.0 && peak > 799.0, "{m}");
            }
        }
        assert_eq!(with_pto, 2);
        assert_eq!(v["pto_metrics"]["law"], name);
    }
}

/// MPPT's shrinking step through the flags and the spec (docs/pto.md §1.4): the spec's
/// `mppt_shrink` is the flag's `--mppt-shrink`, the summary's last c_PTO moves off the
/// fixed-step run's, and a factor outside (0, 1] is refused in either, naming it.
#[test]
fn mppt_shrink_from_the_flags_and_the_spec() {
    let json = |args: &[&str]| -> Value {
        let o = run(&[
            &["simulate", "--period", "5", "--duration", "200", "--json"][..],
            args,
        ]
        .concat());
        assert_eq!(o.code, 0, "{args:?}: {}", o.stderr);
        serde_json::from_str(o.stdout.trim()).unwrap()
    };
    let law = [
        "--c-pto",
        "3000",
        "--pto-law",
        "mppt",
        "--mppt-window",
        "10",
        "--mppt-step",
        "400",
    ];
    let fixed = json(&law);
    let flags = json(&[&law[..], &["--mppt-shrink", "0.5"]].concat());
    assert_ne!(fixed["c_pto"], flags["c_pto"], "{fixed} {flags}");
    let dir = tempfile::tempdir().unwrap();
    let spec = dir.path().join("mppt.toml");
    let base =
        fs::read_to_string(workspace_file("model-spec/specs/horizontal-flywheel.toml")).unwrap();
    let with = |shrink: &str| {
        base.replacen(
            "[pto]\n",
            &format!(
                "[pto]\nlaw = \"mppt\"\nmppt_window = 10\nmppt_step = 400\nmppt_shrink = {shrink}\n"
            ),
            1,
        )
    };
    fs::write(&spec, with("0.5")).unwrap();
    let from_spec = json(&["--spec", s(&spec), "--c-pto", "3000"]);
    assert_eq!(from_spec["c_pto"], flags["c_pto"]);
    assert_eq!(from_spec["mean_power_w"], flags["mean_power_w"]);
    let o = run(&[&["simulate"][..], &law[..], &["--mppt-shrink", "1.5"]].concat());
    assert_usage_error(&o, &law, "--mppt-shrink", "1.5");
    fs::write(&spec, with("2")).unwrap();
    let o = run(&["simulate", "--spec", s(&spec)]);
    assert_eq!(o.code, 2, "{}", o.stderr);
    assert!(
        o.stderr.contains("mppt_shrink") && o.stderr.contains("at most 1"),
        "{}",
        o.stderr
    );
}
