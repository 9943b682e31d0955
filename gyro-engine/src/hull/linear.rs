//! The linear frequency-domain hull of one free rotation, the check the time-domain runs
//! are held to (docs/hydro.md §6): the impedance `Z(ω) = C − ω² (I + A(ω)) + iω B(ω)`, the
//! response amplitude operator `|X(ω, β)| / |Z(ω)|`, the natural period, and the poles of
//! the linear Cummins model with the fitted memory.

use std::f64::consts::TAU;

use faer::{Mat, c64};
use model_spec::{Frame, Rotation, Spec};

use super::{HullHydro, RotationHydro};

/// The rigid inertia of the whole system about rotation r's axis through O' with every
/// joint at angle 0 (so every frame has the platform's axes): the hull's principal
/// inertia plus m d² of its CoG, and each body's inertia component plus m d² of its CoG,
/// d the distance from the axis. kg m².
pub fn rigid_inertia(spec: &Spec, r: Rotation) -> f64 {
    let axis = r.index();
    let perp = |p: [f64; 3]| {
        (0..3)
            .filter(|&k| k != axis)
            .map(|k| p[k] * p[k])
            .sum::<f64>()
    };
    let mut total = 0.0;
    if let Some(h) = &spec.platform.hull {
        total += h.inertia[axis] + h.mass * perp(h.cog);
    }
    let frames = spec.body_frames();
    let parents = spec.joint_parents();
    for (b, frame) in spec.body.iter().zip(frames) {
        let mut p = b.offset;
        let mut at = frame;
        while let Some(Frame::Joint(j)) = at {
            for (pk, ok) in p.iter_mut().zip(spec.joint[j].offset) {
                *pk += ok;
            }
            at = parents[j];
        }
        total += b.inertia[axis] + b.mass * perp(p);
    }
    total
}

impl RotationHydro {
    /// Z(ω) = C − ω² (I + A(ω)) + iω B(ω) for the rigid inertia `inertia`; `None` outside
    /// the data's frequencies.
    pub fn impedance(&self, omega: f64, inertia: f64) -> Option<c64> {
        let (a, b) = self.radiation_at(omega)?;
        Some(c64::new(
            self.stiffness - omega * omega * (inertia + a),
            omega * b,
        ))
    }

    /// The fitted memory's B(ω) and A(ω) − A∞: the real part of K̂(iω) and its
    /// imaginary part over ω.
    pub fn fitted_at(&self, omega: f64) -> (f64, f64) {
        let z = self.memory.eval(c64::new(0.0, omega));
        (z.re, z.im / omega)
    }

    /// The amplitude of the rotation per unit wave amplitude, `|X(ω, β)| / |Z(ω)|`
    /// (rad/m), with every other coordinate held.
    pub fn rao(&self, omega: f64, heading_deg: f64, headings: &[f64], inertia: f64) -> Option<f64> {
        let x = self.excitation_at(omega, heading_deg, headings)?;
        Some(x.norm() / self.impedance(omega, inertia)?.norm())
    }

    /// The undamped natural period, s: the root of `C = ω² (I + A(ω))` within the data
    /// (the lowest, if several), by bisection on the interpolated A.
    pub fn natural_period(&self, inertia: f64) -> Option<f64> {
        let f = |w: f64| self.impedance(w, inertia).map(|z| z.re);
        let w = &self.omega;
        let k =
            (1..w.len()).find(|&k| f(w[k - 1]).unwrap_or(0.0) * f(w[k]).unwrap_or(0.0) <= 0.0)?;
        let (mut lo, mut hi) = (w[k - 1], w[k]);
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if f(lo)? * f(mid)? <= 0.0 {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        Some(TAU / (0.5 * (lo + hi)))
    }

    /// The least-damped oscillatory pole λ of the linear Cummins model
    /// `(I + A∞) θ̈ + C_r x + C θ = 0, ẋ = A_r x + B_r θ̇` with the fitted memory: a free
    /// decay oscillates with period 2π/Im λ and decays as e^{Re λ t}.
    pub fn decay_pole(&self, inertia: f64) -> Option<c64> {
        let ss = &self.memory;
        let n = ss.states();
        let m = inertia + self.added_mass_inf;
        // State [θ, θ̇, x]: the memory's matrices from its response to unit inputs.
        let size = 2 + n;
        let mut a = Mat::<f64>::zeros(size, size);
        a[(0, 1)] = 1.0;
        a[(1, 0)] = -self.stiffness / m;
        let mut e = vec![0.0; n];
        let mut dx = vec![0.0; n];
        for j in 0..n {
            e.iter_mut().for_each(|v| *v = 0.0);
            e[j] = 1.0;
            let y = ss.derivative(&e, 0.0, &mut dx);
            a[(1, 2 + j)] = -y / m;
            for i in 0..n {
                a[(2 + i, 2 + j)] = dx[i];
            }
        }
        e.iter_mut().for_each(|v| *v = 0.0);
        ss.derivative(&e, 1.0, &mut dx);
        for i in 0..n {
            a[(2 + i, 1)] = dx[i];
        }
        let eig = a.eigenvalues().ok()?;
        // The hull's mode: the oscillatory pole nearest the undamped natural frequency.
        let wn = (self.stiffness / m).sqrt();
        eig.into_iter()
            .filter(|l| l.im > 0.0)
            .min_by(|p, q| (p.im - wn).abs().total_cmp(&(q.im - wn).abs()))
    }
}

impl HullHydro {
    /// The free rotation `r`'s data, if it is free.
    pub fn rotation(&self, r: Rotation) -> Option<&RotationHydro> {
        self.rotations.iter().find(|x| x.rotation == r)
    }
}
