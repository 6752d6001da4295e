//! A lab trial as an MCAP recording (`dynpush eval --record-failures DIR`): the trial run again
//! from its seed (the lab is deterministic, so it is the same trial), its ground truth, every
//! robot's shares and plans written as the live bus would carry them, so `dynpush replay` and
//! Foxglove show exactly why a push went wide.

use std::io::Write;

use dynpush_proto::{encode, keys, Envelope, Team};
use serde_json::json;

use super::trial::{run_trial_observed, TrialObserver, TrialResult};
use crate::record::{McapStats, Recorder};
use crate::scenario::{Scenario, ScenarioFile};
use crate::sim::{Lockstep, RunOptions};

/// Plans every 100 ms (the daemon's 10 Hz); ground truth as the sim server publishes it (the
/// referee's view, 100 Hz).
const PLAN_EVERY: u64 = 100;

struct McapObserver<W: Write> {
    rec: Recorder<W>,
    seq: u32,
    share_seq: Vec<u32>,
    /// The first write error; the trial runs on regardless and the error is returned after.
    error: Option<std::io::Error>,
}

impl<W: Write> McapObserver<W> {
    fn put(&mut self, key: &str, t_us: u64, bytes: &[u8]) {
        if self.error.is_none() {
            if let Err(e) = self.rec.record(key, t_us * 1000, bytes) {
                self.error = Some(e);
            }
        }
    }
}

impl<W: Write> TrialObserver for McapObserver<W> {
    fn start(&mut self, scn: &Scenario, ls: &mut Lockstep) {
        ls.record_ticks();
        self.share_seq = vec![0; ls.brains.len()];
        let status = json!({"scenario": scn.name, "field": scn.field, "t_us": ls.now_us()});
        self.put(
            &keys::sim_status(),
            ls.now_us(),
            status.to_string().as_bytes(),
        );
    }

    fn step(&mut self, ls: &mut Lockstep, k: u64) {
        let now = ls.now_us();
        if ls.side.referee_looks() {
            let env = Envelope::new(Team::A, 0, self.seq, now, ls.side.referee_view());
            self.seq = self.seq.wrapping_add(1);
            self.put(&keys::sim_world(), now, &encode(&env));
        }
        let ids: Vec<(Team, u8)> = ls
            .brains
            .iter()
            .map(|b| (b.config().team, b.config().id))
            .collect();
        let shares: Vec<(usize, dynpush_proto::team::TeamShare)> = match &mut ls.recording {
            Some(r) => r
                .ticks
                .iter_mut()
                .enumerate()
                .flat_map(|(i, t)| t.drain(..).filter_map(move |t| t.share.map(|s| (i, s))))
                .collect(),
            None => Vec::new(),
        };
        for (i, share) in shares {
            let (team, id) = ids[i];
            let env = Envelope::new(team, id, self.share_seq[i], now, share);
            self.share_seq[i] = self.share_seq[i].wrapping_add(1);
            self.put(&keys::team_share(team, id), now, &encode(&env));
        }
        if k % PLAN_EVERY == 0 {
            for (i, (team, id)) in ids.into_iter().enumerate() {
                let b = &ls.brains[i];
                let plan =
                    json!({"t_us": now, "plan": b.plan_view(now), "pose": b.status(now).pose});
                self.put(
                    &keys::robot_plan(team, id),
                    now,
                    plan.to_string().as_bytes(),
                );
            }
        }
    }
}

/// Runs trial `index` (seed `seed`) of `file` again, writing it to `out`.
pub fn record_trial<W: Write>(
    file: &ScenarioFile,
    index: u64,
    seed: u64,
    opts: &RunOptions,
    out: W,
) -> std::io::Result<(TrialResult, McapStats)> {
    let mut obs = McapObserver {
        rec: Recorder::new(out)?,
        seq: 0,
        share_seq: Vec::new(),
        error: None,
    };
    let result = run_trial_observed(file, index, seed, opts, false, &mut obs);
    if let Some(e) = obs.error {
        return Err(e);
    }
    Ok((result, obs.rec.finish()?.mcap))
}
