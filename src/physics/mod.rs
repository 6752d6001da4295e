//! The pure physics pieces the world is built from. Each is a plain function or value type.

pub mod bounce;
pub mod footprint;
pub mod roll;
pub mod separation;
