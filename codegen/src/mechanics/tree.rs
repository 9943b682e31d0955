//! Any tree of revolute joints on a platform whose rotations are prescribed or free: the
//! symbols of one derivation, the frames' kinematics, the energies, and the equations of
//! motion `M(q) q̈ = F(q, q̇, t)` of the n generalized coordinates by two routes
//! (docs/equations.md §8).
//!
//! Frames: the platform P (rotation `C = Rz(ψ) Ry(θ) Rx(δ)` from P to inertial axes,
//! origin O' fixed), and one frame per joint, rotated by `R(q_j, a_j)` about the joint
//! axis a_j (parent axes) at the joint point, `offset_j` from the parent's origin (parent
//! axes). Bodies ride on frames; the hull is a body on the platform. Generalized
//! coordinates: the free platform rotations (roll, pitch, yaw order), then the unlocked
//! joints in file order; a locked joint's angle is a runtime input.
//!
//! * **Route 1**, the quasi-coordinate form generalised: for a joint coordinate, the
//!   moment balance of the subtree the joint carries about the joint point, in the
//!   joint's frame, projected on its axis,
//!   `a_j · [Ḣ_j + Ω_j × H_j + V_j × p_j] + ∂U/∂q_j = Q_j`, where `H_j`, `p_j` are the
//!   subtree's angular momentum about the joint point and its linear momentum (frame-j
//!   components, each frame's own bodies collected as ∂T/∂Ω and ∂T/∂V, the children's
//!   moved to the joint point); for a free platform rotation, the whole system's moment
//!   balance about the fixed O' projected on the rotation's partial angular velocity
//!   `e_r = ∂ω_P/∂q̇_r` (Kane's form). For one gimbal this is exactly the 1-DoF route 1.
//! * **Route 2**, the check: plain Lagrange in the generalized coordinates, with
//!   inertial-frame velocities and `Qᵀ Q̇` angular velocities.

use super::kinematics::{euler_rate, rotation_zyx};
use super::quasi::momenta_of;
use super::system::{
    BodyTerms, Coordinate, Flavour, NonFiniteSpecNumber, Numbers, Parameter, Source, axis, ident,
};
use super::vector::{self, Mat3, Vec3};
use crate::expr::{ExprId, Number, Pool, SymbolId};
use model_spec::{CoordinateKind, Frame, Rotation, Spec};

/// One frame of the tree: the platform (index 0) or a joint's frame.
#[derive(Clone, Debug)]
pub struct FrameTerms {
    /// The joint's name (`platform` for the root).
    pub name: String,
    /// The parent frame's index (`None` for the platform).
    pub parent: Option<usize>,
    /// The joint axis a, parent axes: structure, always numbers.
    pub axis: [Number; 3],
    /// The joint point from the parent's origin, parent axes.
    pub offset: Vec3,
    /// The joint angle and its rates: a generalized coordinate's symbols, or for a locked
    /// joint an input angle whose rates are zero.
    pub angle: Coordinate,
    /// The generalized coordinate this joint's angle is, if it is one.
    pub coordinate: Option<usize>,
    /// Friction c_f of the joint.
    pub friction: ExprId,
    /// The PTO damping c_PTO of the joint: a runtime input.
    pub c_pto: ExprId,
    /// The index of the joint in the spec (`None` for the platform).
    pub joint: Option<usize>,
}

/// A generalized coordinate and its symbols.
#[derive(Clone, Copy, Debug)]
pub struct GenCoordinate {
    pub symbols: Coordinate,
    pub kind: CoordinateKind,
}

/// The hull's constant-coefficient loads per platform rotation [roll, pitch, yaw].
#[derive(Clone, Debug)]
pub struct HullLoads {
    /// Hydrostatic restoring stiffness, N m/rad.
    pub stiffness: Vec3,
    /// Linear damping, N m s/rad.
    pub damping: Vec3,
    /// Added inertia, kg m².
    pub added_inertia: Vec3,
}

/// Everything a tree derivation starts from.
pub struct TreeSystem {
    pub pool: Pool,
    pub flavour: Flavour,
    pub parameters: Vec<Parameter>,
    pub gravity: ExprId,
    /// Roll δ, pitch θ, yaw ψ: inputs, or coordinates where free.
    pub platform: [Coordinate; 3],
    /// The frames, platform first, then the joints parents first.
    pub frames: Vec<FrameTerms>,
    /// Each body with the index of its frame.
    pub bodies: Vec<(usize, BodyTerms)>,
    /// The generalized coordinates q, in the order of the emitted state.
    pub coordinates: Vec<GenCoordinate>,
    /// Loads on the free platform rotations (zero without a hull).
    pub hull: HullLoads,
    /// The wave moment on each platform rotation, a runtime input (read where free).
    pub wave: Vec3,
}

/// The symbols of a coordinate named `n` with its derivative chain.
fn coordinate(pool: &mut Pool, n: &str) -> Coordinate {
    let c = pool.coordinate(&[n, &format!("{n}_dot"), &format!("{n}_ddot")]);
    Coordinate {
        angle: c[0],
        rate: c[1],
        accel: c[2],
    }
}

impl TreeSystem {
    /// The frame whose joint is coordinate `c` (a joint's coordinate: every one has its
    /// frame).
    pub fn frame_of(&self, c: usize) -> usize {
        self.frames
            .iter()
            .position(|t| t.coordinate == Some(c))
            .expect("a joint coordinate has a frame")
    }

    /// The symbols and constants of `spec` (any valid spec: a tree of joints on a
    /// platform whose rotations are prescribed or free); a NaN or infinite spec number is
    /// an error naming its field.
    pub fn new(spec: &Spec, flavour: Flavour) -> Result<TreeSystem, NonFiniteSpecNumber> {
        let mut pool = Pool::new();
        let platform = ["roll", "pitch", "yaw"].map(|n| coordinate(&mut pool, n));
        let wave = ["roll", "pitch", "yaw"].map(|n| pool.symbol(&format!("wave_{n}")));
        let mut n = Numbers {
            pool,
            flavour,
            parameters: Vec::new(),
        };
        let gravity = n.number("g", "gravity g, m/s²", spec.model.gravity, Source::Gravity)?;
        let order = spec
            .joints_parents_first()
            .expect("a valid spec's joints form a tree");
        let frames = frames(&mut n, spec, &order)?;
        let mut bodies = hull_body(&mut n, spec)?
            .map(|b| vec![(0, b)])
            .unwrap_or_default();
        let frame_of = |f: Frame| match f {
            Frame::Platform => 0,
            Frame::Joint(j) => frames
                .iter()
                .position(|t| t.joint == Some(j))
                .expect("a frame"),
        };
        for (i, (b, f)) in spec.body.iter().zip(spec.body_frames()).enumerate() {
            let frame = frame_of(f.expect("a valid spec's bodies ride on frames"));
            bodies.push((frame, body_terms(&mut n, b, i)?));
        }
        let hull = hull_loads(&mut n, spec)?;
        let coordinates = spec
            .coordinates()
            .iter()
            .map(|c| GenCoordinate {
                symbols: match c.kind {
                    CoordinateKind::Rotation(r) => platform[r.index()],
                    CoordinateKind::Joint(j) => frames[frame_of(Frame::Joint(j))].angle,
                },
                kind: c.kind,
            })
            .collect();
        Ok(TreeSystem {
            pool: n.pool,
            flavour,
            parameters: n.parameters,
            gravity,
            platform,
            frames,
            bodies,
            coordinates,
            hull,
            wave,
        })
    }

    /// The frames whose parent is `f`.
    pub fn children(&self, f: usize) -> impl Iterator<Item = usize> + '_ {
        (0..self.frames.len()).filter(move |&c| self.frames[c].parent == Some(f))
    }

    /// The runtime-input symbols in the order emitted code takes them: q, q̇, then the
    /// platform's angles, rates and accelerations (those of free rotations are q and
    /// never read from the motion), the joints' c_PTO, the wave moments, the locked
    /// joints' angles.
    pub fn inputs(&self) -> Vec<ExprId> {
        let mut v: Vec<ExprId> = self.coordinates.iter().map(|c| c.symbols.angle).collect();
        v.extend(self.coordinates.iter().map(|c| c.symbols.rate));
        let free = self.free_symbols_of_platform();
        for part in [0, 1, 2] {
            for c in &self.platform {
                let e = [c.angle, c.rate, c.accel][part];
                if !free.contains(&e) {
                    v.push(e);
                }
            }
        }
        v.extend(self.joint_coordinates().map(|f| self.frames[f].c_pto));
        v.extend(self.free_rotations().map(|r| self.wave[r.index()]));
        v.extend(self.locked_joints().map(|f| self.frames[f].angle.angle));
        v
    }

    /// The platform symbols that are generalized coordinates (angles, rates, accels).
    fn free_symbols_of_platform(&self) -> Vec<ExprId> {
        self.free_rotations()
            .flat_map(|r| {
                let c = self.platform[r.index()];
                [c.angle, c.rate, c.accel]
            })
            .collect()
    }

    /// The free platform rotations, in coordinate order.
    pub fn free_rotations(&self) -> impl Iterator<Item = Rotation> + '_ {
        self.coordinates.iter().filter_map(|c| match c.kind {
            CoordinateKind::Rotation(r) => Some(r),
            CoordinateKind::Joint(_) => None,
        })
    }

    /// The frames of unlocked joints, in coordinate order.
    pub fn joint_coordinates(&self) -> impl Iterator<Item = usize> + '_ {
        self.coordinates.iter().filter_map(|c| match c.kind {
            CoordinateKind::Joint(j) => self.frames.iter().position(|f| f.joint == Some(j)),
            CoordinateKind::Rotation(_) => None,
        })
    }

    /// The frames of locked joints, in frame order.
    pub fn locked_joints(&self) -> impl Iterator<Item = usize> + '_ {
        (1..self.frames.len()).filter(|&f| self.frames[f].coordinate.is_none())
    }

    /// Symbol values for numeric evaluation: parameters at their spec values, the rest 0.
    pub fn values(&self) -> Vec<f64> {
        let mut v = vec![0.0; self.pool.symbol_count()];
        for p in &self.parameters {
            v[p.symbol.index()] = p.value;
        }
        v
    }

    /// The symbol of an expression that is one.
    pub fn symbol(&self, e: ExprId) -> SymbolId {
        self.pool.as_symbol(e).expect("a symbol")
    }
}

/// The platform and the joints' frames, parents first.
fn frames(
    n: &mut Numbers,
    spec: &Spec,
    order: &[usize],
) -> Result<Vec<FrameTerms>, NonFiniteSpecNumber> {
    let zero = n.pool.zero();
    let root = FrameTerms {
        name: model_spec::PLATFORM_FRAME.to_owned(),
        parent: None,
        axis: [Number::ZERO; 3],
        offset: [zero; 3],
        angle: Coordinate {
            angle: zero,
            rate: zero,
            accel: zero,
        },
        coordinate: None,
        friction: zero,
        c_pto: zero,
        joint: None,
    };
    let coordinates = spec.coordinates();
    let mut out = vec![root];
    for &j in order {
        let joint = &spec.joint[j];
        let id = ident(&joint.name, j);
        let parent = match spec.joint_parents()[j].expect("a known parent") {
            Frame::Platform => 0,
            Frame::Joint(p) => out
                .iter()
                .position(|f| f.joint == Some(p))
                .expect("parents first"),
        };
        let coordinate = coordinates
            .iter()
            .position(|c| c.kind == CoordinateKind::Joint(j));
        let angle = match coordinate {
            Some(_) => coordinate_symbols(&mut n.pool, &format!("q_{id}")),
            None => {
                let a = n.pool.symbol(&format!("locked_{id}"));
                Coordinate {
                    angle: a,
                    rate: zero,
                    accel: zero,
                }
            }
        };
        let friction = n.number(
            &format!("c_f_{id}"),
            &format!("friction c_f of joint {}, N m s/rad", joint.name),
            joint.friction,
            Source::JointFriction(j),
        )?;
        let offset = n.vector(
            &format!("r_{id}"),
            &format!("joint point of {} from its parent's origin, m", joint.name),
            joint.offset,
            |k| Source::JointOffset(j, k),
        )?;
        let c_pto = n.pool.symbol(&format!("c_pto_{id}"));
        out.push(FrameTerms {
            name: joint.name.clone(),
            parent: Some(parent),
            axis: axis(&format!("joint[{j}].axis"), joint.axis)?,
            offset,
            angle,
            coordinate,
            friction,
            c_pto,
            joint: Some(j),
        });
    }
    Ok(out)
}

fn coordinate_symbols(pool: &mut Pool, name: &str) -> Coordinate {
    coordinate(pool, name)
}

/// One body's numbers.
fn body_terms(
    n: &mut Numbers,
    b: &model_spec::Body,
    i: usize,
) -> Result<BodyTerms, NonFiniteSpecNumber> {
    let id = format!("{}_{i}", ident(&b.name, i));
    n.body(b, i, &id, "its frame's origin")
}

/// The hull as a body on the platform (no spin), if the spec has one.
fn hull_body(n: &mut Numbers, spec: &Spec) -> Result<Option<BodyTerms>, NonFiniteSpecNumber> {
    let Some(h) = &spec.platform.hull else {
        return Ok(None);
    };
    let mass = n.number("m_hull", "mass of the hull, kg", h.mass, Source::HullMass)?;
    let inertia = n.vector(
        "i_hull",
        "principal inertia of the hull about its CoG, platform axes, kg m²",
        h.inertia,
        Source::HullInertia,
    )?;
    let offset = n.vector(
        "cog_hull",
        "hull CoG from O', platform axes, m",
        h.cog,
        Source::HullCog,
    )?;
    Ok(Some(BodyTerms {
        name: "hull".to_owned(),
        mass,
        inertia,
        offset,
        spin: [n.pool.zero(); 3],
    }))
}

/// The hull's loads on the free rotations (zero on the others and without a hull: only a
/// free rotation's are ever read, and they are parameters only there).
fn hull_loads(n: &mut Numbers, spec: &Spec) -> Result<HullLoads, NonFiniteSpecNumber> {
    let zero = n.pool.zero();
    let mut loads = HullLoads {
        stiffness: [zero; 3],
        damping: [zero; 3],
        added_inertia: [zero; 3],
    };
    let Some(h) = &spec.platform.hull else {
        return Ok(loads);
    };
    for &r in &spec.platform.free {
        let (k, name) = (r.index(), r.name());
        let numbers = [
            (
                &mut loads.stiffness[k],
                "k",
                "hydrostatic stiffness",
                "N m/rad",
            ),
            (&mut loads.damping[k], "b", "linear damping", "N m s/rad"),
            (&mut loads.added_inertia[k], "a", "added inertia", "kg m²"),
        ];
        let values = [h.stiffness[k], h.damping[k], h.added_inertia[k]];
        let sources = [
            Source::HullStiffness(k),
            Source::HullDamping(k),
            Source::HullAddedInertia(k),
        ];
        for (((slot, symbol, what, unit), value), source) in
            numbers.into_iter().zip(values).zip(sources)
        {
            *slot = n.number(
                &format!("{symbol}_{name}"),
                &format!("{what} in {name}, {unit}"),
                value,
                source,
            )?;
        }
    }
    Ok(loads)
}

/// The kinematics of every frame, relative to the platform and absolute.
#[derive(Clone, Debug)]
pub struct TreeKinematics {
    /// `C = Rz(ψ) Ry(θ) Rx(δ)`: platform axes to inertial axes.
    pub platform_rotation: Mat3,
    /// `ω_P = D Φ̇`, platform axes.
    pub platform_rate: Vec3,
    /// Per frame: its rotation relative to its parent, `R(q_j, a_j)` (identity for P).
    pub local_rotation: Vec<Mat3>,
    /// Per frame: frame axes to platform axes.
    pub rotation_in_platform: Vec<Mat3>,
    /// Per frame: its origin from O', platform axes.
    pub origin_in_platform: Vec<Vec3>,
    /// Per frame: its angular velocity Ω, frame axes.
    pub angular_velocity: Vec<Vec3>,
    /// Per frame: the velocity V of its origin, frame axes.
    pub velocity: Vec<Vec3>,
}

impl TreeKinematics {
    /// Walks the tree from the platform: `Ω_c = R_cᵀ Ω_f + a_c q̇_c`,
    /// `V_c = R_cᵀ (V_f + Ω_f × offset_c)`; for the platform `Ω = ω_P`, `V = 0`.
    pub fn new(sys: &mut TreeSystem) -> TreeKinematics {
        let c = platform_rotation_of(sys);
        let w = platform_rate_of(sys);
        let p = &mut sys.pool;
        let (zero, one) = (p.zero(), p.one());
        let identity = [[one, zero, zero], [zero, one, zero], [zero, zero, one]];
        let mut k = TreeKinematics {
            platform_rotation: c,
            platform_rate: w,
            local_rotation: vec![identity],
            rotation_in_platform: vec![identity],
            origin_in_platform: vec![[zero; 3]],
            angular_velocity: vec![w],
            velocity: vec![[zero; 3]],
        };
        for f in 1..sys.frames.len() {
            let frame = sys.frames[f].clone();
            let parent = frame.parent.expect("a joint has a parent");
            let p = &mut sys.pool;
            let r = vector::rodrigues(p, frame.axis, frame.angle.angle);
            let rt = vector::transpose(&r);
            let carried = vector::mat_vec(p, &rt, &k.angular_velocity[parent]);
            let a = vector::constant(p, frame.axis);
            let spin = vector::scale(p, frame.angle.rate, &a);
            let omega = vector::add(p, &carried, &spin);
            let swept = vector::cross(p, &k.angular_velocity[parent], &frame.offset);
            let moving = vector::add(p, &k.velocity[parent], &swept);
            let v = vector::mat_vec(p, &rt, &moving);
            let in_platform = vector::mat_mul(p, &k.rotation_in_platform[parent], &r);
            let shift = vector::mat_vec(p, &k.rotation_in_platform[parent], &frame.offset);
            let origin = vector::add(p, &k.origin_in_platform[parent], &shift);
            k.local_rotation.push(r);
            k.rotation_in_platform.push(in_platform);
            k.origin_in_platform.push(origin);
            k.angular_velocity.push(omega);
            k.velocity.push(v);
        }
        k
    }
}

fn platform_rotation_of(sys: &mut TreeSystem) -> Mat3 {
    let angles = sys.platform.map(|c| c.angle);
    rotation_zyx(&mut sys.pool, angles)
}

fn platform_rate_of(sys: &mut TreeSystem) -> Vec3 {
    let angles = sys.platform.map(|c| c.angle);
    let rates = sys.platform.map(|c| c.rate);
    euler_rate(&mut sys.pool, angles, rates)
}

/// `U = g Σ m_b e_Zᵀ C (o_f + R_f ρ_b) + ½ Σ_r k_r q_r²`: weights at their heights (the
/// frames' origins and rotations taken in platform axes, then C), and the hull's
/// hydrostatic restoring on the free rotations.
pub fn potential_energy(sys: &mut TreeSystem, k: &TreeKinematics) -> ExprId {
    let mut terms = Vec::new();
    for (f, b) in sys.bodies.clone() {
        let p = &mut sys.pool;
        let carried = vector::mat_vec(p, &k.rotation_in_platform[f], &b.offset);
        let local = vector::add(p, &k.origin_in_platform[f], &carried);
        let height = vector::dot(p, &k.platform_rotation[2], &local);
        terms.push(p.mul(&[sys.gravity, b.mass, height]));
    }
    let half = sys.pool.num(Number::HALF);
    for r in sys.free_rotations().collect::<Vec<_>>() {
        let q = sys.platform[r.index()].angle;
        let p = &mut sys.pool;
        let q2 = p.pow(q, 2);
        terms.push(p.mul(&[half, sys.hull.stiffness[r.index()], q2]));
    }
    sys.pool.add(&terms)
}

/// The generalized forces that are not inertial or potential, moved to the left-hand
/// side: `(c_PTO + c_f) q̇` on a joint, `b_r q̇_r − M_wave,r` on a free rotation.
fn dissipation_and_waves(sys: &mut TreeSystem, c: usize) -> ExprId {
    let coord = sys.coordinates[c];
    match coord.kind {
        CoordinateKind::Joint(_) => {
            let f = sys.frame_of(c);
            let p = &mut sys.pool;
            let cc = p.add(&[sys.frames[f].c_pto, sys.frames[f].friction]);
            p.mul(&[cc, coord.symbols.rate])
        }
        CoordinateKind::Rotation(r) => {
            let p = &mut sys.pool;
            let d = p.mul(&[sys.hull.damping[r.index()], coord.symbols.rate]);
            p.sub(d, sys.wave[r.index()])
        }
    }
}

/// The equations of motion `residual_k = 0`, linear in q̈, with `M = ∂residual/∂q̈` and
/// `F = −residual|q̈=0`.
#[derive(Clone, Debug)]
pub struct TreeEquations {
    pub residuals: Vec<ExprId>,
    /// The generalized mass matrix M(q), row-major n×n (symmetric).
    pub mass: Vec<Vec<ExprId>>,
    /// The generalized forces F(q, q̇, t).
    pub force: Vec<ExprId>,
}

impl TreeEquations {
    /// Splits residuals that are linear in the accelerations.
    pub fn from_residuals(sys: &mut TreeSystem, residuals: Vec<ExprId>) -> TreeEquations {
        let accels: Vec<SymbolId> = sys
            .coordinates
            .iter()
            .map(|c| sys.pool.as_symbol(c.symbols.accel).expect("a symbol"))
            .collect();
        let zero = sys.pool.zero();
        let at_rest: Vec<(SymbolId, ExprId)> = accels.iter().map(|&s| (s, zero)).collect();
        let mass = residuals
            .iter()
            .map(|&r| accels.iter().map(|&s| sys.pool.diff(r, s)).collect())
            .collect();
        let rest = sys.pool.substitute_all(&residuals, &at_rest);
        let force = rest.into_iter().map(|e| sys.pool.neg(e)).collect();
        TreeEquations {
            residuals,
            mass,
            force,
        }
    }
}

/// Route 1 (see the module doc). Returns the equations and the kinematics.
pub fn tree_quasi_coordinates(sys: &mut TreeSystem) -> (TreeEquations, TreeKinematics) {
    let k = TreeKinematics::new(sys);
    let subtree = subtree_momenta(sys, &k);
    let u = potential_energy(sys, &k);
    let mut residuals = Vec::with_capacity(sys.coordinates.len());
    for c in 0..sys.coordinates.len() {
        let coord = sys.coordinates[c];
        let (moment, inertia_extra) = match coord.kind {
            CoordinateKind::Joint(_) => {
                let f = sys.frame_of(c);
                let a = sys.frames[f].axis;
                (joint_moment(sys, &k, &subtree[f], f, a), None)
            }
            CoordinateKind::Rotation(r) => {
                let e = partial_rate(sys, &k, r);
                let m = platform_moment(sys, &k, &subtree[0], &e);
                (m, Some(r))
            }
        };
        let s = sys.symbol(coord.symbols.angle);
        let du = sys.pool.diff(u, s);
        let q = dissipation_and_waves(sys, c);
        let mut parts = vec![moment, du, q];
        if let Some(r) = inertia_extra {
            let a = sys.hull.added_inertia[r.index()];
            parts.push(sys.pool.mul(&[a, coord.symbols.accel]));
        }
        residuals.push(sys.pool.add(&parts));
    }
    (TreeEquations::from_residuals(sys, residuals), k)
}

/// A subtree's momenta about its frame's origin, in its frame's axes.
#[derive(Clone, Debug)]
pub struct SubtreeMomenta {
    /// Angular momentum about the frame's origin.
    pub angular: Vec3,
    /// Linear momentum.
    pub linear: Vec3,
}

/// Every frame's subtree momenta, from the leaves up: its own bodies' `∂T/∂Ω`, `∂T/∂V`
/// (collected as in the 1-DoF route), plus each child's, rotated into the frame and
/// moved to its origin: `H_f += R_c H_c + offset_c × R_c p_c`, `p_f += R_c p_c`.
pub fn subtree_momenta(sys: &mut TreeSystem, k: &TreeKinematics) -> Vec<SubtreeMomenta> {
    let n = sys.frames.len();
    let mut out: Vec<Option<SubtreeMomenta>> = vec![None; n];
    for f in (0..n).rev() {
        let own: Vec<BodyTerms> = sys
            .bodies
            .iter()
            .filter(|(g, _)| *g == f)
            .map(|(_, b)| b.clone())
            .collect();
        let m = momenta_of(&mut sys.pool, &own, &k.angular_velocity[f], &k.velocity[f]);
        let (mut h, mut p) = (m.angular, m.linear);
        for c in sys.children(f).collect::<Vec<_>>() {
            let child = out[c]
                .clone()
                .expect("children come later in the frame order");
            let pool = &mut sys.pool;
            let r = &k.local_rotation[c];
            let hc = vector::mat_vec(pool, r, &child.angular);
            let pc = vector::mat_vec(pool, r, &child.linear);
            let moved = vector::cross(pool, &sys.frames[c].offset, &pc);
            let hc = vector::add(pool, &hc, &moved);
            h = vector::add(pool, &h, &hc);
            p = vector::add(pool, &p, &pc);
        }
        out[f] = Some(SubtreeMomenta {
            angular: h,
            linear: p,
        });
    }
    out.into_iter().map(|m| m.expect("every frame")).collect()
}

/// `a · [Ḣ + Ω × H + V × p]` for joint frame `f`.
fn joint_moment(
    sys: &mut TreeSystem,
    k: &TreeKinematics,
    m: &SubtreeMomenta,
    f: usize,
    a: [Number; 3],
) -> ExprId {
    let p = &mut sys.pool;
    let h_dot = m.angular.map(|h| p.time_derivative(h));
    let gyro = vector::cross(p, &k.angular_velocity[f], &m.angular);
    let transport = vector::cross(p, &k.velocity[f], &m.linear);
    let sum = vector::add(p, &h_dot, &gyro);
    let sum = vector::add(p, &sum, &transport);
    let a = vector::constant(p, a);
    vector::dot(p, &a, &sum)
}

/// `e · [Ḣ_P + ω_P × H_P]` about the fixed O'.
fn platform_moment(
    sys: &mut TreeSystem,
    k: &TreeKinematics,
    m: &SubtreeMomenta,
    e: &Vec3,
) -> ExprId {
    let p = &mut sys.pool;
    let h_dot = m.angular.map(|h| p.time_derivative(h));
    let gyro = vector::cross(p, &k.platform_rate, &m.angular);
    let sum = vector::add(p, &h_dot, &gyro);
    vector::dot(p, e, &sum)
}

/// `∂ω_P/∂q̇_r`, platform axes: rotation r's partial angular velocity.
fn partial_rate(sys: &mut TreeSystem, k: &TreeKinematics, r: Rotation) -> Vec3 {
    let s = sys.symbol(sys.platform[r.index()].rate);
    k.platform_rate.map(|w| sys.pool.diff(w, s))
}

/// The moment the carried joints' subtrees exert on the platform about O', platform
/// axes (the loads the gyros put on the hull): `−(Ḣ_A + ω_P × H_A) + Σ r_b × m_b g`,
/// H_A the angular momentum about O' of everything on the joints. It holds q̈: evaluate it
/// with the accelerations of the equations of motion.
pub fn reaction_moment(sys: &mut TreeSystem, k: &TreeKinematics, sub: &[SubtreeMomenta]) -> Vec3 {
    let zero = sys.pool.zero();
    let mut h: Vec3 = [zero; 3];
    for c in sys.children(0).collect::<Vec<_>>() {
        let p = &mut sys.pool;
        let r = &k.local_rotation[c];
        let hc = vector::mat_vec(p, r, &sub[c].angular);
        let pc = vector::mat_vec(p, r, &sub[c].linear);
        let moved = vector::cross(p, &sys.frames[c].offset, &pc);
        let hc = vector::add(p, &hc, &moved);
        h = vector::add(p, &h, &hc);
    }
    let p = &mut sys.pool;
    let h_dot = h.map(|x| p.time_derivative(x));
    let gyro = vector::cross(p, &k.platform_rate, &h);
    let rate = vector::add(p, &h_dot, &gyro);
    let mut moment = rate.map(|x| p.neg(x));
    // Gravity on the carried bodies: weight −m g e_Z, e_Z in platform axes is C's third row.
    let down = k.platform_rotation[2];
    for (f, b) in sys.bodies.clone() {
        if f == 0 {
            continue;
        }
        let p = &mut sys.pool;
        let carried = vector::mat_vec(p, &k.rotation_in_platform[f], &b.offset);
        let r = vector::add(p, &k.origin_in_platform[f], &carried);
        let mg = p.mul(&[b.mass, sys.gravity]);
        let minus_mg = p.neg(mg);
        let weight = vector::scale(p, minus_mg, &down);
        let arm = vector::cross(p, &r, &weight);
        moment = vector::add(p, &moment, &arm);
    }
    moment
}

/// Route 2, the check: `d/dt ∂L/∂q̇_k − ∂L/∂q_k = Q_k` with `L = T − U` from inertial
/// velocities (time derivatives of inertial positions) and angular velocities read off
/// `Qᵀ Q̇` for `Q = C R_f` — sharing with route 1 only the frames' rotations and origins
/// relative to the platform.
pub fn tree_plain_lagrange(sys: &mut TreeSystem) -> TreeEquations {
    let k = TreeKinematics::new(sys);
    let half = sys.pool.num(Number::HALF);
    let mut kinetic = Vec::new();
    let mut potential = Vec::new();
    for (f, b) in sys.bodies.clone() {
        let p = &mut sys.pool;
        let q = vector::mat_mul(p, &k.platform_rotation, &k.rotation_in_platform[f]);
        let q_dot = q.map(|row| row.map(|e| p.time_derivative(e)));
        let w = vector::mat_mul(p, &vector::transpose(&q), &q_dot);
        let omega = [w[2][1], w[0][2], w[1][0]];
        let carried = vector::mat_vec(p, &k.rotation_in_platform[f], &b.offset);
        let local = vector::add(p, &k.origin_in_platform[f], &carried);
        let position = vector::mat_vec(p, &k.platform_rotation, &local);
        let velocity = position.map(|x| p.time_derivative(x));
        let v2 = vector::dot(p, &velocity, &velocity);
        kinetic.push(p.mul(&[half, b.mass, v2]));
        for ((wk, sk), ik) in omega.iter().zip(b.spin).zip(b.inertia) {
            let wk = p.add(&[*wk, sk]);
            let wk2 = p.pow(wk, 2);
            kinetic.push(p.mul(&[half, ik, wk2]));
        }
        potential.push(p.mul(&[sys.gravity, b.mass, position[2]]));
    }
    for r in sys.free_rotations().collect::<Vec<_>>() {
        let c = sys.platform[r.index()];
        let p = &mut sys.pool;
        let rate2 = p.pow(c.rate, 2);
        kinetic.push(p.mul(&[half, sys.hull.added_inertia[r.index()], rate2]));
        let angle2 = p.pow(c.angle, 2);
        potential.push(p.mul(&[half, sys.hull.stiffness[r.index()], angle2]));
    }
    let p = &mut sys.pool;
    let t = p.add(&kinetic);
    let u = p.add(&potential);
    let l = p.sub(t, u);
    let mut residuals = Vec::with_capacity(sys.coordinates.len());
    for c in 0..sys.coordinates.len() {
        let coord = sys.coordinates[c];
        let (q, q_dot) = (
            sys.symbol(coord.symbols.angle),
            sys.symbol(coord.symbols.rate),
        );
        let p = &mut sys.pool;
        let dl_drate = p.diff(l, q_dot);
        let d_dt = p.time_derivative(dl_drate);
        let dl_dq = p.diff(l, q);
        let lhs = p.sub(d_dt, dl_dq);
        let rest = dissipation_and_waves(sys, c);
        residuals.push(sys.pool.add(&[lhs, rest]));
    }
    TreeEquations::from_residuals(sys, residuals)
}

/// The kinetic energy of everything (hull, bodies, added inertia) from route 1's
/// kinematics: for energy checks (the Jacobi integral).
pub fn kinetic_energy(sys: &mut TreeSystem, k: &TreeKinematics) -> ExprId {
    let mut terms = Vec::new();
    for f in 0..sys.frames.len() {
        let own: Vec<BodyTerms> = sys
            .bodies
            .iter()
            .filter(|(g, _)| *g == f)
            .map(|(_, b)| b.clone())
            .collect();
        terms.push(super::energy::kinetic_energy_of(
            &mut sys.pool,
            &own,
            &k.angular_velocity[f],
            &k.velocity[f],
        ));
    }
    let half = sys.pool.num(Number::HALF);
    for r in sys.free_rotations().collect::<Vec<_>>() {
        let c = sys.platform[r.index()];
        let p = &mut sys.pool;
        let rate2 = p.pow(c.rate, 2);
        terms.push(p.mul(&[half, sys.hull.added_inertia[r.index()], rate2]));
    }
    sys.pool.add(&terms)
}
