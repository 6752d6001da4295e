//! What the motion thread hands out (its latest command, its shares), sent on the shell's own
//! 1 ms clock (`shell::poll_interval`). The motion thread only stores (`LatestSlot`, a std channel nobody blocks on), so
//! a tick never pays for waking a tokio task (`dynpush::rt::latest_slot` has the measurement);
//! the cost is at most one poll period (≤ 1 ms) more between the brain's command and the sim.

use std::sync::mpsc::{Receiver, TryRecvError};
use std::sync::{Arc, Mutex};
use std::time::Duration;

use dynpush::bus::FaultInjector;
use dynpush::clock::Clock;
use dynpush::clock::TeamClock;
use dynpush::proto::robot_to_sim::RobotCommand;
use dynpush::proto::team::TeamShare;
use dynpush::proto::{encode, seal_with, Envelope, RobotId, Team, TeamKey};
use dynpush::rt::LatestSlot;

use super::bus_state::BusState;
use crate::shell::lock;
use crate::shell::multicast::TeamGroup;

/// The motion thread's side of the outbox.
pub struct OutboxIn {
    pub cmd: Arc<LatestSlot<RobotCommand>>,
    pub share: std::sync::mpsc::Sender<TeamShare>,
}

/// Commands to the sim, sequence-numbered, each latest value once.
pub struct Commands {
    pub team: Team,
    pub id: RobotId,
    pub publisher: Arc<zenoh::pubsub::Publisher<'static>>,
    pub seq: u32,
}

impl Commands {
    async fn send(&mut self, body: RobotCommand) {
        let bytes = encode(&Envelope::new(
            self.team,
            self.id,
            self.seq,
            TeamClock.now_us(),
            body,
        ));
        self.seq = self.seq.wrapping_add(1);
        let _ = self.publisher.put(bytes).await;
    }
}

/// Where this robot's shares go.
#[derive(Clone)]
pub enum ShareOut {
    Zenoh(Arc<zenoh::pubsub::Publisher<'static>>),
    Multicast(Arc<tokio::net::UdpSocket>, TeamGroup),
}

impl ShareOut {
    async fn send(&self, bytes: Vec<u8>, bus: &Mutex<BusState>) {
        match self {
            ShareOut::Zenoh(p) => {
                let _ = p.put(bytes).await;
            }
            ShareOut::Multicast(sock, group) => {
                let r = sock.send_to(&bytes, group.addr()).await;
                let mut b = lock(bus);
                match r {
                    Ok(n) => {
                        b.channel.datagrams_out += 1;
                        b.channel.bytes_out += n as u64;
                    }
                    Err(e) => {
                        b.channel.send_errors += 1;
                        tracing::warn!("team group {}: {e}", group.addr());
                    }
                }
            }
        }
    }
}

/// The brain's shares to the team, through the fault injector.
pub struct Shares {
    pub team: Team,
    pub id: RobotId,
    pub out: ShareOut,
    pub faults: FaultInjector,
    pub bus: Arc<Mutex<BusState>>,
    pub seq: u32,
    /// The team's key: each share is sealed with it.
    pub key: Option<TeamKey>,
}

impl Shares {
    async fn send(&mut self, share: TeamShare) {
        let now = TeamClock.now_us();
        lock(&self.bus).latest_share = Some((self.seq, share.clone()));
        let e = Envelope::new(self.team, self.id, self.seq, now, share);
        self.seq = self.seq.wrapping_add(1);
        let Some(at) = self.faults.schedule(now) else {
            lock(&self.bus).injected_drops += 1;
            return;
        };
        let bytes = seal_with(self.key.as_ref(), encode(&e));
        {
            let mut b = lock(&self.bus);
            b.sent += 1;
            b.bytes_sent += bytes.len() as u64;
        }
        if at > now {
            let (out, bus) = (self.out.clone(), self.bus.clone());
            tokio::spawn(async move {
                tokio::time::sleep(Duration::from_micros(at - now)).await;
                out.send(bytes, &bus).await;
            });
        } else {
            self.out.send(bytes, &self.bus).await;
        }
    }
}

/// Every millisecond (`shell::poll_interval`): the latest command if there is a new one, then every share queued, until the
/// motion thread has dropped its share sender (it has stopped).
pub async fn run(
    slot: Arc<LatestSlot<RobotCommand>>,
    mut commands: Commands,
    shares_in: Receiver<TeamShare>,
    mut shares: Shares,
) {
    let mut tick = crate::shell::poll_interval();
    loop {
        tick.tick().await;
        if let Some(c) = slot.take() {
            commands.send(c).await;
        }
        loop {
            match shares_in.try_recv() {
                Ok(s) => shares.send(s).await,
                Err(TryRecvError::Empty) => break,
                Err(TryRecvError::Disconnected) => return,
            }
        }
    }
}
