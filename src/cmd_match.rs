//! `dynpush match`: a whole match on this machine. The sim server and one robot daemon per
//! scenario robot run as child processes talking zenoh over 127.0.0.1 (explicit endpoints,
//! multicast scouting off); a bare 1 kHz sleep loop runs in this process meanwhile, as the
//! machine's own reference for the motion loops' lateness. Every child is stopped before this
//! returns, also on Ctrl-C or SIGTERM; a child whose parent dies is sent SIGTERM by the kernel.

use std::io::{BufRead, BufReader};
use std::os::unix::process::CommandExt;
use std::path::PathBuf;
use std::process::{Child, Command, ExitCode, Stdio};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use anyhow::Context;
use clap::Args;
use dynpush::play::Planner;
use dynpush::rt::bare_sleep_loop;
use dynpush::scenario::ScenarioFile;
use serde_json::{json, Value};

use crate::cmd_sim::parse_planner;
use crate::UsageError;

#[derive(Args, Debug)]
pub struct MatchArgs {
    /// Scenario to play.
    #[arg(long, default_value = "deploy/scenarios/push-no-obstacles.toml")]
    scenario: PathBuf,
    /// Simulated seconds to play (default: the scenario's duration_s).
    #[arg(long)]
    duration: Option<f64>,
    /// Play the whole duration even after the push play's outcome is decided.
    #[arg(long)]
    full: bool,
    #[arg(long)]
    seed: Option<u64>,
    #[arg(long, default_value = "dynpush", value_parser = parse_planner)]
    planner: Planner,
    /// Drop this fraction of each robot's team messages (seeded, in the daemons).
    #[arg(long, default_value_t = 0.0)]
    loss: f64,
    /// Delay each team message by this many ms.
    #[arg(long, default_value_t = 0)]
    delay_ms: u64,
    /// Team-bus share rate, Hz.
    #[arg(long, default_value_t = 10.0)]
    share_hz: f64,
    /// The sim server's zenoh port on 127.0.0.1 (0: any free port). Point zenoh-cli at it:
    /// `zenoh --connect tcp/127.0.0.1:PORT ...`.
    #[arg(long, default_value_t = 7447)]
    port: u16,
    /// Run the sim's world thread and every robot's motion thread under SCHED_FIFO at this
    /// priority (1..=99; needs root or CAP_SYS_NICE). The bare reference loop stays SCHED_OTHER.
    #[arg(long, value_parser = clap::value_parser!(i32).range(1..=99))]
    rt_priority: Option<i32>,
    /// Print the summary as JSON.
    #[arg(long)]
    json: bool,
}

static INTERRUPTED: AtomicBool = AtomicBool::new(false);

extern "C" fn on_signal(_: libc::c_int) {
    INTERRUPTED.store(true, Ordering::SeqCst);
}

fn catch_signals() {
    // SAFETY: the handler only stores to an atomic, which is async-signal-safe.
    unsafe {
        libc::signal(libc::SIGINT, on_signal as *const () as libc::sighandler_t);
        libc::signal(libc::SIGTERM, on_signal as *const () as libc::sighandler_t);
    }
}

/// A child and the lines it printed on stdout.
struct Proc {
    name: String,
    child: Child,
    lines: Arc<Mutex<Vec<String>>>,
}

fn spawn(name: &str, args: &[String], ready: Option<mpsc::Sender<()>>) -> anyhow::Result<Proc> {
    let exe = std::env::current_exe().context("locating the dynpush binary")?;
    let mut cmd = Command::new(exe);
    cmd.args(args).stdin(Stdio::null()).stdout(Stdio::piped());
    // SAFETY: prctl is async-signal-safe and touches only the child being started.
    unsafe {
        cmd.pre_exec(|| {
            libc::prctl(libc::PR_SET_PDEATHSIG, libc::SIGTERM);
            Ok(())
        });
    }
    let mut child = cmd.spawn().with_context(|| format!("starting {name}"))?;
    eprintln!("dynpush match: {name} pid {}", child.id());
    let out = child.stdout.take().context("child stdout")?;
    let lines = Arc::new(Mutex::new(Vec::new()));
    {
        let lines = lines.clone();
        std::thread::spawn(move || {
            for line in BufReader::new(out).lines().map_while(Result::ok) {
                if line.contains("dynpush sim: ready") {
                    if let Some(r) = &ready {
                        let _ = r.send(());
                    }
                }
                if let Ok(mut l) = lines.lock() {
                    l.push(line);
                }
            }
        });
    }
    Ok(Proc {
        name: name.to_string(),
        child,
        lines,
    })
}

fn signal(p: &Proc, sig: libc::c_int) {
    // SAFETY: kill(2) on the pid of our own child, which we have not reaped yet.
    unsafe {
        libc::kill(p.child.id() as libc::pid_t, sig);
    }
}

/// SIGTERM, then SIGKILL after `grace`; always reaps.
fn stop(p: &mut Proc, grace: Duration) {
    if matches!(p.child.try_wait(), Ok(Some(_))) {
        return;
    }
    signal(p, libc::SIGTERM);
    let until = Instant::now() + grace;
    while Instant::now() < until {
        if matches!(p.child.try_wait(), Ok(Some(_))) {
            return;
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    tracing::warn!(child = %p.name, "did not stop on SIGTERM; killing");
    let _ = p.child.kill();
    let _ = p.child.wait();
}

/// The last line of a child's stdout that parses as a JSON object.
fn last_json(p: &Proc) -> Option<Value> {
    // The reader thread may still be draining the pipe right after the exit.
    for _ in 0..50 {
        let found = p.lines.lock().ok().and_then(|l| {
            l.iter().rev().find_map(|s| {
                serde_json::from_str::<Value>(s)
                    .ok()
                    .filter(Value::is_object)
            })
        });
        if found.is_some() {
            return found;
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    None
}

fn free_port() -> anyhow::Result<u16> {
    Ok(std::net::TcpListener::bind("127.0.0.1:0")?
        .local_addr()?
        .port())
}

pub fn run(a: MatchArgs) -> anyhow::Result<ExitCode> {
    if !(0.0..=1.0).contains(&a.loss) {
        return Err(UsageError(format!("--loss {}: must be within 0..=1", a.loss)).into());
    }
    let file = ScenarioFile::load(&a.scenario)?;
    let seed = a.seed.unwrap_or(file.seed);
    let scn = file.resolve(seed);
    let duration_s = a.duration.unwrap_or(scn.duration_s);
    let port = if a.port == 0 { free_port()? } else { a.port };
    let endpoint = format!("tcp/127.0.0.1:{port}");
    let scenario = a.scenario.display().to_string();
    catch_signals();
    let started = Instant::now();

    let mut sim_args: Vec<String> = vec![
        "sim".into(),
        "--scenario".into(),
        scenario.clone(),
        "--seed".into(),
        seed.to_string(),
        "--listen".into(),
        endpoint.clone(),
        "--duration".into(),
        duration_s.to_string(),
        "--json".into(),
    ];
    if !a.full {
        sim_args.extend(["--end-when-decided".into(), "1.0".into()]);
    }
    let rt_args: Vec<String> = a
        .rt_priority
        .map(|p| vec!["--rt-priority".to_string(), p.to_string()])
        .unwrap_or_default();
    sim_args.extend(rt_args.iter().cloned());
    let (ready_tx, ready_rx) = mpsc::channel();
    let mut sim = spawn("sim", &sim_args, Some(ready_tx))?;
    let mut robots: Vec<Proc> = Vec::new();
    let mut failure: Option<anyhow::Error> = None;
    match ready_rx.recv_timeout(Duration::from_secs(30)) {
        Ok(()) => {
            eprintln!("dynpush match: sim up on {endpoint}");
            for r in &scn.robots {
                let name = format!("{}{}", r.team, r.id);
                let mut args: Vec<String> = vec![
                    "robot".into(),
                    "--team".into(),
                    r.team.to_string(),
                    "--id".into(),
                    r.id.to_string(),
                    "--scenario".into(),
                    scenario.clone(),
                    "--seed".into(),
                    seed.to_string(),
                    "--planner".into(),
                    a.planner.name().into(),
                    "--loss".into(),
                    a.loss.to_string(),
                    "--delay-ms".into(),
                    a.delay_ms.to_string(),
                    "--share-hz".into(),
                    a.share_hz.to_string(),
                    "--connect".into(),
                    endpoint.clone(),
                    "--listen".into(),
                    "tcp/127.0.0.1:0".into(),
                ];
                args.extend(rt_args.iter().cloned());
                match spawn(&name, &args, None) {
                    Ok(p) => robots.push(p),
                    Err(e) => {
                        failure = Some(e);
                        break;
                    }
                }
            }
        }
        Err(_) => {
            failure = Some(anyhow::anyhow!(
                "the sim server did not come up within 30 s"
            ))
        }
    }

    // The machine's reference loop, for as long as the match runs.
    let bare_stop = Arc::new(AtomicBool::new(false));
    let bare = {
        let stop = bare_stop.clone();
        std::thread::spawn(move || {
            bare_sleep_loop(
                Duration::from_millis(1),
                Duration::from_secs(24 * 3600),
                &stop,
            )
        })
    };
    let deadline = Instant::now() + Duration::from_secs_f64(duration_s + 30.0);
    while failure.is_none() && !INTERRUPTED.load(Ordering::SeqCst) {
        if matches!(sim.child.try_wait(), Ok(Some(_))) {
            break;
        }
        if let Some(r) = robots
            .iter_mut()
            .find_map(|r| matches!(r.child.try_wait(), Ok(Some(_))).then(|| r.name.clone()))
        {
            failure = Some(anyhow::anyhow!("robot {r} exited early"));
            break;
        }
        if Instant::now() > deadline {
            failure = Some(anyhow::anyhow!(
                "the sim did not finish within its duration + 30 s"
            ));
            break;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    bare_stop.store(true, Ordering::Relaxed);
    let interrupted = INTERRUPTED.load(Ordering::SeqCst);
    // Robots first (each halts itself on the way out), then the sim.
    for r in &mut robots {
        stop(r, Duration::from_secs(5));
    }
    stop(&mut sim, Duration::from_secs(5));
    let bare = bare.join().unwrap_or_default();

    let sim_summary = last_json(&sim).unwrap_or(Value::Null);
    let robot_reports: Vec<Value> = robots
        .iter()
        .map(|r| {
            let j = last_json(r).unwrap_or(Value::Null);
            json!({
                "name": r.name,
                "role": j["role"],
                "motion": j["motion"],
                "bus": j["bus"],
                "aborts": j["brain"]["aborts"],
                "last_abort": j["last_abort"],
            })
        })
        .collect();
    let children: Vec<Value> = std::iter::once(&mut sim)
        .chain(robots.iter_mut())
        .map(|p| {
            let exit = p.child.try_wait().ok().flatten().and_then(|s| s.code());
            json!({"name": p.name, "pid": p.child.id(), "exit": exit})
        })
        .collect();
    let machine = {
        let (cpu, cores, os) = crate::cmd_bench::machine();
        json!({"cpu": cpu, "cores": cores, "os": os})
    };
    let summary = json!({
        "scenario": scn.name,
        "seed": seed,
        "planner": a.planner.name(),
        "loss": a.loss,
        "delay_ms": a.delay_ms,
        "rt_priority": a.rt_priority,
        "zenoh": endpoint,
        "goals": sim_summary["goals"],
        "push_attempts": sim_summary["push_attempts"],
        "push_successes": sim_summary["push_successes"],
        "outcomes": sim_summary["outcomes"],
        "sim_time_s": sim_summary["sim_time_s"],
        "wall_time_s": started.elapsed().as_secs_f64(),
        "interrupted": interrupted,
        "robots": robot_reports,
        "children": children,
        "bare_loop": bare,
        "sim": {
            "world_loop": sim_summary["world_loop"],
            "rejected": sim_summary["rejected"],
            "halts": sim_summary["halts"],
        },
        "machine": machine,
    });
    if a.json {
        println!("{summary}");
    } else {
        print_text(&summary);
    }
    if let Some(e) = failure {
        return Err(e);
    }
    Ok(if interrupted {
        ExitCode::from(130)
    } else {
        ExitCode::SUCCESS
    })
}

fn print_text(s: &Value) {
    println!(
        "match {}: {} goals, {} of {} pushes scored, {:.1} s wall",
        s["scenario"].as_str().unwrap_or("?"),
        s["goals"],
        s["push_successes"],
        s["push_attempts"],
        s["wall_time_s"].as_f64().unwrap_or(0.0)
    );
    let b = &s["bare_loop"];
    println!(
        "  bare 1 kHz sleep loop: late p50 {:.0} µs, p99 {:.0} µs, max {:.0} µs",
        b["late_p50_us"].as_f64().unwrap_or(0.0),
        b["late_p99_us"].as_f64().unwrap_or(0.0),
        b["late_max_us"].as_f64().unwrap_or(0.0)
    );
    for r in s["robots"].as_array().into_iter().flatten() {
        let (m, bus) = (&r["motion"], &r["bus"]);
        println!(
            "  {} {}: motion {:.1} Hz, late p50 {:.0} / p99 {:.0} / max {:.0} µs, {} overruns; \
             bus sent {} recv {} lost {} rejected {}, {:.0} B/s",
            r["name"].as_str().unwrap_or("?"),
            r["role"].as_str().unwrap_or("?"),
            m["hz"].as_f64().unwrap_or(0.0),
            m["late_p50_us"].as_f64().unwrap_or(0.0),
            m["late_p99_us"].as_f64().unwrap_or(0.0),
            m["late_max_us"].as_f64().unwrap_or(0.0),
            m["overruns"],
            bus["sent"],
            bus["received"],
            bus["lost"],
            bus["rejected"],
            bus["bytes_per_s"].as_f64().unwrap_or(0.0)
        );
    }
}
