//! The one error type of the crate: where in which file, which field, and what was wrong.

use std::fmt;

use crate::location::Position;

/// Why a spec was rejected, and where.
///
/// Rendered (`Display`) as `origin:line:column: path: message`, e.g.
/// `model-spec/specs/x.toml:12:11: body[2].inertia: expected principal inertias satisfying
/// the triangle inequality (each ≤ the sum of the other two), found [1, 1, 5]`. The parts
/// that do not apply are left out: an unreadable file has no position and no field path.
///
/// `path` names the field the way a TOML reader would look it up: `joint[1].axis`,
/// `body[2].inertia`, `body[0].spin.axis`, `joint[0].offset[1]` for one component. Indices
/// are 0-based, like TOML arrays: `body[0]` is the first `[[body]]` of the file. A spec
/// written in the legacy form is named as written: `gimbal.axis`, `gimbal.r0[1]`,
/// `pto.friction` for what is `joint[0]` of the [`crate::Spec`].
///
/// The parts are behind accessors, and boxed, so that `Result<_, SpecError>` stays one
/// pointer wide however many details the kinds grow.
#[derive(Debug)]
pub struct SpecError(Box<Inner>);

#[derive(Debug)]
struct Inner {
    origin: String,
    position: Option<Position>,
    path: String,
    kind: SpecErrorKind,
}

impl SpecError {
    pub(crate) fn new(
        origin: &str,
        position: Option<Position>,
        path: &str,
        kind: SpecErrorKind,
    ) -> SpecError {
        SpecError(Box::new(Inner {
            origin: origin.to_owned(),
            position,
            path: path.to_owned(),
            kind,
        }))
    }

    /// The file name (or the name the caller gave an in-memory source).
    pub fn origin(&self) -> &str {
        &self.0.origin
    }

    /// 1-based line and column of the offending key or value; `None` when there is no
    /// source text to point into (an unreadable file, a spec built in code).
    pub fn position(&self) -> Option<Position> {
        self.0.position
    }

    /// 1-based line, when there is a position.
    pub fn line(&self) -> Option<usize> {
        self.0.position.map(|p| p.line)
    }

    /// 1-based column (in characters), when there is a position.
    pub fn column(&self) -> Option<usize> {
        self.0.position.map(|p| p.column)
    }

    /// The field path (see the type docs); empty when the error concerns the whole file.
    pub fn path(&self) -> &str {
        &self.0.path
    }

    /// What was wrong.
    pub fn kind(&self) -> &SpecErrorKind {
        &self.0.kind
    }
}

// No `source()`: the rendered message already contains the kind's text, and a reporter that
// walks the chain would print it twice.
impl std::error::Error for SpecError {}

impl fmt::Display for SpecError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let e = &self.0;
        write!(f, "{}", e.origin)?;
        if let Some(Position { line, column }) = e.position {
            write!(f, ":{line}:{column}")?;
        }
        if !e.path.is_empty() {
            write!(f, ": {}", e.path)?;
        }
        write!(f, ": {}", e.kind)
    }
}

/// The distinct ways a spec can be wrong. Each message reads "expected …, found …".
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SpecErrorKind {
    /// The file could not be read.
    #[error("expected a readable spec file, found an I/O error: {source}")]
    Io {
        #[source]
        source: std::io::Error,
    },

    /// The text is not valid TOML.
    #[error("expected valid TOML, found a syntax error: {message}{}", snippet_suffix(.snippet))]
    Syntax {
        /// The TOML parser's description.
        message: String,
        /// The offending source text, when it is short and on one line.
        snippet: Option<String>,
    },

    /// A key the schema does not have. `field` is the key as written, shortened to its
    /// first [`QUOTE_CHARS`] characters and `…` when longer, as is every piece of the
    /// user's text that a message quotes (and the key in the error's path).
    #[error("expected one of {}, found unknown field `{field}`{}",
        backticked(.expected), suggestion_suffix(.suggestion))]
    UnknownField {
        field: String,
        /// The closest valid name, when one is close enough to be a likely typo.
        suggestion: Option<&'static str>,
        /// All valid names at that place.
        expected: &'static [&'static str],
    },

    /// A required key is absent. The position is that of the enclosing table.
    #[error("expected field `{field}` ({expected}), found no such field")]
    MissingField {
        field: &'static str,
        expected: &'static str,
    },

    /// A value of the wrong TOML type.
    #[error("expected {expected}, found {found}")]
    WrongType {
        expected: &'static str,
        /// A description of what was there, e.g. `a string "abc"`.
        found: String,
    },

    /// An array with the wrong number of elements.
    #[error("expected an array of {expected} numbers, found an array of {found}")]
    ArrayLength { expected: usize, found: usize },

    /// A string that is not one of the allowed words (e.g. the Euler sequence).
    #[error("expected one of {}, found \"{found}\"", quoted(.expected))]
    UnknownVariant {
        found: String,
        expected: &'static [&'static str],
    },

    /// An integer literal outside the 64-bit range, which TOML does not allow (decimal,
    /// hexadecimal, octal or binary alike). `found` is the literal as written, shortened
    /// like every quote of the file (see [`SpecErrorKind::UnknownField`]).
    #[error(
        "expected an integer that fits in 64 bits \
         (-9223372036854775808 to 9223372036854775807), found {found}"
    )]
    IntegerOutOfRange { found: String },

    /// A float literal beyond the largest finite 64-bit float, e.g. `1e400`, which would
    /// otherwise be read as infinity. `found` is the literal as written, shortened.
    #[error("expected a float within the 64-bit range (magnitude below 1.8e308), found {found}")]
    FloatOutOfRange { found: String },

    /// NaN or ±infinity where a finite number is needed.
    #[error("expected a finite number, found {}", num(*.found))]
    NotFinite { found: f64 },

    /// Zero or negative where only positive values make sense (mass, inertia, gravity).
    #[error("expected a positive number, found {}", num(*.found))]
    NotPositive { found: f64 },

    /// Negative where only values ≥ 0 make sense (friction, damping).
    #[error("expected a number ≥ 0, found {}", num(*.found))]
    Negative { found: f64 },

    /// A magnitude beyond any that the quantity has in a real harvester; the bounds and
    /// their reasons are in `validate.rs`. They also keep the products in the generated
    /// equations far from overflowing to infinity.
    #[error("expected {quantity} of magnitude at most {} {unit}, found {}",
        bound(*.limit), num(*.found))]
    TooLarge {
        /// What the field is, with its article: `a length`, `a mass`.
        quantity: &'static str,
        /// The largest magnitude allowed, in `unit`.
        limit: f64,
        unit: &'static str,
        found: f64,
    },

    /// Principal inertias that no rigid body can have.
    #[error(
        "expected principal inertias satisfying the triangle inequality \
         (each ≤ the sum of the other two), found {}",
        vec3(.found)
    )]
    TriangleInequality { found: [f64; 3] },

    /// An axis whose length is not 1 within 1e-9.
    #[error("expected a unit vector (length 1 within 1e-9), found {} of length {}",
        vec3(.found), num(*.length))]
    NotUnit { found: [f64; 3], length: f64 },

    /// `spin.rate = 0`.
    #[error(
        "expected a non-zero spin rate, found 0 \
         (leave `spin` out for a body that does not spin)"
    )]
    ZeroSpinRate,

    /// A spinning body whose inertia is not axisymmetric about its spin axis.
    #[error(
        "expected a principal inertia axisymmetric about the spin axis {} \
         (diag(I) = λt·1 + (λa − λt)·u uᵀ within 1e-9 relative), found {}; \
         a spinning body that is not axisymmetric is not supported: its inertia in its \
         frame's axes would change with the spin angle, so the equations, which hold it \
         constant, would be wrong",
        vec3(.axis), vec3(.inertia)
    )]
    NotAxisymmetric { inertia: [f64; 3], axis: [f64; 3] },

    /// Two bodies with one name.
    #[error(
        "expected a body name not used before, found \"{name}\" (already the name of body[{first}])"
    )]
    DuplicateBodyName { name: String, first: usize },

    /// Two joints with one name.
    #[error(
        "expected a joint name not used before, found \"{name}\" (already the name of joint[{first}])"
    )]
    DuplicateJointName { name: String, first: usize },

    /// A joint called `platform`, the name of the root frame.
    #[error(
        "expected a joint name other than \"platform\" (the name of the platform's frame), \
         found \"platform\""
    )]
    ReservedJointName,

    /// A body or joint name that is empty (or only whitespace). `what` is `body` or
    /// `joint`.
    #[error("expected a non-empty {what} name, found \"{found}\"")]
    EmptyName { what: &'static str, found: String },

    /// An empty file path (`platform.hull.hydro.wamit`).
    #[error("expected the stem of the WAMIT files (.1, .3, .hst), found \"{found}\"")]
    EmptyPath { found: String },

    /// No `[[body]]` at all.
    #[error("expected at least one [[body]], found none")]
    NoBodies,

    /// A joint's `parent` that is neither `platform` nor the name of a joint. `found` and
    /// the suggestion are shortened like every quote of the file.
    #[error(
        "expected \"platform\" or the name of a joint, found \"{found}\"{}",
        name_suggestion(.suggestion)
    )]
    UnknownParent {
        found: String,
        /// The closest frame name, when one is close enough to be a likely typo.
        suggestion: Option<String>,
    },

    /// Joints whose parents lead back to themselves instead of to the platform. `cycle`
    /// lists them from the first in the file, each followed by its parent: `"a" → "b" →
    /// "a"` (at most four names, then `…`).
    #[error(
        "expected the joints' parents to form a tree rooted at \"platform\", found a cycle: {cycle}"
    )]
    ParentCycle { cycle: String },

    /// A body's `frame` that is neither `platform` nor the name of a joint.
    #[error(
        "expected \"platform\" or the name of a joint, found \"{found}\"{}",
        name_suggestion(.suggestion)
    )]
    UnknownFrame {
        found: String,
        /// The closest frame name, when one is close enough to be a likely typo.
        suggestion: Option<String>,
    },

    /// A body without `frame` in a spec that has not exactly one joint. Reported, like a
    /// missing field, at the body's header, and after every other kind of problem.
    #[error(
        "expected field `frame` (\"platform\" or the name of a joint), found no such field; \
         it may be left out only when the spec has exactly one joint, and this one has {joints}"
    )]
    FrameRequired { joints: usize },

    /// Neither an unlocked joint nor a free platform rotation: the system has no
    /// coordinate.
    #[error(
        "expected at least one coordinate (an unlocked [[joint]], or a rotation in \
         platform.free), found none: nothing would move"
    )]
    NothingMoves,

    /// An unlocked joint with no body on its frame or on any joint it carries: nothing
    /// has inertia about it, its row of M(q) is zero and q̈ undefined.
    #[error(
        "expected an unlocked joint to carry a body (on its frame or on a joint it carries), \
         found none on \"{name}\": nothing resists its acceleration; add a [[body]] with \
         frame = \"{name}\", or set locked = true"
    )]
    CarriesNothing { name: String },

    /// Both `[[joint]]` and a legacy section (`gimbal` or `pto`).
    #[error(
        "expected either [[joint]] tables or the legacy [gimbal] and [pto], found both \
         ([{legacy}] with [[joint]])"
    )]
    MixedJointForms { legacy: &'static str },

    /// A PTO law without a parameter it needs (`[joint.pto]`, legacy `[pto]`).
    #[error("expected field `{field}` for the PTO law \"{law}\", found no such field")]
    LawParameterMissing {
        law: &'static str,
        field: &'static str,
    },

    /// A parameter the PTO law does not take.
    #[error("expected only the parameters of the PTO law \"{law}\" ({}), found `{field}`",
        law_fields(.takes))]
    LawParameterUnused {
        law: &'static str,
        field: &'static str,
        takes: &'static [&'static str],
    },

    /// One legacy section without the other.
    #[error(
        "expected [{missing}] with [{found}] (the legacy one-joint form needs both; or \
         write the joint as a [[joint]]), found [{found}] alone"
    )]
    LegacyIncomplete {
        found: &'static str,
        missing: &'static str,
    },

    /// A platform rotation named twice in `platform.free`; `first` is the index of its
    /// first mention.
    #[error(
        "expected each of \"roll\", \"pitch\", \"yaw\" at most once, found \"{name}\" again \
         (already platform.free[{first}])"
    )]
    DuplicateRotation { name: &'static str, first: usize },

    /// `platform.free` out of order in a spec built in code (a file's order is free: the
    /// reader sorts it).
    #[error("expected the free rotations in the order roll, pitch, yaw, found {found}")]
    UnsortedRotations { found: String },

    /// Free platform rotations without a hull to give them inertia and restoring.
    #[error(
        "expected a [platform.hull] table (the hull's mass, inertia, hydrostatic stiffness, \
         damping and added inertia), as platform.free makes {free} free, found none"
    )]
    HullRequired { free: String },

    /// A hull on a platform whose rotations are all prescribed.
    #[error(
        "expected no [platform.hull] when platform.free is empty (a prescribed platform's \
         hull does not enter the equations), found one; name the free rotations in \
         platform.free, or remove the table"
    )]
    HullUnused,
}

/// The most characters of the user's text that a message quotes: keys and values can be
/// megabytes long, and a message must stay readable.
pub const QUOTE_CHARS: usize = 60;

/// `text` as a message quotes it: its first [`QUOTE_CHARS`] characters, then `…` when it
/// is longer.
pub(crate) fn excerpt(text: &str) -> String {
    match text.char_indices().nth(QUOTE_CHARS) {
        None => text.to_owned(),
        Some((cut, _)) => format!("{}…", &text[..cut]),
    }
}

/// Numbers as a reader would type them: `1`, `0.5`, `NaN`, `inf`, and `1e300` rather than
/// its 301 digits (the exponent form below 1e-4 and from 1e16 on, as Rust's `{:?}` does).
pub(crate) fn num(x: f64) -> String {
    if x.is_nan() {
        "NaN".to_owned()
    } else if x.is_infinite() {
        if x > 0.0 { "inf" } else { "-inf" }.to_owned()
    } else if x != 0.0 && !(1e-4..1e16).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// A bound of [`SpecErrorKind::TooLarge`]: `100`, `1e4`, `1e12`.
fn bound(x: f64) -> String {
    if x >= 1e4 { format!("{x:e}") } else { num(x) }
}

pub(crate) fn vec3(v: &[f64; 3]) -> String {
    format!("[{}, {}, {}]", num(v[0]), num(v[1]), num(v[2]))
}

fn backticked(names: &[&str]) -> String {
    enclosed(names, '`')
}

fn quoted(names: &[&str]) -> String {
    enclosed(names, '"')
}

/// `names` each between two `mark`s, comma-separated.
fn enclosed(names: &[&str], mark: char) -> String {
    names
        .iter()
        .map(|n| format!("{mark}{n}{mark}"))
        .collect::<Vec<_>>()
        .join(", ")
}

fn suggestion_suffix(s: &Option<&'static str>) -> String {
    s.map(|s| format!(" (did you mean `{s}`?)"))
        .unwrap_or_default()
}

fn name_suggestion(s: &Option<String>) -> String {
    s.as_ref()
        .map(|s| format!(" (did you mean \"{s}\"?)"))
        .unwrap_or_default()
}

fn snippet_suffix(s: &Option<String>) -> String {
    s.as_ref().map(|s| format!(" at `{s}`")).unwrap_or_default()
}

/// A law's parameter fields, or `none`.
fn law_fields(takes: &[&str]) -> String {
    if takes.is_empty() {
        "none".to_owned()
    } else {
        backticked(takes)
    }
}
