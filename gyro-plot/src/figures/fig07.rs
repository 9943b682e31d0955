//! Fig. 7: ε̇(t) under 8° pitch at 0.1, 0.2 and 0.3 Hz, c_PTO = 0, from rest, with
//! alternate forcing periods shaded; the steady regime of each (and of 0.31 Hz, just
//! above) from `regime`, and how many periods the response takes to settle.

use std::path::Path;

use plotters::prelude::*;
use rayon::prelude::*;

use super::classes;
use super::runs::{self, Trace, TraceOptions};
use super::{FigureError, FigureReport, STYLE, Settings, SharedData, Verdict, study_failed};
use crate::draw::{self, Area, DrawResult};
use crate::studies::attractors::{self as attractors_plot, AttractorsPlot, Starts};
use gyro_engine::equations::{Equations, Jacobian};
use gyro_engine::excitation::Harmonic;
use gyro_engine::pto::PtoLaw;
use gyro_engine::studies::attractors::converged_steady_state;
use gyro_engine::studies::regime::SteadyState;
use gyro_engine::studies::{
    Census, RegimeOptions, RegimeReport, StudyError, census, grid_states, regime,
};

/// The time shown from rest, s.
const SHOWN: f64 = 120.0;
/// The frequencies shown, Hz.
const FREQS: [f64; 3] = [0.1, 0.2, 0.3];
/// Checked as well: just above 0.3 Hz.
const EXTRA: f64 = 0.31;

const TITLE: &str = "dε/dt(t) at 0.1, 0.2, 0.3 Hz, 8°, c_PTO = 0";
const PAPER: &str = "\"A periodic response is reached in the top and bottom time traces, \
    while the response at 0.2 Hz seems to be chaotic … highlighting the single (top) or \
    double (bottom) periodicity … the transient response seems relatively short: about 2 \
    excitation periods for the 0.1 Hz time trace, about 6 excitation periods for the 0.3 Hz, \
    and lower than 20 s in general.\"";

/// One forcing frequency of Fig. 7.
pub(super) struct Fig07Case {
    /// The forcing frequency, Hz.
    pub frequency_hz: f64,
    /// The steady state (8° pitch, c_PTO = 0).
    pub regime: RegimeReport,
    /// Forcing periods from rest before ε̇_m repeats with the steady state's period
    /// (`None`: not periodic, or never within the run).
    pub settling_periods: Option<usize>,
    /// For an even period N ≥ 4: the largest difference between ε̇_m values N/2 periods
    /// apart over the steady window, as a fraction of max |ε̇_m| (near 0: looks like
    /// period N/2).
    pub half_period_split: Option<f64>,
    /// The first [`SHOWN`] s from rest, every 0.02 s.
    pub shown: Trace,
}

/// The PNG of the basins at 0.3 Hz (beside `fig07.png`).
pub(super) const BASINS_FILE: &str = "fig07-basins.png";
/// The forcing frequency of the basins, Hz.
const BASINS_HZ: f64 = 0.3;
/// The tight tolerance of the run from rest that finds the paper's orbit (the issue's:
/// at rtol ≤ 1e-11 a run from rest reaches period 2, at 1e-9 period 4).
const TIGHT: f64 = 1e-11;

/// The coexisting attractors at 0.3 Hz and their basins, and which of them a run from
/// rest reaches.
pub(super) struct Fig07Basins {
    /// The census over the grid of initial states.
    pub census: Census,
    /// Cells per side of the grid.
    pub cells: usize,
    /// The figures' tolerance.
    pub rtol: f64,
    /// The picture's data.
    pub plot: AttractorsPlot,
    /// The attractor a run from rest reaches at the figures' tolerance, if it is one of
    /// the census's.
    pub from_rest: Option<usize>,
    /// The steady state from rest at [`TIGHT`] (its periodic orbit converged), and its
    /// attractor in the census.
    pub from_rest_tight: (SteadyState, Option<usize>),
}

/// What Fig. 7 shows: the cases at [`FREQS`] and [`EXTRA`], in that order, and the basins
/// at 0.3 Hz.
pub(super) struct Fig07Data {
    /// The cases (the first three are drawn).
    pub cases: Vec<Fig07Case>,
    /// The 0.3 Hz basins (`None` in the reports' tests).
    pub basins: Option<Fig07Basins>,
}

/// The steady state, the settling and the first seconds of every case, in parallel; and
/// the basins.
pub(super) fn compute(shared: &SharedData) -> Result<Fig07Data, FigureError> {
    let freqs: Vec<f64> = FREQS.iter().copied().chain([EXTRA]).collect();
    let (cases, basins) = rayon::join(
        || {
            freqs
                .par_iter()
                .map(|&f| case(&shared.full, &shared.jacobian, &shared.settings, f))
                .collect::<Result<Vec<_>, StudyError>>()
        },
        || basins(shared),
    );
    Ok(Fig07Data {
        cases: cases.map_err(study_failed(7))?,
        basins: Some(basins.map_err(study_failed(7))?),
    })
}

/// The census of the 0.3 Hz case over a grid of `basin_cells`² initial states (ε0 in
/// [−π, π), ε̇0 in [−3, 3) rad/s), and the runs from rest at both tolerances.
fn basins(shared: &SharedData) -> Result<Fig07Basins, StudyError> {
    let s = &shared.settings;
    let exc = Harmonic::from_degrees([0.0, 8.0, 0.0], 1.0 / BASINS_HZ)?;
    let ranges = ((-std::f64::consts::PI, std::f64::consts::PI), (-3.0, 3.0));
    let n = s.basin_cells;
    let states = grid_states(n, n, ranges.0, ranges.1);
    let (full, jac) = (&shared.full, Some(&shared.jacobian));
    // Its own progress would reset the figures' bar: none.
    let census = census(full, jac, &exc, 0.0, &states, &s.regime, &())?;
    let starts = Starts::Grid {
        nx: n,
        ny: n,
        labels: census.labels.clone(),
    };
    let plot = attractors_plot::compute(full, &exc, 0.0, &s.regime, &census, starts, ranges)?;
    let at = |tol: f64| {
        let o = RegimeOptions {
            rtol: tol,
            atol: tol,
            lyapunov_periods: 0,
            ..s.regime
        };
        converged_steady_state(full, jac, &exc, 0.0, &o).map(|(st, _)| st)
    };
    let rest = at(s.regime.rtol)?;
    let tight = at(TIGHT)?;
    Ok(Fig07Basins {
        from_rest: census.find(&rest),
        from_rest_tight: (tight.clone(), census.find(&tight)),
        census,
        cells: n,
        rtol: s.regime.rtol,
        plot,
    })
}

fn case(
    full: &Equations,
    jacobian: &Jacobian,
    s: &Settings,
    f: f64,
) -> Result<Fig07Case, StudyError> {
    let exc = Harmonic::from_degrees([0.0, 8.0, 0.0], 1.0 / f)?;
    let r = regime(full, Some(jacobian), &exc, 0.0, &s.regime)?;
    let periods = s.regime.transient_periods + s.regime.window_periods;
    let long = runs::trace(
        full,
        &exc,
        PtoLaw::Constant(0.0),
        &TraceOptions::new(periods as f64 / f, 0.0),
    )?;
    let strobe: Vec<f64> = long.strobe.iter().map(|x| x.eps_dot).collect();
    let settle = r.branches.and_then(|n| runs::settling_periods(&strobe, n));
    let half_split = r.branches.filter(|n| n % 2 == 0 && *n >= 4).map(|n| {
        let w = &strobe[strobe.len().saturating_sub(s.regime.window_periods + 1)..];
        let scale = w.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1e-300);
        w.windows(n / 2 + 1)
            .fold(0.0f64, |m, x| m.max((x[n / 2] - x[0]).abs()))
            / scale
    });
    let shown = runs::trace(
        full,
        &exc,
        PtoLaw::Constant(0.0),
        &TraceOptions::new(SHOWN, 0.02),
    )?;
    Ok(Fig07Case {
        frequency_hz: f,
        regime: r,
        settling_periods: settle,
        half_period_split: half_split,
        shown,
    })
}

/// Draws the figure into `path`: one row per frequency of [`FREQS`]; and the basins
/// into [`BASINS_FILE`] beside it.
pub(super) fn draw(data: &Fig07Data, path: &Path) -> Result<(), FigureError> {
    super::write_png(
        path,
        (1600, 1000),
        "Fig. 7 — free response dε/dt(t) to 8° harmonic pitch at 0.1, 0.2 and 0.3 Hz",
        "c_PTO = 0, from rest (ε = dε/dt = 0). Alternate forcing periods shaded; red dots: \
         dε/dt at each pitch maximum (once per period). Regime: steady state after 100 periods.",
        |body| draw::grid(body, (3, 1), &data.cases, draw_case),
    )?;
    if let Some(b) = &data.basins {
        draw_basins(b, &path.with_file_name(BASINS_FILE))?;
    }
    Ok(())
}

/// The basins of the 0.3 Hz attractors and their portraits (`gyro-sim basins`' plot).
fn draw_basins(b: &Fig07Basins, path: &Path) -> Result<(), FigureError> {
    super::write_png(
        path,
        attractors_plot::SIZE,
        "Fig. 7 (0.3 Hz) — coexisting attractors at 8° harmonic pitch, c_PTO = 0, and their basins",
        &format!(
            "{} attractors over {n} × {n} initial states (ε0, dε/dt0): each cell the steady state \
             from its centre after 100 forcing periods, periodic orbits converged by shooting; \
             right: each attractor's phase portrait, black: dε/dt at the pitch maxima.",
            b.census.attractors.len(),
            n = b.cells
        ),
        |body| attractors_plot::draw_body(body, &b.plot),
    )
}

/// A row's caption: `0.3 Hz (T = 3.333 s): period 4, λ = … (≈ period 2: …), settled …`.
fn caption(c: &Fig07Case) -> String {
    let settle_txt = match c.settling_periods {
        Some(k) => format!(", settled after {k} periods"),
        None => String::new(),
    };
    let looks = match (c.half_period_split, c.regime.branches) {
        (Some(x), Some(n)) if x < 0.05 => format!(
            " (≈ period {}: points {} periods apart within {:.1} %)",
            n / 2,
            n / 2,
            100.0 * x
        ),
        _ => String::new(),
    };
    format!(
        "{} Hz (T = {} s): {}{looks}{settle_txt}",
        draw::num(c.frequency_hz),
        draw::num(1.0 / c.frequency_hz),
        short_regime(&c.regime)
    )
}

fn draw_case(area: &Area<'_>, c: &Fig07Case) -> DrawResult {
    let (tr, period) = (&c.shown, 1.0 / c.frequency_hz);
    let cap = caption(c);
    let y = STYLE.padded(tr.eps_dot.iter().copied(), true);
    let style = STYLE.label_areas(50, 80);
    let mut ch = super::time_chart(area, &cap, SHOWN, y, "dε/dt (rad/s)", &style)?;
    let mut k = 1;
    while (k as f64) * period < SHOWN {
        let a = k as f64 * period;
        draw::shade_x(
            &mut ch,
            a,
            (a + period).min(SHOWN),
            draw::PERIOD_SHADE.mix(0.7),
        )?;
        k += 2;
    }
    ch.draw_series(LineSeries::new(
        tr.t.iter().copied().zip(tr.eps_dot.iter().copied()),
        draw::BLUE.stroke_width(2),
    ))?;
    draw::dots(
        &mut ch,
        tr.strobe
            .iter()
            .filter(|x| x.t <= SHOWN)
            .map(|x| (x.t, x.eps_dot)),
        draw::RED.to_rgba(),
        4,
    )
}

/// One case in words: its regime, when ε̇_m repeats, how close to half its period.
fn case_sentence(c: &Fig07Case) -> String {
    let (f, r) = (c.frequency_hz, &c.regime);
    let settle_txt = match c.settling_periods {
        Some(k) => format!(
            "; ε̇_m repeats (0.5 %) after {k} forcing periods ({} s)",
            draw::num(k as f64 / f)
        ),
        None => String::new(),
    };
    let split_txt = match (c.half_period_split, r.branches) {
        (Some(x), Some(n)) => format!(
            "; points {} periods apart differ by up to {:.1} % of max|ε̇_m|{}",
            n / 2,
            100.0 * x,
            if x < 0.05 {
                format!(", so by eye it is period {}", n / 2)
            } else {
                String::new()
            }
        ),
        _ => String::new(),
    };
    format!(
        "{} Hz: {}{settle_txt}{split_txt}.",
        draw::num(f),
        classes::regime_text(r)
    )
}

/// The report: each case in words, then ours against the paper's periodicities (period
/// 1 at 0.1 Hz, chaos at 0.2 Hz, period 2 at 0.3 Hz), which make the verdict.
pub(super) fn report(data: &Fig07Data) -> FigureReport {
    let mut ours: Vec<String> = data.cases.iter().map(case_sentence).collect();
    let basins = data.basins.as_ref().map(basins_sentences);
    let get = |f: f64| {
        data.cases
            .iter()
            .find(|c| (c.frequency_hz - f).abs() < 1e-12)
            .map(|c| &c.regime)
    };
    let b = |f: f64| get(f).and_then(|r| r.branches);
    let checks = [
        b(0.1) == Some(1),
        get(0.2).is_some_and(|r| r.chaotic),
        b(0.3) == Some(2),
    ];
    ours.push(format!(
        "Paper vs ours: 0.1 Hz {} (paper: period 1), 0.2 Hz {} (paper: chaotic), 0.3 Hz {} \
         (paper: period 2); at {EXTRA} Hz ours is {}. Ours at 0.3 Hz sits just above the \
         chaotic band, where the period-2 branch of 0.31 Hz has doubled once more; the \
         paper's l_p and r0 are not stated, so its boundaries may sit a little elsewhere.",
        period_text(b(0.1), get(0.1)),
        period_text(b(0.2), get(0.2)),
        period_text(b(0.3), get(0.3)),
        period_text(b(EXTRA), get(EXTRA)),
    ));
    let mut checks = checks.to_vec();
    if let Some((sentences, paper_orbit_found)) = basins {
        ours.extend(sentences);
        checks.push(paper_orbit_found);
    }
    FigureReport::new(7, TITLE, PAPER, ours, Verdict::from_checks(&checks)).with_steady_states(
        "8° pitch, c_PTO = 0, at 0.1, 0.2, 0.3 and 0.31 Hz".to_owned(),
        data.cases.iter().map(|c| c.regime.clone()).collect(),
    )
}

/// The basins in words — each attractor with its basin, the one reached from rest at
/// each tolerance — and whether the paper's period 2 is the one reached from rest at the
/// tight tolerance and an attractor of the census.
fn basins_sentences(b: &Fig07Basins) -> (Vec<String>, bool) {
    let n = b.cells * b.cells;
    let list: Vec<String> = b
        .census
        .attractors
        .iter()
        .enumerate()
        .map(|(k, a)| {
            let strobe: Vec<String> = a.eps_dot_strobe.iter().map(|v| format!("{v:.3}")).collect();
            let mu = match (&a.floquet_multipliers, a.branches) {
                (Some(m), _) => format!(", |μ|max {:.3}", m[0][0].hypot(m[0][1])),
                (None, Some(_)) => ", not confirmed by shooting".to_owned(),
                (None, None) => String::new(),
            };
            format!(
                "{} {} ({}{mu}), {} ({} of {n})",
                attractors_plot::name(k),
                a.words(),
                if a.branches.is_some() {
                    format!("ε̇_m {} rad/s", strobe.join(", "))
                } else {
                    format!("ε̇_m in [{}] rad/s", strobe.join(", "))
                },
                attractors_plot::percent(a.basin_fraction),
                a.samples
            )
        })
        .collect();
    let first = format!(
        "Coexisting attractors at {BASINS_HZ} Hz, 8°, c_PTO = 0 ({BASINS_FILE}: {} × {} initial \
         states ε0 in [−π, π), ε̇0 in [−3, 3) rad/s, basin fractions of the grid): {}.",
        b.cells,
        b.cells,
        list.join("; ")
    );
    let which = |k: Option<usize>| {
        k.map_or("no attractor of the census".to_owned(), |k| {
            let a = &b.census.attractors[k];
            format!(
                "{} ({}, basin {})",
                attractors_plot::name(k),
                a.words(),
                attractors_plot::percent(a.basin_fraction)
            )
        })
    };
    let (tight, tight_k) = &b.from_rest_tight;
    let tight_period = tight.summary.branches.branches();
    let strobe: Vec<String> = tight
        .strobe
        .iter()
        .take(tight_period.unwrap_or(2))
        .map(|v| format!("{v:.3}"))
        .collect();
    let paper = tight_period == Some(2) && tight_k.is_some();
    let tight_text = match tight_k {
        Some(_) => which(*tight_k),
        None => format!("{} (ε̇_m {} rad/s)", which(None), strobe.join(", ")),
    };
    let second = format!(
        "Which one the paper saw: from rest, ours settles at rtol = atol = {:e} on {} and at \
         {TIGHT:e} on {tight_text}{}{}.",
        b.rtol,
        which(b.from_rest),
        if paper {
            ", the paper's period 2"
        } else {
            ", not the paper's period 2"
        },
        if b.from_rest != *tight_k {
            ": the tolerance alone picks the attractor reached from rest"
        } else {
            ""
        }
    );
    (vec![first, second], paper)
}

/// `period 2, λ = -0.031/s`, `chaotic (> 16 branches), λ = …`.
fn short_regime(r: &RegimeReport) -> String {
    let kind = match r.branches {
        Some(n) => format!("period {n}"),
        None if r.chaotic => "chaotic (> 16 branches)".to_owned(),
        None => "undetermined".to_owned(),
    };
    let lam = r
        .lyapunov_per_s
        .map_or(String::new(), |l| format!(", λ = {l:+.3}/s"));
    kind + &lam
}

/// `period N`, `chaotic` or `undetermined`.
fn period_text(b: Option<usize>, r: Option<&RegimeReport>) -> String {
    match (b, r) {
        (Some(n), _) => format!("period {n}"),
        (None, Some(r)) if r.chaotic => "chaotic".to_owned(),
        _ => "undetermined".to_owned(),
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_data::regime;
    use super::*;
    use gyro_engine::studies::Attractor;

    fn case(
        f: f64,
        branches: Option<usize>,
        settle: Option<usize>,
        split: Option<f64>,
    ) -> Fig07Case {
        Fig07Case {
            frequency_hz: f,
            regime: regime(
                0.0,
                branches,
                false,
                0.0,
                if branches.is_some() { -0.1 } else { 0.2 },
            ),
            settling_periods: settle,
            half_period_split: split,
            shown: Trace::default(),
        }
    }

    fn data(at_03: Option<usize>, split: Option<f64>) -> Fig07Data {
        Fig07Data {
            basins: None,
            cases: vec![
                case(0.1, Some(1), Some(3), None),
                case(0.2, None, None, None),
                case(0.3, at_03, None, split),
                case(EXTRA, Some(2), Some(12), None),
            ],
        }
    }

    #[test]
    fn the_paper_periodicities_agree() {
        let r = report(&data(Some(2), None));
        assert_eq!(r.verdict, Verdict::Agrees);
        assert_eq!(r.ours.len(), 5);
        assert_eq!(
            r.ours[0],
            "0.1 Hz: period 1 (1 branch of ε̇_a), oscillation, λ = -0.100/s; ε̇_m repeats \
             (0.5 %) after 3 forcing periods (30 s)."
        );
        assert!(r.ours[1].starts_with("0.2 Hz: chaotic (> 16 branches), oscillation"));
        assert!(r.ours[4].starts_with(
            "Paper vs ours: 0.1 Hz period 1 (paper: period 1), 0.2 Hz chaotic (paper: \
             chaotic), 0.3 Hz period 2 (paper: period 2); at 0.31 Hz ours is period 2."
        ));
        assert_eq!(r.steady_states.len(), 1);
        assert_eq!(r.steady_states[0].1.len(), 4);
    }

    #[test]
    fn period_4_at_03_hz_is_partly_and_said_to_look_like_2() {
        let r = report(&data(Some(4), Some(0.01)));
        assert_eq!(r.verdict, Verdict::Partly);
        assert!(
            r.ours[2].ends_with(
                "; points 2 periods apart differ by up to 1.0 % of max|ε̇_m|, so by eye it \
                 is period 2."
            ),
            "{}",
            r.ours[2]
        );
        assert!(r.ours[4].contains("0.3 Hz period 4 (paper: period 2)"));
        let c = case(0.3, Some(4), Some(40), Some(0.01));
        assert_eq!(
            caption(&c),
            "0.3 Hz (T = 3.333 s): period 4, λ = -0.100/s (≈ period 2: points 2 periods \
             apart within 1.0 %), settled after 40 periods"
        );
    }

    fn attractor(branches: usize, strobe: Vec<f64>, samples: usize) -> Attractor {
        Attractor {
            branches: Some(branches),
            chaotic: false,
            classification: "periodic",
            rotation: false,
            rotation_direction: "none",
            basin_fraction: samples as f64 / 64.0,
            samples,
            mean_power_w: 0.0,
            eps_dot_strobe: strobe,
            lyapunov_per_s: Some(-0.1),
            floquet_multipliers: Some(vec![[0.17, 0.0], [0.01, 0.0]]),
            initial_state: [0.0, 0.0],
        }
    }

    fn steady(branches: usize, strobe: Vec<f64>) -> SteadyState {
        use gyro_engine::analysis::{BranchCount, WindowSummary};
        SteadyState {
            summary: WindowSummary {
                t_start: 0.0,
                t_end: 1.0,
                t_centre: 0.5,
                forcing_period: 1.0,
                frequency_hz: 1.0,
                c_pto: 0.0,
                branches: BranchCount::Periodic(branches),
                branches_amplitude: BranchCount::Periodic(branches),
                rotation: false,
                mean_power_w: 0.0,
                max_power_w: 0.0,
                eps_dot_amplitude_max: None,
                eps_bar_mean: None,
                eps_dot_min: -1.0,
                eps_dot_max: 1.0,
                extremes: 2,
                strobe_samples: 2,
            },
            strobe,
            start_state: [0.0, 0.0],
            window: [0.0, 1.0],
        }
    }

    /// An 8 × 8 grid: a period 4 (40 cells), the paper's period 2 (24): from rest the
    /// figures' tolerance reaches the first, the tight one the second.
    fn basins(tight_found: bool) -> Fig07Basins {
        let census = Census {
            initial_states: vec![[0.0, 0.0]; 64],
            labels: vec![0; 64],
            attractors: vec![
                attractor(4, vec![3.32, -2.138, 3.231, -2.103], 40),
                attractor(2, vec![1.744, -1.279], 24),
            ],
        };
        let tight = steady(2, vec![1.744, -1.279]);
        Fig07Basins {
            plot: AttractorsPlot {
                starts: Starts::Grid {
                    nx: 8,
                    ny: 8,
                    labels: vec![0; 64],
                },
                eps0_range: (-3.0, 3.0),
                eps_dot0_range: (-3.0, 3.0),
                legend: Vec::new(),
                portraits: Vec::new(),
            },
            from_rest: Some(0),
            from_rest_tight: (tight, tight_found.then_some(1)),
            census,
            cells: 8,
            rtol: 1e-9,
        }
    }

    #[test]
    fn the_basins_and_the_orbit_the_paper_saw() {
        let mut d = data(Some(4), Some(0.01));
        d.basins = Some(basins(true));
        let r = report(&d);
        assert_eq!(r.verdict, Verdict::Partly, "period 4 from rest at 1e-9");
        assert_eq!(
            r.ours[5],
            "Coexisting attractors at 0.3 Hz, 8°, c_PTO = 0 (fig07-basins.png: 8 × 8 initial \
             states ε0 in [−π, π), ε̇0 in [−3, 3) rad/s, basin fractions of the grid): A1 \
             period 4, oscillation (ε̇_m 3.320, -2.138, 3.231, -2.103 rad/s, |μ|max 0.170), \
             62.5 % (40 of 64); A2 period 2, oscillation (ε̇_m 1.744, -1.279 rad/s, |μ|max \
             0.170), 37.5 % (24 of 64)."
        );
        assert_eq!(
            r.ours[6],
            "Which one the paper saw: from rest, ours settles at rtol = atol = 1e-9 on A1 \
             (period 4, oscillation, basin 62.5 %) and at 1e-11 on A2 (period 2, oscillation, \
             basin 37.5 %), the paper's period 2: the tolerance alone picks the attractor \
             reached from rest."
        );
        let mut d = data(Some(2), None);
        d.basins = Some(basins(false));
        let r = report(&d);
        assert_eq!(
            r.verdict,
            Verdict::Partly,
            "the tight orbit is not in the census"
        );
        assert!(
            r.ours[6].contains("on no attractor of the census"),
            "{}",
            r.ours[6]
        );
    }

    #[test]
    fn nothing_like_the_paper_differs() {
        let d = Fig07Data {
            basins: None,
            cases: vec![
                case(0.1, None, None, None),
                case(0.2, Some(1), None, None),
                case(0.3, Some(1), None, None),
            ],
        };
        let r = report(&d);
        assert_eq!(r.verdict, Verdict::Differs);
        assert!(r.ours[3].contains("at 0.31 Hz ours is undetermined"));
    }
}
