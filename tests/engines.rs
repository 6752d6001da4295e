//! The lab on real cluster engines, each inside a network namespace of its own
//! (`deploy/sandbox.sh`): a single-node Slurm (slurm-wlm + munge, `deploy/slurm/local.sh`) and a
//! local Ray instance on 127.0.0.1 (`deploy/ray/lab.py`). A run split into shards by the engine
//! and merged is the one-machine run, timing fields aside.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use common::{scenario, without_timing};
use serde_json::Value;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("dynpush-engines-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The one-machine report of `eval ARGS… --json`.
fn local(args: &[String]) -> Value {
    without_timing(common::stdout_json(
        common::bin().arg("eval").args(args).arg("--json"),
    ))
}

fn merged(out: &Path) -> Value {
    let text = std::fs::read_to_string(out.join("report.json"))
        .unwrap_or_else(|e| panic!("{}: {e}", out.join("report.json").display()));
    without_timing(serde_json::from_str(&text).unwrap())
}

/// The runs both engines split: a drill of 30 trials and four short games.
fn runs() -> Vec<(&'static str, Vec<String>)> {
    let drill = scenario("push-two-obstacles.toml");
    let game = scenario("match-5v5.toml");
    vec![
        (
            "drill",
            ["--scenario", drill.to_str().unwrap(), "--trials", "30"]
                .map(String::from)
                .to_vec(),
        ),
        (
            "games",
            [
                "--match",
                game.to_str().unwrap(),
                "--matches",
                "4",
                "--half-s",
                "15",
                "--planner-b",
                "nopush",
            ]
            .map(String::from)
            .to_vec(),
        ),
    ]
}

/// Whether the sandbox (root or user namespaces, `unshare`, `ip`) can be made here.
fn sandbox_works(what: &str, require: &str) -> bool {
    let ok = Command::new(root().join("deploy/sandbox.sh"))
        .arg("true")
        .status()
        .is_ok_and(|s| s.success());
    if !ok {
        assert!(
            std::env::var_os(require).is_none(),
            "{require} is set but deploy/sandbox.sh cannot make a network namespace"
        );
        eprintln!("skipped: {what}: no network namespace here (deploy/sandbox.sh: root or user namespaces, unshare, ip)");
    }
    ok
}

fn quote(args: &[String]) -> String {
    args.iter()
        .map(|a| format!("'{}'", a.replace('\'', r"'\''")))
        .collect::<Vec<_>>()
        .join(" ")
}

#[test]
fn slurm_array_of_shards_merges_into_the_one_machine_run() {
    const REQUIRE: &str = "DYNPUSH_REQUIRE_SLURM";
    let have = ["slurmctld", "slurmd", "sbatch", "munged", "mungekey"]
        .iter()
        .all(|t| {
            Command::new("sh")
                .args(["-c", &format!("command -v {t}")])
                .output()
                .is_ok_and(|o| o.status.success())
        });
    if !have {
        assert!(
            std::env::var_os(REQUIRE).is_none(),
            "{REQUIRE} is set but Slurm or munge is missing"
        );
        eprintln!("skipped: Slurm: slurm-wlm and munge are not installed (apt-get install slurm-wlm munge)");
        return;
    }
    if !sandbox_works("Slurm", REQUIRE) {
        return;
    }
    let d = dir("slurm");
    // One cluster for every submission: up, the arrays one after another (each waited for by
    // its merge job, sbatch --wait), down by the daemons' pids whatever happened.
    let mut script = format!(
        "set -e\ncd '{}'\ndeploy/slurm/local.sh up '{}/cluster' >/dev/null\n\
         trap \"deploy/slurm/local.sh down '{}/cluster'\" EXIT\n\
         export SLURM_CONF='{}/cluster/slurm.conf' DYNPUSH_BIN='{}' SUBMIT_WAIT=1\n",
        root().display(),
        d.display(),
        d.display(),
        d.display(),
        env!("CARGO_BIN_EXE_dynpush"),
    );
    let mut expected = Vec::new();
    for (name, args) in runs() {
        let shards: &[u64] = if name == "drill" { &[1, 3, 7] } else { &[4] };
        for n in shards {
            let out = d.join(format!("{name}-{n}"));
            script += &format!(
                "deploy/slurm/submit.sh eval '{}' {n} {} >/dev/null\n",
                out.display(),
                quote(&args)
            );
            expected.push((out, args.clone(), *n));
        }
    }
    let st = Command::new(root().join("deploy/sandbox.sh"))
        .args(["bash", "-c", &script])
        .status()
        .unwrap();
    assert!(
        st.success(),
        "the Slurm run failed; logs under {}",
        d.display()
    );
    for (out, args, n) in expected {
        let parts = std::fs::read_dir(&out)
            .unwrap()
            .filter(|e| {
                e.as_ref()
                    .unwrap()
                    .path()
                    .extension()
                    .is_some_and(|x| x == "jsonl")
            })
            .count() as u64;
        assert_eq!(parts, n, "{}: one part a task", out.display());
        assert_eq!(merged(&out), local(&args), "{} shards on Slurm", n);
    }
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn ray_tasks_merge_into_the_one_machine_run() {
    const REQUIRE: &str = "DYNPUSH_REQUIRE_RAY";
    let py = std::env::var_os("DYNPUSH_RAY_PYTHON")
        .map(PathBuf::from)
        .unwrap_or_else(|| "python3".into());
    let has_ray = Command::new(&py)
        .args(["-c", "import ray"])
        .stderr(std::process::Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    if !has_ray {
        assert!(
            std::env::var_os(REQUIRE).is_none(),
            "{REQUIRE} is set but {} cannot import ray",
            py.display()
        );
        eprintln!("skipped: Ray: {} cannot import ray (pip install ray; DYNPUSH_RAY_PYTHON names another interpreter)", py.display());
        return;
    }
    if !sandbox_works("Ray", REQUIRE) {
        return;
    }
    let d = dir("ray");
    // One Ray instance a run (lab.py starts it on 127.0.0.1 and shuts it down); its processes
    // live in the sandbox's namespace and end with it.
    for (name, args) in runs() {
        let n = if name == "drill" { 7 } else { 3 };
        let out = d.join(format!("{name}-{n}"));
        let st = Command::new(root().join("deploy/sandbox.sh"))
            .arg(&py)
            .arg(root().join("deploy/ray/lab.py"))
            .arg("eval")
            .arg(&out)
            .arg(n.to_string())
            .args(&args)
            .env("DYNPUSH_BIN", env!("CARGO_BIN_EXE_dynpush"))
            .env("RAY_USAGE_STATS_ENABLED", "0")
            .stdout(std::process::Stdio::null())
            .status()
            .unwrap();
        assert!(st.success(), "the Ray run {name} failed");
        assert_eq!(merged(&out), local(&args), "{n} shards on Ray");
    }
    let _ = std::fs::remove_dir_all(&d);
}
