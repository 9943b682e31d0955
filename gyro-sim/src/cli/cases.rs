//! Case lists: a study's cases as JSON lines, run anywhere in shards, merged back into
//! the study's own output (docs/cli.md §11).
//!
//! * `gyro-sim cases STUDY [STUDY's flags]` prints one line per case: a stable `id`, the
//!   study, the case's `index` among `count`, the study's `flags` as given (canonical
//!   order, `--flag=value`), and `params`, every resolved number the case depends on
//!   (spec SHA-256, model, settings, the case's own period, amplitude, c_PTO …). The id is
//!   the first 16 hex digits of the SHA-256 of `params` as canonical JSON (sorted keys,
//!   shortest round-trip numbers): the same case gets the same id however its flags were
//!   spelled, and a case whose spec changed gets another.
//! * `gyro-sim run-cases FILE --out RESULTS [--shard K/N] [--resume]` runs the cases whose
//!   id falls in shard K of N (`id mod N = K`: deterministic, independent of the file's
//!   order), in parallel, appending one result line per finished case to RESULTS and
//!   flushing it at once. Each case's flags are checked and its model loaded as the
//!   study's command does (once per distinct study in the file), and its id is checked
//!   against its parameters as they are now (a changed spec is refused). `--resume`
//!   skips the ids already in RESULTS; a torn last line (the process was killed while
//!   writing it) is cut off and its case run again.
//! * `gyro-sim merge RESULTS… --as STUDY --json` checks that every case of the study has
//!   a result (naming the missing ids) and prints what the study's command prints: the
//!   output is assembled by the same code, the per-case results spliced in verbatim, so
//!   only the provenance (and no timing: the studies print none) differs.
//!
//! The same functions serve the Python package ([`case_lines`], [`run_lines`],
//! [`merge_lines`]), which ships spec texts to its workers instead of paths
//! ([`SpecTexts`]).

use std::collections::{BTreeMap, HashMap, HashSet};
use std::fs::{File, OpenOptions};
use std::io::{BufRead, BufReader, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Instant;

use clap::parser::ValueSource;
use clap::{ArgMatches, Args, CommandFactory, Subcommand, ValueEnum};
use gyro_engine::excitation::Direction;
use gyro_engine::provenance::sha256_hex;
use gyro_engine::studies::{PowerPoint, SweepOptimum, best, chirp_response, power_point};
use serde::{Deserialize, Serialize};
use serde_json::value::RawValue;
use serde_json::{Value, json};

use super::args::{ReadSpec, TreeArgs};
use super::attractors::{self, AttractorsArgs};
use super::chirp_map::{self, ChirpMapArgs};
use super::power_map::{self, PowerMapArgs};
use super::study::{emit, study_failed, to_json};
use super::study_model::StudyLoaded;
use super::sweep_pto::{self, SweepPtoArgs};
use super::{Cli, CliError, Command, Invocation};

/// The studies that have case lists.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, ValueEnum)]
pub enum Study {
    /// `gyro-sim power-map`: one case per period and amplitude.
    PowerMap,
    /// `gyro-sim sweep-pto`: one case per fixed c_PTO, and the ramp with `--ramp`.
    SweepPto,
    /// `gyro-sim chirp-map`: one case per amplitude and direction.
    ChirpMap,
    /// `gyro-sim attractors`: one case per initial state.
    Attractors,
}

impl Study {
    /// The command's name (`power-map`).
    pub fn name(self) -> &'static str {
        match self {
            Study::PowerMap => "power-map",
            Study::SweepPto => "sweep-pto",
            Study::ChirpMap => "chirp-map",
            Study::Attractors => "attractors",
        }
    }

    fn from_name(name: &str) -> Option<Study> {
        Study::value_variants()
            .iter()
            .copied()
            .find(|s| s.name() == name)
    }
}

/// The flags of `gyro-sim cases`.
#[derive(Debug, Args)]
pub struct CasesArgs {
    /// The study whose cases to list, with its flags.
    #[command(subcommand)]
    pub study: CasesStudy,
}

/// `gyro-sim cases STUDY`: each study takes its command's flags (not `--out`, `--plot`).
#[derive(Debug, Subcommand)]
pub enum CasesStudy {
    /// The cases of `gyro-sim power-map` (one per period and amplitude).
    PowerMap(Box<PowerMapArgs>),
    /// The cases of `gyro-sim sweep-pto` (one per fixed c_PTO, and the ramp).
    SweepPto(Box<SweepPtoArgs>),
    /// The cases of `gyro-sim chirp-map` (one per amplitude and direction).
    ChirpMap(Box<ChirpMapArgs>),
    /// The cases of `gyro-sim attractors` (one per initial state).
    Attractors(Box<AttractorsArgs>),
}

/// The flags of `gyro-sim run-cases`.
#[derive(Debug, Args)]
pub struct RunCasesArgs {
    /// The case list: JSON lines written by `gyro-sim cases`.
    #[arg(value_name = "FILE.jsonl")]
    pub cases: PathBuf,

    /// The results: one JSON line appended (and flushed) per finished case. Without
    /// --resume it must not hold results yet.
    #[arg(long, value_name = "RESULTS.jsonl")]
    pub out: PathBuf,

    /// Run only shard K of N (0 ≤ K < N): the cases whose id is K modulo N [default:
    /// SLURM_ARRAY_TASK_ID − SLURM_ARRAY_TASK_MIN of SLURM_ARRAY_TASK_COUNT when set,
    /// else every case].
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,

    /// Continue --out: skip the cases it already has (a torn last line is cut off and
    /// its case run again).
    #[arg(long)]
    pub resume: bool,

    /// No progress lines on stderr.
    #[arg(long, short)]
    pub quiet: bool,
}

/// The flags of `gyro-sim merge`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// Result files written by `gyro-sim run-cases` (a torn last line is ignored).
    #[arg(value_name = "RESULTS.jsonl", required = true, num_args = 1..)]
    pub results: Vec<PathBuf>,

    /// The study the results are of.
    #[arg(long = "as", id = "as_study", value_name = "STUDY", value_enum)]
    pub study: Study,

    /// Print the study's JSON output (without it, power-map prints its tables; the
    /// other studies need --json).
    #[arg(long)]
    pub json: bool,
}

/// Spec texts by the path a case's `--spec` names: a worker that has no copy of the
/// file runs the case on the text shipped with it (the Python package's Dask runner).
pub type SpecTexts = HashMap<String, String>;

/// One line of a case list.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct CaseLine {
    /// A hash of `params`: 16 hex digits.
    pub id: String,
    /// The study's command.
    pub study: String,
    /// The case's position in the study's output.
    pub index: usize,
    /// The study's number of cases.
    pub count: usize,
    /// The study's flags as given, canonical order, `--flag=value`.
    pub flags: Vec<String>,
    /// Every resolved number the case depends on.
    pub params: Value,
}

/// One line of a results file.
#[derive(Debug, Serialize, Deserialize)]
pub struct ResultLine {
    /// The case's id.
    pub id: String,
    /// The study's command.
    pub study: String,
    /// The case's position in the study's output.
    pub index: usize,
    /// The study's number of cases.
    pub count: usize,
    /// The study's flags.
    pub flags: Vec<String>,
    /// The case's parameters.
    pub params: Value,
    /// The random seed of the case: the seed of the quasi-random initial states of an
    /// attractors case; `null` for the other studies, which draw no random numbers.
    pub seed: Option<u64>,
    /// The gyro version that computed it.
    pub gyro_version: String,
    /// SHA-256 of the spec's bytes.
    pub spec_sha256: String,
    /// The case's result, as the study's output shows it (a power-map point, a sweep
    /// point or the ramp, a chirp's response).
    pub metrics: Box<RawValue>,
    /// Wall-clock time of the case, s.
    pub wall_time_s: f64,
}

/// The id of a case with parameters `params`.
pub fn case_id(params: &Value) -> String {
    // `Value` keeps its keys sorted and writes numbers shortest-round-trip: canonical.
    sha256_hex(params.to_string().as_bytes())[..16].to_owned()
}

/// Whether the case `id` is in shard `k` of `n`.
pub fn in_shard(id: &str, (k, n): (u64, u64)) -> bool {
    u64::from_str_radix(id, 16).is_ok_and(|h| h % n == k)
}

/// A study's flags as a command line of it gives them: every flag given (not defaulted)
/// in the command's order, as `--flag=value` (one per value of a repeated flag), without
/// `--quiet`.
fn given_flags(cmd: &clap::Command, m: &ArgMatches) -> Vec<String> {
    let mut out = Vec::new();
    for arg in cmd.get_arguments() {
        let id = arg.get_id().as_str();
        let Some(long) = arg.get_long() else {
            continue;
        };
        if long == "quiet" || m.value_source(id) != Some(ValueSource::CommandLine) {
            continue;
        }
        if arg.get_action().takes_values() {
            for v in m.get_raw(id).into_iter().flatten() {
                out.push(format!("--{long}={}", v.to_string_lossy()));
            }
        } else {
            out.push(format!("--{long}"));
        }
    }
    out
}

/// One study as a case list: its flags checked, its model loaded, its cases' parameters
/// and ids.
pub struct Group {
    study: Study,
    flags: Vec<String>,
    prepared: Prepared,
    params: Vec<Value>,
    ids: Vec<String>,
    sha256: String,
}

enum Prepared {
    PowerMap(power_map::Prepared),
    SweepPto(sweep_pto::Prepared),
    ChirpMap(chirp_map::Prepared),
    Attractors(attractors::Prepared),
}

impl Prepared {
    /// The spec's SHA-256, the model's name, the chosen coordinate and the spec's name.
    fn loaded_source(&self) -> (&str, &str, Option<&str>, &str) {
        fn from(l: &StudyLoaded) -> (&str, &str, Option<&str>, &str) {
            (
                l.source.sha256.as_str(),
                l.model.name(),
                l.coordinate.as_deref(),
                l.origin.as_str(),
            )
        }
        match self {
            Prepared::PowerMap(p) => from(&p.loaded),
            Prepared::ChirpMap(p) => from(&p.loaded),
            Prepared::SweepPto(p) => regime_source(&p.case),
            Prepared::Attractors(p) => regime_source(&p.census.case),
        }
    }
}

/// The spec's SHA-256, the model's name, the chosen coordinate and the spec's name of a
/// harmonic case.
fn regime_source(c: &super::regime::Case) -> (&str, &str, Option<&str>, &str) {
    (
        c.provenance.spec.sha256.as_str(),
        c.equations.name(),
        c.coordinate.as_deref(),
        c.spec_origin.as_str(),
    )
}

/// The parameters every case of a harmonic case shares (sweep-pto's, attractors').
fn harmonic_params(c: &super::regime::Case) -> Value {
    let o = &c.options;
    json!({
        "amplitude_deg": c.amplitude_deg, "period_s": c.excitation.period(),
        "transient_periods": o.transient_periods,
        "window_periods": o.window_periods,
        "lyapunov_periods": o.lyapunov_periods,
        "rtol": o.rtol, "atol": o.atol,
    })
}

/// `[[name, value], …]` of `--q0` or `--wave-moment`, sorted by name.
fn named_values(list: &[super::args::Named]) -> Value {
    let m: BTreeMap<&str, f64> = list
        .iter()
        .map(|n| (n.name.as_str(), n.value.value))
        .collect();
    json!(m)
}

impl Group {
    /// Parses `flags` as the flags of `study`'s command, checks them and loads the model
    /// exactly as the command does (a spec named in `specs` is read from there).
    pub fn new(study: Study, flags: &[String], specs: &SpecTexts) -> Result<Group, CliError> {
        let mut argv = vec!["gyro-sim".to_owned(), study.name().to_owned()];
        argv.extend(flags.iter().cloned());
        let (cli, inv) = super::parse(&argv).map_err(|e| {
            CliError::Usage(format!(
                "{} flags {}: {}",
                study.name(),
                flags.join(" "),
                clap_message(&e)
            ))
        })?;
        let preload = |spec: &mut super::args::SpecArgs| -> Result<(), CliError> {
            if let Some(path) = &spec.spec {
                let key = path.display().to_string();
                if let Some(text) = specs.get(&key) {
                    spec.preloaded = Some(
                        ReadSpec::from_toml(text, &key)
                            .map_err(|e| CliError::Usage(e.to_string()))?,
                    );
                }
            }
            Ok(())
        };
        let (prepared, tree): (Prepared, TreeArgs) = Invocation::scoped(inv, || {
            Ok::<_, CliError>(match cli.command {
                Command::PowerMap(mut a) => {
                    preload(&mut a.spec)?;
                    let p = power_map::prepare(&a)?;
                    if p.is_hull() {
                        return Err(CliError::Usage(format!(
                            "cases power-map: expected a spec without BEM data ([platform.hull.hydro]), found {}, a hull with BEM data (its maps run whole: gyro-sim power-map --wave-heights)",
                            p.loaded.origin
                        )));
                    }
                    let tree = std::mem::replace(&mut a.tree, empty_tree());
                    (Prepared::PowerMap(p), tree)
                }
                Command::SweepPto(mut a) => {
                    preload(&mut a.case.spec)?;
                    let p = sweep_pto::prepare(&a)?;
                    let tree = std::mem::replace(&mut a.case.tree, empty_tree());
                    (Prepared::SweepPto(p), tree)
                }
                Command::ChirpMap(mut a) => {
                    preload(&mut a.spec)?;
                    let p = chirp_map::prepare(&a)?;
                    let tree = std::mem::replace(&mut a.tree, empty_tree());
                    (Prepared::ChirpMap(p), tree)
                }
                Command::Attractors(mut a) => {
                    preload(&mut a.case.harmonic.spec)?;
                    let p = attractors::prepare(&a)?;
                    let tree = std::mem::replace(&mut a.case.harmonic.tree, empty_tree());
                    (Prepared::Attractors(p), tree)
                }
                _ => unreachable!("the argument vector names {}", study.name()),
            })
        })?;
        let (sha256, model, coordinate, _) = prepared.loaded_source();
        let common = json!({
            "study": study.name(),
            "spec_sha256": sha256,
            "model": model,
            "coordinate": coordinate,
            "q0": named_values(&tree.q0),
            "wave_moment": named_values(&tree.wave_moment),
        });
        let with = |extra: Value| {
            let mut v = common.clone();
            if let (Value::Object(m), Value::Object(e)) = (&mut v, extra) {
                m.extend(e);
            }
            v
        };
        let params: Vec<Value> = match &prepared {
            Prepared::PowerMap(p) => {
                let o = &p.opts;
                p.cases()
                    .into_iter()
                    .map(|(t, a)| {
                        with(json!({
                            "c_max": o.c_max, "ramp_periods": o.ramp_periods,
                            "rtol": o.rtol, "atol": o.atol,
                            "period_s": t, "amplitude_deg": a,
                        }))
                    })
                    .collect()
            }
            Prepared::ChirpMap(p) => {
                let o = &p.opts;
                p.cases()
                    .into_iter()
                    .map(|(a, d)| {
                        with(json!({
                            "period_range_s": [o.period_range.0, o.period_range.1],
                            "sweep": o.sweep.to_string(), "duration_s": o.duration,
                            "window_cycles": o.window_cycles, "c_pto": o.c_pto,
                            "rtol": o.rtol, "atol": o.atol, "series": o.keep_series,
                            "amplitude_deg": a, "direction": d.to_string(),
                        }))
                    })
                    .collect()
            }
            Prepared::Attractors(p) => {
                let mut base = harmonic_params(&p.census.case);
                base["c_pto"] = json!(p.census.c_pto);
                p.states
                    .iter()
                    .map(|y0| {
                        let mut b = base.clone();
                        b["initial_state"] = json!(y0);
                        with(b)
                    })
                    .collect()
            }
            Prepared::SweepPto(p) => {
                let base = harmonic_params(&p.case);
                let mut v: Vec<Value> = p
                    .values
                    .iter()
                    .map(|&cp| {
                        let mut b = base.clone();
                        b["case"] = json!("fixed");
                        b["c_pto"] = json!(cp);
                        with(b)
                    })
                    .collect();
                if let Some(n) = p.ramp_periods {
                    let mut b = base.clone();
                    b["case"] = json!("ramp");
                    b["c_range"] = json!([p.c_range.0, p.c_range.1]);
                    b["ramp_periods"] = json!(n);
                    v.push(with(b));
                }
                v
            }
        };
        let ids = params.iter().map(case_id).collect();
        Ok(Group {
            study,
            flags: flags.to_vec(),
            sha256: sha256.to_owned(),
            prepared,
            params,
            ids,
        })
    }

    /// The seed the study's cases were drawn with, if any.
    fn seed(&self) -> Option<u64> {
        match &self.prepared {
            Prepared::Attractors(p) => Some(p.seed),
            _ => None,
        }
    }

    /// The number of cases.
    pub fn count(&self) -> usize {
        self.ids.len()
    }

    /// The case list, in output order.
    pub fn lines(&self) -> Vec<CaseLine> {
        (0..self.count())
            .map(|i| CaseLine {
                id: self.ids[i].clone(),
                study: self.study.name().to_owned(),
                index: i,
                count: self.count(),
                flags: self.flags.clone(),
                params: self.params[i].clone(),
            })
            .collect()
    }

    /// Checks that `case` is this study's case at its index, as its parameters are now.
    fn check(&self, case: &CaseLine, at: &str) -> Result<(), CliError> {
        if case.index >= self.count() || case.count != self.count() {
            return Err(CliError::Usage(format!(
                "{at}: expected a case of index < {} of {} cases, found index {} of {}",
                self.count(),
                self.count(),
                case.index,
                case.count
            )));
        }
        let then = case.params.get("spec_sha256").and_then(Value::as_str);
        if then.is_some_and(|s| s != self.sha256) {
            let (_, _, _, origin) = self.prepared.loaded_source();
            return Err(CliError::Usage(format!(
                "{at}: the spec {origin} has changed since the case was written (SHA-256 {} then, {} now): write the case list again",
                then.unwrap_or(""),
                self.sha256
            )));
        }
        let expected = &self.ids[case.index];
        if &case.id != expected {
            return Err(CliError::Usage(format!(
                "{at}: expected case {} of {} to have id {expected} (its parameters as they are now: {}), found {}",
                case.index,
                self.study.name(),
                self.params[case.index],
                case.id
            )));
        }
        Ok(())
    }

    /// Runs case `index`: its result as the study's output shows it.
    pub fn run(&self, index: usize) -> Result<String, CliError> {
        let json_of = |v: &dyn erased::Json| v.text(self.study.name());
        match &self.prepared {
            Prepared::PowerMap(p) => {
                let (t, a) = p.cases()[index];
                let point: PowerPoint = power_point(&p.loaded.model, t, a, &p.opts)
                    .map_err(|e| study_failed("power-map", e))?;
                json_of(&point)
            }
            Prepared::ChirpMap(p) => {
                let (a, d): (f64, Direction) = p.cases()[index];
                let r = chirp_response(&p.loaded.model, a, d, &p.opts)
                    .map_err(|e| study_failed("chirp-map", e))?;
                json_of(&p.response(&r))
            }
            Prepared::SweepPto(p) => match p.values.get(index) {
                Some(&c) => json_of(&p.fixed(c)?),
                None => {
                    let r = p.ramp(p.ramp_periods.unwrap_or(0))?;
                    json_of(&p.ramp_json(&r, p.bounds(r.optimum).as_ref()))
                }
            },
            Prepared::Attractors(p) => {
                let (steady_state, floquet_multipliers) = p.outcome(index)?;
                json_of(&AttractorOutcome {
                    steady_state,
                    floquet_multipliers,
                })
            }
        }
    }

    /// The study's output from every case's result (`metrics[i]` of case i), `--json`'s
    /// or (power-map only) the tables.
    pub fn assemble(&self, metrics: &[Box<RawValue>], as_json: bool) -> Result<String, CliError> {
        let name = self.study.name();
        match &self.prepared {
            Prepared::PowerMap(p) if !as_json => {
                let points = metrics
                    .iter()
                    .map(|m| serde_json::from_str::<PowerPoint>(m.get()))
                    .collect::<Result<Vec<_>, _>>()
                    .map_err(|e| CliError::Usage(format!("merge: a power-map point: {e}")))?;
                Ok(p.tables(&points))
            }
            _ if !as_json => Err(CliError::Usage(format!(
                "--json: expected with --as {name} (only power-map's tables are rebuilt from results)"
            ))),
            Prepared::PowerMap(p) => to_json(name, &p.json(metrics)),
            Prepared::ChirpMap(p) => to_json(name, &p.json(metrics)),
            Prepared::Attractors(p) => {
                let outcomes = metrics
                    .iter()
                    .map(|m| {
                        serde_json::from_str::<AttractorOutcome>(m.get())
                            .map(|o| (o.steady_state, o.floquet_multipliers))
                    })
                    .collect::<Result<Vec<_>, _>>()
                    .map_err(|e| CliError::Usage(format!("merge: an attractors outcome: {e}")))?;
                // The grouping and each attractor's Lyapunov exponent are found here, as
                // the command finds them (one run per attractor).
                let census = p.census_of(outcomes)?;
                to_json(name, &p.json(&census))
            }
            Prepared::SweepPto(p) => {
                let steps = p.values.len();
                #[derive(Deserialize)]
                struct Point {
                    c_pto: f64,
                    mean_power_w: f64,
                }
                let fixed = &metrics[..steps];
                let numbers = fixed
                    .iter()
                    .map(|m| serde_json::from_str::<Point>(m.get()))
                    .collect::<Result<Vec<_>, _>>()
                    .map_err(|e| CliError::Usage(format!("merge: a sweep-pto point: {e}")))?;
                let optimum: Option<SweepOptimum> =
                    best(numbers.iter().map(|q| (q.c_pto, q.mean_power_w)));
                let ramp = metrics.get(steps);
                // The fixed optimum's bounding bifurcations, found here as sweep-pto finds
                // them (a continuation from the optimum: seconds at most).
                let bounds = p.bounds(optimum);
                to_json(name, &p.json(fixed, optimum, bounds.as_ref(), ramp))
            }
        }
    }
}

/// A census case's result: the steady state from its initial state and its orbit's
/// Floquet multipliers (what the merge groups into attractors).
#[derive(Serialize, Deserialize)]
struct AttractorOutcome {
    steady_state: gyro_engine::studies::SteadyState,
    floquet_multipliers: Option<Vec<gyro_engine::periodic::Complex>>,
}

/// Serializing the results of different types behind one call.
mod erased {
    use super::CliError;

    pub trait Json {
        fn text(&self, command: &str) -> Result<String, CliError>;
    }

    impl<T: serde::Serialize> Json for T {
        fn text(&self, command: &str) -> Result<String, CliError> {
            super::to_json(command, self)
        }
    }
}

fn empty_tree() -> TreeArgs {
    TreeArgs {
        coordinate: None,
        q0: Vec::new(),
        wave_moment: Vec::new(),
    }
}

/// Clap's message on one line, without its `error: ` prefix and usage lines (the
/// message proper ends at the first blank line).
pub fn clap_message(e: &clap::Error) -> String {
    let text = e.render().to_string();
    let lines: Vec<&str> = text
        .lines()
        .map(str::trim)
        .take_while(|l| !l.is_empty())
        .collect();
    let joined = lines.join(" ");
    joined.strip_prefix("error: ").unwrap_or(&joined).to_owned()
}

/// The case list of the study command line `argv` (`gyro-sim cases STUDY …`, program
/// name first), one JSON line per case.
pub fn case_lines(argv: &[String]) -> Result<Vec<String>, CliError> {
    let matches = Cli::command()
        .try_get_matches_from(argv)
        .map_err(|e| CliError::Usage(clap_message(&e)))?;
    let Some(("cases", m)) = matches.subcommand() else {
        return Err(CliError::Usage(
            "expected `gyro-sim cases STUDY …`".to_owned(),
        ));
    };
    let Some((name, sm)) = m.subcommand() else {
        return Err(CliError::Usage(
            "cases: expected a study: power-map, sweep-pto, chirp-map or attractors".to_owned(),
        ));
    };
    let study = Study::from_name(name)
        .ok_or_else(|| CliError::Usage(format!("cases: no case list for {name}")))?;
    let cmd = Cli::command();
    let sub = cmd
        .find_subcommand("cases")
        .and_then(|c| c.find_subcommand(name))
        .ok_or_else(|| CliError::Run(format!("internal: no subcommand cases {name}")))?;
    for flag in ["out", "plot"] {
        let has = sub.get_arguments().any(|a| a.get_id() == flag);
        if has && sm.value_source(flag) == Some(ValueSource::CommandLine) {
            return Err(CliError::Usage(format!(
                "--{flag}: expected no output flag in a case list (`gyro-sim merge` prints the study's output)"
            )));
        }
    }
    let flags = given_flags(sub, sm);
    let group = Group::new(study, &flags, &SpecTexts::new())?;
    group.lines().iter().map(|c| to_json("cases", c)).collect()
}

/// `gyro-sim cases`.
pub fn cases_main(_: &CasesArgs) -> Result<(), CliError> {
    let argv: Vec<String> = std::env::args_os()
        .map(|a| a.to_string_lossy().into_owned())
        .collect();
    let lines = case_lines(&argv)?;
    emit(&lines.join("\n"))
}

/// The case lines of a file, each with its place (`FILE:LINE`).
fn read_cases(path: &Path) -> Result<Vec<(String, CaseLine)>, CliError> {
    let shown = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| CliError::Usage(format!("{shown}: cannot be read: {e}")))?;
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        let at = format!("{shown}:{}", i + 1);
        let case: CaseLine = serde_json::from_str(line).map_err(|e| {
            CliError::Usage(format!(
                "{at}: expected a case line of `gyro-sim cases`, found {e}"
            ))
        })?;
        out.push((at, case));
    }
    Ok(out)
}

/// The groups of `cases` and, per case, the index of its group.
struct Loaded<'a> {
    groups: Vec<Group>,
    cases: Vec<(usize, &'a str, &'a CaseLine)>,
}

/// Loads the study of every distinct (study, flags) among `cases` once, and checks each
/// case against it.
fn load<'a>(cases: &'a [(String, CaseLine)], specs: &SpecTexts) -> Result<Loaded<'a>, CliError> {
    let mut groups: Vec<Group> = Vec::new();
    let mut by_key: HashMap<(&str, &[String]), usize> = HashMap::new();
    let mut out = Vec::new();
    for (at, case) in cases {
        let key = (case.study.as_str(), case.flags.as_slice());
        let g = match by_key.get(&key) {
            Some(&g) => g,
            None => {
                let study = Study::from_name(&case.study).ok_or_else(|| {
                    CliError::Usage(format!(
                        "{at}: expected a study with case lists (power-map, sweep-pto, chirp-map), found {}",
                        case.study
                    ))
                })?;
                let group = Group::new(study, &case.flags, specs).map_err(|e| at_error(at, e))?;
                groups.push(group);
                by_key.insert(key, groups.len() - 1);
                groups.len() - 1
            }
        };
        groups[g].check(case, at)?;
        out.push((g, at.as_str(), case));
    }
    Ok(Loaded { groups, cases: out })
}

fn at_error(at: &str, e: CliError) -> CliError {
    match e {
        CliError::Usage(m) => CliError::Usage(format!("{at}: {m}")),
        CliError::Run(m) => CliError::Run(format!("{at}: {m}")),
    }
}

/// Runs `case` of `group` into its result line.
fn run_one(group: &Group, case: &CaseLine) -> Result<String, CliError> {
    let started = Instant::now();
    let metrics = group.run(case.index)?;
    let line = ResultLine {
        id: case.id.clone(),
        study: case.study.clone(),
        index: case.index,
        count: case.count,
        flags: case.flags.clone(),
        params: case.params.clone(),
        seed: group.seed(),
        gyro_version: env!("CARGO_PKG_VERSION").to_owned(),
        spec_sha256: group.sha256.clone(),
        metrics: RawValue::from_string(metrics)
            .map_err(|e| CliError::Run(format!("internal: a result is not JSON: {e}")))?,
        wall_time_s: started.elapsed().as_secs_f64(),
    };
    to_json("run-cases", &line)
}

/// Runs every case line of `lines` (the Python package's workers), in parallel: the
/// result lines in the order of `lines`. The first failure fails the whole.
pub fn run_lines(lines: &[String], specs: &SpecTexts) -> Result<Vec<String>, CliError> {
    use rayon::prelude::*;
    let cases = lines
        .iter()
        .enumerate()
        .map(|(i, l)| {
            let at = format!("case {}", i + 1);
            serde_json::from_str::<CaseLine>(l)
                .map(|c| (at.clone(), c))
                .map_err(|e| CliError::Usage(format!("{at}: expected a case line, found {e}")))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let loaded = load(&cases, specs)?;
    loaded
        .cases
        .par_iter()
        .map(|&(g, at, case)| run_one(&loaded.groups[g], case).map_err(|e| at_error(at, e)))
        .collect()
}

/// `--shard K/N`, or the Slurm array's task among its tasks, or none.
fn shard(flag: Option<&str>) -> Result<Option<(u64, u64)>, CliError> {
    let parse = |what: &str, s: &str| -> Result<(u64, u64), CliError> {
        let bad = || CliError::flag(what, "K/N with 0 ≤ K < N (K counts from 0)", s);
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let k: u64 = k.trim().parse().map_err(|_| bad())?;
        let n: u64 = n.trim().parse().map_err(|_| bad())?;
        if n == 0 || k >= n {
            return Err(bad());
        }
        Ok((k, n))
    };
    if let Some(s) = flag {
        return parse("--shard", s).map(Some);
    }
    let Ok(id) = std::env::var("SLURM_ARRAY_TASK_ID") else {
        return Ok(None);
    };
    let number = |name: &str, v: &str| {
        v.trim().parse::<u64>().map_err(|_| {
            CliError::Usage(format!(
                "{name} (the default of --shard): expected a task number, found {v}"
            ))
        })
    };
    let id = number("SLURM_ARRAY_TASK_ID", &id)?;
    let min = match std::env::var("SLURM_ARRAY_TASK_MIN") {
        Ok(m) => number("SLURM_ARRAY_TASK_MIN", &m)?,
        Err(_) => 0,
    };
    let count = std::env::var("SLURM_ARRAY_TASK_COUNT").map_err(|_| {
        CliError::Usage(
            "SLURM_ARRAY_TASK_COUNT: expected with SLURM_ARRAY_TASK_ID (the default of --shard), found none; give --shard K/N"
                .to_owned(),
        )
    })?;
    let count = number("SLURM_ARRAY_TASK_COUNT", &count)?;
    let text = format!("{}/{count}", id.saturating_sub(min));
    parse("SLURM_ARRAY_TASK_ID", &text).map(Some)
}

/// The ids already in a results file, and where its complete lines end; a torn last
/// line (no newline: killed while writing it) is reported and not counted.
fn done_ids(path: &Path, file: &mut File) -> Result<(HashSet<String>, u64, bool), CliError> {
    #[derive(Deserialize)]
    struct Id {
        id: String,
    }
    let shown = path.display().to_string();
    file.seek(SeekFrom::Start(0))
        .map_err(|e| CliError::Usage(format!("--out: cannot read {shown}: {e}")))?;
    let mut reader = BufReader::new(&mut *file);
    let mut ids = HashSet::new();
    let (mut end, mut torn) = (0u64, false);
    let mut buf = Vec::new();
    for number in 1.. {
        buf.clear();
        let n = reader
            .read_until(b'\n', &mut buf)
            .map_err(|e| CliError::Usage(format!("--out: cannot read {shown}: {e}")))?;
        if n == 0 {
            break;
        }
        if buf.last() != Some(&b'\n') {
            torn = true;
            break;
        }
        end += n as u64;
        let text = String::from_utf8_lossy(&buf);
        if text.trim().is_empty() {
            continue;
        }
        let line: Id = serde_json::from_str(&text).map_err(|e| {
            CliError::Usage(format!(
                "{shown}:{number}: expected a result line of `gyro-sim run-cases`, found {e}"
            ))
        })?;
        ids.insert(line.id);
    }
    Ok((ids, end, torn))
}

/// `gyro-sim run-cases`.
pub fn run_cases_main(a: &RunCasesArgs) -> Result<(), CliError> {
    let shard = shard(a.shard.as_deref())?;
    let cases = read_cases(&a.cases)?;
    let loaded = load(&cases, &SpecTexts::new())?;
    super::study::check_output_path("--out", &a.out)?;
    let shown = a.out.display().to_string();
    let mut file = OpenOptions::new()
        .read(true)
        .append(true)
        .create(true)
        .open(&a.out)
        .map_err(|e| CliError::Usage(format!("--out: cannot write {shown}: {e}")))?;
    // One writer per results file: two would interleave their appends.
    match file.try_lock() {
        Ok(()) => {}
        Err(std::fs::TryLockError::WouldBlock) => {
            return Err(CliError::Usage(format!(
                "--out: {shown} is being written by another run-cases"
            )));
        }
        // A file system without locks: go on.
        Err(std::fs::TryLockError::Error(_)) => {}
    }
    let (done, end, torn) = done_ids(&a.out, &mut file)?;
    if !a.resume && (end > 0 || torn) {
        return Err(CliError::Usage(format!(
            "--out: {shown} already holds results ({} cases): give --resume to continue it, or another path",
            done.len()
        )));
    }
    if torn {
        // The last line was cut by a kill mid-write: cut it off, its case runs again.
        file.set_len(end)
            .map_err(|e| CliError::Run(format!("--out: truncating {shown}: {e}")))?;
        if !a.quiet {
            eprintln!(
                "run-cases: {shown}: ignored its torn last line (a run killed while writing it); that case runs again"
            );
        }
    }
    let mine: Vec<&(usize, &str, &CaseLine)> = loaded
        .cases
        .iter()
        .filter(|(_, _, c)| shard.is_none_or(|s| in_shard(&c.id, s)))
        .collect();
    let todo: Vec<&(usize, &str, &CaseLine)> = mine
        .iter()
        .copied()
        .filter(|(_, _, c)| !done.contains(&c.id))
        .collect();
    if !a.quiet {
        let which = match shard {
            Some((k, n)) => format!("shard {k}/{n} has {}", mine.len()),
            None => format!("running all {}", mine.len()),
        };
        eprintln!(
            "run-cases: {}: {} cases, {which}; {} done already, {} to run",
            a.cases.display(),
            cases.len(),
            mine.len() - todo.len(),
            todo.len()
        );
    }
    let out = Mutex::new(file);
    let finished = std::sync::atomic::AtomicUsize::new(0);
    let failures = Mutex::new(Vec::new());
    use rayon::prelude::*;
    todo.par_iter().for_each(|&&(g, at, case)| {
        let started = Instant::now();
        match run_one(&loaded.groups[g], case) {
            Ok(line) => {
                let mut f = out.lock().unwrap_or_else(|e| e.into_inner());
                // One write of the whole line: a kill leaves it whole or torn, never
                // mixed with another.
                let written = f
                    .write_all(format!("{line}\n").as_bytes())
                    .and_then(|()| f.flush());
                drop(f);
                if let Err(e) = written {
                    failures
                        .lock()
                        .unwrap_or_else(|e| e.into_inner())
                        .push(format!("--out: writing {shown} failed: {e}"));
                    return;
                }
                let k = finished.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
                if !a.quiet {
                    eprintln!(
                        "run-cases: [{k}/{}] {} case {} (id {}) in {:.2} s",
                        todo.len(),
                        case.study,
                        case.index,
                        case.id,
                        started.elapsed().as_secs_f64()
                    );
                }
            }
            Err(e) => {
                let msg = match e {
                    CliError::Usage(m) | CliError::Run(m) => m,
                };
                eprintln!("run-cases: {at}: case {} failed: {msg}", case.id);
                failures
                    .lock()
                    .unwrap_or_else(|e| e.into_inner())
                    .push(format!("{at}: case {}: {msg}", case.id));
            }
        }
    });
    let file = out.into_inner().unwrap_or_else(|e| e.into_inner());
    file.sync_data()
        .map_err(|e| CliError::Run(format!("--out: syncing {shown}: {e}")))?;
    let failures = failures.into_inner().unwrap_or_else(|e| e.into_inner());
    if failures.is_empty() {
        if !a.quiet {
            eprintln!("run-cases: {} cases run, results in {shown}", todo.len());
        }
        Ok(())
    } else {
        Err(CliError::Run(format!(
            "run-cases: {} of {} cases failed (no result line; the others are in {shown}): {}",
            failures.len(),
            todo.len(),
            failures.join("; ")
        )))
    }
}

/// The study output merged from result lines (each with its place, `FILE:LINE`).
pub fn merge_results(
    lines: &[(String, String)],
    study: Study,
    as_json: bool,
    specs: &SpecTexts,
) -> Result<String, CliError> {
    let mut results: Vec<(&str, ResultLine)> = Vec::new();
    for (at, text) in lines {
        let r: ResultLine = serde_json::from_str(text).map_err(|e| {
            CliError::Usage(format!(
                "{at}: expected a result line of `gyro-sim run-cases`, found {e}"
            ))
        })?;
        results.push((at, r));
    }
    let Some((first_at, first)) = results.first() else {
        return Err(CliError::Usage(
            "merge: expected result lines, found none".to_owned(),
        ));
    };
    if first.study != study.name() {
        return Err(CliError::Usage(format!(
            "--as: expected the study of the results ({first_at}: {}), found {}",
            first.study,
            study.name()
        )));
    }
    for (at, r) in &results {
        if r.study != first.study || r.flags != first.flags {
            return Err(CliError::Usage(format!(
                "{at}: expected a result of the same study as {first_at} ({} {}), found {} {}",
                first.study,
                first.flags.join(" "),
                r.study,
                r.flags.join(" ")
            )));
        }
    }
    let group = Group::new(study, &first.flags, specs).map_err(|e| at_error(first_at, e))?;
    let mut metrics: Vec<Option<(&str, Box<RawValue>)>> =
        (0..group.count()).map(|_| None).collect();
    for (at, r) in results {
        let case = CaseLine {
            id: r.id.clone(),
            study: r.study.clone(),
            index: r.index,
            count: r.count,
            flags: r.flags.clone(),
            params: r.params.clone(),
        };
        group.check(&case, at)?;
        match &metrics[r.index] {
            Some((other, m)) if m.get() != r.metrics.get() => {
                return Err(CliError::Usage(format!(
                    "{at}: case {} (index {}) has another result in {other}: the runs differ",
                    r.id, r.index
                )));
            }
            Some(_) => {}
            None => metrics[r.index] = Some((at, r.metrics)),
        }
    }
    let missing: Vec<String> = metrics
        .iter()
        .enumerate()
        .filter(|(_, m)| m.is_none())
        .map(|(i, _)| format!("{} (index {i})", group.ids[i]))
        .collect();
    if !missing.is_empty() {
        let shown: Vec<&str> = missing.iter().take(20).map(String::as_str).collect();
        let more = if missing.len() > shown.len() {
            format!(" and {} more", missing.len() - shown.len())
        } else {
            String::new()
        };
        return Err(CliError::Usage(format!(
            "merge: expected a result for each of the {} cases, found {} missing: {}{more}; run them with `gyro-sim run-cases … --resume`",
            group.count(),
            missing.len(),
            shown.join(", ")
        )));
    }
    let metrics: Vec<Box<RawValue>> = metrics.into_iter().flatten().map(|(_, m)| m).collect();
    group.assemble(&metrics, as_json)
}

/// Merges result lines (the Python package): the study's `--json` output.
pub fn merge_lines(lines: &[String], study: Study, specs: &SpecTexts) -> Result<String, CliError> {
    let placed: Vec<(String, String)> = lines
        .iter()
        .enumerate()
        .map(|(i, l)| (format!("result {}", i + 1), l.clone()))
        .collect();
    merge_results(&placed, study, true, specs)
}

/// The complete lines of a results file; a torn last line is ignored with a note.
fn read_results(path: &Path) -> Result<Vec<(String, String)>, CliError> {
    let shown = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| CliError::Usage(format!("{shown}: cannot be read: {e}")))?;
    let complete = match text.rfind('\n') {
        Some(i) => &text[..=i],
        None => "",
    };
    if complete.len() < text.len() {
        eprintln!("merge: {shown}: ignored its torn last line (a run killed while writing it)");
    }
    Ok(complete
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(i, l)| (format!("{shown}:{}", i + 1), l.to_owned()))
        .collect())
}

/// `gyro-sim merge`.
pub fn merge_main(a: &MergeArgs) -> Result<(), CliError> {
    let mut lines = Vec::new();
    for p in &a.results {
        lines.extend(read_results(p)?);
    }
    let out = merge_results(&lines, a.study, a.json, &SpecTexts::new())?;
    emit(&out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ids_are_hashes_of_canonical_parameters() {
        let a = json!({"b": 1.0, "a": [0.1, 3.0]});
        let b: Value = serde_json::from_str(r#"{"a":[0.1,3.0],"b":1.0}"#).unwrap();
        assert_eq!(case_id(&a), case_id(&b));
        assert_eq!(case_id(&a).len(), 16);
        assert_ne!(case_id(&a), case_id(&json!({"b": 1.0, "a": [0.1, 3.5]})));
    }

    #[test]
    fn shards_partition_the_ids() {
        let ids: Vec<String> = (0..200).map(|i| case_id(&json!({ "i": i }))).collect();
        let n = 3;
        for id in &ids {
            let hits = (0..n).filter(|&k| in_shard(id, (k, n))).count();
            assert_eq!(hits, 1, "{id}");
        }
        let first = ids.iter().filter(|id| in_shard(id, (0, n))).count();
        assert!((40..=95).contains(&first), "{first} of 200 in shard 0 of 3");
    }

    #[test]
    fn shard_flags_are_checked() {
        assert_eq!(shard(Some("2/3")).unwrap(), Some((2, 3)));
        for bad in ["3/3", "1", "a/b", "0/0", "-1/3"] {
            let e = shard(Some(bad)).unwrap_err();
            assert!(
                matches!(&e, CliError::Usage(m) if m.starts_with("--shard: expected K/N")),
                "{bad}: {e:?}"
            );
        }
    }
}
