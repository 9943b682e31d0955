//! The hand-written twin of any tree: a runtime rigid-body algorithm, written from the
//! textbook (R. Featherstone, *Rigid Body Dynamics Algorithms*, Springer 2008) and not
//! from the symbolic derivation, so that it checks the derivation and the generated code
//! independently (docs/equations.md §9).
//!
//! `M(q) q̈ + C(q, q̇, t) = τ`, with
//!
//! * M from the **Composite-Rigid-Body Algorithm** (ch. 6, Table 6.2): composite spatial
//!   inertias from the leaves up, then `M_ij = S_jᵀ (ʲX_i* I_iᶜ S_i)` along each path to the
//!   root;
//! * C from the **Recursive Newton–Euler Algorithm** (ch. 5, Table 5.1) with q̈ = 0:
//!   velocities and velocity-product accelerations out from the root, the bodies' forces
//!   `f = I a + v ×* (I v + h_s)` back in, projected on each joint's motion subspace. The
//!   prescribed part of the platform's motion is the base motion, gravity the fictitious
//!   base acceleration `−a_g` (§5.3), so C holds everything that is not q̈: Coriolis,
//!   centrifugal and gyroscopic terms, the platform's prescribed acceleration, gravity;
//! * τ the applied generalized forces: `−(c_PTO + c_f) q̇` on a joint,
//!   `−b_r q̇_r − k_r q_r + M_wave,r` on a free platform rotation; the added inertia a_r of
//!   a free rotation goes on M's diagonal.
//!
//! q̈ solves `M q̈ = τ − C` by Cholesky (M is symmetric positive definite for a tree whose
//! every coordinate moves some inertia).
//!
//! Why CRBA + RNEA rather than the Articulated-Body Algorithm (ch. 7): the trees here have
//! a handful of coordinates, where the O(n³) factorisation costs nothing next to the
//! kinematics; M and C come out separately, which is what the derivation's `M q̈ = F`
//! is compared with; and the root is awkward for the ABA: a 3-DoF joint (the Euler
//! angles) of which some components are prescribed base motion and others free
//! coordinates, whose articulated inertia would have to be solved on a changing
//! subspace. CRBA + RNEA treat it as one more joint with a motion subspace of one to
//! three columns.
//!
//! Spatial vectors are Featherstone's, in the coordinates of each frame (origin at the
//! frame's origin, the joint point; the frame's axes): a motion `[ω; v]` holds the
//! angular velocity and the velocity of the point at the origin, a force `[n; f]` the
//! moment about the origin and the force. The platform is the root body: origin O', axes
//! P, joined to the inertial frame at the fixed O' by the Euler angles Φ = [δ, θ, ψ],
//! whose angular velocity is `ω_P = D(δ, θ) Φ̇` (platform axes). Its motion subspace for
//! rotation r is `S_r = [D_r; 0]` (D_r = ∂ω_P/∂Φ̇_r, a column of D) and its
//! velocity-product acceleration is `[Ḋ Φ̇; 0]`, the joint's c_J.
//!
//! A spinning body turns relative to its frame at the constant rate s (frame axes), held
//! by its motor; being axisymmetric about s, its inertia in frame axes stays constant.
//! Its angular momentum about its CoG is `I (ω + s)`, so the frame's spatial momentum is
//! `I v + h_s` with the constant `h_s = [I s; 0]` (a pure moment: the spin does not move
//! the CoG). Newton–Euler, `f = d/dt (I v + h_s)` taken in the frame's moving
//! coordinates (Featherstone eq. 2.70: the apparent derivative plus `v ×*`), gives
//! `f = I a + v ×* (I v) + v ×* h_s`, and `v ×* [I s; 0] = [ω × I s; 0]`: the spin adds
//! the gyroscopic moment `ω × (I s)` of the frame's angular velocity ω and nothing to the
//! mass matrix (it holds no q̈).

use std::cell::RefCell;
use std::collections::BTreeSet;
use std::sync::{Mutex, PoisonError};

use model_spec::{CoordinateKind, Frame, Spec, SpecError};
use nalgebra::{DMatrix, DVector, Matrix3, SMatrix, SVector, Vector3};

use crate::model::{Dynamics, Loads, PlatformMotion};

/// Why a [`TreeModel`] or [`TreeDynamics`] cannot be built from a spec.
#[derive(Debug, thiserror::Error)]
pub enum TreeModelError {
    /// The spec does not validate.
    #[error(transparent)]
    Spec(#[from] SpecError),
    /// A [`TreeDynamics<N>`] was asked for a spec with another number of coordinates.
    #[error("the spec has {found} generalized coordinates, the model {expected}")]
    Coordinates {
        /// N.
        expected: usize,
        /// The spec's.
        found: usize,
    },
}

// ---------------------------------------------------------------- spatial algebra

/// A spatial motion vector in one frame's coordinates: angular velocity (or acceleration)
/// and the velocity (acceleration) of the point at the frame's origin.
#[derive(Clone, Copy, Debug, Default)]
struct Motion {
    ang: Vector3<f64>,
    lin: Vector3<f64>,
}

/// A spatial force in one frame's coordinates: the moment about the frame's origin and the
/// force.
#[derive(Clone, Copy, Debug, Default)]
struct Force {
    ang: Vector3<f64>,
    lin: Vector3<f64>,
}

impl Motion {
    /// `v × m = [ω × m_ω; ω × m_v + v × m_ω]` (Featherstone eq. 2.31), for the joint
    /// motion `m = [a q̇; 0]` of a revolute joint: its velocity-product acceleration.
    fn cross_axial(&self, m_ang: &Vector3<f64>) -> Motion {
        Motion {
            ang: self.ang.cross(m_ang),
            lin: self.lin.cross(m_ang),
        }
    }

    /// `v ×* f = [ω × n + v × f; ω × f]` (eq. 2.32): the rate of change of a momentum f
    /// that is constant in a frame moving with v.
    fn cross_force(&self, f: &Force) -> Force {
        Force {
            ang: self.ang.cross(&f.ang) + self.lin.cross(&f.lin),
            lin: self.ang.cross(&f.lin),
        }
    }
}

impl std::ops::AddAssign for Force {
    fn add_assign(&mut self, rhs: Force) {
        self.ang += rhs.ang;
        self.lin += rhs.lin;
    }
}

/// A rigid-body spatial inertia about a frame's origin, in its axes (Featherstone §2.13,
/// `[Ī, h×; h×ᵀ, m 1]`): mass, first moment h = m c (c the CoG), rotational inertia Ī about
/// the origin. Sums of bodies are again of this form, so it holds composite inertias.
#[derive(Clone, Copy, Debug)]
struct Inertia {
    mass: f64,
    first_moment: Vector3<f64>,
    rotational: Matrix3<f64>,
}

impl Default for Inertia {
    fn default() -> Self {
        Inertia {
            mass: 0.0,
            first_moment: Vector3::zeros(),
            rotational: Matrix3::zeros(),
        }
    }
}

impl Inertia {
    /// A body of mass m with principal inertia `diag(i)` about its CoG at c: the parallel
    /// axes, `Ī = diag(i) + m (|c|² 1 − c cᵀ)`.
    fn body(mass: f64, principal: [f64; 3], cog: [f64; 3]) -> Inertia {
        let c = Vector3::from(cog);
        Inertia {
            mass,
            first_moment: c * mass,
            rotational: Matrix3::from_diagonal(&Vector3::from(principal))
                + (Matrix3::identity() * c.norm_squared() - c * c.transpose()) * mass,
        }
    }

    fn add(&mut self, other: &Inertia) {
        self.mass += other.mass;
        self.first_moment += other.first_moment;
        self.rotational += other.rotational;
    }

    /// The momentum `I v = [Ī ω + h × v; m v − h × ω]` of a body moving with v.
    fn mul(&self, v: &Motion) -> Force {
        Force {
            ang: self.rotational * v.ang + self.first_moment.cross(&v.lin),
            lin: v.lin * self.mass - self.first_moment.cross(&v.ang),
        }
    }

    /// `I [ω; 0]`: the momentum of a pure rotation about the origin (a joint's column).
    fn mul_rotation(&self, w: &Vector3<f64>) -> Force {
        Force {
            ang: self.rotational * w,
            lin: w.cross(&self.first_moment),
        }
    }
}

/// The Plücker transform between a frame and its parent: the frame's axes are its parent's
/// turned by `rotation` (frame components → parent components), its origin is at `offset`
/// (parent axes) from the parent's.
#[derive(Clone, Copy, Debug)]
struct Transform {
    rotation: Matrix3<f64>,
    offset: Vector3<f64>,
}

impl Default for Transform {
    fn default() -> Self {
        Transform {
            rotation: Matrix3::identity(),
            offset: Vector3::zeros(),
        }
    }
}

impl Transform {
    /// `ⁱX_λ m`, a parent's motion in the frame's coordinates:
    /// `[Rᵀ ω; Rᵀ (v + ω × r)]` (the origin moves by r: eq. 2.24 with E = Rᵀ).
    fn motion_to_child(&self, m: &Motion) -> Motion {
        Motion {
            ang: self.rotation.tr_mul(&m.ang),
            lin: self.rotation.tr_mul(&(m.lin + m.ang.cross(&self.offset))),
        }
    }

    /// `λX_i* f`, the frame's force in its parent's coordinates: `[R n + r × R f; R f]`.
    fn force_to_parent(&self, f: &Force) -> Force {
        let lin = self.rotation * f.lin;
        Force {
            ang: self.rotation * f.ang + self.offset.cross(&lin),
            lin,
        }
    }

    /// `λX_i* I ⁱX_λ`, the frame's inertia in its parent's coordinates (Featherstone
    /// Table 2.5, written without dividing by the mass, which a frame without bodies does
    /// not have): `m' = m`, `h' = u + m r` with u = R h, and
    /// `Ī' = R Ī Rᵀ − r× u× − u× r× − m r× r×`
    ///    `= R Ī Rᵀ + 2 (r·u) 1 − u rᵀ − r uᵀ + m (|r|² 1 − r rᵀ)`.
    fn inertia_to_parent(&self, i: &Inertia) -> Inertia {
        let r = &self.offset;
        let u = self.rotation * i.first_moment;
        let turned = self.rotation * i.rotational * self.rotation.transpose();
        let cross_terms =
            Matrix3::identity() * (2.0 * r.dot(&u)) - u * r.transpose() - r * u.transpose();
        let shifted = (Matrix3::identity() * r.norm_squared() - r * r.transpose()) * i.mass;
        Inertia {
            mass: i.mass,
            first_moment: u + r * i.mass,
            rotational: turned + cross_terms + shifted,
        }
    }
}

// ---------------------------------------------------------------- the platform joint

/// The platform's motion as the root joint: the Euler angles' rates mapped to the
/// angular velocity, platform axes, for `C = Rz(ψ) Ry(θ) Rx(δ)`.
struct PlatformJoint {
    /// D's columns `∂ω_P/∂Φ̇_r`: the roll axis e_x; the pitch axis `Rx(δ)ᵀ e_y =
    /// [0, cδ, −sδ]`; the yaw axis, the vertical `k = Cᵀ e_Z = [−sθ, sδ cθ, cδ cθ]`.
    columns: [Vector3<f64>; 3],
    /// ω_P = D Φ̇.
    velocity: Vector3<f64>,
    /// ω̇_P = D Φ̈ + Ḋ Φ̇.
    acceleration: Vector3<f64>,
}

impl PlatformJoint {
    fn new(angle: [f64; 3], rate: [f64; 3], accel: [f64; 3]) -> PlatformJoint {
        let (sin_roll, cos_roll) = angle[0].sin_cos();
        let (sin_pitch, cos_pitch) = angle[1].sin_cos();
        let roll_axis = Vector3::x();
        let pitch_axis = Vector3::new(0.0, cos_roll, -sin_roll);
        let vertical = Vector3::new(-sin_pitch, sin_roll * cos_pitch, cos_roll * cos_pitch);
        let columns = [roll_axis, pitch_axis, vertical];
        let velocity = roll_axis * rate[0] + pitch_axis * rate[1] + vertical * rate[2];
        // Ḋ Φ̇ without differentiating D's entries: the pitch axis is e_y of the frame
        // after yaw and pitch, seen from the platform, which turns relative to that frame
        // with δ̇ e_x only, so its rate in platform axes is −(δ̇ e_x) × it; the vertical is
        // fixed in inertial space, so its rate in platform axes is −ω_P × k.
        let pitch_axis_rate = -(roll_axis * rate[0]).cross(&pitch_axis);
        let vertical_rate = -velocity.cross(&vertical);
        let acceleration = roll_axis * accel[0]
            + pitch_axis * accel[1]
            + vertical * accel[2]
            + pitch_axis_rate * rate[1]
            + vertical_rate * rate[2];
        PlatformJoint {
            columns,
            velocity,
            acceleration,
        }
    }
}

// ---------------------------------------------------------------- the model

/// What a frame's joint angle is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Angle {
    /// Generalized coordinate `q[c]`, whose PTO damping is `loads.c_pto[pto]`.
    Coordinate { c: usize, pto: usize },
    /// A locked joint: `loads.locked[k]`, at rest.
    Locked(usize),
}

/// One joint's frame, precomputed.
#[derive(Clone, Debug)]
struct JointFrame {
    /// The parent's index in [`TreeModel::frames`] (0: the platform), always lower.
    parent: usize,
    /// The unit joint axis a (parent axes = frame axes).
    axis: Vector3<f64>,
    /// `[a]×` and `a aᵀ`, for Rodrigues' `R = cos q 1 + sin q [a]× + (1 − cos q) a aᵀ`.
    axis_cross: Matrix3<f64>,
    axis_outer: Matrix3<f64>,
    /// The joint point from the parent's origin, parent axes.
    offset: Vector3<f64>,
    angle: Angle,
    /// c_f.
    friction: f64,
}

/// A free platform rotation.
#[derive(Clone, Copy, Debug)]
struct FreeRotation {
    /// 0, 1, 2 for roll, pitch, yaw: the column of D.
    index: usize,
    /// The hull's hydrostatic stiffness, damping and added inertia in it.
    stiffness: f64,
    damping: f64,
    added_inertia: f64,
}

/// The per-evaluation state of one frame.
#[derive(Clone, Copy, Debug, Default)]
struct FrameState {
    /// To the parent.
    transform: Transform,
    velocity: Motion,
    /// The acceleration at the given q̈ (0 for the bias), with gravity as base
    /// acceleration.
    acceleration: Motion,
    /// The force on the frame's subtree: its bodies' own, then the children's added.
    force: Force,
    /// The subtree's composite inertia (CRBA).
    composite: Inertia,
}

thread_local! {
    /// The frames' states of the evaluations on this thread ([`TreeModel::with_states`]).
    static SCRATCH: RefCell<Vec<FrameState>> = const { RefCell::new(Vec::new()) };
}

/// The runtime rigid-body model of any valid spec's tree (the module docs have the
/// algorithm). Built once from a spec; every evaluation takes the state, the platform
/// motion and the [`Loads`]: `c_pto` per unlocked joint in coordinate order, `wave` per
/// free rotation in coordinate order, `locked` per locked joint *parents first*
/// ([`Spec::joints_parents_first`], the generated models' order, file order unless a
/// joint's parent comes later in the file). A free rotation's angle, rate and
/// acceleration are the state's; the motion's entries for it are not read.
#[derive(Clone, Debug)]
pub struct TreeModel {
    /// The coordinates' names, in state order.
    names: Vec<String>,
    /// The free platform rotations, in coordinate order: coordinates `0..free.len()`.
    free: Vec<FreeRotation>,
    /// Coordinate per rotation [roll, pitch, yaw], where free.
    free_coordinate: [Option<usize>; 3],
    /// The joints' frames parents first; `joints[i]` is frame i + 1, frame 0 the platform.
    joints: Vec<JointFrame>,
    /// Per frame: its bodies' spatial inertia (frame 0: the hull and the platform's
    /// bodies), and their spin momentum `h_s = Σ I_b s_b` (frame axes), constant.
    inertia: Vec<Inertia>,
    spin_momentum: Vec<Vector3<f64>>,
    /// Per frame: whether it carries a body (or the hull), without which its own force
    /// is zero and not computed: an intermediate frame may carry none, and the platform
    /// carries none without a hull unless a body rides on it.
    loaded: Vec<bool>,
    /// g, m/s², along −Z.
    gravity: f64,
    ptos: usize,
    locked: usize,
}

impl TreeModel {
    /// The model of a spec, which is validated first. Axes are normalised (they are unit
    /// within 1e-9 in a valid spec), so that every R is a rotation.
    pub fn new(spec: &Spec) -> Result<TreeModel, TreeModelError> {
        spec.validate()?;
        let order = spec
            .joints_parents_first()
            .expect("a valid spec's joints form a tree");
        let parents = spec.joint_parents();
        let coordinates = spec.coordinates();
        let frame_of_joint =
            |j: usize| 1 + order.iter().position(|&o| o == j).expect("every joint");
        let free_count = spec.platform.free.len();

        let mut free_coordinate = [None; 3];
        let free = coordinates
            .iter()
            .enumerate()
            .filter_map(|(c, coordinate)| match coordinate.kind {
                CoordinateKind::Rotation(r) => Some((c, r)),
                CoordinateKind::Joint(_) => None,
            })
            .map(|(c, r)| {
                let hull = spec
                    .platform
                    .hull
                    .as_ref()
                    .expect("free rotations have a hull");
                let k = r.index();
                free_coordinate[k] = Some(c);
                FreeRotation {
                    index: k,
                    stiffness: hull.stiffness[k],
                    damping: hull.damping[k],
                    added_inertia: hull.added_inertia[k],
                }
            })
            .collect();

        let mut locked = 0;
        let joints = order
            .iter()
            .map(|&j| {
                let joint = &spec.joint[j];
                let axis = unit(Vector3::from(joint.axis));
                let angle = match coordinates
                    .iter()
                    .position(|c| c.kind == CoordinateKind::Joint(j))
                {
                    Some(c) => Angle::Coordinate {
                        c,
                        pto: c - free_count,
                    },
                    None => {
                        locked += 1;
                        Angle::Locked(locked - 1)
                    }
                };
                JointFrame {
                    parent: match parents[j].expect("a valid spec's parents exist") {
                        Frame::Platform => 0,
                        Frame::Joint(p) => frame_of_joint(p),
                    },
                    axis,
                    axis_cross: axis.cross_matrix(),
                    axis_outer: axis * axis.transpose(),
                    offset: Vector3::from(joint.offset),
                    angle,
                    friction: joint.friction,
                }
            })
            .collect::<Vec<_>>();

        let frames = 1 + joints.len();
        let mut inertia = vec![Inertia::default(); frames];
        let mut spin_momentum = vec![Vector3::zeros(); frames];
        let mut loaded = vec![false; frames];
        if let Some(hull) = &spec.platform.hull {
            inertia[0].add(&Inertia::body(hull.mass, hull.inertia, hull.cog));
            loaded[0] = true;
        }
        for (body, frame) in spec.body.iter().zip(spec.body_frames()) {
            let f = match frame.expect("a valid spec's bodies ride on frames") {
                Frame::Platform => 0,
                Frame::Joint(j) => frame_of_joint(j),
            };
            inertia[f].add(&Inertia::body(body.mass, body.inertia, body.offset));
            loaded[f] = true;
            if let Some(spin) = &body.spin {
                let s = unit(Vector3::from(spin.axis)) * spin.rate;
                spin_momentum[f] += Matrix3::from_diagonal(&Vector3::from(body.inertia)) * s;
            }
        }

        Ok(TreeModel {
            names: coordinates.into_iter().map(|c| c.name).collect(),
            free,
            free_coordinate,
            ptos: joints
                .iter()
                .filter(|j| matches!(j.angle, Angle::Coordinate { .. }))
                .count(),
            joints,
            inertia,
            spin_momentum,
            loaded,
            gravity: spec.model.gravity,
            locked,
        })
    }

    /// n, the number of generalized coordinates.
    pub fn len(&self) -> usize {
        self.names.len()
    }

    /// Whether the model has no coordinate (a spec whose joints are all locked and whose
    /// platform is prescribed).
    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }

    /// The coordinates' names, in state order ([`Spec::coordinates`]).
    pub fn coordinates(&self) -> &[String] {
        &self.names
    }

    /// The lengths of the [`Loads`] slices an evaluation reads: c_PTO, wave, locked.
    pub fn loads_len(&self) -> (usize, usize, usize) {
        (self.ptos, self.free.len(), self.locked)
    }

    /// M(q), row-major n×n: CRBA, plus the added inertias of the free rotations.
    pub fn mass_matrix(&self, q: &[f64], motion: &PlatformMotion, loads: &Loads<'_>) -> Vec<f64> {
        let n = self.len();
        let zero = vec![0.0; n];
        let mut m = vec![0.0; n * n];
        self.with_states(|states| {
            // The rates do not enter M; the kinematics pass is what sets the transforms.
            let platform = self.forward(states, q, &zero, None, motion, loads);
            self.composite_rigid_body(states, &platform, &mut m);
        });
        m
    }

    /// C(q, q̇, t) of `M q̈ + C = τ`: the generalized forces the RNEA needs at q̈ = 0, with
    /// the prescribed platform accelerations, gravity and the spins.
    pub fn bias(
        &self,
        q: &[f64],
        q_dot: &[f64],
        motion: &PlatformMotion,
        loads: &Loads<'_>,
    ) -> Vec<f64> {
        self.inverse_dynamics(q, q_dot, None, motion, loads)
    }

    /// The generalized forces `ID(q, q̇, q̈)` that produce the accelerations q̈ (RNEA, with
    /// the added inertias): `M q̈ + C`.
    pub fn inverse_dynamics(
        &self,
        q: &[f64],
        q_dot: &[f64],
        q_ddot: Option<&[f64]>,
        motion: &PlatformMotion,
        loads: &Loads<'_>,
    ) -> Vec<f64> {
        let mut tau = vec![0.0; self.len()];
        self.with_states(|states| {
            let platform = self.forward(states, q, q_dot, q_ddot, motion, loads);
            self.backward(states, &platform, &mut tau);
        });
        if let Some(q_ddot) = q_ddot {
            for (c, r) in self.free.iter().enumerate() {
                tau[c] += r.added_inertia * q_ddot[c];
            }
        }
        tau
    }

    /// The applied generalized forces τ: `−(c_PTO + c_f) q̇` on a joint,
    /// `−b_r q̇_r − k_r q_r + M_wave,r` on a free rotation.
    pub fn applied(&self, q: &[f64], q_dot: &[f64], loads: &Loads<'_>) -> Vec<f64> {
        let mut tau = vec![0.0; self.len()];
        self.applied_into(q, q_dot, loads, &mut tau);
        tau
    }

    /// `F = τ − C` of `M q̈ = F`: the derivation's generalized force (its F includes
    /// gravity, damping, stiffness and the wave moments).
    pub fn generalized_force(
        &self,
        q: &[f64],
        q_dot: &[f64],
        motion: &PlatformMotion,
        loads: &Loads<'_>,
    ) -> Vec<f64> {
        let mut f = self.applied(q, q_dot, loads);
        for (f, c) in f.iter_mut().zip(self.bias(q, q_dot, motion, loads)) {
            *f -= c;
        }
        f
    }

    /// q̈ solving `M q̈ = τ − C` by Cholesky; NaN where M is not positive definite (a
    /// coordinate that moves no inertia), as the generated models' division by a zero
    /// pivot would give.
    pub fn accelerations(
        &self,
        q: &[f64],
        q_dot: &[f64],
        motion: &PlatformMotion,
        loads: &Loads<'_>,
    ) -> Vec<f64> {
        let n = self.len();
        let mut m = vec![0.0; n * n];
        let mut f = vec![0.0; n];
        self.mass_and_force(q, q_dot, motion, loads, &mut m, &mut f);
        match DMatrix::from_row_slice(n, n, &m).cholesky() {
            Some(l) => l.solve(&DVector::from_vec(f)).as_slice().to_vec(),
            None => vec![f64::NAN; n],
        }
    }

    /// The moment the joints' subtrees put on the platform about O', platform axes (N m),
    /// at the accelerations q̈: minus the spatial force the platform transmits to its
    /// children's subtrees (RNEA at q̈, gravity as base acceleration, so it is the rate of
    /// change of their angular momentum about O' less their weights' moment). Bodies riding
    /// on the platform itself are not joints' and not in it.
    pub fn reaction(
        &self,
        q: &[f64],
        q_dot: &[f64],
        q_ddot: &[f64],
        motion: &PlatformMotion,
        loads: &Loads<'_>,
    ) -> [f64; 3] {
        let mut onto_children = Vector3::zeros();
        self.with_states(|states| {
            self.forward(states, q, q_dot, Some(q_ddot), motion, loads);
            for i in (1..states.len()).rev() {
                let parent = self.joints[i - 1].parent;
                let f = states[i].transform.force_to_parent(&states[i].force);
                if parent == 0 {
                    onto_children += f.ang;
                } else {
                    states[parent].force += f;
                }
            }
        });
        (-onto_children).into()
    }

    /// M (row-major) and F = τ − C into `m` and `f`, sharing one kinematics pass.
    fn mass_and_force(
        &self,
        q: &[f64],
        q_dot: &[f64],
        motion: &PlatformMotion,
        loads: &Loads<'_>,
        m: &mut [f64],
        f: &mut [f64],
    ) {
        self.with_states(|states| {
            let platform = self.forward(states, q, q_dot, None, motion, loads);
            self.composite_rigid_body(states, &platform, m);
            self.backward(states, &platform, f);
        });
        // f holds C: F = τ − C.
        for x in f.iter_mut() {
            *x = -*x;
        }
        self.applied_into(q, q_dot, loads, f);
    }

    /// Adds τ to `tau`.
    fn applied_into(&self, q: &[f64], q_dot: &[f64], loads: &Loads<'_>, tau: &mut [f64]) {
        for (c, r) in self.free.iter().enumerate() {
            tau[c] += loads.wave[c] - r.damping * q_dot[c] - r.stiffness * q[c];
        }
        for joint in &self.joints {
            if let Angle::Coordinate { c, pto } = joint.angle {
                tau[c] -= (loads.c_pto[pto] + joint.friction) * q_dot[c];
            }
        }
    }

    /// Runs `f` on the frames' states, in a per-thread scratch buffer: neither an
    /// allocation nor the zeroing of a stack array per evaluation (the latter was about
    /// an eighth of the time of a two-joint tree). Every pass writes what it reads first
    /// (`forward` a frame's transform, motion and force, the CRBA the composite inertias),
    /// so what an earlier evaluation, of any model, left there is never read. `f` does
    /// not evaluate a model itself, which would find the buffer borrowed.
    fn with_states<R>(&self, f: impl FnOnce(&mut [FrameState]) -> R) -> R {
        let n = 1 + self.joints.len();
        SCRATCH.with_borrow_mut(|states| {
            if states.len() < n {
                states.resize(n, FrameState::default());
            }
            f(&mut states[..n])
        })
    }

    /// The platform joint at the state: free rotations from (q, q̇, q̈), prescribed ones
    /// from the motion.
    fn platform_joint(
        &self,
        q: &[f64],
        q_dot: &[f64],
        q_ddot: Option<&[f64]>,
        motion: &PlatformMotion,
    ) -> PlatformJoint {
        let (mut angle, mut rate, mut accel) = (motion.angle, motion.rate, motion.accel);
        for (k, c) in self.free_coordinate.iter().enumerate() {
            if let Some(c) = *c {
                angle[k] = q[c];
                rate[k] = q_dot[c];
                accel[k] = q_ddot.map_or(0.0, |a| a[c]);
            }
        }
        PlatformJoint::new(angle, rate, accel)
    }

    /// RNEA's forward pass (Table 5.1): every frame's transform, velocity, acceleration at
    /// q̈ (0 where `q_ddot` is `None`) and the force its own bodies need,
    /// `f = I a + v ×* (I v + h_s)`. Gravity is the base's fictitious upward acceleration
    /// `g k` (k = Cᵀ e_Z, the upward vertical in platform axes): a uniform field is
    /// indistinguishable from accelerating the base (§5.3), so the forces come out as
    /// inertial minus gravitational.
    fn forward(
        &self,
        states: &mut [FrameState],
        q: &[f64],
        q_dot: &[f64],
        q_ddot: Option<&[f64]>,
        motion: &PlatformMotion,
        loads: &Loads<'_>,
    ) -> PlatformJoint {
        let platform = self.platform_joint(q, q_dot, q_ddot, motion);
        // O' is fixed: the platform's origin has no velocity and, but for the fictitious
        // gravity, no acceleration.
        states[0].velocity = Motion {
            ang: platform.velocity,
            lin: Vector3::zeros(),
        };
        states[0].acceleration = Motion {
            ang: platform.acceleration,
            lin: platform.columns[2] * self.gravity,
        };
        states[0].force = if self.free.is_empty() {
            Force::default()
        } else {
            self.own_force(0, &states[0])
        };
        for (k, joint) in self.joints.iter().enumerate() {
            let i = k + 1;
            let (angle, rate, accel) = match joint.angle {
                Angle::Coordinate { c, .. } => (q[c], q_dot[c], q_ddot.map_or(0.0, |a| a[c])),
                Angle::Locked(l) => (loads.locked[l], 0.0, 0.0),
            };
            let (sin, cos) = angle.sin_cos();
            let transform = Transform {
                rotation: Matrix3::identity() * cos
                    + joint.axis_cross * sin
                    + joint.axis_outer * (1.0 - cos),
                offset: joint.offset,
            };
            let parent = &states[joint.parent];
            // v_i = ⁱX_λ v_λ + S q̇ and a_i = ⁱX_λ a_λ + S q̈ + v_i × S q̇ (S = [a; 0] is
            // constant in the frame's coordinates, so the joint's own c_J is zero).
            let joint_rate = joint.axis * rate;
            let mut velocity = transform.motion_to_child(&parent.velocity);
            velocity.ang += joint_rate;
            let mut acceleration = transform.motion_to_child(&parent.acceleration);
            let product = velocity.cross_axial(&joint_rate);
            acceleration.ang += product.ang + joint.axis * accel;
            acceleration.lin += product.lin;
            states[i].transform = transform;
            states[i].velocity = velocity;
            states[i].acceleration = acceleration;
            states[i].force = self.own_force(i, &states[i]);
        }
        platform
    }

    /// `f = I a + v ×* (I v + h_s)` for frame i's own bodies: Newton–Euler in the frame's
    /// moving coordinates, h_s the spins' constant momentum (module docs).
    fn own_force(&self, i: usize, state: &FrameState) -> Force {
        if !self.loaded[i] {
            return Force::default();
        }
        let inertia = &self.inertia[i];
        let mut momentum = inertia.mul(&state.velocity);
        momentum.ang += self.spin_momentum[i];
        let mut f = inertia.mul(&state.acceleration);
        f += state.velocity.cross_force(&momentum);
        f
    }

    /// RNEA's backward pass: each subtree's force added to its parent's, each joint's
    /// projected on its motion subspace, `τ_i = S_iᵀ f_i` (`aᵀ n` for a revolute joint,
    /// `D_rᵀ n` for a free rotation, n about O'), into `tau` (overwritten).
    fn backward(&self, states: &mut [FrameState], platform: &PlatformJoint, tau: &mut [f64]) {
        for i in (1..states.len()).rev() {
            let joint = &self.joints[i - 1];
            if let Angle::Coordinate { c, .. } = joint.angle {
                tau[c] = joint.axis.dot(&states[i].force.ang);
            }
            // The platform's force is only read for free rotations.
            if joint.parent != 0 || !self.free.is_empty() {
                let f = states[i].transform.force_to_parent(&states[i].force);
                states[joint.parent].force += f;
            }
        }
        for (c, r) in self.free.iter().enumerate() {
            tau[c] = platform.columns[r.index].dot(&states[0].force.ang);
        }
    }

    /// CRBA (Table 6.2) into `m` (row-major n×n, overwritten): composite inertias from the
    /// leaves up, `I_λᶜ += λX_i* I_iᶜ ⁱX_λ`; then for each joint `F = I_iᶜ S_i`,
    /// `M_ii = S_iᵀ F`, and F carried to each ancestor j for `M_ij = S_jᵀ F`, the platform's
    /// free columns last. The added inertias go on the free rotations' diagonal.
    fn composite_rigid_body(
        &self,
        states: &mut [FrameState],
        platform: &PlatformJoint,
        m: &mut [f64],
    ) {
        let n = self.len();
        // Coordinates on different branches do not couple: their entries stay 0.
        m.fill(0.0);
        for (state, inertia) in states.iter_mut().zip(&self.inertia) {
            state.composite = *inertia;
        }
        for i in (1..states.len()).rev() {
            let parent = self.joints[i - 1].parent;
            // The platform's composite inertia is only read for free rotations.
            if parent != 0 || !self.free.is_empty() {
                let moved = states[i].transform.inertia_to_parent(&states[i].composite);
                states[parent].composite.add(&moved);
            }
        }
        for i in 1..states.len() {
            let joint = &self.joints[i - 1];
            let Angle::Coordinate { c, .. } = joint.angle else {
                continue;
            };
            let mut f = states[i].composite.mul_rotation(&joint.axis);
            m[c * n + c] = joint.axis.dot(&f.ang);
            let mut j = i;
            loop {
                let parent = self.joints[j - 1].parent;
                if parent == 0 && self.free.is_empty() {
                    break;
                }
                f = states[j].transform.force_to_parent(&f);
                j = parent;
                if j == 0 {
                    for (cr, r) in self.free.iter().enumerate() {
                        let x = platform.columns[r.index].dot(&f.ang);
                        m[c * n + cr] = x;
                        m[cr * n + c] = x;
                    }
                    break;
                } else if let Angle::Coordinate { c: cj, .. } = self.joints[j - 1].angle {
                    let x = self.joints[j - 1].axis.dot(&f.ang);
                    m[c * n + cj] = x;
                    m[cj * n + c] = x;
                }
            }
        }
        // The platform's own block: `D_rᵀ Ī_0ᶜ D_r'` (S_r = [D_r; 0] has no linear part).
        for (cr, r) in self.free.iter().enumerate() {
            let f = states[0].composite.mul_rotation(&platform.columns[r.index]);
            for (cs, s) in self.free.iter().enumerate() {
                m[cr * n + cs] = platform.columns[s.index].dot(&f.ang);
            }
            m[cr * n + cr] += r.added_inertia;
        }
    }
}

/// w / |w|, or w itself when it is zero.
fn unit(w: Vector3<f64>) -> Vector3<f64> {
    let n = w.norm();
    if n > 0.0 { w / n } else { w }
}

// ---------------------------------------------------------------- const-generic wrapper

/// A [`TreeModel`] of N coordinates, implementing the engine's [`Dynamics<N>`] as the
/// generated tree models do, with the solve on the stack (nalgebra's fixed-size Cholesky).
#[derive(Clone, Debug)]
pub struct TreeDynamics<const N: usize> {
    model: TreeModel,
    names: [&'static str; N],
}

impl<const N: usize> TreeDynamics<N> {
    /// The model of a spec with N generalized coordinates.
    pub fn new(spec: &Spec) -> Result<TreeDynamics<N>, TreeModelError> {
        let model = TreeModel::new(spec)?;
        if model.len() != N {
            return Err(TreeModelError::Coordinates {
                expected: N,
                found: model.len(),
            });
        }
        let names = std::array::from_fn(|c| interned(&model.names[c]));
        Ok(TreeDynamics { model, names })
    }

    /// The runtime model.
    pub fn model(&self) -> &TreeModel {
        &self.model
    }
}

impl<const N: usize> Dynamics<N> for TreeDynamics<N> {
    fn name(&self) -> &'static str {
        "handwritten"
    }

    fn flavour_name(&self) -> &'static str {
        "handwritten"
    }

    fn coordinates(&self) -> [&'static str; N] {
        self.names
    }

    fn accelerations(
        &self,
        q: &[f64; N],
        q_dot: &[f64; N],
        motion: &PlatformMotion,
        loads: &Loads<'_>,
    ) -> [f64; N] {
        let mut m = SMatrix::<f64, N, N>::zeros();
        let mut f = SVector::<f64, N>::zeros();
        // nalgebra is column-major; M is symmetric, so its row-major fill is M itself.
        self.model
            .mass_and_force(q, q_dot, motion, loads, m.as_mut_slice(), f.as_mut_slice());
        match m.cholesky() {
            Some(l) => l.solve(&f).into(),
            None => [f64::NAN; N],
        }
    }

    fn reaction(
        &self,
        q: &[f64; N],
        q_dot: &[f64; N],
        q_ddot: &[f64; N],
        motion: &PlatformMotion,
        loads: &Loads<'_>,
    ) -> [f64; 3] {
        self.model.reaction(q, q_dot, q_ddot, motion, loads)
    }
}

/// The most coordinates [`visit`] monomorphises for.
pub const MAX_VISITED_COORDINATES: usize = 8;

/// Shows `v` the hand-written model of any valid spec with one to
/// [`MAX_VISITED_COORDINATES`] generalized coordinates, as a [`TreeDynamics<N>`] of its
/// size: the hand-written counterpart of the registry's
/// [`visit_tree`](crate::generated::visit_tree), for every structure, generated or not.
///
/// # Errors
/// The spec does not validate, or has more coordinates (then `v` is given back).
pub fn visit<V: crate::model::TreeVisitor>(
    spec: &Spec,
    v: V,
) -> Result<V::Output, (V, TreeModelError)> {
    let model = match TreeModel::new(spec) {
        Ok(m) => m,
        Err(e) => return Err((v, e)),
    };
    let (ptos, waves, locked) = model.loads_len();
    macro_rules! sized {
        ($($n:literal => $s:literal),*) => {
            match model.len() {
                $($n => {
                    let names = std::array::from_fn(|c| interned(&model.names[c]));
                    let d = TreeDynamics::<$n> { model, names };
                    Ok(v.visit::<$n, $s, _>(&d, ptos, waves, locked))
                })*
                found => Err((v, TreeModelError::Coordinates {
                    expected: MAX_VISITED_COORDINATES,
                    found,
                })),
            }
        };
    }
    sized!(1 => 2, 2 => 4, 3 => 6, 4 => 8, 5 => 10, 6 => 12, 7 => 14, 8 => 16)
}

/// A coordinate's name with the `'static` lifetime [`Dynamics::coordinates`] asks for:
/// each distinct name is leaked once, however many models are built.
fn interned(name: &str) -> &'static str {
    static NAMES: Mutex<BTreeSet<&'static str>> = Mutex::new(BTreeSet::new());
    let mut names = NAMES.lock().unwrap_or_else(PoisonError::into_inner);
    if let Some(&n) = names.get(name) {
        return n;
    }
    let n: &'static str = Box::leak(name.to_owned().into_boxed_str());
    names.insert(n);
    n
}
