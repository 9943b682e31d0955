//! End-to-end tests of `gyro-sim attractors` and `gyro-sim basins`: the JSON fields of
//! docs/cli.md §11–12, basin fractions that sum to 1, results independent of the thread
//! count, the CSV and its sidecar, the plot, and bad values (exit 2 naming the flag).
//!
//! The case is the paper's 0.3 Hz, 8°, c_PTO = 0, where four attractors coexist; the
//! settings are small (40 transient periods, 16 classified, no Lyapunov exponent) so that
//! the file runs in seconds in a debug build.

use std::fs;

use serde_json::Value;

mod common;
use common::*;

/// 0.3 Hz, with short steady states.
const CASE: [&str; 8] = [
    "--period",
    "3.3333333333333335",
    "--transient-periods",
    "40",
    "--window-periods",
    "16",
    "--lyapunov-periods",
    "0",
];

fn args<'a>(command: &'a str, extra: &[&'a str]) -> Vec<&'a str> {
    let mut v = vec![command];
    v.extend_from_slice(&CASE);
    v.extend_from_slice(extra);
    v
}

/// Runs with `--json`, expects success, one line of JSON on stdout and nothing on stderr.
fn json(args: &[&str]) -> Value {
    let mut all = args.to_vec();
    all.push("--json");
    let o = run(&all);
    assert_eq!(o.code, 0, "{args:?}: {}", o.stderr);
    assert!(o.stderr.is_empty(), "{args:?}: stderr {}", o.stderr);
    assert_eq!(o.stdout.trim().lines().count(), 1, "{args:?}: one line");
    serde_json::from_str(o.stdout.trim()).expect("JSON on stdout")
}

/// The fields of one attractor (docs/cli.md §11), with their JSON types; its fraction.
fn check_attractor(a: &Value) -> f64 {
    let class = a["classification"].as_str().expect("classification");
    match class {
        "periodic" => {
            let n = a["branches"].as_u64().expect("branches") as usize;
            assert_eq!(a["eps_dot_strobe"].as_array().unwrap().len(), n, "{a}");
            assert_eq!(a["chaotic"], false);
        }
        "chaotic" | "undetermined" => {
            assert!(a["branches"].is_null(), "{a}");
            assert_eq!(
                a["eps_dot_strobe"].as_array().unwrap().len(),
                2,
                "a range: {a}"
            );
        }
        other => panic!("classification {other}"),
    }
    assert!(a["rotation"].is_boolean(), "{a}");
    let dir = a["rotation_direction"].as_str().unwrap();
    assert!(["positive", "negative", "none"].contains(&dir), "{a}");
    assert_eq!(dir == "none", a["rotation"] == false, "{a}");
    assert!(a["mean_power_w"].as_f64().unwrap() >= 0.0);
    assert!(a["lyapunov_per_s"].is_null(), "--lyapunov-periods 0: {a}");
    let start = a["initial_state"].as_array().unwrap();
    assert_eq!(start.len(), 2);
    assert!(a["samples"].as_u64().unwrap() >= 1);
    if let Some(mu) = a["floquet_multipliers"].as_array() {
        assert_eq!(mu.len(), 2, "two multipliers of a 2-state orbit: {a}");
        for m in mu {
            let (re, im) = (m[0].as_f64().unwrap(), m[1].as_f64().unwrap());
            assert!(re.hypot(im) < 1.0, "a converged orbit is stable: {a}");
        }
    } else {
        assert!(a["floquet_multipliers"].is_null(), "{a}");
    }
    a["basin_fraction"].as_f64().expect("basin_fraction")
}

/// The attractors' fractions: each checked, in decreasing order, summing to 1 and to
/// the samples each counts.
fn check_attractors(v: &Value, total: u64) -> Vec<f64> {
    let list = v["attractors"].as_array().expect("attractors");
    assert!(!list.is_empty());
    let fractions: Vec<f64> = list.iter().map(check_attractor).collect();
    let sum: f64 = fractions.iter().sum();
    assert!((sum - 1.0).abs() < 1e-12, "fractions sum to {sum}");
    assert!(fractions.windows(2).all(|w| w[0] >= w[1]), "{fractions:?}");
    let counted: u64 = list.iter().map(|a| a["samples"].as_u64().unwrap()).sum();
    assert_eq!(counted, total);
    for a in list {
        let n = a["samples"].as_u64().unwrap() as f64;
        assert_eq!(a["basin_fraction"].as_f64().unwrap(), n / total as f64);
    }
    fractions
}

#[test]
fn attractors_json_has_the_contract_fields() {
    let v = json(&args("attractors", &["--samples", "12", "--seed", "3"]));
    assert_eq!(v["samples"], 12);
    assert_eq!(v["seed"], 3);
    assert_eq!(v["model"], "full");
    assert_eq!(v["c_pto"], 0.0);
    assert_eq!(v["amplitude_deg"], serde_json::json!([0.0, 8.0, 0.0]));
    let pi = std::f64::consts::PI;
    assert_eq!(v["eps0_range"], serde_json::json!([-pi, pi]));
    assert_eq!(v["eps_dot0_range"], serde_json::json!([-3.0, 3.0]));
    assert_eq!(
        (&v["transient_periods"], &v["window_periods"]),
        (&40.into(), &16.into())
    );
    assert!(v["provenance"].is_object());
    check_attractors(&v, 12);
    // The initial states lie in the ranges given.
    let v = json(&args(
        "attractors",
        &[
            "--samples",
            "6",
            "--eps0-range",
            "0:1",
            "--eps-dot0-range",
            "-0.5:0.5",
        ],
    ));
    for a in v["attractors"].as_array().unwrap() {
        let s = &a["initial_state"];
        let (e, d) = (s[0].as_f64().unwrap(), s[1].as_f64().unwrap());
        assert!((0.0..1.0).contains(&e) && (-0.5..0.5).contains(&d), "{s}");
    }
    check_attractors(&v, 6);
}

/// The paper's 0.3 Hz orbit, period 2 with ε̇_m 1.744 and −1.279 rad/s (the issue's
/// measurement at rtol 1e-11), is one of the attractors of a 16-sample census, its cycle
/// converged by shooting to 1e-3 and its multipliers inside the unit circle.
#[test]
fn the_papers_period_2_orbit_is_among_the_attractors_at_0_3_hz() {
    let v = json(&args("attractors", &["--samples", "16"]));
    check_attractors(&v, 16);
    let list = v["attractors"].as_array().unwrap();
    let paper = list.iter().find(|a| {
        let s = a["eps_dot_strobe"].as_array().unwrap();
        a["branches"] == 2
            && (s[0].as_f64().unwrap() - 1.744).abs() < 1e-3
            && (s[1].as_f64().unwrap() + 1.279).abs() < 1e-3
    });
    let paper = paper.unwrap_or_else(|| panic!("no period-2 orbit (1.744, −1.279): {v}"));
    assert!(paper["floquet_multipliers"].is_array(), "{paper}");
    assert!(list.len() >= 3, "several coexisting attractors: {v}");
}

#[test]
fn attractors_text_names_each_attractor() {
    let o = run(&args("attractors", &["--samples", "8"]));
    assert_eq!(o.code, 0, "{}", o.stderr);
    let lines: Vec<&str> = o.stdout.lines().collect();
    assert!(
        lines[0].starts_with("gyro-sim attractors: full model"),
        "{}",
        lines[0]
    );
    assert!(
        lines[0].contains("8 quasi-random starts (seed 0)"),
        "{}",
        lines[0]
    );
    assert!(lines[1].trim_start().starts_with("A1 "), "{}", lines[1]);
    assert!(
        lines[1].contains("% (") && lines[1].contains("of 8)"),
        "{}",
        lines[1]
    );
}

#[test]
fn basins_json_csv_and_plot() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("basins.csv");
    let png = dir.path().join("basins.png");
    let o = run(&args(
        "basins",
        &[
            "--nx",
            "4",
            "--ny",
            "3",
            "--out",
            s(&csv),
            "--plot",
            s(&png),
            "--json",
        ],
    ));
    assert_eq!(o.code, 0, "{}", o.stderr);
    let v: Value = serde_json::from_str(o.stdout.trim()).unwrap();
    assert_eq!((v["nx"].as_u64(), v["ny"].as_u64()), (Some(4), Some(3)));
    check_attractors(&v, 12);
    let labels: Vec<u64> = v["labels"]
        .as_array()
        .unwrap()
        .iter()
        .map(|l| l.as_u64().unwrap())
        .collect();
    assert_eq!(labels.len(), 12);
    let n = v["attractors"].as_array().unwrap().len() as u64;
    assert!(labels.iter().all(|&l| l < n));
    // The CSV: the header, a row per cell (cell centres, ε̇0-major), the labels.
    let text = fs::read_to_string(&csv).unwrap();
    let rows: Vec<&str> = text.lines().collect();
    assert_eq!(rows[0], "eps0,eps_dot0,attractor");
    assert_eq!(rows.len(), 13);
    let cell = |r: &str| -> (f64, f64, u64) {
        let f: Vec<&str> = r.split(',').collect();
        (
            f[0].parse().unwrap(),
            f[1].parse().unwrap(),
            f[2].parse().unwrap(),
        )
    };
    let pi = std::f64::consts::PI;
    let (e, d, l) = cell(rows[1]);
    assert!(
        (e - (-pi + 2.0 * pi / 8.0)).abs() < 1e-12 && (d - -2.0).abs() < 1e-12,
        "{}",
        rows[1]
    );
    assert_eq!(l, labels[0]);
    let (e, d, l) = cell(rows[6]);
    assert!(
        (e - (-pi + 2.0 * pi * 1.5 / 4.0)).abs() < 1e-12 && d.abs() < 1e-12,
        "{}",
        rows[6]
    );
    assert_eq!(l, labels[5]);
    // The sidecar holds the JSON printed.
    let side: Value =
        serde_json::from_str(&fs::read_to_string(dir.path().join("basins.csv.json")).unwrap())
            .unwrap();
    assert_eq!(side, v);
    let png = fs::read(&png).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    assert_eq!(
        entries(dir.path()),
        ["basins.csv", "basins.csv.json", "basins.png"]
    );
}

#[test]
fn attractors_plot_is_a_png() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("a.png");
    let o = run(&args("attractors", &["--samples", "6", "--plot", s(&png)]));
    assert_eq!(o.code, 0, "{}", o.stderr);
    assert!(o.stderr.contains("wrote plot"), "{}", o.stderr);
    assert_eq!(&fs::read(&png).unwrap()[..8], b"\x89PNG\r\n\x1a\n");
}

#[test]
fn censuses_do_not_depend_on_the_thread_count() {
    let cases = [
        args("attractors", &["--samples", "10", "--json"]),
        args("basins", &["--nx", "3", "--ny", "3", "--json"]),
    ];
    for a in &cases {
        let one = run_env(a, Some("1"));
        let two = run_env(a, Some("2"));
        assert_eq!((one.code, two.code), (0, 0), "{a:?}: {}", one.stderr);
        assert!(!one.stdout.is_empty());
        assert!(one.stdout == two.stdout, "{a:?}: outputs differ");
    }
}

#[test]
fn bad_values_exit_2_naming_the_flag() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("no/such/dir/b.csv");
    let cases: &[(&[&str], &str, &str)] = &[
        (&["attractors", "--samples", "0"], "--samples", "0"),
        (&["attractors", "--samples", "-2"], "--samples", "-2"),
        (&["attractors", "--seed", "-1"], "--seed", "-1"),
        (
            &["attractors", "--eps0-range", "3:1"],
            "--eps0-range",
            "3:1",
        ),
        (
            &["attractors", "--eps0-range", "1:1"],
            "--eps0-range",
            "1:1",
        ),
        (&["attractors", "--eps0-range", "x"], "--eps0-range", "x"),
        (
            &["attractors", "--eps-dot0-range", "0:inf"],
            "--eps-dot0-range",
            "0:inf",
        ),
        (&["attractors", "--c-pto", "-1"], "--c-pto", "-1"),
        (&["attractors", "--period", "0"], "--period", "0"),
        (&["attractors", "--plot", "a.jpg"], "--plot", "a.jpg"),
        (
            &[
                "attractors",
                "--samples",
                "1000000",
                "--transient-periods",
                "1000000",
            ],
            "--samples",
            "",
        ),
        (&["basins", "--nx", "0"], "--nx", "0"),
        (&["basins", "--ny", "x"], "--ny", "x"),
        (
            &["basins", "--nx", "2000", "--ny", "2000"],
            "--nx with --ny",
            "4000000",
        ),
        (&["basins", "--out", "-", "--json"], "--out -", "--json"),
        (&["basins", "--out", s(&missing)], "--out", "no/such/dir"),
        (
            &["basins", "--out", "b.csv", "--plot", "b.csv"],
            "--plot",
            "b.csv",
        ),
        (&["basins", "--coordinate", "gimbal"], "--coordinate", ""),
    ];
    for (a, flag, value) in cases {
        assert_usage_error(&run(a), a, flag, value);
    }
    assert!(entries(dir.path()).is_empty(), "nothing written");
}

/// A spec of several coordinates: the census runs over the chosen coordinate's initial
/// states (docs/cli.md §2.2) and says which one; no multipliers (no tree Jacobian here).
#[test]
fn a_census_of_one_coordinate_of_a_tree() {
    let spec = workspace_file("model-spec/specs/twin-gyro.toml");
    let v = json(&args(
        "attractors",
        &[
            "--spec",
            s(&spec),
            "--coordinate",
            "gimbal_b",
            "--samples",
            "3",
        ],
    ));
    assert_eq!(v["coordinate"], "gimbal_b");
    check_attractors(&v, 3);
    for a in v["attractors"].as_array().unwrap() {
        assert!(a["floquet_multipliers"].is_null(), "{a}");
    }
}
