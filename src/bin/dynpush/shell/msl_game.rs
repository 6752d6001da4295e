//! A game's official RefBox logs opened from disk (`dynpush stats`, `dynpush replay`): the
//! event log with each team's worldstate log beside it, or the zip a game's logs came in. The
//! reading itself is the library's (`dynpush::msl_log`); a file that is not such a log is a
//! usage error (exit 2) naming the file and the line.

use std::io::Read;
use std::path::Path;

use anyhow::Context;
use dynpush::msl_log::{EventLog, LogError, WsLog};
use dynpush::proto::Team;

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
}

/// Whether `path` names a game's RefBox logs (`.msl`, or a `.zip` of them) rather than a
/// recording.
pub fn is_game_log(path: &Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("msl") || e.eq_ignore_ascii_case("zip"))
}

/// Reads the event log `path` (its `.A.msl` and `.B.msl` from beside it) or the zip `path`.
pub fn load(path: &Path) -> anyhow::Result<Game> {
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
    })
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
