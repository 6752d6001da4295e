//! `dynpush stats`: one set of game statistics from the official MSL RefBox's logs of a game
//! (`dynpush::msl_log`): the event log, with each team's worldstate log beside it, or the zip
//! the RefBox's logs of a game came in.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Context;
use clap::Args;
use dynpush::msl_log::{EventLog, GameFlow, GameStats, LogError, WsLog};

use crate::UsageError;

#[derive(Args, Debug)]
pub struct StatsArgs {
    /// The game's RefBox event log `YYYYMMDD_HHMMSS.msl` (its `.A.msl` and `.B.msl` are read
    /// from beside it), or a zip holding the three.
    game: PathBuf,
    /// Print the statistics as JSON.
    #[arg(long)]
    json: bool,
}

/// The three files' bytes: the event log and the worldstate logs found (A, then B).
struct GameFiles {
    events: (String, Vec<u8>),
    worldstates: Vec<(String, Vec<u8>)>,
}

pub fn run(a: StatsArgs) -> anyhow::Result<ExitCode> {
    let files = if a
        .game
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("zip"))
    {
        from_zip(&a.game)?
    } else {
        beside(&a.game)?
    };
    let usage = |name: &str, e: LogError| anyhow::Error::new(UsageError(format!("{name}: {e}")));
    let events = EventLog::parse(&files.events.1).map_err(|e| usage(&files.events.0, e))?;
    let mut teams = Vec::new();
    for (name, bytes) in &files.worldstates {
        teams.push(WsLog::parse(bytes).map_err(|e| usage(name, e))?);
    }
    let stats = GameStats::of(GameFlow::of(&events), events.oddities.clone(), &teams);
    if a.json {
        println!("{}", serde_json::to_string_pretty(&stats)?);
    } else {
        print_stats(&files, &stats);
    }
    Ok(ExitCode::SUCCESS)
}

fn beside(path: &Path) -> anyhow::Result<GameFiles> {
    let read = |p: &Path| std::fs::read(p).with_context(|| format!("reading {}", p.display()));
    let events = (path.display().to_string(), read(path)?);
    let stem = path.with_extension("");
    let mut worldstates = Vec::new();
    for side in ["A", "B"] {
        let p = stem.with_extension(format!("{side}.msl"));
        if p.exists() {
            worldstates.push((p.display().to_string(), read(&p)?));
        }
    }
    Ok(GameFiles {
        events,
        worldstates,
    })
}

/// The event log is the zip's `*.msl` that is not a team's (`*.A.msl`, `*.B.msl`).
fn from_zip(path: &Path) -> anyhow::Result<GameFiles> {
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
        let lower = name.to_ascii_lowercase();
        if !lower.ends_with(".msl") || entry.is_dir() {
            continue;
        }
        let mut bytes = Vec::new();
        entry
            .read_to_end(&mut bytes)
            .with_context(|| format!("unzipping {name} from {}", path.display()))?;
        let label = format!("{}:{name}", path.display());
        if lower.ends_with(".a.msl") || lower.ends_with(".b.msl") {
            worldstates.push((label, bytes));
        } else {
            events = Some((label, bytes));
        }
    }
    worldstates.sort_by(|a, b| a.0.cmp(&b.0));
    let events = events.ok_or_else(|| {
        anyhow::Error::new(UsageError(format!(
            "{}: no RefBox event log (`YYYYMMDD_HHMMSS.msl`) in it",
            path.display()
        )))
    })?;
    Ok(GameFiles {
        events,
        worldstates,
    })
}

fn print_stats(files: &GameFiles, s: &GameStats) {
    let f = &s.flow;
    println!("{}", files.events.0);
    println!(
        "  in play {:.0} s of {:.0} s ({:.0} %); shoot-out kicks {:.0} s",
        f.in_play_s,
        f.span_s,
        100.0 * f.in_play_s / f.span_s.max(1e-9),
        f.shootout_s
    );
    println!(
        "  goals {}–{} ({:.2} a minute in play); restarts {:.2} a minute in play; cards {}–{}",
        f.goals[0], f.goals[1], s.goals_per_min, s.restarts_per_min, f.cards[0], f.cards[1]
    );
    let restarts: Vec<String> = f
        .restarts
        .iter()
        .map(|(k, r)| format!("{k} {}–{}", r[0], r[1]))
        .collect();
    println!("  restarts (A–B): {}", restarts.join(", "));
    print_oddities("  event log", &s.oddities);
    for (t, (name, _)) in s.teams.iter().zip(&files.worldstates) {
        println!("{name} ({})", t.team_name);
        println!(
            "  {} frames, {:.1} a second, {} gaps over 1 s (longest {:.1} s)",
            t.frames, t.rate_hz, t.gaps, t.longest_gap_s
        );
        let row = |what: &str, v: &dynpush::msl_log::Spread| {
            println!(
                "  {what}: p50 {:.2}, p90 {:.2}, p99 {:.2}, max {:.2} ({} samples)",
                v.p50, v.p90, v.p99, v.max, v.samples
            )
        };
        row("speed, reported (m/s)", &t.speed_reported_mps);
        row("speed, from poses (m/s)", &t.speed_from_poses_mps);
        row("acceleration, reported (m/s²)", &t.accel_reported_mps2);
        row("acceleration, from poses (m/s²)", &t.accel_from_poses_mps2);
        let dist: Vec<String> = t
            .distance_m
            .iter()
            .map(|(id, d)| format!("{id}: {d:.0} m"))
            .collect();
        println!("  distance in play: {}", dist.join(", "));
        println!(
            "  ball engaged {:.0} s of play; {} pose jumps left out",
            t.ball_engaged_s, t.pose_jumps
        );
        print_oddities("  its log", &t.oddities);
    }
}

fn print_oddities(what: &str, o: &dynpush::msl_log::Oddities) {
    if o.is_empty() {
        println!("{what}: nothing odd");
        return;
    }
    let all: Vec<String> = o.iter().map(|(k, n)| format!("{k} {n}")).collect();
    println!("{what}: {}", all.join(", "));
}
