//! The physical rules a well-formed spec must also satisfy (see `Spec::validate`).

use std::collections::HashMap;

use crate::error::{QUOTE_CHARS, SpecError, SpecErrorKind, excerpt};
use crate::location::Spans;
use crate::read::Pending;
use crate::spec::{Body, Hull, HullHydro, Joint, PtoControl, Spec};
use crate::tree::{Frame, PLATFORM_FRAME};

/// How far from 1 an axis length, or from exact axisymmetry an inertia, may be: loose
/// enough for decimal literals such as `0.7071067811865476`, tight enough that the
/// generated equations can treat the property as exact.
pub(crate) const TOLERANCE: f64 = 1e-9;

/// The largest magnitude a quantity may have, with what it is and its unit, for
/// [`SpecErrorKind::TooLarge`].
///
/// The bounds are far beyond any harvester (the default spec's largest numbers are a 7439 kg
/// flywheel, 5320 kg m², 100 rad/s and 2000 N m s/rad), so no real design meets them; what
/// they exclude are typos and placeholders such as `1e300` or `9223372036854775807`. They
/// also keep the generated equations finite: their constants are sums of products of a
/// few of these numbers (m·|r|², m·g·|r|, I·ω, …), and the product of any four bounds is
/// at most 1e48, far below the largest float (1.8e308), whereas `r0 = [1e200, 0, 0]` or
/// `spin.rate = 1e300` would overflow to infinity and put `f64::INFINITY` into generated
/// code.
struct Bound {
    /// What is bounded, as the error names it (`a mass`).
    quantity: &'static str,
    /// The largest magnitude, in `unit`.
    limit: f64,
    /// The unit (`kg`).
    unit: &'static str,
}

impl Bound {
    const fn new(quantity: &'static str, limit: f64, unit: &'static str) -> Bound {
        Bound {
            quantity,
            limit,
            unit,
        }
    }
}

/// Lengths (`joint[i].offset`, `body[i].offset`, `platform.hull.cog`), m, either sign: 10 km, some twenty times the
/// longest ship ever built; a harvester's offsets are metres.
const LENGTH: Bound = Bound::new("a length", 1e4, "m");

/// `body[i].mass` and `platform.hull.mass`, kg: a million tonnes, more than the heaviest ship ever built (about
/// 6.6e8 kg fully laden); a flywheel is tonnes.
const MASS: Bound = Bound::new("a mass", 1e9, "kg");

/// `joint.pto.mppt_shrink`: a factor of the MPPT step, at most 1 (a fixed step).
const SHRINK: Bound = Bound::new("the MPPT step's factor", 1.0, "(1 keeps the step fixed)");

/// `body[i].inertia` and `platform.hull.inertia` components, kg m²: a million tonnes at a
/// radius of gyration of 30 m; a flywheel is thousands, ISWEC's 15 m hull some 7e6.
const INERTIA: Bound = Bound::new("a principal inertia", 1e12, "kg m²");

/// `body[i].spin.rate`, rad/s, either sign: about 950,000 rpm, six times the fastest
/// ultracentrifuges (about 1.6e4 rad/s); a harvester's flywheel spins at tens to hundreds
/// of rad/s.
const SPIN_RATE: Bound = Bound::new("a spin rate", 1e5, "rad/s");

/// `joint[i].damping` (`pto.damping`), N m s/rad: some 1.7e8 times the best c_PTO of the
/// paper's Fig. 13 (about 6000 N m s/rad); also `platform.hull.damping`, some 7e5 times
/// the pitch damping of a 15 m × 8 m hull at 5 % of critical (about 1.5e6).
const DAMPING: Bound = Bound::new("a damping coefficient", 1e12, "N m s/rad");

/// `joint[i].friction` (`pto.friction`), N m s/rad (viscous, like the damping, and bounded
/// alike): half a billion times the default spec's 2000.
const FRICTION: Bound = Bound::new("a friction coefficient", 1e12, "N m s/rad");

/// `platform.hull.stiffness`, N m/rad: some 4e4 times the hydrostatic pitch stiffness of
/// ISWEC's 15 m × 8 m hull (ρ g B L³/12 ≈ 2.3e7); a 300 m ship's is about 1e12.
const STIFFNESS: Bound = Bound::new("a stiffness", 1e12, "N m/rad");

/// `platform.hull.added_inertia`, kg m²: as [`INERTIA`].
const ADDED_INERTIA: Bound = Bound::new("an added inertia", 1e12, "kg m²");

/// `platform.hull.hydro.rho`, kg/m³: a hundred times water's; BEM data is for water.
const DENSITY: Bound = Bound::new("a density", 1e5, "kg/m³");

/// `model.gravity`, m/s² (it must also be > 0): ten times Earth's 9.81, four times
/// Jupiter's cloud-top gravity; room for scaled or centrifuge experiments, no more.
const GRAVITY: Bound = Bound::new("a gravity", 100.0, "m/s²");

/// Whose name [`Validator::name`] checks.
#[derive(Clone, Copy, PartialEq)]
enum Named {
    Body,
    Joint,
}

impl Named {
    /// `body`, `joint`.
    fn what(self) -> &'static str {
        match self {
            Named::Body => "body",
            Named::Joint => "joint",
        }
    }
}

/// Where the spec came from, to point errors into it; `src` is `None` for a spec built in
/// code, whose errors then carry no position.
pub(crate) struct Source<'a> {
    pub origin: &'a str,
    pub src: Option<&'a str>,
    pub spans: &'a Spans,
}

/// The first rule violation in file order, if any.
pub(crate) fn validate(spec: &Spec, source: &Source) -> Result<(), SpecError> {
    let mut v = Validator {
        source,
        earliest: None,
    };
    v.spec(spec);
    let Some(e) = v.earliest else {
        return Ok(());
    };
    Err(match source.src {
        Some(src) => e.into_error(src, source.origin),
        None => SpecError::new(source.origin, None, &e.path, e.kind),
    })
}

/// Keeps the earliest violation in the file (the first found on a tie), and gives it a
/// line and column only at the end.
struct Validator<'a> {
    source: &'a Source<'a>,
    earliest: Option<Pending>,
}

impl Validator<'_> {
    /// Where the field at `path` (a path of the [`Spec`]) is in the file, and its path
    /// as the file names it.
    fn locate(&self, path: &str) -> (usize, String) {
        let written = self.source.spans.written(path);
        let offset = self.source.spans.get(&written).map_or(0, |s| s.start);
        (offset, written)
    }

    /// Whether an error at `path` would be reported rather than the earliest so far: to
    /// skip work (a suggestion, a cycle's description) that would be thrown away.
    fn would_report(&self, path: &str) -> bool {
        let (offset, _) = self.locate(path);
        self.earliest.as_ref().is_none_or(|e| offset < e.offset)
    }

    fn error(&mut self, path: &str, kind: SpecErrorKind) {
        let (offset, path) = self.locate(path);
        if self.earliest.as_ref().is_none_or(|e| offset < e.offset) {
            self.earliest = Some(Pending { offset, path, kind });
        }
    }

    fn spec(&mut self, spec: &Spec) {
        if self.positive("model.gravity", spec.model.gravity) {
            self.bounded("model.gravity", spec.model.gravity, &GRAVITY);
        }
        self.platform(spec);
        let frames = self.joints(spec);
        if spec.coordinates().is_empty() {
            self.error("joint", SpecErrorKind::NothingMoves);
        }
        if spec.body.is_empty() {
            self.error("body", SpecErrorKind::NoBodies);
        }
        let mut first_with_name: HashMap<&str, usize> = HashMap::new();
        for (i, body) in spec.body.iter().enumerate() {
            let path = format!("body[{i}]");
            self.name(Named::Body, &mut first_with_name, (i, &body.name), &path);
            if body.frame != PLATFORM_FRAME && !frames.contains_key(body.frame.as_str()) {
                let frame_path = format!("{path}.frame");
                if self.would_report(&frame_path) {
                    let kind = SpecErrorKind::UnknownFrame {
                        found: excerpt(&body.frame),
                        suggestion: closest_name(&body.frame, frame_names(spec)),
                    };
                    self.error(&frame_path, kind);
                }
            }
            self.body(&path, body);
        }
        // After every other problem: a misnamed frame or joint would show as an empty one.
        if self.earliest.is_none() {
            self.carried_bodies(spec);
        }
    }

    /// Every unlocked joint carries a body: M(q) is then positive definite (every body
    /// has positive mass and principal inertias). Checked only on a tree (cycles and
    /// unknown names are reported already).
    fn carried_bodies(&mut self, spec: &Spec) {
        let Some(order) = spec.joints_parents_first() else {
            return;
        };
        let parents = spec.joint_parents();
        let mut carries = vec![false; spec.joint.len()];
        for f in spec.body_frames().into_iter().flatten() {
            if let Frame::Joint(j) = f {
                carries[j] = true;
            }
        }
        // Children before parents: a joint carries what its children carry.
        for &j in order.iter().rev() {
            if let (true, Some(Frame::Joint(p))) = (carries[j], parents[j]) {
                carries[p] = true;
            }
        }
        for (j, joint) in spec.joint.iter().enumerate() {
            if !joint.locked && !carries[j] {
                let name = excerpt(&joint.name);
                self.error(
                    &format!("joint[{j}].name"),
                    SpecErrorKind::CarriesNothing { name },
                );
            }
        }
    }

    /// `free` sorted and without repeats (a file's always is: the reader sorts it and
    /// refuses repeats), and a hull exactly when something is free.
    fn platform(&mut self, spec: &Spec) {
        let free = &spec.platform.free;
        if let Some(k) = (1..free.len()).find(|&k| free[k - 1] >= free[k]) {
            let kind = if free[k - 1] == free[k] {
                SpecErrorKind::DuplicateRotation {
                    name: free[k].name(),
                    first: k - 1,
                }
            } else {
                let names: Vec<&str> = free.iter().map(|r| r.name()).collect();
                SpecErrorKind::UnsortedRotations {
                    found: format!("[{}]", names.join(", ")),
                }
            };
            self.error("platform.free", kind);
        }
        match &spec.platform.hull {
            None if !free.is_empty() => {
                let names: Vec<&str> = free.iter().map(|r| r.name()).collect();
                let free = format!("[{}]", names.join(", "));
                self.error("platform.hull", SpecErrorKind::HullRequired { free });
            }
            Some(_) if free.is_empty() => self.error("platform.hull", SpecErrorKind::HullUnused),
            Some(hull) => self.hull(hull),
            None => {}
        }
    }

    fn hull(&mut self, hull: &Hull) {
        const P: &str = "platform.hull";
        if self.positive(&format!("{P}.mass"), hull.mass) {
            self.bounded(&format!("{P}.mass"), hull.mass, &MASS);
        }
        let inertia_path = format!("{P}.inertia");
        let mut inertia_ok = true;
        for (k, &x) in hull.inertia.iter().enumerate() {
            inertia_ok &= self.non_negative(&format!("{inertia_path}[{k}]"), x, &INERTIA);
        }
        if inertia_ok {
            self.triangle(&inertia_path, &hull.inertia);
        }
        self.lengths(&format!("{P}.cog"), &hull.cog);
        for (field, v, bound) in [
            ("stiffness", &hull.stiffness, &STIFFNESS),
            ("damping", &hull.damping, &DAMPING),
            ("added_inertia", &hull.added_inertia, &ADDED_INERTIA),
        ] {
            for (k, &x) in v.iter().enumerate() {
                self.non_negative(&format!("{P}.{field}[{k}]"), x, bound);
            }
        }
        if let Some(h) = &hull.hydro {
            self.hydro(h);
        }
    }

    /// `[platform.hull.hydro]`: a file stem and positive normalisation constants (the
    /// files themselves are read by the engine, which reports their errors).
    fn hydro(&mut self, h: &HullHydro) {
        const P: &str = "platform.hull.hydro";
        if h.wamit.trim().is_empty() {
            let found = excerpt(&h.wamit);
            self.error(&format!("{P}.wamit"), SpecErrorKind::EmptyPath { found });
        }
        for (field, x, bound) in [
            ("ulen", h.ulen, &LENGTH),
            ("rho", h.rho, &DENSITY),
            ("g", h.g, &GRAVITY),
        ] {
            let path = format!("{P}.{field}");
            if self.positive(&path, x) {
                self.bounded(&path, x, bound);
            }
        }
        self.non_negative(&format!("{P}.hst_weight_mass"), h.hst_weight_mass, &MASS);
        let path = format!("{P}.hst_weight_cog_z");
        if self.finite(&path, h.hst_weight_cog_z) {
            self.bounded(&path, h.hst_weight_cog_z, &LENGTH);
        }
    }

    /// Checks the name of the body or joint number `i` (at `path.name`): not empty, not
    /// reserved, not a repeat; records it in `first` (name → first index) otherwise.
    fn name<'s>(
        &mut self,
        named: Named,
        first: &mut HashMap<&'s str, usize>,
        (i, name): (usize, &'s str),
        path: &str,
    ) {
        let name_path = format!("{path}.name");
        if name.trim().is_empty() {
            let found = excerpt(name);
            let what = named.what();
            self.error(&name_path, SpecErrorKind::EmptyName { what, found });
        } else if named == Named::Joint && name == PLATFORM_FRAME {
            self.error(&name_path, SpecErrorKind::ReservedJointName);
        } else if let Some(&first) = first.get(name) {
            let name = excerpt(name);
            let kind = match named {
                Named::Body => SpecErrorKind::DuplicateBodyName { name, first },
                Named::Joint => SpecErrorKind::DuplicateJointName { name, first },
            };
            self.error(&name_path, kind);
        } else {
            first.insert(name, i);
        }
    }

    /// Each joint's own rules, its name, and its parent; then that the parents form a
    /// tree. Returns name → index (the first joint of a name).
    fn joints<'s>(&mut self, spec: &'s Spec) -> HashMap<&'s str, usize> {
        let mut index: HashMap<&str, usize> = HashMap::with_capacity(spec.joint.len());
        for (i, joint) in spec.joint.iter().enumerate() {
            let path = format!("joint[{i}]");
            self.name(Named::Joint, &mut index, (i, &joint.name), &path);
            self.joint(&path, joint);
        }
        // Parents: PLATFORM, a joint, or unknown (usize::MAX).
        const ROOT: usize = usize::MAX - 1;
        const UNKNOWN: usize = usize::MAX;
        let parents: Vec<usize> = spec
            .joint
            .iter()
            .map(|j| match index.get(j.parent.as_str()) {
                _ if j.parent == PLATFORM_FRAME => ROOT,
                Some(&k) => k,
                None => UNKNOWN,
            })
            .collect();
        for (i, joint) in spec.joint.iter().enumerate() {
            let parent_path = format!("joint[{i}].parent");
            if parents[i] == UNKNOWN && self.would_report(&parent_path) {
                let kind = SpecErrorKind::UnknownParent {
                    found: excerpt(&joint.parent),
                    suggestion: closest_name(&joint.parent, frame_names(spec)),
                };
                self.error(&parent_path, kind);
            }
        }
        for cycle in cycles(&parents) {
            // Reported at the cycle's first joint in the file.
            let Some(&start) = cycle.iter().min() else {
                continue;
            };
            let path = format!("joint[{start}].parent");
            if !self.would_report(&path) {
                continue;
            }
            let kind = SpecErrorKind::ParentCycle {
                cycle: describe_cycle(spec, &parents, start, cycle.len()),
            };
            self.error(&path, kind);
        }
        index
    }

    fn joint(&mut self, path: &str, joint: &Joint) {
        self.unit(&format!("{path}.axis"), &joint.axis);
        self.lengths(&format!("{path}.offset"), &joint.offset);
        self.non_negative(&format!("{path}.friction"), joint.friction, &FRICTION);
        self.non_negative(&format!("{path}.damping"), joint.damping, &DAMPING);
        if let Some(c) = &joint.control {
            self.pto_control(&format!("{path}.pto"), c);
        }
    }

    /// The law's needed parameters are there, the others not; stiffness finite (any
    /// sign), the limits and the Coulomb torque and rate positive.
    fn pto_control(&mut self, path: &str, c: &PtoControl) {
        let law = c.law.name();
        let (needs, takes) = c.law.fields();
        for (field, value) in c.parameters() {
            let at = format!("{path}.{field}");
            match value {
                None if needs.contains(&field) => {
                    self.error(path, SpecErrorKind::LawParameterMissing { law, field });
                }
                None => {}
                Some(_) if !takes.contains(&field) => {
                    let kind = SpecErrorKind::LawParameterUnused { law, field, takes };
                    self.error(&at, kind);
                }
                Some(x) if field == "stiffness" => {
                    self.finite(&at, x);
                }
                Some(x) if field == "mppt_shrink" && self.positive(&at, x) => {
                    self.bounded(&at, x, &SHRINK);
                }
                // Not positive: `positive` in the guard above reported it.
                Some(_) if field == "mppt_shrink" => {}
                Some(x) => {
                    self.positive(&at, x);
                }
            }
        }
    }

    fn body(&mut self, path: &str, body: &Body) {
        let mass_path = format!("{path}.mass");
        if self.positive(&mass_path, body.mass) {
            self.bounded(&mass_path, body.mass, &MASS);
        }
        let inertia_path = format!("{path}.inertia");
        let inertia_ok = self.inertias(&inertia_path, &body.inertia);
        if inertia_ok {
            self.triangle(&inertia_path, &body.inertia);
        }
        self.lengths(&format!("{path}.offset"), &body.offset);
        let Some(spin) = &body.spin else {
            return;
        };
        let rate_path = format!("{path}.spin.rate");
        if !spin.rate.is_finite() {
            let found = spin.rate;
            self.error(&rate_path, SpecErrorKind::NotFinite { found });
        } else if spin.rate == 0.0 {
            self.error(&rate_path, SpecErrorKind::ZeroSpinRate);
        } else {
            self.bounded(&rate_path, spin.rate, &SPIN_RATE);
        }
        let axis_ok = self.unit(&format!("{path}.spin.axis"), &spin.axis);
        if axis_ok && inertia_ok && !axisymmetric(&body.inertia, &spin.axis) {
            let kind = SpecErrorKind::NotAxisymmetric {
                inertia: body.inertia,
                axis: spin.axis,
            };
            self.error(&inertia_path, kind);
        }
    }

    fn finite(&mut self, path: &str, x: f64) -> bool {
        if !x.is_finite() {
            self.error(path, SpecErrorKind::NotFinite { found: x });
        }
        x.is_finite()
    }

    fn positive(&mut self, path: &str, x: f64) -> bool {
        if !self.finite(path, x) {
            return false;
        }
        if x <= 0.0 {
            self.error(path, SpecErrorKind::NotPositive { found: x });
        }
        x > 0.0
    }

    /// For finite principal moments: a rigid body's obey I_a ≤ I_b + I_c (they are sums of
    /// second moments of mass). Thin discs sit on the bound; the slack keeps their decimal
    /// approximations from failing by a rounding error.
    fn triangle(&mut self, path: &str, inertia: &[f64; 3]) {
        let [a, b, c] = *inertia;
        let slack = TOLERANCE * (a + b + c);
        if a > b + c + slack || b > a + c + slack || c > a + b + slack {
            let kind = SpecErrorKind::TriangleInequality { found: *inertia };
            self.error(path, kind);
        }
    }

    /// Whether `x` is finite, ≥ 0 and within `bound` (each failure reported).
    fn non_negative(&mut self, path: &str, x: f64, bound: &Bound) -> bool {
        if !self.finite(path, x) {
            return false;
        }
        if x < 0.0 {
            self.error(path, SpecErrorKind::Negative { found: x });
            return false;
        }
        self.bounded(path, x, bound)
    }

    /// For a finite `x`: whether its magnitude is within `bound`.
    fn bounded(&mut self, path: &str, x: f64, bound: &Bound) -> bool {
        let ok = x.abs() <= bound.limit;
        if !ok {
            let kind = SpecErrorKind::TooLarge {
                quantity: bound.quantity,
                limit: bound.limit,
                unit: bound.unit,
                found: x,
            };
            self.error(path, kind);
        }
        ok
    }

    /// Offsets and positions: finite and within [`LENGTH`], component by component.
    fn lengths(&mut self, path: &str, v: &[f64; 3]) {
        for (k, &x) in v.iter().enumerate() {
            let path = format!("{path}[{k}]");
            if self.finite(&path, x) {
                self.bounded(&path, x, &LENGTH);
            }
        }
    }

    /// Principal inertias: positive and within [`INERTIA`], component by component.
    fn inertias(&mut self, path: &str, v: &[f64; 3]) -> bool {
        let mut ok = true;
        for (k, &x) in v.iter().enumerate() {
            let path = format!("{path}[{k}]");
            ok &= self.positive(&path, x) && self.bounded(&path, x, &INERTIA);
        }
        ok
    }

    /// Component errors point at the component (`joint[0].offset[2]`), the most precise
    /// place.
    fn finite3(&mut self, path: &str, v: &[f64; 3]) -> bool {
        let mut ok = true;
        for (k, &x) in v.iter().enumerate() {
            ok &= self.finite(&format!("{path}[{k}]"), x);
        }
        ok
    }

    fn unit(&mut self, path: &str, v: &[f64; 3]) -> bool {
        if !self.finite3(path, v) {
            return false;
        }
        let length = norm(v);
        let ok = (length - 1.0).abs() <= TOLERANCE;
        if !ok {
            let kind = SpecErrorKind::NotUnit { found: *v, length };
            self.error(path, kind);
        }
        ok
    }
}

/// The frames a joint's parent or a body's frame may name: the platform and the joints.
fn frame_names(spec: &Spec) -> impl Iterator<Item = &str> {
    std::iter::once(PLATFORM_FRAME).chain(spec.joint.iter().map(|j| j.name.as_str()))
}

/// The frame name a typo most likely meant, as `read::closest` does for keys: at most a
/// third of its letters off (at least one). Names longer than a quote (and so than any
/// name people type) are neither suggested nor compared: the comparison costs the product
/// of the lengths.
fn closest_name<'a>(name: &str, candidates: impl Iterator<Item = &'a str>) -> Option<String> {
    let short = |s: &str| s.chars().nth(QUOTE_CHARS).is_none();
    if !short(name) {
        return None;
    }
    let lower = name.to_lowercase();
    let most = |c: &str| (c.chars().count() / 3).max(1);
    candidates
        .filter(|c| short(c) && *c != name)
        .map(|c| (strsim::damerau_levenshtein(&lower, &c.to_lowercase()), c))
        .filter(|&(d, c)| d <= most(c))
        .min_by_key(|&(d, _)| d)
        .map(|(_, c)| c.to_owned())
}

/// The cycles of the parent graph (`parents[i]` is a joint index, or larger than any for
/// the platform and unknown names), each as its members; every joint is visited once.
fn cycles(parents: &[usize]) -> Vec<Vec<usize>> {
    // 0: not seen; 1: on the walk in progress; 2: done.
    let mut state = vec![0u8; parents.len()];
    let mut found = Vec::new();
    for start in 0..parents.len() {
        let mut walk = Vec::new();
        let mut at = start;
        while at < parents.len() && state[at] == 0 {
            state[at] = 1;
            walk.push(at);
            at = parents[at];
        }
        if at < parents.len()
            && state[at] == 1
            && let Some(from) = walk.iter().position(|&j| j == at)
        {
            found.push(walk[from..].to_vec());
        }
        for j in walk {
            state[j] = 2;
        }
    }
    found
}

/// `"a" → "b" → "a"` from `start` round its cycle of `len` joints, at most four names
/// before `…`.
fn describe_cycle(spec: &Spec, parents: &[usize], start: usize, len: usize) -> String {
    const SHOWN: usize = 4;
    let name = |i: usize| format!("\"{}\"", excerpt(&spec.joint[i].name));
    let mut parts = Vec::new();
    let mut at = start;
    for _ in 0..len.min(SHOWN) {
        parts.push(name(at));
        at = parents[at];
    }
    if len > SHOWN {
        parts.push(format!("… ({len} joints)"));
    }
    parts.push(name(start));
    parts.join(" → ")
}

fn norm(v: &[f64; 3]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// Whether `diag(inertia) = λt·1 + (λa − λt)·u uᵀ` for the unit axis `u`: the tensor has
/// `u` as an eigenvector and is isotropic in the plane ⟂ `u`, which is exactly what keeps
/// it constant in gimbal axes while the body spins about `u`. λa and λt follow from the
/// tensor itself (λa = uᵀ D u, trace = λa + 2 λt), so only the residual needs checking.
pub(crate) fn axisymmetric(inertia: &[f64; 3], axis: &[f64; 3]) -> bool {
    let length = norm(axis);
    if !(length.is_finite() && length > 0.0) {
        return false;
    }
    let u = axis.map(|x| x / length);
    let axial: f64 = (0..3).map(|k| inertia[k] * u[k] * u[k]).sum();
    let transverse = (inertia.iter().sum::<f64>() - axial) / 2.0;
    let scale = inertia.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    (0..3).all(|i| {
        (0..3).all(|j| {
            let d = if i == j { inertia[i] } else { 0.0 };
            let model = (axial - transverse) * u[i] * u[j] + if i == j { transverse } else { 0.0 };
            (d - model).abs() <= TOLERANCE * scale
        })
    })
}

#[cfg(test)]
mod tests {
    use super::axisymmetric;

    #[test]
    fn axisymmetry_about_coordinate_and_oblique_axes() {
        assert!(axisymmetric(&[1303.88, 1113.04, 1113.04], &[1.0, 0.0, 0.0]));
        assert!(axisymmetric(
            &[1113.04, 1113.04, 1303.88],
            &[0.0, 0.0, -1.0]
        ));
        assert!(!axisymmetric(
            &[1303.88, 1113.04, 1113.04],
            &[0.0, 0.0, 1.0]
        ));
        assert!(!axisymmetric(
            &[1303.88, 1113.04, 1113.05],
            &[1.0, 0.0, 0.0]
        ));
        // Off a coordinate axis, only an isotropic tensor is axisymmetric in these axes.
        let s = std::f64::consts::FRAC_1_SQRT_2;
        assert!(!axisymmetric(&[2.0, 2.0, 1.0], &[s, s, 0.0]));
        assert!(axisymmetric(&[3.0, 3.0, 3.0], &[s, s, 0.0]));
        assert!(axisymmetric(&[2.0, 1.0, 1.0], &[1.0 + 5e-10, 0.0, 0.0]));
    }
}
