//! The "developer changes the geometry" workflow, end to end: derive and emit the
//! equations of another spec into a temporary crate, build it, and check the compiled
//! code against route 2 of the derivation (plain Lagrange) at random points.

use codegen::check::{Rng, random_point};
use codegen::emit::{SpecSource, generate};
use codegen::expr::Evaluator;
use codegen::mechanics::Flavour;
use codegen::models::derive_flavour;
use model_spec::Spec;
use std::io::Write;
use std::path::Path;
use std::process::{Command, Stdio};
use tests::{read, workspace_root};

/// The temporary crate's program: reads points (ε, ε̇, 9 platform values, c_PTO) from
/// stdin and prints ε̈ of the generated full model in both flavours, the parametric one
/// with the numbers of the spec file given as argument.
const MAIN_RS: &str = r#"
mod model {
    pub use gyro_engine::model::*;
}
mod equations {
    pub use gyro_engine::equations::*;
}
mod series {
    pub use gyro_engine::series::*;
}
#[rustfmt::skip]
#[allow(dead_code)]
mod generated;

use generated::{full, Params};
use std::io::BufRead;

fn main() {
    let path = std::env::args().nth(1).expect("spec path");
    let spec = model_spec::Spec::from_path(std::path::Path::new(&path)).expect("spec");
    assert_eq!(spec.structure_fingerprint(), generated::STRUCTURE);
    let k = full::Constants::new(&Params::from_spec(&spec));
    for line in std::io::stdin().lock().lines() {
        let v: Vec<f64> = line.unwrap().split_whitespace().map(|x| x.parse().unwrap()).collect();
        let m = model::PlatformMotion {
            angle: [v[2], v[3], v[4]],
            rate: [v[5], v[6], v[7]],
            accel: [v[8], v[9], v[10]],
        };
        let s = full::eps_ddot(v[0], v[1], &m, v[11]);
        let p = full::eps_ddot_parametric(&k, v[0], v[1], &m, v[11]);
        println!("{s:e} {p:e}");
    }
}
"#;

fn check_geometry(spec_rel: &str, spec_text: &str, crate_dir: &Path) {
    let spec = Spec::from_toml_str(spec_text, spec_rel).unwrap();
    let (files, _) = generate(&spec, &SpecSource::new(spec_rel, spec_text.as_bytes())).unwrap();
    let src = crate_dir.join("src");
    std::fs::create_dir_all(src.join("generated")).unwrap();
    for f in &files {
        std::fs::write(src.join("generated").join(&f.name), &f.contents).unwrap();
    }
    std::fs::write(src.join("main.rs"), MAIN_RS).unwrap();
    let root = workspace_root();
    let manifest = format!(
        "[package]\nname = \"regen-check\"\nversion = \"0.0.0\"\nedition = \"2024\"\n\n\
         [dependencies]\ngyro-engine = {{ path = {:?} }}\nmodel-spec = {{ path = {:?} }}\n\n\
         [workspace]\n\n[profile.dev]\ndebug = false\n",
        root.join("gyro-engine"),
        root.join("model-spec")
    );
    std::fs::write(crate_dir.join("Cargo.toml"), manifest).unwrap();
    // The workspace's lock file pins the same versions, so the build needs no network.
    std::fs::write(crate_dir.join("Cargo.lock"), read("Cargo.lock")).unwrap();
    let spec_file = crate_dir.join("spec.toml");
    std::fs::write(&spec_file, spec_text).unwrap();
    // A target directory of its own, kept between runs so the dependencies build once.
    let target = root.join("target").join("regen-check");
    let status = Command::new(env!("CARGO"))
        .args(["build", "--quiet", "--offline", "--manifest-path"])
        .arg(crate_dir.join("Cargo.toml"))
        .env("CARGO_TARGET_DIR", &target)
        // No incremental cache: it is written once and would double the directory's size.
        .env("CARGO_INCREMENTAL", "0")
        .status()
        .expect("cargo runs");
    assert!(
        status.success(),
        "the regenerated crate for {spec_rel} does not build"
    );

    // Reference: route 2 of the derivation, at random points.
    let mut d = derive_flavour(&spec, Flavour::Specialised).unwrap();
    let route2 = d.plain_lagrange().eps_ddot;
    let sys = &d.system;
    let ev = Evaluator::new(&sys.pool, &[route2]);
    let mut rng = Rng::new(11);
    let mut input = String::new();
    let mut want = Vec::new();
    for _ in 0..1000 {
        let v = random_point(sys, &mut rng);
        let get = |e| v[sys.pool.as_symbol(e).unwrap().index()];
        let i = sys.inputs;
        let mut row = vec![get(i.eps.angle), get(i.eps.rate)];
        row.extend(i.platform.iter().map(|c| get(c.angle)));
        row.extend(i.platform.iter().map(|c| get(c.rate)));
        row.extend(i.platform.iter().map(|c| get(c.accel)));
        row.push(get(i.c_pto));
        let line: Vec<String> = row.iter().map(|x| format!("{x:e}")).collect();
        input.push_str(&line.join(" "));
        input.push('\n');
        want.push(ev.eval(&v)[0]);
    }
    let exe = target.join("debug").join("regen-check");
    let mut child = Command::new(&exe)
        .arg(&spec_file)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .expect("the regenerated program runs");
    child
        .stdin
        .take()
        .unwrap()
        .write_all(input.as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let got: Vec<(f64, f64)> = text
        .lines()
        .map(|l| {
            let mut it = l.split_whitespace().map(|x| x.parse::<f64>().unwrap());
            (it.next().unwrap(), it.next().unwrap())
        })
        .collect();
    assert_eq!(got.len(), want.len());
    for ((s, p), w) in got.iter().zip(&want) {
        let scale = w.abs().max(1e-6);
        assert!(
            (s - w).abs() <= 1e-10 * scale,
            "{spec_rel}: specialised {s} vs route 2 {w}"
        );
        assert!(
            (p - w).abs() <= 1e-10 * scale,
            "{spec_rel}: parametric {p} vs route 2 {w}"
        );
    }
}

#[test]
fn regenerated_code_for_changed_geometries_matches_route_2() {
    let dir = tempfile::tempdir().unwrap();
    // The vertical-axis gyroscope: another gimbal axis and spin axis.
    let vertical = String::from_utf8(read("model-spec/specs/vertical-flywheel.toml")).unwrap();
    check_geometry(
        "model-spec/specs/vertical-flywheel.toml",
        &vertical,
        &dir.path().join("a"),
    );
    // The default machine with the pendulum moved off the ξ axis and G raised.
    let mut moved = Spec::default_spec();
    moved.body[2].offset = [0.7, 0.4, -0.3];
    moved.joint[0].offset = [0.0, 0.1, 0.5];
    check_geometry(
        "moved-pendulum.toml",
        &moved.to_toml_string(),
        &dir.path().join("b"),
    );
}
