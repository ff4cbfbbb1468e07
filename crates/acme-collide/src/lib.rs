//! # acme-collide
//!
//! Contact detection for acme (thesis ch. 3, MODEL.md §4), on plain slices so that it knows
//! nothing of how bodies are stored:
//!
//! - [`PointCloud`]: one body's positions and the indices taking part in contact (peripheral
//!   particles, or surface patches).
//! - [`Broadphase`]: the pair search, in three interchangeable implementations that return the
//!   same [`CollisionList`] bit for bit:
//!   [`VoxelBroadphase`] (classic, the thesis's fixed voxels), [`GridBroadphase`] (modern:
//!   parry3d BVH culling of bodies, then a hashed grid of cell d_t) and [`NaiveBroadphase`]
//!   (the O(N²) oracle).
//! - [`CollisionList`]: the colliding body pairs with their point pairs (distance, unit
//!   normal), sorted; and the thesis's marks ([`CollisionList::colliding_bodies`],
//!   [`CollisionList::colliding_points`]).
//! - [`Obstacle`] and [`obstacle_contacts`]: static half-space, box, ball and triangle mesh.
//! - [`classic_tolerance`]: the thesis's d_t.
//! - [`raster`]: parry3d-assisted rasterisation of polygonal meshes, cross-checked against
//!   acme-shape's scan lines.
//!
//! The contact criterion everywhere is inclusive: distance ≤ d_t.
//!
//! ```
//! use acme_collide::{Broadphase, GridBroadphase, PointCloud};
//! use acme_shape::{Dim, Vector};
//!
//! let left = [Vector::new(0.0, 0.0, 0.0), Vector::new(0.9, 0.0, 0.0)];
//! let right = [Vector::new(1.0, 0.0, 0.0), Vector::new(2.0, 0.0, 0.0)];
//! let clouds = [
//!     PointCloud::new(7, &left, &[0, 1]),
//!     PointCloud::new(3, &right, &[0, 1]),
//! ];
//! let list = GridBroadphase::new(Dim::Two).find_contacts(&clouds, 0.25)?;
//! // Body 3 < body 7, so point a is in body 3 and the normal points from it to body 7.
//! let contact = &list.contacts[0];
//! assert_eq!((contact.a, contact.b), (3, 7));
//! assert_eq!((contact.pairs[0].a, contact.pairs[0].b), (0, 1));
//! assert!((contact.pairs[0].distance - 0.1).abs() < 1e-12);
//! assert_eq!(contact.pairs[0].normal, -Vector::X);
//! assert_eq!(list.colliding_points(7).collect::<Vec<_>>(), vec![1]);
//! # Ok::<(), acme_collide::CollideError>(())
//! ```
//!
//! ## Feature flags
//! - `parallel` (default): the pair search of the voxel and grid broadphases runs on rayon;
//!   results are identical with and without it (each work item collects its own pairs, and the
//!   list is sorted).

mod broadphase;
mod cloud;
mod error;
mod grid;
mod list;
mod mesh;
mod obstacle;
mod par;
pub mod raster;
mod tolerance;
mod voxel;

pub use broadphase::{Broadphase, NaiveBroadphase};
pub use cloud::{PointCloud, point_distance};
pub use error::CollideError;
pub use grid::{GridBroadphase, GridStats, MAX_GRID_SPAN};
pub use list::{BodyContact, CollisionList, ContactPair};
pub use obstacle::{MeshObstacle, Obstacle, ObstacleContact, obstacle_contacts};
pub use tolerance::classic_tolerance;
pub use voxel::{DEFAULT_VOXELS_PER_AXIS, MAX_VOXELS, SceneExtents, VoxelBroadphase};
