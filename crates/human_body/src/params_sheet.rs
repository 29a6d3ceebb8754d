//! The typed parameter sheet: the parts of `human_muscle_params.json` the parameter files need.
//!
//! The sheet (`../shared/spec/human_body/human_muscle_params.json`, described by
//! `human_muscle_params.md`) gives generic human values for EHTM, VEXAT and MAT_156, and the
//! rules that turn each muscle's architecture into a card. Only the default choices of the sheet
//! are read: EHTM set A with Hatze's activation, the VEXAT generic human set, and MAT_156's
//! `VEXAT_human_derived` curves with the VIVA+ activation filter. Every value is read by its
//! JSON path, so a missing or malformed field is reported as
//! `file: EHTM.generic_sets.A_Haeufle2014_standard.Arel0: missing field`. The other fields
//! (sources, notes, alternative sets) are ignored. The per-muscle rules the generator implements
//! are checked against the sheet's rule strings, so a changed rule is an error, not a silent
//! mismatch.

use std::path::Path;

use serde_json::Value;

use crate::sheet::{SheetError, field_error, read_text};

/// The EHTM shape set used (`human_muscle_params.md` §1.1, the default).
pub const EHTM_SET: &str = "A_Haeufle2014_standard";
/// The EHTM activation law used (§1.2, the default).
pub const EHTM_ACTIVATION: &str = "hatze_ActOpt2";
/// The MAT_156 curve set used (§3.1, the default).
pub const MAT156_CURVES: &str = "VEXAT_human_derived";
/// The MAT_156 activation filter used (§3.2, the default).
pub const MAT156_FILTER: &str = "VIVA_plus";

/// The parameter sheet: the generic human sets the parameter files use.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamsSheet {
    /// `muscle_inputs.v_max_lopt_per_s`: the maximum contraction velocity of every muscle
    /// (optimal fibre lengths per second), MAT_156's SRM (§3.3).
    pub max_contraction_velocity_lo_per_s: f64,
    /// The EHTM set.
    pub ehtm: EhtmSet,
    /// The VEXAT set.
    pub vexat: VexatSet,
    /// The MAT_156 set.
    pub mat156: Mat156Set,
}

/// EHTM (umat41): generic shape set A, Hatze's activation and the time step (§1).
#[derive(Debug, Clone, PartialEq)]
pub struct EhtmSet {
    /// `EHTM.generic_sets.A_Haeufle2014_standard`.
    pub shape: EhtmShape,
    /// `EHTM.activation.hatze_ActOpt2`.
    pub hatze: HatzeConstants,
    /// `EHTM.numerics.dt_s`, s.
    pub time_step_s: f64,
}

/// The muscle-independent EHTM card values (§1.1), under their JSON names.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EhtmShape {
    /// `dWdes`: width of the descending force-length limb.
    pub dw_des: f64,
    /// `nuCEdes`: exponent of the descending limb.
    pub nu_ce_des: f64,
    /// `dWasc`: width of the ascending limb.
    pub dw_asc: f64,
    /// `nuCEasc`: exponent of the ascending limb.
    pub nu_ce_asc: f64,
    /// `Arel0`: relative Hill constant a.
    pub a_rel0: f64,
    /// `Brel0_per_s`: relative Hill constant b, 1/s.
    pub b_rel0_per_s: f64,
    /// `Secc`: eccentric slope ratio.
    pub s_ecc: f64,
    /// `Fecc`: eccentric asymptotic force ratio.
    pub f_ecc: f64,
    /// `LPEE0`: parallel elastic rest length, in l_CE,opt.
    pub l_pee0: f64,
    /// `nuPEE`: parallel elastic exponent.
    pub nu_pee: f64,
    /// `FPEE`: parallel elastic reference force, in F_max.
    pub f_pee: f64,
    /// `dUSEEnll`: tendon strain at the end of the toe region.
    pub du_see_nll: f64,
    /// `dUSEEl`: tendon strain of the linear region per ΔF_SEE,0.
    pub du_see_l: f64,
    /// `dFSEE0_rel_Fmax`: ΔF_SEE,0 in F_max (of the card's F_max, §1.3).
    pub df_see0_rel_fmax: f64,
    /// `D_SE`: serial damping factor.
    pub d_se: f64,
    /// `R_SE`: serial damping at zero force, fraction of the maximum.
    pub r_se: f64,
}

impl EhtmShape {
    /// The tendon strain at the card's F_max: the toe region ends at ΔF_SEE,0 with strain
    /// ΔU_SEE,nll, and the linear region adds ΔU_SEE,l per ΔF_SEE,0, so
    /// `ΔU_SEE,nll + ΔU_SEE,l·(1/r − 1)` with `r = ΔF_SEE,0/F_max` (0.068 for set A, §1.1).
    pub fn tendon_strain_at_max_force(&self) -> f64 {
        self.du_see_nll + self.du_see_l * (1.0 / self.df_see0_rel_fmax - 1.0)
    }
}

/// Hatze's activation constants, ActOpt 2 (§1.2), under their JSON names.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HatzeConstants {
    /// `q0`: activation at zero calcium.
    pub q0: f64,
    /// `c_mol_per_l`: Hatze's calcium constant, mol/l.
    pub c_mol_per_l: f64,
    /// `eta_l_per_mol`: calcium sensitivity, l/mol.
    pub eta_l_per_mol: f64,
    /// `k`: length-dependence constant.
    pub k: f64,
    /// `m_per_s`: rate constant of the free calcium concentration, 1/s.
    pub m_per_s: f64,
}

/// VEXAT (umat43): the generic human set, the per-muscle velocity rule and the time step (§2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VexatSet {
    /// `VEXAT.generic_set`.
    pub generic: VexatGeneric,
    /// `VEXAT.per_muscle_rule.vceMax_lopt_per_s`: vceMax, lceOpt/s (§2.3).
    pub max_contraction_velocity_lo_per_s: f64,
    /// `VEXAT.generic_set.dt_s`, s.
    pub time_step_s: f64,
}

/// The `value`s of `VEXAT.generic_set` (§2.1), under their JSON names.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VexatGeneric {
    /// `tauAct_s`, s.
    pub tau_act_s: f64,
    /// `tauDeact_s`, s.
    pub tau_deact_s: f64,
    /// `useRgdTdn` (0 or 1) as a flag.
    pub use_rigid_tendon: bool,
    /// `etIso`: tendon strain at one fceOptIso.
    pub et_iso: f64,
    /// `dtN_s`: tendon damping, s.
    pub dt_n_s: f64,
    /// `scalePEE`.
    pub scale_pee: f64,
    /// `shiftPEE`, lceOpt.
    pub shift_pee: f64,
    /// `lambdaECM`.
    pub lambda_ecm: f64,
    /// `lPevkPtN` (Q).
    pub l_pevk_pt_n: f64,
    /// `lceHNLb1A`, lceOpt.
    pub lce_hn_lb1a: f64,
    /// `act1AHN`.
    pub act1_ahn: f64,
    /// `beta1AHN_s`, s.
    pub beta1_ahn_s: f64,
    /// `beta1PHN_s`, s.
    pub beta1_phn_s: f64,
    /// `kxOptIsoN`, fceOptIso per lceOpt.
    pub kx_opt_iso_n: f64,
    /// `dxOptIsoN_s`, s.
    pub dx_opt_iso_n_s: f64,
    /// `gainTrack_per_s2`, 1/s².
    pub gain_track_per_s2: f64,
    /// `actTrack`.
    pub act_track: f64,
    /// `taudvsdt_s2`, s².
    pub taudvsdt_s2: f64,
    /// `dvsBeta`.
    pub dvs_beta: f64,
    /// `betaNumN_s`, s.
    pub beta_num_n_s: f64,
    /// `ctrlType` (0 to 3).
    pub ctrl_type: u8,
}

/// MAT_156: the per-muscle constants, the curve set and the activation filter (§3).
#[derive(Debug, Clone, PartialEq)]
pub struct Mat156Set {
    /// `MAT_156.per_muscle_rule.SFR`.
    pub strain_rate_scale_factor: f64,
    /// `MAT_156.per_muscle_rule.DMP` (× section area 1: N·s).
    pub damping: f64,
    /// `MAT_156.curve_sets.VEXAT_human_derived.SVS`: (λ, multiplier) points.
    pub active_force_length: Vec<[f64; 2]>,
    /// `…SSP`: (λ, multiplier) points.
    pub passive_force_length: Vec<[f64; 2]>,
    /// `…SVR`: (normalised strain rate, multiplier) points.
    pub force_velocity: Vec<[f64; 2]>,
    /// `MAT_156.activation_filter.VIVA_plus`.
    pub activation_filter: ActivationFilter,
}

/// The two-stage activation filter's time constants (§3.2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActivationFilter {
    /// `tau_e_s`: excitation time constant, s.
    pub tau_e_s: f64,
    /// `tau_a_rise_s`: activation rise time constant, s.
    pub tau_a_rise_s: f64,
    /// `tau_a_fall_s`: activation fall time constant, s.
    pub tau_a_fall_s: f64,
}

/// The per-muscle rules the generator implements: (JSON path, rule text).
pub const RULES: &[(&str, &str)] = &[
    ("EHTM.per_muscle_rule.Fmax_card.rule", "Fmax*cos(alpha)"),
    ("EHTM.per_muscle_rule.lCEopt.rule", "l_opt*cos(alpha)"),
    ("EHTM.per_muscle_rule.lSEE0.rule", "l_ts"),
    ("EHTM.per_muscle_rule.dFSEE0_N.rule", "0.4*Fmax_card"),
    ("VEXAT.per_muscle_rule.fceOptIso", "Fmax"),
    ("VEXAT.per_muscle_rule.lceOpt", "l_opt"),
    ("VEXAT.per_muscle_rule.alphaOptD", "alpha*180/pi"),
    ("VEXAT.per_muscle_rule.ltSlk", "l_ts"),
    (
        "MAT_156.per_muscle_rule.PIS_N",
        "Fmax*cos(alpha) (section area 1)",
    ),
    ("MAT_156.per_muscle_rule.l_ref", "l_opt*cos(alpha)"),
    (
        "MAT_156.per_muscle_rule.stretch",
        "lambda = (L_path - l_ts)/(l_opt*cos(alpha)): tendon rigid at l_ts",
    ),
];

/// Reading context: the file (for messages) and the parsed root.
struct Reader<'a> {
    file: &'a Path,
    root: &'a Value,
}

impl Reader<'_> {
    fn error(&self, path: &str, message: impl std::fmt::Display) -> SheetError {
        field_error(self.file, path, message)
    }

    /// The value at the dotted `path`; a missing key is reported at its full path.
    fn value(&self, path: &str) -> Result<&Value, SheetError> {
        let mut value = self.root;
        let mut walked = String::new();
        for key in path.split('.') {
            if !walked.is_empty() {
                walked.push('.');
            }
            walked.push_str(key);
            value = match value {
                Value::Object(map) => map
                    .get(key)
                    .ok_or_else(|| self.error(&walked, "missing field"))?,
                _ => return Err(self.error(&walked, "missing field (its parent is no object)")),
            };
        }
        Ok(value)
    }

    fn number(&self, path: &str) -> Result<f64, SheetError> {
        let value = self.value(path)?;
        value
            .as_f64()
            .ok_or_else(|| self.error(path, format!("expected a number, found {value}")))
    }

    /// A number that must equal `expected` because the implementation fixes it.
    fn fixed(&self, path: &str, expected: f64, why: &str) -> Result<(), SheetError> {
        let value = self.number(path)?;
        if value == expected {
            Ok(())
        } else {
            Err(self.error(path, format!("is {value}; {why} (expected {expected})")))
        }
    }

    /// A whole number within `0..=max`.
    fn whole(&self, path: &str, max: u8) -> Result<u8, SheetError> {
        let value = self.number(path)?;
        if value.fract() == 0.0 && (0.0..=f64::from(max)).contains(&value) {
            Ok(value as u8)
        } else {
            Err(self.error(
                path,
                format!("is {value}; expected a whole number in [0, {max}]"),
            ))
        }
    }

    fn rule(&self, path: &str, expected: &str) -> Result<(), SheetError> {
        let value = self.value(path)?;
        match value.as_str() {
            Some(rule) if rule == expected => Ok(()),
            _ => Err(self.error(
                path,
                format!("rule is {value}; this generator implements \"{expected}\""),
            )),
        }
    }

    /// A curve: at least two `[x, y]` pairs with non-decreasing `x`.
    fn points(&self, path: &str) -> Result<Vec<[f64; 2]>, SheetError> {
        let value = self.value(path)?;
        let points: Vec<[f64; 2]> =
            serde_json::from_value(value.clone()).map_err(|source| SheetError::Shape {
                file: self.file.to_path_buf(),
                path: path.to_string(),
                expected: Some("[x, y] pairs of numbers"),
                source,
            })?;
        if points.len() < 2 {
            return Err(self.error(path, format!("{} points, need at least 2", points.len())));
        }
        for i in 1..points.len() {
            if points[i][0] < points[i - 1][0] {
                return Err(self.error(
                    &format!("{path}[{i}]"),
                    format!(
                        "abscissa {} below the previous {}",
                        points[i][0],
                        points[i - 1][0]
                    ),
                ));
            }
        }
        Ok(points)
    }
}

impl ParamsSheet {
    /// Reads and checks the parameter sheet at `file`.
    pub fn load(file: &Path) -> Result<ParamsSheet, SheetError> {
        ParamsSheet::from_json_str(&read_text(file)?, file)
    }

    /// Parses and checks parameter-sheet text; `file` names the source in error messages.
    pub fn from_json_str(text: &str, file: &Path) -> Result<ParamsSheet, SheetError> {
        let root: Value = serde_json::from_str(text).map_err(|source| SheetError::Json {
            file: file.to_path_buf(),
            source,
        })?;
        let r = Reader { file, root: &root };
        for (path, rule) in RULES {
            r.rule(path, rule)?;
        }
        Ok(ParamsSheet {
            max_contraction_velocity_lo_per_s: r.number("muscle_inputs.v_max_lopt_per_s")?,
            ehtm: read_ehtm(&r)?,
            vexat: read_vexat(&r)?,
            mat156: read_mat156(&r)?,
        })
    }
}

fn read_ehtm(r: &Reader) -> Result<EhtmSet, SheetError> {
    let set = format!("EHTM.generic_sets.{EHTM_SET}");
    let n = |key: &str| r.number(&format!("{set}.{key}"));
    r.fixed(
        &format!("{set}.damping_method"),
        3.0,
        "the EHTM implementation has force-dependent serial damping (method 3) only",
    )?;
    let shape = EhtmShape {
        dw_des: n("dWdes")?,
        nu_ce_des: n("nuCEdes")?,
        dw_asc: n("dWasc")?,
        nu_ce_asc: n("nuCEasc")?,
        a_rel0: n("Arel0")?,
        b_rel0_per_s: n("Brel0_per_s")?,
        s_ecc: n("Secc")?,
        f_ecc: n("Fecc")?,
        l_pee0: n("LPEE0")?,
        nu_pee: n("nuPEE")?,
        f_pee: n("FPEE")?,
        du_see_nll: n("dUSEEnll")?,
        du_see_l: n("dUSEEl")?,
        df_see0_rel_fmax: n("dFSEE0_rel_Fmax")?,
        d_se: n("D_SE")?,
        r_se: n("R_SE")?,
    };
    let law = format!("EHTM.activation.{EHTM_ACTIVATION}");
    let a = |key: &str| r.number(&format!("{law}.{key}"));
    r.fixed(
        &format!("{law}.nu_exponent"),
        3.0,
        "the EHTM implementation's Hatze law has the exponent 3",
    )?;
    let hatze = HatzeConstants {
        q0: a("q0")?,
        c_mol_per_l: a("c_mol_per_l")?,
        eta_l_per_mol: a("eta_l_per_mol")?,
        k: a("k")?,
        m_per_s: a("m_per_s")?,
    };
    Ok(EhtmSet {
        shape,
        hatze,
        time_step_s: r.number("EHTM.numerics.dt_s")?,
    })
}

fn read_vexat(r: &Reader) -> Result<VexatSet, SheetError> {
    let v = |key: &str| r.number(&format!("VEXAT.generic_set.{key}.value"));
    r.fixed(
        "VEXAT.generic_set.aniType.value",
        0.0,
        "the parameter files use the human curve set (aniType 0)",
    )?;
    let generic = VexatGeneric {
        tau_act_s: v("tauAct_s")?,
        tau_deact_s: v("tauDeact_s")?,
        use_rigid_tendon: r.whole("VEXAT.generic_set.useRgdTdn.value", 1)? == 1,
        et_iso: v("etIso")?,
        dt_n_s: v("dtN_s")?,
        scale_pee: v("scalePEE")?,
        shift_pee: v("shiftPEE")?,
        lambda_ecm: v("lambdaECM")?,
        l_pevk_pt_n: v("lPevkPtN")?,
        lce_hn_lb1a: v("lceHNLb1A")?,
        act1_ahn: v("act1AHN")?,
        beta1_ahn_s: v("beta1AHN_s")?,
        beta1_phn_s: v("beta1PHN_s")?,
        kx_opt_iso_n: v("kxOptIsoN")?,
        dx_opt_iso_n_s: v("dxOptIsoN_s")?,
        gain_track_per_s2: v("gainTrack_per_s2")?,
        act_track: v("actTrack")?,
        taudvsdt_s2: v("taudvsdt_s2")?,
        dvs_beta: v("dvsBeta")?,
        beta_num_n_s: v("betaNumN_s")?,
        ctrl_type: r.whole("VEXAT.generic_set.ctrlType.value", 3)?,
    };
    Ok(VexatSet {
        generic,
        max_contraction_velocity_lo_per_s: r.number("VEXAT.per_muscle_rule.vceMax_lopt_per_s")?,
        time_step_s: r.number("VEXAT.generic_set.dt_s")?,
    })
}

fn read_mat156(r: &Reader) -> Result<Mat156Set, SheetError> {
    let curves = format!("MAT_156.curve_sets.{MAT156_CURVES}");
    let filter = format!("MAT_156.activation_filter.{MAT156_FILTER}");
    let f = |key: &str| r.number(&format!("{filter}.{key}"));
    Ok(Mat156Set {
        strain_rate_scale_factor: r.number("MAT_156.per_muscle_rule.SFR")?,
        damping: r.number("MAT_156.per_muscle_rule.DMP")?,
        active_force_length: r.points(&format!("{curves}.SVS"))?,
        passive_force_length: r.points(&format!("{curves}.SSP"))?,
        force_velocity: r.points(&format!("{curves}.SVR"))?,
        activation_filter: ActivationFilter {
            tau_e_s: f("tau_e_s")?,
            tau_a_rise_s: f("tau_a_rise_s")?,
            tau_a_fall_s: f("tau_a_fall_s")?,
        },
    })
}
