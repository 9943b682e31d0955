//! The bifurcations that bound the orbit at an optimum (Figs. 12–13): the steady state
//! from rest at the optimal c_PTO, converged by shooting and continued in c_PTO toward
//! both ends of the ramps' range to its first bifurcation each way
//! (`gyro_engine::studies::continuation::bounding_bifurcations`), and its margin in words.

use gyro_engine::studies::continuation::{
    BoundingBifurcation, Case, ContinuationSettings, OrbitBounds, Parameter, bounding_bifurcations,
};

use super::SharedData;
use crate::draw;

/// The bounds of the orbit at `c_pto` under 8° pitch at `period` s, or why there are none
/// (the steady state there is not periodic, or shooting failed): a figure reports either.
pub(crate) fn optimum_bounds(
    shared: &SharedData,
    period: f64,
    c_pto: f64,
) -> Result<OrbitBounds, String> {
    let case = Case {
        amplitude_deg: [0.0, 8.0, 0.0],
        period,
        c_pto,
    };
    let settings = ContinuationSettings {
        transient_periods: shared.settings.regime.transient_periods,
        max_branches: 1,
        ..ContinuationSettings::new(Parameter::CPto, c_pto, c_pto)
    };
    let range = (0.0, shared.settings.c_max);
    bounding_bifurcations(&shared.full, &shared.jacobian, &case, &settings, range)
        .map_err(|e| e.to_string())
}

/// `fold at c_PTO = 5890.05 (+32.55 N m s/rad, +0.56 %)`.
pub(crate) fn margin_text(b: &BoundingBifurcation) -> String {
    let sign = if b.margin >= 0.0 { "+" } else { "" };
    format!(
        "{} at c_PTO = {:.2} ({sign}{} N m s/rad, {sign}{:.2} %)",
        b.kind,
        b.param,
        draw::num(b.margin),
        100.0 * b.margin_relative
    )
}

/// The multipliers in words: `1.000000, 2.8e-5`.
pub(crate) fn multipliers_text(b: &BoundingBifurcation) -> String {
    b.multipliers
        .iter()
        .map(|m| {
            if m[1] == 0.0 {
                short(m[0])
            } else {
                format!("{} ± {}i", short(m[0]), short(m[1].abs()))
            }
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// Six decimals from 10⁻³ on, two significant digits below.
fn short(x: f64) -> String {
    if x.abs() >= 1e-3 || x == 0.0 {
        format!("{x:.6}")
    } else {
        format!("{x:.1e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn margins_and_multipliers_in_words() {
        let b = BoundingBifurcation {
            kind: "fold",
            param: 5890.047,
            c_pto: 5890.047,
            margin: 32.547,
            margin_relative: 32.547 / 5857.5,
            multipliers: vec![[0.99999999997, 0.0], [2.7668e-5, 0.0]],
        };
        assert_eq!(
            margin_text(&b),
            "fold at c_PTO = 5890.05 (+32.55 N m s/rad, +0.56 %)"
        );
        assert_eq!(multipliers_text(&b), "1.000000, 2.8e-5");
    }
}
