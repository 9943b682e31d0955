//! The `README.md` of the figures directory, written from the figures' reports: a table
//! of verdicts, per figure the paper's words and ours, and how the branch counts compare
//! with Lyapunov exponents.

use std::fmt::Write as _;
use std::path::Path;

use gyro_engine::output::TempFile;
use gyro_engine::studies::RegimeReport;

use super::classes;
use super::{FigureError, FigureReport, Settings};
use crate::draw::num;

/// Writes `text` to `path` through a temporary file renamed when complete.
pub(super) fn write_text(path: &Path, text: &str) -> Result<(), FigureError> {
    let tmp = TempFile::new(path, ".tmp").map_err(|e| FigureError::io(path, e))?;
    std::fs::write(tmp.temp_path(), text).map_err(|e| FigureError::io(path, e))?;
    tmp.commit().map_err(|e| FigureError::io(path, e))
}

/// What the README says of the run besides the figures' reports.
pub(super) struct RunSummary<'a> {
    /// The settings of the run.
    pub settings: &'a Settings,
    /// The spec's pendulum arm l_p, m.
    pub arm_m: f64,
    /// The spec's gimbal offset r0, m.
    pub gimbal_offset_m: [f64; 3],
    /// The shared steady states at T = 5 s (Figs. 12–13).
    pub fixed_t5: &'a [RegimeReport],
    /// Wall time of the shared runs, s.
    pub shared_s: f64,
    /// Wall time of everything, s.
    pub total_s: f64,
    /// Rayon's threads.
    pub threads: usize,
}

/// The README of the figures directory.
pub(super) fn readme(run: &RunSummary<'_>, reports: &[FigureReport]) -> String {
    let mut out = introduction(run);
    out.push_str(&verdict_table(reports));
    for r in reports {
        out.push_str(&figure_section(r));
    }
    out.push_str(&lyapunov_note(run, reports));
    out
}

/// The title, how the page was made, the model and the settings.
fn introduction(run: &RunSummary<'_>) -> String {
    let s = run.settings;
    let (lp, r0) = (run.arm_m, run.gimbal_offset_m);
    let mut out = String::new();
    let mode = if s.quick {
        "`--quick` (coarse settings for CI; the numbers below are rough)"
    } else {
        "full (the paper's run lengths)"
    };
    let cmd = if s.quick {
        "cargo xtask figures --quick"
    } else {
        "cargo xtask figures"
    };
    let _ = writeln!(out, "# The paper's figures, regenerated\n");
    let _ = writeln!(
        out,
        "Written by `{cmd}` (which runs `gyro-sim figures --out-dir DIR{}`): every PNG \
         here and this page come from one run; nothing on this page is typed by hand \
         except the quotes from the paper. Mode: {mode}. Wall time: {} (shared runs {}; \
         {} rayon threads).\n",
        if s.quick { " --quick" } else { "" },
        secs(run.total_s),
        secs(run.shared_s),
        run.threads,
    );
    let _ = writeln!(
        out,
        "Model: the generated full equations of the default spec (`model-spec/specs/\
         horizontal-flywheel.toml`), DOP853 at rtol = atol = {:e}. The paper does not \
         state the pendulum arm nor the offset of the gimbal; the spec assumes \
         **l_p = {} m and r0 = [{}, {}, {}] m**, so boundaries between regimes may sit \
         elsewhere than in the paper. ε̄ is the mean of two consecutive extremes \
         (|p_k+1 + p_k|/2; the paper's text omits the ½). Branch counts use the paper's \
         0.5 % rule confirmed at 2N and 3N over a whole window (48 forcing periods along \
         chirps and in steady states), \"> 16\" = chaotic.\n",
        s.regime.rtol,
        num(lp),
        num(r0[0]),
        num(r0[1]),
        num(r0[2]),
    );
    let _ = writeln!(
        out,
        "Settings: chirps {} s over periods 3–15 s (frequency linear in time), up-chirp \
         amplitudes {}°; c_PTO ramps 0 → {} N m s/rad over {} forcing periods on periods \
         {} s × amplitudes {}° (Fig. 13: {} periods); fixed-c_PTO sweeps every {} N m s/rad \
         with {} transient + {} window periods (Lyapunov exponent over {} periods); the \
         0.3 Hz basins of Fig. 7 over {} × {} initial states.\n",
        num(s.chirp_duration),
        list(&s.chirp_amplitudes),
        num(s.c_max),
        s.ramp_cycles,
        list(&s.ramp_periods),
        list(&s.ramp_amplitudes),
        s.fig13_ramp_cycles,
        num(s.c_step),
        s.regime.transient_periods,
        s.regime.window_periods,
        s.regime.lyapunov_periods,
        s.basin_cells,
        s.basin_cells,
    );
    out
}

/// The table of figures, verdicts and times, and the note on Figs. 1–3.
fn verdict_table(reports: &[FigureReport]) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "| figure | what | verdict | time |\n|---|---|---|---:|"
    );
    for r in reports {
        let _ = writeln!(
            out,
            "| [Fig. {}](#fig-{}) | {} | {} | {} |",
            r.number,
            r.number,
            r.title,
            r.verdict,
            secs(r.seconds)
        );
    }
    let _ = writeln!(
        out,
        "\nFigs. 1–3 of the paper are drawings (the machine, its frames, the Simscape \
         block diagram) and have no data. At the end: [how the branch counts compare with \
         Lyapunov exponents](#lyapunov).\n"
    );
    out
}

/// One figure: its anchor, title, image, the paper's words and ours.
fn figure_section(r: &FigureReport) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "<a id=\"fig-{}\"></a>\n", r.number);
    let _ = writeln!(out, "## Fig. {} — {}\n", r.number, r.title);
    let _ = writeln!(out, "![Fig. {}]({})\n", r.number, r.file);
    for f in &r.extra_files {
        let _ = writeln!(out, "![Fig. {} ({f})]({f})\n", r.number);
    }
    let _ = writeln!(out, "**Paper:** {}\n", r.paper);
    let _ = writeln!(out, "**Ours** ({}):\n", r.verdict);
    for line in &r.ours {
        let _ = writeln!(out, "- {line}");
    }
    let _ = writeln!(out);
    out
}

/// The sets of steady states the figures classified: the shared T = 5 s sweep, then
/// each figure's, labelled.
fn steady_state_sets<'a>(
    run: &RunSummary<'a>,
    reports: &'a [FigureReport],
) -> Vec<(String, Vec<&'a RegimeReport>)> {
    let mut sets: Vec<(String, Vec<&RegimeReport>)> = vec![(
        format!(
            "T = 5 s, 8° pitch, c_PTO = 0 … {} (Figs. 12–13)",
            num(run.settings.c_max)
        ),
        run.fixed_t5.iter().collect(),
    )];
    for r in reports {
        for (label, states) in &r.steady_states {
            sets.push((
                format!("{label} (Fig. {})", r.number),
                states.iter().collect(),
            ));
        }
    }
    sets
}

/// How the branch-count and Lyapunov classifications compare on every steady state the
/// figures classified.
fn lyapunov_note(run: &RunSummary<'_>, reports: &[FigureReport]) -> String {
    let regime = &run.settings.regime;
    let mut out = String::new();
    let _ = writeln!(out, "<a id=\"lyapunov\"></a>\n");
    let _ = writeln!(out, "## Branch counts and Lyapunov exponents\n");
    let _ = writeln!(
        out,
        "The paper calls a response chaotic when its series has more than 16 branches and \
         notes that this is no rigorous test. Every steady state classified here (after {} \
         transient periods, branches over {} periods) also has its largest Lyapunov exponent \
         λ over {} periods (Benettin, from the variational equations of the generated \
         Jacobian). No period ≤ 16 in ε̇_m should mean λ > 0, a period λ < 0.\n",
        regime.transient_periods, regime.window_periods, regime.lyapunov_periods
    );
    let _ = writeln!(
        out,
        "| steady states | cases | no period ≤ 16 | λ > 0 | agree |"
    );
    let _ = writeln!(out, "|---|---:|---:|---:|---:|");
    let mut disagreements: Vec<(String, &RegimeReport)> = Vec::new();
    let (mut all, mut all_agree) = (0, 0);
    for (label, rows) in &steady_state_sets(run, reports) {
        let cmp = compare_lyapunov(rows);
        let _ = writeln!(
            out,
            "| {label} | {} | {} | {} | {} |",
            cmp.total, cmp.chaotic, cmp.positive, cmp.agree
        );
        all += cmp.total;
        all_agree += cmp.agree;
        disagreements.extend(cmp.disagreements.into_iter().map(|r| (label.clone(), r)));
    }
    let near = disagreements
        .iter()
        .filter(|(_, r)| r.lyapunov_per_s.is_some_and(|l| l.abs() < LYAPUNOV_NOISE))
        .count();
    let _ = writeln!(
        out,
        "\nIn all, the two agree on {all_agree} of {all} steady states ({:.0} %); of the {} \
         disagreements, {near} {} |λ| < {}/s.\n",
        100.0 * all_agree as f64 / all.max(1) as f64,
        disagreements.len(),
        if near == 1 { "has" } else { "have" },
        LYAPUNOV_NOISE
    );
    out.push_str(&disagreement_table(&disagreements));
    let _ = writeln!(
        out,
        "The branch test is the paper's and what the figures show; λ is the rigorous test. \
         |λ| below {}/s (over {} periods) is read as λ ≈ 0 here.",
        LYAPUNOV_NOISE, regime.lyapunov_periods
    );
    out
}

/// The steady states where branch counts and λ disagree, each with a reading (nothing if
/// there are none).
fn disagreement_table(disagreements: &[(String, &RegimeReport)]) -> String {
    let mut out = String::new();
    if disagreements.is_empty() {
        return out;
    }
    let _ = writeln!(
        out,
        "| case | c_PTO (N m s/rad) | period of ε̇_m | of ε̇_a | λ (1/s) | reading |"
    );
    let _ = writeln!(out, "|---|---:|---|---|---:|---|");
    for (label, r) in disagreements {
        let lam = r.lyapunov_per_s.unwrap_or(f64::NAN);
        let reading = if lam.abs() < LYAPUNOV_NOISE {
            "λ ≈ 0: at a bifurcation (a period doubling or the edge of a chaotic band)"
        } else if r.branches.is_some() {
            "λ > 0 although ε̇_m repeats within 0.5 % over the window: weak chaos that \
             the branch test takes for a long period"
        } else {
            "λ < 0 although no period ≤ 16 fits: a longer period, a quasi-periodic \
             response or a slow transient"
        };
        let _ = writeln!(
            out,
            "| {label} | {} | {} | {} | {:+.4} | {reading} |",
            num(r.c_pto),
            classes::branches_text(r.branches),
            classes::branches_text(r.branches_amplitude),
            lam
        );
    }
    let _ = writeln!(out);
    out
}

/// A wall time: `2.0 s`, or `1m27s` from a minute on.
fn secs(s: f64) -> String {
    if s >= 60.0 {
        format!("{}m{:02.0}s", (s / 60.0).floor(), s % 60.0)
    } else {
        format!("{s:.1} s")
    }
}

/// A list of values: `4, 8, 12, 16`, or `3, 3.5, …, 15` when evenly spaced and more
/// than four.
fn list(v: &[f64]) -> String {
    if v.len() > 4 {
        let step = v[1] - v[0];
        let even = v.windows(2).all(|w| ((w[1] - w[0]) - step).abs() < 1e-9);
        if even {
            return format!("{}, {}, …, {}", num(v[0]), num(v[1]), num(v[v.len() - 1]));
        }
    }
    v.iter().map(|x| num(*x)).collect::<Vec<_>>().join(", ")
}

/// |λ| below this (1/s) is taken as "near zero" in the comparison with branch counts.
pub(crate) const LYAPUNOV_NOISE: f64 = 0.02;

/// The comparison of branch counts and Lyapunov exponents over some steady states.
pub(crate) struct LyapunovComparison<'a> {
    /// The steady states with a λ.
    pub total: usize,
    /// Those with no period ≤ 16 in ε̇_m.
    pub chaotic: usize,
    /// Those with λ > 0.
    pub positive: usize,
    /// Those where both say the same.
    pub agree: usize,
    /// The others.
    pub disagreements: Vec<&'a RegimeReport>,
}

/// No period ≤ 16 ⇔ λ > 0: how often it holds (states without λ are left out).
pub(crate) fn compare_lyapunov<'a>(rows: &[&'a RegimeReport]) -> LyapunovComparison<'a> {
    let with: Vec<&RegimeReport> = rows
        .iter()
        .copied()
        .filter(|r| r.lyapunov_per_s.is_some())
        .collect();
    let disagreements: Vec<&RegimeReport> = with
        .iter()
        .copied()
        .filter(|r| r.branches.is_none() != r.lyapunov_per_s.is_some_and(|l| l > 0.0))
        .collect();
    LyapunovComparison {
        total: with.len(),
        chaotic: with.iter().filter(|r| r.branches.is_none()).count(),
        positive: with
            .iter()
            .filter(|r| r.lyapunov_per_s.is_some_and(|l| l > 0.0))
            .count(),
        agree: with.len() - disagreements.len(),
        disagreements,
    }
}

#[cfg(test)]
mod tests {
    use super::super::Verdict;
    use super::super::test_data::regime;
    use super::*;

    fn report(number: u8, verdict: Verdict, states: Vec<RegimeReport>) -> FigureReport {
        let r = FigureReport::new(
            number,
            &format!("title {number}"),
            "\"quote\"",
            vec![format!("ours {number}a"), format!("ours {number}b")],
            verdict,
        );
        let mut r = if states.is_empty() {
            r
        } else {
            r.with_steady_states(format!("set {number}"), states)
        };
        r.seconds = 2.04;
        r
    }

    fn page(fixed: &[RegimeReport], reports: &[FigureReport]) -> String {
        let settings = Settings::quick();
        let run = RunSummary {
            settings: &settings,
            arm_m: 1.0,
            gimbal_offset_m: [0.0, 0.0, 0.0],
            fixed_t5: fixed,
            shared_s: 0.8,
            total_s: 87.0,
            threads: 2,
        };
        readme(&run, reports)
    }

    #[test]
    fn the_page_lists_every_figure_with_its_verdict() {
        let reports = [
            report(4, Verdict::Agrees, Vec::new()),
            report(5, Verdict::Partly, Vec::new()),
            report(6, Verdict::Differs, Vec::new()),
        ];
        let text = page(&[], &reports);
        assert!(text.starts_with("# The paper's figures, regenerated\n\nWritten by `cargo xtask figures --quick` (which runs `gyro-sim figures --out-dir DIR --quick`)"));
        assert!(text.contains("Wall time: 1m27s (shared runs 0.8 s; 2 rayon threads)."));
        assert!(text.contains("the spec assumes **l_p = 1 m and r0 = [0, 0, 0] m**"));
        assert!(text.contains("up-chirp amplitudes 4, 8, 12, 16°; c_PTO ramps 0 → 20000 N m s/rad over 300 forcing periods on periods 3, 6, …, 15 s"));
        assert!(text.contains("| [Fig. 4](#fig-4) | title 4 | agrees | 2.0 s |\n"));
        assert!(text.contains("| [Fig. 5](#fig-5) | title 5 | partly agrees | 2.0 s |\n"));
        assert!(text.contains("| [Fig. 6](#fig-6) | title 6 | differs | 2.0 s |\n"));
        assert!(text.contains(
            "<a id=\"fig-5\"></a>\n\n## Fig. 5 — title 5\n\n![Fig. 5](fig05.png)\n\n**Paper:** \
             \"quote\"\n\n**Ours** (partly agrees):\n\n- ours 5a\n- ours 5b\n\n"
        ));
        assert!(text.contains("In all, the two agree on 0 of 0 steady states (0 %); of the 0 disagreements, 0 have |λ| < 0.02/s."));
        assert!(
            !text.contains("| case | c_PTO"),
            "no table of disagreements"
        );
    }

    #[test]
    fn branch_counts_and_lyapunov_exponents_are_compared() {
        let fixed = [
            regime(0.0, None, false, 0.0, 0.2),
            regime(1000.0, Some(1), false, 0.0, -0.1),
            regime(2000.0, Some(8), false, 0.0, 0.01),
            regime(3000.0, None, false, 0.0, -0.3),
        ];
        let reports = [report(
            7,
            Verdict::Agrees,
            vec![regime(0.0, Some(2), false, 0.0, 0.5)],
        )];
        let text = page(&fixed, &reports);
        assert!(
            text.contains(
                "| T = 5 s, 8° pitch, c_PTO = 0 … 20000 (Figs. 12–13) | 4 | 2 | 2 | 2 |\n"
            )
        );
        assert!(text.contains("| set 7 (Fig. 7) | 1 | 0 | 1 | 0 |\n"));
        assert!(text.contains("In all, the two agree on 2 of 5 steady states (40 %); of the 3 disagreements, 1 has |λ| < 0.02/s."));
        assert!(text.contains("| T = 5 s, 8° pitch, c_PTO = 0 … 20000 (Figs. 12–13) | 2000 | 8 | 8 | +0.0100 | λ ≈ 0: at a bifurcation"));
        assert!(
            text.contains("| 3000 | > 16 | > 16 | -0.3000 | λ < 0 although no period ≤ 16 fits")
        );
        assert!(
            text.contains("| set 7 (Fig. 7) | 0 | 2 | 2 | +0.5000 | λ > 0 although ε̇_m repeats")
        );
    }

    #[test]
    fn times_and_lists() {
        assert_eq!(secs(2.04), "2.0 s");
        assert_eq!(secs(87.0), "1m27s");
        assert_eq!(list(&[4.0, 8.0, 12.0, 16.0]), "4, 8, 12, 16");
        assert_eq!(list(&[3.0, 3.5, 4.0, 4.5, 5.0]), "3, 3.5, …, 5");
        assert_eq!(list(&[3.0, 3.5, 4.0, 4.5, 6.0]), "3, 3.5, 4, 4.5, 6");
    }
}
