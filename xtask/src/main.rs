//! `cargo xtask gen [--spec PATH] [--check]`: derive the equations of motion of a spec and
//! write them to `gyro-engine/src/generated/`, or check that the checked-in files are fresh.
//!
//! `cargo xtask figures [--quick] [--out-dir DIR]`: every figure of the paper into DIR
//! (default `figures/`), by running `gyro-sim figures` in a release build, then checking
//! that every expected file is there and every PNG is a valid image; `cargo xtask
//! check-figures DIR` does the check alone. The expected files are those `gyro-sim
//! figures --list-files` names (xtask does not link the drawing crate).

use codegen::emit::tree::generate_tree;
use codegen::emit::{GeneratedFile, SpecSource, generate, registry};
use model_spec::{DEFAULT_SPEC_PATH, Spec};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

const GENERATED_DIR: &str = "gyro-engine/src/generated";
const USAGE: &str = "usage: cargo xtask gen [--spec PATH] [--check]\n       cargo xtask figures [--quick] [--out-dir DIR]\n       cargo xtask check-figures DIR";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("gen") => match gen_command(&args[1..]) {
            Ok(code) => code,
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::from(2)
            }
        },
        Some("figures") => figures_command(&args[1..]),
        Some("check-figures") => match &args[1..] {
            [dir] => match figure_files().and_then(|files| check_figures(Path::new(dir), &files)) {
                Ok(n) => {
                    println!("{n} figure files in {dir} are present and valid");
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("error: {e}");
                    ExitCode::from(1)
                }
            },
            _ => {
                eprintln!("{USAGE}");
                ExitCode::from(2)
            }
        },
        _ => {
            eprintln!("{USAGE}");
            ExitCode::from(2)
        }
    }
}

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask lives in the workspace")
        .to_owned()
}

/// Where the shipped specs live, relative to the workspace root: every one has its
/// generated module, and `gen --check` checks against this folder, never against what
/// the generated files say of themselves (a file must not vouch for its own freshness).
const SHIPPED_SPECS_DIR: &str = "model-spec/specs";

/// The shipped specs, relative to the workspace root, sorted.
fn shipped_specs(root: &Path) -> Result<Vec<String>, String> {
    let dir = root.join(SHIPPED_SPECS_DIR);
    let mut out: Vec<String> = std::fs::read_dir(&dir)
        .map_err(|e| format!("{}: {e}", dir.display()))?
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".toml"))
        .map(|n| format!("{SHIPPED_SPECS_DIR}/{n}"))
        .collect();
    out.sort();
    Ok(out)
}

/// The specs of the modules already generated that are not shipped (added with
/// `--spec`): their recorded spec paths, kept so that `gen` updates without removing.
fn added_specs(root: &Path, out_dir: &Path, shipped: &[String]) -> Vec<String> {
    let Ok(dirs) = std::fs::read_dir(out_dir) else {
        return Vec::new();
    };
    let mut out: Vec<String> = dirs
        .filter_map(|e| e.ok())
        .filter(|e| e.path().is_dir())
        .filter_map(|e| recorded_spec(&e.path().join("mod.rs")))
        .filter(|p| !shipped.contains(p) && root.join(p).exists())
        .collect();
    out.sort();
    out.dedup();
    out
}

/// The spec path named in a generated file's preamble.
fn recorded_spec(file: &Path) -> Option<String> {
    let text = std::fs::read_to_string(file).ok()?;
    let rest = text.lines().next()?.split_once(" from ")?.1;
    Some(rest.split_once(" (sha256")?.0.to_owned())
}

fn gen_command(args: &[String]) -> Result<ExitCode, String> {
    let mut spec_arg: Option<String> = None;
    let mut check = false;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--check" => check = true,
            "--spec" => {
                let v = it
                    .next()
                    .ok_or("--spec needs a path (expected --spec PATH)")?;
                spec_arg = Some(v.clone());
            }
            other => return Err(format!("unknown argument `{other}`; {USAGE}")),
        }
    }
    let root = workspace_root();
    let out_dir = root.join(GENERATED_DIR);
    let shipped = shipped_specs(&root)?;
    let mut specs: Vec<PathBuf> = shipped.iter().map(|p| root.join(p)).collect();
    specs.extend(
        added_specs(&root, &out_dir, &shipped)
            .iter()
            .map(|p| root.join(p)),
    );
    // A path the user typed is theirs, relative to where they are; the shipped specs are
    // the workspace's, found from any directory.
    if let Some(p) = &spec_arg {
        let full = if Path::new(p).is_absolute() {
            PathBuf::from(p)
        } else {
            std::env::current_dir().map_err(|e| e.to_string())?.join(p)
        };
        let module = module_of(&full);
        specs.retain(|s| module_of(s) != module);
        specs.push(full);
    }
    let start = Instant::now();
    let stale = regenerate_all(&root, &specs, &out_dir, check)?;
    println!(
        "{} structures derived, emitted and compared in {:.1} ms",
        specs.len(),
        start.elapsed().as_secs_f64() * 1e3
    );
    if check && !stale.is_empty() {
        eprintln!("stale generated files (they differ from what the specs produce):");
        for s in &stale {
            eprintln!("  {s}");
        }
        let cmd = match &spec_arg {
            None => "cargo xtask gen".to_owned(),
            Some(p) => format!("cargo xtask gen --spec {p}"),
        };
        eprintln!("run `{cmd}` and commit the result");
        return Ok(ExitCode::from(1));
    }
    for s in &stale {
        println!("wrote {s}");
    }
    if stale.is_empty() {
        println!("generated files are up to date");
    }
    Ok(ExitCode::SUCCESS)
}

/// The module a spec file's equations go to: its stem, as an identifier.
fn module_of(spec: &Path) -> String {
    let stem = spec
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    registry::module_name(&stem)
}

/// Derives every spec of `specs`, writes (or, with `check`, compares) each module and
/// the registry in `out_dir`; returns the files that changed (or would).
fn regenerate_all(
    root: &Path,
    specs: &[PathBuf],
    out_dir: &Path,
    check: bool,
) -> Result<Vec<String>, String> {
    let mut entries = Vec::new();
    let mut stale = Vec::new();
    for path in specs {
        let shown = display_path(root, path);
        let module = module_of(path);
        let (files, entry) = regenerate(path, &shown, &module)?;
        for f in &files {
            let p = out_dir.join(&f.name);
            if ensure_file_contents(&p, &f.contents, check)? {
                stale.push(display_path(root, &p));
            }
        }
        entries.push(entry);
    }
    let default = registry::module_name(
        Path::new(DEFAULT_SPEC_PATH)
            .file_stem()
            .map(|s| s.to_string_lossy())
            .as_deref()
            .unwrap_or("default"),
    );
    let registry = registry::registry_file(&entries, &default);
    let p = out_dir.join(&registry.name);
    if ensure_file_contents(&p, &registry.contents, check)? {
        stale.push(display_path(root, &p));
    }
    Ok(stale)
}

/// Derives the spec at `spec_path` (shown as `shown`) into the files of module `module`,
/// printing its op counts; returns them with the structure's registry entry.
fn regenerate(
    spec_path: &Path,
    shown: &str,
    module: &str,
) -> Result<(Vec<GeneratedFile>, registry::Entry), String> {
    let bytes =
        std::fs::read(spec_path).map_err(|e| format!("{shown}: cannot read the spec: {e}"))?;
    let text = String::from_utf8(bytes.clone()).map_err(|_| format!("{shown}: not UTF-8"))?;
    let spec = Spec::from_toml_str(&text, shown).map_err(|e| e.to_string())?;
    let source = SpecSource::new(shown, &bytes);
    let start = Instant::now();
    let coordinates = spec.coordinates().len();
    println!("{shown} → generated/{module}/ ({coordinates} coordinate(s))");
    let (files, tree) = if spec.is_single_gimbal() {
        let (files, models) = generate(&spec, &source).map_err(|e| format!("{shown}: {e}"))?;
        print_one_dof_counts(&models);
        let files = files
            .into_iter()
            .map(|f| GeneratedFile {
                name: format!("{module}/{}", f.name),
                contents: f.contents,
            })
            .collect();
        (files, None)
    } else {
        let (files, models) =
            generate_tree(&spec, &source, module).map_err(|e| format!("{shown}: {e}"))?;
        print_tree_counts(&models);
        let sys = &models.specialised.system;
        let loads = [
            sys.joint_coordinates().count(),
            sys.free_rotations().count(),
            sys.locked_joints().count(),
        ];
        (files, Some(loads))
    };
    println!("  in {:.1} ms", start.elapsed().as_secs_f64() * 1e3);
    let entry = registry::Entry {
        module: module.to_owned(),
        spec_path: shown.to_owned(),
        fingerprint: spec.structure_fingerprint(),
        coordinates,
        tree,
    };
    Ok((files, entry))
}

fn print_tree_counts(models: &codegen::models::tree::TreeModels) {
    let (s, p) = (&models.specialised, &models.parametric);
    println!("  q̈        specialised {}", s.ops_accelerations);
    println!(
        "  q̈        parametric  {} + {} once",
        p.ops_accelerations, p.ops_once
    );
    println!("  reaction specialised {}", s.ops_reaction);
    for d in [s, p] {
        let j = &d.jacobian;
        let once = once_text(j.ops_once);
        let flavour = d.system.flavour.name();
        println!(
            "  jacobian {flavour:<11} {} + {} solves{once}",
            j.ops, j.ops_solve
        );
    }
    for d in [s, p] {
        let flavour = d.system.flavour.name();
        for m in [&d.reduced.linear, &d.reduced.mathieu] {
            let once = once_text(m.ops_once);
            println!("  {:<8} {flavour:<11} {}{once}", m.kind.name(), m.ops);
        }
    }
}

fn once_text(ops: codegen::expr::OpCount) -> String {
    if ops.total() > 0 {
        format!(" + {ops} once")
    } else {
        String::new()
    }
}

fn print_one_dof_counts(models: &codegen::models::Models) {
    use codegen::emit::series::{PITCH_ONLY_ZEROS, lower_full};
    let general = lower_full(&models.specialised, &[]).cost();
    let pitch = lower_full(&models.specialised, &PITCH_ONLY_ZEROS).cost();
    println!("  taylor   specialised {general}; pitch only {pitch}");
    for d in [&models.specialised, &models.parametric] {
        for kind in codegen::ModelKind::ALL {
            let m = d.model(kind);
            let once = if m.ops_once.total() > 0 {
                format!(" + {} once", m.ops_once)
            } else {
                String::new()
            };
            println!(
                "  {:<8} {:<11} {}{once}",
                kind.name(),
                m.flavour.name(),
                m.ops
            );
        }
    }
}

/// Writes `contents` to `path` unless it already holds them; in check mode writes
/// nothing. Returns whether the file was (or would be) changed. Writes go to a temporary
/// file renamed into place, so an interrupted run leaves no half-written source.
fn ensure_file_contents(path: &Path, contents: &str, check: bool) -> Result<bool, String> {
    if std::fs::read_to_string(path).is_ok_and(|old| old == contents) {
        return Ok(false);
    }
    if check {
        return Ok(true);
    }
    let dir = path.parent().expect("a generated file has a directory");
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let tmp = path.with_extension("rs.tmp");
    std::fs::write(&tmp, contents).map_err(|e| format!("{}: {e}", tmp.display()))?;
    std::fs::rename(&tmp, path).map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(true)
}

/// A path relative to the workspace root when it is inside it, with `/` separators.
fn display_path(root: &Path, path: &Path) -> String {
    let p = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_owned());
    let r = std::fs::canonicalize(root).unwrap_or_else(|_| root.to_owned());
    match p.strip_prefix(&r) {
        Ok(rel) => rel
            .components()
            .map(|c| c.as_os_str().to_string_lossy())
            .collect::<Vec<_>>()
            .join("/"),
        Err(_) => p.display().to_string(),
    }
}

/// `cargo xtask figures [--quick] [--out-dir DIR]`.
fn figures_command(args: &[String]) -> ExitCode {
    let mut quick = false;
    let mut out_dir: Option<PathBuf> = None;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--quick" => quick = true,
            "--out-dir" => match it.next() {
                Some(d) => out_dir = Some(PathBuf::from(d)),
                None => {
                    eprintln!("error: --out-dir needs a directory (expected --out-dir DIR)");
                    return ExitCode::from(2);
                }
            },
            other => {
                eprintln!("error: unknown argument `{other}`; {USAGE}");
                return ExitCode::from(2);
            }
        }
    }
    let root = workspace_root();
    let out_dir = match out_dir {
        None => root.join("figures"),
        Some(d) if d.is_absolute() => d,
        Some(d) => match std::env::current_dir() {
            Ok(cwd) => cwd.join(d),
            Err(e) => {
                eprintln!("error: the current directory: {e}");
                return ExitCode::from(2);
            }
        },
    };
    let mut cmd = gyro_sim_figures();
    cmd.arg("--out-dir").arg(&out_dir);
    if quick {
        cmd.arg("--quick");
    }
    let start = Instant::now();
    let status = match cmd.status() {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: cannot run cargo: {e}");
            return ExitCode::from(1);
        }
    };
    if !status.success() {
        eprintln!("error: gyro-sim figures failed ({status})");
        return ExitCode::from(status.code().map_or(1, |c| c.clamp(1, 255) as u8));
    }
    match figure_files().and_then(|files| check_figures(&out_dir, &files)) {
        Ok(n) => {
            println!(
                "{n} figure files checked in {} ({:.1} s including the build)",
                display_path(&root, &out_dir),
                start.elapsed().as_secs_f64()
            );
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(1)
        }
    }
}

/// `cargo run --release --quiet -p gyro-sim -- figures`, from the workspace root.
fn gyro_sim_figures() -> std::process::Command {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let mut cmd = std::process::Command::new(cargo);
    cmd.current_dir(workspace_root()).args([
        "run",
        "--release",
        "--quiet",
        "-p",
        "gyro-sim",
        "--",
        "figures",
    ]);
    cmd
}

/// The files `gyro-sim figures` writes, as `gyro-sim figures --list-files` names them.
fn figure_files() -> Result<Vec<String>, String> {
    let out = gyro_sim_figures()
        .arg("--list-files")
        .stderr(std::process::Stdio::inherit())
        .output()
        .map_err(|e| format!("cannot run cargo: {e}"))?;
    if !out.status.success() {
        return Err(format!(
            "gyro-sim figures --list-files failed ({})",
            out.status
        ));
    }
    parse_file_list(&String::from_utf8_lossy(&out.stdout))
}

/// The file names of a `--list-files` listing, one per line; each must be a plain file
/// name (no directory), and there must be at least one PNG and a README.md.
fn parse_file_list(text: &str) -> Result<Vec<String>, String> {
    let names: Vec<String> = text
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .map(str::to_owned)
        .collect();
    if let Some(bad) = names
        .iter()
        .find(|n| n.contains(['/', '\\']) || n.starts_with('.'))
    {
        return Err(format!(
            "gyro-sim figures --list-files: `{bad}` is not a file name"
        ));
    }
    if !names.iter().any(|n| n.ends_with(".png")) || !names.iter().any(|n| n == "README.md") {
        return Err(format!(
            "gyro-sim figures --list-files: expected PNGs and README.md, found {names:?}"
        ));
    }
    Ok(names)
}

/// Checks that every file of `files` is in `dir`, each PNG starts with the PNG signature
/// and an IHDR chunk of non-zero size, and README.md names every PNG. Returns the number
/// of files checked.
fn check_figures(dir: &Path, files: &[String]) -> Result<usize, String> {
    const SIGNATURE: &[u8] = b"\x89PNG\r\n\x1a\n";
    let mut problems = Vec::new();
    for name in files {
        let path = dir.join(name);
        let bytes = match std::fs::read(&path) {
            Ok(b) => b,
            Err(e) => {
                problems.push(format!("{}: {e}", path.display()));
                continue;
            }
        };
        if name.ends_with(".png") {
            let ok = bytes.len() > 33
                && &bytes[..8] == SIGNATURE
                && &bytes[12..16] == b"IHDR"
                && u32::from_be_bytes([bytes[16], bytes[17], bytes[18], bytes[19]]) > 0
                && u32::from_be_bytes([bytes[20], bytes[21], bytes[22], bytes[23]]) > 0;
            if !ok {
                problems.push(format!("{}: not a valid PNG image", path.display()));
            }
        } else {
            let text = String::from_utf8_lossy(&bytes);
            for png in files.iter().filter(|f| f.ends_with(".png")) {
                if !text.contains(png) {
                    problems.push(format!("{}: does not mention {png}", path.display()));
                }
            }
        }
    }
    if problems.is_empty() {
        Ok(files.len())
    } else {
        Err(problems.join("\n"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn check_mode_reports_stale_files_and_writes_nothing() {
        let dir = tempfile_dir();
        let path = dir.join("a.rs");
        assert!(
            ensure_file_contents(&path, "x", true).unwrap(),
            "a missing file is stale"
        );
        assert!(!path.exists(), "check mode must not write");
        assert!(ensure_file_contents(&path, "x", false).unwrap(), "written");
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "x");
        assert!(
            !ensure_file_contents(&path, "x", true).unwrap(),
            "now fresh"
        );
        assert!(
            ensure_file_contents(&path, "y", true).unwrap(),
            "different contents are stale"
        );
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "x");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn the_check_does_not_trust_the_file_it_checks() {
        // A copy of the checked-in files whose default module's preamble names another
        // spec: the check is against the shipped specs, so the copy is fresh only if its
        // code is.
        let root = workspace_root();
        let dir = tempfile_dir();
        copy_tree(&root.join(GENERATED_DIR), &dir);
        let specs: Vec<PathBuf> = shipped_specs(&root)
            .unwrap()
            .iter()
            .map(|p| root.join(p))
            .collect();
        assert!(specs.len() >= 5, "{specs:?}");
        let fresh = regenerate_all(&root, &specs, &dir, true).unwrap();
        assert!(fresh.is_empty(), "{fresh:?}");
        let mod_rs = dir.join("horizontal_flywheel/mod.rs");
        let text = std::fs::read_to_string(&mod_rs).unwrap();
        let first = text.lines().next().unwrap();
        let forged = first.replace(DEFAULT_SPEC_PATH, "model-spec/specs/vertical-flywheel.toml");
        assert_ne!(forged, first, "the preamble names the spec");
        std::fs::write(&mod_rs, text.replacen(first, &forged, 1)).unwrap();
        let stale = regenerate_all(&root, &specs, &dir, true).unwrap();
        assert_eq!(stale.len(), 1, "{stale:?}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    fn copy_tree(from: &Path, to: &Path) {
        std::fs::create_dir_all(to).unwrap();
        for e in std::fs::read_dir(from).unwrap() {
            let e = e.unwrap();
            if e.path().is_dir() {
                copy_tree(&e.path(), &to.join(e.file_name()));
            } else {
                std::fs::copy(e.path(), to.join(e.file_name())).unwrap();
            }
        }
    }

    #[test]
    fn the_check_works_from_any_directory() {
        let here = std::env::current_dir().unwrap();
        std::env::set_current_dir(workspace_root().join("gyro-engine")).unwrap();
        let result = gen_command(&["--check".to_owned()]);
        std::env::set_current_dir(here).unwrap();
        assert!(matches!(result, Ok(code) if code == ExitCode::SUCCESS));
    }

    #[test]
    fn paths_inside_the_workspace_are_shown_relative() {
        let root = workspace_root();
        assert_eq!(
            display_path(&root, &root.join(DEFAULT_SPEC_PATH)),
            DEFAULT_SPEC_PATH
        );
    }

    #[test]
    fn a_spec_whose_constants_overflow_is_an_error_naming_the_field() {
        let dir = tempfile_dir();
        let spec = dir.join("big-r0.toml");
        let text = model_spec::DEFAULT_SPEC_TOML
            .lines()
            .map(|l| {
                if l.starts_with("r0 =") {
                    "r0 = [1e200, 0.0, 0.0]"
                } else {
                    l
                }
            })
            .collect::<Vec<_>>()
            .join("\n");
        assert!(
            text.contains("r0 = [1e200"),
            "the default spec has an r0 line"
        );
        std::fs::write(&spec, text).unwrap();
        let args = ["--spec", spec.to_str().unwrap(), "--check"].map(String::from);
        // `main` prints this error and exits 2. Whether the reader or the engine refuses
        // the spec, the field must be named.
        let err = gen_command(&args).expect_err("r0 = 1e200 must not generate");
        assert!(err.contains("gimbal.r0"), "{err}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn the_file_list_is_one_name_per_line() {
        let names = parse_file_list("fig04.png\nfig05.png\nREADME.md\n").unwrap();
        assert_eq!(names, ["fig04.png", "fig05.png", "README.md"]);
        assert!(parse_file_list("").is_err());
        assert!(parse_file_list("fig04.png\n").is_err(), "no README.md");
        assert!(parse_file_list("../fig04.png\nREADME.md\n").is_err());
        assert!(parse_file_list("a/fig04.png\nREADME.md\n").is_err());
    }

    #[test]
    fn figures_are_checked_against_the_list() {
        let dir = tempfile_dir();
        let files: Vec<String> = ["fig04.png", "README.md"].map(String::from).to_vec();
        assert!(check_figures(&dir, &files).is_err(), "nothing there yet");
        let mut png = b"\x89PNG\r\n\x1a\n\0\0\0\rIHDR".to_vec();
        png.extend([0, 0, 0, 4, 0, 0, 0, 3]);
        png.extend([0u8; 16]);
        std::fs::write(dir.join("fig04.png"), &png).unwrap();
        std::fs::write(dir.join("README.md"), "![Fig. 4](fig04.png)").unwrap();
        assert_eq!(check_figures(&dir, &files), Ok(2));
        std::fs::write(dir.join("README.md"), "nothing").unwrap();
        let e = check_figures(&dir, &files).unwrap_err();
        assert!(e.ends_with("README.md: does not mention fig04.png"), "{e}");
        std::fs::write(dir.join("fig04.png"), b"not a png").unwrap();
        assert!(
            check_figures(&dir, &files)
                .unwrap_err()
                .contains("not a valid PNG image")
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// A fresh directory under the target dir (xtask keeps its dependencies minimal).
    fn tempfile_dir() -> PathBuf {
        use std::sync::atomic::{AtomicU32, Ordering};
        static N: AtomicU32 = AtomicU32::new(0);
        let d = workspace_root().join("target").join(format!(
            "xtask-test-{}-{}",
            std::process::id(),
            N.fetch_add(1, Ordering::Relaxed)
        ));
        std::fs::create_dir_all(&d).unwrap();
        d
    }
}
