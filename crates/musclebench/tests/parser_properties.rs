//! Property tests of every input parser on generated and mutated inputs: whatever the text, a
//! parser either returns a result or an error whose message names the file; it never panics
//! (proptest reports a panic of the body as a failure).
//!
//! The mutated inputs start from the committed files (the HL2002 parameter file, the benchmark
//! scenes and their rig, the human scenes, an example input CSV) and apply one to three random
//! edits: delete, duplicate or swap lines, replace a number (by 0, a negative number, NaN, an
//! infinity, 1e300, -1e-300 or any float) or a quoted string, truncate the text, insert random
//! bytes.

use std::path::{Path, PathBuf};

use muscle::ModelId;
use muscle::params::ParameterFile;
use muscle::registry::{ModelOptions, Registry};
use proptest::prelude::*;
use rapier_actuator::rapier3d::prelude::{
    ColliderSet, ImpulseJointSet, MultibodyJointSet, RigidBodySet,
};
use rapier_actuator::skeleton::{JointModel, Skeleton};
use rapier_actuator::{Scene, SceneFile};

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn committed(relative: &str) -> String {
    std::fs::read_to_string(workspace().join(relative)).expect("the committed file reads")
}

/// One random edit of a text; indices are reduced modulo what the text has.
#[derive(Debug, Clone)]
enum Edit {
    DeleteLine(usize),
    DuplicateLine(usize),
    SwapLines(usize, usize),
    ReplaceNumber(usize, String),
    ReplaceString(usize, String),
    Truncate(usize),
    InsertBytes(usize, Vec<u8>),
}

/// Numbers a mutation puts in place of a number: the edge cases, then any float.
fn number() -> impl Strategy<Value = String> {
    prop_oneof![
        prop::sample::select(vec![
            "0", "0.0", "-1", "-0.5", "nan", "NaN", "inf", "-inf", "1e300", "-1e-300", "1e-300",
            "-1e300", "1", "2", "100",
        ])
        .prop_map(str::to_string),
        any::<f64>().prop_map(|x| format!("{x:?}")),
        any::<i64>().prop_map(|x| x.to_string()),
    ]
}

/// Strings a mutation puts in place of a quoted string.
fn string() -> impl Strategy<Value = String> {
    prop_oneof![
        prop::sample::select(vec![
            "",
            "mat156",
            "ehtm",
            "vexat",
            "multibody",
            "impulse",
            "activation",
            "excitation",
            "ramp",
            "csv",
            "piecewise_linear",
            "ground",
            "carriage",
            "slide",
            "pelvis",
            "sled",
            "torso",
            "sideways",
            "backward",
            "body.urdf",
            "rig.urdf",
            "../",
            "/",
            "nonexistent.toml",
        ])
        .prop_map(str::to_string),
        "[a-z_./]{0,12}",
    ]
}

fn edit() -> impl Strategy<Value = Edit> {
    let index = 0..10_000usize;
    prop_oneof![
        1 => index.clone().prop_map(Edit::DeleteLine),
        1 => index.clone().prop_map(Edit::DuplicateLine),
        1 => (index.clone(), index.clone()).prop_map(|(a, b)| Edit::SwapLines(a, b)),
        3 => (index.clone(), number()).prop_map(|(i, n)| Edit::ReplaceNumber(i, n)),
        2 => (index.clone(), string()).prop_map(|(i, s)| Edit::ReplaceString(i, s)),
        1 => index.clone().prop_map(Edit::Truncate),
        1 => (index, prop::collection::vec(any::<u8>(), 1..8))
            .prop_map(|(i, b)| Edit::InsertBytes(i, b)),
    ]
}

fn edits() -> impl Strategy<Value = Vec<Edit>> {
    prop::collection::vec(edit(), 1..=3)
}

/// The byte ranges of the numbers of `text` (an optional sign, digits, an optional fraction
/// and exponent), outside no context: in keys and comments too.
fn number_spans(text: &[u8]) -> Vec<(usize, usize)> {
    let mut spans = Vec::new();
    let mut i = 0;
    while i < text.len() {
        let starts_number = text[i].is_ascii_digit()
            && (i == 0 || !(text[i - 1].is_ascii_alphanumeric() || text[i - 1] == b'_'));
        if !starts_number {
            i += 1;
            continue;
        }
        let start = if i > 0 && text[i - 1] == b'-' {
            i - 1
        } else {
            i
        };
        let mut end = i;
        while end < text.len() && (text[end].is_ascii_digit() || text[end] == b'.') {
            end += 1;
        }
        if end < text.len() && (text[end] == b'e' || text[end] == b'E') {
            let mut e = end + 1;
            if e < text.len() && (text[e] == b'-' || text[e] == b'+') {
                e += 1;
            }
            if e < text.len() && text[e].is_ascii_digit() {
                end = e;
                while end < text.len() && text[end].is_ascii_digit() {
                    end += 1;
                }
            }
        }
        spans.push((start, end));
        i = end;
    }
    spans
}

/// The byte ranges of the contents of the double-quoted strings of `text`.
fn string_spans(text: &[u8]) -> Vec<(usize, usize)> {
    let quotes: Vec<usize> = (0..text.len()).filter(|&i| text[i] == b'"').collect();
    quotes.chunks_exact(2).map(|q| (q[0] + 1, q[1])).collect()
}

fn apply(text: &[u8], edit: &Edit) -> Vec<u8> {
    let mut lines: Vec<&[u8]> = text.split(|&b| b == b'\n').collect();
    let n = lines.len();
    let join = |lines: Vec<&[u8]>| lines.join(&b'\n');
    let splice =
        |(start, end): (usize, usize), by: &[u8]| [&text[..start], by, &text[end..]].concat();
    match edit {
        Edit::DeleteLine(i) => {
            lines.remove(i % n);
            join(lines)
        }
        Edit::DuplicateLine(i) => {
            lines.insert(i % n, lines[i % n]);
            join(lines)
        }
        Edit::SwapLines(a, b) => {
            lines.swap(a % n, b % n);
            join(lines)
        }
        Edit::ReplaceNumber(i, by) => {
            let spans = number_spans(text);
            if spans.is_empty() {
                text.to_vec()
            } else {
                splice(spans[i % spans.len()], by.as_bytes())
            }
        }
        Edit::ReplaceString(i, by) => {
            let spans = string_spans(text);
            if spans.is_empty() {
                text.to_vec()
            } else {
                splice(spans[i % spans.len()], by.as_bytes())
            }
        }
        Edit::Truncate(i) => {
            let mut at = i % (text.len() + 1);
            // On a character boundary of a UTF-8 text: back off over continuation bytes.
            while at > 0 && at < text.len() && (text[at] & 0xC0) == 0x80 {
                at -= 1;
            }
            text[..at].to_vec()
        }
        Edit::InsertBytes(i, bytes) => {
            let at = i % (text.len() + 1);
            splice((at, at), bytes)
        }
    }
}

fn mutate(text: &str, edits: &[Edit]) -> Vec<u8> {
    edits
        .iter()
        .fold(text.as_bytes().to_vec(), |t, e| apply(&t, e))
}

/// Fails the property unless `message` names `file`.
fn names_file(message: &str, file: &Path) -> Result<(), TestCaseError> {
    prop_assert!(
        message.contains(&file.display().to_string()),
        "the message does not name {}: {message}",
        file.display()
    );
    Ok(())
}

/// Parses `text` as the parameter file `models/catsoleus/hl2002.toml` (so that the VEXAT curve
/// file it names is found) and builds each built-in model from it; an error names the
/// parameter file.
fn check_parameter_file(text: &str) -> Result<(), TestCaseError> {
    let path = workspace().join("models/catsoleus/hl2002.toml");
    let result = ParameterFile::parse(text, &path).and_then(|file| {
        ModelId::BUILTIN
            .iter()
            .try_for_each(|model| model.build(&file, &ModelOptions::default()).map(drop))
    });
    if let Err(e) = result {
        names_file(&e.to_string(), &path)?;
    }
    Ok(())
}

/// A `curve_file` that cannot be read is an error naming the parameter file and the field
/// (found by `parameter_file_mutated`: `curve_file = "/"` gave `/: cannot read: Is a
/// directory`, which says neither).
#[test]
fn an_unreadable_curve_file_names_the_parameter_file_and_field() {
    let path = workspace().join("models/catsoleus/hl2002.toml");
    let text = committed("models/catsoleus/hl2002.toml");
    let old = "curve_file = \"../vexat/curves_feline.toml\"";
    assert!(text.contains(old));
    let file = ParameterFile::parse(&text.replace(old, "curve_file = \"/\""), &path).unwrap();
    let message = muscle::vexat::VexatParams::from_file(&file)
        .unwrap_err()
        .to_string();
    assert!(
        message.starts_with(&format!(
            "{}: [vexat] `curve_file` names /, which cannot be read: ",
            path.display()
        )),
        "{message}"
    );
}

/// The configuration of the properties: `cases` cases, failures reported, not saved.
fn config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

proptest! {
    #![proptest_config(config(1000))]

    /// Mutated HL2002 parameter files.
    #[test]
    fn parameter_file_mutated(edits in edits()) {
        let text = mutate(&committed("models/catsoleus/hl2002.toml"), &edits);
        check_parameter_file(&String::from_utf8_lossy(&text))?;
    }

    /// Generated parameter texts: arbitrary text, and TOML made of the model tables with
    /// arbitrary keys and values.
    #[test]
    fn parameter_file_generated(
        text in prop_oneof![
            "\\PC{0,200}",
            (prop::sample::select(vec!["mat156", "ehtm", "vexat", "other"]),
             prop::collection::vec(("[a-z_]{1,12}", number()), 0..6))
                .prop_map(|(table, fields)| {
                    let mut text = "description = \"d\"\nvariant = \"v\"\n".to_string();
                    text.push_str(&format!("[{table}]\n"));
                    for (key, value) in fields {
                        text.push_str(&format!("{key} = {value}\n"));
                    }
                    text
                }),
        ]
    ) {
        check_parameter_file(&text)?;
    }
}

/// Writes `bytes` to `name` in a fresh directory; the directory and the file's path.
fn written(name: &str, bytes: &[u8]) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let path = dir.path().join(name);
    std::fs::write(&path, bytes).expect("the file writes");
    (dir, path)
}

fn check_input(bytes: &[u8]) -> Result<(), TestCaseError> {
    let (_dir, path) = written("in.csv", bytes);
    if let Err(e) = musclebench::input::read_input(&path) {
        names_file(&e.to_string(), &path)?;
    }
    Ok(())
}

proptest! {
    #![proptest_config(config(1000))]

    /// Mutated example input CSVs.
    #[test]
    fn input_csv_mutated(
        base in prop::sample::select(vec!["ehtm", "mat156", "vexat"]),
        edits in edits(),
    ) {
        let text = committed(&format!("examples/inputs/hl2002_stretch_9mm_9mmps_{base}.csv"));
        check_input(&mutate(&text, &edits))?;
    }

    /// Generated input CSVs: a header of known and unknown columns and rows of numbers.
    #[test]
    fn input_csv_generated(
        header in prop::collection::vec(
            prop::sample::select(vec![
                "time_s", "path_length_m", "activation", "excitation", "other", "",
            ]),
            0..5,
        ),
        rows in prop::collection::vec(prop::collection::vec(number(), 0..5), 0..6),
    ) {
        let mut text = header.join(",");
        for row in rows {
            text.push('\n');
            text.push_str(&row.join(","));
        }
        check_input(text.as_bytes())?;
    }
}

const BENCHMARK_SCENES: [&str; 3] = [
    "hl2002_stretch_9mm_9mmps_ehtm",
    "hl2002_stretch_9mm_9mmps_mat156",
    "hl2002_stretch_9mm_9mmps_vexat",
];

proptest! {
    #![proptest_config(config(600))]

    /// Mutated benchmark scenes, parsed as files of `scenes/benchmark` (so that their URDF and
    /// parameter files are found) and built when they parse. A build error names the scene
    /// or the file it refers to that is wrong.
    #[test]
    fn scene_file_mutated(
        base in prop::sample::select(BENCHMARK_SCENES.to_vec()),
        edits in edits(),
    ) {
        let relative = format!("scenes/benchmark/{base}.toml");
        let path = workspace().join(&relative);
        let text = mutate(&committed(&relative), &edits);
        match SceneFile::parse_in(&String::from_utf8_lossy(&text), &path, &Registry::builtin()) {
            Err(e) => names_file(&e.to_string(), &path)?,
            Ok(file) => {
                let referred: Vec<PathBuf> = std::iter::once(file.urdf.clone())
                    .chain(file.muscles.iter().map(|m| m.parameters.clone()))
                    .collect();
                if let Err(e) = Scene::build(file, &ModelOptions::default()) {
                    let message = e.to_string();
                    prop_assert!(
                        std::iter::once(&path)
                            .chain(&referred)
                            .any(|f| message.contains(&f.display().to_string())),
                        "the message names neither the scene nor a file it refers to: {message}"
                    );
                }
            }
        }
    }

    /// Mutated URDFs (the benchmark rig, the human body, the example arm), loaded into fresh
    /// Rapier sets with either joint model.
    #[test]
    fn urdf_mutated(
        base in prop::sample::select(URDFS.to_vec()),
        edits in edits(),
        multibody in any::<bool>(),
        fixed_root in any::<bool>(),
    ) {
        let (_dir, path) = written("mutated.urdf", &mutate(&committed(base), &edits));
        let joint_model = if multibody { JointModel::Multibody } else { JointModel::Impulse };
        if let Err(e) = load_urdf(&path, joint_model, fixed_root) {
            names_file(&e.to_string(), &path)?;
        }
    }
}

const URDFS: [&str; 3] = [
    "scenes/benchmark/rig.urdf",
    "scenes/human/body.urdf",
    "examples/arm/arm.urdf",
];

fn load_urdf(
    path: &Path,
    joint_model: JointModel,
    fixed_root: bool,
) -> Result<Skeleton, rapier_actuator::skeleton::SkeletonError> {
    Skeleton::load(
        path,
        joint_model,
        fixed_root,
        &mut RigidBodySet::new(),
        &mut ColliderSet::new(),
        &mut ImpulseJointSet::new(),
        &mut MultibodyJointSet::new(),
    )
}

/// The committed URDFs, the starting points of the mutations, load (so the rules of
/// `Skeleton::load` that the mutations meet accept every committed file).
#[test]
fn committed_urdfs_load() {
    for urdf in URDFS {
        for joint_model in [JointModel::Impulse, JointModel::Multibody] {
            load_urdf(&workspace().join(urdf), joint_model, true)
                .unwrap_or_else(|e| panic!("{urdf}: {e}"));
        }
    }
}

const HUMAN_SCENES: [&str; 4] = ["fall_backward", "fall_sideways", "sled_2g5", "sled_5g"];

proptest! {
    #![proptest_config(config(1000))]

    /// Mutated human scene files.
    #[test]
    fn human_scene_file_mutated(
        base in prop::sample::select(HUMAN_SCENES.to_vec()),
        edits in edits(),
    ) {
        let relative = format!("scenes/human/{base}.toml");
        let path = workspace().join(&relative);
        let text = mutate(&committed(&relative), &edits);
        if let Err(e) =
            human_scene::HumanSceneFile::parse(&String::from_utf8_lossy(&text), path.clone())
        {
            names_file(&e.to_string(), &path)?;
        }
    }
}

/// The mutations do what they say, on a small text.
#[test]
fn edits_apply() {
    let text = "a = 1.5e-3\nb = \"x\"\nc = -2";
    let edited = |e: Edit| String::from_utf8(apply(text.as_bytes(), &e)).unwrap();
    assert_eq!(edited(Edit::DeleteLine(4)), "a = 1.5e-3\nc = -2");
    assert_eq!(
        edited(Edit::DuplicateLine(0)),
        "a = 1.5e-3\na = 1.5e-3\nb = \"x\"\nc = -2"
    );
    assert_eq!(
        edited(Edit::SwapLines(0, 2)),
        "c = -2\nb = \"x\"\na = 1.5e-3"
    );
    assert_eq!(
        edited(Edit::ReplaceNumber(0, "nan".into())),
        "a = nan\nb = \"x\"\nc = -2"
    );
    assert_eq!(
        edited(Edit::ReplaceNumber(1, "1e300".into())),
        "a = 1.5e-3\nb = \"x\"\nc = 1e300"
    );
    assert_eq!(
        edited(Edit::ReplaceString(0, "yz".into())),
        "a = 1.5e-3\nb = \"yz\"\nc = -2"
    );
    assert_eq!(edited(Edit::Truncate(3)), "a =");
    assert_eq!(
        edited(Edit::InsertBytes(1, b"!!".to_vec())),
        "a!! = 1.5e-3\nb = \"x\"\nc = -2"
    );
    // Truncation backs off to a character boundary.
    assert_eq!(apply("é".as_bytes(), &Edit::Truncate(1)), b"");
}

const HUMAN_BODY_FILES: [&str; 2] = ["scenes/human/joints.toml", "scenes/human/muscles.toml"];

/// Loads `path` as the human body's joint-range or muscle-set file (as `name` says); the
/// message of the error if it is refused, and the set as TOML if it is accepted.
fn load_human_body_file(name: &str, path: &Path) -> Result<String, String> {
    if name.ends_with("joints.toml") {
        let set = human_body::JointSet::load(path).map_err(|e| e.to_string())?;
        Ok(set.to_toml_string().expect("a joint set writes"))
    } else {
        let set = human_body::MuscleSet::load(path).map_err(|e| e.to_string())?;
        // What the scenes evaluate of a loaded set: every point at a few coordinates.
        for point in set.muscles.iter().flat_map(|m| &m.points) {
            for q in [-3.0, -1.0, 0.0, 0.5, 2.0] {
                point.is_active(q);
                assert!(point.position_at(q).iter().all(|x| x.is_finite()));
            }
        }
        Ok(set.to_toml_string().expect("a muscle set writes"))
    }
}

/// `toml` without its quoted strings (TOML writes NaN and infinities as bare `nan`, `inf`).
fn outside_strings(toml: &str) -> String {
    let (mut outside, mut in_string, mut escaped) = (String::new(), false, false);
    for c in toml.chars() {
        match (in_string, escaped, c) {
            (true, true, _) => escaped = false,
            (true, false, '\\') => escaped = true,
            (_, _, '"') => in_string = !in_string,
            (false, _, c) => outside.push(c),
            (true, false, _) => {}
        }
    }
    outside
}

/// The VEXAT curve files, the starting points of the curve-file mutations.
const VEXAT_CURVE_FILES: [&str; 2] = [
    "models/vexat/curves_feline.toml",
    "models/vexat/curves_human.toml",
];

/// The committed parameter file with a VEXAT table of `animal` whose `curve_file` names
/// `curves` (an absolute path): the HL2002 cat soleus or the human soleus.
fn parameter_file_naming(animal: &str, curves: &Path) -> ParameterFile {
    let (relative, old) = match animal {
        "feline" => (
            "models/catsoleus/hl2002.toml",
            "curve_file = \"../vexat/curves_feline.toml\"",
        ),
        _ => (
            "models/human/soleus.toml",
            "curve_file = \"../vexat/curves_human.toml\"",
        ),
    };
    let text = committed(relative);
    assert!(text.contains(old), "{relative} names its curve file");
    let text = text.replace(
        old,
        &format!("curve_file = {:?}", curves.display().to_string()),
    );
    ParameterFile::parse(&text, workspace().join(relative)).expect("the edited file parses")
}

/// Builds the VEXAT model from `file` and, if it builds, starts it and steps it for 10 ms at
/// full activation while the path lengthens: a model error is fine, a panic is not. The
/// number of steps taken without a model error, or the message of the build error.
fn build_and_run_vexat(file: &ParameterFile) -> Result<u32, String> {
    let mut model = ModelId::VEXAT
        .build(file, &ModelOptions::default())
        .map_err(|e| e.to_string())?;
    let length = muscle::vexat::VexatParams::from_file(file)
        .map_err(|e| e.to_string())?
        .initial_path_length_m;
    let dt = model.reference_time_step_s();
    let input = |step: u32| muscle::model::MuscleInput {
        time_s: f64::from(step) * dt,
        path_length_m: length * (1.0 + 0.01 * f64::from(step) * dt),
        path_velocity_m_per_s: if step == 0 { 0.0 } else { 0.01 * length },
        control: muscle::model::Control::Activation(1.0),
    };
    if model.initialize(&input(0)).is_err() {
        return Ok(0);
    }
    let steps = (1..=200)
        .take_while(|&step| model.step(&input(step), dt).is_ok())
        .count();
    Ok(u32::try_from(steps).unwrap_or(u32::MAX))
}

/// The committed curve files, the starting points of the mutations, load and run all 200
/// steps.
#[test]
fn committed_curve_files_build_and_run() {
    for (relative, animal) in VEXAT_CURVE_FILES.iter().zip(["feline", "human"]) {
        let file = parameter_file_naming(animal, &workspace().join(relative));
        let steps = build_and_run_vexat(&file).unwrap_or_else(|e| panic!("{relative}: {e}"));
        assert_eq!(steps, 200, "{relative}");
    }
}

/// The committed body files, the starting points of the mutations, load.
#[test]
fn committed_human_body_files_load() {
    for relative in HUMAN_BODY_FILES {
        load_human_body_file(relative, &workspace().join(relative))
            .unwrap_or_else(|e| panic!("{relative}: {e}"));
    }
}

proptest! {
    #![proptest_config(config(300))]

    /// Mutated joint-range and muscle-set files of the human body, written to a temporary
    /// file and loaded (and, for the muscle set, every point evaluated).
    #[test]
    fn human_body_file_mutated(
        base in prop::sample::select(HUMAN_BODY_FILES.to_vec()),
        edits in edits(),
    ) {
        let name = Path::new(base).file_name().unwrap().to_str().unwrap();
        let (_dir, path) = written(name, &mutate(&committed(base), &edits));
        match load_human_body_file(name, &path) {
            Err(message) => names_file(&message, &path)?,
            // An accepted file holds no NaN or infinity.
            Ok(toml) => prop_assert!(
                !(outside_strings(&toml).contains("nan") || outside_strings(&toml).contains("inf")),
                "{} accepted a non-finite number:\n{toml}",
                path.display()
            ),
        }
    }

    /// Mutated VEXAT curve files, written to a temporary folder and named by the `curve_file`
    /// of a committed parameter file of their animal; the model is built and run. An error
    /// names the curve file, or the parameter file and its `curve_file` field.
    #[test]
    fn vexat_curve_file_mutated(
        base in prop::sample::select(VEXAT_CURVE_FILES.to_vec()),
        edits in edits(),
    ) {
        let animal = if base.ends_with("feline.toml") { "feline" } else { "human" };
        let (_dir, curves) = written("curves.toml", &mutate(&committed(base), &edits));
        let file = parameter_file_naming(animal, &curves);
        if let Err(message) = build_and_run_vexat(&file) {
            let names_curve_file = message.contains(&curves.display().to_string());
            let names_field = message.contains(&file.path().display().to_string())
                && message.contains("`curve_file`");
            prop_assert!(
                names_curve_file || names_field,
                "the message names neither the curve file nor the parameter file's \
                 `curve_file`: {message}"
            );
        }
    }
}
