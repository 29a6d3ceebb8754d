//! The scene file's schema: unknown, stray, missing and mistyped fields are errors naming the
//! file, the line and the field; a scene file written by `SceneFile::to_toml` reads back equal;
//! duplicate muscle names, bad CSV waveforms and drivers of multibody links are errors; a built
//! scene names its handles.

use std::error::Error as _;
use std::path::{Path, PathBuf};

use muscle::curves::LinearCurve;
use muscle::stepping::ControlKind;
use muscle::{ModelId, ModelOptions, Registry};
use rapier_actuator::scene::{
    CsvWaveformError, DriverSpec, DriverTarget, InitialJoint, MuscleSpec, ProbeSpec,
};
use rapier_actuator::skeleton::{JointHandle, JointModel};
use rapier_actuator::{Scene, SceneError, SceneFile, Waveform};

/// The MAT_156 benchmark rig scene.
const SCENE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../scenes/benchmark/hl2002_stretch_9mm_9mmps_mat156.toml"
);

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A fresh directory for the files of test `name` (no tempfile dependency here).
fn scratch_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "rapier_actuator_scene_schema_{}_{name}",
        std::process::id()
    ));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The rig scene's text with `from` (which must occur once) replaced by `to`, read as the rig
/// scene: the error, its message and the edited text.
fn error_after(from: &str, to: &str) -> (SceneError, String, String) {
    let original = std::fs::read_to_string(SCENE).unwrap();
    assert_eq!(original.matches(from).count(), 1, "{from}");
    let text = original.replace(from, to);
    let error = SceneFile::parse_in(&text, SCENE, &Registry::builtin()).unwrap_err();
    let message = error.to_string();
    assert!(message.starts_with(SCENE), "{message}");
    assert!(!message.contains('\n'), "{message}");
    (error, message, text)
}

/// The line (from 1) of `text` where the only `needle` starts.
fn line_of(text: &str, needle: &str) -> usize {
    assert_eq!(text.matches(needle).count(), 1, "{needle}");
    text[..text.find(needle).unwrap()].matches('\n').count() + 1
}

/// Asserts that `message` is a schema error at `line` and `path` whose text contains `what`.
fn assert_schema(error: &SceneError, message: &str, line: usize, path: &str, what: &str) {
    let SceneError::Schema {
        line: Some(l),
        path: Some(p),
        ..
    } = error
    else {
        panic!("not a schema error with a line and path: {message}");
    };
    assert_eq!((*l, p.as_str()), (line, path), "{message}");
    let location = if path.is_empty() {
        format!("line {line}, top level: ")
    } else {
        format!("line {line}, `{path}`: ")
    };
    assert!(message.contains(&format!("{location}{what}")), "{message}");
}

#[test]
fn unknown_fields_are_errors_at_every_level() {
    let cases = [
        (
            "solver_iterations = 1\n",
            "solver_iterations = 1\ncolour = 2\n",
            "colour",
        ),
        (
            "model = \"mat156\"\n",
            "model = \"mat156\"\ncolour = 2\n",
            "muscles[0].colour",
        ),
        (
            "{ link = \"ground\",",
            "{ colour = 2, link = \"ground\",",
            "muscles[0].path[0].colour",
        ),
        (
            "kind = \"excitation\"\n",
            "kind = \"excitation\"\ncolour = 2\n",
            "muscles[0].control.colour",
        ),
        (
            "joint = \"slide\"\nwaveform",
            "joint = \"slide\"\ncolour = 2\nwaveform",
            "drivers[0].colour",
        ),
        (
            "joints = [\"slide\"]\n",
            "joints = [\"slide\"]\ncolour = 2\n",
            "probes.colour",
        ),
    ];
    for (from, to, path) in cases {
        let (error, message, text) = error_after(from, to);
        let line = line_of(&text, "colour");
        assert_schema(
            &error,
            &message,
            line,
            path,
            "unknown field `colour`, expected",
        );
    }
    // In [[initial_joints]], which the rig scene does not have.
    let (error, message, text) = error_after(
        "[probes]",
        "[[initial_joints]]\njoint = \"slide\"\nposition = 0.0\nvelocity = 0.0\ncolour = 2\n\n[probes]",
    );
    assert_schema(
        &error,
        &message,
        line_of(&text, "colour"),
        "initial_joints[0].colour",
        "unknown field `colour`, expected one of `joint`, `position`, `velocity`",
    );
}

#[test]
fn a_field_of_another_waveform_is_an_error_naming_it() {
    // `amplitude` (a sine's) in the driver's ramp: the message names the table and its line.
    let (error, message, text) = error_after("end_s = 3.38", "end_s = 3.38\namplitude = 2.0");
    assert_schema(
        &error,
        &message,
        line_of(&text, "[[drivers]]"),
        "drivers[0]",
        "field `amplitude` does not belong to a `ramp` waveform (whose fields are from, to, \
         start_s, end_s)",
    );
    // `from` (a ramp's) in the control's piecewise-linear table.
    let (error, message, text) =
        error_after("kind = \"excitation\"", "kind = \"excitation\"\nfrom = 0.0");
    assert_schema(
        &error,
        &message,
        line_of(&text, "[muscles.control]"),
        "muscles[0].control",
        "field `from` does not belong to a `piecewise_linear` waveform (whose fields are \
         time_s, value)",
    );
    // A body's fields beside `joint`.
    let (error, message, text) = error_after(
        "joint = \"slide\"\nwaveform",
        "joint = \"slide\"\naxis = [1.0, 0.0, 0.0]\nwaveform",
    );
    assert_schema(
        &error,
        &message,
        line_of(&text, "[[drivers]]"),
        "drivers[0]",
        "field `axis` belongs to a driver of a body",
    );
}

#[test]
fn a_value_of_the_wrong_type_is_an_error_at_its_line() {
    let cases = [
        (
            "time_step_s = 0.001",
            "time_step_s = \"fast\"",
            "time_step_s",
            "invalid type: string \"fast\", expected f64",
        ),
        (
            "time_s = [0.0, 0.949,",
            "time_s = [0.0, \"soon\",",
            "muscles[0].control.time_s[1]",
            "invalid type: string \"soon\", expected f64",
        ),
        (
            "solver_iterations = 1",
            "solver_iterations = 1.5",
            "solver_iterations",
            "invalid type: floating point `1.5`, expected usize",
        ),
        (
            "point_m = [0.0, 0.0, 0.0]",
            "point_m = [0.0, 0.0]",
            "muscles[0].path[1].point_m",
            "invalid length 2, expected an array of length 3",
        ),
        (
            "waveform = \"ramp\"",
            "waveform = \"square\"",
            "drivers[0].waveform",
            "unknown variant `square`, expected one of `hold`, `ramp`, `sine`, \
             `piecewise_linear`, `csv`",
        ),
    ];
    for (from, to, path, what) in cases {
        let (error, message, text) = error_after(from, to);
        assert_schema(&error, &message, line_of(&text, to), path, what);
    }
    // A piecewise-linear `value` that is one number: an error of the table.
    let (error, message, text) =
        error_after("value = [0.0, 0.0, 1.0, 1.0, 0.0, 0.0]", "value = 0.5");
    assert_schema(
        &error,
        &message,
        line_of(&text, "[muscles.control]"),
        "muscles[0].control",
        "`value` of a `piecewise_linear` waveform must be an array of numbers",
    );
    // Not TOML at all.
    let (error, message, text) = error_after("description =", "description");
    let line = line_of(&text, "description ");
    assert!(
        matches!(&error, SceneError::Schema { path: None, line: Some(l), .. } if *l == line),
        "{message}"
    );
    assert!(
        message.contains(&format!("line {line}, not valid TOML: ")),
        "{message}"
    );
}

#[test]
fn a_missing_field_is_an_error_naming_it() {
    let (error, message, _) = error_after("urdf = \"rig.urdf\"\n", "");
    assert_schema(&error, &message, 1, "", "missing field `urdf`");
    let (error, message, text) = error_after("name = \"soleus\"\n", "");
    let line = line_of(&text, "[[muscles]]");
    assert_schema(&error, &message, line, "muscles[0]", "missing field `name`");
    let (error, message, text) = error_after("to = 0.009\n", "");
    let line = line_of(&text, "[[drivers]]");
    assert_schema(&error, &message, line, "drivers[0]", "missing field `to`");
    let (error, message, text) = error_after("joint = \"slide\"\nwaveform", "waveform");
    assert_schema(
        &error,
        &message,
        line_of(&text, "[[drivers]]"),
        "drivers[0]",
        "missing field `body` (or `joint`)",
    );
}

#[test]
fn validated_values_name_their_table_field_and_value() {
    let (_, message, _) = error_after("time_s = [0.0, 0.949, 0.95,", "time_s = [0.0, 0.949, 0.94,");
    assert!(
        message
            .ends_with("[muscles[0].control] `time_s[2]` = 0.94 is outside non-decreasing times"),
        "{message}"
    );
    let (_, message, _) = error_after("model = \"mat156\"", "model = \"hill\"");
    assert!(
        message.ends_with("[muscles[0]] `model` = \"hill\" is not one of mat156, ehtm, vexat"),
        "{message}"
    );
    let (_, message, _) = error_after(
        "joint = \"slide\"\nwaveform",
        "body = \"carriage\"\nmotion = \"translation\"\naxis = [0.0, 0.0, 0.0]\nwaveform",
    );
    assert!(
        message.ends_with("[drivers[0]] `axis` = 0 is outside axes of non-zero length"),
        "{message}"
    );
}

/// Magnitudes beyond any rig or body (a typo, a unit slip, a value that Rapier's `f32` would
/// make infinite) are refused with their bound.
#[test]
fn absurd_magnitudes_are_refused() {
    let (_, message, _) = error_after(
        "gravity_m_per_s2 = [0.0, 0.0, 0.0]",
        "gravity_m_per_s2 = [0.0, -1e300, 0.0]",
    );
    assert!(
        message.ends_with("top level `gravity_m_per_s2[1]` = -1e300 is outside [-1000, 1000]"),
        "{message}"
    );
    let (_, message, _) = error_after(
        "{ link = \"carriage\", point_m = [0.0, 0.0, 0.0] }",
        "{ link = \"carriage\", point_m = [0.0, 0.0, 1e39] }",
    );
    assert!(
        message.ends_with("[muscles[0].path[1]] `point_m[2]` = 1e39 is outside [-100, 100]"),
        "{message}"
    );
}

#[test]
fn duplicate_muscle_names_are_an_error_naming_both() {
    let (error, message, _) = error_after(
        "[[drivers]]",
        "[[muscles]]\nname = \"other\"\nmodel = \"ehtm\"\nparameters = \"p.toml\"\npath = []\n\
         [muscles.control]\nkind = \"activation\"\nwaveform = \"hold\"\nvalue = 0.0\n\n\
         [[muscles]]\nname = \"soleus\"\nmodel = \"vexat\"\nparameters = \"p.toml\"\npath = []\n\
         [muscles.control]\nkind = \"activation\"\nwaveform = \"hold\"\nvalue = 0.0\n\n\
         [[drivers]]",
    );
    assert!(
        matches!(&error, SceneError::DuplicateMuscle { name, first: 0, second: 2, .. } if name == "soleus"),
        "{message}"
    );
    assert!(
        message.ends_with("[muscles[0]] and [muscles[2]] are both named `soleus`"),
        "{message}"
    );
}

/// A scene file with every kind of waveform, a body driver and initial joints, written in code.
fn scene_in_code(path: PathBuf) -> SceneFile {
    let root = workspace().canonicalize().unwrap();
    let curve = LinearCurve::new(vec![0.0, 0.1, 0.25], vec![0.0, 0.3, 1.0 / 3.0]).unwrap();
    SceneFile {
        path,
        description: "every field, written in code".to_string(),
        urdf: root.join("scenes/benchmark/rig.urdf"),
        joint_model: JointModel::Multibody,
        fixed_root: false,
        gravity_m_per_s2: [0.0, -9.81, 1e-300],
        time_step_s: 1.0 / 3000.0,
        duration_s: 0.5,
        solver_iterations: 7,
        muscles: vec![
            MuscleSpec {
                name: "a".to_string(),
                model: ModelId::VEXAT,
                parameters: root.join("models/catsoleus/hl2002.toml"),
                path: vec![
                    ("ground".to_string(), [-0.0452658, 0.0, 0.1]),
                    ("carriage".to_string(), [0.0, 1.0 / 7.0, 0.0]),
                ],
                control_kind: ControlKind::Activation,
                control: Waveform::PiecewiseLinear(curve),
            },
            MuscleSpec {
                name: "b".to_string(),
                model: ModelId::EHTM,
                parameters: root.join("models/catsoleus/hl2002.toml"),
                path: vec![],
                control_kind: ControlKind::Excitation,
                control: Waveform::Sine {
                    offset: 0.5,
                    amplitude: 0.25,
                    frequency_hz: 2.0,
                    start_s: 0.125,
                },
            },
            MuscleSpec {
                name: "c".to_string(),
                model: ModelId::MAT156,
                parameters: root.join("models/catsoleus/hl2002.toml"),
                path: vec![],
                control_kind: ControlKind::Excitation,
                control: Waveform::Hold { value: 0.0 },
            },
        ],
        drivers: vec![
            DriverSpec {
                target: DriverTarget::Joint("slide".to_string()),
                waveform: Waveform::Ramp {
                    from: -0.001,
                    to: 0.009,
                    start_s: 0.1,
                    end_s: 0.2,
                },
            },
            DriverSpec {
                target: DriverTarget::Body {
                    link: "ground".to_string(),
                    rotation: true,
                    axis: [0.0, 0.0, 1.0],
                },
                waveform: Waveform::Hold { value: 0.25 },
            },
        ],
        initial_joints: vec![InitialJoint {
            joint: "slide".to_string(),
            position: 0.002,
            velocity: -0.5,
        }],
        probes: ProbeSpec {
            bodies: vec!["carriage".to_string()],
            joints: vec![],
            muscles: vec!["a".to_string(), "c".to_string()],
            every: 3,
        },
    }
}

#[test]
fn a_scene_written_as_toml_reads_back_equal() {
    let path = scratch_dir("round_trip").join("scene.toml");
    let file = scene_in_code(path.clone());
    let text = file.to_toml().unwrap();
    std::fs::write(&path, &text).unwrap();
    assert_eq!(SceneFile::load(&path).unwrap(), file, "{text}");
    // A file read from disk, written and read again.
    let rig = SceneFile::load(SCENE).unwrap();
    let again = SceneFile::parse_in(&rig.to_toml().unwrap(), SCENE, &Registry::builtin());
    assert_eq!(again.unwrap(), rig);
}

#[test]
fn csv_waveforms_keep_their_errors() {
    let dir = scratch_dir("csv");
    let scene_with = |csv: &str| {
        std::fs::write(dir.join("control.csv"), csv).unwrap();
        let text = std::fs::read_to_string(SCENE)
            .unwrap()
            .replace(
                "waveform = \"piecewise_linear\"\ntime_s = [0.0, 0.949, 0.95, 8.38, 8.381, 13.38]\n\
                 value = [0.0, 0.0, 1.0, 1.0, 0.0, 0.0]",
                "waveform = \"csv\"\nfile = \"control.csv\"\ncolumn = \"excitation\"",
            )
            .replace("\"rig.urdf\"", "\"../rig.urdf\"");
        assert!(text.contains("waveform = \"csv\""));
        SceneFile::parse_in(&text, dir.join("scene.toml"), &Registry::builtin())
    };
    // A good file: the samples, piecewise linear (fields trimmed).
    let file = scene_with("time_s, excitation\n0.0, 0.0\n1.0, 0.5\n\n2.0, 1\n").unwrap();
    assert_eq!(
        file.muscles[0].control,
        Waveform::PiecewiseLinear(
            LinearCurve::new(vec![0.0, 1.0, 2.0], vec![0.0, 0.5, 1.0]).unwrap()
        )
    );
    let csv_error = |result: Result<SceneFile, SceneError>| match result {
        Err(SceneError::Csv { file, source }) => {
            assert_eq!(file, dir.join("control.csv"));
            source
        }
        other => panic!("not a CSV error: {other:?}"),
    };
    let e = csv_error(scene_with("time_s,excitation,time_s\n0,0,0\n1,1,1\n"));
    assert!(
        matches!(&e, CsvWaveformError::DuplicateColumn { column, index: 2 } if column == "time_s"),
        "{e}"
    );
    let e = csv_error(scene_with("time_s,excitation\n0,0\n1,half\n"));
    assert!(
        matches!(&e, CsvWaveformError::NotANumber { line: 3, column, text, .. } if column == "excitation" && text == "half"),
        "{e}"
    );
    assert!(e.source().unwrap().is::<std::num::ParseFloatError>());
    let e = csv_error(scene_with("time_s,excitation\n0,0\n1,inf\n"));
    assert!(
        matches!(e, CsvWaveformError::NotFinite { line: 3, .. }),
        "{e}"
    );
    let e = csv_error(scene_with("time_s,force\n0,0\n1,1\n"));
    assert!(
        matches!(&e, CsvWaveformError::MissingColumn(c) if c == "excitation"),
        "{e}"
    );
    let e = csv_error(scene_with("time_s,excitation\n0,0\n1\n"));
    assert!(e.source().unwrap().is::<csv::Error>(), "{e}");
    let e = csv_error(scene_with("time_s,excitation\n1,0\n0,1\n"));
    assert!(matches!(e, CsvWaveformError::Curve(_)), "{e}");
    std::fs::remove_file(dir.join("control.csv")).unwrap();
    let e = csv_error(scene_with_missing(&dir));
    let io = e
        .source()
        .unwrap()
        .downcast_ref::<std::io::Error>()
        .unwrap();
    assert_eq!(io.kind(), std::io::ErrorKind::NotFound);
}

/// The CSV scene of [`csv_waveforms_keep_their_errors`] without writing its CSV file.
fn scene_with_missing(dir: &Path) -> Result<SceneFile, SceneError> {
    let text = std::fs::read_to_string(SCENE).unwrap().replace(
        "waveform = \"piecewise_linear\"\ntime_s = [0.0, 0.949, 0.95, 8.38, 8.381, 13.38]\n\
         value = [0.0, 0.0, 1.0, 1.0, 0.0, 0.0]",
        "waveform = \"csv\"\nfile = \"control.csv\"\ncolumn = \"excitation\"",
    );
    SceneFile::parse_in(&text, dir.join("scene.toml"), &Registry::builtin())
}

/// The rig scene with multibody joints.
fn multibody_rig() -> SceneFile {
    let mut file = SceneFile::load(SCENE).unwrap();
    file.joint_model = JointModel::Multibody;
    file
}

#[test]
fn drivers_of_multibody_links_are_rejected_at_build() {
    // Rapier needs every multibody link but the root dynamic; a driver would make the carriage
    // kinematic (and Rapier panicked in its first step).
    let file = multibody_rig();
    let message = Scene::build(file, &ModelOptions::default())
        .err()
        .expect("a joint driver of a multibody link is rejected")
        .to_string();
    assert!(
        message.starts_with(SCENE)
            && message.contains(
                "driver of joint `slide`: link `carriage` is a link of a multibody, not its root"
            )
            && message.contains("joint_model = \"impulse\""),
        "{message}"
    );
    let mut file = multibody_rig();
    file.drivers[0].target = DriverTarget::Body {
        link: "carriage".to_string(),
        rotation: false,
        axis: [1.0, 0.0, 0.0],
    };
    let error = Scene::build(file, &ModelOptions::default())
        .err()
        .expect("a body driver of a multibody link is rejected");
    assert!(
        matches!(&error, SceneError::NotDrivable { context, link, .. } if context == "driver of body `carriage`" && link == "carriage"),
        "{error}"
    );
    // With impulse joints the same scene builds and steps.
    let mut scene =
        Scene::build(SceneFile::load(SCENE).unwrap(), &ModelOptions::default()).unwrap();
    scene.step().unwrap();
}

#[test]
fn a_built_scene_names_its_handles() {
    for model in [JointModel::Impulse, JointModel::Multibody] {
        let mut file = SceneFile::load(SCENE).unwrap();
        file.joint_model = model;
        file.drivers.clear();
        let scene = Scene::build(file, &ModelOptions::default()).unwrap();
        let handles = scene.handles();
        // The links, as the skeleton has them, and each a body of the world.
        assert_eq!(handles.links(), scene.skeleton().links());
        let names: Vec<&str> = handles.links().iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(names, ["ground", "carriage"]);
        let ground = handles.link("ground").unwrap();
        let carriage = handles.link("carriage").unwrap();
        assert!(scene.world.bodies[ground].is_fixed());
        assert!(scene.world.bodies[carriage].is_dynamic());
        // The slide joint connects them, in the set of the joint model.
        assert_eq!(handles.joints().len(), 1);
        let bodies = match (model, handles.joint("slide").unwrap()) {
            (JointModel::Impulse, JointHandle::Impulse(h)) => {
                let joint = scene.world.impulse_joints.get(h).unwrap();
                (joint.body1(), joint.body2())
            }
            (JointModel::Multibody, JointHandle::Multibody(h)) => {
                let (multibody, link) = scene.world.multibody_joints.get(h).unwrap();
                let link = multibody.link(link).unwrap();
                let parent = multibody.link(link.parent_id().unwrap()).unwrap();
                (parent.rigid_body_handle(), link.rigid_body_handle())
            }
            (model, handle) => panic!("{model:?} joints gave {handle:?}"),
        };
        assert_eq!(bodies, (ground, carriage));
        // The muscle, in the muscle set.
        let soleus = handles.muscle("soleus").unwrap();
        assert_eq!(scene.muscles()[soleus].name(), "soleus");
        assert_eq!(handles.muscles().len(), 1);
        assert_eq!(handles.muscle("gastrocnemius"), None);
        assert_eq!(handles.link("wheel"), None);
        assert_eq!(handles.joint("hinge"), None);
    }
}
