//! Recording a scene to Rerun (`.rrd`), behind the `rerun` cargo feature.
//!
//! On the `sim_time` timeline (and the `step` sequence): every link as a transform under
//! `world/bodies/<link>` with its collider shapes as static children, every muscle as a line
//! strip through its path points under `world/muscles/<name>` coloured from blue (slack) to red
//! (at or above the force scale), and the muscle scalars as time series under
//! `plots/<name>/{force_n,length_m,velocity_m_per_s,activation}` (or, for many muscles,
//! `plots/muscles/<group>/<series>` with one series per muscle of the group); a warning on
//! `events/validity` the first time a muscle's model runs outside its documented range.
//!
//! [`SceneRecorder::send_layout`] puts a viewer layout (a Rerun blueprint) in the recording: a
//! large 3D view of `world` beside a column of time-series views, on the `sim_time` timeline.

use std::path::Path;

use rapier3d::math::glamx::glam::{DQuat, DVec3};

use crate::convert::{PoseF64, pose_to_f64};
use rapier3d::dynamics::RigidBodyHandle;
use rapier3d::prelude::PhysicsWorld;

use crate::scene::Scene;
use crate::set::MuscleSet;

/// Why a recording failed.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    /// The recording stream failed (e.g. the file cannot be created).
    #[error("recording: {0}")]
    Stream(#[from] rerun::RecordingStreamError),
    /// The recording could not be flushed to its file.
    #[error("recording: {0}")]
    Flush(#[from] rerun::sink::SinkFlushError),
}

/// What a recording reads at one instant: the world, the named bodies, the muscles and the
/// time. [`Scene::view`] gives one for a scene; build one by hand for your own world.
#[derive(Clone, Copy)]
pub struct RecordView<'a> {
    /// The Rapier world.
    pub world: &'a PhysicsWorld,
    /// Bodies to draw, with their names (entity paths `world/bodies/<name>`).
    pub bodies: &'a [(String, RigidBodyHandle)],
    /// The muscles.
    pub muscles: &'a MuscleSet,
    /// Simulation time, s.
    pub time_s: f64,
    /// Rigid step index.
    pub step: usize,
}

impl Scene {
    /// The scene as a recording sees it.
    pub fn view(&self) -> RecordView<'_> {
        RecordView {
            world: &self.world,
            bodies: self.skeleton().links(),
            muscles: self.muscles(),
            time_s: self.time_s(),
            step: self.steps_taken(),
        }
    }
}

/// A Rerun recording of a scene, one record per call of [`SceneRecorder::record`].
pub struct SceneRecorder {
    stream: rerun::RecordingStream,
    force_scale_n: f64,
    /// For grouped plots, the groups in order of first appearance and each muscle's group (in
    /// the muscle set's order); `None` for one plot entity per muscle and series.
    groups: Option<PlotGroups>,
    /// The muscles whose leaving their model's range is already on `events/validity`.
    reported_out_of_range: std::cell::RefCell<Vec<crate::set::MuscleHandle>>,
}

/// The groups of grouped muscle plots.
struct PlotGroups {
    /// Group names, in order of first appearance.
    names: Vec<String>,
    /// Each muscle's group (an index into `names`), in the muscle set's order.
    of_muscle: Vec<usize>,
}

/// The muscle series of a recording, in the order they are logged.
const MUSCLE_SERIES: [(&str, [u8; 3]); 4] = [
    ("force_n", [220, 60, 40]),
    ("length_m", [60, 120, 220]),
    ("velocity_m_per_s", [120, 120, 120]),
    ("activation", [40, 160, 80]),
];

/// The force at which a muscle line is drawn fully red, N, unless changed with
/// [`SceneRecorder::with_force_scale_n`].
pub const DEFAULT_FORCE_SCALE_N: f64 = 40.0;

impl SceneRecorder {
    /// Starts a recording of `scene` into the file `path` and logs its static parts
    /// (coordinate frame, collider shapes, series styles) and its viewer layout
    /// ([`SceneRecorder::send_layout`] with no plots besides the muscles').
    pub fn to_file(path: &Path, scene: RecordView<'_>) -> Result<Self, RecordError> {
        let recorder = Self::start(path, scene, None)?;
        recorder.send_layout(scene, &[])?;
        Ok(recorder)
    }

    /// As [`SceneRecorder::to_file`], but all muscles are one entity of line strips
    /// (`world/muscles`, labelled with the muscle names) and their series are plotted as four
    /// entities per group of muscles (`group_of` names each muscle's group), with one series
    /// per muscle, `plots/muscles/<group>/{force_n,length_m,velocity_m_per_s,activation}`,
    /// instead of five entities per muscle: far smaller recordings for many muscles, and plots
    /// whose legends stay readable. It sends no layout: call [`SceneRecorder::send_layout`]
    /// with the plots of your own beside the muscles'.
    pub fn to_file_with_grouped_plots(
        path: &Path,
        scene: RecordView<'_>,
        group_of: impl Fn(&str) -> String,
    ) -> Result<Self, RecordError> {
        let mut names: Vec<String> = Vec::new();
        let mut of_muscle = Vec::new();
        for (_, actuator) in scene.muscles.iter() {
            let group = group_of(actuator.name());
            let index = names.iter().position(|g| *g == group).unwrap_or_else(|| {
                names.push(group);
                names.len() - 1
            });
            of_muscle.push(index);
        }
        Self::start(path, scene, Some(PlotGroups { names, of_muscle }))
    }

    fn start(
        path: &Path,
        scene: RecordView<'_>,
        groups: Option<PlotGroups>,
    ) -> Result<Self, RecordError> {
        let stream = rerun::RecordingStreamBuilder::new("musclebench").save(path)?;
        let recorder = Self {
            stream,
            force_scale_n: DEFAULT_FORCE_SCALE_N,
            groups,
            reported_out_of_range: Default::default(),
        };
        recorder.log_static(scene)?;
        Ok(recorder)
    }

    /// The muscle plot views of this recording, `(title, entity paths)` per view: for
    /// grouped plots a force view and an activation view per group, otherwise one view each of
    /// every muscle's force, length and activation.
    pub fn muscle_plot_views(&self, scene: RecordView<'_>) -> Vec<(String, Vec<String>)> {
        match &self.groups {
            Some(groups) => ["force_n", "activation"]
                .iter()
                .flat_map(|series| {
                    groups.names.iter().map(move |g| {
                        let what = if *series == "force_n" {
                            "force (N)"
                        } else {
                            "activation"
                        };
                        (
                            format!("{g}: {what}"),
                            vec![format!("/plots/muscles/{g}/{series}")],
                        )
                    })
                })
                .collect(),
            None => [
                ("force_n", "muscle force (N)"),
                ("length_m", "path length (m)"),
                ("activation", "activation"),
            ]
            .iter()
            .map(|(series, title)| {
                let entities = scene
                    .muscles
                    .iter()
                    .map(|(_, a)| format!("/plots/{}/{series}", a.name()))
                    .collect();
                (title.to_string(), entities)
            })
            .collect(),
        }
    }

    /// Puts a viewer layout into the recording, active when it opens: the 3D view of `world`
    /// (three fifths of the width) beside a column of `plots` (`(title, entity paths)`, one
    /// time-series view each, top to bottom), then the [muscle
    /// plots](SceneRecorder::muscle_plot_views) as tabs (for grouped plots a row of force tabs
    /// and a row of activation tabs), on the `sim_time` timeline, with the blueprint and
    /// selection panels collapsed.
    pub fn send_layout(
        &self,
        scene: RecordView<'_>,
        plots: &[(String, Vec<String>)],
    ) -> Result<(), RecordError> {
        use rerun::blueprint::{
            Blueprint, BlueprintActivation, BlueprintPanel, ContainerLike, Horizontal,
            SelectionPanel, Spatial3DView, Tabs, TimePanel, TimeSeriesView, Vertical,
            components::PanelState,
        };
        let view = |(title, entities): &(String, Vec<String>)| -> ContainerLike {
            TimeSeriesView::new(title.clone())
                .with_contents(entities.clone())
                .into()
        };
        let mut column: Vec<ContainerLike> = plots.iter().map(view).collect();
        let muscles = self.muscle_plot_views(scene);
        match &self.groups {
            Some(groups) => {
                for row in muscles.chunks(groups.names.len().max(1)) {
                    column.push(Tabs::new(row.iter().map(view)).into());
                }
            }
            None => column.extend(muscles.iter().map(view)),
        }
        let rows = column.len();
        let root = Horizontal::new([
            Spatial3DView::new("world").with_origin("/world").into(),
            Vertical::new(column)
                .with_row_shares(vec![1.0; rows])
                .into(),
        ])
        .with_column_shares([3.0, 2.0]);
        Blueprint::new(root)
            .with_time_panel(TimePanel::new().with_timeline("sim_time"))
            .with_blueprint_panel(BlueprintPanel::new().with_state(PanelState::Collapsed))
            .with_selection_panel(SelectionPanel::new().with_state(PanelState::Collapsed))
            .send(
                &self.stream,
                BlueprintActivation {
                    make_active: true,
                    make_default: true,
                },
            )?;
        Ok(())
    }

    /// Sets the force drawn fully red, N.
    pub fn with_force_scale_n(mut self, force_scale_n: f64) -> Self {
        self.force_scale_n = force_scale_n;
        self
    }

    /// Declares the world's up axis as +y instead of +z (for y-up models such as the human
    /// body of `scenes/human`).
    pub fn with_y_up(self) -> Result<Self, RecordError> {
        self.stream
            .log_static("world", &rerun::ViewCoordinates::RIGHT_HAND_Y_UP())?;
        Ok(self)
    }

    /// The recording stream, to log more entities beside the scene's.
    pub fn stream(&self) -> &rerun::RecordingStream {
        &self.stream
    }

    /// The colour of `force_n` on this recording's scale (blue at 0 to red at the scale).
    pub fn force_colour(&self, force_n: f64) -> rerun::Color {
        force_colour(force_n, self.force_scale_n)
    }

    fn log_static(&self, scene: RecordView<'_>) -> Result<(), RecordError> {
        self.stream
            .log_static("world", &rerun::ViewCoordinates::RIGHT_HAND_Z_UP())?;
        for (link, body) in scene.bodies {
            let Some(rb) = scene.world.bodies.get(*body) else {
                continue;
            };
            for (i, handle) in rb.colliders().iter().enumerate() {
                let Some(collider) = scene.world.colliders.get(*handle) else {
                    continue;
                };
                let local = collider
                    .position_wrt_parent()
                    .map_or(PoseF64::IDENTITY, pose_to_f64);
                let path = format!("world/bodies/{link}/collider_{i}");
                self.log_shape(&path, collider.shape(), &local)?;
            }
        }
        if let Some(groups) = &self.groups {
            for (g, group) in groups.names.iter().enumerate() {
                let names: Vec<String> = scene
                    .muscles
                    .iter()
                    .zip(&groups.of_muscle)
                    .filter(|(_, of)| **of == g)
                    .map(|((_, a), _)| a.name().to_string())
                    .collect();
                for (series, _) in MUSCLE_SERIES {
                    self.stream.log_static(
                        format!("plots/muscles/{group}/{series}"),
                        &rerun::SeriesLines::new().with_names(names.clone()),
                    )?;
                }
            }
            return Ok(());
        }
        for (_, actuator) in scene.muscles.iter() {
            let name = actuator.name();
            for (series, colour) in MUSCLE_SERIES {
                self.stream.log_static(
                    format!("plots/{name}/{series}"),
                    &rerun::SeriesLines::new()
                        .with_names([format!("{name} {series}")])
                        .with_colors([colour]),
                )?;
            }
        }
        Ok(())
    }

    fn log_shape(
        &self,
        path: &str,
        shape: &dyn rapier3d::geometry::Shape,
        local: &PoseF64,
    ) -> Result<(), RecordError> {
        let transform = |pose: &PoseF64| {
            rerun::Transform3D::from_translation_rotation(
                pose.translation_m.as_vec3().to_array(),
                rerun::Quaternion::from_xyzw(pose.rotation.as_quat().to_array()),
            )
        };
        if let Some(ball) = shape.as_ball() {
            self.stream.log_static(path, &transform(local))?;
            let r = ball.radius;
            self.stream.log_static(
                format!("{path}/shape"),
                &rerun::Ellipsoids3D::from_half_sizes([[r, r, r]]),
            )?;
        } else if let Some(cuboid) = shape.as_cuboid() {
            self.stream.log_static(path, &transform(local))?;
            self.stream.log_static(
                format!("{path}/shape"),
                &rerun::Boxes3D::from_half_sizes([cuboid.half_extents.to_array()]),
            )?;
        } else if let Some(capsule) = shape.as_capsule() {
            // Rerun's capsule runs along +z from its origin: place it at `a`, turned towards `b`.
            let a = capsule.segment.a.as_dvec3();
            let b = capsule.segment.b.as_dvec3();
            let axis = b - a;
            let turn = if axis.length() > 0.0 {
                DQuat::from_rotation_arc(DVec3::Z, axis.normalize())
            } else {
                DQuat::IDENTITY
            };
            let pose = crate::skeleton::compose(
                local,
                &PoseF64 {
                    rotation: turn,
                    translation_m: a,
                },
            );
            self.stream.log_static(path, &transform(&pose))?;
            self.stream.log_static(
                format!("{path}/shape"),
                &rerun::Capsules3D::from_lengths_and_radii(
                    [axis.length() as f32],
                    [capsule.radius],
                ),
            )?;
        } else if let Some(cylinder) = shape.as_cylinder() {
            // Parry's cylinder is centred on its y axis, Rerun's on z.
            let pose = crate::skeleton::compose(
                local,
                &PoseF64 {
                    rotation: DQuat::from_rotation_x(std::f64::consts::FRAC_PI_2),
                    translation_m: DVec3::ZERO,
                },
            );
            self.stream.log_static(path, &transform(&pose))?;
            self.stream.log_static(
                format!("{path}/shape"),
                &rerun::Cylinders3D::from_lengths_and_radii(
                    [2.0 * cylinder.half_height],
                    [cylinder.radius],
                ),
            )?;
        }
        Ok(())
    }

    /// Logs the scene's current state at its current time.
    pub fn record(&self, scene: RecordView<'_>) -> Result<(), RecordError> {
        let rec = &self.stream;
        rec.set_duration_secs("sim_time", scene.time_s);
        rec.set_time_sequence("step", scene.step as i64);
        for (link, body) in scene.bodies {
            let Some(rb) = scene.world.bodies.get(*body) else {
                continue;
            };
            let pose = rb.position();
            rec.log(
                format!("world/bodies/{link}"),
                &rerun::Transform3D::from_translation_rotation(
                    pose.translation.to_array(),
                    rerun::Quaternion::from_xyzw(pose.rotation.to_array()),
                ),
            )?;
        }
        let group_count = self.groups.as_ref().map_or(0, |g| g.names.len());
        // Per group, per series, the values of the group's muscles.
        let mut grouped: Vec<[Vec<f64>; 4]> = vec![Default::default(); group_count];
        let (mut strips, mut colours, mut labels) = (Vec::new(), Vec::new(), Vec::new());
        for (index, (_, actuator)) in scene.muscles.iter().enumerate() {
            let name = actuator.name();
            let points: Vec<[f32; 3]> = actuator
                .kinematics()
                .points_m
                .iter()
                .map(|p| p.as_vec3().to_array())
                .collect();
            let (force, length, velocity, activation) =
                match (actuator.last_input(), actuator.last_output()) {
                    (Some(i), Some(o)) => (
                        o.force_n.unwrap_or(0.0),
                        i.path_length_m,
                        i.path_velocity_m_per_s,
                        o.activation,
                    ),
                    _ => (0.0, f64::NAN, f64::NAN, 0.0),
                };
            let values = [force, length, velocity, activation];
            if let Some(groups) = &self.groups {
                let group = &mut grouped[groups.of_muscle[index]];
                for (k, v) in values.into_iter().enumerate() {
                    group[k].push(v);
                }
                strips.push(points);
                colours.push(force_colour(force, self.force_scale_n));
                labels.push(name.to_string());
                continue;
            }
            rec.log(
                format!("world/muscles/{name}"),
                &rerun::LineStrips3D::new([points])
                    .with_colors([force_colour(force, self.force_scale_n)])
                    .with_radii([0.002]),
            )?;
            for ((series, _), value) in MUSCLE_SERIES.iter().zip(values) {
                rec.log(
                    format!("plots/{name}/{series}"),
                    &rerun::Scalars::single(value),
                )?;
            }
        }
        self.log_validity(scene)?;
        if let Some(groups) = &self.groups {
            rec.log(
                "world/muscles",
                &rerun::LineStrips3D::new(strips)
                    .with_colors(colours)
                    .with_radii([0.003])
                    .with_labels(labels)
                    .with_show_labels(false),
            )?;
            for (group, series_values) in groups.names.iter().zip(grouped) {
                for ((series, _), values) in MUSCLE_SERIES.iter().zip(series_values) {
                    rec.log(
                        format!("plots/muscles/{group}/{series}"),
                        &rerun::Scalars::new(values),
                    )?;
                }
            }
        }
        Ok(())
    }

    /// Logs on `events/validity` (a warning of the text log) each muscle the first time it is
    /// seen outside its model's documented range.
    fn log_validity(&self, scene: RecordView<'_>) -> Result<(), RecordError> {
        let mut reported = self.reported_out_of_range.borrow_mut();
        for (handle, actuator) in scene.muscles.iter() {
            let Some(validity) = actuator.validity() else {
                continue;
            };
            if reported.contains(&handle) {
                continue;
            }
            reported.push(handle);
            self.stream.log(
                "events/validity",
                &rerun::TextLog::new(format!(
                    "{}: {} from t = {} s",
                    actuator.name(),
                    validity.kind,
                    validity.first_time_s
                ))
                .with_level(rerun::TextLogLevel::WARN),
            )?;
        }
        Ok(())
    }

    /// Flushes the recording to its sink and closes it.
    pub fn finish(self) -> Result<(), RecordError> {
        self.stream.flush_blocking()?;
        Ok(())
    }
}

/// Blue at zero force to red at `scale_n` and above.
fn force_colour(force_n: f64, scale_n: f64) -> rerun::Color {
    let t = (force_n / scale_n).clamp(0.0, 1.0);
    let mix = |a: f64, b: f64| (a + (b - a) * t).round() as u8;
    rerun::Color::from_rgb(mix(40.0, 230.0), mix(80.0, 40.0), mix(220.0, 30.0))
}
