//! The tree of frames: lookups by name, the order of the generalized coordinates, and the
//! one-joint case most of the workspace handles.

use std::collections::HashMap;
use std::fmt;

use crate::error::excerpt;
use crate::spec::{Body, Joint, Rotation, Spec};

/// The name of the root frame: a joint's `parent` or a body's `frame` may be it; no joint
/// may be called so.
pub const PLATFORM_FRAME: &str = "platform";

/// A frame of the tree, as a joint's parent or a body's frame refers to it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Frame {
    /// The platform (O', platform axes).
    Platform,
    /// The frame of `spec.joint[i]`.
    Joint(usize),
}

/// One generalized coordinate of a spec's system.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Coordinate {
    /// `"roll"`, `"pitch"`, `"yaw"` for a platform rotation; the joint's name for a joint.
    pub name: String,
    pub kind: CoordinateKind,
}

/// What a [`Coordinate`] is the angle of.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CoordinateKind {
    /// A free platform rotation.
    Rotation(Rotation),
    /// The angle of `spec.joint[i]`, an unlocked joint.
    Joint(usize),
}

/// Why a spec is not the one-joint case: one unlocked joint on a platform whose rotations
/// are all prescribed, carrying every body. `found` says what the spec has instead.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct NotSingleGimbal {
    found: String,
}

impl NotSingleGimbal {
    /// What the spec has instead, e.g. `2 joints ("gimbal_a", "gimbal_b")` or
    /// `free platform rotations [pitch]`.
    pub fn found(&self) -> &str {
        &self.found
    }
}

impl fmt::Display for NotSingleGimbal {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "expected a single gimbal on a prescribed platform, found {}",
            self.found
        )
    }
}

impl std::error::Error for NotSingleGimbal {}

impl Spec {
    /// The first joint named `name`.
    pub fn joint_named(&self, name: &str) -> Option<&Joint> {
        self.joint.iter().find(|j| j.name == name)
    }

    /// The frame named `name`: `"platform"`, or the first joint of that name.
    pub fn frame_named(&self, name: &str) -> Option<Frame> {
        if name == PLATFORM_FRAME {
            return Some(Frame::Platform);
        }
        self.joint
            .iter()
            .position(|j| j.name == name)
            .map(Frame::Joint)
    }

    /// The bodies riding on the frame named `frame`, in file order.
    pub fn bodies_on<'a>(&'a self, frame: &'a str) -> impl Iterator<Item = &'a Body> + 'a {
        self.body.iter().filter(move |b| b.frame == frame)
    }

    /// For each joint, its parent frame (`None` where the parent names no frame, which a
    /// valid spec does not have). One pass over the joints, whatever their number.
    pub fn joint_parents(&self) -> Vec<Option<Frame>> {
        self.resolve_all(self.joint.iter().map(|j| j.parent.as_str()))
    }

    /// For each body, its frame (`None` where it names no frame, which a valid spec does
    /// not have).
    pub fn body_frames(&self) -> Vec<Option<Frame>> {
        self.resolve_all(self.body.iter().map(|b| b.frame.as_str()))
    }

    /// The frame each of `names` names, through one index of the frames.
    fn resolve_all<'a>(&self, names: impl Iterator<Item = &'a str>) -> Vec<Option<Frame>> {
        let index = self.frame_index();
        names.map(|n| resolve(&index, n)).collect()
    }

    /// The joint indices ordered parents first: file order, except that a joint whose
    /// parent comes later in the file is moved after it (and its own children after it).
    /// `None` when the parents are not a tree (an unknown parent or a cycle), which a
    /// valid spec does not have.
    pub fn joints_parents_first(&self) -> Option<Vec<usize>> {
        let parents = self.joint_parents();
        let mut children: Vec<Vec<usize>> = vec![Vec::new(); self.joint.len()];
        let mut roots = Vec::new();
        for (i, p) in parents.iter().enumerate() {
            match p {
                Some(Frame::Platform) => roots.push(i),
                Some(Frame::Joint(k)) => children[*k].push(i),
                None => return None,
            }
        }
        // A joint goes out once its parent has: walk the tree from the roots, taking the
        // ready joints in file order (a min-heap of indices).
        let mut ready: std::collections::BinaryHeap<std::cmp::Reverse<usize>> =
            roots.into_iter().map(std::cmp::Reverse).collect();
        let mut order = Vec::with_capacity(self.joint.len());
        while let Some(std::cmp::Reverse(i)) = ready.pop() {
            order.push(i);
            ready.extend(children[i].iter().map(|&c| std::cmp::Reverse(c)));
        }
        // Joints on a cycle are never reached from the platform.
        (order.len() == self.joint.len()).then_some(order)
    }

    /// The generalized coordinates, in order: the free platform rotations (roll, pitch,
    /// yaw order), then the unlocked joints in file order.
    pub fn coordinates(&self) -> Vec<Coordinate> {
        let rotations = self.platform.free.iter().map(|&r| Coordinate {
            name: r.name().to_owned(),
            kind: CoordinateKind::Rotation(r),
        });
        let joints = self
            .joint
            .iter()
            .enumerate()
            .filter(|(_, j)| !j.locked)
            .map(|(i, j)| Coordinate {
                name: j.name.clone(),
                kind: CoordinateKind::Joint(i),
            });
        rotations.chain(joints).collect()
    }

    /// Whether this is the one-joint case: see [`Spec::single_gimbal`].
    pub fn is_single_gimbal(&self) -> bool {
        self.single_gimbal().is_ok()
    }

    /// The joint of the one-joint case, the only structure the legacy `[gimbal]` +
    /// `[pto]` form can describe: exactly one joint, on the platform and not locked, no
    /// free platform rotation, and every body on that joint. Otherwise what the spec has
    /// instead.
    pub fn single_gimbal(&self) -> Result<&Joint, NotSingleGimbal> {
        let mut found = Vec::new();
        match self.joint.as_slice() {
            [] => found.push("no joint".to_owned()),
            [j] => {
                if j.parent != PLATFORM_FRAME {
                    found.push(format!(
                        "joint \"{}\" on \"{}\"",
                        excerpt(&j.name),
                        excerpt(&j.parent)
                    ));
                }
                if j.locked {
                    found.push(format!("joint \"{}\" locked", excerpt(&j.name)));
                }
            }
            many => {
                let shown: Vec<String> = many
                    .iter()
                    .take(3)
                    .map(|j| format!("\"{}\"", excerpt(&j.name)))
                    .collect();
                let more = if many.len() > 3 { ", …" } else { "" };
                found.push(format!(
                    "{} joints ({}{more})",
                    many.len(),
                    shown.join(", ")
                ));
            }
        }
        if !self.platform.free.is_empty() {
            let names: Vec<&str> = self.platform.free.iter().map(|r| r.name()).collect();
            found.push(format!("free platform rotations [{}]", names.join(", ")));
        }
        if let [j] = self.joint.as_slice()
            && let Some((i, b)) = self
                .body
                .iter()
                .enumerate()
                .find(|(_, b)| b.frame != j.name)
        {
            found.push(format!(
                "body[{i}] (\"{}\") on \"{}\", not on the joint",
                excerpt(&b.name),
                excerpt(&b.frame)
            ));
        }
        match (found.is_empty(), self.joint.first()) {
            (true, Some(j)) => Ok(j),
            _ => Err(NotSingleGimbal {
                found: found.join(", "),
            }),
        }
    }

    /// Name → frame, the first joint of a name winning, as [`Spec::frame_named`].
    fn frame_index(&self) -> HashMap<&str, usize> {
        let mut index = HashMap::with_capacity(self.joint.len());
        for (i, j) in self.joint.iter().enumerate() {
            index.entry(j.name.as_str()).or_insert(i);
        }
        index
    }
}

fn resolve(index: &HashMap<&str, usize>, name: &str) -> Option<Frame> {
    if name == PLATFORM_FRAME {
        Some(Frame::Platform)
    } else {
        index.get(name).map(|&i| Frame::Joint(i))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn joint(name: &str, parent: &str) -> Joint {
        Joint {
            name: name.to_owned(),
            parent: parent.to_owned(),
            axis: [0.0, 0.0, 1.0],
            offset: [0.0; 3],
            friction: 0.0,
            damping: 0.0,
            locked: false,
            control: None,
        }
    }

    #[test]
    fn the_default_spec_is_the_single_gimbal_case() {
        let s = Spec::default_spec();
        assert!(s.is_single_gimbal());
        assert_eq!(s.single_gimbal().unwrap().name, "gimbal");
        assert_eq!(s.joint_named("gimbal").unwrap().friction, 2000.0);
        assert_eq!(s.bodies_on("gimbal").count(), 3);
        assert_eq!(s.bodies_on("platform").count(), 0);
        let c = s.coordinates();
        assert_eq!(c.len(), 1);
        assert_eq!(
            (c[0].name.as_str(), c[0].kind),
            ("gimbal", CoordinateKind::Joint(0))
        );
    }

    #[test]
    fn what_is_not_the_single_gimbal_case_is_said() {
        let mut s = Spec::default_spec();
        s.body[2].frame = PLATFORM_FRAME.to_owned();
        assert_eq!(
            s.single_gimbal().unwrap_err().to_string(),
            "expected a single gimbal on a prescribed platform, found body[2] (\"pendulum\") \
             on \"platform\", not on the joint"
        );
        let mut s = Spec::default_spec();
        s.platform.free = vec![Rotation::Pitch];
        s.joint.push(joint("second", "gimbal"));
        assert_eq!(
            s.single_gimbal().unwrap_err().found(),
            "2 joints (\"gimbal\", \"second\"), free platform rotations [pitch]"
        );
        s.joint.clear();
        assert_eq!(
            s.single_gimbal().unwrap_err().found(),
            "no joint, free platform rotations [pitch]"
        );
    }

    #[test]
    fn coordinates_are_free_rotations_then_unlocked_joints() {
        let mut s = Spec::default_spec();
        s.platform.free = vec![Rotation::Roll, Rotation::Yaw];
        let mut locked = joint("held", "gimbal");
        locked.locked = true;
        s.joint.push(locked);
        s.joint.push(joint("inner", "held"));
        let names: Vec<String> = s.coordinates().into_iter().map(|c| c.name).collect();
        assert_eq!(names, ["roll", "yaw", "gimbal", "inner"]);
        assert_eq!(s.coordinates()[3].kind, CoordinateKind::Joint(2));
    }

    #[test]
    fn parents_first_keeps_file_order_and_sees_cycles() {
        let mut s = Spec::default_spec();
        s.joint = vec![
            joint("c", "b"),
            joint("a", "platform"),
            joint("b", "a"),
            joint("d", "platform"),
        ];
        assert_eq!(s.joints_parents_first(), Some(vec![1, 2, 0, 3]));
        assert_eq!(
            s.joint_parents(),
            [
                Some(Frame::Joint(2)),
                Some(Frame::Platform),
                Some(Frame::Joint(1)),
                Some(Frame::Platform)
            ]
        );
        s.joint[1].parent = "c".to_owned();
        assert_eq!(s.joints_parents_first(), None);
        s.joint[1].parent = "nowhere".to_owned();
        assert_eq!(s.joints_parents_first(), None);
        assert_eq!(s.frame_named("platform"), Some(Frame::Platform));
        assert_eq!(s.frame_named("d"), Some(Frame::Joint(3)));
        assert_eq!(s.frame_named("e"), None);
    }
}
