//! The algorithms, one family per file, each named as in the literature.
//!
//! Each takes `&Model`, `&mut Data` and the joint-space inputs, checks sizes and finiteness once
//! at the entry point, and writes its results into `Data`. Functions ending in `_unchecked` skip
//! the checks for callers that have already made them (batches, inner loops).

pub mod aba;
pub mod actuator;
pub mod axes;
pub mod batch;
pub mod coriolis;
pub mod crba;
pub mod derivatives;
pub mod ik;
pub mod ik_closed;
pub mod ik_explain;
pub mod ik_geo;
pub mod jacobian;
pub mod kinematics;
pub mod regressor;
pub mod rnea;
pub mod simd;
pub mod singularity;
pub mod wrench;

/// The old name of [`coriolis`] (kept so that `denavit::algorithm::lagrange::...` paths work).
pub use coriolis as lagrange;

pub use aba::{aba, aba_with_external};
pub use axes::TaskAxes;
pub use coriolis::{
    center_of_mass, christoffel, coriolis_matrix, kinetic_energy, mass_matrix_derivative,
    potential_energy,
};
pub use crba::crba;
pub use derivatives::{aba_derivatives, rnea_derivatives};
pub use jacobian::{
    analytic_jacobian, frame_jacobian, frame_jacobian_dot, frame_jacobian_dot_unchecked,
    frame_jacobian_unchecked, EulerConvention, Reference,
};
pub use kinematics::{
    forward_kinematics, frame_placement, frame_poses_row_major, frame_poses_row_major_unchecked,
    update_frames,
};
pub use regressor::{identify, inertial_parameters, regressor, Identification};
pub use rnea::{gravity_torques, nonlinear_effects, rnea, rnea_with_external};
pub use singularity::{
    find_singularity, manipulability, manipulability_scan, singularity, Axes, SingularityKind,
    SingularityReport,
};
