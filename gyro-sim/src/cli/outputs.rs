//! The outputs of one run of `simulate` — the CSV rows, the plot, and the samples kept in
//! memory for a caller that wants them as arrays (the Python package) — for a run of one
//! coordinate or of many: opened before the run (so an unwritable path is reported at
//! once), fed sample by sample, closed after it (CSV closed, plot rendered, both renamed
//! into place; nothing left behind on failure).

use std::ops::ControlFlow;
use std::path::{Path, PathBuf};

use gyro_engine::output::{CSV_HEADER, CsvWriter, TempFile, WriteMode};
use gyro_engine::simulate::Sample;
use gyro_plot::plot::{self, PlotCollector, PlotError, PlotLabels};

use super::CliError;
use super::study::is_stdout;

/// The CSV and plot of a run in progress.
pub struct RunOutputs {
    csv: Option<CsvWriter>,
    plot_temp: Option<TempFile>,
    collector: Option<PlotCollector>,
    write_error: Option<std::io::Error>,
    to_stdout: bool,
    plot_path: Option<PathBuf>,
    out_path: Option<PathBuf>,
    memory: Option<Columns>,
}

/// The samples of a run as columns, named as the CSV's (docs/cli.md §3.1, §3.5).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Columns {
    /// The column names, the CSV header's.
    pub names: Vec<String>,
    /// One vector per name, a value per sample.
    pub values: Vec<Vec<f64>>,
}

impl Columns {
    /// Empty columns with room for `rows` samples: grown by doubling instead, the
    /// columns of a long run would be copied and their pages touched twice over.
    fn new(extra: &[String], rows: usize) -> Columns {
        let names: Vec<String> = CSV_HEADER
            .split(',')
            .map(str::to_owned)
            .chain(extra.iter().cloned())
            .collect();
        Columns {
            values: (0..names.len()).map(|_| Vec::with_capacity(rows)).collect(),
            names,
        }
    }

    fn push(&mut self, s: &Sample, extra: &[f64]) {
        let row = [
            s.t, s.eps, s.eps_dot, s.power_w, s.angle[0], s.angle[1], s.angle[2], s.c_pto,
        ];
        // As the CSV writer: a missing extra value would be an empty cell there, NaN here.
        let extra =
            (0..self.names.len() - row.len()).map(|k| extra.get(k).copied().unwrap_or(f64::NAN));
        for (col, v) in self.values.iter_mut().zip(row.into_iter().chain(extra)) {
            col.push(v);
        }
    }

    /// The column `name`, if there is one.
    pub fn get(&self, name: &str) -> Option<&[f64]> {
        let i = self.names.iter().position(|n| n == name)?;
        Some(&self.values[i])
    }
}

/// The samples of a grid every `dt_out` over `[t0, t_end]`, its end included (a hint:
/// capped at a million rows: past that, growing by doubling costs little).
fn expected_rows(t0: f64, t_end: f64, dt_out: f64) -> usize {
    let n = ((t_end - t0) / dt_out).floor() + 2.0;
    if n.is_finite() && n > 0.0 {
        n.min(1e6) as usize
    } else {
        0
    }
}

/// What the outputs came to.
pub enum Closed {
    /// Everything written: the CSV's rows, whether it went to a regular file, and the
    /// samples kept in memory if they were asked for.
    Done {
        rows: u64,
        csv_renamed: bool,
        columns: Option<Columns>,
    },
    /// `--out -` and stdout was closed (`| head`): the run stopped after `rows` rows.
    StdoutClosed { rows: u64 },
}

/// What a run's outputs came to, as its summary and its caller need it.
pub struct Written {
    /// CSV rows written.
    pub rows: u64,
    /// Whether the CSV went to a regular file (renamed into place): then it gets its
    /// provenance beside it.
    pub csv_renamed: bool,
    /// `--out -` and stdout was closed (`| head`): the run stopped there.
    pub stdout_closed: bool,
    /// The samples kept in memory, if they were asked for.
    pub columns: Option<Columns>,
}

impl From<Closed> for Written {
    fn from(closed: Closed) -> Written {
        match closed {
            Closed::Done {
                rows,
                csv_renamed,
                columns,
            } => Written {
                rows,
                csv_renamed,
                stdout_closed: false,
                columns,
            },
            Closed::StdoutClosed { rows } => Written {
                rows,
                csv_renamed: false,
                stdout_closed: true,
                columns: None,
            },
        }
    }
}

impl RunOutputs {
    /// Opens `out` (CSV with `extra` columns after the contract's eight) and `plot`
    /// over the run `[t0, t_end]`; with `keep = Some(dt_out)`, the samples (one every
    /// `dt_out`) are also kept in memory.
    pub fn open(
        out: Option<&Path>,
        plot: Option<&Path>,
        extra: &[String],
        (t0, t_end): (f64, f64),
        keep: Option<f64>,
    ) -> Result<RunOutputs, CliError> {
        let usage_io = |flag: &str, path: &Path, e: std::io::Error| {
            CliError::Usage(format!("{flag}: cannot write {}: {e}", path.display()))
        };
        let csv = match out {
            Some(p) if is_stdout(p) => Some(
                CsvWriter::stdout_with(extra).map_err(|e| usage_io("--out", Path::new("-"), e))?,
            ),
            Some(p) => Some(CsvWriter::create_with(p, extra).map_err(|e| usage_io("--out", p, e))?),
            None => None,
        };
        let to_stdout = csv.as_ref().is_some_and(|w| w.mode() == WriteMode::Stdout);
        let plot_temp = match plot {
            Some(p) => Some(plot::png_temp_file(p).map_err(|e| usage_io("--plot", p, e))?),
            None => None,
        };
        Ok(RunOutputs {
            csv,
            plot_temp,
            collector: plot.map(|_| PlotCollector::new(t0, t_end)),
            write_error: None,
            to_stdout,
            plot_path: plot.map(Path::to_path_buf),
            out_path: out.map(Path::to_path_buf),
            memory: keep.map(|dt_out| Columns::new(extra, expected_rows(t0, t_end, dt_out))),
        })
    }

    /// Whether anything wants samples (the dense output costs evaluations).
    pub fn wants_samples(&self) -> bool {
        self.csv.is_some() || self.collector.is_some() || self.memory.is_some()
    }

    /// One sample, with its extra columns; `Break` when the CSV cannot be written.
    pub fn push(&mut self, s: &Sample, extra: &[f64]) -> ControlFlow<()> {
        if let Some(c) = self.collector.as_mut() {
            c.push(s);
        }
        if let Some(m) = self.memory.as_mut() {
            m.push(s, extra);
        }
        if let Some(w) = self.csv.as_mut()
            && let Err(e) = w.write_with(s, extra)
        {
            self.write_error = Some(e);
            return ControlFlow::Break(());
        }
        ControlFlow::Continue(())
    }

    /// After a successful run: closes the CSV, renders the plot with `labels`, renames
    /// both onto their paths.
    pub fn close(self, labels: impl FnOnce() -> PlotLabels) -> Result<Closed, CliError> {
        let RunOutputs {
            csv,
            plot_temp,
            collector,
            write_error,
            to_stdout,
            plot_path,
            out_path,
            memory,
        } = self;
        let closed = |e: &std::io::Error| to_stdout && e.kind() == std::io::ErrorKind::BrokenPipe;
        let stopped_early = |rows: u64| {
            if plot_path.is_some() {
                // The run did not reach its end: no plot of half of it.
                Err(CliError::Run(format!(
                    "--plot: not written: stdout (--out -) was closed after {rows} rows and the run stopped"
                )))
            } else {
                Ok(Closed::StdoutClosed { rows })
            }
        };
        if let Some(e) = write_error {
            let rows = csv.as_ref().map_or(0, CsvWriter::rows);
            if closed(&e) {
                return stopped_early(rows);
            }
            let p = out_path.as_deref().unwrap_or(Path::new("?"));
            return Err(CliError::Run(format!(
                "--out: writing {} failed: {e}; no output written",
                p.display()
            )));
        }
        let write_failed = |flag: &str, p: &Path, e: &dyn std::fmt::Display| {
            CliError::Run(format!("{flag}: writing {} failed: {e}", p.display()))
        };
        // Close the CSV (still under its temporary name), render the plot, rename both.
        let csv_done = match csv {
            Some(w) => {
                let p = w.final_path().to_path_buf();
                let rows = w.rows();
                match w.close() {
                    Ok(done) => Some(done),
                    Err(e) if closed(&e) => return stopped_early(rows),
                    Err(e) => return Err(write_failed("--out", &p, &e)),
                }
            }
            None => None,
        };
        let rows = csv_done.as_ref().map_or(0, |c| c.1);
        let csv_renamed = csv_done
            .as_ref()
            .is_some_and(|(t, _)| t.mode() == WriteMode::Rename);
        if let (Some(temp), Some(c)) = (&plot_temp, &collector) {
            let failed = |e: &dyn std::fmt::Display| write_failed("--plot", temp.final_path(), e);
            plot::render(temp.temp_path(), c, &labels()).map_err(|e| match e {
                // The OS's reason, not the encoder's wrapping of it.
                PlotError::Io { source, .. } => failed(&source),
                e => failed(&e),
            })?;
            if temp.mode() == WriteMode::Rename {
                check_png_complete(temp.temp_path()).map_err(|e| failed(&e))?;
            }
        }
        if let Some((temp, _)) = csv_done {
            let p = temp.final_path().to_path_buf();
            temp.commit().map_err(|e| write_failed("--out", &p, &e))?;
        }
        if let Some(temp) = plot_temp {
            let p = temp.final_path().to_path_buf();
            temp.commit().map_err(|e| write_failed("--plot", &p, &e))?;
        }
        Ok(Closed::Done {
            rows,
            csv_renamed,
            columns: memory,
        })
    }
}

/// The PNG encoder does not report a failure of its last buffered write (its
/// `BufWriter` is dropped unflushed): a full disk there would leave a truncated PNG to
/// be renamed over the previous one. A complete PNG ends with the IEND chunk.
pub fn check_png_complete(path: &Path) -> std::io::Result<()> {
    use std::io::{Read, Seek, SeekFrom};
    const IEND: [u8; 12] = [0, 0, 0, 0, b'I', b'E', b'N', b'D', 0xAE, 0x42, 0x60, 0x82];
    let mut f = std::fs::File::open(path)?;
    let mut tail = [0u8; 12];
    let complete = f.seek(SeekFrom::End(-12)).is_ok() && f.read_exact(&mut tail).is_ok();
    if complete && tail == IEND {
        Ok(())
    } else {
        Err(std::io::Error::other(
            "the PNG is incomplete (its last write failed: is the disk full?)",
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_png_without_its_iend_chunk_is_incomplete() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("x.png");
        let mut png = b"\x89PNG\r\n\x1a\n".to_vec();
        png.extend([0, 0, 0, 0, b'I', b'E', b'N', b'D', 0xAE, 0x42, 0x60, 0x82]);
        std::fs::write(&p, &png).unwrap();
        check_png_complete(&p).unwrap();
        std::fs::write(&p, &png[..png.len() - 4]).unwrap();
        let e = check_png_complete(&p).unwrap_err();
        assert!(e.to_string().contains("incomplete"), "{e}");
        std::fs::write(&p, b"").unwrap();
        assert!(check_png_complete(&p).is_err());
    }

    #[test]
    fn kept_columns_have_room_for_every_sample_of_the_grid() {
        use gyro_engine::integrate::{Dop853, GridSampler, Solver};
        // The grid of a run's samples, as simulate takes them: its count must fit the
        // room reserved, or the columns would be copied as they grow.
        for (t_end, dt) in [(300.0, 0.01), (1.0, 0.3), (0.05, 0.01), (7.0, 7.0)] {
            let mut rows = 0usize;
            let mut grid = GridSampler::new(dt, |_t, _y: [f64; 2]| {
                rows += 1;
                ControlFlow::Continue(())
            });
            let mut sys = |_t: f64, y: &[f64; 2]| [y[1], -y[0]];
            Dop853::new(gyro_engine::integrate::Options::default())
                .integrate(&mut sys, 0.0, [1.0, 0.0], t_end, &mut grid)
                .unwrap();
            let room = expected_rows(0.0, t_end, dt);
            assert!(
                room >= rows && room <= rows + 1,
                "{t_end}/{dt}: {rows} rows, room {room}"
            );
        }
        assert_eq!(expected_rows(0.0, 1e9, 1e-3), 1_000_000);
        assert_eq!(expected_rows(0.0, 1e300, 1e-300), 0);
        assert_eq!(expected_rows(0.0, f64::NAN, 0.01), 0);
    }
}
