//! dynpush: team play for RoboCup Middle Size League robots, built around the dynamic push of
//! the 2014 TU/e report. Pure cores (world, brain, referee) here; I/O shells in the binary.

pub mod brain;
pub mod bus;
pub mod calibration;
pub mod clock;
pub mod config;
pub mod decoders;
pub mod delay_line;
pub mod field;
pub mod fusion;
pub mod geom;
pub mod lab;
pub mod lanes;
pub mod motion;
pub mod motion_loop;
pub mod msl_log;
pub mod mu;
mod names;
pub mod params;
pub mod physics;
pub mod play;
pub mod profile;
pub mod push;
pub mod record;
pub mod refbox;
pub mod rng;
pub mod rt;
pub mod scenario;
pub mod sensors;
pub mod sim;
pub mod strategy;
pub mod summary;
pub mod team;
pub mod view;
pub mod world;

pub use dynpush_proto as proto;
