//! Prescribed platform motion Φ(t) = (δ, θ, ψ)(t): roll δ, pitch θ, yaw ψ (rad), with their
//! exact rates Φ̇ and accelerations Φ̈ (docs/equations.md §1, docs/analyses.md §8).
//!
//! Three excitations implement [`Excitation`]:
//!
//! - [`Harmonic`] — each axis `A cos(ω_r t)`, ω_r = 2π/T, one period T for all axes (the
//!   paper's regular waves; CLI `--roll-deg/--pitch-deg/--yaw-deg`, `--period`).
//! - [`Chirp`] — a linear sweep between two periods over `[0, duration]`, frequency or period
//!   linear in time, with the exact phase integral (CLI `--chirp up|down`, `--period-range`,
//!   `--sweep`). The paper sweeps periods 3–15 s over 30,000 s.
//! - [`Irregular`] — pitch from a JONSWAP-shaped spectrum with seeded random phases (beyond the
//!   paper); the realization's variance matches the spectrum's m0.
//!
//! The simulator calls [`Excitation::motion`] at every right-hand-side evaluation, so the
//! implementations do one `sin_cos` per shared phase (harmonic, chirp) or per spectral
//! component (irregular) and nothing else that is expensive.

mod chirp;
mod harmonic;
mod irregular;
mod series;

pub use chirp::{Chirp, Direction, Sweep};
pub use harmonic::Harmonic;
pub use irregular::{Irregular, Jonswap, SplitMix64};

use crate::model::PlatformMotion;
use crate::series::MotionSeries;

/// Index of roll δ in [`PlatformMotion`] arrays.
pub const ROLL: usize = 0;
/// Index of pitch θ in [`PlatformMotion`] arrays.
pub const PITCH: usize = 1;
/// Index of yaw ψ in [`PlatformMotion`] arrays.
pub const YAW: usize = 2;

/// A prescribed platform motion Φ(t) = (δ, θ, ψ)(t).
pub trait Excitation: Send + Sync {
    /// Angles Φ (rad), rates Φ̇ (rad/s) and accelerations Φ̈ (rad/s²) at time `t` (s).
    /// Called for every right-hand-side evaluation: implementations keep it cheap.
    fn motion(&self, t: f64) -> PlatformMotion;

    /// The instantaneous forcing period (s) at time `t`: T for a harmonic excitation, the
    /// chirp's 1/f(t), the peak period T_p for an irregular sea. Used to size averaging
    /// windows (e.g. the 24-period moving mean of power) and for stroboscopic sampling.
    fn forcing_period(&self, t: f64) -> f64;

    /// Times in `[t0, t1]` (ascending) of the maxima of the prescribed pitch θ(t): the
    /// stroboscopic instants at which ε̇_m is sampled (docs/analyses.md §5).
    ///
    /// The default scans θ̇ with a step of 1/64 of the forcing period and refines each
    /// `+ → −` sign change of θ̇ by a safeguarded Newton iteration; [`Harmonic`] and [`Chirp`]
    /// override it with closed forms.
    fn pitch_maxima(&self, t0: f64, t1: f64) -> Vec<f64> {
        scan_pitch_maxima(self, t0, t1, |t| self.forcing_period(t) / 64.0)
    }

    /// The Taylor series of Φ, Φ̇ and Φ̈ at `t` to `order` (≤
    /// [`MAX_ORDER`](crate::series::MAX_ORDER)), written to `out`, and the time up to which
    /// they hold (the next point where the motion is not analytic: a chirp's end, or ∞);
    /// `None` for an excitation that has none (the default), which the Taylor integrator
    /// then refuses. [`Harmonic`], [`Chirp`] and [`Irregular`] have them
    /// (excitation/series.rs).
    fn series(&self, _t: f64, _order: usize, _out: &mut MotionSeries) -> Option<f64> {
        None
    }
}

impl<E: Excitation + ?Sized> Excitation for &E {
    fn motion(&self, t: f64) -> PlatformMotion {
        (**self).motion(t)
    }
    fn forcing_period(&self, t: f64) -> f64 {
        (**self).forcing_period(t)
    }
    fn pitch_maxima(&self, t0: f64, t1: f64) -> Vec<f64> {
        (**self).pitch_maxima(t0, t1)
    }
    fn series(&self, t: f64, order: usize, out: &mut MotionSeries) -> Option<f64> {
        (**self).series(t, order, out)
    }
}

/// An excitation parameter out of range. The message names the parameter (by its CLI flag
/// where there is one), what was expected and what was found.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{field}: expected {expected}, found {found}")]
pub struct ExcitationError {
    /// The parameter, e.g. `period`, `period-range`, `duration`, `pitch amplitude`.
    pub field: &'static str,
    /// What a valid value looks like.
    pub expected: &'static str,
    /// The offending value, formatted.
    pub found: String,
}

impl ExcitationError {
    pub(crate) fn new(field: &'static str, expected: &'static str, found: impl ToString) -> Self {
        Self {
            field,
            expected,
            found: found.to_string(),
        }
    }
}

/// The motion of axes that all follow `A_i cos φ(t)` with one phase: angle `A cos φ`,
/// rate `−A φ̇ sin φ`, acceleration `−A (φ̈ sin φ + φ̇² cos φ)`, given `(sin φ, cos φ)`,
/// φ̇ and φ̈. Axes with zero amplitude stay exactly at rest.
#[inline(always)]
pub(crate) fn cosine_motion(
    amplitude: &[f64; 3],
    (s, c): (f64, f64),
    phase_rate: f64,
    phase_accel: f64,
) -> PlatformMotion {
    let rate = -phase_rate * s;
    let accel = -(phase_accel * s + phase_rate * phase_rate * c);
    let mut m = PlatformMotion::default();
    for (i, &a) in amplitude.iter().enumerate() {
        if a != 0.0 {
            m.angle[i] = a * c;
            m.rate[i] = a * rate;
            m.accel[i] = a * accel;
        }
    }
    m
}

/// The phase, in cycles, of the pitch maxima of `θ_a cos φ`: 0 for θ_a ≥ 0, ½ for θ_a < 0
/// (where the cosine is at its minimum).
pub(crate) fn pitch_maximum_offset(pitch_amplitude: f64) -> f64 {
    if pitch_amplitude < 0.0 { 0.5 } else { 0.0 }
}

/// The pitch maxima in `[t0, t1]` of an excitation whose n-th maximum `maximum(n)` is at
/// `cycles(t) = n + offset` (`cycles`: the forcing phase in cycles, increasing; `offset`:
/// [`pitch_maximum_offset`]), from the closed form.
pub(crate) fn closed_form_pitch_maxima(
    t0: f64,
    t1: f64,
    cycles: impl Fn(f64) -> f64,
    offset: f64,
    maximum: impl Fn(i64) -> f64,
) -> Vec<f64> {
    if !(t0.is_finite() && t1.is_finite()) || t1 < t0 {
        return Vec::new();
    }
    let first = (cycles(t0) - offset).ceil() as i64;
    let last = (cycles(t1) - offset).floor() as i64;
    // The index estimate rounds either way (n·T/T, or the phase of its own inverse, can
    // land an ulp off n), so one more candidate on each side, each computed exactly as
    // `maximum` does: a boundary that *is* a maximum is kept.
    (first - 1..=last + 1)
        .map(maximum)
        .filter(|t| (t0..=t1).contains(t))
        .collect()
}

/// Checks `x` is finite and strictly positive.
pub(crate) fn positive(field: &'static str, x: f64) -> Result<f64, ExcitationError> {
    if x.is_finite() && x > 0.0 {
        Ok(x)
    } else {
        Err(ExcitationError::new(field, "a finite number > 0", x))
    }
}

/// Checks `x` is finite and at least `min` (`expected` says so in the error).
pub(crate) fn at_least(
    field: &'static str,
    expected: &'static str,
    x: f64,
    min: f64,
) -> Result<f64, ExcitationError> {
    if x.is_finite() && x >= min {
        Ok(x)
    } else {
        Err(ExcitationError::new(field, expected, x))
    }
}

/// The value the keyword `s` names among `choices` (for `FromStr`); an error on `field`
/// expecting `expected` for any other.
pub(crate) fn keyword<T: Copy>(
    field: &'static str,
    expected: &'static str,
    s: &str,
    choices: &[(&str, T)],
) -> Result<T, ExcitationError> {
    choices
        .iter()
        .find(|(k, _)| *k == s)
        .map(|&(_, v)| v)
        .ok_or_else(|| ExcitationError::new(field, expected, format!("`{s}`")))
}

/// Checks every amplitude is finite.
pub(crate) fn finite_amplitudes(amplitude: [f64; 3]) -> Result<[f64; 3], ExcitationError> {
    const NAMES: [&str; 3] = ["roll amplitude", "pitch amplitude", "yaw amplitude"];
    for (a, name) in amplitude.iter().zip(NAMES) {
        if !a.is_finite() {
            return Err(ExcitationError::new(name, "a finite angle (rad)", a));
        }
    }
    Ok(amplitude)
}

/// Pitch maxima in `[t0, t1]` by scanning θ̇ with a step `step(t)` and refining every
/// `+ → −` sign change of θ̇ (Newton on θ̇ with derivative θ̈, kept inside the bracket,
/// bisection when Newton leaves it).
pub(crate) fn scan_pitch_maxima<E: Excitation + ?Sized>(
    e: &E,
    t0: f64,
    t1: f64,
    step: impl Fn(f64) -> f64,
) -> Vec<f64> {
    let mut out = Vec::new();
    if !(t0.is_finite() && t1.is_finite()) || t1 < t0 {
        return out;
    }
    let mut a = t0;
    let ma = e.motion(a);
    let mut ra = ma.rate[PITCH];
    if ra == 0.0 && ma.accel[PITCH] < 0.0 {
        out.push(a);
    }
    while a < t1 {
        let h = step(a);
        if !(h.is_finite() && h > 0.0) {
            break;
        }
        let b = (a + h).min(t1);
        let rb = e.motion(b).rate[PITCH];
        if ra > 0.0 && rb <= 0.0 {
            out.push(refine_pitch_maximum(e, a, b));
        }
        a = b;
        ra = rb;
    }
    out
}

/// The root of θ̇ in `(a, b]` given θ̇(a) > 0 ≥ θ̇(b): safeguarded Newton.
fn refine_pitch_maximum<E: Excitation + ?Sized>(e: &E, mut a: f64, mut b: f64) -> f64 {
    let mut t = 0.5 * (a + b);
    for _ in 0..100 {
        let m = e.motion(t);
        let (r, dr) = (m.rate[PITCH], m.accel[PITCH]);
        if r == 0.0 {
            return t;
        }
        if r > 0.0 {
            a = t;
        } else {
            b = t;
        }
        let newton = t - r / dr;
        let next = if newton > a && newton < b {
            newton
        } else {
            0.5 * (a + b)
        };
        let tol = 8.0 * f64::EPSILON * t.abs().max(1.0);
        if (next - t).abs() <= tol || b - a <= tol {
            return next;
        }
        t = next;
    }
    t
}

/// Test support shared by the excitations' tests.
#[cfg(test)]
pub(crate) mod testing {
    use super::Excitation;

    /// Asserts that every axis's rate and acceleration at `t` equal central differences
    /// (step `h`) of its angle and rate, to 1e-7 of the local scale (A ω for rates, A ω²
    /// for accelerations, with `amplitude` A and the angular frequency `omega` ω).
    pub fn assert_rates_match_differences<E: Excitation + ?Sized + std::fmt::Debug>(
        exc: &E,
        amplitude: [f64; 3],
        t: f64,
        h: f64,
        omega: f64,
    ) {
        let (mm, m0, mp) = (exc.motion(t - h), exc.motion(t), exc.motion(t + h));
        for (i, a) in amplitude.iter().map(|a| a.abs()).enumerate() {
            let fd_rate = (mp.angle[i] - mm.angle[i]) / (2.0 * h);
            let fd_accel = (mp.rate[i] - mm.rate[i]) / (2.0 * h);
            assert!(
                (fd_rate - m0.rate[i]).abs() <= 1e-7 * a * omega,
                "{exc:?} t={t} axis {i}: rate {fd_rate} vs {}",
                m0.rate[i]
            );
            assert!(
                (fd_accel - m0.accel[i]).abs() <= 1e-7 * a * omega * omega,
                "{exc:?} t={t} axis {i}: accel {fd_accel} vs {}",
                m0.accel[i]
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A trait object, boxed, still dispatches; the default maxima scan finds the harmonic
    /// maxima that the closed form gives.
    #[test]
    fn default_scan_agrees_with_closed_form() {
        struct Plain(Harmonic);
        impl Excitation for Plain {
            fn motion(&self, t: f64) -> PlatformMotion {
                self.0.motion(t)
            }
            fn forcing_period(&self, t: f64) -> f64 {
                self.0.forcing_period(t)
            }
        }
        let h = Harmonic::new([0.0, 0.1, 0.0], 7.3).unwrap();
        let plain: &dyn Excitation = &Plain(h.clone());
        let scanned = plain.pitch_maxima(-1.0, 100.0);
        let exact = h.pitch_maxima(-1.0, 100.0);
        assert_eq!(scanned.len(), exact.len());
        assert_eq!(exact.len(), 14); // t = 0, 7.3, …, 94.9
        for (s, x) in scanned.iter().zip(&exact) {
            assert!((s - x).abs() < 1e-9, "{s} vs {x}");
        }
    }

    #[test]
    fn errors_name_the_field() {
        let e = Harmonic::new([0.0, 0.1, 0.0], -1.0).unwrap_err();
        assert_eq!(e.field, "period");
        assert_eq!(
            e.to_string(),
            "period: expected a finite number > 0, found -1"
        );
        let e = Harmonic::new([0.0, f64::NAN, 0.0], 1.0).unwrap_err();
        assert_eq!(e.field, "pitch amplitude");
    }
}
