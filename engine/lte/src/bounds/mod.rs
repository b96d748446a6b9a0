//! Spatial bounds on the LTE deformation (Sec. 2.6): the leader-follower norm bound (2.6.1),
//! the spline representation with Bernstein control points (Theorem 1) and convex-hull /
//! Minkowski-sum bounds (2.28) (2.6.2).

mod hull;
mod leader;
mod spline;

pub use hull::{MinkowskiBound, PointHull, convex_hull_2d};
pub use leader::{LeaderFollowerBound, leader_follower_bound};
pub use spline::{SplineKind, SplineLte, SplineSegment};
