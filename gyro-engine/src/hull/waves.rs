//! Waves in metres with a heading: a regular wave, or a JONSWAP sea with cos-2s
//! spreading and seeded phases, as a sum of components
//!
//! ```text
//! η(t) = Σ_k a_k cos(ω_k t + φ_k)                       (elevation at O')
//! M_r(t) = Σ_k Re(X_r(ω_k, β_k) a_k e^{i(ω_k t + φ_k)})  (excitation of rotation r)
//! ```
//!
//! in WAMIT's convention (a heading β is the direction the waves travel in, from the x
//! axis towards y; 0 is a following sea for a bow at +x, 180° a head sea).

use std::f64::consts::{PI, TAU};

use faer::c64;

use super::HullHydro;
use crate::excitation::{Jonswap, SplitMix64};

/// One component: amplitude a (m), frequency ω (rad/s), phase φ (rad), heading β (deg).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Component {
    /// a, m.
    pub amplitude: f64,
    /// ω, rad/s.
    pub omega: f64,
    /// φ, rad.
    pub phase: f64,
    /// β, degrees.
    pub heading_deg: f64,
}

/// A sea state as components.
#[derive(Clone, Debug, PartialEq)]
pub struct Sea {
    /// The components.
    pub components: Vec<Component>,
    /// The peak (or only) period, s.
    pub period: f64,
}

/// The parameters of a JONSWAP sea.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JonswapSea {
    /// H_s, m.
    pub hs: f64,
    /// T_p, s.
    pub tp: f64,
    /// γ (3.3).
    pub gamma: f64,
    /// Mean heading β₀, degrees.
    pub heading_deg: f64,
    /// The cos-2s spreading exponent s (`None`: long-crested).
    pub spreading: Option<f64>,
    /// The seed of the jitter, phases and directions.
    pub seed: u64,
    /// K, the number of components.
    pub components: usize,
}

impl Sea {
    /// A regular wave of height H (crest to trough, m) and period T (s) at heading β.
    pub fn regular(height: f64, period: f64, heading_deg: f64) -> Self {
        Self {
            components: vec![Component {
                amplitude: height / 2.0,
                omega: TAU / period,
                phase: 0.0,
                heading_deg,
            }],
            period,
        }
    }

    /// A JONSWAP sea discretised into K components on `[ω_lo, ω_hi]` (the spectrum's
    /// 0.5 ω_p … 4 ω_p clipped to the band the BEM data covers): bins of Δω, a jittered
    /// frequency `ω_lo + (i + ¼ + ½ u) Δω` in each (the record does not repeat with period
    /// 2π/Δω), amplitude `√(2 S(ω_i) Δω)`, a uniform phase, and a direction drawn from
    /// `D(β) ∝ cos^{2s}((β − β₀)/2)` by inverse transform (β₀ for every component when
    /// long-crested). The same seed gives the same sea.
    pub fn jonswap(p: &JonswapSea, band: (f64, f64)) -> Self {
        let wp = TAU / p.tp;
        let spectrum = Jonswap {
            hs: p.hs,
            tp: p.tp,
            gamma: p.gamma,
            sigma_a: 0.07,
            sigma_b: 0.09,
            components: p.components,
            omega_min_factor: 0.5,
            omega_max_factor: 4.0,
            seed: p.seed,
        };
        let lo = (0.5 * wp).max(band.0);
        let hi = (4.0 * wp).min(band.1);
        let dw = (hi - lo) / p.components as f64;
        let cdf = p.spreading.map(spreading_cdf);
        let mut rng = SplitMix64::new(p.seed);
        let components = (0..p.components)
            .map(|i| {
                let omega = lo + (i as f64 + 0.25 + 0.5 * rng.next_f64()) * dw;
                let phase = TAU * rng.next_f64();
                let u = rng.next_f64();
                let offset = cdf.as_ref().map_or(0.0, |c| inverse(c, u));
                Component {
                    amplitude: (2.0 * spectrum.density(omega) * dw).sqrt(),
                    omega,
                    phase,
                    heading_deg: p.heading_deg + offset,
                }
            })
            .collect();
        Self {
            components,
            period: p.tp,
        }
    }

    /// η(t), m.
    pub fn elevation(&self, t: f64) -> f64 {
        self.components
            .iter()
            .map(|c| c.amplitude * (c.omega * t + c.phase).cos())
            .sum()
    }

    /// The variance Σ a²/2 the components carry, m² (m0 of the discretised spectrum).
    pub fn m0(&self) -> f64 {
        self.components
            .iter()
            .map(|c| c.amplitude * c.amplitude / 2.0)
            .sum()
    }
}

/// The CDF of the cos-2s distribution of β − β₀ ∈ [−180°, 180°], tabulated at 0.1°.
fn spreading_cdf(s: f64) -> Vec<(f64, f64)> {
    let n = 3600;
    let mut out = Vec::with_capacity(n + 1);
    let mut acc = 0.0;
    let mut prev = 0.0;
    for k in 0..=n {
        let b = -180.0 + 360.0 * k as f64 / n as f64;
        let d = (b.to_radians() / 2.0).cos().abs().powf(2.0 * s);
        if k > 0 {
            acc += 0.5 * (d + prev);
        }
        prev = d;
        out.push((b, acc));
    }
    let total = acc;
    for v in &mut out {
        v.1 /= total;
    }
    out
}

fn inverse(cdf: &[(f64, f64)], u: f64) -> f64 {
    let k = cdf.partition_point(|&(_, c)| c < u).clamp(1, cdf.len() - 1);
    let ((b0, c0), (b1, c1)) = (cdf[k - 1], cdf[k]);
    if c1 > c0 {
        b0 + (b1 - b0) * (u - c0) / (c1 - c0)
    } else {
        b0
    }
}

/// The wave field a hull feels: the components' excitation coefficients per free
/// rotation, `X_r a e^{iφ}`, and the elevation's `a e^{iφ}`.
#[derive(Clone, Debug)]
pub struct WaveField {
    omega: Vec<f64>,
    eta: Vec<c64>,
    /// `[rotation][component]`.
    moment: Vec<Vec<c64>>,
    period: f64,
    table: Option<Table>,
}

/// η and the moments tabulated on a uniform grid with their time derivatives, for
/// cubic Hermite interpolation: a sea of K components costs K sines per evaluation
/// summed directly, a few multiplications from the table. The table is built by phasor
/// recurrence (`e^{iω(t + Δt)} = e^{iωt} e^{iωΔt}`, recomputed exactly every 256 points
/// so rounding does not drift).
#[derive(Clone, Debug)]
struct Table {
    t0: f64,
    dt: f64,
    /// Channels per point: η, then each rotation's moment.
    channels: usize,
    /// `[point][channel] → (value, derivative)`, flattened.
    data: Vec<f64>,
}

/// A component the data cannot excite (outside its frequencies or headings).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("expected wave components within the BEM data's {what}, found {found}")]
pub struct OutsideData {
    /// `frequencies 0.2–3 rad/s` or `headings …`.
    pub what: String,
    /// The component's value.
    pub found: String,
}

impl WaveField {
    /// The excitation of `sea` on the hull of `hydro`.
    ///
    /// # Errors
    /// A component outside the data's frequencies or headings.
    pub fn new(sea: &Sea, hydro: &HullHydro) -> Result<Self, OutsideData> {
        let mut moment = vec![Vec::with_capacity(sea.components.len()); hydro.rotations.len()];
        for c in &sea.components {
            let phasor = c64::from_polar(c.amplitude, c.phase);
            for (r, m) in hydro.rotations.iter().zip(&mut moment) {
                let x = r
                    .excitation_at(c.omega, c.heading_deg, &hydro.headings_deg)
                    .ok_or_else(|| {
                        let w = &r.omega;
                        if c.omega < w[0] || c.omega > w[w.len() - 1] {
                            OutsideData {
                                what: format!(
                                    "frequencies {:.3}–{:.3} rad/s",
                                    w[0],
                                    w[w.len() - 1]
                                ),
                                found: format!(
                                    "ω = {:.4} rad/s (T = {:.3} s)",
                                    c.omega,
                                    TAU / c.omega
                                ),
                            }
                        } else {
                            let h = &hydro.headings_deg;
                            OutsideData {
                                what: format!("headings {}–{}°", h[0], h[h.len() - 1]),
                                found: format!("β = {}°", c.heading_deg),
                            }
                        }
                    })?;
                m.push(x * phasor);
            }
        }
        Ok(Self {
            omega: sea.components.iter().map(|c| c.omega).collect(),
            eta: sea
                .components
                .iter()
                .map(|c| c64::from_polar(c.amplitude, c.phase))
                .collect(),
            moment,
            period: sea.period,
            table: None,
        })
    }

    /// The field tabulated over `[t0, t1]` every `ω_max`-period / 32 for cubic Hermite
    /// interpolation (the error of which is below (ω Δt)⁴/384 ≈ 4e-6 of a component's
    /// amplitude at the highest frequency, less below it); outside the span the sum is
    /// evaluated directly. Worth it for seas of many components.
    pub fn tabulated(mut self, t0: f64, t1: f64) -> Self {
        let w_max = self.omega.iter().copied().fold(0.0, f64::max);
        if w_max <= 0.0 || t1 <= t0 {
            return self;
        }
        let dt = TAU / w_max / 32.0;
        let points = ((t1 - t0) / dt).ceil() as usize + 2;
        let channels = 1 + self.moment.len();
        let mut data = vec![0.0; points * channels * 2];
        for (k, &w) in self.omega.iter().enumerate() {
            let coeffs: Vec<c64> = std::iter::once(self.eta[k])
                .chain(self.moment.iter().map(|m| m[k]))
                .collect();
            let step = c64::from_polar(1.0, w * dt);
            let mut p = c64::new(0.0, 0.0);
            for n in 0..points {
                if n % 256 == 0 {
                    p = c64::from_polar(1.0, w * (t0 + n as f64 * dt));
                }
                let row = &mut data[n * channels * 2..(n + 1) * channels * 2];
                for (c, z) in coeffs.iter().enumerate() {
                    let v = z * p;
                    row[2 * c] += v.re;
                    row[2 * c + 1] -= w * v.im;
                }
                p *= step;
            }
        }
        self.table = Some(Table {
            t0,
            dt,
            channels,
            data,
        });
        self
    }

    /// Budal and Falnes' single-mode bound of each free rotation of `hydro` (its
    /// order): `Σ_j |X_r(ω_j) a_j|² / (8 B_r(ω_j))` over the components, W — what a body
    /// absorbing through that rotation alone can take from a regular wave at most, and,
    /// for a sea of several components, the sum of the components' bounds (a linear
    /// response's mean power is the sum of its components'). None for a rotation whose
    /// damping is not positive at some component's frequency.
    pub fn single_mode_bounds(&self, hydro: &HullHydro) -> Vec<Option<f64>> {
        hydro
            .rotations
            .iter()
            .zip(&self.moment)
            .map(|(r, moments)| {
                self.omega
                    .iter()
                    .zip(moments)
                    .try_fold(0.0, |sum, (&w, x)| {
                        let (_, b) = r.radiation_at(w)?;
                        (b > 0.0).then(|| sum + x.norm_sqr() / (8.0 * b))
                    })
            })
            .collect()
    }

    /// The number of free rotations it excites.
    pub fn rotations(&self) -> usize {
        self.moment.len()
    }

    /// The peak (or only) period, s.
    pub fn period(&self) -> f64 {
        self.period
    }

    /// The excitation moments at `t` into `out` (one per rotation), and η(t).
    #[inline]
    pub fn at(&self, t: f64, out: &mut [f64]) -> f64 {
        if let Some(table) = &self.table
            && let Some(eta) = table.at(t, out)
        {
            return eta;
        }
        out.iter_mut().for_each(|o| *o = 0.0);
        let mut eta = 0.0;
        for (k, &w) in self.omega.iter().enumerate() {
            let (s, c) = (w * t).sin_cos();
            eta += self.eta[k].re * c - self.eta[k].im * s;
            for (o, m) in out.iter_mut().zip(&self.moment) {
                *o += m[k].re * c - m[k].im * s;
            }
        }
        eta
    }

    /// η(t), m.
    pub fn elevation(&self, t: f64) -> f64 {
        self.omega
            .iter()
            .zip(&self.eta)
            .map(|(w, e)| {
                let (s, c) = (w * t).sin_cos();
                e.re * c - e.im * s
            })
            .sum()
    }
}

impl Table {
    /// Cubic Hermite interpolation at t: η returned, the moments into `out`; `None`
    /// outside the table.
    #[inline]
    fn at(&self, t: f64, out: &mut [f64]) -> Option<f64> {
        let x = (t - self.t0) / self.dt;
        let n = x.floor();
        // NaN and times before the table both fall back to the direct sum.
        if n.is_nan() || n < 0.0 {
            return None;
        }
        let n = n as usize;
        let w = self.channels * 2;
        if (n + 2) * w > self.data.len() {
            return None;
        }
        let u = x - n as f64;
        let (u2, u3) = (u * u, u * u * u);
        let h00 = 2.0 * u3 - 3.0 * u2 + 1.0;
        let h10 = (u3 - 2.0 * u2 + u) * self.dt;
        let h01 = -2.0 * u3 + 3.0 * u2;
        let h11 = (u3 - u2) * self.dt;
        let (a, b) = (
            &self.data[n * w..(n + 1) * w],
            &self.data[(n + 1) * w..(n + 2) * w],
        );
        let f =
            |c: usize| h00 * a[2 * c] + h10 * a[2 * c + 1] + h01 * b[2 * c] + h11 * b[2 * c + 1];
        for (c, o) in out.iter_mut().enumerate().take(self.channels - 1) {
            *o = f(c + 1);
        }
        Some(f(0))
    }
}

/// The wave slope's split for a prescribed platform: a long wave of elevation amplitude
/// a and wavenumber k tilts the surface by k a, `[roll, pitch]` ∝ `[sin β, cos β]`
/// (docs/hydro.md §5).
pub fn slope_split(heading_deg: f64) -> [f64; 2] {
    let b = heading_deg * PI / 180.0;
    [b.sin(), b.cos()]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A field of 200 components with random coefficients, direct and tabulated.
    fn field() -> WaveField {
        let mut rng = SplitMix64::new(9);
        let n = 200;
        let omega: Vec<f64> = (0..n).map(|k| 0.3 + 2.7 * k as f64 / n as f64).collect();
        let mut c = || c64::new(rng.next_f64() - 0.5, rng.next_f64() - 0.5);
        let eta = (0..n).map(|_| c()).collect();
        let moment = (0..2)
            .map(|_| (0..n).map(|_| c() * 1e5).collect())
            .collect();
        WaveField {
            omega,
            eta,
            moment,
            period: 7.0,
            table: None,
        }
    }

    #[test]
    fn the_table_interpolates_the_sum() {
        let direct = field();
        let table = field().tabulated(0.0, 500.0);
        let scale_eta: f64 = direct.eta.iter().map(|z| z.norm()).sum();
        let scale_m: f64 = direct.moment[0].iter().map(|z| z.norm()).sum();
        let mut worst: f64 = 0.0;
        for k in 0..5000 {
            let t = 0.0997 * k as f64;
            let (mut a, mut b) = ([0.0; 2], [0.0; 2]);
            let (ea, eb) = (direct.at(t, &mut a), table.at(t, &mut b));
            worst = worst.max((ea - eb).abs() / scale_eta);
            worst = worst.max((a[1] - b[1]).abs() / scale_m);
        }
        // The Hermite bound (ω Δt)⁴/384 at the top frequency is 4e-6 of an amplitude;
        // the sum's errors are far below the sum of the amplitudes.
        assert!(worst < 4e-6, "{worst}");
        // Beyond the table: the direct sum.
        let (mut a, mut b) = ([0.0; 2], [0.0; 2]);
        assert_eq!(direct.at(600.0, &mut a), table.at(600.0, &mut b));
        assert_eq!(direct.elevation(3.0), table.elevation(3.0));
    }
}
