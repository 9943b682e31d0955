//! `.hst`: hydrostatic restoring, one row per (i, j): `I J Cbar`, `C = ρ g L^k Cbar`
//! (k of [`Normalisation::k_stiffness`]). Entries a file leaves out are zero.
//!
//! What C holds is the BEM tool's business: WAMIT adds the gravitational part −m g z_G
//! of the body's own weight to C44 and C55; Capytaine writes the matrix it was given.
//! The hull loader ([`crate::hull`]) is told which (the spec's `hst_weight`).

use std::path::Path;

use super::{Given6, Mat6, Normalisation, RowReader, read_text, rows};
use crate::error::{HydroError, HydroErrorKind};

/// The hydrostatic stiffness, dimensional (N/m, N, N m/rad).
#[derive(Clone, Debug, PartialEq)]
pub struct Hydrostatics {
    /// C, indexed `[i - 1][j - 1]`.
    pub stiffness: Mat6,
    /// The entries the file gave.
    pub given: Given6,
}

/// Reads a `.hst` file.
///
/// # Errors
/// Unreadable file; a malformed row; an entry given twice; no rows.
pub fn read(path: &Path, norm: Normalisation) -> Result<Hydrostatics, HydroError> {
    let text = read_text(path)?;
    let reader = RowReader {
        path,
        format: "I J Cbar",
    };
    let mut c: Mat6 = [[0.0; 6]; 6];
    let mut given: Given6 = [[false; 6]; 6];
    let mut any = false;
    for row in rows(&text) {
        reader.columns(&row, &[3])?;
        let i = reader.dof(&row, 0, "I")?;
        let j = reader.dof(&row, 1, "J")?;
        let cbar = reader.number(&row, 2, "Cbar")?;
        if given[i - 1][j - 1] {
            return Err(reader.error(
                row.line,
                HydroErrorKind::Duplicate,
                format!("expected each (I, J) once, found ({i}, {j}) again"),
            ));
        }
        given[i - 1][j - 1] = true;
        c[i - 1][j - 1] =
            norm.rho * norm.g * norm.ulen.powi(Normalisation::k_stiffness(i, j)) * cbar;
        any = true;
    }
    if !any {
        return Err(HydroError::file(
            path,
            HydroErrorKind::Missing,
            "expected rows I J Cbar, found none",
        ));
    }
    Ok(Hydrostatics {
        stiffness: c,
        given,
    })
}
