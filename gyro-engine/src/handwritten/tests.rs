//! Checks of the hand-written model: the documented anchors (docs/equations.md §3.3), energy, an independent
//! Lagrangian route by finite differences, and the linear model.

use std::ops::{Add, Mul, Sub};

use model_spec::{Body, EulerSequence, Joint, ModelSection, Platform, Spec, Spin};
use nalgebra::{Matrix3, Rotation3, Unit, Vector3};

use super::Handwritten;
use crate::model::{EquationOfMotion, PlatformMotion};

// ---------------------------------------------------------------- fixtures

/// splitmix64: a small deterministic generator, so failures reproduce.
struct Rng(u64);

impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        let u = (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * u
    }

    fn vector(&mut self, half_width: f64) -> [f64; 3] {
        [
            self.uniform(-half_width, half_width),
            self.uniform(-half_width, half_width),
            self.uniform(-half_width, half_width),
        ]
    }

    fn unit_vector(&mut self) -> [f64; 3] {
        loop {
            let v = Vector3::from(self.vector(1.0));
            let n = v.norm();
            if (0.2..=1.0).contains(&n) {
                return (v / n).into();
            }
        }
    }
}

fn body(name: &str, mass: f64, inertia: [f64; 3], offset: [f64; 3], spin: Option<Spin>) -> Body {
    Body {
        name: name.to_owned(),
        frame: "gimbal".to_owned(),
        mass,
        inertia,
        offset,
        spin,
    }
}

fn spec(axis: [f64; 3], r0: [f64; 3], friction: f64, body: Vec<Body>) -> Spec {
    Spec {
        model: ModelSection {
            name: "test".to_owned(),
            gravity: 9.81,
        },
        platform: Platform {
            euler: EulerSequence::Zyx,
            free: Vec::new(),
            hull: None,
        },
        joint: vec![Joint {
            name: "gimbal".to_owned(),
            parent: "platform".to_owned(),
            axis,
            offset: r0,
            friction,
            damping: 0.0,
            locked: false,
            control: None,
        }],
        body,
    }
}

/// The default spec (docs/spec.md §1), with r0 as given.
fn default_spec(r0: [f64; 3]) -> Spec {
    spec(
        [0.0, 0.0, 1.0],
        r0,
        2000.0,
        vec![
            body(
                "flywheel",
                7439.0,
                [1303.88, 1113.04, 1113.04],
                [0.0; 3],
                Some(Spin {
                    axis: [1.0, 0.0, 0.0],
                    rate: 100.0,
                }),
            ),
            body(
                "gimbal",
                3969.0,
                [2852.39, 5320.31, 2525.21],
                [0.0; 3],
                None,
            ),
            body(
                "pendulum",
                120.0,
                [2.725, 2.9, 0.625],
                [1.0, 0.0, 0.0],
                None,
            ),
        ],
    )
}

// The paper's symbols for the default spec.
const I_FX: f64 = 1303.88;
const SPIN_RATE: f64 = 100.0;
const M_P: f64 = 120.0;
const L_P: f64 = 1.0;
const G: f64 = 9.81;
const C_F: f64 = 2000.0;
const I_XI: f64 = 2852.39 + 1303.88 + 2.725;
const I_ETA: f64 = 5320.31 + 1113.04 + 2.9 + M_P * L_P * L_P;
const I_ZETA: f64 = 2525.21 + 1113.04 + 0.625 + M_P * L_P * L_P;

fn motion(angle: [f64; 3], rate: [f64; 3], accel: [f64; 3]) -> PlatformMotion {
    PlatformMotion { angle, rate, accel }
}

// ---------------------------------------------------------------- 1. anchor

#[test]
fn name_and_force_over_mass() {
    let model = Handwritten::new(&default_spec([0.1, -0.2, 0.3])).unwrap();
    assert_eq!(model.name(), "handwritten");
    let m = motion([0.1, 0.2, 0.3], [0.4, -0.5, 0.6], [0.7, 0.8, -0.9]);
    let f = model.generalized_force(0.3, -1.2, &m, 500.0);
    assert_eq!(
        model.eps_ddot(0.3, -1.2, &m, 500.0),
        f / model.mass_matrix()
    );
}

/// The anchor of docs/equations.md §3.3, default spec, pitch only, r0 = 0:
/// I_ζ ε̈ = I_fx φ̇ θ̇ cos ε + (I_ξ − I_η) θ̇² sin ε cos ε − m_p l_p g sin θ sin ε − c ε̇.
/// The anchor has no θ̈ term, and rightly so: with r0 = 0 the pitch acceleration only
/// enters through a · J Rᵀ ω̇_P = I_ζ (Rᵀ [0, θ̈, 0])_ζ = 0 (J is diagonal, a = ζ).
#[test]
fn default_spec_pitch_only_matches_the_documented_anchor() {
    let model = Handwritten::new(&default_spec([0.0; 3])).unwrap();
    assert!((model.mass_matrix() - I_ZETA).abs() <= 1e-12 * I_ZETA);
    assert_eq!(model.mass_matrix(), I_ZETA);

    let mut rng = Rng(1);
    for _ in 0..2000 {
        let eps = rng.uniform(-7.0, 7.0);
        let eps_dot = rng.uniform(-5.0, 5.0);
        let theta = rng.uniform(-0.6, 0.6);
        let theta_dot = rng.uniform(-1.0, 1.0);
        let theta_ddot = rng.uniform(-2.0, 2.0);
        let c_pto = rng.uniform(0.0, 10_000.0);
        let m = motion(
            [0.0, theta, 0.0],
            [0.0, theta_dot, 0.0],
            [0.0, theta_ddot, 0.0],
        );

        let (s, c) = eps.sin_cos();
        let terms = [
            I_FX * SPIN_RATE * theta_dot * c,
            (I_XI - I_ETA) * theta_dot * theta_dot * s * c,
            -M_P * L_P * G * theta.sin() * s,
            -(c_pto + C_F) * eps_dot,
        ];
        let anchor = terms.iter().sum::<f64>() / I_ZETA;
        let scale = terms.iter().map(|t| t.abs()).sum::<f64>() / I_ZETA;
        let got = model.eps_ddot(eps, eps_dot, &m, c_pto);
        assert!(
            (got - anchor).abs() <= 1e-12 * scale,
            "eps {eps} eps_dot {eps_dot} theta {theta}: {got} vs anchor {anchor}"
        );
    }
}

/// ψ itself never enters (only its rates): the yaw angle is a symmetry of gravity.
#[test]
fn yaw_angle_does_not_matter() {
    let model = Handwritten::new(&default_spec([0.2, 0.1, -0.4])).unwrap();
    let mut rng = Rng(9);
    for _ in 0..100 {
        let mut m = motion(rng.vector(0.5), rng.vector(1.0), rng.vector(1.0));
        let eps = rng.uniform(-3.0, 3.0);
        let a = model.eps_ddot(eps, 0.7, &m, 0.0);
        m.angle[2] += rng.uniform(-3.0, 3.0);
        assert_eq!(a, model.eps_ddot(eps, 0.7, &m, 0.0));
    }
}

// ---------------------------------------------------------------- 2. energy

fn rk4_step(model: &Handwritten, state: [f64; 2], dt: f64) -> [f64; 2] {
    let rest = PlatformMotion::default();
    let f = |[e, ed]: [f64; 2]| [ed, model.eps_ddot(e, ed, &rest, 0.0)];
    let add = |[a, b]: [f64; 2], [c, d]: [f64; 2], h: f64| [a + h * c, b + h * d];
    let k1 = f(state);
    let k2 = f(add(state, k1, dt / 2.0));
    let k3 = f(add(state, k2, dt / 2.0));
    let k4 = f(add(state, k3, dt));
    [
        state[0] + dt / 6.0 * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0]),
        state[1] + dt / 6.0 * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1]),
    ]
}

/// A geometry with nothing aligned: tilted axis, offset G, offset CoGs, a flywheel
/// spinning about gimbal x (axisymmetric about x).
fn tilted_spec(axis: [f64; 3]) -> Spec {
    spec(
        axis,
        [0.3, -0.2, 0.5],
        0.0,
        vec![
            body(
                "flywheel",
                900.0,
                [700.0, 450.0, 450.0],
                [0.0, 0.1, -0.05],
                Some(Spin {
                    axis: [1.0, 0.0, 0.0],
                    rate: 60.0,
                }),
            ),
            body(
                "frame",
                400.0,
                [300.0, 520.0, 250.0],
                [0.05, 0.0, 0.2],
                None,
            ),
            body("pendulum", 150.0, [3.0, 2.0, 1.0], [0.8, 0.3, -0.2], None),
        ],
    )
}

/// Integrates the free precession (platform at rest, no damping) with RK4 and returns the
/// largest drift of T + U − shift·ε̇, relative to the largest precession kinetic energy
/// ½ M ε̇², together with the largest drift of T + U itself (same scale).
fn free_run_drift(model: &Handwritten, shift: f64) -> (f64, f64) {
    let rest = PlatformMotion::default();
    let invariant = |[e, ed]: [f64; 2]| {
        let (t, u) = model.energy(e, ed, &rest);
        (t + u - shift * ed, t + u)
    };
    let mut state = [0.3, 1.2];
    let (j0, e0) = invariant(state);
    let (mut jacobi_drift, mut energy_drift, mut scale) = (0.0_f64, 0.0_f64, 0.0_f64);
    let mut turned = 0.0_f64;
    for _ in 0..40_000 {
        state = rk4_step(model, state, 5e-4);
        let (j, e) = invariant(state);
        jacobi_drift = jacobi_drift.max((j - j0).abs());
        energy_drift = energy_drift.max((e - e0).abs());
        scale = scale.max(0.5 * model.mass_matrix() * state[1] * state[1]);
        turned = turned.max((state[0] - 0.3).abs());
    }
    assert!(turned > 0.5, "the run should move: max |Δε| = {turned}");
    (jacobi_drift / scale, energy_drift / scale)
}

/// Spin ⟂ axis (a · h_s = 0): T + U is conserved.
#[test]
fn energy_conserved_with_platform_at_rest() {
    let axis = Vector3::new(0.0, 0.5, 1.0).normalize();
    let model = Handwritten::new(&tilted_spec(axis.into())).unwrap();
    let (drift, _) = free_run_drift(&model, 0.0);
    assert!(drift < 1e-10, "relative drift of T + U: {drift:e}");
}

/// Spin with a component along the axis: the spin motor works, T + U changes by exactly
/// (a · h_s) Δε̇, and the Jacobi integral T + U − (a · h_s) ε̇ is what is conserved.
#[test]
fn jacobi_integral_conserved_when_spin_has_axial_component() {
    let axis = Vector3::new(0.4, -0.3, 0.85).normalize();
    let model = Handwritten::new(&tilted_spec(axis.into())).unwrap();
    // a · h_s = a_x I_x φ̇ for the x spin.
    let shift = axis.x * 700.0 * 60.0;
    let (jacobi, energy) = free_run_drift(&model, shift);
    assert!(
        jacobi < 1e-10,
        "relative drift of the Jacobi integral: {jacobi:e}"
    );
    assert!(
        energy > 1e-2,
        "T + U should not be conserved here: {energy:e}"
    );
}

// ---------------------------------------------------------------- 3. Lagrange route

/// Smooth prescribed motion: angle_j(t) = bias_j + amp_j sin(freq_j t + phase_j).
struct Harmonic {
    bias: [f64; 3],
    amp: [f64; 3],
    freq: [f64; 3],
    phase: [f64; 3],
}

impl Harmonic {
    fn random(rng: &mut Rng) -> Self {
        Self {
            bias: rng.vector(0.2),
            amp: rng.vector(0.3),
            freq: [
                rng.uniform(0.5, 2.0),
                rng.uniform(0.5, 2.0),
                rng.uniform(0.5, 2.0),
            ],
            phase: rng.vector(3.0),
        }
    }

    fn at(&self, t: f64) -> PlatformMotion {
        let mut m = PlatformMotion::default();
        for j in 0..3 {
            let (s, c) = (self.freq[j] * t + self.phase[j]).sin_cos();
            let w = self.freq[j];
            m.angle[j] = self.bias[j] + self.amp[j] * s;
            m.rate[j] = self.amp[j] * w * c;
            m.accel[j] = -self.amp[j] * w * w * s;
        }
        m
    }

    /// C = Rz(ψ) Ry(θ) Rx(δ), built from nalgebra's axis-angle rotations.
    fn orientation(&self, t: f64) -> Matrix3<f64> {
        let [roll, pitch, yaw] = self.at(t).angle;
        let rx = Rotation3::from_axis_angle(&Vector3::x_axis(), roll);
        let ry = Rotation3::from_axis_angle(&Vector3::y_axis(), pitch);
        let rz = Rotation3::from_axis_angle(&Vector3::z_axis(), yaw);
        (rz * ry * rx).into_inner()
    }
}

/// Fourth-order central difference of f at 0 with step h.
fn derivative<T>(f: impl Fn(f64) -> T, h: f64) -> T
where
    T: Add<Output = T> + Sub<Output = T> + Mul<f64, Output = T>,
{
    (f(-2.0 * h) - f(2.0 * h) + (f(h) - f(-h)) * 8.0) * (1.0 / (12.0 * h))
}

/// L(ε, ε̇, t) from inertial positions and orientations of every body, velocities by
/// finite differences along the path (ε + ε̇ τ, t + τ). Shares nothing with the model
/// but the spec.
struct Lagrangian<'a> {
    spec: &'a Spec,
    motion: &'a Harmonic,
}

impl Lagrangian<'_> {
    const H: f64 = 2e-4;

    fn precession(&self, eps: f64) -> Matrix3<f64> {
        let axis = Unit::new_normalize(Vector3::from(self.spec.joint[0].axis));
        Rotation3::from_axis_angle(&axis, eps).into_inner()
    }

    fn lagrangian(&self, eps: f64, eps_dot: f64, t: f64) -> f64 {
        let r0 = Vector3::from(self.spec.joint[0].offset);
        let g = self.spec.model.gravity;
        let mut kinetic = 0.0;
        let mut potential = 0.0;
        for b in &self.spec.body {
            let rho = Vector3::from(b.offset);
            let position = |tau: f64| {
                self.motion.orientation(t + tau) * (r0 + self.precession(eps + eps_dot * tau) * rho)
            };
            // Body orientation in N: C(t) R(ε) E(t), E the spin about its axis.
            let attitude = |tau: f64| {
                let spin = match &b.spin {
                    Some(s) => Rotation3::from_axis_angle(
                        &Unit::new_normalize(Vector3::from(s.axis)),
                        s.rate * (t + tau),
                    )
                    .into_inner(),
                    None => Matrix3::identity(),
                };
                self.motion.orientation(t + tau) * self.precession(eps + eps_dot * tau) * spin
            };
            let velocity = derivative(position, Self::H);
            let w = attitude(0.0).transpose() * derivative(attitude, Self::H);
            let omega = 0.5
                * Vector3::new(
                    w[(2, 1)] - w[(1, 2)],
                    w[(0, 2)] - w[(2, 0)],
                    w[(1, 0)] - w[(0, 1)],
                );
            // Axisymmetric about the spin axis: the inertia in body axes is diag(I).
            let inertia = Matrix3::from_diagonal(&Vector3::from(b.inertia));
            kinetic += 0.5 * b.mass * velocity.norm_squared() + 0.5 * omega.dot(&(inertia * omega));
            potential += g * b.mass * position(0.0).z;
        }
        kinetic - potential
    }

    /// ∂L/∂ε̇: L is quadratic in ε̇, so a central difference of any step is exact.
    fn momentum(&self, eps: f64, eps_dot: f64, t: f64) -> f64 {
        0.5 * (self.lagrangian(eps, eps_dot + 1.0, t) - self.lagrangian(eps, eps_dot - 1.0, t))
    }
}

/// d/dt ∂L/∂ε̇ − ∂L/∂ε = −c ε̇ with the model's ε̈, for random geometries and motions.
#[test]
fn agrees_with_finite_difference_lagrange_equation() {
    let mut rng = Rng(2024);
    for case in 0..12 {
        let spin_axis = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]][case % 3];
        let (big, small) = (rng.uniform(200.0, 800.0), rng.uniform(100.0, 500.0));
        let mut wheel = [small; 3];
        wheel[case % 3] = big;
        let s = spec(
            rng.unit_vector(),
            rng.vector(0.8),
            rng.uniform(0.0, 3000.0),
            vec![
                body(
                    "wheel",
                    rng.uniform(200.0, 2000.0),
                    wheel,
                    rng.vector(0.3),
                    Some(Spin {
                        axis: spin_axis,
                        rate: rng.uniform(-40.0, 40.0),
                    }),
                ),
                body(
                    "frame",
                    rng.uniform(100.0, 1000.0),
                    [
                        rng.uniform(50.0, 600.0),
                        rng.uniform(50.0, 600.0),
                        rng.uniform(50.0, 600.0),
                    ],
                    rng.vector(0.3),
                    None,
                ),
                body(
                    "bob",
                    rng.uniform(20.0, 200.0),
                    [
                        rng.uniform(0.5, 5.0),
                        rng.uniform(0.5, 5.0),
                        rng.uniform(0.5, 5.0),
                    ],
                    rng.vector(1.2),
                    None,
                ),
            ],
        );
        let model = Handwritten::new(&s).unwrap();
        let harmonic = Harmonic::random(&mut rng);
        let lagrangian = Lagrangian {
            spec: &s,
            motion: &harmonic,
        };
        for _ in 0..4 {
            let t = rng.uniform(0.0, 20.0);
            let eps = rng.uniform(-3.5, 3.5);
            let eps_dot = rng.uniform(-2.0, 2.0);
            let c_pto = rng.uniform(0.0, 5000.0);
            let eps_ddot = model.eps_ddot(eps, eps_dot, &harmonic.at(t), c_pto);

            let k = 1e-3;
            let momentum_rate = derivative(
                |sigma| {
                    lagrangian.momentum(
                        eps + eps_dot * sigma,
                        eps_dot + eps_ddot * sigma,
                        t + sigma,
                    )
                },
                k,
            );
            let force = derivative(|d| lagrangian.lagrangian(eps + d, eps_dot, t), k);
            let damping = (c_pto + s.joint[0].friction) * eps_dot;
            let residual = momentum_rate - force + damping;
            let scale = momentum_rate.abs() + force.abs() + damping.abs();
            assert!(
                residual.abs() <= 1e-7 * scale,
                "case {case}: residual {residual:e}, scale {scale:e}, \
                 implied ε̈ error {:e} of {eps_ddot:e}",
                residual / model.mass_matrix()
            );
        }
    }
}

/// The energy function agrees with the same independent Lagrangian (T − U).
#[test]
fn energy_agrees_with_finite_difference_lagrangian() {
    let mut rng = Rng(77);
    let s = spec(
        rng.unit_vector(),
        rng.vector(0.8),
        0.0,
        vec![
            body(
                "wheel",
                800.0,
                [300.0, 600.0, 300.0],
                rng.vector(0.3),
                Some(Spin {
                    axis: [0.0, 1.0, 0.0],
                    rate: 30.0,
                }),
            ),
            body("bob", 90.0, [2.0, 3.0, 1.0], rng.vector(1.0), None),
        ],
    );
    let model = Handwritten::new(&s).unwrap();
    let harmonic = Harmonic::random(&mut rng);
    let lagrangian = Lagrangian {
        spec: &s,
        motion: &harmonic,
    };
    for _ in 0..20 {
        let t = rng.uniform(0.0, 20.0);
        let eps = rng.uniform(-3.5, 3.5);
        let eps_dot = rng.uniform(-2.0, 2.0);
        let (kinetic, potential) = model.energy(eps, eps_dot, &harmonic.at(t));
        let l = lagrangian.lagrangian(eps, eps_dot, t);
        let scale = kinetic.abs() + potential.abs();
        assert!(
            (kinetic - potential - l).abs() <= 1e-9 * scale,
            "T − U = {} vs {l}",
            kinetic - potential
        );
    }
}

// ---------------------------------------------------------------- 4. linear model

/// docs/equations.md §4.2 / Eq. (15), default spec with r0 = [0, 0, z0]:
/// I_ζ ε̈ + c ε̇ = I_fx φ̇ θ̇ − m_p l_p g δ + m_p l_p z0 δ̈ − I_ζ ψ̈, to first order.
fn linear_eps_ddot(z0: f64, c: f64, eps_dot: f64, m: &PlatformMotion) -> f64 {
    (I_FX * SPIN_RATE * m.rate[1] - M_P * L_P * G * m.angle[0] + M_P * L_P * z0 * m.accel[0]
        - I_ZETA * m.accel[2]
        - c * eps_dot)
        / I_ZETA
}

/// Every first derivative of ε̈ at rest, by central differences, against Eq. (15).
#[test]
fn jacobian_at_rest_is_the_linear_model() {
    let z0 = 0.7;
    let c_pto = 1500.0;
    let model = Handwritten::new(&default_spec([0.0, 0.0, z0])).unwrap();
    // Inputs: ε, ε̇, δ, θ, ψ, δ̇, θ̇, ψ̇, δ̈, θ̈, ψ̈.
    let eval = |x: [f64; 11]| {
        let m = motion([x[2], x[3], x[4]], [x[5], x[6], x[7]], [x[8], x[9], x[10]]);
        model.eps_ddot(x[0], x[1], &m, c_pto)
    };
    let expected = [
        0.0,
        -(c_pto + C_F) / I_ZETA,
        -M_P * L_P * G / I_ZETA,
        0.0,
        0.0,
        0.0,
        I_FX * SPIN_RATE / I_ZETA,
        0.0,
        M_P * L_P * z0 / I_ZETA,
        0.0,
        -1.0,
    ];
    assert_eq!(eval([0.0; 11]), 0.0);
    let h = 1e-5;
    for (k, want) in expected.iter().enumerate() {
        let mut plus = [0.0; 11];
        let mut minus = [0.0; 11];
        plus[k] = h;
        minus[k] = -h;
        let got = (eval(plus) - eval(minus)) / (2.0 * h);
        assert!(
            (got - want).abs() <= 1e-8 * (1.0 + want.abs()),
            "input {k}: ∂ε̈ = {got}, Eq. (15) gives {want}"
        );
    }
}

/// Random tiny motions: the full model and Eq. (15) differ at second order only.
#[test]
fn small_motion_matches_linear_model() {
    let mut rng = Rng(15);
    for amplitude in [1e-4, 1e-6] {
        for _ in 0..200 {
            let z0 = rng.uniform(-1.0, 1.0);
            let model = Handwritten::new(&default_spec([0.0, 0.0, z0])).unwrap();
            let m = motion(
                rng.vector(amplitude),
                rng.vector(amplitude),
                rng.vector(amplitude),
            );
            let eps = rng.uniform(-amplitude, amplitude);
            let eps_dot = rng.uniform(-amplitude, amplitude);
            let c_pto = rng.uniform(0.0, 5000.0);
            let full = model.eps_ddot(eps, eps_dot, &m, c_pto);
            let linear = linear_eps_ddot(z0, c_pto + C_F, eps_dot, &m);
            // The size of the first-order terms, one by one.
            let scale = (I_FX * SPIN_RATE * m.rate[1].abs()
                + M_P * L_P * G * m.angle[0].abs()
                + M_P * L_P * z0.abs() * m.accel[0].abs()
                + I_ZETA * m.accel[2].abs()
                + (c_pto + C_F) * eps_dot.abs())
                / I_ZETA;
            assert!(
                (full - linear).abs() <= 100.0 * amplitude * scale,
                "amplitude {amplitude:e}: full {full:e} vs linear {linear:e}"
            );
        }
    }
}
