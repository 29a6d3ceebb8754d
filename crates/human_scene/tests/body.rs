//! The body as a multibody: postures, moment-arm signs of the muscles from −dL/dq, and
//! energy conservation of the muscle-free body in free fall.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use human_scene::body::Body;
use human_scene::muscles::{build_muscles, read_muscle_set};
use human_scene::scene_file::PostureAngle;
use muscle::ModelId;
use rapier_actuator::convert::PoseF64;
use rapier_actuator::{BodyMotion, MuscleSet, PathKinematics};
use rapier3d::math::glamx::glam::DVec3;
use rapier3d::prelude::PhysicsWorld;

fn scenes() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/human")
}

fn posed(posture: &BTreeMap<String, PostureAngle>) -> (PhysicsWorld, Body) {
    let mut world = PhysicsWorld::new();
    let dir = scenes();
    let body = Body::load(
        &dir.join("body.urdf"),
        &dir.join("joints.toml"),
        &mut world,
        0.0,
    )
    .unwrap();
    body.set_posture(&mut world, PoseF64::IDENTITY, posture, &dir.join("test"))
        .unwrap();
    (world, body)
}

#[test]
fn postures_set_the_sheet_angles() {
    let mut posture = BTreeMap::new();
    posture.insert("hip_r".to_string(), PostureAngle::Ball([1.2, 0.2, -0.3]));
    posture.insert("hip_l".to_string(), PostureAngle::Ball([1.2, 0.2, -0.3]));
    posture.insert("knee_r".to_string(), PostureAngle::Hinge(-1.0));
    posture.insert(
        "lower_neck_C7T1".to_string(),
        PostureAngle::Ball([-0.3, 0.1, 0.2]),
    );
    let (world, body) = posed(&posture);
    for (name, want) in [
        ("hip_r", vec![1.2, 0.2, -0.3]),
        ("hip_l", vec![1.2, 0.2, -0.3]),
        ("knee_r", vec![-1.0]),
        ("lower_neck_C7T1", vec![-0.3, 0.1, 0.2]),
        ("elbow_r", vec![0.0]),
    ] {
        let joint = body.joint(name).unwrap();
        let got = body.joint_angles(&world, joint);
        for (g, w) in got.iter().zip(&want) {
            assert!((g - w).abs() < 1e-5, "{name}: {got:?} vs {want:?}");
        }
    }
    // The mirrored left hip: the same anatomical angles put the left thigh at the mirror image
    // of the right one (z → −z).
    let right = world.bodies[body.link("shank_r").unwrap()]
        .position()
        .translation;
    let left = world.bodies[body.link("shank_l").unwrap()]
        .position()
        .translation;
    assert!((right.x - left.x).abs() < 1e-5 && (right.y - left.y).abs() < 1e-5);
    assert!((right.z + left.z).abs() < 1e-5);
}

/// Path length of `muscle` with rotation `index` of `joint` at angle `q`, every other joint at
/// 0.
fn length(muscle: &str, joint: &str, ball: bool, index: usize, q: f64) -> f64 {
    let mut posture = BTreeMap::new();
    let angle = if ball {
        let mut a = [0.0; 3];
        a[index] = q;
        PostureAngle::Ball(a)
    } else {
        PostureAngle::Hinge(q)
    };
    posture.insert(joint.to_string(), angle);
    let (world, body) = posed(&posture);
    let dir = scenes();
    let mut set = read_muscle_set(&dir.join("muscles.toml")).unwrap();
    set.muscles.retain(|m| m.name == muscle);
    assert_eq!(set.muscles.len(), 1, "{muscle}");
    let mut muscles = MuscleSet::new();
    let built = build_muscles(
        &set,
        &dir.join("muscles.toml"),
        &dir.join("../../models/human"),
        ModelId::MAT156,
        &body,
        &world,
        &mut muscles,
    )
    .unwrap();
    let path = muscles.get(built[0].handle).unwrap().path();
    let mut k = PathKinematics::default();
    path.evaluate(muscle, 0.0, &mut k, |h| {
        world.bodies.get(h).map(BodyMotion::of_rapier_body)
    })
    .unwrap();
    k.length_m
}

/// The moment arm −dL/dq of `muscle` about rotation `index` of `joint` at angle `q`, m.
fn moment_arm(muscle: &str, joint: &str, ball: bool, index: usize, q: f64) -> f64 {
    let h = 1e-3;
    -(length(muscle, joint, ball, index, q + h) - length(muscle, joint, ball, index, q - h))
        / (2.0 * h)
}

#[test]
fn moment_arm_signs() {
    // Knee: flexion is negative, so an extensor has a positive −dL/dq. The vasti's insertion
    // moves with the knee angle and their patellar via points switch on in deep flexion.
    for q in [-0.2, -1.0, -1.6] {
        for (vastus, knee) in [
            ("vas_med_r", "knee_r"),
            ("vas_int_r", "knee_r"),
            ("vas_lat_l", "knee_l"),
        ] {
            let r = moment_arm(vastus, knee, false, 0, q);
            assert!(r > 0.01, "{vastus} at knee {q}: {r}");
        }
        for hamstring in ["semimem_r", "semiten_r", "bifemlh_r", "bifemsh_r"] {
            let r = moment_arm(hamstring, "knee_r", false, 0, q);
            assert!(r < -0.005, "{hamstring} at knee {q}: {r}");
        }
    }
    // Ankle: dorsiflexion is positive.
    for q in [-0.3, 0.0, 0.2] {
        let soleus = moment_arm("soleus_r", "ankle_r", false, 0, q);
        assert!(soleus < -0.02, "soleus at {q}: {soleus}");
        let tibialis = moment_arm("tib_ant_r", "ankle_r", false, 0, q);
        assert!(tibialis > 0.01, "tibialis anterior at {q}: {tibialis}");
        let soleus_l = moment_arm("soleus_l", "ankle_l", false, 0, q);
        assert!(soleus_l < -0.02, "left soleus at {q}: {soleus_l}");
    }
    // Lower neck (C7/T1), the rotation about z: extension positive.
    for q in [-0.3, 0.0, 0.3] {
        let scm = moment_arm("stern_mast_r", "lower_neck_C7T1", true, 0, q);
        assert!(scm < -0.005, "sternocleidomastoid at {q}: {scm}");
        let splenius = moment_arm("splen_cap_sklthx_r", "lower_neck_C7T1", true, 0, q);
        assert!(splenius > 0.005, "splenius capitis at {q}: {splenius}");
        let splenius_l = moment_arm("splen_cap_sklthx_l", "lower_neck_C7T1", true, 0, q);
        assert!(
            splenius_l > 0.005,
            "left splenius capitis at {q}: {splenius_l}"
        );
    }
}

#[test]
fn free_fall_without_muscles_conserves_energy() {
    let mut posture = BTreeMap::new();
    posture.insert("hip_r".to_string(), PostureAngle::Ball([0.5, 0.0, 0.0]));
    posture.insert("knee_r".to_string(), PostureAngle::Hinge(-0.8));
    posture.insert("elbow_l".to_string(), PostureAngle::Hinge(1.0));
    posture.insert(
        "shoulder_r".to_string(),
        PostureAngle::Ball([0.3, 0.0, 0.0]),
    );
    // Knees and elbows at 0 sit on their limits: bend them off.
    posture.insert("knee_l".to_string(), PostureAngle::Hinge(-0.5));
    posture.insert("elbow_r".to_string(), PostureAngle::Hinge(0.5));
    let (mut world, body) = posed(&posture);
    world.gravity = rapier3d::math::Vector::new(0.0, -9.80665, 0.0);
    world.integration_parameters.dt = 2e-4;
    // Falling with joints moving, far from their ranges over 0.3 s. (A tumbling free root
    // gains energy in Rapier 0.36's multibody, about 4 % of the motion's energy over 0.3 s
    // whatever the step: a known limitation, noted in the README; the scenes' bodies tumble
    // only briefly, in the falls.)
    body.set_rigid_rotation(&mut world, DVec3::ZERO, DVec3::ZERO);
    body.set_joint_rates(&mut world, body.joint("knee_r").unwrap(), &[0.5]);
    body.set_joint_rates(&mut world, body.joint("elbow_l").unwrap(), &[-0.8]);
    body.set_joint_rates(&mut world, body.joint("hip_r").unwrap(), &[0.4, 0.0, 0.0]);
    let energy = |world: &PhysicsWorld| {
        let (mut kinetic, mut potential) = (0.0, 0.0);
        for (_, h) in body.skeleton().links() {
            let rb = &world.bodies[*h];
            let m = f64::from(rb.mass());
            let v = rb.linvel().as_dvec3();
            let w = rb.angvel().as_dvec3();
            let props = rb.mass_properties().local_mprops;
            let frame =
                rb.position().rotation.as_dquat() * props.principal_inertia_local_frame.as_dquat();
            let w_local = frame.conjugate() * w;
            let i = props.principal_inertia().as_dvec3();
            kinetic += 0.5 * m * v.length_squared() + 0.5 * (i * w_local * w_local).element_sum();
            potential += m * 9.80665 * human_scene::body::centre_of_mass(rb).y;
        }
        (kinetic, kinetic + potential)
    };
    world.step();
    let (_, start) = energy(&world);
    let mut largest_kinetic: f64 = 0.0;
    let mut worst: f64 = 0.0;
    for _ in 0..1500 {
        world.step();
        let (kinetic, total) = energy(&world);
        largest_kinetic = largest_kinetic.max(kinetic);
        worst = worst.max((total - start).abs());
        for joint in body.joints() {
            assert_eq!(
                body.range_violation(&world, joint),
                0.0,
                "{} left its range",
                joint.name
            );
        }
    }
    assert!(largest_kinetic > 300.0, "{largest_kinetic}");
    assert!(
        worst < 0.01 * largest_kinetic,
        "energy error {worst} J of {largest_kinetic} J"
    );
}
