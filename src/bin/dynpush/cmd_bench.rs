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

#[derive(Serialize)]
struct BenchReport {
    machine: Machine,
    world_only_steps_per_s: f64,
    lockstep_steps_per_s: f64,
    realtime_factor: f64,
    simulated_s: f64,
}

#[derive(Serialize)]
struct Machine {
    cpu: String,
    cores: usize,
    os: String,
}

pub fn machine() -> (String, usize, String) {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .map(|l| l.split(':').nth(1).unwrap_or("").trim().to_string())
        })
        .unwrap_or_else(|| "unknown".into());
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    (cpu, cores, std::env::consts::OS.to_string())
}

pub fn run(a: BenchArgs) -> anyhow::Result<ExitCode> {
    let file = ScenarioFile::parse("<bench>", BENCH_SCENARIO)?;
    let mut scn = file.resolve(file.seed);
    scn.duration_s = a.seconds.max(1.0);
    let steps = (scn.duration_s * 1000.0) as u64;

    // The world alone, with the robots' last commands held.
    let mut w: World = dynpush::sim::build_world(&scn);
    let t0 = Instant::now();
    for _ in 0..steps {
        std::hint::black_box(w.step());
    }
    let world_rate = steps as f64 / t0.elapsed().as_secs_f64();

    let t0 = Instant::now();
    let report = Lockstep::run(&scn);
    let wall = t0.elapsed().as_secs_f64();
    let (cpu, cores, os) = machine();
    let r = BenchReport {
        machine: Machine { cpu, cores, os },
        world_only_steps_per_s: world_rate,
        lockstep_steps_per_s: steps as f64 / wall,
        realtime_factor: report.sim_time_s / wall,
        simulated_s: report.sim_time_s,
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
    }
    Ok(ExitCode::SUCCESS)
}
