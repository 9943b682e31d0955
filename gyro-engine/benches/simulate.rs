//! The paper's long run: a 30,000 s up-chirp (periods 15 → 3 s, frequency linear in time),
//! 8° pitch, default spec with c_PTO = 4000 N m s/rad, full model in the specialised
//! flavour, DOP853 at
//! rtol = atol = 1e-9. Target: under 0.5 s.
//!
//! * `chirp_30000s/mean_power` — no files: the observer only feeds a [`PowerMeter`]
//!   (Gauss–Legendre quadrature on the dense output, and the ε̇ extremes).
//! * `chirp_30000s/csv_dt_0.1` — the same, plus 300,001 CSV rows streamed to a
//!   temporary file (what `gyro-sim simulate --chirp up --duration 30000 --dt-out 0.1
//!   --out FILE` does, minus argument parsing).

mod common;

use common::{DURATION, chirp_case};
use std::hint::black_box;
use std::ops::ControlFlow;
use std::time::Duration;

use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, Criterion, criterion_group, criterion_main};
use gyro_engine::equations::Equations;
use gyro_engine::excitation::Chirp;
use gyro_engine::integrate::GridSampler;
use gyro_engine::output::CsvWriter;
use gyro_engine::pto::PtoLaw;
use gyro_engine::simulate::{self, Integrator, PowerMeter, RunConfig, Sample};

/// c_PTO, N m s/rad (the default spec has 0: no power to accumulate).
const C_PTO: f64 = 4000.0;

fn setup() -> (Equations, Chirp, RunConfig) {
    let (model, chirp) = chirp_case();
    let cfg = RunConfig::new(DURATION, PtoLaw::Constant(C_PTO))
        .with_integrator(Integrator::dop853(1e-9, 1e-9));
    (model, chirp, cfg)
}

/// A group of 10 samples of the 30,000 s runs (10 s of measurement).
fn long_runs<'a>(c: &'a mut Criterion, name: &str) -> BenchmarkGroup<'a, WallTime> {
    let mut g = c.benchmark_group(name);
    g.sample_size(10)
        .measurement_time(Duration::from_secs(10))
        .warm_up_time(Duration::from_secs(1));
    g
}

/// The run of `cfg` feeding a [`PowerMeter`] only.
fn mean_power(
    g: &mut BenchmarkGroup<'_, WallTime>,
    name: &str,
    (model, waves, cfg): (&Equations, &Chirp, &RunConfig),
) {
    g.bench_function(name, |b| {
        b.iter(|| {
            let mut meter = PowerMeter::new(cfg.pto);
            let end = simulate::run(model, waves, cfg, &mut meter).expect("the run succeeds");
            black_box((end.stats.accepted, meter.mean_w()))
        })
    });
}

fn chirp(c: &mut Criterion) {
    let (model, waves, cfg) = setup();
    let mut g = long_runs(c, "chirp_30000s");
    mean_power(&mut g, "mean_power", (&model, &waves, &cfg));

    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("chirp.csv");
    g.bench_function("csv_dt_0.1", |b| {
        b.iter(|| {
            let mut meter = PowerMeter::new(cfg.pto);
            let mut csv = CsvWriter::create(&path).expect("csv");
            let mut grid = GridSampler::new(0.1, |t, y| {
                csv.write(&Sample::new(t, y, &waves, &cfg.pto))
                    .expect("write");
                ControlFlow::Continue(())
            });
            simulate::run(&model, &waves, &cfg, &mut (&mut meter, &mut grid))
                .expect("the run succeeds");
            black_box(csv.finish().expect("finish"))
        })
    });
    g.finish();
}

/// The free response (c_PTO = 0, the paper's Figs. 8–11 and `gyro-sim simulate`'s
/// default), against the bar of the issue: a plain RK4 loop written for the 2-state system
/// at dt = 0.01 s over the same 30,000 s (the same model and excitation, no observer).
fn free_response(c: &mut Criterion) {
    let (model, waves, _) = setup();
    let cfg = RunConfig::new(DURATION, PtoLaw::Constant(0.0))
        .with_integrator(Integrator::dop853(1e-9, 1e-9));
    let mut g = long_runs(c, "chirp_30000s_free");
    mean_power(&mut g, "dop853_mean_power", (&model, &waves, &cfg));
    g.bench_function("rk4_plain_loop_dt_0.01", |b| {
        use gyro_engine::excitation::Excitation;
        use gyro_engine::model::EquationOfMotion;
        b.iter(|| {
            let f = |t: f64, y: [f64; 2]| [y[1], model.eps_ddot(y[0], y[1], &waves.motion(t), 0.0)];
            let h = 0.01;
            let n = (DURATION / h) as usize;
            let mut y = [0.0f64, 0.0];
            for k in 0..n {
                let t = k as f64 * h;
                let k1 = f(t, y);
                let k2 = f(
                    t + 0.5 * h,
                    [y[0] + 0.5 * h * k1[0], y[1] + 0.5 * h * k1[1]],
                );
                let k3 = f(
                    t + 0.5 * h,
                    [y[0] + 0.5 * h * k2[0], y[1] + 0.5 * h * k2[1]],
                );
                let k4 = f(t + h, [y[0] + h * k3[0], y[1] + h * k3[1]]);
                let step = |j: usize| h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
                y = [y[0] + step(0), y[1] + step(1)];
            }
            black_box(y)
        })
    });
    g.finish();
}

criterion_group!(benches, chirp, free_response);
criterion_main!(benches);
