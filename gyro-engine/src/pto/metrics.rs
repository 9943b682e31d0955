//! The PTO's metrics over a run (docs/pto.md §2), from the steps' dense output: mean and
//! peak power, their ratio, RMS and peak torque, the reactive-power fraction and the
//! largest precession rate.

use std::ops::ControlFlow;

use serde::Serialize;

use crate::analysis::extremes::brent;
use crate::analysis::power::gauss_legendre_8_nodes;
use crate::integrate::{Observer, Step};

use super::law::Pto;

/// The metrics of one run's PTO (what `simulate --json` reports as `pto_metrics`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PtoMetrics {
    /// The law's name (`damper`, `spring-damper`, …).
    pub law: &'static str,
    /// Mean absorbed power `∫ P dt / span`, W (net: reactive power counted negative).
    pub mean_power_w: f64,
    /// The largest instantaneous power `max P`, W.
    pub peak_power_w: f64,
    /// `peak_power_w / mean_power_w` (a rating's cost per mean watt; NaN at zero mean).
    pub peak_to_mean: f64,
    /// RMS PTO torque `√(∫ τ² dt / span)`, N m.
    pub rms_torque_nm: f64,
    /// The largest |τ_PTO|, N m.
    pub peak_torque_nm: f64,
    /// The reactive-power fraction `∫ P⁻ dt / ∫ P⁺ dt`: the energy the PTO sends back into
    /// the gyro per joule it takes (0 for a passive law; P⁺ = max(P, 0), P⁻ = max(−P, 0)).
    pub reactive_fraction: f64,
    /// The largest |ε̇|, rad/s.
    pub max_eps_dot: f64,
    /// For a switching law (latching, declutching): the number of switches in the run
    /// (each latch and release, declutch and engagement; set by whoever ran it).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub switches: Option<u64>,
}

/// Accumulates [`PtoMetrics`] from the steps of a run: an [`Observer`] that never stops
/// it. Integrals are 8-point Gauss–Legendre on each step's dense output (exact for the
/// damper's `c ε̇²` on DOP853's degree-7 interpolant; for the clipped laws, whose torque
/// has kinks inside a step, of the interpolant's own order away from them); peaks are
/// taken at the step ends, the quadrature nodes and the extremes of ε̇ (located as the
/// power meter locates them).
#[derive(Clone, Debug)]
pub struct PtoMeter {
    pub(crate) pto: Pto,
    angle: usize,
    rate: usize,
    t_first: Option<f64>,
    t_last: f64,
    energy: f64,
    positive: f64,
    negative: f64,
    torque_sq: f64,
    peak_power: f64,
    peak_torque: f64,
    max_rate: f64,
}

impl PtoMeter {
    /// A meter of a one-coordinate run (state `[ε, ε̇]`).
    pub fn new(pto: Pto) -> Self {
        Self::on_coordinate(pto, 0, 1)
    }

    /// A meter of the PTO on the state's angle at `angle` and rate at `rate`.
    pub fn on_coordinate(pto: Pto, angle: usize, rate: usize) -> Self {
        PtoMeter {
            pto,
            angle,
            rate,
            t_first: None,
            t_last: 0.0,
            energy: 0.0,
            positive: 0.0,
            negative: 0.0,
            torque_sq: 0.0,
            peak_power: f64::NEG_INFINITY,
            peak_torque: 0.0,
            max_rate: 0.0,
        }
    }

    fn peak(&mut self, t: f64, eps: f64, eps_dot: f64) {
        let tau = self.pto.torque(t, eps, eps_dot);
        self.peak_power = self.peak_power.max(self.pto.power(t, eps, eps_dot));
        self.peak_torque = self.peak_torque.max(tau.abs());
        self.max_rate = self.max_rate.max(eps_dot.abs());
    }

    /// The metrics so far (zeros and NaN ratios before any step).
    pub fn metrics(&self) -> PtoMetrics {
        let span = self.t_first.map_or(0.0, |t0| self.t_last - t0);
        let per = |x: f64| if span > 0.0 { x / span } else { 0.0 };
        let mean = per(self.energy);
        let peak = if self.peak_power.is_finite() {
            self.peak_power
        } else {
            0.0
        };
        PtoMetrics {
            law: self.pto.control.name(),
            mean_power_w: mean,
            peak_power_w: peak,
            peak_to_mean: if mean != 0.0 { peak / mean } else { f64::NAN },
            rms_torque_nm: per(self.torque_sq).sqrt(),
            peak_torque_nm: self.peak_torque,
            reactive_fraction: if self.positive > 0.0 {
                self.negative / self.positive
            } else {
                f64::NAN
            },
            max_eps_dot: self.max_rate,
            switches: None,
        }
    }
}

impl<const N: usize> Observer<N> for PtoMeter {
    fn observe(&mut self, step: &Step<'_, N>) -> ControlFlow<()> {
        let (t0, t1) = (step.t_old, step.t_new);
        let (a, r) = (self.angle, self.rate);
        if self.t_first.is_none() {
            self.t_first = Some(t0);
            self.peak(t0, step.y_old[a], step.y_old[r]);
        }
        self.t_last = t1;
        for (t, w) in gauss_legendre_8_nodes(t0, t1) {
            let y = step.dense(t);
            let p = self.pto.power(t, y[a], y[r]);
            let tau = self.pto.torque(t, y[a], y[r]);
            self.energy += w * p;
            self.positive += w * p.max(0.0);
            self.negative += w * (-p).max(0.0);
            self.torque_sq += w * tau * tau;
            self.peak(t, y[a], y[r]);
        }
        self.peak(t1, step.y_new[a], step.y_new[r]);
        let (f0, f1) = (step.f_old[r], step.f_new[r]);
        if f0 * f1 < 0.0 {
            let t = brent(|t| step.dense_derivative(t)[r], t0, t1, f0, f1);
            let y = step.dense(t);
            self.peak(t, y[a], y[r]);
        }
        ControlFlow::Continue(())
    }
}
