//! `gyro-sim heading-sweep` (docs/cli.md §16): the mean PTO power against the waves'
//! heading β, for a hull with BEM data (the sea of `--waves`, turned by each β) or for a
//! prescribed platform (the wave slope `--pitch-deg` split into pitch A cos β and roll
//! −A sin β). One run from rest per heading, in parallel (`gyro_engine::studies::heading`),
//! the mean taken over `[--transient, --duration]`; a table, `--json`, or a polar
//! `--plot` (`gyro_plot::studies::heading`).

use clap::Args;
use gyro_engine::equations::ModelKind;
use gyro_engine::hull::HullHydro;
use gyro_engine::hull::run::HULL_STATES;
use gyro_engine::hull::waves::{Sea, WaveField};
use gyro_engine::model::{Dynamics, TreeVisitor};
use gyro_engine::output::WavesSummary;
use gyro_engine::studies::heading::turned;
use gyro_engine::studies::{
    HeadingOptions, HeadingPoint, Progress, hull_heading_sweep, prescribed_heading_sweep,
};
use gyro_plot::studies::{self, Labels};
use serde::Serialize;

use super::CliError;
use super::args::{MAX_AMPLITUDE_DEG, Num, ReadSpec, SpecArgs, TreeArgs, WaveArgs, num};
use super::budget;
use super::progress::CaseBar;
use super::simulate::short;
use super::simulate_hull::{SMALL_STATES, is_hull, load_hydro, refuse_wave_flags, sea_text};
use super::simulate_tree::{TreeSetup, require_full, visit_model};
use super::study::{
    List, PlotFile, ReportArgs, ToleranceArgs, check_plot, emit, emit_json, list, power, sig,
    study_failed, to_json,
};
use super::study_model::{StudyLoaded, load_study};

/// The flags of `gyro-sim heading-sweep`.
#[derive(Debug, Args)]
pub struct HeadingSweepArgs {
    #[command(flatten)]
    pub spec: SpecArgs,

    #[command(flatten)]
    pub tree: TreeArgs,

    /// The headings β, degrees (the direction the waves travel in, from the hull's x
    /// axis towards y): a comma list or ranges A:B:STEP, each within ±360.
    #[arg(long, value_name = "LIST", default_value = "0:90:15", value_parser = list, allow_hyphen_values = true)]
    pub headings: List,

    /// A prescribed platform: the amplitude A of the wave slope it follows, degrees,
    /// 0 < |A| ≤ 90 (pitch A cos β, roll −A sin β) [default: 8].
    #[arg(long, value_name = "A", value_parser = num, allow_hyphen_values = true)]
    pub pitch_deg: Option<Num>,

    /// The wave period T, s: a prescribed platform's, or regular waves' [default: 2π].
    #[arg(long, value_name = "T", value_parser = num, allow_hyphen_values = true)]
    pub period: Option<Num>,

    #[command(flatten)]
    pub waves: WaveArgs,

    /// Each run's length from rest, s, > 0.
    #[arg(long, value_name = "S", default_value = "300", value_parser = num, allow_hyphen_values = true)]
    pub duration: Num,

    /// The start of the averaging window, s, 0 ≤ transient < duration.
    #[arg(long, value_name = "S", default_value = "100", value_parser = num, allow_hyphen_values = true)]
    pub transient: Num,

    /// c_PTO of every joint, N m s/rad, ≥ 0 [default: the spec's first joint's damping].
    #[arg(long, value_name = "C", value_parser = num, allow_hyphen_values = true)]
    pub c_pto: Option<Num>,

    #[command(flatten)]
    pub tolerances: ToleranceArgs,

    /// Write a PNG (1300×1300): the mean power (kW) against β as a polar plot, the total
    /// and each unit's; the name must end in .png.
    #[arg(long, value_name = "FILE.png")]
    pub plot: Option<std::path::PathBuf>,

    #[command(flatten)]
    pub report: ReportArgs,
}

/// What is swept: a hull in a sea, or a prescribed platform following a wave slope.
enum Platform {
    Hull(Box<HullCase>),
    Prescribed {
        loaded: Box<StudyLoaded>,
        slope_deg: f64,
        period: f64,
    },
}

/// A hull's sweep, checked.
struct HullCase {
    read: ReadSpec,
    hydro: HullHydro,
    /// The sea at β = 0 (each heading turns it).
    sea: Sea,
    summary: WavesSummary,
    y0: Vec<f64>,
    locked: Vec<f64>,
}

/// Every flag checked and the model loaded.
pub struct Prepared {
    headings: Vec<f64>,
    opts: HeadingOptions,
    platform: Platform,
    /// The PTOs' names, in coordinate order.
    units: Vec<String>,
    model: ModelKind,
    origin: String,
}

/// `gyro-sim heading-sweep --json` (docs/cli.md §16).
#[derive(Serialize)]
pub struct HeadingSweepJson<'a> {
    model: &'static str,
    flavour: &'static str,
    spec: &'a str,
    /// `hull` or `prescribed`.
    platform: &'static str,
    /// The sea at β = 0, for a hull.
    #[serde(skip_serializing_if = "Option::is_none")]
    waves: Option<&'a WavesSummary>,
    /// The wave slope's amplitude, for a prescribed platform, degrees.
    #[serde(skip_serializing_if = "Option::is_none")]
    slope_deg: Option<f64>,
    /// Its period, s.
    #[serde(skip_serializing_if = "Option::is_none")]
    period_s: Option<f64>,
    c_pto: f64,
    duration_s: f64,
    transient_s: f64,
    units: &'a [String],
    points: &'a [HeadingPoint],
    provenance: gyro_engine::provenance::Provenance,
}

fn period(args: &HeadingSweepArgs) -> Result<f64, CliError> {
    match &args.period {
        None => Ok(std::f64::consts::TAU),
        Some(t) => budget::period("--period", t.value, &t.text),
    }
}

/// Checks every flag and the work, loads the model (exit 2 on any failure).
pub fn prepare(args: &HeadingSweepArgs) -> Result<Prepared, CliError> {
    let headings =
        args.headings
            .checked("--headings", "headings in degrees within ±360", |b| {
                b.is_finite() && b.abs() <= 360.0
            })?;
    let duration = super::args::positive("--duration", &args.duration, "a duration > 0 in s")?;
    let transient = args.transient.value;
    if !(transient.is_finite() && (0.0..duration).contains(&transient)) {
        return Err(CliError::flag(
            "--transient",
            &format!("a time from 0 to below --duration ({} s)", short(duration)),
            &args.transient.text,
        ));
    }
    let (rtol, atol) = args.tolerances.values()?;
    check_plot(args.plot.as_deref(), &[])?;
    if args.waves.heading.is_some() {
        return Err(CliError::Usage(
            "--heading: expected --headings for heading-sweep (it sweeps the heading), found --heading".into(),
        ));
    }
    let read = args.spec.read()?;
    let period = period(args)?;
    let (platform, units, default_c, shortest) = if is_hull(&read.spec) {
        hull_platform(args, read, period)?
    } else {
        prescribed_platform(args, &read, period)?
    };
    let c_pto = match &args.c_pto {
        None => default_c,
        Some(c) if c.value.is_finite() && c.value >= 0.0 => c.value,
        Some(c) => {
            return Err(CliError::flag(
                "--c-pto",
                "a damping ≥ 0 (N m s/rad)",
                &c.text,
            ));
        }
    };
    budget::study(
        "--duration with --headings",
        headings.len() as u64,
        duration,
        shortest,
    )?;
    let origin = match &platform {
        Platform::Hull(h) => h.read.origin.clone(),
        Platform::Prescribed { loaded, .. } => loaded.origin.clone(),
    };
    Ok(Prepared {
        headings,
        opts: HeadingOptions {
            duration,
            transient,
            c_pto,
            control: gyro_engine::pto::Control::Damper,
            rtol,
            atol,
        },
        platform,
        units,
        model: args.spec.model,
        origin,
    })
}

/// A hull's sweep: its sea at β = 0, every heading inside the data, the initial state.
fn hull_platform(
    args: &HeadingSweepArgs,
    read: ReadSpec,
    period: f64,
) -> Result<(Platform, Vec<String>, f64, f64), CliError> {
    require_full(args.spec.model, &read)?;
    if let Some(p) = &args.pitch_deg {
        return Err(CliError::Usage(format!(
            "--pitch-deg: expected nothing for {}, a hull with BEM data (its motion comes from --waves), found {}",
            read.origin, p.text
        )));
    }
    if !args.tree.wave_moment.is_empty() {
        return Err(CliError::Usage(format!(
            "--wave-moment: expected --waves for {}, a hull with BEM data (the wave moments come from its files), found --wave-moment",
            read.origin
        )));
    }
    let hydro = load_hydro(&read)?;
    let w = &hydro.rotations[0].omega;
    let band = (w[0], w[w.len() - 1]);
    let sea = args.waves.build(period, band)?;
    for &b in &args.headings.values {
        WaveField::new(&turned(&sea.sea, b), &hydro)
            .map_err(|e| CliError::Usage(format!("--headings: {b}°: {e}")))?;
    }
    let setup = TreeSetup::new(&read.spec, &args.tree, [0.0, 0.0], false)?;
    let units: Vec<String> = setup
        .coordinates
        .iter()
        .filter(|c| c.pto.is_some())
        .map(|c| c.name.clone())
        .collect();
    let default_c = read
        .spec
        .joint
        .iter()
        .find(|j| !j.locked)
        .map_or(0.0, |j| j.damping);
    let shortest = sea
        .sea
        .components
        .iter()
        .map(|c| std::f64::consts::TAU / c.omega)
        .fold(f64::INFINITY, f64::min);
    let case = HullCase {
        y0: setup.q0.iter().chain(&setup.q_dot0).copied().collect(),
        locked: setup.locked,
        read,
        hydro,
        sea: sea.sea,
        summary: sea.summary,
    };
    Ok((Platform::Hull(Box::new(case)), units, default_c, shortest))
}

/// A prescribed platform's sweep: the wave slope, no free rotation, no sea flags.
fn prescribed_platform(
    args: &HeadingSweepArgs,
    read: &ReadSpec,
    period: f64,
) -> Result<(Platform, Vec<String>, f64, f64), CliError> {
    refuse_wave_flags(&args.waves, read)?;
    if !read.spec.platform.free.is_empty() {
        return Err(CliError::Usage(format!(
            "heading-sweep: expected a hull with BEM data or a platform without free rotations, found {}, whose {} is free (driven by --wave-moment, which has no heading)",
            read.origin,
            read.spec.platform.free[0].name()
        )));
    }
    let slope_deg = match &args.pitch_deg {
        None => 8.0,
        Some(a) if a.value.is_finite() && a.value != 0.0 && a.value.abs() <= MAX_AMPLITUDE_DEG => {
            a.value
        }
        Some(a) => {
            return Err(CliError::flag(
                "--pitch-deg",
                "a wave slope amplitude 0 < |A| ≤ 90 in degrees",
                &a.text,
            ));
        }
    };
    let loaded = load_study(&args.spec, &args.tree, true, "heading-sweep")?;
    let units = vec![loaded.coordinate.clone().unwrap_or_else(|| "gimbal".into())];
    let default_c = loaded.default_c_pto;
    let platform = Platform::Prescribed {
        loaded: Box::new(loaded),
        slope_deg,
        period,
    };
    Ok((platform, units, default_c, period))
}

/// Runs a hull's headings through the generated model of its structure.
struct HullVisit<'a> {
    case: &'a HullCase,
    headings: &'a [f64],
    opts: &'a HeadingOptions,
    progress: &'a dyn Progress,
}

impl TreeVisitor for HullVisit<'_> {
    type Output = Result<(Vec<HeadingPoint>, &'static str), CliError>;

    fn visit<const N: usize, const S: usize, D: Dynamics<N> + Sync>(
        self,
        model: &D,
        _ptos: usize,
        _waves: usize,
        _locked: usize,
    ) -> Self::Output {
        let c = self.case;
        let run = if 2 * N + c.hydro.states() <= SMALL_STATES {
            hull_heading_sweep::<D, N, SMALL_STATES>
        } else {
            hull_heading_sweep::<D, N, HULL_STATES>
        };
        let points = run(
            model,
            &c.hydro,
            &c.sea,
            self.headings,
            &c.y0,
            &c.locked,
            self.opts,
            self.progress,
        )
        .map_err(|e| study_failed("heading-sweep", e))?;
        Ok((points, model.flavour_name()))
    }
}

impl Prepared {
    /// Runs every heading in parallel (input order kept), ticking `progress`; returns
    /// the points and the model's flavour.
    pub fn run(
        &self,
        progress: &dyn Progress,
    ) -> Result<(Vec<HeadingPoint>, &'static str), CliError> {
        match &self.platform {
            Platform::Hull(case) => {
                let visit = HullVisit {
                    case,
                    headings: &self.headings,
                    opts: &self.opts,
                    progress,
                };
                visit_model(self.model, &case.read, visit)?
            }
            Platform::Prescribed {
                loaded,
                slope_deg,
                period,
            } => {
                let points = prescribed_heading_sweep(
                    &loaded.model,
                    *slope_deg,
                    *period,
                    &self.headings,
                    &self.opts,
                    progress,
                )
                .map_err(|e| study_failed("heading-sweep", e))?;
                Ok((points, loaded.model.flavour_name()))
            }
        }
    }

    /// The JSON output over `points`.
    pub fn json<'a>(
        &'a self,
        points: &'a [HeadingPoint],
        flavour: &'static str,
    ) -> HeadingSweepJson<'a> {
        let (platform, waves, slope_deg, period_s, provenance) = match &self.platform {
            Platform::Hull(h) => (
                "hull",
                Some(&h.summary),
                None,
                None,
                super::provenance(h.read.source.clone(), self.model.name(), flavour),
            ),
            Platform::Prescribed {
                loaded,
                slope_deg,
                period,
            } => (
                "prescribed",
                None,
                Some(*slope_deg),
                Some(*period),
                loaded.provenance(),
            ),
        };
        HeadingSweepJson {
            model: self.model.name(),
            flavour,
            spec: &self.origin,
            platform,
            waves,
            slope_deg,
            period_s,
            c_pto: self.opts.c_pto,
            duration_s: self.opts.duration,
            transient_s: self.opts.transient,
            units: &self.units,
            points,
            provenance,
        }
    }

    /// What is swept, in words.
    fn case_text(&self) -> String {
        match &self.platform {
            // The sea's own heading is the sweep's reference, 0: each β turns it.
            Platform::Hull(h) => format!(
                "hull with BEM data, {} turned to each β",
                sea_text(&h.summary).replace(", heading 0°", "")
            ),
            Platform::Prescribed {
                slope_deg, period, ..
            } => format!(
                "prescribed platform, wave slope {}° at T = {} s (pitch A cos β, roll −A sin β)",
                short(*slope_deg),
                short(*period)
            ),
        }
    }

    /// The table (without `--json`).
    pub fn table(&self, points: &[HeadingPoint]) -> String {
        let mut lines = vec![format!(
            "gyro-sim heading-sweep: {} ({} model), {}; c_PTO {} N m s/rad, mean over {}–{} s",
            self.origin,
            self.model.name(),
            self.case_text(),
            short(self.opts.c_pto),
            short(self.opts.transient),
            short(self.opts.duration)
        )];
        let mut header = format!("{:>8} {:>12}", "β (°)", "total (kW)");
        let several = self.units.len() > 1;
        if several {
            for u in &self.units {
                header.push_str(&format!(" {:>14}", format!("{u} (kW)")));
            }
        }
        lines.push(header);
        for p in points {
            let mut row = format!(
                "{:>8} {:>12}",
                sig(p.heading_deg, 4),
                sig(p.mean_power_w / 1e3, 4)
            );
            if several {
                for w in &p.units_w {
                    row.push_str(&format!(" {:>14}", sig(w / 1e3, 4)));
                }
            }
            lines.push(row);
        }
        if let Some(best) = points
            .iter()
            .max_by(|a, b| a.mean_power_w.total_cmp(&b.mean_power_w))
        {
            lines.push(format!(
                "largest: {} at β = {}°",
                power(best.mean_power_w),
                sig(best.heading_deg, 4)
            ));
        }
        lines.join("\n")
    }

    fn labels(&self, flavour: &str, points: &[HeadingPoint]) -> Labels {
        let best = points
            .iter()
            .max_by(|a, b| a.mean_power_w.total_cmp(&b.mean_power_w))
            .map_or(String::new(), |b| {
                format!(
                    "; largest {} at β = {}°",
                    power(b.mean_power_w),
                    sig(b.heading_deg, 4)
                )
            });
        Labels {
            title: format!(
                "gyro-sim heading-sweep: {} ({} model, {flavour}), mean PTO power against heading",
                self.origin,
                self.model.name()
            ),
            subtitle: format!(
                "{}; c_PTO {} N m s/rad, one run from rest per heading, the mean over {}–{} s{best}",
                self.case_text(),
                short(self.opts.c_pto),
                short(self.opts.transient),
                short(self.opts.duration)
            ),
        }
    }
}

/// What `gyro-sim heading-sweep --json` prints for `args`, without writing anything.
pub fn json(args: &HeadingSweepArgs, progress: &dyn Progress) -> Result<String, CliError> {
    let prepared = prepare(args)?;
    let (points, flavour) = prepared.run(progress)?;
    to_json("heading-sweep", &prepared.json(&points, flavour))
}

/// Runs the command.
pub fn main(args: &HeadingSweepArgs) -> Result<(), CliError> {
    let prepared = prepare(args)?;
    let plot = PlotFile::claim(args.plot.as_deref())?;
    let bar = CaseBar::new(
        args.report.quiet,
        prepared.headings.len() as u64,
        "heading-sweep",
    );
    let result = prepared.run(&bar);
    bar.finish();
    let (points, flavour) = result?;
    if let Some(plot) = plot {
        let labels = prepared.labels(flavour, &points);
        let data = studies::heading::compute(&points, &prepared.units);
        plot.write(args.report.notes(), |p| {
            studies::heading::render(p, &data, &labels)
        })?;
    }
    if args.report.json {
        emit_json("heading-sweep", &prepared.json(&points, flavour))
    } else {
        emit(&prepared.table(&points))
    }
}
