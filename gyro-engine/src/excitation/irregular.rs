//! Irregular pitch from a JONSWAP-shaped spectrum with seeded random phases (beyond the
//! paper).

use std::f64::consts::TAU;

use super::{Excitation, ExcitationError, PITCH, at_least, positive, scan_pitch_maxima};
use crate::model::PlatformMotion;

/// SplitMix64 (Steele, Lea & Flood 2014; Vigna's reference constants): a tiny, fast,
/// well-mixed 64-bit generator.
///
/// Written here rather than taken from the `rand` crate on purpose: a realization must be
/// bit-for-bit the same on every machine and with every build, for as long as the project
/// lives, and `rand`'s generators and its float conversions are free to change between
/// versions. It also keeps the library free of a dependency for twenty lines of code.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    /// A generator seeded with `seed`.
    pub fn new(seed: u64) -> Self {
        Self { state: seed }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A uniform number in `[0, 1)` with 53 random bits.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

/// Parameters of a JONSWAP-shaped pitch spectrum and of its discretisation.
///
/// The spectral density (Goda's normalisation of the JONSWAP form, as in DNV-RP-C205) is
///
/// ```text
/// S(ω) = A_γ (5/16) H_s² ω_p⁴ ω⁻⁵ exp(−(5/4)(ω_p/ω)⁴) γ^r,
/// r = exp(−(ω − ω_p)² / (2 σ² ω_p²)),   σ = σ_a (ω ≤ ω_p), σ_b (ω > ω_p),
/// A_γ = 1 − 0.287 ln γ,   ω_p = 2π/T_p,
/// ```
///
/// with H_s read as a pitch "significant height" in rad (4√m0 ≈ H_s: the significant
/// crest-to-trough pitch excursion), so m0 ≈ H_s²/16.
///
/// It is discretised into N components on `[ω_min, ω_max]` (bins of Δω = (ω_max − ω_min)/N):
/// component i sits at a jittered point `ω_i = ω_min + (i + ¼ + ½ u_i) Δω` (u_i uniform in
/// [0, 1)), has amplitude `a_i = √(2 S(ω_i) Δω)` and a uniform random phase φ_i. The jitter
/// keeps the record from repeating with period 2π/Δω and keeps neighbours at least Δω/2
/// apart, so the time-average variance converges to Σ a_i²/2 = m0 over long records.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Jonswap {
    /// H_s, rad: the pitch "significant height", 4√m0 (approximately).
    pub hs: f64,
    /// T_p, peak period, s.
    pub tp: f64,
    /// γ, peak enhancement factor (≥ 1; 3.3 by default, 1 gives Pierson–Moskowitz).
    pub gamma: f64,
    /// σ_a, peak width below ω_p (0.07).
    pub sigma_a: f64,
    /// σ_b, peak width above ω_p (0.09).
    pub sigma_b: f64,
    /// N, number of components (200).
    pub components: usize,
    /// ω_min / ω_p, the low end of the grid (0.5).
    pub omega_min_factor: f64,
    /// ω_max / ω_p, the high end of the grid (4).
    pub omega_max_factor: f64,
    /// Seed of the random jitter and phases.
    pub seed: u64,
}

impl Default for Jonswap {
    /// H_s = 8° (pitch), T_p = 2π s, γ = 3.3, σ = 0.07/0.09, N = 200 on [0.5, 4] ω_p,
    /// seed 1.
    fn default() -> Self {
        Self {
            hs: 8f64.to_radians(),
            tp: TAU,
            gamma: 3.3,
            sigma_a: 0.07,
            sigma_b: 0.09,
            components: 200,
            omega_min_factor: 0.5,
            omega_max_factor: 4.0,
            seed: 1,
        }
    }
}

impl Jonswap {
    /// The peak circular frequency ω_p = 2π/T_p, rad/s.
    pub fn omega_peak(&self) -> f64 {
        TAU / self.tp
    }

    /// The spectral density S(ω), rad² s (0 for ω ≤ 0).
    pub fn density(&self, omega: f64) -> f64 {
        if omega <= 0.0 {
            return 0.0;
        }
        let wp = self.omega_peak();
        let sigma = if omega <= wp {
            self.sigma_a
        } else {
            self.sigma_b
        };
        let x = (omega - wp) / (sigma * wp);
        let r = (-0.5 * x * x).exp();
        let a_gamma = 1.0 - 0.287 * self.gamma.ln();
        let q = wp / omega;
        let q4 = q * q * q * q;
        a_gamma * (5.0 / 16.0) * self.hs * self.hs * q4 / omega
            * (-1.25 * q4).exp()
            * self.gamma.powf(r)
    }

    fn validate(&self) -> Result<(), ExcitationError> {
        at_least("hs", "a finite angle ≥ 0 (rad)", self.hs, 0.0)?;
        positive("tp", self.tp)?;
        at_least("gamma", "a finite number ≥ 1", self.gamma, 1.0)?;
        positive("sigma_a", self.sigma_a)?;
        positive("sigma_b", self.sigma_b)?;
        if self.components == 0 {
            return Err(ExcitationError::new("components", "at least 1", 0));
        }
        positive("omega_min_factor", self.omega_min_factor)?;
        positive("omega_max_factor", self.omega_max_factor)?;
        if self.omega_max_factor <= self.omega_min_factor {
            return Err(ExcitationError::new(
                "omega_max_factor",
                "greater than omega_min_factor",
                format!("{} ≤ {}", self.omega_max_factor, self.omega_min_factor),
            ));
        }
        Ok(())
    }
}

/// One spectral component `a cos(ω t + φ)` with a ω and a ω² kept for the rates.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Component {
    omega: f64,
    phase: f64,
    amp: f64,
    amp_omega: f64,
    amp_omega2: f64,
}

/// Irregular pitch θ(t) = Σ_i a_i cos(ω_i t + φ_i) (roll and yaw zero), with exact rates
/// θ̇ = −Σ a_i ω_i sin(·) and accelerations θ̈ = −Σ a_i ω_i² cos(·). See [`Jonswap`] for the
/// spectrum and the discretisation.
#[derive(Clone, Debug, PartialEq)]
pub struct Irregular {
    spectrum: Jonswap,
    delta_omega: f64,
    components: Vec<Component>,
    m0: f64,
}

impl Irregular {
    /// One realization of the spectrum, fully determined by its parameters and seed.
    pub fn jonswap(spectrum: Jonswap) -> Result<Self, ExcitationError> {
        spectrum.validate()?;
        let wp = spectrum.omega_peak();
        let (w_min, w_max) = (
            spectrum.omega_min_factor * wp,
            spectrum.omega_max_factor * wp,
        );
        let n = spectrum.components;
        let delta_omega = (w_max - w_min) / n as f64;
        let mut rng = SplitMix64::new(spectrum.seed);
        let mut m0 = 0.0;
        let components = (0..n)
            .map(|i| {
                let jitter = 0.25 + 0.5 * rng.next_f64();
                let phase = TAU * rng.next_f64();
                let omega = w_min + (i as f64 + jitter) * delta_omega;
                let s_dw = spectrum.density(omega) * delta_omega;
                m0 += s_dw;
                let amp = (2.0 * s_dw).sqrt();
                Component {
                    omega,
                    phase,
                    amp,
                    amp_omega: amp * omega,
                    amp_omega2: amp * omega * omega,
                }
            })
            .collect();
        Ok(Self {
            spectrum,
            delta_omega,
            components,
            m0,
        })
    }

    /// The spectrum this realization discretises.
    pub fn spectrum(&self) -> &Jonswap {
        &self.spectrum
    }

    /// The bin width Δω, rad/s.
    pub fn delta_omega(&self) -> f64 {
        self.delta_omega
    }

    /// m0 = ∫S dω evaluated on the grid, Σ S(ω_i) Δω = Σ a_i²/2 (rad²): the variance of θ
    /// that a long record of this realization has.
    pub fn m0(&self) -> f64 {
        self.m0
    }

    /// The components `(ω_i, a_i, φ_i)`: rad/s, rad, rad.
    pub fn components(&self) -> impl ExactSizeIterator<Item = (f64, f64, f64)> + '_ {
        self.components.iter().map(|c| (c.omega, c.amp, c.phase))
    }
}

impl Excitation for Irregular {
    fn motion(&self, t: f64) -> PlatformMotion {
        let (mut angle, mut rate, mut accel) = (0.0, 0.0, 0.0);
        for c in &self.components {
            let (s, co) = c.omega.mul_add(t, c.phase).sin_cos();
            angle += c.amp * co;
            rate -= c.amp_omega * s;
            accel -= c.amp_omega2 * co;
        }
        let mut m = PlatformMotion::default();
        m.angle[PITCH] = angle;
        m.rate[PITCH] = rate;
        m.accel[PITCH] = accel;
        m
    }

    /// The peak period T_p.
    fn forcing_period(&self, _t: f64) -> f64 {
        self.spectrum.tp
    }

    /// Every local maximum of θ(t) in `[t0, t1]`, found by scanning θ̇ at 1/16 of the
    /// shortest component period and refining each `+ → −` sign change.
    fn pitch_maxima(&self, t0: f64, t1: f64) -> Vec<f64> {
        let w_max = self.components.iter().map(|c| c.omega).fold(0.0, f64::max);
        let step = TAU / w_max / 16.0;
        scan_pitch_maxima(self, t0, t1, |_| step)
    }

    fn series(&self, t: f64, order: usize, out: &mut crate::series::MotionSeries) -> Option<f64> {
        Some(self.motion_series(t, order, out))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splitmix64_reference_values() {
        // Vigna's splitmix64.c from state 0.
        let mut r = SplitMix64::new(0);
        assert_eq!(r.next_u64(), 0xE220_A839_7B1D_CDAF);
        assert_eq!(r.next_u64(), 0x6E78_9E6A_A1B9_65F4);
        assert_eq!(r.next_u64(), 0x06C4_5D18_8009_454F);
        let mut r = SplitMix64::new(42);
        for _ in 0..10_000 {
            let x = r.next_f64();
            assert!((0.0..1.0).contains(&x));
        }
    }

    fn sea(seed: u64) -> Irregular {
        Irregular::jonswap(Jonswap {
            hs: 0.1,
            tp: 10.0,
            seed,
            ..Jonswap::default()
        })
        .unwrap()
    }

    /// Sample variance of θ over 20,000 s sampled every 0.5 s.
    fn sample_variance(sea: &Irregular) -> f64 {
        let n = 40_000;
        let xs: Vec<f64> = (0..n)
            .map(|k| sea.motion(0.5 * k as f64).angle[PITCH])
            .collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64
    }

    /// A long record's variance equals the grid m0 within 1%, for several seeds.
    #[test]
    fn variance_matches_m0() {
        for seed in [1, 2, 3, 4, 5, 0xDEAD_BEEF] {
            let sea = sea(seed);
            let var = sample_variance(&sea);
            let rel = (var - sea.m0()).abs() / sea.m0();
            assert!(
                rel < 0.01,
                "seed {seed}: var {var} vs m0 {} ({rel})",
                sea.m0()
            );
        }
    }

    /// The grid m0 is Σ a_i²/2 and close to Goda's H_s²/16; the density peaks at ω_p.
    #[test]
    fn m0_and_spectrum_shape() {
        let sea = sea(1);
        let half_sum: f64 = sea.components().map(|(_, a, _)| 0.5 * a * a).sum();
        assert!((half_sum - sea.m0()).abs() < 1e-15 * sea.m0());
        let goda = 0.1f64.powi(2) / 16.0;
        assert!(
            (sea.m0() - goda).abs() < 0.01 * goda,
            "{} vs {goda}",
            sea.m0()
        );
        // A fine trapezoid of S over the same band agrees with the jittered Riemann sum.
        let sp = sea.spectrum();
        let (a, b) = (0.5 * sp.omega_peak(), 4.0 * sp.omega_peak());
        let n = 200_000;
        let h = (b - a) / n as f64;
        let trap: f64 = (0..=n)
            .map(|k| {
                let w = if k == 0 || k == n { 0.5 } else { 1.0 };
                w * sp.density(a + h * k as f64)
            })
            .sum::<f64>()
            * h;
        assert!(
            (sea.m0() - trap).abs() < 0.01 * trap,
            "{} vs {trap}",
            sea.m0()
        );
        let wp = sp.omega_peak();
        let peak = sp.density(wp);
        for f in [0.9, 0.95, 1.05, 1.1, 2.0, 0.7] {
            assert!(sp.density(f * wp) < peak);
        }
        assert_eq!(sp.density(0.0), 0.0);
        assert_eq!(sea.components().len(), 200);
        assert!(sea.components().all(|(w, _, _)| (a..b).contains(&w)));
    }

    #[test]
    fn same_seed_same_sea() {
        assert_eq!(sea(9), sea(9));
        assert_ne!(sea(9), sea(10));
        assert_eq!(sea(9).motion(1234.5), sea(9).motion(1234.5));
    }

    #[test]
    fn rates_match_central_differences() {
        let sea = sea(3);
        let scale = sea.m0().sqrt();
        let h = 1e-4;
        for k in 0..300 {
            let t = 17.0 * k as f64;
            let (mm, m0, mp) = (sea.motion(t - h), sea.motion(t), sea.motion(t + h));
            let fd_rate = (mp.angle[PITCH] - mm.angle[PITCH]) / (2.0 * h);
            let fd_accel = (mp.rate[PITCH] - mm.rate[PITCH]) / (2.0 * h);
            assert!((fd_rate - m0.rate[PITCH]).abs() < 1e-7 * scale, "t = {t}");
            assert!((fd_accel - m0.accel[PITCH]).abs() < 1e-7 * scale, "t = {t}");
            assert_eq!((m0.angle[0], m0.angle[2]), (0.0, 0.0));
        }
    }

    #[test]
    fn pitch_maxima_are_local_maxima() {
        let sea = sea(4);
        let ts = sea.pitch_maxima(0.0, 2000.0);
        assert!(ts.len() > 150, "{}", ts.len());
        let scale = sea.m0().sqrt() * sea.spectrum().omega_peak();
        for &t in &ts {
            let m = sea.motion(t);
            assert!(
                m.rate[PITCH].abs() < 1e-10 * scale,
                "{t}: {}",
                m.rate[PITCH]
            );
            assert!(m.accel[PITCH] < 0.0);
        }
        // A four times finer scan finds no more.
        let w_max = sea.components().map(|(w, _, _)| w).fold(0.0, f64::max);
        let finer = scan_pitch_maxima(&sea, 0.0, 2000.0, |_| TAU / w_max / 64.0);
        assert_eq!(finer.len(), ts.len());
    }

    #[test]
    fn validation() {
        let bad = |j: Jonswap| Irregular::jonswap(j).unwrap_err().field;
        let d = Jonswap::default;
        assert_eq!(bad(Jonswap { tp: 0.0, ..d() }), "tp");
        assert_eq!(bad(Jonswap { gamma: 0.5, ..d() }), "gamma");
        assert_eq!(
            bad(Jonswap {
                components: 0,
                ..d()
            }),
            "components"
        );
        assert_eq!(bad(Jonswap { hs: -1.0, ..d() }), "hs");
        let inverted = Jonswap {
            omega_min_factor: 3.0,
            omega_max_factor: 2.0,
            ..d()
        };
        assert_eq!(bad(inverted), "omega_max_factor");
        let calm = Irregular::jonswap(Jonswap { hs: 0.0, ..d() }).unwrap();
        assert_eq!(calm.m0(), 0.0);
        assert_eq!(calm.motion(3.0), PlatformMotion::default());
    }
}
