//! `.3`: wave excitation per unit wave amplitude, one row per (period, heading, i):
//! `PER BETA I |Xbar| phase Re(Xbar) Im(Xbar)`, BETA the heading in degrees (the
//! direction the waves travel in, from the x axis towards y), the phase in degrees,
//! `X = ρ g L^m Xbar` (m of [`Normalisation::m_excitation`]). The complex amplitude is
//! WAMIT's: the force is `Re(X a e^{+iωt})` for the elevation `Re(a e^{+iωt})` at the
//! origin. Real and imaginary parts are what is used; the modulus and phase must agree
//! with them (a file whose imaginary parts were flipped, the usual slip between the
//! e^{−iωt} and e^{+iωt} conventions, without its phases, is refused).

use std::f64::consts::TAU;
use std::path::Path;

use faer::c64;

use super::radiation::Radiation;
use super::{Normalisation, RowReader, check_increasing, read_text, rows};
use crate::error::{HydroError, HydroErrorKind, num};

/// Excitation per unit wave amplitude, dimensional (N/m for forces, N m/m for moments).
#[derive(Clone, Debug, PartialEq)]
pub struct Excitation {
    /// The frequencies ω = 2π/PER, rad/s, increasing.
    pub omega: Vec<f64>,
    /// The headings β, degrees, increasing.
    pub headings_deg: Vec<f64>,
    /// X indexed `[frequency][heading][dof - 1]`; zero where not given.
    pub x: Vec<Vec<[c64; 6]>>,
    /// The DoFs given at every frequency and heading.
    pub given: [bool; 6],
    /// For each frequency, the line of its block's first row.
    pub lines: Vec<usize>,
}

/// One row as read, before assembly.
struct Entry {
    line: usize,
    heading: f64,
    dof: usize,
    modulus: f64,
    phase_deg: f64,
    value: c64,
}

/// One period's rows.
struct Block {
    period: f64,
    line: usize,
    entries: Vec<Entry>,
}

/// Reads a `.3` file.
///
/// # Errors
/// Unreadable file; a malformed row; periods not strictly increasing; headings that
/// differ between periods or repeat; an entry given twice; a modulus or phase that does
/// not agree with the real and imaginary parts.
pub fn read(path: &Path, norm: Normalisation) -> Result<Excitation, HydroError> {
    let text = read_text(path)?;
    let reader = RowReader {
        path,
        format: "PER BETA I |Xbar| phase Re Im",
    };
    let mut blocks: Vec<Block> = Vec::new();
    for row in rows(&text) {
        reader.columns(&row, &[7])?;
        let period = reader.number(&row, 0, "PER")?;
        if period <= 0.0 {
            return Err(reader.error(
                row.line,
                HydroErrorKind::Periods,
                format!(
                    "column 1 (PER): expected a period > 0 s, found {}",
                    num(period)
                ),
            ));
        }
        let heading = reader.number(&row, 1, "BETA")?;
        let dof = reader.dof(&row, 2, "I")?;
        let modulus = reader.number(&row, 3, "|Xbar|")?;
        let phase_deg = reader.number(&row, 4, "phase")?;
        let re = reader.number(&row, 5, "Re")?;
        let im = reader.number(&row, 6, "Im")?;
        let current = blocks.last().map(|b| (b.period, b.line));
        if current.map(|(p, _)| p) != Some(period) {
            check_increasing(&reader, row.line, current, period)?;
            blocks.push(Block {
                period,
                line: row.line,
                entries: Vec::new(),
            });
        }
        let scale = norm.rho * norm.g * norm.ulen.powi(Normalisation::m_excitation(dof));
        blocks.last_mut().expect("pushed").entries.push(Entry {
            line: row.line,
            heading,
            dof,
            modulus,
            phase_deg,
            value: c64::new(re * scale, im * scale),
        });
    }
    if blocks.is_empty() {
        return Err(HydroError::file(
            path,
            HydroErrorKind::Missing,
            "expected excitation rows (PER BETA I |Xbar| phase Re Im), found none",
        ));
    }
    check_polar(&reader, &blocks, norm)?;
    assemble(&reader, &blocks)
}

/// The modulus and phase of each row against its real and imaginary parts. Tolerances:
/// 1e-3 relative on the modulus (files print six or seven digits), and 0.05° on the
/// phase where the modulus is above 1e-6 of the file's largest of that DoF (the phase of
/// a vanishing entry is noise).
fn check_polar(
    reader: &RowReader<'_>,
    blocks: &[Block],
    norm: Normalisation,
) -> Result<(), HydroError> {
    let mut largest = [0.0f64; 6];
    for e in blocks.iter().flat_map(|b| &b.entries) {
        largest[e.dof - 1] = largest[e.dof - 1].max(e.modulus);
    }
    for e in blocks.iter().flat_map(|b| &b.entries) {
        let scale = norm.rho * norm.g * norm.ulen.powi(Normalisation::m_excitation(e.dof));
        let z = e.value / scale;
        let m = z.norm();
        if (m - e.modulus).abs() > 1e-3 * m.max(e.modulus) + 1e-12 * largest[e.dof - 1] {
            return Err(reader.error(
                e.line,
                HydroErrorKind::Inconsistent,
                format!(
                    "column 4 (|Xbar|): expected the modulus of Re + i Im = {}, found {}",
                    num(m),
                    num(e.modulus)
                ),
            ));
        }
        if e.modulus > 1e-6 * largest[e.dof - 1] {
            let phase = z.im.atan2(z.re).to_degrees();
            let diff = (phase - e.phase_deg).rem_euclid(360.0);
            let diff = diff.min(360.0 - diff);
            if diff > 0.05 {
                return Err(reader.error(
                    e.line,
                    HydroErrorKind::Inconsistent,
                    format!(
                        "column 5 (phase): expected the phase of Re + i Im = {:.3}°, found {}° (an imaginary part flipped without its phase? WAMIT's convention is e^{{+iωt}}, Capytaine's own e^{{−iωt}}: docs/hydro.md)",
                        phase,
                        num(e.phase_deg)
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// The blocks as a table `[frequency][heading][dof]`, checking that every period has the
/// same headings and no entry twice.
fn assemble(reader: &RowReader<'_>, blocks: &[Block]) -> Result<Excitation, HydroError> {
    let mut headings: Vec<f64> = Vec::new();
    for e in &blocks[0].entries {
        if !headings.contains(&e.heading) {
            headings.push(e.heading);
        }
    }
    headings.sort_by(f64::total_cmp);
    let mut x = Vec::with_capacity(blocks.len());
    let mut given = [true; 6];
    for b in blocks {
        let mut table = vec![[c64::new(0.0, 0.0); 6]; headings.len()];
        let mut seen = vec![[false; 6]; headings.len()];
        for e in &b.entries {
            let Some(h) = headings.iter().position(|&h| h == e.heading) else {
                return Err(reader.error(
                    e.line,
                    HydroErrorKind::Headings,
                    format!(
                        "column 2 (BETA): expected one of the headings of the first period ({} °), found {}°",
                        list(&headings),
                        num(e.heading)
                    ),
                ));
            };
            if seen[h][e.dof - 1] {
                return Err(reader.error(
                    e.line,
                    HydroErrorKind::Duplicate,
                    format!(
                        "expected each (BETA, I) once per period, found ({}°, {}) again at PER = {} s",
                        num(e.heading),
                        e.dof,
                        num(b.period)
                    ),
                ));
            }
            seen[h][e.dof - 1] = true;
            table[h][e.dof - 1] = e.value;
        }
        for (h, s) in seen.iter().enumerate() {
            if s.iter().all(|v| !v) {
                return Err(reader.error(
                    b.line,
                    HydroErrorKind::Headings,
                    format!(
                        "expected every heading of the first period at PER = {} s, found none for {}°",
                        num(b.period),
                        num(headings[h])
                    ),
                ));
            }
            for (g, v) in given.iter_mut().zip(s) {
                *g &= v;
            }
        }
        x.push(table);
    }
    // Periods increase through the file; frequencies increase backwards.
    x.reverse();
    Ok(Excitation {
        omega: blocks.iter().rev().map(|b| TAU / b.period).collect(),
        headings_deg: headings,
        x,
        given,
        lines: blocks.iter().rev().map(|b| b.line).collect(),
    })
}

fn list(v: &[f64]) -> String {
    v.iter().map(|x| num(*x)).collect::<Vec<_>>().join(", ")
}

impl Excitation {
    /// The periods must be the radiation file's finite ones: the hull's response at a
    /// frequency needs both.
    ///
    /// # Errors
    /// A different number of periods, or a period the `.1` file does not have.
    pub fn check_periods(&self, path: &Path, radiation: &Radiation) -> Result<(), HydroError> {
        for (k, &w) in self.omega.iter().enumerate() {
            let found = radiation
                .omega
                .iter()
                .any(|&r| (r - w).abs() <= 1e-9 * w.max(r));
            if !found {
                return Err(HydroError::at(
                    path,
                    self.lines[k],
                    HydroErrorKind::Periods,
                    format!(
                        "expected the periods of the .1 file, found {} s, which it does not have",
                        num(TAU / w)
                    ),
                ));
            }
        }
        if self.omega.len() != radiation.omega.len() {
            return Err(HydroError::file(
                path,
                HydroErrorKind::Periods,
                format!(
                    "expected the {} finite periods of the .1 file, found {}",
                    radiation.omega.len(),
                    self.omega.len()
                ),
            ));
        }
        Ok(())
    }
}
