//! One bad spec per rule: the error's kind, field path and position are asserted here, and
//! the rendered messages are compared with `tests/snapshots/errors.txt`
//! (`UPDATE_SNAPSHOTS=1 cargo test -p model-spec` rewrites it; review the diff).

use std::path::Path;

use model_spec::{Spec, SpecErrorKind as K};

/// A valid spec without comments, so that the line numbers below stay put.
const BASE: &str = r#"[model]
name = "test"
gravity = 9.81

[platform]
euler = "zyx"

[gimbal]
axis = [0.0, 0.0, 1.0]
r0 = [0.0, 0.0, 0.0]

[pto]
friction = 2000.0
damping = 0.0

[[body]]
name = "flywheel"
mass = 7439.0
inertia = [1303.88, 1113.04, 1113.04]
offset = [0.0, 0.0, 0.0]
spin = { axis = [1.0, 0.0, 0.0], rate = 100.0 }

[[body]]
name = "gimbal"
mass = 3969.0
inertia = [2852.39, 5320.31, 2525.21]
offset = [0.0, 0.0, 0.0]

[[body]]
name = "pendulum"
mass = 120.0
inertia = [2.725, 2.9, 0.625]
offset = [1.0, 0.0, 0.0]
"#;

/// A valid spec of the tree form, without comments: a free-pitching hull, two joints
/// (`inner` on `outer` on the platform) and a body on each of the platform and `inner`.
const TREE: &str = r#"[model]
name = "test"
gravity = 9.81

[platform]
euler = "zyx"
free = ["pitch"]

[platform.hull]
mass = 2.5e5
inertia = [3.0e6, 4.0e6, 5.0e6]
cog = [0.0, 0.0, -0.5]
stiffness = [0.0, 3.0e7, 0.0]
damping = [0.0, 1.0e6, 0.0]
added_inertia = [0.0, 2.0e6, 0.0]

[[joint]]
name = "outer"
parent = "platform"
axis = [1.0, 0.0, 0.0]
offset = [0.0, 0.0, 1.0]
friction = 100.0
damping = 50.0

[[joint]]
name = "inner"
parent = "outer"
axis = [0.0, 0.0, 1.0]
offset = [0.0, 0.0, 0.0]
friction = 200.0
damping = 0.0
locked = false

[[body]]
name = "flywheel"
frame = "inner"
mass = 7439.0
inertia = [1303.88, 1113.04, 1113.04]
offset = [0.0, 0.0, 0.0]
spin = { axis = [1.0, 0.0, 0.0], rate = 100.0 }

[[body]]
name = "ballast"
frame = "platform"
mass = 1000.0
inertia = [10.0, 10.0, 10.0]
offset = [0.0, 0.0, -2.0]
"#;

/// TREE's hull table, for the cases that remove it.
const TREE_HULL: &str = "[platform.hull]
mass = 2.5e5
inertia = [3.0e6, 4.0e6, 5.0e6]
cog = [0.0, 0.0, -0.5]
stiffness = [0.0, 3.0e7, 0.0]
damping = [0.0, 1.0e6, 0.0]
added_inertia = [0.0, 2.0e6, 0.0]

";

/// How a case turns BASE (or TREE) into a bad spec.
enum Edit {
    /// Replace the first occurrence (which must exist) of the first text by the second.
    Replace(&'static str, &'static str),
    /// Drop every `[[body]]` (line 16 on) and put the text before what is left, where a
    /// top-level key must go.
    Bodyless(&'static str),
    /// Replacements as [`Edit::Replace`], one after the other, in TREE.
    Tree(&'static [(&'static str, &'static str)]),
    /// A whole spec.
    Whole(&'static str),
}

struct Case {
    name: &'static str,
    edit: Edit,
    kind: fn(&K) -> bool,
    path: &'static str,
    line: usize,
    column: usize,
}

macro_rules! case {
    ($name:literal, $edit:expr, $kind:pat, $path:literal, $line:literal : $column:literal) => {
        Case {
            name: $name,
            edit: $edit,
            kind: |k| matches!(k, $kind),
            path: $path,
            line: $line,
            column: $column,
        }
    };
}

use Edit::{Bodyless, Replace, Tree, Whole};

fn cases() -> Vec<Case> {
    vec![
        // Syntax and types.
        case!("unterminated-string", Replace(r#""test""#, r#""test"#),
            K::Syntax { .. }, "", 2:13),
        case!("duplicate-key", Replace("damping = 0.0", "damping = 0.0\ndamping = 1.0"),
            K::Syntax { .. }, "", 15:1),
        case!("string-for-number", Replace("mass = 3969.0", r#"mass = "heavy""#),
            K::WrongType { .. }, "body[1].mass", 25:8),
        case!("bool-for-string", Replace(r#"name = "test""#, "name = true"),
            K::WrongType { .. }, "model.name", 2:8),
        case!("date-for-number", Replace("mass = 120.0", "mass = 1979-05-27"),
            K::WrongType { .. }, "body[2].mass", 31:8),
        case!("number-for-vector", Replace("axis = [0.0, 0.0, 1.0]", "axis = 1.0"),
            K::WrongType { .. }, "gimbal.axis", 9:8),
        case!("bool-in-vector", Replace("r0 = [0.0, 0.0, 0.0]", "r0 = [0.0, true, 0.0]"),
            K::WrongType { .. }, "gimbal.r0[1]", 10:12),
        case!("number-for-table", Replace("spin = { axis = [1.0, 0.0, 0.0], rate = 100.0 }", "spin = 100.0"),
            K::WrongType { .. }, "body[0].spin", 21:8),
        case!("body-not-array", Bodyless("body = 3\n"),
            K::WrongType { .. }, "body", 1:8),
        case!("short-vector", Replace("inertia = [2.725, 2.9, 0.625]", "inertia = [2.725, 2.9]"),
            K::ArrayLength { expected: 3, found: 2 }, "body[2].inertia", 32:11),
        case!("unknown-euler", Replace(r#"euler = "zyx""#, r#"euler = "xyz""#),
            K::UnknownVariant { .. }, "platform.euler", 6:9),
        // Keys.
        case!("misspelt-field", Replace("mass = 120.0", "masss = 120.0"),
            K::UnknownField { suggestion: Some("mass"), .. }, "body[2].masss", 31:1),
        case!("misspelt-section", Replace("[pto]", "[ptoo]"),
            K::UnknownField { suggestion: Some("pto"), .. }, "ptoo", 12:2),
        case!("misspelt-spin-key", Replace("rate = 100.0", "rat = 100.0"),
            K::UnknownField { suggestion: Some("rate"), .. }, "body[0].spin.rat", 21:34),
        case!("unknown-field", Replace("damping = 0.0", "damping = 0.0\ncolour = \"red\""),
            K::UnknownField { suggestion: None, .. }, "pto.colour", 15:1),
        // The PTO's torque law (legacy [pto]; [joint.pto] below).
        case!("pto-law-unknown", Replace("damping = 0.0", "damping = 0.0\nlaw = \"spring\""),
            K::UnknownVariant { .. }, "pto.law", 15:7),
        case!("pto-law-missing-stiffness", Replace("damping = 0.0", "damping = 0.0\nlaw = \"spring-damper\""),
            K::LawParameterMissing { law: "spring-damper", field: "stiffness" }, "pto", 12:1),
        case!("pto-law-unused-parameter", Replace("damping = 0.0", "damping = 0.0\nlaw = \"damper\"\nmax_power = 5e3"),
            K::LawParameterUnused { law: "damper", field: "max_power", .. }, "pto.max_power", 16:13),
        case!("pto-law-negative-limit", Replace("damping = 0.0", "damping = 0.0\nlaw = \"saturated\"\nmax_torque = -1"),
            K::NotPositive { .. }, "pto.max_torque", 16:14),
        case!("pto-latching-missing-hold", Replace("damping = 0.0", "damping = 0.0\nlaw = \"latching\""),
            K::LawParameterMissing { law: "latching", field: "latch_hold" }, "pto", 12:1),
        case!("pto-declutching-zero-time", Replace("damping = 0.0", "damping = 0.0\nlaw = \"declutching\"\ndeclutch_time = 0"),
            K::NotPositive { .. }, "pto.declutch_time", 16:17),
        case!("pto-parameter-without-law", Replace("damping = 0.0", "damping = 0.0\nstiffness = 3"),
            K::MissingField { field: "law", .. }, "pto.law", 12:1),
        case!("missing-field", Replace("gravity = 9.81\n", ""),
            K::MissingField { field: "gravity", .. }, "model.gravity", 1:1),
        case!("missing-spin-rate", Replace(", rate = 100.0 }", " }"),
            K::MissingField { field: "rate", .. }, "body[0].spin.rate", 21:8),
        case!("missing-section", Replace("[platform]\neuler = \"zyx\"\n", ""),
            K::MissingField { field: "platform", .. }, "platform", 1:1),
        // Numbers.
        case!("zero-gravity", Replace("gravity = 9.81", "gravity = 0.0"),
            K::NotPositive { .. }, "model.gravity", 3:11),
        case!("infinite-gravity", Replace("gravity = 9.81", "gravity = inf"),
            K::NotFinite { .. }, "model.gravity", 3:11),
        case!("nan-mass", Replace("mass = 7439.0", "mass = nan"),
            K::NotFinite { .. }, "body[0].mass", 18:8),
        case!("zero-mass", Replace("mass = 120.0", "mass = 0"),
            K::NotPositive { .. }, "body[2].mass", 31:8),
        case!("negative-inertia", Replace("[2.725, 2.9, 0.625]", "[2.725, -2.9, 0.625]"),
            K::NotPositive { .. }, "body[2].inertia[1]", 32:19),
        case!("triangle-inequality", Replace("[2.725, 2.9, 0.625]", "[1, 1, 5]"),
            K::TriangleInequality { found: [1.0, 1.0, 5.0] }, "body[2].inertia", 32:11),
        case!("nan-offset", Replace("offset = [1.0, 0.0, 0.0]", "offset = [nan, 0.0, 0.0]"),
            K::NotFinite { .. }, "body[2].offset[0]", 33:11),
        case!("infinite-r0", Replace("r0 = [0.0, 0.0, 0.0]", "r0 = [0.0, 0.0, -inf]"),
            K::NotFinite { .. }, "gimbal.r0[2]", 10:17),
        case!("negative-friction", Replace("friction = 2000.0", "friction = -1.0"),
            K::Negative { .. }, "pto.friction", 13:12),
        case!("nan-damping", Replace("damping = 0.0", "damping = nan"),
            K::NotFinite { .. }, "pto.damping", 14:11),
        // Integers beyond 64 bits, in every base, and floats beyond f64 (see also
        // `integers_in_every_base_within_64_bits_are_numbers`).
        case!("integer-too-large", Replace("mass = 120.0", "mass = 99999999999999999999999"),
            K::IntegerOutOfRange { .. }, "body[2].mass", 31:8),
        case!("integer-2-to-the-63", Replace("mass = 120.0", "mass = 9_223_372_036_854_775_808"),
            K::IntegerOutOfRange { .. }, "body[2].mass", 31:8),
        case!("negative-integer-too-large", Replace("friction = 2000.0", "friction = -9223372036854775809"),
            K::IntegerOutOfRange { .. }, "pto.friction", 13:12),
        case!("hex-too-large", Replace("mass = 120.0", "mass = 0x1fffffffffffffffff"),
            K::IntegerOutOfRange { .. }, "body[2].mass", 31:8),
        case!("hex-2-to-the-63", Replace("mass = 3969.0", "mass = 0x8000_0000_0000_0000"),
            K::IntegerOutOfRange { .. }, "body[1].mass", 25:8),
        case!("octal-too-large", Replace("[2.725, 2.9, 0.625]", "[2.725, 0o7777777777777777777777, 0.625]"),
            K::IntegerOutOfRange { .. }, "body[2].inertia[1]", 32:19),
        case!("binary-too-large", Replace("damping = 0.0",
            "damping = 0b10000000000000000000000000000000000000000000000000000000000000000"),
            K::IntegerOutOfRange { .. }, "pto.damping", 14:11),
        case!("float-too-large", Replace("gravity = 9.81", "gravity = 1e400"),
            K::FloatOutOfRange { .. }, "model.gravity", 3:11),
        case!("negative-float-too-large", Replace("r0 = [0.0, 0.0, 0.0]", "r0 = [0.0, -1.8e308, 0.0]"),
            K::FloatOutOfRange { .. }, "gimbal.r0[1]", 10:12),
        // Magnitudes beyond any harvester's (the bounds are in src/validate.rs).
        case!("huge-r0", Replace("r0 = [0.0, 0.0, 0.0]", "r0 = [1e200, 0, 0]"),
            K::TooLarge { limit: 1e4, .. }, "gimbal.r0[0]", 10:7),
        case!("long-offset", Replace("offset = [1.0, 0.0, 0.0]", "offset = [1.0, 0.0, -2e4]"),
            K::TooLarge { limit: 1e4, .. }, "body[2].offset[2]", 33:21),
        case!("huge-mass", Replace("mass = 7439.0", "mass = 1e10"),
            K::TooLarge { limit: 1e9, .. }, "body[0].mass", 18:8),
        case!("huge-inertia", Replace("[1303.88, 1113.04, 1113.04]", "[1e300, 1113.04, 1113.04]"),
            K::TooLarge { limit: 1e12, .. }, "body[0].inertia[0]", 19:12),
        case!("huge-spin-rate", Replace("rate = 100.0", "rate = 1e300"),
            K::TooLarge { limit: 1e5, .. }, "body[0].spin.rate", 21:41),
        case!("huge-reverse-spin-rate", Replace("rate = 100.0", "rate = -200_000"),
            K::TooLarge { limit: 1e5, .. }, "body[0].spin.rate", 21:41),
        case!("i64-max-damping", Replace("damping = 0.0", "damping = 9223372036854775807"),
            K::TooLarge { limit: 1e12, .. }, "pto.damping", 14:11),
        case!("huge-friction", Replace("friction = 2000.0", "friction = 0x7fff_ffff_ffff_ffff"),
            K::TooLarge { limit: 1e12, .. }, "pto.friction", 13:12),
        case!("huge-gravity", Replace("gravity = 9.81", "gravity = 100.5"),
            K::TooLarge { limit: 100.0, .. }, "model.gravity", 3:11),
        // Axes and spin.
        case!("long-gimbal-axis", Replace("axis = [0.0, 0.0, 1.0]", "axis = [0.0, 0.0, 2.0]"),
            K::NotUnit { .. }, "gimbal.axis", 9:8),
        case!("zero-gimbal-axis", Replace("axis = [0.0, 0.0, 1.0]", "axis = [0, 0, 0]"),
            K::NotUnit { .. }, "gimbal.axis", 9:8),
        case!("skew-spin-axis", Replace("axis = [1.0, 0.0, 0.0]", "axis = [1.0, 0.1, 0.0]"),
            K::NotUnit { .. }, "body[0].spin.axis", 21:17),
        case!("zero-spin-rate", Replace("rate = 100.0", "rate = 0.0"),
            K::ZeroSpinRate, "body[0].spin.rate", 21:41),
        case!("nan-spin-rate", Replace("rate = 100.0", "rate = nan"),
            K::NotFinite { .. }, "body[0].spin.rate", 21:41),
        case!("lopsided-flywheel", Replace("[1303.88, 1113.04, 1113.04]", "[1303.88, 1113.04, 1200.0]"),
            K::NotAxisymmetric { .. }, "body[0].inertia", 19:11),
        case!("spin-off-symmetry-axis", Replace("axis = [1.0, 0.0, 0.0]", "axis = [0.0, 0.0, 1.0]"),
            K::NotAxisymmetric { .. }, "body[0].inertia", 19:11),
        // Bodies.
        case!("duplicate-body-name", Replace(r#"name = "pendulum""#, r#"name = "gimbal""#),
            K::DuplicateBodyName { first: 1, .. }, "body[2].name", 30:8),
        case!("empty-body-name", Replace(r#"name = "flywheel""#, r#"name = """#),
            K::EmptyName { .. }, "body[0].name", 17:8),
        case!("no-bodies", Bodyless(""),
            K::NoBodies, "body", 1:1),
        case!("empty-body-list", Bodyless("body = []\n"),
            K::NoBodies, "body", 1:8),
        // The legacy form and [[joint]].
        case!("legacy-and-joint", Replace("[[body]]\nname = \"flywheel\"",
            "[[joint]]\nname = \"j\"\nparent = \"platform\"\naxis = [0, 0, 1]\noffset = [0, 0, 0]\n\
             friction = 0\ndamping = 0\n\n[[body]]\nname = \"flywheel\""),
            K::MixedJointForms { legacy: "gimbal" }, "gimbal", 8:1),
        case!("gimbal-without-pto", Replace("[pto]\nfriction = 2000.0\ndamping = 0.0\n", ""),
            K::LegacyIncomplete { found: "gimbal", missing: "pto" }, "gimbal", 8:1),
        case!("pto-without-gimbal", Replace("[gimbal]\naxis = [0.0, 0.0, 1.0]\nr0 = [0.0, 0.0, 0.0]\n", ""),
            K::LegacyIncomplete { found: "pto", missing: "gimbal" }, "pto", 9:1),
        case!("legacy-unknown-frame", Replace("name = \"pendulum\"", "name = \"pendulum\"\nframe = \"gimbl\""),
            K::UnknownFrame { suggestion: Some(_), .. }, "body[2].frame", 31:9),
        // Platform rotations and the hull.
        case!("unknown-rotation", Tree(&[("free = [\"pitch\"]", "free = [\"heave\"]")]),
            K::UnknownVariant { .. }, "platform.free[0]", 7:9),
        case!("repeated-rotation", Tree(&[("free = [\"pitch\"]", "free = [\"pitch\", \"roll\", \"pitch\"]")]),
            K::DuplicateRotation { name: "pitch", first: 0 }, "platform.free[2]", 7:26),
        case!("rotations-not-array", Tree(&[("free = [\"pitch\"]", "free = \"pitch\"")]),
            K::WrongType { .. }, "platform.free", 7:8),
        case!("free-without-hull", Tree(&[(TREE_HULL, "")]),
            K::HullRequired { .. }, "platform.hull", 5:1),
        case!("hull-without-free", Tree(&[("free = [\"pitch\"]\n", "")]),
            K::HullUnused, "platform.hull", 8:1),
        case!("hull-zero-mass", Tree(&[("mass = 2.5e5", "mass = 0")]),
            K::NotPositive { .. }, "platform.hull.mass", 10:8),
        case!("hull-huge-mass", Tree(&[("mass = 2.5e5", "mass = 2e9")]),
            K::TooLarge { limit: 1e9, .. }, "platform.hull.mass", 10:8),
        case!("hull-negative-inertia", Tree(&[("[3.0e6, 4.0e6, 5.0e6]", "[3.0e6, -4.0e6, 5.0e6]")]),
            K::Negative { .. }, "platform.hull.inertia[1]", 11:19),
        case!("hull-huge-inertia", Tree(&[("[3.0e6, 4.0e6, 5.0e6]", "[3.0e6, 4.0e6, 2e12]")]),
            K::TooLarge { limit: 1e12, .. }, "platform.hull.inertia[2]", 11:26),
        case!("hull-triangle-inequality", Tree(&[("[3.0e6, 4.0e6, 5.0e6]", "[1.0e6, 1.0e6, 5.0e6]")]),
            K::TriangleInequality { .. }, "platform.hull.inertia", 11:11),
        case!("hull-far-cog", Tree(&[("cog = [0.0, 0.0, -0.5]", "cog = [0.0, 0.0, -2e4]")]),
            K::TooLarge { limit: 1e4, .. }, "platform.hull.cog[2]", 12:18),
        case!("hull-negative-stiffness", Tree(&[("[0.0, 3.0e7, 0.0]", "[0.0, -3.0e7, 0.0]")]),
            K::Negative { .. }, "platform.hull.stiffness[1]", 13:19),
        case!("hull-huge-stiffness", Tree(&[("[0.0, 3.0e7, 0.0]", "[0.0, 3e12, 0.0]")]),
            K::TooLarge { limit: 1e12, .. }, "platform.hull.stiffness[1]", 13:19),
        case!("hull-nan-damping", Tree(&[("[0.0, 1.0e6, 0.0]", "[0.0, nan, 0.0]")]),
            K::NotFinite { .. }, "platform.hull.damping[1]", 14:17),
        case!("hull-huge-damping", Tree(&[("[0.0, 1.0e6, 0.0]", "[0.0, 1e13, 0.0]")]),
            K::TooLarge { limit: 1e12, .. }, "platform.hull.damping[1]", 14:17),
        case!("hull-negative-added-inertia", Tree(&[("[0.0, 2.0e6, 0.0]", "[-1.0, 2.0e6, 0.0]")]),
            K::Negative { .. }, "platform.hull.added_inertia[0]", 15:18),
        case!("hull-missing-field", Tree(&[("cog = [0.0, 0.0, -0.5]\n", "")]),
            K::MissingField { field: "cog", .. }, "platform.hull.cog", 9:1),
        case!("hydro-empty-stem", Tree(&[("added_inertia = [0.0, 2.0e6, 0.0]", "added_inertia = [0.0, 2.0e6, 0.0]\n[platform.hull.hydro]\nwamit = \"box\"\nulen = 1.0\nrho = 1025.0\ng = 9.81\nhst_weight_mass = 0.0\nhst_weight_cog_z = 0.0"), ("wamit = \"box\"", "wamit = \" \"")]),
            K::EmptyPath { .. }, "platform.hull.hydro.wamit", 17:9),
        case!("hydro-zero-rho", Tree(&[("added_inertia = [0.0, 2.0e6, 0.0]", "added_inertia = [0.0, 2.0e6, 0.0]\n[platform.hull.hydro]\nwamit = \"box\"\nulen = 1.0\nrho = 1025.0\ng = 9.81\nhst_weight_mass = 0.0\nhst_weight_cog_z = 0.0"), ("rho = 1025.0", "rho = 0.0")]),
            K::NotPositive { .. }, "platform.hull.hydro.rho", 19:7),
        case!("hydro-missing-g", Tree(&[("added_inertia = [0.0, 2.0e6, 0.0]", "added_inertia = [0.0, 2.0e6, 0.0]\n[platform.hull.hydro]\nwamit = \"box\"\nulen = 1.0\nrho = 1025.0\ng = 9.81\nhst_weight_mass = 0.0\nhst_weight_cog_z = 0.0"), ("g = 9.81\n", "")]),
            K::MissingField { field: "g", .. }, "platform.hull.hydro.g", 16:1),
        case!("hydro-misspelt-field", Tree(&[("added_inertia = [0.0, 2.0e6, 0.0]", "added_inertia = [0.0, 2.0e6, 0.0]\n[platform.hull.hydro]\nwamit = \"box\"\nulen = 1.0\nrho = 1025.0\ng = 9.81\nhst_weight_mass = 0.0\nhst_weight_cog_z = 0.0"), ("ulen =", "ulne =")]),
            K::UnknownField { suggestion: Some("ulen"), .. }, "platform.hull.hydro.ulne", 18:1),
        case!("hull-misspelt-field", Tree(&[("stiffness =", "stifness =")]),
            K::UnknownField { suggestion: Some("stiffness"), .. }, "platform.hull.stifness", 13:1),
        // Joints.
        case!("unknown-parent", Tree(&[("parent = \"outer\"", "parent = \"outr\"")]),
            K::UnknownParent { suggestion: Some(_), .. }, "joint[1].parent", 27:10),
        case!("unknown-parent-far-off", Tree(&[("parent = \"outer\"", "parent = \"hull\"")]),
            K::UnknownParent { suggestion: None, .. }, "joint[1].parent", 27:10),
        case!("parent-cycle", Tree(&[("parent = \"platform\"", "parent = \"inner\"")]),
            K::ParentCycle { .. }, "joint[0].parent", 19:10),
        case!("own-parent", Tree(&[("parent = \"outer\"", "parent = \"inner\"")]),
            K::ParentCycle { .. }, "joint[1].parent", 27:10),
        case!("duplicate-joint-name", Tree(&[("name = \"inner\"", "name = \"outer\"")]),
            K::DuplicateJointName { first: 0, .. }, "joint[1].name", 26:8),
        case!("joint-named-platform", Tree(&[("name = \"outer\"", "name = \"platform\"")]),
            K::ReservedJointName, "joint[0].name", 18:8),
        case!("empty-joint-name", Tree(&[("name = \"inner\"", "name = \" \"")]),
            K::EmptyName { what: "joint", .. }, "joint[1].name", 26:8),
        case!("joint-axis-not-unit", Tree(&[("axis = [1.0, 0.0, 0.0]", "axis = [1.0, 1.0, 0.0]")]),
            K::NotUnit { .. }, "joint[0].axis", 20:8),
        case!("joint-far-offset", Tree(&[("offset = [0.0, 0.0, 1.0]", "offset = [0.0, 0.0, 1e5]")]),
            K::TooLarge { limit: 1e4, .. }, "joint[0].offset[2]", 21:21),
        case!("joint-negative-friction", Tree(&[("friction = 100.0", "friction = -1")]),
            K::Negative { .. }, "joint[0].friction", 22:12),
        case!("joint-huge-damping", Tree(&[("damping = 50.0", "damping = 1e13")]),
            K::TooLarge { limit: 1e12, .. }, "joint[0].damping", 23:11),
        case!("joint-locked-not-boolean", Tree(&[("locked = false", "locked = \"no\"")]),
            K::WrongType { .. }, "joint[1].locked", 32:10),
        case!("joint-missing-parent", Tree(&[("parent = \"platform\"\n", "")]),
            K::MissingField { field: "parent", .. }, "joint[0].parent", 17:1),
        case!("joint-pto-law", Tree(&[("friction = 200.0", "friction = 200.0\npto = { law = \"rated\", stiffness = 1 }")]),
            K::LawParameterMissing { law: "rated", field: "max_power" }, "joint[1].pto", 31:7),
        case!("joint-misspelt-field", Tree(&[("friction = 200.0", "frction = 200.0")]),
            K::UnknownField { suggestion: Some("friction"), .. }, "joint[1].frction", 30:1),
        case!("nothing-moves", Tree(&[("free = [\"pitch\"]\n", ""), (TREE_HULL, ""),
            ("damping = 50.0", "damping = 50.0\nlocked = true"), ("locked = false", "locked = true")]),
            K::NothingMoves, "joint", 8:1),
        case!("no-joint-and-nothing-free", Whole("[model]\nname = \"x\"\ngravity = 9.81\n\n\
            [platform]\neuler = \"zyx\"\n\n[[body]]\nname = \"b\"\nframe = \"platform\"\nmass = 1\n\
            inertia = [1, 1, 1]\noffset = [0, 0, 0]\n"),
            K::NothingMoves, "joint", 1:1),
        case!("joint-carries-nothing", Tree(&[("frame = \"inner\"", "frame = \"platform\"")]),
            K::CarriesNothing { .. }, "joint[0].name", 18:8),
        case!("inner-joint-carries-nothing", Tree(&[("frame = \"inner\"", "frame = \"outer\"")]),
            K::CarriesNothing { .. }, "joint[1].name", 26:8),
        // Frames.
        case!("unknown-frame", Tree(&[("frame = \"inner\"", "frame = \"iner\"")]),
            K::UnknownFrame { suggestion: Some(_), .. }, "body[0].frame", 36:9),
        case!("frame-required", Tree(&[("frame = \"inner\"\n", "")]),
            K::FrameRequired { joints: 2 }, "body[0].frame", 34:1),
        case!("frame-not-string", Tree(&[("frame = \"inner\"", "frame = 1")]),
            K::WrongType { .. }, "body[0].frame", 36:9),
    ]
}

impl Edit {
    fn apply(&self, case: &str) -> String {
        match *self {
            Replace(from, to) => {
                assert!(BASE.contains(from), "{case}: `{from}` is not in BASE");
                BASE.replacen(from, to, 1)
            }
            Tree(edits) => {
                let mut src = TREE.to_owned();
                for (from, to) in edits {
                    assert!(src.contains(from), "{case}: `{from}` is not in TREE");
                    src = src.replacen(from, to, 1);
                }
                src
            }
            Whole(text) => text.to_owned(),
            Bodyless(prefix) => {
                let kept: String = BASE.lines().take(15).map(|l| format!("{l}\n")).collect();
                format!("{prefix}{kept}")
            }
        }
    }
}

const SNAPSHOT: &str = "tests/snapshots/errors.txt";

#[test]
fn the_base_spec_is_valid() {
    Spec::from_toml_str(BASE, "base.toml").unwrap();
    Spec::from_toml_str(TREE, "tree.toml").unwrap();
}

#[test]
fn each_bad_spec_is_rejected_with_its_kind_path_and_position() {
    let mut rendered = String::new();
    let mut failures = Vec::new();
    let cases = cases();
    for case in &cases {
        let origin = format!("bad/{}.toml", case.name);
        let src = case.edit.apply(case.name);
        let err = match Spec::from_toml_str(&src, &origin) {
            Ok(_) => {
                failures.push(format!("{}: accepted", case.name));
                continue;
            }
            Err(e) => e,
        };
        rendered.push_str(&format!("{err}\n"));
        let got = (err.path(), err.line(), err.column());
        let want = (case.path, Some(case.line), Some(case.column));
        if !(case.kind)(err.kind()) || got != want {
            failures.push(format!(
                "{}: got {got:?} {:?}, want {want:?}",
                case.name,
                err.kind()
            ));
        }
        assert_eq!(err.origin(), origin);
    }
    assert!(cases.len() >= 20);
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    check_snapshot(&rendered);
}

fn check_snapshot(rendered: &str) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(SNAPSHOT);
    if std::env::var_os("UPDATE_SNAPSHOTS").is_some_and(|v| v == "1") {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, rendered).unwrap();
        return;
    }
    let expected = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("{}: {e}; run with UPDATE_SNAPSHOTS=1", path.display()));
    if expected != rendered {
        let diff: Vec<String> = expected
            .lines()
            .zip(rendered.lines())
            .filter(|(a, b)| a != b)
            .map(|(a, b)| format!("- {a}\n+ {b}"))
            .collect();
        panic!(
            "{SNAPSHOT} differs ({} vs {} lines); rerun with UPDATE_SNAPSHOTS=1 if intended:\n{}",
            expected.lines().count(),
            rendered.lines().count(),
            diff.join("\n")
        );
    }
}

/// Every numeric field, and every component of the vector ones: `nan` and the infinities
/// (all TOML floats) are refused, naming that field, at the value.
#[test]
fn nan_and_infinity_are_refused_in_every_numeric_field() {
    // (text in BASE, the same with `{}` where the value goes, path, line, column)
    let fields = [
        ("gravity = 9.81", "gravity = {}", "model.gravity", 3, 11),
        (
            "axis = [0.0, 0.0, 1.0]",
            "axis = [0.0, {}, 1.0]",
            "gimbal.axis[1]",
            9,
            14,
        ),
        (
            "r0 = [0.0, 0.0, 0.0]",
            "r0 = [{}, 0.0, 0.0]",
            "gimbal.r0[0]",
            10,
            7,
        ),
        ("friction = 2000.0", "friction = {}", "pto.friction", 13, 12),
        ("damping = 0.0", "damping = {}", "pto.damping", 14, 11),
        ("mass = 7439.0", "mass = {}", "body[0].mass", 18, 8),
        (
            "inertia = [1303.88, 1113.04, 1113.04]",
            "inertia = [1303.88, 1113.04, {}]",
            "body[0].inertia[2]",
            19,
            30,
        ),
        (
            "offset = [0.0, 0.0, 0.0]",
            "offset = [0.0, {}, 0.0]",
            "body[0].offset[1]",
            20,
            16,
        ),
        (
            "axis = [1.0, 0.0, 0.0]",
            "axis = [{}, 0.0, 0.0]",
            "body[0].spin.axis[0]",
            21,
            18,
        ),
        ("rate = 100.0", "rate = {}", "body[0].spin.rate", 21, 41),
        ("mass = 120.0", "mass = {}", "body[2].mass", 31, 8),
        (
            "offset = [1.0, 0.0, 0.0]",
            "offset = [1.0, 0.0, {}]",
            "body[2].offset[2]",
            33,
            21,
        ),
    ];
    let mut failures = Vec::new();
    for (from, template, path, line, column) in fields {
        for (value, shown) in [
            ("nan", "NaN"),
            ("-nan", "NaN"),
            ("inf", "inf"),
            ("+inf", "inf"),
            ("-inf", "-inf"),
        ] {
            assert!(BASE.contains(from), "`{from}` is not in BASE");
            let src = BASE.replacen(from, &template.replace("{}", value), 1);
            let got = match Spec::from_toml_str(&src, "bad.toml") {
                Ok(_) => {
                    failures.push(format!("{path} = {value}: accepted"));
                    continue;
                }
                Err(e) => e,
            };
            let want = format!(
                "bad.toml:{line}:{column}: {path}: expected a finite number, found {shown}"
            );
            if !matches!(got.kind(), K::NotFinite { .. }) || got.to_string() != want {
                failures.push(format!("{path} = {value}: got `{got}`, want `{want}`"));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// TOML's other integer forms are numbers like decimal ones, as long as they fit in 64
/// bits (the out-of-range ones are in the table above).
#[test]
fn integers_in_every_base_within_64_bits_are_numbers() {
    let cases = [
        ("0x10", 16.0),
        ("0xFF", 255.0),
        ("0o17", 15.0),
        ("0b101", 5.0),
        ("1_000", 1000.0),
        ("+12", 12.0),
        ("0x3b9a_ca00", 1e9),
    ];
    for (text, value) in cases {
        let src = BASE.replacen("mass = 120.0", &format!("mass = {text}"), 1);
        let spec = Spec::from_toml_str(&src, "ok.toml").unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(spec.body[2].mass, value, "{text}");
    }
    let src = BASE.replacen("offset = [1.0, 0.0, 0.0]", "offset = [0b1, -0, 0o0]", 1);
    let spec = Spec::from_toml_str(&src, "ok.toml").unwrap();
    assert_eq!(spec.body[2].offset, [1.0, 0.0, 0.0]);
    // The largest and smallest i64 are read (and then refused by the bounds, not the reader).
    for extreme in [
        "9223372036854775807",
        "-9223372036854775808",
        "0x7fffffffffffffff",
    ] {
        let src = BASE.replacen("damping = 0.0", &format!("damping = {extreme}"), 1);
        let err = Spec::from_toml_str(&src, "bad.toml").unwrap_err();
        assert!(
            matches!(err.kind(), K::TooLarge { .. } | K::Negative { .. }),
            "{extreme}: {err}"
        );
    }
}

/// Every bound is inclusive: values at it are accepted, as are the bounds' negatives
/// where a quantity has a sign.
#[test]
fn values_at_the_bounds_are_accepted() {
    let edits = [
        ("gravity = 9.81", "gravity = 100"),
        ("r0 = [0.0, 0.0, 0.0]", "r0 = [1e4, -1e4, 0]"),
        ("friction = 2000.0", "friction = 1e12"),
        ("damping = 0.0", "damping = 1e12"),
        ("mass = 3969.0", "mass = 1e9"),
        ("[2852.39, 5320.31, 2525.21]", "[1e12, 1e12, 1e12]"),
        ("rate = 100.0", "rate = -1e5"),
        ("offset = [1.0, 0.0, 0.0]", "offset = [1e4, 0, -1e4]"),
    ];
    let mut src = BASE.to_owned();
    for (from, to) in edits {
        assert!(src.contains(from), "`{from}` is not in BASE");
        src = src.replacen(from, to, 1);
    }
    Spec::from_toml_str(&src, "bounds.toml").unwrap_or_else(|e| panic!("{e}"));
}

#[test]
fn a_missing_file_is_an_io_error_naming_the_path() {
    let err = Spec::from_path(Path::new("no/such/spec.toml")).unwrap_err();
    assert!(matches!(err.kind(), K::Io { .. }));
    assert_eq!(err.origin(), "no/such/spec.toml");
    assert_eq!(err.position(), None);
    assert!(
        err.to_string()
            .starts_with("no/such/spec.toml: expected a readable spec file")
    );
}

#[test]
fn a_spec_built_in_code_is_validated_without_a_position() {
    let mut spec = Spec::default_spec();
    spec.body[1].mass = -1.0;
    let err = spec.validate().unwrap_err();
    assert!(matches!(err.kind(), K::NotPositive { .. }));
    assert_eq!((err.path(), err.position()), ("body[1].mass", None));
    assert_eq!(
        err.to_string(),
        "<in-memory spec>: body[1].mass: expected a positive number, found -1"
    );
}

/// A joint may come before its parent in the file: the parents need only form a tree.
#[test]
fn a_parent_later_in_the_file_is_fine() {
    let outer = "[[joint]]\nname = \"outer\"\nparent = \"platform\"\naxis = [1.0, 0.0, 0.0]\n\
                 offset = [0.0, 0.0, 1.0]\nfriction = 100.0\ndamping = 50.0\n\n";
    assert!(TREE.contains(outer));
    let reordered =
        TREE.replacen(outer, "", 1)
            .replacen("[[body]]", &format!("{outer}[[body]]"), 1);
    let spec = Spec::from_toml_str(&reordered, "later.toml").unwrap_or_else(|e| panic!("{e}"));
    let names: Vec<&str> = spec.joint.iter().map(|j| j.name.as_str()).collect();
    assert_eq!(names, ["inner", "outer"], "file order is kept");
    assert_eq!(spec.joints_parents_first(), Some(vec![1, 0]));
    let coordinates: Vec<String> = spec.coordinates().into_iter().map(|c| c.name).collect();
    assert_eq!(coordinates, ["pitch", "inner", "outer"]);
}

/// What a file cannot express, a spec built in code can: those rules too have errors,
/// without a position, named by the spec's own paths.
#[test]
fn tree_rules_apply_to_a_spec_built_in_code() {
    use model_spec::{Hull, Rotation};
    let tree = Spec::from_toml_str(TREE, "tree.toml").unwrap();
    let hull = Hull {
        mass: 1.0,
        inertia: [1.0; 3],
        cog: [0.0; 3],
        stiffness: [0.0; 3],
        damping: [0.0; 3],
        added_inertia: [0.0; 3],
        hydro: None,
    };
    // (the spec, the path of its error, its kind)
    type Case = (Spec, &'static str, fn(&K) -> bool);
    let mut cases: Vec<Case> = Vec::new();
    let mut s = tree.clone();
    s.platform.free = vec![Rotation::Yaw, Rotation::Roll];
    cases.push((
        s,
        "platform.free",
        |k| matches!(k, K::UnsortedRotations { found } if found == "[yaw, roll]"),
    ));
    let mut s = tree.clone();
    s.platform.free = vec![Rotation::Pitch, Rotation::Pitch];
    cases.push((s, "platform.free", |k| {
        matches!(k, K::DuplicateRotation { first: 0, .. })
    }));
    let mut s = tree.clone();
    s.platform.hull = None;
    cases.push((s, "platform.hull", |k| matches!(k, K::HullRequired { .. })));
    let mut s = Spec::default_spec();
    s.platform.hull = Some(hull.clone());
    cases.push((s, "platform.hull", |k| matches!(k, K::HullUnused)));
    // The default spec's joint is joint[0] in code, whatever its file's form.
    let mut s = Spec::default_spec();
    s.joint[0].offset[1] = f64::NAN;
    cases.push((s, "joint[0].offset[1]", |k| {
        matches!(k, K::NotFinite { .. })
    }));
    let mut s = Spec::default_spec();
    s.joint[0].friction = -2.0;
    cases.push((s, "joint[0].friction", |k| matches!(k, K::Negative { .. })));
    let mut s = Spec::default_spec();
    s.joint[0].locked = true;
    cases.push((s, "joint", |k| matches!(k, K::NothingMoves)));
    let mut s = Spec::default_spec();
    s.body[1].frame = String::new();
    cases.push((
        s,
        "body[1].frame",
        |k| matches!(k, K::UnknownFrame { found, suggestion: None } if found.is_empty()),
    ));
    for (spec, path, kind) in cases {
        let err = spec.validate().expect_err(path);
        assert!(kind(err.kind()), "{path}: {err}");
        assert_eq!((err.path(), err.position()), (path, None), "{err}");
    }
    tree.validate().unwrap();
}

/// `nan` and the infinities in the tree form's own numeric fields, as in BASE's.
#[test]
fn nan_and_infinity_are_refused_in_every_tree_field() {
    let fields = [
        ("mass = 2.5e5", "mass = {}", "platform.hull.mass"),
        (
            "inertia = [3.0e6,",
            "inertia = [{},",
            "platform.hull.inertia[0]",
        ),
        ("cog = [0.0,", "cog = [{},", "platform.hull.cog[0]"),
        (
            "stiffness = [0.0,",
            "stiffness = [{},",
            "platform.hull.stiffness[0]",
        ),
        (
            "damping = [0.0,",
            "damping = [{},",
            "platform.hull.damping[0]",
        ),
        (
            "added_inertia = [0.0,",
            "added_inertia = [{},",
            "platform.hull.added_inertia[0]",
        ),
        ("axis = [1.0,", "axis = [{},", "joint[0].axis[0]"),
        (
            "offset = [0.0, 0.0, 1.0]",
            "offset = [{}, 0.0, 1.0]",
            "joint[0].offset[0]",
        ),
        ("friction = 100.0", "friction = {}", "joint[0].friction"),
        ("damping = 50.0", "damping = {}", "joint[0].damping"),
    ];
    for (from, template, path) in fields {
        for value in ["nan", "inf", "-inf"] {
            assert!(TREE.contains(from), "`{from}` is not in TREE");
            let src = TREE.replacen(from, &template.replace("{}", value), 1);
            let err = Spec::from_toml_str(&src, "bad.toml").expect_err(path);
            assert!(matches!(err.kind(), K::NotFinite { .. }), "{path}: {err}");
            assert_eq!(err.path(), path);
        }
    }
}

/// The hull's bounds are inclusive, its inertias and coefficients may be 0, and a thin
/// hull sits on the triangle inequality.
#[test]
fn hull_values_at_the_bounds_are_accepted() {
    let edits = [
        ("mass = 2.5e5", "mass = 1e9"),
        ("[3.0e6, 4.0e6, 5.0e6]", "[0, 1e12, 1e12]"),
        ("cog = [0.0, 0.0, -0.5]", "cog = [1e4, -1e4, 0]"),
        ("[0.0, 3.0e7, 0.0]", "[1e12, 0, 1e12]"),
        ("[0.0, 1.0e6, 0.0]", "[1e12, 1e12, 0]"),
        ("[0.0, 2.0e6, 0.0]", "[0, 0, 1e12]"),
    ];
    let mut src = TREE.to_owned();
    for (from, to) in edits {
        assert!(src.contains(from), "`{from}` is not in TREE");
        src = src.replacen(from, to, 1);
    }
    let spec = Spec::from_toml_str(&src, "bounds.toml").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(spec.platform.hull.unwrap().inertia, [0.0, 1e12, 1e12]);
}
