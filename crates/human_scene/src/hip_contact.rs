//! A compliant contact between the hip region (pelvis and thighs) and the floor, standing for
//! the soft tissue over the greater trochanter, which rigid contact shapes lack.
//!
//! Rapier's contact between these shapes and the floor is switched off (collision groups);
//! instead, the deepest point of each shape below the floor (a corner of the pelvis box, the
//! lower end of a thigh capsule) carries a normal force `F = max(0, k·d − c·v_y)` (`d` the
//! depth, `v_y` the point's vertical velocity) and a regularized Coulomb friction
//! `−min(μ·F, c_t·|v_t|)·v̂_t` on its horizontal velocity `v_t`. The hip contact force of a
//! fall is the sum of the normal forces. The pelvis counts as touching when the pelvis box or
//! the hip end of a thigh capsule (the greater trochanter region) carries a force.

use rapier_actuator::BodyMotion;
use rapier_actuator::convert::pose_to_f64;
use rapier3d::dynamics::RigidBodyHandle;
use rapier3d::geometry::{ColliderHandle, Group, InteractionGroups};
use rapier3d::math::glamx::glam::DVec3;
use rapier3d::prelude::PhysicsWorld;

/// Tangential damping of the regularized friction, N·s/m: sticks below ~μF/c_t of sliding
/// speed.
pub const FRICTION_DAMPING_N_S_PER_M: f64 = 2000.0;

/// The membership of the floor's contact shapes, which the hip shapes do not collide with.
pub const FLOOR_GROUP: Group = Group::GROUP_2;

/// The compliant contact of the hip shapes with the floor at y = 0.
#[derive(Debug, Clone)]
pub struct HipContact {
    shapes: Vec<(RigidBodyHandle, ColliderHandle)>,
    stiffness_n_per_m: f64,
    damping_n_s_per_m: f64,
    friction: f64,
    force_n: f64,
    touching_pelvis: bool,
    pelvis: Option<RigidBodyHandle>,
}

impl HipContact {
    /// The contact of the colliders of `links` (pelvis and thighs) with the floor, whose
    /// colliders `floor` get [`FLOOR_GROUP`] as membership; the hip colliders stop colliding
    /// with that group.
    pub fn new(
        world: &mut PhysicsWorld,
        links: &[RigidBodyHandle],
        pelvis: Option<RigidBodyHandle>,
        floor: &[ColliderHandle],
        stiffness_n_per_m: f64,
        damping_n_s_per_m: f64,
        friction: f64,
    ) -> Self {
        for f in floor {
            world.colliders[*f].set_collision_groups(InteractionGroups::new(
                FLOOR_GROUP,
                Group::ALL,
                Default::default(),
            ));
        }
        let mut shapes = Vec::new();
        for &body in links {
            for c in world.bodies[body].colliders().to_vec() {
                world.colliders[c].set_collision_groups(InteractionGroups::new(
                    Group::GROUP_1,
                    Group::ALL ^ FLOOR_GROUP,
                    Default::default(),
                ));
                shapes.push((body, c));
            }
        }
        Self {
            shapes,
            stiffness_n_per_m,
            damping_n_s_per_m,
            friction,
            force_n: 0.0,
            touching_pelvis: false,
            pelvis,
        }
    }

    /// Adds this step's contact forces to the hip bodies (call after their forces were reset).
    pub fn apply(&mut self, world: &mut PhysicsWorld) {
        self.force_n = 0.0;
        self.touching_pelvis = false;
        for &(body, collider) in &self.shapes {
            let Some((point, at_hip)) = deepest_point(world, collider) else {
                continue;
            };
            let depth = -point.y;
            if depth <= 0.0 {
                continue;
            }
            let motion = BodyMotion::of_rapier_body(&world.bodies[body]);
            let v = motion.velocity_at(point);
            let normal = (self.stiffness_n_per_m * depth - self.damping_n_s_per_m * v.y).max(0.0);
            if normal == 0.0 {
                continue;
            }
            let tangential = DVec3::new(v.x, 0.0, v.z);
            let speed = tangential.length();
            let friction = if speed > 0.0 {
                -tangential / speed
                    * (self.friction * normal).min(FRICTION_DAMPING_N_S_PER_M * speed)
            } else {
                DVec3::ZERO
            };
            let force = DVec3::new(0.0, normal, 0.0) + friction;
            world.bodies[body].add_force_at_point(force.as_vec3(), point.as_vec3(), true);
            self.force_n += normal;
            if Some(body) == self.pelvis || at_hip {
                self.touching_pelvis = true;
            }
        }
    }

    /// The sum of the normal forces of the last [`HipContact::apply`], N.
    pub fn force_n(&self) -> f64 {
        self.force_n
    }

    /// Whether the pelvis touched the floor in the last [`HipContact::apply`].
    pub fn pelvis_touching(&self) -> bool {
        self.touching_pelvis
    }
}

/// The lowest point of a collider (a box corner, a capsule's or ball's lowest surface point),
/// m, and whether it is at a capsule's end nearer its link's origin (for a thigh: the hip);
/// `None` for other shapes.
fn deepest_point(world: &PhysicsWorld, collider: ColliderHandle) -> Option<(DVec3, bool)> {
    let c = &world.colliders[collider];
    let pose = pose_to_f64(c.position());
    let shape = c.shape();
    if let Some(cuboid) = shape.as_cuboid() {
        let h = cuboid.half_extents.as_dvec3();
        let mut lowest: Option<DVec3> = None;
        for sx in [-1.0, 1.0] {
            for sy in [-1.0, 1.0] {
                for sz in [-1.0, 1.0] {
                    let p = pose.transform_point(DVec3::new(sx * h.x, sy * h.y, sz * h.z));
                    if lowest.is_none_or(|l| p.y < l.y) {
                        lowest = Some(p);
                    }
                }
            }
        }
        lowest.map(|p| (p, false))
    } else if let Some(capsule) = shape.as_capsule() {
        // Capsule ends in the link frame: the one nearer the link origin is the proximal end.
        let local = c
            .position_wrt_parent()
            .map_or(rapier_actuator::convert::PoseF64::IDENTITY, pose_to_f64);
        let (la, lb) = (
            local.transform_point(capsule.segment.a.as_dvec3()),
            local.transform_point(capsule.segment.b.as_dvec3()),
        );
        let a = pose.transform_point(capsule.segment.a.as_dvec3());
        let b = pose.transform_point(capsule.segment.b.as_dvec3());
        let (end, proximal) = if a.y < b.y {
            (a, la.length() < lb.length())
        } else {
            (b, lb.length() < la.length())
        };
        Some((
            end - DVec3::new(0.0, f64::from(capsule.radius), 0.0),
            proximal,
        ))
    } else {
        shape.as_ball().map(|ball| {
            (
                pose.translation_m - DVec3::new(0.0, f64::from(ball.radius), 0.0),
                false,
            )
        })
    }
}
