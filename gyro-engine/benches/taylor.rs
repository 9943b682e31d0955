//! The Taylor method against DOP853 on the workload (issue 13): one 30,000 s
//! up-chirp (periods 15 → 3 s, frequency linear in time), 8° pitch, default spec, full
//! model in the specialised flavour, tolerance 1e-9 (rtol = atol), c_PTO 0 and 4000.
//!
//! * `taylor_chirp_30000s/{dop853,taylor}_c{0,4000}` — integration only (no observer):
//!   what heyoka's `propagate_until` does (bench/peer/peer_heyoka.py).
//! * `.../{dop853,taylor}_c4000_mean_power` — the same feeding a [`PowerMeter`] (what
//!   `simulate --json`'s `wall_time_s` measures, minus the summary).
//!
//! Target (issue 13): gyro / heyoka ≤ 1.0 on both c_PTO.

mod common;

use common::{DURATION, chirp_case};
use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use gyro_engine::equations::Equations;
use gyro_engine::excitation::Chirp;
use gyro_engine::integrate::{NoObserver, Taylor};
use gyro_engine::pto::PtoLaw;
use gyro_engine::simulate::{self, Integrator, PowerMeter, RunConfig};

const TOL: f64 = 1e-9;

fn setup() -> (Equations, Chirp) {
    chirp_case()
}

fn integrators() -> [(&'static str, Integrator); 2] {
    [
        ("dop853", Integrator::dop853(TOL, TOL)),
        ("taylor", Integrator::Taylor(Taylor::new(TOL, TOL))),
    ]
}

fn chirp(c: &mut Criterion) {
    let (model, waves) = setup();
    let mut g = c.benchmark_group("taylor_chirp_30000s");
    g.sample_size(10)
        .measurement_time(Duration::from_secs(8))
        .warm_up_time(Duration::from_secs(1));
    for c_pto in [0.0, 4000.0] {
        for (name, integrator) in integrators() {
            let cfg = RunConfig::new(DURATION, PtoLaw::Constant(c_pto)).with_integrator(integrator);
            // The step statistics, once, for the report.
            let o = simulate::run(&model, &waves, &cfg, &mut NoObserver).expect("the run succeeds");
            eprintln!(
                "{name} c_PTO {c_pto}: {} accepted, {} rejected, {} evaluations, ε̇(end) {:.12}",
                o.stats.accepted, o.stats.rejected, o.stats.rhs_evals, o.y[1]
            );
            g.bench_function(format!("{name}_c{c_pto}"), |b| {
                b.iter(|| {
                    let o = simulate::run(&model, &waves, &cfg, &mut NoObserver)
                        .expect("the run succeeds");
                    black_box(o.y)
                })
            });
        }
    }
    for (name, integrator) in integrators() {
        let cfg = RunConfig::new(DURATION, PtoLaw::Constant(4000.0)).with_integrator(integrator);
        g.bench_function(format!("{name}_c4000_mean_power"), |b| {
            b.iter(|| {
                let mut meter = PowerMeter::new(cfg.pto);
                simulate::run(&model, &waves, &cfg, &mut meter).expect("the run succeeds");
                black_box(meter.mean_w())
            })
        });
    }
    g.finish();
}

/// Four chirps (4°, 8°, 12°, 16°, c_PTO 0), one at a time against one batch of four lanes
/// (`simulate::batch::run_batch`): what `chirp-map` runs.
fn batch(c: &mut Criterion) {
    let (model, _) = setup();
    let chirps: Vec<Chirp> = [4.0, 8.0, 12.0, 16.0f64]
        .iter()
        .map(|a| common::chirp_at(a.to_radians()))
        .collect();
    let cfg = RunConfig::new(DURATION, PtoLaw::Constant(0.0))
        .with_integrator(Integrator::Taylor(Taylor::new(TOL, TOL)));
    let mut g = c.benchmark_group("taylor_four_chirps_30000s");
    g.sample_size(10)
        .measurement_time(Duration::from_secs(10))
        .warm_up_time(Duration::from_secs(1));
    g.bench_function("one_at_a_time", |b| {
        b.iter(|| {
            for w in &chirps {
                let o = simulate::run(&model, w, &cfg, &mut NoObserver).expect("the run succeeds");
                black_box(o.y);
            }
        })
    });
    let cases: Vec<(&Chirp, RunConfig)> = chirps.iter().map(|w| (w, cfg)).collect();
    g.bench_function("batch_of_4", |b| {
        b.iter(|| {
            let mut obs = [NoObserver; 4];
            let r = simulate::batch::run_batch(&model, &cases, &mut obs).expect("a batch");
            black_box(r.len())
        })
    });
    g.finish();
}

criterion_group!(benches, chirp, batch);
criterion_main!(benches);
