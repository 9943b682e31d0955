//! `.1`: added mass and radiation damping, one row per (period, i, j):
//! `PER I J Abar Bbar`, with `A = ρ L^k Abar`, `B = ρ ω L^k Bbar` (k of
//! [`Normalisation::k_radiation`]). `PER = -1` is the zero-frequency and `PER = 0` the
//! infinite-frequency limit, rows of which carry only `Abar` (a fifth column, if any, is
//! ignored there). The finite periods come in blocks of strictly increasing period.
//! Entries a file leaves out (WAMIT omits those that vanish by symmetry) are zero.

use std::f64::consts::TAU;
use std::path::Path;

use super::{Given6, Mat6, Normalisation, Row, RowReader, check_increasing, read_text, rows};
use crate::error::{HydroError, HydroErrorKind, num};

/// The radiation coefficients of a body, dimensional (SI: kg, kg m, kg m² for A;
/// N s/m … N m s/rad for B).
#[derive(Clone, Debug, PartialEq)]
pub struct Radiation {
    /// The finite frequencies ω = 2π/PER, rad/s, increasing (the file's periods reversed).
    pub omega: Vec<f64>,
    /// A(ω) at each of [`omega`](Self::omega).
    pub added_mass: Vec<Mat6>,
    /// B(ω) at each of [`omega`](Self::omega).
    pub damping: Vec<Mat6>,
    /// A∞, the `PER = 0` rows, if the file has them.
    pub added_mass_inf: Option<Mat6>,
    /// A(0), the `PER = -1` rows, if the file has them.
    pub added_mass_zero: Option<Mat6>,
    /// The entries given anywhere in the finite-frequency rows.
    pub given: Given6,
    /// For each finite frequency, the line of its block's first row (for messages about
    /// that frequency).
    pub lines: Vec<usize>,
    /// For each finite frequency, which entries that block gave.
    pub block_given: Vec<Given6>,
    /// For each finite frequency, the line of each diagonal entry B_ii (0 if not given).
    pub diagonal_lines: Vec<[usize; 6]>,
}

impl Radiation {
    /// Whether DoF `dof` (1–6) has its diagonal entry at every finite frequency and in
    /// the infinite-frequency rows: what a free rotation needs.
    pub fn has_dof(&self, dof: usize) -> bool {
        let d = dof - 1;
        self.block_given.iter().all(|g| g[d][d]) && self.added_mass_inf.is_some()
    }
}

/// One block of rows: a period's matrices and which entries it gave.
struct Block {
    period: f64,
    line: usize,
    a: Mat6,
    b: Mat6,
    given: Given6,
    b_lines: [usize; 6],
}

impl Block {
    fn new(period: f64, line: usize) -> Self {
        Self {
            period,
            line,
            a: [[0.0; 6]; 6],
            b: [[0.0; 6]; 6],
            given: [[false; 6]; 6],
            b_lines: [0; 6],
        }
    }
}

/// Reads a `.1` file.
///
/// # Errors
/// Unreadable file; a malformed row; periods that do not strictly increase or a block
/// split in two; an entry given twice in a block; no finite period.
pub fn read(path: &Path, norm: Normalisation) -> Result<Radiation, HydroError> {
    let text = read_text(path)?;
    let reader = RowReader {
        path,
        format: "PER I J Abar Bbar",
    };
    let mut zero: Option<Block> = None;
    let mut inf: Option<Block> = None;
    let mut finite: Vec<Block> = Vec::new();
    for row in rows(&text) {
        let cols = reader.columns(&row, &[4, 5])?;
        let period = reader.number(&row, 0, "PER")?;
        let i = reader.dof(&row, 1, "I")?;
        let j = reader.dof(&row, 2, "J")?;
        let abar = reader.number(&row, 3, "Abar")?;
        let block = if period == -1.0 {
            zero.get_or_insert_with(|| Block::new(period, row.line))
        } else if period == 0.0 {
            inf.get_or_insert_with(|| Block::new(period, row.line))
        } else {
            finite_block(&reader, &row, period, &mut finite)?
        };
        let bbar = if period > 0.0 {
            if cols.len() != 5 {
                return Err(reader.error(
                    row.line,
                    HydroErrorKind::Syntax,
                    format!(
                        "expected 5 columns (PER I J Abar Bbar) at a finite period, found {}",
                        cols.len()
                    ),
                ));
            }
            reader.number(&row, 4, "Bbar")?
        } else {
            0.0
        };
        store(&reader, &row, block, (i, j), abar, bbar, norm)?;
    }
    finish(path, zero, inf, finite)
}

/// The block a finite period's row belongs in: the current one, or a new one after it.
fn finite_block<'b>(
    reader: &RowReader<'_>,
    row: &Row<'_>,
    period: f64,
    finite: &'b mut Vec<Block>,
) -> Result<&'b mut Block, HydroError> {
    if period < 0.0 {
        return Err(reader.error(
            row.line,
            HydroErrorKind::Periods,
            format!("column 1 (PER): expected a period > 0 s, or -1 (zero frequency) or 0 (infinite frequency), found {}", num(period)),
        ));
    }
    let current = finite.last().map(|b| (b.period, b.line));
    if current.map(|(p, _)| p) != Some(period) {
        check_increasing(reader, row.line, current, period)?;
        finite.push(Block::new(period, row.line));
    }
    Ok(finite.last_mut().expect("just pushed"))
}

/// Stores one row's entry into its block, dimensional.
fn store(
    reader: &RowReader<'_>,
    row: &Row<'_>,
    block: &mut Block,
    (i, j): (usize, usize),
    abar: f64,
    bbar: f64,
    norm: Normalisation,
) -> Result<(), HydroError> {
    if block.given[i - 1][j - 1] {
        return Err(reader.error(
            row.line,
            HydroErrorKind::Duplicate,
            format!(
                "expected each (I, J) once per period, found ({i}, {j}) again at PER = {}",
                num(block.period)
            ),
        ));
    }
    let scale = norm.rho * norm.ulen.powi(Normalisation::k_radiation(i, j));
    block.given[i - 1][j - 1] = true;
    block.a[i - 1][j - 1] = scale * abar;
    if block.period > 0.0 {
        block.b[i - 1][j - 1] = scale * (TAU / block.period) * bbar;
        if i == j {
            block.b_lines[i - 1] = row.line;
        }
    }
    Ok(())
}

/// Assembles the blocks, checking the diagonal damping.
fn finish(
    path: &Path,
    zero: Option<Block>,
    inf: Option<Block>,
    finite: Vec<Block>,
) -> Result<Radiation, HydroError> {
    if finite.is_empty() {
        return Err(HydroError::file(
            path,
            HydroErrorKind::Missing,
            "expected rows at one or more finite periods (PER > 0), found none",
        ));
    }
    let mut given = [[false; 6]; 6];
    for b in &finite {
        for (g, bg) in given.iter_mut().flatten().zip(b.given.iter().flatten()) {
            *g |= bg;
        }
    }
    // Periods increase through the file, so frequencies increase backwards.
    let blocks: Vec<&Block> = finite.iter().rev().collect();
    Ok(Radiation {
        omega: blocks.iter().map(|b| TAU / b.period).collect(),
        added_mass: blocks.iter().map(|b| b.a).collect(),
        damping: blocks.iter().map(|b| b.b).collect(),
        added_mass_inf: inf.map(|b| b.a),
        added_mass_zero: zero.map(|b| b.a),
        given,
        lines: blocks.iter().map(|b| b.line).collect(),
        block_given: blocks.iter().map(|b| b.given).collect(),
        diagonal_lines: blocks.iter().map(|b| b.b_lines).collect(),
    })
}

impl Radiation {
    /// What a free rotation about DoF `dof` (1–6) needs of the file: its diagonal entry
    /// at every finite frequency and at infinite frequency, and radiation damping ≥ 0 on
    /// the diagonal (the power a DoF radiates). BEM codes leave numerical noise near
    /// zero at the ends of the range, so values within 1e-6 of that DoF's largest |B_ii|
    /// pass. Only the DoFs a hull uses are checked: a defect in heave data does not stop
    /// a hull that rolls and pitches.
    ///
    /// # Errors
    /// The DoF missing (naming the first period without it, or the infinite-frequency
    /// rows); negative diagonal damping, at its line.
    pub fn check_dof(&self, path: &Path, dof: usize) -> Result<(), HydroError> {
        let d = dof - 1;
        let name = super::DOF_NAMES[d];
        // The first such block in the file (the blocks are stored by increasing ω,
        // the file has them by increasing period).
        let missing = (0..self.omega.len()).filter(|&k| !self.block_given[k][d][d]);
        if let Some(k) = missing.min_by_key(|&k| self.lines[k]) {
            return Err(HydroError::at(
                path,
                self.lines[k],
                HydroErrorKind::Missing,
                format!(
                    "expected ({dof}, {dof}) ({name}) at every period, found none at PER = {} s (the block starting here)",
                    num(TAU / self.omega[k])
                ),
            ));
        }
        if self.added_mass_inf.is_none() {
            return Err(HydroError::file(
                path,
                HydroErrorKind::Missing,
                format!(
                    "expected the infinite-frequency rows (PER = 0) with A∞({dof},{dof}) ({name}), found none"
                ),
            ));
        }
        let largest = self
            .damping
            .iter()
            .map(|b| b[d][d].abs())
            .fold(0.0, f64::max);
        for (k, b) in self.damping.iter().enumerate() {
            let v = b[d][d];
            if v < -1e-6 * largest {
                return Err(HydroError::at(
                    path,
                    self.diagonal_lines[k][d],
                    HydroErrorKind::NegativeDamping,
                    format!(
                        "B({dof},{dof}) ({name}) at PER = {} s: expected radiation damping ≥ 0 on the diagonal (the power a DoF radiates), found {}",
                        num(TAU / self.omega[k]),
                        num(v)
                    ),
                ));
            }
        }
        Ok(())
    }
}
