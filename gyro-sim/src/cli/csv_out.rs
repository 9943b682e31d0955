//! The `--out FILE.csv` of a study (`power-map`, `basins`): claimed before the run through
//! the engine's [`TempFile`] (so an unwritable directory is reported at once, exit 2),
//! written after it under the temporary name, synced and renamed onto the path, with the
//! command's JSON beside a regular file (`gyro_engine::output::write_sidecar`); `-` writes
//! to stdout, a device, FIFO or `/proc/self/fd` path directly (docs/cli.md §10.1).

use std::io::{BufWriter, Write};
use std::path::Path;

use gyro_engine::output::{TempFile, WriteMode, write_sidecar};

use super::CliError;
use super::study::{check_output_path, check_stdout_conflict, is_stdout};

/// Checks `--out` before anything runs: not `-` with `--json`, a file in an existing
/// directory.
pub fn check(out: Option<&Path>, json: bool) -> Result<(), CliError> {
    check_stdout_conflict(out, json)?;
    match out {
        Some(p) if !is_stdout(p) => check_output_path("--out", p),
        _ => Ok(()),
    }
}

/// A claimed `--out`.
pub struct CsvOut {
    temp: TempFile,
}

impl CsvOut {
    /// The temporary file of `out` (`None`: no `--out`), created now.
    pub fn claim(out: Option<&Path>) -> Result<Option<CsvOut>, CliError> {
        let Some(p) = out else {
            return Ok(None);
        };
        let temp = if is_stdout(p) {
            TempFile::stdout()
        } else {
            TempFile::new(p, "")
                .map_err(|e| CliError::Usage(format!("--out: cannot write {}: {e}", p.display())))?
        };
        Ok(Some(CsvOut { temp }))
    }

    /// Writes `header` and the rows `body` writes, renames the file into place and (for a
    /// regular file) writes `sidecar` beside it; with `note`, says so on stderr with the
    /// number of `rows`. A closed stdout (`--out - | head`) is not an error.
    pub fn write(
        self,
        header: &str,
        body: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
        sidecar: impl FnOnce() -> String,
        (note, rows): (bool, usize),
    ) -> Result<(), CliError> {
        let temp = self.temp;
        let p = temp.final_path().to_path_buf();
        let failed = |e: std::io::Error| {
            CliError::Run(format!("--out: writing {} failed: {e}", p.display()))
        };
        let mode = temp.mode();
        let written = (|| {
            let file = temp.create()?;
            let mut w = BufWriter::new(file);
            writeln!(w, "{header}")?;
            body(&mut w)?;
            let file = w.into_inner().map_err(|e| e.into_error())?;
            temp.sync(&file)
        })();
        match written {
            Err(e) if mode == WriteMode::Stdout && e.kind() == std::io::ErrorKind::BrokenPipe => {
                return Ok(());
            }
            r => r.map_err(failed)?,
        }
        temp.commit().map_err(failed)?;
        if mode == WriteMode::Rename {
            write_sidecar(&p, &sidecar()).map_err(failed)?;
        }
        if note {
            let to = if mode == WriteMode::Stdout {
                "to stdout".to_owned()
            } else {
                p.display().to_string()
            };
            eprintln!("wrote CSV {to} ({rows} rows)");
        }
        Ok(())
    }
}
