//! End-to-end tests of `gyro-sim simulate --integrator taylor` (docs/cli.md §3): it
//! follows DOP853 on a chirp under three PTO laws, and what has no series yet is refused (exit 2, nothing
//! written).

use serde_json::Value;

mod common;
use common::*;

fn summary(extra: &[&str]) -> Value {
    let mut args = vec![
        "simulate",
        "--duration",
        "100",
        "--chirp",
        "up",
        "--period-range",
        "3:15",
        "--pitch-deg",
        "8",
        "--c-pto",
        "4000",
        "--json",
    ];
    args.extend_from_slice(extra);
    let o = run(&args);
    assert_eq!(o.code, 0, "{}", o.stderr);
    serde_json::from_str(&o.stdout).unwrap()
}

/// A 100 s chirp at 1e-9, with the damper, a spring–damper and latching: the end state
/// and the absorbed energy of the Taylor run agree with DOP853 at 1e-12 (ε̇ to 1e-7,
/// energy to 1e-7 relative), with no rejected step.
#[test]
fn taylor_follows_dop853_on_a_chirp() {
    for law in [
        &[][..],
        &["--pto-law", "spring-damper", "--k-pto", "1500"],
        &["--pto-law", "latching", "--latch-hold", "0.5"],
    ] {
        let t = summary(&[&["--integrator", "taylor"], law].concat());
        let d = summary(&[&["--rtol", "1e-12", "--atol", "1e-12"], law].concat());
        assert_eq!(t["integrator"], "taylor");
        assert_eq!(t["steps_rejected"], 0);
        let f = |v: &Value, k: &str| v["final"][k].as_f64().unwrap();
        assert!(
            (f(&t, "eps_dot") - f(&d, "eps_dot")).abs() < 1e-7,
            "{law:?}: {t} vs {d}"
        );
        assert!((f(&t, "eps") - f(&d, "eps")).abs() < 1e-7, "{law:?}");
        let e = |v: &Value| v["energy_j"].as_f64().unwrap();
        assert!(
            (e(&t) - e(&d)).abs() < 1e-7 * e(&d),
            "{law:?}: {} vs {}",
            e(&t),
            e(&d)
        );
        // It moved.
        assert!(f(&d, "eps_dot").abs() > 0.01, "{law:?}");
    }
}

/// Runs without series yet are usage errors naming the flag, and leave no file.
#[test]
fn runs_without_series_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("run.csv");
    let twin = workspace_file("model-spec/specs/twin-gyro.toml");
    for (extra, says) in [
        (vec!["--model", "linear"], "found model linear"),
        (vec!["--spec", s(&twin)], "several coordinates"),
    ] {
        let mut args = vec![
            "simulate",
            "--duration",
            "5",
            "--integrator",
            "taylor",
            "--out",
            s(&csv),
        ];
        args.extend_from_slice(&extra);
        let o = run(&args);
        assert_eq!(o.code, 2, "{extra:?}: {}", o.stderr);
        assert!(
            o.stderr.contains("--integrator taylor: expected"),
            "{}",
            o.stderr
        );
        assert!(o.stderr.contains(says), "{extra:?}: {}", o.stderr);
        assert!(entries(dir.path()).is_empty(), "{extra:?} left files");
    }
    let o = run(&["simulate", "--integrator", "taylor", "--step", "0.1"]);
    assert_eq!(o.code, 2);
    assert!(o.stderr.contains("--step"), "{}", o.stderr);
}
