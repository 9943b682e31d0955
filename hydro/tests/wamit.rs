//! The WAMIT readers on the small fixture `tests/fixtures/tiny.{1,3,hst}` (three periods,
//! two headings, roll and pitch, a surge–pitch coupling) and on variants of it with one
//! fault each: every error names the file and line and says what was expected.

use std::f64::consts::TAU;
use std::path::{Path, PathBuf};

use hydro::wamit::{self, Normalisation, WamitFiles};
use hydro::{HydroError, HydroErrorKind};

fn fixture() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/tiny")
}

const NORM: Normalisation = Normalisation {
    ulen: 2.0,
    rho: 1025.0,
    g: 9.81,
};

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * a.abs().max(b.abs())
}

#[test]
fn reads_and_dimensionalises_the_fixture() {
    let d = wamit::read(&WamitFiles::from_stem(&fixture()), NORM, &[4, 5]).unwrap();
    let r = &d.radiation;
    // Periods 2, 4, 8 s: frequencies increasing.
    assert_eq!(r.omega.len(), 3);
    assert!(close(r.omega[0], TAU / 8.0) && close(r.omega[2], TAU / 2.0));
    // A = ρ L^k Abar: k = 5 for roll–roll, 4 for surge–pitch.
    let l5 = 2f64.powi(5);
    assert!(close(r.added_mass[0][3][3], 1025.0 * l5 * 0.18));
    assert!(close(r.added_mass[2][0][4], 1025.0 * 16.0 * 0.05));
    // B = ρ ω L^k Bbar.
    assert!(close(r.damping[1][4][4], 1025.0 * (TAU / 4.0) * l5 * 0.05));
    let a_inf = r.added_mass_inf.unwrap();
    assert!(close(a_inf[4][4], 1025.0 * l5 * 0.3));
    assert!(close(r.added_mass_zero.unwrap()[3][3], 1025.0 * l5 * 0.2));
    assert!(r.has_dof(4) && r.has_dof(5) && !r.has_dof(3));
    // Excitation: X = ρ g L^3 Xbar for a moment, headings sorted, WAMIT's complex value.
    let x = &d.excitation;
    assert_eq!(x.headings_deg, vec![0.0, 90.0]);
    let s3 = 1025.0 * 9.81 * 8.0;
    assert!(close(x.x[2][0][4].re, s3 * 2.5e-2) && close(x.x[2][0][4].im, s3 * 0.2));
    assert!(close(x.x[0][1][3].im, s3 * 1.25e-2));
    assert_eq!(x.given, [false, false, false, true, true, false]);
    // C = ρ g L^k Cbar: k = 4 for pitch, 2 for heave.
    let c = &d.hydrostatics.stiffness;
    assert!(close(c[4][4], 1025.0 * 9.81 * 16.0 * 50.0));
    assert!(close(c[2][2], 1025.0 * 9.81 * 4.0 * 120.0));
}

/// Writes the fixture to a temporary directory with `file` (an extension) replaced by
/// `text`, and reads it for roll and pitch.
fn read_with(ext: &str, edit: impl Fn(&str) -> String) -> HydroError {
    read_with_dofs(ext, edit, &[4, 5])
}

/// [`read_with`] for the DoFs `dofs`.
fn read_with_dofs(ext: &str, edit: impl Fn(&str) -> String, dofs: &[usize]) -> HydroError {
    let dir = tempfile::tempdir().unwrap();
    for e in ["1", "3", "hst"] {
        let text = std::fs::read_to_string(fixture().with_extension(e)).unwrap();
        let text = if e == ext { edit(&text) } else { text };
        std::fs::write(dir.path().join(format!("tiny.{e}")), text).unwrap();
    }
    let stem = dir.path().join("tiny");
    let err = wamit::read(&WamitFiles::from_stem(&stem), NORM, dofs).unwrap_err();
    let shown = err.to_string();
    let file = format!("tiny.{ext}");
    assert!(
        err.path().ends_with(&file),
        "{shown}: expected the error to name {file}"
    );
    err
}

/// Replaces line `n` (1-based) of `text`.
fn replace_line(text: &str, n: usize, with: &str) -> String {
    text.lines()
        .enumerate()
        .map(|(i, l)| if i + 1 == n { with } else { l })
        .collect::<Vec<_>>()
        .join("\n")
}

fn assert_error(err: &HydroError, kind: HydroErrorKind, line: Option<usize>, words: &[&str]) {
    let shown = err.to_string();
    assert_eq!(err.kind(), kind, "{shown}");
    assert_eq!(err.line(), line, "{shown}");
    for w in words {
        assert!(shown.contains(w), "{shown}: expected it to contain {w:?}");
    }
}

#[test]
fn a_missing_file_is_named() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(fixture().with_extension("1"), dir.path().join("tiny.1")).unwrap();
    let err = wamit::read(
        &WamitFiles::from_stem(&dir.path().join("tiny")),
        NORM,
        &[4, 5],
    )
    .unwrap_err();
    assert_error(
        &err,
        HydroErrorKind::Io,
        None,
        &["tiny.3", "tiny.hst", "2 missing"],
    );
}

#[test]
fn non_increasing_periods_are_located() {
    // Line 12 (the first row at 8 s) says 3 s: after 4 s.
    let err = read_with("1", |t| replace_line(t, 12, " 3.0	4	4	0.18	0.01"));
    assert_error(
        &err,
        HydroErrorKind::Periods,
        Some(12),
        &["tiny.1:12:", "strictly increasing", "3 s after 4 s"],
    );
    // A period's block split in two: 2 s again after 4 s.
    let err = read_with("1", |t| format!("{t}\n 2.0	6	6	0.1	0.0\n"));
    assert_error(
        &err,
        HydroErrorKind::Periods,
        Some(16),
        &["2 s after 8 s (line 12)"],
    );
    // In the .3 file too.
    let err = read_with("3", |t| replace_line(t, 5, "1.0 0.0 4 0.0 0.0 0.0 0.0"));
    assert_error(
        &err,
        HydroErrorKind::Periods,
        Some(5),
        &["tiny.3:5:", "1 s after 2 s"],
    );
}

#[test]
fn negative_diagonal_damping_is_located() {
    let err = read_with("1", |t| replace_line(t, 10, " 4.0	5	5	0.33	-0.05"));
    assert_error(
        &err,
        HydroErrorKind::NegativeDamping,
        Some(10),
        &["tiny.1:10:", "B(5,5) (pitch) at PER = 4 s", "≥ 0"],
    );
    // Off the diagonal, a negative coupling is physical.
    let d = {
        let dir = tempfile::tempdir().unwrap();
        for e in ["1", "3", "hst"] {
            let text = std::fs::read_to_string(fixture().with_extension(e)).unwrap();
            let text = if e == "1" {
                replace_line(&text, 11, " 4.0	1	5	0.05	-0.002")
            } else {
                text
            };
            std::fs::write(dir.path().join(format!("tiny.{e}")), text).unwrap();
        }
        wamit::read(
            &WamitFiles::from_stem(&dir.path().join("tiny")),
            NORM,
            &[4, 5],
        )
    };
    assert!(d.unwrap().radiation.damping[1][0][4] < 0.0);
}

#[test]
fn malformed_rows_are_located() {
    let err = read_with("1", |t| replace_line(t, 7, " 2.0	5	5	0.31"));
    assert_error(
        &err,
        HydroErrorKind::Syntax,
        Some(7),
        &["5 columns", "found 4"],
    );
    let err = read_with("1", |t| replace_line(t, 3, " 0.0	7	4	0.1"));
    assert_error(
        &err,
        HydroErrorKind::Syntax,
        Some(3),
        &["column 2 (I)", "1–6", "\"7\""],
    );
    let err = read_with("hst", |t| replace_line(t, 2, "4 4 two"));
    assert_error(
        &err,
        HydroErrorKind::Syntax,
        Some(2),
        &["tiny.hst:2:", "column 3 (Cbar)", "\"two\""],
    );
    let err = read_with("3", |t| replace_line(t, 1, "2.0 0.0 4 0.0 0.0 0.0"));
    assert_error(
        &err,
        HydroErrorKind::Syntax,
        Some(1),
        &["7 columns", "found 6"],
    );
    let err = read_with("1", |t| replace_line(t, 9, " 4.0	4	4	NaN	0.03"));
    assert_error(&err, HydroErrorKind::Syntax, Some(9), &["finite number"]);
}

#[test]
fn duplicates_and_heading_mismatches_are_located() {
    let err = read_with("1", |t| replace_line(t, 8, " 2.0	4	4	0.11	0.01"));
    assert_error(
        &err,
        HydroErrorKind::Duplicate,
        Some(8),
        &["(4, 4) again at PER = 2"],
    );
    let err = read_with("3", |t| {
        replace_line(t, 7, "4.0 45.0 4 0.025 90.0 0.0 0.025")
    });
    assert_error(
        &err,
        HydroErrorKind::Headings,
        Some(7),
        &["headings of the first period", "45°"],
    );
    let err = read_with("hst", |t| format!("{t}\n 5 5 1.0\n"));
    assert_error(&err, HydroErrorKind::Duplicate, Some(5), &["(5, 5) again"]);
}

#[test]
fn a_flipped_imaginary_part_is_refused() {
    // Im negated, phase kept: the e^{-iωt} slip.
    let err = read_with("3", |t| {
        replace_line(t, 2, "2.0 0.0 5 2.015564e-01 82.875 2.5e-02 -2.0e-01")
    });
    assert_error(
        &err,
        HydroErrorKind::Inconsistent,
        Some(2),
        &["column 5 (phase)", "e^{+iωt}"],
    );
    let err = read_with("3", |t| {
        replace_line(t, 2, "2.0 0.0 5 3.0e-01 82.875 2.5e-02 2.0e-01")
    });
    assert_error(
        &err,
        HydroErrorKind::Inconsistent,
        Some(2),
        &["column 4 (|Xbar|)"],
    );
}

#[test]
fn excitation_periods_must_be_the_radiation_ones() {
    let err = read_with("3", |t| {
        t.lines()
            .map(|l| l.replacen("8.000000e+00", "9.000000e+00", 1))
            .collect::<Vec<_>>()
            .join("\n")
    });
    assert_error(
        &err,
        HydroErrorKind::Periods,
        Some(9),
        &["periods of the .1 file", "9 s"],
    );
    let err = read_with("3", |t| t.lines().take(8).collect::<Vec<_>>().join("\n"));
    assert_error(
        &err,
        HydroErrorKind::Periods,
        None,
        &["3 finite periods", "found 2"],
    );
}

#[test]
fn empty_files_and_bad_constants_are_refused() {
    let err = read_with("1", |t| t.lines().take(5).collect::<Vec<_>>().join("\n"));
    assert_error(
        &err,
        HydroErrorKind::Missing,
        None,
        &["finite periods", "found none"],
    );
    let err = read_with("hst", |_| String::new());
    assert_error(&err, HydroErrorKind::Missing, None, &["found none"]);
    let bad = Normalisation { ulen: 0.0, ..NORM };
    let err = wamit::read(&WamitFiles::from_stem(&fixture()), bad, &[4, 5]).unwrap_err();
    assert_error(
        &err,
        HydroErrorKind::Normalisation,
        None,
        &["ULEN", "found 0"],
    );
}

#[test]
fn a_missing_dof_is_named() {
    // Asking for heave: the fixture's .1 has no (3, 3).
    let err = wamit::read(&WamitFiles::from_stem(&fixture()), NORM, &[3]).unwrap_err();
    assert_error(
        &err,
        HydroErrorKind::Missing,
        Some(6),
        &["tiny.1:6:", "(3, 3) (heave)", "PER = 2 s"],
    );
    // Yaw has neither radiation nor excitation rows.
    let err = wamit::read(&WamitFiles::from_stem(&fixture()), NORM, &[6]).unwrap_err();
    assert_error(&err, HydroErrorKind::Missing, Some(6), &["(6, 6) (yaw)"]);
    // Roll present in .1 and .3 but not in .hst.
    let err = read_with_dofs("hst", |t| replace_line(t, 2, ""), &[4]);
    assert_error(
        &err,
        HydroErrorKind::Missing,
        None,
        &["tiny.hst", "(4, 4) (roll)"],
    );
    // Pitch missing from the .3 file at one heading.
    let err = read_with_dofs("3", |t| replace_line(t, 4, ""), &[5]);
    assert_error(
        &err,
        HydroErrorKind::Missing,
        None,
        &["tiny.3", "DoF 5 (pitch)"],
    );
    // No infinite-frequency rows.
    let err = read_with_dofs(
        "1",
        |t| {
            t.lines()
                .filter(|l| !l.trim_start().starts_with("0.0"))
                .collect::<Vec<_>>()
                .join("\n")
        },
        &[4],
    );
    assert_error(&err, HydroErrorKind::Missing, None, &["PER = 0", "A∞(4,4)"]);
}
