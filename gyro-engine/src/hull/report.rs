//! What `gyro-sim hydro` reports of a hull's BEM data: each free rotation's fit, its
//! natural periods with the gyros locked, and its response amplitude operator.

use std::f64::consts::TAU;

use model_spec::Spec;
use serde::Serialize;

use super::HullHydro;
use super::linear::rigid_inertia;
use hydro::fit::Pole;

/// The report of one rotation.
#[derive(Clone, Debug, Serialize)]
pub struct RotationReport {
    /// `roll`, `pitch` or `yaw`.
    pub rotation: &'static str,
    /// The WAMIT DoF.
    pub dof: usize,
    /// The rigid inertia about the axis with every joint at 0, kg m².
    pub rigid_inertia: f64,
    /// A∞, kg m².
    pub added_mass_inf: f64,
    /// The buoyancy restoring C, N m/rad.
    pub stiffness: f64,
    /// The radiation fit's order (states).
    pub fit_order: usize,
    /// R² on B(ω).
    pub r2_damping: f64,
    /// R² on A(ω) − A∞.
    pub r2_added_mass: f64,
    /// The fit's poles `[re, im]` (pairs once, Im > 0), 1/s.
    pub poles: Vec<[f64; 2]>,
    /// The undamped natural period with A(ω), s.
    pub natural_period_s: Option<f64>,
    /// The free-decay period of the linear Cummins model, s.
    pub decay_period_s: Option<f64>,
    /// Its damping ratio.
    pub decay_damping_ratio: Option<f64>,
    /// The heading the RAO is given at, degrees (0 for pitch, 90 for roll, 0 for yaw).
    pub rao_heading_deg: f64,
    /// The RAO at the data's periods 3–20 s: `[T (s), |θ|/a (deg/m)]`.
    pub rao: Vec<[f64; 2]>,
}

/// The report of a hull.
#[derive(Clone, Debug, Serialize)]
pub struct HydroReport {
    /// The `.1` file.
    pub radiation_file: String,
    /// The frequencies, rad/s: first, last, count.
    pub omega: [f64; 3],
    /// The headings, degrees.
    pub headings_deg: Vec<f64>,
    /// The radiation states in all.
    pub states: usize,
    /// Per free rotation.
    pub rotations: Vec<RotationReport>,
}

impl HydroReport {
    /// The report of `hydro`, loaded for `spec`.
    pub fn of(spec: &Spec, hydro: &HullHydro) -> Self {
        let rotations = hydro
            .rotations
            .iter()
            .map(|r| {
                let inertia = rigid_inertia(spec, r.rotation);
                let pole = r.decay_pole(inertia);
                let heading = if r.dof == 4 { 90.0 } else { 0.0 };
                let rao = r
                    .omega
                    .iter()
                    .rev()
                    .filter(|&&w| (3.0..=20.0).contains(&(TAU / w)))
                    .filter_map(|&w| {
                        r.rao(w, heading, &hydro.headings_deg, inertia)
                            .map(|x| [TAU / w, x.to_degrees()])
                    })
                    .collect();
                RotationReport {
                    rotation: r.rotation.name(),
                    dof: r.dof,
                    rigid_inertia: inertia,
                    added_mass_inf: r.added_mass_inf,
                    stiffness: r.stiffness,
                    fit_order: r.fit.order(),
                    r2_damping: r.fit.r2_damping,
                    r2_added_mass: r.fit.r2_added_mass,
                    poles: r
                        .fit
                        .poles
                        .iter()
                        .map(|p| match *p {
                            Pole::Real { pole, .. } => [pole, 0.0],
                            Pole::Pair { pole, .. } => [pole.re, pole.im],
                        })
                        .collect(),
                    natural_period_s: r.natural_period(inertia),
                    decay_period_s: pole.map(|p| TAU / p.im),
                    decay_damping_ratio: pole.map(|p| -p.re / p.norm()),
                    rao_heading_deg: heading,
                    rao,
                }
            })
            .collect();
        let w = &hydro.rotations[0].omega;
        Self {
            radiation_file: hydro.files.radiation.display().to_string(),
            omega: [w[0], w[w.len() - 1], w.len() as f64],
            headings_deg: hydro.headings_deg.clone(),
            states: hydro.states(),
            rotations,
        }
    }
}
