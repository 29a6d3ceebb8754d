//! What the benchmark needs to know about each model beyond its parameter file: the
//! reference path lengths of the experiments, the activation or excitation levels the decks
//! use, and how to read a normalised CE length and velocity from its outputs.
//!
//! All values are the operative (deck) values of `protocols.md` §0.3–0.6 and §4.4. A new model
//! gets its scorecard by adding a [`ModelProfile`] here (see the README, "Adding a model").

use muscle::stepping::ControlKind;
use muscle::{ModelKind, MuscleInput, MuscleModel};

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
    /// The variant's parameter file in `models/catsoleus/`.
    pub fn parameter_file(self) -> &'static str {
        match self {
            Self::Hl1997 => "catsoleus/hl1997.toml",
            Self::Hl2002 => "catsoleus/hl2002.toml",
            Self::K3 => "catsoleus/k3.toml",
            Self::K12 => "catsoleus/k12.toml",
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
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CeReadout {
    /// The path itself is the CE (rigid tendon, MAT_156): path length over `l_o`, path velocity
    /// over `l_o·v_max`.
    Path,
    /// A CE length in metres and a CE velocity in m/s among the model's diagnostics or
    /// states (EHTM).
    DiagnosticsMetres {
        /// Diagnostic or state holding the CE length, m.
        length: &'static str,
        /// Diagnostic holding the CE velocity, m/s.
        velocity: &'static str,
    },
    /// A CE length in `l_o` and a velocity in `l_o·v_max` among the diagnostics (VEXAT).
    DiagnosticsNormalised {
        /// Diagnostic holding the CE length over `l_o`.
        length: &'static str,
        /// Diagnostic holding the CE velocity over `l_o·v_max`.
        velocity: &'static str,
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
    pub kind: ModelKind,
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
    /// The profile of one of the crate's models.
    pub fn of(kind: ModelKind) -> Self {
        match kind {
            ModelKind::Mat156 => Self {
                kind,
                control_kind: ControlKind::Excitation,
                control_resample_points: None,
                maximum_velocity_hl1997_lo_per_s: 2.8332084,
                maximum_velocity_hl2002_lo_per_s: 2.7357877,
                has_tendon: false,
                reference_path_length_m: [0.0360127, 0.0452658, 0.0452658],
                impedance_variants: (Variant::Hl2002, Variant::Hl2002),
                levels: ControlLevels {
                    force_length_submaximal: 0.643424,
                    force_velocity_submaximal: 0.215565,
                    impedance_5n: 0.217577,
                    impedance_force_series: std::array::from_fn(|k| k as f64 * 0.066496),
                },
                ce_readout: CeReadout::Path,
                force_length_activation_start_s: 0.99,
            },
            ModelKind::Ehtm => Self {
                kind,
                control_kind: ControlKind::Excitation,
                control_resample_points: Some(100),
                maximum_velocity_hl1997_lo_per_s: 2.8332084,
                maximum_velocity_hl2002_lo_per_s: 2.7357877,
                has_tendon: true,
                reference_path_length_m: [0.0717682, 0.0817025, 0.0837985],
                impedance_variants: (Variant::Hl2002, Variant::Hl2002),
                levels: ControlLevels {
                    force_length_submaximal: 0.474191,
                    force_velocity_submaximal: 0.120740,
                    impedance_5n: 0.133344,
                    impedance_force_series: std::array::from_fn(|k| 0.026669 + k as f64 * 0.032595),
                },
                ce_readout: CeReadout::DiagnosticsMetres {
                    length: "contractile_element_length_m",
                    velocity: "contraction_velocity_m_per_s",
                },
                force_length_activation_start_s: 0.99,
            },
            ModelKind::Vexat => Self {
                kind,
                control_kind: ControlKind::Activation,
                control_resample_points: Some(100),
                maximum_velocity_hl1997_lo_per_s: 2.8120901,
                maximum_velocity_hl2002_lo_per_s: 2.7153955,
                has_tendon: true,
                reference_path_length_m: [0.0717682, 0.0817025, 0.0847456],
                impedance_variants: (Variant::K3, Variant::K12),
                levels: ControlLevels {
                    force_length_submaximal: 0.643424,
                    force_velocity_submaximal: 0.215565,
                    impedance_5n: 0.189182,
                    impedance_force_series: [
                        0.000290, 0.058007, 0.115724, 0.173441, 0.231158, 0.288875, 0.346592,
                        0.404309, 0.462026, 0.519743,
                    ],
                },
                ce_readout: CeReadout::DiagnosticsNormalised {
                    length: "ce_length_norm",
                    velocity: "ce_velocity_nn",
                },
                force_length_activation_start_s: 0.999,
            },
        }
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
        match self.ce_readout {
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
