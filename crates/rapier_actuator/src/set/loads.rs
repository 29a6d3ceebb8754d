//! The loads the muscles put on the bodies for one rigid step, and the user's own force and
//! torque accumulators, saved before and restored exactly after that step.

use rapier3d::dynamics::{RigidBodyHandle, RigidBodySet};
use rapier3d::math::Vector;
use rapier3d::math::glamx::glam::DVec3;

use crate::actuator::MuscleActuator;
use crate::convert::{vector_to_f64, vector_to_rapier};

/// Force and torque (about the body's centre of mass) of the muscles on one body.
#[derive(Debug, Clone, Copy)]
struct BodyLoad {
    body: RigidBodyHandle,
    force: DVec3,
    torque: DVec3,
}

/// A body's user force and torque as they were before the muscles' loads went in.
#[derive(Debug, Clone, Copy)]
struct SavedAccumulators {
    body: RigidBodyHandle,
    force: Vector,
    torque: Vector,
}

/// This rigid step's muscle loads, and what they replaced.
#[derive(Debug, Default)]
pub(crate) struct Loads {
    loads: Vec<BodyLoad>,
    saved: Vec<SavedAccumulators>,
}

impl Loads {
    /// Forgets the last step's loads (their buffers are kept: no allocation once warm).
    pub fn clear(&mut self) {
        self.loads.clear();
        self.saved.clear();
    }

    /// Adds one muscle's loads at its applied tension: each segment's pair of point forces,
    /// summed per body as force and torque about the body's centre of mass, and the work of
    /// its moving points as a generalized force on their coordinates (see
    /// `PathKinematics::coordinate_length_gradients_m_per_rad`).
    pub fn add_muscle(&mut self, actuator: &MuscleActuator, bodies: &RigidBodySet) {
        let tension = actuator.applied_tension_n;
        if tension == 0.0 {
            return;
        }
        let k = &actuator.kinematics;
        k.for_each_point_force(tension, |body, force, point| {
            let Some(rb) = bodies.get(body).filter(|rb| rb.is_dynamic()) else {
                return;
            };
            let torque = (point - vector_to_f64(rb.center_of_mass())).cross(force);
            self.add(body, force, torque);
        });
        for (c, coordinate) in actuator.path.coordinates().iter().enumerate() {
            let gradient = k.coordinate_length_gradients_m_per_rad[c];
            if gradient == 0.0 {
                continue;
            }
            let torque = k.coordinates[c].rate_covector * (-tension * gradient);
            for (body, torque) in [(coordinate.child, torque), (coordinate.parent, -torque)] {
                if bodies.get(body).is_some_and(|rb| rb.is_dynamic()) {
                    self.add(body, DVec3::ZERO, torque);
                }
            }
        }
    }

    fn add(&mut self, body: RigidBodyHandle, force: DVec3, torque: DVec3) {
        match self.loads.iter_mut().find(|l| l.body == body) {
            Some(load) => {
                load.force += force;
                load.torque += torque;
            }
            None => self.loads.push(BodyLoad {
                body,
                force,
                torque,
            }),
        }
    }

    /// Saves the user's accumulators of every loaded body, then adds the loads (narrowed once
    /// to `f32`) to them, waking the bodies.
    pub fn apply(&mut self, bodies: &mut RigidBodySet) {
        self.saved.clear();
        for load in &self.loads {
            let Some(rb) = bodies.get_mut(load.body) else {
                continue;
            };
            self.saved.push(SavedAccumulators {
                body: load.body,
                force: rb.user_force(),
                torque: rb.user_torque(),
            });
            rb.add_force(vector_to_rapier(load.force), true);
            rb.add_torque(vector_to_rapier(load.torque), true);
        }
    }

    /// Puts back the accumulators saved by [`Loads::apply`], exactly (the saved values, not
    /// a subtraction), so that no muscle load outlives the rigid step.
    pub fn restore(&mut self, bodies: &mut RigidBodySet) {
        for saved in self.saved.drain(..) {
            let Some(rb) = bodies.get_mut(saved.body) else {
                continue;
            };
            rb.reset_forces(false);
            rb.reset_torques(false);
            rb.add_force(saved.force, false);
            rb.add_torque(saved.torque, false);
        }
    }
}
