//! `gyro._gyro`: the extension module under the Python package `gyro`
//! (`gyro-py/python/gyro/`, which gives every function its keywords, docs and defaults).
//!
//! Every call arrives as a `gyro-sim` argument vector built from the keywords
//! (`["gyro-sim", "simulate", "--pitch-deg=8", …]`) and goes through the command line's own
//! parser and checks ([`gyro_sim::cli::parse`]), so a keyword is accepted or refused
//! exactly as its flag is; the messages name the keyword (`pitch_deg`) where the command
//! line names the flag (`--pitch-deg`). The run itself is the command's in-memory entry
//! point: the samples come back as arrays, the summaries as the JSON text `--json`
//! prints.
//!
//! Runs release the GIL; Ctrl-C stops them ([`gyro_engine::integrate::interrupt`], from a
//! SIGINT handler of ours installed while a run is under way) and raises
//! `KeyboardInterrupt`.

use std::collections::HashMap;
use std::path::PathBuf;

use gyro_sim::cli::args::ReadSpec;
use gyro_sim::cli::cases::{self, SpecTexts, Study};
use gyro_sim::cli::{self, CliError, Command, Invocation};
use numpy::PyArray1;
use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;

create_exception!(
    gyro,
    SpecError,
    PyValueError,
    "A spec that cannot be read or is invalid: `path`, `line`, `column` (1-based; None \
     without a position), `field` (the field path, '' for the whole file) and the message \
     the command line prints."
);
create_exception!(
    gyro,
    RunError,
    PyRuntimeError,
    "A run that failed (the integration diverged, a step budget ran out): the command \
     line's exit status 1, with the time and state where it happened."
);

/// A spec, read and validated.
#[pyclass(module = "gyro", name = "Spec", frozen)]
struct Spec {
    read: ReadSpec,
    /// The file it was read from (it is named by `--spec` in case lists and provenance).
    file: Option<PathBuf>,
}

fn spec_error(py: Python<'_>, e: &model_spec::SpecError) -> PyErr {
    let err = SpecError::new_err(e.to_string());
    let v = err.value(py);
    // Setting attributes on a fresh exception instance cannot fail.
    let _ = v.setattr("path", e.origin());
    let _ = v.setattr("line", e.line());
    let _ = v.setattr("column", e.column());
    let _ = v.setattr("field", e.path());
    let _ = v.setattr("message", e.to_string());
    err
}

#[pymethods]
impl Spec {
    /// The embedded default spec (model-spec/specs/horizontal-flywheel.toml).
    #[staticmethod]
    fn default() -> Spec {
        Spec {
            read: ReadSpec::embedded(),
            file: None,
        }
    }

    /// Reads and validates the spec file at `path` (raises SpecError).
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<Spec> {
        let read = ReadSpec::load(&path).map_err(|e| spec_error(py, &e))?;
        Ok(Spec {
            read,
            file: Some(path),
        })
    }

    /// Reads and validates a spec from TOML `text`, called `name` in messages and
    /// provenance (raises SpecError).
    #[staticmethod]
    #[pyo3(signature = (text, name = "<string>"))]
    fn from_toml(py: Python<'_>, text: &str, name: &str) -> PyResult<Spec> {
        let read = ReadSpec::from_toml(text, name).map_err(|e| spec_error(py, &e))?;
        Ok(Spec { read, file: None })
    }

    /// The spec's name: its path as given, `embedded default`, or the name given to
    /// `from_toml`.
    #[getter]
    fn path(&self) -> String {
        self.read.origin.clone()
    }

    /// SHA-256 of the spec's bytes, hex.
    #[getter]
    fn sha256(&self) -> String {
        self.read.source.sha256.clone()
    }

    /// The generalized coordinates in state order (free platform rotations, then the
    /// unlocked joints).
    #[getter]
    fn coordinates(&self) -> Vec<String> {
        self.read
            .spec
            .coordinates()
            .into_iter()
            .map(|c| c.name)
            .collect()
    }

    /// Whether the spec is the one-joint case (a single gimbal on a prescribed platform).
    #[getter]
    fn single_gimbal(&self) -> bool {
        self.read.spec.is_single_gimbal()
    }

    /// Whether the spec was read from a file (case lists name it by its path).
    #[getter(from_file)]
    fn is_from_file(&self) -> bool {
        self.file.is_some()
    }

    fn __repr__(&self) -> String {
        format!(
            "gyro.Spec({:?}, coordinates={:?}, sha256={:?})",
            self.read.origin,
            self.coordinates(),
            &self.read.source.sha256[..12]
        )
    }
}

/// Why a call failed, before it is turned into a Python exception.
enum Failure {
    Clap(clap::Error),
    Cli(CliError),
    Panic,
}

/// `--pitch-deg` → `pitch_deg` in a message; `'--pitch-deg <A>'` → `'pitch_deg'`.
fn keywords_in(msg: &str) -> String {
    let mut out = String::with_capacity(msg.len());
    let mut rest = msg;
    while let Some(i) = rest.find("--") {
        let after = &rest[i + 2..];
        let n = after
            .find(|c: char| !(c.is_ascii_alphanumeric() || c == '-'))
            .unwrap_or(after.len());
        let name = &after[..n];
        if name.is_empty() || !name.starts_with(|c: char| c.is_ascii_alphabetic()) {
            out.push_str(&rest[..i + 2]);
            rest = after;
            continue;
        }
        out.push_str(&rest[..i]);
        out.push_str(&name.replace('-', "_"));
        rest = &after[n..];
        // Clap's value placeholder after the flag: ` <A>`.
        if let Some(p) = rest.strip_prefix(" <")
            && let Some(j) = p.find('>')
        {
            rest = &p[j + 1..];
        }
    }
    out.push_str(rest);
    out
}

fn to_py(f: Failure) -> PyErr {
    match f {
        Failure::Clap(e) => PyValueError::new_err(keywords_in(&cases::clap_message(&e))),
        Failure::Cli(CliError::Usage(m)) => PyValueError::new_err(keywords_in(&m)),
        Failure::Cli(CliError::Run(m)) => RunError::new_err(keywords_in(&m)),
        Failure::Panic => {
            PyRuntimeError::new_err("gyro: internal error (a panic); please report it")
        }
    }
}

/// Runs `f` with the GIL released, on the calling thread; SIGINT (Ctrl-C) meanwhile
/// stops the run ([`sigint`]) and raises `KeyboardInterrupt` (or whatever Python's own
/// SIGINT handler raises) once it has returned.
fn interruptible<T: Send>(
    py: Python<'_>,
    f: impl FnOnce() -> Result<T, Failure> + Send,
) -> PyResult<T> {
    let (result, fired) = py.detach(|| {
        let _watch = sigint::Watch::start();
        let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(f));
        (r, sigint::fired())
    });
    if fired {
        // Python's handler was told of the signal too (ours chains to it): run it now.
        py.check_signals()?;
    }
    match result {
        Ok(r) => r.map_err(to_py),
        Err(_) => Err(to_py(Failure::Panic)),
    }
}

/// Ctrl-C during a run. Python's SIGINT handler only records the signal for the
/// interpreter to act on between bytecodes, which never come while Rust runs; so while
/// any run is under way, our handler is installed in its place: it asks every run to stop
/// ([`interrupt::request`]) and then calls Python's handler, which records the signal as
/// usual. The run returns, the handler is put back, and [`interruptible`] lets Python
/// act on the signal. No thread per call: the run stays on the calling thread, so a short
/// call costs no thread hand-over.
#[cfg(unix)]
mod sigint {
    use std::sync::Mutex;
    use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

    use gyro_engine::integrate::interrupt;

    /// The handler ours replaced (a function's address, or SIG_DFL), for the chain.
    static PREVIOUS: AtomicUsize = AtomicUsize::new(0);
    static FIRED: AtomicBool = AtomicBool::new(false);
    /// Runs under way, and the action to put back when the last one ends.
    static ACTIVE: Mutex<(usize, Option<libc::sigaction>)> = Mutex::new((0, None));

    extern "C" fn on_sigint(signal: libc::c_int) {
        // Async-signal-safe: atomic stores, and a call of the previous handler, itself a
        // signal handler.
        interrupt::request();
        FIRED.store(true, Ordering::SeqCst);
        let previous = PREVIOUS.load(Ordering::SeqCst);
        if previous != libc::SIG_DFL && previous != libc::SIG_IGN {
            // SAFETY: `previous` is the address of the handler that was installed for
            // SIGINT (an `extern "C" fn(c_int)`, as sigaction left it).
            let f: extern "C" fn(libc::c_int) = unsafe { std::mem::transmute(previous) };
            f(signal);
        }
    }

    /// Our handler for as long as a run is under way.
    pub struct Watch;

    impl Watch {
        pub fn start() -> Watch {
            let mut active = ACTIVE.lock().unwrap_or_else(|e| e.into_inner());
            if active.0 == 0 {
                FIRED.store(false, Ordering::SeqCst);
                // A handler still running on another thread when the last run ended may
                // have asked for a stop after it was cleared: not this run's signal.
                interrupt::clear();
                // SAFETY: sigaction with a zeroed struct reads the current action; the new
                // one is a plain handler with an empty mask.
                unsafe {
                    let mut old: libc::sigaction = std::mem::zeroed();
                    if libc::sigaction(libc::SIGINT, std::ptr::null(), &mut old) == 0
                        && old.sa_sigaction != libc::SIG_IGN
                        && old.sa_flags & libc::SA_SIGINFO == 0
                    {
                        PREVIOUS.store(old.sa_sigaction, Ordering::SeqCst);
                        let mut new: libc::sigaction = std::mem::zeroed();
                        new.sa_sigaction = on_sigint as extern "C" fn(libc::c_int) as usize;
                        libc::sigemptyset(&mut new.sa_mask);
                        new.sa_flags = old.sa_flags & libc::SA_ONSTACK;
                        if libc::sigaction(libc::SIGINT, &new, std::ptr::null_mut()) == 0 {
                            active.1 = Some(old);
                        }
                    }
                }
            }
            active.0 += 1;
            Watch
        }
    }

    impl Drop for Watch {
        fn drop(&mut self) {
            let mut active = ACTIVE.lock().unwrap_or_else(|e| e.into_inner());
            active.0 -= 1;
            if active.0 == 0 {
                if let Some(old) = active.1.take()
                    && still_ours()
                {
                    // SAFETY: puts back the action read in `start`.
                    unsafe {
                        libc::sigaction(libc::SIGINT, &old, std::ptr::null_mut());
                    }
                    if FIRED.load(Ordering::SeqCst) && old.sa_sigaction == libc::SIG_DFL {
                        // No Python handler to tell: the default action, as without us.
                        // SAFETY: raising a signal in this process.
                        unsafe {
                            libc::raise(libc::SIGINT);
                        }
                    }
                }
                interrupt::clear();
            }
        }
    }

    /// Whether our handler is still SIGINT's: Python code on another thread may have set
    /// a handler of its own (`signal.signal`) meanwhile, which is then left in place.
    fn still_ours() -> bool {
        // SAFETY: sigaction with a null new action only reads the current one.
        unsafe {
            let mut current: libc::sigaction = std::mem::zeroed();
            libc::sigaction(libc::SIGINT, std::ptr::null(), &mut current) == 0
                && current.sa_sigaction == on_sigint as extern "C" fn(libc::c_int) as usize
        }
    }

    /// Whether SIGINT came since the first of the runs under way started.
    pub fn fired() -> bool {
        FIRED.load(Ordering::SeqCst)
    }
}

/// Elsewhere: no handler of ours; a run goes on to its end.
#[cfg(not(unix))]
mod sigint {
    pub struct Watch;
    impl Watch {
        pub fn start() -> Watch {
            Watch
        }
    }
    pub fn fired() -> bool {
        false
    }
}

/// `argv` with `--spec=PATH` after the command when the spec came from a file (for the
/// provenance's command line), and the spec to use.
fn with_spec(spec: Option<&Spec>, mut argv: Vec<String>) -> (Vec<String>, Option<ReadSpec>) {
    if let Some(Spec { file: Some(p), .. }) = spec {
        argv.insert(2.min(argv.len()), format!("--spec={}", p.display()));
    }
    (argv, spec.map(|s| s.read.clone()))
}

/// What `simulate` returns: the summary (JSON text), the column names, the arrays.
type Simulated<'py> = (String, Vec<String>, Vec<Bound<'py, PyArray1<f64>>>);

/// `simulate`: the summary (JSON text) and the columns (names, arrays).
#[pyfunction]
#[pyo3(signature = (spec, argv))]
fn simulate<'py>(
    py: Python<'py>,
    spec: Option<PyRef<'py, Spec>>,
    argv: Vec<String>,
) -> PyResult<Simulated<'py>> {
    let (argv, read) = with_spec(spec.as_deref(), argv);
    let done = interruptible(py, move || {
        let (cli, inv) = cli::parse(&argv).map_err(Failure::Clap)?;
        let Command::Simulate(mut args) = cli.command else {
            return Err(Failure::Cli(CliError::Run("internal: not simulate".into())));
        };
        args.spec.preloaded = read;
        args.quiet = true;
        Invocation::scoped(inv, || gyro_sim::cli::simulate::simulate(&args, true))
            .map_err(Failure::Cli)
    })?;
    let summary = done.summary.to_json();
    let columns = done.columns.unwrap_or_default();
    let arrays = columns
        .values
        .into_iter()
        .map(|v| PyArray1::from_vec(py, v))
        .collect();
    Ok((summary, columns.names, arrays))
}

/// A study (`regime`, `attractors`, `continuation`, `optimize`, `heading-sweep`, `sweep-pto`, `chirp-map`, `power-map`): the JSON text `--json`
/// prints.
#[pyfunction]
#[pyo3(signature = (spec, argv))]
fn study(py: Python<'_>, spec: Option<PyRef<'_, Spec>>, argv: Vec<String>) -> PyResult<String> {
    let (argv, read) = with_spec(spec.as_deref(), argv);
    interruptible(py, move || {
        let (cli, inv) = cli::parse(&argv).map_err(Failure::Clap)?;
        Invocation::scoped(inv, || match cli.command {
            Command::Regime(mut a) => {
                a.case.spec.preloaded = read;
                gyro_sim::cli::regime::json(&a)
            }
            Command::Attractors(mut a) => {
                a.case.harmonic.spec.preloaded = read;
                gyro_sim::cli::attractors::json(&a, &())
            }
            Command::Continuation(mut a) => {
                a.spec.preloaded = read;
                gyro_sim::cli::continuation::json(&a)
            }
            Command::Optimize(mut a) => {
                a.spec.preloaded = read;
                gyro_sim::cli::optimize::json(&a)
            }
            Command::HeadingSweep(mut a) => {
                a.spec.preloaded = read;
                gyro_sim::cli::heading_sweep::json(&a, &())
            }
            Command::SweepPto(mut a) => {
                a.case.spec.preloaded = read;
                gyro_sim::cli::sweep_pto::json(&a, &())
            }
            Command::ChirpMap(mut a) => {
                a.spec.preloaded = read;
                gyro_sim::cli::chirp_map::json(&a, &())
            }
            Command::PowerMap(mut a) => {
                a.spec.preloaded = read;
                gyro_sim::cli::power_map::json(&a, &())
            }
            _ => Err(CliError::Run("internal: not a study".into())),
        })
        .map_err(Failure::Cli)
    })
}

/// The case list of a study command line (`["gyro-sim", "cases", STUDY, …]`).
#[pyfunction]
fn case_lines(py: Python<'_>, argv: Vec<String>) -> PyResult<Vec<String>> {
    interruptible(py, move || cases::case_lines(&argv).map_err(Failure::Cli))
}

/// Runs case lines: their result lines, in order.
#[pyfunction]
#[pyo3(signature = (lines, specs = None))]
fn run_case_lines(
    py: Python<'_>,
    lines: Vec<String>,
    specs: Option<HashMap<String, String>>,
) -> PyResult<Vec<String>> {
    let specs: SpecTexts = specs.unwrap_or_default();
    interruptible(py, move || {
        cases::run_lines(&lines, &specs).map_err(Failure::Cli)
    })
}

/// Merges result lines into the study's `--json` output.
#[pyfunction]
#[pyo3(signature = (lines, study, specs = None))]
fn merge_lines(
    py: Python<'_>,
    lines: Vec<String>,
    study: &str,
    specs: Option<HashMap<String, String>>,
) -> PyResult<String> {
    let study = match study {
        "power-map" => Study::PowerMap,
        "sweep-pto" => Study::SweepPto,
        "chirp-map" => Study::ChirpMap,
        "attractors" => Study::Attractors,
        other => {
            return Err(PyValueError::new_err(format!(
                "study: expected power-map, sweep-pto, chirp-map or attractors, found {other:?}"
            )));
        }
    };
    let specs: SpecTexts = specs.unwrap_or_default();
    interruptible(py, move || {
        cases::merge_lines(&lines, study, &specs).map_err(Failure::Cli)
    })
}

/// The extension module.
#[pymodule]
fn _gyro(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("SpecError", py.get_type::<SpecError>())?;
    m.add("RunError", py.get_type::<RunError>())?;
    m.add_class::<Spec>()?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(study, m)?)?;
    m.add_function(wrap_pyfunction!(case_lines, m)?)?;
    m.add_function(wrap_pyfunction!(run_case_lines, m)?)?;
    m.add_function(wrap_pyfunction!(merge_lines, m)?)?;
    Ok(())
}
