//! Muscle models of the [`muscle`] crate as path actuators between Rapier bodies.
//!
//! * [`MusclePath`]: attachment points on rigid bodies (origin, via points, insertion; fixed,
//!   conditional or moving with a [`PathCoordinate`]); the path's length, lengthening velocity
//!   and segment directions, in `f64`.
//! * [`moment_arm`]: moment arms `−∂L/∂q` of paths about the coordinates of a [`JointTree`]
//!   (hinges, prismatic joints, a ball joint's z-x-y angles), computed exactly in `f64`.
//! * [`MuscleActuator`]: a path, a boxed [`muscle::MuscleModel`] of any kind, and its
//!   [`ControlSource`].
//! * [`MuscleSet`]: the muscles of a scene, stepped in lockstep with the rigid-body solver:
//!   any rigid step (Rapier's own `f32` `integration_parameters.dt` included) cut into muscle
//!   sub-steps at each model's reference step, the muscles' loads on the bodies for the rigid
//!   step only, so the user's own forces and torques stay exactly as the user left them; see
//!   [`set`] for the calling orders, the coupling scheme, its order of accuracy and precision.
//!
//! * [`skeleton`] and [`scene`]: URDF skeletons and scene files (muscles on named links,
//!   kinematic joint drivers, probes), built into a Rapier world and stepped;
//! * `record` (cargo feature `rerun`, opt-in): scenes recorded to Rerun `.rrd` files, with their
//!   viewer layout.
//!
//! The muscle state stays `f64` whatever float the rigid solver uses; [`convert`] is the one
//! place where the two meet.
//!
//! A soleus pulls a 50 kg mass towards a fixed ground, at Rapier's default step of 1/60 s,
//! while the user keeps a constant torque of their own on the mass:
//!
//! ```
//! use muscle::mat156::{Mat156, Mat156Params};
//! use muscle::{Control, MuscleModel};
//! use rapier3d::prelude::*;
//! use rapier_actuator::{ControlSource, MuscleActuator, MusclePath, MuscleSet, PathPoint};
//! use rapier3d::math::glamx::glam::DVec3;
//!
//! let mut world = PhysicsWorld::new(); // Rapier's defaults: dt = 1/60 s (an f32)
//! world.gravity = Vector::ZERO;
//! let ground = world.bodies.insert(RigidBodyBuilder::fixed());
//! let mass = world.bodies.insert(
//!     RigidBodyBuilder::dynamic()
//!         .translation(Vector::new(0.0452658, 0.0, 0.0))
//!         .additional_mass(50.0),
//! );
//! let file = concat!(env!("CARGO_MANIFEST_DIR"), "/../../models/catsoleus/hl2002.toml");
//! let model = Mat156::new(Mat156Params::load(file)?);
//! let path = MusclePath::new(
//!     "soleus",
//!     vec![
//!         PathPoint::fixed(ground, DVec3::ZERO),
//!         PathPoint::fixed(mass, DVec3::ZERO),
//!     ],
//!     &world.bodies,
//! )?;
//! let mut muscles = MuscleSet::new();
//! let soleus = muscles.insert(MuscleActuator::new(
//!     "soleus",
//!     path,
//!     Box::new(model),
//!     ControlSource::Constant(Control::Excitation(1.0)),
//! ));
//! // The user's own torque, set once: Rapier keeps it until the user resets it.
//! let user_torque = Vector::new(0.0, 0.0, 0.01);
//! world.bodies[mass].add_torque(user_torque, true);
//! for _ in 0..12 {
//!     muscles.step_world(&mut world)?; // muscles' sub-steps, world.step(), loads off again
//! }
//! // The active muscle pulls the mass towards the ground ...
//! assert!(world.bodies[mass].translation().x < 0.0452658);
//! assert!(muscles[soleus].applied_tension_n() > 0.0);
//! // ... and the user's torque is still exactly theirs, with no muscle force left behind.
//! assert_eq!(world.bodies[mass].user_torque(), user_torque);
//! assert_eq!(world.bodies[mass].user_force(), Vector::ZERO);
//! // 12 rigid steps of 1/60 s as Rapier stores it, in sub-steps of at most 1e-4 s.
//! assert!((muscles.time_s() - 12.0 * f64::from(1.0_f32 / 60.0)).abs() < 1e-15);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod actuator;
mod control;
pub mod convert;
pub mod coordinate;
mod error;
pub mod moment_arm;
pub mod motion;
pub mod path;
#[cfg(feature = "rerun")]
pub mod record;
pub mod scene;
pub mod set;
pub mod skeleton;
pub mod waveform;

pub use actuator::{MuscleActuator, PointForce, ValidityRecord};
pub use control::ControlSource;
pub use coordinate::{CoordinateKind, CoordinateTable, PathCoordinate, ZxyAngle};
pub use error::ActuatorError;
pub use moment_arm::{BodyPoses, JointTree, MomentArmError, PathMomentArm};
pub use path::{
    BodyMotion, MIN_SEGMENT_LENGTH_M, MovingTerm, MusclePath, PathKinematics, PathPoint, PointKind,
};
pub use scene::{Scene, SceneError, SceneFile, SceneHandles};
pub use set::{BodyDriver, MuscleHandle, MuscleSet, SubStepping};
pub use waveform::Waveform;

pub use muscle;
pub use rapier3d;
