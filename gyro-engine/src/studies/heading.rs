//! Mean PTO power against the waves' heading (`gyro-sim heading-sweep`, docs/cli.md §16),
//! for a hull with BEM data and for a prescribed platform.
//!
//! * A hull ([`hull_heading_sweep`]): the sea's components all turned by β (a regular
//!   wave's heading, or a JONSWAP sea's mean heading with its spreading about it), the
//!   excitation X(ω, β) from the files, one run per heading.
//! * A prescribed platform ([`prescribed_heading_sweep`]): the platform follows the wave
//!   slope of amplitude A, split by the heading into pitch A cos β and roll −A sin β (for
//!   η = a cos(ωt − k·x): θ = −∂η/∂x, δ = +∂η/∂y; docs/hydro.md §7), so the paper's model
//!   has a heading too.
//!
//! Each run starts from rest; the mean power is taken over `[transient, duration]` by the
//! crate's power quadrature on the dense output ([`EnergyMeter`]). The headings run in
//! parallel, results in input order.

use serde::{Deserialize, Serialize};

use super::{Progress, StudyError};
use crate::analysis::EnergyMeter;
use crate::excitation::Harmonic;
use crate::hull::HullHydro;
use crate::hull::run::{HullRunConfig, run_hull};
use crate::hull::waves::{Sea, WaveField};
use crate::integrate::{ControlFlow, Step};
use crate::model::Dynamics;
use crate::pto::{Control, Pto, PtoLaw};
use crate::simulate::tree::TreeRunError;
use crate::simulate::{Integrator, OneCoordinate, RunConfig};

/// The settings of a heading sweep.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeadingOptions {
    /// Each run's length from rest, s.
    pub duration: f64,
    /// The start of the averaging window, s (< `duration`).
    pub transient: f64,
    /// c_PTO of every joint, N m s/rad.
    pub c_pto: f64,
    /// The torque law of every joint (no switching law: docs/pto.md §1.6).
    pub control: Control,
    /// DOP853's relative tolerance.
    pub rtol: f64,
    /// DOP853's absolute tolerance.
    pub atol: f64,
}

/// The mean power at one heading.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct HeadingPoint {
    /// β, degrees.
    pub heading_deg: f64,
    /// The mean absorbed power of all the PTOs over the window, W.
    pub mean_power_w: f64,
    /// Each PTO's mean power, W, in coordinate order (one entry for a one-coordinate
    /// model: its own).
    pub units_w: Vec<f64>,
}

/// A run of a hull at a heading that could not be made.
fn hull_failed(e: TreeRunError) -> StudyError {
    match e {
        TreeRunError::Integrate(e) => StudyError::Integrate(e),
        TreeRunError::Loads(msg) => StudyError::Hull(msg),
    }
}

/// The sea `sea` turned by `by_deg`: every component's heading plus β.
pub fn turned(sea: &Sea, by_deg: f64) -> Sea {
    let mut s = sea.clone();
    for c in &mut s.components {
        c.heading_deg += by_deg;
    }
    s
}

/// The mean power of a hull (N coordinates: its free rotations, then one joint per PTO;
/// a state of P numbers) in `sea` turned by `heading_deg`, from `y0` (2N numbers).
///
/// # Errors
/// A heading outside the BEM data; the integrator's errors.
#[allow(clippy::too_many_arguments)]
pub fn hull_heading_point<D, const N: usize, const P: usize>(
    model: &D,
    hydro: &HullHydro,
    sea: &Sea,
    heading_deg: f64,
    y0: &[f64],
    locked: &[f64],
    opts: &HeadingOptions,
) -> Result<HeadingPoint, StudyError>
where
    D: Dynamics<N> + ?Sized,
{
    let sea = turned(sea, heading_deg);
    let waves = WaveField::new(&sea, hydro)
        .map_err(|e| StudyError::Hull(format!("heading {heading_deg}°: {e}")))?;
    let waves = if sea.components.len() > 1 {
        waves.tabulated(0.0, opts.duration)
    } else {
        waves
    };
    let nr = hydro.rotations.len();
    let joints = N - nr;
    let cfg = HullRunConfig {
        t0: 0.0,
        t_end: opts.duration,
        y0: y0.to_vec(),
        pto: vec![PtoLaw::Constant(opts.c_pto); joints],
        control: vec![opts.control; joints],
        locked: locked.to_vec(),
        integrator: Integrator::dop853(opts.rtol, opts.atol),
    };
    let mut meters = vec![EnergyMeter::new(opts.transient, opts.duration); joints];
    let c = opts.c_pto;
    let pto = Pto::new(PtoLaw::Constant(c), opts.control);
    let mut observe = |step: &Step<'_, P>| {
        for (k, m) in meters.iter_mut().enumerate() {
            let i = nr + k;
            // The damper as before (its exact quadrature of c ε̇²), any other law by its power.
            if pto.is_damper() {
                step.project([i, N + i], |s| m.observe(s, |_| c));
            } else {
                step.project([i, N + i], |s| m.observe_pto(s, &pto));
            }
        }
        ControlFlow::Continue(())
    };
    run_hull::<D, _, N, P>(model, hydro, &waves, &cfg, &mut observe).map_err(hull_failed)?;
    let units_w: Vec<f64> = meters.iter().map(EnergyMeter::mean_power).collect();
    Ok(HeadingPoint {
        heading_deg,
        mean_power_w: units_w.iter().sum(),
        units_w,
    })
}

/// [`hull_heading_point`] at every heading, in parallel, in input order.
///
/// # Errors
/// The first heading's that failed.
#[allow(clippy::too_many_arguments)]
pub fn hull_heading_sweep<D, const N: usize, const P: usize>(
    model: &D,
    hydro: &HullHydro,
    sea: &Sea,
    headings_deg: &[f64],
    y0: &[f64],
    locked: &[f64],
    opts: &HeadingOptions,
    progress: &dyn Progress,
) -> Result<Vec<HeadingPoint>, StudyError>
where
    D: Dynamics<N> + Sync + ?Sized,
{
    super::par_cases(headings_deg, progress, |&b| {
        hull_heading_point::<D, N, P>(model, hydro, sea, b, y0, locked, opts)
    })
}

/// The platform's amplitudes `[roll, pitch, yaw]` (degrees) for a wave slope of
/// amplitude `slope_deg` at heading β: roll −A sin β, pitch A cos β.
pub fn slope_split(slope_deg: f64, heading_deg: f64) -> [f64; 3] {
    let (s, c) = heading_deg.to_radians().sin_cos();
    [-slope_deg * s, slope_deg * c, 0.0]
}

/// The mean power of a model on a prescribed platform following a wave slope of
/// `slope_deg` at period `period` and heading β.
///
/// # Errors
/// The excitation's (amplitudes above 90°), the integrator's.
pub fn prescribed_heading_point<R: OneCoordinate + ?Sized>(
    model: &R,
    slope_deg: f64,
    period: f64,
    heading_deg: f64,
    opts: &HeadingOptions,
) -> Result<HeadingPoint, StudyError> {
    let exc = Harmonic::from_degrees(slope_split(slope_deg, heading_deg), period)?;
    let cfg = RunConfig::new(opts.duration, PtoLaw::Constant(opts.c_pto))
        .with_integrator(Integrator::dop853(opts.rtol, opts.atol));
    let mut meter = EnergyMeter::new(opts.transient, opts.duration);
    let c = opts.c_pto;
    let mut observe = |step: &Step<'_>| {
        meter.observe(step, |_| c);
        ControlFlow::Continue(())
    };
    model.run_coordinate(&exc, &cfg, &mut observe)?;
    let w = meter.mean_power();
    Ok(HeadingPoint {
        heading_deg,
        mean_power_w: w,
        units_w: vec![w],
    })
}

/// [`prescribed_heading_point`] at every heading, in parallel, in input order.
///
/// # Errors
/// The first heading's that failed.
pub fn prescribed_heading_sweep<R: OneCoordinate + ?Sized>(
    model: &R,
    slope_deg: f64,
    period: f64,
    headings_deg: &[f64],
    opts: &HeadingOptions,
    progress: &dyn Progress,
) -> Result<Vec<HeadingPoint>, StudyError> {
    super::par_cases(headings_deg, progress, |&b| {
        prescribed_heading_point(model, slope_deg, period, b, opts)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hull::waves::Component;

    #[test]
    fn the_slope_splits_into_pitch_ahead_and_roll_abeam() {
        let [r, p, y] = slope_split(8.0, 0.0);
        assert_eq!((r, p, y), (-0.0, 8.0, 0.0));
        let [r, p, _] = slope_split(8.0, 90.0);
        assert!((r + 8.0).abs() < 1e-12 && p.abs() < 1e-12, "{r} {p}");
        let [r, p, _] = slope_split(8.0, 30.0);
        assert!((r + 4.0).abs() < 1e-12 && (p - 8.0 * 0.75f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn turning_a_sea_turns_every_component_and_nothing_else() {
        let c = |h: f64| Component {
            amplitude: 0.5,
            omega: 1.0,
            phase: 0.3,
            heading_deg: h,
        };
        let sea = Sea {
            components: vec![c(-10.0), c(5.0)],
            period: 6.0,
        };
        let t = turned(&sea, 30.0);
        assert_eq!(t.components, vec![c(20.0), c(35.0)]);
        assert_eq!(t.period, 6.0);
    }
}
