//! End-to-end tests of `gyro-sim continuation`: the JSON fields of docs/cli.md §13, the
//! fold of the rotating orbit at T = 5 s, 8° (c_PTO = 5,890.05 N m s/rad, the issue's
//! estimate from Lyapunov exponents ≈ 5,890), the other parameters, the plot, the
//! independence of the thread count, bad values (exit 2 naming the flag) and a start that
//! is not periodic (exit 1).

use std::fs;

use serde_json::Value;

mod common;
use common::*;

/// The case: T = 5 s, 8° pitch, c_PTO from 5,000 to 7,000.
const FOLD: [&str; 7] = [
    "continuation",
    "--period",
    "5",
    "--from",
    "5000",
    "--to",
    "7000",
];

fn json(args: &[&str]) -> Value {
    let mut all = args.to_vec();
    all.push("--json");
    let o = run(&all);
    assert_eq!(o.code, 0, "{args:?}: {}", o.stderr);
    assert!(o.stderr.is_empty(), "{args:?}: stderr {}", o.stderr);
    serde_json::from_str(o.stdout.trim()).expect("JSON on stdout")
}

/// An orbit's fields: `param`, `c_pto`, `eps_dot_strobe` (K values), `multipliers`
/// ([re, im] pairs, by decreasing modulus), `stable` (all inside the unit circle),
/// `mean_power_w`.
fn check_orbit(p: &Value, k: usize) {
    assert!(p["param"].is_f64() && p["c_pto"].is_f64(), "{p}");
    assert_eq!(p["eps_dot_strobe"].as_array().unwrap().len(), k, "{p}");
    let mu: Vec<f64> = p["multipliers"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| {
            let m = m.as_array().unwrap();
            assert_eq!(m.len(), 2, "[re, im]");
            m[0].as_f64().unwrap().hypot(m[1].as_f64().unwrap())
        })
        .collect();
    assert_eq!(mu.len(), 2, "a state of 2: {p}");
    assert!(mu[0] >= mu[1], "by decreasing modulus: {p}");
    assert_eq!(p["stable"], mu[0] < 1.0, "{p}");
    assert!(p["mean_power_w"].as_f64().unwrap() >= 0.0);
}

fn check_branches(v: &Value) {
    let branches = v["branches"].as_array().expect("branches");
    assert!(!branches.is_empty());
    for b in branches {
        let k = b["forcing_periods"].as_u64().unwrap() as usize;
        assert!(b["winding"].is_i64(), "{b}");
        let end = b["end"].as_str().unwrap();
        assert!(
            [
                "reached",
                "out-of-bounds",
                "step-too-small",
                "max-points",
                "period-doubling"
            ]
            .contains(&end),
            "{end}"
        );
        let points = b["points"].as_array().unwrap();
        for p in points {
            check_orbit(p, k);
        }
        for x in b["bifurcations"].as_array().unwrap() {
            let kind = x["kind"].as_str().unwrap();
            assert!(
                ["fold", "period-doubling", "neimark-sacker", "branch-point"].contains(&kind),
                "{kind}"
            );
            check_orbit(x, k);
            assert!((x["after_point"].as_u64().unwrap() as usize) < points.len());
        }
    }
}

/// The rotating orbit at T = 5 s folds at 5,890.05 N m s/rad, a multiplier at +1 to
/// 1e-6; below it the orbits are stable, past it (turned back) unstable.
#[test]
fn the_rotating_orbit_at_five_seconds_folds_at_5890() {
    let v = json(&FOLD);
    assert_eq!(v["parameter"], "c-pto");
    assert_eq!(
        (v["from"].as_f64(), v["to"].as_f64()),
        (Some(5000.0), Some(7000.0))
    );
    assert_eq!(v["from_state"], serde_json::json!([0.0, 0.0]));
    assert_eq!(v["period_s"], 5.0);
    assert!(v["provenance"].is_object());
    check_branches(&v);
    let b = &v["branches"][0];
    assert_eq!(b["forcing_periods"], 1);
    assert_ne!(b["winding"], 0, "a rotation");
    let folds: Vec<&Value> = b["bifurcations"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|x| x["kind"] == "fold")
        .collect();
    assert_eq!(folds.len(), 1, "{b}");
    let c = folds[0]["c_pto"].as_f64().unwrap();
    assert!((c - 5890.05).abs() < 0.05, "{c}");
    let mu = folds[0]["multipliers"][0][0].as_f64().unwrap();
    assert!((mu - 1.0).abs() < 1e-6, "{mu}");
    let points = b["points"].as_array().unwrap();
    assert_eq!(points[0]["stable"], true);
    assert_eq!(points.last().unwrap()["stable"], false);
}

#[test]
fn period_and_pitch_amplitude_are_parameters_too() {
    let v = json(&[
        "continuation",
        "--param",
        "period",
        "--c-pto",
        "4000",
        "--from",
        "5",
        "--to",
        "5.5",
    ]);
    assert_eq!(v["parameter"], "period");
    check_branches(&v);
    let points = v["branches"][0]["points"].as_array().unwrap();
    assert_eq!(points.last().unwrap()["param"], 5.5);
    assert!(points.iter().all(|p| p["c_pto"] == 4000.0));
    let v = json(&[
        "continuation",
        "--param",
        "pitch-deg",
        "--period",
        "5",
        "--c-pto",
        "4000",
        "--from",
        "8",
        "--to",
        "9",
    ]);
    assert_eq!(v["parameter"], "pitch-deg");
    check_branches(&v);
}

#[test]
fn text_plot_and_thread_count() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("c.png");
    let mut args = FOLD.to_vec();
    args.extend(["--plot", s(&png), "--sweep-steps", "5"]);
    let o = run(&args);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let lines: Vec<&str> = o.stdout.lines().collect();
    assert!(
        lines[0].starts_with("gyro-sim continuation: full model"),
        "{}",
        lines[0]
    );
    assert!(lines[1].starts_with("branch 1: period 1"), "{}", lines[1]);
    assert!(
        lines[2].trim_start().starts_with("fold at c-pto = 5890.0"),
        "{}",
        lines[2]
    );
    assert!(o.stderr.contains("wrote plot"), "{}", o.stderr);
    assert_eq!(&fs::read(&png).unwrap()[..8], b"\x89PNG\r\n\x1a\n");
    let mut a = FOLD.to_vec();
    a.push("--json");
    let one = run_env(&a, Some("1"));
    let two = run_env(&a, Some("2"));
    assert_eq!((one.code, two.code), (0, 0));
    assert!(one.stdout == two.stdout, "outputs differ");
}

/// From rest at T = 5 s, c_PTO = 0 the response is chaotic: no orbit to start from; the
/// message says what to give.
#[test]
fn a_start_that_is_not_periodic_is_a_failed_run() {
    let o = run(&[
        "continuation",
        "--period",
        "5",
        "--from",
        "0",
        "--to",
        "100",
    ]);
    assert_eq!(o.code, 1, "{}", o.stderr);
    assert!(
        o.stderr.starts_with("error: continuation: "),
        "{}",
        o.stderr
    );
    assert!(o.stderr.contains("--subharmonic"), "{}", o.stderr);
    assert!(
        !o.stderr.contains("continuation: continuation"),
        "{}",
        o.stderr
    );
}

#[test]
fn bad_values_exit_2_naming_the_flag() {
    let twin = workspace_file("model-spec/specs/twin-gyro.toml");
    let range = ["--from", "5000", "--to", "6000"];
    let cases: &[(&[&str], &str, &str)] = &[
        (&["--param", "damping"], "--param", "damping"),
        (&["--from", "-1", "--to", "10"], "--from", "-1"),
        (&["--from", "10", "--to", "10"], "--to", "10"),
        (
            &["--param", "period", "--from", "5", "--to", "0.001"],
            "--to",
            "0.001",
        ),
        (
            &["--param", "pitch-deg", "--from", "0", "--to", "8"],
            "--from",
            "0",
        ),
        (
            &[
                "--param", "period", "--period", "5", "--from", "5", "--to", "6",
            ],
            "--period",
            "--param period",
        ),
        (&["--c-pto", "100"], "--c-pto", "--param c-pto"),
        (&["--from-state", "1"], "--from-state", "1"),
        (&["--from-state", "nan,1"], "--from-state", "nan,1"),
        (
            &["--from-state", "1,2", "--from-largest-basin"],
            "--from-state",
            "",
        ),
        (&["--subharmonic", "0"], "--subharmonic", "0"),
        (&["--max-branches", "0"], "--max-branches", "0"),
        (&["--sweep-steps", "1"], "--sweep-steps", "1"),
        (&["--transient-periods", "-1"], "--transient-periods", "-1"),
        (&["--model", "linear"], "--model", "linear"),
        (&["--plot", "c.jpg"], "--plot", "c.jpg"),
        (&["--spec", s(&twin)], "--spec", "twin-gyro.toml"),
    ];
    for (extra, flag, value) in cases {
        let mut a = vec!["continuation"];
        // The cases that set --from or --to themselves take no default range.
        if !extra.contains(&"--from") {
            a.extend(range);
        }
        a.extend_from_slice(extra);
        assert_usage_error(&run(&a), &a, flag, value);
    }
    let a = ["continuation", "--to", "10"];
    assert_usage_error(&run(&a), &a, "--from", "");
}

/// `sweep-pto`'s optimum at T = 5 s (5,750 of 5,000…6,000 in steps of 250) and the ramp's
/// report the fold of their rotating orbit, 5,890.05 N m s/rad, and their margins to it.
#[test]
fn sweep_pto_optima_report_their_margin_to_the_fold() {
    let v = json(&[
        "sweep-pto",
        "--period",
        "5",
        "--c-range",
        "5000:6000",
        "--steps",
        "5",
        "--ramp",
        "--ramp-periods",
        "300",
        "--transient-periods",
        "60",
        "--window-periods",
        "24",
        "--lyapunov-periods",
        "0",
    ]);
    for o in [&v["optimum"], &v["ramp"]["optimum"]] {
        let c = o["c_pto"].as_f64().unwrap();
        let n = &o["nearest_bifurcation"];
        assert_eq!(n["kind"], "fold", "{o}");
        let fold = n["c_pto"].as_f64().unwrap();
        assert!((fold - 5890.05).abs() < 0.05, "{o}");
        assert_eq!(
            n["margin"].as_f64().unwrap(),
            n["param"].as_f64().unwrap() - c
        );
        assert!((n["margin_relative"].as_f64().unwrap() - (fold - c) / c).abs() < 1e-12);
        assert_eq!(o["bifurcation_above"], *n);
        assert!(o["bifurcation_below"].is_null(), "none in 5,000…c: {o}");
        assert!(o.get("bifurcation_note").is_none());
    }
    assert_eq!(v["optimum"]["c_pto"], 5750.0);
    // The handwritten model has no Jacobian: no search, and the note says why.
    let v = json(&[
        "sweep-pto",
        "--model",
        "handwritten",
        "--period",
        "5",
        "--c-range",
        "5000:6000",
        "--steps",
        "2",
        "--transient-periods",
        "20",
        "--window-periods",
        "8",
        "--lyapunov-periods",
        "0",
    ]);
    assert!(v["optimum"]["nearest_bifurcation"].is_null());
    let note = v["optimum"]["bifurcation_note"].as_str().unwrap();
    assert!(note.contains("full model"), "{note}");
}

/// `--from-largest-basin` starts from the periodic attractor with the largest basin at
/// `--from`: at 0.3 Hz, c_PTO = 0, a period-4 orbit, which exists only below c_PTO ≈ 2.17,
/// where it was born by a period doubling (its branch ends there).
#[test]
fn the_largest_basin_at_0_3_hz_is_born_at_a_period_doubling() {
    let v = json(&[
        "continuation",
        "--period",
        "3.3333333333333335",
        "--from-largest-basin",
        "--from",
        "0",
        "--to",
        "300",
    ]);
    check_branches(&v);
    let b = &v["branches"][0];
    assert_eq!(b["forcing_periods"], 4, "{b}");
    assert_eq!(b["end"], "period-doubling");
    let pd = &b["bifurcations"][0];
    assert_eq!(pd["kind"], "period-doubling");
    let c = pd["c_pto"].as_f64().unwrap();
    assert!((2.1..2.2).contains(&c), "{c}");
    assert_ne!(v["from_state"], serde_json::json!([0.0, 0.0]));
}
