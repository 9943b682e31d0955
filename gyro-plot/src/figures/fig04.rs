//! Fig. 4: the model check of §4.1 — 8° pitch at ω_r = 1 rad/s for 140 s, several c_PTO:
//! ε̇(t), power, and phase portraits of the three regimes the paper names (chaotic,
//! rotational, oscillatory). The paper compares its analytical model with Simscape; ours
//! overlays the generated full model and the independent hand-written twin.
//!
//! The c_PTO values are not the paper's (it does not give them): a steady-state sweep at
//! this excitation picks one of each regime (see [`pick_fig4`]). Fig. 5 is the same with
//! 8° roll added ([`super::fig05`]); both are a [`Validation`] made here.

use std::f64::consts::TAU;
use std::path::Path;

use plotters::prelude::*;

use super::classes;
use super::runs::{self, Trace, TraceOptions};
use super::{
    FigureError, FigureReport, Portrait, Progress, STYLE, SharedData, Verdict, study_failed,
};
use crate::draw::{self, Area, BarLabels, DrawResult, PowerScale, TimeBar};
use gyro_engine::excitation::Harmonic;
use gyro_engine::pto::PtoLaw;
use gyro_engine::studies::{RegimeReport, sweep_fixed};

/// Length of the runs, s (the paper's T_sim).
const DURATION: f64 = 140.0;
/// Output interval, s.
const DT: f64 = 0.02;
/// The red once-per-period markers start here, s (after most of the transient).
const MARK_AFTER: f64 = 50.0;
/// Full and hand-written ε̇ agree when they differ by less than this, rad/s.
const AGREE: f64 = 1e-6;

/// What makes Fig. 4 or Fig. 5: its excitation, how it picks its cases, its words and
/// its verdict.
pub(super) struct Validation {
    /// The paper's figure number.
    pub number: u8,
    /// The roll amplitude added to the 8° pitch, degrees.
    pub roll_deg: f64,
    /// The cases picked from the sweep.
    pub pick: Picker,
    /// The README title.
    pub title: &'static str,
    /// What the paper says.
    pub paper: &'static str,
    /// The verdict on the data.
    pub verdict: fn(&ValidationData) -> Verdict,
}

/// Picks cases from a sweep; the closure gives, for a c_PTO (N m s/rad), the last time
/// ε̇ changes sign in the 140 s run from rest (s), the moment it locks into rotation.
pub(super) type Picker = fn(&[RegimeReport], &dyn Fn(f64) -> f64) -> Vec<Pick>;

/// Fig. 4: 8° pitch; a chaotic, a rotational and an oscillatory case.
pub(super) const FIG4: Validation = Validation {
    number: 4,
    roll_deg: 0.0,
    pick: pick_fig4,
    title: "model check, 8° pitch: chaotic, rotational, oscillatory",
    paper: "\"the two models exhibit a perfect match in terms of both angular velocity and \
        power … The phase portraits illustrate three different regimes: a chaotic response …, \
        a harmonic oscillatory motion with well-defined periodicity, and a signal exhibiting \
        multiple subharmonics\"; the caption names them \"chaotic (top), rotational (center), \
        and oscillatory (bottom)\".",
    verdict: verdict_fig4,
};

/// One chosen case: the regime it was picked for and its steady state from the sweep.
pub(super) struct Pick {
    /// `chaotic`, `rotational`, `oscillatory` (Fig. 4); `period 1`, `subharmonic` (Fig. 5).
    pub label: &'static str,
    /// Its steady state.
    pub report: RegimeReport,
}

/// One case of Figs. 4–5: its pick and both models' runs.
pub(super) struct ValidationCase {
    /// What was picked.
    pub pick: Pick,
    /// The generated full model's run, [`DURATION`] s from rest every [`DT`] s.
    pub full: Trace,
    /// The hand-written model's run, the same samples.
    pub handwritten: Trace,
}

/// What Fig. 4 or 5 shows.
pub(super) struct ValidationData {
    /// Which figure.
    pub figure: &'static Validation,
    /// The steady states at every c_PTO of the settings, ascending.
    pub sweep: Vec<RegimeReport>,
    /// The picked cases.
    pub cases: Vec<ValidationCase>,
    /// The sweep's last c_PTO, N m s/rad.
    pub c_max: f64,
    /// The sweep's step, N m s/rad.
    pub c_step: f64,
    /// Forcing periods before a steady state is classified.
    pub transient_periods: usize,
}

/// Makes figure `v` into `png` (compute, draw, report).
pub(super) fn make(
    v: &'static Validation,
    shared: &SharedData,
    png: &Path,
    progress: &dyn Progress,
) -> Result<FigureReport, FigureError> {
    super::drawn(compute(v, shared, progress)?, png, draw, report)
}

/// The last time ε̇ changes sign (or touches zero) in `tr`, s (0 if never).
fn last_sign_change(tr: &Trace) -> f64 {
    tr.eps_dot
        .windows(2)
        .zip(&tr.t)
        .filter(|(w, _)| w[0] * w[1] <= 0.0)
        .map(|(_, t)| *t)
        .fold(0.0, f64::max)
}

/// The sweep, the picks and both models' runs of each pick.
pub(super) fn compute(
    v: &'static Validation,
    shared: &SharedData,
    progress: &dyn Progress,
) -> Result<ValidationData, FigureError> {
    let (s, n) = (&shared.settings, v.number);
    let exc = Harmonic::from_degrees([v.roll_deg, 8.0, 0.0], TAU)
        .map_err(|e| study_failed(n)(e.into()))?;
    let sweep = sweep_fixed(
        &shared.full,
        Some(&shared.jacobian),
        &exc,
        &s.c_values(),
        &s.regime,
        progress,
    )
    .map_err(study_failed(n))?;
    let opts = TraceOptions::new(DURATION, DT);
    let lock = |c: f64| -> f64 {
        match runs::trace(&shared.full, &exc, PtoLaw::Constant(c), &opts) {
            Ok(tr) => last_sign_change(&tr),
            Err(_) => f64::INFINITY,
        }
    };
    let mut cases = Vec::new();
    for pick in (v.pick)(&sweep, &lock) {
        let law = PtoLaw::Constant(pick.report.c_pto);
        let full = runs::trace(&shared.full, &exc, law, &opts).map_err(study_failed(n))?;
        let handwritten =
            runs::trace(&shared.handwritten, &exc, law, &opts).map_err(study_failed(n))?;
        cases.push(ValidationCase {
            pick,
            full,
            handwritten,
        });
    }
    Ok(ValidationData {
        figure: v,
        sweep,
        cases,
        c_max: s.c_max,
        c_step: s.c_step,
        transient_periods: s.regime.transient_periods,
    })
}

/// `8° pitch`, `8° pitch + 8° roll`.
fn excitation(v: &Validation) -> String {
    if v.roll_deg == 0.0 {
        "8° pitch".to_owned()
    } else {
        format!("8° pitch + {}° roll", draw::num(v.roll_deg))
    }
}

/// Draws the figure into `path`: ε̇(t) and the power of both models, and a phase
/// portrait per case.
pub(super) fn draw(data: &ValidationData, path: &Path) -> Result<(), FigureError> {
    let v = data.figure;
    super::write_png(
        path,
        (1600, 1050),
        &format!(
            "Fig. {} — generated full model vs hand-written twin, {}, ω_r = 1 rad/s",
            v.number,
            excitation(v)
        ),
        &format!(
            "{} = 8° cos t, 140 s from rest, c_f = 2000 N m s/rad. Solid: generated full \
             equations; black dashes: the independent hand-written model (vector form).",
            if v.roll_deg == 0.0 { "θ" } else { "θ = δ" }
        ),
        |body| {
            let (left, right) = body.split_horizontally(1000);
            let (top, bottom) = left.split_vertically(470);
            draw_rates(&top, &data.cases)?;
            draw_powers(&bottom, &data.cases)?;
            draw_phases(&right, &data.cases)
        },
    )
}

/// The colour of case `k`.
fn colour(k: usize) -> RGBColor {
    draw::PALETTE[k % draw::PALETTE.len()]
}

fn draw_rates(area: &Area<'_>, cases: &[ValidationCase]) -> DrawResult {
    let y = STYLE.padded(
        cases.iter().flat_map(|c| c.full.eps_dot.iter().copied()),
        true,
    );
    let y_desc = "dε/dt (rad/s)";
    let mut ch = super::time_chart(area, "Precession rate", DURATION, y, y_desc, &STYLE)?;
    for (k, c) in cases.iter().enumerate() {
        let (full, hw, col) = (&c.full, &c.handwritten, colour(k));
        ch.draw_series(LineSeries::new(
            full.t.iter().copied().zip(full.eps_dot.iter().copied()),
            col.stroke_width(2),
        ))?
        .label(format!(
            "c_PTO = {} N m s/rad ({})",
            draw::num(c.pick.report.c_pto),
            c.pick.label
        ))
        .legend(draw::line_swatch(col, 26, 3));
        ch.draw_series(DashedLineSeries::new(
            hw.t.iter().copied().zip(hw.eps_dot.iter().copied()),
            5,
            5,
            BLACK.mix(0.8).stroke_width(1),
        ))?;
    }
    draw::series_legend(&mut ch, SeriesLabelPosition::UpperRight, 16, &STYLE)
}

fn draw_powers(area: &Area<'_>, cases: &[ValidationCase]) -> DrawResult {
    let powers: Vec<(Vec<f64>, Vec<f64>)> = cases
        .iter()
        .map(|c| (c.full.power(), c.handwritten.power()))
        .collect();
    let pmax = powers
        .iter()
        .flat_map(|p| p.0.iter())
        .fold(0.0f64, |m, v| m.max(*v));
    let scale = PowerScale::for_peak(pmax);
    let y = STYLE.padded(
        powers
            .iter()
            .flat_map(|p| p.0.iter().map(|v| scale.apply(*v))),
        true,
    );
    let y_desc = format!("P = c_PTO (dε/dt)² ({})", scale.unit);
    let mut ch = super::time_chart(area, "Absorbed power", DURATION, y, &y_desc, &STYLE)?;
    for (k, (c, (pf, ph))) in cases.iter().zip(&powers).enumerate() {
        ch.draw_series(LineSeries::new(
            c.full
                .t
                .iter()
                .copied()
                .zip(pf.iter().map(|v| scale.apply(*v))),
            colour(k).stroke_width(2),
        ))?;
        ch.draw_series(DashedLineSeries::new(
            c.handwritten
                .t
                .iter()
                .copied()
                .zip(ph.iter().map(|v| scale.apply(*v))),
            5,
            5,
            BLACK.mix(0.8).stroke_width(1),
        ))?;
    }
    Ok(())
}

/// Phase portraits, one per case, stacked, and the colour bar of time.
fn draw_phases(area: &Area<'_>, cases: &[ValidationCase]) -> DrawResult {
    let portraits: Vec<Portrait> = cases
        .iter()
        .map(|c| Portrait {
            caption: format!(
                "{}: c_PTO = {}",
                c.pick.label,
                draw::num(c.pick.report.c_pto)
            ),
            points: c.full.phase_from(0.0),
            strobe: c.full.strobe_from(MARK_AFTER),
            t_span: (0.0, DURATION),
            marker: 3,
            alpha: 1.0,
        })
        .collect();
    let bar = TimeBar {
        height: 48,
        labels: BarLabels {
            left: "t = 0",
            right: "140 s",
            title: "line colour: time; red: once per period after 50 s",
        },
        inset: (76, 24),
    };
    let layout = (cases.len().max(1), 1);
    super::draw_portraits(area, layout, &portraits, &bar)
}

/// How closely the two models' ε̇ agree in one case.
struct Agreement {
    /// The largest |ε̇_full − ε̇_hand-written|, rad/s.
    max_diff: f64,
    /// The first time they differ by more than [`AGREE`], s.
    first_apart: Option<f64>,
}

impl Agreement {
    fn of(c: &ValidationCase) -> Agreement {
        let diff: Vec<f64> = c
            .full
            .eps_dot
            .iter()
            .zip(&c.handwritten.eps_dot)
            .map(|(a, b)| (a - b).abs())
            .collect();
        Agreement {
            max_diff: diff.iter().fold(0.0f64, |m, d| m.max(*d)),
            first_apart: diff.iter().position(|d| *d > AGREE).map(|k| c.full.t[k]),
        }
    }

    fn text(&self) -> String {
        match self.first_apart {
            None => format!(
                "full and hand-written agree to {:.1e} rad/s over the 140 s",
                self.max_diff
            ),
            Some(t) => format!(
                "full and hand-written agree to 1e-6 rad/s until t = {} s, then drift apart \
                 (largest difference {} rad/s), as rounding differences grow in a chaotic \
                 response",
                draw::num(t),
                draw::num(self.max_diff)
            ),
        }
    }
}

/// One case in words: its steady state, when it locks into rotation, its power, how the
/// models agree.
fn case_sentence(c: &ValidationCase, agreement: &Agreement) -> String {
    let r = &c.pick.report;
    let settles = if r.rotation {
        format!(
            " (in rotation from t = {} s of the 140 s run)",
            draw::num(last_sign_change(&c.full))
        )
    } else {
        String::new()
    };
    format!(
        "c_PTO = {} N m s/rad ({}): steady state {}{settles}, mean power {} W; {}.",
        draw::num(r.c_pto),
        c.pick.label,
        classes::regime_text(r),
        draw::num(r.mean_power_w),
        agreement.text()
    )
}

/// `The sweep behind the choice (…): 5 chaotic, 2 rotating, 14 periodic oscillations of
/// 21 values.`
fn sweep_sentence(data: &ValidationData) -> String {
    let sweep = &data.sweep;
    let n_chaotic = sweep.iter().filter(|r| r.chaotic).count();
    let n_rot = sweep.iter().filter(|r| r.rotation).count();
    let n_osc = sweep
        .iter()
        .filter(|r| !r.rotation && r.branches.is_some())
        .count();
    format!(
        "The sweep behind the choice (c_PTO = 0 … {} every {} N m s/rad, steady state after \
         {} periods): {n_chaotic} chaotic, {n_rot} rotating, {n_osc} periodic oscillations \
         of {} values.",
        draw::num(data.c_max),
        draw::num(data.c_step),
        data.transient_periods,
        sweep.len()
    )
}

/// The report: what was found and how closely the models agree, each case, the sweep;
/// the verdict is the figure's.
pub(super) fn report(data: &ValidationData) -> FigureReport {
    let v = data.figure;
    let agreements: Vec<Agreement> = data.cases.iter().map(Agreement::of).collect();
    let max_diff_periodic = data
        .cases
        .iter()
        .zip(&agreements)
        .filter(|(c, _)| c.pick.report.branches.is_some())
        .fold(0.0f64, |m, (_, a)| m.max(a.max_diff));
    let labels: Vec<&str> = data.cases.iter().map(|c| c.pick.label).collect();
    let mut ours = vec![format!(
        "Ours compares the generated full model with the independent hand-written one (the \
         paper: its analytical model with Simscape). Regimes found and shown: {}. Largest \
         |ε̇_full − ε̇_hand-written| in the periodic runs: {:.1e} rad/s.",
        labels.join(", "),
        max_diff_periodic
    )];
    ours.extend(
        data.cases
            .iter()
            .zip(&agreements)
            .map(|(c, a)| case_sentence(c, a)),
    );
    ours.push(sweep_sentence(data));
    FigureReport::new(v.number, v.title, v.paper, ours, (v.verdict)(data)).with_steady_states(
        format!(
            "T = 2π s, {}, c_PTO = 0 … {}",
            excitation(v),
            draw::num(data.c_max)
        ),
        data.sweep.clone(),
    )
}

/// Fig. 4's verdict: all three regimes found, and the models agree to [`AGREE`] over the
/// whole run in every case that is not chaotic.
fn verdict_fig4(data: &ValidationData) -> Verdict {
    Verdict::from_checks(&[
        data.cases.len() == 3,
        data.cases.iter().all(|c| {
            c.pick.report.chaotic
                || c.full
                    .eps_dot
                    .iter()
                    .zip(&c.handwritten.eps_dot)
                    .all(|(a, b)| (a - b).abs() < AGREE)
        }),
    ])
}

/// Fig. 4's choice: the smallest chaotic c_PTO > 0 (else 0), the periodic rotation that
/// settles into rotation soonest from rest (`lock(c)`: the last time ε̇ changes sign in
/// the 140 s run; ties to the larger mean power), and the most stable (most negative λ)
/// periodic oscillation with at least a quarter of that rotation's power.
pub(super) fn pick_fig4(sweep: &[RegimeReport], lock: &dyn Fn(f64) -> f64) -> Vec<Pick> {
    let mut out = Vec::new();
    let chaotic = sweep
        .iter()
        .find(|r| r.chaotic && r.c_pto > 0.0)
        .or_else(|| sweep.iter().find(|r| r.chaotic));
    if let Some(r) = chaotic {
        out.push(Pick {
            label: "chaotic",
            report: r.clone(),
        });
    }
    let rotation = sweep
        .iter()
        .filter(|r| r.rotation && r.branches.is_some())
        .map(|r| (lock(r.c_pto), r))
        .min_by(|a, b| {
            a.0.total_cmp(&b.0)
                .then(b.1.mean_power_w.total_cmp(&a.1.mean_power_w))
        })
        .map(|x| x.1);
    let p_ref = rotation.map_or(0.0, |r| r.mean_power_w);
    if let Some(r) = rotation {
        out.push(Pick {
            label: "rotational",
            report: r.clone(),
        });
    }
    let lam = |r: &RegimeReport| r.lyapunov_per_s.unwrap_or(0.0);
    let osc = sweep
        .iter()
        .filter(|r| !r.rotation && r.branches.is_some() && r.mean_power_w >= 0.25 * p_ref)
        .min_by(|a, b| lam(a).total_cmp(&lam(b)))
        .or_else(|| sweep.iter().find(|r| !r.rotation && r.branches.is_some()));
    if let Some(r) = osc {
        out.push(Pick {
            label: "oscillatory",
            report: r.clone(),
        });
    }
    out
}

#[cfg(test)]
pub(super) mod tests {
    use super::super::test_data::regime;
    use super::*;

    /// A 140 s run every second whose ε̇ is `v(t)`.
    pub fn run(v: impl Fn(f64) -> f64) -> Trace {
        let t: Vec<f64> = (0..=140).map(f64::from).collect();
        Trace {
            eps: vec![0.0; t.len()],
            eps_dot: t.iter().map(|&t| v(t)).collect(),
            c: vec![1000.0; t.len()],
            t,
            ..Trace::default()
        }
    }

    /// A case of `report` with both models' ε̇ given.
    pub fn case(
        label: &'static str,
        report: RegimeReport,
        full: impl Fn(f64) -> f64,
        hw: impl Fn(f64) -> f64,
    ) -> ValidationCase {
        ValidationCase {
            pick: Pick { label, report },
            full: run(full),
            handwritten: run(hw),
        }
    }

    pub fn data(figure: &'static Validation, cases: Vec<ValidationCase>) -> ValidationData {
        ValidationData {
            figure,
            sweep: cases.iter().map(|c| c.pick.report.clone()).collect(),
            cases,
            c_max: 20_000.0,
            c_step: 1000.0,
            transient_periods: 100,
        }
    }

    fn sweep() -> Vec<RegimeReport> {
        vec![
            regime(0.0, None, false, 0.0, 0.3),
            regime(1000.0, None, false, 2000.0, 0.2),
            regime(2000.0, Some(1), false, 1000.0, -0.3),
            regime(3000.0, Some(1), false, 5000.0, -0.2),
            regime(4000.0, Some(1), true, 6000.0, -0.1),
            regime(5000.0, Some(1), true, 7000.0, -0.1),
            regime(6000.0, Some(2), false, 500.0, -0.9),
        ]
    }

    fn picked(p: &[Pick]) -> Vec<(&str, f64)> {
        p.iter().map(|p| (p.label, p.report.c_pto)).collect()
    }

    #[test]
    fn fig4_picks_chaos_the_soonest_rotation_and_a_stable_strong_oscillation() {
        let lock = |c: f64| if c == 4000.0 { 25.0 } else { 30.0 };
        assert_eq!(
            picked(&pick_fig4(&sweep(), &lock)),
            [
                ("chaotic", 1000.0),
                ("rotational", 4000.0),
                ("oscillatory", 3000.0)
            ]
        );
        // Equal locking times: the larger power.
        let p = pick_fig4(&sweep(), &|_| 30.0);
        assert_eq!(picked(&p)[1], ("rotational", 5000.0));
    }

    #[test]
    fn fig4_picks_fall_back() {
        // No chaos above 0: c_PTO = 0; no oscillation strong enough: the first one.
        let mut s = sweep();
        s[1] = regime(1000.0, Some(3), false, 10.0, -0.1);
        s[3].mean_power_w = 100.0;
        assert_eq!(
            picked(&pick_fig4(&s, &|_| 1.0)),
            [
                ("chaotic", 0.0),
                ("rotational", 5000.0),
                ("oscillatory", 1000.0)
            ]
        );
        // No rotation: two picks; the oscillation is the most stable of all.
        let s: Vec<RegimeReport> = sweep().into_iter().filter(|r| !r.rotation).collect();
        assert_eq!(
            picked(&pick_fig4(&s, &|_| 1.0)),
            [("chaotic", 1000.0), ("oscillatory", 6000.0)]
        );
    }

    fn paper_cases(hw_offset: f64) -> Vec<ValidationCase> {
        vec![
            case(
                "chaotic",
                regime(1000.0, None, false, 1961.0, 0.196),
                |t| t.sin(),
                |t| {
                    if t < 60.0 { t.sin() } else { 0.0 }
                },
            ),
            case(
                "rotational",
                regime(4000.0, Some(1), true, 6233.0, -0.082),
                |t| if t < 25.0 { -1.0 } else { 1.0 },
                |t| if t < 25.0 { -1.0 } else { 1.0 },
            ),
            case(
                "oscillatory",
                regime(3000.0, Some(1), false, 5175.0, -0.198),
                |t| (0.5 * t).cos(),
                move |t| (0.5 * t).cos() + hw_offset,
            ),
        ]
    }

    #[test]
    fn fig4_agrees_when_all_regimes_are_found_and_the_models_agree() {
        let r = report(&data(&FIG4, paper_cases(0.0)));
        assert_eq!(r.verdict, Verdict::Agrees);
        assert_eq!(r.number, 4);
        assert_eq!(r.file, "fig04.png");
        assert_eq!(
            r.ours[0],
            "Ours compares the generated full model with the independent hand-written one (the \
             paper: its analytical model with Simscape). Regimes found and shown: chaotic, \
             rotational, oscillatory. Largest |ε̇_full − ε̇_hand-written| in the periodic runs: \
             0.0e0 rad/s."
        );
        assert!(
            r.ours[1].ends_with(
                "full and hand-written agree to 1e-6 rad/s until t = 60 s, then drift apart \
                 (largest difference 0.9995 rad/s), as rounding differences grow in a chaotic \
                 response."
            ),
            "{}",
            r.ours[1]
        );
        assert_eq!(
            r.ours[2],
            "c_PTO = 4000 N m s/rad (rotational): steady state period 1 (1 branch of ε̇_a), \
             rotation, λ = -0.082/s (in rotation from t = 24 s of the 140 s run), mean power \
             6233 W; full and hand-written agree to 0.0e0 rad/s over the 140 s."
        );
        assert_eq!(
            r.ours[4],
            "The sweep behind the choice (c_PTO = 0 … 20000 every 1000 N m s/rad, steady state \
             after 100 periods): 1 chaotic, 1 rotating, 1 periodic oscillations of 3 values."
        );
        assert_eq!(
            r.steady_states[0].0,
            "T = 2π s, 8° pitch, c_PTO = 0 … 20000"
        );
    }

    #[test]
    fn fig4_is_partly_when_the_models_differ_and_differs_with_a_regime_missing_too() {
        let r = report(&data(&FIG4, paper_cases(1e-3)));
        assert_eq!(r.verdict, Verdict::Partly);
        assert!(
            r.ours[0].ends_with("in the periodic runs: 1.0e-3 rad/s."),
            "{}",
            r.ours[0]
        );
        let mut cases = paper_cases(1e-3);
        cases.remove(1);
        assert_eq!(report(&data(&FIG4, cases)).verdict, Verdict::Differs);
    }
}
