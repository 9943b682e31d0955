//! The derivations on the default spec (`Spec::default_spec`, the paper's harvester).
//!
//! Targets:
//! - route 1 for the full model (quasi-coordinates, one flavour): < 10 ms;
//! - every model in both flavours (`codegen::derive`): < 100 ms;
//! - route 2 (plain Lagrange, the cross-check): < 2 s.
//!
//! And on trees (issue 18):
//! - the full model of a 3-DoF tree (a gimbal in a gimbal on a free-pitching hull), one
//!   flavour, route 1 with the reaction moment: ≤ 50 ms;
//! - what `cargo xtask gen` does for every shipped spec (derive, emit, format, the
//!   registry; no file I/O): ≤ 0.5 s.
//!
//! Every iteration builds a fresh [`System`] (hence a fresh pool), so no memo table
//! survives from one iteration to the next.

use codegen::mechanics::{Flavour, System, plain_lagrange, quasi_coordinates};
use codegen::models::derive_flavour;
use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, Criterion, criterion_group, criterion_main};
use model_spec::Spec;
use std::hint::black_box;
use std::time::Duration;

fn route1(c: &mut Criterion) {
    let spec = Spec::default_spec();
    let mut g = c.benchmark_group("derive/route1");
    // Route 1 alone, the full model's ε̈ (target < 10 ms).
    on_fresh_systems(&mut g, "full", &spec, |sys| quasi_coordinates(sys).0);
    // Route 1 and the four models on top of it, one flavour.
    g.bench_function("models_specialised", |b| {
        b.iter_with_large_drop(|| {
            derive_flavour(black_box(&spec), Flavour::Specialised).expect("derives")
        })
    });
    // Every model in both flavours (target < 100 ms).
    g.bench_function("all_models_both_flavours", |b| {
        b.iter_with_large_drop(|| codegen::derive(black_box(&spec)).expect("derives"))
    });
    g.finish();
}

/// What `cargo xtask gen` does, short of file I/O: derive every model in both
/// flavours, emit the token streams and format them (target < 0.2 s with the compare).
fn generation(c: &mut Criterion) {
    let spec = Spec::default_spec();
    let source =
        codegen::emit::SpecSource::new("spec.toml", model_spec::DEFAULT_SPEC_TOML.as_bytes());
    c.bench_function("generate/derive_emit_format", |b| {
        b.iter_with_large_drop(|| {
            codegen::emit::generate(black_box(&spec), &source).expect("generates")
        })
    });
}

/// The shipped specs, read once.
fn shipped_specs() -> Vec<(String, Vec<u8>, Spec)> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../model-spec/specs");
    let mut paths: Vec<_> = std::fs::read_dir(&dir)
        .expect("the specs folder")
        .map(|e| e.expect("an entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    paths.sort();
    paths
        .into_iter()
        .map(|p| {
            let bytes = std::fs::read(&p).expect("readable");
            let name = p.file_stem().unwrap().to_string_lossy().into_owned();
            let spec = Spec::from_path(&p).expect("a valid shipped spec");
            (name, bytes, spec)
        })
        .collect()
}

/// A 3-DoF tree: the gyro-2dof spec's gimbal in a gimbal on hull-pitch's free hull.
fn three_dof() -> Spec {
    let specs = shipped_specs();
    let find = |n: &str| specs.iter().find(|s| s.0 == n).expect("shipped").2.clone();
    let mut spec = find("gyro-2dof");
    spec.platform = find("hull-pitch").platform;
    assert_eq!(spec.coordinates().len(), 3);
    spec
}

fn trees(c: &mut Criterion) {
    let spec = three_dof();
    let mut g = c.benchmark_group("derive/tree");
    for flavour in [Flavour::Specialised, Flavour::Parametric] {
        g.bench_function(format!("3dof_{}", flavour.name()), |b| {
            b.iter_with_large_drop(|| {
                codegen::models::tree::derive_tree_flavour(black_box(&spec), flavour)
                    .expect("derives")
            })
        });
    }
    g.finish();
    let specs = shipped_specs();
    c.bench_function("generate/all_shipped_specs", |b| {
        b.iter_with_large_drop(|| generate_all(black_box(&specs)))
    });
}

/// Every shipped spec's files and the registry, as `cargo xtask gen` makes them.
fn generate_all(specs: &[(String, Vec<u8>, Spec)]) -> Vec<codegen::emit::GeneratedFile> {
    use codegen::emit::registry;
    let mut files = Vec::new();
    let mut entries = Vec::new();
    for (name, bytes, spec) in specs {
        let source = codegen::emit::SpecSource::new(name, bytes);
        let module = registry::module_name(name);
        let tree = if spec.is_single_gimbal() {
            files.extend(codegen::emit::generate(spec, &source).expect("generates").0);
            None
        } else {
            let (f, m) =
                codegen::emit::tree::generate_tree(spec, &source, &module).expect("generates");
            files.extend(f);
            let sys = &m.specialised.system;
            Some([
                sys.joint_coordinates().count(),
                sys.free_rotations().count(),
                sys.locked_joints().count(),
            ])
        };
        entries.push(registry::Entry {
            module,
            spec_path: name.clone(),
            fingerprint: spec.structure_fingerprint(),
            coordinates: spec.coordinates().len(),
            tree,
        });
    }
    files.push(registry::registry_file(&entries, "horizontal_flywheel"));
    files
}

fn route2(c: &mut Criterion) {
    let spec = Spec::default_spec();
    let mut g = c.benchmark_group("derive/route2");
    // Route 2 on a fresh system (target < 2 s).
    on_fresh_systems(&mut g, "plain_lagrange", &spec, plain_lagrange);
    g.finish();
}

/// Benches `route` on a fresh [`System`] of `spec` in each flavour, as `{name}_{flavour}`
/// (the system and the result dropped untimed).
fn on_fresh_systems<R>(
    g: &mut BenchmarkGroup<'_, WallTime>,
    name: &str,
    spec: &Spec,
    route: impl Fn(&mut System) -> R,
) {
    for flavour in [Flavour::Specialised, Flavour::Parametric] {
        g.bench_function(format!("{name}_{}", flavour.name()), |b| {
            b.iter_with_large_drop(|| {
                let mut sys =
                    System::new(black_box(spec), flavour).expect("the default spec is finite");
                let out = route(&mut sys);
                (sys, out)
            })
        });
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .sample_size(20)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3));
    targets = route1, generation, trees, route2
}
criterion_main!(benches);
