//! `gyro-sim optimize`: the optimum of the linear model, the evaluations file, the bounds,
//! and the usage errors.

use std::f64::consts::TAU;
use std::fs;

use serde_json::Value;

mod common;
use common::*;

const LINEAR: &[&str] = &[
    "optimize",
    "--model",
    "linear",
    "--pitch-deg",
    "8",
    "--period",
    "5",
    "--transient-periods",
    "30",
    "--window-periods",
    "4",
];

fn optimize(extra: &[&str]) -> Value {
    let mut args = LINEAR.to_vec();
    args.extend_from_slice(extra);
    args.push("--json");
    let o = run(&args);
    assert_eq!(o.code, 0, "{extra:?}: {}", o.stderr);
    serde_json::from_str(o.stdout.trim()).unwrap()
}

#[test]
fn the_linear_models_optimal_damping_and_every_evaluation() {
    // Claim: the default spec's linear model under pitch is I ε̈ + (c_f + c) ε̇ = I_fx Ω θ̇
    // (docs/equations.md, Eq. (15) with roll and yaw 0), with I = I_ζ the moment of
    // inertia about the precession axis: its steady power is largest at
    // c* = √(c_f² + (ω I_ζ)²). Table 1: I_ζ = 1113.04 + 2525.21 + 0.625 + 120 · 1² kg m²,
    // c_f = 2000 N m s/rad.
    let i_zeta = 1113.04 + 2525.21 + 0.625 + 120.0;
    let c_star = 2000f64.hypot(TAU / 5.0 * i_zeta);
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("evals.jsonl");
    let v = optimize(&["--vary", "c_pto:500:20000", "--evaluations", s(&file)]);
    let c = v["optimum"][0].as_f64().unwrap();
    assert!((c / c_star - 1.0).abs() < 0.01, "{c} vs {c_star}");
    assert_eq!(v["variables"][0], "c_pto");
    assert_eq!(v["objective"], "mean-power");
    let lines: Vec<Value> = fs::read_to_string(&file)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len() as u64, v["evaluations"].as_u64().unwrap());
    let best = lines
        .iter()
        .filter_map(|e| e["mean_power_w"].as_f64())
        .fold(f64::NEG_INFINITY, f64::max);
    assert_eq!(best, v["mean_power_w"].as_f64().unwrap());
    for (i, e) in lines.iter().enumerate() {
        assert_eq!(e["index"], i as u64);
        let x = e["x"][0].as_f64().unwrap();
        assert!((500.0..=20000.0).contains(&x), "{e}");
    }
    // The robustness: ± 5 % of c lowers the power, both ways.
    for change in v["robustness"][0]["change"].as_array().unwrap() {
        assert!(change.as_f64().unwrap() < 0.0, "{v}");
    }
    assert_eq!(entries(dir.path()), vec!["evals.jsonl".to_owned()]);
}

#[test]
fn basin_weighted_on_the_linear_model_finds_the_optimal_damping() {
    // The linear model has one attractor, whose basin is the whole box: basin-weighted
    // is the mean power, with the same optimum c* = √(c_f² + (ω I_ζ)²).
    let i_zeta = 1113.04 + 2525.21 + 0.625 + 120.0;
    let c_star = 2000f64.hypot(TAU / 5.0 * i_zeta);
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("evals.jsonl");
    let v = optimize(&[
        "--vary",
        "c_pto:500:20000",
        "--objective",
        "basin-weighted",
        "--basin-samples",
        "4",
        "--tolerance",
        "1e-8",
        "--evaluations",
        s(&file),
    ]);
    let c = v["optimum"][0].as_f64().unwrap();
    assert!((c / c_star - 1.0).abs() < 0.01, "{c} vs {c_star}");
    assert_eq!(v["objective"], "basin-weighted");
    assert_eq!(v["basin_samples"], 4);
    for line in fs::read_to_string(&file).unwrap().lines() {
        let e: Value = serde_json::from_str(line).unwrap();
        assert_eq!(e["attractors"].as_array().unwrap().len(), 1, "{e}");
        assert_eq!(e["attractors"][0][0], 1.0);
    }
}

/// At 0.3 Hz (8°, the full model) the start's evaluation is Σ fraction × power of the
/// census `gyro-sim attractors` reports with the same settings, attractor for attractor.
#[test]
fn basin_weighted_at_0_3_hz_uses_the_census_fractions() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("evals.jsonl");
    let common = [
        "--period",
        "3.3333333333333335",
        "--pitch-deg",
        "8",
        "--transient-periods",
        "40",
        "--window-periods",
        "24",
    ];
    let mut args = vec!["optimize"];
    args.extend_from_slice(&common);
    args.extend_from_slice(&[
        "--vary",
        "c_pto:3000:5000:4000",
        "--objective",
        "basin-weighted",
        "--basin-samples",
        "12",
        "--max-iters",
        "1",
        "--evaluations",
        s(&file),
        "--json",
    ]);
    let o = run(&args);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let first: Value =
        serde_json::from_str(fs::read_to_string(&file).unwrap().lines().next().unwrap()).unwrap();
    assert_eq!(first["x"][0], 4000.0);
    let mut census = vec!["attractors"];
    census.extend_from_slice(&common);
    census.extend_from_slice(&[
        "--c-pto",
        "4000",
        "--samples",
        "12",
        "--lyapunov-periods",
        "0",
        "--json",
    ]);
    let c = run(&census);
    assert_eq!(c.code, 0, "{}", c.stderr);
    let c: Value = serde_json::from_str(c.stdout.trim()).unwrap();
    let attractors = c["attractors"].as_array().unwrap();
    let ours = first["attractors"].as_array().unwrap();
    assert_eq!(ours.len(), attractors.len());
    let mut weighted = 0.0;
    for (a, b) in attractors.iter().zip(ours) {
        assert_eq!(a["basin_fraction"], b[0]);
        assert_eq!(a["mean_power_w"], b[1]);
        weighted += a["basin_fraction"].as_f64().unwrap() * a["mean_power_w"].as_f64().unwrap();
    }
    let got = first["mean_power_w"].as_f64().unwrap();
    assert!((got / weighted - 1.0).abs() < 1e-15, "{got} vs {weighted}");
    eprintln!("0.3 Hz census at 4000: {ours:?}, weighted {got} W");
}

#[test]
fn the_optimum_stays_within_the_bounds() {
    // The linear model's wave torque grows with the spin rate Ω: the best Ω of [50, 150]
    // is the upper bound, and the search never leaves the bounds to find it.
    let v = optimize(&["--vary", "spin_rate:50:150", "--c-pto", "4000"]);
    let omega = v["optimum"][0].as_f64().unwrap();
    assert!(omega <= 150.0 && omega > 148.5, "{v}");
}

#[test]
fn bad_flags_exit_2_naming_them() {
    let cases: &[(&[&str], &str, &str)] = &[
        (&["--vary", "c_pto:10"], "--vary", "c_pto:10"),
        (&["--vary", "damping:0:10"], "--vary", "damping:0:10"),
        (&["--vary", "c_pto:10:5"], "--vary", "LO < HI"),
        (&["--vary", "c_pto:-1:5"], "--vary", "c_pto:-1:5"),
        (&["--vary", "c_pto:0:5:9"], "--vary", "START"),
        (
            &["--vary", "c_pto:0:5", "--vary", "c_pto:1:2"],
            "--vary",
            "c_pto twice",
        ),
        (
            &["--vary", "c_pto:0:5", "--tolerance", "0"],
            "--tolerance",
            "0",
        ),
        (
            &["--vary", "c_pto:0:5", "--max-iters", "0"],
            "--max-iters",
            "0",
        ),
        (
            &["--vary", "c_pto:0:5", "--k-pto", "3"],
            "--k-pto",
            "no --pto-law",
        ),
        (
            &["--vary", "c_pto:0:5", "--basin-samples", "8"],
            "--basin-samples",
            "--objective mean-power",
        ),
        (
            &[
                "--vary",
                "c_pto:0:5",
                "--objective",
                "basin-weighted",
                "--basin-samples",
                "0",
            ],
            "--basin-samples",
            "0",
        ),
        (
            &["--vary", "k_pto:0:5", "--objective", "basin-weighted"],
            "--vary",
            "k_pto",
        ),
        (
            &["--vary", "c_pto:0:5:2", "--scan", "4"],
            "--scan",
            "c_pto:0:5:2",
        ),
        (&["--vary", "c_pto:0:5", "--scan", "1001"], "--scan", "1001"),
    ];
    for (extra, flag, value) in cases {
        let mut args = LINEAR.to_vec();
        args.extend_from_slice(extra);
        assert_usage_error(&run(&args), extra, flag, value);
    }
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("no/such/dir/e.jsonl");
    let mut args = LINEAR.to_vec();
    args.extend_from_slice(&["--vary", "c_pto:0:5", "--evaluations", s(&missing)]);
    assert_usage_error(&run(&args), &args, "--evaluations", "no/such/dir");
    assert!(entries(dir.path()).is_empty());
}

/// The linear model's flags without a harmonic case (for `--sea`).
const LINEAR_SEA: &[&str] = &[
    "optimize",
    "--model",
    "linear",
    "--transient-periods",
    "30",
    "--window-periods",
    "4",
];

#[test]
fn a_scatter_diagram_finds_the_probability_weighted_optimum() {
    // Claim: under pitch θ_i cos ω_i t the linear model's steady power is
    // P_i(c) = ½ c (I_fx Ω θ_i ω_i)² / ((c_f + c)² + (ω_i I_ζ)²) (docs/pto.md §1.1); over a
    // sea it is Σ p_i P_i / Σ p_i, whose maximum we locate on the formula (golden section;
    // the constant I_fx Ω cancels). Cases: T = 5 s at 8° (p 0.7), T = 8 s at 5° (p 0.3).
    let i_zeta = 1113.04 + 2525.21 + 0.625 + 120.0;
    let cases = [(8.0f64, 5.0f64, 0.7), (5.0, 8.0, 0.3)];
    let weighted = |c: f64| -> f64 {
        cases
            .iter()
            .map(|&(deg, t, p)| {
                let (w, th) = (TAU / t, deg.to_radians());
                p * c * (th * w).powi(2) / ((2000.0 + c).powi(2) + (w * i_zeta).powi(2))
            })
            .sum()
    };
    let (mut a, mut b) = (500.0f64, 20000.0f64);
    let g = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..200 {
        let (x1, x2) = (b - g * (b - a), a + g * (b - a));
        if weighted(x1) < weighted(x2) {
            a = x1;
        } else {
            b = x2;
        }
    }
    let c_opt = 0.5 * (a + b);
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("sea.csv");
    fs::write(
        &csv,
        "# a two-state sea\nperiod_s,amplitude_deg,probability\n5,8,0.7\n8,5,0.3\n",
    )
    .unwrap();
    let mut args = LINEAR_SEA.to_vec();
    args.extend_from_slice(&["--sea", s(&csv), "--vary", "c_pto:500:20000", "--json"]);
    let o = run(&args);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let v: Value = serde_json::from_str(o.stdout.trim()).unwrap();
    let c = v["optimum"][0].as_f64().unwrap();
    eprintln!("sea optimum {c} vs the formula's {c_opt}");
    assert!((c / c_opt - 1.0).abs() < 0.01, "{c} vs {c_opt}");
    assert_eq!(v["sea"].as_array().unwrap().len(), 2);
    assert_eq!(v["sea"][1]["period_s"], 8.0);
    assert!(v.get("period_s").is_none(), "{v}");
    // The same sea as a case list gives the same result, bit for bit.
    let json = dir.path().join("sea.json");
    fs::write(
        &json,
        r#"[{"amplitude_deg": 8, "period_s": 5, "probability": 0.7},
            {"amplitude_deg": 5, "period_s": 8, "probability": 0.3}]"#,
    )
    .unwrap();
    let at = args.iter().position(|a| *a == s(&csv)).unwrap();
    args[at] = s(&json);
    let o = run(&args);
    let w: Value = serde_json::from_str(o.stdout.trim()).unwrap();
    assert_eq!(w["optimum"], v["optimum"]);
    assert_eq!(w["mean_power_w"], v["mean_power_w"]);
}

#[test]
fn a_bad_sea_exits_2_naming_the_file_line_and_column() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("sea.csv");
    fs::write(
        &csv,
        "amplitude_deg,period_s,probability\n8,5,0.5\n8,five,0.5\n",
    )
    .unwrap();
    let mut args = LINEAR_SEA.to_vec();
    args.extend_from_slice(&["--sea", s(&csv), "--vary", "c_pto:500:20000"]);
    let o = run(&args);
    assert_eq!(o.code, 2, "{}", o.stderr);
    assert!(
        o.stderr
            .contains("sea.csv:3:3: expected a number (period_s), found `five`"),
        "{}",
        o.stderr
    );
    fs::write(&csv, "amplitude_deg,period_s,probability\n8,5,0.5\n").unwrap();
    for (extra, flag) in [
        (&["--period", "5"][..], "--period"),
        (&["--objective", "basin-weighted"][..], "--sea"),
    ] {
        let mut a = args.clone();
        a.extend_from_slice(extra);
        let o = run(&a);
        assert_eq!(o.code, 2, "{extra:?}: {}", o.stderr);
        assert!(o.stderr.contains(flag), "{extra:?}: {}", o.stderr);
    }
}

#[test]
fn a_varied_parameter_of_the_law_is_not_asked_for_again() {
    // `--vary k_pto` with the spring–damper law needs no --k-pto: the variable sets it.
    let v = optimize(&[
        "--pto-law",
        "spring-damper",
        "--c-pto",
        "4000",
        "--vary",
        "k_pto:-5000:5000",
        "--max-iters",
        "5",
    ]);
    assert_eq!(v["law"], "spring-damper");
    // A hold time belongs to its law.
    let mut args = LINEAR.to_vec();
    args.extend_from_slice(&["--vary", "latch_hold:0.1:1"]);
    assert_usage_error(&run(&args), &args, "--vary", "latch_hold");
}

#[test]
fn the_seeds_objective_reports_every_records_power() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("evals.jsonl");
    let mut args = LINEAR_SEA.to_vec();
    args.extend_from_slice(&[
        "--objective",
        "seeds",
        "--hs-deg",
        "8",
        "--tp",
        "5",
        "--seeds",
        "3",
        "--kappa",
        "0.5",
        "--vary",
        "c_pto:500:20000",
        "--max-iters",
        "4",
        "--evaluations",
        s(&file),
        "--json",
    ]);
    let o = run(&args);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let v: Value = serde_json::from_str(o.stdout.trim()).unwrap();
    assert_eq!(v["objective"], "seeds");
    assert_eq!(v["spectrum"]["seeds"], 3);
    assert_eq!(v["spectrum"]["first_seed"], 1);
    assert!(v.get("period_s").is_none(), "{v}");
    for line in fs::read_to_string(&file).unwrap().lines() {
        let e: Value = serde_json::from_str(line).unwrap();
        let p: Vec<f64> = e["seeds"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        assert_eq!(p.len(), 3);
        let mean = p.iter().sum::<f64>() / 3.0;
        let std = (p.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / 2.0).sqrt();
        let objective = e["mean_power_w"].as_f64().unwrap();
        assert!((objective - (mean - 0.5 * std)).abs() < 1e-9 * mean, "{e}");
    }
    // Its flags only with it, and the harmonic flags not with it.
    let bad: &[(&[&str], &str, &str)] = &[
        (&["--hs-deg", "8"], "--hs-deg", "--objective mean-power"),
        (&["--objective", "seeds", "--tp", "5"], "--hs-deg", "none"),
        (
            &[
                "--objective",
                "seeds",
                "--hs-deg",
                "8",
                "--tp",
                "5",
                "--seeds",
                "1",
            ],
            "--seeds",
            "1",
        ),
        (
            &[
                "--objective",
                "seeds",
                "--hs-deg",
                "8",
                "--tp",
                "5",
                "--period",
                "5",
            ],
            "--period",
            "--objective seeds",
        ),
    ];
    for (extra, flag, value) in bad {
        let mut a = LINEAR_SEA.to_vec();
        a.extend_from_slice(&["--vary", "c_pto:500:20000"]);
        a.extend_from_slice(extra);
        assert_usage_error(&run(&a), extra, flag, value);
    }
}
