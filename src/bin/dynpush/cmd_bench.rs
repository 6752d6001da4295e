//! `dynpush bench`: figures for README, printed with the machine they came from.

use std::process::ExitCode;
use std::time::Instant;

use crate::shell::args;
use clap::Args;
use dynpush::scenario::ScenarioFile;
use dynpush::sim::Lockstep;
use dynpush::world::World;
use serde::Serialize;

#[derive(Args)]
pub struct BenchArgs {
    /// Simulated seconds per measurement.
    #[arg(long, default_value_t = 20.0, value_parser = args::duration_s)]
    seconds: f64,
    #[arg(long)]
    json: bool,
}

/// The 2-robot scenario the real-time factor is measured on: a kicker passes to a robot that
/// drives across; both brains, all sensors, noise on.
const BENCH_SCENARIO: &str = r#"
name = "bench-two-robots"
duration_s = 20.0
seed = 1
[ball]
pos = [0.0, -2.0]
[[robot]]
team = "A"
id = 1
role = "kick"
pose = [0.0, -3.0, 1.5708]
target = [3.0, 3.0]
speed = 4.0
[[robot]]
team = "A"
id = 2
role = "goto"
pose = [-3.0, 0.0, 0.0]
target = [3.0, 2.0, 1.5708]
[[obstacle]]
pos = [1.0, 1.0]
"#;

/// The push play's drill (report chapter 3): passer and pusher, the brains the lab runs.
const PUSH_SCENARIO: &str = include_str!("../../../deploy/scenarios/push-no-obstacles.toml");

/// The whole-game scenario (issue 12): ten brains, two teams, refereed.
const MATCH_SCENARIO: &str = include_str!("../../../deploy/scenarios/match-5v5.toml");

#[derive(Serialize)]
struct BenchReport {
    machine: dynpush::summary::MachineInfo,
    world_only_steps_per_s: f64,
    lockstep_steps_per_s: f64,
    realtime_factor: f64,
    simulated_s: f64,
    /// The push play's two brains in lockstep, beside the world alone on the same scenario.
    push_play: Lockstep2,
    /// Each brain's tick, wall-clock µs (p50, p99, max), by role, over both runs.
    brain_tick_us: Vec<RoleCost>,
    /// The motion loop's snapshot of each brain (status, team view, plan view), built every
    /// `SNAPSHOT_EVERY` ticks inside a tick in the daemon: wall-clock µs by role.
    snapshot_us: Vec<RoleCost>,
    /// A headless 5v5 game (dynpush against itself), every tick filed under the team role the
    /// robot played then.
    game: GameBench,
}

#[derive(Serialize)]
struct GameBench {
    half_s: f64,
    /// Ten brains, world and referee in lockstep: sim seconds per wall second, on one core (the
    /// best of `ROUNDS - 1` untimed games).
    realtime_factor: f64,
    /// The game's world alone (its ten robots and the ball, no brains, no sensors, no
    /// referee) stepped as long, in the same run: what the brains cost beside it.
    world_only_realtime_factor: f64,
    brain_tick_us: Vec<RoleCost>,
}

#[derive(Serialize)]
struct Lockstep2 {
    world_only_steps_per_s: f64,
    lockstep_steps_per_s: f64,
    /// Lockstep over world-only, the ratio issue 14 asks to raise to 30 %.
    ratio: f64,
}

#[derive(Serialize)]
struct RoleCost {
    scenario: &'static str,
    role: String,
    #[serde(flatten)]
    us: dynpush::rt::Summary,
}

/// Runs of each kind; the last lockstep run times the brains and is not counted in the rate.
const ROUNDS: usize = 4;

/// World-only and lockstep steps/s, each brain's tick cost and its snapshot's, by role.
type Measured = (f64, f64, Vec<RoleCost>, Vec<RoleCost>);

/// One figure per brain, named by its role.
fn by_role(name: &'static str, us: &[dynpush::rt::Percentiles], ls: &Lockstep) -> Vec<RoleCost> {
    us.iter()
        .zip(&ls.brains)
        .map(|(c, b)| RoleCost {
            scenario: name,
            role: b.role().name().to_string(),
            us: c.summary(),
        })
        .collect()
}

/// World alone, then world + sensors + brains in lockstep, on `scn` for its duration; then a
/// last lockstep run timing the brains' ticks and the motion loop's snapshots of them.
fn measure(scn: &dynpush::scenario::Scenario, name: &'static str) -> Measured {
    let steps = (scn.duration_s * 1000.0) as u64;
    // Each rate is the best of `ROUNDS` runs, the two kinds taken in turn: on a shared VM a
    // single run of either may meet the neighbours' load, and the ratio of two such runs then
    // says more about them than about us.
    let (mut world_rate, mut lockstep_rate) = (0.0f64, 0.0f64);
    for round in 0..ROUNDS {
        let mut w: World = dynpush::sim::build_world(scn);
        let t0 = Instant::now();
        for _ in 0..steps {
            std::hint::black_box(w.step());
        }
        world_rate = world_rate.max(steps as f64 / t0.elapsed().as_secs_f64());
        if round + 1 < ROUNDS {
            let mut ls = Lockstep::new(scn);
            let t0 = Instant::now();
            for _ in 0..steps {
                std::hint::black_box(ls.step());
            }
            lockstep_rate = lockstep_rate.max(steps as f64 / t0.elapsed().as_secs_f64());
        }
    }
    // Timing costs a little itself: this run is not in the rate.
    let mut ls = Lockstep::new(scn);
    ls.time_brains();
    let mut snaps = vec![dynpush::rt::Percentiles::new(1 << 12); ls.brains.len()];
    for k in 0..steps {
        std::hint::black_box(ls.step());
        if k % dynpush::motion_loop::SNAPSHOT_EVERY == 0 {
            let now = ls.now_us();
            for (b, p) in ls.brains.iter().zip(&mut snaps) {
                let t = Instant::now();
                std::hint::black_box(dynpush::motion_loop::snapshot(
                    b,
                    now,
                    Default::default(),
                    Default::default(),
                ));
                p.add(t.elapsed().as_secs_f64() * 1e6);
            }
        }
    }
    let ticks = by_role(name, ls.brain_cost_us.as_deref().unwrap_or_default(), &ls);
    (world_rate, lockstep_rate, ticks, by_role(name, &snaps, &ls))
}

/// One game of 2 × `half_s` (dynpush both sides, the scenario's seed), its brains timed.
fn measure_game(half_s: f64) -> anyhow::Result<GameBench> {
    use dynpush::lab::{play_game_watched, GameOptions};
    let file = ScenarioFile::parse("match-5v5", MATCH_SCENARIO)?;
    let scn = file.resolve(file.seed);
    let opts = GameOptions {
        half_s,
        teams: [dynpush::config::TeamSetup::default(); 2],
        faults: Default::default(),
    };
    // As for the small scenarios: the best of `ROUNDS` untimed games, the world alone taken in
    // turn, then one more game with its brains timed (timing costs a little itself).
    let (mut game_rate, mut world_rate) = (0.0f64, 0.0f64);
    for _ in 0..ROUNDS - 1 {
        let t0 = Instant::now();
        let report = dynpush::lab::play_game(&scn, &opts);
        game_rate = game_rate.max(report.sim_time_s / t0.elapsed().as_secs_f64());
        let mut w: World = dynpush::sim::build_world(&scn);
        let steps = (report.sim_time_s * 1000.0) as u64;
        let t0 = Instant::now();
        for _ in 0..steps {
            std::hint::black_box(w.step());
        }
        world_rate = world_rate.max(steps as f64 / 1000.0 / t0.elapsed().as_secs_f64());
    }
    let mut by_role: std::collections::BTreeMap<&'static str, dynpush::rt::Percentiles> =
        Default::default();
    play_game_watched(&scn, &opts, |ls, _| {
        if ls.brain_cost_us.is_none() {
            ls.time_brains();
            return;
        }
        for (b, us) in ls.brains.iter().zip(&ls.last_brain_us) {
            by_role
                .entry(b.role_now())
                .or_insert_with(|| dynpush::rt::Percentiles::new(1 << 16))
                .add(*us);
        }
    });
    Ok(GameBench {
        half_s,
        realtime_factor: game_rate,
        world_only_realtime_factor: world_rate,
        brain_tick_us: by_role
            .into_iter()
            .map(|(role, p)| RoleCost {
                scenario: "5v5 game",
                role: role.to_string(),
                us: p.summary(),
            })
            .collect(),
    })
}

pub fn run(a: BenchArgs) -> anyhow::Result<ExitCode> {
    let file = ScenarioFile::parse("<bench>", BENCH_SCENARIO)?;
    let mut scn = file.resolve(file.seed);
    scn.duration_s = a.seconds.max(1.0);
    let (world_rate, lockstep_rate, mut costs, mut snapshot_us) = measure(&scn, "kick + goto");
    let push_file = ScenarioFile::parse("push-no-obstacles", PUSH_SCENARIO)?;
    let mut push = push_file.resolve(push_file.seed);
    push.duration_s = a.seconds.max(1.0);
    let (push_world, push_lockstep, push_costs, push_snaps) = measure(&push, "push play");
    costs.extend(push_costs);
    snapshot_us.extend(push_snaps);
    let r = BenchReport {
        machine: dynpush::summary::MachineInfo::this(),
        world_only_steps_per_s: world_rate,
        lockstep_steps_per_s: lockstep_rate,
        realtime_factor: lockstep_rate / 1000.0,
        simulated_s: scn.duration_s,
        push_play: Lockstep2 {
            world_only_steps_per_s: push_world,
            lockstep_steps_per_s: push_lockstep,
            ratio: push_lockstep / push_world,
        },
        brain_tick_us: costs,
        snapshot_us,
        game: measure_game(a.seconds.max(1.0))?,
    };
    if a.json {
        println!("{}", serde_json::to_string_pretty(&r)?);
    } else {
        println!(
            "machine: {} ({} cores, {})",
            r.machine.cpu, r.machine.cores, r.machine.os
        );
        println!(
            "world only (2 robots, 1 obstacle): {:.0} steps/s",
            r.world_only_steps_per_s
        );
        println!(
            "lockstep, 2 brains + sensors:      {:.0} steps/s = {:.0}× real time",
            r.lockstep_steps_per_s, r.realtime_factor
        );
        let p = &r.push_play;
        println!(
            "push play (passer + pusher): world only {:.0} steps/s, lockstep {:.0} steps/s = {:.1} % of it",
            p.world_only_steps_per_s,
            p.lockstep_steps_per_s,
            100.0 * p.ratio
        );
        for c in &r.brain_tick_us {
            println!(
                "  brain tick, {} / {}: p50 {:.1} µs, p99 {:.1} µs, max {:.0} µs",
                c.scenario, c.role, c.us.p50, c.us.p99, c.us.max
            );
        }
        let g = &r.game;
        println!(
            "5v5 game (2 × {:.0} s, ten brains, refereed): {:.1}× real time on one core; its world alone {:.0}×",
            g.half_s, g.realtime_factor, g.world_only_realtime_factor
        );
        for c in &g.brain_tick_us {
            println!(
                "  brain tick, {} / {}: p50 {:.1} µs, p99 {:.1} µs, max {:.0} µs",
                c.scenario, c.role, c.us.p50, c.us.p99, c.us.max
            );
        }
        for c in &r.snapshot_us {
            println!(
                "  motion-loop snapshot, {} / {}: p50 {:.1} µs, p99 {:.1} µs, max {:.0} µs",
                c.scenario, c.role, c.us.p50, c.us.p99, c.us.max
            );
        }
    }
    Ok(ExitCode::SUCCESS)
}
