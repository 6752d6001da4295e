//! The live view's model (issue 13): what a person sees of a match, from bus messages.

mod model;

pub use model::ViewModel;
