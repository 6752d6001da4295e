//! `dynpush refbox`: a TCP server speaking the official MSL RefBox protocol (docs/src/architecture/referee.md) around the
//! pure game state machine. Base stations are identified by source address through the team
//! table; every command goes to every connected team with its `targetTeam`; WELCOME only to the
//! team just accepted. Drivers: a timed script, and a control port for `dynpush refbox send`.
//! Every command sent and every worldstate received is logged as one JSON line.

use std::io::Write;
use std::net::SocketAddr;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use anyhow::Context;
use clap::{Args, Subcommand};
use dynpush::proto::refbox::{check_worldstate, Command, Framer, Message, DEFAULT_PORT};
use dynpush::proto::Team;
use dynpush::refbox::{
    apply, parse_script, Change, Connections, GameState, Out, RefereeState, TeamTable,
};
use serde_json::json;
use tokio::io::{AsyncBufReadExt, AsyncReadExt, AsyncWriteExt, BufReader};
use tokio::net::{TcpListener, TcpStream};
use tokio::sync::mpsc;

use crate::shell::args;
use crate::shell::msl_logs::MslLogs;
use crate::shell::{lock, shutdown_signal};
use crate::UsageError;

pub const DEFAULT_CONTROL_PORT: u16 = 28098;

#[derive(Args, Debug)]
pub struct RefboxArgs {
    #[command(subcommand)]
    action: Option<RefboxAction>,
    /// Port base stations connect to.
    #[arg(long, default_value_t = DEFAULT_PORT)]
    port: u16,
    /// Address to listen on (the official RefBox listens on every interface; loopback here).
    #[arg(long, default_value = "127.0.0.1")]
    bind: String,
    /// Team table (`msl_teams.json` format); default: the official table.
    #[arg(long)]
    teams: Option<PathBuf>,
    /// Timed command script (see `src/refbox/script.rs`).
    #[arg(long)]
    script: Option<PathBuf>,
    /// Port on 127.0.0.1 for `dynpush refbox send` (0: none).
    #[arg(long, default_value_t = DEFAULT_CONTROL_PORT)]
    control_port: u16,
    /// Score clients to push the score to over UDP every 50 ms (ip:port, repeatable);
    /// default 127.0.0.1:12345 as in the official config.
    #[arg(long = "score-client")]
    score_clients: Vec<String>,
    /// Log file (one JSON object per line); default: stderr.
    #[arg(long)]
    log: Option<PathBuf>,
    /// Also write the official RefBox's logs into this directory: the event log
    /// `YYYYMMDD_HHMMSS.msl` (UTC) and each team's worldstate log `….A.msl` / `….B.msl`, for
    /// `dynpush stats`.
    #[arg(long)]
    msl_log: Option<PathBuf>,
    /// Stop after this many seconds (default: run until SIGINT/SIGTERM).
    #[arg(long, value_parser = args::duration_s)]
    duration: Option<f64>,
    /// Referee automatically from the sim's ground truth on `dynpush/sim/world`.
    #[arg(long)]
    auto: bool,
    /// Field the automatic referee judges goals and outs on.
    #[arg(long, default_value = "msl2014")]
    field: String,
    /// Length of a half for the automatic referee, s.
    #[arg(long, default_value_t = 600.0, value_parser = args::duration_s)]
    half_s: f64,
    /// With --auto: referee a whole game (the ball placed in the sim for every restart and
    /// held there until START, the restart distances, dropped balls, the dribbling foul).
    #[arg(long, requires = "auto")]
    game: bool,
    /// Exit (printing the summary) a second after the game's END_GAME: a compose match ends
    /// with its referee.
    #[arg(long)]
    exit_after_game: bool,
    /// Keep the game's state in this file (rewritten after every command and every second),
    /// for `--resume`.
    #[arg(long, value_name = "FILE")]
    state: Option<PathBuf>,
    /// Go on with the game kept in `--state` (an emulator restarted mid-game): its score,
    /// part and game clock, the commands sent so far; play resumes with STOP and a dropped
    /// ball once a base station is back. The log is appended to. Not with `--script`, whose
    /// timed lines would start over.
    #[arg(long, requires = "state", conflicts_with = "script")]
    resume: bool,
    #[command(flatten)]
    zenoh: crate::shell::ZenohArgs,
}

#[derive(Subcommand, Debug)]
enum RefboxAction {
    /// Send one command by hand to a running `dynpush refbox`, e.g. `send KICKOFF A`.
    Send {
        command: String,
        #[arg()]
        team: Option<Team>,
        robot: Option<u8>,
        /// The emulator's control port.
        #[arg(long, default_value = "127.0.0.1:28098")]
        to: String,
    },
}

/// Frames queued for one base station before it counts as too slow and is dropped: the RefBox
/// sends a few commands a second, so a full queue means the peer stopped reading.
const SEND_QUEUE: usize = 256;
/// The accept loop's pause after an error (EMFILE: out of descriptors), instead of spinning.
const ACCEPT_BACKOFF: Duration = Duration::from_millis(100);

struct Referee {
    game: GameState,
    conns: Connections,
    /// Each connection's outgoing queue, by connection id.
    queues: std::collections::BTreeMap<u64, mpsc::Sender<Vec<u8>>>,
    started: Instant,
    log: Box<dyn Write + Send>,
    rejected: std::collections::BTreeMap<String, u64>,
    /// Every command sent, as "KICKOFF A" (team side) or "START" (both).
    sent: Vec<String>,
    /// Score-client `event` messages waiting for the next 50 ms push.
    events: Vec<String>,
    /// The official RefBox's logs, when asked for.
    msl: Option<MslLogs>,
    /// Where the game is kept for a restart (`--state`), and the automatic referee's part of it.
    state_path: Option<PathBuf>,
    auto_state: Option<(dynpush::refbox::AutoRefState, f64)>,
}

impl Referee {
    fn log(&mut self, v: serde_json::Value) {
        let mut v = v;
        v["t"] = json!(self.started.elapsed().as_secs_f64());
        let _ = writeln!(self.log, "{v}");
        let _ = self.log.flush();
    }

    /// Writes the game to `--state` whole (a new file renamed over the old: a restart never
    /// reads half a state).
    fn save_state(&mut self) {
        let Some(path) = &self.state_path else {
            return;
        };
        let state = RefereeState {
            version: dynpush::refbox::REFEREE_STATE_VERSION,
            game: self.game.clone(),
            auto: self.auto_state.clone(),
            sent: self.sent.clone(),
            rejected: self.rejected.clone(),
        };
        let tmp = path.with_extension("tmp");
        let written =
            std::fs::write(&tmp, state.to_json()).and_then(|()| std::fs::rename(&tmp, path));
        if let Err(e) = written {
            tracing::warn!("--state {}: {e}", path.display());
            self.count("state_not_written");
        }
    }

    fn count(&mut self, why: &str) {
        *self.rejected.entry(why.to_string()).or_default() += 1;
    }

    /// Applies a change and sends what it produces to every connected team.
    fn change(&mut self, c: &Change) -> Result<(), String> {
        match apply(&self.game, c) {
            Ok((next, outs)) => {
                self.game = next;
                for o in outs {
                    self.send(&o);
                }
                if !matches!(c, Change::Tick { .. }) {
                    self.save_state();
                }
                Ok(())
            }
            Err(e) => {
                self.log(
                    json!({"dir": "rejected", "change": format!("{c:?}"), "why": e.to_string()}),
                );
                Err(e.to_string())
            }
        }
    }

    fn send(&mut self, o: &Out) {
        // The official log has every command the referee gave, sent or not.
        let phase = self.game.log_phase();
        if let Some(m) = &mut self.msl {
            m.command(o.command, o.target, &phase);
        }
        let target = match self.conns.target_for(o.target) {
            Ok(t) => t,
            Err(side) => {
                // Nobody to tell, but the game goes on (a drill with one team).
                self.sent.push(format!("{} {side}", o.command.wire()));
                self.log(json!({"dir": "unsent", "command": o.command, "why": format!("no team {side} connected")}));
                return;
            }
        };
        let msg = Message {
            command: o.command,
            target_team: target,
            robot_id: if o.command.has_robot() { o.robot } else { None },
        };
        self.sent.push(match o.target {
            Some(side) => format!("{} {side}", o.command.wire()),
            None => o.command.wire(),
        });

        self.events.push(
            json!({"type": "event", "command": msg.command, "targetTeam": msg.target_team,
                   "score": self.game.score})
            .to_string(),
        );
        let frame = msg.to_frame();
        let mut slow = Vec::new();
        for (id, tx) in &self.queues {
            if let Err(mpsc::error::TrySendError::Full(_)) = tx.try_send(frame.clone()) {
                slow.push(*id);
            }
        }
        for id in slow {
            // Dropping its queue ends its writer, and with it the connection.
            self.queues.remove(&id);
            self.count("slow_reader");
            self.log(json!({"dir": "dropped", "id": id, "why": "not reading"}));
        }
        self.log(json!({"dir": "out", "msg": msg}));
    }
}

pub fn run(a: RefboxArgs) -> anyhow::Result<ExitCode> {
    if let Some(RefboxAction::Send {
        command,
        team,
        robot,
        to,
    }) = &a.action
    {
        return send_by_hand(command, *team, *robot, to);
    }
    let table = match &a.teams {
        Some(p) => TeamTable::load(p).map_err(|e| UsageError(e.to_string()))?,
        None => TeamTable::official(),
    };
    let script = match &a.script {
        Some(p) => {
            let text = std::fs::read_to_string(p)
                .map_err(|e| UsageError(format!("script {}: {e}", p.display())))?;
            parse_script(&text).map_err(|e| UsageError(format!("{}: {e}", p.display())))?
        }
        None => Vec::new(),
    };
    let mut score_clients: Vec<SocketAddr> = Vec::new();
    for s in if a.score_clients.is_empty() {
        vec!["127.0.0.1:12345".to_string()]
    } else {
        a.score_clients.clone()
    } {
        score_clients.push(
            s.parse()
                .map_err(|_| UsageError(format!("--score-client {s}: expected ip:port")))?,
        );
    }
    let resumed = match (&a.state, a.resume) {
        (Some(p), true) => {
            let text = std::fs::read_to_string(p)
                .map_err(|e| UsageError(format!("--resume: the state {}: {e}", p.display())))?;
            Some(
                RefereeState::from_json(&text)
                    .map_err(|e| UsageError(format!("--resume: {}: {e}", p.display())))?,
            )
        }
        _ => None,
    };
    let log: Box<dyn Write + Send> = match &a.log {
        Some(p) => Box::new(
            std::fs::OpenOptions::new()
                .create(true)
                .write(true)
                .append(resumed.is_some())
                .truncate(resumed.is_none())
                .open(p)
                .map_err(|e| UsageError(format!("log {}: {e}", p.display())))?,
        ),
        None => Box::new(std::io::stderr()),
    };
    let rt = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()?;
    rt.block_on(serve(a, table, script, score_clients, log, resumed))
}

async fn serve(
    a: RefboxArgs,
    table: TeamTable,
    script: Vec<dynpush::refbox::ScriptLine>,
    score_clients: Vec<SocketAddr>,
    log: Box<dyn Write + Send>,
    resumed: Option<RefereeState>,
) -> anyhow::Result<ExitCode> {
    let listener = TcpListener::bind((a.bind.as_str(), a.port))
        .await
        .with_context(|| format!("listening on {}:{}", a.bind, a.port))?;
    let control = if a.control_port != 0 {
        Some(
            TcpListener::bind(("127.0.0.1", a.control_port))
                .await
                .with_context(|| format!("control port 127.0.0.1:{}", a.control_port))?,
        )
    } else {
        None
    };
    let msl = match &a.msl_log {
        Some(dir) => Some(
            MslLogs::create(dir)
                .map_err(|e| UsageError(format!("--msl-log {}: {e}", dir.display())))?,
        ),
        None => None,
    };
    let auto_resume = resumed.as_ref().and_then(|r| r.auto.clone());
    let referee = Arc::new(Mutex::new(Referee {
        game: resumed.as_ref().map(|r| r.game.clone()).unwrap_or_default(),
        conns: Connections::default(),
        queues: Default::default(),
        started: Instant::now(),
        log,
        rejected: resumed
            .as_ref()
            .map(|r| r.rejected.clone())
            .unwrap_or_default(),
        sent: resumed.as_ref().map(|r| r.sent.clone()).unwrap_or_default(),
        events: Vec::new(),
        msl,
        state_path: a.state.clone(),
        auto_state: auto_resume.clone(),
    }));
    if let Some(r) = &resumed {
        let mut referee = lock(&referee);
        referee.log(
            json!({"dir": "resumed", "score": r.game.score, "phase": r.game.phase,
                           "clock_s": r.auto.as_ref().map(|a| a.1)}),
        );
        referee.save_state();
    }
    let _auto_session = if a.auto {
        let field = dynpush::field::Field::by_name(&a.field)
            .ok_or_else(|| UsageError(format!("unknown field `{}`", a.field)))?;
        Some(auto_referee(&a, field, referee.clone(), auto_resume).await?)
    } else {
        None
    };
    println!(
        "dynpush refbox: ready on {}:{} (control {})",
        a.bind,
        listener.local_addr()?.port(),
        a.control_port
    );
    let table = Arc::new(table);
    {
        let referee = referee.clone();
        tokio::spawn(async move {
            loop {
                match listener.accept().await {
                    Ok((stream, peer)) => {
                        tokio::spawn(base_station(stream, peer, table.clone(), referee.clone()));
                    }
                    Err(e) => {
                        tracing::warn!("refbox accept: {e}; pausing");
                        lock(&referee).count("accept_error");
                        tokio::time::sleep(ACCEPT_BACKOFF).await;
                    }
                }
            }
        });
    }
    if let Some(control) = control {
        let referee = referee.clone();
        tokio::spawn(async move {
            loop {
                match control.accept().await {
                    Ok((stream, _)) => {
                        tokio::spawn(control_client(stream, referee.clone()));
                    }
                    Err(e) => {
                        tracing::warn!("refbox control accept: {e}; pausing");
                        tokio::time::sleep(ACCEPT_BACKOFF).await;
                    }
                }
            }
        });
    }
    {
        // The script, on the emulator's clock.
        let referee = referee.clone();
        tokio::spawn(async move {
            let t0 = Instant::now();
            for line in script {
                let at = t0 + Duration::from_secs_f64(line.at_s);
                tokio::time::sleep_until(at.into()).await;
                let _ = lock(&referee).change(&line.change);
            }
        });
    }
    {
        // Play time for repairs, and the score clients' 50 ms push.
        let referee = referee.clone();
        tokio::spawn(async move {
            let udp = tokio::net::UdpSocket::bind("127.0.0.1:0").await.ok();
            let mut tick = tokio::time::interval(Duration::from_millis(50));
            let mut ticks = 0u64;
            loop {
                tick.tick().await;
                ticks += 1;
                let (payload, events) = {
                    let mut r = lock(&referee);
                    let _ = r.change(&Change::Tick { dt_ms: 50 });
                    if ticks % 20 == 0 {
                        // The game clock goes on between commands: kept every second.
                        r.save_state();
                    }
                    let events = std::mem::take(&mut r.events);
                    let teams = json!({
                        "type": "teams",
                        "phase": format!("{:?}", r.game.phase),
                        "part": r.game.part,
                        "teams": r.conns.iter().map(|c| json!({
                            "side": c.side.as_str(), "team": c.team, "targetTeam": c.target,
                            "score": r.game.score[c.side.index()],
                        })).collect::<Vec<_>>(),
                        "score": r.game.score,
                    })
                    .to_string();
                    (teams, events)
                };
                if let Some(u) = &udp {
                    for c in &score_clients {
                        for e in &events {
                            let _ = u.send_to(e.as_bytes(), c).await;
                        }
                        let _ = u.send_to(payload.as_bytes(), c).await;
                    }
                }
            }
        });
    }
    let game_over = {
        let referee = referee.clone();
        let watch = a.exit_after_game;
        async move {
            if !watch {
                return std::future::pending().await;
            }
            let mut tick = tokio::time::interval(Duration::from_millis(100));
            loop {
                tick.tick().await;
                if lock(&referee).game.phase == dynpush::refbox::Phase::EndGame {
                    // The END_GAME frames reach the base stations first.
                    tokio::time::sleep(Duration::from_secs(1)).await;
                    return;
                }
            }
        }
    };
    let lasts = async {
        match a.duration {
            Some(s) => tokio::time::sleep(Duration::from_secs_f64(s.max(0.0))).await,
            None => std::future::pending().await,
        }
    };
    tokio::select! {
        _ = shutdown_signal() => {}
        _ = lasts => {}
        _ = game_over => {}
    }
    let mut r = lock(&referee);
    if let Some(m) = &mut r.msl {
        m.close();
    }
    let summary = dynpush::summary::RefboxSummary {
        score: r.game.score,
        phase: r.game.phase,
        rejected: r.rejected.clone(),
        commands: r.sent.clone(),
    };
    println!("{}", serde_json::to_string(&summary)?);
    Ok(ExitCode::SUCCESS)
}

/// The automatic referee on the sim's ground truth. Returns the session (dropping it ends it).
async fn auto_referee(
    a: &RefboxArgs,
    field: dynpush::field::Field,
    referee: Arc<Mutex<Referee>>,
    resume: Option<(dynpush::refbox::AutoRefState, f64)>,
) -> anyhow::Result<(zenoh::Session, zenoh::pubsub::Subscriber<()>)> {
    use dynpush::proto::world::WorldSnapshot;
    let session = a.zenoh.open().await?;
    let (tx, mut rx) = mpsc::unbounded_channel::<WorldSnapshot>();
    let sub = session
        .declare_subscriber(dynpush::proto::keys::sim_world())
        .callback(move |s| {
            if let Ok(env) = dynpush::proto::decode::<WorldSnapshot>(
                &s.payload().to_bytes(),
                dynpush::proto::Expect::default(),
            ) {
                let _ = tx.send(env.body);
            }
        })
        .await
        .map_err(crate::shell::zerr)?;
    let mut auto = if a.game {
        dynpush::refbox::AutoRef::for_game(field, a.half_s)
    } else {
        dynpush::refbox::AutoRef::new(field, a.half_s)
    };
    // A resumed game's clock goes on from where it was kept: the time the emulator was away
    // is not played.
    let clock_from_s = resume.as_ref().map_or(0.0, |r| r.1);
    if let Some((state, _)) = &resume {
        auto.resume(state);
    }
    let place_pub = session
        .declare_publisher(dynpush::proto::keys::sim_place())
        .await
        .map_err(crate::shell::zerr)?;
    tokio::spawn(async move {
        let mut t0: Option<u64> = None;
        let mut seq = 0u32;
        while let Some(w) = rx.recv().await {
            // The game starts once a team is there to play it.
            if t0.is_none() && lock(&referee).conns.is_empty() {
                continue;
            }
            let t_s = clock_from_s
                + dynpush::clock::micros_to_s(w.t_us.saturating_sub(*t0.get_or_insert(w.t_us)));
            let whistle = auto.look_at_world(t_s, &w);
            if let Some(p) = whistle.place_ball {
                seq = seq.wrapping_add(1);
                let body = dynpush::proto::world::BallPlacement { x_m: p.x, y_m: p.y };
                let env = dynpush::proto::Envelope::new(Team::A, 0, seq, w.t_us, body);
                let _ = place_pub.put(dynpush::proto::encode(&env)).await;
            }
            let mut r = lock(&referee);
            r.auto_state = Some((auto.state(), t_s));
            for c in whistle.changes {
                let _ = r.change(&c);
            }
        }
    });
    Ok((session, sub))
}

/// One base station: identified by address, welcomed, then read for worldstates until it leaves.
async fn base_station(
    mut stream: TcpStream,
    peer: SocketAddr,
    table: Arc<TeamTable>,
    referee: Arc<Mutex<Referee>>,
) {
    let Some(entry) = table.lookup(peer.ip()).cloned() else {
        let mut r = lock(&referee);
        r.count("unknown_address");
        r.log(json!({"dir": "refused", "peer": peer.to_string(), "why": "address not in the team table"}));
        return;
    };
    let (tx, mut rx) = mpsc::channel::<Vec<u8>>(SEND_QUEUE);
    let (id, target) = {
        let mut r = lock(&referee);
        let c = match r.conns.admit(&entry.team, &entry.multicast) {
            Ok(c) => c,
            Err(refusal) => {
                r.count(refusal.kind());
                r.log(
                    json!({"dir": "refused", "peer": peer.to_string(), "why": refusal.to_string()}),
                );
                return;
            }
        };
        let welcome = Message {
            command: Command::Welcome,
            target_team: c.target.clone(),
            robot_id: None,
        };
        let _ = tx.try_send(welcome.to_frame());
        r.log(json!({"dir": "accepted", "peer": peer.to_string(), "team": entry.team, "targetTeam": c.target, "side": c.side.as_str()}));
        if let Some(m) = &mut r.msl {
            let colour = if c.side == Team::A { "Cyan" } else { "Magenta" };
            m.note(&format!(
                "Connection from {} accepted - {colour}",
                peer.ip()
            ));
        }
        r.log(json!({"dir": "out", "to": c.target, "msg": welcome}));
        r.queues.insert(c.id, tx);
        (c.id, (c.target, c.side))
    };
    let (target, side) = target;
    let (mut rd, mut wr) = stream.split();
    let writer = async {
        while let Some(frame) = rx.recv().await {
            if wr.write_all(&frame).await.is_err() {
                break;
            }
        }
    };
    let reader = async {
        let mut framer = Framer::default();
        let mut buf = vec![0u8; 8192];
        loop {
            let n = match rd.read(&mut buf).await {
                Ok(0) | Err(_) => break,
                Ok(n) => n,
            };
            for m in framer.push(&buf[..n]) {
                let mut r = lock(&referee);
                match m {
                    Ok(v) if v["type"] == "worldstate" => {
                        match check_worldstate(&v) {
                            Ok(()) => {
                                if let Some(m) = &mut r.msl {
                                    m.worldstate(side, &entry.team, &v);
                                }
                                r.log(json!({"dir": "in", "from": target, "worldstate": v}));
                            }
                            Err(e) => {
                                r.count(&format!("worldstate_{}", e.kind));
                                r.log(json!({"dir": "in_rejected", "from": target, "why": e.to_string()}));
                            }
                        }
                    }
                    Ok(v) => {
                        r.count("not_a_worldstate");
                        r.log(json!({"dir": "in_rejected", "from": target, "why": "not a worldstate", "msg": v}));
                    }
                    Err(e) => {
                        r.count("bad_frame");
                        r.log(json!({"dir": "in_rejected", "from": target, "why": e.to_string()}));
                    }
                }
            }
        }
    };
    tokio::select! {
        _ = writer => {}
        _ = reader => {}
    }
    let mut r = lock(&referee);
    r.conns.leave(id);
    r.queues.remove(&id);
    r.log(json!({"dir": "left", "team": entry.team, "targetTeam": target}));
}

/// `dynpush refbox send`: one JSON line per command, answered `ok` or `error: …`.
async fn control_client(stream: TcpStream, referee: Arc<Mutex<Referee>>) {
    let (rd, mut wr) = stream.into_split();
    let mut lines = BufReader::new(rd).lines();
    while let Ok(Some(line)) = lines.next_line().await {
        let reply = match serde_json::from_str::<serde_json::Value>(&line) {
            Ok(v) => match v["command"].as_str().and_then(Command::parse) {
                Some(command) => {
                    let team = v["team"].as_str().and_then(Team::parse);
                    let robot = v["robot"].as_u64().and_then(|r| u8::try_from(r).ok());
                    let change = Change::Command {
                        command,
                        team,
                        robot,
                    };
                    match lock(&referee).change(&change) {
                        Ok(()) => "ok".to_string(),
                        Err(e) => format!("error: {e}"),
                    }
                }
                None => "error: unknown command".to_string(),
            },
            Err(e) => format!("error: {e}"),
        };
        if wr.write_all(format!("{reply}\n").as_bytes()).await.is_err() {
            break;
        }
    }
}

fn send_by_hand(
    command: &str,
    team: Option<Team>,
    robot: Option<u8>,
    to: &str,
) -> anyhow::Result<ExitCode> {
    let command = Command::parse(command).ok_or_else(|| {
        UsageError(format!(
            "unknown command `{command}` (one of: {})",
            Command::ALL
                .iter()
                .map(|c| c.wire())
                .collect::<Vec<_>>()
                .join(", ")
        ))
    })?;
    let mut s = std::net::TcpStream::connect(to)
        .with_context(|| format!("connecting to the refbox control port {to}"))?;
    let line = json!({"command": command, "team": team.map(|t| t.as_str()), "robot": robot});
    writeln!(s, "{line}")?;
    let mut reply = String::new();
    std::io::BufRead::read_line(&mut std::io::BufReader::new(s), &mut reply)?;
    let reply = reply.trim();
    println!("{reply}");
    if reply == "ok" {
        Ok(ExitCode::SUCCESS)
    } else {
        Err(UsageError(format!("the refbox refused {}: {reply}", command.wire())).into())
    }
}
