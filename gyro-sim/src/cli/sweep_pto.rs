//! `gyro-sim sweep-pto`: the PTO damping swept over one harmonic case (docs/cli.md §5).
//!
//! `--steps` values of c_PTO evenly spaced over `--c-range A:B` (A and B included), each
//! the steady regime of `gyro-sim regime`, in parallel; the optimum is the point of
//! largest mean power (the first of equals). With `--ramp`, also the paper's way (§4.3,
//! Figs. 12–13): one run of `--ramp-periods` forcing periods with c_PTO rising linearly
//! from A to B, the mean power the moving average over 24 forcing periods, its optimum
//! the largest moving mean among the windows centred after the first 24 periods (the
//! transient from rest). The
//! fixed values and the ramp run side by side; the results do not depend on the number
//! of threads. Each optimum's orbit (the steady state from rest at its c_PTO, with the
//! full model) is continued both ways to its first bifurcations, the nearest of which
//! and its margin are reported. `--plot` draws the mean power and the branch count
//! against c_PTO (`gyro_plot::studies::sweep`).

use std::path::PathBuf;

use clap::Args;
use gyro_engine::analysis::WindowSummary;
use gyro_engine::simulate::StudyModel;
use gyro_engine::studies::continuation::{
    BoundingBifurcation, Case as ContinuationCase, ContinuationSettings, OrbitBounds, Parameter,
    bounding_bifurcations,
};
use gyro_engine::studies::{
    RampPoint, RampSweep, RegimeReport, SweepOptimum, optimum, ramp_sweep, regime, sweep_fixed,
};
use serde::Serialize;

use super::CliError;
use super::args::{Pair, WaveArgs, pair};
use super::budget;
use super::progress::CaseBar;
use super::regime::{Case, CaseArgs, CaseJson, SteadyJson, one_line};
use super::study::{
    PlotFile, ReportArgs, SteadyArgs, check_plot, emit, emit_json, power, sig, study_failed,
    to_json,
};
use gyro_engine::studies::Progress;
use gyro_plot::studies::{self, Labels};

/// The fewest forcing periods a ramp may last: 24 of transient, then moving means of 24.
pub const MIN_RAMP_PERIODS: usize = 48;

/// The most ramp points `--json` prints (evenly decimated beyond; the optimum is taken
/// over all of them).
pub const MAX_RAMP_POINTS: usize = 500;

/// The flags of `gyro-sim sweep-pto`.
#[derive(Debug, Args)]
pub struct SweepPtoArgs {
    #[command(flatten)]
    pub case: CaseArgs,

    /// A hull with BEM data: regular waves (`--waves regular --wave-height H --heading
    /// DEG`) at --period.
    #[command(flatten)]
    pub sea: WaveArgs,

    /// The dampings swept, A:B, N m s/rad, with 0 ≤ A < B.
    #[arg(long, value_name = "A:B", default_value = "0:20000", value_parser = pair, allow_hyphen_values = true)]
    pub c_range: Pair,

    /// Number of fixed values of c_PTO, A and B included (≥ 2).
    #[arg(
        long,
        value_name = "N",
        default_value_t = 21,
        allow_hyphen_values = true
    )]
    pub steps: usize,

    /// Also one run with c_PTO rising linearly from A to B (the paper's slowly varying
    /// damping), reporting its optimum beside the fixed values'.
    #[arg(long)]
    pub ramp: bool,

    /// Length of the ramp in forcing periods (≥ 48).
    #[arg(
        long,
        value_name = "N",
        default_value_t = 2000,
        allow_hyphen_values = true,
        requires = "ramp"
    )]
    pub ramp_periods: usize,

    #[command(flatten)]
    pub steady: SteadyArgs,

    /// Write a PNG (1600×1150): the mean power against c_PTO (the fixed values coloured by
    /// their steady state; with --ramp its moving mean and optimum), and the branch count
    /// against c_PTO; the name must end in .png.
    #[arg(long, value_name = "FILE.png")]
    pub plot: Option<PathBuf>,

    #[command(flatten)]
    pub report: ReportArgs,
}

/// `A:B` with 0 ≤ A < B, checked.
pub fn c_range(flag: &str, p: &Pair) -> Result<(f64, f64), CliError> {
    if p.a.is_finite() && p.b.is_finite() && p.a >= 0.0 && p.a < p.b {
        Ok((p.a, p.b))
    } else {
        Err(CliError::flag(
            flag,
            "A:B with 0 ≤ A < B (N m s/rad)",
            &p.text,
        ))
    }
}

/// `n` values evenly spaced over `[a, b]`, both included.
pub fn linspace(a: f64, b: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| {
            if i + 1 == n {
                b
            } else {
                a + (b - a) * i as f64 / (n - 1) as f64
            }
        })
        .collect()
}

/// One 24-period window along the ramp, classified.
#[derive(Serialize)]
struct RampWindow {
    t_start_s: f64,
    t_end_s: f64,
    c_pto: f64,
    branches: Option<usize>,
    branches_amplitude: Option<usize>,
    chaotic: bool,
    classification: &'static str,
    rotation: bool,
    mean_power_w: f64,
    max_power_w: f64,
    eps_dot_amplitude_max: Option<f64>,
    eps_bar_mean: Option<f64>,
}

impl From<&WindowSummary> for RampWindow {
    fn from(w: &WindowSummary) -> Self {
        RampWindow {
            t_start_s: w.t_start,
            t_end_s: w.t_end,
            c_pto: w.c_pto,
            branches: w.branches.branches(),
            branches_amplitude: w.branches_amplitude.branches(),
            chaotic: w.branches.is_chaotic(),
            classification: w.branches.classification(),
            rotation: w.rotation,
            mean_power_w: w.mean_power_w,
            max_power_w: w.max_power_w,
            eps_dot_amplitude_max: w.eps_dot_amplitude_max,
            eps_bar_mean: w.eps_bar_mean,
        }
    }
}

/// An optimum with the bifurcations that bound its orbit (docs/cli.md §5).
#[derive(Serialize)]
struct OptimumJson {
    #[serde(flatten)]
    optimum: SweepOptimum,
    /// The nearer of the two below.
    nearest_bifurcation: Option<BoundingBifurcation>,
    /// The first bifurcation along the orbit's branch toward smaller c_PTO (within the
    /// range).
    bifurcation_below: Option<BoundingBifurcation>,
    /// The first toward larger c_PTO.
    bifurcation_above: Option<BoundingBifurcation>,
    /// Why no bifurcations were searched for, or the search failed.
    #[serde(skip_serializing_if = "Option::is_none")]
    bifurcation_note: Option<String>,
}

/// The bifurcations bounding the orbit at an optimum, or why there are none.
pub type Bounds = Result<OrbitBounds, String>;

impl OptimumJson {
    fn new(optimum: SweepOptimum, bounds: Option<&Bounds>) -> Self {
        let (below, above, note) = match bounds {
            Some(Ok(b)) => (b.below.clone(), b.above.clone(), None),
            Some(Err(e)) => (None, None, Some(e.clone())),
            None => (None, None, None),
        };
        OptimumJson {
            nearest_bifurcation: bounds
                .and_then(|b| b.as_ref().ok())
                .and_then(|b| b.nearest().cloned()),
            bifurcation_below: below,
            bifurcation_above: above,
            bifurcation_note: note,
            optimum,
        }
    }
}

/// The bifurcations bounding the orbit that a run from rest reaches at the optimum's
/// c_PTO, by continuation toward both ends of the range (`gyro_engine::studies::
/// continuation::bounding_bifurcations`); the full model of one gimbal only.
fn bounds_at(case: &Case, o: Option<SweepOptimum>, range: (f64, f64)) -> Option<Bounds> {
    let o = o?;
    let (StudyModel::One(model), Some(jacobian)) = (&case.equations, case.jacobian.as_ref()) else {
        return Some(Err(
            "bifurcations are searched for with the full model of one gimbal (its Jacobian)"
                .to_owned(),
        ));
    };
    let c = ContinuationCase {
        amplitude_deg: case.amplitude_deg,
        period: case.excitation.period(),
        c_pto: o.c_pto,
    };
    let settings = ContinuationSettings {
        transient_periods: case.options.transient_periods,
        max_branches: 1,
        ..ContinuationSettings::new(Parameter::CPto, o.c_pto, o.c_pto)
    };
    Some(bounding_bifurcations(model, jacobian, &c, &settings, range).map_err(|e| e.to_string()))
}

/// The ramp in the JSON output.
#[derive(Serialize)]
pub struct RampJson<'a> {
    ramp_periods: usize,
    duration_s: f64,
    optimum: Option<OptimumJson>,
    points_total: usize,
    points: Vec<&'a RampPoint>,
    windows: Vec<RampWindow>,
}

/// `gyro-sim sweep-pto --json` (docs/cli.md §5), over fixed points and a ramp of any
/// serialized form (the engine's, or result lines' spliced verbatim by `merge`).
#[derive(Serialize)]
pub struct SweepJson<'a, P, R> {
    #[serde(flatten)]
    case: CaseJson<'a>,
    period_s: f64,
    c_range: [f64; 2],
    steps: usize,
    #[serde(flatten)]
    steady: SteadyJson,
    points: &'a [P],
    optimum: Option<OptimumJson>,
    #[serde(skip_serializing_if = "Option::is_none")]
    ramp: Option<R>,
    provenance: &'a gyro_engine::provenance::Provenance,
}

/// Every `len / MAX_RAMP_POINTS`-th point (rounded up), the last one included.
fn decimate(points: &[RampPoint]) -> Vec<&RampPoint> {
    let stride = points.len().div_ceil(MAX_RAMP_POINTS).max(1);
    let mut out: Vec<&RampPoint> = points.iter().step_by(stride).collect();
    if let Some(last) = points.last()
        && !(points.len() - 1).is_multiple_of(stride)
    {
        out.push(last);
    }
    out
}

/// A sweep's flags checked and its model loaded: what the command, the Python package
/// and the case lists share.
pub struct Prepared {
    /// The harmonic case and the steady-state settings.
    pub case: Case,
    /// The damping range [A, B], N m s/rad.
    pub c_range: (f64, f64),
    /// The fixed values of c_PTO, A and B included.
    pub values: Vec<f64>,
    /// The ramp's length in forcing periods, with `--ramp`.
    pub ramp_periods: Option<usize>,
}

/// Checks every flag and the work, loads the model (exit 2 on any failure, before
/// anything runs).
pub fn prepare(args: &SweepPtoArgs) -> Result<Prepared, CliError> {
    let (c0, c1) = c_range("--c-range", &args.c_range)?;
    budget::count("--steps", args.steps as u64, 2, "values (A and B included)")?;
    if args.ramp {
        budget::count(
            "--ramp-periods",
            args.ramp_periods as u64,
            MIN_RAMP_PERIODS as u64,
            "forcing periods (24 of transient, then 24-period moving means)",
        )?;
    }
    check_plot(args.plot.as_deref(), &[])?;
    let case = Case::new(&args.case, &args.steady, ("sweep-pto", Some(&args.sea)))?;
    let period = case.excitation.period();
    let o = &case.options;
    let per_case = (o.transient_periods + o.window_periods + o.lyapunov_periods) as f64 * period;
    budget::study("--steps", args.steps as u64, per_case, period)?;
    Ok(Prepared {
        case,
        c_range: (c0, c1),
        values: linspace(c0, c1, args.steps),
        ramp_periods: args.ramp.then_some(args.ramp_periods),
    })
}

impl Prepared {
    /// The steady state at the fixed value `c`.
    pub fn fixed(&self, c: f64) -> Result<RegimeReport, CliError> {
        let case = &self.case;
        regime(
            &case.equations,
            case.jacobian.as_ref(),
            &case.excitation,
            c,
            &case.options,
        )
        .map_err(|e| study_failed("sweep-pto", e))
    }

    /// The ramp run (with `--ramp`).
    pub fn ramp(&self, ramp_periods: usize) -> Result<RampSweep, CliError> {
        let case = &self.case;
        let (c0, c1) = self.c_range;
        ramp_sweep(
            &case.equations,
            &case.excitation,
            c0,
            c1,
            ramp_periods,
            &case.options,
        )
        .map_err(|e| study_failed("sweep-pto --ramp", e))
    }

    /// The fixed values and the ramp side by side, in parallel, ticking `progress` per
    /// case.
    pub fn run(
        &self,
        progress: &dyn Progress,
    ) -> Result<(Vec<RegimeReport>, Option<RampSweep>), CliError> {
        let case = &self.case;
        let (fixed, ramp) = rayon::join(
            || {
                sweep_fixed(
                    &case.equations,
                    case.jacobian.as_ref(),
                    &case.excitation,
                    &self.values,
                    &case.options,
                    progress,
                )
            },
            || {
                self.ramp_periods.map(|n| {
                    let r = self.ramp(n);
                    progress.tick();
                    r
                })
            },
        );
        let points = fixed.map_err(|e| study_failed("sweep-pto", e))?;
        Ok((points, ramp.transpose()?))
    }

    /// The ramp as the JSON output shows it.
    pub fn ramp_json<'a>(&self, r: &'a RampSweep, bounds: Option<&Bounds>) -> RampJson<'a> {
        let n = self.ramp_periods.unwrap_or(0);
        RampJson {
            ramp_periods: n,
            duration_s: n as f64 * self.case.excitation.period(),
            optimum: r.optimum.map(|o| OptimumJson::new(o, bounds)),
            points_total: r.points.len(),
            points: decimate(&r.points),
            windows: r.windows.iter().map(RampWindow::from).collect(),
        }
    }

    /// The JSON output over the fixed `points` (in the order of `values`), their
    /// `optimum` with the bifurcations `bounds` bounding its orbit, and the `ramp`.
    pub fn json<'a, P, R>(
        &'a self,
        points: &'a [P],
        optimum: Option<SweepOptimum>,
        bounds: Option<&Bounds>,
        ramp: Option<R>,
    ) -> SweepJson<'a, P, R> {
        let case = &self.case;
        SweepJson {
            case: case.json(),
            period_s: case.excitation.period(),
            c_range: [self.c_range.0, self.c_range.1],
            steps: self.values.len(),
            steady: case.steady_json(),
            points,
            optimum: optimum.map(|o| OptimumJson::new(o, bounds)),
            provenance: &case.provenance,
            ramp,
        }
    }

    /// The bifurcations bounding the orbit at `optimum` (none without an optimum).
    pub fn bounds(&self, optimum: Option<SweepOptimum>) -> Option<Bounds> {
        bounds_at(&self.case, optimum, self.c_range)
    }
}

/// What `gyro-sim sweep-pto --json` prints for `args`, without writing anything.
pub fn json(args: &SweepPtoArgs, progress: &dyn Progress) -> Result<String, CliError> {
    let prepared = prepare(args)?;
    let (points, ramp) = prepared.run(progress)?;
    let best = optimum(&points);
    let (bounds, ramp_bounds) = rayon::join(
        || prepared.bounds(best),
        || prepared.bounds(ramp.as_ref().and_then(|r| r.optimum)),
    );
    let ramp = ramp
        .as_ref()
        .map(|r| prepared.ramp_json(r, ramp_bounds.as_ref()));
    to_json(
        "sweep-pto",
        &prepared.json(&points, best, bounds.as_ref(), ramp),
    )
}

/// Runs the command.
pub fn main(args: &SweepPtoArgs) -> Result<(), CliError> {
    let prepared = prepare(args)?;
    let plot = PlotFile::claim(args.plot.as_deref())?;
    let cases = args.steps as u64 + u64::from(args.ramp);
    let bar = CaseBar::new(args.report.quiet, cases, "sweep-pto");
    let result = prepared.run(&bar);
    bar.finish();
    let (points, ramp) = result?;
    let best = optimum(&points);
    let case = &prepared.case;
    let (c0, c1) = prepared.c_range;
    let (bounds, ramp_bounds) = rayon::join(
        || prepared.bounds(best),
        || prepared.bounds(ramp.as_ref().and_then(|r| r.optimum)),
    );
    if let Some(plot) = plot {
        write_plot(plot, args, case, (&points, best, ramp.as_ref()), (c0, c1))?;
    }

    if args.report.json {
        let ramp_json = ramp
            .as_ref()
            .map(|r| prepared.ramp_json(r, ramp_bounds.as_ref()));
        let out = prepared.json(&points, best, bounds.as_ref(), ramp_json);
        return emit_json("sweep-pto", &out);
    }

    let mut lines = vec![format!(
        "gyro-sim sweep-pto: {}; c_PTO {c0} → {c1} N m s/rad in {} steps",
        case.describe(),
        args.steps
    )];
    for p in &points {
        lines.push(format!("  c_PTO = {:>8}  {}", sig(p.c_pto, 6), one_line(p)));
    }
    let opt_text = |o: &Option<SweepOptimum>| match o {
        Some(o) => format!(
            "c_PTO = {} N m s/rad, mean power {}",
            sig(o.c_pto, 4),
            power(o.mean_power_w)
        ),
        None => "none".to_owned(),
    };
    lines.push(format!("optimum, fixed values:  {}", opt_text(&best)));
    if let Some(b) = &bounds {
        lines.push(format!("                        {}", bounds_text(b)));
    }
    if let Some(r) = &ramp {
        lines.push(format!(
            "optimum, slow ramp:     {} ({} forcing periods, 24-period moving mean)",
            opt_text(&r.optimum),
            args.ramp_periods
        ));
        if let Some(b) = &ramp_bounds {
            lines.push(format!("                        {}", bounds_text(b)));
        }
        if let (Some(f), Some(q)) = (best, r.optimum) {
            let rel = if f.mean_power_w > 0.0 {
                format!(
                    " ({:+.1} %)",
                    100.0 * (q.mean_power_w - f.mean_power_w) / f.mean_power_w
                )
            } else {
                String::new()
            };
            lines.push(format!(
                "ramp vs fixed:          Δc_PTO = {} N m s/rad, Δ mean power = {}{rel}",
                sig(q.c_pto - f.c_pto, 4),
                power(q.mean_power_w - f.mean_power_w)
            ));
        }
    }
    emit(&lines.join("\n"))
}

/// `nearest bifurcation: fold at c_PTO = 5890.05 (+140.05 N m s/rad, +2.44 %); below:
/// branch-point at 3262.14`.
fn bounds_text(b: &Bounds) -> String {
    let one = |x: &BoundingBifurcation| {
        format!(
            "{} at c_PTO = {} ({}{} N m s/rad, {}{} %)",
            x.kind,
            sig(x.param, 7),
            if x.margin >= 0.0 { "+" } else { "" },
            sig(x.margin, 5),
            if x.margin >= 0.0 { "+" } else { "" },
            sig(100.0 * x.margin_relative, 3)
        )
    };
    match b {
        Err(e) => format!("no bifurcation search: {e}"),
        Ok(b) => match b.nearest() {
            None => "no bifurcation of its orbit within the range".to_owned(),
            Some(n) => {
                let other = [&b.below, &b.above]
                    .into_iter()
                    .flatten()
                    .find(|x| !std::ptr::eq(*x, n))
                    .map_or(String::new(), |x| format!("; the other side: {}", one(x)));
                format!("nearest bifurcation: {}{other}", one(n))
            }
        },
    }
}

/// Draws `--plot` from the fixed values, their optimum and the ramp.
fn write_plot(
    plot: PlotFile,
    args: &SweepPtoArgs,
    case: &Case,
    (points, best, ramp): (&[RegimeReport], Option<SweepOptimum>, Option<&RampSweep>),
    c_range: (f64, f64),
) -> Result<(), CliError> {
    let data = studies::sweep::compute(points, best, ramp, c_range);
    let labels = plot_labels(args, case, c_range);
    plot.write(args.report.notes(), |p| {
        studies::sweep::render(p, &data, &labels)
    })
}

/// The plot's title (the case) and subtitle (the sweep's settings).
fn plot_labels(args: &SweepPtoArgs, case: &Case, (c0, c1): (f64, f64)) -> Labels {
    let o = &case.options;
    let ramp = if args.ramp {
        format!(
            "; a slow ramp {} → {} over {} forcing periods, its 24-period moving mean",
            sig(c0, 6),
            sig(c1, 6),
            args.ramp_periods
        )
    } else {
        String::new()
    };
    Labels {
        title: format!("gyro-sim sweep-pto: {}", case.describe()),
        subtitle: format!(
            "{} fixed values of c_PTO from {} to {} N m s/rad, each the steady state of {} \
             forcing periods after {} of transient from rest{ramp}",
            args.steps,
            sig(c0, 6),
            sig(c1, 6),
            o.window_periods,
            o.transient_periods
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linspace_includes_both_ends() {
        assert_eq!(linspace(0.0, 20000.0, 3), [0.0, 10000.0, 20000.0]);
        let v = linspace(0.0, 1.0, 11);
        assert_eq!((v[0], v[10]), (0.0, 1.0));
    }

    #[test]
    fn decimation_keeps_the_last_point() {
        let pts: Vec<RampPoint> = (0..1234)
            .map(|i| RampPoint {
                t_s: i as f64,
                c_pto: 0.0,
                mean_power_w: 0.0,
            })
            .collect();
        let d = decimate(&pts);
        assert!(d.len() <= MAX_RAMP_POINTS + 1);
        assert_eq!(d.last().unwrap().t_s, 1233.0);
        assert_eq!(decimate(&pts[..10]).len(), 10);
    }
}
