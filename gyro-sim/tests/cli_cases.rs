//! Case lists end to end: `gyro-sim cases`, `run-cases` in shards (one killed midway and
//! resumed), a torn last line, and `merge` giving what the unsharded study prints.

mod common;

use std::fs;
use std::path::Path;
use std::process::Stdio;
use std::time::{Duration, Instant};

use common::{gyro, run, run_env, s};
use serde_json::Value;

/// 3 periods × 2 amplitudes; ramps long enough that a case takes a noticeable time in a
/// debug build, so that a shard can be killed between two of its cases.
const MAP: [&str; 6] = [
    "--periods",
    "4:6:1",
    "--amplitudes-deg",
    "6:8:2",
    "--ramp-periods",
    "400",
];

fn lines(path: &Path) -> Vec<String> {
    fs::read_to_string(path)
        .unwrap_or_default()
        .lines()
        .map(str::to_owned)
        .collect()
}

/// The JSON text before its provenance (the last field), and the provenance.
fn split_provenance(json: &str) -> (&str, Value) {
    let i = json.find(",\"provenance\":").expect("a provenance field");
    let p: Value = serde_json::from_str(&json[i + ",\"provenance\":".len()..json.len() - 1])
        .expect("the provenance is JSON");
    (&json[..i], p)
}

fn write_cases(dir: &Path) -> std::path::PathBuf {
    let mut args = vec!["cases", "power-map"];
    args.extend(MAP);
    let o = run(&args);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let path = dir.join("cases.jsonl");
    fs::write(&path, &o.stdout).unwrap();
    path
}

#[test]
fn three_shards_one_killed_and_resumed_merge_to_the_unsharded_map() {
    let dir = tempfile::tempdir().unwrap();
    let cases = write_cases(dir.path());
    let listed = lines(&cases);
    assert_eq!(listed.len(), 6);
    let ids: Vec<String> = listed
        .iter()
        .map(|l| {
            serde_json::from_str::<Value>(l).unwrap()["id"]
                .as_str()
                .unwrap()
                .to_owned()
        })
        .collect();
    let shard_of = |id: &str| u64::from_str_radix(id, 16).unwrap() % 3;
    // The shard with the most cases is the one killed between two of them.
    let sizes: Vec<usize> = (0..3)
        .map(|k| ids.iter().filter(|id| shard_of(id) == k).count())
        .collect();
    let victim = (0..3).max_by_key(|&k| sizes[k as usize]).unwrap();
    assert!(sizes[victim as usize] >= 2, "{sizes:?}");
    let out = |k: u64| dir.path().join(format!("results-{k}.jsonl"));

    for k in (0..3).filter(|&k| k != victim) {
        let o = run(&[
            "run-cases",
            s(&cases),
            "--out",
            s(&out(k)),
            "--shard",
            &format!("{k}/3"),
        ]);
        assert_eq!(o.code, 0, "{}", o.stderr);
        assert_eq!(lines(&out(k)).len(), sizes[k as usize]);
    }

    // The victim, one case at a time, killed once its first result is written.
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_gyro-sim"))
        .args([
            "run-cases",
            s(&cases),
            "--out",
            s(&out(victim)),
            "--shard",
            &format!("{victim}/3"),
        ])
        .env("RAYON_NUM_THREADS", "1")
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while lines(&out(victim)).is_empty() {
        assert!(
            start.elapsed() < Duration::from_secs(120),
            "no result line appeared"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap();
    let status = child.wait().unwrap();
    assert!(!status.success(), "killed before it finished");
    let before = lines(&out(victim)).len();
    assert!(
        before < sizes[victim as usize],
        "killed midway: {before} results"
    );

    // Merging now names what is missing.
    let files: Vec<String> = (0..3).map(|k| s(&out(k)).to_owned()).collect();
    let mut merge: Vec<&str> = vec!["merge"];
    merge.extend(files.iter().map(String::as_str));
    merge.extend(["--as", "power-map", "--json"]);
    let o = run(&merge);
    assert_eq!(o.code, 2, "{}", o.stderr);
    assert!(o.stderr.contains("missing: "), "{}", o.stderr);

    // Without --resume the results file is not touched.
    let (victim_out, victim_shard) = (out(victim), format!("{victim}/3"));
    let args = [
        "run-cases",
        s(&cases),
        "--out",
        s(&victim_out),
        "--shard",
        &victim_shard,
    ];
    let o = run(&args);
    assert_eq!(o.code, 2, "{}", o.stderr);
    assert!(o.stderr.contains("give --resume"), "{}", o.stderr);
    assert_eq!(lines(&out(victim)).len(), before);

    let mut resume = args.to_vec();
    resume.push("--resume");
    let o = run(&resume);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let todo = sizes[victim as usize] - before;
    assert!(
        o.stderr
            .contains(&format!("{before} done already, {todo} to run")),
        "{}",
        o.stderr
    );
    assert_eq!(lines(&out(victim)).len(), sizes[victim as usize]);

    let merged = run(&merge);
    assert_eq!(merged.code, 0, "{}", merged.stderr);
    let mut direct = vec!["power-map"];
    direct.extend(MAP);
    direct.push("--json");
    let unsharded = run(&direct);
    assert_eq!(unsharded.code, 0, "{}", unsharded.stderr);
    let (a, pa) = split_provenance(merged.stdout.trim());
    let (b, pb) = split_provenance(unsharded.stdout.trim());
    assert_eq!(
        a, b,
        "the merged output is the unsharded one, byte for byte"
    );
    assert_eq!(pa["spec"], pb["spec"]);
    assert_eq!(pa["gyro_version"], pb["gyro_version"]);
    assert_eq!(pa["command_line"][1], "merge");

    // Every case of the study appears exactly once over the shards.
    let mut seen: Vec<String> = files
        .iter()
        .flat_map(|f| lines(Path::new(f)))
        .map(|l| {
            serde_json::from_str::<Value>(&l).unwrap()["id"]
                .as_str()
                .unwrap()
                .to_owned()
        })
        .collect();
    seen.sort();
    let mut all = ids.clone();
    all.sort();
    assert_eq!(seen, all);

    // The human tables of the merge are the unsharded command's.
    let tables = run(&merge[..merge.len() - 1]);
    let mut direct_tables = vec!["power-map"];
    direct_tables.extend(MAP);
    assert_eq!(tables.stdout, run(&direct_tables).stdout);
}

#[test]
fn a_torn_last_line_is_ignored_by_merge_and_cut_off_by_resume() {
    let dir = tempfile::tempdir().unwrap();
    let cases = write_cases(dir.path());
    let out = dir.path().join("results.jsonl");
    let o = run(&["run-cases", s(&cases), "--out", s(&out), "-q"]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    assert_eq!(o.stderr, "", "-q: no progress");
    let whole = fs::read_to_string(&out).unwrap();
    let all = lines(&out);
    assert_eq!(all.len(), 6);

    // A run killed while writing its last line: the last line cut in the middle.
    let last = &all[5];
    let torn = format!("{}\n{}", all[..5].join("\n"), &last[..last.len() / 2]);
    fs::write(&out, &torn).unwrap();

    let o = run(&["merge", s(&out), "--as", "power-map", "--json"]);
    assert_eq!(o.code, 2, "{}", o.stderr);
    assert!(
        o.stderr.contains("ignored its torn last line"),
        "{}",
        o.stderr
    );
    assert!(o.stderr.contains("found 1 missing"), "{}", o.stderr);

    let o = run(&["run-cases", s(&cases), "--out", s(&out), "--resume"]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    assert!(
        o.stderr.contains("ignored its torn last line"),
        "{}",
        o.stderr
    );
    assert!(
        o.stderr.contains("5 done already, 1 to run"),
        "{}",
        o.stderr
    );
    let after = lines(&out);
    assert_eq!(after.len(), 6);
    for l in &after {
        serde_json::from_str::<Value>(l).expect("every line whole");
    }
    // The case run again gives the same result as before.
    let metrics = |text: &str| -> Vec<String> {
        let mut v: Vec<String> = text
            .lines()
            .map(|l| serde_json::from_str::<Value>(l).unwrap()["metrics"].to_string())
            .collect();
        v.sort();
        v
    };
    assert_eq!(metrics(&fs::read_to_string(&out).unwrap()), metrics(&whole));

    // A broken line in the middle is not a torn one: refused, naming the line.
    let mut broken = after.clone();
    broken[2] = "{not json".to_owned();
    fs::write(&out, broken.join("\n") + "\n").unwrap();
    let o = run(&["run-cases", s(&cases), "--out", s(&out), "--resume"]);
    assert_eq!(o.code, 2, "{}", o.stderr);
    assert!(
        o.stderr
            .contains(&format!("{}:3: expected a result line", out.display())),
        "{}",
        o.stderr
    );
}

#[test]
fn shards_default_from_the_slurm_array_and_bad_inputs_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let cases = write_cases(dir.path());
    let count = |stderr: &str| -> String {
        let i = stderr.find("has ").expect("the shard's size");
        stderr[i..].split(';').next().unwrap().to_owned()
    };
    let explicit = run(&[
        "run-cases",
        s(&cases),
        "--out",
        s(&dir.path().join("a.jsonl")),
        "--shard",
        "1/3",
    ]);
    assert_eq!(explicit.code, 0, "{}", explicit.stderr);
    let mut cmd = gyro();
    cmd.args([
        "run-cases",
        s(&cases),
        "--out",
        s(&dir.path().join("b.jsonl")),
    ])
    .env("SLURM_ARRAY_TASK_ID", "2")
    .env("SLURM_ARRAY_TASK_MIN", "1")
    .env("SLURM_ARRAY_TASK_COUNT", "3");
    let o = cmd.output().unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{stderr}");
    assert!(stderr.contains("shard 1/3"), "{stderr}");
    assert_eq!(count(&stderr), count(&explicit.stderr));
    assert_eq!(
        fs::read_to_string(dir.path().join("a.jsonl"))
            .unwrap()
            .lines()
            .count(),
        fs::read_to_string(dir.path().join("b.jsonl"))
            .unwrap()
            .lines()
            .count()
    );

    let r = dir.path().join("r.jsonl");
    for (args, needle) in [
        (
            vec!["run-cases", s(&cases), "--out", s(&r), "--shard", "3/3"],
            "--shard: expected K/N",
        ),
        (
            vec!["cases", "power-map", "--plot", "x.png"],
            "--plot: expected no output flag",
        ),
        (
            vec!["cases", "power-map", "--periods", "-1"],
            "--periods: expected periods",
        ),
        (
            vec![
                "merge",
                s(&dir.path().join("a.jsonl")),
                "--as",
                "chirp-map",
                "--json",
            ],
            "--as: expected the study of the results",
        ),
        (
            vec![
                "run-cases",
                s(&dir.path().join("none.jsonl")),
                "--out",
                s(&r),
            ],
            "cannot be read",
        ),
    ] {
        let o = run_env(&args, None);
        assert_eq!(o.code, 2, "{args:?}: {}", o.stderr);
        assert!(o.stderr.contains(needle), "{args:?}: {}", o.stderr);
    }
    // A case whose parameters were edited is refused, naming its line.
    let mut edited = lines(&cases);
    edited[1] = edited[1].replace("\"index\":1", "\"index\":2");
    let bad = dir.path().join("edited.jsonl");
    fs::write(&bad, edited.join("\n")).unwrap();
    let o = run(&[
        "run-cases",
        s(&bad),
        "--out",
        s(&dir.path().join("c.jsonl")),
    ]);
    assert_eq!(o.code, 2, "{}", o.stderr);
    assert!(
        o.stderr
            .contains(&format!("{}:2: expected case 2", bad.display())),
        "{}",
        o.stderr
    );
}

/// A census of 6 initial states at T = 5 s (two coexisting rotations there).
const CENSUS: [&str; 14] = [
    "--period",
    "5",
    "--c-pto",
    "4000",
    "--samples",
    "6",
    "--seed",
    "2",
    "--transient-periods",
    "40",
    "--window-periods",
    "32",
    "--lyapunov-periods",
    "10",
];

#[test]
fn an_attractors_census_in_two_shards_merges_to_the_unsharded_census() {
    let dir = tempfile::tempdir().unwrap();
    let mut args = vec!["cases", "attractors"];
    args.extend(CENSUS);
    let listed = run(&args);
    assert_eq!(listed.code, 0, "{}", listed.stderr);
    let cases = dir.path().join("cases.jsonl");
    fs::write(&cases, &listed.stdout).unwrap();
    let first: Value = serde_json::from_str(listed.stdout.lines().next().unwrap()).unwrap();
    assert_eq!(listed.stdout.lines().count(), 6);
    assert_eq!(
        first["params"]["initial_state"].as_array().unwrap().len(),
        2
    );

    let cases = cases.display().to_string();
    let mut files = Vec::new();
    for k in 0..2 {
        let out = dir.path().join(format!("r{k}.jsonl")).display().to_string();
        let shard = format!("{k}/2");
        let o = run(&["run-cases", &cases, "--out", &out, "--shard", &shard, "-q"]);
        assert_eq!(o.code, 0, "{}", o.stderr);
        files.push(out);
    }
    let seeds: Vec<Value> = files
        .iter()
        .flat_map(|f| lines(Path::new(f)))
        .map(|l| serde_json::from_str::<Value>(&l).unwrap()["seed"].clone())
        .collect();
    assert_eq!(seeds.len(), 6);
    assert!(
        seeds.iter().all(|v| v == 2),
        "each result names its seed: {seeds:?}"
    );

    let mut merge = vec![
        "merge",
        &files[0],
        &files[1],
        "--as",
        "attractors",
        "--json",
    ];
    let merged = run(&merge);
    assert_eq!(merged.code, 0, "{}", merged.stderr);
    let mut direct = vec!["attractors"];
    direct.extend(CENSUS);
    direct.push("--json");
    let unsharded = run(&direct);
    assert_eq!(unsharded.code, 0, "{}", unsharded.stderr);
    let (a, _) = split_provenance(merged.stdout.trim());
    let (b, _) = split_provenance(unsharded.stdout.trim());
    assert_eq!(
        a, b,
        "the merged census is the unsharded one, byte for byte"
    );

    // Only power-map's tables are rebuilt without --json.
    merge.pop();
    let o = run(&merge);
    assert_eq!(o.code, 2, "{}", o.stderr);
    assert!(o.stderr.contains("--json"), "{}", o.stderr);
    // A case list has no plot.
    let mut plotted = vec!["cases", "attractors", "--plot", "x.png"];
    plotted.extend(CENSUS);
    let o = run(&plotted);
    assert_eq!(o.code, 2, "{}", o.stderr);
    assert!(o.stderr.contains("--plot"), "{}", o.stderr);
}
