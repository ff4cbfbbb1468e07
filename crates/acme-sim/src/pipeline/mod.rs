//! The stages of a step, each a function of exactly what it reads and writes.
//!
//! The stages depend on the state types ([`crate::state`]) and the physics modules (forces,
//! contact laws, damage rules, integrators), never on [`Simulation`](crate::Simulation), which
//! calls them in order (see the crate docs for the order). [`Pipeline`] holds the scratch
//! memory that only speeds the stages up (the broadphases), as rapier's `PhysicsPipeline`
//! does; the state that carries from step to step is passed in.

pub(crate) mod affected;
pub(crate) mod backstop;
pub(crate) mod contact;
pub(crate) mod damage;
pub(crate) mod events;
pub(crate) mod motion;
pub(crate) mod obstacles;
pub(crate) mod prepare;
pub(crate) mod sleep;
pub(crate) mod springs;
pub(crate) mod timestep;
pub(crate) mod watchdog;

use acme_collide::{GridBroadphase, SceneExtents, VoxelBroadphase};
use acme_shape::Dim;

use crate::SimError;
use contact::Broadphases;

/// Scratch memory of the stages, kept between steps so that they allocate little.
pub(crate) struct Pipeline {
    /// The broadphases of the contact stages.
    pub(crate) broadphase: Broadphases,
    /// The step the modern rule holds (timestep.rs, [`timestep::StepHold`]).
    pub(crate) hold: timestep::StepHold,
    /// The contacts of the pass being made (the lists' memory, reused).
    pub(crate) touching: crate::state::Touching,
    /// The backstop stage's buffers.
    pub(crate) backstop_scratch: backstop::BackstopScratch,
    /// The obstacle stage's buffers.
    pub(crate) obstacle_scratch: obstacles::ObstacleScratch,
    /// An empty slider map with the memory of an earlier pass's, for the next pass to fill.
    pub(crate) spare_sliders:
        std::collections::HashMap<crate::state::SliderKey, crate::friction::Slider>,
    /// The bodies' boxes of the step, for rigid flight's wake and sleep tests.
    pub(crate) boxes: sleep::Boxes,
}

impl Pipeline {
    /// The pipeline of a `dim` scene; `voxels` is the classic voxel grid's (extents, voxels per
    /// axis), `None` for the modern broadphase alone.
    ///
    /// # Errors
    /// [`SimError::Collide`] for bad extents or voxel counts.
    pub(crate) fn new(dim: Dim, voxels: Option<(SceneExtents, usize)>) -> Result<Self, SimError> {
        let voxel = match voxels {
            Some((extents, n)) => Some(VoxelBroadphase::new(dim, extents, n)?),
            None => None,
        };
        Ok(Self {
            broadphase: Broadphases {
                grid: GridBroadphase::new(dim),
                patch_grid: GridBroadphase::new(dim),
                voxel,
                surface: Default::default(),
            },
            hold: timestep::StepHold::default(),
            touching: Default::default(),
            spare_sliders: Default::default(),
            obstacle_scratch: Default::default(),
            boxes: Default::default(),
            backstop_scratch: Default::default(),
        })
    }
}
