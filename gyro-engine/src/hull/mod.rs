//! A floating hull from BEM data: the Cummins equation of its free rotations
//! (docs/hydro.md).
//!
//! For each free rotation r (roll, pitch or yaw; WAMIT DoF 4, 5, 6),
//!
//! ```text
//! (I + A∞) q̈_r + ∫₀ᵗ K_r(t − τ) q̇_r(τ) dτ + C_r q_r = M_exc,r(t) + M_gyro,r
//! ```
//!
//! The spec's `platform.hull` carries `added_inertia` = A∞ and `stiffness` = the buoyancy
//! part of C (both checked against the files here: the generated equations bake them),
//! `damping` any viscous damping beyond radiation; the tree's equations of motion supply
//! I and the gyros' reaction. The memory term is the state space fitted to the files
//! ([`hydro::fit`]), whose states join the ODE state ([`run`]); the excitation
//! `M_exc,r(t) = Σ_k Re(X_r(ω_k, β_k) a_k e^{i(ω_k t + φ_k)})` comes from the wave
//! components ([`waves`]).

pub mod coordinate;
pub mod energy;
pub mod linear;
pub mod report;
pub mod run;
pub mod waves;

use std::path::{Path, PathBuf};

use faer::c64;
use hydro::fit::{self, FitOptions, RadiationFit, RadiationResponse, StateSpace};
use hydro::wamit::{self, Normalisation, WamitData, WamitFiles};
use model_spec::{Rotation, Spec};

/// Why a hull's BEM data could not be used.
#[derive(Debug, thiserror::Error)]
pub enum HullError {
    /// The spec has no `[platform.hull.hydro]` (or no free rotation).
    #[error("{spec}: {message}")]
    NotHydro {
        /// The spec, as given.
        spec: String,
        /// What is missing.
        message: String,
    },
    /// A file's error (located in the file).
    #[error(transparent)]
    Data(#[from] hydro::HydroError),
    /// The spec disagrees with the files.
    #[error("{spec}: {path}: {message}")]
    Spec {
        /// The spec, as given.
        spec: String,
        /// The field.
        path: String,
        /// Expected and found.
        message: String,
    },
    /// The radiation fit of a rotation failed.
    #[error("{file}: the radiation fit of {rotation}: {source}")]
    Fit {
        /// The `.1` file.
        file: PathBuf,
        /// The rotation.
        rotation: &'static str,
        /// Why.
        source: fit::FitError,
    },
}

/// One free rotation's hydrodynamics.
#[derive(Clone, Debug)]
pub struct RotationHydro {
    /// Which rotation.
    pub rotation: Rotation,
    /// Its WAMIT DoF (4, 5, 6).
    pub dof: usize,
    /// A∞, kg m².
    pub added_mass_inf: f64,
    /// The buoyancy restoring C (the files' C less the weight the BEM code put in it),
    /// N m/rad.
    pub stiffness: f64,
    /// The frequencies of the data, rad/s.
    pub omega: Vec<f64>,
    /// A(ω), kg m².
    pub added_mass: Vec<f64>,
    /// B(ω), N m s/rad.
    pub damping: Vec<f64>,
    /// The fitted radiation memory.
    pub fit: RadiationFit,
    /// Its state space.
    pub memory: StateSpace,
    /// X(ω, β) per unit amplitude, `[frequency][heading]`, N m/m.
    pub excitation: Vec<Vec<c64>>,
}

/// A hull's BEM data, ready for runs: the free rotations in coordinate order.
#[derive(Clone, Debug)]
pub struct HullHydro {
    /// The WAMIT files.
    pub files: WamitFiles,
    /// The data's headings, degrees, increasing.
    pub headings_deg: Vec<f64>,
    /// The free rotations.
    pub rotations: Vec<RotationHydro>,
}

impl HullHydro {
    /// The number of radiation states of all rotations.
    pub fn states(&self) -> usize {
        self.rotations.iter().map(|r| r.memory.states()).sum()
    }

    /// Loads the BEM data of `spec` (read from `spec_path`, against whose directory the
    /// WAMIT stem is resolved; `spec_path` also names the spec in errors) and fits each
    /// free rotation's radiation memory.
    ///
    /// # Errors
    /// No `[platform.hull.hydro]`; a file's errors; `stiffness` or `added_inertia` that
    /// are not the files' (to 1e-6); roll–pitch coupling in the data (not modelled); a
    /// fit that does not reach R² ≥ 0.99.
    pub fn load(spec: &Spec, spec_path: &Path) -> Result<Self, HullError> {
        let shown = spec_path.display().to_string();
        let hull = spec.platform.hull.as_ref();
        let Some((hull, h)) = hull.and_then(|hl| hl.hydro.as_ref().map(|h| (hl, h))) else {
            return Err(HullError::NotHydro {
                spec: shown,
                message:
                    "expected a [platform.hull.hydro] table (the hull's BEM files), found none"
                        .into(),
            });
        };
        let dir = spec_path.parent().unwrap_or(Path::new(""));
        let files = WamitFiles::from_stem(&dir.join(&h.wamit));
        let norm = Normalisation {
            ulen: h.ulen,
            rho: h.rho,
            g: h.g,
        };
        let dofs: Vec<usize> = spec.platform.free.iter().map(|r| r.index() + 4).collect();
        let data = wamit::read(&files, norm, &dofs)?;
        check_uncoupled(&shown, &data, &dofs)?;
        let weight = h.hst_weight_mass * h.g * h.hst_weight_cog_z;
        let mut rotations = Vec::new();
        for &r in &spec.platform.free {
            let rot = rotation(&files, &data, r, weight)?;
            check_matches(
                &shown,
                "stiffness",
                r,
                hull.stiffness[r.index()],
                rot.stiffness,
                "the .hst's buoyancy restoring",
            )?;
            check_matches(
                &shown,
                "added_inertia",
                r,
                hull.added_inertia[r.index()],
                rot.added_mass_inf,
                "the .1's A∞",
            )?;
            rotations.push(rot);
        }
        Ok(Self {
            files,
            headings_deg: data.excitation.headings_deg.clone(),
            rotations,
        })
    }
}

/// One rotation's data and fit. Roll and pitch carry the weight term −m g z_G in the
/// files' C (WAMIT and Capytaine put it there); it is added back, as the equations get
/// the weights from gravity.
fn rotation(
    files: &WamitFiles,
    data: &WamitData,
    r: Rotation,
    weight: f64,
) -> Result<RotationHydro, HullError> {
    let dof = r.index() + 4;
    let d = dof - 1;
    let rad = &data.radiation;
    let a_inf = rad.added_mass_inf.expect("checked by wamit::read")[d][d];
    let added_mass: Vec<f64> = rad.added_mass.iter().map(|m| m[d][d]).collect();
    let damping: Vec<f64> = rad.damping.iter().map(|m| m[d][d]).collect();
    let relative: Vec<f64> = added_mass.iter().map(|a| a - a_inf).collect();
    let response = RadiationResponse {
        omega: &rad.omega,
        damping: &damping,
        added_mass: &relative,
    };
    let fit = fit::fit(&response, &FitOptions::default()).map_err(|source| HullError::Fit {
        file: files.radiation.clone(),
        rotation: r.name(),
        source,
    })?;
    let c = data.hydrostatics.stiffness[d][d];
    let stiffness = if dof == 6 { c } else { c + weight };
    Ok(RotationHydro {
        rotation: r,
        dof,
        added_mass_inf: a_inf,
        stiffness,
        omega: rad.omega.clone(),
        added_mass,
        damping,
        memory: fit.state_space(),
        fit,
        excitation: data
            .excitation
            .x
            .iter()
            .map(|per| per.iter().map(|x| x[d]).collect())
            .collect(),
    })
}

/// The equations take each free rotation's added inertia, damping and restoring alone:
/// coupling between two free rotations in the data is refused rather than dropped.
fn check_uncoupled(spec: &str, data: &WamitData, dofs: &[usize]) -> Result<(), HullError> {
    for (k, &i) in dofs.iter().enumerate() {
        for &j in &dofs[k + 1..] {
            let (a, b) = (i - 1, j - 1);
            let inf = data.radiation.added_mass_inf.expect("checked");
            let scale_a = (inf[a][a] * inf[b][b]).abs().sqrt();
            let max_b = |p: usize, q: usize| {
                data.radiation
                    .damping
                    .iter()
                    .map(|m| m[p][q].abs())
                    .fold(0.0, f64::max)
            };
            let coupled_a = data
                .radiation
                .added_mass
                .iter()
                .map(|m| m[a][b].abs())
                .fold(inf[a][b].abs(), f64::max);
            let coupled_b = max_b(a, b);
            let scale_b = (max_b(a, a) * max_b(b, b)).sqrt();
            let c = &data.hydrostatics.stiffness;
            let scale_c = (c[a][a] * c[b][b]).abs().sqrt();
            if coupled_a > 1e-3 * scale_a
                || coupled_b > 1e-3 * scale_b
                || c[a][b].abs() > 1e-3 * scale_c
            {
                return Err(HullError::Spec {
                    spec: spec.into(),
                    path: "platform.free".into(),
                    message: format!(
                        "expected no coupling between the free DoFs {i} and {j} in the BEM data (the equations take each rotation's added inertia, radiation and restoring alone), found |A{i}{j}| up to {coupled_a:.3e}, |B{i}{j}| up to {coupled_b:.3e}, |C{i}{j}| = {:.3e}",
                        c[a][b].abs()
                    ),
                });
            }
        }
    }
    Ok(())
}

fn check_matches(
    spec: &str,
    field: &str,
    r: Rotation,
    found: f64,
    want: f64,
    what: &str,
) -> Result<(), HullError> {
    if (found - want).abs() <= 1e-6 * want.abs().max(1.0) {
        return Ok(());
    }
    Err(HullError::Spec {
        spec: spec.into(),
        path: format!("platform.hull.{field}[{}]", r.index()),
        message: format!(
            "expected {want} ({what} for {}; the generated equations bake it, so the spec must carry it), found {found}",
            r.name()
        ),
    })
}

impl RotationHydro {
    /// X(ω, β) by interpolation: in ω, modulus and unwrapped phase linearly between the
    /// data's frequencies (the phase turns quickly with ω, as k x across the hull); in β,
    /// complex values linearly between headings, periodic when the headings span the
    /// circle. `None` outside the data's frequencies or headings.
    pub fn excitation_at(&self, omega: f64, heading_deg: f64, headings: &[f64]) -> Option<c64> {
        let (h0, h1, u) = heading_bracket(headings, heading_deg)?;
        let a = self.excitation_in_omega(omega, h0)?;
        let b = self.excitation_in_omega(omega, h1)?;
        Some(a * (1.0 - u) + b * u)
    }

    fn excitation_in_omega(&self, omega: f64, h: usize) -> Option<c64> {
        let w = &self.omega;
        if !(omega >= w[0] && omega <= w[w.len() - 1]) {
            return None;
        }
        let k = w.partition_point(|&x| x <= omega).clamp(1, w.len() - 1);
        let (x0, x1) = (self.excitation[k - 1][h], self.excitation[k][h]);
        let u = (omega - w[k - 1]) / (w[k] - w[k - 1]);
        let (m0, m1) = (x0.norm(), x1.norm());
        let p0 = x0.im.atan2(x0.re);
        let mut p1 = x1.im.atan2(x1.re);
        while p1 - p0 > std::f64::consts::PI {
            p1 -= std::f64::consts::TAU;
        }
        while p1 - p0 < -std::f64::consts::PI {
            p1 += std::f64::consts::TAU;
        }
        Some(c64::from_polar(m0 + (m1 - m0) * u, p0 + (p1 - p0) * u))
    }

    /// A(ω) and B(ω) by linear interpolation, `None` outside the data.
    pub fn radiation_at(&self, omega: f64) -> Option<(f64, f64)> {
        let w = &self.omega;
        if !(omega >= w[0] && omega <= w[w.len() - 1]) {
            return None;
        }
        let k = w.partition_point(|&x| x <= omega).clamp(1, w.len() - 1);
        let u = (omega - w[k - 1]) / (w[k] - w[k - 1]);
        let lerp = |v: &[f64]| v[k - 1] + (v[k] - v[k - 1]) * u;
        Some((lerp(&self.added_mass), lerp(&self.damping)))
    }
}

/// The two headings around `beta` (degrees) and the weight of the second; periodic when
/// the data's headings close the circle (last + spacing = first + 360).
pub fn heading_bracket(headings: &[f64], beta: f64) -> Option<(usize, usize, f64)> {
    let n = headings.len();
    if n == 1 {
        return ((beta - headings[0]).abs() < 1e-9).then_some((0, 0, 0.0));
    }
    let spacing = headings[n - 1] - headings[n - 2];
    let periodic = (headings[n - 1] + spacing - headings[0] - 360.0).abs() < 1e-6;
    let b = if periodic {
        headings[0] + (beta - headings[0]).rem_euclid(360.0)
    } else {
        beta
    };
    if b >= headings[0] && b <= headings[n - 1] {
        let k = headings.partition_point(|&x| x <= b).clamp(1, n - 1);
        let u = (b - headings[k - 1]) / (headings[k] - headings[k - 1]);
        return Some((k - 1, k, u));
    }
    if periodic {
        // Between the last heading and the first + 360°.
        let u = (b - headings[n - 1]) / spacing;
        return Some((n - 1, 0, u));
    }
    None
}
