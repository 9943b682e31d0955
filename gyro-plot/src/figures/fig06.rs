//! Fig. 6: linear versus nonlinear ε(t) — pitch only (top) and equal pitch and roll
//! (bottom), amplitudes 0.1°, 1° and 8°, ω_r = 1 rad/s, c_PTO = 0, 140 s from rest.

use std::f64::consts::{FRAC_PI_2, PI, TAU};
use std::path::Path;

use plotters::prelude::*;

use super::runs::{self, Trace, TraceOptions};
use super::{FigureError, FigureReport, STYLE, SharedData, Verdict, study_failed};
use crate::draw::{self, Area, DrawResult};
use gyro_engine::excitation::Harmonic;
use gyro_engine::pto::PtoLaw;

/// Length of the runs, s.
const DURATION: f64 = 140.0;
/// Output interval, s.
const DT: f64 = 0.02;
/// The pitch (and roll) amplitudes, degrees.
const AMPLITUDES: [f64; 3] = [0.1, 1.0, 8.0];

const TITLE: &str = "linear vs nonlinear ε(t), pitch and pitch + roll, 0.1°/1°/8°";
const PAPER: &str = "\"for small perturbations, the system closely resembles its linear \
    approximation. However, when considering wider oscillations, notable deviations \
    emerge: for θ_a = 1°, the system exhibits instability, with a divergent signal, \
    whereas for θ_a = 8°, after the transient phase, the system reaches a new \
    equilibrium position distinct from zero.\"";
const LINEAR_NOTE: &str = "The linear model has no restoring term in pitch alone (Eq. 15: \
    only roll engages the pendulum), so its mean ε keeps whatever offset the start-up left; \
    the nonlinear one is pulled by the parametric and gyroscopic terms the linearisation \
    drops.";

/// One case of Fig. 6: both models' runs from rest under one excitation.
pub(super) struct Fig06Case {
    /// Roll equal to pitch (else pitch alone).
    pub roll: bool,
    /// The pitch (and roll) amplitude, degrees.
    pub amplitude_deg: f64,
    /// The full nonlinear model's run (t in s, ε in rad, ε̇ in rad/s).
    pub full: Trace,
    /// The linear model's run.
    pub linear: Trace,
}

/// What Fig. 6 shows: the cases, pitch alone first, each by amplitude.
pub(super) struct Fig06Data {
    /// The six cases (fewer in tests).
    pub cases: Vec<Fig06Case>,
}

/// Runs both models for every case.
pub(super) fn compute(shared: &SharedData) -> Result<Fig06Data, FigureError> {
    let opts = TraceOptions::new(DURATION, DT);
    let mut cases = Vec::new();
    for roll in [false, true] {
        for a in AMPLITUDES {
            let exc = Harmonic::from_degrees([if roll { a } else { 0.0 }, a, 0.0], TAU)
                .map_err(|e| study_failed(6)(e.into()))?;
            let law = PtoLaw::Constant(0.0);
            let full = runs::trace(&shared.full, &exc, law, &opts).map_err(study_failed(6))?;
            let linear = runs::trace(&shared.linear, &exc, law, &opts).map_err(study_failed(6))?;
            cases.push(Fig06Case {
                roll,
                amplitude_deg: a,
                full,
                linear,
            });
        }
    }
    Ok(Fig06Data { cases })
}

/// `pitch 8°`, `pitch + roll 1°`.
fn case_name(c: &Fig06Case) -> String {
    format!(
        "{} {}°",
        if c.roll { "pitch + roll" } else { "pitch" },
        draw::num(c.amplitude_deg)
    )
}

/// Draws the figure into `path`: ε(t) of both models, one panel per case.
pub(super) fn draw(data: &Fig06Data, path: &Path) -> Result<(), FigureError> {
    super::write_png(
        path,
        (1600, 1000),
        "Fig. 6 — linear vs nonlinear precession angle ε(t)",
        "ω_r = 1 rad/s, c_PTO = 0 (friction c_f only), 140 s from rest. Top: pitch θ_a cos t; \
         bottom: equal pitch and roll. Solid: full nonlinear model; dashed: linear model (Eq. 15).",
        |body| draw::grid(body, (2, 3), &data.cases, draw_case),
    )
}

fn draw_case(area: &Area<'_>, case: &Fig06Case) -> DrawResult {
    let (full, lin) = (&case.full, &case.linear);
    let y = STYLE.padded(full.eps.iter().chain(&lin.eps).copied(), true);
    let cap = case_name(case);
    let style = STYLE.label_areas(52, 80);
    let mut ch = super::time_chart(area, &cap, DURATION, y, "ε (rad)", &style)?;
    ch.draw_series(LineSeries::new(
        full.t.iter().copied().zip(full.eps.iter().copied()),
        draw::BLUE.stroke_width(2),
    ))?
    .label("nonlinear (full)")
    .legend(draw::line_swatch(draw::BLUE, 26, 3));
    ch.draw_series(DashedLineSeries::new(
        lin.t.iter().copied().zip(lin.eps.iter().copied()),
        8,
        5,
        draw::ORANGE.stroke_width(2),
    ))?
    .label("linear")
    .legend(draw::line_swatch(draw::ORANGE, 26, 3));
    draw::series_legend(&mut ch, SeriesLabelPosition::UpperLeft, 15, &STYLE)
}

/// Mean and half-range of ε over `[t0, t1]`, rad.
fn level(tr: &Trace, t0: f64, t1: f64) -> (f64, f64) {
    let v: Vec<f64> =
        tr.t.iter()
            .zip(&tr.eps)
            .filter(|(t, _)| **t >= t0 && **t <= t1)
            .map(|(_, e)| *e)
            .collect();
    let mean = v.iter().sum::<f64>() / v.len().max(1) as f64;
    let (lo, hi) = v
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(*x), b.max(*x))
        });
    (mean, 0.5 * (hi - lo))
}

/// Half-range of ε̇ from `t0` on, rad/s.
fn rate(tr: &Trace, t0: f64) -> f64 {
    let v =
        tr.t.iter()
            .zip(&tr.eps_dot)
            .filter(|(t, _)| **t >= t0)
            .map(|(_, v)| *v);
    let (lo, hi) = v.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
        (a.min(x), b.max(x))
    });
    0.5 * (hi - lo)
}

/// What the report reads off one case.
struct Levels {
    /// Mean and half-range of the nonlinear ε over the last 40 s, rad.
    full: (f64, f64),
    /// Mean of the nonlinear ε over 40–80 s, rad.
    full_mid: f64,
    /// Mean and half-range of the linear ε over the last 40 s, rad.
    linear: (f64, f64),
    /// Half-range of the nonlinear ε̇ over the linear one's, over the last 40 s.
    rate_ratio: f64,
}

impl Levels {
    fn of(c: &Fig06Case) -> Levels {
        let (t0, t1) = (DURATION - 40.0, DURATION);
        Levels {
            full: level(&c.full, t0, t1),
            full_mid: level(&c.full, 40.0, 80.0).0,
            linear: level(&c.linear, t0, t1),
            rate_ratio: rate(&c.full, t0) / rate(&c.linear, t0).max(1e-300),
        }
    }

    /// How far the nonlinear mean moved from 40–80 s to the last 40 s, rad.
    fn drift(&self) -> f64 {
        (self.full.0 - self.full_mid).abs()
    }

    /// The nonlinear ε runs away (its mean moves by π or more).
    fn runs_away(&self) -> bool {
        self.drift() >= PI
    }

    /// The nonlinear ε settles: its mean moves by at most a quarter of its half-range
    /// (+ 0.01 rad).
    fn settles(&self) -> bool {
        self.drift() <= 0.25 * self.full.1 + 0.01
    }
}

/// The nonlinear behaviour of one case in words.
fn behaviour(l: &Levels) -> String {
    let (m_full, h_full) = l.full;
    if l.runs_away() {
        format!(
            "the nonlinear ε runs away (mean {} rad over 40–80 s, {} rad over 100–140 s)",
            draw::num(l.full_mid),
            draw::num(m_full)
        )
    } else if !l.settles() {
        format!(
            "the nonlinear ε oscillates ±{} rad while its mean drifts from {} rad (40–80 s) \
             to {} rad (100–140 s)",
            draw::num(h_full),
            draw::num(l.full_mid),
            draw::num(m_full)
        )
    } else {
        let lock = ((m_full.rem_euclid(PI)) - FRAC_PI_2).abs() < 0.1 && h_full < 0.05;
        format!(
            "the nonlinear ε settles to ±{} rad about {} rad{}",
            draw::num(h_full),
            draw::num(m_full),
            if lock {
                " — next to ε = ±π/2, where the gyroscopic torque I_fx φ̇ θ̇ cos ε vanishes"
            } else {
                ""
            }
        )
    }
}

/// The paper's three statements: at 0.1° both models agree (dε/dt amplitudes within 5 %,
/// with and without roll), at 1° pitch the nonlinear ε runs away, at 8° pitch it settles
/// away from zero (|mean| > 0.1 rad).
fn verdict(cases: &[Fig06Case], levels: &[Levels]) -> Verdict {
    let mut small_close = true;
    let mut diverges_1 = false;
    let mut offset_8 = false;
    for (c, l) in cases.iter().zip(levels) {
        if c.amplitude_deg == 0.1 {
            small_close &= (l.rate_ratio - 1.0).abs() < 0.05;
        }
        if c.amplitude_deg == 1.0 && !c.roll {
            diverges_1 = l.runs_away();
        }
        if c.amplitude_deg == 8.0 && !c.roll {
            offset_8 = l.settles() && l.full.0.abs() > 0.1;
        }
    }
    Verdict::from_checks(&[small_close, diverges_1, offset_8])
}

/// The report: per case the levels of both models, and the verdict.
pub(super) fn report(data: &Fig06Data) -> FigureReport {
    let levels: Vec<Levels> = data.cases.iter().map(Levels::of).collect();
    let mut ours: Vec<String> = data
        .cases
        .iter()
        .zip(&levels)
        .map(|(c, l)| {
            format!(
                "{}: linear ε ±{} rad about {} rad over 100–140 s; {}. Amplitude of dε/dt \
                 over 100–140 s, nonlinear / linear: {:.3}.",
                case_name(c),
                draw::num(l.linear.1),
                draw::num(l.linear.0),
                behaviour(l),
                l.rate_ratio
            )
        })
        .collect();
    ours.push(LINEAR_NOTE.to_owned());
    FigureReport::new(6, TITLE, PAPER, ours, verdict(&data.cases, &levels))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 140 s run sampled every second with ε(t) and ε̇(t) given.
    fn run(eps: impl Fn(f64) -> f64, eps_dot: impl Fn(f64) -> f64) -> Trace {
        let t: Vec<f64> = (0..=140).map(f64::from).collect();
        Trace {
            eps: t.iter().map(|&t| eps(t)).collect(),
            eps_dot: t.iter().map(|&t| eps_dot(t)).collect(),
            c: vec![0.0; t.len()],
            t,
            ..Trace::default()
        }
    }

    fn case(roll: bool, amplitude_deg: f64, full: Trace, linear: Trace) -> Fig06Case {
        Fig06Case {
            roll,
            amplitude_deg,
            full,
            linear,
        }
    }

    /// The paper's picture: close at 0.1°, running away at 1°, settled off zero at 8°.
    fn paper_like(offset_8: f64) -> Fig06Data {
        let small = || run(|t| 0.001 * t.sin(), |t| 0.001 * t.cos());
        Fig06Data {
            cases: vec![
                case(false, 0.1, small(), small()),
                case(false, 1.0, run(|t| 0.1 * t, |_| 0.1), small()),
                case(
                    false,
                    8.0,
                    run(|t| offset_8 + 0.01 * t.sin(), |t| 0.01 * t.cos()),
                    small(),
                ),
                case(true, 0.1, small(), small()),
            ],
        }
    }

    #[test]
    fn the_paper_picture_agrees() {
        let r = report(&paper_like(0.5));
        assert_eq!(r.verdict, Verdict::Agrees);
        assert_eq!(r.number, 6);
        assert_eq!(r.file, "fig06.png");
        assert_eq!(r.ours.len(), 5);
        assert!(r.ours[0].starts_with("pitch 0.1°: "), "{}", r.ours[0]);
        assert!(
            r.ours[0].ends_with("nonlinear / linear: 1.000."),
            "{}",
            r.ours[0]
        );
        assert!(r.ours[1].contains("the nonlinear ε runs away (mean 6 rad over 40–80 s, 12 rad"));
        assert!(
            r.ours[2].contains("the nonlinear ε settles to ±"),
            "{}",
            r.ours[2]
        );
        assert!(r.ours[3].starts_with("pitch + roll 0.1°: "));
        assert_eq!(r.ours[4], LINEAR_NOTE);
    }

    #[test]
    fn settling_at_zero_is_only_partly_the_paper() {
        let r = report(&paper_like(0.05));
        assert_eq!(r.verdict, Verdict::Partly);
    }

    #[test]
    fn a_settled_mean_next_to_a_half_turn_is_named() {
        let mut d = paper_like(FRAC_PI_2);
        d.cases.truncate(3);
        let r = report(&d);
        assert!(r.ours[2].contains("next to ε = ±π/2"), "{}", r.ours[2]);
    }

    #[test]
    fn a_drifting_mean_and_a_far_linear_model_differ() {
        let small = || run(|t| 0.001 * t.sin(), |t| 0.001 * t.cos());
        let drifting = run(|t| 0.01 * t + 0.1 * t.sin(), |t| 0.5 * t.cos());
        let d = Fig06Data {
            cases: vec![
                case(false, 0.1, run(|_| 0.0, |t| 0.002 * t.cos()), small()),
                case(false, 1.0, small(), small()),
                case(false, 8.0, drifting, small()),
            ],
        };
        let r = report(&d);
        assert_eq!(r.verdict, Verdict::Differs);
        assert!(
            r.ours[0].ends_with("nonlinear / linear: 2.000."),
            "{}",
            r.ours[0]
        );
        assert!(
            r.ours[2].contains("while its mean drifts from"),
            "{}",
            r.ours[2]
        );
    }
}
