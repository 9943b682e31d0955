//! Errors of reading and fitting hydrodynamic data: each names the file (as given) and,
//! where one line is at fault, its 1-based line number, then what was expected and what
//! was found.

use std::fmt;
use std::path::{Path, PathBuf};

/// What went wrong, for callers that branch on it (tests, the CLI's exit codes).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HydroErrorKind {
    /// The file could not be read (missing, unreadable).
    Io,
    /// A line is not a row of the format: wrong column count, not a number, a DoF out of
    /// 1–6, a non-finite value.
    Syntax,
    /// The periods are out of order, repeated, or differ between the files.
    Periods,
    /// The headings of the `.3` file differ between periods, or repeat.
    Headings,
    /// A DoF entry is given twice for the same period (and heading).
    Duplicate,
    /// Negative radiation damping on the diagonal.
    NegativeDamping,
    /// A coefficient a hull needs (a DoF, the infinite-frequency row) is not in the data.
    Missing,
    /// The excitation modulus does not agree with its real and imaginary parts.
    Inconsistent,
    /// The normalisation constants (ULEN, ρ, g) are not positive and finite.
    Normalisation,
    /// The radiation fit could not reach its target.
    Fit,
}

/// An error in hydrodynamic data: `FILE:LINE: message` (or `FILE: message`).
#[derive(Clone, Debug, PartialEq)]
pub struct HydroError {
    file: PathBuf,
    line: Option<usize>,
    kind: HydroErrorKind,
    message: String,
}

impl HydroError {
    /// An error at `line` (1-based) of `file`.
    pub fn at(file: &Path, line: usize, kind: HydroErrorKind, message: impl Into<String>) -> Self {
        Self {
            file: file.to_path_buf(),
            line: Some(line),
            kind,
            message: message.into(),
        }
    }

    /// An error about `file` as a whole.
    pub fn file(file: &Path, kind: HydroErrorKind, message: impl Into<String>) -> Self {
        Self {
            file: file.to_path_buf(),
            line: None,
            kind,
            message: message.into(),
        }
    }

    /// The file, as given.
    pub fn path(&self) -> &Path {
        &self.file
    }

    /// The 1-based line, when one line is at fault.
    pub fn line(&self) -> Option<usize> {
        self.line
    }

    /// The kind of problem.
    pub fn kind(&self) -> HydroErrorKind {
        self.kind
    }

    /// The message without the location.
    pub fn message(&self) -> &str {
        &self.message
    }
}

impl fmt::Display for HydroError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(l) => write!(f, "{}:{l}: {}", self.file.display(), self.message),
            None => write!(f, "{}: {}", self.file.display(), self.message),
        }
    }
}

impl std::error::Error for HydroError {}

/// A number as messages show it: the shortest form that reads back as the same f64.
pub(crate) fn num(x: f64) -> String {
    format!("{x}")
}
