//! `gyro-sim optimize` on a hull with BEM data (`iswec-like`): the optimum against a fine
//! grid of `simulate` runs, a scatter diagram against its single sea states, the `seeds`
//! records against single runs, and the usage errors.

use std::fs;

use serde_json::Value;

mod common;
use common::*;

const SPEC: &str = "model-spec/specs/iswec-like.toml";

fn spec() -> String {
    workspace_file(SPEC).display().to_string()
}

fn json(args: &[&str]) -> Value {
    let spec = spec();
    let mut all = vec!["optimize", "--spec", &spec];
    all.extend_from_slice(args);
    all.push("--json");
    let o = run(&all);
    assert_eq!(o.code, 0, "{args:?}: {}", o.stderr);
    serde_json::from_str(o.stdout.trim()).unwrap()
}

/// The total PTO energy of a `simulate` run of `duration` s from rest, J.
fn pto_energy(waves: &[&str], c: f64, duration: f64) -> f64 {
    let spec = spec();
    let (c, d) = (c.to_string(), duration.to_string());
    let mut args = vec!["simulate", "--spec", &spec, "--c-pto", &c, "--duration", &d];
    args.extend_from_slice(waves);
    args.extend(["--json", "-q"]);
    let o = run(&args);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let v: Value = serde_json::from_str(o.stdout.trim()).unwrap();
    v["energy"]["pto_j"].as_f64().unwrap()
}

#[test]
fn the_hull_optimum_is_the_best_of_a_fine_simulate_grid() {
    // Regular waves of 0.1 m at T = 5 s: small enough that the two units oscillate
    // smoothly (at 0.4 m and more the window's power jumps with c_PTO), with a single
    // maximum near c = 16,000. The optimiser's objective is the mean power over periods
    // 30–42 from rest; the grid's the same window from `simulate`'s energy balance:
    // (E_PTO(210 s) − E_PTO(150 s)) / 60 s, an independent path through the command.
    let waves = [
        "--waves",
        "regular",
        "--wave-height",
        "0.1",
        "--period",
        "5",
    ];
    let mut args = waves.to_vec();
    args.extend([
        "--vary",
        "c_pto:2000:60000",
        "--transient-periods",
        "30",
        "--window-periods",
        "12",
    ]);
    let v = json(&args);
    let c = v["optimum"][0].as_f64().unwrap();
    let p = v["mean_power_w"].as_f64().unwrap();
    assert_eq!(v["platform"], "hull");
    assert_eq!(v["units"], serde_json::json!(["gimbal_a", "gimbal_b"]));
    let grid: Vec<f64> = (0..17).map(|i| 12_000.0 + 500.0 * f64::from(i)).collect();
    let powers: Vec<f64> = std::thread::scope(|s| {
        let runs: Vec<_> = grid
            .iter()
            .map(|&g| {
                s.spawn(move || {
                    (pto_energy(&waves, g, 210.0) - pto_energy(&waves, g, 150.0)) / 60.0
                })
            })
            .collect();
        runs.into_iter().map(|r| r.join().unwrap()).collect()
    });
    let k = (0..powers.len())
        .max_by(|&a, &b| powers[a].total_cmp(&powers[b]))
        .unwrap();
    assert!(
        k > 0 && k + 1 < grid.len(),
        "the grid's best at its edge: {powers:?}"
    );
    // The parabola through the grid's best three points.
    let (p0, p1, p2) = (powers[k - 1], powers[k], powers[k + 1]);
    let c_grid = grid[k] + 250.0 * (p0 - p2) / (p0 - 2.0 * p1 + p2);
    eprintln!(
        "optimum c = {c:.1}, {p:.4} W after {} evaluations; grid best {:.4} W at {}, parabola {c_grid:.1}",
        v["evaluations"], powers[k], grid[k]
    );
    assert!((c / c_grid - 1.0).abs() < 0.01, "{c} vs {c_grid}");
    assert!(
        p >= powers[k] * (1.0 - 1e-6),
        "{p} vs the grid's {}",
        powers[k]
    );
    // ± 5 % lowers the power on a smooth maximum.
    for change in v["robustness"][0]["change"].as_array().unwrap() {
        assert!(change.as_f64().unwrap() < 0.0, "{v}");
    }
}

/// Reactive control of the hull's units (issue 16: "with a spring, the resonance-tuned
/// pair"): in regular waves of 0.1 m at T = 5 s, varying k_PTO with c_PTO finds a pair
/// inside its bounds that takes more than the best damper alone (measured: 374 W at
/// c = 5,772, k = 18,489 against 199 W at c = 16,009), and its optimum is a stationary
/// point: ± 5 % of either variable lowers the power.
#[test]
fn reactive_control_beats_the_best_damper_on_a_hull() {
    let base = [
        "--waves",
        "regular",
        "--wave-height",
        "0.1",
        "--period",
        "5",
        "--transient-periods",
        "20",
        "--window-periods",
        "8",
        "--vary",
        "c_pto:2000:60000",
    ];
    let damper = json(&base);
    let mut args = base.to_vec();
    args.extend(["--vary", "k_pto:-50000:50000"]);
    let reactive = json(&args);
    assert_eq!(damper["law"], "damper");
    assert_eq!(reactive["law"], "spring-damper");
    let (pd, pr) = (
        damper["mean_power_w"].as_f64().unwrap(),
        reactive["mean_power_w"].as_f64().unwrap(),
    );
    let k = reactive["optimum"][1].as_f64().unwrap();
    assert!(pr > 1.2 * pd, "reactive {pr} W against the damper's {pd} W");
    assert!(k.abs() > 1000.0 && k.abs() < 49_000.0, "k = {k}");
    for r in reactive["robustness"].as_array().unwrap() {
        for change in r["change"].as_array().unwrap() {
            assert!(change.as_f64().unwrap() < 0.0, "{r}");
        }
    }
}

/// Short JONSWAP windows: 20 components, 5 + 5 peak periods.
const SHORT: &[&str] = &[
    "--components",
    "20",
    "--transient-periods",
    "5",
    "--window-periods",
    "5",
    "--vary",
    "c_pto:1000:20000:5000",
    "--max-iters",
    "1",
];

fn first_evaluation(args: &[&str]) -> Value {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("e.jsonl");
    let spec = spec();
    let mut all = vec!["optimize", "--spec", &spec, "-q"];
    all.extend_from_slice(args);
    all.extend_from_slice(SHORT);
    all.extend(["--evaluations", s(&file)]);
    let o = run(&all);
    assert_eq!(o.code, 0, "{args:?}: {}", o.stderr);
    let text = fs::read_to_string(&file).unwrap();
    serde_json::from_str(text.lines().next().unwrap()).unwrap()
}

#[test]
fn a_scatter_diagram_is_the_weighted_sum_of_its_sea_states() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("scatter.csv");
    fs::write(
        &csv,
        "# two sea states\nprobability,hs,tp\n0.25,1,6\n0.5, 2, 8\n",
    )
    .unwrap();
    let json_file = dir.path().join("scatter.json");
    fs::write(
        &json_file,
        r#"[{"hs": 1, "tp": 6, "probability": 0.25}, {"hs": 2, "tp": 8, "probability": 0.5}]"#,
    )
    .unwrap();
    let sea = first_evaluation(&["--sea", s(&csv), "--heading", "20"]);
    assert_eq!(sea["x"][0], 5000.0);
    let cases: Vec<f64> = sea["cases"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c.as_f64().unwrap())
        .collect();
    // Each sea state is the single sea of its H_s and T_p, to the bit.
    for (case, (hs, tp)) in cases.iter().zip([("1", "6"), ("2", "8")]) {
        let one = first_evaluation(&[
            "--waves",
            "jonswap",
            "--hs",
            hs,
            "--tp",
            tp,
            "--heading",
            "20",
        ]);
        assert_eq!(one["mean_power_w"].as_f64().unwrap(), *case, "H_s {hs}");
        assert!(one.get("cases").is_none());
    }
    let weighted = (0.25 * cases[0] + 0.5 * cases[1]) / 0.75;
    let p = sea["mean_power_w"].as_f64().unwrap();
    assert!((p / weighted - 1.0).abs() < 1e-14, "{p} vs {weighted}");
    assert!(cases[0] > 0.0 && cases[1] > cases[0], "{cases:?}");
    // A diagram of one state is that state's sea, its power listed.
    let single = dir.path().join("single.csv");
    fs::write(&single, "hs,tp,probability\n1,6,3\n").unwrap();
    let one = first_evaluation(&["--sea", s(&single), "--heading", "20"]);
    assert_eq!(one["cases"][0].as_f64().unwrap(), cases[0]);
    let p1 = one["mean_power_w"].as_f64().unwrap();
    assert!((p1 / cases[0] - 1.0).abs() < 1e-15, "{p1} vs {}", cases[0]);
    // The case list gives the same, bit for bit.
    assert_eq!(
        first_evaluation(&["--sea", s(&json_file), "--heading", "20"]),
        sea
    );
    // The report lists each sea state's power at the optimum.
    let spec = spec();
    let mut all = vec!["optimize", "--spec", &spec, "--sea", s(&csv), "--json"];
    all.extend_from_slice(SHORT);
    let o = run(&all);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let v: Value = serde_json::from_str(o.stdout.trim()).unwrap();
    assert_eq!(v["sea"][1]["hs"], 2.0);
    assert_eq!(v["cases_mean_power_w"].as_array().unwrap().len(), 2);
}

#[test]
fn the_seeds_objective_is_the_records_mean_less_kappa_spreads() {
    let e = first_evaluation(&[
        "--waves",
        "jonswap",
        "--hs",
        "2",
        "--tp",
        "7",
        "--objective",
        "seeds",
        "--seeds",
        "3",
        "--first-seed",
        "4",
        "--kappa",
        "0.5",
    ]);
    let records: Vec<f64> = e["seeds"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c.as_f64().unwrap())
        .collect();
    for (record, seed) in records.iter().zip(["4", "5", "6"]) {
        let one = first_evaluation(&[
            "--waves", "jonswap", "--hs", "2", "--tp", "7", "--seed", seed,
        ]);
        assert_eq!(
            one["mean_power_w"].as_f64().unwrap(),
            *record,
            "seed {seed}"
        );
    }
    let mean = records.iter().sum::<f64>() / 3.0;
    let std = (records.iter().map(|p| (p - mean).powi(2)).sum::<f64>() / 2.0).sqrt();
    let p = e["mean_power_w"].as_f64().unwrap();
    assert!(
        (p - (mean - 0.5 * std)).abs() <= 1e-9 * mean,
        "{p} vs {mean} − ½ {std}"
    );
}

#[test]
fn bad_flag_combinations_on_a_hull_are_usage_errors() {
    let dir = tempfile::tempdir().unwrap();
    let spec = spec();
    let base = [
        "optimize",
        "--spec",
        spec.as_str(),
        "--vary",
        "c_pto:1000:20000",
    ];
    let bad_csv = dir.path().join("bad.csv");
    fs::write(&bad_csv, "hs,tp,probability\n1,6,0.5\n2, 40,0.5\n").unwrap();
    let bad_hs = dir.path().join("bad-hs.csv");
    fs::write(&bad_hs, "hs,tp,probability\n-1,6,0.5\n").unwrap();
    let prescribed = dir.path().join("prescribed.csv");
    fs::write(&prescribed, "amplitude_deg,period_s,probability\n8,5,1\n").unwrap();
    let bad_json = dir.path().join("bad.json");
    fs::write(&bad_json, r#"[{"hs": 1, "tp": 6, "probability": -1}]"#).unwrap();
    let csv = s(&bad_csv);
    let cases: Vec<(Vec<&str>, &str, &str)> = vec![
        (
            vec!["--pitch-deg", "8"],
            "--pitch-deg",
            "a hull with BEM data",
        ),
        (vec!["--vary", "spin_rate:100:200"], "--vary", "spin_rate"),
        (
            vec!["--objective", "margin", "--margin-delta", "10"],
            "--objective",
            "margin",
        ),
        (
            vec!["--objective", "basin-weighted"],
            "--objective",
            "basin-weighted",
        ),
        (
            vec!["--pto-law", "latching", "--latch-hold", "1"],
            "--pto-law",
            "the switching laws run on one coordinate",
        ),
        (
            vec![
                "--pto-law",
                "coulomb",
                "--coulomb-torque",
                "10",
                "--vary",
                "k_pto:0:10",
            ],
            "--vary k_pto",
            "found law coulomb",
        ),
        (vec!["--hs-deg", "3"], "--hs-deg", "--hs, in m"),
        (vec!["--c-pto", "100"], "--c-pto", "--vary c_pto"),
        (
            vec!["--waves", "jonswap", "--period", "6"],
            "--period",
            "--tp",
        ),
        (vec!["--waves", "regular", "--hs", "2"], "--hs", "jonswap"),
        (vec!["--objective", "seeds"], "--objective seeds", "regular"),
        (
            vec!["--waves", "jonswap", "--objective", "seeds", "--seed", "3"],
            "--seed",
            "--first-seed",
        ),
        (vec!["--seeds", "3"], "--seeds", "--objective seeds"),
        (vec!["--period", "100"], "--period", "BEM data"),
        (vec!["--model", "linear"], "--model", "linear"),
        // The periods' sum overflows no integer (it once panicked).
        (
            vec!["--transient-periods", "18446744073709551615"],
            "--transient-periods",
            "step budget",
        ),
        (vec!["--sea", csv, "--hs", "2"], "--hs", "--sea"),
        (
            vec!["--sea", csv, "--waves", "regular"],
            "--waves",
            "regular",
        ),
        (
            vec!["--sea", csv, "--objective", "seeds"],
            "--sea",
            "--objective seeds",
        ),
        // Located: line 3, column 4 (the tp of the second sea state).
        (vec!["--sea", csv], ":3:4", "40.0000 s"),
        (vec!["--sea", s(&bad_hs)], ":2:1", "-1"),
        (vec!["--sea", s(&bad_json)], "case 1 (probability)", "-1"),
        (
            vec!["--sea", s(&prescribed)],
            ":1:1",
            "the columns hs, tp, probability",
        ),
    ];
    for (extra, flag, value) in cases {
        let mut args = base.to_vec();
        args.extend_from_slice(&extra);
        let o = run(&args);
        assert_usage_error(&o, &args, flag, value);
    }
    // The hull's wave flags on a prescribed platform.
    for flag in [
        ["--waves", "jonswap"],
        ["--hs", "2"],
        ["--heading", "30"],
        ["--seed", "2"],
    ] {
        let mut args = vec!["optimize", "--vary", "c_pto:1000:20000"];
        args.extend(flag);
        let o = run(&args);
        assert_usage_error(&o, &args, flag[0], "a hull with BEM data");
    }
}
