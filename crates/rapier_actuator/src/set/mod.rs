//! The muscles of a scene and their lockstep coupling with the rigid-body step.
//!
//! # Calling the set from your loop
//!
//! The set advances its muscles over a rigid step, puts their loads on the bodies for that
//! step only, and takes them off again afterwards. Three ways to call it, each once per rigid
//! step:
//!
//! * [`MuscleSet::step_world`] with a [`PhysicsWorld`]: reads its `integration_parameters.dt`
//!   and calls `world.step()` itself;
//! * [`MuscleSet::step`] with your bodies, colliders, the rigid step and a closure that runs
//!   the rigid step (e.g. `PhysicsPipeline::step`);
//! * [`MuscleSet::begin_step`], then the rigid step, then [`MuscleSet::end_step`], for loops that
//!   cannot pass the rigid step as a closure.
//!
//! Apply, reset or keep your own forces and torques *before* this call, as you would without
//! muscles; between `begin_step` and `end_step` run nothing but the rigid step. Before the
//! muscles' loads go in, the set saves each loaded body's user force and torque accumulators;
//! after the rigid step it puts those saved values back (not a subtraction, which `f32`
//! rounding would spoil). Your forces and torques are therefore exactly what they would be
//! without muscles, whether you reset them every step, set them once, or never use them, and no
//! muscle force is left on a body when the set is dropped or a muscle is removed. Calling
//! `begin_step` twice without `end_step` is [`ActuatorError::StepOrder`]; `end_step` without a
//! `begin_step` does nothing.
//!
//! A muscle between a fixed ground and a carriage that a driver stretches by 1 mm over 0.1 s,
//! stepped with `begin_step` and `end_step` around a rigid step:
//!
//! ```
//! use muscle::mat156::{Mat156, Mat156Params};
//! use muscle::Control;
//! use rapier3d::math::glamx::glam::DVec3;
//! use rapier3d::prelude::*;
//! use rapier_actuator::convert::PoseF64;
//! use rapier_actuator::{BodyMotion, ControlSource, MuscleActuator, MusclePath, MuscleSet, PathPoint};
//!
//! let mut world = PhysicsWorld::new();
//! world.integration_parameters.dt = 1e-3;
//! let ground = world.bodies.insert(RigidBodyBuilder::fixed());
//! let carriage = world.bodies.insert(RigidBodyBuilder::kinematic_position_based());
//! let file = concat!(env!("CARGO_MANIFEST_DIR"), "/../../models/catsoleus/hl2002.toml");
//! let params = Mat156Params::load(file)?;
//! let start_length = params.initial_path_length_m;
//! let path = MusclePath::new(
//!     "soleus",
//!     vec![
//!         PathPoint::fixed(ground, DVec3::new(-start_length, 0.0, 0.0)),
//!         PathPoint::fixed(carriage, DVec3::ZERO),
//!     ],
//!     &world.bodies,
//! )?;
//! let mut muscles = MuscleSet::new();
//! let soleus = muscles.insert(MuscleActuator::new(
//!     "soleus",
//!     path,
//!     Box::new(Mat156::new(params)),
//!     ControlSource::Constant(Control::Activation(1.0)),
//! ));
//! // 1 mm in 0.1 s, then held: the exact motion of the carriage at any time.
//! muscles.drive(carriage, |t| {
//!     let (x, v) = if t < 0.1 { (0.01 * t, 0.01) } else { (0.001, 0.0) };
//!     BodyMotion::exact(PoseF64::from_translation(DVec3::new(x, 0.0, 0.0)), DVec3::new(v, 0.0, 0.0), DVec3::ZERO)
//! });
//! for _ in 0..200 {
//!     muscles.begin_step(&mut world.bodies, &world.colliders, world.integration_parameters.dt)?;
//!     world.step();
//!     muscles.end_step(&mut world.bodies);
//! }
//! // The muscle saw exactly the driver's length, and the set placed the carriage there.
//! let length = muscles[soleus].last_input().unwrap().path_length_m;
//! assert!((length - (start_length + 0.001)).abs() < 1e-12);
//! assert!((world.bodies[carriage].translation().x - 0.001).abs() < 1e-9);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! # The rigid step and the muscle sub-steps
//!
//! The rigid step may be any finite `dt ≥ 0`, as `f32` (Rapier's own `IntegrationParameters::dt`)
//! or `f64`. For each muscle, with `h` its model's reference step, [`SubStepping`] decides: where
//! `dt/h` is within [`WHOLE_MULTIPLE_TOLERANCE`] of a whole number `n`, `n` sub-steps of exactly
//! `h` (Rapier's `f32` 1 ms, 0.0010000000474974513 s, is 20 sub-steps of 5e-5 s, the reference
//! stepping); otherwise `ceil(dt/h)` sub-steps of `dt/n < h` ([`SubStepping::Strict`] refuses
//! those instead). `dt = 0` changes nothing. The set keeps its own time in `f64`: a step of
//! `n` whole sub-steps advances it by exactly `n·h` (of the first muscle, in a set of mixed
//! models), any other by `dt`, and equal steps are counted, not summed, so a long run does not
//! drift with the `f32` round-off of `dt`.
//!
//! # The coupling scheme
//!
//! For every muscle, in slot order:
//!
//! 1. **Kinematics at `t`.** The path is evaluated at the bodies' current poses (in `f64`):
//!    length `L`, lengthening velocity `v = Σ (v_{k+1} − v_k)·u_k` from the bodies' linear and
//!    angular velocities, and the segment directions `u_k`. A body with a kinematic driver
//!    ([`MuscleSet::drive`]) uses the driver's exact `f64` motion instead of Rapier's `f32`
//!    state. On the very first step the model is initialised here, with velocity 0, as the
//!    reference stepping does.
//! 2. **Muscle sub-steps over `[t, t + dt]`.** If every body of the path is fixed or driven,
//!    each sub-step's path length is the path evaluated at the drivers' exact motions at the
//!    sub-step's time, so the model sees exactly the lengths, and the backward-difference
//!    velocities, that `musclebench simulate` gives it for the same length history, kinks
//!    inside the rigid step included. Otherwise the length moves on the first-order prediction
//!    `L + v·(t_k − t)`. Within the sub-steps the model sees the backward difference of the
//!    sub-step lengths.
//! 3. **Forces.** The tension applied over the rigid step is the mean of the sub-step forces
//!    (so the impulse matches the muscle's over the step). Each segment whose ends lie on
//!    different bodies pulls its two end points towards each other with that tension: `+T·u_k`
//!    at `p_k`, `−T·u_k` at `p_{k+1}`, equal and opposite on one line, so a via point receives
//!    the vector sum of its two segments and the muscles exert no net force or moment on the
//!    system. A moving point also moves in its body as its coordinate changes; the work of
//!    that motion is applied as a generalized force `−T·∂L/∂q` on the coordinate (equal and
//!    opposite torques on its two bodies), so the muscle's power is `−T·dL/dt` exactly. The
//!    segments are those of the points on the path at `t` (conditional points in their range).
//!    The loads of all muscles are summed per body and added for the rigid step only (above).
//!
//! Rapier integrates a rigid step in substeps (`IntegrationParameters::num_solver_iterations`,
//! 4 by default) and moves the bodies between them, while the muscle forces stay fixed in the
//! world for the whole step. Linear momentum is still conserved exactly (the forces are equal
//! and opposite), but the lines of action no longer pass exactly through the moving attachment
//! points, so the muscles' moments about a fixed point are conserved only to `O(v·dt)` per
//! step; with one substep both momenta are conserved to `f32` rounding (both are tested).
//!
//! The scheme is explicit and first-order in the rigid step: the geometry (directions, moment
//! arms) is frozen at `t` and the path motion within the step is extrapolated linearly, so the
//! force error is `O(dt)` where the path accelerates; under kinematic drivers the path input is
//! exact and the muscle sees precisely the input `simulate` gives it.
//!
//! # Validity
//!
//! After every model evaluation the set asks the model whether it ran outside the range its
//! equations are documented for ([`muscle::MuscleModel::out_of_range`]: a fibre length beyond
//! the active force-length curve's domain, a rigid tendon longer than the path, ...) and
//! checks the tension's sign; [`MuscleActuator::validity`] counts the evaluations outside and
//! keeps the first time and kind. Nothing is clamped or changed: the user is told.
//!
//! # Precision
//!
//! Rapier stores poses in `f32`: a coordinate near 0.1 m resolves to about 7e-9 m, so a path
//! length read from poses carries up to ~1e-8 m of rounding per point. The path velocity is
//! never differenced from `f32` positions (over a 5e-5 s step that would be ~2e-4 m/s of
//! noise); it comes from the bodies' velocities, whose `f32` rounding is 6e-8 relative, or from
//! a driver in `f64`. Across sub-steps the model sees `f64` lengths, so their backward
//! difference is the path's slope to `f64` rounding.

mod arena;
mod clock;
mod driver;
mod loads;

use std::ops::{Index, IndexMut};

use muscle::MuscleInput;
use rapier3d::dynamics::{RigidBodyHandle, RigidBodySet};
use rapier3d::geometry::ColliderSet;
use rapier3d::prelude::PhysicsWorld;

pub use arena::MuscleHandle;
pub use clock::{MAX_SUB_STEPS, SubStepping, WHOLE_MULTIPLE_TOLERANCE};
pub use driver::BodyDriver;

use crate::actuator::MuscleActuator;
use crate::error::ActuatorError;
use crate::path::{BodyMotion, PathKinematics};
use arena::Arena;
use clock::{Clock, SubStepRefusal, SubSteps, check_rigid_step};
use driver::Drivers;
use loads::Loads;

/// A rigid step begun by [`MuscleSet::begin_step`] and not yet ended.
#[derive(Debug, Clone, Copy)]
struct Pending {
    /// How far the set's time moves when the step ends, s.
    advance_s: f64,
}

/// The muscles of a scene, stepped in lockstep with the rigid bodies (see the module docs).
#[derive(Debug, Default)]
pub struct MuscleSet {
    muscles: Arena,
    drivers: Drivers,
    loads: Loads,
    scratch: PathKinematics,
    clock: Clock,
    sub_stepping: SubStepping,
    pending: Option<Pending>,
}

/// # The muscles
impl MuscleSet {
    /// An empty set at time 0, with [`SubStepping::Nearest`].
    pub fn new() -> Self {
        Self::default()
    }

    /// Number of muscles.
    pub fn len(&self) -> usize {
        self.muscles.len()
    }

    /// Whether the set has no muscle.
    pub fn is_empty(&self) -> bool {
        self.muscles.len() == 0
    }

    /// Adds a muscle, in O(1) (a removed muscle's slot is reused, under a new handle).
    pub fn insert(&mut self, actuator: MuscleActuator) -> MuscleHandle {
        self.muscles.insert(actuator)
    }

    /// Removes a muscle and returns it. Its loads are only ever on the bodies during a rigid
    /// step, so nothing of it stays behind.
    pub fn remove(&mut self, handle: MuscleHandle) -> Option<MuscleActuator> {
        self.muscles.remove(handle)
    }

    /// Whether `handle` refers to a muscle of the set.
    pub fn contains(&self, handle: MuscleHandle) -> bool {
        self.muscles.get(handle).is_some()
    }

    /// The muscle of `handle`, if it is in the set.
    pub fn get(&self, handle: MuscleHandle) -> Option<&MuscleActuator> {
        self.muscles.get(handle)
    }

    /// The muscle of `handle`, mutably.
    pub fn get_mut(&mut self, handle: MuscleHandle) -> Option<&mut MuscleActuator> {
        self.muscles.get_mut(handle)
    }

    /// The muscles and their handles, in slot order (the insertion order until a removed
    /// muscle's slot is reused); also the order in which they are stepped.
    pub fn iter(&self) -> impl Iterator<Item = (MuscleHandle, &MuscleActuator)> {
        self.muscles.iter()
    }

    /// The muscles and their handles, mutably, in slot order.
    pub fn iter_mut(&mut self) -> impl Iterator<Item = (MuscleHandle, &mut MuscleActuator)> {
        self.muscles.iter_mut()
    }
}

/// Indexing by handle panics if the handle is stale (its muscle was removed) or from another
/// set, as Rapier's sets do; [`MuscleSet::get`] is the non-panicking form.
impl Index<MuscleHandle> for MuscleSet {
    type Output = MuscleActuator;

    fn index(&self, handle: MuscleHandle) -> &MuscleActuator {
        self.get(handle)
            .unwrap_or_else(|| panic!("no muscle with handle {handle:?} in the set"))
    }
}

/// See [`Index`]: panics on a stale handle only.
impl IndexMut<MuscleHandle> for MuscleSet {
    fn index_mut(&mut self, handle: MuscleHandle) -> &mut MuscleActuator {
        self.get_mut(handle)
            .unwrap_or_else(|| panic!("no muscle with handle {handle:?} in the set"))
    }
}

/// # Time, sub-steps and drivers
impl MuscleSet {
    /// The time of the muscles, s: advanced by every rigid step (see the module docs).
    pub fn time_s(&self) -> f64 {
        self.clock.time_s()
    }

    /// Sets the time the next step starts from (before the first step: the scene's start time).
    pub fn set_time_s(&mut self, time_s: f64) {
        self.clock.set(time_s);
    }

    /// How rigid steps are divided into muscle sub-steps.
    pub fn sub_stepping(&self) -> SubStepping {
        self.sub_stepping
    }

    /// Chooses how rigid steps are divided into muscle sub-steps.
    pub fn set_sub_stepping(&mut self, sub_stepping: SubStepping) {
        self.sub_stepping = sub_stepping;
    }

    /// Drives `body` (a kinematic body) with `driver`, its exact motion as a function of time,
    /// from now on (replacing an earlier driver of the body). The set moves the body in Rapier
    /// accordingly (its next kinematic position at the start of every rigid step, its pose
    /// exactly at the end of it), and every muscle reads the driver's `f64` motion instead of
    /// Rapier's `f32` state: see step 2 of the module docs.
    pub fn drive(
        &mut self,
        body: RigidBodyHandle,
        driver: impl Fn(f64) -> BodyMotion + Send + 'static,
    ) {
        self.drivers.insert(body, Box::new(driver));
    }

    /// Stops driving `body`; returns whether it was driven.
    pub fn stop_driving(&mut self, body: RigidBodyHandle) -> bool {
        self.drivers.remove(body)
    }
}

/// # Stepping
impl MuscleSet {
    /// Initialises every muscle that has not started yet at the current poses and time (with
    /// path velocity 0, as the reference stepping starts), so that its output, tension and
    /// point forces at the start time can be read before the first step. The stepping calls
    /// do this themselves when needed.
    ///
    /// `colliders` is read for the bodies of a new muscle: Rapier computes a body's mass
    /// properties lazily, in its first rigid step, so the set refreshes them from the
    /// colliders, so that the muscle's first moments are taken about the right centre of mass.
    pub fn initialize(
        &mut self,
        bodies: &mut RigidBodySet,
        colliders: &ColliderSet,
    ) -> Result<(), ActuatorError> {
        let time_s = self.clock.time_s();
        for actuator in self.muscles.actuators_mut() {
            if actuator.initialized {
                continue;
            }
            for body in actuator.path.bodies() {
                if let Some(rb) = bodies.get_mut(body)
                    && rb.is_dynamic()
                {
                    rb.recompute_mass_properties_from_colliders(colliders);
                }
            }
            let drivers = &self.drivers;
            actuator
                .path
                .evaluate(&actuator.name, time_s, &mut actuator.kinematics, |h| {
                    drivers.motion(h, time_s, bodies)
                })?;
            let input = MuscleInput {
                time_s,
                path_length_m: actuator.kinematics.length_m,
                path_velocity_m_per_s: 0.0,
                control: actuator.control.at(time_s),
            };
            let output = actuator
                .model
                .initialize(&input)
                .map_err(|e| model_error(actuator, e))?;
            actuator.last_input = Some(input);
            actuator.last_output = Some(output);
            actuator.applied_tension_n = output.force_n.unwrap_or(0.0);
            actuator.initialized = true;
            actuator.check_range(time_s);
        }
        Ok(())
    }

    /// One rigid step of a [`PhysicsWorld`]: [`MuscleSet::begin_step`] with the world's own
    /// `integration_parameters.dt`, `world.step()`, [`MuscleSet::end_step`].
    pub fn step_world(&mut self, world: &mut PhysicsWorld) -> Result<(), ActuatorError> {
        let dt = world.integration_parameters.dt;
        self.begin_step(&mut world.bodies, &world.colliders, dt)?;
        world.step();
        self.end_step(&mut world.bodies);
        Ok(())
    }

    /// One rigid step of `dt_s` (`f32` or `f64`, s) run by `rigid_step`, which gets the bodies
    /// and colliders back (e.g. `|bodies, colliders| pipeline.step(.., bodies, colliders, ..)`)
    /// and whose result is returned: [`MuscleSet::begin_step`], `rigid_step`,
    /// [`MuscleSet::end_step`].
    pub fn step<R>(
        &mut self,
        bodies: &mut RigidBodySet,
        colliders: &mut ColliderSet,
        dt_s: impl Into<f64>,
        rigid_step: impl FnOnce(&mut RigidBodySet, &mut ColliderSet) -> R,
    ) -> Result<R, ActuatorError> {
        self.begin_step(bodies, colliders, dt_s)?;
        let result = rigid_step(bodies, colliders);
        self.end_step(bodies);
        Ok(result)
    }

    /// Advances every muscle over the coming rigid step of `dt_s` (`f32` or `f64`, s) and puts
    /// their loads on the bodies, after saving the bodies' user accumulators; drivers give
    /// their bodies the next kinematic position. Run the rigid step next, then
    /// [`MuscleSet::end_step`]. On an error no load has been added and the step is not begun.
    pub fn begin_step(
        &mut self,
        bodies: &mut RigidBodySet,
        colliders: &ColliderSet,
        dt_s: impl Into<f64>,
    ) -> Result<(), ActuatorError> {
        let dt_s = dt_s.into();
        if self.pending.is_some() {
            return Err(ActuatorError::StepOrder);
        }
        check_rigid_step(dt_s)?;
        self.initialize(bodies, colliders)?;
        if dt_s == 0.0 {
            self.pending = Some(Pending { advance_s: 0.0 });
            return Ok(());
        }
        let time_s = self.clock.time_s();
        let mut advance_s = None;
        self.loads.clear();
        for actuator in self.muscles.actuators_mut() {
            let reference_step_s = actuator.model.reference_time_step_s();
            let sub_steps = self
                .sub_stepping
                .sub_steps(dt_s, reference_step_s)
                .map_err(|refusal| match refusal {
                    SubStepRefusal::NotWholeMultiple => ActuatorError::NotWholeMultiple {
                        muscle: actuator.name.clone(),
                        model: actuator.model.name(),
                        rigid_dt_s: dt_s,
                        model_dt_s: reference_step_s,
                    },
                    SubStepRefusal::TooMany { count } => ActuatorError::TooManySubSteps {
                        muscle: actuator.name.clone(),
                        rigid_dt_s: dt_s,
                        model_dt_s: reference_step_s,
                        count,
                    },
                })?;
            if sub_steps.step_s == reference_step_s {
                advance_s.get_or_insert(sub_steps.span_s());
            }
            let context = StepContext {
                time_s,
                sub_steps,
                drivers: &self.drivers,
                bodies,
            };
            advance_muscle(actuator, &context, &mut self.scratch)?;
        }
        for (_, actuator) in self.muscles.iter() {
            self.loads.add_muscle(actuator, bodies);
        }
        self.loads.apply(bodies);
        let advance_s = advance_s.unwrap_or(dt_s);
        self.drivers.set_next_poses(time_s + advance_s, bodies);
        self.pending = Some(Pending { advance_s });
        Ok(())
    }

    /// Ends the rigid step begun by [`MuscleSet::begin_step`]: takes the muscles' loads off
    /// by restoring every loaded body's user force and torque exactly, places driven bodies at
    /// their drivers' poses, and advances the set's time. Does nothing without a begun step.
    pub fn end_step(&mut self, bodies: &mut RigidBodySet) {
        let Some(pending) = self.pending.take() else {
            return;
        };
        self.loads.restore(bodies);
        self.clock.advance(pending.advance_s);
        if pending.advance_s != 0.0 {
            self.drivers.set_poses(self.clock.time_s(), bodies);
        }
    }
}

/// What one muscle's sub-steps need to know of the rigid step.
struct StepContext<'a> {
    time_s: f64,
    sub_steps: SubSteps,
    drivers: &'a Drivers,
    bodies: &'a RigidBodySet,
}

fn model_error(actuator: &MuscleActuator, source: muscle::ModelError) -> ActuatorError {
    ActuatorError::Model {
        muscle: actuator.name.clone(),
        source,
    }
}

/// Steps 1 and 2 of the scheme for one muscle.
fn advance_muscle(
    actuator: &mut MuscleActuator,
    context: &StepContext<'_>,
    scratch: &mut PathKinematics,
) -> Result<(), ActuatorError> {
    let StepContext {
        time_s,
        sub_steps,
        drivers,
        bodies,
    } = *context;
    actuator
        .path
        .evaluate(&actuator.name, time_s, &mut actuator.kinematics, |h| {
            drivers.motion(h, time_s, bodies)
        })?;
    let length = actuator.kinematics.length_m;
    let velocity = actuator.kinematics.velocity_m_per_s;
    let driven = actuator
        .path
        .bodies()
        .all(|b| drivers.drives(b) || bodies.get(b).is_some_and(|rb| rb.is_fixed()));
    let n = sub_steps.count;
    let predicted_end = length + velocity * sub_steps.span_s();
    let mut previous = length;
    let mut sum = 0.0;
    for k in 1..=n {
        let sub_time_s = time_s + k as f64 * sub_steps.step_s;
        let sub_length = if driven {
            actuator
                .path
                .evaluate(&actuator.name, sub_time_s, scratch, |h| {
                    drivers.motion(h, sub_time_s, bodies)
                })?;
            scratch.length_m
        } else {
            length + (predicted_end - length) * (k as f64 / n as f64)
        };
        let input = MuscleInput {
            time_s: sub_time_s,
            path_length_m: sub_length,
            path_velocity_m_per_s: (sub_length - previous) / sub_steps.step_s,
            control: actuator.control.at(sub_time_s),
        };
        previous = sub_length;
        let output = actuator
            .model
            .step(&input, sub_steps.step_s)
            .map_err(|e| model_error(actuator, e))?;
        sum += output.force_n.unwrap_or(0.0);
        actuator.last_input = Some(input);
        actuator.last_output = Some(output);
        actuator.check_range(sub_time_s);
    }
    actuator.applied_tension_n = sum / n as f64;
    Ok(())
}
