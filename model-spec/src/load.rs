//! The entry points on [`Spec`]: parse, validate, serialize.

use std::path::Path;

use crate::error::{SpecError, SpecErrorKind};
use crate::location::Spans;
use crate::spec::Spec;
use crate::validate::{self, Source};
use crate::{DEFAULT_SPEC_PATH, DEFAULT_SPEC_TOML};

/// The origin given to errors of a spec that has no source text.
const IN_MEMORY: &str = "<in-memory spec>";

impl Spec {
    /// Parses and validates a spec from TOML text.
    ///
    /// `origin` names the source in error messages — normally the file path as the user
    /// typed it. Every error carries `origin`, the 1-based line and column, the field path
    /// and a typed [`SpecErrorKind`]; see [`SpecError`].
    ///
    /// ```
    /// use model_spec::{Spec, SpecErrorKind};
    ///
    /// let good = model_spec::DEFAULT_SPEC_TOML;
    /// let spec = Spec::from_toml_str(good, "default.toml").unwrap();
    /// assert_eq!(spec.body[0].name, "flywheel");
    ///
    /// let bad = good.replacen("friction = 2000.0", "friction = -1.0", 1);
    /// let err = Spec::from_toml_str(&bad, "bad.toml").unwrap_err();
    /// assert!(matches!(err.kind(), SpecErrorKind::Negative { .. }));
    /// assert_eq!(err.path(), "pto.friction");
    /// assert!(err.to_string().starts_with("bad.toml:"));
    /// assert!(err.to_string().ends_with(": pto.friction: expected a number ≥ 0, found -1"));
    /// ```
    pub fn from_toml_str(src: &str, origin: &str) -> Result<Spec, SpecError> {
        let (spec, spans) = crate::read::read(src, origin)?;
        let source = Source {
            origin,
            src: Some(src),
            spans: &spans,
        };
        validate::validate(&spec, &source)?;
        Ok(spec)
    }

    /// Reads, parses and validates the spec file at `path`; errors name the path as given.
    pub fn from_path(path: &Path) -> Result<Spec, SpecError> {
        let origin = path.display().to_string();
        match std::fs::read_to_string(path) {
            Ok(src) => Spec::from_toml_str(&src, &origin),
            Err(source) => Err(SpecError::new(
                &origin,
                None,
                "",
                SpecErrorKind::Io { source },
            )),
        }
    }

    /// The embedded default spec ([`DEFAULT_SPEC_TOML`], the paper's horizontal-axis
    /// flywheel harvester), parsed and validated.
    pub fn default_spec() -> Spec {
        // The file is part of this crate and a test loads it, so a failure here is a
        // broken build, not bad user input.
        Spec::from_toml_str(DEFAULT_SPEC_TOML, DEFAULT_SPEC_PATH)
            .unwrap_or_else(|e| panic!("the embedded default spec is invalid: {e}"))
    }

    /// Checks the physical rules (positive masses, unit axes, …) on a spec built or
    /// modified in code. Errors carry no position, as there is no file to point into.
    /// Specs returned by the parsing functions have already passed this check.
    pub fn validate(&self) -> Result<(), SpecError> {
        let spans = Spans::default();
        let source = Source {
            origin: IN_MEMORY,
            src: None,
            spans: &spans,
        };
        validate::validate(self, &source)
    }

    /// The spec as TOML, without comments. Parsing the result gives back an equal spec
    /// (floats are written in shortest round-trip form).
    pub fn to_toml_string(&self) -> String {
        // Every value of these types has a TOML form (plain tables, arrays of floats,
        // strings; NaN and inf are TOML floats), so serialization cannot fail.
        toml::to_string(self).unwrap_or_else(|e| panic!("a spec always serializes to TOML: {e}"))
    }
}
