//! The frontal sled: a half-sine pulse, a kinematically driven base carrying a rigid seat pan,
//! seat back and footrest, and the belt bands anchored to it.
//!
//! The sled starts at rest and is accelerated rearwards (−x) by the pulse
//! `a(t) = −A·sin(π(t − t₀)/T)` for `t₀ ≤ t ≤ t₀ + T`, then moves on at `−Δv`,
//! `Δv = 2AT/π`: in the sled's frame this is the same as a vehicle braking from `Δv` to rest
//! (Galilean invariance), and the occupant moves forward (+x) relative to the sled.

use rapier3d::dynamics::{CoefficientCombineRule, RigidBodyBuilder, RigidBodyHandle};
use rapier3d::geometry::ColliderBuilder;
use rapier3d::math::glamx::glam::DVec3;
use rapier3d::math::{Pose, Real, Rotation, Vector};
use rapier3d::prelude::PhysicsWorld;

use crate::body::Body;
use crate::scene_file::SledSpec;

/// Standard gravity, m/s² (the unit `g` of the pulses).
pub const STANDARD_GRAVITY_M_PER_S2: f64 = 9.80665;

/// The half-sine sled pulse, along x.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pulse {
    /// Peak acceleration magnitude, m/s².
    pub peak_m_per_s2: f64,
    /// Duration, s.
    pub duration_s: f64,
    /// Onset, s.
    pub onset_s: f64,
}

impl Pulse {
    /// The pulse of a sled spec.
    pub fn of(spec: &SledSpec) -> Self {
        Self {
            peak_m_per_s2: spec.peak_acceleration_g * STANDARD_GRAVITY_M_PER_S2,
            duration_s: spec.pulse_duration_s,
            onset_s: spec.onset_s,
        }
    }

    /// The velocity change of the whole pulse, m/s: `2AT/π`.
    pub fn delta_v_m_per_s(&self) -> f64 {
        2.0 * self.peak_m_per_s2 * self.duration_s / std::f64::consts::PI
    }

    /// Sled acceleration at `t`, m/s² (negative: rearwards).
    pub fn acceleration(&self, t: f64) -> f64 {
        let tau = t - self.onset_s;
        if (0.0..=self.duration_s).contains(&tau) {
            -self.peak_m_per_s2 * (std::f64::consts::PI * tau / self.duration_s).sin()
        } else {
            0.0
        }
    }

    /// Sled velocity at `t`, m/s.
    pub fn velocity(&self, t: f64) -> f64 {
        let (a, period) = (self.peak_m_per_s2, self.duration_s);
        let tau = (t - self.onset_s).clamp(0.0, period);
        -a * period / std::f64::consts::PI * (1.0 - (std::f64::consts::PI * tau / period).cos())
    }

    /// Sled displacement at `t`, m.
    pub fn position(&self, t: f64) -> f64 {
        let (a, period) = (self.peak_m_per_s2, self.duration_s);
        let k = period / std::f64::consts::PI;
        let tau = (t - self.onset_s).max(0.0);
        if tau <= period {
            -a * k * (tau - k * (tau / k).sin())
        } else {
            -a * k * period - self.delta_v_m_per_s() * (tau - period)
        }
    }
}

/// Size of the seat parts, m (half extents).
const SEAT_PAN_HALF_EXTENTS_M: [f64; 3] = [0.25, 0.02, 0.25];
const SEAT_BACK_HALF_EXTENTS_M: [f64; 3] = [0.02, 0.35, 0.25];
const FOOTREST_HALF_EXTENTS_M: [f64; 3] = [0.2, 0.02, 0.3];

/// Where the seat parts go, from the seated body's contact shapes: the seat pan's top under
/// the lowest point of the pelvis and thighs, from the seat back to 1 cm behind the shanks; the
/// seat back's front behind the rearmost point of the pelvis and torso; the footrest's top
/// under the lowest point of the feet.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeatGeometry {
    /// Height of the seat pan's top, m.
    pub pan_top_m: f64,
    /// x of the seat pan's rear end (the seat back's front), m.
    pub back_front_m: f64,
    /// x of the seat pan's front: 1 cm behind the shanks, m.
    pub pan_front_m: f64,
    /// Height of the footrest's top, m.
    pub footrest_top_m: f64,
    /// x of the feet's centre, m.
    pub footrest_centre_x_m: f64,
}

impl SeatGeometry {
    /// Measures the seated body.
    pub fn of(body: &Body, world: &PhysicsWorld) -> Self {
        let aabb = |links: &[&str]| {
            let mut lo = DVec3::splat(f64::INFINITY);
            let mut hi = DVec3::splat(f64::NEG_INFINITY);
            for name in links {
                let Some(handle) = body.link(name) else {
                    continue;
                };
                for c in world.bodies[handle].colliders() {
                    let b = world.colliders[*c].compute_aabb();
                    lo = lo.min(b.mins.as_dvec3());
                    hi = hi.max(b.maxs.as_dvec3());
                }
            }
            (lo, hi)
        };
        let (seat_lo, _) = aabb(&["pelvis", "thigh_r", "thigh_l"]);
        let (back_lo, _) = aabb(&["pelvis", "torso"]);
        let (feet_lo, feet_hi) = aabb(&["foot_r", "foot_l"]);
        let (shank_lo, _) = aabb(&["shank_r", "shank_l"]);
        Self {
            pan_top_m: seat_lo.y,
            back_front_m: back_lo.x,
            pan_front_m: shank_lo.x - 0.01,
            footrest_top_m: feet_lo.y,
            footrest_centre_x_m: 0.5 * (feet_lo.x + feet_hi.x),
        }
    }
}

/// The sled: its kinematic body and its pulse.
#[derive(Debug, Clone)]
pub struct Sled {
    /// The sled body (the sled frame is the world frame at t = 0).
    pub body: RigidBodyHandle,
    /// The pulse.
    pub pulse: Pulse,
    /// The seat geometry it was built with.
    pub seat: SeatGeometry,
}

impl Sled {
    /// Builds the sled's body with the seat pan, seat back and footrest under and behind the
    /// seated body (all with friction `spec.seat_friction`, combined with the body's by the
    /// minimum, so the stated coefficient is the one that acts).
    pub fn build(spec: &SledSpec, body: &Body, world: &mut PhysicsWorld) -> Self {
        let seat = SeatGeometry::of(body, world);
        let handle = world
            .bodies
            .insert(RigidBodyBuilder::kinematic_position_based().can_sleep(false));
        let friction = spec.seat_friction as Real;
        let part = |half: [f64; 3], centre: DVec3, angle: f64| {
            ColliderBuilder::cuboid(half[0] as Real, half[1] as Real, half[2] as Real)
                .position(Pose::from_parts(
                    centre.as_vec3(),
                    Rotation::from_rotation_z(angle as Real),
                ))
                .friction(friction)
                .friction_combine_rule(CoefficientCombineRule::Min)
        };
        let pan_length = (seat.pan_front_m - seat.back_front_m).max(0.2);
        let pan_half = [
            0.5 * pan_length,
            SEAT_PAN_HALF_EXTENTS_M[1],
            SEAT_PAN_HALF_EXTENTS_M[2],
        ];
        let pan_centre = DVec3::new(
            seat.back_front_m + pan_half[0],
            seat.pan_top_m - pan_half[1],
            0.0,
        );
        // The seat back leans back by the angle about its bottom front edge.
        let angle = spec.seat_back_angle_rad;
        let [bx, by, _] = SEAT_BACK_HALF_EXTENTS_M;
        let edge = DVec3::new(seat.back_front_m, seat.pan_top_m, 0.0);
        let back_centre = edge
            + DVec3::new(
                -bx * angle.cos() - by * angle.sin(),
                by * angle.cos() - bx * angle.sin(),
                0.0,
            );
        let foot_half = FOOTREST_HALF_EXTENTS_M;
        let foot_centre = DVec3::new(
            seat.footrest_centre_x_m,
            seat.footrest_top_m - foot_half[1],
            0.0,
        );
        for collider in [
            part(pan_half, pan_centre, 0.0),
            part(SEAT_BACK_HALF_EXTENTS_M, back_centre, angle),
            part(foot_half, foot_centre, 0.0),
        ] {
            world
                .colliders
                .insert_with_parent(collider, handle, &mut world.bodies);
        }
        Self {
            body: handle,
            pulse: Pulse::of(spec),
            seat,
        }
    }

    /// Sets the sled's pose for the end of the step `[t, t + dt]` (call before the rigid step).
    pub fn drive(&self, world: &mut PhysicsWorld, t_next_s: f64) {
        let x = self.pulse.position(t_next_s);
        world.bodies[self.body]
            .set_next_kinematic_position(Pose::from_translation(Vector::new(x as Real, 0.0, 0.0)));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn half_sine_matches_peak_and_delta_v_of_the_sheet() {
        // human_body README §6(a): 2.5 g over 0.0854 s gives Δv 1.333 m/s; 5 g over
        // 0.0863 s gives 2.694 m/s.
        for (g, period, dv) in [(2.5, 0.0854, 1.3333), (5.0, 0.0863, 2.6944)] {
            let p = Pulse {
                peak_m_per_s2: g * STANDARD_GRAVITY_M_PER_S2,
                duration_s: period,
                onset_s: 0.02,
            };
            assert!(
                (p.delta_v_m_per_s() - dv).abs() < 2e-3,
                "{}",
                p.delta_v_m_per_s()
            );
            assert!((p.velocity(1.0) + p.delta_v_m_per_s()).abs() < 1e-12);
            let peak = p.acceleration(0.02 + period / 2.0);
            assert!((peak + g * STANDARD_GRAVITY_M_PER_S2).abs() < 1e-9);
            // Position and velocity are the integrals of velocity and acceleration.
            let h = 1e-6;
            for t in [0.03, 0.06, 0.1, 0.2] {
                let dv = (p.velocity(t + h) - p.velocity(t - h)) / (2.0 * h);
                let dx = (p.position(t + h) - p.position(t - h)) / (2.0 * h);
                assert!((dv - p.acceleration(t)).abs() < 1e-4);
                assert!((dx - p.velocity(t)).abs() < 1e-6);
            }
            assert_eq!(p.position(0.01), 0.0);
        }
    }
}
