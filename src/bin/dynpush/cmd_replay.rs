//! `dynpush replay FILE.mcap`: a recording played into the view (pause, step, seek, speed), or
//! with `--rerun ROBOT` a robot's recorded ticks fed to a fresh brain and compared tick for tick.
//! `dynpush replay GAME.msl|GAME.zip`: a real game's official RefBox logs played into the same
//! view (`dynpush::msl_log::view_feed`).

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::Args;
use dynpush::proto::Envelope;
use dynpush::record::catalogue::Kind;
use dynpush::record::rerun::{rerun, Rerun};
use dynpush::record::trace::{BootSpec, TraceBatch};
use dynpush::record::Recording;
use dynpush::view::ViewModel;
use serde_json::{json, Value};

use std::sync::{Arc, Mutex};

use crate::cmd_view::{Served, VIEW_HZ};
use crate::shell::lock;
use crate::shell::shutdown_signal;
use crate::shell::web::FrameFn;

#[derive(Args, Debug)]
pub struct ReplayArgs {
    /// A recording (`.mcap`), or a game's official RefBox logs: the event log
    /// `YYYYMMDD_HHMMSS.msl` (its `.A.msl` and `.B.msl` beside it) or a `.zip` of the three.
    file: PathBuf,
    /// Feed this robot's recorded inputs (e.g. `A2`, or `all`) into a fresh brain and compare its
    /// outputs with the recorded ones, tick for tick; prints `identical` or the first difference.
    #[arg(long, value_name = "ROBOT")]
    rerun: Option<String>,
    /// Where the view is served.
    #[arg(long, default_value = "127.0.0.1:8600")]
    view: String,
    /// Playback speed (the page can change it).
    #[arg(long, default_value_t = 1.0)]
    speed: f64,
    /// Start paused.
    #[arg(long)]
    paused: bool,
    /// Begin this many seconds after the start of the recording or the logs.
    #[arg(long, default_value_t = 0.0, value_parser = crate::shell::args::seconds)]
    start: f64,
    /// Stop when the recording has played to its end (default: wait for SIGINT, for seeking).
    #[arg(long)]
    exit_at_end: bool,
    #[arg(long)]
    json: bool,
}

pub fn run(a: ReplayArgs) -> anyhow::Result<ExitCode> {
    if crate::shell::msl_game::is_game_log(&a.file) {
        if a.rerun.is_some() {
            return Err(crate::UsageError(
                "--rerun needs a recording with traces (.mcap), not RefBox logs".into(),
            )
            .into());
        }
        let game = crate::shell::msl_game::load(&a.file)?;
        let teams: Vec<_> = game.names.iter().map(|(t, _)| *t).zip(&game.logs).collect();
        let (msgs, field) = dynpush::msl_log::view_feed(&game.events, &teams);
        drop(teams);
        let name = game.events_name.clone();
        // The logs themselves are not needed once their messages are made (Water's alone are
        // 86 MB of JSON).
        drop(game);
        eprintln!(
            "{}: {} messages for the view, field {}",
            name,
            msgs.len(),
            field.name
        );
        return serve(msgs, a);
    }
    let rec = Recording::open(&a.file)
        .with_context(|| format!("reading {}", a.file.display()))
        .map_err(|e| crate::UsageError(format!("{e:#}")))?;
    match &a.rerun {
        Some(who) => rerun_robots(&rec, who, a.json),
        None => serve(viewable(&rec), a),
    }
}

fn serve(msgs: Vec<(String, u64, Value)>, a: ReplayArgs) -> anyhow::Result<ExitCode> {
    let rt = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()
        .context("starting the tokio runtime")?;
    rt.block_on(play(msgs, a))
}

/// Each traced robot's boot record and ticks, in the order they were sent.
fn traces(rec: &Recording) -> anyhow::Result<Vec<(String, BootSpec, TraceBatch)>> {
    let mut boots: std::collections::BTreeMap<String, BootSpec> = Default::default();
    let mut batches: std::collections::BTreeMap<String, Vec<Envelope<TraceBatch>>> =
        Default::default();
    for m in &rec.messages {
        let topic = rec.topic(m);
        let Some((team, id)) = dynpush::proto::keys::parse_robot(topic) else {
            continue;
        };
        let name = format!("{team}{id}");
        match Kind::of_key(topic) {
            Some(Kind::Boot) => {
                let e: Envelope<BootSpec> = serde_json::from_slice(&m.data)
                    .with_context(|| format!("{topic}: not a boot record"))?;
                boots.insert(name, e.body);
            }
            Some(Kind::Trace) => {
                let e: Envelope<TraceBatch> = serde_json::from_slice(&m.data)
                    .with_context(|| format!("{topic}: not a trace batch"))?;
                batches.entry(name).or_default().push(e);
            }
            _ => {}
        }
    }
    Ok(boots
        .into_iter()
        .map(|(name, boot)| {
            let mut b = batches.remove(&name).unwrap_or_default();
            b.sort_by_key(|e| e.seq);
            let ticks = b.into_iter().flat_map(|e| e.body.ticks).collect();
            (name, boot, TraceBatch { ticks })
        })
        .collect())
}

fn rerun_robots(rec: &Recording, who: &str, as_json: bool) -> anyhow::Result<ExitCode> {
    let all = traces(rec)?;
    let chosen: Vec<_> = all
        .iter()
        .filter(|(name, _, _)| who == "all" || name.eq_ignore_ascii_case(who))
        .collect();
    if chosen.is_empty() {
        let have: Vec<&str> = all.iter().map(|(n, _, _)| n.as_str()).collect();
        return Err(crate::UsageError(format!(
            "no trace of {who} in the recording (traced: {have:?}; record with `dynpush match --record`)"
        ))
        .into());
    }
    let mut same = true;
    let mut out = Vec::new();
    for (name, boot, trace) in chosen {
        let v = match rerun(boot, &trace.ticks) {
            Ok(r) => {
                same &= matches!(r, Rerun::Identical { .. });
                serde_json::to_value(&r)?
            }
            Err(e) => {
                same = false;
                json!({"verdict": "error", "error": e.to_string()})
            }
        };
        if !as_json {
            match v["verdict"].as_str() {
                Some("identical") => println!("{name}: identical ({} ticks)", v["ticks"]),
                Some("differs") => println!(
                    "{name}: differs at tick {} (t = {} µs), field {}: recorded {}, rerun {}",
                    v["tick"],
                    v["now_us"],
                    v["field"].as_str().unwrap_or("?"),
                    v["recorded"],
                    v["rerun"]
                ),
                _ => println!("{name}: {}", v["error"].as_str().unwrap_or("?")),
            }
        }
        out.push(json!({"robot": name, "result": v}));
    }
    if as_json {
        println!("{}", json!({"file_robots": out, "identical": same}));
    }
    Ok(if same {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

/// The messages the view model uses, parsed once (commands, sensor frames and traces are not
/// drawn, and would make seeking slow).
fn viewable(rec: &Recording) -> Vec<(String, u64, Value)> {
    let mut v: Vec<(String, u64, Value)> = rec
        .messages
        .iter()
        .filter_map(|m| {
            let topic = rec.topic(m);
            match Kind::of_key(topic)? {
                Kind::World | Kind::Referee | Kind::Share | Kind::Plan | Kind::Status => Some((
                    topic.to_owned(),
                    m.log_ns,
                    serde_json::from_slice(&m.data).ok()?,
                )),
                _ => None,
            }
        })
        .collect();
    v.sort_by_key(|(_, t, _)| *t);
    v
}

async fn play(msgs: Vec<(String, u64, Value)>, a: ReplayArgs) -> anyhow::Result<ExitCode> {
    let (start, end) = match (msgs.first(), msgs.last()) {
        (Some(f), Some(l)) => (f.1, l.1),
        _ => return Err(crate::UsageError("nothing to show in this recording".into()).into()),
    };
    let shared = Arc::new(Mutex::new((ViewModel::default(), Value::Null)));
    let frame: FrameFn = {
        let shared = shared.clone();
        Box::new(move |selected| {
            let s = lock(&shared);
            let mut f = s.0.frame(selected);
            f["view"] = s.1.clone();
            f.to_string()
        })
    };
    let mut served = Served::start(&a.view, "replay", frame).await?;
    let (mut next, mut at) = (0usize, start.saturating_add((a.start * 1e9) as u64));
    let (mut paused, mut speed) = (a.paused, a.speed);
    let dt_ns = (1e9 / VIEW_HZ) as u64;
    let mut tick = tokio::time::interval(std::time::Duration::from_secs_f64(1.0 / VIEW_HZ));
    let signal = shutdown_signal();
    tokio::pin!(signal);
    loop {
        tokio::select! {
            _ = tick.tick() => {
                if !paused {
                    at = at.saturating_add((dt_ns as f64 * speed) as u64);
                }
            }
            Some(c) = served.controls.recv() => match c["control"].as_str() {
                Some("pause") => paused = true,
                Some("play") => paused = false,
                Some("speed") => speed = c["speed"].as_f64().unwrap_or(1.0).clamp(0.05, 20.0),
                // One world frame on.
                Some("step") => {
                    paused = true;
                    if let Some(i) = msgs[next..].iter().position(|m| Kind::of_key(&m.0) == Some(Kind::World)) {
                        at = msgs[next + i].1;
                    }
                }
                Some("seek") => {
                    let f = c["fraction"].as_f64().unwrap_or(0.0).clamp(0.0, 1.0);
                    at = start + ((end - start) as f64 * f) as u64;
                    // Back in time: the model is rebuilt from the start.
                    if next > 0 && msgs[next - 1].1 > at {
                        lock(&shared).0 = ViewModel::default();
                        next = 0;
                    }
                }
                _ => {}
            },
            _ = &mut signal => break,
        }
        {
            let mut s = lock(&shared);
            while next < msgs.len() && msgs[next].1 <= at {
                let (k, t, v) = &msgs[next];
                s.0.apply(k, *t, v);
                next += 1;
            }
            s.1 = json!({
                "mode": "replay", "hz": VIEW_HZ, "paused": paused, "speed": speed,
                "at_ns": at.min(end), "start_ns": start, "end_ns": end,
            });
        }
        served.tick();
        if a.exit_at_end && next >= msgs.len() {
            break;
        }
    }
    let mut s = served.summary();
    s.messages = lock(&shared).0.messages;
    println!("{}", serde_json::to_string(&s)?);
    Ok(ExitCode::SUCCESS)
}
