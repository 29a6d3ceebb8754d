//! The scene file's schema as serde types: what the TOML holds, field by field, before any
//! check of ranges, names or files. [`SceneFile`](super::SceneFile) is read through
//! [`RawScene`] and written through it.
//!
//! Every table rejects unknown fields. The tables that hold a waveform beside fields of their
//! own (`[muscles.control]` and `[[drivers]]`) cannot use serde's `flatten` with
//! `deny_unknown_fields`, so they read their keys themselves ([`RawControl`], [`RawDriver`]): a
//! key that no waveform and not the table itself has is an unknown field (with the key's
//! position), and a waveform's field beside another waveform (`amplitude` in a `ramp`) is an
//! error naming it.

use std::fmt;
use std::ops::Range;
use std::path::PathBuf;

use serde::de::{self, DeserializeSeed, MapAccess, SeqAccess, Visitor};
use serde::ser::SerializeMap;
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use toml::Spanned;
use toml::de::DeValue;

/// The top level of a scene file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawScene {
    pub description: String,
    pub urdf: PathBuf,
    pub joint_model: RawJointModel,
    pub fixed_root: bool,
    pub gravity_m_per_s2: [f64; 3],
    pub time_step_s: f64,
    pub duration_s: f64,
    pub solver_iterations: usize,
    pub muscles: Vec<RawMuscle>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub drivers: Vec<RawDriver>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub initial_joints: Vec<RawInitialJoint>,
    pub probes: RawProbes,
}

/// `joint_model`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub(super) enum RawJointModel {
    Impulse,
    Multibody,
}

/// A `[[muscles]]` entry.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawMuscle {
    pub name: String,
    /// A model name of the registry (checked when the file is validated).
    pub model: String,
    pub parameters: PathBuf,
    pub path: Vec<RawPathPoint>,
    pub control: RawControl,
}

/// A point of a muscle's `path`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawPathPoint {
    pub link: String,
    pub point_m: [f64; 3],
}

/// `[muscles.control]`: `kind` and a waveform.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct RawControl {
    pub kind: RawControlKind,
    pub waveform: RawWaveform,
}

/// `kind` of a control.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub(super) enum RawControlKind {
    Activation,
    Excitation,
}

/// A `[[drivers]]` entry: a joint (`joint`) or a link (`body`, `motion`, `axis`), and a
/// waveform.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct RawDriver {
    pub target: RawTarget,
    pub waveform: RawWaveform,
}

/// What a driver moves.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum RawTarget {
    Joint(String),
    Body {
        body: String,
        motion: RawMotion,
        axis: [f64; 3],
    },
}

/// `motion` of a body driver.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub(super) enum RawMotion {
    Translation,
    Rotation,
}

/// An `[[initial_joints]]` entry.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawInitialJoint {
    pub joint: String,
    pub position: f64,
    pub velocity: f64,
}

/// `[probes]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawProbes {
    pub bodies: Vec<String>,
    pub joints: Vec<String>,
    pub muscles: Vec<String>,
    pub every: usize,
}

/// A waveform as a file writes it: `waveform = "<name>"` and the fields of that waveform.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum RawWaveform {
    Hold {
        value: f64,
    },
    Ramp {
        from: f64,
        to: f64,
        start_s: f64,
        end_s: f64,
    },
    Sine {
        offset: f64,
        amplitude: f64,
        frequency_hz: f64,
        start_s: f64,
    },
    PiecewiseLinear {
        time_s: Vec<f64>,
        value: Vec<f64>,
    },
    Csv {
        file: PathBuf,
        column: String,
    },
}

/// The `waveform` names.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
enum WaveformName {
    Hold,
    Ramp,
    Sine,
    PiecewiseLinear,
    Csv,
}

impl WaveformName {
    /// The name as the file writes it.
    fn as_str(self) -> &'static str {
        match self {
            Self::Hold => "hold",
            Self::Ramp => "ramp",
            Self::Sine => "sine",
            Self::PiecewiseLinear => "piecewise_linear",
            Self::Csv => "csv",
        }
    }

    /// The fields of the waveform besides `waveform`.
    fn fields(self) -> &'static [&'static str] {
        match self {
            Self::Hold => &["value"],
            Self::Ramp => &["from", "to", "start_s", "end_s"],
            Self::Sine => &["offset", "amplitude", "frequency_hz", "start_s"],
            Self::PiecewiseLinear => &["time_s", "value"],
            Self::Csv => &["file", "column"],
        }
    }
}

/// The keys of a waveform: `waveform` and the fields of every kind of waveform
/// ([`WaveformName::fields`]).
const WAVEFORM_KEYS: [&str; 12] = [
    "waveform",
    "value",
    "from",
    "to",
    "start_s",
    "end_s",
    "offset",
    "amplitude",
    "frequency_hz",
    "time_s",
    "file",
    "column",
];

/// The keys of `[muscles.control]`.
const CONTROL_KEYS: [&str; 13] = with_waveform_keys(["kind"]);

/// The keys of `[[drivers]]`.
const DRIVER_KEYS: [&str; 16] = with_waveform_keys(["joint", "body", "motion", "axis"]);

/// A table's own keys followed by [`WAVEFORM_KEYS`] (`M` must be their sum: checked when the
/// constant is evaluated, at compile time).
const fn with_waveform_keys<const N: usize, const M: usize>(
    own: [&'static str; N],
) -> [&'static str; M] {
    assert!(N + WAVEFORM_KEYS.len() == M, "M is the number of keys");
    let mut keys = [""; M];
    let mut i = 0;
    while i < N {
        keys[i] = own[i];
        i += 1;
    }
    while i < M {
        keys[i] = WAVEFORM_KEYS[i - N];
        i += 1;
    }
    keys
}

/// `value`: one number (`hold`) or an array of numbers (`piecewise_linear`).
#[derive(Debug, Clone, PartialEq)]
enum Samples {
    One(f64),
    Many(Vec<f64>),
}

impl<'de> Deserialize<'de> for Samples {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct SamplesVisitor;
        impl<'de> Visitor<'de> for SamplesVisitor {
            type Value = Samples;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a number or an array of numbers")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<Samples, E> {
                Ok(Samples::One(v))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<Samples, E> {
                Ok(Samples::One(v as f64))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<Samples, E> {
                Ok(Samples::One(v as f64))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Samples, A::Error> {
                let mut values = Vec::new();
                while let Some(v) = seq.next_element::<f64>()? {
                    values.push(v);
                }
                Ok(Samples::Many(values))
            }
        }
        deserializer.deserialize_any(SamplesVisitor)
    }
}

/// A key of a table that lists its keys: unknown keys are errors at the key.
struct Key(&'static [&'static str]);

impl<'de> DeserializeSeed<'de> for Key {
    type Value = &'static str;
    fn deserialize<D: Deserializer<'de>>(self, deserializer: D) -> Result<Self::Value, D::Error> {
        let key = String::deserialize(deserializer)?;
        self.0
            .iter()
            .find(|k| **k == key)
            .copied()
            .ok_or_else(|| de::Error::unknown_field(&key, self.0))
    }
}

/// The fields of `[muscles.control]` or `[[drivers]]`, as read, before they are sorted into the
/// table's own fields and its waveform.
#[derive(Default)]
struct WaveformTable {
    kind: Option<RawControlKind>,
    joint: Option<String>,
    body: Option<String>,
    motion: Option<RawMotion>,
    axis: Option<[f64; 3]>,
    waveform: Option<WaveformName>,
    value: Option<Samples>,
    from: Option<f64>,
    to: Option<f64>,
    start_s: Option<f64>,
    end_s: Option<f64>,
    offset: Option<f64>,
    amplitude: Option<f64>,
    frequency_hz: Option<f64>,
    time_s: Option<Vec<f64>>,
    file: Option<PathBuf>,
    column: Option<String>,
}

/// Reads the next value into `slot`.
fn fill<'de, T: Deserialize<'de>, A: MapAccess<'de>>(
    slot: &mut Option<T>,
    key: &'static str,
    map: &mut A,
) -> Result<(), A::Error> {
    if slot.is_some() {
        return Err(de::Error::duplicate_field(key));
    }
    *slot = Some(map.next_value()?);
    Ok(())
}

/// Takes a required field out of its slot.
fn required<T>(slot: &mut Option<T>, key: &str) -> Result<T, String> {
    slot.take().ok_or_else(|| format!("missing field `{key}`"))
}

impl WaveformTable {
    /// Reads the keys of a table whose keys are `keys`.
    fn read<'de, A: MapAccess<'de>>(
        mut map: A,
        keys: &'static [&'static str],
    ) -> Result<Self, A::Error> {
        let mut t = Self::default();
        while let Some(key) = map.next_key_seed(Key(keys))? {
            match key {
                "kind" => fill(&mut t.kind, key, &mut map)?,
                "joint" => fill(&mut t.joint, key, &mut map)?,
                "body" => fill(&mut t.body, key, &mut map)?,
                "motion" => fill(&mut t.motion, key, &mut map)?,
                "axis" => fill(&mut t.axis, key, &mut map)?,
                "waveform" => fill(&mut t.waveform, key, &mut map)?,
                "value" => fill(&mut t.value, key, &mut map)?,
                "from" => fill(&mut t.from, key, &mut map)?,
                "to" => fill(&mut t.to, key, &mut map)?,
                "start_s" => fill(&mut t.start_s, key, &mut map)?,
                "end_s" => fill(&mut t.end_s, key, &mut map)?,
                "offset" => fill(&mut t.offset, key, &mut map)?,
                "amplitude" => fill(&mut t.amplitude, key, &mut map)?,
                "frequency_hz" => fill(&mut t.frequency_hz, key, &mut map)?,
                "time_s" => fill(&mut t.time_s, key, &mut map)?,
                "file" => fill(&mut t.file, key, &mut map)?,
                "column" => fill(&mut t.column, key, &mut map)?,
                other => return Err(de::Error::unknown_field(other, keys)),
            }
        }
        Ok(t)
    }

    /// Whether the waveform field `key` was read and not yet taken.
    fn holds(&self, key: &str) -> bool {
        match key {
            "value" => self.value.is_some(),
            "from" => self.from.is_some(),
            "to" => self.to.is_some(),
            "start_s" => self.start_s.is_some(),
            "end_s" => self.end_s.is_some(),
            "offset" => self.offset.is_some(),
            "amplitude" => self.amplitude.is_some(),
            "frequency_hz" => self.frequency_hz.is_some(),
            "time_s" => self.time_s.is_some(),
            "file" => self.file.is_some(),
            "column" => self.column.is_some(),
            _ => false,
        }
    }

    /// The waveform, from `waveform` and its fields; a field of another waveform left over is
    /// an error naming it and the waveform's own fields.
    fn waveform(&mut self) -> Result<RawWaveform, String> {
        let name = required(&mut self.waveform, "waveform")?;
        let wrong_samples = |expected: &str| {
            format!(
                "`value` of a `{}` waveform must be {expected}",
                name.as_str()
            )
        };
        let waveform = match name {
            WaveformName::Hold => match required(&mut self.value, "value")? {
                Samples::One(value) => RawWaveform::Hold { value },
                Samples::Many(_) => return Err(wrong_samples("a number")),
            },
            WaveformName::Ramp => RawWaveform::Ramp {
                from: required(&mut self.from, "from")?,
                to: required(&mut self.to, "to")?,
                start_s: required(&mut self.start_s, "start_s")?,
                end_s: required(&mut self.end_s, "end_s")?,
            },
            WaveformName::Sine => RawWaveform::Sine {
                offset: required(&mut self.offset, "offset")?,
                amplitude: required(&mut self.amplitude, "amplitude")?,
                frequency_hz: required(&mut self.frequency_hz, "frequency_hz")?,
                start_s: required(&mut self.start_s, "start_s")?,
            },
            WaveformName::PiecewiseLinear => RawWaveform::PiecewiseLinear {
                time_s: required(&mut self.time_s, "time_s")?,
                value: match required(&mut self.value, "value")? {
                    Samples::Many(value) => value,
                    Samples::One(_) => return Err(wrong_samples("an array of numbers")),
                },
            },
            WaveformName::Csv => RawWaveform::Csv {
                file: required(&mut self.file, "file")?,
                column: required(&mut self.column, "column")?,
            },
        };
        match WAVEFORM_KEYS.iter().find(|key| self.holds(key)) {
            Some(stray) => Err(format!(
                "field `{stray}` does not belong to a `{}` waveform (whose fields are {})",
                name.as_str(),
                name.fields().join(", ")
            )),
            None => Ok(waveform),
        }
    }
}

/// A visitor of the tables that read their keys themselves: `keys` are the table's keys,
/// `build` makes the table from what was read (or says what is wrong).
struct TableVisitor<F> {
    expecting: &'static str,
    keys: &'static [&'static str],
    build: F,
}

impl<'de, T, F> Visitor<'de> for TableVisitor<F>
where
    F: FnOnce(WaveformTable) -> Result<T, String>,
{
    type Value = T;
    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.expecting)
    }
    fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<T, A::Error> {
        (self.build)(WaveformTable::read(map, self.keys)?).map_err(de::Error::custom)
    }
}

impl<'de> Deserialize<'de> for RawControl {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        deserializer.deserialize_map(TableVisitor {
            expecting: "a control table",
            keys: &CONTROL_KEYS,
            build: |mut t: WaveformTable| {
                Ok(Self {
                    kind: required(&mut t.kind, "kind")?,
                    waveform: t.waveform()?,
                })
            },
        })
    }
}

impl<'de> Deserialize<'de> for RawDriver {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        deserializer.deserialize_map(TableVisitor {
            expecting: "a driver table",
            keys: &DRIVER_KEYS,
            build: |mut t: WaveformTable| {
                let target = match t.joint.take() {
                    Some(joint) => {
                        let body_fields = [
                            ("body", t.body.is_some()),
                            ("motion", t.motion.is_some()),
                            ("axis", t.axis.is_some()),
                        ];
                        if let Some((field, _)) = body_fields.iter().find(|(_, p)| *p) {
                            return Err(format!(
                                "field `{field}` belongs to a driver of a body, not to one of a \
                                 joint (`joint = \"{joint}\"`)"
                            ));
                        }
                        RawTarget::Joint(joint)
                    }
                    None => RawTarget::Body {
                        body: required(&mut t.body, "body")
                            .map_err(|e| format!("{e} (or `joint`)"))?,
                        motion: required(&mut t.motion, "motion")?,
                        axis: required(&mut t.axis, "axis")?,
                    },
                };
                Ok(Self {
                    target,
                    waveform: t.waveform()?,
                })
            },
        })
    }
}

impl RawWaveform {
    /// Writes `waveform` and the waveform's fields into `map`.
    fn serialize_into<M: SerializeMap>(&self, map: &mut M) -> Result<(), M::Error> {
        match self {
            Self::Hold { value } => {
                map.serialize_entry("waveform", &WaveformName::Hold)?;
                map.serialize_entry("value", value)
            }
            Self::Ramp {
                from,
                to,
                start_s,
                end_s,
            } => {
                map.serialize_entry("waveform", &WaveformName::Ramp)?;
                map.serialize_entry("from", from)?;
                map.serialize_entry("to", to)?;
                map.serialize_entry("start_s", start_s)?;
                map.serialize_entry("end_s", end_s)
            }
            Self::Sine {
                offset,
                amplitude,
                frequency_hz,
                start_s,
            } => {
                map.serialize_entry("waveform", &WaveformName::Sine)?;
                map.serialize_entry("offset", offset)?;
                map.serialize_entry("amplitude", amplitude)?;
                map.serialize_entry("frequency_hz", frequency_hz)?;
                map.serialize_entry("start_s", start_s)
            }
            Self::PiecewiseLinear { time_s, value } => {
                map.serialize_entry("waveform", &WaveformName::PiecewiseLinear)?;
                map.serialize_entry("time_s", time_s)?;
                map.serialize_entry("value", value)
            }
            Self::Csv { file, column } => {
                map.serialize_entry("waveform", &WaveformName::Csv)?;
                map.serialize_entry("file", file)?;
                map.serialize_entry("column", column)
            }
        }
    }
}

impl Serialize for RawControl {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut map = serializer.serialize_map(None)?;
        map.serialize_entry("kind", &self.kind)?;
        self.waveform.serialize_into(&mut map)?;
        map.end()
    }
}

impl Serialize for RawDriver {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut map = serializer.serialize_map(None)?;
        match &self.target {
            RawTarget::Joint(joint) => map.serialize_entry("joint", joint)?,
            RawTarget::Body { body, motion, axis } => {
                map.serialize_entry("body", body)?;
                map.serialize_entry("motion", motion)?;
                map.serialize_entry("axis", axis)?;
            }
        }
        self.waveform.serialize_into(&mut map)?;
        map.end()
    }
}

/// The dotted path (`muscles[1].control.time_s`) of the deepest key or value of the TOML
/// document `text` that holds the byte range `span` (empty for the top level), or `None` if the
/// text does not parse.
pub(super) fn path_at(text: &str, span: Range<usize>) -> Option<String> {
    let root = toml::de::DeTable::parse(text).ok()?;
    let mut path = String::new();
    descend(root.get_ref(), &span, &mut path);
    Some(path)
}

/// Extends `path` into `table` towards `span`.
fn descend(table: &toml::de::DeTable<'_>, span: &Range<usize>, path: &mut String) {
    for (key, value) in table.iter() {
        let name: &str = key.get_ref();
        if within(key.span(), span) {
            push_key(path, name);
            return;
        }
        if holds(value, span) {
            push_key(path, name);
            descend_value(value, span, path);
            return;
        }
    }
}

/// Extends `path` into `value` (a table or array) towards `span`.
fn descend_value(value: &Spanned<DeValue<'_>>, span: &Range<usize>, path: &mut String) {
    match value.get_ref() {
        DeValue::Table(table) => descend(table, span, path),
        DeValue::Array(items) => {
            if let Some((i, item)) = items.iter().enumerate().find(|(_, v)| holds(v, span)) {
                path.push_str(&format!("[{i}]"));
                descend_value(item, span, path);
            }
        }
        _ => {}
    }
}

/// Whether `value`, or a key or value inside it, holds `span` (the span of an array-of-tables
/// entry may be its header only).
fn holds(value: &Spanned<DeValue<'_>>, span: &Range<usize>) -> bool {
    within(value.span(), span)
        || match value.get_ref() {
            DeValue::Table(table) => table
                .iter()
                .any(|(k, v)| within(k.span(), span) || holds(v, span)),
            DeValue::Array(items) => items.iter().any(|v| holds(v, span)),
            _ => false,
        }
}

/// Whether `outer` holds `inner`.
fn within(outer: Range<usize>, inner: &Range<usize>) -> bool {
    outer.start <= inner.start && inner.end <= outer.end
}

fn push_key(path: &mut String, key: &str) {
    if !path.is_empty() {
        path.push('.');
    }
    path.push_str(key);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every waveform's fields are waveform keys, and every waveform key but `waveform` is a
    /// field of some waveform.
    #[test]
    fn the_waveform_keys_are_the_waveforms_fields() {
        let names = [
            WaveformName::Hold,
            WaveformName::Ramp,
            WaveformName::Sine,
            WaveformName::PiecewiseLinear,
            WaveformName::Csv,
        ];
        for name in names {
            for field in name.fields() {
                assert!(WAVEFORM_KEYS.contains(field), "{field}");
            }
        }
        for key in &WAVEFORM_KEYS[1..] {
            assert!(
                names.iter().any(|n| n.fields().contains(key)),
                "{key} is no waveform's field"
            );
        }
        assert_eq!(CONTROL_KEYS[0], "kind");
        assert_eq!(DRIVER_KEYS[4..], WAVEFORM_KEYS);
    }
}
