//! The push handshake (report §3.1, §3.4) as a pure state machine over re-broadcast state.
//!
//! Each robot keeps publishing its own state; nothing is an event that can be lost. When a robot
//! in `Ready` sees its partner at `Ready` or beyond (same attempt), it moves on to
//! `DriveToPosition`. Every waiting state has a budget, and a partner silent for longer than
//! `partner_lost_us` aborts the play: no robot waits forever. After an abort both fall back to
//! `Ready` with the next attempt number, so a retry cannot be confused with the old attempt.

use crate::clock::Micros;
use crate::config::HandshakeParams;

/// The states of Figure 3.1, numbered as they go on the wire.
#[derive(
    Debug,
    Clone,
    Copy,
    PartialEq,
    Eq,
    PartialOrd,
    Ord,
    Hash,
    serde::Serialize,
    strum::IntoStaticStr,
    strum::VariantArray,
)]
#[serde(rename_all = "snake_case")]
#[strum(serialize_all = "snake_case")]
pub enum PushState {
    /// Go to a start position (the passer: get the ball).
    GoToStart = 0,
    /// At the start position, telling the partner (§3.4 "communicate").
    Ready = 1,
    /// Both ready: drive to the positions the push is made from.
    DriveToPosition = 2,
    /// Passer: wait until a pass can be given (mu-field, check).
    WaitForPass = 3,
    /// Pusher: in place and pre-oriented (static push angle), waiting for the ball.
    PreOriented = 4,
    /// Passer: the depth pass is given.
    Pass = 5,
    /// Pusher: driving onto the ball.
    Push = 6,
    Done = 7,
    Abort = 8,
}

impl PushState {
    /// The state numbered `v` on the wire (the variants are declared in wire order).
    pub fn from_u8(v: u8) -> Option<PushState> {
        <PushState as strum::VariantArray>::VARIANTS
            .get(usize::from(v))
            .copied()
    }

    pub fn name(self) -> &'static str {
        self.into()
    }

    /// Past the handshake (both robots have agreed to play).
    pub fn engaged(self) -> bool {
        (PushState::DriveToPosition as u8..=PushState::Push as u8).contains(&(self as u8))
    }
}

/// What this robot last heard from its partner.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PartnerView {
    pub state: PushState,
    pub attempt: u16,
    pub heard_us: Micros,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Handshake {
    pub params: HandshakeParams,
    /// How long the partner may be silent before the play is aborted: `params.partner_lost_us`
    /// on a clean link, longer on a lossy one (`follow_link`).
    pub partner_lost_us: Micros,
    pub state: PushState,
    pub attempt: u16,
    pub entered_us: Micros,
    pub partner: Option<PartnerView>,
    /// Why the last abort happened.
    pub last_abort: Option<&'static str>,
    /// When the last abort happened (team clock).
    pub last_abort_us: Option<Micros>,
    pub aborts: u32,
}

impl Handshake {
    pub fn new(params: HandshakeParams) -> Self {
        Handshake {
            params,
            partner_lost_us: params.partner_lost_us,
            state: PushState::GoToStart,
            attempt: 0,
            entered_us: 0,
            partner: None,
            last_abort: None,
            last_abort_us: None,
            aborts: 0,
        }
    }

    pub fn set(&mut self, now: Micros, s: PushState) {
        if s != self.state {
            self.state = s;
            self.entered_us = now;
        }
    }

    pub fn abort(&mut self, now: Micros, why: &'static str) {
        if self.state != PushState::Abort {
            self.last_abort = Some(why);
            self.last_abort_us = Some(now);
            self.aborts += 1;
            self.set(now, PushState::Abort);
        }
    }

    /// A share from the partner arrived (possibly late, possibly out of order: only newer
    /// stamps count).
    pub fn hear(&mut self, now: Micros, state: u8, attempt: u16) {
        let Some(state) = PushState::from_u8(state) else {
            return;
        };
        self.partner = Some(PartnerView {
            state,
            attempt,
            heard_us: now,
        });
        // A partner that aborted, or moved to a newer attempt, takes us with it.
        if state == PushState::Abort && self.state.engaged() && attempt == self.attempt {
            self.abort(now, "partner aborted");
        }
        if attempt > self.attempt && self.state != PushState::Done {
            self.attempt = attempt;
            if self.state != PushState::GoToStart {
                self.set(now, PushState::Ready);
            }
        }
    }

    /// The partner's presence token went away (its process died or its link lease ran out):
    /// an engaged play cannot finish, so it aborts now rather than at the silence timeout.
    pub fn partner_vanished(&mut self, now: Micros) {
        self.partner = None;
        // A pusher already driving onto a passed ball finishes on its own sight of it.
        if (self.state.engaged() || self.state == PushState::Ready) && self.state != PushState::Push
        {
            self.abort(now, "partner vanished");
        }
    }

    /// The partner's link explains silences up to `silence_us` (the brain's estimate of its
    /// share loss): wait that long, never less than the configured `partner_lost_us`.
    pub fn follow_link(&mut self, silence_us: Micros) {
        self.partner_lost_us = silence_us.max(self.params.partner_lost_us);
    }

    fn partner_alive(&self, now: Micros) -> bool {
        self.partner
            .is_some_and(|p| now.saturating_sub(p.heard_us) <= self.partner_lost_us)
    }

    /// Timeouts, the both-ready rule, and the retry after an abort. Call every tick.
    pub fn step(&mut self, now: Micros) {
        let in_state = now.saturating_sub(self.entered_us);
        let p = self.params;
        match self.state {
            PushState::GoToStart | PushState::Done => {}
            PushState::Ready => {
                let partner_ready = self.partner.is_some_and(|v| {
                    v.attempt == self.attempt
                        && v.state >= PushState::Ready
                        && v.state != PushState::Abort
                });
                if partner_ready && self.partner_alive(now) {
                    self.set(now, PushState::DriveToPosition);
                } else if in_state > p.ready_timeout_us {
                    self.abort(now, "partner never ready");
                }
            }
            PushState::Abort => {
                if in_state > p.abort_hold_us {
                    self.attempt = self.attempt.wrapping_add(1);
                    self.set(now, PushState::Ready);
                }
            }
            s => {
                let budget = if matches!(s, PushState::Push | PushState::Pass) {
                    p.push_timeout_us
                } else {
                    p.engaged_timeout_us
                };
                // After the pass the pusher plays on its own sight of the ball: a silent partner
                // no longer matters.
                let needs_partner = !matches!(s, PushState::Push | PushState::Pass);
                if needs_partner && !self.partner_alive(now) {
                    self.abort(now, "partner lost");
                } else if in_state > budget {
                    self.abort(now, "timeout");
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::{SimRng, Stream};
    use proptest::prelude::*;

    #[test]
    fn a_vanished_partner_aborts_at_once_except_during_the_push() {
        let mut a = Handshake::new(HandshakeParams::default());
        a.set(0, PushState::WaitForPass);
        a.partner_vanished(10);
        assert_eq!(a.state, PushState::Abort);
        assert_eq!(a.last_abort, Some("partner vanished"));
        let mut b = Handshake::new(HandshakeParams::default());
        b.set(0, PushState::Push);
        b.partner_vanished(10);
        assert_eq!(b.state, PushState::Push);
        assert!(b.partner.is_none());
    }

    #[test]
    fn both_ready_moves_both_on() {
        let mut a = Handshake::new(HandshakeParams::default());
        let mut b = Handshake::new(HandshakeParams::default());
        a.set(0, PushState::Ready);
        b.set(0, PushState::Ready);
        a.hear(10, b.state as u8, b.attempt);
        a.step(10);
        assert_eq!(a.state, PushState::DriveToPosition);
        // b hears a at 2 (beyond ready): also fine.
        b.hear(20, a.state as u8, a.attempt);
        b.step(20);
        assert_eq!(b.state, PushState::DriveToPosition);
    }

    #[test]
    fn a_vanished_partner_aborts_then_retries() {
        let p = HandshakeParams::default();
        let mut a = Handshake::new(p);
        a.set(0, PushState::Ready);
        a.hear(0, PushState::Ready as u8, 0);
        a.step(0);
        assert_eq!(a.state, PushState::DriveToPosition);
        a.step(p.partner_lost_us + 1);
        assert_eq!(a.state, PushState::Abort);
        assert_eq!(a.last_abort, Some("partner lost"));
        a.step(p.partner_lost_us + p.abort_hold_us + 2);
        assert_eq!((a.state, a.attempt), (PushState::Ready, 1));
        // An old share of the dead attempt does not restart the play.
        a.hear(
            p.partner_lost_us + p.abort_hold_us + 3,
            PushState::Ready as u8,
            0,
        );
        a.step(p.partner_lost_us + p.abort_hold_us + 3);
        assert_eq!(a.state, PushState::Ready);
    }

    #[test]
    fn on_a_lossy_link_the_partner_is_waited_for_longer_and_still_given_up() {
        let p = HandshakeParams::default();
        let mut a = Handshake::new(p);
        a.follow_link(1_700_000);
        a.set(0, PushState::Ready);
        a.hear(0, PushState::Ready as u8, 0);
        a.step(0);
        assert_eq!(a.state, PushState::DriveToPosition);
        // A silence the clean link's 600 ms would have ended the play on.
        a.step(p.partner_lost_us + 1);
        assert_eq!(a.state, PushState::DriveToPosition);
        a.step(1_700_001);
        assert_eq!(a.last_abort, Some("partner lost"));
        // The link healed: the limit is back at the configured one, never below it.
        a.follow_link(100_000);
        assert_eq!(a.partner_lost_us, p.partner_lost_us);
    }

    /// The longest any state may last before it changes: the largest budget plus a tick.
    fn max_stay(p: &HandshakeParams) -> Micros {
        p.engaged_timeout_us
            .max(p.push_timeout_us)
            .max(p.ready_timeout_us)
            .max(p.abort_hold_us)
            + 1_000
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 200, failure_persistence: None, ..ProptestConfig::default() })]

        /// Two robots re-broadcast their state at 10 Hz over a channel that loses and delays
        /// frames in any pattern (seeded). The handshake either completes (both past Ready in
        /// the same attempt) or every robot leaves every state within its budget: no robot
        /// waits forever.
        #[test]
        fn lost_and_late_messages_never_leave_a_robot_waiting(
            seed in 0u64..u64::MAX, loss in 0.0f64..1.0, max_latency_ms in 0u64..400, start_b_ms in 0u64..3000
        ) {
            let p = HandshakeParams::default();
            let mut hs = [Handshake::new(p), Handshake::new(p)];
            let mut rng = SimRng::new(seed, Stream::World, 7);
            // The lab's channel: the bus's one fault model and delay line.
            let faults = crate::bus::Faults {
                loss,
                jitter_us: max_latency_ms * 1000,
                ..Default::default()
            };
            let mut in_loss = [false; 2];
            let mut in_flight: crate::delay_line::DelayLine<(usize, u8, u16)> = Default::default();
            let mut completed = false;
            let mut last_change = [0u64; 2];
            let mut last_state = [PushState::GoToStart; 2];
            let horizon: Micros = 40_000_000;
            let mut t: Micros = 0;
            while t < horizon {
                for (i, h) in hs.iter_mut().enumerate() {
                    if h.state == PushState::GoToStart && t >= [0, start_b_ms * 1000][i] {
                        h.set(t, PushState::Ready);
                    }
                }
                // Deliver what is due.
                in_flight.deliver(t, |(to, s, a)| hs[to].hear(t, s, a));
                for (i, h) in hs.iter_mut().enumerate() {
                    h.step(t);
                    if h.state != last_state[i] {
                        last_state[i] = h.state;
                        last_change[i] = t;
                    }
                    // Stand-in for the play: once agreed, a robot sits in its next state.
                    if h.state == PushState::DriveToPosition {
                        h.set(t, if i == 0 { PushState::WaitForPass } else { PushState::PreOriented });
                    }
                }
                if hs.iter().all(|h| h.state.engaged()) && hs[0].attempt == hs[1].attempt {
                    completed = true;
                }
                if t % 100_000 == 0 {
                    for (i, h) in hs.iter().enumerate() {
                        if let Some(at) = faults.draw(&mut rng, t, &mut in_loss[i]) {
                            in_flight.push(at, (1 - i, h.state as u8, h.attempt));
                        }
                    }
                }
                for i in 0..2 {
                    let stay = t - last_change[i];
                    prop_assert!(stay <= max_stay(&p) || last_state[i] == PushState::GoToStart,
                        "robot {i} stuck in {:?} for {stay} µs", last_state[i]);
                }
                t += 10_000;
            }
            if loss < 0.5 && max_latency_ms < 300 {
                prop_assert!(completed, "a mostly working channel completes the handshake");
            }
        }
    }
}
