//! What the study commands (`regime`, `sweep-pto`, `chirp-map`, `power-map`) share:
//! the harmonic-case and steady-state flag groups, the tolerance group, the report flags
//! (`--json`, `--quiet`), the value-list
//! parser (`4:16:1`, `3,5,8`), the progress bar over cases, number formatting, the
//! early check of an output path, and the `--plot FILE.png` of each study ([`PlotFile`]).

use std::fmt::Display;
use std::io::Write;
use std::path::Path;

use clap::Args;

use super::CliError;
use super::args::{Num, num, tolerances};
use super::budget::count;
use gyro_engine::output::{TempFile, WriteMode};
use gyro_engine::studies::{RegimeOptions, StudyError};
use gyro_plot::draw::RenderError;

/// DOP853's tolerances (the studies always integrate with DOP853).
#[derive(Debug, Args)]
pub struct ToleranceArgs {
    /// Relative tolerance of DOP853 (> 2.3e-15, i.e. 10 machine epsilons, and ≤ 0.1).
    #[arg(long, value_name = "TOL", default_value = "1e-9", value_parser = num, allow_hyphen_values = true)]
    pub rtol: Num,

    /// Absolute tolerance of DOP853 (> 0 and ≤ 0.1).
    #[arg(long, value_name = "TOL", default_value = "1e-9", value_parser = num, allow_hyphen_values = true)]
    pub atol: Num,
}

impl ToleranceArgs {
    /// `(rtol, atol)`, checked.
    pub fn values(&self) -> Result<(f64, f64), CliError> {
        tolerances(&self.rtol, &self.atol)
    }
}

/// The transient, the classified window and the Lyapunov averaging of a steady state,
/// and the tolerances it is integrated with.
#[derive(Debug, Args)]
pub struct SteadyArgs {
    /// Forcing periods integrated from rest and discarded before the window.
    #[arg(
        long,
        value_name = "N",
        default_value_t = 100,
        allow_hyphen_values = true
    )]
    pub transient_periods: usize,

    /// Forcing periods in the classified window (48 admits branch counts up to 16, each
    /// confirmed at 2N and 3N).
    #[arg(
        long,
        value_name = "N",
        default_value_t = 48,
        allow_hyphen_values = true
    )]
    pub window_periods: usize,

    /// Forcing periods the largest Lyapunov exponent is averaged over, after 10 periods
    /// of alignment from the window's start (full model only); 0 skips it.
    #[arg(
        long,
        value_name = "N",
        default_value_t = 200,
        allow_hyphen_values = true
    )]
    pub lyapunov_periods: usize,

    #[command(flatten)]
    pub tolerances: ToleranceArgs,
}

impl SteadyArgs {
    /// The regime options, with the tolerances.
    pub fn options(&self) -> Result<RegimeOptions, CliError> {
        let (rtol, atol) = self.tolerances.values()?;
        let periods = "forcing periods";
        count(
            "--transient-periods",
            self.transient_periods as u64,
            0,
            periods,
        )?;
        count("--window-periods", self.window_periods as u64, 1, periods)?;
        count(
            "--lyapunov-periods",
            self.lyapunov_periods as u64,
            0,
            periods,
        )?;
        if self.lyapunov_periods == 1 {
            return Err(CliError::flag(
                "--lyapunov-periods",
                "0 (skip) or at least 2 forcing periods",
                "1",
            ));
        }
        Ok(RegimeOptions {
            transient_periods: self.transient_periods,
            window_periods: self.window_periods,
            lyapunov_periods: self.lyapunov_periods,
            rtol,
            atol,
            ..RegimeOptions::default()
        })
    }
}

/// What a study prints: `--json`, `--quiet`.
#[derive(Debug, Args)]
pub struct ReportArgs {
    /// Print the result as one JSON object on stdout.
    #[arg(long)]
    pub json: bool,

    /// No progress bar and no notes on stderr.
    #[arg(long, short)]
    pub quiet: bool,
}

impl ReportArgs {
    /// Whether notes go to stderr: neither `--quiet` nor `--json`.
    pub fn notes(&self) -> bool {
        !self.quiet && !self.json
    }
}

/// The most values a list may expand to.
pub const MAX_LIST: usize = 10_000;

/// A list of numbers as typed (`4:16:1`, `3,5,8`, `4,6:10:2`): the values, in order, and
/// the text.
#[derive(Clone, Debug, PartialEq)]
pub struct List {
    /// The expanded values.
    pub values: Vec<f64>,
    /// The text as typed.
    pub text: String,
}

/// Clap value parser of [`List`]: comma-separated items, each a number or an inclusive
/// range `A:B:STEP` (STEP > 0, A ≤ B; the values `A + k·STEP` up to B, with B itself when
/// it lies on the grid within 1e-9 steps).
pub fn list(s: &str) -> Result<List, String> {
    let expected = "a comma-separated list of numbers or ranges A:B:STEP";
    let mut values = Vec::new();
    for item in s.split(',') {
        let item = item.trim();
        let parts: Vec<&str> = item.split(':').collect();
        let parse = |x: &str| {
            x.trim()
                .parse::<f64>()
                .map_err(|_| format!("expected {expected}; `{item}` is not"))
        };
        match parts.as_slice() {
            [x] => values.push(parse(x)?),
            [a, b, step] => {
                let (a, b, step) = (parse(a)?, parse(b)?, parse(step)?);
                if !(a.is_finite() && b.is_finite() && step.is_finite() && step > 0.0 && a <= b) {
                    return Err(format!(
                        "expected a range A:B:STEP with A ≤ B and STEP > 0, found `{item}`"
                    ));
                }
                let steps = ((b - a) / step + 1e-9).floor();
                if steps + 1.0 > MAX_LIST as f64 {
                    return Err(format!(
                        "expected at most {MAX_LIST} values, `{item}` has more"
                    ));
                }
                let n = steps as usize;
                for k in 0..=n {
                    let x = a + k as f64 * step;
                    // Snap the last value onto B when B is on the grid.
                    values.push(if k == n && (x - b).abs() <= 1e-9 * step {
                        b
                    } else {
                        x
                    });
                }
            }
            _ => return Err(format!("expected {expected}, found `{item}`")),
        }
        if values.len() > MAX_LIST {
            return Err(format!("expected at most {MAX_LIST} values"));
        }
    }
    Ok(List {
        values,
        text: s.to_owned(),
    })
}

impl List {
    /// The values, each checked by `ok`; the error names `flag`, `what` and the first
    /// offending value.
    pub fn checked(
        &self,
        flag: &str,
        what: &str,
        ok: impl Fn(f64) -> bool,
    ) -> Result<Vec<f64>, CliError> {
        if let Some(bad) = self.values.iter().find(|&&x| !ok(x)) {
            return Err(CliError::flag(
                flag,
                what,
                &format!("{} (in {})", bad, self.text),
            ));
        }
        Ok(self.values.clone())
    }
}

/// A study's failure: exit 1 (exit 2 for an excitation out of range, which the flag
/// checks should have caught).
pub fn study_failed(command: &str, e: StudyError) -> CliError {
    match e {
        StudyError::Excitation(e) => CliError::Usage(e.to_string()),
        e => CliError::Run(format!("{command}: {e}")),
    }
}

/// Writes `text` and a newline to stdout; a closed pipe (`| head`) is not an error.
pub fn emit(text: &str) -> Result<(), CliError> {
    let mut out = std::io::stdout().lock();
    match writeln!(out, "{text}").and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        Err(e) => Err(CliError::Run(format!("writing to stdout failed: {e}"))),
    }
}

/// `value` as one line of JSON on stdout.
pub fn emit_json<T: serde::Serialize>(command: &str, value: &T) -> Result<(), CliError> {
    emit(&to_json(command, value)?)
}

/// `value` as one line of JSON, as `--json` prints it.
pub fn to_json<T: serde::Serialize>(command: &str, value: &T) -> Result<String, CliError> {
    serde_json::to_string(value)
        .map_err(|e| CliError::Run(format!("{command}: JSON output failed: {e}")))
}

/// Whether an `--out` value is `-`: the CSV goes to stdout.
pub fn is_stdout(path: &Path) -> bool {
    path.as_os_str() == "-"
}

/// `--out -` and `--json` cannot share stdout.
pub fn check_stdout_conflict(out: Option<&Path>, json: bool) -> Result<(), CliError> {
    if json && out.is_some_and(is_stdout) {
        return Err(CliError::Usage(
            "--out - and --json both write to stdout: give --out a file, or leave out --json"
                .to_owned(),
        ));
    }
    Ok(())
}

/// An output path must name a file in an existing directory (checked before the run).
/// What is there may be a regular file (replaced on success), a symlink (its target is),
/// or a device, FIFO or `/proc/self/fd/N` (written directly): see docs/cli.md,
/// "Outputs are written safely".
pub fn check_output_path(flag: &str, path: &Path) -> Result<(), CliError> {
    let shown = path.display().to_string();
    if path.file_name().is_none() || path.is_dir() {
        return Err(CliError::flag(flag, "a file path", &shown));
    }
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    if !parent.is_dir() {
        return Err(CliError::flag(
            flag,
            "a file in an existing directory",
            &format!("{shown} (no directory {})", parent.display()),
        ));
    }
    Ok(())
}

/// `--plot FILE.png` checked before anything runs (as `simulate --plot` is): a file in an
/// existing directory, its name ending in `.png` (the encoder picks the format by the
/// extension), not the path of another output (`others`: flag and path).
pub fn check_plot(plot: Option<&Path>, others: &[(&str, Option<&Path>)]) -> Result<(), CliError> {
    let Some(p) = plot else {
        return Ok(());
    };
    let shown = p.display().to_string();
    check_output_path("--plot", p)?;
    if !p.extension().is_some_and(|e| e.eq_ignore_ascii_case("png")) {
        return Err(CliError::flag(
            "--plot",
            "a file name ending in .png",
            &shown,
        ));
    }
    if let Some((flag, _)) = others.iter().find(|(_, o)| *o == Some(p)) {
        let expected = format!("a path other than {flag}'s");
        return Err(CliError::flag("--plot", &expected, &shown));
    }
    Ok(())
}

/// The PNG of a study's `--plot`: its temporary file is claimed before the run (so that
/// an unwritable directory is reported then, exit 2), the picture rendered into it after
/// the run, checked complete and renamed onto the requested path (docs/cli.md §10.1).
/// Dropped unwritten, it removes the temporary file.
pub struct PlotFile {
    temp: TempFile,
}

impl PlotFile {
    /// The temporary file of `plot` (`None`: no `--plot`), created now.
    pub fn claim(plot: Option<&Path>) -> Result<Option<PlotFile>, CliError> {
        plot.map(|p| {
            gyro_plot::plot::png_temp_file(p)
                .map(|temp| PlotFile { temp })
                .map_err(|e| CliError::Usage(format!("--plot: cannot write {}: {e}", p.display())))
        })
        .transpose()
    }

    /// Renders the PNG with `render` into the temporary file, checks it is complete,
    /// renames it into place and, if `note`, says so on stderr. A failure is exit 1
    /// naming `--plot`, the file and the operating system's reason.
    pub fn write(
        self,
        note: bool,
        render: impl FnOnce(&Path) -> Result<(), RenderError>,
    ) -> Result<(), CliError> {
        let path = self.temp.final_path().to_path_buf();
        let failed = |e: &dyn Display| {
            CliError::Run(format!("--plot: writing {} failed: {e}", path.display()))
        };
        render(self.temp.temp_path()).map_err(|e| match e {
            // The OS's reason, not the encoder's wrapping of it.
            RenderError::Io(source) => failed(&source),
            RenderError::Draw(m) => failed(&format!("drawing failed: {m}")),
            e => failed(&e),
        })?;
        if self.temp.mode() == WriteMode::Rename {
            super::outputs::check_png_complete(self.temp.temp_path()).map_err(|e| failed(&e))?;
        }
        self.temp.commit().map_err(|e| failed(&e))?;
        if note {
            eprintln!("wrote plot {}", path.display());
        }
        Ok(())
    }
}

/// `x` with `digits` significant digits, trailing zeros trimmed; a real minus sign.
pub fn sig(x: f64, digits: usize) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let a = x.abs();
    let s = if !(1e-4..1e9).contains(&a) {
        format!("{x:.*e}", digits.saturating_sub(1))
    } else {
        let raw = digits as i32 - 1 - a.log10().floor() as i32;
        let decimals = raw.max(0) as usize;
        let x = if raw < 0 {
            let unit = 10f64.powi(-raw);
            (x / unit).round() * unit
        } else {
            x
        };
        let s = format!("{x:.decimals$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_owned()
        } else {
            s
        }
    };
    s.replace('-', "−")
}

/// A power with its unit: `812 W`, `1.23 kW`, `4.56 MW`.
pub fn power(w: f64) -> String {
    let a = w.abs();
    if a >= 1e6 {
        format!("{} MW", sig(w / 1e6, 3))
    } else if a >= 1e3 {
        format!("{} kW", sig(w / 1e3, 3))
    } else {
        format!("{} W", sig(w, 3))
    }
}

/// The regime in words: `period 2 (2 branches of ε̇_a)`, `chaotic (> 16 branches)`.
pub fn regime_words(branches: Option<usize>, amplitude: Option<usize>, chaotic: bool) -> String {
    let plural = |n: usize| if n == 1 { "branch" } else { "branches" };
    let amp = match amplitude {
        Some(n) => format!("{n} {} of ε̇_a", plural(n)),
        None => "ε̇_a: > 16 branches or undetermined".to_owned(),
    };
    match (branches, chaotic) {
        (Some(n), _) => format!("period {n} ({amp})"),
        (None, true) => "chaotic (> 16 branches)".to_owned(),
        (None, false) => "period undetermined (window too short)".to_owned(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lists() {
        assert_eq!(list("4:16:1").unwrap().values.len(), 13);
        let v = list("3:15:0.5").unwrap().values;
        assert_eq!((v.len(), v[0], v[24]), (25, 3.0, 15.0));
        assert_eq!(list("3, 5,8").unwrap().values, [3.0, 5.0, 8.0]);
        assert_eq!(
            list("1,4:8:2,10").unwrap().values,
            [1.0, 4.0, 6.0, 8.0, 10.0]
        );
        let v = list("0:1:0.1").unwrap().values;
        assert_eq!((v.len(), v[10]), (11, 1.0));
        assert_eq!(list("0:1:0.3").unwrap().values.len(), 4);
        for bad in [
            "", "a", "1:2", "2:1:1", "1:2:0", "1:2:-1", "1:2:3:4", "0:1e9:1",
        ] {
            assert!(list(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn plot_paths_are_checked_before_the_run() {
        let dir = std::env::temp_dir();
        let png = dir.join("x.png");
        assert!(check_plot(None, &[]).is_ok());
        assert!(check_plot(Some(&png), &[("--out", None)]).is_ok());
        assert!(check_plot(Some(&dir.join("X.PNG")), &[]).is_ok());
        let message = |r: Result<(), CliError>| match r {
            Err(CliError::Usage(m)) => m,
            other => panic!("{other:?}"),
        };
        let m = message(check_plot(Some(&dir.join("x.jpg")), &[]));
        assert!(
            m.starts_with("--plot: expected a file name ending in .png"),
            "{m}"
        );
        let m = message(check_plot(Some(&dir.join("none/x.png")), &[]));
        assert!(m.contains("an existing directory"), "{m}");
        let m = message(check_plot(Some(&png), &[("--out", Some(&png))]));
        assert_eq!(
            m,
            format!(
                "--plot: expected a path other than --out's, found {}",
                png.display()
            )
        );
    }

    #[test]
    fn formatting() {
        assert_eq!(sig(-0.2412, 2), "−0.24");
        assert_eq!(sig(1234.5, 3), "1230");
        assert_eq!(power(1234.5), "1.23 kW");
        assert_eq!(power(812.0), "812 W");
        assert_eq!(power(0.0), "0 W");
    }
}
