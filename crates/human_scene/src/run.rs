//! One run: a scene with one muscle model and one control mode, built, stepped and measured.
//!
//! Each rigid step of `time_step_s`:
//! 1. the controller updates every muscle's excitation and activation from the muscles'
//!    lengthening velocities of the last step;
//! 2. the bodies' forces are reset; the muscles are advanced with their sub-steps and apply
//!    their forces (`rapier_actuator::MuscleSet`); the belt bands apply theirs;
//! 3. the sled's next pose is set; Rapier steps;
//! 4. the measurements are taken at the step's end.

use std::path::PathBuf;

use muscle::{Control, ModelId};
use rapier_actuator::convert::{PoseF64, pose_to_f64};
use rapier_actuator::coordinate::twist_angle;
use rapier_actuator::{ControlSource, MuscleSet, ValidityRecord};
use rapier3d::dynamics::RigidBodyHandle;
use rapier3d::geometry::ColliderHandle;
use rapier3d::math::Vector;
use rapier3d::math::glamx::glam::{DMat3, DQuat, DVec3};
use rapier3d::prelude::PhysicsWorld;

use crate::band::Band;
use crate::body::Body;
use crate::control::{ControlMode, ControlSettings, Controller};
use crate::error::HumanSceneError;
use crate::fall::{build_floor, pivot};
use crate::metrics::{
    FallMetrics, Metrics, NECK_LOAD_CUTOFF_HZ, Peak, SledMetrics, derivative, zero_phase_low_pass,
};
use crate::muscles::{BodyMuscle, build_muscles, read_muscle_set};
use crate::posture::{PosturalLevels, TargetLevels, postural_levels};
use crate::scene_file::{HumanSceneFile, SceneEvent};
use crate::sled::Sled;

/// Height of the pelvis origin above the floor in the standing reference pose, m (sheet §1).
pub const STANDING_PELVIS_HEIGHT_M: f64 = 0.95;

/// Why an observer failed: its own error type, boxed (a recording's, a file's).
pub type ObserverError = Box<dyn std::error::Error + Send + Sync>;

/// Something that watches a run step by step (a recorder, say).
pub trait RunObserver: Send {
    /// Called once after the run is built and after every step.
    fn observe(&mut self, run: &HumanRun) -> Result<(), ObserverError>;
    /// Called once at the end.
    fn finish(self: Box<Self>) -> Result<(), ObserverError>;
}

/// Which model and control a run uses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunSpec {
    /// The muscle model of all 70 muscles.
    pub model: ModelId,
    /// The control mode.
    pub control: ControlMode,
    /// The control levels and constants.
    pub settings: ControlSettings,
}

/// What is around the body.
#[derive(Debug)]
enum Environment {
    Sled {
        sled: Sled,
        bands: Vec<Band>,
    },
    Fall {
        floor_colliders: Vec<ColliderHandle>,
        hip: crate::hip_contact::HipContact,
    },
}

/// Time series of a run, one sample per rigid step end (plus t = 0).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Series {
    /// Times, s.
    pub time_s: Vec<f64>,
    /// Sled: forward excursion of the head centre of mass relative to the sled, m.
    pub head_excursion_m: Vec<f64>,
    /// Sled: forward excursion of T1, m.
    pub t1_excursion_m: Vec<f64>,
    /// Sled: forward excursion of the pelvis centre of mass, m.
    pub pelvis_excursion_m: Vec<f64>,
    /// Sled: forward head pitch, deg.
    pub head_pitch_deg: Vec<f64>,
    /// Height of the pelvis centre of mass, m.
    pub pelvis_height_m: Vec<f64>,
    /// Height of the head centre of mass, m.
    pub head_height_m: Vec<f64>,
    /// Falls: floor contact force on the pelvis and thighs, N.
    pub hip_contact_force_n: Vec<f64>,
    /// Sled: upper-neck section force magnitude (filtered; filled at the end), N.
    pub neck_force_n: Vec<f64>,
    /// Sled: upper-neck section moment magnitude (filtered; filled at the end), N·m.
    pub neck_moment_n_m: Vec<f64>,
    head_velocity: Vec<DVec3>,
    head_momentum: Vec<DVec3>,
    head_lever: Vec<DVec3>,
    belt_tension_n: Vec<Vec<f64>>,
}

/// The result of a finished run.
#[derive(Debug, Clone, PartialEq)]
pub struct RunResult {
    /// The scene's name.
    pub scene: String,
    /// The model.
    pub model: ModelId,
    /// The control mode.
    pub control: ControlMode,
    /// The summary quantities.
    pub metrics: Metrics,
    /// The time series.
    pub series: Series,
    /// The largest excursion of any joint beyond its range over the run, rad, and the joint.
    pub worst_range_violation: (f64, String),
    /// First reflex onset of a neck muscle, s (reflex mode).
    pub neck_reflex_onset_s: Option<f64>,
    /// Rigid steps taken.
    pub steps: usize,
    /// The muscles whose model ran outside its documented range, with how and when first, in
    /// the order of the muscle set.
    pub validity: Vec<(String, ValidityRecord)>,
}

/// Where VEXAT's excitation `e` is among its diagnostics (`umat43-reflex` reads it).
const VEXAT_EXCITATION: usize = muscle::vexat::diagnostic_index("excitation");

/// A run in progress.
pub struct HumanRun {
    file: HumanSceneFile,
    spec: RunSpec,
    /// The Rapier world.
    pub world: PhysicsWorld,
    body: Body,
    muscles: MuscleSet,
    body_muscles: Vec<BodyMuscle>,
    controller: Controller,
    environment: Environment,
    links: Vec<RigidBodyHandle>,
    step: usize,
    series: Series,
    start: StartPositions,
    worst_violation: (f64, String),
    contacts: FallContacts,
    postural: Option<PosturalLevels>,
}

/// Positions at t = 0 that excursions refer to.
#[derive(Debug, Clone, Copy, Default)]
struct StartPositions {
    head_x: f64,
    t1_x: f64,
    pelvis_x: f64,
    head_rotation: DQuat,
}

/// First floor contacts of a fall.
#[derive(Debug, Clone, Default)]
struct FallContacts {
    pelvis: Option<(f64, f64)>,
    head: Option<(f64, f64)>,
    hand: Option<(f64, f64)>,
    previous_vertical_velocity: [f64; 4],
}

impl HumanRun {
    /// Builds the scene of `file` with `spec`'s model and control: the body posed, the
    /// muscles on it, the sled and belts or the floor and the perturbation.
    /// Fails before building anything if the control mode cannot drive the model
    /// ([`ControlMode::applies_to`]).
    pub fn build(file: HumanSceneFile, spec: RunSpec) -> Result<Self, HumanSceneError> {
        if !spec.control.applies_to(spec.model) {
            return Err(HumanSceneError::ControlForModel {
                control: spec.control.name(),
                model: spec.model.name(),
            });
        }
        if let Err((field, value)) = spec.settings.validate() {
            return Err(HumanSceneError::Field {
                file: file.path.clone(),
                field: format!("control.{field}"),
                message: format!("{value} is out of range"),
            });
        }
        let mut world = PhysicsWorld::new();
        world.gravity = Vector::new(0.0, -crate::sled::STANDARD_GRAVITY_M_PER_S2 as f32, 0.0);
        world.integration_parameters.dt = file.time_step_s as f32;
        world.integration_parameters.num_solver_iterations = file.solver_iterations;
        let body = Body::load(
            &file.body,
            &file.joints,
            &mut world,
            file.joint_damping_n_m_s_per_rad,
        )?;
        // Body contact shapes: friction 1, combined by the minimum with the environment's.
        let links: Vec<RigidBodyHandle> = body.skeleton().links().iter().map(|(_, h)| *h).collect();
        for &h in &links {
            for c in world.bodies[h].colliders().to_vec() {
                world.colliders[c].set_friction(1.0);
            }
        }
        let environment = match &file.event {
            SceneEvent::Sled(sled_spec) => {
                let pelvis = PoseF64 {
                    rotation: DQuat::from_rotation_z(sled_spec.pelvis_tilt_rad),
                    translation_m: DVec3::new(0.0, sled_spec.pelvis_height_m, 0.0),
                };
                body.set_posture(&mut world, pelvis, &file.posture, &file.path)?;
                let sled = Sled::build(sled_spec, &body, &mut world);
                let mut bands = Vec::new();
                for b in &sled_spec.belts.band {
                    bands.push(Band::build(
                        b,
                        &sled_spec.belts,
                        &body,
                        sled.body,
                        &world,
                        &file.path,
                    )?);
                }
                Environment::Sled { sled, bands }
            }
            SceneEvent::Fall(fall) => {
                // Standing with the soles on the floor, then tipped about the feet's edge.
                let standing =
                    PoseF64::from_translation(DVec3::new(0.0, STANDING_PELVIS_HEIGHT_M, 0.0));
                body.set_posture(&mut world, standing, &file.posture, &file.path)?;
                let (pivot_m, axis) = pivot(fall, &body, &world);
                body.set_root_pose(
                    &mut world,
                    standing.turned_about(pivot_m, axis, fall.lean_rad),
                );
                body.set_rigid_rotation(
                    &mut world,
                    pivot_m,
                    axis * fall.angular_velocity_rad_per_s,
                );
                let floor = build_floor(&mut world, file.ground_friction);
                let floor_colliders = world.bodies[floor].colliders().to_vec();
                let hip_links: Vec<RigidBodyHandle> = ["pelvis", "thigh_r", "thigh_l"]
                    .iter()
                    .filter_map(|l| body.link(l))
                    .collect();
                let hip = crate::hip_contact::HipContact::new(
                    &mut world,
                    &hip_links,
                    body.link("pelvis"),
                    &floor_colliders,
                    fall.hip_contact_stiffness_n_per_m,
                    fall.hip_contact_damping_n_s_per_m,
                    file.ground_friction,
                );
                Environment::Fall {
                    floor_colliders,
                    hip,
                }
            }
        };
        Self::finish_build(file, spec, world, body, environment, links)
    }

    fn finish_build(
        file: HumanSceneFile,
        spec: RunSpec,
        world: PhysicsWorld,
        body: Body,
        environment: Environment,
        links: Vec<RigidBodyHandle>,
    ) -> Result<Self, HumanSceneError> {
        let set = read_muscle_set(&file.muscles)?;
        let mut muscles = MuscleSet::new();
        let body_muscles = build_muscles(
            &set,
            &file.muscles,
            &file.models,
            spec.model,
            &body,
            &world,
            &mut muscles,
        )?;
        let regions: Vec<_> = body_muscles.iter().map(|m| m.region).collect();
        let mut controller =
            Controller::new(spec.control, spec.settings, &regions, file.time_step_s);
        let postural = if spec.settings.hold_posture && spec.control != ControlMode::Off {
            let levels: Vec<f64> = regions
                .iter()
                .map(|r| Controller::level(spec.control, &spec.settings, *r))
                .collect();
            let joints: &[_] = match &file.event {
                SceneEvent::Sled(_) => &crate::posture::SEATED,
                SceneEvent::Fall(_) => &crate::posture::STANDING,
            };
            let postural = postural_levels(
                joints,
                &body,
                &world,
                &muscles,
                &body_muscles,
                spec.model,
                TargetLevels {
                    levels: &levels,
                    antagonist_level: (spec.control == ControlMode::Braced)
                        .then_some(spec.settings.relaxed_excitation),
                },
            )?;
            controller = controller.with_levels(&postural.activations);
            Some(postural)
        } else {
            None
        };
        if spec.control == ControlMode::Umat43Reflex {
            // The relaxed level of each muscle becomes its model's default excitation.
            crate::muscles::use_vexat_reflex(&mut muscles, &body_muscles, |i| {
                controller.level_of(i)
            })?;
        }
        let mut run = Self {
            file,
            spec,
            world,
            body,
            muscles,
            body_muscles,
            controller,
            environment,
            links,
            step: 0,
            series: Series::default(),
            start: StartPositions::default(),
            worst_violation: (0.0, String::new()),
            contacts: FallContacts::default(),
            postural,
        };
        run.apply_controls();
        run.start = run.start_positions();
        if let Environment::Sled { bands, .. } = &run.environment {
            run.series.belt_tension_n = vec![Vec::new(); bands.len()];
        }
        run.measure();
        Ok(run)
    }

    fn apply_controls(&mut self) {
        for (i, m) in self.body_muscles.iter().enumerate() {
            if let Some(actuator) = self.muscles.get_mut(m.handle) {
                actuator.set_control(ControlSource::Constant(Control::Activation(
                    self.controller.activation(i),
                )));
            }
        }
    }

    /// `umat43-reflex`: hands the excitation each VEXAT model used last to the controller,
    /// which records the reflex onsets.
    fn note_model_excitations(&mut self, time_s: f64) {
        for (i, m) in self.body_muscles.iter().enumerate() {
            let Some(actuator) = self.muscles.get(m.handle) else {
                continue;
            };
            // Every muscle of this mode is a VEXAT model (checked at build).
            if let Some(&excitation) = actuator.model().diagnostics().get(VEXAT_EXCITATION) {
                self.controller.note_model_excitation(time_s, i, excitation);
            }
        }
    }

    fn pose(&self, link: &str) -> PoseF64 {
        self.body
            .link(link)
            .map(|h| pose_to_f64(self.world.bodies[h].position()))
            .unwrap_or(PoseF64::IDENTITY)
    }

    fn com(&self, link: &str) -> DVec3 {
        self.body
            .link(link)
            .map(|h| crate::body::centre_of_mass(&self.world.bodies[h]))
            .unwrap_or(DVec3::ZERO)
    }

    fn start_positions(&self) -> StartPositions {
        StartPositions {
            head_x: self.com("head").x,
            t1_x: self.pose("neck").translation_m.x,
            pelvis_x: self.com("pelvis").x,
            head_rotation: self.pose("head").rotation,
        }
    }

    /// The scene file.
    pub fn file(&self) -> &HumanSceneFile {
        &self.file
    }

    /// The model and control.
    pub fn spec(&self) -> &RunSpec {
        &self.spec
    }

    /// The body.
    pub fn body(&self) -> &Body {
        &self.body
    }

    /// The muscles.
    pub fn muscles(&self) -> &MuscleSet {
        &self.muscles
    }

    /// The muscles with their names and regions, in `muscles.toml` order.
    pub fn body_muscles(&self) -> &[BodyMuscle] {
        &self.body_muscles
    }

    /// The posture-holding levels the controller uses (none when `off` or when
    /// `hold_posture` is off).
    pub fn postural_levels(&self) -> Option<&PosturalLevels> {
        self.postural.as_ref()
    }

    /// The controller.
    pub fn controller(&self) -> &Controller {
        &self.controller
    }

    /// The belt bands (empty for falls).
    pub fn bands(&self) -> &[Band] {
        match &self.environment {
            Environment::Sled { bands, .. } => bands,
            Environment::Fall { .. } => &[],
        }
    }

    /// The sled, for sled scenes.
    pub fn sled(&self) -> Option<&Sled> {
        match &self.environment {
            Environment::Sled { sled, .. } => Some(sled),
            Environment::Fall { .. } => None,
        }
    }

    /// Time, s.
    pub fn time_s(&self) -> f64 {
        self.step as f64 * self.file.time_step_s
    }

    /// Steps taken.
    pub fn steps_taken(&self) -> usize {
        self.step
    }

    /// Whether the run has reached its duration.
    pub fn is_finished(&self) -> bool {
        self.step >= self.file.total_steps()
    }

    /// The time series so far.
    pub fn series(&self) -> &Series {
        &self.series
    }

    /// One rigid step.
    pub fn step(&mut self) -> Result<(), HumanSceneError> {
        let t = self.time_s();
        let dt = self.file.time_step_s;
        let muscles = &self.muscles;
        let body_muscles = &self.body_muscles;
        self.controller.update(t, dt, |i| {
            let m = &body_muscles[i];
            muscles.get(m.handle).map_or(0.0, |a| {
                a.kinematics().velocity_m_per_s / m.optimal_fibre_length_m
            })
        });
        self.apply_controls();
        // The scene's own loads (end stops, belts, hip contact) are set anew every step; the
        // muscle set adds its loads for the rigid step only and takes them off after it.
        for &h in &self.links {
            let body = &mut self.world.bodies[h];
            body.reset_forces(true);
            body.reset_torques(true);
        }
        self.body.apply_end_stops(&mut self.world);
        let scene = self.file.path.clone();
        let actuator_error = |source| HumanSceneError::Actuator {
            scene: scene.clone(),
            time_s: t,
            source: Box::new(source),
        };
        match &mut self.environment {
            Environment::Sled { sled, bands } => {
                for band in bands.iter_mut() {
                    band.apply(&mut self.world, t).map_err(actuator_error)?;
                }
                sled.drive(&mut self.world, t + dt);
            }
            Environment::Fall { hip, .. } => hip.apply(&mut self.world),
        }
        self.muscles.set_time_s(t);
        self.muscles
            .begin_step(&mut self.world.bodies, &self.world.colliders, dt)
            .map_err(actuator_error)?;
        self.world.step();
        self.muscles.end_step(&mut self.world.bodies);
        self.step += 1;
        let pelvis = self.com("pelvis");
        if !pelvis.is_finite() {
            return Err(HumanSceneError::NonFinite {
                scene: self.file.path.clone(),
                time_s: self.time_s(),
                what: "the pelvis position".into(),
            });
        }
        self.measure();
        Ok(())
    }

    /// Steps to the end and returns the result.
    pub fn run_to_end(mut self) -> Result<RunResult, HumanSceneError> {
        while !self.is_finished() {
            self.step()?;
        }
        Ok(self.finish())
    }

    /// Steps to the end with `observer` seeing the run at the start and after every step,
    /// then finishes the observer and returns the result.
    pub fn run_to_end_observed(
        mut self,
        mut observer: Box<dyn RunObserver>,
    ) -> Result<RunResult, HumanSceneError> {
        let observe_error = |run: &HumanRun, source| HumanSceneError::Observer {
            file: run.file.path.clone(),
            source,
        };
        observer
            .observe(&self)
            .map_err(|m| observe_error(&self, m))?;
        while !self.is_finished() {
            self.step()?;
            observer
                .observe(&self)
                .map_err(|m| observe_error(&self, m))?;
        }
        observer.finish().map_err(|m| observe_error(&self, m))?;
        Ok(self.finish())
    }

    /// The sled's displacement at the current time (0 for falls), m.
    pub fn sled_displacement_m(&self) -> f64 {
        self.sled().map_or(0.0, |s| s.pulse.position(self.time_s()))
    }

    /// The first floor contacts so far of the pelvis, the head and a hand (falls): time, s,
    /// and vertical velocity just before, m/s.
    pub fn first_contacts(&self) -> [(&'static str, Option<(f64, f64)>); 3] {
        [
            ("pelvis", self.contacts.pelvis),
            ("head", self.contacts.head),
            ("hand", self.contacts.hand),
        ]
    }

    /// The floor's contact shapes (falls), for contact queries.
    pub fn floor_colliders(&self) -> &[ColliderHandle] {
        match &self.environment {
            Environment::Fall {
                floor_colliders, ..
            } => floor_colliders,
            Environment::Sled { .. } => &[],
        }
    }

    fn measure(&mut self) {
        let t = self.time_s();
        if self.spec.control == ControlMode::Umat43Reflex {
            self.note_model_excitations(t);
        }
        let head_com = self.com("head");
        let pelvis_com = self.com("pelvis");
        let s = &mut self.series;
        s.time_s.push(t);
        let head = self.body.link("head").map(|h| &self.world.bodies[h]);
        s.pelvis_height_m.push(pelvis_com.y);
        s.head_height_m.push(head_com.y);
        match &self.environment {
            Environment::Sled { sled, bands } => {
                let sled_x = sled.pulse.position(t);
                let t1 = self
                    .body
                    .link("neck")
                    .map(|h| pose_to_f64(self.world.bodies[h].position()).translation_m)
                    .unwrap_or(DVec3::ZERO);
                s.head_excursion_m
                    .push(head_com.x - sled_x - self.start.head_x);
                s.t1_excursion_m.push(t1.x - sled_x - self.start.t1_x);
                s.pelvis_excursion_m
                    .push(pelvis_com.x - sled_x - self.start.pelvis_x);
                let head_rotation = self
                    .body
                    .link("head")
                    .map(|h| pose_to_f64(self.world.bodies[h].position()).rotation)
                    .unwrap_or(DQuat::IDENTITY);
                let relative = head_rotation * self.start.head_rotation.conjugate();
                s.head_pitch_deg
                    .push(-twist_angle(relative, DVec3::Z).to_degrees());
                if let Some(head) = head {
                    let v = head.linvel().as_dvec3();
                    let w = head.angvel().as_dvec3();
                    s.head_velocity.push(v);
                    s.head_momentum.push(world_inertia(head) * w);
                    let oc = self
                        .body
                        .joint("upper_neck_C0C1")
                        .map(|j| self.body.joint_centre_m(&self.world, j))
                        .unwrap_or(head_com);
                    s.head_lever.push(head_com - oc);
                }
                for (k, band) in bands.iter().enumerate() {
                    if let Some(series) = s.belt_tension_n.get_mut(k) {
                        series.push(band.tension_n());
                    }
                }
            }
            Environment::Fall {
                floor_colliders,
                hip,
            } => {
                let touching = |link: &str| -> bool {
                    let Some(h) = self.body.link(link) else {
                        return false;
                    };
                    self.world.bodies[h].colliders().iter().any(|c| {
                        floor_colliders.iter().any(|f| {
                            self.world
                                .contact_pair(*c, *f)
                                .is_some_and(|pair| pair.has_any_active_contact())
                        })
                    })
                };
                s.hip_contact_force_n.push(hip.force_n());
                let vy = |link: &str| {
                    self.body
                        .link(link)
                        .map_or(0.0, |h| f64::from(self.world.bodies[h].linvel().y))
                };
                let previous = self.contacts.previous_vertical_velocity;
                if self.contacts.pelvis.is_none() && hip.pelvis_touching() {
                    self.contacts.pelvis = Some((t, previous[0]));
                }
                if self.contacts.head.is_none() && touching("head") {
                    self.contacts.head = Some((t, previous[1]));
                }
                if self.contacts.hand.is_none() {
                    if touching("forearm_hand_r") {
                        self.contacts.hand = Some((t, previous[2]));
                    } else if touching("forearm_hand_l") {
                        self.contacts.hand = Some((t, previous[3]));
                    }
                }
                self.contacts.previous_vertical_velocity = [
                    vy("pelvis"),
                    vy("head"),
                    vy("forearm_hand_r"),
                    vy("forearm_hand_l"),
                ];
            }
        }
        for joint in self.body.joints() {
            let v = self.body.range_violation(&self.world, joint);
            if v > self.worst_violation.0 {
                self.worst_violation = (v, joint.name.clone());
            }
        }
    }

    /// The result at the current time (normally called at the end).
    pub fn finish(mut self) -> RunResult {
        let dt = self.file.time_step_s;
        let s = &mut self.series;
        let metrics = match &self.environment {
            Environment::Sled { sled, bands } => {
                let mass = self
                    .body
                    .link("head")
                    .map_or(0.0, |h| f64::from(self.world.bodies[h].mass()));
                let gravity = DVec3::new(0.0, -crate::sled::STANDARD_GRAVITY_M_PER_S2, 0.0);
                let component = |v: &[DVec3], k: usize| -> Vec<f64> {
                    v.iter().map(|x| x.to_array()[k]).collect()
                };
                let mut force = vec![DVec3::ZERO; s.time_s.len()];
                let mut moment = vec![DVec3::ZERO; s.time_s.len()];
                for k in 0..3 {
                    let a = zero_phase_low_pass(
                        &derivative(&component(&s.head_velocity, k), dt),
                        dt,
                        NECK_LOAD_CUTOFF_HZ,
                    );
                    let dh = zero_phase_low_pass(
                        &derivative(&component(&s.head_momentum, k), dt),
                        dt,
                        NECK_LOAD_CUTOFF_HZ,
                    );
                    for i in 0..force.len().min(a.len()) {
                        let mut f = force[i].to_array();
                        f[k] = mass * (a[i] - gravity.to_array()[k]);
                        force[i] = DVec3::from_array(f);
                        let mut m = moment[i].to_array();
                        m[k] = dh[i];
                        moment[i] = DVec3::from_array(m);
                    }
                }
                for i in 0..moment.len().min(s.head_lever.len()) {
                    moment[i] += s.head_lever[i].cross(force[i]);
                }
                s.neck_force_n = force.iter().map(|f| f.length()).collect();
                s.neck_moment_n_m = moment.iter().map(|m| m.length()).collect();
                let peak = |v: &[f64]| {
                    Peak::max_of(&s.time_s, v.iter().copied()).unwrap_or(Peak {
                        value: f64::NAN,
                        time_s: f64::NAN,
                    })
                };
                let onset = sled.pulse.onset_s;
                let drift = s
                    .time_s
                    .iter()
                    .enumerate()
                    .filter(|(_, t)| **t <= onset)
                    .map(|(i, _)| {
                        s.head_excursion_m[i]
                            .abs()
                            .max(s.t1_excursion_m[i].abs())
                            .max(s.pelvis_excursion_m[i].abs())
                    })
                    .fold(0.0, f64::max);
                Metrics::Sled(SledMetrics {
                    head_excursion_m: peak(&s.head_excursion_m),
                    t1_excursion_m: peak(&s.t1_excursion_m),
                    pelvis_excursion_m: peak(&s.pelvis_excursion_m),
                    head_pitch_deg: peak(&s.head_pitch_deg),
                    neck_force_n: peak(&s.neck_force_n),
                    neck_moment_n_m: peak(&s.neck_moment_n_m),
                    pre_pulse_drift_m: drift,
                    belt_tension_n: bands
                        .iter()
                        .zip(&s.belt_tension_n)
                        .map(|(b, v)| (b.name.clone(), peak(v)))
                        .collect(),
                })
            }
            Environment::Fall { .. } => Metrics::Fall(FallMetrics {
                pelvis_impact_velocity_m_per_s: self.contacts.pelvis.map(|c| c.1),
                head_impact_velocity_m_per_s: self.contacts.head.map(|c| c.1),
                hand_impact_velocity_m_per_s: self.contacts.hand.map(|c| c.1),
                time_to_pelvis_contact_s: self.contacts.pelvis.map(|c| c.0),
                time_to_hand_contact_s: self.contacts.hand.map(|c| c.0),
                hip_contact_force_n: Peak::max_of(&s.time_s, s.hip_contact_force_n.iter().copied())
                    .filter(|p| p.value > 0.0),
            }),
        };
        RunResult {
            scene: self.file.name(),
            model: self.spec.model,
            control: self.spec.control,
            metrics,
            series: std::mem::take(&mut self.series),
            worst_range_violation: self.worst_violation.clone(),
            neck_reflex_onset_s: self.controller.neck_reflex_onset_s(),
            steps: self.step,
            validity: self
                .muscles
                .iter()
                .filter_map(|(_, m)| m.validity().map(|v| (m.name().to_string(), *v)))
                .collect(),
        }
    }

    /// The scene's file path.
    pub fn scene_path(&self) -> PathBuf {
        self.file.path.clone()
    }
}

/// A body's inertia tensor about its centre of mass in world axes, kg·m².
fn world_inertia(body: &rapier3d::dynamics::RigidBody) -> DMat3 {
    let props = body.mass_properties().local_mprops;
    let principal = props.principal_inertia().as_dvec3();
    let frame = props.principal_inertia_local_frame.as_dquat();
    let rotation = DMat3::from_quat(body.position().rotation.as_dquat() * frame);
    rotation * DMat3::from_diagonal(principal) * rotation.transpose()
}
