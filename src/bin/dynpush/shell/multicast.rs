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
    /// The interface to join the group on and send from: its IPv4 address, or its name
    /// (`eth0`, `wlan0`: its first IPv4 address, looked up when the robot starts).
    #[arg(long, default_value = "127.0.0.1", value_parser = iface_addr)]
    pub team_iface: Ipv4Addr,
    /// A teammate silent for this many share periods has left, on a clean link; on a lossy one
    /// the limit grows with its measured loss and burstiness (up to 30 periods).
    #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u32).range(2..=1000))]
    pub silent_periods: u32,
    /// The team's secret (a file, e.g. from `dynpush keygen`; or the secret itself in
    /// DYNPUSH_TEAM_KEY): shares and referee frames are sealed with it, and only frames sealed
    /// with it are taken. Without one the team runs unauthenticated.
    #[arg(long, value_name = "FILE")]
    pub team_key_file: Option<std::path::PathBuf>,
}

/// `--team-iface`: an IPv4 address as given, or an interface's first IPv4 address by name.
pub fn iface_addr(s: &str) -> Result<Ipv4Addr, String> {
    if let Ok(a) = s.parse::<Ipv4Addr>() {
        return Ok(a);
    }
    interface_ipv4(s)?.ok_or_else(|| format!("no interface `{s}` with an IPv4 address here"))
}

/// The first IPv4 address of the interface named `name`, from getifaddrs(3).
fn interface_ipv4(name: &str) -> Result<Option<Ipv4Addr>, String> {
    let mut list: *mut libc::ifaddrs = std::ptr::null_mut();
    // SAFETY: getifaddrs fills `list` with a linked list we free below with freeifaddrs.
    if unsafe { libc::getifaddrs(&mut list) } != 0 {
        return Err(format!(
            "cannot list interfaces: {}",
            std::io::Error::last_os_error()
        ));
    }
    let mut found = None;
    let mut cur = list;
    while !cur.is_null() {
        // SAFETY: `cur` is a node of the list getifaddrs returned, valid until freeifaddrs.
        let ifa = unsafe { &*cur };
        cur = ifa.ifa_next;
        if ifa.ifa_addr.is_null() || ifa.ifa_name.is_null() {
            continue;
        }
        // SAFETY: a non-null ifa_name is a NUL-terminated C string owned by the list.
        let n = unsafe { std::ffi::CStr::from_ptr(ifa.ifa_name) };
        // SAFETY: ifa_addr is non-null and at least a sockaddr.
        let family = unsafe { (*ifa.ifa_addr).sa_family } as i32;
        if n.to_bytes() == name.as_bytes() && family == libc::AF_INET {
            // SAFETY: an AF_INET address is a sockaddr_in.
            let sin = unsafe { &*(ifa.ifa_addr as *const libc::sockaddr_in) };
            found = Some(Ipv4Addr::from(u32::from_be(sin.sin_addr.s_addr)));
            break;
        }
    }
    // SAFETY: `list` came from getifaddrs and is freed once.
    unsafe { libc::freeifaddrs(list) };
    Ok(found)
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_team_interface_is_an_address_or_a_name() {
        assert_eq!(iface_addr("10.1.2.3"), Ok(Ipv4Addr::new(10, 1, 2, 3)));
        assert_eq!(iface_addr("lo"), Ok(Ipv4Addr::LOCALHOST));
        let err = iface_addr("no-such-if0").unwrap_err();
        assert!(err.contains("no-such-if0"), "{err}");
    }
}
