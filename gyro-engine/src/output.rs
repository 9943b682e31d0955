//! Writers for the results of a run: the streamed CSV of samples, the JSON summary, and
//! the discipline every output file follows (the CSV, the PNG plot, the figures).
//!
//! # Outputs are written safely
//!
//! [`TempFile::new`] looks at the requested path first:
//!
//! * **A regular file, or nothing yet** (the usual case): the data are written to a new
//!   temporary file in the same directory, created exclusively (`O_CREAT | O_EXCL`, never
//!   through a planted symlink) under a random name that still says what it is:
//!   `.NAME.tmp-PID-RANDOM` plus a suffix (`.png` for the plot, whose encoder picks the
//!   format by the extension). Only when it is complete is it renamed onto the requested
//!   path ([`TempFile::commit`]), and the directory is synced (Unix) so that the rename
//!   survives a crash. A [`TempFile`] dropped without being committed removes its
//!   temporary file, so a failed run leaves the requested path as it was.
//! * **A symlink** is followed (relative links against their own directory, up to 40
//!   hops) and the temporary file is renamed onto its *target*: the target gets the new
//!   content, the link stays a link. A dangling link gets its target created.
//! * **Anything else that exists** — a character or block device (`/dev/null`,
//!   `/dev/full`), a FIFO, a socket — and every path through `/proc` (`/dev/stdout` →
//!   `/proc/self/fd/1`) is written **directly**: opened for writing in place, nothing
//!   created or renamed ([`WriteMode::Direct`]); a rename would replace the device node
//!   or the link by a regular file (as root, `/dev/null` itself). Nothing is left to
//!   remove if the run fails.
//! * [`TempFile::stdout`] writes to the process's standard output ([`WriteMode::Stdout`]).
//!
//! Before creating a temporary file, the directory is searched for temporary files of
//! the same final name left by processes that no longer exist (their PID is in the name;
//! Linux only, where `/proc/PID` tells), and those are removed.
//!
//! Every temporary file is registered in a process-wide registry from its creation to
//! its rename or removal. [`install_cleanup_on_signals`] starts a thread that waits for
//! SIGINT, SIGTERM and SIGHUP, removes every registered file and exits with 128 + the
//! signal number (130, 143, 129), after one line on stderr:
//! `interrupted by SIGINT: removed 1 temporary file`.
//!
//! # CSV
//!
//! Header exactly `t,eps,eps_dot,power_w,roll,pitch,yaw,c_pto` (docs/cli.md §3.1): time (s),
//! precession angle ε (rad, unwrapped), rate ε̇ (rad/s), absorbed power `c_PTO ε̇²` (W), the
//! platform's roll δ, pitch θ and yaw ψ (**radians**, although the flags take degrees) and
//! the PTO damping c_PTO (N m s/rad). Rows stream through a 64 KiB buffer as the run
//! produces them; nothing is kept in memory.
//!
//! Numbers are written by [`write_f64`]: the *shortest* decimal that reads back as the
//! same `f64` (as serde_json writes floats, with its `zmij` formatter; about 4× faster than
//! `std`'s `Display`, which matters at millions of rows): plain notation with at least one
//! decimal (`0.0`, `4000.0`, `0.25`) for decimal exponents from −5 to 15 (`0.00001`), scientific
//! (`1.5e-7`, `2.5e+16`) outside. Every value is exact on reading back and no longer than
//! it needs to be. Times are the grid values `k·dt_out` as computed in floating point,
//! so a time may read `0.30000000000000004` (3 × 0.1).

use std::ffi::{OsStr, OsString};
use std::fs::{self, File, OpenOptions};
use std::io::{self, BufWriter, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard};

use serde::Serialize;
use tempfile::NamedTempFile;

use crate::simulate::Sample;

/// The CSV header, exactly (docs/cli.md §3.1).
pub const CSV_HEADER: &str = "t,eps,eps_dot,power_w,roll,pitch,yaw,c_pto";

/// Random characters in a temporary name (62⁶ ≈ 5.7·10¹⁰ names per PID).
const RANDOM_CHARS: usize = 6;

/// Symlinks followed at most when resolving an output path (as Linux's `ELOOP` limit).
const MAX_SYMLINKS: usize = 40;

/// The temporary files of this process that exist now: registered (under the lock) when
/// created, deregistered (under the lock) when renamed or removed. The signal thread
/// takes the lock, removes what is listed and exits while holding it, so no temporary
/// file is created or renamed after the cleanup began.
static TEMP_FILES: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn registry() -> MutexGuard<'static, Vec<PathBuf>> {
    // A panic elsewhere while holding the lock leaves a list that is still valid.
    TEMP_FILES.lock().unwrap_or_else(|e| e.into_inner())
}

fn deregister(files: &mut Vec<PathBuf>, path: &Path) {
    if let Some(i) = files.iter().position(|p| p == path) {
        files.swap_remove(i);
    }
}

/// The temporary files this process has created and not yet renamed or removed (the
/// ones a signal would remove).
pub fn pending_temp_files() -> Vec<PathBuf> {
    registry().clone()
}

/// How a [`TempFile`] delivers its data.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WriteMode {
    /// Written under a temporary name next to the target and renamed onto it on commit:
    /// the target was a regular file or did not exist.
    Rename,
    /// Written straight to the requested path, which exists and is not a regular file
    /// (a device, a FIFO, `/proc/self/fd/N`): nothing to rename, nothing to remove.
    Direct,
    /// Written to standard output.
    Stdout,
}

/// A file being written under a temporary name next to its final path (or, for special
/// files and stdout, written directly: see [`WriteMode`] and the module's documentation).
///
/// Dropped without [`commit`](TempFile::commit), it deletes the temporary file.
#[derive(Debug)]
pub struct TempFile {
    /// The path as requested.
    final_path: PathBuf,
    /// [`WriteMode::Rename`]: what the temporary file is renamed onto (`final_path` with
    /// its symlinks followed); otherwise `final_path`.
    target: PathBuf,
    /// Where writers write: the temporary file, or `final_path` itself, or `-`.
    temp_path: PathBuf,
    /// The exclusively created temporary file, until it is renamed or removed.
    temp: Option<NamedTempFile>,
    mode: WriteMode,
    /// [`WriteMode::Direct`] into a regular file (reached through `/proc`): append, as
    /// the shell's `>` or `>>` set it up, rather than overwrite from offset 0.
    append: bool,
}

/// What [`TempFile::new`] makes of a requested path.
enum Resolved {
    /// A regular file or a new one, at this path (symlinks followed).
    Rename(PathBuf),
    /// Write directly to the requested path; append to a regular file.
    Direct { append: bool },
}

/// Whether `p` lies in `/proc`, where the links (`/proc/self/fd/1` → `pipe:[…]`) are
/// not paths and nothing can be created or renamed.
fn in_proc(p: &Path) -> bool {
    std::path::absolute(p)
        .unwrap_or_else(|_| p.to_path_buf())
        .starts_with("/proc")
}

/// Follows symlinks from `path` and classifies what is there.
fn resolve(path: &Path) -> io::Result<Resolved> {
    let mut p = path.to_path_buf();
    let mut via_proc = in_proc(&p);
    let mut hops = 0;
    loop {
        let meta = match fs::symlink_metadata(&p) {
            Ok(m) => m,
            Err(e) if e.kind() == io::ErrorKind::NotFound => {
                return Ok(if via_proc {
                    Resolved::Direct { append: false }
                } else {
                    Resolved::Rename(p)
                });
            }
            Err(e) => return Err(e),
        };
        let kind = meta.file_type();
        if kind.is_dir() {
            return Err(io::Error::new(
                io::ErrorKind::IsADirectory,
                format!("`{}` is a directory", path.display()),
            ));
        }
        if kind.is_symlink() && !via_proc {
            hops += 1;
            if hops > MAX_SYMLINKS {
                return Err(io::Error::other(format!(
                    "`{}`: more than {MAX_SYMLINKS} levels of symbolic links",
                    path.display()
                )));
            }
            let link = fs::read_link(&p)?;
            p = match p.parent() {
                Some(dir) if link.is_relative() => dir.join(link),
                _ => link,
            };
            via_proc = in_proc(&p);
            continue;
        }
        if kind.is_file() && !via_proc {
            return Ok(Resolved::Rename(p));
        }
        // A device, a FIFO, a socket, or anything reached through /proc.
        let append = fs::metadata(path).is_ok_and(|m| m.is_file());
        return Ok(Resolved::Direct { append });
    }
}

/// The directory of `path` (`.` for a bare file name).
fn parent_dir(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

/// From what follows `.NAME.tmp-` in a temporary name, the PID of the process that made
/// it: `PID-RANDOM` plus `suffix` (this version), or `PID` plus `suffix` (earlier
/// versions' predictable names).
#[cfg_attr(not(target_os = "linux"), allow(dead_code))]
fn temp_name_pid(rest: &str, suffix: &str) -> Option<u32> {
    let digits = rest.bytes().take_while(u8::is_ascii_digit).count();
    let pid: u32 = rest[..digits].parse().ok().filter(|&p| p > 0)?;
    let tail = &rest[digits..];
    let tail = tail.strip_suffix(suffix).unwrap_or(tail);
    let random = tail.strip_prefix('-');
    let ok = tail.is_empty()
        || random.is_some_and(|r| !r.is_empty() && r.bytes().all(|b| b.is_ascii_alphanumeric()));
    ok.then_some(pid)
}

/// Removes the temporary files for `name` (with `suffix`) in `dir` whose process no
/// longer exists. Linux only: `/proc/PID` tells whether a process is alive; elsewhere
/// nothing is removed.
#[cfg(target_os = "linux")]
fn remove_stale(dir: &Path, name: &OsStr, suffix: &str) {
    let Some(name) = name.to_str() else { return };
    if !Path::new("/proc/self").exists() {
        return;
    }
    let Ok(entries) = fs::read_dir(dir) else {
        return;
    };
    let prefix = format!(".{name}.tmp-");
    let me = std::process::id();
    for entry in entries.flatten() {
        let file_name = entry.file_name();
        let pid = file_name
            .to_str()
            .and_then(|n| n.strip_prefix(&prefix))
            .and_then(|rest| temp_name_pid(rest, suffix));
        let Some(pid) = pid else { continue };
        if pid == me || Path::new("/proc").join(pid.to_string()).exists() {
            continue;
        }
        if entry.file_type().is_ok_and(|t| !t.is_dir()) {
            // Another process may have removed it first; nothing to report either way.
            let _ = fs::remove_file(entry.path());
        }
    }
}

#[cfg(not(target_os = "linux"))]
fn remove_stale(_dir: &Path, _name: &OsStr, _suffix: &str) {}

/// Syncs the directory `dir`, so that a rename in it is durable (Unix; file systems that
/// cannot sync a directory are not an error).
fn sync_dir(dir: &Path) -> io::Result<()> {
    #[cfg(unix)]
    {
        match File::open(dir).and_then(|d| d.sync_all()) {
            Err(e)
                if matches!(
                    e.kind(),
                    io::ErrorKind::InvalidInput | io::ErrorKind::Unsupported
                ) =>
            {
                Ok(())
            }
            r => r,
        }
    }
    #[cfg(not(unix))]
    {
        let _ = dir;
        Ok(())
    }
}

/// A [`File`] on this process's standard output (a duplicate of the descriptor).
fn stdout_file() -> io::Result<File> {
    #[cfg(unix)]
    {
        use std::os::fd::AsFd;
        Ok(File::from(io::stdout().as_fd().try_clone_to_owned()?))
    }
    #[cfg(windows)]
    {
        use std::os::windows::io::AsHandle;
        Ok(File::from(io::stdout().as_handle().try_clone_to_owned()?))
    }
    #[cfg(not(any(unix, windows)))]
    {
        Err(io::Error::new(
            io::ErrorKind::Unsupported,
            "writing to stdout as a file is not supported here",
        ))
    }
}

impl TempFile {
    /// Prepares writing `final_path` (see the module's documentation): for a regular
    /// file or a new path, creates the temporary file `.NAME.tmp-PID-RANDOM` plus
    /// `suffix` exclusively in the target's directory (a rename within one directory is
    /// atomic on POSIX file systems), after removing the stale temporary files of dead
    /// processes there; for a device, a FIFO or a path in `/proc`, opens nothing yet
    /// ([`WriteMode::Direct`]: a FIFO's open would wait for its reader).
    ///
    /// # Errors
    /// When `final_path` has no file name or is a directory, or the temporary file
    /// cannot be created (the directory is missing or not writable).
    pub fn new(final_path: &Path, suffix: &str) -> io::Result<TempFile> {
        let no_name = |p: &Path| {
            io::Error::new(
                io::ErrorKind::InvalidInput,
                format!("`{}` does not name a file", p.display()),
            )
        };
        if final_path.file_name().is_none() {
            return Err(no_name(final_path));
        }
        let target = match resolve(final_path)? {
            Resolved::Direct { append } => {
                return Ok(TempFile {
                    final_path: final_path.to_path_buf(),
                    target: final_path.to_path_buf(),
                    temp_path: final_path.to_path_buf(),
                    temp: None,
                    mode: WriteMode::Direct,
                    append,
                });
            }
            Resolved::Rename(target) => target,
        };
        let name = target.file_name().ok_or_else(|| no_name(&target))?;
        let dir = parent_dir(&target);
        remove_stale(dir, name, suffix);
        // Absolute, so that the signal thread removes the right file whatever happens
        // to the working directory.
        let dir = std::path::absolute(dir).unwrap_or_else(|_| dir.to_path_buf());
        let mut prefix = OsString::from(".");
        prefix.push(name);
        prefix.push(format!(".tmp-{}-", std::process::id()));
        let mut builder = tempfile::Builder::new();
        builder
            .prefix(&prefix)
            .suffix(suffix)
            .rand_bytes(RANDOM_CHARS);
        #[cfg(unix)]
        {
            // As `File::create`: 0666 less the umask (tempfile's default is 0600).
            use std::os::unix::fs::PermissionsExt;
            builder.permissions(fs::Permissions::from_mode(0o666));
        }
        // Created and registered under the lock: a signal cannot come in between.
        let mut files = registry();
        let temp = builder.tempfile_in(&dir)?;
        let temp_path = temp.path().to_path_buf();
        files.push(temp_path.clone());
        drop(files);
        Ok(TempFile {
            final_path: final_path.to_path_buf(),
            target,
            temp_path,
            temp: Some(temp),
            mode: WriteMode::Rename,
            append: false,
        })
    }

    /// Writing to standard output: [`create`](TempFile::create) returns a handle on it,
    /// [`commit`](TempFile::commit) does nothing. Paths are `-`.
    pub fn stdout() -> TempFile {
        TempFile {
            final_path: PathBuf::from("-"),
            target: PathBuf::from("-"),
            temp_path: PathBuf::from("-"),
            temp: None,
            mode: WriteMode::Stdout,
            append: false,
        }
    }

    /// Where the data go until the commit: the temporary file, or (written directly) the
    /// requested path itself; `-` for stdout, which only [`create`](TempFile::create)
    /// opens.
    pub fn temp_path(&self) -> &Path {
        &self.temp_path
    }

    /// Where they go on commit (as requested; a symlink there is written through).
    pub fn final_path(&self) -> &Path {
        &self.final_path
    }

    /// How the data are delivered.
    pub fn mode(&self) -> WriteMode {
        self.mode
    }

    /// Opens the temporary file for writing (truncating it): the handle created with it,
    /// not a new open of its name. Written directly: the requested path, opened for
    /// writing without creating or truncating it (appending to a regular file reached
    /// through `/proc`). Stdout: a handle on stdout.
    pub fn create(&self) -> io::Result<File> {
        match (self.mode, &self.temp) {
            (WriteMode::Rename, Some(temp)) => {
                let mut file = temp.as_file().try_clone()?;
                file.set_len(0)?;
                file.seek(SeekFrom::Start(0))?;
                Ok(file)
            }
            (WriteMode::Rename, None) => Err(io::Error::new(
                io::ErrorKind::NotFound,
                "the temporary file is gone",
            )),
            (WriteMode::Direct, _) => OpenOptions::new()
                .write(true)
                .append(self.append)
                .open(&self.final_path),
            (WriteMode::Stdout, _) => stdout_file(),
        }
    }

    /// Makes what was written to `file` durable before the rename (`fsync`); nothing for
    /// a file written directly or stdout (a device, a FIFO or a terminal cannot be
    /// synced, and nothing is renamed).
    pub fn sync(&self, file: &File) -> io::Result<()> {
        match self.mode {
            WriteMode::Rename => file.sync_all(),
            WriteMode::Direct | WriteMode::Stdout => Ok(()),
        }
    }

    /// Syncs the temporary file (through the handle created with it), renames it onto the
    /// final path (replacing what was there; onto a symlink's target) and syncs the
    /// directory. Nothing to do when written directly.
    pub fn commit(mut self) -> io::Result<()> {
        let Some(temp) = self.temp.take() else {
            return Ok(());
        };
        // Also for data written by path (the PNG encoder, `fs::write`).
        if let Err(e) = temp.as_file().sync_all() {
            let mut files = registry();
            drop(temp);
            deregister(&mut files, &self.temp_path);
            return Err(e);
        }
        let mut files = registry();
        let renamed = temp.persist(&self.target);
        deregister(&mut files, &self.temp_path);
        if let Err(e) = renamed {
            // Removes the temporary file (still under the lock).
            drop(e.file);
            return Err(e.error);
        }
        drop(files);
        sync_dir(parent_dir(&self.target))
    }
}

impl Drop for TempFile {
    fn drop(&mut self) {
        if let Some(temp) = self.temp.take() {
            let mut files = registry();
            // Nothing better to do if this fails: the name is hidden and marked tmp, and
            // the next run into this directory removes it.
            let _ = temp.close();
            deregister(&mut files, &self.temp_path);
        }
    }
}

/// Installs the cleanup of temporary files on SIGINT, SIGTERM and SIGHUP (Unix; a no-op
/// elsewhere), once per process (later calls do nothing).
///
/// A thread waits for the signals (signal-hook's [`Signals`](signal_hook::iterator::Signals)
/// iterator: the asynchronous handler only writes to a pipe, everything else happens on
/// the thread); on the first, it removes every temporary file that exists (see
/// [`pending_temp_files`]), prints `interrupted by SIGINT: removed N temporary file(s)`
/// on stderr and exits the process with 128 + the signal number: 130 (SIGINT), 143
/// (SIGTERM), 129 (SIGHUP). A signal that was ignored when this is called (`nohup`
/// ignores SIGHUP) stays ignored.
///
/// # Errors
/// When the signal handlers or the thread cannot be set up.
pub fn install_cleanup_on_signals() -> io::Result<()> {
    #[cfg(unix)]
    {
        on_signals::install()
    }
    #[cfg(not(unix))]
    {
        Ok(())
    }
}

// signal-hook rather than ctrlc: ctrlc's handler is not told which signal came, and the
// exit status (130, 143, 129) depends on it; signal-hook's iterator delivers the number
// to an ordinary thread, where locking a mutex and removing files are safe.
#[cfg(unix)]
mod on_signals {
    use std::io::{self, Write};
    use std::sync::Mutex;

    use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
    use signal_hook::iterator::Signals;

    static INSTALLED: Mutex<bool> = Mutex::new(false);

    pub(super) fn install() -> io::Result<()> {
        let mut installed = INSTALLED.lock().unwrap_or_else(|e| e.into_inner());
        if *installed {
            return Ok(());
        }
        let wanted: Vec<i32> = [SIGINT, SIGTERM, SIGHUP]
            .into_iter()
            .filter(|&s| !ignored(s))
            .collect();
        if !wanted.is_empty() {
            let mut signals = Signals::new(&wanted)?;
            std::thread::Builder::new()
                .name("gyro-output-signals".into())
                .spawn(move || {
                    if let Some(signal) = signals.forever().next() {
                        clean_up_and_exit(signal);
                    }
                })?;
        }
        *installed = true;
        Ok(())
    }

    /// Whether `signal`'s disposition is "ignore" (inherited, as `nohup` sets SIGHUP).
    fn ignored(signal: i32) -> bool {
        // SAFETY: sigaction with a null new action only reads the current disposition
        // into `old`, a zeroed plain C struct of the right type.
        unsafe {
            let mut old: libc::sigaction = std::mem::zeroed();
            libc::sigaction(signal, std::ptr::null(), &mut old) == 0
                && old.sa_sigaction == libc::SIG_IGN
        }
    }

    fn clean_up_and_exit(signal: i32) -> ! {
        // Held until the process exits: no temporary file is created or renamed after
        // this point (TempFile::new, commit and drop take the same lock).
        let files = super::registry();
        let removed = files
            .iter()
            .filter(|p| std::fs::remove_file(p).is_ok())
            .count();
        let name = match signal {
            SIGINT => "SIGINT",
            SIGTERM => "SIGTERM",
            SIGHUP => "SIGHUP",
            _ => "a signal",
        };
        let plural = if removed == 1 { "" } else { "s" };
        let _ = writeln!(
            io::stderr(),
            "interrupted by {name}: removed {removed} temporary file{plural}"
        );
        std::process::exit(128 + signal);
    }
}

/// The path of a CSV's provenance: `NAME.csv.json` beside `NAME.csv`.
pub fn sidecar_path(csv: &Path) -> PathBuf {
    let mut name = csv.file_name().unwrap_or_default().to_os_string();
    name.push(".json");
    csv.with_file_name(name)
}

/// Writes `json` (the run's summary with its provenance) beside the CSV at `csv`, with
/// the same discipline as the CSV itself: the CSV's header contract (its first line is
/// the header) stays as it is, and readers that do not skip comments read it unchanged.
pub fn write_sidecar(csv: &Path, json: &str) -> io::Result<PathBuf> {
    let path = sidecar_path(csv);
    let temp = TempFile::new(&path, "")?;
    let mut f = temp.create()?;
    f.write_all(json.as_bytes())?;
    f.write_all(b"\n")?;
    temp.sync(&f)?;
    drop(f);
    temp.commit()?;
    Ok(path)
}

/// Writes `x` as the shortest decimal that reads back as `x` (through serde_json):
/// `0.0`, `4000.0`, `0.01`, `1e-7`, `2.5e+16`; `NaN`, `inf`, `-inf` (which a run never
/// produces: the integrator stops at a non-finite state) as Rust spells them.
pub fn write_f64<W: Write + ?Sized>(w: &mut W, x: f64) -> io::Result<()> {
    if x.is_finite() {
        serde_json::to_writer(&mut *w, &x).map_err(io::Error::from)
    } else {
        write!(w, "{x}")
    }
}

/// `x` formatted as [`write_f64`] writes it.
pub fn format_f64(x: f64) -> String {
    let mut v = Vec::with_capacity(24);
    // Writing to a Vec cannot fail.
    let _ = write_f64(&mut v, x);
    String::from_utf8(v).unwrap_or_default()
}

/// The streamed CSV of a run, into a [`TempFile`].
#[derive(Debug)]
pub struct CsvWriter {
    temp: TempFile,
    w: BufWriter<File>,
    rows: u64,
    /// Columns after the contract's eight (the other coordinates and PTOs of a
    /// multi-body run).
    extra: usize,
}

impl CsvWriter {
    /// Opens the temporary file of `final_path` and writes the header.
    ///
    /// # Errors
    /// As [`TempFile::new`], or when the header cannot be written.
    pub fn create(final_path: &Path) -> io::Result<CsvWriter> {
        CsvWriter::with_temp(TempFile::new(final_path, "")?, &[])
    }

    /// As [`create`](Self::create), with `extra` columns after the contract's eight.
    ///
    /// # Errors
    /// As [`create`](Self::create).
    pub fn create_with(final_path: &Path, extra: &[String]) -> io::Result<CsvWriter> {
        CsvWriter::with_temp(TempFile::new(final_path, "")?, extra)
    }

    /// As [`stdout`](Self::stdout), with `extra` columns after the contract's eight.
    ///
    /// # Errors
    /// When stdout cannot be written.
    pub fn stdout_with(extra: &[String]) -> io::Result<CsvWriter> {
        CsvWriter::with_temp(TempFile::stdout(), extra)
    }

    /// The CSV on standard output: the header now, the rows as they come.
    ///
    /// # Errors
    /// When stdout cannot be written.
    pub fn stdout() -> io::Result<CsvWriter> {
        CsvWriter::with_temp(TempFile::stdout(), &[])
    }

    fn with_temp(temp: TempFile, extra: &[String]) -> io::Result<CsvWriter> {
        let mut w = BufWriter::with_capacity(1 << 16, temp.create()?);
        w.write_all(CSV_HEADER.as_bytes())?;
        for name in extra {
            w.write_all(b",")?;
            w.write_all(name.as_bytes())?;
        }
        w.write_all(b"\n")?;
        Ok(CsvWriter {
            temp,
            w,
            rows: 0,
            extra: extra.len(),
        })
    }

    /// Appends one row.
    pub fn write(&mut self, s: &Sample) -> io::Result<()> {
        self.write_with(s, &[])
    }

    /// Appends one row with its extra columns (as many as the header has; missing ones
    /// are written empty, so that the file stays rectangular).
    pub fn write_with(&mut self, s: &Sample, extra: &[f64]) -> io::Result<()> {
        let w = &mut self.w;
        let vals = [
            s.t, s.eps, s.eps_dot, s.power_w, s.angle[0], s.angle[1], s.angle[2], s.c_pto,
        ];
        for (i, v) in vals.into_iter().enumerate() {
            if i > 0 {
                w.write_all(b",")?;
            }
            write_f64(w, v)?;
        }
        for k in 0..self.extra {
            w.write_all(b",")?;
            if let Some(&v) = extra.get(k) {
                write_f64(w, v)?;
            }
        }
        w.write_all(b"\n")?;
        self.rows += 1;
        Ok(())
    }

    /// Rows written so far (header not counted).
    pub fn rows(&self) -> u64 {
        self.rows
    }

    /// Where the file goes.
    pub fn final_path(&self) -> &Path {
        self.temp.final_path()
    }

    /// Where the rows go (a temporary file, a special file, stdout).
    pub fn mode(&self) -> WriteMode {
        self.temp.mode()
    }

    /// Flushes and syncs the file, still under its temporary name; returns it for a later
    /// [`TempFile::commit`], with the row count.
    pub fn close(self) -> io::Result<(TempFile, u64)> {
        let CsvWriter { temp, w, rows, .. } = self;
        let file = w.into_inner().map_err(|e| e.into_error())?;
        temp.sync(&file)?;
        drop(file);
        Ok((temp, rows))
    }

    /// Flushes, syncs and renames the file onto its final path; returns the row count.
    pub fn finish(self) -> io::Result<u64> {
        let (temp, rows) = self.close()?;
        temp.commit()?;
        Ok(rows)
    }
}

/// The final state of a run.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct FinalState {
    /// Time reached, s.
    pub t: f64,
    /// ε there, rad (unwrapped).
    pub eps: f64,
    /// ε̇ there, rad/s.
    pub eps_dot: f64,
}

/// The excitation of a run, for the summary.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ExcitationSummary {
    /// `harmonic` or `chirp`.
    pub kind: &'static str,
    /// Amplitudes `[roll, pitch, yaw]`, degrees.
    pub amplitude_deg: [f64; 3],
    /// The period, s (harmonic only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub period_s: Option<f64>,
    /// `up` or `down` (chirp only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub direction: Option<String>,
    /// `[A, B]`, s (chirp only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub period_range_s: Option<[f64; 2]>,
    /// `frequency` or `period` (chirp only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sweep: Option<String>,
    /// The sea, for a hull with BEM data (`kind` is then `regular` or `jonswap` and the
    /// amplitudes are 0: the platform's rotations are the hull's own).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub waves: Option<WavesSummary>,
}

/// The sea of a hull run (docs/cli.md §3.6).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct WavesSummary {
    /// `regular` or `jonswap`.
    pub kind: &'static str,
    /// Wave height H (regular) or significant height H_s (JONSWAP), m.
    pub height_m: f64,
    /// Period T or peak period T_p, s.
    pub period_s: f64,
    /// Heading β (mean heading for JONSWAP), degrees.
    pub heading_deg: f64,
    /// γ (JONSWAP).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gamma: Option<f64>,
    /// The cos-2s exponent s (JONSWAP; absent: long-crested).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub spreading: Option<f64>,
    /// The seed (JONSWAP).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
    /// The number of components (JONSWAP).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub components: Option<usize>,
}

/// The JSON summary `gyro-sim simulate --json` prints (one object on stdout).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    /// `full`, `linear`, `mathieu` or `handwritten`.
    pub model: &'static str,
    /// `specialised`, `parametric` or `handwritten`.
    pub flavour: &'static str,
    /// The spec's origin (its path, or the embedded default's name).
    pub spec: String,
    /// `dop853` or `rk4`.
    pub integrator: &'static str,
    /// The excitation.
    pub excitation: ExcitationSummary,
    /// c_PTO at the start and at the end, N m s/rad (equal unless ramped).
    pub c_pto: [f64; 2],
    /// The run's length, s.
    pub duration_s: f64,
    /// The CSV/plot sampling interval, s.
    pub dt_out_s: f64,
    /// Mean absorbed power over the run, `∫ c_PTO ε̇² dt / duration`, W.
    pub mean_power_w: f64,
    /// Largest absorbed power `c_PTO ε̇²`, W.
    pub max_power_w: f64,
    /// Energy absorbed, J.
    pub energy_j: f64,
    /// Where the run ended.
    #[serde(rename = "final")]
    pub final_state: FinalState,
    /// Accepted steps.
    pub steps_accepted: u64,
    /// Rejected steps.
    pub steps_rejected: u64,
    /// Right-hand-side evaluations (dense output included).
    pub rhs_evaluations: u64,
    /// Wall-clock time of the integration and the writing, s.
    pub wall_time_s: f64,
    /// CSV rows written (0 without `--out`).
    pub rows_written: u64,
    /// The CSV written, if any.
    pub out: Option<String>,
    /// The PNG written, if any.
    pub plot: Option<String>,
    /// Where the result came from.
    pub provenance: crate::provenance::Provenance,
    /// For a spec of several coordinates: each coordinate's end state and PTO (the
    /// fields above then describe the chosen coordinate, and the powers are the total).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub coordinates: Option<Vec<CoordinateSummary>>,
    /// For a spec with free platform rotations: the largest reaction moment the joints
    /// put on the platform over the output grid, [roll, pitch, yaw] axes, N m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_reaction_nm: Option<[f64; 3]>,
    /// For a one-coordinate run: the PTO's metrics (docs/pto.md §2).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pto_metrics: Option<crate::pto::PtoMetrics>,
    /// For a hull with BEM data: where the waves' work went (docs/hydro.md §6).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub energy: Option<EnergySummary>,
    /// For a hull with BEM data: the single-mode bound of each free rotation and the
    /// share of it the PTOs took (docs/pto.md §2).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mode_bounds: Option<Vec<ModeBound>>,
}

/// Budal and Falnes' single-mode bound `Σ |X a|²/(8B)` of one free rotation of a hull
/// over the run's wave components, and the share of it the run's PTOs absorbed.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ModeBound {
    /// `roll`, `pitch` or `yaw`.
    pub rotation: &'static str,
    /// The bound, W (null where the data's damping is not positive).
    pub bound_w: Option<f64>,
    /// The PTOs' total mean power over the bound (null with no bound or a zero one: a
    /// rotation the waves do not excite).
    pub fraction: Option<f64>,
}

/// The energy balance of a hull run ([`crate::hull::energy`]): the excitation's work =
/// radiated + hull damping + Σ PTO + Σ friction + Δh + residual, J.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct EnergySummary {
    /// The span integrated, s.
    pub duration_s: f64,
    /// The wave excitation's work on the hull's free rotations.
    pub excitation_j: f64,
    /// Its mean over the run (the wave power the hull takes in), W.
    pub excitation_mean_w: f64,
    /// Radiated by the hull's motion.
    pub radiated_j: f64,
    /// The hull's viscous damping beyond radiation.
    pub hull_damping_j: f64,
    /// The PTOs' total.
    pub pto_j: f64,
    /// The joints' friction, total.
    pub friction_j: f64,
    /// Per joint with a PTO (per unit), in coordinate order.
    pub joints: Vec<JointEnergy>,
    /// The spin motors' work (ΔE − Δh): what holding the spins constant took.
    pub spin_motor_j: f64,
    /// Its mean over the run, W.
    pub spin_motor_mean_w: f64,
    /// ΔE = Δ(T + V).
    pub mechanical_change_j: f64,
    /// Δh, the Jacobi integral's change.
    pub jacobi_change_j: f64,
    /// What the balance leaves: the integration's and the quadrature's error.
    pub residual_j: f64,
    /// `residual_j / |excitation_j|`.
    pub relative_residual: f64,
}

/// One joint's part of the balance.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct JointEnergy {
    /// The joint's name.
    pub name: String,
    /// Absorbed by its PTO, J.
    pub pto_j: f64,
    /// The PTO's mean power, W.
    pub pto_mean_w: f64,
    /// Lost to its friction, J.
    pub friction_j: f64,
}

impl EnergySummary {
    /// The summary of `a`, the joints named by `names` (coordinate order).
    pub fn new(a: &crate::hull::energy::EnergyAccount, names: &[String]) -> EnergySummary {
        let per_s = |e: f64| {
            if a.duration_s > 0.0 {
                e / a.duration_s
            } else {
                0.0
            }
        };
        EnergySummary {
            duration_s: a.duration_s,
            excitation_j: a.excitation_j,
            excitation_mean_w: per_s(a.excitation_j),
            radiated_j: a.radiated_j,
            hull_damping_j: a.hull_damping_j,
            pto_j: a.pto_j.iter().sum(),
            friction_j: a.friction_j.iter().sum(),
            joints: names
                .iter()
                .zip(a.pto_j.iter().zip(&a.friction_j))
                .map(|(name, (&pto_j, &friction_j))| JointEnergy {
                    name: name.clone(),
                    pto_j,
                    pto_mean_w: per_s(pto_j),
                    friction_j,
                })
                .collect(),
            spin_motor_j: a.spin_motor_j,
            spin_motor_mean_w: per_s(a.spin_motor_j),
            mechanical_change_j: a.mechanical_change_j,
            jacobi_change_j: a.jacobi_change_j,
            residual_j: a.residual_j,
            relative_residual: a.relative_residual(),
        }
    }
}

/// One coordinate of a multi-body run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CoordinateSummary {
    /// Its name (`roll`, `pitch`, `yaw`, or the joint's).
    pub name: String,
    /// Its angle at the end, rad.
    pub q: f64,
    /// Its rate at the end, rad/s.
    pub q_dot: f64,
    /// Its PTO, if it is a joint with one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pto: Option<PtoSummary>,
}

/// One PTO of a multi-body run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PtoSummary {
    /// c_PTO at the start and at the end, N m s/rad.
    pub c_pto: [f64; 2],
    /// Mean absorbed power over the run, W.
    pub mean_power_w: f64,
    /// Largest absorbed power, W.
    pub max_power_w: f64,
    /// Energy absorbed, J.
    pub energy_j: f64,
    /// The PTO's metrics (docs/pto.md §2).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub metrics: Option<crate::pto::PtoMetrics>,
}

impl Summary {
    /// The summary as one line of JSON.
    pub fn to_json(&self) -> String {
        // A struct of numbers and strings always serializes; NaN/inf become null.
        serde_json::to_string(self).unwrap_or_else(|e| format!("{{\"error\":\"{e}\"}}"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floats_are_shortest_and_round_trip() {
        let cases = [
            (0.0, "0.0"),
            (-0.0, "-0.0"),
            (1.0, "1.0"),
            (0.01, "0.01"),
            (0.1 + 0.2, "0.30000000000000004"),
            (-3.25, "-3.25"),
            (1e-5, "0.00001"),
            (1.25e-4, "0.000125"),
            (9.5e-6, "9.5e-6"),
            (1.5e-300, "1.5e-300"),
            (123456789.0, "123456789.0"),
            (1e16, "1e+16"),
            (f64::NAN, "NaN"),
            (f64::INFINITY, "inf"),
        ];
        for (x, s) in cases {
            assert_eq!(format_f64(x), s, "{x:?}");
        }
        for x in [
            std::f64::consts::PI,
            1.0 / 3.0,
            -2.0e-7 / 3.0,
            6.02e23,
            0.1 + 0.2,
        ] {
            let back: f64 = format_f64(x).parse().unwrap();
            assert_eq!(back.to_bits(), x.to_bits());
        }
    }

    #[test]
    fn temp_file_is_removed_unless_committed() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("out.csv");
        {
            let mut w = CsvWriter::create(&target).unwrap();
            w.write(&Sample {
                t: 0.0,
                eps: 0.0,
                eps_dot: 0.5,
                power_w: 1000.0,
                angle: [0.0, 0.1, 0.0],
                c_pto: 4000.0,
            })
            .unwrap();
            let temp = w.temp.temp_path().to_path_buf();
            assert!(temp.exists());
            assert!(
                temp.file_name()
                    .unwrap()
                    .to_string_lossy()
                    .starts_with(".out.csv.tmp-")
            );
            // dropped here without finish
        }
        assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 0);
        assert!(!target.exists());

        let mut w = CsvWriter::create(&target).unwrap();
        w.write(&sample()).unwrap();
        assert_eq!(w.finish().unwrap(), 1);
        assert_eq!(
            fs::read_to_string(&target).unwrap(),
            "t,eps,eps_dot,power_w,roll,pitch,yaw,c_pto\n0.5,-1.0,0.25,250.0,0.0,0.125,0.0,4000.0\n"
        );
        assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    fn sample() -> Sample {
        Sample {
            t: 0.5,
            eps: -1.0,
            eps_dot: 0.25,
            power_w: 250.0,
            angle: [0.0, 0.125, 0.0],
            c_pto: 4000.0,
        }
    }

    const ONE_ROW: &str =
        "t,eps,eps_dot,power_w,roll,pitch,yaw,c_pto\n0.5,-1.0,0.25,250.0,0.0,0.125,0.0,4000.0\n";

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[cfg(unix)]
    #[test]
    fn temp_file_does_not_follow_a_planted_symlink() {
        use std::os::unix::fs::symlink;
        let dir = tempfile::tempdir().unwrap();
        let victim = dir.path().join("victim");
        fs::write(&victim, "precious").unwrap();
        let out = dir.path().join("out.csv");
        let png = dir.path().join("out.png");
        let pid = std::process::id();
        // The names an attacker can predict (this process's PID), and guesses at the
        // random part.
        let planted = [
            format!(".out.csv.tmp-{pid}"),
            format!(".out.csv.tmp-{pid}-000000"),
            format!(".out.png.tmp-{pid}.png"),
        ];
        for n in &planted {
            symlink(&victim, dir.path().join(n)).unwrap();
        }
        let mut w = CsvWriter::create(&out).unwrap();
        w.write(&sample()).unwrap();
        assert_eq!(w.finish().unwrap(), 1);
        let t = TempFile::new(&png, ".png").unwrap();
        fs::write(t.temp_path(), "png").unwrap();
        t.commit().unwrap();
        assert_eq!(fs::read_to_string(&victim).unwrap(), "precious");
        assert_eq!(fs::read_to_string(&out).unwrap(), ONE_ROW);
        assert!(fs::symlink_metadata(&out).unwrap().is_file());
        assert_eq!(fs::read_to_string(&png).unwrap(), "png");
        for n in &planted {
            assert_eq!(fs::read_link(dir.path().join(n)).unwrap(), victim);
        }
        let mut expected: Vec<String> = planted.to_vec();
        expected.extend(["out.csv", "out.png", "victim"].map(String::from));
        expected.sort();
        assert_eq!(names(dir.path()), expected);
    }

    #[test]
    fn temp_names_carry_the_pid_a_random_part_and_the_suffix() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("fig.png");
        let a = TempFile::new(&out, ".png").unwrap();
        let b = TempFile::new(&out, ".png").unwrap();
        let prefix = format!(".fig.png.tmp-{}-", std::process::id());
        for t in [&a, &b] {
            let n = t.temp_path().file_name().unwrap().to_str().unwrap();
            let random = n
                .strip_prefix(&prefix)
                .unwrap()
                .strip_suffix(".png")
                .unwrap();
            assert_eq!(random.len(), RANDOM_CHARS, "{n}");
            assert!(random.bytes().all(|c| c.is_ascii_alphanumeric()), "{n}");
            assert_eq!(
                temp_name_pid(&n[".fig.png.tmp-".len()..], ".png"),
                Some(std::process::id())
            );
            assert_eq!(t.mode(), WriteMode::Rename);
            assert!(pending_temp_files().contains(&t.temp_path().to_path_buf()));
        }
        assert_ne!(a.temp_path(), b.temp_path());
        let (pa, pb) = (a.temp_path().to_path_buf(), b.temp_path().to_path_buf());
        drop(a);
        a_commit_deregisters(b);
        let pending = pending_temp_files();
        assert!(!pending.contains(&pa) && !pending.contains(&pb));
        assert_eq!(names(dir.path()), ["fig.png"]);
        // Earlier versions' names and foreign names.
        assert_eq!(temp_name_pid("123", ""), Some(123));
        assert_eq!(temp_name_pid("123.png", ".png"), Some(123));
        assert_eq!(temp_name_pid("123-aB9xYz", ""), Some(123));
        for bad in ["", "0", "abc", "123-", "123-a.b", "123x", "-123"] {
            assert_eq!(temp_name_pid(bad, ""), None, "{bad}");
        }
    }

    fn a_commit_deregisters(t: TempFile) {
        fs::write(t.temp_path(), "x").unwrap();
        t.commit().unwrap();
    }

    #[cfg(unix)]
    #[test]
    fn new_files_get_the_usual_permissions() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("out.csv");
        let mut w = CsvWriter::create(&out).unwrap();
        w.write(&sample()).unwrap();
        w.finish().unwrap();
        let reference = dir.path().join("reference");
        File::create(&reference).unwrap();
        let mode = |p: &Path| fs::metadata(p).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode(&out), mode(&reference));
    }

    #[cfg(unix)]
    #[test]
    fn special_files_are_written_directly() {
        use std::os::unix::fs::FileTypeExt;
        for dev in ["/dev/null", "/dev/stdout", "/proc/self/fd/2"] {
            let t = TempFile::new(Path::new(dev), "").unwrap();
            assert_eq!(t.mode(), WriteMode::Direct, "{dev}");
            assert_eq!(t.temp_path(), Path::new(dev));
        }
        let mut w = CsvWriter::create(Path::new("/dev/null")).unwrap();
        w.write(&sample()).unwrap();
        assert_eq!(w.mode(), WriteMode::Direct);
        assert_eq!(w.finish().unwrap(), 1);
        assert!(
            fs::symlink_metadata("/dev/null")
                .unwrap()
                .file_type()
                .is_char_device()
        );
        // ENOSPC comes back as the OS error.
        let mut w = CsvWriter::create(Path::new("/dev/full")).unwrap();
        w.write(&sample()).unwrap();
        let e = w.finish().unwrap_err();
        assert_eq!(e.raw_os_error(), Some(28), "{e}");
        assert!(TempFile::new(Path::new("/"), "").is_err());
        let dir = tempfile::tempdir().unwrap();
        let e = TempFile::new(dir.path(), "").unwrap_err();
        assert_eq!(e.kind(), io::ErrorKind::IsADirectory, "{e}");
    }

    #[cfg(unix)]
    #[test]
    fn a_symlink_is_written_through_and_stays() {
        use std::os::unix::fs::symlink;
        let dir = tempfile::tempdir().unwrap();
        fs::create_dir(dir.path().join("d")).unwrap();
        fs::write(dir.path().join("d/target.csv"), "old").unwrap();
        let link = dir.path().join("link.csv");
        symlink("d/target.csv", &link).unwrap();
        // A chain of two.
        let link2 = dir.path().join("link2.csv");
        symlink(&link, &link2).unwrap();
        let mut w = CsvWriter::create(&link2).unwrap();
        w.write(&sample()).unwrap();
        assert_eq!(
            w.temp.temp_path().parent().unwrap().file_name().unwrap(),
            "d"
        );
        assert_eq!(w.final_path(), link2);
        w.finish().unwrap();
        assert_eq!(
            fs::read_to_string(dir.path().join("d/target.csv")).unwrap(),
            ONE_ROW
        );
        assert_eq!(fs::read_link(&link).unwrap(), Path::new("d/target.csv"));
        assert_eq!(fs::read_link(&link2).unwrap(), link);
        assert_eq!(names(dir.path()), ["d", "link.csv", "link2.csv"]);
        assert_eq!(names(&dir.path().join("d")), ["target.csv"]);
        // A loop is an error, not a hang.
        let (a, b) = (dir.path().join("a"), dir.path().join("b"));
        symlink(&a, &b).unwrap();
        symlink(&b, &a).unwrap();
        assert!(TempFile::new(&a, "").is_err());
    }

    #[cfg(target_os = "linux")]
    #[test]
    fn stale_temp_files_of_dead_processes_are_removed() {
        let dir = tempfile::tempdir().unwrap();
        let mut c = std::process::Command::new("true").spawn().unwrap();
        let dead = c.id();
        c.wait().unwrap();
        let me = std::process::id();
        let stale = [
            format!(".out.csv.tmp-{dead}-q1W2e3"),
            format!(".out.csv.tmp-{dead}"),
        ];
        let kept = [
            format!(".out.csv.tmp-{me}-q1W2e3"),
            ".out.csv.tmp-1-q1W2e3".to_owned(), // init: alive
            format!(".other.csv.tmp-{dead}-q1W2e3"),
            format!(".out.csv.tmp-{dead}-q1W2e3.png"),
            format!(".out.csv.tmp-{dead}-not-ours"),
        ];
        for n in stale.iter().chain(&kept) {
            fs::write(dir.path().join(n), "x").unwrap();
        }
        let out = dir.path().join("out.csv");
        let t = TempFile::new(&out, "").unwrap();
        let own = t
            .temp_path()
            .file_name()
            .unwrap()
            .to_string_lossy()
            .into_owned();
        let mut expected: Vec<String> = kept.to_vec();
        expected.push(own);
        expected.sort();
        if Path::new(&format!("/proc/{dead}")).exists() {
            return; // the PID was reused at once: nothing to check
        }
        assert_eq!(names(dir.path()), expected);
    }

    #[test]
    fn stdout_is_written_directly() {
        let t = TempFile::stdout();
        assert_eq!(t.mode(), WriteMode::Stdout);
        assert_eq!(
            (t.temp_path(), t.final_path()),
            (Path::new("-"), Path::new("-"))
        );
        t.commit().unwrap();
    }

    #[test]
    fn missing_directory_is_an_error() {
        let dir = tempfile::tempdir().unwrap();
        let e = CsvWriter::create(&dir.path().join("no/such/dir/out.csv")).unwrap_err();
        assert_eq!(e.kind(), io::ErrorKind::NotFound);
    }
}
