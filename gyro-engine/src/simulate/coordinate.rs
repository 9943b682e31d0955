//! A system seen through one coordinate: what the studies run.
//!
//! The analyses and studies are written for a state `[ε, ε̇]`. A [`OneCoordinate`] runs
//! any system from a [`RunConfig`] whose `y0` is the chosen coordinate's `[q_k, q̇_k]` and
//! shows its observer every step projected on that coordinate ([`Projected`]). The
//! one-gimbal equations are their own coordinate; a multi-body model is seen through a
//! [`TreeCoordinate`], which holds the other coordinates' initial values and the loads.

use super::tree::{TreeRunConfig, TreeRunError, WaveMoments, run_tree};
use super::{RunConfig, run};
use crate::equations::Equations;
use crate::excitation::Excitation;
use crate::integrate::{IntegrateError, Observer, Outcome, Projected, Step};
use crate::model::{Dynamics, EquationOfMotion};
use crate::pto::PtoLaw;

/// A system run through one chosen coordinate `[q_k, q̇_k]`.
pub trait OneCoordinate: Sync {
    /// Integrates from `cfg.y0` (the chosen coordinate's angle and rate; the others as
    /// the system holds them) with `cfg`'s PTO law on every joint, showing `observer`
    /// every accepted step of the chosen coordinate.
    ///
    /// # Errors
    /// The integrator's.
    fn run_coordinate<E, O>(
        &self,
        excitation: &E,
        cfg: &RunConfig,
        observer: &mut O,
    ) -> Result<Outcome, IntegrateError>
    where
        E: Excitation + ?Sized,
        O: Observer;

    /// The one-coordinate equation of motion, when this is one: the Lyapunov exponent
    /// integrates its variational system with the generated Jacobian.
    fn equation(&self) -> Option<&(dyn EquationOfMotion + Sync)> {
        None
    }
}

impl OneCoordinate for Equations {
    fn run_coordinate<E, O>(
        &self,
        excitation: &E,
        cfg: &RunConfig,
        observer: &mut O,
    ) -> Result<Outcome, IntegrateError>
    where
        E: Excitation + ?Sized,
        O: Observer,
    {
        run(self, excitation, cfg, observer)
    }

    fn equation(&self) -> Option<&(dyn EquationOfMotion + Sync)> {
        Some(self)
    }
}

/// A multi-body model of N coordinates (S = 2N states) seen through coordinate `k`.
#[derive(Clone, Debug)]
pub struct TreeCoordinate<D, const N: usize, const S: usize> {
    /// The equations of motion.
    pub model: D,
    /// The chosen coordinate.
    pub k: usize,
    /// The initial state `[q, q̇]` of the other coordinates (entries k and N + k are
    /// replaced by each run's `y0`).
    pub base: [f64; S],
    /// How many joints have a PTO: each gets the run's law.
    pub ptos: usize,
    /// The wave moments' amplitudes on the free rotations (N m), at the excitation's
    /// forcing period at the run's start: harmonic excitations only.
    pub wave_amplitude: Vec<f64>,
    /// The locked joints' angles.
    pub locked: Vec<f64>,
}

impl<D, const N: usize, const S: usize> OneCoordinate for TreeCoordinate<D, N, S>
where
    D: Dynamics<N> + Sync,
{
    fn run_coordinate<E, O>(
        &self,
        excitation: &E,
        cfg: &RunConfig,
        observer: &mut O,
    ) -> Result<Outcome, IntegrateError>
    where
        E: Excitation + ?Sized,
        O: Observer,
    {
        let damping = joint_damping(cfg, "tree")?;
        let (k, n) = (self.k, N);
        let mut y0 = self.base;
        put_coordinate(&mut y0, k, n, cfg.y0);
        let tree = TreeRunConfig::<S> {
            t0: cfg.t0,
            t_end: cfg.t_end,
            y0,
            pto: vec![damping; self.ptos],
            control: Vec::new(),
            wave: WaveMoments {
                amplitude: self.wave_amplitude.clone(),
                period: excitation.forcing_period(cfg.t0),
            },
            locked: self.locked.clone(),
            integrator: cfg.integrator,
        };
        // A closure: `&mut O` is not itself an observer (it would overlap the closures').
        let mut projected = Projected {
            idx: [k, n + k],
            inner: |step: &Step<'_>| observer.observe(step),
        };
        let end = run_tree(&self.model, excitation, &tree, &mut projected)
            .map_err(IntegrateError::from)?;
        Ok(seen_through(&end, k, n))
    }
}

/// The damping law a multi-body run's joints take from a one-coordinate run's PTO: the
/// damper only (the torque laws are for one-coordinate models; `what` names the model).
pub(crate) fn joint_damping(cfg: &RunConfig, what: &str) -> Result<PtoLaw, IntegrateError> {
    if cfg.pto.is_damper() {
        Ok(cfg.pto.damping)
    } else {
        Err(IntegrateError::InvalidArgument(format!(
            "the {} PTO law is for one-coordinate models; a {what}'s joints take the damper",
            cfg.pto.control.name()
        )))
    }
}

/// Puts a one-coordinate run's `[ε0, ε̇0]` into the state `[q, q̇]` of n coordinates at
/// coordinate k.
pub(crate) fn put_coordinate(y: &mut [f64], k: usize, n: usize, y0: [f64; 2]) {
    y[k] = y0[0];
    y[n + k] = y0[1];
}

/// Where a multi-body run ended, seen through coordinate k of n.
pub(crate) fn seen_through<const S: usize>(end: &Outcome<S>, k: usize, n: usize) -> Outcome {
    Outcome {
        t: end.t,
        y: [end.y[k], end.y[n + k]],
        stopped_early: end.stopped_early,
        h_next: end.h_next,
        stats: end.stats,
    }
}

impl From<TreeRunError> for IntegrateError {
    fn from(e: TreeRunError) -> Self {
        match e {
            TreeRunError::Loads(msg) => IntegrateError::InvalidArgument(msg),
            TreeRunError::Integrate(e) => e,
        }
    }
}

/// A [`OneCoordinate`] behind a pointer, for callers that pick the model at run time
/// (the command line: one gimbal or any generated tree): the excitation and the observer
/// are dynamic, at one indirect call per right-hand side and per step.
pub trait DynCoordinate: Send + Sync {
    /// [`OneCoordinate::run_coordinate`] with a dynamic excitation and observer.
    ///
    /// # Errors
    /// The integrator's.
    fn run_dyn(
        &self,
        excitation: &dyn Excitation,
        cfg: &RunConfig,
        observer: &mut dyn Observer,
    ) -> Result<Outcome, IntegrateError>;

    /// `full` or `handwritten`.
    fn model_name(&self) -> &'static str;

    /// `specialised`, `parametric` or `handwritten`.
    fn flavour_name(&self) -> &'static str;
}

impl<D, const N: usize, const S: usize> DynCoordinate for TreeCoordinate<D, N, S>
where
    D: Dynamics<N> + Send + Sync,
{
    fn run_dyn(
        &self,
        excitation: &dyn Excitation,
        cfg: &RunConfig,
        observer: &mut dyn Observer,
    ) -> Result<Outcome, IntegrateError> {
        let mut inner = |step: &Step<'_>| observer.observe(step);
        self.run_coordinate(excitation, cfg, &mut inner)
    }

    fn model_name(&self) -> &'static str {
        self.model.name()
    }

    fn flavour_name(&self) -> &'static str {
        self.model.flavour_name()
    }
}

/// The model of a study, picked at run time: the one-gimbal equations (monomorphised as
/// ever), or a coordinate of a multi-body model.
// One per study, never in a collection: boxing the equations would buy nothing.
#[allow(clippy::large_enum_variant)]
pub enum StudyModel {
    /// One gimbal.
    One(Equations),
    /// A coordinate of a tree (the full model).
    Tree(Box<dyn DynCoordinate>),
}

impl StudyModel {
    /// `full`, `linear`, `mathieu` or `handwritten`.
    pub fn name(&self) -> &'static str {
        match self {
            StudyModel::One(e) => e.name(),
            StudyModel::Tree(t) => t.model_name(),
        }
    }

    /// `specialised`, `parametric` or `handwritten`.
    pub fn flavour_name(&self) -> &'static str {
        match self {
            StudyModel::One(e) => e.flavour_name(),
            StudyModel::Tree(t) => t.flavour_name(),
        }
    }
}

/// An excitation by reference, sized so that it can become `&dyn Excitation`.
struct ByRef<'a, E: ?Sized>(&'a E);

impl<E: Excitation + ?Sized> Excitation for ByRef<'_, E> {
    fn motion(&self, t: f64) -> crate::model::PlatformMotion {
        self.0.motion(t)
    }
    fn forcing_period(&self, t: f64) -> f64 {
        self.0.forcing_period(t)
    }
    fn pitch_maxima(&self, t0: f64, t1: f64) -> Vec<f64> {
        self.0.pitch_maxima(t0, t1)
    }
    fn series(&self, t: f64, order: usize, out: &mut crate::series::MotionSeries) -> Option<f64> {
        self.0.series(t, order, out)
    }
}

impl OneCoordinate for StudyModel {
    fn run_coordinate<E, O>(
        &self,
        excitation: &E,
        cfg: &RunConfig,
        observer: &mut O,
    ) -> Result<Outcome, IntegrateError>
    where
        E: Excitation + ?Sized,
        O: Observer,
    {
        match self {
            StudyModel::One(e) => run(e, excitation, cfg, observer),
            StudyModel::Tree(t) => t.run_dyn(&ByRef(excitation), cfg, observer),
        }
    }

    fn equation(&self) -> Option<&(dyn EquationOfMotion + Sync)> {
        match self {
            StudyModel::One(e) => Some(e),
            StudyModel::Tree(_) => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::equations::ModelKind;
    use crate::excitation::Harmonic;
    use crate::generated::twin_gyro;
    use crate::studies::{RegimeOptions, regime};
    use model_spec::Spec;

    /// Under pitch alone each unit of `twin-gyro` moves as the default spec's unit (its
    /// pivot is on the pitch axis): seen through either coordinate, the twin has the
    /// one-gimbal regime.
    #[test]
    fn each_twin_unit_has_the_regime_of_the_default_unit() {
        let opts = RegimeOptions {
            transient_periods: 20,
            window_periods: 16,
            lyapunov_periods: 0,
            ..RegimeOptions::default()
        };
        let waves = Harmonic::from_degrees([0.0, 8.0, 0.0], 5.0).unwrap();
        let one = Equations::new(&Spec::default_spec(), "default", ModelKind::Full).unwrap();
        // The tree runs DOP853; so does the one-gimbal reference (without series it does
        // not take the Taylor method, whose ε̄ is 1.3e-9 from DOP853's here).
        let one = crate::studies::taylor_tests::WithoutSeries(&one);
        let expected = regime(&one, None, &waves, 4000.0, &opts).unwrap();
        let model = twin_gyro::Model::new(&twin_gyro::Params::BAKED);
        for k in 0..2 {
            let unit = TreeCoordinate::<_, 2, 4> {
                model: model.clone(),
                k,
                base: [0.0; 4],
                ptos: 2,
                wave_amplitude: vec![],
                locked: vec![],
            };
            let got = regime(&unit, None, &waves, 4000.0, &opts).unwrap();
            assert_eq!(got.branches, expected.branches, "unit {k}");
            assert_eq!(got.rotation, expected.rotation);
            let rel = (got.mean_power_w - expected.mean_power_w).abs() / expected.mean_power_w;
            assert!(
                rel < 1e-9,
                "unit {k}: {} vs {}",
                got.mean_power_w,
                expected.mean_power_w
            );
            // ε̄ is the mean of the cycle means of ε̇ between its extremes, paired so
            // that the mirror image has the same value.
            let (bar, bar1) = (got.eps_bar_mean.unwrap(), expected.eps_bar_mean.unwrap());
            assert!(
                (bar.abs() - bar1.abs()).abs() < 1e-9,
                "unit {k}: {bar} vs {bar1}"
            );
        }
    }
}
