//! The team's UDP multicast group (issue 11), MSL-style: every robot and the base station join
//! the team's group (224.16.32.x from the team table) on one port per team, each share is one
//! datagram (the versioned envelope, bincode), and everyone receives everyone's. Sockets are set
//! up with socket2: address and port reuse so several daemons on one host share the group, TTL 1
//! (never routed), multicast loop on (teammates on the same host), and an explicit interface for
//! both the join and `IP_MULTICAST_IF` — 127.0.0.1 by default, so a local run stays on `lo`.

use std::net::{Ipv4Addr, SocketAddr, SocketAddrV4};

use anyhow::Context;
use clap::{Args, ValueEnum};
use dynpush::proto::Team;
use socket2::{Domain, Protocol, Socket, Type};
use tokio::net::UdpSocket;

/// How a team's robots share their worldmodels.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum TeamBus {
    /// One datagram per share on the team's UDP multicast group (MSL-style).
    Multicast,
    /// Zenoh publications on `dynpush/team/{team}/{id}/share` (TCP + gossip).
    Zenoh,
}

/// The team-network flags of a robot and a base station.
#[derive(Args, Debug, Clone)]
pub struct TeamNetArgs {
    /// How shares travel.
    #[arg(long, value_enum, default_value = "multicast")]
    pub team_bus: TeamBus,
    /// The team's multicast group (the team table's `MulticastAddr`).
    #[arg(long, default_value = "224.16.32.127")]
    pub team_group: Ipv4Addr,
    /// The group's UDP port (default: 7450 for team A, 7451 for B).
    #[arg(long)]
    pub team_port: Option<u16>,
    /// The interface (its IPv4 address) to join the group on and send from.
    #[arg(long, default_value = "127.0.0.1")]
    pub team_iface: Ipv4Addr,
    /// A teammate silent for this many share periods has left.
    #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u32).range(2..=1000))]
    pub silent_periods: u32,
}

impl TeamNetArgs {
    pub fn group(&self, team: Team) -> TeamGroup {
        TeamGroup {
            group: self.team_group,
            port: self.team_port.unwrap_or(match team {
                Team::A => 7450,
                Team::B => 7451,
            }),
            iface: self.team_iface,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TeamGroup {
    pub group: Ipv4Addr,
    pub port: u16,
    pub iface: Ipv4Addr,
}

impl TeamGroup {
    pub fn addr(&self) -> SocketAddr {
        SocketAddr::V4(SocketAddrV4::new(self.group, self.port))
    }

    /// A socket that receives the group's datagrams (and only the group's: it is bound to the
    /// group address, so other groups on the same port are not delivered).
    pub fn receiver(&self) -> anyhow::Result<UdpSocket> {
        let what = || format!("joining {}:{} on {}", self.group, self.port, self.iface);
        if !self.group.is_multicast() {
            anyhow::bail!("{} is not a multicast group", self.group);
        }
        let s = Socket::new(Domain::IPV4, Type::DGRAM, Some(Protocol::UDP)).with_context(what)?;
        s.set_reuse_address(true).with_context(what)?;
        s.set_reuse_port(true).with_context(what)?;
        s.bind(&SocketAddrV4::new(self.group, self.port).into())
            .with_context(what)?;
        s.join_multicast_v4(&self.group, &self.iface)
            .with_context(what)?;
        s.set_multicast_loop_v4(true).with_context(what)?;
        // A flood must queue in the kernel, not in us: a big receive buffer, read as fast as
        // the receive task can.
        let _ = s.set_recv_buffer_size(1 << 20);
        s.set_nonblocking(true).with_context(what)?;
        UdpSocket::from_std(s.into()).with_context(what)
    }

    /// A socket that sends to the group from its own port on the interface (the port tells
    /// the receivers which socket a robot id belongs to).
    pub fn sender(&self) -> anyhow::Result<UdpSocket> {
        let what = || {
            format!(
                "sending to {}:{} from {}",
                self.group, self.port, self.iface
            )
        };
        let s = Socket::new(Domain::IPV4, Type::DGRAM, Some(Protocol::UDP)).with_context(what)?;
        s.set_multicast_if_v4(&self.iface).with_context(what)?;
        s.set_multicast_ttl_v4(1).with_context(what)?;
        s.set_multicast_loop_v4(true).with_context(what)?;
        s.bind(&SocketAddrV4::new(self.iface, 0).into())
            .with_context(what)?;
        s.set_nonblocking(true).with_context(what)?;
        UdpSocket::from_std(s.into()).with_context(what)
    }
}
