//! EHTM parameters: the `[ehtm]` table of a parameter file (`ehtm_mat156.md` §B.11, §B.12), and
//! the constants derived from it once (§B.2).

use std::path::Path;

use super::activation::{ActivationDynamics, FirstOrderActivation, HatzeActivation};
use crate::error::ParamError;
use crate::params::{Bounds, ParameterFile, TableReader};

/// Every value of a paper-era (v1.0 layout) umat41 card as the benchmark uses it, plus the
/// benchmark's initial path length and time step (`ehtm_mat156.md` §B.11, §B.12).
///
/// The card's `cm(·)` slot and the spec's symbol are given per field. Only the v1.0 meanings
/// are used: the EHTM 4.0 fields `FMTUlim` (cm 8) and `FSDElim` (cm 26) do not exist here, the
/// v1.0 length offset (cm 8) is 0 in every benchmark card and is not modelled, and the damping
/// method (cm 26) is always 3, force-dependent serial damping (§0.1, §B.5). Excitation comes
/// with each input ([`crate::model::Control`]), so `STIM_ID` (cm 2) has no field; a prescribed
/// [`crate::model::Control::Activation`] is the `ActOpt = 0` behaviour.
///
/// Typical ranges quote the cat-soleus variants (HL1997, HL2002/KBR1994, §B.12) and the cat and
/// piglet cards of the archived LS-DYNA runs (Part D).
///
/// | field | cm | symbol | unit | typical |
/// |---|---|---|---|---|
/// | `maximum_isometric_force_along_tendon_n` | 9 | F_max | N | 10–40 |
/// | `optimal_fibre_length_along_tendon_m` | 10 | l_CE,opt | m | 0.015–0.053 |
/// | `force_length_descending_width` | 11 | ΔW_des | – | 0.14–0.59 |
/// | `force_length_descending_exponent` | 12 | ν_CE,des | – | 1.2–3 |
/// | `force_length_ascending_width` | 13 | ΔW_asc | – | 0.35–0.57 |
/// | `force_length_ascending_exponent` | 14 | ν_CE,asc | – | 2.1–4 |
/// | `relative_hill_constant_a` | 15 | A_rel,0 | – | 0.07–0.15 |
/// | `relative_hill_constant_b_per_s` | 16 | B_rel,0 | 1/s | 0.2–1 |
/// | `eccentric_slope_ratio` | 17 | S_ecc | – | 2–20 |
/// | `eccentric_asymptotic_force_ratio` | 18 | F_ecc | – | 1.3–1.8 |
/// | `parallel_elastic_rest_length_normalized` | 19 | L_PEE,0 | × l_CE,opt | 0.81–1.0 |
/// | `parallel_elastic_exponent` | 20 | ν_PEE | – | 1.36–2.5 |
/// | `parallel_elastic_reference_force_normalized` | 21 | F_PEE | × F_max | 1–2.9 |
/// | `tendon_slack_length_m` | 22 | l_SEE,0 | m | 0.034–0.06 |
/// | `tendon_transition_strain` | 23 | ΔU_SEE,nll | – | 0.026–0.18 |
/// | `tendon_linear_strain_per_transition_force` | 24 | ΔU_SEE,l | – | 0.013–0.073 |
/// | `tendon_transition_force_n` | 25 | ΔF_SEE,0 | N | 4–60 |
/// | `serial_damping_factor` | 27 | D_SE | – | 0.3 |
/// | `serial_damping_minimum_ratio` | 28 | R_SE | – | 0.01 |
/// | `activation_dynamics` | 1, 3–7 | ActOpt, q0, … | | first-order or Hatze |
/// | `initial_path_length_m` | – | lp0 | m | 0.0718–0.0838 |
/// | `reference_time_step_s` | – | dtInt | s | 5e-5 |
#[derive(Debug, Clone, PartialEq)]
pub struct EhtmParams {
    /// Where the values come from.
    pub source: String,
    /// F_max (cm 9) = fceOptAT, N: maximum isometric CE force projected on the line of action
    /// (§B, notation). Cat soleus 21.476803 (HL2002) – 40.2658 (HL1997).
    pub maximum_isometric_force_along_tendon_n: f64,
    /// l_CE,opt (cm 10) = lceOptAT, m: optimal CE length projected on the line of action.
    /// Cat soleus 0.0476046 (HL1997), 0.0485957 (HL2002).
    pub optimal_fibre_length_along_tendon_m: f64,
    /// ΔW_des (cm 11): width of the descending limb of F_isom (§B.3), in l_CE,opt. 0.5852982.
    pub force_length_descending_width: f64,
    /// ν_CE,des (cm 12): exponent of the descending limb of F_isom (§B.3). 1.1680074.
    pub force_length_descending_exponent: f64,
    /// ΔW_asc (cm 13): width of the ascending limb of F_isom (§B.3), in l_CE,opt. 0.5428657.
    pub force_length_ascending_width: f64,
    /// ν_CE,asc (cm 14): exponent of the ascending limb of F_isom (§B.3). 2.0901.
    pub force_length_ascending_exponent: f64,
    /// A_rel,0 (cm 15): Hill's constant a relative to F_max at q = 1, l ≤ l_CE,opt (§B.4).
    /// 0.1499274 (HL1997), 0.1527178 (HL2002).
    pub relative_hill_constant_a: f64,
    /// B_rel,0 (cm 16), 1/s: Hill's constant b relative to l_CE,opt (§B.4); the maximum
    /// shortening velocity is l_CE,opt·B_rel,0/A_rel,0. 0.4247756 (HL1997), 0.4178035 (HL2002).
    pub relative_hill_constant_b_per_s: f64,
    /// S_ecc (cm 17): ratio of the eccentric to the concentric slope dF_CE/dv at v = 0 (§B.4).
    /// 20.070496 (HL1997), 20.103283 (HL2002).
    pub eccentric_slope_ratio: f64,
    /// F_ecc (cm 18): the eccentric force for v → ∞ as a multiple of the isometric force
    /// q·F_isom·F_max (§B.4); must exceed 1. 1.3194354.
    pub eccentric_asymptotic_force_ratio: f64,
    /// L_PEE,0 (cm 19): rest length of the parallel elastic element in l_CE,opt (§B.2, §B.3).
    /// 0.8133809 (HL1997), 0.99841 (HL2002).
    pub parallel_elastic_rest_length_normalized: f64,
    /// ν_PEE (cm 20): exponent of the parallel elastic force (§B.3). 1.3842622 (HL1997),
    /// 1.3604554 (HL2002).
    pub parallel_elastic_exponent: f64,
    /// F_PEE (cm 21): the parallel elastic force at l = l_CE,opt·(1 + ΔW_des), in F_max (§B.2).
    /// 2.9452673 (HL1997), 2.0724931 (HL2002).
    pub parallel_elastic_reference_force_normalized: f64,
    /// l_SEE,0 (cm 22) = ltSlk, m: slack length of the serial elastic element (tendon).
    /// 0.0340783 (HL1997), 0.0345285 (HL2002).
    pub tendon_slack_length_m: f64,
    /// ΔU_SEE,nll (cm 23): tendon strain (relative to l_SEE,0) where the nonlinear toe region
    /// ends and the linear region begins (§B.2, §B.3). 0.0258751.
    pub tendon_transition_strain: f64,
    /// ΔU_SEE,l (cm 24): additional tendon strain in the linear region that raises the force by
    /// ΔF_SEE,0 (§B.2). 0.0133751.
    pub tendon_linear_strain_per_transition_force: f64,
    /// ΔF_SEE,0 (cm 25), N: tendon force at the end of the toe region, and the force increase
    /// over ΔU_SEE,l in the linear region (§B.2, §B.3). 16.15674 (HL1997), 8.6176138 (HL2002).
    pub tendon_transition_force_n: f64,
    /// D_SE (cm 27): dimensionless scale of the maximum serial damping d_SE,max (§B.2, §B.5);
    /// must be positive (the undamped branch of the source has the wrong sign, §B.6). 0.3.
    pub serial_damping_factor: f64,
    /// R_SE (cm 28): serial damping at zero force as a fraction of d_SE,max (§B.5), in [0, 1].
    /// 0.01.
    pub serial_damping_minimum_ratio: f64,
    /// ActOpt (cm 1) and its constants (cm 3–7): how excitation becomes activation (§B.10).
    pub activation_dynamics: ActivationDynamics,
    /// Initial path length of the benchmark trials with this variant, m (lp0HL1997,
    /// lp0HL2002 or lp0K1994, §B.12).
    pub initial_path_length_m: f64,
    /// Time step of the benchmark decks, s (dtInt = 5e-5, §1, §B.12).
    pub reference_time_step_s: f64,
}

/// The constants of §B.2, computed once from the card (`ehtm_mat156.md` §B.2, values in §B.12).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DerivedConstants {
    /// l_PEE0 = L_PEE,0·l_CE,opt, m: the CE length where the parallel elastic force starts.
    pub parallel_elastic_rest_length_m: f64,
    /// K_PEE, N/m^ν_PEE: scales F_PEE so that it equals F_PEE·F_max at
    /// l = l_CE,opt·(1 + ΔW_des).
    pub parallel_elastic_stiffness: f64,
    /// l_SEE,nll = (1 + ΔU_SEE,nll)·l_SEE,0, m: tendon length where the linear region begins.
    pub tendon_transition_length_m: f64,
    /// ν_SEE = ΔU_SEE,nll/ΔU_SEE,l: exponent of the tendon's toe region (makes F_SEE C¹).
    pub tendon_toe_exponent: f64,
    /// K_SEE,nl = ΔF_SEE,0/(ΔU_SEE,nll·l_SEE,0)^ν_SEE, N/m^ν_SEE: toe-region stiffness scale.
    pub tendon_toe_stiffness: f64,
    /// K_SEE,l = ΔF_SEE,0/(ΔU_SEE,l·l_SEE,0), N/m: stiffness of the linear region.
    pub tendon_linear_stiffness_n_per_m: f64,
    /// d_SE,max = D_SE·F_max·A_rel,0/(l_CE,opt·B_rel,0), N·s/m: maximum serial damping.
    pub maximum_serial_damping_n_s_per_m: f64,
    /// v_max = l_CE,opt·B_rel,0/A_rel,0, m/s: maximum shortening velocity at q = 1 and
    /// l ≤ l_CE,opt (§B.4, §B.12).
    pub maximum_shortening_velocity_m_per_s: f64,
}

impl DerivedConstants {
    /// The constants of §B.2 for `params`.
    pub fn new(params: &EhtmParams) -> Self {
        let p = params;
        let f_max = p.maximum_isometric_force_along_tendon_n;
        let l_opt = p.optimal_fibre_length_along_tendon_m;
        let l_see0 = p.tendon_slack_length_m;
        let pee_reach = l_opt
            * (p.force_length_descending_width + 1.0 - p.parallel_elastic_rest_length_normalized);
        let tendon_toe_exponent =
            p.tendon_transition_strain / p.tendon_linear_strain_per_transition_force;
        Self {
            parallel_elastic_rest_length_m: p.parallel_elastic_rest_length_normalized * l_opt,
            parallel_elastic_stiffness: p.parallel_elastic_reference_force_normalized * f_max
                / pee_reach.powf(p.parallel_elastic_exponent),
            tendon_transition_length_m: (1.0 + p.tendon_transition_strain) * l_see0,
            tendon_toe_exponent,
            tendon_toe_stiffness: p.tendon_transition_force_n
                / (p.tendon_transition_strain * l_see0).powf(tendon_toe_exponent),
            tendon_linear_stiffness_n_per_m: p.tendon_transition_force_n
                / (p.tendon_linear_strain_per_transition_force * l_see0),
            maximum_serial_damping_n_s_per_m: p.serial_damping_factor
                * f_max
                * p.relative_hill_constant_a
                / (l_opt * p.relative_hill_constant_b_per_s),
            maximum_shortening_velocity_m_per_s: l_opt * p.relative_hill_constant_b_per_s
                / p.relative_hill_constant_a,
        }
    }
}

/// The values `activation_dynamics` may take.
const ACTIVATION_LAWS: &str = "\"first_order\" or \"hatze\"";

impl EhtmParams {
    /// Reads the `[ehtm]` table of the parameter file at `path`.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, ParamError> {
        Self::from_file(&ParameterFile::load(path)?)
    }

    /// Reads the `[ehtm]` table of a parsed parameter file, validating every field.
    pub fn from_file(file: &ParameterFile) -> Result<Self, ParamError> {
        let mut t = file.model_table("ehtm")?;
        let source = t.string("source")?.to_string();
        let maximum_isometric_force_along_tendon_n =
            t.number("maximum_isometric_force_along_tendon_n", Bounds::FORCE_N)?;
        let optimal_fibre_length_along_tendon_m =
            t.number("optimal_fibre_length_along_tendon_m", Bounds::LENGTH_M)?;
        let force_length_descending_width =
            t.number("force_length_descending_width", Bounds::Positive)?;
        let force_length_descending_exponent =
            t.number("force_length_descending_exponent", Bounds::Positive)?;
        let force_length_ascending_width =
            t.number("force_length_ascending_width", Bounds::Positive)?;
        let force_length_ascending_exponent =
            t.number("force_length_ascending_exponent", Bounds::Positive)?;
        let relative_hill_constant_a = t.number("relative_hill_constant_a", Bounds::Positive)?;
        let relative_hill_constant_b_per_s =
            t.number("relative_hill_constant_b_per_s", Bounds::Positive)?;
        let eccentric_slope_ratio = t.number("eccentric_slope_ratio", Bounds::Positive)?;
        let eccentric_asymptotic_force_ratio =
            above(&mut t, "eccentric_asymptotic_force_ratio", 1.0)?;
        let parallel_elastic_rest_length_normalized =
            t.number("parallel_elastic_rest_length_normalized", Bounds::Positive)?;
        // K_PEE = F_PEE·F_max/(l_CE,opt·(ΔW_des + 1 − L_PEE,0))^ν_PEE makes the parallel
        // elastic force F_PEE·F_max at l = l_CE,opt·(1 + ΔW_des) (§B.2): the element must start
        // below that length, or K_PEE is infinite or NaN and the passive curve meaningless.
        let pee_reference_length = 1.0 + force_length_descending_width;
        if parallel_elastic_rest_length_normalized >= pee_reference_length {
            return Err(t.out_of_range(
                "parallel_elastic_rest_length_normalized",
                parallel_elastic_rest_length_normalized,
                format!(
                    "(0, {pee_reference_length}), below 1 + force_length_descending_width (the \
                     parallel elastic force must start below the length where it reaches \
                     parallel_elastic_reference_force_normalized, ehtm_mat156.md §B.2)"
                ),
            ));
        }
        let parallel_elastic_exponent = t.number("parallel_elastic_exponent", Bounds::Positive)?;
        let parallel_elastic_reference_force_normalized = t.number(
            "parallel_elastic_reference_force_normalized",
            Bounds::NonNegative,
        )?;
        let tendon_slack_length_m = t.number("tendon_slack_length_m", Bounds::LENGTH_M)?;
        let tendon_transition_strain = t.number("tendon_transition_strain", Bounds::Positive)?;
        let tendon_linear_strain_per_transition_force = t.number(
            "tendon_linear_strain_per_transition_force",
            Bounds::Positive,
        )?;
        let tendon_transition_force_n = t.number("tendon_transition_force_n", Bounds::FORCE_N)?;
        let serial_damping_factor = t.number("serial_damping_factor", Bounds::Positive)?;
        let serial_damping_minimum_ratio =
            t.number("serial_damping_minimum_ratio", Bounds::Within(0.0, 1.0))?;
        let initial_path_length_m = t.number("initial_path_length_m", Bounds::LENGTH_M)?;
        let reference_time_step_s =
            t.number("reference_time_step_s", Bounds::Within(1e-9, 1e-2))?;
        let law = t.string("activation_dynamics")?;
        let activation_dynamics = match law {
            "first_order" => {
                let mut a = t.table("activation")?;
                let law = FirstOrderActivation {
                    minimum_activation: activation_floor(&mut a)?,
                    time_constant_s: a.number("time_constant_s", Bounds::TIME_CONSTANT_S)?,
                    deactivation_rate_ratio: a
                        .number("deactivation_rate_ratio", Bounds::Positive)?,
                };
                a.finish()?;
                ActivationDynamics::FirstOrder(law)
            }
            "hatze" => {
                let mut a = t.table("activation")?;
                let law = HatzeActivation {
                    minimum_activation: activation_floor(&mut a)?,
                    calcium_scale_mol_per_l: a
                        .number("calcium_scale_mol_per_l", Bounds::Positive)?,
                    calcium_sensitivity_l_per_mol: a
                        .number("calcium_sensitivity_l_per_mol", Bounds::Positive)?,
                    length_dependence_constant: above(&mut a, "length_dependence_constant", 1.0)?,
                    calcium_rate_constant_per_s: a
                        .number("calcium_rate_constant_per_s", Bounds::Positive)?,
                };
                a.finish()?;
                ActivationDynamics::Hatze(law)
            }
            other => {
                return Err(ParamError::WrongType {
                    file: t.file().to_path_buf(),
                    table: format!("[{}]", t.name()),
                    field: "activation_dynamics".to_string(),
                    found: format!("\"{other}\""),
                    expected: ACTIVATION_LAWS,
                });
            }
        };
        t.finish()?;
        Ok(Self {
            source,
            maximum_isometric_force_along_tendon_n,
            optimal_fibre_length_along_tendon_m,
            force_length_descending_width,
            force_length_descending_exponent,
            force_length_ascending_width,
            force_length_ascending_exponent,
            relative_hill_constant_a,
            relative_hill_constant_b_per_s,
            eccentric_slope_ratio,
            eccentric_asymptotic_force_ratio,
            parallel_elastic_rest_length_normalized,
            parallel_elastic_exponent,
            parallel_elastic_reference_force_normalized,
            tendon_slack_length_m,
            tendon_transition_strain,
            tendon_linear_strain_per_transition_force,
            tendon_transition_force_n,
            serial_damping_factor,
            serial_damping_minimum_ratio,
            activation_dynamics,
            initial_path_length_m,
            reference_time_step_s,
        })
    }
}

/// A required number strictly greater than `minimum`.
fn above(t: &mut TableReader<'_>, field: &str, minimum: f64) -> Result<f64, ParamError> {
    let value = t.number(field, Bounds::Finite)?;
    if value > minimum {
        Ok(value)
    } else {
        Err(t.out_of_range(field, value, format!("({minimum}, inf)")))
    }
}

/// `minimum_activation` (q0, cm 3): in (0, 1). Zero would let the eccentric Hill constant B
/// vanish (§B.4), so it is excluded.
fn activation_floor(t: &mut TableReader<'_>) -> Result<f64, ParamError> {
    let field = "minimum_activation";
    let value = t.number(field, Bounds::Finite)?;
    if value > 0.0 && value < 1.0 {
        Ok(value)
    } else {
        Err(t.out_of_range(field, value, "(0, 1)"))
    }
}
