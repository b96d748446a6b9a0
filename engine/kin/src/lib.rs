//! `mimic-kin`: the kinematic tree of a robot loaded from the same MJCF file the MuJoCo
//! simulator uses, with forward kinematics, site Jacobians and the centre of mass and its
//! Jacobian, all checked against MuJoCo (`mj_kinematics`, `mj_jacSite`, `mj_jacSubtreeCom`).
//!
//! ```no_run
//! use mimic_kin::{Model, BodyId};
//! let model = Model::from_file("py-sims/models/hrp4.xml")?;
//! let mut ws = model.workspace();
//! let hand = model.site_id("l_hand")?;
//! let (mut jp, mut jr, mut jc) =
//!     (model.jacobian_buffer(), model.jacobian_buffer(), model.jacobian_buffer());
//! model.forward(&model.qpos0, &mut ws)?;
//! model.site_jacobian(&ws, hand, &mut jp, &mut jr)?; // (3, nv) each
//! model.com_jacobian(&ws, BodyId(0), &mut jc)?;      // (3, nv)
//! println!("hand at {}", ws.site_position(hand));
//! # Ok::<(), mimic_kin::KinError>(())
//! ```
//!
//! Velocities follow MuJoCo: a free joint's 6 dofs are (linear velocity in world, angular
//! velocity in the body frame), a ball joint's 3 dofs the angular velocity in the body frame.

mod collision_pairs;
mod distance;
mod error;
mod jacobian;
mod kinematics;
mod mjcf;
mod model;
mod segment;
mod xml;

pub use distance::{CollisionShape, GeomShapes, collision_shape};
pub use error::{KinError, Location, Result};
pub use kinematics::Workspace;
pub use model::{Body, BodyId, Geom, GeomId, Joint, JointId, JointKind, Model, Shape, Site, SiteId};
pub use segment::segment_closest_points;
