//! The sim server (`dynpush sim` without `--headless`): the pure world stepped at 1 kHz in real
//! time on its own thread, sensor frames published when they fall due (so the simulated camera
//! latency is real latency on the bus), commands applied as they arrive, ground truth for
//! viewers, and the 100 ms command watchdog.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Duration;

use anyhow::Context;
use dynpush::bus::Rejects;
use dynpush::clock::TeamClock;
use dynpush::clock::{micros_to_s, s_to_micros, Clock, Micros};
use dynpush::lab::{MatchTally, TallyReport};
use dynpush::proto::robot_to_sim::RobotCommand;
use dynpush::proto::{decode, encode, keys, Envelope, Expect, RobotId, Team};
use dynpush::rt::{LoopStats, Pacer};
use dynpush::scenario::Scenario;
use dynpush::sensors::SensorFrame;
use dynpush::sim::{Watchdog, WorldSide};
use dynpush::summary::{PerTeam, SimRobotView, SimSummary};
use serde::Serialize;
use serde_json::json;
use zenoh::qos::CongestionControl;

use crate::shell::zerr;
use crate::shell::{shutdown_signal, ZenohArgs};

pub struct ServerOptions {
    pub scenario: Scenario,
    /// Stop after this much simulated time (`None`: run until a signal).
    pub duration_s: Option<f64>,
    /// Stop this long after the push play's outcome is decided.
    pub end_when_decided_s: Option<f64>,
    pub world_hz: f64,
    pub rt_priority: Option<i32>,
    pub zenoh: ZenohArgs,
    /// Robots whose hardware has a calibration file's imperfections (`sim --imperfect`).
    pub hardware: Vec<dynpush::sim::RobotHardware>,
}

/// One thing for the publisher task to send.
enum Out {
    Vision(usize, Vec<u8>),
    Odometry(usize, Vec<u8>),
    World(Vec<u8>),
}

#[derive(Debug, Clone, Default, Serialize)]
struct SimStatus {
    scenario: String,
    /// The field's dimensions (the view draws it to scale).
    field: Option<dynpush::field::Field>,
    sim_time_s: f64,
    tally: Option<TallyReport>,
    robots: Vec<SimRobotView>,
    world_loop: LoopStats,
    /// World steps that found the inbox held by a command callback and left it for the next
    /// step (a command then acts 1 ms later) rather than wait for the callback.
    inbox_busy: u64,
}

/// What the command callback writes and the sim thread reads each tick.
struct Inbox {
    watchdogs: Vec<Watchdog>,
    commands: Vec<u64>,
    rejects: Rejects,
    /// The referee's latest ball placement, taken at the next step.
    placement: Option<dynpush::geom::Vec2>,
    placements: u64,
}

pub async fn serve(o: ServerOptions) -> anyhow::Result<SimSummary> {
    let scn = o.scenario;
    let session = o.zenoh.open().await?;
    let clock = TeamClock;
    let members: Vec<(Team, RobotId)> = scn.robots.iter().map(|r| (r.team, r.id)).collect();
    let inbox = Arc::new(Mutex::new(Inbox {
        watchdogs: vec![Watchdog::default(); members.len()],
        commands: vec![0; members.len()],
        rejects: Rejects::default(),
        placement: None,
        placements: 0,
    }));
    // The RefBox emulator's placements for restarts (a whole game's automatic referee).
    let place_sub = {
        let inbox = inbox.clone();
        session
            .declare_subscriber(keys::sim_place())
            .callback(move |s| {
                let Ok(mut ib) = inbox.lock() else { return };
                match decode::<dynpush::proto::world::BallPlacement>(
                    &s.payload().to_bytes(),
                    Expect::default(),
                ) {
                    Ok(env) => {
                        ib.placement = Some(dynpush::geom::Vec2::new(env.body.x_m, env.body.y_m));
                        ib.placements += 1;
                    }
                    Err(e) => ib.rejects.count(&e),
                }
            })
            .await
            .map_err(zerr)?
    };
    let cmd_sub = {
        let (inbox, members) = (inbox.clone(), members.clone());
        session
            .declare_subscriber(keys::sim_cmd_all())
            .callback(move |s| {
                let key = s.key_expr().as_str();
                let from_key = keys::parse_robot(key);
                let key_team = from_key.map(|(t, _)| t);
                let key_id = from_key.map(|(_, id)| id);
                let Ok(mut ib) = inbox.lock() else { return };
                match decode::<RobotCommand>(
                    &s.payload().to_bytes(),
                    Expect {
                        team: key_team,
                        now_us: Some(clock.now_us()),
                        key: None,
                    },
                ) {
                    Ok(env) if key_id != Some(env.robot) => ib.rejects.count_kind("key_mismatch"),
                    Ok(env) => match members.iter().position(|&m| m == (env.team, env.robot)) {
                        Some(i) => {
                            ib.watchdogs[i].command_arrived(env.body, clock.now_us());
                            ib.commands[i] += 1;
                        }
                        None => ib.rejects.count_kind("unknown_robot"),
                    },
                    Err(e) => ib.rejects.count(&e),
                }
            })
            .await
            .map_err(zerr)?
    };
    let mut vision_pubs = Vec::new();
    let mut odom_pubs = Vec::new();
    for &(team, id) in &members {
        for (list, key) in [
            (&mut vision_pubs, keys::sim_vision(team, id)),
            (&mut odom_pubs, keys::sim_odom(team, id)),
        ] {
            list.push(
                session
                    .declare_publisher(key)
                    .congestion_control(CongestionControl::Drop)
                    .express(true)
                    .await
                    .map_err(zerr)?,
            );
        }
    }
    let world_pub = session
        .declare_publisher(keys::sim_world())
        .congestion_control(CongestionControl::Drop)
        .await
        .map_err(zerr)?;
    // The world thread only queues (a std channel nobody blocks on) and this task polls it every
    // millisecond: waking a tokio task from the world thread cost the tick most of its time (see
    // `dynpush::rt::LatestSlot`). A frame leaves ≤ 1 ms after it is due; the robots' filters
    // predict from each frame's capture stamp, not its arrival.
    let (out_tx, out_rx) = std::sync::mpsc::channel::<Out>();
    let publisher = tokio::spawn(async move {
        let mut tick = crate::shell::poll_interval();
        loop {
            tick.tick().await;
            loop {
                let _ = match out_rx.try_recv() {
                    Ok(Out::Vision(i, b)) => vision_pubs[i].put(b).await,
                    Ok(Out::Odometry(i, b)) => odom_pubs[i].put(b).await,
                    Ok(Out::World(b)) => world_pub.put(b).await,
                    Err(std::sync::mpsc::TryRecvError::Empty) => break,
                    Err(std::sync::mpsc::TryRecvError::Disconnected) => return,
                };
            }
        }
    });

    let status = Arc::new(Mutex::new(SimStatus {
        scenario: scn.name.clone(),
        field: Some(scn.field),
        ..SimStatus::default()
    }));
    let queryable = session
        .declare_queryable(keys::sim_status())
        .await
        .map_err(zerr)?;
    let status_task = {
        let (status, inbox) = (status.clone(), inbox.clone());
        tokio::spawn(async move {
            while let Ok(q) = queryable.recv_async().await {
                let mut v =
                    serde_json::to_value(&*status.lock().expect("status lock")).unwrap_or_default();
                if let Ok(ib) = inbox.lock() {
                    v["rejected"] = json!(ib.rejects.total());
                    v["rejected_by_kind"] = json!(ib.rejects.by_kind());
                }
                let _ = q.reply(keys::sim_status(), v.to_string()).await;
            }
        })
    };

    let stop = Arc::new(AtomicBool::new(false));
    let world_thread = {
        let (stop, inbox, status) = (stop.clone(), inbox.clone(), status.clone());
        let members = members.clone();
        let scn = scn.clone();
        let hardware = o.hardware.clone();
        let (duration_s, end_when_decided_s, world_hz, rt_priority) = (
            o.duration_s,
            o.end_when_decided_s,
            o.world_hz,
            o.rt_priority,
        );
        std::thread::Builder::new()
            .name("world".into())
            .spawn(move || {
                dynpush::rt::tighten_timer_slack();
                if let Some(p) = rt_priority {
                    if let Err(e) = dynpush::rt::set_realtime_priority(p) {
                        tracing::warn!(priority = p, "world thread stays SCHED_OTHER: {e}");
                    }
                }
                world_loop(WorldLoop {
                    scn,
                    members,
                    inbox,
                    status,
                    out: out_tx,
                    stop,
                    duration_s,
                    end_when_decided_s,
                    world_every: (1000.0 / world_hz.clamp(1.0, 1000.0)).round() as u64,
                    hardware,
                })
            })
            .context("starting the world thread")?
    };
    println!("dynpush sim: ready ({} robots)", members.len());
    let done = {
        let stop = stop.clone();
        tokio::task::spawn_blocking(move || {
            while !stop.load(Ordering::Relaxed) {
                std::thread::sleep(Duration::from_millis(20));
            }
        })
    };
    tokio::select! {
        _ = shutdown_signal() => {}
        _ = done => {}
    }
    stop.store(true, Ordering::Relaxed);
    let end = tokio::task::spawn_blocking(move || world_thread.join())
        .await?
        .map_err(|_| anyhow::anyhow!("the world thread panicked"))?;
    status_task.abort();
    publisher.abort();
    drop(cmd_sub);
    drop(place_sub);
    let _ = session.close().await;
    let ib = inbox
        .lock()
        .map_err(|_| anyhow::anyhow!("inbox lock poisoned"))?;
    let tally = end.tally;
    Ok(SimSummary {
        scenario: scn.name,
        sim_time_s: end.sim_time_s,
        goals: tally.goals,
        push_attempts: tally.push_attempts,
        push_successes: tally.push_successes,
        outcomes: tally.outcomes,
        decisions: tally.decisions,
        play_started_s: tally.play_started_s,
        world_loop: end.loop_stats,
        world_published: end.published,
        rejected: ib.rejects.total(),
        halts: ib.watchdogs.iter().map(|w| w.halts).collect(),
        ball_placements: ib.placements,
        ball: PerTeam {
            a: end.ball[0],
            b: end.ball[1],
        },
    })
}

/// What the world thread hands back when it stops.
struct WorldEnd {
    tally: TallyReport,
    ball: [dynpush::lab::TeamBallFigures; 2],
    loop_stats: LoopStats,
    sim_time_s: f64,
    /// Ground-truth snapshots published.
    published: u64,
}

struct WorldLoop {
    scn: Scenario,
    members: Vec<(Team, RobotId)>,
    inbox: Arc<Mutex<Inbox>>,
    status: Arc<Mutex<SimStatus>>,
    out: std::sync::mpsc::Sender<Out>,
    stop: Arc<AtomicBool>,
    duration_s: Option<f64>,
    end_when_decided_s: Option<f64>,
    world_every: u64,
    hardware: Vec<dynpush::sim::RobotHardware>,
}

/// The world at 1 kHz. World time runs from the team clock's reading at start, so sensor stamps
/// are team time, which every robot's brain also runs on.
fn world_loop(w: WorldLoop) -> WorldEnd {
    let clock = TeamClock;
    let mut side = WorldSide::new(&w.scn).with_view_every(w.world_every);
    for h in &w.hardware {
        if let Some((i, _)) = w.scn.robot(h.team, h.id) {
            side.imperfect(i, h.imperfections.clone());
        }
    }
    let mut tally = MatchTally::new(&w.scn);
    let mut ball_tally = dynpush::lab::BallTally::default();
    // Per robot and per key (vision, odometry), as the envelope's contract says: a receiver
    // counts gaps per key.
    let mut seq = vec![[0u32; 2]; w.members.len()];
    let mut world_seq = 0u32;
    let epoch: Micros = clock.now_us();
    let end_us = w.duration_s.map(|s| (s * 1e6) as Micros);
    let mut decided_at: Option<Micros> = None;
    let mut inbox_busy = 0u64;
    let mut pacer = Pacer::new(Duration::from_millis(1));
    while !w.stop.load(Ordering::Relaxed) {
        pacer.wait();
        let now_wall = clock.now_us();
        let t = side.now_us();
        // A zenoh callback preempted while it holds the inbox would stall the world's step:
        // the step goes on without it and takes the commands at the next one.
        match w.inbox.try_lock() {
            Ok(mut ib) => {
                if let Some(p) = ib.placement.take() {
                    side.world.place_ball(p);
                }
                for (i, wd) in ib.watchdogs.iter_mut().enumerate() {
                    let cmd = wd.command(now_wall);
                    if cmd.vx_mps != 0.0 || cmd.vy_mps != 0.0 || cmd.omega_radps != 0.0 {
                        tally.robot_moved(micros_to_s(t));
                    }
                    side.world.set_command(i, cmd);
                }
            }
            Err(std::sync::TryLockError::WouldBlock) => inbox_busy += 1,
            Err(std::sync::TryLockError::Poisoned(_)) => {}
        }
        let events = side.step();
        tally.observe(&events);
        // The sim does not hear the referee: possession counts while the ball is in play.
        ball_tally.observe(&side.world, &events, side.world.ball.in_play, 1e-3);
        // Frames due now go out in delivery order, stamped in team time.
        while let Some(d) = side.pop_due(t) {
            let (team, id) = w.members[d.robot];
            // The envelope says when the frame left (for the bus latency); the frame itself
            // when it was captured, in world time.
            let stamp = clock.now_us();
            let s = &mut seq[d.robot][usize::from(matches!(d.frame, SensorFrame::Odometry(_)))];
            *s = s.wrapping_add(1);
            let msg = match d.frame {
                SensorFrame::Vision(mut f) => {
                    f.capture_us += epoch;
                    Out::Vision(d.robot, encode(&Envelope::new(team, id, *s, stamp, f)))
                }
                SensorFrame::Odometry(mut f) => {
                    f.stamp_us += epoch;
                    Out::Odometry(d.robot, encode(&Envelope::new(team, id, *s, stamp, f)))
                }
            };
            let _ = w.out.send(msg);
        }
        let k = pacer.ticks();
        if side.referee_looks() {
            // The referee's view is the ground truth everyone gets (the RefBox emulator's
            // automatic referee looks at each).
            let mut snap = side.referee_view();
            snap.t_us += epoch;
            world_seq = world_seq.wrapping_add(1);
            let _ = w.out.send(Out::World(encode(&Envelope::new(
                Team::A,
                0,
                world_seq,
                epoch + t,
                snap,
            ))));
        }
        if k % 50 == 0 {
            if let (Ok(mut st), Ok(ib)) = (w.status.try_lock(), w.inbox.try_lock()) {
                st.sim_time_s = micros_to_s(side.now_us());
                st.tally = Some(tally.report());
                st.inbox_busy = inbox_busy;
                if k % 500 == 0 {
                    // Sorting the loop's samples costs; twice a second is plenty.
                    st.world_loop = pacer.stats();
                }
                st.robots = w
                    .members
                    .iter()
                    .enumerate()
                    .map(|(i, (team, id))| SimRobotView {
                        name: format!("{team}{id}"),
                        halted: ib.watchdogs[i].halted,
                        halts: ib.watchdogs[i].halts,
                        silence_ms: ib.watchdogs[i]
                            .silence_us(now_wall)
                            .map(|s| s as f64 * 1e-3),
                        commands: ib.commands[i],
                    })
                    .collect();
            }
        }
        let now = side.now_us();
        if tally.decided() && decided_at.is_none() {
            decided_at = Some(now);
        }
        let after_decided = match (decided_at, w.end_when_decided_s) {
            (Some(at), Some(s)) => now >= at + s_to_micros(s),
            _ => false,
        };
        if end_us.is_some_and(|e| now >= e) || after_decided {
            w.stop.store(true, Ordering::Relaxed);
        }
    }
    let ball = &side.world.ball;
    let moving = ball.vel.norm() > 0.05 && ball.in_play;
    let sim_time_s = micros_to_s(side.now_us());
    tally.finish(moving, sim_time_s);
    WorldEnd {
        tally: tally.report(),
        ball: ball_tally.report(),
        loop_stats: pacer.stats(),
        sim_time_s,
        published: u64::from(world_seq),
    }
}
