//! The models and the runs several figures share ([`SharedData`]): the chirp responses of
//! Figs. 8–11, the c_PTO ramps of Figs. 12 and 14, the fixed-c_PTO regimes of Figs.
//! 12–13; all cases in one parallel pass.

use model_spec::Spec;
use rayon::prelude::*;

use gyro_engine::equations::{Equations, Jacobian, ModelKind};
use gyro_engine::excitation::{Direction, Harmonic};
use gyro_engine::studies::{
    self, ChirpMapOptions, ChirpResponse, Progress, RampSweep, RegimeReport, StudyError,
};

use super::{FigureError, Settings, study_failed};

/// The models and the data several figures share.
pub(crate) struct SharedData {
    /// The run lengths and grids.
    pub settings: Settings,
    /// The default spec.
    pub spec: Spec,
    /// Its generated full equations.
    pub full: Equations,
    /// Their Jacobian (for Lyapunov exponents).
    pub jacobian: Jacobian,
    /// The hand-written full model (Figs. 4–5).
    pub handwritten: Equations,
    /// The generated linear model (Fig. 6).
    pub linear: Equations,
    /// Up-chirps at each of `settings.chirp_amplitudes`, with their series.
    pub chirps_up: Vec<ChirpResponse>,
    /// The down-chirp at 8°, with its series.
    pub chirp_down_8: ChirpResponse,
    /// The ramp grid, period-major: `ramps[i * n_amp + j]` is period i, amplitude j.
    pub ramps: Vec<RampCase>,
    /// Steady regimes at 8°, T = 5 s, c_PTO = `settings.c_values()`.
    pub fixed_t5: Vec<RegimeReport>,
}

/// One case of the ramp grid.
pub(crate) struct RampCase {
    /// The forcing period, s.
    pub period: f64,
    /// The pitch amplitude, degrees.
    pub amplitude_deg: f64,
    /// The ramp's moving mean power, windows and optimum.
    pub sweep: RampSweep,
}

impl SharedData {
    /// The up-chirp at `amplitude` degrees, if computed.
    pub fn chirp_up(&self, amplitude: f64) -> Option<&ChirpResponse> {
        self.chirps_up
            .iter()
            .find(|c| (c.amplitude_deg - amplitude).abs() < 1e-9)
    }

    /// The ramps at `amplitude` degrees, in period order.
    pub fn ramps_at(&self, amplitude: f64) -> Vec<&RampCase> {
        self.ramps
            .iter()
            .filter(|r| (r.amplitude_deg - amplitude).abs() < 1e-9)
            .collect()
    }

    /// `l_p` (the pendulum's offset along ξ) and `r0` (the single gimbal's offset) of the
    /// spec, for the notes; NaN where the spec has no such thing.
    pub fn assumed_geometry(&self) -> (f64, [f64; 3]) {
        let lp = self
            .spec
            .body
            .iter()
            .find(|b| b.name == "pendulum")
            .map_or(f64::NAN, |b| b.offset[0]);
        let r0 = self
            .spec
            .single_gimbal()
            .map_or([f64::NAN; 3], |g| g.offset);
        (lp, r0)
    }
}

fn chirp_options(s: &Settings) -> ChirpMapOptions {
    ChirpMapOptions {
        duration: s.chirp_duration,
        keep_series: true,
        ..ChirpMapOptions::default()
    }
}

/// One task of the shared pass: a few cases of one kind (four chirps or ramps run in one
/// batch of lockstep lanes where the Taylor method runs them: `studies::chirp_group`,
/// `ramp_group`), or one steady state.
enum Job {
    /// Chirps at these amplitudes (degrees) and directions.
    Chirps(Vec<(f64, Direction)>),
    /// c_PTO ramps at these forcing periods (s) and amplitudes (degrees).
    Ramps(Vec<(f64, f64)>),
    /// The steady state at T = 5 s, 8° pitch and this c_PTO (N m s/rad).
    Fixed(f64),
}

impl Job {
    /// How many cases the task holds (its ticks on the progress bar).
    fn cases(&self) -> usize {
        match self {
            Job::Chirps(c) => c.len(),
            Job::Ramps(c) => c.len(),
            Job::Fixed(_) => 1,
        }
    }
}

/// A task done.
enum Done {
    Chirps(Vec<ChirpResponse>),
    Ramps(Vec<RampCase>),
    Fixed(Box<RegimeReport>),
}

/// The tasks, in the order their results are kept: the up-chirps and the 8° down-chirp,
/// the ramp grid period-major (both in groups of four), the T = 5 s sweep.
fn jobs(settings: &Settings) -> Vec<Job> {
    let mut chirps: Vec<(f64, Direction)> = settings
        .chirp_amplitudes
        .iter()
        .map(|&a| (a, Direction::Up))
        .collect();
    chirps.push((8.0, Direction::Down));
    let ramps: Vec<(f64, f64)> = settings
        .ramp_periods
        .iter()
        .flat_map(|&p| settings.ramp_amplitudes.iter().map(move |&a| (p, a)))
        .collect();
    let lanes = gyro_engine::series::LANES;
    let mut jobs: Vec<Job> = chirps
        .chunks(lanes)
        .map(|g| Job::Chirps(g.to_vec()))
        .collect();
    jobs.extend(ramps.chunks(lanes).map(|g| Job::Ramps(g.to_vec())));
    jobs.extend(settings.c_values().into_iter().map(Job::Fixed));
    jobs
}

/// What every case needs.
struct JobContext<'a> {
    full: &'a Equations,
    jacobian: &'a Jacobian,
    settings: &'a Settings,
    chirp: ChirpMapOptions,
    /// 8° pitch, T = 5 s.
    t5: Harmonic,
}

impl JobContext<'_> {
    fn run(&self, job: &Job) -> Result<Done, StudyError> {
        let s = self.settings;
        match job {
            Job::Chirps(cases) => {
                studies::chirp_group(self.full, cases, &self.chirp).map(Done::Chirps)
            }
            Job::Ramps(cases) => {
                let excitations = cases
                    .iter()
                    .map(|&(p, a)| Harmonic::from_degrees([0.0, a, 0.0], p))
                    .collect::<Result<Vec<_>, _>>()?;
                let sweeps = studies::ramp_group(
                    self.full,
                    &excitations,
                    0.0,
                    s.c_max,
                    s.ramp_cycles,
                    &s.regime,
                )?;
                Ok(Done::Ramps(
                    cases
                        .iter()
                        .zip(sweeps)
                        .map(|(&(period, amplitude_deg), sweep)| RampCase {
                            period,
                            amplitude_deg,
                            sweep,
                        })
                        .collect(),
                ))
            }
            Job::Fixed(c) => {
                studies::regime(self.full, Some(self.jacobian), &self.t5, *c, &s.regime)
                    .map(|r| Done::Fixed(Box::new(r)))
            }
        }
    }
}

/// The chirps, the ramp grid and the T = 5 s sweep, all cases in one parallel pass.
pub(super) fn compute(
    settings: Settings,
    progress: &dyn Progress,
) -> Result<SharedData, FigureError> {
    let spec = Spec::default_spec();
    let full = Equations::new(&spec, "default spec", ModelKind::Full)?;
    let jacobian = Jacobian::new(&spec, "default spec")?;
    let handwritten = Equations::new(&spec, "default spec", ModelKind::Handwritten)?;
    let linear = Equations::new(&spec, "default spec", ModelKind::Linear)?;
    let context = JobContext {
        full: &full,
        jacobian: &jacobian,
        settings: &settings,
        chirp: chirp_options(&settings),
        t5: Harmonic::from_degrees([0.0, 8.0, 0.0], 5.0).map_err(|e| study_failed(0)(e.into()))?,
    };
    let done: Vec<Done> = jobs(&settings)
        .par_iter()
        // One case per task: the chirps are long, the rest short.
        .with_max_len(1)
        .map(|job| {
            let r = context.run(job);
            for _ in 0..job.cases() {
                progress.tick();
            }
            r.map_err(study_failed(0))
        })
        .collect::<Result<_, _>>()?;
    let mut chirps_up = Vec::new();
    let mut chirp_down_8 = None;
    let mut ramps = Vec::new();
    let mut fixed_t5 = Vec::new();
    for d in done {
        match d {
            Done::Chirps(cs) => {
                for c in cs {
                    if c.direction == Direction::Down.to_string() {
                        chirp_down_8 = Some(c);
                    } else {
                        chirps_up.push(c);
                    }
                }
            }
            Done::Ramps(rs) => ramps.extend(rs),
            Done::Fixed(r) => fixed_t5.push(*r),
        }
    }
    Ok(SharedData {
        settings,
        spec,
        full,
        jacobian,
        handwritten,
        linear,
        chirps_up,
        chirp_down_8: chirp_down_8.expect("the down-chirp job is always queued"),
        ramps,
        fixed_t5,
    })
}
