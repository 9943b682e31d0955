//! The shipped specs: they load, they hold the paper's numbers (docs/equations.md §5), and they round-trip.

use std::path::{Path, PathBuf};

use model_spec::{
    DEFAULT_SPEC_PATH, DEFAULT_SPEC_TOML, EulerSequence, Hull, Joint, PtoControl, PtoLawKind,
    Rotation, Spec, Spin,
};

fn specs_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("specs")
}

fn shipped_specs() -> Vec<PathBuf> {
    let mut paths: Vec<PathBuf> = std::fs::read_dir(specs_dir())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    paths.sort();
    paths
}

#[test]
fn every_shipped_spec_loads_and_validates() {
    let paths = shipped_specs();
    let names: Vec<_> = paths.iter().map(|p| p.file_name().unwrap()).collect();
    assert!(names.contains(&"horizontal-flywheel.toml".as_ref()));
    assert!(names.contains(&"vertical-flywheel.toml".as_ref()));
    for tree in ["twin-gyro.toml", "hull-pitch.toml", "gyro-2dof.toml"] {
        assert!(names.contains(&tree.as_ref()), "{tree} is shipped");
    }
    for path in &paths {
        let spec = Spec::from_path(path).unwrap_or_else(|e| panic!("{e}"));
        spec.validate().unwrap();
        assert_eq!(
            Some(spec.model.name.as_str()),
            path.file_stem().and_then(|s| s.to_str()),
            "a spec's model name is its file name"
        );
    }
}

#[test]
fn the_default_path_and_the_embedded_text_agree() {
    let workspace = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap();
    let on_disk = std::fs::read_to_string(workspace.join(DEFAULT_SPEC_PATH)).unwrap();
    assert_eq!(on_disk, DEFAULT_SPEC_TOML);
    assert_eq!(
        Spec::default_spec(),
        Spec::from_path(&workspace.join(DEFAULT_SPEC_PATH)).unwrap()
    );
}

#[test]
fn the_default_spec_holds_the_papers_table_1() {
    let s = Spec::default_spec();
    assert_eq!(s.model.name, "horizontal-flywheel");
    assert_eq!(s.model.gravity, 9.81);
    assert_eq!(s.platform.euler, EulerSequence::Zyx);
    assert!(s.platform.free.is_empty() && s.platform.hull.is_none());
    // The legacy [gimbal] + [pto] is one joint on the platform.
    assert_eq!(
        s.joint,
        [Joint {
            name: "gimbal".to_owned(),
            parent: "platform".to_owned(),
            axis: [0.0, 0.0, 1.0],
            offset: [0.0, 0.0, 0.0],
            friction: 2000.0,
            damping: 0.0,
            locked: false,
            control: None,
        }]
    );
    assert!(s.is_single_gimbal());
    assert!(s.body.iter().all(|b| b.frame == "gimbal"));
    let bodies: Vec<_> = s
        .body
        .iter()
        .map(|b| (b.name.as_str(), b.mass, b.inertia, b.offset, b.spin.clone()))
        .collect();
    let spin = Spin {
        axis: [1.0, 0.0, 0.0],
        rate: 100.0,
    };
    assert_eq!(
        bodies,
        [
            (
                "flywheel",
                7439.0,
                [1303.88, 1113.04, 1113.04],
                [0.0; 3],
                Some(spin)
            ),
            (
                "gimbal",
                3969.0,
                [2852.39, 5320.31, 2525.21],
                [0.0; 3],
                None
            ),
            (
                "pendulum",
                120.0,
                [2.725, 2.9, 0.625],
                [1.0, 0.0, 0.0],
                None
            ),
        ]
    );
}

#[test]
fn the_vertical_spec_spins_about_z_and_precesses_about_a_horizontal_axis() {
    let s = Spec::from_path(&specs_dir().join("vertical-flywheel.toml")).unwrap();
    assert_eq!(s.single_gimbal().unwrap().axis, [0.0, 1.0, 0.0]);
    let flywheel = &s.body[0];
    assert_eq!(flywheel.spin.as_ref().unwrap().axis, [0.0, 0.0, 1.0]);
    assert_eq!(flywheel.inertia[0], flywheel.inertia[1]);
    let pendulum = s.body.iter().find(|b| b.name == "pendulum").unwrap();
    assert!(pendulum.offset[2] < 0.0);
}

fn coordinate_names(s: &Spec) -> Vec<String> {
    s.coordinates().into_iter().map(|c| c.name).collect()
}

#[test]
fn the_twin_spec_is_two_mirrored_units_on_the_platform() {
    let s = Spec::from_path(&specs_dir().join("twin-gyro.toml")).unwrap();
    assert!(!s.is_single_gimbal());
    assert_eq!(coordinate_names(&s), ["gimbal_a", "gimbal_b"]);
    let (a, b) = (&s.joint[0], &s.joint[1]);
    assert_eq!((a.axis, b.axis), ([0.0, 0.0, 1.0], [0.0, 0.0, 1.0]));
    assert_eq!((a.offset, b.offset), ([0.0, 3.0, 0.0], [0.0, -3.0, 0.0]));
    assert!(s.joint.iter().all(|j| j.parent == "platform"));
    let default = Spec::default_spec();
    for (joint, rate) in [("gimbal_a", 100.0), ("gimbal_b", -100.0)] {
        let unit: Vec<_> = s.bodies_on(joint).collect();
        assert_eq!(unit.len(), 3, "{joint}");
        for (body, paper) in unit.iter().zip(&default.body) {
            assert_eq!(
                (body.mass, body.inertia, body.offset),
                (paper.mass, paper.inertia, paper.offset)
            );
        }
        let spin = unit[0].spin.as_ref().unwrap();
        assert_eq!((spin.axis, spin.rate), ([1.0, 0.0, 0.0], rate));
    }
}

#[test]
fn the_hull_spec_is_a_box_of_iswec_size_free_in_pitch() {
    let s = Spec::from_path(&specs_dir().join("hull-pitch.toml")).unwrap();
    assert_eq!(s.platform.free, [Rotation::Pitch]);
    assert_eq!(coordinate_names(&s), ["pitch", "gimbal"]);
    let hull = s.platform.hull.as_ref().unwrap();
    let (rho, g, l, b, t) = (1025.0, s.model.gravity, 15.0, 8.0, 3.2);
    let unit: f64 = s.body.iter().map(|b| b.mass).sum();
    assert_eq!(unit, 11_528.0);
    assert!((hull.mass + unit - rho * l * b * t).abs() < 1e-6);
    // A uniform box L × B × T of the hull's mass, to the 4 figures written.
    let box_inertia = [
        hull.mass * (b * b + t * t) / 12.0,
        hull.mass * (l * l + t * t) / 12.0,
        hull.mass * (l * l + b * b) / 12.0,
    ];
    for (k, (written, exact)) in hull.inertia.iter().zip(box_inertia).enumerate() {
        assert!((written / exact - 1.0).abs() < 1e-3, "{k}");
    }
    assert_eq!(hull.stiffness[1], rho * g * b * l.powi(3) / 12.0);
    assert!((hull.added_inertia[1] / (0.3 * hull.inertia[1]) - 1.0).abs() < 1e-3);
    let inertia = hull.inertia[1] + hull.added_inertia[1];
    let zeta = hull.damping[1] / (2.0 * (hull.stiffness[1] * inertia).sqrt());
    assert!((zeta - 0.05).abs() < 1e-3, "{zeta}");
    for k in [0, 2] {
        assert_eq!(
            (hull.stiffness[k], hull.damping[k], hull.added_inertia[k]),
            (0.0, 0.0, 0.0)
        );
    }
    // The unit is the default's, on one joint on the platform.
    let default = Spec::default_spec();
    assert_eq!(s.joint, default.joint);
    assert_eq!(s.body, default.body);
}

#[test]
fn the_2dof_spec_is_a_gimbal_in_a_gimbal_with_perpendicular_axes() {
    let s = Spec::from_path(&specs_dir().join("gyro-2dof.toml")).unwrap();
    assert_eq!(coordinate_names(&s), ["outer", "inner"]);
    assert_eq!(
        (s.joint[0].parent.as_str(), s.joint[1].parent.as_str()),
        ("platform", "outer")
    );
    let flywheel = s.bodies_on("inner").find(|b| b.spin.is_some()).unwrap();
    let spin = flywheel.spin.as_ref().unwrap().axis;
    let dot = |u: [f64; 3], v: [f64; 3]| u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
    let (outer, inner) = (s.joint[0].axis, s.joint[1].axis);
    assert_eq!(
        (dot(outer, inner), dot(outer, spin), dot(inner, spin)),
        (0.0, 0.0, 0.0)
    );
    assert_eq!(spin, [0.0, 0.0, 1.0]);
    let pendulum = s.body.iter().find(|b| b.name == "pendulum").unwrap();
    assert_eq!(
        (pendulum.frame.as_str(), pendulum.offset[2]),
        ("inner", -1.0)
    );
}

#[test]
fn specs_round_trip_through_to_toml_string() {
    let mut specs: Vec<Spec> = shipped_specs()
        .iter()
        .map(|p| Spec::from_path(p).unwrap())
        .collect();
    // Floats without a short decimal form, and an oblique spin axis.
    let mut awkward = Spec::default_spec();
    let s = std::f64::consts::FRAC_1_SQRT_2;
    awkward.body[2].offset = [0.1 + 0.2, -1e-300, 1.0 / 7.0 * 1e3];
    awkward.body[2].inertia = [1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0];
    awkward.body[2].spin = Some(Spin {
        axis: [s, s, 0.0],
        rate: -7.25,
    });
    awkward.body[1].name = "quoted \"name\" \\ with ünïcode".to_owned();
    awkward.validate().unwrap();
    specs.push(awkward);
    // A tree: free rotations with a hull, a locked joint on the gimbal, bodies on it and
    // on the platform.
    let mut tree = Spec::default_spec();
    let mut inner = tree.joint[0].clone();
    inner.name = "inner".to_owned();
    inner.parent = "gimbal".to_owned();
    inner.axis = [1.0, 0.0, 0.0];
    inner.locked = true;
    tree.joint.push(inner);
    tree.body[1].frame = "inner".to_owned();
    tree.body[2].frame = "platform".to_owned();
    tree.platform.free = vec![Rotation::Roll, Rotation::Yaw];
    tree.platform.hull = Some(Hull {
        mass: 1e5,
        inertia: [1e6, 2e6, 2.5e6],
        cog: [0.0, 0.1, -0.7],
        stiffness: [1e7, 0.0, 0.0],
        damping: [1e5, 0.0, 3.0],
        added_inertia: [2e5, 0.0, 1.0 / 3.0],
        hydro: None,
    });
    tree.validate().unwrap();
    specs.push(tree);
    // A PTO torque law (written as [joint.pto]).
    let mut reactive = Spec::default_spec();
    reactive.joint[0].control = Some(PtoControl {
        law: PtoLawKind::Saturated,
        stiffness: Some(-2.5e4),
        max_torque: Some(8e3),
        max_power: None,
        coulomb_torque: None,
        coulomb_rate: None,
        latch_hold: None,
        declutch_time: None,
        mppt_window: None,
        mppt_step: None,
        mppt_shrink: None,
    });
    reactive.validate().unwrap();
    specs.push(reactive);
    for spec in specs {
        let text = spec.to_toml_string();
        let back =
            Spec::from_toml_str(&text, "round-trip.toml").unwrap_or_else(|e| panic!("{e}\n{text}"));
        assert_eq!(back, spec, "{text}");
        // Written in the tree form, whatever the form read.
        assert!(
            text.contains("[[joint]]") && !text.contains("[gimbal]"),
            "{text}"
        );
    }
}

#[test]
fn no_prefix_or_single_deletion_of_the_default_spec_panics() {
    let src = DEFAULT_SPEC_TOML;
    let boundaries: Vec<usize> = src.char_indices().map(|(i, _)| i).collect();
    for &i in &boundaries {
        let prefix = &src[..i];
        if let Err(e) = Spec::from_toml_str(prefix, "prefix.toml") {
            assert!(e.line().unwrap_or(1) <= prefix.lines().count() + 1, "{e}");
        }
        let next = src[i..].chars().next().map_or(0, char::len_utf8);
        let deleted = format!("{}{}", &src[..i], &src[i + next..]);
        let _ = Spec::from_toml_str(&deleted, "deleted.toml");
    }
}

#[test]
fn the_legacy_pto_table_carries_the_torque_law() {
    let src = DEFAULT_SPEC_TOML.replacen(
        "[pto]\n",
        "[pto]\nlaw = \"spring-damper\"\nstiffness = -1.5e4\n",
        1,
    );
    let spec = Spec::from_toml_str(&src, "law.toml").unwrap();
    let c = spec.joint[0].control.as_ref().unwrap();
    assert_eq!(
        (c.law, c.stiffness),
        (PtoLawKind::SpringDamper, Some(-1.5e4))
    );
    assert_eq!(c.law.name(), "spring-damper");
    assert!(Spec::default_spec().joint[0].control.is_none());
}
