//! Non-finite constants never reach generated code: a spec whose numbers overflow f64
//! when the derivation folds them together is an error naming the spec field.
//!
//! The specs here are built in code, not read from TOML, so that `model-spec`'s own
//! bounds (which may refuse such numbers earlier) cannot stand in for the engine's check.

use codegen::emit::{SpecSource, generate};
use codegen::mechanics::{Flavour, spec_numbers};
use codegen::models::derive_flavour;
use codegen::{DeriveError, Stage, derive};
use model_spec::Spec;

fn shipped_specs() -> Vec<(String, Spec)> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../model-spec/specs");
    let mut specs: Vec<(String, Spec)> = std::fs::read_dir(&dir)
        .expect("the specs directory")
        .map(|e| e.expect("a directory entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .map(|p| {
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            (name, Spec::from_path(&p).expect("a shipped spec loads"))
        })
        .collect();
    specs.sort_by(|a, b| a.0.cmp(&b.0));
    assert!(specs.len() >= 2, "found only {specs:?}");
    specs
}

/// The words of generated code that would mean a non-finite number in it.
fn non_finite_words(text: &str) -> Vec<&str> {
    text.split(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
        .filter(|w| matches!(*w, "INFINITY" | "NEG_INFINITY" | "NAN" | "inf" | "NaN"))
        .collect()
}

fn spec_with(set: impl FnOnce(&mut Spec)) -> Spec {
    let mut spec = Spec::default_spec();
    set(&mut spec);
    spec
}

#[test]
fn an_overflowing_r0_fails_the_derivation_naming_the_gimbal_offset() {
    let spec = spec_with(|s| s.joint[0].offset = [1e200, 0.0, 0.0]);
    let err = derive(&spec).err().expect("r0 = 1e200 must not derive");
    let DeriveError::NonFinite {
        flavour,
        stage,
        fields,
        ..
    } = &err
    else {
        panic!("expected a non-finite constant, found {err:?}");
    };
    assert_eq!(*flavour, Flavour::Specialised);
    assert_eq!(*stage, Stage::EquationOfMotion);
    let paths: Vec<&str> = fields.iter().map(|f| f.path.as_str()).collect();
    assert_eq!(paths, ["joint[0].offset[0]"], "{err}");
    assert_eq!(fields[0].parameter.as_deref(), Some("r0_x"));
    let message = err.to_string();
    for part in [
        "specialised",
        "equation of motion",
        "joint[0].offset[0] = 1e200",
        "r0_x",
    ] {
        assert!(message.contains(part), "`{part}` missing from: {message}");
    }
    // Generation is the same derivation: it emits nothing.
    let source = SpecSource::new("big-r0.toml", b"");
    assert_eq!(generate(&spec, &source).err(), Some(err));
}

/// Each spec number in turn made huge: the derivation either succeeds with finite
/// generated code, or fails naming that number's field.
#[test]
fn every_spec_number_that_overflows_is_named() {
    let base = Spec::default_spec();
    let count = spec_numbers(&base).len();
    let mut failed = Vec::new();
    for i in 0..count {
        let (path, _) = spec_numbers(&base)[i].clone();
        let mut spec = base.clone();
        set_number(&mut spec, &path, 1e200);
        match generate(&spec, &SpecSource::new("huge.toml", b"")) {
            Ok((files, _)) => {
                for f in files {
                    let words = non_finite_words(&f.contents);
                    assert!(words.is_empty(), "{path} = 1e200: {}: {words:?}", f.name);
                }
            }
            Err(err) => {
                failed.push(path.clone());
                assert!(
                    matches!(err, DeriveError::NonFinite { .. }),
                    "{path} = 1e200: expected a non-finite constant, found {err}"
                );
                assert!(err.to_string().contains(&path), "{path} not named: {err}");
            }
        }
    }
    // Not vacuous: both ways of tracing are exercised, through a parameter (r0, the
    // bodies' offsets) and by value (the gimbal axis, which is structure).
    for prefix in ["joint[0].offset[0]", "body[", "joint[0].axis["] {
        assert!(
            failed.iter().any(|p| p.starts_with(prefix)),
            "no {prefix}… among the failures {failed:?}"
        );
    }
}

/// Sets the number at `path` (as [`spec_numbers`] names it).
fn set_number(spec: &mut Spec, path: &str, value: f64) {
    let index = |s: &str| -> usize {
        let open = s.find('[').unwrap() + 1;
        s[open..open + s[open..].find(']').unwrap()]
            .parse()
            .unwrap()
    };
    // (`body` or `joint`, its index) and the field within it.
    let (head, field) = match path.split_once("].") {
        Some((head, field)) => {
            let table = &head[..head.find('[').unwrap()];
            (Some((table, index(&format!("{head}]")))), field)
        }
        None => (None, path),
    };
    let slot: &mut f64 = match (head, field.split('[').next().unwrap()) {
        (None, "model.gravity") => &mut spec.model.gravity,
        (Some(("joint", j)), "friction") => &mut spec.joint[j].friction,
        (Some(("joint", j)), "axis") => &mut spec.joint[j].axis[index(field)],
        (Some(("joint", j)), "offset") => &mut spec.joint[j].offset[index(field)],
        (Some(("body", i)), "mass") => &mut spec.body[i].mass,
        (Some(("body", i)), "inertia") => &mut spec.body[i].inertia[index(field)],
        (Some(("body", i)), "offset") => &mut spec.body[i].offset[index(field)],
        (Some(("body", i)), "spin.rate") => &mut spec.body[i].spin.as_mut().unwrap().rate,
        (Some(("body", i)), "spin.axis") => {
            &mut spec.body[i].spin.as_mut().unwrap().axis[index(field)]
        }
        _ => panic!("no spec number at {path}"),
    };
    *slot = value;
}

#[test]
fn a_nan_or_infinite_spec_number_is_refused_naming_its_field() {
    for (value, shown) in [(f64::NAN, "NaN"), (f64::INFINITY, "inf")] {
        let spec = spec_with(|s| s.body[1].inertia[2] = value);
        for flavour in [Flavour::Specialised, Flavour::Parametric] {
            let err = derive_flavour(&spec, flavour).err().expect("refused");
            assert_eq!(
                err.to_string(),
                format!("spec field body[1].inertia[2] is {shown}, expected a finite number")
            );
        }
    }
}

/// The shipped specs of the one-joint case generate; the others (a tree of joints, a free
/// hull) are refused, as the derivation handles one gimbal on a prescribed platform only.
#[test]
fn the_shipped_specs_generate_no_non_finite_literal() {
    let (single, other): (Vec<_>, Vec<_>) = shipped_specs()
        .into_iter()
        .partition(|(_, spec)| spec.is_single_gimbal());
    assert!(
        single.len() >= 2 && other.len() >= 3,
        "{single:?} {other:?}"
    );
    for (name, spec) in other {
        let err = generate(&spec, &SpecSource::new(&name, b""))
            .err()
            .unwrap_or_else(|| panic!("{name} generated"));
        assert!(
            matches!(err, DeriveError::Unsupported(_)),
            "{name}: {err:?}"
        );
        assert!(
            err.to_string().starts_with(
                "expected a single gimbal on a prescribed platform (multi-DoF derivation is \
                 not implemented yet), found "
            ),
            "{name}: {err}"
        );
    }
    for (name, spec) in single {
        let (files, _) = generate(&spec, &SpecSource::new(&name, b"")).expect("generates");
        assert_eq!(files.len(), 6);
        for f in files {
            let words = non_finite_words(&f.contents);
            assert!(words.is_empty(), "{name}: {}: {words:?}", f.name);
        }
    }
}

#[test]
fn the_word_scan_sees_what_it_looks_for() {
    assert_eq!(
        non_finite_words("let t0 = f64::INFINITY * x; 1.0/f64::NAN"),
        ["INFINITY", "NAN"]
    );
    assert!(non_finite_words("let inflow = infinity_ratio; // NANO").is_empty());
}
