//! End-to-end tests of `--plot FILE.png` on the study commands (`regime`, `sweep-pto`,
//! `chirp-map`, `power-map`, `optimize`; docs/cli.md §4–7, §17): a valid PNG of the documented size, no
//! temporary file left, with `--json` or without, and bad paths refused with exit 2
//! before anything runs.
//!
//! Settings are small, as in cli_studies.rs: short transients and windows, three-step
//! sweeps, 100-period ramps, 600 s chirps.

use std::fs;
use std::path::Path;
use std::time::{Duration, Instant};

use serde_json::Value;

mod common;
use common::*;

/// One study command with short settings, and the size of its PNG.
struct Study {
    name: &'static str,
    args: &'static [&'static str],
    size: (u32, u32),
}

const STUDIES: [Study; 5] = [
    Study {
        name: "regime",
        args: &[
            "regime",
            "--period",
            "5",
            "--c-pto",
            "4000",
            "--transient-periods",
            "10",
            "--window-periods",
            "16",
            "--lyapunov-periods",
            "10",
        ],
        size: (1600, 900),
    },
    Study {
        name: "sweep-pto",
        args: &[
            "sweep-pto",
            "--period",
            "5",
            "--steps",
            "3",
            "--ramp",
            "--ramp-periods",
            "100",
            "--transient-periods",
            "10",
            "--window-periods",
            "16",
            "--lyapunov-periods",
            "10",
        ],
        size: (1600, 1150),
    },
    Study {
        name: "chirp-map",
        args: &[
            "chirp-map",
            "--amplitudes-deg",
            "8",
            "--duration",
            "600",
            "--window-cycles",
            "16",
        ],
        size: (1600, 1350),
    },
    Study {
        name: "power-map",
        args: &[
            "power-map",
            "--periods",
            "5,10",
            "--amplitudes-deg",
            "6:8:2",
            "--ramp-periods",
            "100",
        ],
        size: (1600, 1200),
    },
    Study {
        name: "optimize",
        args: &[
            "optimize",
            "--period",
            "5",
            "--vary",
            "c_pto:500:20000",
            "--transient-periods",
            "10",
            "--window-periods",
            "4",
            "--max-iters",
            "6",
        ],
        size: (1600, 1150),
    },
];

/// The same commands with settings that would run for minutes: a bad `--plot` must be
/// refused before they start.
const LONG: [&[&str]; 5] = [
    &["regime", "--period", "5", "--transient-periods", "200000"],
    &["sweep-pto", "--period", "5", "--steps", "2000"],
    &["chirp-map"],
    &["power-map"],
    &[
        "optimize",
        "--vary",
        "c_pto:0:20000",
        "--transient-periods",
        "100000",
    ],
];

/// The PNG signature, and the IHDR chunk's width and height (big-endian, bytes 16..24);
/// the file ends with the IEND chunk.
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

/// `study`'s arguments and `extra`.
fn args<'a>(study: &'a Study, extra: &[&'a str]) -> Vec<&'a str> {
    let mut v = study.args.to_vec();
    v.extend_from_slice(extra);
    v
}

/// Checks the PNG at `png`: its size is the study's, and it is a drawing, not a blank
/// page (compressed, an empty page of that size is a few kB).
fn assert_plot(study: &Study, png: &Path) {
    let bytes = fs::read(png).unwrap_or_else(|e| panic!("{}: {e}", study.name));
    assert_eq!(png_size(&bytes), study.size, "{}", study.name);
    assert!(
        bytes.len() > 40_000,
        "{}: {} bytes",
        study.name,
        bytes.len()
    );
}

#[test]
fn the_sizes_are_the_plots_own() {
    use gyro_plot::studies::{chirp_map, optimize, power_map, regime, sweep};
    let sizes = [
        regime::SIZE,
        sweep::SIZE,
        chirp_map::SIZE,
        power_map::SIZE,
        optimize::SIZE,
    ];
    for (study, size) in STUDIES.iter().zip(sizes) {
        assert_eq!(study.size, size, "{}", study.name);
    }
}

#[test]
fn each_study_writes_its_png_and_nothing_else() {
    for study in &STUDIES {
        let dir = tempfile::tempdir().unwrap();
        let png = dir.path().join("plot.png");
        let o = run(&args(study, &["--plot", s(&png)]));
        assert_eq!(o.code, 0, "{}: {}", study.name, o.stderr);
        assert_plot(study, &png);
        assert_eq!(entries(dir.path()), ["plot.png"], "{}", study.name);
        assert_eq!(
            o.stderr.trim_end(),
            format!("wrote plot {}", png.display()),
            "{}",
            study.name
        );
        // The text summary is printed as without --plot.
        assert!(!o.stdout.trim().is_empty(), "{}: no summary", study.name);
        // --quiet: no note; an existing file is replaced.
        let o = run(&args(study, &["--plot", s(&png), "--quiet"]));
        assert_eq!(o.code, 0, "{}: {}", study.name, o.stderr);
        assert!(o.stderr.is_empty(), "{}: {}", study.name, o.stderr);
        assert_plot(study, &png);
        assert_eq!(entries(dir.path()), ["plot.png"], "{}", study.name);
    }
}

#[test]
fn plot_and_json_together_both_work() {
    for study in &STUDIES {
        let dir = tempfile::tempdir().unwrap();
        let png = dir.path().join("plot.png");
        let o = run(&args(study, &["--plot", s(&png), "--json"]));
        assert_eq!(o.code, 0, "{}: {}", study.name, o.stderr);
        assert!(o.stderr.is_empty(), "{}: {}", study.name, o.stderr);
        let v: Value = serde_json::from_str(o.stdout.trim())
            .unwrap_or_else(|e| panic!("{}: {e}: {}", study.name, o.stdout));
        assert_eq!(v["model"], "full", "{}", study.name);
        assert_plot(study, &png);
        assert_eq!(entries(dir.path()), ["plot.png"], "{}", study.name);
        // The JSON is the same as without --plot.
        let plain = run(&args(study, &["--json"]));
        let w: Value = serde_json::from_str(plain.stdout.trim()).unwrap();
        let strip = |mut v: Value| {
            v["provenance"]["command_line"] = Value::Null;
            v
        };
        assert_eq!(strip(v), strip(w), "{}", study.name);
    }
}

#[test]
fn power_map_writes_its_csv_and_its_plot() {
    let study = &STUDIES[3];
    let dir = tempfile::tempdir().unwrap();
    let (csv, png) = (dir.path().join("map.csv"), dir.path().join("map.png"));
    let o = run(&args(
        study,
        &["--out", s(&csv), "--plot", s(&png), "--json"],
    ));
    assert_eq!(o.code, 0, "{}", o.stderr);
    assert_plot(study, &png);
    let rows = fs::read_to_string(&csv).unwrap().lines().count();
    assert_eq!(rows, 1 + 4, "header and 2 × 2 cases");
    assert_eq!(entries(dir.path()), ["map.csv", "map.csv.json", "map.png"]);
    // One path for both is refused before the run.
    let same = dir.path().join("same.png");
    let o = run(&args(study, &["--out", s(&same), "--plot", s(&same)]));
    assert_usage_error(&o, &[], "--plot", "a path other than --out's");
    assert!(!same.exists());
}

#[test]
fn bad_plot_paths_exit_2_naming_plot_before_running() {
    for long in LONG {
        let dir = tempfile::tempdir().unwrap();
        let jpg = dir.path().join("plot.jpg");
        let missing = dir.path().join("no/such/dir/plot.png");
        let bare = dir.path().join("plot");
        for (bad, expected) in [
            (&jpg, "a file name ending in .png"),
            (&bare, "a file name ending in .png"),
            (&missing, "a file in an existing directory"),
        ] {
            let mut a = long.to_vec();
            a.extend_from_slice(&["--plot", s(bad)]);
            let started = Instant::now();
            let o = run(&a);
            // Minutes of work had it started: refused at once.
            assert!(started.elapsed() < Duration::from_secs(20), "{a:?}");
            assert_usage_error(&o, &a, "--plot", s(bad));
            assert!(o.stderr.contains(expected), "{a:?}: {}", o.stderr);
            assert!(entries(dir.path()).is_empty(), "{a:?}");
        }
        // A directory is not a file.
        let mut a = long.to_vec();
        a.extend_from_slice(&["--plot", s(dir.path())]);
        assert_usage_error(&run(&a), &a, "--plot", "a file path");
    }
}

#[cfg(unix)]
#[test]
fn a_failed_png_write_names_the_file_and_the_os_reason_and_leaves_nothing() {
    let study = &STUDIES[0];
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("out.png");
    // A name ending in .png that routes the PNG to /dev/full: every write fails ENOSPC.
    std::os::unix::fs::symlink("/dev/full", &png).unwrap();
    let o = run(&args(study, &["--plot", s(&png), "--quiet"]));
    assert_eq!(o.code, 1, "{}", o.stderr);
    assert_eq!(
        o.stderr.trim_end(),
        format!(
            "error: --plot: writing {} failed: No space left on device (os error 28)",
            png.display()
        )
    );
    assert!(fs::symlink_metadata(&png).unwrap().file_type().is_symlink());
    assert_eq!(entries(dir.path()), ["out.png"]);
}
