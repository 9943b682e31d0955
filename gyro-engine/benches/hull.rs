//! A hull with BEM data (`iswec-like`): one hour (3,600 s) of JONSWAP sea (H_s = 2 m,
//! T_p = 7 s, γ = 3.3, cos-2s spreading s = 10, 200 components) on the generated
//! specialised model with both units' PTOs at 4,750 N m s/rad, DOP853 at rtol = atol =
//! 1e-9 (the CLI's default), the excitation tabulated as `simulate` does, the state of
//! 16 numbers the CLI picks for it (8 coordinates and rates, 8 radiation states), no
//! output; and reading the shipped WAMIT files and fitting
//! both rotations' radiation memory (`HullHydro::load`). Targets (issue 14): ≤ 0.2 s and
//! ≤ 50 ms.

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use gyro_engine::generated::iswec_like;
use gyro_engine::hull::HullHydro;
use gyro_engine::hull::run::{HullRunConfig, run_hull};
use gyro_engine::hull::waves::{JonswapSea, Sea, WaveField};
use gyro_engine::integrate::NoObserver;
use gyro_engine::pto::PtoLaw;
use gyro_engine::simulate::Integrator;
use model_spec::Spec;

fn spec_path() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../model-spec/specs/iswec-like.toml")
}

fn bench(c: &mut Criterion) {
    let spec = Spec::from_path(&spec_path()).unwrap();
    let mut g = c.benchmark_group("hull");
    g.sample_size(10);
    g.bench_function("parse_and_fit", |b| {
        b.iter(|| HullHydro::load(black_box(&spec), &spec_path()).unwrap())
    });
    let hydro = HullHydro::load(&spec, &spec_path()).unwrap();
    let band = (
        hydro.rotations[0].omega[0],
        *hydro.rotations[0].omega.last().unwrap(),
    );
    let sea = Sea::jonswap(
        &JonswapSea {
            hs: 2.0,
            tp: 7.0,
            gamma: 3.3,
            heading_deg: 0.0,
            spreading: Some(10.0),
            seed: 1,
            components: 200,
        },
        band,
    );
    let waves = WaveField::new(&sea, &hydro).unwrap().tabulated(0.0, 3600.0);
    let model = iswec_like::Model::new(&iswec_like::Params::from_spec(&spec));
    let cfg = HullRunConfig {
        t0: 0.0,
        t_end: 3600.0,
        y0: vec![0.0; 8],
        pto: vec![PtoLaw::Constant(4750.0); 2],
        control: Vec::new(),
        locked: vec![],
        integrator: Integrator::dop853(1e-9, 1e-9),
    };
    g.bench_function("jonswap_3600s", |b| {
        b.iter(|| run_hull::<_, _, 4, 16>(&model, &hydro, &waves, &cfg, &mut NoObserver).unwrap())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
