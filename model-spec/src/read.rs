//! From TOML text to a [`Spec`]: syntax, structure, types and unknown keys.
//!
//! This walks the parser's span-carrying tree (`toml::de::DeTable`) by hand instead of
//! going through serde, because serde's errors are strings, stop at the first problem and
//! carry no field path; here every problem gets its own typed kind, the path and the span
//! of the key or value it is about. The schema below must list every field of `spec.rs`:
//! the round-trip test (`to_toml_string` then parse) fails if a field is added there only.

use std::ops::Range;

use toml::Spanned;
use toml::de::{DeTable, DeValue};

use crate::error::{SpecError, SpecErrorKind, excerpt};
use crate::location::{LineIndex, Spans};
use crate::spec::{
    Body, EulerSequence, Hull, HullHydro, Joint, ModelSection, Platform, PtoControl, PtoLawKind,
    Rotation, Spec, Spin,
};
use crate::tree::PLATFORM_FRAME;

/// `gimbal` and `pto` are the legacy one-joint form (see [`Reader::joints`]).
const TOP: &[&str] = &["model", "platform", "joint", "body", "gimbal", "pto"];
const MODEL: &[&str] = &["name", "gravity"];
const PLATFORM: &[&str] = &["euler", "free", "hull"];
const EULER: &[&str] = &["zyx"];
const ROTATIONS: &[&str] = &["roll", "pitch", "yaw"];
const HULL: &[&str] = &[
    "mass",
    "inertia",
    "cog",
    "stiffness",
    "damping",
    "added_inertia",
    "hydro",
];
const HYDRO: &[&str] = &[
    "wamit",
    "ulen",
    "rho",
    "g",
    "hst_weight_mass",
    "hst_weight_cog_z",
];
const JOINT: &[&str] = &[
    "name", "parent", "axis", "offset", "friction", "damping", "locked", "pto",
];
const GIMBAL: &[&str] = &["axis", "r0"];
/// `[pto]` (the one-gimbal legacy table): the damper's two numbers and the law's keys.
const PTO: &[&str] = &concat::<13>(&["friction", "damping"], PTO_LAW);
/// `[joint.pto]`: the torque law and its parameters.
const PTO_LAW: &[&str] = &[
    "law",
    "stiffness",
    "max_torque",
    "max_power",
    "coulomb_torque",
    "coulomb_rate",
    "latch_hold",
    "declutch_time",
    "mppt_window",
    "mppt_step",
    "mppt_shrink",
];

/// `a` then `b`, in a constant (N must be their total length: checked when it is built).
const fn concat<const N: usize>(a: &[&'static str], b: &[&'static str]) -> [&'static str; N] {
    assert!(a.len() + b.len() == N, "concat: N is not the total length");
    let mut out = [""; N];
    let mut i = 0;
    while i < a.len() {
        out[i] = a[i];
        i += 1;
    }
    while i < N {
        out[i] = b[i - a.len()];
        i += 1;
    }
    out
}
const BODY: &[&str] = &["name", "frame", "mass", "inertia", "offset", "spin"];
const SPIN: &[&str] = &["axis", "rate"];

const A_TABLE: &str = "a table";
const A_STRING: &str = "a string";
const A_NUMBER: &str = "a number";
const A_BOOLEAN: &str = "a boolean";
const A_VEC3: &str = "an array of 3 numbers";
const A_ROTATION_LIST: &str = "an array of strings (\"roll\", \"pitch\", \"yaw\")";

/// Parses `src` into a spec (not yet validated) and the spans of its fields.
pub(crate) fn read(src: &str, origin: &str) -> Result<(Spec, Spans), SpecError> {
    let doc = DeTable::parse(src).map_err(|e| syntax_error(src, origin, &e))?;
    let mut r = Reader {
        src,
        spans: Spans::default(),
        earliest: None,
    };
    let spec = r.spec(doc.get_ref());
    match r.earliest {
        Some(e) => Err(e.into_error(src, origin)),
        None => Ok((spec, r.spans)),
    }
}

fn syntax_error(src: &str, origin: &str, e: &toml::de::Error) -> SpecError {
    let span = e.span();
    let snippet = span
        .as_ref()
        .and_then(|s| src.get(s.clone()))
        .filter(|s| !s.is_empty() && s.len() <= 40 && !s.contains('\n'))
        .map(str::to_owned);
    let position = LineIndex::new(src).position(span.map_or(0, |s| s.start));
    let kind = SpecErrorKind::Syntax {
        message: e.message().to_owned(),
        snippet,
    };
    SpecError::new(origin, Some(position), "", kind)
}

type Value<'s> = Spanned<DeValue<'s>>;

/// An error found, not yet given a line and column: only the one reported needs them.
pub(crate) struct Pending {
    pub(crate) offset: usize,
    pub(crate) path: String,
    pub(crate) kind: SpecErrorKind,
}

impl Pending {
    pub(crate) fn into_error(self, src: &str, origin: &str) -> SpecError {
        let position = LineIndex::new(src).position(self.offset);
        SpecError::new(origin, Some(position), &self.path, self.kind)
    }
}

/// Sees every structural problem instead of stopping at the first, so the one reported
/// is the first in the file whatever order the tree is walked in (the parser's tables are
/// sorted by key, not kept in file order), but keeps only the earliest so far: a file with
/// a hundred thousand bad keys costs one comparison per key, not a message per key. Each
/// reader method returns a placeholder after recording an error; placeholders never escape
/// because any error wins over the spec.
struct Reader<'s> {
    src: &'s str,
    spans: Spans,
    earliest: Option<Pending>,
}

/// The order of errors: file order, except that missing fields come last: a misspelt key
/// is also a missing one, and the misspelling is what the user needs to hear about.
fn rank(offset: usize, kind_is_missing: bool) -> (bool, usize) {
    (kind_is_missing, offset)
}

/// The kinds that say something is absent, and so rank last (see [`rank`]): a missing
/// field, a body's `frame`, a legacy section's partner.
fn is_missing(kind: &SpecErrorKind) -> bool {
    matches!(
        kind,
        SpecErrorKind::MissingField { .. }
            | SpecErrorKind::FrameRequired { .. }
            | SpecErrorKind::LegacyIncomplete { .. }
    )
}

impl<'s> Reader<'s> {
    /// Whether an error at `offset` would be reported rather than the earliest so far (on a
    /// tie, the one seen first is kept).
    fn would_report(&self, offset: usize, missing: bool) -> bool {
        self.earliest
            .as_ref()
            .is_none_or(|e| rank(offset, missing) < rank(e.offset, is_missing(&e.kind)))
    }

    fn error(&mut self, span: Range<usize>, path: &str, kind: SpecErrorKind) {
        let missing = is_missing(&kind);
        if self.would_report(span.start, missing) {
            self.earliest = Some(Pending {
                offset: span.start,
                path: path.to_owned(),
                kind,
            });
        }
    }

    fn spec(&mut self, doc: &DeTable<'s>) -> Spec {
        self.unknown_keys(doc, "", TOP);
        let model = self.section(doc, "model", MODEL, |r, t, span| ModelSection {
            name: r.required(t, span, "model", "name", A_STRING, Reader::string),
            gravity: r.required(t, span, "model", "gravity", A_NUMBER, Reader::number),
        });
        let platform = self.section(doc, "platform", PLATFORM, Reader::platform);
        let joint = self.joints(doc);
        let body = self.bodies(doc.get("body"), &joint);
        Spec {
            model: model.unwrap_or_else(placeholder_model),
            platform: platform.unwrap_or(Platform {
                euler: EulerSequence::Zyx,
                free: Vec::new(),
                hull: None,
            }),
            joint,
            body,
        }
    }

    fn platform(&mut self, t: &DeTable<'s>, span: &Range<usize>) -> Platform {
        let euler = self.required(t, span, "platform", "euler", A_STRING, Reader::euler);
        let free = match t.get("free") {
            None => Vec::new(),
            Some(v) => {
                self.spans.insert("platform.free", v.span());
                self.rotations(v, "platform.free")
            }
        };
        let hull = t.get("hull").and_then(|v| {
            const P: &str = "platform.hull";
            let h = self.table(v, P, HULL)?;
            let span = v.span();
            Some(Hull {
                mass: self.required(h, &span, P, "mass", A_NUMBER, Reader::number),
                inertia: self.required(h, &span, P, "inertia", A_VEC3, Reader::vec3),
                cog: self.required(h, &span, P, "cog", A_VEC3, Reader::vec3),
                stiffness: self.required(h, &span, P, "stiffness", A_VEC3, Reader::vec3),
                damping: self.required(h, &span, P, "damping", A_VEC3, Reader::vec3),
                added_inertia: self.required(h, &span, P, "added_inertia", A_VEC3, Reader::vec3),
                hydro: h.get("hydro").and_then(|v| self.hydro(v)),
            })
        });
        Platform { euler, free, hull }
    }

    /// `[platform.hull.hydro]`: the BEM files and their normalisation.
    fn hydro(&mut self, value: &Value<'s>) -> Option<HullHydro> {
        const P: &str = "platform.hull.hydro";
        let t = self.table(value, P, HYDRO)?;
        let span = value.span();
        let n = |r: &mut Self, key| r.required(t, &span, P, key, A_NUMBER, Reader::number);
        Some(HullHydro {
            wamit: self.required(t, &span, P, "wamit", A_STRING, Reader::string),
            ulen: n(self, "ulen"),
            rho: n(self, "rho"),
            g: n(self, "g"),
            hst_weight_mass: n(self, "hst_weight_mass"),
            hst_weight_cog_z: n(self, "hst_weight_cog_z"),
        })
    }

    /// `platform.free`: rotation names in any order, each at most once; kept sorted.
    fn rotations(&mut self, value: &Value<'s>, path: &str) -> Vec<Rotation> {
        let DeValue::Array(items) = value.get_ref() else {
            self.wrong_type(value.span(), path, A_ROTATION_LIST, value.get_ref());
            return Vec::new();
        };
        // Where each rotation was first named.
        let mut first: [Option<usize>; 3] = [None; 3];
        for (k, item) in items.iter().enumerate() {
            if !self.would_report(item.span().start, false) {
                // Nothing here can be reported; the rotations read so far are enough for a
                // spec that an earlier error stops anyway.
                continue;
            }
            let item_path = format!("{path}[{k}]");
            let DeValue::String(s) = item.get_ref() else {
                self.wrong_type(item.span(), &item_path, A_STRING, item.get_ref());
                continue;
            };
            match Rotation::from_name(s) {
                None => {
                    let kind = SpecErrorKind::UnknownVariant {
                        found: excerpt(s),
                        expected: ROTATIONS,
                    };
                    self.error(item.span(), &item_path, kind);
                }
                Some(r) => match first[r.index()] {
                    Some(first) => {
                        let name = r.name();
                        let kind = SpecErrorKind::DuplicateRotation { name, first };
                        self.error(item.span(), &item_path, kind);
                    }
                    None => first[r.index()] = Some(k),
                },
            }
        }
        Rotation::ALL
            .into_iter()
            .filter(|r| first[r.index()].is_some())
            .collect()
    }

    /// The joints: `[[joint]]`, or the legacy `[gimbal]` (axis, r0) + `[pto]` (friction,
    /// damping), which is one joint `gimbal` on the platform; not both forms. No joint at
    /// all is left to validation, which accepts it on a free platform.
    fn joints(&mut self, doc: &DeTable<'s>) -> Vec<Joint> {
        let gimbal = doc.get("gimbal");
        let pto = doc.get("pto");
        let Some(joints) = doc.get("joint") else {
            return match (gimbal, pto) {
                (None, None) => Vec::new(),
                _ => self.legacy_joint(gimbal, pto),
            };
        };
        for (legacy, value) in [("gimbal", gimbal), ("pto", pto)] {
            if let Some(v) = value {
                let kind = SpecErrorKind::MixedJointForms { legacy };
                self.error(v.span(), legacy, kind);
            }
        }
        self.spans.insert("joint", joints.span());
        let DeValue::Array(items) = joints.get_ref() else {
            let found = joints.get_ref();
            self.wrong_type(
                joints.span(),
                "joint",
                "an array of tables ([[joint]])",
                found,
            );
            return Vec::new();
        };
        self.each_table(items, "joint", JOINT, |r, t, path, span| {
            let locked = r.optional(t, path, "locked", Reader::boolean);
            let pto_path = join(path, "pto");
            let control = t.get("pto").and_then(|v| {
                let table = r.table(v, &pto_path, PTO_LAW)?;
                Some(r.pto_control(table, &pto_path, v.span()))
            });
            Joint {
                name: r.required(t, &span, path, "name", A_STRING, Reader::string),
                parent: r.required(t, &span, path, "parent", A_STRING, Reader::string),
                axis: r.required(t, &span, path, "axis", A_VEC3, Reader::vec3),
                offset: r.required(t, &span, path, "offset", A_VEC3, Reader::vec3),
                friction: r.required(t, &span, path, "friction", A_NUMBER, Reader::number),
                damping: r.required(t, &span, path, "damping", A_NUMBER, Reader::number),
                locked: locked.unwrap_or(false),
                control,
            }
        })
    }

    /// A PTO's torque law from its table (`[joint.pto]`, or the legacy `[pto]` when it has
    /// a `law`): the law is required there, each parameter optional here (validation
    /// checks which the law takes).
    fn pto_control(&mut self, t: &DeTable<'s>, path: &str, span: Range<usize>) -> PtoControl {
        let law = self.required(t, &span, path, "law", A_STRING, Reader::pto_law);
        let mut number = |key: &str| self.optional(t, path, key, Reader::number);
        PtoControl {
            law,
            stiffness: number("stiffness"),
            max_torque: number("max_torque"),
            max_power: number("max_power"),
            coulomb_torque: number("coulomb_torque"),
            coulomb_rate: number("coulomb_rate"),
            latch_hold: number("latch_hold"),
            declutch_time: number("declutch_time"),
            mppt_window: number("mppt_window"),
            mppt_step: number("mppt_step"),
            mppt_shrink: number("mppt_shrink"),
        }
    }

    fn pto_law(&mut self, value: &Value<'s>, path: &str) -> PtoLawKind {
        match value.get_ref() {
            DeValue::String(s) => match PtoLawKind::NAMES.iter().position(|n| n == s) {
                Some(i) => PtoLawKind::ALL[i],
                None => {
                    let kind = SpecErrorKind::UnknownVariant {
                        found: excerpt(s),
                        expected: PtoLawKind::NAMES,
                    };
                    self.error(value.span(), path, kind);
                    PtoLawKind::Damper
                }
            },
            other => {
                self.wrong_type(value.span(), path, A_STRING, other);
                PtoLawKind::Damper
            }
        }
    }

    /// The items of the array of tables `[[key]]` that are tables (with the fields
    /// `allowed`), each read by `read` from its table, path (`key[i]`) and span; an item
    /// that is not a table is reported and left out.
    fn each_table<'t, T>(
        &mut self,
        items: &'t [Value<'s>],
        key: &str,
        allowed: &'static [&'static str],
        mut read: impl FnMut(&mut Self, &'t DeTable<'s>, &str, Range<usize>) -> T,
    ) -> Vec<T> {
        let mut out = Vec::with_capacity(items.len());
        for (i, item) in items.iter().enumerate() {
            let path = format!("{key}[{i}]");
            if let Some(t) = self.table(item, &path, allowed) {
                out.push(read(self, t, &path, item.span()));
            }
        }
        out
    }

    /// The legacy form's one joint, its fields recorded under the paths the file has
    /// (`gimbal.r0`, `pto.friction`; see [`Spans::written`]).
    fn legacy_joint(&mut self, gimbal: Option<&Value<'s>>, pto: Option<&Value<'s>>) -> Vec<Joint> {
        self.spans.set_legacy();
        let mut joint = Joint {
            name: "gimbal".to_owned(),
            parent: PLATFORM_FRAME.to_owned(),
            axis: [f64::NAN; 3],
            offset: [f64::NAN; 3],
            friction: f64::NAN,
            damping: f64::NAN,
            locked: false,
            control: None,
        };
        if let Some(v) = gimbal
            && let Some(t) = self.table(v, "gimbal", GIMBAL)
        {
            let span = v.span();
            joint.axis = self.required(t, &span, "gimbal", "axis", A_VEC3, Reader::vec3);
            joint.offset = self.required(t, &span, "gimbal", "r0", A_VEC3, Reader::vec3);
        }
        if let Some(v) = pto
            && let Some(t) = self.table(v, "pto", PTO)
        {
            let span = v.span();
            joint.friction = self.required(t, &span, "pto", "friction", A_NUMBER, Reader::number);
            joint.damping = self.required(t, &span, "pto", "damping", A_NUMBER, Reader::number);
            let has_law = PTO_LAW.iter().any(|k| t.get(*k).is_some());
            if has_law {
                joint.control = Some(self.pto_control(t, "pto", span));
            }
        }
        let (found, missing, value) = match (gimbal, pto) {
            (Some(v), None) => ("gimbal", "pto", v),
            (None, Some(v)) => ("pto", "gimbal", v),
            _ => return vec![joint],
        };
        let kind = SpecErrorKind::LegacyIncomplete { found, missing };
        self.error(value.span(), found, kind);
        vec![joint]
    }

    /// A required top-level table, read by `f` once its keys are checked. A missing one is
    /// reported at the start of the file, for want of a better place.
    fn section<T>(
        &mut self,
        doc: &DeTable<'s>,
        path: &'static str,
        allowed: &'static [&'static str],
        f: impl FnOnce(&mut Self, &DeTable<'s>, &Range<usize>) -> T,
    ) -> Option<T> {
        let Some(value) = doc.get(path) else {
            let kind = SpecErrorKind::MissingField {
                field: path,
                expected: A_TABLE,
            };
            self.error(0..0, path, kind);
            return None;
        };
        let table = self.table(value, path, allowed)?;
        Some(f(self, table, &value.span()))
    }

    fn table<'t>(
        &mut self,
        value: &'t Value<'s>,
        path: &str,
        allowed: &'static [&'static str],
    ) -> Option<&'t DeTable<'s>> {
        self.spans.insert(path, value.span());
        match value.get_ref() {
            DeValue::Table(t) => {
                self.unknown_keys(t, path, allowed);
                Some(t)
            }
            other => {
                self.wrong_type(value.span(), path, A_TABLE, other);
                None
            }
        }
    }

    fn unknown_keys(&mut self, table: &DeTable<'s>, path: &str, allowed: &'static [&'static str]) {
        for key in table.keys() {
            let name: &str = key.get_ref();
            if allowed.contains(&name) || !self.would_report(key.span().start, false) {
                continue;
            }
            let field = excerpt(name);
            let kind = SpecErrorKind::UnknownField {
                suggestion: closest(name, allowed),
                expected: allowed,
                field: field.clone(),
            };
            self.error(key.span(), &join(path, &field), kind);
        }
    }

    /// Field `key` of `table`, converted by `read`; a missing field is reported at the
    /// table's header, the one place in the file where it could have been written.
    fn required<T: Placeholder>(
        &mut self,
        table: &DeTable<'s>,
        table_span: &Range<usize>,
        table_path: &str,
        key: &'static str,
        expected: &'static str,
        read: impl FnOnce(&mut Self, &Value<'s>, &str) -> T,
    ) -> T {
        let path = join(table_path, key);
        match table.get(key) {
            Some(value) => {
                self.spans.insert(&path, value.span());
                read(self, value, &path)
            }
            None => {
                let kind = SpecErrorKind::MissingField {
                    field: key,
                    expected,
                };
                self.error(table_span.clone(), &path, kind);
                T::placeholder()
            }
        }
    }

    /// The bodies; one without `frame` rides on the joint when there is exactly one.
    fn bodies(&mut self, value: Option<&Value<'s>>, joints: &[Joint]) -> Vec<Body> {
        let Some(value) = value else {
            self.error(0..0, "body", SpecErrorKind::NoBodies);
            return Vec::new();
        };
        self.spans.insert("body", value.span());
        let DeValue::Array(items) = value.get_ref() else {
            let found = value.get_ref();
            self.wrong_type(value.span(), "body", "an array of tables ([[body]])", found);
            return Vec::new();
        };
        if items.is_empty() {
            self.error(value.span(), "body", SpecErrorKind::NoBodies);
        }
        self.each_table(items, "body", BODY, |r, t, path, span| {
            let spin = match t.get("spin") {
                None => None,
                Some(v) => {
                    let spin_path = format!("{path}.spin");
                    r.table(v, &spin_path, SPIN).map(|s| Spin {
                        axis: r.required(s, &v.span(), &spin_path, "axis", A_VEC3, Reader::vec3),
                        rate: r.required(
                            s,
                            &v.span(),
                            &spin_path,
                            "rate",
                            A_NUMBER,
                            Reader::number,
                        ),
                    })
                }
            };
            let frame = match (r.optional(t, path, "frame", Reader::string), joints) {
                (Some(frame), _) => frame,
                (None, [joint]) => joint.name.clone(),
                (None, _) => {
                    let kind = SpecErrorKind::FrameRequired {
                        joints: joints.len(),
                    };
                    r.error(span.clone(), &format!("{path}.frame"), kind);
                    String::new()
                }
            };
            Body {
                name: r.required(t, &span, path, "name", A_STRING, Reader::string),
                frame,
                mass: r.required(t, &span, path, "mass", A_NUMBER, Reader::number),
                inertia: r.required(t, &span, path, "inertia", A_VEC3, Reader::vec3),
                offset: r.required(t, &span, path, "offset", A_VEC3, Reader::vec3),
                spin,
            }
        })
    }

    /// Field `key` of `table` converted by `read`, if the table has it.
    fn optional<T>(
        &mut self,
        table: &DeTable<'s>,
        table_path: &str,
        key: &str,
        read: impl FnOnce(&mut Self, &Value<'s>, &str) -> T,
    ) -> Option<T> {
        let value = table.get(key)?;
        let path = join(table_path, key);
        self.spans.insert(&path, value.span());
        Some(read(self, value, &path))
    }

    fn string(&mut self, value: &Value<'s>, path: &str) -> String {
        match value.get_ref() {
            DeValue::String(s) => s.to_string(),
            other => {
                self.wrong_type(value.span(), path, A_STRING, other);
                String::new()
            }
        }
    }

    fn boolean(&mut self, value: &Value<'s>, path: &str) -> bool {
        match value.get_ref() {
            DeValue::Boolean(b) => *b,
            other => {
                self.wrong_type(value.span(), path, A_BOOLEAN, other);
                false
            }
        }
    }

    fn euler(&mut self, value: &Value<'s>, path: &str) -> EulerSequence {
        match value.get_ref() {
            DeValue::String(s) if s == "zyx" => EulerSequence::Zyx,
            DeValue::String(s) => {
                let kind = SpecErrorKind::UnknownVariant {
                    found: excerpt(s),
                    expected: EULER,
                };
                self.error(value.span(), path, kind);
                EulerSequence::Zyx
            }
            other => {
                self.wrong_type(value.span(), path, A_STRING, other);
                EulerSequence::Zyx
            }
        }
    }

    /// Integers are accepted where floats are expected: `axis = [0, 0, 1]` is what people
    /// write, and TOML would otherwise make them add `.0` everywhere. So are hexadecimal,
    /// octal and binary ones (`0x10`), as TOML allows; but, as TOML also says, not one
    /// outside the 64-bit range, in any base. `inf` and `nan` are read here and refused by
    /// validation, which names the field; a float literal too large for a float (`1e400`)
    /// is refused here, as it is not `inf` however it would round.
    fn number(&mut self, value: &Value<'s>, path: &str) -> f64 {
        let literal = || excerpt(self.src.get(value.span()).unwrap_or_default());
        match value.get_ref() {
            DeValue::Float(x) => match x.as_str().parse::<f64>() {
                Ok(v) if v.is_infinite() && !x.as_str().contains("inf") => {
                    let kind = SpecErrorKind::FloatOutOfRange { found: literal() };
                    self.error(value.span(), path, kind);
                    f64::NAN
                }
                Ok(v) => v,
                // The parser has checked the syntax, so this does not happen.
                Err(_) => {
                    self.wrong_type(value.span(), path, A_NUMBER, value.get_ref());
                    f64::NAN
                }
            },
            DeValue::Integer(i) => match i64::from_str_radix(i.as_str(), i.radix()) {
                Ok(v) => v as f64,
                Err(_) => {
                    let kind = SpecErrorKind::IntegerOutOfRange { found: literal() };
                    self.error(value.span(), path, kind);
                    f64::NAN
                }
            },
            other => {
                self.wrong_type(value.span(), path, A_NUMBER, other);
                f64::NAN
            }
        }
    }

    fn vec3(&mut self, value: &Value<'s>, path: &str) -> [f64; 3] {
        let DeValue::Array(items) = value.get_ref() else {
            self.wrong_type(value.span(), path, A_VEC3, value.get_ref());
            return [f64::NAN; 3];
        };
        if items.len() != 3 {
            let kind = SpecErrorKind::ArrayLength {
                expected: 3,
                found: items.len(),
            };
            self.error(value.span(), path, kind);
            return [f64::NAN; 3];
        }
        let mut v = [f64::NAN; 3];
        for (k, item) in items.iter().enumerate() {
            let item_path = format!("{path}[{k}]");
            self.spans.insert(&item_path, item.span());
            v[k] = self.number(item, &item_path);
        }
        v
    }

    fn wrong_type(
        &mut self,
        span: Range<usize>,
        path: &str,
        expected: &'static str,
        found: &DeValue,
    ) {
        let kind = SpecErrorKind::WrongType {
            expected,
            found: describe(found),
        };
        self.error(span, path, kind);
    }
}

/// Values a failed read stands in with; never seen by callers (see [`Reader`]).
trait Placeholder {
    fn placeholder() -> Self;
}

impl Placeholder for f64 {
    fn placeholder() -> Self {
        f64::NAN
    }
}

impl Placeholder for [f64; 3] {
    fn placeholder() -> Self {
        [f64::NAN; 3]
    }
}

impl Placeholder for String {
    fn placeholder() -> Self {
        String::new()
    }
}

impl Placeholder for PtoLawKind {
    fn placeholder() -> Self {
        PtoLawKind::Damper
    }
}

impl Placeholder for EulerSequence {
    fn placeholder() -> Self {
        EulerSequence::Zyx
    }
}

fn placeholder_model() -> ModelSection {
    ModelSection {
        name: String::new(),
        gravity: f64::NAN,
    }
}

/// What a value of the wrong type is, quoting at most [`crate::QUOTE_CHARS`] characters
/// of it.
fn describe(v: &DeValue) -> String {
    match v {
        DeValue::String(s) => {
            let shown = excerpt(s);
            match shown.strip_suffix('…') {
                // The ellipsis outside the quotes: it is not part of the string.
                Some(cut) if shown.len() < s.len() => format!("a string {cut:?}…"),
                _ => format!("a string {shown:?}"),
            }
        }
        DeValue::Integer(i) => format!("an integer {}", excerpt(&i.to_string())),
        DeValue::Float(x) => format!("a float {}", excerpt(x.as_str())),
        DeValue::Boolean(b) => format!("a boolean {b}"),
        DeValue::Datetime(d) => format!("a date-time {d}"),
        DeValue::Array(a) => format!("an array of {} elements", a.len()),
        DeValue::Table(_) => "a table".to_owned(),
    }
}

fn join(path: &str, key: &str) -> String {
    if path.is_empty() {
        key.to_owned()
    } else {
        format!("{path}.{key}")
    }
}

/// The valid name a typo most likely meant: at most a third of its letters off (at least
/// one), so `masss` suggests `mass` but `colour` suggests nothing.
fn closest(name: &str, allowed: &[&'static str]) -> Option<&'static str> {
    let most = |c: &str| (c.chars().count() / 3).max(1);
    // The distance is at least the difference in length (lower-casing only lengthens), so a
    // name longer than every valid one plus its allowance is not compared, nor even
    // lower-cased: the comparison allocates a table of the product of the lengths, which
    // for a 10 MB key is most of a gigabyte per valid name.
    let reach = allowed.iter().map(|c| c.chars().count() + most(c)).max()?;
    if name.chars().nth(reach).is_some() {
        return None;
    }
    let lower = name.to_lowercase();
    allowed
        .iter()
        .map(|&c| (strsim::damerau_levenshtein(&lower, c), c))
        .filter(|&(d, c)| d <= most(c))
        .min_by_key(|&(d, _)| d)
        .map(|(_, c)| c)
}
