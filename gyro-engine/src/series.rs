//! Truncated Taylor series along a solution: the arithmetic the generated series code
//! (`generated/<spec>/taylor.rs`, emitted by codegen/src/emit/series.rs) calls, and the
//! driver that turns it into the series of a one-coordinate state `[ε, ε̇]`.
//!
//! A series is its normalised coefficients `x_k = x⁽ᵏ⁾(t₀)/k!`, `k = 0 … MAX_ORDER`, so
//! `x(t₀ + τ) = Σ x_k τ^k`. Each helper computes order k of its result from the orders
//! 0…k of its operands and 0…k−1 of the result (the standard recurrences, e.g. Jorba &
//! Zou 2005, §2): the generated program calls them for k = 0, 1, 2, … in turn, and the
//! driver ([`one_coordinate`]) closes the loop through `ε_{k+1} = ε̇_k/(k+1)`,
//! `ε̇_{k+1} = ε̈_k/(k+1)`.

use crate::excitation::Excitation;
use crate::integrate::NoSeries;
use crate::model::EquationOfMotion;
use crate::model::PlatformMotion;
use crate::pto::series::{LawSeries, TorqueSeries};
use crate::pto::{Pto, PtoLaw};

/// The highest order a series holds.
pub const MAX_ORDER: usize = 32;

/// The coefficients `x_0 … x_MAX_ORDER` of one series of lane type `L` (one number, or
/// one per case of a batch: [`Lanes`]).
pub type Series<L> = [L; MAX_ORDER + 1];

/// The coefficients `x_0 … x_MAX_ORDER` of one series.
pub type Coefficients = Series<f64>;

/// How many cases a batch integrates in lockstep ([`Lanes`]).
pub const LANES: usize = 4;

/// The number type of the series arithmetic: `f64` for one case, [`Lanes`] for a batch of
/// [`LANES`] cases in lockstep, element by element. Each lane does exactly the
/// operations one case does, in the same order, so a batch's lanes equal the cases run
/// one at a time to the last bit.
pub trait Lane:
    Copy
    + std::ops::Add<Output = Self>
    + std::ops::Sub<Output = Self>
    + std::ops::Mul<Output = Self>
    + std::ops::Mul<f64, Output = Self>
    + std::ops::Div<Output = Self>
    + std::ops::Neg<Output = Self>
    + std::ops::AddAssign
{
    /// `v` in every lane.
    fn splat(v: f64) -> Self;
    /// `(sin x, cos x)` lane by lane.
    fn sin_cos(self) -> (Self, Self);
}

impl Lane for f64 {
    #[inline(always)]
    fn splat(v: f64) -> f64 {
        v
    }
    #[inline(always)]
    fn sin_cos(self) -> (f64, f64) {
        f64::sin_cos(self)
    }
}

/// [`LANES`] numbers operated on element by element: arrays the compiler vectorises (SSE2
/// on any x86-64, AVX with `-C target-cpu`), written by hand because the operators of a
/// SIMD crate would be the same loops.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C, align(32))]
pub struct Lanes(pub [f64; LANES]);

macro_rules! lanewise {
    ($trait:ident, $method:ident, $op:tt) => {
        impl std::ops::$trait for Lanes {
            type Output = Lanes;
            #[inline(always)]
            fn $method(self, o: Lanes) -> Lanes {
                Lanes(std::array::from_fn(|i| self.0[i] $op o.0[i]))
            }
        }
    };
}
lanewise!(Add, add, +);
lanewise!(Sub, sub, -);
lanewise!(Mul, mul, *);
lanewise!(Div, div, /);

impl std::ops::Mul<f64> for Lanes {
    type Output = Lanes;
    #[inline(always)]
    fn mul(self, v: f64) -> Lanes {
        Lanes(self.0.map(|x| x * v))
    }
}

impl std::ops::Neg for Lanes {
    type Output = Lanes;
    #[inline(always)]
    fn neg(self) -> Lanes {
        Lanes(self.0.map(|x| -x))
    }
}

impl std::ops::AddAssign for Lanes {
    #[inline(always)]
    fn add_assign(&mut self, o: Lanes) {
        *self = *self + o;
    }
}

impl Lane for Lanes {
    #[inline(always)]
    fn splat(v: f64) -> Lanes {
        Lanes([v; LANES])
    }
    #[inline(always)]
    fn sin_cos(self) -> (Lanes, Lanes) {
        let sc = self.0.map(f64::sin_cos);
        (Lanes(sc.map(|p| p.0)), Lanes(sc.map(|p| p.1)))
    }
}

/// How many input slots lead every generated program: ε, ε̇, the platform angles δ θ ψ,
/// their rates, their accelerations, c_PTO (the order of codegen's `Inputs::all`).
pub const INPUTS: usize = 12;
/// The slot of ε.
pub const EPS: usize = 0;
/// The slot of ε̇.
pub const EPS_DOT: usize = 1;
/// The first of the three angle slots (roll, pitch, yaw).
pub const ANGLE: usize = 2;
/// The first of the three rate slots.
pub const RATE: usize = 5;
/// The first of the three acceleration slots.
pub const ACCEL: usize = 8;
/// The slot of c_PTO.
pub const C_PTO: usize = 11;

/// A generated model's series program: how many slots it needs and the function that
/// computes order k of all of them (`generated/<spec>/taylor.rs`'s `SERIES`).
#[derive(Clone, Copy, Debug)]
pub struct SeriesModel {
    /// Slots, the [`INPUTS`] first.
    pub slots: usize,
    /// Order k of every temporary, returning ε̈_k; inputs at orders 0…k, the rest at
    /// 0…k−1 must be in place.
    pub eps_ddot_order: fn(&mut [Coefficients], usize) -> f64,
    /// The same for a batch of [`LANES`] cases in lockstep.
    pub eps_ddot_order_lanes: fn(&mut [Series<Lanes>], usize) -> Lanes,
    /// Slots of the pitch-only program.
    pub pitch_slots: usize,
    /// The same with roll and yaw identically zero ([`PITCH_ONLY_ZEROS`] not read): the
    /// zeros folded at generation time, what they multiply dropped.
    pub eps_ddot_order_pitch: fn(&mut [Coefficients], usize) -> f64,
    /// The pitch-only program for a batch.
    pub eps_ddot_order_pitch_lanes: fn(&mut [Series<Lanes>], usize) -> Lanes,
    /// `1/M`, the inverse of the generalized mass about the gimbal axis (constant for a
    /// one-coordinate structure): a PTO torque τ beyond the damper's adds `τ/M` to ε̈.
    pub inverse_mass: f64,
}

/// The input slots the pitch-only program does not read: roll and yaw, their rates and
/// accelerations (codegen's `series::PITCH_ONLY_ZEROS`).
pub const PITCH_ONLY_ZEROS: [usize; 6] = [ANGLE, ANGLE + 2, RATE, RATE + 2, ACCEL, ACCEL + 2];

/// The series of the platform motion Φ, Φ̇, Φ̈ at one time point, per axis.
#[derive(Clone, Debug)]
pub struct MotionSeries {
    /// Φ_k per axis (roll, pitch, yaw).
    pub angle: [Coefficients; 3],
    /// Φ̇_k per axis.
    pub rate: [Coefficients; 3],
    /// Φ̈_k per axis.
    pub accel: [Coefficients; 3],
}

impl Default for MotionSeries {
    fn default() -> Self {
        let z = [[0.0; MAX_ORDER + 1]; 3];
        MotionSeries {
            angle: z,
            rate: z,
            accel: z,
        }
    }
}

impl MotionSeries {
    /// The motion at τ = 0 (the series' order 0).
    pub fn at_start(&self) -> PlatformMotion {
        PlatformMotion {
            angle: self.angle.map(|a| a[0]),
            rate: self.rate.map(|a| a[0]),
            accel: self.accel.map(|a| a[0]),
        }
    }

    /// Fills axis `axis` from the series of its angle to order `order + 2`: the rate's
    /// and acceleration's coefficients are the angle's differentiated,
    /// `Φ̇_k = (k+1) Φ_{k+1}`, `Φ̈_k = (k+1)(k+2) Φ_{k+2}`.
    pub fn set_axis(&mut self, axis: usize, angle: &[f64], order: usize) {
        for k in 0..=order {
            let kf = k as f64;
            self.angle[axis][k] = angle[k];
            self.rate[axis][k] = (kf + 1.0) * angle[k + 1];
            self.accel[axis][k] = (kf + 1.0) * (kf + 2.0) * angle[k + 2];
        }
    }
}

/// The working memory of one series evaluation, made once per integration.
#[derive(Clone, Debug)]
pub struct Workspace {
    /// The program's slots.
    pub slots: Vec<Coefficients>,
    /// The platform motion's series.
    pub motion: MotionSeries,
    /// c_PTO's series.
    pub c_pto: Coefficients,
    /// The PTO law's torque beyond the damper's, built along the step.
    pub torque: TorqueSeries,
}

impl Default for Workspace {
    fn default() -> Self {
        Self::new()
    }
}

impl Workspace {
    /// An empty workspace; [`one_coordinate`] sizes it for its model.
    pub fn new() -> Self {
        Workspace {
            slots: Vec::new(),
            motion: MotionSeries::default(),
            c_pto: [0.0; MAX_ORDER + 1],
            torque: TorqueSeries::new(LawSeries::Damper),
        }
    }
}

/// The series `out[k] = [ε_k, ε̇_k]`, k = 0…`order`, of the solution of
/// `ε̈ = model(ε, ε̇, Φ, c_PTO)` through `y = [ε, ε̇]`, with the inputs' series already in
/// `ws.motion` and `ws.c_pto` (to order `order` at least). `order ≤ MAX_ORDER`.
pub fn one_coordinate(
    model: &SeriesModel,
    y: &[f64; 2],
    order: usize,
    ws: &mut Workspace,
    out: &mut [[f64; 2]],
) {
    assert!(order <= MAX_ORDER && out.len() > order);
    let slots = model.slots.max(model.pitch_slots);
    if ws.slots.len() < slots {
        ws.slots.resize(slots, [0.0; MAX_ORDER + 1]);
    }
    let pitch_only = is_pitch_only(&ws.motion, order);
    let program = if pitch_only {
        model.eps_ddot_order_pitch
    } else {
        model.eps_ddot_order
    };
    let c = &mut ws.slots[..];
    for &axis in moving_axes(pitch_only) {
        c[ANGLE + axis][..=order].copy_from_slice(&ws.motion.angle[axis][..=order]);
        c[RATE + axis][..=order].copy_from_slice(&ws.motion.rate[axis][..=order]);
        c[ACCEL + axis][..=order].copy_from_slice(&ws.motion.accel[axis][..=order]);
    }
    c[C_PTO][..=order].copy_from_slice(&ws.c_pto[..=order]);
    match ws.torque.law() {
        LawSeries::Held => held(y, order, out),
        law if law.adds_torque() => {
            let inverse_mass = model.inverse_mass;
            let torque = &mut ws.torque;
            close_the_loop(program, c, *y, order, out, |c: &[Coefficients], k| {
                Some(torque.order(&c[EPS], &c[EPS_DOT], &c[C_PTO], k) * inverse_mass)
            });
        }
        _ => close_the_loop(program, c, *y, order, out, |_, _| None),
    }
}

/// The series of a held precession (latched: ε̈ ≡ 0): `ε(τ) = ε + ε̇ τ`.
fn held(y: &[f64; 2], order: usize, out: &mut [[f64; 2]]) {
    out[0] = *y;
    for (k, o) in out[1..=order].iter_mut().enumerate() {
        *o = if k == 0 { [y[1], 0.0] } else { [0.0; 2] };
    }
}

/// [`one_coordinate`] for a batch of [`LANES`] cases in lockstep: lane l's state `y[l]`,
/// its inputs' series in `ws[l]`; `slots` is the batch's working memory and `out[k]` the
/// lanes' `[ε_k, ε̇_k]`. The pitch-only program when every lane's motion is pitch only, so
/// each lane computes what it would alone (to the last bit) when the lanes agree on that.
pub fn one_coordinate_lanes(
    model: &SeriesModel,
    y: &[[f64; 2]; LANES],
    order: usize,
    ws: &[Workspace; LANES],
    slots: &mut Vec<Series<Lanes>>,
    out: &mut [[Lanes; 2]],
) {
    assert!(order <= MAX_ORDER && out.len() > order);
    let n = model.slots.max(model.pitch_slots);
    if slots.len() < n {
        slots.resize(n, [Lanes::default(); MAX_ORDER + 1]);
    }
    let pitch_only = ws.iter().all(|w| is_pitch_only(&w.motion, order));
    let program = if pitch_only {
        model.eps_ddot_order_pitch_lanes
    } else {
        model.eps_ddot_order_lanes
    };
    let c = &mut slots[..];
    for &axis in moving_axes(pitch_only) {
        gather(&mut c[ANGLE + axis], order, |l| &ws[l].motion.angle[axis]);
        gather(&mut c[RATE + axis], order, |l| &ws[l].motion.rate[axis]);
        gather(&mut c[ACCEL + axis], order, |l| &ws[l].motion.accel[axis]);
    }
    assert!(
        ws.iter().all(|w| w.torque.law().runs_in_lanes()),
        "a batch runs the damper law only"
    );
    gather(&mut c[C_PTO], order, |l| &ws[l].c_pto);
    let y0 = [0, 1].map(|i| Lanes(std::array::from_fn(|l| y[l][i])));
    close_the_loop(program, c, y0, order, out, |_, _| None);
}

/// Orders 0…`order` of one input slot of a batch from each lane's series of it.
fn gather<'a>(dst: &mut Series<Lanes>, order: usize, lane: impl Fn(usize) -> &'a Coefficients) {
    for (k, d) in dst[..=order].iter_mut().enumerate() {
        *d = Lanes(std::array::from_fn(|l| lane(l)[k]));
    }
}

/// Whether roll and yaw are ±0 to `order` (the sign bit shifted out, the rest OR-ed: no
/// branch per element; a NaN is not zero): then the pitch-only program serves.
fn is_pitch_only(m: &MotionSeries, order: usize) -> bool {
    let still = |a: &[Coefficients; 3], axis: usize| {
        a[axis][..=order]
            .iter()
            .fold(0u64, |acc, v| acc | (v.to_bits() << 1))
            == 0
    };
    [0, 2]
        .iter()
        .all(|&axis| still(&m.angle, axis) && still(&m.rate, axis) && still(&m.accel, axis))
}

/// The platform axes whose slots a program reads: the pitch-only program reads no roll
/// or yaw slot (PITCH_ONLY_ZEROS).
fn moving_axes(pitch_only: bool) -> &'static [usize] {
    if pitch_only { &[1] } else { &[0, 1, 2] }
}

/// Orders 1…`order` of `[ε, ε̇]` from `y` by `program`, the inputs in place:
/// `ε_{k+1} = ε̇_k/(k+1)`, `ε̇_{k+1} = (ε̈_k + x_k)/(k+1)` with `x_k = extra(c, k)` where
/// it is some (a PTO torque's `τ_k/M`; ε and ε̇ are in place to order k when it is
/// asked). The damper's `|_, _| None` compiles to the loop without it.
fn close_the_loop<L: Lane>(
    program: fn(&mut [Series<L>], usize) -> L,
    c: &mut [Series<L>],
    y: [L; 2],
    order: usize,
    out: &mut [[L; 2]],
    mut extra: impl FnMut(&[Series<L>], usize) -> Option<L>,
) {
    c[EPS][0] = y[0];
    c[EPS_DOT][0] = y[1];
    out[0] = y;
    for k in 0..order {
        let f = match extra(c, k) {
            Some(x) => program(c, k) + x,
            None => program(c, k),
        };
        let next = 1.0 / (k as f64 + 1.0);
        c[EPS][k + 1] = c[EPS_DOT][k] * next;
        c[EPS_DOT][k + 1] = f * next;
        out[k + 1] = [c[EPS][k + 1], c[EPS_DOT][k + 1]];
    }
}

/// c_PTO's series at `t` to `order` into `out`, and the time up to which it holds (a
/// ramp's ends): a constant, or a linear ramp.
pub fn c_pto_series(law: &PtoLaw, t: f64, order: usize, out: &mut Coefficients) -> f64 {
    out[..=order].fill(0.0);
    out[0] = law.c_pto(t);
    match *law {
        PtoLaw::Constant(_) => f64::INFINITY,
        PtoLaw::Ramp { c0, c1, duration } => {
            if t < 0.0 {
                0.0
            } else if t < duration {
                if order >= 1 {
                    out[1] = (c1 - c0) / duration;
                }
                duration
            } else {
                f64::INFINITY
            }
        }
    }
}

/// The series of a one-coordinate run's state (`simulate::Rhs`): the model's program
/// with the excitation's and the PTO's series; [`NoSeries`] names the part without.
#[allow(clippy::too_many_arguments)]
pub fn rhs_series<M: EquationOfMotion + ?Sized, E: Excitation + ?Sized>(
    model: &M,
    excitation: &E,
    pto: &Pto,
    t: f64,
    y: &[f64; 2],
    order: usize,
    ws: &mut Workspace,
    out: &mut [[f64; 2]],
) -> Result<f64, NoSeries> {
    let (program, horizon) = input_series(model, excitation, pto, t, order, ws)?;
    let on_the_limit = ws.torque.choose_side(y, ws.c_pto[0]);
    one_coordinate(&program, y, order, ws, out);
    if on_the_limit && ws.torque.heads_beyond(&out[..=order], &ws.c_pto) {
        one_coordinate(&program, y, order, ws, out);
    }
    Ok(horizon)
}

/// The model's series program, and the series at `t` of its inputs (the platform motion,
/// c_PTO) in `ws` with the time up to which they hold; [`NoSeries`] names the part
/// without.
pub fn input_series<M: EquationOfMotion + ?Sized, E: Excitation + ?Sized>(
    model: &M,
    excitation: &E,
    pto: &Pto,
    t: f64,
    order: usize,
    ws: &mut Workspace,
) -> Result<(SeriesModel, f64), NoSeries> {
    let program = model.series().ok_or(NoSeries(
        "the model has no Taylor series (only the generated full model of a one-coordinate \
         structure with the spec's own numbers has)",
    ))?;
    let law = LawSeries::of(pto);
    let h_motion = excitation
        .series(t, order, &mut ws.motion)
        .ok_or(NoSeries("the excitation has no Taylor series"))?;
    let h_pto = c_pto_series(&pto.damping, t, order, &mut ws.c_pto);
    if law == LawSeries::Disengaged {
        ws.c_pto[..=order].fill(0.0);
    }
    ws.torque.set_law(law);
    Ok((program, h_motion.min(h_pto)))
}

/// `v` at order 0, 0 above: a constant term of a series.
#[inline(always)]
pub fn at_order_0<L: Lane>(k: usize, v: f64) -> L {
    L::splat(if k == 0 { v } else { 0.0 })
}

/// `Σ_i a_i b_{n−1−i}` over two slices of one length n (the reversed dot product every
/// recurrence below is made of), in four interleaved partial sums: the serial chain of
/// one sum was the series programs' bottleneck (each addition waiting for the last; 55 %
/// of a Taylor run's time), and the slices have no bounds checks left inside.
#[inline(always)]
pub fn dot_reversed<L: Lane>(a: &[L], b: &[L]) -> L {
    debug_assert_eq!(a.len(), b.len());
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    // Four named sums (no array indexed at run time, so they stay in registers).
    let zero = L::splat(0.0);
    let (mut s0, mut s1, mut s2, mut s3) = (zero, zero, zero, zero);
    let mut ca = a.chunks_exact(4);
    let mut cb = b.rchunks_exact(4);
    for (x, y) in (&mut ca).zip(&mut cb) {
        s0 += x[0] * y[3];
        s1 += x[1] * y[2];
        s2 += x[2] * y[1];
        s3 += x[3] * y[0];
    }
    let mut tail = zero;
    for (x, y) in ca.remainder().iter().zip(cb.remainder().iter().rev()) {
        tail += *x * *y;
    }
    ((s0 + s1) + (s2 + s3)) + tail
}

/// Order k of `a·b`: `Σ_{j=0..k} a_j b_{k−j}`.
#[inline(always)]
pub fn cauchy<L: Lane>(a: &Series<L>, b: &Series<L>, k: usize) -> L {
    dot_reversed(&a[..=k], &b[..=k])
}

/// Order k of `a²`, by the symmetric half of the Cauchy sum.
#[inline(always)]
pub fn square<L: Lane>(a: &Series<L>, k: usize) -> L {
    let h = k.div_ceil(2);
    let mut s = dot_reversed(&a[..h], &a[k + 1 - h..=k]) * 2.0;
    if k.is_multiple_of(2) {
        s += a[k / 2] * a[k / 2];
    }
    s
}

/// Order k of `q = n/d` given `q_0…q_{k−1}`: `(n_k − Σ_{j<k} q_j d_{k−j}) / d_0`.
#[inline(always)]
pub fn quotient<L: Lane>(n: &Series<L>, d: &Series<L>, q: &Series<L>, k: usize) -> L {
    (n[k] - dot_reversed(&q[..k], &d[1..=k])) / d[0]
}

/// Order k of `q = 1/d` given `q_0…q_{k−1}`.
#[inline(always)]
pub fn reciprocal<L: Lane>(d: &Series<L>, q: &Series<L>, k: usize) -> L {
    if k == 0 {
        return L::splat(1.0) / d[0];
    }
    -dot_reversed(&q[..k], &d[1..=k]) / d[0]
}

/// Order k of the pair `(sin a, cos a)` in slots `s` and `c`, from slot `a`:
/// `s_k = (1/k) Σ_{j=1..k} j a_j c_{k−j}`, `c_k = −(1/k) Σ_{j=1..k} j a_j s_{k−j}`.
#[inline(always)]
pub fn sin_cos<L: Lane>(slots: &mut [Series<L>], a: usize, s: usize, c: usize, k: usize) {
    if k == 0 {
        let (sn, cs) = slots[a][0].sin_cos();
        slots[s][0] = sn;
        slots[c][0] = cs;
        return;
    }
    let (sn, cs) = sin_cos_order(&slots[a], &slots[s], &slots[c], k);
    slots[s][k] = sn;
    slots[c][k] = cs;
}

/// Order k ≥ 1 of `(sin a, cos a)` from the orders below: both weighted sums in one
/// pass, four partial sums each (as [`dot_reversed`]).
#[inline(always)]
pub fn sin_cos_order<L: Lane>(a: &[L], s: &[L], c: &[L], k: usize) -> (L, L) {
    // a[i] is a_{i+1} (weight i + 1), paired with s[k−1−i] and c[k−1−i].
    let (a, s, c) = (&a[1..=k], &s[..k], &c[..k]);
    let zero = L::splat(0.0);
    let (mut s0, mut s1, mut s2, mut s3) = (zero, zero, zero, zero);
    let (mut c0, mut c1, mut c2, mut c3) = (zero, zero, zero, zero);
    let mut ca = a.chunks_exact(4);
    let mut cs = s.rchunks_exact(4);
    let mut cc = c.rchunks_exact(4);
    let mut w = 1.0;
    for ((x, ys), yc) in (&mut ca).zip(&mut cs).zip(&mut cc) {
        let (j0, j1, j2, j3) = (
            x[0] * w,
            x[1] * (w + 1.0),
            x[2] * (w + 2.0),
            x[3] * (w + 3.0),
        );
        s0 += j0 * yc[3];
        s1 += j1 * yc[2];
        s2 += j2 * yc[1];
        s3 += j3 * yc[0];
        c0 += j0 * ys[3];
        c1 += j1 * ys[2];
        c2 += j2 * ys[1];
        c3 += j3 * ys[0];
        w += 4.0;
    }
    let (mut st, mut ct) = (zero, zero);
    let rest = ca.remainder().iter();
    for ((x, ys), yc) in rest
        .zip(cs.remainder().iter().rev())
        .zip(cc.remainder().iter().rev())
    {
        let j = *x * w;
        st += j * *yc;
        ct += j * *ys;
        w += 1.0;
    }
    let ss = ((s0 + s1) + (s2 + s3)) + st;
    let cc = ((c0 + c1) + (c2 + c3)) + ct;
    let inv = 1.0 / k as f64;
    (ss * inv, -cc * inv)
}

/// The series of `cos φ` (and `sin φ`) to order `order` from the series of φ, whose
/// coefficients above `degree` vanish (2 for a quadratic phase: the recurrence's sums
/// then have at most two terms): both arrays get orders 0…`order`.
pub fn cos_sin_of(phase: &[f64], degree: usize, order: usize, cos: &mut [f64], sin: &mut [f64]) {
    let (s0, c0) = phase[0].sin_cos();
    sin[0] = s0;
    cos[0] = c0;
    if degree <= 2 {
        // A harmonic's or a frequency sweep's phase: two terms at most, unrolled.
        let (p1, p2) = (phase[1], if degree == 2 { 2.0 * phase[2] } else { 0.0 });
        let (cos, sin) = (&mut cos[..=order], &mut sin[..=order]);
        let (mut c1, mut s1, mut c2, mut s2) = (c0, s0, 0.0, 0.0);
        for k in 1..=order {
            let inv = 1.0 / k as f64;
            let sk = (p1 * c1 + p2 * c2) * inv;
            let ck = -(p1 * s1 + p2 * s2) * inv;
            sin[k] = sk;
            cos[k] = ck;
            (c2, s2, c1, s1) = (c1, s1, ck, sk);
        }
        return;
    }
    for k in 1..=order {
        let (mut ss, mut cc) = (0.0, 0.0);
        for j in 1..=k.min(degree) {
            let ja = j as f64 * phase[j];
            ss += ja * cos[k - j];
            cc += ja * sin[k - j];
        }
        let inv = 1.0 / k as f64;
        sin[k] = ss * inv;
        cos[k] = -cc * inv;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn series(f: impl Fn(usize) -> f64) -> Coefficients {
        std::array::from_fn(f)
    }

    /// The recurrences against series known in closed form, to order 20.
    #[test]
    fn recurrences_match_closed_forms() {
        let fact = |k: usize| (1..=k).map(|i| i as f64).product::<f64>();
        // a = 1 + τ (so 1/a = Σ (−τ)^k, a² = 1 + 2τ + τ²), x = 0.3 + 2τ.
        let a = series(|k| if k <= 1 { 1.0 } else { 0.0 });
        let x = series(|k| match k {
            0 => 0.3,
            1 => 2.0,
            _ => 0.0,
        });
        let mut q = [0.0; MAX_ORDER + 1];
        let one = series(|k| at_order_0(k, 1.0));
        let mut r = [0.0; MAX_ORDER + 1];
        for k in 0..=20 {
            q[k] = quotient(&one, &a, &q, k);
            r[k] = reciprocal(&a, &r, k);
            let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
            assert!((q[k] - sign).abs() < 1e-14, "1/(1+τ) order {k}: {}", q[k]);
            assert_eq!(q[k], r[k]);
            let sq = [1.0, 2.0, 1.0].get(k).copied().unwrap_or(0.0);
            assert_eq!(square(&a, k), sq);
            assert_eq!(cauchy(&a, &a, k), sq);
        }
        // sin(0.3 + 2τ): coefficients 2^k sin(0.3 + kπ/2)/k!.
        let mut slots = vec![x, [0.0; MAX_ORDER + 1], [0.0; MAX_ORDER + 1]];
        for k in 0..=20 {
            sin_cos(&mut slots, 0, 1, 2, k);
            let phase = 0.3 + k as f64 * std::f64::consts::FRAC_PI_2;
            let scale = 2f64.powi(k as i32) / fact(k);
            assert!((slots[1][k] - scale * phase.sin()).abs() < 1e-13 * scale.max(1e-3));
            assert!((slots[2][k] - scale * phase.cos()).abs() < 1e-13 * scale.max(1e-3));
        }
    }
    /// The four-sum reversed dot product equals the plain sum (to rounding) at every
    /// length a recurrence uses, remainders of 0 to 3 included.
    #[test]
    fn dot_reversed_is_the_reversed_sum() {
        let a: Vec<f64> = (0..=MAX_ORDER).map(|i| 1.0 + 0.37 * i as f64).collect();
        let b: Vec<f64> = (0..=MAX_ORDER).map(|i| (0.5 * i as f64).cos()).collect();
        for n in 0..=MAX_ORDER + 1 {
            let plain: f64 = (0..n).map(|i| a[i] * b[n - 1 - i]).sum();
            let size: f64 = (0..n).map(|i| (a[i] * b[n - 1 - i]).abs()).sum();
            let got = dot_reversed(&a[..n], &b[..n]);
            assert!(
                (got - plain).abs() <= 4.0 * f64::EPSILON * size,
                "n = {n}: {got} vs {plain}"
            );
        }
    }

    /// Random inputs as quadratics in τ: slot i is `p[i][0] + p[i][1] τ + p[i][2] τ²`.
    fn random_inputs(rng: &mut crate::integrate::test_problems::Lcg) -> [[f64; 3]; INPUTS] {
        std::array::from_fn(|i| {
            let scale = if i == C_PTO { 4000.0 } else { 1.0 };
            std::array::from_fn(|_| scale * (2.0 * rng.next() - 1.0))
        })
    }

    fn inputs_at(p: &[[f64; 3]; INPUTS], tau: f64) -> [f64; INPUTS] {
        p.map(|c| c[0] + tau * (c[1] + tau * c[2]))
    }

    type Direct = fn(f64, f64, &PlatformMotion, f64) -> f64;

    fn direct(f: Direct, x: &[f64; INPUTS]) -> f64 {
        let m = PlatformMotion {
            angle: [x[ANGLE], x[ANGLE + 1], x[ANGLE + 2]],
            rate: [x[RATE], x[RATE + 1], x[RATE + 2]],
            accel: [x[ACCEL], x[ACCEL + 1], x[ACCEL + 2]],
        };
        f(x[EPS], x[EPS_DOT], &m, x[C_PTO])
    }

    /// The series of ε̈ by `program` along given input series, to `order`.
    fn generated_series(
        program: fn(&mut [Coefficients], usize) -> f64,
        slots: usize,
        p: &[[f64; 3]; INPUTS],
        order: usize,
    ) -> Vec<f64> {
        let mut c = vec![[0.0; MAX_ORDER + 1]; slots];
        for (i, q) in p.iter().enumerate() {
            c[i][..3].copy_from_slice(q);
        }
        (0..=order).map(|k| program(&mut c, k)).collect()
    }

    /// The generated series code of every one-coordinate structure (both programs: any
    /// motion, and pitch only with roll and yaw zero) against the generated ε̈ itself,
    /// at random points with the inputs moving as random quadratics:
    /// orders 1–3 equal central differences of ε̈(τ) (errors O(h²)), and the series to
    /// order 16 sums to ε̈(τ) at τ = 0.1 and 0.2 to 1e-12 of the largest coefficient,
    /// which no wrong coefficient of order ≤ 16 would (a relative error δ of order k
    /// shows as δ·0.2^k ≥ 6.6e-12·δ).
    #[test]
    fn generated_series_equal_differentiation() {
        use crate::generated::{horizontal_flywheel as hf, vertical_flywheel as vf};
        let models: [(&str, SeriesModel, Direct); 2] = [
            (
                "horizontal_flywheel",
                hf::taylor::SERIES,
                hf::full::eps_ddot,
            ),
            ("vertical_flywheel", vf::taylor::SERIES, vf::full::eps_ddot),
        ];
        let mut rng = crate::integrate::test_problems::Lcg(7);
        for (name, model, f) in models {
            for point in 0..40 {
                let pitch_only = point % 2 == 1;
                let mut p = random_inputs(&mut rng);
                let s = if pitch_only {
                    for i in PITCH_ONLY_ZEROS {
                        p[i] = [0.0; 3];
                    }
                    generated_series(model.eps_ddot_order_pitch, model.pitch_slots, &p, 16)
                } else {
                    generated_series(model.eps_ddot_order, model.slots, &p, 16)
                };
                let at = |tau: f64| direct(f, &inputs_at(&p, tau));
                let scale = s.iter().fold(1.0f64, |m, v| m.max(v.abs()));
                assert_eq!(s[0], at(0.0), "{name} point {point}: order 0");
                // Central differences of f(τ): f′, f″/2, f‴/6.
                let h = 1e-3;
                let d1 = (at(h) - at(-h)) / (2.0 * h);
                let d2 = (at(h) - 2.0 * at(0.0) + at(-h)) / (h * h) / 2.0;
                let h3 = 1e-2;
                let d3 = (at(2.0 * h3) - 2.0 * at(h3) + 2.0 * at(-h3) - at(-2.0 * h3))
                    / (2.0 * h3.powi(3))
                    / 6.0;
                for (k, fd, tol) in [(1, d1, 1e-5), (2, d2, 1e-4), (3, d3, 1e-3)] {
                    assert!(
                        (s[k] - fd).abs() <= tol * scale,
                        "{name} point {point} order {k}: series {} vs differences {fd}",
                        s[k]
                    );
                }
                for tau in [0.1f64, 0.2] {
                    let sum = s.iter().rev().fold(0.0, |acc, c| acc * tau + c);
                    let exact = at(tau);
                    assert!(
                        (sum - exact).abs() <= 1e-12 * scale,
                        "{name} point {point} τ={tau}: series sums to {sum}, ε̈ is {exact}"
                    );
                }
            }
        }
    }
}
