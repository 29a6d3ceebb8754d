//! Constants derived once from the parameters (`vexat.md` §2.2–2.3): sarcomere geometry,
//! pennation, the titin curves interpolated at Q with their terminal stiffnesses, the shifts of
//! the passive curves, and the end points of the titin–actin bond switch.

use super::curves::{Animal, TitinCurvePair};
use super::params::VexatParams;
use crate::curves::BezierCurve;
use crate::error::ParamError;

/// `numEpsM = 10·numEpsilon` (f64 machine epsilon): the Bézier root tolerance of the dynamics (§2.2).
pub const DYNAMICS_CURVE_TOLERANCE: f64 = 10.0 * f64::EPSILON;
/// `numEpsSqrt = sqrt(numEpsilon)` (= 2⁻²⁶): lower bound of `lceATN`, pennation switch and
/// Bézier root tolerance of the initialisation (§2.2).
pub const SQRT_MACHINE_EPSILON: f64 = 1.4901161193847656e-8;
/// `lceLbWidth1AHN`: width of the two length switches of the titin–actin bond (§2.2).
pub const BOND_LENGTH_SWITCH_WIDTH: f64 = 0.05;
/// `act1AHNWidth`: width of the activation switch of the titin–actin bond (§2.2).
pub const BOND_ACTIVATION_SWITCH_WIDTH: f64 = 0.1;
/// `f2f1HNWidth`: width of the force-difference switch of the titin–actin bond (§2.2).
pub const BOND_FORCE_SWITCH_WIDTH: f64 = 0.01;

/// `0.5 + 0.5·tanh(x/width)`: the smooth switches of the titin–actin bond (§4.10).
#[inline]
pub fn smooth_switch(x: f64, width: f64) -> f64 {
    0.5 + 0.5 * (x / width).tanh()
}

/// Sarcomere geometry in units of `lceOpt`, from the Rassier et al. (1999) key points
/// (`vexat.md` §2.3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SarcomereGeometry {
    /// `LmHN`: half the myosin (thick filament) length.
    pub half_myosin_length_n: f64,
    /// `LT12`: Z-line to the T12 titin epitope.
    pub z_line_to_t12_length_n: f64,
    /// `LTiRigidHN = LT12 + LmHN`: the titin of a half sarcomere that does not stretch.
    pub rigid_titin_length_n: f64,
    /// `LActHN`: actin (thin filament) length.
    pub actin_length_n: f64,
}

impl SarcomereGeometry {
    /// The geometry of `animal`, evaluated with exactly the expressions of §2.3.
    pub fn of(animal: Animal) -> Self {
        // Optimal sarcomere length, end of the active range and start of the plateau, µm.
        let (sarcomere_optimum, active_end, plateau_start) = match animal {
            Animal::Feline => (2.425, 3.94, 2.34),
            Animal::Human => (2.725, 4.24, 2.64),
        };
        let half_myosin = 0.5 * (active_end - plateau_start) / sarcomere_optimum;
        let t12 = 0.1 / sarcomere_optimum;
        Self {
            half_myosin_length_n: half_myosin,
            z_line_to_t12_length_n: t12,
            rigid_titin_length_n: t12 + half_myosin,
            actin_length_n: 0.5
                * ((active_end / sarcomere_optimum)
                    - 2.0 * half_myosin
                    - (2.0 * 0.05) / sarcomere_optimum),
        }
    }
}

/// Everything the per-step computation needs beyond the card values, computed once.
#[derive(Debug, Clone, PartialEq)]
pub struct VexatConstants {
    /// The sarcomere geometry of the animal.
    pub geometry: SarcomereGeometry,
    /// `alphaOpt`, rad: pennation angle at `lceOpt`.
    pub optimal_pennation_angle_rad: f64,
    /// `LceXT = lceOpt·sin(alphaOpt)`, m: the constant height of the pennated fibre (§2.3).
    pub fibre_height_m: f64,
    /// Whether `alphaOpt > numEpsSqrt`; otherwise the pennation angle is 0 throughout.
    pub pennated: bool,
    /// `f1` interpolated at Q (§3.3).
    pub proximal_titin: BezierCurve,
    /// `f2` interpolated at Q (§3.3).
    pub distal_titin: BezierCurve,
    /// `k1THN`: slope of the unscaled interpolated `f1` beyond its domain (§2.3).
    pub proximal_titin_terminal_stiffness: f64,
    /// `k2THN`: slope of the unscaled interpolated `f2` beyond its domain (§2.3).
    pub distal_titin_terminal_stiffness: f64,
    /// `shiftECM = 0.5·shiftPEE`, in lceOpt: shift of the ECM curve (half CE).
    pub ecm_shift_n: f64,
    /// `shift1THN`, in lceOpt: the share of the passive shift taken by the proximal titin.
    pub proximal_titin_shift_n: f64,
    /// `shift2THN`, in lceOpt: the share of the passive shift taken by the distal titin.
    pub distal_titin_shift_n: f64,
    /// The raw activation switch `0.5 + 0.5·tanh((a − act1AHN)/0.1)` at `a = 0` (§4.10).
    pub bond_switch_at_zero_activation: f64,
    /// The same switch at `a = 1`.
    pub bond_switch_at_full_activation: f64,
}

impl VexatConstants {
    /// The derived constants of `params` (`vexat.md` §2.3, §3.3).
    ///
    /// Fails only if the titin curves cannot be interpolated at the table's Q.
    pub fn new(params: &VexatParams) -> Result<Self, ParamError> {
        let q = params.titin_bond_location_in_pevk;
        let interpolate = |pair: &TitinCurvePair| {
            pair.interpolate(q).ok_or_else(|| ParamError::OutOfRange {
                file: params.file.clone(),
                table: "[vexat]".to_string(),
                field: "titin_bond_location_in_pevk".to_string(),
                value: q,
                expected: "a Q at which the interpolated titin curves are valid".to_string(),
            })
        };
        let proximal_titin = interpolate(&params.curves.proximal_titin)?;
        let distal_titin = interpolate(&params.curves.distal_titin)?;
        let k1 = proximal_titin.evaluate(2.0, DYNAMICS_CURVE_TOLERANCE).slope;
        let k2 = distal_titin.evaluate(2.0, DYNAMICS_CURVE_TOLERANCE).slope;
        let shift = params.passive_length_shift_norm;
        let alpha = params.optimal_pennation_angle_deg * (std::f64::consts::PI / 180.0);
        let switch = |a: f64| {
            smooth_switch(
                a - params.titin_bond_activation_threshold,
                BOND_ACTIVATION_SWITCH_WIDTH,
            )
        };
        Ok(Self {
            geometry: SarcomereGeometry::of(params.curves.animal),
            optimal_pennation_angle_rad: alpha,
            fibre_height_m: params.optimal_fibre_length_m * alpha.sin(),
            pennated: alpha > SQRT_MACHINE_EPSILON,
            proximal_titin,
            distal_titin,
            proximal_titin_terminal_stiffness: k1,
            distal_titin_terminal_stiffness: k2,
            ecm_shift_n: 0.5 * shift,
            proximal_titin_shift_n: (0.5 * shift) * (k2 / (k1 + k2)),
            distal_titin_shift_n: (0.5 * shift) * (k1 / (k1 + k2)),
            bond_switch_at_zero_activation: switch(0.0),
            bond_switch_at_full_activation: switch(1.0),
        })
    }
}
