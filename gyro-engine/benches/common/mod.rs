//! What several benchmarks share: the paper's chirp on the default spec's full model, and
//! fixed random evaluation points. (A folder module, so cargo does not take it for a
//! benchmark of its own; each benchmark uses part of it.)
#![allow(dead_code)]

use gyro_engine::equations::{Equations, ModelKind};
use gyro_engine::excitation::{Chirp, Direction, Sweep};
use gyro_engine::model::PlatformMotion;
use model_spec::Spec;

/// The chirp's length, s.
pub const DURATION: f64 = 30_000.0;

/// The default spec's full model (checked to be the specialised flavour) and the paper's
/// 8° pitch up-chirp from 15 s to 3 s over [`DURATION`].
pub fn chirp_case() -> (Equations, Chirp) {
    let spec = Spec::default_spec();
    let model = Equations::new(&spec, "default", ModelKind::Full).expect("default spec fits");
    assert_eq!(model.flavour_name(), "specialised");
    (model, chirp_at(8f64.to_radians()))
}

/// The paper's up-chirp (15 s to 3 s over [`DURATION`], frequency linear) at pitch
/// amplitude `pitch` (rad).
pub fn chirp_at(pitch: f64) -> Chirp {
    Chirp::new(
        [0.0, pitch, 0.0],
        (3.0, 15.0),
        DURATION,
        Direction::Up,
        Sweep::Frequency,
    )
    .expect("valid chirp")
}

/// A fixed stream of uniform numbers in `[lo, hi)` (a 64-bit LCG: the same points in
/// every run, no dependency).
pub fn uniform() -> impl FnMut(f64, f64) -> f64 {
    let mut s = 0x1234_5678u64;
    move |lo, hi| {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        lo + (hi - lo) * ((s >> 11) as f64 / (1u64 << 53) as f64)
    }
}

/// A random platform motion: angles within ±0.3 rad, rates and accelerations within ±0.5.
pub fn motion(u: &mut impl FnMut(f64, f64) -> f64) -> PlatformMotion {
    let mut m = PlatformMotion::default();
    for k in 0..3 {
        m.angle[k] = u(-0.3, 0.3);
        m.rate[k] = u(-0.5, 0.5);
        m.accel[k] = u(-0.5, 0.5);
    }
    m
}
