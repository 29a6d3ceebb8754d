//! VEXAT parameters: the `[vexat]` table of a parameter file, i.e. the 34 values `cm(1..34)` of
//! an LS-DYNA `umat43` card with spelled-out names (`vexat.md` §2.1, §2.4), plus the curve set
//! they use, the initial path length and the reference time step.

use std::path::{Path, PathBuf};

use super::curves::{Animal, VexatCurves};
use crate::error::ParamError;
use crate::params::{Bounds, ParameterFile, TableReader};

/// Every value of a VEXAT card (`cm(i)` in the table below), as the benchmark decks use it.
///
/// Names spell the quantity out; the card label and the Fortran symbol are in each field's doc.
/// Units are SI; a suffix `_norm` on a length means "in units of `lceOpt`" (the Fortran's `N`),
/// `_nn` on the cross-bridge stiffness is the Fortran's `NN` (fceOptIso per lceOpt). The one
/// force, `max_isometric_force_n`, is in newtons, as everywhere in the crate's parameters.
///
/// | cm | card | field |
/// |---|---|---|
/// | 1 | stimId | [`LsDynaCardFields::stimulus_curve_id`] |
/// | 2 | exDefault | `default_excitation` |
/// | 3, 4 | tauAct, tauDeact | `activation_time_constant_s`, `deactivation_time_constant_s` |
/// | 5 | fceOptIso | `max_isometric_force_n` |
/// | 6 | lceOpt | `optimal_fibre_length_m` |
/// | 7 | alphaOptD | `optimal_pennation_angle_deg` |
/// | 8 | useRgdTdn | `rigid_tendon` |
/// | 9 | ltSlk | `tendon_slack_length_m` |
/// | 10 | etIso | `tendon_strain_at_isometric_force` |
/// | 11 | dtN | `tendon_damping_s` |
/// | 12, 13 | scalePEE, shiftPEE | `passive_force_scale`, `passive_length_shift_norm` |
/// | 14 | lambdaECM | `ecm_force_fraction` |
/// | 15 | lPevkPtN | `titin_bond_location_in_pevk` |
/// | 16 | lceHNLb1A | `titin_bond_min_half_ce_length_norm` |
/// | 17 | act1AHN | `titin_bond_activation_threshold` |
/// | 18, 19 | beta1AHN, beta1PHN | `titin_active_damping_s`, `titin_passive_damping_s` |
/// | 20, 21 | kxOptIsoN, dxOptIsoN | `crossbridge_stiffness_nn`, `crossbridge_damping_s` |
/// | 22, 23 | gainTrack, actTrack | `tracking_gain_per_s2`, `tracking_activation_scale` |
/// | 24 | vceMax | `max_contraction_velocity_per_s` |
/// | 25 | taudvst | `hill_tracking_time_constant_s2` |
/// | 26 | dvsBeta | `attachment_damping_per_s2` |
/// | 27 | dtNumN | `numerical_damping_s` |
/// | 28 | aniType | `curves.animal` (and `animal` in the file) |
/// | 29–31, 33, 34 | ctlType, ctlDelay, ctlThrsh, output, dtout | [`LsDynaCardFields`] |
/// | 32 | ctlOnTime | `control_onset_time_s` |
///
/// Typical cat-soleus values: lceOpt 0.048–0.049 m, fceOptIso 21.6–40.6 N, ltSlk 0.034 m,
/// vceMax 2.7–2.8 lceOpt/s.
#[derive(Debug, Clone, PartialEq)]
pub struct VexatParams {
    /// The parameter file the table was read from (named in messages about its values).
    pub file: PathBuf,
    /// Where the values come from.
    pub source: String,
    /// The curve set (`fal`, `fv`, `fecm`, titin, tendon, compressive element) of the animal
    /// `aniType` (`cm(28)`), read from the file the table's `curve_file` names.
    pub curves: VexatCurves,
    /// Initial path length of the benchmark decks with this variant, m (`lp0…`).
    pub initial_path_length_m: f64,
    /// Time step of the benchmark decks, s (`dtInt`, 5e-5 s, `vexat.md` §6.1).
    pub reference_time_step_s: f64,
    /// `exDefault`, `cm(2)`: excitation and activation used at initialisation and up to
    /// [`VexatParams::control_onset_time_s`] (§4.1), in `[0, 1]`.
    pub default_excitation: f64,
    /// `ctlOnTime`, `cm(32)`, s: up to and including this time the default excitation is used.
    pub control_onset_time_s: f64,
    /// `tauAct`, `cm(3)`, s: activation time constant of the excitation-driven activation (§4.9).
    pub activation_time_constant_s: f64,
    /// `tauDeact`, `cm(4)`, s: deactivation time constant (§4.9).
    pub deactivation_time_constant_s: f64,
    /// `fceOptIso`, `cm(5)`, N: maximum active isometric force of the CE along the fibre; the
    /// normaliser of every force.
    pub max_isometric_force_n: f64,
    /// `lceOpt`, `cm(6)`, m: optimal CE (fibre) length; the normaliser of every CE length.
    pub optimal_fibre_length_m: f64,
    /// `alphaOptD`, `cm(7)`, degrees: pennation angle at `lceOpt` (§2.3).
    pub optimal_pennation_angle_deg: f64,
    /// `useRgdTdn`, `cm(8)` > 0.5: rigid tendon (§7.12); otherwise elastic.
    pub rigid_tendon: bool,
    /// `ltSlk`, `cm(9)`, m: tendon slack length; the normaliser of tendon lengths.
    pub tendon_slack_length_m: f64,
    /// `etIso`, `cm(10)`: tendon strain at one `fceOptIso` of tension.
    pub tendon_strain_at_isometric_force: f64,
    /// `dtIsoN`, `cm(11)`, s (fceOptIso·s per ltSlk, per unit `ktFcnN`): tendon damping (§4.5).
    pub tendon_damping_s: f64,
    /// `scalePEE`, `cm(12)`: scale of the passive curves, ECM and titin (§4.4).
    pub passive_force_scale: f64,
    /// `shiftPEE`, `cm(13)`, in lceOpt: shift of the passive force-length relation (§2.3).
    pub passive_length_shift_norm: f64,
    /// `lambdaECM`, `cm(14)`, in `[0, 1]`: fraction of the passive force carried by the ECM.
    pub ecm_force_fraction: f64,
    /// `lPevkPtN` (Q), `cm(15)`, in `[0, 1]`: location of the titin–actin bond in PEVK (§3.3).
    pub titin_bond_location_in_pevk: f64,
    /// `lceHNLb1A`, `cm(16)`, in lceOpt: half-CE length below which the titin–actin bond fades
    /// out (§4.10).
    pub titin_bond_min_half_ce_length_norm: f64,
    /// `act1AHN`, `cm(17)`: activation at the centre of the titin–actin bond switch (§4.10).
    pub titin_bond_activation_threshold: f64,
    /// `beta1AHN`, `cm(18)`, s (fceOptIso·s per lceOpt): maximum active titin–actin damping.
    pub titin_active_damping_s: f64,
    /// `beta1PHN`, `cm(19)`, s (fceOptIso·s per lceOpt): passive titin–actin damping.
    pub titin_passive_damping_s: f64,
    /// `kXOptIsoNN`, `cm(20)`, fceOptIso per lceOpt: maximum cross-bridge (XE) stiffness.
    pub crossbridge_stiffness_nn: f64,
    /// `betaXOptIsoNN`, `cm(21)`, s (fceOptIso·s per lceOpt): maximum cross-bridge damping.
    pub crossbridge_damping_s: f64,
    /// `gainTracking`, `cm(22)`, 1/s²: gain of the low-activation tracking term (§4.11).
    pub tracking_gain_per_s2: f64,
    /// `actTracking`, `cm(23)`: activation scale of the low-activation tracking term (§4.11).
    pub tracking_activation_scale: f64,
    /// `vceMax`, `cm(24)`, lceOpt/s: maximum shortening velocity.
    pub max_contraction_velocity_per_s: f64,
    /// `taudvsdt`, `cm(25)`, s²: time constant of the Hill-tracking acceleration (§4.11).
    pub hill_tracking_time_constant_s2: f64,
    /// `dvsBeta`, `cm(26)`, 1/s²: damping of the attachment-point acceleration (§4.11).
    pub attachment_damping_per_s2: f64,
    /// `betaNumN` (card `dtNumN`), `cm(27)`, s: small numerical damping of CE and tendon.
    pub numerical_damping_s: f64,
    /// The remaining card values: input routing, output files, and the reflex's delay and
    /// threshold (read only by [`super::ReflexSettings::from_card`]).
    pub card_only: LsDynaCardFields,
}

/// Card values outside the model's equations: the deck's input routing (here the
/// [`crate::Control`] of each input says what the control is, and `ctlType` is not read), its
/// output files (not written), and the delay and threshold of the reflex controller of
/// `ctrlType = 3` (`vexat.md` §7.13), which [`super::ReflexSettings::from_card`] reads for
/// [`super::Vexat::with_reflex`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LsDynaCardFields {
    /// `stimId`, `cm(1)`: load-curve id of the control input.
    pub stimulus_curve_id: u32,
    /// `ctlType`, `cm(29)`: 0 excitation, 1 activation, 2 force, 3 reflex.
    pub control_type: u8,
    /// `ctlDelay`, `cm(30)`, s: reflex delay.
    pub reflex_delay_s: f64,
    /// `ctlThrsh`, `cm(31)`: reflex threshold, fraction of the reference `lceATN`.
    pub reflex_threshold: f64,
    /// `output`, `cm(33)`: 0 none, 1 `musout` file, 2 `musout` and curve files.
    pub output_level: u8,
    /// `dtout`, `cm(34)`, s: output interval of the `musout` file.
    pub output_interval_s: f64,
}

impl VexatParams {
    /// Reads the `[vexat]` table of the parameter file at `path`, and the curve file it names.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, ParamError> {
        Self::from_file(&ParameterFile::load(path)?)
    }

    /// Reads the `[vexat]` table of a parsed parameter file, and the curve file it names
    /// (`curve_file`, relative to the parameter file), whose animal must be the table's.
    pub fn from_file(file: &ParameterFile) -> Result<Self, ParamError> {
        let mut t = file.model_table("vexat")?;
        let source = t.string("source")?.to_string();
        let curve_file = t.string("curve_file")?;
        let animal_name = t.string("animal")?;
        let animal = Animal::from_name(animal_name).ok_or_else(|| ParamError::WrongType {
            file: file.path().to_path_buf(),
            table: "[vexat]".to_string(),
            field: "animal".to_string(),
            found: format!("{animal_name:?}"),
            expected: "\"feline\" or \"human\"",
        })?;
        let curve_path = file
            .path()
            .parent()
            .unwrap_or(Path::new(""))
            .join(curve_file);
        let curves = VexatCurves::load(&curve_path).map_err(|e| match e {
            ParamError::Io {
                file: referenced,
                source,
            } => ParamError::Unreadable {
                file: file.path().to_path_buf(),
                table: "[vexat]".to_string(),
                field: "curve_file".to_string(),
                referenced,
                source,
            },
            other => other,
        })?;
        if curves.animal != animal {
            return Err(ParamError::WrongType {
                file: curve_path,
                table: "top level".to_string(),
                field: "animal".to_string(),
                found: format!("{:?}", curves.animal.name()),
                expected: "the animal of the [vexat] table that names this curve file",
            });
        }
        let unit = Bounds::Within(0.0, 1.0);
        let params = Self {
            file: file.path().to_path_buf(),
            source,
            curves,
            initial_path_length_m: t.number("initial_path_length_m", Bounds::LENGTH_M)?,
            reference_time_step_s: t.number("reference_time_step_s", Bounds::Within(1e-9, 1e-2))?,
            default_excitation: t.number("default_excitation", unit)?,
            control_onset_time_s: t.number("control_onset_time_s", Bounds::Finite)?,
            activation_time_constant_s: t
                .number("activation_time_constant_s", Bounds::TIME_CONSTANT_S)?,
            deactivation_time_constant_s: t
                .number("deactivation_time_constant_s", Bounds::TIME_CONSTANT_S)?,
            max_isometric_force_n: t.number("max_isometric_force_n", Bounds::FORCE_N)?,
            optimal_fibre_length_m: t.number("optimal_fibre_length_m", Bounds::LENGTH_M)?,
            optimal_pennation_angle_deg: t
                .number("optimal_pennation_angle_deg", Bounds::Within(0.0, 60.0))?,
            rigid_tendon: t.boolean("rigid_tendon")?,
            tendon_slack_length_m: t.number("tendon_slack_length_m", Bounds::LENGTH_M)?,
            tendon_strain_at_isometric_force: t
                .number("tendon_strain_at_isometric_force", Bounds::Positive)?,
            tendon_damping_s: t.number("tendon_damping_s", Bounds::NonNegative)?,
            passive_force_scale: t.number("passive_force_scale", Bounds::NonNegative)?,
            passive_length_shift_norm: t.number("passive_length_shift_norm", Bounds::Finite)?,
            ecm_force_fraction: t.number("ecm_force_fraction", unit)?,
            titin_bond_location_in_pevk: t.number("titin_bond_location_in_pevk", unit)?,
            titin_bond_min_half_ce_length_norm: t
                .number("titin_bond_min_half_ce_length_norm", Bounds::Positive)?,
            titin_bond_activation_threshold: t.number("titin_bond_activation_threshold", unit)?,
            titin_active_damping_s: t.number("titin_active_damping_s", Bounds::NonNegative)?,
            titin_passive_damping_s: t.number("titin_passive_damping_s", Bounds::Positive)?,
            crossbridge_stiffness_nn: t.number("crossbridge_stiffness_nn", Bounds::Positive)?,
            crossbridge_damping_s: t.number("crossbridge_damping_s", Bounds::NonNegative)?,
            tracking_gain_per_s2: t.number("tracking_gain_per_s2", Bounds::Positive)?,
            tracking_activation_scale: t.number("tracking_activation_scale", Bounds::Positive)?,
            max_contraction_velocity_per_s: t
                .number("max_contraction_velocity_per_s", Bounds::Positive)?,
            hill_tracking_time_constant_s2: t
                .number("hill_tracking_time_constant_s2", Bounds::Positive)?,
            attachment_damping_per_s2: t
                .number("attachment_damping_per_s2", Bounds::NonNegative)?,
            numerical_damping_s: t.number("numerical_damping_s", Bounds::Positive)?,
            card_only: read_card_only(&mut t.table("card_only")?)?,
        };
        t.finish()?;
        Ok(params)
    }
}

/// The `[vexat.card_only]` table.
fn read_card_only(t: &mut TableReader<'_>) -> Result<LsDynaCardFields, ParamError> {
    let fields = LsDynaCardFields {
        stimulus_curve_id: integer(t, "stimulus_curve_id", 0.0, f64::from(u32::MAX))? as u32,
        control_type: integer(t, "control_type", 0.0, 3.0)? as u8,
        reflex_delay_s: t.number("reflex_delay_s", Bounds::NonNegative)?,
        reflex_threshold: t.number("reflex_threshold", Bounds::Finite)?,
        output_level: integer(t, "output_level", 0.0, 2.0)? as u8,
        output_interval_s: t.number("output_interval_s", Bounds::NonNegative)?,
    };
    t.finish()?;
    Ok(fields)
}

/// A whole number within `[min, max]`.
fn integer(t: &mut TableReader<'_>, field: &str, min: f64, max: f64) -> Result<f64, ParamError> {
    let value = t.number(field, Bounds::Within(min, max))?;
    if value.fract() == 0.0 {
        Ok(value)
    } else {
        Err(t.out_of_range(field, value, format!("the whole numbers in [{min}, {max}]")))
    }
}
