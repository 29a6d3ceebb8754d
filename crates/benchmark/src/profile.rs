//! What the benchmark needs to know about each model beyond its parameter file: the
//! reference path lengths of the experiments, the activation or excitation levels the decks
//! use, and how to read a normalised CE length and velocity from its outputs.
//!
//! A model's profile is data: a TOML file named by its registry entry
//! ([`muscle::ModelSpec::benchmark_profile`], e.g. `models/profiles/vexat.toml`), read and
//! validated by [`ModelProfile::load`]. The built-in models' files hold the operative (deck)
//! values of `protocols.md` §0.3–0.6 and §4.4; a new model brings its own (see the README,
//! "Adding a model"). The schema:
//!
//! ```toml
//! control_kind = "activation"           # or "excitation"
//! control_resample_points = 100         # optional: the control curve resampled at this many points
//! has_tendon = true                     # the path includes an elastic tendon
//! impedance_variants = ["k3", "k12"]    # variants of the 5 N trials and of the force series
//! force_length_activation_start_s = 0.999
//!
//! [parameter_files]                     # per variant, relative to models/
//! hl1997 = "catsoleus/hl1997.toml"
//! hl2002 = "catsoleus/hl2002.toml"
//! k3 = "catsoleus/k3.toml"
//! k12 = "catsoleus/k12.toml"
//!
//! [maximum_velocity_lo_per_s]           # v_max per variant (k3 and k12 take hl2002's)
//! hl1997 = 2.8120901
//! hl2002 = 2.7153955
//!
//! [reference_path_length_m]             # §0.4
//! hl1997 = 0.0717682
//! hl2002 = 0.0817025
//! kirsch1994 = 0.0847456
//!
//! [levels]                              # control levels of the decks
//! force_length_submaximal = 0.643424
//! force_velocity_submaximal = 0.215565
//! impedance_5n = 0.189182
//! impedance_force_series = [0.00029, 0.058007, ...]   # ten levels, 1 to 12 N
//!
//! [ce_readout]                          # how to read the normalised CE length and velocity
//! kind = "diagnostics_normalised"       # or "path", or "diagnostics_metres"
//! length = "ce_length_norm"             # (not for "path") diagnostic or state names
//! velocity = "ce_velocity_nn"
//! ```

use std::path::{Path, PathBuf};

use muscle::ParamError;
use muscle::params::{Bounds, TableReader, parse_toml, read_text};
use muscle::stepping::ControlKind;
use muscle::{ModelId, MuscleInput, MuscleModel};

use crate::error::BenchmarkError;
use crate::trial::ProjectPaths;

/// The fitted parameter sets of the study (`protocols.md` §0.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Variant {
    /// Fitted to Herzog & Leonard 1997: force-length and force-velocity.
    Hl1997,
    /// Fitted to Herzog & Leonard 2002: active lengthening.
    Hl2002,
    /// HL2002 with VEXAT's cross-bridge fitted to Kirsch et al. 1994 Fig 3.
    K3,
    /// HL2002 with VEXAT's cross-bridge fitted to Kirsch et al. 1994 Fig 12.
    K12,
}

impl Variant {
    /// Every variant.
    pub const ALL: [Variant; 4] = [Self::Hl1997, Self::Hl2002, Self::K3, Self::K12];

    /// The variant's key in profile files (`hl1997`, `hl2002`, `k3`, `k12`).
    pub fn key(self) -> &'static str {
        match self {
            Self::Hl1997 => "hl1997",
            Self::Hl2002 => "hl2002",
            Self::K3 => "k3",
            Self::K12 => "k12",
        }
    }

    /// Optimal fibre length `l_o` along the fibre, m (the normaliser of CE lengths, §0.6).
    pub fn optimal_fibre_length_m(self) -> f64 {
        match self {
            Self::Hl1997 => 0.0479621,
            Self::Hl2002 | Self::K3 | Self::K12 => 0.0489606,
        }
    }

    /// Maximum isometric force `f_o` along the fibre, N (the normaliser of forces, §0.6).
    pub fn maximum_isometric_force_n(self) -> f64 {
        match self {
            Self::Hl1997 => 40.568189,
            Self::Hl2002 | Self::K3 | Self::K12 => 21.638090,
        }
    }

    /// Pennation angle at the optimal fibre length, rad (7°).
    pub fn pennation_at_optimum_rad(self) -> f64 {
        7.0_f64.to_radians()
    }

    /// Tendon slack length, m (VEXAT and EHTM; MAT_156 has no tendon).
    pub fn tendon_slack_length_m(self) -> f64 {
        match self {
            Self::Hl1997 => 0.0340783,
            Self::Hl2002 | Self::K3 | Self::K12 => 0.0345285,
        }
    }
}

/// Which reference length of `protocols.md` §0.4 a trial starts from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ReferenceLength {
    /// 0 mm of Herzog & Leonard 1997 (`lp0HL1997`).
    Hl1997,
    /// 0 mm of Herzog & Leonard 2002 (`lp0HL2002`).
    Hl2002,
    /// The nominal length of the impedance trials (`lp0K1994`).
    Kirsch1994,
}

/// How a model's normalised CE length and velocity are read (`protocols.md` §0.6).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum CeReadout {
    /// The path itself is the CE (rigid tendon, MAT_156): path length over `l_o`, path velocity
    /// over `l_o·v_max`.
    Path,
    /// A CE length in metres and a CE velocity in m/s among the model's diagnostics or
    /// states (EHTM).
    DiagnosticsMetres {
        /// Diagnostic or state holding the CE length, m.
        length: String,
        /// Diagnostic holding the CE velocity, m/s.
        velocity: String,
    },
    /// A CE length in `l_o` and a velocity in `l_o·v_max` among the diagnostics (VEXAT).
    DiagnosticsNormalised {
        /// Diagnostic holding the CE length over `l_o`.
        length: String,
        /// Diagnostic holding the CE velocity over `l_o·v_max`.
        velocity: String,
    },
}

/// Activation or excitation levels of the decks (`protocols.md` §0.5, §4.4).
#[derive(Debug, Clone, PartialEq)]
pub struct ControlLevels {
    /// Force-length, sub-maximal (Rack & Westbury 5/s : 35/s).
    pub force_length_submaximal: f64,
    /// Force-velocity, sub-maximal (Joyce & Rack 4/s : 35/s).
    pub force_velocity_submaximal: f64,
    /// Impedance, the two 1.6 mm trials at 5 N.
    pub impedance_5n: f64,
    /// Impedance, the ten 0.8 mm, 35 Hz trials from 1 to 12 N.
    pub impedance_force_series: [f64; 10],
}

/// Everything the benchmark knows about one model.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelProfile {
    /// The model.
    pub model: ModelId,
    /// The file the profile was read from.
    pub file: PathBuf,
    /// The parameter file of each variant (in the order of [`Variant::ALL`]), resolved
    /// against the `models/` directory.
    pub parameter_files: [PathBuf; 4],
    /// Whether the deck value is the activation or an excitation through the model's
    /// activation dynamics.
    pub control_kind: ControlKind,
    /// Whether the model reads its control curve resampled at this many evenly spaced points
    /// over the curve's span, as LS-DYNA hands curves to a user material
    /// (`ehtm_mat156.md` §1.1: umat41 and umat43; MAT_156 reads its curve through a function).
    pub control_resample_points: Option<usize>,
    /// Maximum shortening velocity used to normalise CE velocities, `l_o`/s, per variant
    /// (HL1997, HL2002 and the Kirsch variants).
    pub maximum_velocity_hl1997_lo_per_s: f64,
    /// As above, HL2002 (and K3, K12).
    pub maximum_velocity_hl2002_lo_per_s: f64,
    /// Whether the path includes an elastic tendon (VEXAT, EHTM) or is the CE alone.
    pub has_tendon: bool,
    /// Reference path lengths of §0.4, m: HL1997, HL2002, Kirsch.
    pub reference_path_length_m: [f64; 3],
    /// The variant used by the impedance trials at 5 N and in the force series.
    pub impedance_variants: (Variant, Variant),
    /// Control levels.
    pub levels: ControlLevels,
    /// How the CE length and velocity are read.
    pub ce_readout: CeReadout,
    /// Time from which the control may depart from zero in the force-length decks, s (§1.3:
    /// VEXAT 0.999 s, MAT_156 and EHTM 0.99 s).
    pub force_length_activation_start_s: f64,
}

impl ModelProfile {
    /// The profile of `model` from this workspace's `models/` directory.
    pub fn of(model: ModelId) -> Result<Self, BenchmarkError> {
        Self::load(model, &ProjectPaths::of_this_workspace().models_dir)
    }

    /// The profile of `model`: the file its registry entry names, relative to `models_dir`
    /// (a [`BenchmarkError::NoProfile`] if it names none).
    pub fn load(model: ModelId, models_dir: &Path) -> Result<Self, BenchmarkError> {
        let file = model
            .benchmark_profile()
            .ok_or_else(|| BenchmarkError::NoProfile {
                model: model.name().to_string(),
            })?;
        Ok(Self::from_file(model, &models_dir.join(file), models_dir)?)
    }

    /// Reads and validates the profile of `model` in `file`; its parameter files are resolved
    /// against `models_dir`. Every error names the file, table and field.
    pub fn from_file(model: ModelId, file: &Path, models_dir: &Path) -> Result<Self, ParamError> {
        let root = parse_toml(&read_text(file)?, file)?;
        let mut top = TableReader::new(file, "", &root);
        let control_kind = match top.one_of("control_kind", &["activation", "excitation"])? {
            "activation" => ControlKind::Activation,
            _ => ControlKind::Excitation,
        };
        let control_resample_points = if top.contains("control_resample_points") {
            Some(top.number("control_resample_points", Bounds::Within(2.0, 1e6))? as usize)
        } else {
            None
        };
        let has_tendon = top.boolean("has_tendon")?;
        let variant_keys = Variant::ALL.map(Variant::key);
        let variant = |reader: &TableReader<'_>, field: &str, key: &str| {
            Variant::ALL
                .into_iter()
                .find(|v| v.key() == key)
                .ok_or_else(|| reader.not_one_of(field, key, &variant_keys))
        };
        let impedance = top.strings("impedance_variants")?;
        let [fig3, series] = impedance.as_slice() else {
            return Err(top.length_error("impedance_variants", impedance.len(), "2".into()));
        };
        let impedance_variants = (
            variant(&top, "impedance_variants[0]", fig3)?,
            variant(&top, "impedance_variants[1]", series)?,
        );
        let force_length_activation_start_s =
            top.number("force_length_activation_start_s", Bounds::NonNegative)?;

        let mut files = top.table("parameter_files")?;
        let mut parameter_files = Vec::with_capacity(4);
        for key in variant_keys {
            parameter_files.push(models_dir.join(files.string(key)?));
        }
        files.finish()?;
        let parameter_files: [PathBuf; 4] = parameter_files.try_into().expect("four variants");

        let mut vmax = top.table("maximum_velocity_lo_per_s")?;
        let maximum_velocity_hl1997_lo_per_s = vmax.number("hl1997", Bounds::Positive)?;
        let maximum_velocity_hl2002_lo_per_s = vmax.number("hl2002", Bounds::Positive)?;
        vmax.finish()?;

        let mut reference = top.table("reference_path_length_m")?;
        let reference_path_length_m = [
            reference.number("hl1997", Bounds::Positive)?,
            reference.number("hl2002", Bounds::Positive)?,
            reference.number("kirsch1994", Bounds::Positive)?,
        ];
        reference.finish()?;

        let mut l = top.table("levels")?;
        let unit = Bounds::Within(0.0, 1.0);
        let force_length_submaximal = l.number("force_length_submaximal", unit)?;
        let force_velocity_submaximal = l.number("force_velocity_submaximal", unit)?;
        let impedance_5n = l.number("impedance_5n", unit)?;
        let series_levels = l.numbers("impedance_force_series", unit)?;
        let impedance_force_series: [f64; 10] =
            series_levels.as_slice().try_into().map_err(|_| {
                l.length_error("impedance_force_series", series_levels.len(), "10".into())
            })?;
        l.finish()?;
        let levels = ControlLevels {
            force_length_submaximal,
            force_velocity_submaximal,
            impedance_5n,
            impedance_force_series,
        };

        let mut c = top.table("ce_readout")?;
        let kind = c.one_of(
            "kind",
            &["path", "diagnostics_metres", "diagnostics_normalised"],
        )?;
        let ce_readout = match kind {
            "path" => CeReadout::Path,
            _ => {
                let length = c.string("length")?.to_string();
                let velocity = c.string("velocity")?.to_string();
                if kind == "diagnostics_metres" {
                    CeReadout::DiagnosticsMetres { length, velocity }
                } else {
                    CeReadout::DiagnosticsNormalised { length, velocity }
                }
            }
        };
        c.finish()?;
        top.finish()?;
        Ok(Self {
            model,
            file: file.to_path_buf(),
            parameter_files,
            control_kind,
            control_resample_points,
            maximum_velocity_hl1997_lo_per_s,
            maximum_velocity_hl2002_lo_per_s,
            has_tendon,
            reference_path_length_m,
            impedance_variants,
            levels,
            ce_readout,
            force_length_activation_start_s,
        })
    }

    /// The parameter file of `variant`.
    pub fn parameter_file(&self, variant: Variant) -> &Path {
        let index = Variant::ALL
            .iter()
            .position(|v| *v == variant)
            .expect("every variant is in Variant::ALL");
        &self.parameter_files[index]
    }

    /// The reference path length `l_R*` of §0.4, m.
    pub fn reference_path_length(&self, reference: ReferenceLength) -> f64 {
        let [hl1997, hl2002, kirsch] = self.reference_path_length_m;
        match reference {
            ReferenceLength::Hl1997 => hl1997,
            ReferenceLength::Hl2002 => hl2002,
            ReferenceLength::Kirsch1994 => kirsch,
        }
    }

    /// Maximum shortening velocity of `variant`, `l_o`/s.
    pub fn maximum_velocity_lo_per_s(&self, variant: Variant) -> f64 {
        match variant {
            Variant::Hl1997 => self.maximum_velocity_hl1997_lo_per_s,
            _ => self.maximum_velocity_hl2002_lo_per_s,
        }
    }

    /// Path length of the isometric force-length trial at normalised length `n` (§1.2):
    /// `n·l_o·cos α_o` plus, where the model has one, the tendon slack length, m.
    pub fn force_length_path_length_m(&self, n: f64) -> f64 {
        let v = Variant::Hl1997;
        let ce = n * v.optimal_fibre_length_m() * v.pennation_at_optimum_rad().cos();
        if self.has_tendon {
            ce + v.tendon_slack_length_m()
        } else {
            ce
        }
    }

    /// The normalised CE length and velocity (§0.6) after the call that took `input`,
    /// or `None` when the model has not computed them (its diagnostics are NaN or missing).
    pub fn ce_state(
        &self,
        model: &dyn MuscleModel,
        input: &MuscleInput,
        variant: Variant,
    ) -> Option<(f64, f64)> {
        let lo = variant.optimal_fibre_length_m();
        let vmax = lo * self.maximum_velocity_lo_per_s(variant);
        // A named diagnostic, else a named state (EHTM keeps its CE length as a state).
        let diagnostic = |name: &str| {
            let lookup = |names: &[&str], values: &[f64]| {
                let i = names.iter().position(|n| *n == name)?;
                values.get(i).copied()
            };
            lookup(model.diagnostic_names(), model.diagnostics())
                .or_else(|| lookup(model.state_names(), model.state()))
                .filter(|v| v.is_finite())
        };
        match &self.ce_readout {
            CeReadout::Path => Some((input.path_length_m / lo, input.path_velocity_m_per_s / vmax)),
            CeReadout::DiagnosticsMetres { length, velocity } => {
                Some((diagnostic(length)? / lo, diagnostic(velocity)? / vmax))
            }
            CeReadout::DiagnosticsNormalised { length, velocity } => {
                Some((diagnostic(length)?, diagnostic(velocity)?))
            }
        }
    }
}
