//! End-to-end tests of `gyro-sim simulate` on specs of several coordinates: two gyros,
//! a free hull, a two-axis gimbal (docs/cli.md §3.5).

mod common;

use std::fs;
use std::path::{Path, PathBuf};

use common::{assert_usage_error, entries, run, s, workspace_file};
use serde_json::Value;

fn spec(name: &str) -> PathBuf {
    workspace_file(&format!("model-spec/specs/{name}.toml"))
}

/// The CSV's header and rows.
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_owned)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

fn column(header: &[String], name: &str) -> usize {
    header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name} in {header:?}"))
}

/// Every spec shipped in model-spec/specs runs: a generated model for each, and the
/// summary lists each coordinate of the trees.
#[test]
fn every_shipped_spec_runs() {
    let dir = workspace_file("model-spec/specs");
    let mut count = 0;
    for e in fs::read_dir(&dir).unwrap() {
        let path = e.unwrap().path();
        if path.extension().is_none_or(|x| x != "toml") {
            continue;
        }
        count += 1;
        let o = run(&["simulate", "--spec", s(&path), "--duration", "10", "--json"]);
        assert_eq!(o.code, 0, "{}: {}", path.display(), o.stderr);
        let v: Value = serde_json::from_str(o.stdout.trim()).unwrap();
        assert!(v["final"]["t"].as_f64().unwrap() == 10.0, "{v}");
        let spec = model_spec::Spec::from_path(&path).unwrap();
        let n = spec.coordinates().len();
        if n > 1 || !spec.is_single_gimbal() {
            assert_eq!(v["coordinates"].as_array().unwrap().len(), n, "{v}");
        } else {
            assert!(v.get("coordinates").is_none(), "{v}");
        }
    }
    assert!(count >= 5, "{count} specs in {}", dir.display());
}

/// Two identical gyros side by side, pitch only, from rest: the mirror symmetry of the
/// twin-gyro spec (opposite spins, mirrored pendulums) makes q_b = −q_a, and their roll
/// and yaw moments on the platform cancel while the pitch moments add.
#[test]
fn twin_gyros_turn_opposite_ways_and_their_roll_and_yaw_cancel() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("twin.csv");
    let o = run(&[
        "simulate",
        "--spec",
        s(&spec("twin-gyro")),
        "--duration",
        "60",
        "--c-pto",
        "4750",
        "--out",
        s(&csv),
        "--json",
    ]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let (h, rows) = read_csv(&csv);
    let (a, b) = (column(&h, "eps"), column(&h, "q_gimbal_b"));
    let swing = rows.iter().map(|r| r[a].abs()).fold(0.0, f64::max);
    assert!(swing > 0.5, "the gyros precess: max |q_a| = {swing}");
    for r in &rows {
        assert!(
            (r[a] + r[b]).abs() <= 1e-6 * swing,
            "q_a {} q_b {}",
            r[a],
            r[b]
        );
    }
    let v: Value = serde_json::from_str(o.stdout.trim()).unwrap();
    let m: Vec<f64> = v["max_reaction_nm"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert!(m[1] > 1e4, "pitch moment {m:?}");
    assert!(m[0] < 1e-6 * m[1] && m[2] < 1e-6 * m[1], "{m:?}");
    // Both PTOs absorb the same.
    let c = v["coordinates"].as_array().unwrap();
    let (pa, pb) = (
        c[0]["pto"]["mean_power_w"].as_f64().unwrap(),
        c[1]["pto"]["mean_power_w"].as_f64().unwrap(),
    );
    assert!(pa > 0.0 && (pa - pb).abs() <= 1e-6 * pa, "{pa} {pb}");
    let total = v["mean_power_w"].as_f64().unwrap();
    assert!((total - pa - pb).abs() <= 1e-9 * total, "{total} {pa} {pb}");
}

/// The CSV of a tree: the contract's columns describe `--coordinate`, the extra ones
/// the others and each PTO; `power_w` is the total, `--q0` sets initial values.
#[test]
fn the_csv_of_a_tree_has_every_coordinate_and_each_pto() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("two.csv");
    let o = run(&[
        "simulate",
        "--spec",
        s(&spec("gyro-2dof")),
        "--duration",
        "5",
        "--coordinate",
        "inner",
        "--q0",
        "outer=0.25",
        "--q0",
        "outer_dot=-0.5",
        "--eps0",
        "0.1",
        "--c-pto",
        "1000",
        "--out",
        s(&csv),
        "--quiet",
    ]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let (h, rows) = read_csv(&csv);
    let expected = [
        "t",
        "eps",
        "eps_dot",
        "power_w",
        "roll",
        "pitch",
        "yaw",
        "c_pto",
        "q_outer",
        "q_outer_dot",
        "power_outer_w",
        "power_inner_w",
    ];
    assert_eq!(h, expected);
    assert_eq!(rows[0][1], 0.1, "--eps0 sets the chosen coordinate");
    assert_eq!(rows[0][8], 0.25);
    assert_eq!(rows[0][9], -0.5);
    for r in &rows {
        assert!(
            (r[3] - r[10] - r[11]).abs() <= 1e-9 * r[3].max(1.0),
            "{r:?}"
        );
        assert!((r[11] - 1000.0 * r[2] * r[2]).abs() <= 1e-9 * r[11].max(1.0));
    }
    assert!(dir.path().join("two.csv.json").exists());
}

/// A free hull: the prescribed amplitude of its free rotation is not used (an explicit
/// nonzero one is an error), the hull's pitch is a column and the wave moment drives
/// it; without any moment the hull stays near rest.
#[test]
fn a_free_hull_pitches_under_its_wave_moment() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("hull.csv");
    let args = |moment: &str| {
        vec![
            "simulate".to_owned(),
            "--spec".to_owned(),
            s(&spec("hull-pitch")).to_owned(),
            "--duration".to_owned(),
            "40".to_owned(),
            "--period".to_owned(),
            "5".to_owned(),
            "--wave-moment".to_owned(),
            format!("pitch={moment}"),
            "--out".to_owned(),
            s(&csv).to_owned(),
            "--quiet".to_owned(),
        ]
    };
    let max_pitch = |moment: &str| {
        let a = args(moment);
        let o = run(&a.iter().map(String::as_str).collect::<Vec<_>>());
        assert_eq!(o.code, 0, "{}", o.stderr);
        let (h, rows) = read_csv(&csv);
        let (p, q) = (column(&h, "pitch"), column(&h, "q_pitch"));
        for r in &rows {
            assert_eq!(r[p], r[q], "the pitch column is the hull's coordinate");
        }
        rows.iter().map(|r| r[p].abs()).fold(0.0, f64::max)
    };
    let still = max_pitch("0");
    let driven = max_pitch("1e6");
    // 1 MN m on a stiffness of 22.6 MN m/rad: a static tilt of 0.044 rad, amplified
    // near the 4.1 s natural period.
    assert!(still < 1e-3, "{still}");
    assert!(driven > 0.03, "{driven}");

    let o = run(&[
        "simulate",
        "--spec",
        s(&spec("hull-pitch")),
        "--pitch-deg",
        "4",
    ]);
    assert_usage_error(&o, &[], "--pitch-deg", "4");
    assert!(o.stderr.contains("pitch is free"), "{}", o.stderr);
    // 0 is what the hull's pitch is prescribed to: accepted.
    let o = run(&[
        "simulate",
        "--spec",
        s(&spec("hull-pitch")),
        "--pitch-deg",
        "0",
        "--duration",
        "1",
    ]);
    assert_eq!(o.code, 0, "{}", o.stderr);
}

/// The flags of trees, refused with the flag, what was expected and what was found.
#[test]
fn bad_tree_flags_exit_2_naming_them() {
    let twin = spec("twin-gyro");
    let hull = spec("hull-pitch");
    let cases: [(&[&str], &str, &str); 9] = [
        (&["--model", "mathieu"], "--model", "mathieu"),
        (
            &["--coordinate", "nope"],
            "--coordinate",
            "gimbal_a, gimbal_b",
        ),
        (&["--q0", "nope=1"], "--q0", "nope"),
        (&["--q0", "gimbal_a"], "--q0", "NAME=VALUE"),
        (&["--q0", "gimbal_a=nan"], "--q0", "nan"),
        (
            &["--q0", "gimbal_b=1", "--q0", "gimbal_b=2"],
            "--q0",
            "at most once",
        ),
        (&["--q0", "gimbal_a=1", "--eps0", "1"], "--q0", "--eps0"),
        (&["--wave-moment", "pitch=1"], "--wave-moment", "has none"),
        (&["--model", "linear"], "--model", "linear"),
    ];
    for (extra, flag, found) in cases {
        let mut args = vec!["simulate", "--spec", s(&twin)];
        args.extend(extra);
        let o = run(&args);
        assert_usage_error(&o, &args, flag, found);
    }
    let o = run(&["simulate", "--spec", s(&hull), "--wave-moment", "roll=1"]);
    assert_usage_error(&o, &[], "--wave-moment", "(pitch)");
    let o = run(&[
        "simulate",
        "--spec",
        s(&hull),
        "--wave-moment",
        "pitch=1",
        "--chirp",
        "up",
    ]);
    assert_usage_error(&o, &[], "--wave-moment", "--chirp");
    // On the single gimbal, the tree flags mean nothing.
    for flag in [
        ["--coordinate", "gimbal"],
        ["--q0", "gimbal=1"],
        ["--wave-moment", "pitch=1"],
    ] {
        let mut args = vec!["simulate"];
        args.extend(flag);
        let o = run(&args);
        assert_usage_error(&o, &args, flag[0], "single gimbal");
    }
}

/// A run that fails leaves nothing behind, as a one-coordinate run.
#[test]
fn a_failed_tree_run_leaves_no_output() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("run.csv");
    let png = dir.path().join("run.png");
    let o = run(&[
        "simulate",
        "--spec",
        s(&spec("gyro-2dof")),
        "--duration",
        "60",
        "--max-steps",
        "60",
        "--out",
        s(&csv),
        "--plot",
        s(&png),
    ]);
    assert_eq!(o.code, 1, "{}", o.stderr);
    assert!(o.stderr.contains("no output written"), "{}", o.stderr);
    assert!(entries(dir.path()).is_empty(), "{:?}", entries(dir.path()));
}

const SHORT: [&str; 6] = [
    "--transient-periods",
    "20",
    "--window-periods",
    "16",
    "--lyapunov-periods",
    "0",
];

fn json_of(args: &[&str]) -> Value {
    let o = run(args);
    assert_eq!(o.code, 0, "{args:?}: {}", o.stderr);
    serde_json::from_str(o.stdout.trim()).unwrap()
}

/// The studies analyse a chosen coordinate of a tree: each unit of the twin gyros, under
/// pitch, has the default unit's regime and sweep (their pivots are on the pitch axis).
#[test]
fn the_studies_analyse_a_chosen_coordinate_of_a_tree() {
    let twin = spec("twin-gyro");
    let mut base = vec!["regime", "--period", "5", "--c-pto", "4000", "--json"];
    base.extend(SHORT);
    let one = json_of(&base);
    for coordinate in ["gimbal_a", "gimbal_b"] {
        let mut args = base.clone();
        args.extend(["--spec", s(&twin), "--coordinate", coordinate]);
        let v = json_of(&args);
        assert_eq!(v["coordinate"], coordinate, "{v}");
        assert_eq!(v["branches"], one["branches"]);
        let (a, b) = (
            v["mean_power_w"].as_f64().unwrap(),
            one["mean_power_w"].as_f64().unwrap(),
        );
        assert!((a - b).abs() <= 1e-9 * b, "{coordinate}: {a} vs {b}");
        assert!(v["lyapunov_per_s"].is_null());
    }
    assert!(one.get("coordinate").is_none());
    let mut sweep = vec![
        "sweep-pto",
        "--spec",
        s(&twin),
        "--period",
        "5",
        "--c-range",
        "2000:6000",
        "--steps",
        "3",
        "--json",
    ];
    sweep.extend(SHORT);
    let v = json_of(&sweep);
    assert_eq!(v["coordinate"], "gimbal_a");
    assert_eq!(v["points"].as_array().unwrap().len(), 3, "{v}");
    let pm = json_of(&[
        "power-map",
        "--spec",
        s(&spec("gyro-2dof")),
        "--coordinate",
        "inner",
        "--periods",
        "5",
        "--amplitudes-deg",
        "8",
        "--ramp-periods",
        "100",
        "--json",
    ]);
    assert_eq!(pm["coordinate"], "inner");
    assert_eq!(pm["points"].as_array().unwrap().len(), 1);
}

/// A free hull in a study: its pitch is driven by the wave moment, the studies that
/// prescribe pitch refuse it, and a prescribed pitch amplitude is an error.
#[test]
fn a_free_hull_in_the_studies() {
    let hull = spec("hull-pitch");
    let mut args = vec![
        "regime",
        "--spec",
        s(&hull),
        "--period",
        "5",
        "--c-pto",
        "4750",
        "--json",
    ];
    args.extend(SHORT);
    let still = json_of(&args);
    args.extend(["--wave-moment", "pitch=3e6"]);
    let driven = json_of(&args);
    assert_eq!(driven["amplitude_deg"][1], 0.0, "{driven}");
    let (p0, p1) = (
        still["mean_power_w"].as_f64().unwrap(),
        driven["mean_power_w"].as_f64().unwrap(),
    );
    assert!(p0 < 1.0 && p1 > 1e3, "at rest {p0} W, driven {p1} W");
    let o = run(&["regime", "--spec", s(&hull), "--pitch-deg", "3"]);
    assert_usage_error(&o, &[], "--pitch-deg", "pitch is free");
    for cmd in ["chirp-map", "power-map"] {
        let o = run(&[cmd, "--spec", s(&hull)]);
        assert_usage_error(&o, &[cmd], cmd, "pitches freely");
    }
    let o = run(&["regime", "--coordinate", "gimbal"]);
    assert_usage_error(&o, &[], "--coordinate", "single gimbal");
}

/// `--model handwritten` runs every tree through the runtime rigid-body algorithm, which
/// agrees with the generated models; a tree with no generated module runs with it (and
/// is refused otherwise, naming both ways out).
#[test]
fn the_handwritten_model_runs_every_tree() {
    for name in ["twin-gyro", "hull-pitch", "gyro-2dof"] {
        let run_with = |model: &str| {
            json_of(&[
                "simulate",
                "--spec",
                s(&spec(name)),
                "--duration",
                "30",
                "--c-pto",
                "3000",
                "--model",
                model,
                "--json",
            ])
        };
        let (g, h) = (run_with("full"), run_with("handwritten"));
        assert_eq!(h["model"], "handwritten");
        assert_eq!(h["flavour"], "handwritten");
        for c in 0..2 {
            let (a, b) = (
                g["coordinates"][c]["q"].as_f64().unwrap(),
                h["coordinates"][c]["q"].as_f64().unwrap(),
            );
            assert!(
                (a - b).abs() <= 1e-8 * a.abs().max(1e-3),
                "{name} {c}: {a} vs {b}"
            );
        }
    }
    // Three coordinates: the gimbal in a gimbal on the free-pitching hull.
    let mut three = model_spec::Spec::from_path(&spec("gyro-2dof")).unwrap();
    three.platform = model_spec::Spec::from_path(&spec("hull-pitch"))
        .unwrap()
        .platform;
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("three.toml");
    fs::write(&path, three.to_toml_string()).unwrap();
    let o = run(&["simulate", "--spec", s(&path), "--duration", "5"]);
    assert_usage_error(&o, &[], "cargo xtask gen --spec", "--model handwritten");
    let v = json_of(&[
        "simulate",
        "--spec",
        s(&path),
        "--duration",
        "5",
        "--model",
        "handwritten",
        "--wave-moment",
        "pitch=1e6",
        "--json",
    ]);
    assert_eq!(v["coordinates"].as_array().unwrap().len(), 3, "{v}");
}
