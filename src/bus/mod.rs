//! The team bus around zenoh: configs, sequence-gap loss counting, seeded fault injection and
//! the counters the `status` queryable shows. The pure parts (`seq_tracker`, `fault`) have no
//! zenoh in them and are unit-tested; `session` is the only file that touches zenoh's config.

mod fault;
mod rejects;
mod seq_tracker;
mod session;

pub use fault::{FaultInjector, Faults};
pub use rejects::Rejects;
pub use seq_tracker::{PeerStats, SeqTracker};
pub use session::{zenoh_config, EndpointOverrides, LOOPBACK_CONFIG};
