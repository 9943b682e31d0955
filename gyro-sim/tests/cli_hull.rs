//! End-to-end tests of a hull with BEM data (docs/cli.md §3.6, §11): `simulate` with
//! waves, its CSV's `eta`, the refusals, `gyro-sim hydro`, and the studies in regular
//! waves (`regime`, `sweep-pto`, `power-map` over wave heights).

mod common;

use std::fs;

use common::{Out, run, s, workspace_file};
use serde_json::Value;

/// Exit 2 with one `error:` line containing each of `words`.
fn usage(o: &Out, words: &[&str]) {
    assert_eq!(o.code, 2, "exit {}, stderr {}", o.code, o.stderr);
    assert!(o.stderr.starts_with("error: "), "{}", o.stderr);
    for w in words {
        assert!(o.stderr.contains(w), "no {w:?} in {}", o.stderr);
    }
}

fn iswec() -> String {
    s(&workspace_file("model-spec/specs/iswec-like.toml")).to_owned()
}

#[test]
fn regular_waves_give_eta_and_the_excitation_in_the_csv() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("hull.csv");
    let o = run(&[
        "simulate",
        "--spec",
        &iswec(),
        "--waves",
        "regular",
        "--wave-height",
        "0.5",
        "--period",
        "5",
        "--duration",
        "60",
        "--c-pto",
        "4750",
        "--out",
        s(&csv),
        "--json",
    ]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let v: Value = serde_json::from_str(o.stdout.trim()).unwrap();
    assert_eq!(v["excitation"]["waves"]["kind"], "regular");
    assert_eq!(v["coordinates"].as_array().unwrap().len(), 4);
    let text = fs::read_to_string(&csv).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let eta = header.iter().position(|h| *h == "eta").unwrap();
    assert!(
        header.contains(&"m_exc_pitch_nm") && header.contains(&"m_exc_roll_nm"),
        "{header:?}"
    );
    // η = a cos(ωt) at O': a = 0.25 m.
    let max = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(eta).unwrap().parse::<f64>().unwrap().abs())
        .fold(0.0, f64::max);
    assert!((max - 0.25).abs() < 1e-6, "{max}");
    // A following sea pitches the hull; its roll stays 0 by symmetry.
    let pitch = v["coordinates"][1]["q"].as_f64().unwrap();
    let roll = v["coordinates"][0]["q"].as_f64().unwrap();
    assert!(pitch.abs() > 1e-3 && roll.abs() < 1e-12, "{v}");
}

#[test]
fn jonswap_with_the_same_seed_is_the_same_run() {
    let args = |seed: &str| {
        run(&[
            "simulate",
            "--spec",
            &iswec(),
            "--waves",
            "jonswap",
            "--hs",
            "1.5",
            "--tp",
            "7",
            "--spreading",
            "8",
            "--heading",
            "30",
            "--seed",
            seed,
            "--duration",
            "40",
            "--json",
        ])
    };
    let (a, b, c) = (args("7"), args("7"), args("8"));
    assert_eq!(a.code, 0, "{}", a.stderr);
    let q = |o: &Out| {
        let v: Value = serde_json::from_str(o.stdout.trim()).unwrap();
        v["coordinates"][1]["q"].as_f64().unwrap()
    };
    assert_eq!(q(&a), q(&b));
    assert_ne!(q(&a), q(&c));
}

#[test]
fn wrong_flags_on_the_wrong_spec_kind_are_usage_errors() {
    let hull = iswec();
    let o = run(&["simulate", "--spec", &hull, "--pitch-deg", "5"]);
    usage(&o, &["--pitch-deg", "pitch is free"]);
    let o = run(&["simulate", "--spec", &hull, "--yaw-deg", "5"]);
    usage(&o, &["--yaw-deg", "yaw is held"]);
    let o = run(&["simulate", "--spec", &hull, "--wave-moment", "pitch=1e6"]);
    usage(&o, &["--wave-moment", "BEM data"]);
    let o = run(&["simulate", "--spec", &hull, "--chirp", "up"]);
    usage(&o, &["--chirp"]);
    let o = run(&[
        "simulate", "--spec", &hull, "--waves", "regular", "--hs", "2",
    ]);
    usage(&o, &["--hs", "jonswap only"]);
    let o = run(&[
        "simulate", "--spec", &hull, "--waves", "regular", "--period", "40",
    ]);
    usage(&o, &["--period", "within the BEM data"]);
    let o = run(&["simulate", "--waves", "jonswap"]);
    usage(&o, &["--waves", "BEM data", "prescribed"]);
    let twin = s(&workspace_file("model-spec/specs/hull-pitch.toml")).to_owned();
    let o = run(&["simulate", "--spec", &twin, "--heading", "30"]);
    usage(&o, &["--heading", "--wave-moment"]);
    let o = run(&["hydro", "--spec", &twin]);
    usage(&o, &["--spec", "BEM data"]);
}

#[test]
fn a_spec_disagreeing_with_its_files_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let text = fs::read_to_string(workspace_file("model-spec/specs/iswec-like.toml")).unwrap();
    let stem = workspace_file("hydro-data/iswec_box");
    let text = text
        .replace("\"../../hydro-data/iswec_box\"", &format!("{:?}", s(&stem)))
        .replace("22599174.375", "22624312.5");
    let path = dir.path().join("bad.toml");
    fs::write(&path, text).unwrap();
    let o = run(&["simulate", "--spec", s(&path), "--duration", "1"]);
    usage(
        &o,
        &[
            "platform.hull.stiffness[1]",
            "22599174.375",
            "found 22624312.5",
        ],
    );
    // A missing file is named.
    let text = fs::read_to_string(&path)
        .unwrap()
        .replace("iswec_box\"", "nothing\"");
    fs::write(&path, text).unwrap();
    let o = run(&["hydro", "--spec", s(&path)]);
    usage(&o, &["nothing.1", "nothing.3", "nothing.hst", "3 missing"]);
}

#[test]
fn hydro_reports_the_fit_periods_and_rao() {
    let o = run(&["hydro", "--spec", &iswec(), "--json"]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let v: Value = serde_json::from_str(o.stdout.trim()).unwrap();
    let rot = v["rotations"].as_array().unwrap();
    assert_eq!(rot.len(), 2);
    for r in rot {
        assert!(r["r2_damping"].as_f64().unwrap() >= 0.99, "{r}");
        assert!(r["r2_added_mass"].as_f64().unwrap() >= 0.99, "{r}");
        let t = r["decay_period_s"].as_f64().unwrap();
        assert!(t > 4.0 && t < 5.0, "{r}");
    }
    let o = run(&["hydro", "--spec", &iswec()]);
    assert_eq!(o.code, 0);
    assert!(
        o.stdout.contains("pitch") && o.stdout.contains("RAO"),
        "{}",
        o.stdout
    );
}

/// On a prescribed platform, --heading splits --pitch-deg's wave slope: pitch A cos β,
/// roll −A sin β (docs/hydro.md §5).
#[test]
fn heading_splits_a_prescribed_slope_into_roll_and_pitch() {
    for spec in [None, Some("twin-gyro")] {
        let path =
            spec.map(|n| s(&workspace_file(&format!("model-spec/specs/{n}.toml"))).to_owned());
        let mut args = vec![
            "simulate",
            "--pitch-deg",
            "8",
            "--heading",
            "30",
            "--duration",
            "5",
            "--json",
        ];
        if let Some(p) = &path {
            args.extend(["--spec", p.as_str()]);
        }
        let o = run(&args);
        assert_eq!(o.code, 0, "{}", o.stderr);
        let v: Value = serde_json::from_str(o.stdout.trim()).unwrap();
        let amp = &v["excitation"]["amplitude_deg"];
        let (roll, pitch) = (amp[0].as_f64().unwrap(), amp[1].as_f64().unwrap());
        assert!(
            (roll + 4.0).abs() < 1e-12 && (pitch - 8.0 * 30f64.to_radians().cos()).abs() < 1e-12,
            "{amp}"
        );
    }
    let o = run(&["simulate", "--heading", "30", "--roll-deg", "2"]);
    usage(&o, &["--roll-deg", "--heading"]);
    let o = run(&["simulate", "--heading", "30", "--hs", "2"]);
    usage(&o, &["--hs", "BEM data"]);
}

/// The energy balance of `simulate --json` on a hull (docs/hydro.md §6; issue 14: "the
/// energy balance … closes to 1 %"): in a spread JONSWAP sea, the excitation's work is
/// what went into radiation, the PTOs, friction and Δh, to 1 % (measured: 1e-9 over 600 s), and each
/// joint's PTO energy is the one its power meter integrated by another quadrature.
#[test]
fn the_json_energy_balance_closes() {
    let o = run(&[
        "simulate",
        "--spec",
        &iswec(),
        "--waves",
        "jonswap",
        "--hs",
        "2",
        "--tp",
        "7",
        "--spreading",
        "10",
        "--heading",
        "20",
        "--duration",
        "300",
        "--c-pto",
        "4750",
        "--json",
        "-q",
    ]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let v: Value = serde_json::from_str(o.stdout.trim()).unwrap();
    let e = &v["energy"];
    let f = |k: &str| {
        e[k].as_f64()
            .unwrap_or_else(|| panic!("energy.{k} missing: {e}"))
    };
    let exc = f("excitation_j");
    assert!(exc > 0.0 && f("radiated_j") > 0.0 && f("pto_j") > 0.0 && f("friction_j") > 0.0);
    assert_eq!(f("duration_s"), 300.0);
    assert!((f("excitation_mean_w") - exc / 300.0).abs() < 1e-9 * exc);
    for k in [
        "hull_damping_j",
        "spin_motor_j",
        "spin_motor_mean_w",
        "mechanical_change_j",
        "jacobi_change_j",
    ] {
        assert!(f(k).is_finite(), "{k}");
    }
    assert!(f("residual_j").abs() <= 0.01 * exc, "{e}");
    assert!((f("relative_residual") - f("residual_j") / exc).abs() < 1e-12);
    let joints = e["joints"].as_array().unwrap();
    let names: Vec<&str> = joints.iter().map(|j| j["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["gimbal_a", "gimbal_b"]);
    let coordinates = v["coordinates"].as_array().unwrap();
    for j in joints {
        let c = coordinates.iter().find(|c| c["name"] == j["name"]).unwrap();
        let metered = c["pto"]["energy_j"].as_f64().unwrap();
        let pto = j["pto_j"].as_f64().unwrap();
        assert!(
            (pto - metered).abs() <= 1e-5 * metered,
            "{pto} against {metered}"
        );
        // Friction and PTO both damp q̇: their ratio is c_f / c_PTO = 2000 / 4750.
        let ratio = j["friction_j"].as_f64().unwrap() / pto;
        assert!((ratio - 2000.0 / 4750.0).abs() < 1e-9, "{ratio}");
    }
    let total: f64 = joints.iter().map(|j| j["pto_j"].as_f64().unwrap()).sum();
    assert!((total - f("pto_j")).abs() < 1e-9 * total);
    // Each joint's PTO metrics: its mean power the one its power meter measured (another
    // quadrature), the chosen joint's as the run's.
    for c in coordinates.iter().filter(|c| c["pto"].is_object()) {
        let m = &c["pto"]["metrics"];
        let (mean, metered) = (
            m["mean_power_w"].as_f64().unwrap(),
            c["pto"]["mean_power_w"].as_f64().unwrap(),
        );
        assert!((mean - metered).abs() <= 1e-5 * metered, "{m}");
        assert_eq!(m["law"], "damper");
        assert!(m["peak_power_w"].as_f64().unwrap() > mean);
        assert_eq!(m["reactive_fraction"].as_f64(), Some(0.0));
    }
    let chosen = coordinates
        .iter()
        .find(|c| c["name"] == "gimbal_a")
        .unwrap();
    assert_eq!(v["pto_metrics"], chosen["pto"]["metrics"], "{v}");
    // The single-mode bounds of roll and pitch, and the share the PTOs took: below 1
    // (Budal and Falnes; docs/pto.md §2).
    let bounds = v["mode_bounds"].as_array().unwrap();
    let pitch = bounds.iter().find(|b| b["rotation"] == "pitch").unwrap();
    let bound = pitch["bound_w"].as_f64().unwrap();
    let absorbed = v["mean_power_w"].as_f64().unwrap();
    assert!(absorbed < bound, "{pitch}");
    assert!((pitch["fraction"].as_f64().unwrap() - absorbed / bound).abs() < 1e-12);
}

#[test]
fn prescribed_runs_have_no_energy_balance() {
    let o = run(&["simulate", "--duration", "5", "--json", "-q"]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let v: Value = serde_json::from_str(o.stdout.trim()).unwrap();
    assert!(v.get("energy").is_none(), "{v}");
}

/// `regime` on a hull in regular waves runs the hull (not the tree without its waves):
/// its window's mean power of gimbal_a is the one `heading-sweep` finds at β = 0 over the
/// same span, through another path (the study's coordinate against the sweep's run).
#[test]
fn regime_on_a_hull_runs_it_in_regular_waves() {
    let spec = iswec();
    let common = [
        "--spec",
        &spec,
        "--wave-height",
        "0.8",
        "--period",
        "5",
        "--c-pto",
        "4750",
        "-q",
    ];
    let mut args = vec![
        "regime",
        "--waves",
        "regular",
        "--transient-periods",
        "40",
        "--window-periods",
        "24",
        "--json",
    ];
    args.extend(common);
    let o = run(&args);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let v: Value = serde_json::from_str(o.stdout.trim()).unwrap();
    assert_eq!(v["waves"]["kind"], "regular");
    assert_eq!(v["waves"]["height_m"], 0.8);
    assert_eq!(v["coordinate"], "gimbal_a");
    let regime_w = v["mean_power_w"].as_f64().unwrap();
    let mut sweep = vec![
        "heading-sweep",
        "--headings",
        "0",
        "--duration",
        "320",
        "--transient",
        "200",
        "--json",
    ];
    sweep.extend(common);
    let o = run(&sweep);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let h: Value = serde_json::from_str(o.stdout.trim()).unwrap();
    let unit_a = h["points"][0]["units_w"][0].as_f64().unwrap();
    assert!(regime_w > 1000.0, "{regime_w}");
    assert!(
        (regime_w - unit_a).abs() <= 1e-6 * unit_a,
        "regime {regime_w} W, heading-sweep {unit_a} W"
    );
}

#[test]
fn sweep_pto_on_a_hull_reports_its_waves() {
    let o = run(&[
        "sweep-pto",
        "--spec",
        &iswec(),
        "--wave-height",
        "0.8",
        "--period",
        "5",
        "--c-range",
        "1000:9000",
        "--steps",
        "3",
        "--transient-periods",
        "20",
        "--window-periods",
        "12",
        "--json",
        "-q",
    ]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let v: Value = serde_json::from_str(o.stdout.trim()).unwrap();
    assert_eq!(v["waves"]["kind"], "regular");
    assert_eq!(v["amplitude_deg"], serde_json::json!([0.0, 0.0, 0.0]));
    let points = v["points"].as_array().unwrap();
    assert_eq!(points.len(), 3);
    assert!(
        points
            .iter()
            .all(|p| p["mean_power_w"].as_f64().unwrap() > 0.0),
        "{v}"
    );
}

/// The studies that take no waves refuse a hull (they ran it without its waves before);
/// the ones that do, refuse what they cannot do.
#[test]
fn studies_refuse_what_a_hull_cannot_take() {
    let spec = iswec();
    let cases: Vec<(Vec<&str>, &[&str])> = vec![
        (vec!["attractors", "--spec", &spec], &["attractors", "BEM"]),
        (vec!["basins", "--spec", &spec], &["BEM"]),
        (vec!["chirp-map", "--spec", &spec], &["chirp-map", "BEM"]),
        (
            vec!["regime", "--spec", &spec, "--waves", "jonswap"],
            &["--waves", "jonswap"],
        ),
        (
            vec!["regime", "--spec", &spec, "--yaw-deg", "3"],
            &["--yaw-deg", "held"],
        ),
        (
            vec!["regime", "--spec", &spec, "--pitch-deg", "8"],
            &["--pitch-deg", "free"],
        ),
        (
            vec!["regime", "--spec", &spec, "--period", "40"],
            &["--period", "BEM data"],
        ),
        (
            vec!["regime", "--wave-height", "1"],
            &["--wave-height", "BEM"],
        ),
        (vec!["sweep-pto", "--heading", "30"], &["--heading", "BEM"]),
    ];
    for (mut args, words) in cases {
        args.push("-q");
        let o = run(&args);
        assert_eq!(o.code, 2, "{args:?}: exit {}, {}", o.code, o.stderr);
        for w in words {
            assert!(o.stderr.contains(w), "{args:?}: no {w:?} in {}", o.stderr);
        }
    }
}

/// The power map of a hull in regular waves, 2 periods × 2 heights of short ramps:
/// for a linear hull the absorbed power goes as H² (the excitation, hence every motion,
/// ∝ H), so doubling H should give about 4×; the gyro's reaction is nonlinear, so the
/// test claims growth by more than the linear factor 2 and prints the ratio it finds.
#[test]
fn power_map_on_a_hull_is_over_wave_heights() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("map.csv");
    let png = dir.path().join("map.png");
    let o = run(&[
        "power-map",
        "--spec",
        &iswec(),
        "--waves",
        "regular",
        "--wave-heights",
        "0.4,0.8",
        "--heading",
        "0",
        "--periods",
        "5,7",
        "--ramp-periods",
        "60",
        "--out",
        s(&csv),
        "--plot",
        s(&png),
        "--json",
        "-q",
    ]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let v: Value = serde_json::from_str(o.stdout.trim()).unwrap();
    assert_eq!(v["wave_heights_m"], serde_json::json!([0.4, 0.8]));
    assert_eq!(v["heading_deg"], 0.0);
    assert!(v.get("amplitudes_deg").is_none(), "{v}");
    assert_eq!(v["coordinate"], "gimbal_a");
    let points = v["points"].as_array().unwrap();
    assert_eq!(points.len(), 4);
    let at = |i: usize, key: &str| points[i][key].as_f64().unwrap();
    for (i, (t, h)) in [(5.0, 0.4), (5.0, 0.8), (7.0, 0.4), (7.0, 0.8)]
        .into_iter()
        .enumerate()
    {
        assert_eq!((at(i, "period_s"), at(i, "wave_height_m")), (t, h));
    }
    for (period, i) in [(5.0, 0), (7.0, 2)] {
        let (low, high) = (at(i, "best_mean_power_w"), at(i + 1, "best_mean_power_w"));
        let ratio = high / low;
        eprintln!(
            "T = {period} s: best mean power {low:.1} W at H = 0.4 m, {high:.1} W at 0.8 m, ratio {ratio:.3} (linear hull: 4)"
        );
        assert!(
            low > 0.0 && ratio > 2.0,
            "T = {period} s: {low} W → {high} W"
        );
    }
    let text = fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("period_s,wave_height_m,best_mean_power_w,optimal_c_pto")
    );
    assert!(lines.next().unwrap().starts_with("5.0,0.4,"), "{text}");
    assert_eq!(lines.count(), 3);
    assert!(fs::metadata(&png).unwrap().len() > 0);
}

/// One case of a hull's power map is `sweep-pto --ramp` on the same hull, period, wave
/// height and ramp: both are the engine's one `ramp_sweep`, so the optimum is the same to
/// the last bit.
#[test]
fn a_hulls_power_map_case_is_its_sweep_pto_ramp() {
    let spec = iswec();
    let o = run(&[
        "power-map",
        "--spec",
        &spec,
        "--wave-heights",
        "0.8",
        "--periods",
        "6",
        "--ramp-periods",
        "60",
        "--c-max",
        "12000",
        "--json",
        "-q",
    ]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let map: Value = serde_json::from_str(o.stdout.trim()).unwrap();
    let point = &map["points"][0];
    let o = run(&[
        "sweep-pto",
        "--spec",
        &spec,
        "--wave-height",
        "0.8",
        "--period",
        "6",
        "--c-range",
        "0:12000",
        "--steps",
        "2",
        "--transient-periods",
        "2",
        "--window-periods",
        "2",
        "--lyapunov-periods",
        "0",
        "--ramp",
        "--ramp-periods",
        "60",
        "--json",
        "-q",
    ]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let sweep: Value = serde_json::from_str(o.stdout.trim()).unwrap();
    let optimum = &sweep["ramp"]["optimum"];
    assert!(point["best_mean_power_w"].as_f64().unwrap() > 0.0, "{map}");
    assert_eq!(
        point["best_mean_power_w"], optimum["mean_power_w"],
        "{sweep}"
    );
    assert_eq!(point["optimal_c_pto"], optimum["c_pto"]);
}

/// A hull's power map takes wave heights, not pitch amplitudes, and a prescribed
/// platform's the other way round; case lists refuse a hull (exit 2, naming the flag).
#[test]
fn power_map_refuses_the_other_kinds_axis() {
    let spec = iswec();
    let cases: Vec<(Vec<&str>, &[&str])> = vec![
        (
            vec!["power-map", "--spec", &spec, "--amplitudes-deg", "8"],
            &["--amplitudes-deg", "--wave-heights", "BEM"],
        ),
        (
            vec!["power-map", "--wave-heights", "1"],
            &["--wave-heights", "BEM", "prescribed"],
        ),
        (vec!["power-map", "--heading", "30"], &["--heading", "BEM"]),
        (
            vec!["power-map", "--spec", &spec, "--wave-heights", "0.5,0"],
            &["--wave-heights", "> 0"],
        ),
        (
            vec!["power-map", "--spec", &spec, "--periods", "5,40"],
            &["--periods", "BEM data"],
        ),
        (
            vec!["power-map", "--spec", &spec, "--waves", "jonswap"],
            &["--waves", "jonswap"],
        ),
        (
            vec!["cases", "power-map", "--spec", &spec, "--periods", "5"],
            &["cases power-map", "BEM"],
        ),
    ];
    for (mut args, words) in cases {
        args.push("-q");
        let o = run(&args);
        usage(&o, words);
    }
}

/// A torque law on a hull's joints (here a spring–damper, k = 3,000 N m/rad, and a rated
/// PTO, 5 kW): the energy balance still closes (its PTO work is each law's −τ q̇, the
/// spring's stored and returned part included) and each joint's metrics carry the law.
#[test]
fn the_energy_balance_closes_under_a_torque_law() {
    for (law, name) in [
        (
            &["--pto-law", "spring-damper", "--k-pto", "3000"][..],
            "spring-damper",
        ),
        (&["--pto-law", "rated", "--max-power", "5000"][..], "rated"),
    ] {
        let spec = iswec();
        let mut args = vec![
            "simulate",
            "--spec",
            &spec,
            "--waves",
            "regular",
            "--wave-height",
            "1",
            "--period",
            "6",
            "--duration",
            "120",
            "--c-pto",
            "4750",
            "--json",
            "-q",
        ];
        args.extend_from_slice(law);
        let o = run(&args);
        assert_eq!(o.code, 0, "{}", o.stderr);
        let v: Value = serde_json::from_str(o.stdout.trim()).unwrap();
        let e = &v["energy"];
        let exc = e["excitation_j"].as_f64().unwrap();
        let residual = e["residual_j"].as_f64().unwrap();
        assert!(residual.abs() <= 1e-4 * exc, "{name}: {e}");
        for c in v["coordinates"].as_array().unwrap() {
            let Some(pto) = c["pto"].as_object() else {
                continue;
            };
            assert_eq!(pto["metrics"]["law"], name);
            let j = e["joints"]
                .as_array()
                .unwrap()
                .iter()
                .find(|j| j["name"] == c["name"])
                .unwrap();
            let (work, metered) = (
                j["pto_j"].as_f64().unwrap(),
                pto["energy_j"].as_f64().unwrap(),
            );
            assert!(
                (work - metered).abs() <= 1e-5 * metered.abs(),
                "{name}: {work} vs {metered}"
            );
            if name == "rated" {
                assert!(pto["metrics"]["peak_power_w"].as_f64().unwrap() <= 5000.0 * (1.0 + 1e-12));
            }
        }
    }
}
