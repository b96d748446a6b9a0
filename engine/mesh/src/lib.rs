//! Task-space distance meshes (thesis Sec. 3.6).
//!
//! A robot's links and an object's points give `n` positions `x_i`; the distance mesh is
//! the vector `d ∈ R^{n(n-1)/2}` of all their pairwise distances ([`mesh`]). Demonstrations
//! of a task are encoded by a continuous HMM over time and mesh ([`hmm`]), from which
//! Gaussian mixture regression ([`gmr`]) retrieves the reference mesh `d̂_t` and its
//! variance `Σ̂_s,t`; their inverse gives the importance weights `W_t`, and the
//! relative-deviation cost `c_cf = d_relᵀ W_t d_rel` ([`cost`]) is minimised through the IK.

#![warn(missing_docs)]

pub mod cost;
pub mod error;
pub mod gmr;
pub mod hmm;
pub mod mesh;

pub use error::MeshError;
