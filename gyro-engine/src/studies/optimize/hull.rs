//! `optimize` on a hull with BEM data (docs/pto.md §3): the total mean absorbed power of
//! the hull's PTOs, all of them at one c_PTO and under one torque law (its k_PTO varied
//! or not), in a sea of regular or JONSWAP waves, or
//! in a scatter diagram of such seas, or over irregular records of one sea state.
//!
//! Each evaluation is one run from rest per sea ([`hull_heading_point`], as
//! `heading-sweep` runs a heading): `transient_periods` of the sea's period (T, or T_p)
//! discarded, the mean power of every PTO over the next `window_periods`, summed. The
//! seas run in parallel. The search, the evaluations and the robustness are
//! [`optimize`](super::optimize)'s, through [`Evaluate`].

use super::{Bound, Evaluate, Point, Variable, mean_less_spread};
use crate::hull::HullHydro;
use crate::hull::waves::Sea;
use crate::model::Dynamics;
use crate::pto::Control;
use crate::studies::StudyError;
use crate::studies::heading::{HeadingOptions, hull_heading_point};

/// One sea of a hull's objective and its weight.
#[derive(Clone, Debug, PartialEq)]
pub struct HullSea {
    /// The waves (their heading included); the transient and the window are counted in
    /// its `period` (T, or T_p).
    pub sea: Sea,
    /// p_i ≥ 0 (normalised by their sum).
    pub probability: f64,
}

/// How the seas' powers make the objective.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum HullObjective {
    /// `Σ p_i P_i / Σ p_i` (one sea: its power).
    MeanPower,
    /// `Σ p_i P_i / Σ p_i` over a scatter diagram's sea states, each state's power listed
    /// in the evaluation's `cases`.
    Scatter,
    /// `mean − κ·std` (the sample standard deviation) over the seas, each an irregular
    /// record of one sea state with its own seed.
    Seeds {
        /// κ ≥ 0.
        kappa: f64,
    },
}

/// A hull to optimise: its generated model of N coordinates (free rotations, then the
/// joints) with a state of P numbers (2N + radiation states), its data, the seas.
pub struct HullCase<'a, D: ?Sized, const N: usize, const P: usize> {
    /// The tree's equations of motion.
    pub model: &'a D,
    /// The hull's BEM data and fits.
    pub hydro: &'a HullHydro,
    /// The seas (at least one).
    pub seas: Vec<HullSea>,
    /// The initial state `[q, q̇]`, 2N numbers.
    pub y0: Vec<f64>,
    /// The locked joints' angles.
    pub locked: Vec<f64>,
    /// c_PTO of every PTO where it is not varied, N m s/rad.
    pub c_pto: f64,
    /// The torque law of every PTO (its k_PTO where `k_pto` is varied); no switching law.
    pub control: Control,
    /// The seas' periods from rest discarded.
    pub transient_periods: usize,
    /// The seas' periods of the measured window.
    pub window_periods: usize,
    /// DOP853's relative tolerance.
    pub rtol: f64,
    /// DOP853's absolute tolerance.
    pub atol: f64,
    /// How the seas' powers combine.
    pub objective: HullObjective,
}

impl<D: Dynamics<N> + Sync + ?Sized, const N: usize, const P: usize> HullCase<'_, D, N, P> {
    /// The mean power of all PTOs, W, in each sea at c_PTO `c` under the law `control`
    /// (the seas in parallel, in order).
    ///
    /// # Errors
    /// A sea outside the data, a run's.
    pub fn powers(&self, c: f64, control: Control) -> Result<Vec<f64>, StudyError> {
        use rayon::prelude::*;
        self.seas
            .par_iter()
            .map(|s| {
                let period = s.sea.period;
                let opts = HeadingOptions {
                    duration: (self.transient_periods as f64 + self.window_periods as f64) * period,
                    transient: self.transient_periods as f64 * period,
                    c_pto: c,
                    control,
                    rtol: self.rtol,
                    atol: self.atol,
                };
                let point = hull_heading_point::<D, N, P>(
                    self.model,
                    self.hydro,
                    &s.sea,
                    0.0,
                    &self.y0,
                    &self.locked,
                    &opts,
                )?;
                Ok(point.mean_power_w)
            })
            .collect()
    }

    /// c_PTO and the law at `x`: the varied c_PTO and k_PTO in place of the case's.
    fn at(&self, bounds: &[Bound], x: &[f64]) -> Result<(f64, Control), StudyError> {
        let (mut c, mut control) = (self.c_pto, self.control);
        for (b, &v) in bounds.iter().zip(x) {
            match b.variable {
                Variable::CPto => c = v,
                Variable::KPto => control = control.with_stiffness(v),
                other => {
                    return Err(StudyError::Optimize(format!(
                        "a hull with BEM data takes c_pto and k_pto only, found {}",
                        other.name()
                    )));
                }
            }
        }
        Ok((c, control))
    }
}

impl<D: Dynamics<N> + Sync + ?Sized, const N: usize, const P: usize> Evaluate
    for HullCase<'_, D, N, P>
{
    fn evaluate(&self, bounds: &[Bound], x: &[f64]) -> Result<Point, StudyError> {
        let (c, control) = self.at(bounds, x)?;
        let powers = self.powers(c, control)?;
        Ok(match self.objective {
            HullObjective::MeanPower | HullObjective::Scatter => {
                let total: f64 = self.seas.iter().map(|s| s.probability).sum();
                let weighted: f64 = self
                    .seas
                    .iter()
                    .zip(&powers)
                    .map(|(s, p)| s.probability * p)
                    .sum();
                Point {
                    power: weighted / total,
                    cases: (self.objective == HullObjective::Scatter).then_some(powers),
                    ..Point::default()
                }
            }
            HullObjective::Seeds { kappa } => Point {
                power: mean_less_spread(&powers, kappa),
                seeds: Some(powers),
                ..Point::default()
            },
        })
    }
}
