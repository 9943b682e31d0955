//! Periodic orbits of forced systems: the flow with its monodromy matrix, single
//! shooting and Floquet multipliers, and pseudo-arclength continuation in a parameter with
//! the detection and location of folds, period doublings and Neimark–Sacker points, and
//! the switch onto a period-doubled branch (docs/analyses.md §13).
//!
//! Written for any state size N (the gyro's is 2); the dense algebra is faer's.

pub mod continuation;
pub mod flow;
pub mod linalg;
pub mod shooting;

pub use continuation::{
    Bifurcation, BifurcationKind, Branch, BranchEnd, BranchPoint, ContinuationOptions, Family,
    continue_branch, switch_at_period_doubling,
};
pub use flow::{Flow, Variational, flow};
pub use linalg::Complex;
pub use shooting::{Orbit, Shooting, ShootingError, shoot};
