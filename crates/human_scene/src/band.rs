//! Belt bands: tension-only spring-dampers along a polyline from a sled anchor over points on
//! the body to another sled anchor.
//!
//! `T = max(0, T₀ + k·(L − L₀) + c·dL/dt)` while the band is taut (`T₀ + k·(L − L₀) > 0`),
//! else 0, with `L₀` the length at the start, `T₀` the pretension, `k` the stiffness and `c`
//! the damping. The band is fixed to the body at its points (it does not slide over them).
//! Like a muscle, each segment pulls its two end points towards each other with `T`.

use rapier_actuator::{BodyMotion, MusclePath, PathKinematics, PathPoint};
use rapier3d::dynamics::RigidBodyHandle;
use rapier3d::math::glamx::glam::DVec3;
use rapier3d::prelude::PhysicsWorld;

use crate::body::Body;
use crate::error::HumanSceneError;
use crate::scene_file::{BandSpec, BeltSpec};

/// One belt band.
#[derive(Debug, Clone)]
pub struct Band {
    /// Its name.
    pub name: String,
    path: MusclePath,
    initial_length_m: f64,
    stiffness_n_per_m: f64,
    damping_n_s_per_m: f64,
    pretension_n: f64,
    kinematics: PathKinematics,
    tension_n: f64,
}

impl Band {
    /// The band of `spec` between the sled body `sled` and the body's links.
    pub fn build(
        spec: &BandSpec,
        belts: &BeltSpec,
        body: &Body,
        sled: RigidBodyHandle,
        world: &PhysicsWorld,
        scene: &std::path::Path,
    ) -> Result<Self, HumanSceneError> {
        let mut points = Vec::new();
        for (k, p) in spec.path.iter().enumerate() {
            let handle = if p.link == "sled" {
                sled
            } else {
                body.link(&p.link).ok_or_else(|| HumanSceneError::Field {
                    file: scene.to_path_buf(),
                    field: format!("sled.belts.band `{}`.path[{k}].link", spec.name),
                    message: format!("the body has no link `{}`", p.link),
                })?
            };
            points.push(PathPoint::fixed(handle, DVec3::from_array(p.point_m)));
        }
        let path = MusclePath::new(&spec.name, points, &world.bodies).map_err(|source| {
            HumanSceneError::Actuator {
                scene: scene.to_path_buf(),
                time_s: 0.0,
                source: Box::new(source),
            }
        })?;
        let mut kinematics = PathKinematics::default();
        path.evaluate(&spec.name, 0.0, &mut kinematics, |h| {
            world.bodies.get(h).map(BodyMotion::of_rapier_body)
        })
        .map_err(|source| HumanSceneError::Actuator {
            scene: scene.to_path_buf(),
            time_s: 0.0,
            source: Box::new(source),
        })?;
        Ok(Self {
            name: spec.name.clone(),
            initial_length_m: kinematics.length_m,
            path,
            stiffness_n_per_m: belts.stiffness_n_per_m,
            damping_n_s_per_m: belts.damping_n_s_per_m,
            pretension_n: belts.pretension_n,
            kinematics,
            tension_n: belts.pretension_n,
        })
    }

    /// Evaluates the band at the bodies' current state and adds its forces to the bodies
    /// (call after the bodies' forces were reset for the step).
    pub fn apply(
        &mut self,
        world: &mut PhysicsWorld,
        time_s: f64,
    ) -> Result<(), rapier_actuator::ActuatorError> {
        let bodies = &world.bodies;
        self.path
            .evaluate(&self.name, time_s, &mut self.kinematics, |h| {
                bodies.get(h).map(BodyMotion::of_rapier_body)
            })?;
        let k = &self.kinematics;
        let elastic =
            self.pretension_n + self.stiffness_n_per_m * (k.length_m - self.initial_length_m);
        self.tension_n = if elastic > 0.0 {
            (elastic + self.damping_n_s_per_m * k.velocity_m_per_s).max(0.0)
        } else {
            0.0
        };
        if self.tension_n == 0.0 {
            return Ok(());
        }
        k.for_each_point_force(self.tension_n, |body, force, point| {
            if let Some(rb) = world.bodies.get_mut(body)
                && rb.is_dynamic()
            {
                rb.add_force_at_point(force.as_vec3(), point.as_vec3(), true);
            }
        });
        Ok(())
    }

    /// The tension of the last [`Band::apply`], N.
    pub fn tension_n(&self) -> f64 {
        self.tension_n
    }

    /// The length at the start, m.
    pub fn initial_length_m(&self) -> f64 {
        self.initial_length_m
    }

    /// The band's points, length and velocity at the last [`Band::apply`].
    pub fn kinematics(&self) -> &PathKinematics {
        &self.kinematics
    }
}
