//! The structure of a spec: what generated equations are specialised to.
//!
//! Generated code takes every spec *number* as a parameter (its parametric flavour), but
//! its shape depends on the *structure*: the Euler sequence, the gimbal axis, how many
//! bodies there are and which of them spin about which axis. A runtime spec can use the
//! generated code only when its structure matches the one the code was generated from.

use crate::spec::{EulerSequence, Spec};
use std::fmt::Write;

impl Spec {
    /// A canonical, human-readable description of the structure, e.g.
    /// `euler=zyx; axis=[0.0, 0.0, 1.0]; bodies=3; spins=[0:[1.0, 0.0, 0.0]]`.
    /// Two specs with equal fingerprints differ only in numbers (masses, inertias,
    /// offsets, r0, spin rates, gravity, friction, damping) and names.
    pub fn structure_fingerprint(&self) -> String {
        let euler = match self.platform.euler {
            EulerSequence::Zyx => "zyx",
        };
        let mut s = format!(
            "euler={euler}; axis={:?}; bodies={}; spins=[",
            self.gimbal.axis,
            self.body.len()
        );
        let mut first = true;
        for (i, b) in self.body.iter().enumerate() {
            if let Some(spin) = &b.spin {
                if !first {
                    s.push_str(", ");
                }
                first = false;
                let _ = write!(s, "{i}:{:?}", spin.axis);
            }
        }
        s.push(']');
        s
    }
}

#[cfg(test)]
mod tests {
    use crate::Spec;

    #[test]
    fn numbers_do_not_change_the_structure_but_axes_do() {
        let a = Spec::default_spec();
        assert_eq!(
            a.structure_fingerprint(),
            "euler=zyx; axis=[0.0, 0.0, 1.0]; bodies=3; spins=[0:[1.0, 0.0, 0.0]]"
        );
        let mut b = a.clone();
        b.body[2].offset = [0.0, 0.5, -1.0];
        b.body[0].mass = 1.0;
        b.body[1].name = "frame".into();
        assert_eq!(a.structure_fingerprint(), b.structure_fingerprint());
        let mut c = a.clone();
        c.gimbal.axis = [0.0, 1.0, 0.0];
        assert_ne!(a.structure_fingerprint(), c.structure_fingerprint());
        let mut d = a.clone();
        d.body[0].spin = None;
        assert_ne!(a.structure_fingerprint(), d.structure_fingerprint());
    }
}
