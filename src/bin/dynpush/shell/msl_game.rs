//! A game's official RefBox logs opened from disk (`dynpush stats`, `dynpush replay`): the
//! event log with each team's worldstate log beside it, or the zip a game's logs came in; or a
//! simulated game's as the RefBox would have written them, from a recording (`.mcap`: the
//! referee's commands and the worldstates the base stations sent) or a lab report (`EVAL.json`
//! of `eval --match`: every game's commands, one after another). The reading itself is the
//! library's (`dynpush::msl_log`); a file that is not such a log is a usage error (exit 2)
//! naming the file and the line.

use std::io::Read;
use std::path::Path;

use anyhow::Context;
use dynpush::msl_log::{event_log_of, ws_log_of, EventLog, LogError, TeamMotion, WsLog};
use dynpush::proto::refbox::Command;
use dynpush::proto::{keys, Team};

use crate::UsageError;

/// A game's logs, read.
pub struct Game {
    /// The event log's name (a path, or `zip:entry`).
    pub events_name: String,
    pub events: EventLog,
    /// Each worldstate log found: its team (by the file's `.A.msl` / `.B.msl`) and name, in
    /// the order of `logs`.
    pub names: Vec<(Team, String)>,
    pub logs: Vec<WsLog>,
    /// A lab report's motion per setup, summed over its games (name, setup, motion): the
    /// worldstate logs' figures without the logs.
    pub motions: Vec<(String, String, TeamMotion)>,
}

/// Whether `path` names a game's RefBox logs (`.msl`, or a `.zip` of them) rather than a
/// recording.
pub fn is_game_log(path: &Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("msl") || e.eq_ignore_ascii_case("zip"))
}

/// Reads the event log `path` (its `.A.msl` and `.B.msl` from beside it), the zip `path`, a
/// recording or a lab report.
pub fn load(path: &Path) -> anyhow::Result<Game> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("mcap") => return from_recording(path),
        Some("json") => return from_report(path),
        _ => {}
    }
    let (events, worldstates) = if path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("zip"))
    {
        from_zip(path)?
    } else {
        beside(path)?
    };
    let usage = |name: &str, e: LogError| anyhow::Error::new(UsageError(format!("{name}: {e}")));
    let parsed = EventLog::parse(&events.1).map_err(|e| usage(&events.0, e))?;
    let mut names = Vec::new();
    let mut logs = Vec::new();
    for (team, name, bytes) in worldstates {
        logs.push(WsLog::parse(&bytes).map_err(|e| usage(&name, e))?);
        names.push((team, name));
    }
    Ok(Game {
        events_name: events.0,
        events: parsed,
        names,
        logs,
        motions: Vec::new(),
    })
}

/// A lab report's games laid end to end on one clock (from an arbitrary epoch the event log's
/// ten-digit stamps can hold).
const REPORT_EPOCH_MS: u64 = 1_700_000_000_000;

fn bad(path: &Path, why: impl std::fmt::Display) -> anyhow::Error {
    anyhow::Error::new(UsageError(format!("{}: {why}", path.display())))
}

fn command_named(name: &str) -> Option<Command> {
    serde_json::from_value(serde_json::Value::String(name.to_string())).ok()
}

/// The team a referee frame on team A's channel is for: a team's command is ours (`for_us`) or
/// theirs; a both-teams command is nobody's.
fn team_for(command: Command, for_us: bool, channel: Team) -> Option<Team> {
    command
        .is_team_specific()
        .then(|| if for_us { channel } else { channel.other() })
}

fn from_recording(path: &Path) -> anyhow::Result<Game> {
    use dynpush::record::catalogue::Kind;
    let rec = dynpush::record::Recording::open(path).map_err(|e| bad(path, e))?;
    let mut commands = Vec::new();
    let mut worldstates: [Vec<(u64, serde_json::Value)>; 2] = Default::default();
    // Both base stations relay every command: one channel is read (A's, else B's).
    let referee_a = keys::team_referee(Team::A);
    let channel = if rec.messages.iter().any(|m| rec.topic(m) == referee_a) {
        Team::A
    } else {
        Team::B
    };
    let referee = keys::team_referee(channel);
    let worldstate_keys = [Team::A, Team::B].map(keys::team_worldstate);
    for m in &rec.messages {
        let topic = rec.topic(m);
        let t_ms = m.log_ns / 1_000_000;
        match Kind::of_key(topic) {
            Some(Kind::Referee) if topic == referee => {
                let Ok(v) = serde_json::from_slice::<serde_json::Value>(&m.data) else {
                    continue;
                };
                let body = &v["body"];
                let Some(command) = body["command"].as_str().and_then(command_named) else {
                    continue;
                };
                let for_us = body["for_us"].as_bool().unwrap_or(false);
                commands.push((t_ms, command, team_for(command, for_us, channel)));
            }
            Some(Kind::Worldstate) => {
                let Some(side) = worldstate_keys.iter().position(|k| k == topic) else {
                    continue;
                };
                if let Ok(v) = serde_json::from_slice(&m.data) {
                    worldstates[side].push((t_ms, v));
                }
            }
            _ => {}
        }
    }
    let usage = |e: LogError| bad(path, format!("{e}"));
    let events = event_log_of(&commands).map_err(|_| {
        bad(
            path,
            "no referee command in this recording: nothing to count",
        )
    })?;
    let (mut names, mut logs) = (Vec::new(), Vec::new());
    for (team, frames) in [Team::A, Team::B].into_iter().zip(&worldstates) {
        if frames.is_empty() {
            continue;
        }
        let frames: Vec<(u64, &serde_json::Value)> = frames.iter().map(|(t, v)| (*t, v)).collect();
        logs.push(ws_log_of(&format!("dynpush {team}"), &frames).map_err(usage)?);
        names.push((
            team,
            format!("{}:{}", path.display(), keys::team_worldstate(team)),
        ));
    }
    Ok(Game {
        events_name: format!("{} (the referee's commands)", path.display()),
        events,
        names,
        logs,
        motions: Vec::new(),
    })
}

/// `eval --match`'s report: every game's commands, each game after the one before.
fn from_report(path: &Path) -> anyhow::Result<Game> {
    let text = std::fs::read(path).with_context(|| format!("reading {}", path.display()))?;
    let report: serde_json::Value =
        serde_json::from_slice(&text).map_err(|e| bad(path, format!("not JSON: {e}")))?;
    let games = report["games"]
        .as_array()
        .filter(|g| g.iter().all(|g| g["commands"].is_array()))
        .ok_or_else(|| {
            bad(
                path,
                "not a report of `dynpush eval --match` (no games with commands)",
            )
        })?;
    let mut commands = Vec::new();
    let mut offset_ms = REPORT_EPOCH_MS;
    for g in games {
        for c in g["commands"].as_array().into_iter().flatten() {
            let (Some(command), Some(t_s)) = (
                c["command"].as_str().and_then(command_named),
                c["t_s"].as_f64(),
            ) else {
                continue;
            };
            let team = c["team"].as_str().and_then(Team::parse);
            commands.push((
                offset_ms + (t_s.max(0.0) * 1000.0).round() as u64,
                command,
                team,
            ));
        }
        offset_ms += (g["sim_time_s"].as_f64().unwrap_or(0.0).max(0.0) * 1000.0).round() as u64 + 1;
    }
    let events = event_log_of(&commands)
        .map_err(|_| bad(path, "no referee command in this report: nothing to count"))?;
    Ok(Game {
        events_name: format!(
            "{} ({} games, one after another)",
            path.display(),
            games.len()
        ),
        events,
        names: Vec::new(),
        logs: Vec::new(),
        motions: motions_of(&report, games).map_err(|e| bad(path, e))?,
    })
}

/// Each setup's motion summed over the report's games (setup 1 is team A in even games, B in
/// odd ones); none when the report's games do not carry it.
fn motions_of(
    report: &serde_json::Value,
    games: &[serde_json::Value],
) -> Result<Vec<(String, String, TeamMotion)>, String> {
    if games.is_empty() || games.iter().any(|g| g.get("motion").is_none()) {
        return Ok(Vec::new());
    }
    let mut sums = [TeamMotion::default(), TeamMotion::default()];
    for (i, g) in games.iter().enumerate() {
        let m: [TeamMotion; 2] = serde_json::from_value(g["motion"].clone())
            .map_err(|e| format!("game {i}'s motion: {e}"))?;
        let swap = usize::from(dynpush::lab::swapped(i as u64));
        for (s, sum) in sums.iter_mut().enumerate() {
            sum.merge(&m[s ^ swap])
                .map_err(|e| format!("game {i}: {e}"))?;
        }
    }
    Ok(["a", "b"]
        .into_iter()
        .zip(sums)
        .enumerate()
        .map(|(k, (key, m))| {
            let setup = report[key]["setup"].as_str().unwrap_or("?").to_string();
            (
                format!("setup {} of {} games", k + 1, games.len()),
                setup,
                m,
            )
        })
        .collect())
}

type Named = (String, Vec<u8>);
type Worldstates = Vec<(Team, String, Vec<u8>)>;

/// The team a worldstate log's name gives (`….A.msl`, `….B.msl`).
fn team_of(name: &str) -> Option<Team> {
    let lower = name.to_ascii_lowercase();
    if lower.ends_with(".a.msl") {
        Some(Team::A)
    } else if lower.ends_with(".b.msl") {
        Some(Team::B)
    } else {
        None
    }
}

fn beside(path: &Path) -> anyhow::Result<(Named, Worldstates)> {
    let read = |p: &Path| std::fs::read(p).with_context(|| format!("reading {}", p.display()));
    let events = (path.display().to_string(), read(path)?);
    let stem = path.with_extension("");
    let mut worldstates = Vec::new();
    for team in [Team::A, Team::B] {
        let p = stem.with_extension(format!("{team}.msl"));
        if p.exists() {
            worldstates.push((team, p.display().to_string(), read(&p)?));
        }
    }
    Ok((events, worldstates))
}

/// The event log is the zip's `*.msl` that is not a team's (`*.A.msl`, `*.B.msl`).
fn from_zip(path: &Path) -> anyhow::Result<(Named, Worldstates)> {
    let file = std::fs::File::open(path).with_context(|| format!("reading {}", path.display()))?;
    let mut zip = zip::ZipArchive::new(file).map_err(|e| {
        anyhow::Error::new(UsageError(format!(
            "{}: not a zip archive: {e}",
            path.display()
        )))
    })?;
    let mut events = None;
    let mut worldstates = Vec::new();
    for i in 0..zip.len() {
        let mut entry = zip.by_index(i)?;
        let name = entry.name().to_string();
        if !name.to_ascii_lowercase().ends_with(".msl") || entry.is_dir() {
            continue;
        }
        let mut bytes = Vec::new();
        entry
            .read_to_end(&mut bytes)
            .with_context(|| format!("unzipping {name} from {}", path.display()))?;
        let label = format!("{}:{name}", path.display());
        match team_of(&name) {
            Some(team) => worldstates.push((team, label, bytes)),
            None => events = Some((label, bytes)),
        }
    }
    worldstates.sort_by_key(|w| w.0);
    let events = events.ok_or_else(|| {
        anyhow::Error::new(UsageError(format!(
            "{}: no RefBox event log (`YYYYMMDD_HHMMSS.msl`) in it",
            path.display()
        )))
    })?;
    Ok((events, worldstates))
}
