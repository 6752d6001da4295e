//! The pure side of the team bus: sequence-gap loss counting, seeded fault injection and the
//! counters the `status` queryable shows. No zenoh here: the sessions live in the binary's shells.

mod fault;
mod link_estimate;
mod peer_book;
mod rejects;
mod report;
mod seq_tracker;

pub use fault::{FaultInjector, Faults};
pub use link_estimate::LinkEstimate;
pub use peer_book::{ChannelCounters, PeerBook, Presence, Refused};
pub use rejects::Rejects;
pub use report::BusReport;
pub use seq_tracker::{PeerStats, SeqTracker};
