//! Recording a run to Rerun (`.rrd`), behind the `rerun` cargo feature.
//!
//! Through `rapier_actuator`'s scene recorder, on the `sim_time` timeline: every link (and the
//! sled, the floor) under `world/bodies/<link>` with its contact shapes, the muscles as lines
//! through their path points in `world/muscles` (labelled with their names) coloured by force
//! (blue at 0 to red at [`MUSCLE_FORCE_SCALE_N`]), the muscles' forces, lengths, velocities and
//! activations under `plots/muscles/<region>/<series>` (one series per muscle; regions `neck`,
//! `trunk`, `arm`, `leg`). Added here: the belt bands under `world/belts/<name>` coloured by tension
//! and `plots/belts/<name>/tension_n`; the run's summary quantities as time series under
//! `plots/summary/` (sled: excursions and head pitch; falls: pelvis and head heights, hip
//! contact force); first floor contacts of the pelvis, head and a hand as points at
//! `world/events` and lines of the `events` text log. The world is declared y-up.
//!
//! The recording opens in its own layout: the body in a large 3D view beside the summary
//! quantities (sled: excursions, head pitch, belt tensions; fall: heights, hip contact force)
//! and the muscle forces and activations as tabs, one per region, on the `sim_time` timeline.

use std::path::Path;

use rapier_actuator::record::{RecordError, RecordView, SceneRecorder};
use rapier3d::dynamics::RigidBodyHandle;

use crate::muscles::Region;
use crate::run::{HumanRun, ObserverError, RunObserver};

/// Muscle force drawn fully red, N.
pub const MUSCLE_FORCE_SCALE_N: f64 = 1000.0;

/// Belt tension drawn fully red, N.
pub const BELT_TENSION_SCALE_N: f64 = 2000.0;

/// The region a muscle's plots are grouped under: `neck`, `trunk`, `arm` (the elbow groups) or
/// `leg`.
fn plot_region(muscle: &crate::muscles::BodyMuscle) -> &'static str {
    match muscle.region {
        Region::Neck => "neck",
        Region::Trunk => "trunk",
        Region::Limb if muscle.group.starts_with("elbow") => "arm",
        Region::Limb => "leg",
    }
}

/// A Rerun recording of one run, a record every `every` steps.
pub struct HumanRecorder {
    recorder: SceneRecorder,
    every: usize,
    bodies: Vec<(String, RigidBodyHandle)>,
    contacts: Vec<(String, bool)>,
}

impl HumanRecorder {
    /// Starts a recording of `run` into `path`, recording every `every` rigid steps (at least
    /// 1) and the last one.
    pub fn to_file(path: &Path, run: &HumanRun, every: usize) -> Result<Self, RecordError> {
        let mut bodies = run.body().skeleton().links().to_vec();
        if let Some(sled) = run.sled() {
            bodies.push(("sled".to_string(), sled.body));
        }
        if let Some(floor) = run
            .floor_colliders()
            .first()
            .and_then(|c| run.world.colliders.get(*c))
            .and_then(|c| c.parent())
        {
            bodies.push(("floor".to_string(), floor));
        }
        let view = RecordView {
            world: &run.world,
            bodies: &bodies,
            muscles: run.muscles(),
            time_s: run.time_s(),
            step: run.steps_taken(),
        };
        let recorder = SceneRecorder::to_file_with_grouped_plots(path, view, |name| {
            run.body_muscles()
                .iter()
                .find(|m| m.name == name)
                .map_or("other", plot_region)
                .to_string()
        })?
        .with_force_scale_n(MUSCLE_FORCE_SCALE_N)
        .with_y_up()?;
        let entities = |names: &[&str]| -> Vec<String> {
            names
                .iter()
                .map(|n| format!("/plots/summary/{n}"))
                .collect()
        };
        let plots: Vec<(String, Vec<String>)> = if run.sled().is_some() {
            vec![
                (
                    "excursions relative to the sled (m)".to_string(),
                    entities(&[
                        "head_excursion_m",
                        "t1_excursion_m",
                        "pelvis_excursion_m",
                        "sled_displacement_m",
                    ]),
                ),
                (
                    "head pitch (deg)".to_string(),
                    entities(&["head_pitch_deg"]),
                ),
                (
                    "belt tension (N)".to_string(),
                    vec!["/plots/belts/**".to_string()],
                ),
            ]
        } else {
            vec![
                (
                    "heights (m)".to_string(),
                    entities(&["pelvis_height_m", "head_height_m"]),
                ),
                (
                    "hip contact force (N)".to_string(),
                    entities(&["hip_contact_force_n"]),
                ),
            ]
        };
        recorder.send_layout(view, &plots)?;
        let contacts = ["pelvis", "head", "hand"]
            .iter()
            .map(|l| (l.to_string(), false))
            .collect();
        Ok(Self {
            recorder,
            every: every.max(1),
            bodies,
            contacts,
        })
    }

    fn record(&mut self, run: &HumanRun) -> Result<(), RecordError> {
        let view = RecordView {
            world: &run.world,
            bodies: &self.bodies,
            muscles: run.muscles(),
            time_s: run.time_s(),
            step: run.steps_taken(),
        };
        self.recorder.record(view)?;
        let rec = self.recorder.stream();
        for band in run.bands() {
            let points: Vec<[f32; 3]> = band
                .kinematics()
                .points_m
                .iter()
                .map(|p| p.as_vec3().to_array())
                .collect();
            let t = (band.tension_n() / BELT_TENSION_SCALE_N).clamp(0.0, 1.0);
            let mix = |a: f64, b: f64| (a + (b - a) * t).round() as u8;
            rec.log(
                format!("world/belts/{}", band.name),
                &rerun::LineStrips3D::new([points])
                    .with_colors([rerun::Color::from_rgb(
                        mix(230.0, 230.0),
                        mix(200.0, 40.0),
                        mix(40.0, 30.0),
                    )])
                    .with_radii([0.02]),
            )?;
            rec.log(
                format!("plots/belts/{}/tension_n", band.name),
                &rerun::Scalars::single(band.tension_n()),
            )?;
        }
        let s = run.series();
        let last = |v: &[f64]| v.last().copied().unwrap_or(f64::NAN);
        let summary: Vec<(&str, f64)> = if run.sled().is_some() {
            vec![
                ("head_excursion_m", last(&s.head_excursion_m)),
                ("t1_excursion_m", last(&s.t1_excursion_m)),
                ("pelvis_excursion_m", last(&s.pelvis_excursion_m)),
                ("head_pitch_deg", last(&s.head_pitch_deg)),
                ("sled_displacement_m", run.sled_displacement_m()),
            ]
        } else {
            vec![
                ("pelvis_height_m", last(&s.pelvis_height_m)),
                ("head_height_m", last(&s.head_height_m)),
                ("hip_contact_force_n", last(&s.hip_contact_force_n)),
            ]
        };
        for (name, value) in summary {
            rec.log(
                format!("plots/summary/{name}"),
                &rerun::Scalars::single(value),
            )?;
        }
        Ok(())
    }

    /// Logs first floor contacts as they happen (checked every step).
    fn log_contacts(&mut self, run: &HumanRun) -> Result<(), RecordError> {
        for ((name, contact), (_, seen)) in
            run.first_contacts().iter().zip(self.contacts.iter_mut())
        {
            let Some((time_s, velocity)) = contact else {
                continue;
            };
            if *seen {
                continue;
            }
            *seen = true;
            let link = match *name {
                "hand" => "forearm_hand_r",
                other => other,
            };
            let Some(handle) = run.body().link(link) else {
                continue;
            };
            let rec = self.recorder.stream();
            rec.set_duration_secs("sim_time", run.time_s());
            rec.set_time_sequence("step", run.steps_taken() as i64);
            let com = crate::body::centre_of_mass(&run.world.bodies[handle]);
            rec.log(
                "world/events",
                &rerun::Points3D::new([com.as_vec3().to_array()])
                    .with_radii([0.04])
                    .with_labels([format!("{name} contact")]),
            )?;
            rec.log(
                "events",
                &rerun::TextLog::new(format!(
                    "{name}: first floor contact at {time_s:.4} s, vertical velocity {velocity:.2} m/s"
                )),
            )?;
        }
        Ok(())
    }
}

impl RunObserver for HumanRecorder {
    fn observe(&mut self, run: &HumanRun) -> Result<(), ObserverError> {
        self.log_contacts(run)?;
        if run.steps_taken().is_multiple_of(self.every) || run.is_finished() {
            self.record(run)?;
        }
        Ok(())
    }

    fn finish(self: Box<Self>) -> Result<(), ObserverError> {
        Ok(self.recorder.finish()?)
    }
}
