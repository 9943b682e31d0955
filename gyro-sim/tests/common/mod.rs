//! What the end-to-end tests of the `gyro-sim` binary share.

#![allow(dead_code)] // each test file uses its own subset

use std::fs;
use std::path::{Path, PathBuf};

use assert_cmd::Command;

/// The binary under test.
pub fn gyro() -> Command {
    Command::new(env!("CARGO_BIN_EXE_gyro-sim"))
}

/// A finished run: exit status and the two streams.
pub struct Out {
    pub code: i32,
    pub stdout: String,
    pub stderr: String,
}

/// Runs the binary with `args`, with `RAYON_NUM_THREADS` set when `threads` is given.
pub fn run_env(args: &[&str], threads: Option<&str>) -> Out {
    let mut cmd = gyro();
    cmd.args(args);
    if let Some(n) = threads {
        cmd.env("RAYON_NUM_THREADS", n);
    }
    let o = cmd.output().expect("the binary runs");
    Out {
        code: o.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&o.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&o.stderr).into_owned(),
    }
}

/// Runs the binary with `args`.
pub fn run(args: &[&str]) -> Out {
    run_env(args, None)
}

/// A path as a command-line argument.
pub fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// The sorted file names in `dir` (to show that nothing was written).
pub fn entries(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// A file of the workspace by its path relative to the root.
pub fn workspace_file(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join(rel)
}

/// Asserts a usage error: exit 2, a message `error: …` naming `flag` and `value`, no
/// panic, nothing on stdout.
pub fn assert_usage_error(o: &Out, args: &[&str], flag: &str, value: &str) {
    assert_eq!(o.code, 2, "{args:?}: exit {}, stderr {}", o.code, o.stderr);
    assert!(o.stderr.starts_with("error: "), "{args:?}: {}", o.stderr);
    assert!(
        o.stderr.contains(flag),
        "{args:?}: no {flag} in {}",
        o.stderr
    );
    assert!(
        o.stderr.contains(value),
        "{args:?}: no {value} in {}",
        o.stderr
    );
    assert!(!o.stderr.contains("panicked"), "{}", o.stderr);
    assert!(o.stdout.is_empty(), "{args:?}: stdout {}", o.stdout);
}
