//! The WAMIT output formats that Capytaine (`export_to_wamit`), WAMIT itself and BEMIO's
//! conversions of NEMOH and AQWA data write, one module per file:
//!
//! * [`radiation`]: `.1`, added mass and radiation damping, `PER I J Abar [Bbar]`;
//! * [`excitation`]: `.3`, wave excitation per heading, `PER BETA I |Xbar| phase Re Im`;
//! * [`hydrostatics`]: `.hst`, hydrostatic restoring, `I J Cbar`.
//!
//! Each reader returns the coefficients *dimensional* (SI), with WAMIT's normalisation
//! undone ([`Normalisation`]), in WAMIT's sign convention: a complex amplitude Z means
//! `Re(Z e^{+iωt})`, the wave elevation at the origin is `Re(a e^{+iωt})` and DoFs 1–6
//! are surge, sway, heave, roll, pitch, yaw about the reference point (docs/hydro.md).

pub mod excitation;
pub mod hydrostatics;
pub mod radiation;

use std::path::{Path, PathBuf};

use crate::error::{HydroError, HydroErrorKind, num};

/// Rigid-body DoFs in WAMIT's numbering 1–6: surge, sway, heave, roll, pitch, yaw.
pub const DOF_NAMES: [&str; 6] = ["surge", "sway", "heave", "roll", "pitch", "yaw"];

/// A 6 × 6 matrix of coefficients, indexed `[i - 1][j - 1]` for WAMIT's DoFs i, j.
pub type Mat6 = [[f64; 6]; 6];

/// Which entries of a [`Mat6`] a file gave.
pub type Given6 = [[bool; 6]; 6];

/// WAMIT's normalisation constants: the length scale ULEN (L, m), the water density ρ
/// (kg/m³) and gravity g (m/s²). Coefficients in the files are divided by
/// `ρ L^k` (added mass), `ρ ω L^k` (damping), `ρ g L^k` (stiffness) and `ρ g a L^m`
/// (excitation per wave amplitude a), with the exponents of [`Normalisation::k_radiation`],
/// [`Normalisation::k_stiffness`] and [`Normalisation::m_excitation`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Normalisation {
    /// ULEN, m.
    pub ulen: f64,
    /// ρ, kg/m³.
    pub rho: f64,
    /// g, m/s².
    pub g: f64,
}

impl Normalisation {
    /// Checks that every constant is finite and positive; `origin` names where they came
    /// from in the error.
    ///
    /// # Errors
    /// A constant that is not finite and positive.
    pub fn check(&self, origin: &Path) -> Result<(), HydroError> {
        for (name, v) in [("ULEN", self.ulen), ("rho", self.rho), ("g", self.g)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(HydroError::file(
                    origin,
                    HydroErrorKind::Normalisation,
                    format!(
                        "{name}: expected a finite positive number, found {}",
                        num(v)
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The exponent k of L in the added mass and damping of DoFs i, j (1–6): 3 for two
    /// translations, 4 for one of each, 5 for two rotations.
    pub fn k_radiation(i: usize, j: usize) -> i32 {
        3 + i32::from(i > 3) + i32::from(j > 3)
    }

    /// The exponent k of L in the hydrostatic stiffness of DoFs i, j: 2, 3 or 4.
    pub fn k_stiffness(i: usize, j: usize) -> i32 {
        2 + i32::from(i > 3) + i32::from(j > 3)
    }

    /// The exponent m of L in the excitation of DoF i: 2 for a force, 3 for a moment.
    pub fn m_excitation(i: usize) -> i32 {
        2 + i32::from(i > 3)
    }
}

/// One data line of a file: its 1-based number and its whitespace-separated fields.
pub(crate) struct Row<'a> {
    pub line: usize,
    pub fields: Vec<&'a str>,
}

/// The non-blank lines of `text` as rows.
pub(crate) fn rows(text: &str) -> impl Iterator<Item = Row<'_>> {
    text.lines().enumerate().filter_map(|(i, l)| {
        let fields: Vec<&str> = l.split_whitespace().collect();
        (!fields.is_empty()).then_some(Row {
            line: i + 1,
            fields,
        })
    })
}

/// Reads a whole file, naming it in the error.
pub(crate) fn read_text(path: &Path) -> Result<String, HydroError> {
    std::fs::read_to_string(path).map_err(|e| {
        HydroError::file(
            path,
            HydroErrorKind::Io,
            format!("expected a readable WAMIT file, found an I/O error: {e}"),
        )
    })
}

/// The checks every row shares: the column count, numbers, DoF indices.
pub(crate) struct RowReader<'a> {
    pub path: &'a Path,
    pub format: &'static str,
}

impl RowReader<'_> {
    pub fn error(&self, line: usize, kind: HydroErrorKind, msg: impl Into<String>) -> HydroError {
        HydroError::at(self.path, line, kind, msg)
    }

    /// The row's fields, checking there are `allowed` of them.
    pub fn columns<'r>(
        &self,
        row: &'r Row<'_>,
        allowed: &[usize],
    ) -> Result<&'r [&'r str], HydroError> {
        if allowed.contains(&row.fields.len()) {
            return Ok(&row.fields);
        }
        let expected: Vec<String> = allowed.iter().map(|n| n.to_string()).collect();
        Err(self.error(
            row.line,
            HydroErrorKind::Syntax,
            format!(
                "expected {} columns ({}), found {}",
                expected.join(" or "),
                self.format,
                row.fields.len()
            ),
        ))
    }

    /// Field `col` (0-based) of the row as a finite number; `what` names it.
    pub fn number(&self, row: &Row<'_>, col: usize, what: &str) -> Result<f64, HydroError> {
        let s = row.fields[col];
        match s.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            Ok(_) => Err(self.error(
                row.line,
                HydroErrorKind::Syntax,
                format!(
                    "column {} ({what}): expected a finite number, found {s}",
                    col + 1
                ),
            )),
            Err(_) => Err(self.error(
                row.line,
                HydroErrorKind::Syntax,
                format!(
                    "column {} ({what}): expected a number, found {s:?}",
                    col + 1
                ),
            )),
        }
    }

    /// Field `col` as a DoF index 1–6.
    pub fn dof(&self, row: &Row<'_>, col: usize, what: &str) -> Result<usize, HydroError> {
        let s = row.fields[col];
        match s.parse::<usize>() {
            Ok(d @ 1..=6) => Ok(d),
            _ => Err(self.error(
                row.line,
                HydroErrorKind::Syntax,
                format!(
                    "column {} ({what}): expected a rigid-body DoF 1–6 (surge, sway, heave, roll, pitch, yaw), found {s:?}",
                    col + 1
                ),
            )),
        }
    }
}

/// The three files of one body, from their common stem (`dir/name` → `dir/name.1`,
/// `dir/name.3`, `dir/name.hst`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct WamitFiles {
    /// `.1`: added mass and damping.
    pub radiation: PathBuf,
    /// `.3`: excitation.
    pub excitation: PathBuf,
    /// `.hst`: hydrostatics.
    pub hydrostatics: PathBuf,
}

impl WamitFiles {
    /// The files of `stem`: its extension, if any, is replaced.
    pub fn from_stem(stem: &Path) -> Self {
        let with = |ext: &str| {
            let mut s = stem.as_os_str().to_owned();
            s.push(ext);
            PathBuf::from(s)
        };
        Self {
            radiation: with(".1"),
            excitation: with(".3"),
            hydrostatics: with(".hst"),
        }
    }

    /// Every file that does not exist, named.
    ///
    /// # Errors
    /// The first missing file, with the list of all that are missing.
    pub fn check_exist(&self) -> Result<(), HydroError> {
        let missing: Vec<&PathBuf> = [&self.radiation, &self.excitation, &self.hydrostatics]
            .into_iter()
            .filter(|p| !p.is_file())
            .collect();
        match missing.first() {
            None => Ok(()),
            Some(first) => {
                let names: Vec<String> = missing.iter().map(|p| p.display().to_string()).collect();
                Err(HydroError::file(
                    first,
                    HydroErrorKind::Io,
                    format!(
                        "expected the WAMIT files .1, .3 and .hst of one body, found {} missing: {}",
                        missing.len(),
                        names.join(", ")
                    ),
                ))
            }
        }
    }
}

/// A BEM data set, dimensional: what the three files of one body hold.
#[derive(Clone, Debug, PartialEq)]
pub struct WamitData {
    /// Added mass and damping.
    pub radiation: radiation::Radiation,
    /// Excitation per unit wave amplitude.
    pub excitation: excitation::Excitation,
    /// Hydrostatic stiffness.
    pub hydrostatics: hydrostatics::Hydrostatics,
}

/// Reads the `.1`, `.3` and `.hst` of `files`, undoing `norm`, and checks what the DoFs
/// `dofs` (1–6) need: the excitation's periods must be the radiation's finite ones; each
/// DoF's diagonal radiation entries at every period and at infinite frequency, with
/// damping ≥ 0; its excitation at every period and heading; its hydrostatic diagonal.
///
/// # Errors
/// Any file's errors ([`HydroError`], located); a missing file, named; a DoF missing
/// from a file, naming the file and the DoF.
pub fn read(
    files: &WamitFiles,
    norm: Normalisation,
    dofs: &[usize],
) -> Result<WamitData, HydroError> {
    files.check_exist()?;
    norm.check(&files.radiation)?;
    let radiation = radiation::read(&files.radiation, norm)?;
    let excitation = excitation::read(&files.excitation, norm)?;
    excitation.check_periods(&files.excitation, &radiation)?;
    let hydrostatics = hydrostatics::read(&files.hydrostatics, norm)?;
    for &dof in dofs {
        radiation.check_dof(&files.radiation, dof)?;
        let name = DOF_NAMES[dof - 1];
        if !excitation.given[dof - 1] {
            return Err(HydroError::file(
                &files.excitation,
                HydroErrorKind::Missing,
                format!(
                    "expected DoF {dof} ({name}) at every period and heading, found it missing at some or all"
                ),
            ));
        }
        if !hydrostatics.given[dof - 1][dof - 1] {
            return Err(HydroError::file(
                &files.hydrostatics,
                HydroErrorKind::Missing,
                format!("expected ({dof}, {dof}) ({name}), found no such row"),
            ));
        }
    }
    Ok(WamitData {
        radiation,
        excitation,
        hydrostatics,
    })
}

/// Periods of data blocks must strictly increase (as Capytaine writes them); the check
/// shared by `.1` and `.3`.
pub(crate) fn check_increasing(
    reader: &RowReader<'_>,
    line: usize,
    previous: Option<(f64, usize)>,
    period: f64,
) -> Result<(), HydroError> {
    if let Some((p, pline)) = previous
        && period <= p
    {
        return Err(reader.error(
            line,
            HydroErrorKind::Periods,
            format!(
                "expected strictly increasing periods, found {} s after {} s (line {pline}); each period's rows must be together, in increasing order of period",
                num(period),
                num(p)
            ),
        ));
    }
    Ok(())
}
