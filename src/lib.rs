#![doc = include_str!("../README-rust.md")]
#![deny(missing_docs)]

pub mod algorithm;
pub mod data;
pub mod error;
pub mod lagrangian;
pub mod linalg;
pub mod model;
pub mod parallel;
pub mod rng;
pub mod simulation;
pub mod spatial;

#[cfg(feature = "python")]
mod python;

pub use data::Data;
pub use error::{Error, Result};
pub use model::dh::{DhConvention, DhLink, DhTable};
pub use model::{Frame, FrameKind, JointType, Model, ModelBuilder};
pub use spatial::{Force, Inertia, Motion, SE3};

/// The built-in robots (see [`model::library`]).
pub mod models {
    pub use crate::model::library::*;
}

/// The Rust blocks of the Python-oriented `README.md` run as doctests too (the crate page is
/// `README-rust.md`).
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
