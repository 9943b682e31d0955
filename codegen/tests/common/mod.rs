//! What the tests of trees share: a generator of random valid trees of joints.

use codegen::check::Rng;
use model_spec::{Body, Hull, Joint, Rotation, Spec, Spin};

fn unit(rng: &mut Rng) -> [f64; 3] {
    loop {
        let v = [0, 1, 2].map(|_| rng.uniform(-1.0, 1.0));
        let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        if n > 0.2 {
            return v.map(|x| x / n);
        }
    }
}

fn vec3(rng: &mut Rng, r: f64) -> [f64; 3] {
    [0, 1, 2].map(|_| rng.uniform(-r, r))
}

/// A random valid body on `frame`: inertias satisfying the triangle inequality, spinning
/// ones axisymmetric about their spin axis (a coordinate axis or, for a spherical body,
/// any axis).
fn body(rng: &mut Rng, frame: &str, i: usize) -> Body {
    let (a, b) = (rng.uniform(1.0, 100.0), rng.uniform(1.0, 100.0));
    let t = rng.uniform(0.0, 1.0);
    let mut inertia = [a, b, (a - b).abs() + t * (a + b - (a - b).abs())];
    let spin = match rng.next_u64() % 4 {
        0 => {
            let k = (rng.next_u64() % 3) as usize;
            inertia = [a; 3];
            inertia[k] = (2.0 * a * t).max(1e-2);
            let mut axis = [0.0; 3];
            axis[k] = 1.0;
            Some(Spin {
                axis,
                rate: rng.uniform(-200.0, 200.0),
            })
        }
        1 => {
            inertia = [a; 3];
            Some(Spin {
                axis: unit(rng),
                rate: rng.uniform(-200.0, 200.0),
            })
        }
        _ => None,
    };
    Body {
        name: format!("b{i}"),
        frame: frame.to_owned(),
        mass: rng.uniform(1.0, 5000.0),
        inertia,
        offset: vec3(rng, 1.5),
        spin,
    }
}

/// A random tree: 1 to 4 joints, each on the platform or an earlier joint (sometimes
/// locked), tilted axes, offsets, 1 to 5 bodies on random frames, and sometimes free
/// platform rotations with a hull.
pub fn random_tree(rng: &mut Rng) -> Spec {
    let mut spec = Spec::default_spec();
    let n_joints = 1 + (rng.next_u64() % 4) as usize;
    spec.joint = (0..n_joints)
        .map(|j| {
            let parent = if j == 0 {
                0
            } else {
                (rng.next_u64() % (j as u64 + 1)) as usize
            };
            Joint {
                name: format!("j{j}"),
                parent: if parent == 0 {
                    "platform".to_owned()
                } else {
                    format!("j{}", parent - 1)
                },
                axis: unit(rng),
                offset: vec3(rng, 2.0),
                friction: rng.uniform(0.0, 3000.0),
                damping: 0.0,
                locked: j > 0 && rng.next_u64().is_multiple_of(5),
                control: None,
            }
        })
        .collect();
    let frames: Vec<String> = std::iter::once("platform".to_owned())
        .chain(spec.joint.iter().map(|j| j.name.clone()))
        .collect();
    let n_bodies = 1 + (rng.next_u64() % 5) as usize;
    spec.body = (0..n_bodies)
        .map(|i| {
            // Mostly on joints: a body on the platform only counts with a free platform.
            let f = 1 + (rng.next_u64() % n_joints as u64) as usize;
            body(rng, &frames[f], i)
        })
        .collect();
    // Every unlocked joint carries something, or its angle would have no inertia.
    for j in 0..n_joints {
        if !spec.joint[j].locked && !carries_a_body(&spec, j) {
            let b = body(rng, &frames[j + 1], spec.body.len());
            spec.body.push(b);
        }
    }
    if rng.next_u64().is_multiple_of(3) {
        let mut free: Vec<Rotation> = Rotation::ALL
            .into_iter()
            .filter(|_| rng.next_u64().is_multiple_of(2))
            .collect();
        if free.is_empty() {
            free.push(Rotation::Pitch);
        }
        spec.platform.free = free;
        let (a, b) = (rng.uniform(1e3, 1e5), rng.uniform(1e3, 1e5));
        let c = (a - b).abs() + 0.5 * (a + b - (a - b).abs());
        spec.platform.hull = Some(Hull {
            mass: rng.uniform(1e3, 1e5),
            inertia: [a, b, c],
            cog: vec3(rng, 1.0),
            stiffness: [0, 1, 2].map(|_| rng.uniform(0.0, 1e6)),
            damping: [0, 1, 2].map(|_| rng.uniform(0.0, 1e4)),
            added_inertia: [0, 1, 2].map(|_| rng.uniform(0.0, 1e4)),
            hydro: None,
        });
    }
    spec.validate().unwrap_or_else(|e| panic!("{e}: {spec:?}"));
    spec
}

/// Whether joint `j`'s subtree holds a body.
fn carries_a_body(spec: &Spec, j: usize) -> bool {
    let name = &spec.joint[j].name;
    spec.body.iter().any(|b| &b.frame == name)
        || spec
            .joint
            .iter()
            .enumerate()
            .any(|(c, child)| &child.parent == name && carries_a_body(spec, c))
}
