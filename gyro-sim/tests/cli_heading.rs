//! End-to-end tests of `gyro-sim heading-sweep` (docs/cli.md §16): its JSON, the mirror
//! symmetry of the twin-unit hull, the prescribed platform's split of the wave slope
//! against `simulate`, the polar plot, and the refusals.

mod common;

use common::{assert_usage_error, run, s, workspace_file};
use serde_json::Value;

fn iswec() -> String {
    s(&workspace_file("model-spec/specs/iswec-like.toml")).to_owned()
}

fn json(args: &[&str]) -> Value {
    let o = run(args);
    assert_eq!(o.code, 0, "{args:?}: {}", o.stderr);
    serde_json::from_str(o.stdout.trim()).unwrap()
}

fn hull_args<'a>(
    spec: &'a str,
    headings: &'a str,
    duration: &'a str,
    transient: &'a str,
) -> Vec<&'a str> {
    vec![
        "heading-sweep",
        "--spec",
        spec,
        "--waves",
        "regular",
        "--wave-height",
        "0.8",
        "--period",
        "5",
        "--c-pto",
        "4750",
        "--headings",
        headings,
        "--duration",
        duration,
        "--transient",
        transient,
        "--json",
        "-q",
    ]
}

#[test]
fn a_hull_sweep_reports_each_heading_and_unit() {
    let spec = iswec();
    let v = json(&hull_args(&spec, "0:90:45", "60", "20"));
    assert_eq!(v["platform"], "hull");
    assert_eq!(v["model"], "full");
    assert_eq!(v["waves"]["kind"], "regular");
    assert_eq!(v["waves"]["height_m"], 0.8);
    assert_eq!(
        (v["duration_s"].as_f64(), v["transient_s"].as_f64()),
        (Some(60.0), Some(20.0))
    );
    assert_eq!(v["c_pto"], 4750.0);
    let units: Vec<&str> = v["units"]
        .as_array()
        .unwrap()
        .iter()
        .map(|u| u.as_str().unwrap())
        .collect();
    assert_eq!(units, ["gimbal_a", "gimbal_b"]);
    let points = v["points"].as_array().unwrap();
    let betas: Vec<f64> = points
        .iter()
        .map(|p| p["heading_deg"].as_f64().unwrap())
        .collect();
    assert_eq!(betas, [0.0, 45.0, 90.0]);
    for p in points {
        let total = p["mean_power_w"].as_f64().unwrap();
        let each: Vec<f64> = p["units_w"]
            .as_array()
            .unwrap()
            .iter()
            .map(|w| w.as_f64().unwrap())
            .collect();
        assert_eq!(each.len(), 2);
        assert!(
            total > 0.0 && (each.iter().sum::<f64>() - total).abs() < 1e-9 * total,
            "{p}"
        );
    }
    assert!(v["provenance"].is_object());
}

/// `iswec-like` is mirror-symmetric across its x-z plane (a box hull, the units mirror
/// images with opposite spins): at −β its motion is the mirror image of that at β, so
/// unit a at β absorbs what unit b absorbs at −β. Measured: equal to 1e-13 over 40 s; the
/// difference then grows like rounding in a chaotic flow (2e-10 at 80 s, several % over
/// 200 s), hence the short runs.
#[test]
fn mirrored_headings_give_mirrored_units() {
    let spec = iswec();
    let v = json(&hull_args(&spec, "-30,-15,15,30", "40", "0"));
    let p = v["points"].as_array().unwrap();
    let units = |k: usize| -> Vec<f64> {
        p[k]["units_w"]
            .as_array()
            .unwrap()
            .iter()
            .map(|w| w.as_f64().unwrap())
            .collect()
    };
    for (minus, plus) in [(0, 3), (1, 2)] {
        let (a, b) = (units(minus), units(plus));
        assert!((a[0] - b[1]).abs() <= 1e-9 * a[0], "{a:?} {b:?}");
        assert!((a[1] - b[0]).abs() <= 1e-9 * a[1], "{a:?} {b:?}");
        // Not trivially: the two units absorb differently off the head-sea axis.
        assert!((a[0] - a[1]).abs() > 1e-3 * a[0], "{a:?}");
    }
}

/// On a prescribed platform the heading splits the wave slope A into pitch A cos β and
/// roll −A sin β: at 0° the paper's model pitches by A alone, at 90° it rolls by −A
/// alone; each mean power is `simulate`'s for that motion (another quadrature of the
/// same run: measured 8e-9 apart).
#[test]
fn a_prescribed_heading_is_pitch_ahead_and_roll_abeam() {
    let common = ["--period", "5", "--duration", "60", "--c-pto", "4000"];
    let mut args = vec![
        "heading-sweep",
        "--headings",
        "0,90",
        "--transient",
        "0",
        "--pitch-deg",
        "8",
        "--json",
        "-q",
    ];
    args.extend(common);
    let v = json(&args);
    assert_eq!(v["platform"], "prescribed");
    assert_eq!(
        (v["slope_deg"].as_f64(), v["period_s"].as_f64()),
        (Some(8.0), Some(5.0))
    );
    let p = v["points"].as_array().unwrap();
    let sweep = |k: usize| p[k]["mean_power_w"].as_f64().unwrap();
    let simulate = |motion: &[&str]| {
        let mut a = vec!["simulate", "--json", "-q"];
        a.extend(common);
        a.extend(motion);
        json(&a)["mean_power_w"].as_f64().unwrap()
    };
    let pitch = simulate(&["--pitch-deg", "8", "--roll-deg", "0"]);
    let roll = simulate(&["--pitch-deg", "0", "--roll-deg", "-8"]);
    assert!(
        (sweep(0) - pitch).abs() <= 1e-6 * pitch,
        "{} {pitch}",
        sweep(0)
    );
    assert!(
        (sweep(1) - roll).abs() <= 1e-6 * roll,
        "{} {roll}",
        sweep(1)
    );
    assert!(
        (pitch - roll).abs() > 1e-3 * pitch,
        "the two motions differ: {pitch} {roll}"
    );
}

#[test]
fn the_table_and_the_polar_plot() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("polar.png");
    let o = run(&[
        "heading-sweep",
        "--headings",
        "0:90:30",
        "--period",
        "5",
        "--duration",
        "30",
        "--transient",
        "10",
        "--c-pto",
        "4000",
        "--plot",
        s(&png),
        "-q",
    ]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    assert!(
        o.stdout.contains("β (°)") && o.stdout.contains("largest:"),
        "{}",
        o.stdout
    );
    assert_eq!(o.stdout.lines().count(), 2 + 4 + 1, "{}", o.stdout);
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[1..4], b"PNG");
}

#[test]
fn bad_flags_are_usage_errors_naming_the_flag() {
    let spec = iswec();
    let cases: Vec<(Vec<&str>, &str, &str)> = vec![
        (vec!["--headings", "0:x"], "--headings", "0:x"),
        (vec!["--headings", "400"], "--headings", "400"),
        (vec!["--transient", "400"], "--transient", "400"),
        (vec!["--duration", "0"], "--duration", "0"),
        (vec!["--heading", "30"], "--heading", "--headings"),
        (vec!["--pitch-deg", "100"], "--pitch-deg", "100"),
        (vec!["--hs", "2"], "--hs", "BEM"),
        (vec!["--c-pto", "-1"], "--c-pto", "-1"),
        (vec!["--plot", "x.svg"], "--plot", "x.svg"),
        (
            vec!["--spec", &spec, "--pitch-deg", "8"],
            "--pitch-deg",
            "hull with BEM data",
        ),
        (
            vec!["--spec", &spec, "--waves", "jonswap", "--wave-height", "1"],
            "--wave-height",
            "jonswap",
        ),
        (vec!["--spec", &spec, "--model", "linear"], "linear", "full"),
    ];
    for (extra, flag, value) in cases {
        let mut args = vec!["heading-sweep", "-q"];
        args.extend(extra);
        let o = run(&args);
        assert_usage_error(&o, &args, flag, value);
    }
}
