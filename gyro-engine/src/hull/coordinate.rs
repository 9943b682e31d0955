//! A hull with BEM data seen through one coordinate, in regular waves: what the studies
//! of one harmonic case (`regime`, `sweep-pto`) run on a hull (docs/cli.md §3.6).
//!
//! The studies hand their runs a harmonic excitation: here it is the forcing clock only.
//! Its period is the wave's, `T = excitation.forcing_period(t0)`; the hull's free
//! rotations are driven by a regular wave of the held height and heading at that period
//! (η = a cos(2πt/T) at O', so the excitation's pitch maxima at t = nT, where the
//! stroboscopic samples are taken, are the wave crests at O'); its prescribed motion is
//! not read (a hull's rotations are free or held at 0).

use super::HullHydro;
use super::run::{HullRunConfig, run_hull};
use super::waves::{Sea, WaveField};
use crate::excitation::Excitation;
use crate::integrate::{IntegrateError, Observer, Outcome, Projected, Step};
use crate::model::Dynamics;
use crate::simulate::coordinate::{joint_damping, put_coordinate, seen_through};
use crate::simulate::{DynCoordinate, OneCoordinate, RunConfig};

/// A hull of N coordinates (free rotations, then joints) with a state of P numbers, in
/// regular waves of height `height` (m) and heading `heading_deg`, seen through
/// coordinate `k`.
#[derive(Clone, Debug)]
pub struct HullCoordinate<D, const N: usize, const P: usize> {
    /// The tree's equations of motion.
    pub model: D,
    /// The hull's BEM data and fits.
    pub hydro: HullHydro,
    /// H, crest to trough, m.
    pub height: f64,
    /// β, degrees.
    pub heading_deg: f64,
    /// The chosen coordinate.
    pub k: usize,
    /// The initial `[q, q̇]` (2N numbers; entries k and N + k are each run's `y0`).
    pub base: Vec<f64>,
    /// The locked joints' angles.
    pub locked: Vec<f64>,
}

impl<D, const N: usize, const P: usize> OneCoordinate for HullCoordinate<D, N, P>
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
        let period = excitation.forcing_period(cfg.t0);
        let sea = Sea::regular(self.height, period, self.heading_deg);
        let waves = WaveField::new(&sea, &self.hydro).map_err(|e| {
            IntegrateError::InvalidArgument(format!("regular waves of period {period} s: {e}"))
        })?;
        let damping = joint_damping(cfg, "hull")?;
        let (k, n) = (self.k, N);
        let mut y0 = self.base.clone();
        put_coordinate(&mut y0, k, n, cfg.y0);
        let joints = N - self.hydro.rotations.len();
        let hull = HullRunConfig {
            t0: cfg.t0,
            t_end: cfg.t_end,
            y0,
            pto: vec![damping; joints],
            control: Vec::new(),
            locked: self.locked.clone(),
            integrator: cfg.integrator,
        };
        let mut projected = Projected {
            idx: [k, n + k],
            inner: |step: &Step<'_>| observer.observe(step),
        };
        let end = run_hull::<D, _, N, P>(&self.model, &self.hydro, &waves, &hull, &mut projected)?;
        Ok(seen_through(&end, k, n))
    }
}

impl<D, const N: usize, const P: usize> DynCoordinate for HullCoordinate<D, N, P>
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
