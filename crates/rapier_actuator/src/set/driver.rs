//! Kinematic drivers: bodies whose motion is a known function of time.

use rapier3d::dynamics::{RigidBodyHandle, RigidBodySet};

use crate::path::BodyMotion;

/// The exact `f64` motion of a driven body at a time, s: pose, velocity of the body frame's
/// origin and angular velocity (see [`BodyMotion::exact`]).
pub type BodyDriver = Box<dyn Fn(f64) -> BodyMotion + Send>;

/// The driven bodies of a set.
#[derive(Default)]
pub(crate) struct Drivers {
    drivers: Vec<(RigidBodyHandle, BodyDriver)>,
}

impl Drivers {
    /// Drives `body` with `driver`, replacing an earlier driver of the same body.
    pub fn insert(&mut self, body: RigidBodyHandle, driver: BodyDriver) {
        match self.drivers.iter_mut().find(|(b, _)| *b == body) {
            Some(entry) => entry.1 = driver,
            None => self.drivers.push((body, driver)),
        }
    }

    /// Stops driving `body`; whether it was driven.
    pub fn remove(&mut self, body: RigidBodyHandle) -> bool {
        let before = self.drivers.len();
        self.drivers.retain(|(b, _)| *b != body);
        self.drivers.len() != before
    }

    /// Whether `body` is driven.
    pub fn drives(&self, body: RigidBodyHandle) -> bool {
        self.drivers.iter().any(|(b, _)| *b == body)
    }

    /// The motion of `body` at `time_s`: its driver's if it is driven, else Rapier's state
    /// (`None` for a body that does not exist).
    pub fn motion(
        &self,
        body: RigidBodyHandle,
        time_s: f64,
        bodies: &RigidBodySet,
    ) -> Option<BodyMotion> {
        match self.drivers.iter().find(|(b, _)| *b == body) {
            Some((_, driver)) => Some(driver(time_s)),
            None => bodies.get(body).map(BodyMotion::of_rapier_body),
        }
    }

    /// Gives every driven body that exists its pose at `time_s` as Rapier's next kinematic
    /// position (reached at the end of the coming rigid step).
    pub fn set_next_poses(&self, time_s: f64, bodies: &mut RigidBodySet) {
        for (body, driver) in &self.drivers {
            if let Some(rb) = bodies.get_mut(*body) {
                rb.set_next_kinematic_position(driver(time_s).pose.to_rapier());
            }
        }
    }

    /// Places every driven body that exists exactly at its pose at `time_s`.
    pub fn set_poses(&self, time_s: f64, bodies: &mut RigidBodySet) {
        for (body, driver) in &self.drivers {
            if let Some(rb) = bodies.get_mut(*body) {
                rb.set_position(driver(time_s).pose.to_rapier(), false);
            }
        }
    }
}

impl std::fmt::Debug for Drivers {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_list()
            .entries(self.drivers.iter().map(|(b, _)| b))
            .finish()
    }
}
