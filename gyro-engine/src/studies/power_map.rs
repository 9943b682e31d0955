//! The map of the best mean power (`gyro-sim power-map`, the paper's Fig. 14): for every
//! harmonic case of a grid of periods × amplitudes, one slow c_PTO ramp, its optimum. A
//! hull with BEM data is mapped over periods × wave heights instead: the same ramp, the
//! hull in regular waves of each height ([`hull_power_map`]).

use super::regime::RegimeOptions;
use super::sweep::{Ramp, RampSweep, ramp_group, ramp_sweep};
use super::{Progress, StudyError, SweepOptimum};
use crate::excitation::Harmonic;
use crate::simulate::OneCoordinate;
use serde::{Deserialize, Serialize};

/// Settings of the power map.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PowerMapOptions {
    /// The ramp's end value, N m s/rad (the paper explores 0 to 2·10⁴).
    pub c_max: f64,
    /// The ramp's length in forcing periods.
    pub ramp_periods: usize,
    /// DOP853's relative tolerance.
    pub rtol: f64,
    /// DOP853's absolute tolerance.
    pub atol: f64,
}

impl Default for PowerMapOptions {
    fn default() -> Self {
        PowerMapOptions {
            c_max: 2e4,
            ramp_periods: 2000,
            rtol: 1e-9,
            atol: 1e-9,
        }
    }
}

/// One case of the map (read back by `gyro-sim merge`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PowerPoint {
    /// Forcing period, s.
    pub period_s: f64,
    /// Pitch amplitude θ_a, degrees (0 on a hull: its pitch is not prescribed).
    pub amplitude_deg: f64,
    /// A hull's regular wave height H, crest to trough, m (absent for prescribed motion,
    /// whose output is unchanged).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wave_height_m: Option<f64>,
    /// The largest 24-period moving mean power along the ramp, W.
    pub best_mean_power_w: f64,
    /// The c_PTO where it occurs, N m s/rad.
    pub optimal_c_pto: f64,
}

/// The ramp's settings of a power map's case.
fn ramp_options(opts: &PowerMapOptions) -> RegimeOptions {
    RegimeOptions {
        rtol: opts.rtol,
        atol: opts.atol,
        ..RegimeOptions::default()
    }
}

/// A ramp's optimum, 0 W at c_PTO 0 when no window is a candidate.
fn optimum_of(ramp: RampSweep) -> SweepOptimum {
    ramp.optimum.unwrap_or(SweepOptimum {
        c_pto: 0.0,
        mean_power_w: 0.0,
    })
}

/// The optimum of one slow ramp 0 → c_max over `excitation`.
fn ramp_optimum<R: OneCoordinate + ?Sized>(
    model: &R,
    excitation: &Harmonic,
    opts: &PowerMapOptions,
) -> Result<SweepOptimum, StudyError> {
    let ropts = ramp_options(opts);
    let ramp = ramp_sweep(
        model,
        excitation,
        0.0,
        opts.c_max,
        opts.ramp_periods,
        &ropts,
    )?;
    Ok(optimum_of(ramp))
}

/// A point of a prescribed-motion map.
fn pitch_point(period_s: f64, amplitude_deg: f64, best: SweepOptimum) -> PowerPoint {
    PowerPoint {
        period_s,
        amplitude_deg,
        wave_height_m: None,
        best_mean_power_w: best.mean_power_w,
        optimal_c_pto: best.c_pto,
    }
}

/// The ramp optimum of one harmonic pitch case.
pub fn power_point<R: OneCoordinate + ?Sized>(
    model: &R,
    period: f64,
    amplitude_deg: f64,
    opts: &PowerMapOptions,
) -> Result<PowerPoint, StudyError> {
    Ok(power_group(model, &[(period, amplitude_deg)], opts)?.remove(0))
}

/// The ramp optima of `cases` (period, amplitude) on one thread, in one batch of lockstep
/// lanes where the Taylor method runs them ([`ramp_group`]).
fn power_group<R: OneCoordinate + ?Sized>(
    model: &R,
    cases: &[(f64, f64)],
    opts: &PowerMapOptions,
) -> Result<Vec<PowerPoint>, StudyError> {
    let excitations = cases
        .iter()
        .map(|&(p, a)| Harmonic::from_degrees([0.0, a, 0.0], p))
        .collect::<Result<Vec<_>, _>>()?;
    let (c_max, n) = (opts.c_max, opts.ramp_periods);
    let sweeps = ramp_group(model, &excitations, 0.0, c_max, n, &ramp_options(opts))?;
    Ok(cases
        .iter()
        .zip(sweeps)
        .map(|(&(p, a), s)| pitch_point(p, a, optimum_of(s)))
        .collect())
}

/// Every case of `periods × amplitudes`, in parallel, period-major in input order; where
/// the Taylor method runs them (a model with series), in batches of four lanes
/// (the points are the same to the last bit).
pub fn power_map<R: OneCoordinate + ?Sized>(
    model: &R,
    periods: &[f64],
    amplitudes_deg: &[f64],
    opts: &PowerMapOptions,
    progress: &dyn Progress,
) -> Result<Vec<PowerPoint>, StudyError> {
    let cases = super::grid(periods, amplitudes_deg);
    let batched = match cases.first() {
        Some(&(p, a)) => {
            let exc = Harmonic::from_degrees([0.0, a, 0.0], p)?;
            let (c_max, n) = (opts.c_max, opts.ramp_periods);
            let ramp = Ramp::new(model.equation(), &exc, 0.0, c_max, n, &ramp_options(opts));
            super::taylor(&ramp.cfg)
        }
        None => false,
    };
    super::par_batched(
        &cases,
        progress,
        batched,
        |&(p, a)| power_point(model, p, a, opts),
        |group| power_group(model, group, opts),
    )
}

/// The ramp optimum of a hull in regular waves of height `height_m` at `period`: `hull`
/// is the hull in those waves (`crate::hull::coordinate::HullCoordinate` holds the
/// height and heading); the harmonic excitation handed to it is its clock only, the
/// wave's period, with no prescribed motion.
pub fn hull_power_point<R: OneCoordinate + ?Sized>(
    hull: &R,
    period: f64,
    height_m: f64,
    opts: &PowerMapOptions,
) -> Result<PowerPoint, StudyError> {
    let clock = Harmonic::from_degrees([0.0; 3], period)?;
    let best = ramp_optimum(hull, &clock, opts)?;
    Ok(PowerPoint {
        period_s: period,
        amplitude_deg: 0.0,
        wave_height_m: Some(height_m),
        best_mean_power_w: best.mean_power_w,
        optimal_c_pto: best.c_pto,
    })
}

/// Every case of `periods × heights_m`, in parallel, period-major in input order:
/// `hulls[j]` is the hull in regular waves of height `heights_m[j]`.
///
/// # Panics
///
/// If `hulls` and `heights_m` differ in length (a caller's bug).
pub fn hull_power_map<R: OneCoordinate + Sync + ?Sized>(
    hulls: &[&R],
    heights_m: &[f64],
    periods: &[f64],
    opts: &PowerMapOptions,
    progress: &dyn Progress,
) -> Result<Vec<PowerPoint>, StudyError> {
    assert_eq!(hulls.len(), heights_m.len(), "one hull per wave height");
    let index: Vec<usize> = (0..heights_m.len()).collect();
    let cases = super::grid(periods, &index);
    super::par_cases(&cases, progress, |&(p, j)| {
        hull_power_point(hulls[j], p, heights_m[j], opts)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(wave_height_m: Option<f64>) -> PowerPoint {
        PowerPoint {
            period_s: 5.0,
            amplitude_deg: if wave_height_m.is_some() { 0.0 } else { 8.0 },
            wave_height_m,
            best_mean_power_w: 1234.5,
            optimal_c_pto: 4750.0,
        }
    }

    /// A prescribed case serializes as before the hulls (no `wave_height_m`), so the
    /// maps and figures already written stay byte-identical; both read back.
    #[test]
    fn power_map_points_keep_the_prescribed_form() {
        let text = serde_json::to_string(&point(None)).unwrap();
        assert_eq!(
            text,
            r#"{"period_s":5.0,"amplitude_deg":8.0,"best_mean_power_w":1234.5,"optimal_c_pto":4750.0}"#
        );
        assert_eq!(
            serde_json::from_str::<PowerPoint>(&text).unwrap(),
            point(None)
        );
        let hull = serde_json::to_string(&point(Some(1.5))).unwrap();
        assert!(hull.contains(r#""wave_height_m":1.5"#), "{hull}");
        assert_eq!(
            serde_json::from_str::<PowerPoint>(&hull).unwrap(),
            point(Some(1.5))
        );
    }
}
