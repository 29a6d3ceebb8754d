//! Posture-holding levels: per-muscle constant activations, as close as possible to a control
//! mode's levels, at which the muscles hold the initial posture (a static optimization at
//! t = 0).
//!
//! A uniform level (0.02 relaxed, 0.3 braced in the neck, ...) does not hold a posture: the
//! flexors and extensors of a joint differ in strength and moment arm, so a uniform
//! co-contraction has a net moment, and nothing balances the weight of the head, which sits in
//! front of the neck pivots. Seated without a pulse, the head then sinks forward by about
//! 0.1 m in 0.3 s in every mode, and bracing pushes T1 forward instead of holding it. Real
//! relaxed and braced occupants hold their posture before the pulse.
//!
//! For the sagittal rotation `j` of each balanced joint ([`SEATED`], [`STANDING`]; a ball
//! joint's first, z, rotation; a hinge's own axis), the muscles' moment must cancel the moment
//! of gravity on the links distal to the joint ([`Balance::Gravity`]: the trunk, neck and
//! forearms, which nothing else holds) or be zero ([`Balance::Zero`]: the legs, whose weight the
//! seat, the footrest or the floor carries):
//!
//! `M_j(a) = Σ_i r_ij·(a_i·ΔF_i + F0_i) = −G_j`
//!
//! where `r_ij = −∂L_i/∂q_j` is muscle `i`'s moment arm about the joint's axis with the distal
//! links turning ([`rapier_actuator::moment_arm`], exact, conditional and moving points
//! included), `ΔF_i` its active force at its initial length (its
//! own model held at that length at activation 1, minus at 0), `F0_i` the passive force (at
//! activation 0), and `G_j` the gravity moment. Where the seat can take an excess
//! ([`Support`]: the torso pressed into the seat back, the thighs into the seat pan), the
//! equation is an inequality: a braced occupant pushes into the seat.
//! The activations minimise `Σ (a_i − ā_i)²`, `ā` the mode's levels, within `0 ≤ a_i ≤ 1`
//! ([`closest_supported`]); muscles that cross none of the joints keep their level. Braced, the
//! occupant pushes into the seat ([`TargetLevels::antagonist_level`]): the muscles that oppose
//! a supported direction (the obliques against the seat back, the hip flexors against the seat
//! pan) aim at the relaxed level, so the trunk and hip extensors press the body back instead of
//! co-contracting against their antagonists. (A co-contraction balanced at every joint, tried
//! first, let bracing change the head's and T1's excursions by a few mm either way: the braced
//! obliques pull the chest towards the pelvis.) The
//! lateral and axial rotations are not balanced: the body and the levels are left-right
//! symmetric, so their moments cancel. The shoulders are not balanced: the body has no deltoid
//! to hold an arm forward.

use std::path::Path;

use muscle::{Control, ModelId, ModelOptions, MuscleInput, build_model};
use nalgebra::{DMatrix, DVector};
use rapier_actuator::convert::pose_to_f64;
use rapier_actuator::moment_arm::{AxisMotion, CoordinateAxis};
use rapier_actuator::{MuscleSet, PathKinematics};
use rapier3d::dynamics::RigidBodyHandle;
use rapier3d::math::glamx::glam::DVec3;
use rapier3d::prelude::PhysicsWorld;

use crate::body::{Body, BodyJointKind, centre_of_mass};
use crate::error::HumanSceneError;
use crate::muscles::BodyMuscle;

/// What a joint's muscle moment must balance.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Balance {
    /// The moment of gravity on the links distal to the joint.
    Gravity,
    /// Nothing: the net muscle moment is zero (the environment carries the links' weight).
    Zero,
}

/// Which excess of muscle moment over the balance the environment can take: pressing a
/// segment into the seat instead of turning it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Support {
    /// None: the balance is an equation.
    None,
    /// A larger moment (positive about the joint's axis) is carried: `moment ≥ balance`.
    Positive,
    /// A smaller (more negative) moment is carried: `moment ≤ balance`.
    Negative,
}

/// One balanced joint: its name, what it balances and what the environment supports.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PosturalJoint {
    /// The joint's name.
    pub name: &'static str,
    /// What the muscles' moment balances.
    pub balance: Balance,
    /// Which excess the environment carries.
    pub support: Support,
}

const fn joint(name: &'static str, balance: Balance, support: Support) -> PosturalJoint {
    PosturalJoint {
        name,
        balance,
        support,
    }
}

/// The balanced joints of a seated occupant: gravity at the trunk, neck and elbows; the legs'
/// weight on the seat and footrest. The seat back takes an excess of lumbar extension (the torso
/// pressed back) and the seat pan an excess of hip extension (the thighs pressed down, the
/// pelvis back): bracing pushes the body into the seat. (An excess of plantarflexion would lift
/// the heels off the footrest and push the knees up: the feet are balanced.)
pub const SEATED: [PosturalJoint; 11] = [
    joint("lumbar", Balance::Gravity, Support::Positive),
    joint("lower_neck_C7T1", Balance::Gravity, Support::None),
    joint("upper_neck_C0C1", Balance::Gravity, Support::None),
    joint("elbow_r", Balance::Gravity, Support::None),
    joint("elbow_l", Balance::Gravity, Support::None),
    joint("hip_r", Balance::Zero, Support::Negative),
    joint("hip_l", Balance::Zero, Support::Negative),
    joint("knee_r", Balance::Zero, Support::None),
    joint("knee_l", Balance::Zero, Support::None),
    joint("ankle_r", Balance::Zero, Support::None),
    joint("ankle_l", Balance::Zero, Support::None),
];

/// The balanced joints of a standing body at the start of a fall: gravity at the trunk, neck
/// and elbows, no net moment at the legs (the tipping body is not held up by its legs' tone).
pub const STANDING: [PosturalJoint; 11] = [
    joint("lumbar", Balance::Gravity, Support::None),
    joint("lower_neck_C7T1", Balance::Gravity, Support::None),
    joint("upper_neck_C0C1", Balance::Gravity, Support::None),
    joint("elbow_r", Balance::Gravity, Support::None),
    joint("elbow_l", Balance::Gravity, Support::None),
    joint("hip_r", Balance::Zero, Support::None),
    joint("hip_l", Balance::Zero, Support::None),
    joint("knee_r", Balance::Zero, Support::None),
    joint("knee_l", Balance::Zero, Support::None),
    joint("ankle_r", Balance::Zero, Support::None),
    joint("ankle_l", Balance::Zero, Support::None),
];

/// The moment per unit activation above which a muscle counts as an antagonist of a support,
/// N·m.
pub const ANTAGONIST_MOMENT_N_M: f64 = 1e-3;

/// How long a muscle model is held at its length to settle at an activation, s.
pub const SETTLE_S: f64 = 0.2;

/// The posture-holding levels and the moments they balance.
#[derive(Debug, Clone, PartialEq)]
pub struct PosturalLevels {
    /// One activation per muscle, in the order of the muscles given.
    pub activations: Vec<f64>,
    /// The balanced joints, in the order given (joints the body lacks are left out).
    pub joints: Vec<String>,
    /// The moment each joint's muscles must make, `−G_j` or 0, N·m (positive about the
    /// joint's sagittal axis in the parent's frame); at least or at most this where supported.
    pub required_moments_n_m: Vec<f64>,
    /// What the environment supports at each joint.
    pub supports: Vec<Support>,
    /// The muscles' moment at [`Self::activations`], from the linear force model above, N·m.
    pub muscle_moments_n_m: Vec<f64>,
}

/// Every link distal to a joint: its child and the children's subtrees.
fn distal_links(body: &Body, joint: &str) -> Vec<RigidBodyHandle> {
    let mut links: Vec<String> = body
        .joint(joint)
        .map(|j| vec![j.child.clone()])
        .unwrap_or_default();
    let mut i = 0;
    while i < links.len() {
        for j in body.joints() {
            if j.parent == links[i] && !links.contains(&j.child) {
                links.push(j.child.clone());
            }
        }
        i += 1;
    }
    links.iter().filter_map(|l| body.link(l)).collect()
}

/// The levels a balance starts from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TargetLevels<'a> {
    /// One level per muscle: the mode's.
    pub levels: &'a [f64],
    /// Pushing into the supports (braced): the muscles whose moment about a supported joint
    /// opposes the supported direction (the abdominals against the seat back, the hip flexors
    /// against the seat pan) aim at this level (the relaxed one) instead of theirs, so the
    /// braced occupant presses into the seat rather than co-contracting against it.
    pub antagonist_level: Option<f64>,
}

/// Computes the levels closest to `targets` at which `muscles` (built with `model` from their
/// parameter files) hold the posed body still against the world's gravity, balancing `joints`
/// (joints the body lacks are skipped).
pub fn postural_levels(
    joints: &[PosturalJoint],
    body: &Body,
    world: &PhysicsWorld,
    muscles: &MuscleSet,
    body_muscles: &[BodyMuscle],
    model: ModelId,
    targets: TargetLevels,
) -> Result<PosturalLevels, HumanSceneError> {
    let gravity_m_per_s2 = world.gravity.as_dvec3();
    let mut names = Vec::new();
    let mut axes = Vec::new();
    let mut required = Vec::new();
    let mut supports = Vec::new();
    for &PosturalJoint {
        name,
        balance,
        support,
    } in joints
    {
        let Some(joint) = body.joint(name) else {
            continue;
        };
        let parent = pose_to_f64(world.bodies[joint.parent_body].position());
        let centre_m = body.joint_centre_m(world, joint);
        let axis = parent.rotation
            * match &joint.kind {
                BodyJointKind::Hinge { axis } => *axis,
                BodyJointKind::Ball { .. } => DVec3::Z,
            };
        let distal = distal_links(body, name);
        let gravity_moment: f64 = distal
            .iter()
            .map(|h| {
                let rb = &world.bodies[*h];
                (centre_of_mass(rb) - centre_m)
                    .cross(gravity_m_per_s2 * f64::from(rb.mass()))
                    .dot(axis)
            })
            .sum();
        names.push(name.to_string());
        required.push(match balance {
            Balance::Gravity => -gravity_moment,
            Balance::Zero => 0.0,
        });
        supports.push(support);
        axes.push(CoordinateAxis {
            coordinate: name.to_string(),
            motion: AxisMotion::Rotation,
            axis,
            centre_m,
            distal,
        });
    }
    let options = ModelOptions::default();
    // active[j][i]: muscle i's moment about joint j per unit activation; passive[j]: the
    // muscles' moment at zero activation.
    let mut active = vec![vec![0.0; body_muscles.len()]; axes.len()];
    let mut passive = vec![0.0; axes.len()];
    let mut k = PathKinematics::default();
    for (i, m) in body_muscles.iter().enumerate() {
        let Some(actuator) = muscles.get(m.handle) else {
            continue;
        };
        let path = actuator.path();
        let pose = |h| world.bodies.get(h).map(|rb| pose_to_f64(rb.position()));
        let mut arms = vec![0.0; axes.len()];
        let mut length_m = 0.0;
        for (j, axis) in axes.iter().enumerate() {
            let arm = path
                .moment_arm(&m.name, axis, pose, &mut k)
                .map_err(|source| HumanSceneError::MomentArm {
                    scene: m.parameters.clone(),
                    source: Box::new(source),
                })?;
            arms[j] = arm.moment_arm_m;
            length_m = arm.length_m;
        }
        if arms.iter().all(|r| r.abs() < 1e-9) {
            continue;
        }
        let (at_zero, at_one) = held_forces(&m.parameters, model, &options, length_m, &m.name)?;
        for j in 0..axes.len() {
            active[j][i] = arms[j] * (at_one - at_zero).max(0.0);
            passive[j] += arms[j] * at_zero;
        }
    }
    let rhs: Vec<f64> = required.iter().zip(&passive).map(|(r, p)| r - p).collect();
    let mut target = targets.levels.to_vec();
    if let Some(level) = targets.antagonist_level {
        for (i, t) in target.iter_mut().enumerate() {
            let opposes = active
                .iter()
                .zip(&supports)
                .any(|(row, support)| match support {
                    Support::Positive => row[i] < -ANTAGONIST_MOMENT_N_M,
                    Support::Negative => row[i] > ANTAGONIST_MOMENT_N_M,
                    Support::None => false,
                });
            if opposes {
                *t = level;
            }
        }
    }
    let activations = closest_supported(&active, &rhs, &supports, &target);

    let muscle_moments_n_m = active
        .iter()
        .zip(&passive)
        .map(|(row, p)| {
            p + row
                .iter()
                .zip(&activations)
                .map(|(g, a)| g * a)
                .sum::<f64>()
        })
        .collect();
    Ok(PosturalLevels {
        activations,
        joints: names,
        required_moments_n_m: required,
        supports,
        muscle_moments_n_m,
    })
}

/// A muscle's forces at path length `length_m`, at rest, at activations 0 and 1: its model held
/// at that length for [`SETTLE_S`], N.
fn held_forces(
    parameters: &Path,
    model: ModelId,
    options: &ModelOptions,
    length_m: f64,
    muscle: &str,
) -> Result<(f64, f64), HumanSceneError> {
    let param_error = |source| HumanSceneError::Parameters {
        muscle: muscle.to_string(),
        source: Box::new(source),
    };
    let error = |source| HumanSceneError::Model {
        file: parameters.to_path_buf(),
        muscle: muscle.to_string(),
        source,
    };
    let file = muscle::params::ParameterFile::load(parameters).map_err(param_error)?;
    let force = |activation: f64| -> Result<f64, HumanSceneError> {
        let mut m = build_model(model, &file, options).map_err(param_error)?;
        let input = |time_s: f64| MuscleInput {
            time_s,
            path_length_m: length_m,
            path_velocity_m_per_s: 0.0,
            control: Control::Activation(activation),
        };
        let mut out = m.initialize(&input(0.0)).map_err(error)?;
        let dt = m.reference_time_step_s();
        let steps = (SETTLE_S / dt).round() as usize;
        for k in 1..=steps {
            out = m.step(&input(k as f64 * dt), dt).map_err(error)?;
        }
        Ok(out.force_n.unwrap_or(0.0))
    };
    Ok((force(0.0)?, force(1.0)?))
}

/// The `a` closest to `target` with `0 ≤ a ≤ 1` and, row by row, `G·a = b` (no support),
/// `G·a ≥ b` (positive support) or `G·a ≤ b` (negative support): [`closest_bounded`] on the
/// equations and the supported rows that the solution without them violates, added until none
/// is violated (an active set on the rows).
pub fn closest_supported(
    g: &[Vec<f64>],
    b: &[f64],
    supports: &[Support],
    target: &[f64],
) -> Vec<f64> {
    let mut active: Vec<bool> = supports.iter().map(|s| *s == Support::None).collect();
    loop {
        let rows: Vec<usize> = (0..g.len()).filter(|r| active[*r]).collect();
        let g_active: Vec<Vec<f64>> = rows.iter().map(|r| g[*r].clone()).collect();
        let b_active: Vec<f64> = rows.iter().map(|r| b[*r]).collect();
        let a = closest_bounded(&g_active, &b_active, target);
        let mut added = false;
        for r in 0..g.len() {
            if active[r] {
                continue;
            }
            let moment: f64 = g[r].iter().zip(&a).map(|(x, y)| x * y).sum();
            let tolerance = 1e-9 * (1.0 + b[r].abs());
            let violated = match supports[r] {
                Support::Positive => moment < b[r] - tolerance,
                Support::Negative => moment > b[r] + tolerance,
                Support::None => false,
            };
            if violated {
                active[r] = true;
                added = true;
            }
        }
        if !added {
            return a;
        }
    }
}

/// The `a` closest to `target` (least `Σ (a_i − target_i)²`) with `G·a = b` and `0 ≤ a ≤ 1`,
/// on an active set: with `x = a − target`, the free unknowns take the minimum-norm solution
/// `x = Gᵀ(G Gᵀ)⁻¹(b − G·target − G x_fixed)`; unknowns that leave their bounds are fixed
/// there and the rest solved again. Unknowns with an all-zero column keep their target. If
/// the equations cannot be met within the bounds, they are met in the least-squares sense (a
/// small ridge keeps `G Gᵀ` invertible).
pub fn closest_bounded(g: &[Vec<f64>], b: &[f64], target: &[f64]) -> Vec<f64> {
    let rows = g.len();
    let n = target.len();
    if rows == 0 {
        return target.iter().map(|v| v.clamp(0.0, 1.0)).collect();
    }
    let mut fixed: Vec<Option<f64>> = (0..n)
        .map(|i| g.iter().all(|row| row[i] == 0.0).then_some(target[i]))
        .collect();
    let mut a = target.to_vec();
    for _ in 0..=n {
        let free: Vec<usize> = (0..n).filter(|i| fixed[*i].is_none()).collect();
        let residual = DVector::from_iterator(
            rows,
            (0..rows).map(|r| {
                b[r] - (0..n)
                    .map(|i| g[r][i] * fixed[i].unwrap_or(target[i]))
                    .sum::<f64>()
            }),
        );
        let g_free = DMatrix::from_fn(rows, free.len(), |r, c| g[r][free[c]]);
        let mut normal = &g_free * g_free.transpose();
        let scale = normal.diagonal().max().max(1.0);
        for r in 0..rows {
            normal[(r, r)] += 1e-12 * scale;
        }
        let lambda = normal
            .lu()
            .solve(&residual)
            .unwrap_or_else(|| DVector::zeros(rows));
        let x = g_free.transpose() * lambda;
        for (c, &i) in free.iter().enumerate() {
            a[i] = target[i] + x[c];
        }
        for i in 0..n {
            if let Some(v) = fixed[i] {
                a[i] = v;
            }
        }
        let mut changed = false;
        for &i in &free {
            if !(0.0..=1.0).contains(&a[i]) {
                fixed[i] = Some(a[i].clamp(0.0, 1.0));
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    a.iter().map(|v| v.clamp(0.0, 1.0)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closest_solution_within_bounds() {
        // 2a + b = 1 from the target (0, 0): least norm a = 0.4, b = 0.2.
        let a = closest_bounded(&[vec![2.0, 1.0]], &[1.0], &[0.0, 0.0]);
        assert!(
            (a[0] - 0.4).abs() < 1e-9 && (a[1] - 0.2).abs() < 1e-9,
            "{a:?}"
        );
        // From the target (0.3, 0.3), a − b = 0 already holds: the target itself.
        let a = closest_bounded(&[vec![1.0, -1.0]], &[0.0], &[0.3, 0.3]);
        assert!(
            (a[0] - 0.3).abs() < 1e-9 && (a[1] - 0.3).abs() < 1e-9,
            "{a:?}"
        );
        // a − b = 0.2 from (0.3, 0.3): a = 0.4, b = 0.2 (each moves by half).
        let a = closest_bounded(&[vec![1.0, -1.0]], &[0.2], &[0.3, 0.3]);
        assert!(
            (a[0] - 0.4).abs() < 1e-9 && (a[1] - 0.2).abs() < 1e-9,
            "{a:?}"
        );
        // a − b = 1 from (0, 0) wants b = −0.5: b is fixed at 0 and a = 1.
        let a = closest_bounded(&[vec![1.0, -1.0]], &[1.0], &[0.0, 0.0]);
        assert!((a[0] - 1.0).abs() < 1e-9 && a[1].abs() < 1e-12, "{a:?}");
        // A supported row holds as an inequality: a − b ≥ 0.2 from (0.3, 0.3) is met by
        // (0.4, 0.2); a − b ≥ −0.2 already holds at the target.
        let ge = [Support::Positive];
        let a = closest_supported(&[vec![1.0, -1.0]], &[0.2], &ge, &[0.3, 0.3]);
        assert!(
            (a[0] - 0.4).abs() < 1e-9 && (a[1] - 0.2).abs() < 1e-9,
            "{a:?}"
        );
        let a = closest_supported(&[vec![1.0, -1.0]], &[-0.2], &ge, &[0.3, 0.3]);
        assert!(
            (a[0] - 0.3).abs() < 1e-12 && (a[1] - 0.3).abs() < 1e-12,
            "{a:?}"
        );
        let le = [Support::Negative];
        let a = closest_supported(&[vec![1.0, -1.0]], &[-0.2], &le, &[0.3, 0.3]);
        assert!(
            (a[0] - 0.2).abs() < 1e-9 && (a[1] - 0.4).abs() < 1e-9,
            "{a:?}"
        );
        // An unknown in no equation keeps its target.
        let a = closest_bounded(
            &[vec![1.0, 0.0, 0.0], vec![0.0, 0.0, 1.0]],
            &[0.3, 0.5],
            &[0.1, 0.7, 0.1],
        );
        assert!((a[0] - 0.3).abs() < 1e-9 && a[1] == 0.7 && (a[2] - 0.5).abs() < 1e-9);
    }
}
