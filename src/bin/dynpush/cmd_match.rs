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
use dynpush::summary::{
    self, BaseStationSummary, ChildExit, ChildRestart, MachineInfo, MatchFormat, MatchSummary,
    PerTeam, RefboxSummary, RefereeSummary, RobotSummary, SimLoopSummary, SimSummary,
};

use crate::shell::args::{self, FaultArgs};
use crate::shell::multicast::TeamBus;
use crate::shell::restart_at::{self, RestartAt};
use crate::shell::team_key::{new_secret, KEY_ENV};
use crate::shell::zenoh_acl::{Deployment, Role, Written};

/// What kind of match: a drill of the push play, or a whole refereed game.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// The scenario's robots and roles, one play, refereed (the default scenario: the push).
    Drill,
    /// Five against five for two halves, the referee placing the ball for every restart.
    #[value(name = "5v5")]
    FiveVsFive,
}

#[derive(Args, Debug)]
pub struct MatchArgs {
    /// Scenario to play (default: the push drill, or with --format 5v5 the 5v5 match file).
    #[arg(long)]
    scenario: Option<PathBuf>,
    /// A drill, or a whole 5v5 game (two halves of --half-s, ten robot daemons, two base
    /// stations, the referee placing the ball).
    #[arg(long, value_enum, default_value = "drill")]
    format: Format,
    /// Length of each half with --format 5v5, sim seconds.
    #[arg(long, default_value_t = 60.0, value_parser = args::duration_s)]
    half_s: f64,
    /// What team A plays with --format 5v5: a planner's name or `nopush`.
    #[arg(long, default_value = "dynpush")]
    planner_a: dynpush::config::TeamSetup,
    /// What team B plays with --format 5v5.
    #[arg(long, default_value = "dynpush")]
    planner_b: dynpush::config::TeamSetup,
    /// Simulated seconds to play (default: the scenario's duration_s).
    #[arg(long, value_parser = args::duration_s)]
    duration: Option<f64>,
    /// Play the whole duration even after the push play's outcome is decided.
    #[arg(long)]
    full: bool,
    #[arg(long)]
    seed: Option<u64>,
    #[arg(long, default_value = "dynpush", value_enum)]
    planner: Planner,
    /// Faults injected into each robot's team messages (seeded, in the daemons).
    #[command(flatten)]
    faults: FaultArgs,
    /// Team-bus share rate, Hz.
    #[arg(long, default_value_t = 10.0, value_parser = args::share_hz)]
    share_hz: f64,
    /// The sim server's zenoh port on 127.0.0.1 (0: any free port). Point zenoh-cli at it:
    /// `zenoh --connect tcp/127.0.0.1:PORT ...`.
    #[arg(long, default_value_t = 7447)]
    port: u16,
    /// Run the sim's world thread and every robot's motion thread under SCHED_FIFO at this
    /// priority (1..=99; needs root or CAP_SYS_NICE). The bare reference loop stays SCHED_OTHER.
    #[arg(long, value_parser = clap::value_parser!(i32).range(1..=99))]
    rt_priority: Option<i32>,
    /// How the robots share their worldmodels: the team's UDP multicast group (on 127.0.0.1),
    /// or zenoh.
    #[arg(long, value_enum, default_value = "multicast")]
    team_bus: TeamBus,
    /// Team A's group port (team B's is the next); 0: free ports, so two matches on one host
    /// never hear each other.
    #[arg(long, default_value_t = 0)]
    team_port: u16,
    /// Run each robot daemon inside the network namespace `/run/netns/{NETNS}{team}{id}`
    /// (e.g. `dp-A1`, made by `deploy/netns-team.sh up dp- A1 A2`): one host per robot on a
    /// bridge, the team group on each one's `eth0`, real packets between them.
    #[arg(long, value_name = "PREFIX")]
    netns: Option<String>,
    /// The address the sim, the RefBox emulator's link and the base stations use, and the
    /// robots connect to: 127.0.0.1, or this namespace's address on the robots' bridge.
    #[arg(long, default_value = "127.0.0.1")]
    host_addr: std::net::Ipv4Addr,
    /// No referee: the robots play at once (by default the RefBox emulator referees
    /// automatically and a base station per team relays it).
    #[arg(long)]
    no_referee: bool,
    /// Record every bus message (and every robot's per-tick trace) into this MCAP file
    /// (`dynpush replay FILE`, Foxglove).
    #[arg(long, value_name = "FILE.mcap")]
    record: Option<PathBuf>,
    /// Where the live view listens (a web page at http://ADDR/); a busy port falls back to any
    /// free one. The URL is printed.
    #[arg(long, value_name = "ADDR", default_value = "127.0.0.1:8600")]
    view: String,
    /// No live view.
    #[arg(long)]
    no_view: bool,
    /// Have the RefBox emulator write the official RefBox's logs of the game into this
    /// directory (event log and worldstate logs, for `dynpush stats`).
    #[arg(long, value_name = "DIR")]
    msl_log: Option<PathBuf>,
    /// Run the teams without keys: shares and referee frames unauthenticated (by default each
    /// team gets a fresh random secret for this match, in its processes' environment).
    #[arg(long)]
    no_team_keys: bool,
    /// Sample every child's memory and open files this often, in seconds (the summary's
    /// `resources`; growth counted after the first 2 minutes).
    #[arg(long, default_value_t = 60.0, value_parser = sample_s)]
    sample_s: f64,
    /// Kill this child (SIGKILL) S seconds into the match and start it again with the same
    /// command line (repeatable): a robot (`A3@20`), a base station (`basestation-B@30`), the
    /// sim server (`sim@25`: a new world, the robots safe while it is gone), the RefBox
    /// emulator (`refbox@10`: it resumes its game) or, with `--zenoh-acl`, the zenoh router
    /// (`router@14`: every client reconnects).
    #[arg(long, value_name = "NAME@S", value_parser = restart_at::parse)]
    restart: Vec<RestartAt>,
    /// Run the bus through a zenoh router with access control (`dynpush router`): every
    /// process a client with a user and password of its own (written for this match into a
    /// directory only its owner reads), each allowed to publish only its own keys.
    #[arg(long)]
    zenoh_acl: bool,
    /// Print the summary as JSON.
    #[arg(long)]
    json: bool,
}

fn sample_s(s: &str) -> Result<f64, String> {
    args::within(s, 0.1, 3600.0)
}

/// A process's memory and files settle in its first minutes (zenoh's buffers, the view's
/// clients): growth is counted after this.
const RESOURCE_WARMUP_S: f64 = 120.0;

/// Simulated time before the automatic referee's first START (FIRST_HALF 1 s after the first base
/// station connects, START 2 s later, plus the processes' start-up).
const REFEREE_LEAD_S: f64 = 6.0;
/// A whole game's stoppages (restarts, half time) on top of its two halves, at most.
const GAME_STOPPAGES_S: f64 = 90.0;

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
    /// How it was started, to start it again (`--restart`).
    respawn: Respawn,
}

#[derive(Debug, Clone)]
struct Respawn {
    args: Vec<String>,
    netns: Option<PathBuf>,
    secret: Option<String>,
}

fn spawn(name: &str, args: &[String], ready: Option<mpsc::Sender<()>>) -> anyhow::Result<Proc> {
    spawn_in(name, args, ready, None, None)
}

/// `spawn`, the child entering the network namespace at `netns` (a `/run/netns/*` file)
/// before it runs, and holding its team's secret (`team_secret`) in its environment — not on
/// its command line, where `ps` shows it. No child inherits a secret from this process's
/// environment.
fn spawn_in(
    name: &str,
    args: &[String],
    ready: Option<mpsc::Sender<()>>,
    netns: Option<&std::path::Path>,
    team_secret: Option<&str>,
) -> anyhow::Result<Proc> {
    use std::os::fd::AsRawFd;
    let exe = std::env::current_exe().context("locating the dynpush binary")?;
    let mut cmd = Command::new(exe);
    cmd.args(args).stdin(Stdio::null()).stdout(Stdio::piped());
    cmd.env_remove(KEY_ENV);
    if let Some(secret) = team_secret {
        cmd.env(KEY_ENV, secret);
    }
    let ns = netns
        .map(|p| {
            std::fs::File::open(p).with_context(|| {
                format!(
                    "network namespace {} (deploy/netns-team.sh up)",
                    p.display()
                )
            })
        })
        .transpose()?;
    let ns_fd = ns.as_ref().map(|f| f.as_raw_fd());
    // SAFETY: prctl and setns are async-signal-safe and touch only the child being started;
    // the namespace's file stays open in the parent until spawn returns.
    unsafe {
        cmd.pre_exec(move || {
            libc::prctl(libc::PR_SET_PDEATHSIG, libc::SIGTERM);
            if let Some(fd) = ns_fd {
                if libc::setns(fd, libc::CLONE_NEWNET) != 0 {
                    return Err(std::io::Error::last_os_error());
                }
            }
            Ok(())
        });
    }
    let mut child = cmd.spawn().with_context(|| format!("starting {name}"))?;
    drop(ns);
    eprintln!("dynpush match: {name} pid {}", child.id());
    let out = child.stdout.take().context("child stdout")?;
    let lines = Arc::new(Mutex::new(Vec::new()));
    {
        let lines = lines.clone();
        std::thread::spawn(move || {
            for line in BufReader::new(out).lines().map_while(Result::ok) {
                let is_ready = line.contains(": ready");
                if let Ok(mut l) = lines.lock() {
                    l.push(line);
                }
                // After the line is kept, so whoever waits for it can read it.
                if is_ready {
                    if let Some(r) = &ready {
                        let _ = r.send(());
                    }
                }
            }
        });
    }
    Ok(Proc {
        name: name.to_string(),
        child,
        lines,
        respawn: Respawn {
            args: args.to_vec(),
            netns: netns.map(std::path::Path::to_path_buf),
            secret: team_secret.map(str::to_string),
        },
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
    let until = Instant::now() + grace;
    stop_unless(p, || Instant::now() < until);
}

/// SIGTERM, then SIGKILL as soon as `still_working` says the child has had its time; always
/// reaps.
fn stop_unless(p: &mut Proc, mut still_working: impl FnMut() -> bool) {
    if matches!(p.child.try_wait(), Ok(Some(_))) {
        return;
    }
    signal(p, libc::SIGTERM);
    while still_working() {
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
/// The child's summary: its last line that reads as a `T`.
fn last_of<T: serde::de::DeserializeOwned>(p: &Proc) -> Option<T> {
    // The reader thread may still be draining the pipe right after the exit.
    for _ in 0..50 {
        let found = p.lines.lock().ok().and_then(|l| summary::last_of(&l));
        if found.is_some() {
            return found;
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    None
}

/// The summary of the child named `name` among `procs`.
fn last_of_named<T: serde::de::DeserializeOwned>(procs: &[Proc], name: &str) -> Option<T> {
    procs.iter().find(|p| p.name == name).and_then(last_of)
}

fn rt_dir() -> std::path::PathBuf {
    std::env::temp_dir()
}

/// The RefBox emulator in auto mode and one base station per team that has robots, once the
/// emulator says it is ready.
fn start_referee(p: &Plan) -> anyhow::Result<Vec<Proc>> {
    let (scn, sim_endpoint) = (&p.scn, p.endpoint.as_str());
    let port = free_port()?;
    let log = p.refbox_log.clone();
    let (ready_tx, ready_rx) = mpsc::channel();
    let mut refbox_args: Vec<String> = vec![
        "refbox".into(),
        "--auto".into(),
        "--field".into(),
        scn.field.name.into(),
        "--port".into(),
        port.to_string(),
        "--control-port".into(),
        "0".into(),
        "--log".into(),
        log.display().to_string(),
    ];
    refbox_args.extend(p.zenoh_args(
        Role::Refbox,
        &["--connect", sim_endpoint, "--listen", "tcp/127.0.0.1:0"],
    ));
    if let Some(half_s) = p.game_half_s {
        refbox_args.extend(["--game".into(), "--half-s".into(), half_s.to_string()]);
    }
    if let Some(dir) = &p.msl_log {
        refbox_args.extend(["--msl-log".into(), dir.display().to_string()]);
    }
    // The game kept beside its log, for a restarted emulator to go on with (`--restart refbox@S`).
    refbox_args.extend([
        "--state".into(),
        log.with_extension("state.json").display().to_string(),
    ]);
    let mut procs = vec![spawn("refbox", &refbox_args, Some(ready_tx))?];
    ready_rx
        .recv_timeout(Duration::from_secs(30))
        .map_err(|_| anyhow::anyhow!("the refbox emulator did not come up within 30 s"))?;
    let mut teams: Vec<dynpush::proto::Team> = scn.robots.iter().map(|r| r.team).collect();
    teams.sort();
    teams.dedup();
    for t in teams {
        let mut args: Vec<String> = vec![
            "basestation".into(),
            "--team".into(),
            t.to_string(),
            "--refbox".into(),
            format!("127.0.0.1:{port}"),
        ];
        args.extend(p.zenoh_args(
            Role::Basestation(t),
            &["--connect", sim_endpoint, "--listen", "tcp/127.0.0.1:0"],
        ));
        args.extend(p.team_args(t));
        if p.netns.is_some() {
            // The robots' group is on the bridge, where this namespace has `host_addr`.
            args.extend(["--team-iface".into(), p.host_addr.to_string()]);
        }
        procs.push(spawn_in(
            &format!("basestation-{t}"),
            &args,
            None,
            None,
            p.team_secret(t),
        )?);
        // The emulator gives sides in connection order (A first): wait for this one's
        // acceptance in its log before starting the next.
        let accepted = procs.len() - 1;
        let until = Instant::now() + Duration::from_secs(15);
        loop {
            let n = std::fs::read_to_string(&log)
                .unwrap_or_default()
                .lines()
                .filter(|l| l.contains("\"dir\":\"accepted\""))
                .count();
            if n >= accepted {
                break;
            }
            if Instant::now() > until {
                anyhow::bail!("base station {t} did not reach the refbox within 15 s");
            }
            std::thread::sleep(Duration::from_millis(20));
        }
    }
    Ok(procs)
}

fn free_port() -> anyhow::Result<u16> {
    Ok(std::net::TcpListener::bind("127.0.0.1:0")?
        .local_addr()?
        .port())
}

fn free_udp_port() -> anyhow::Result<u16> {
    Ok(std::net::UdpSocket::bind("127.0.0.1:0")?
        .local_addr()?
        .port())
}

/// The processes of one match and what they are for.
struct Match {
    sim: Proc,
    referee: Vec<Proc>,
    robots: Vec<Proc>,
    /// The recorder and the view, stopped last.
    watchers: Vec<Proc>,
    /// The zenoh router (`--zenoh-acl`), started first and stopped after everyone.
    router: Option<Proc>,
    /// The first thing that went wrong, if any: the match still stops every child and reports.
    failure: Option<anyhow::Error>,
    /// Every child's memory and open files over the match.
    sampler: crate::shell::proc_sample::Sampler,
    /// When the sim came up: `--restart` moments count from here.
    started: Instant,
    /// Restarts still to come, and those done.
    restarts: Vec<RestartAt>,
    restarted: Vec<ChildRestart>,
}

impl Match {
    /// Every child's name and pid.
    fn pids(&self) -> impl Iterator<Item = (&str, u32)> {
        std::iter::once(&self.sim)
            .chain(&self.referee)
            .chain(&self.robots)
            .chain(&self.watchers)
            .chain(&self.router)
            .map(|p| (p.name.as_str(), p.child.id()))
    }

    /// Every restart whose moment has come: the child killed, reaped and started again with
    /// its own command line, namespace and secret.
    fn restart_due(&mut self) -> anyhow::Result<()> {
        let now_s = self.started.elapsed().as_secs_f64();
        while let Some(i) = self.restarts.iter().position(|r| r.at_s <= now_s) {
            let r = self.restarts.remove(i);
            let proc = std::iter::once(&mut self.sim)
                .chain(self.robots.iter_mut())
                .chain(self.referee.iter_mut())
                .chain(self.router.iter_mut())
                .find(|p| p.name == r.name)
                .with_context(|| format!("--restart: no child {} in this match", r.name))?;
            let old_pid = proc.child.id();
            let _ = proc.child.kill();
            let _ = proc.child.wait();
            let spec = proc.respawn.clone();
            *proc = spawn_in(
                &r.name,
                &restart_at::again(&r.name, &spec.args),
                None,
                spec.netns.as_deref(),
                spec.secret.as_deref(),
            )?;
            eprintln!(
                "dynpush match: {} killed at {now_s:.1} s (pid {old_pid}) and started again (pid {})",
                r.name,
                proc.child.id()
            );
            self.restarted.push(ChildRestart {
                name: r.name,
                at_s: now_s,
                old_pid,
                new_pid: proc.child.id(),
            });
        }
        Ok(())
    }

    /// A round of samples when one is due, or now (`force`).
    fn sample(&mut self, force: bool) {
        let pids: Vec<(String, u32)> = self.pids().map(|(n, p)| (n.to_string(), p)).collect();
        self.sampler
            .maybe(pids.iter().map(|(n, p)| (n.as_str(), *p)), force);
    }
}

/// What `run` works from, resolved once from the flags and the scenario.
struct Plan {
    scn: dynpush::scenario::Scenario,
    scenario: String,
    seed: u64,
    duration_s: f64,
    endpoint: String,
    rt_args: Vec<String>,
    loss: f64,
    loss_burst: f64,
    delay_ms: f64,
    /// The team channel's flags for each process of a team (one group port per team and per
    /// match, so two matches on one host do not hear each other).
    team_net: Vec<(dynpush::proto::Team, Vec<String>)>,
    /// Robots in their own network namespaces (`--netns`): the prefix of their names.
    netns: Option<String>,
    host_addr: std::net::Ipv4Addr,
    /// The RefBox emulator's log (its commands, one JSON per line).
    refbox_log: PathBuf,
    /// A whole game (`--format 5v5`): the half's length; the teams' setups.
    game_half_s: Option<f64>,
    teams: [dynpush::config::TeamSetup; 2],
    /// Where the official RefBox's logs go (`--msl-log`).
    msl_log: Option<PathBuf>,
    /// Each team's secret for this match (`None`: `--no-team-keys`).
    team_secrets: [Option<String>; 2],
    /// `--zenoh-acl`: the router's and every process's config, written for this match.
    acl: Option<Written>,
}

impl Plan {
    fn team_args(&self, team: dynpush::proto::Team) -> Vec<String> {
        self.team_net
            .iter()
            .find(|(t, _)| *t == team)
            .map(|(_, a)| a.clone())
            .unwrap_or_default()
    }

    fn team_secret(&self, team: dynpush::proto::Team) -> Option<&str> {
        self.team_secrets[team.index()].as_deref()
    }

    /// How a process of `role` reaches zenoh: its own config under `--zenoh-acl` (a client of
    /// the router, its credentials inside), else the endpoints in `peer`.
    fn zenoh_args(&self, role: Role, peer: &[&str]) -> Vec<String> {
        match self.acl.as_ref().and_then(|w| w.client(role)) {
            Some(path) => vec!["--zenoh".into(), path.display().to_string()],
            None => peer.iter().map(|s| s.to_string()).collect(),
        }
    }
}

pub fn run(a: MatchArgs) -> anyhow::Result<ExitCode> {
    let plan = plan(&a)?;
    catch_signals();
    let started = Instant::now();
    let mut m = start(&a, &plan)?;
    let bare_stop = Arc::new(AtomicBool::new(false));
    let bare = {
        let stop = bare_stop.clone();
        // The machine's reference loop, for as long as the match runs.
        std::thread::spawn(move || {
            bare_sleep_loop(
                Duration::from_millis(1),
                Duration::from_secs(24 * 3600),
                &stop,
            )
        })
    };
    watch(&mut m, &plan);
    m.sample(true);
    bare_stop.store(true, Ordering::Relaxed);
    let interrupted = INTERRUPTED.load(Ordering::SeqCst);
    stop_all(&mut m, a.record.as_deref());
    let bare = bare.join().unwrap_or_default();
    let summary = summarize(&a, &plan, &mut m, started, interrupted, bare);
    // The passwords were for this match only.
    if let Some(dir) = plan.acl.as_ref().and_then(|w| w.router.parent()) {
        let _ = std::fs::remove_dir_all(dir);
    }
    if a.json {
        println!("{}", serde_json::to_string(&summary)?);
    } else {
        print_text(&summary);
    }
    if let Some(e) = m.failure {
        return Err(e);
    }
    Ok(if interrupted {
        ExitCode::from(130)
    } else {
        ExitCode::SUCCESS
    })
}

fn plan(a: &MatchArgs) -> anyhow::Result<Plan> {
    let faults = a.faults.faults(dynpush::bus::Faults::default());
    let scenario = a.scenario.clone().unwrap_or_else(|| {
        PathBuf::from(match a.format {
            Format::Drill => "deploy/scenarios/push-no-obstacles.toml",
            Format::FiveVsFive => "deploy/scenarios/match-5v5.toml",
        })
    });
    let file = ScenarioFile::load(&scenario)?;
    if a.format == Format::FiveVsFive {
        if a.no_referee {
            return Err(crate::UsageError("a 5v5 game needs its referee".into()).into());
        }
        if !file
            .robots
            .iter()
            .all(|r| r.role == dynpush::scenario::RoleSpec::Team)
        {
            return Err(crate::UsageError(format!(
                "{}: a 5v5 game needs every robot in the `team` role",
                scenario.display()
            ))
            .into());
        }
    }
    let seed = a.seed.unwrap_or(file.seed);
    let scn = file.resolve(seed);
    let robot_names: Vec<String> = scn
        .robots
        .iter()
        .map(|r| format!("{}{}", r.team, r.id))
        .collect();
    for r in &a.restart {
        let referee_needed =
            (r.name.starts_with("basestation-") || r.name == "refbox") && a.no_referee;
        let router_needed = r.name == "router" && !a.zenoh_acl;
        if !restart_at::restartable(&r.name, &robot_names) || referee_needed || router_needed {
            return Err(crate::UsageError(format!(
                "--restart {}: only this match's robots ({}), base stations, refbox, sim and \
                 (with --zenoh-acl) router restart",
                r.name,
                robot_names.join(", ")
            ))
            .into());
        }
    }
    let duration_s = match a.format {
        Format::Drill => a.duration.unwrap_or(scn.duration_s),
        Format::FiveVsFive => a.duration.unwrap_or(2.0 * a.half_s + GAME_STOPPAGES_S),
    };
    let port = if a.port == 0 { free_port()? } else { a.port };
    let endpoint = format!("tcp/{}:{port}", a.host_addr);
    let acl = a
        .zenoh_acl
        .then(|| {
            let roster: Vec<_> = scn.robots.iter().map(|r| (r.team, r.id)).collect();
            let dir = rt_dir().join(format!("dynpush-match-{}-acl", std::process::id()));
            Deployment::for_match(&endpoint, &roster, false, new_secret)
                .write(&dir, &dir)
                .with_context(|| format!("writing the zenoh access control to {}", dir.display()))
        })
        .transpose()?;
    Ok(Plan {
        scn,
        scenario: scenario.display().to_string(),
        refbox_log: rt_dir().join(format!("dynpush-match-{}-refbox.jsonl", std::process::id())),
        seed,
        duration_s,
        endpoint,
        acl,
        rt_args: a
            .rt_priority
            .map(|p| vec!["--rt-priority".to_string(), p.to_string()])
            .unwrap_or_default(),
        loss: faults.loss,
        loss_burst: faults.burst,
        delay_ms: faults.delay_us as f64 / 1000.0,
        netns: a.netns.clone(),
        host_addr: a.host_addr,
        game_half_s: (a.format == Format::FiveVsFive).then_some(a.half_s),
        msl_log: a.msl_log.clone(),
        team_secrets: [(); 2].map(|_| (!a.no_team_keys).then(new_secret)),
        teams: match a.format {
            Format::Drill => {
                [dynpush::config::TeamSetup {
                    planner: a.planner,
                    push_skill: true,
                }; 2]
            }
            Format::FiveVsFive => [a.planner_a, a.planner_b],
        },
        team_net: [dynpush::proto::Team::A, dynpush::proto::Team::B]
            .into_iter()
            .map(|t| -> anyhow::Result<_> {
                let args = match a.team_bus {
                    TeamBus::Zenoh => vec!["--team-bus".to_string(), "zenoh".to_string()],
                    TeamBus::Multicast => vec![
                        "--team-bus".to_string(),
                        "multicast".to_string(),
                        "--team-port".to_string(),
                        match (a.team_port, t) {
                            (0, _) => free_udp_port()?,
                            (p, dynpush::proto::Team::A) => p,
                            (p, dynpush::proto::Team::B) => p.wrapping_add(1),
                        }
                        .to_string(),
                    ],
                };
                Ok((t, args))
            })
            .collect::<anyhow::Result<_>>()?,
    })
}

fn sim_args(a: &MatchArgs, p: &Plan) -> Vec<String> {
    let mut args: Vec<String> = vec![
        "sim".into(),
        "--scenario".into(),
        p.scenario.clone(),
        "--seed".into(),
        p.seed.to_string(),
        "--duration".into(),
        // Under the referee, play begins at its first START, a few seconds in: the scenario's
        // time counts from there.
        (p.duration_s + if a.no_referee { 0.0 } else { REFEREE_LEAD_S }).to_string(),
        "--json".into(),
    ];
    // Under `--zenoh-acl` the sim is a client of the router like everyone; else the others'
    // peer, listening where they connect.
    args.extend(p.zenoh_args(Role::Sim, &["--listen", &p.endpoint]));
    if !a.full && p.game_half_s.is_none() {
        // Long enough after the goal for the referee's restart (KICKOFF, then START).
        let after = if a.no_referee { 1.0 } else { 2.5 };
        args.extend(["--end-when-decided".into(), after.to_string()]);
    }
    args.extend(p.rt_args.iter().cloned());
    args
}

fn robot_args(a: &MatchArgs, p: &Plan, r: &dynpush::scenario::RobotSetup) -> Vec<String> {
    let mut args: Vec<String> = vec![
        "robot".into(),
        "--team".into(),
        r.team.to_string(),
        "--id".into(),
        r.id.to_string(),
        "--scenario".into(),
        p.scenario.clone(),
        "--seed".into(),
        p.seed.to_string(),
        "--planner".into(),
        p.teams[r.team.index()].planner.name().into(),
        "--loss".into(),
        p.loss.to_string(),
        "--delay-ms".into(),
        p.delay_ms.to_string(),
        "--share-hz".into(),
        a.share_hz.to_string(),
    ];
    // In its own namespace a robot is reached at its own address: zenoh's gossip names every
    // address of an unspecified listener.
    let listen = if p.netns.is_some() {
        "tcp/0.0.0.0:0"
    } else {
        "tcp/127.0.0.1:0"
    };
    args.extend(p.zenoh_args(
        Role::Robot(r.team, r.id),
        &["--connect", &p.endpoint, "--listen", listen],
    ));
    args.extend(p.rt_args.iter().cloned());
    args.extend(p.team_args(r.team));
    if a.record.is_some() {
        args.push("--trace".into());
    }
    if p.netns.is_some() {
        args.extend(["--team-iface".into(), "eth0".into()]);
    }
    if p.loss_burst >= 1.0 {
        args.extend(["--loss-burst".into(), p.loss_burst.to_string()]);
    }
    if !a.no_referee {
        args.push("--wait-for-start".into());
    }
    if !p.teams[r.team.index()].push_skill {
        args.push("--no-push".into());
    }
    args
}

/// The sim, then (once it is up) the referee and the robots. A failure after the sim started
/// is kept in `failure`, so whatever did start is still stopped and reported.
fn start(a: &MatchArgs, p: &Plan) -> anyhow::Result<Match> {
    let router = match &p.acl {
        Some(w) => {
            let (ready_tx, ready_rx) = mpsc::channel();
            let args = [
                "router".to_string(),
                "--zenoh".into(),
                w.router.display().to_string(),
            ];
            let mut router = spawn("router", &args, Some(ready_tx))?;
            if ready_rx.recv_timeout(Duration::from_secs(30)).is_err() {
                stop(&mut router, Duration::from_secs(5));
                anyhow::bail!("the zenoh router did not come up within 30 s");
            }
            eprintln!(
                "dynpush match: zenoh router with access control on {}",
                p.endpoint
            );
            Some(router)
        }
        None => None,
    };
    let (ready_tx, ready_rx) = mpsc::channel();
    let sim = spawn("sim", &sim_args(a, p), Some(ready_tx))?;
    let mut m = Match {
        sim,
        referee: Vec::new(),
        robots: Vec::new(),
        watchers: Vec::new(),
        router,
        failure: None,
        sampler: crate::shell::proc_sample::Sampler::new(
            Duration::from_secs_f64(a.sample_s),
            Instant::now(),
        ),
        started: Instant::now(),
        restarts: a.restart.clone(),
        restarted: Vec::new(),
    };
    if ready_rx.recv_timeout(Duration::from_secs(30)).is_err() {
        m.failure = Some(anyhow::anyhow!(
            "the sim server did not come up within 30 s"
        ));
        return Ok(m);
    }
    eprintln!("dynpush match: sim up on {}", p.endpoint);
    if let Err(e) = start_watchers(a, p, &mut m) {
        m.failure = Some(e);
        return Ok(m);
    }
    if !a.no_referee {
        match start_referee(p) {
            Ok(procs) => m.referee = procs,
            Err(e) => {
                m.failure = Some(e);
                return Ok(m);
            }
        }
    }
    for r in &p.scn.robots {
        let name = format!("{}{}", r.team, r.id);
        let ns = p
            .netns
            .as_ref()
            .map(|prefix| std::path::PathBuf::from(format!("/run/netns/{prefix}{name}")));
        match spawn_in(
            &name,
            &robot_args(a, p, r),
            None,
            ns.as_deref(),
            p.team_secret(r.team),
        ) {
            Ok(proc) => m.robots.push(proc),
            Err(e) => {
                m.failure = Some(e);
                break;
            }
        }
    }
    Ok(m)
}

/// The bus tap's flags for a recorder or a view: the sim's endpoint and each team's group.
fn tap_args(p: &Plan) -> Vec<String> {
    let mut args = p.zenoh_args(Role::Watcher, &["--connect", &p.endpoint]);
    let mut multicast = false;
    for (team, team_args) in &p.team_net {
        if let Some(i) = team_args.iter().position(|x| x == "--team-port") {
            multicast = true;
            args.extend([
                "--group".into(),
                format!("{team}=224.16.32.127:{}", team_args[i + 1]),
            ]);
        }
    }
    if !multicast {
        args.push("--no-multicast".into());
    }
    if p.netns.is_some() {
        args.extend(["--team-iface".into(), p.host_addr.to_string()]);
    }
    args
}

/// The recorder (`--record`) and the live view, each once it says it is ready: both must hear
/// the robots' first messages.
fn start_watchers(a: &MatchArgs, p: &Plan, m: &mut Match) -> anyhow::Result<()> {
    let mut wanted: Vec<(&str, Vec<String>)> = Vec::new();
    if let Some(file) = &a.record {
        let mut args = vec!["record".to_string(), file.display().to_string()];
        args.extend(tap_args(p));
        wanted.push(("record", args));
    }
    if !a.no_view {
        let mut args = vec!["view".to_string(), "--listen".into(), a.view.clone()];
        args.extend(tap_args(p));
        wanted.push(("view", args));
    }
    for (name, args) in wanted {
        let (ready_tx, ready_rx) = mpsc::channel();
        let p = spawn(name, &args, Some(ready_tx))?;
        let up = ready_rx.recv_timeout(Duration::from_secs(20)).is_ok();
        if let Some(url) = p.lines.lock().ok().and_then(|l| {
            l.iter()
                .find_map(|s| s.split_once("ready at ").map(|(_, u)| u.trim().to_string()))
        }) {
            eprintln!("dynpush match: live view at {url} (open it in a browser)");
        }
        m.watchers.push(p);
        if !up {
            anyhow::bail!("dynpush {name} did not come up within 20 s");
        }
    }
    Ok(())
}

/// Until the sim ends the match (or, in a whole game, the referee's END_GAME), a robot dies,
/// the deadline passes or the user interrupts.
fn watch(m: &mut Match, p: &Plan) {
    let deadline = Instant::now() + Duration::from_secs_f64(p.duration_s + REFEREE_LEAD_S + 30.0);
    let mut next_log_look = Instant::now();
    while m.failure.is_none() && !INTERRUPTED.load(Ordering::SeqCst) {
        if matches!(m.sim.child.try_wait(), Ok(Some(_))) {
            break;
        }
        if p.game_half_s.is_some() && Instant::now() >= next_log_look {
            next_log_look = Instant::now() + Duration::from_millis(250);
            let log = std::fs::read_to_string(&p.refbox_log).unwrap_or_default();
            if log.contains("\"END_GAME\"") {
                // A second for the last worldstates and statuses, then stop.
                std::thread::sleep(Duration::from_secs(1));
                break;
            }
        }
        if let Err(e) = m.restart_due() {
            m.failure = Some(e);
            break;
        }
        if let Some(r) = m
            .robots
            .iter_mut()
            .find_map(|r| matches!(r.child.try_wait(), Ok(Some(_))).then(|| r.name.clone()))
        {
            m.failure = Some(anyhow::anyhow!("robot {r} exited early"));
            break;
        }
        if Instant::now() > deadline {
            m.failure = Some(anyhow::anyhow!(
                "the sim did not finish within its duration + 30 s"
            ));
            break;
        }
        m.sample(false);
        std::thread::sleep(Duration::from_millis(20));
    }
}

fn stop_all(m: &mut Match, record: Option<&std::path::Path>) {
    // Robots first (each halts itself on the way out), then the sim.
    for r in &mut m.robots {
        stop(r, Duration::from_secs(5));
    }
    // Base stations, then the referee (its last line is the score and the command log).
    for p in m.referee.iter_mut().rev() {
        stop(p, Duration::from_secs(5));
    }
    stop(&mut m.sim, Duration::from_secs(5));
    // The recorder last, so it has everything the others said on their way out. It writes
    // the MCAP file from its spool only now (a 30-minute match spools ~4 GB, minutes of
    // work): it is given time for as long as the file grows.
    for p in m.watchers.iter_mut() {
        match record {
            Some(file) if p.name == "record" => stop_while_growing(p, file),
            _ => stop(p, Duration::from_secs(10)),
        }
    }
    // The router after everyone, so it has counted all they sent.
    if let Some(r) = &mut m.router {
        stop(r, Duration::from_secs(5));
    }
}

/// SIGTERM, then SIGKILL once `file` has not grown for 10 s (or after 15 minutes in all).
fn stop_while_growing(p: &mut Proc, file: &std::path::Path) {
    let size = || std::fs::metadata(file).map(|m| m.len()).unwrap_or(0);
    let give_up = Instant::now() + Duration::from_secs(15 * 60);
    let (mut last, mut grew_at) = (size(), Instant::now());
    stop_unless(p, || {
        let now = size();
        if now != last {
            (last, grew_at) = (now, Instant::now());
        }
        Instant::now() < give_up && grew_at.elapsed() < Duration::from_secs(10)
    });
}

fn summarize(
    a: &MatchArgs,
    p: &Plan,
    m: &mut Match,
    started: Instant,
    interrupted: bool,
    bare: dynpush::rt::LoopStats,
) -> MatchSummary {
    let referee: Option<RefboxSummary> = last_of_named(&m.referee, "refbox");
    let sim: SimSummary = last_of(&m.sim).unwrap_or_default();
    let robots = m
        .robots
        .iter()
        .map(|r| RobotSummary::of(&r.name, last_of(r)))
        .collect();
    let stations: Vec<BaseStationSummary> = m
        .referee
        .iter()
        .filter(|p| p.name.starts_with("basestation-"))
        .filter_map(last_of::<BaseStationSummary>)
        .collect();
    let role_agreement = stations
        .iter()
        .map(|b| (b.basestation.clone(), b.roles))
        .collect();
    let rejoins = stations
        .into_iter()
        .map(|b| (b.basestation, b.rejoins))
        .collect();
    let resources = std::mem::replace(
        &mut m.sampler,
        crate::shell::proc_sample::Sampler::new(Duration::ZERO, started),
    )
    .finish(RESOURCE_WARMUP_S);
    let children = std::iter::once(&mut m.sim)
        .chain(m.referee.iter_mut())
        .chain(m.robots.iter_mut())
        .chain(m.watchers.iter_mut())
        .chain(m.router.iter_mut())
        .map(|p| ChildExit {
            name: p.name.clone(),
            pid: p.child.id(),
            exit: p.child.try_wait().ok().flatten().and_then(|s| s.code()),
        })
        .collect();
    MatchSummary {
        scenario: p.scn.name.clone(),
        format: match a.format {
            Format::Drill => MatchFormat::Drill,
            Format::FiveVsFive => MatchFormat::FiveVsFive,
        },
        teams: PerTeam {
            a: p.teams[0].name().to_string(),
            b: p.teams[1].name().to_string(),
        },
        half_s: p.game_half_s,
        seed: p.seed,
        planner: a.planner,
        loss: p.loss,
        loss_burst: p.loss_burst,
        delay_ms: p.delay_ms,
        team_bus: format!("{:?}", a.team_bus).to_lowercase(),
        netns: p.netns.clone(),
        rt_priority: a.rt_priority,
        zenoh: p.endpoint.clone(),
        view: last_of_named(&m.watchers, "view"),
        recording: last_of_named(&m.watchers, "record"),
        goals: sim.goals,
        push_attempts: sim.push_attempts,
        push_successes: sim.push_successes,
        outcomes: sim.outcomes,
        decisions: sim.decisions,
        play_started_s: sim.play_started_s,
        sim_time_s: sim.sim_time_s,
        wall_time_s: started.elapsed().as_secs_f64(),
        interrupted,
        robots,
        score: referee.as_ref().map(|r| r.score),
        ball: sim.ball,
        role_agreement,
        referee: referee.map_or_else(RefereeSummary::default, |r| RefereeSummary {
            commands: r.commands,
            phase: Some(r.phase),
            rejected: r.rejected,
        }),
        children,
        resources,
        restarts: m.restarted.clone(),
        rejoins,
        zenoh_router: m.router.as_ref().and_then(last_of),
        bare_loop: bare,
        sim: SimLoopSummary {
            world_loop: sim.world_loop,
            world_published: sim.world_published,
            rejected: sim.rejected,
            halts: sim.halts,
        },
        machine: MachineInfo::this(),
    }
}

fn print_text(s: &MatchSummary) {
    println!(
        "match {}: {} goals, {} of {} pushes scored, {:.1} s wall",
        s.scenario, s.goals, s.push_successes, s.push_attempts, s.wall_time_s
    );
    if let Some(v) = &s.view {
        println!(
            "  live view was at {}: {:.1} frames/s, {:.0} kB/s to each page",
            v.url,
            v.stream.frames_per_s,
            v.stream.bytes_per_s / 1000.0
        );
    }
    if let Some(r) = &s.recording {
        println!(
            "  recorded {} messages on {} channels to {} ({} bytes): `dynpush replay {}`",
            r.mcap.messages,
            r.mcap.per_topic.len(),
            r.file,
            r.mcap.bytes,
            r.file
        );
    }
    if let Some(r) = &s.zenoh_router {
        let refused: u64 = r.denied.values().sum();
        println!(
            "  zenoh router (access control): {} messages in, {refused} refused {:?}",
            r.received, r.denied
        );
    }
    let b = &s.bare_loop;
    println!(
        "  bare 1 kHz sleep loop: late p50 {:.0} µs, p99 {:.0} µs, max {:.0} µs",
        b.late_p50_us, b.late_p99_us, b.late_max_us
    );
    for r in &s.robots {
        let (m, bus) = (&r.motion, &r.bus);
        println!(
            "  {} {}: motion {:.1} Hz, late p50 {:.0} / p99 {:.0} / max {:.0} µs, {} overruns; \
             bus sent {} recv {} lost {} rejected {}, {:.0} B/s",
            r.name,
            r.role,
            m.hz,
            m.late_p50_us,
            m.late_p99_us,
            m.late_max_us,
            m.overruns,
            bus.sent,
            bus.received,
            bus.lost,
            bus.rejected,
            bus.bytes_per_s
        );
    }
    // Memory and files: the process that grew most after the warm-up (long matches only).
    let worst = s
        .resources
        .iter()
        .filter_map(|c| Some((c.rss_growth?, c.fd_growth?, &c.name)))
        .max_by(|a, b| a.0.total_cmp(&b.0));
    if let Some((rss, fds, name)) = worst {
        println!(
            "  after the first {:.0} s: largest memory growth {:+.1} % ({name}, {fds:+} files)",
            RESOURCE_WARMUP_S,
            100.0 * rss
        );
    }
    // Where the CPU went, and what the motion loops waited for a core at each wake-up.
    let robots: Vec<&str> = s.robots.iter().map(|r| r.name.as_str()).collect();
    let by = dynpush::summary::cpu_by_kind(&s.resources, &robots);
    if by.values().any(|&c| c > 0.0) {
        let parts: Vec<String> = by
            .iter()
            .filter(|(_, &c)| c > 0.0)
            .map(|(k, c)| format!("{k} {c:.1} s"))
            .collect();
        let mut line = format!(
            "  CPU of {:.0} core-s: {}",
            s.wall_time_s * s.machine.cores as f64,
            parts.join(", ")
        );
        if let Some(m) = dynpush::summary::group_total(&s.resources, "motion") {
            line += &format!(
                "; {} motion loops {:.1} s, {:.0} µs waiting for a core per wake-up",
                m.threads,
                m.cpu_s,
                m.wait_per_slice_us()
            );
        }
        println!("{line}");
    }
}
