//! `dynpush stats`: one set of game statistics from the official MSL RefBox's logs of a game
//! (`dynpush::msl_log`): the event log, with each team's worldstate log beside it, or the zip
//! the RefBox's logs of a game came in; and of a simulated game's recording or a lab report, as
//! the RefBox would have logged them (`shell::msl_game`).

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;
use dynpush::msl_log::{GameFlow, GameStats, TeamStats};

use crate::shell::msl_game::Game;

#[derive(Args, Debug)]
pub struct StatsArgs {
    /// The game's RefBox event log `YYYYMMDD_HHMMSS.msl` (its `.A.msl` and `.B.msl` are read
    /// from beside it), a zip holding the three, a recording (`.mcap`) of a game, or the JSON
    /// report of `dynpush eval --match` (its games one after another).
    game: PathBuf,
    /// Print the statistics as JSON.
    #[arg(long)]
    json: bool,
}

pub fn run(a: StatsArgs) -> anyhow::Result<ExitCode> {
    let game = crate::shell::msl_game::load(&a.game)?;
    let mut stats = GameStats::of(
        GameFlow::of(&game.events),
        game.events.oddities.clone(),
        &game.logs,
    );
    for (_, setup, m) in &game.motions {
        let mut t = TeamStats {
            team_name: setup.clone(),
            ..TeamStats::default()
        };
        t.fill_motion(m);
        stats.teams.push(t);
    }
    if a.json {
        println!("{}", serde_json::to_string_pretty(&stats)?);
    } else {
        print_stats(&game, &stats);
    }
    Ok(ExitCode::SUCCESS)
}

fn print_stats(game: &Game, s: &GameStats) {
    let f = &s.flow;
    println!("{}", game.events_name);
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
    let names = (game.names.iter().map(|(_, n)| n)).chain(game.motions.iter().map(|(n, _, _)| n));
    for (t, name) in s.teams.iter().zip(names) {
        println!("{name} ({})", t.team_name);
        // A lab report keeps its games' motion, not their frames.
        if t.frames > 0 {
            println!(
                "  {} frames, {:.1} a second, {} gaps over 1 s (longest {:.1} s)",
                t.frames, t.rate_hz, t.gaps, t.longest_gap_s
            );
        }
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
