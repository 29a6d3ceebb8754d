//! The text of one muscle's parameter file (`models/human/<muscle>.toml`): `[mat156]`,
//! `[ehtm]` and `[vexat]` tables in the layout the `muscle` crate's readers accept, every value
//! preceded by a comment naming its source.
//!
//! Sources are cited as `§n.m` (a section of `human_muscle_params.md`), `JSON a.b.c` (a key of
//! `human_muscle_params.json`) and `sheet <field>` (the muscle's field in `human_body.json`).
//! Where the human set has no value for a field a reader requires, the comment starts with
//! `choice:` and says what was chosen and why.

use crate::model_params::HumanMuscle;
use crate::params_sheet::{EHTM_ACTIVATION, EHTM_SET, MAT156_CURVES, MAT156_FILTER, ParamsSheet};

/// MAT_156's time step (s). The human sheet gives none for MAT_156; this is the benchmark
/// decks' `dtInt` for MAT_156 (`ehtm_mat156.md` §1).
pub const MAT156_TIME_STEP_S: f64 = 1e-4;

/// The VEXAT curve file, relative to the parameter file.
pub const VEXAT_CURVE_FILE: &str = "../vexat/curves_human.toml";

/// A number as TOML writes it: the shortest text that reads back as the same `f64`, always
/// with a decimal point or exponent so that it is a TOML float.
pub fn toml_number(x: f64) -> String {
    let text = format!("{x}");
    if text.contains(['.', 'e', 'E', 'i', 'N']) {
        text
    } else {
        format!("{text}.0")
    }
}

/// `x` to six decimals, for comments.
fn rounded(x: f64) -> f64 {
    (x * 1e6).round() / 1e6
}

/// A TOML document written line by line.
struct Document {
    text: String,
}

impl Document {
    fn comment(&mut self, line: &str) {
        if line.is_empty() {
            self.text.push_str("#\n");
        } else {
            self.text.push_str(&format!("# {line}\n"));
        }
    }

    fn blank(&mut self) {
        self.text.push('\n');
    }

    fn table(&mut self, name: &str, comments: &[&str]) {
        self.blank();
        for line in comments {
            self.comment(line);
        }
        self.text.push_str(&format!("[{name}]\n"));
    }

    fn number(&mut self, key: &str, value: f64, comment: &str) {
        self.comment(comment);
        self.text
            .push_str(&format!("{key} = {}\n", toml_number(value)));
    }

    fn string(&mut self, key: &str, value: &str, comment: Option<&str>) {
        if let Some(comment) = comment {
            self.comment(comment);
        }
        let escaped = value.replace('\\', "\\\\").replace('"', "\\\"");
        self.text.push_str(&format!("{key} = \"{escaped}\"\n"));
    }

    fn integer(&mut self, key: &str, value: u32, comment: &str) {
        self.comment(comment);
        self.text.push_str(&format!("{key} = {value}\n"));
    }

    fn boolean(&mut self, key: &str, value: bool, comment: &str) {
        self.comment(comment);
        self.text.push_str(&format!("{key} = {value}\n"));
    }

    /// A number array, four values a line.
    fn array(&mut self, key: &str, values: impl Iterator<Item = f64>) {
        self.text.push_str(&format!("{key} = [\n"));
        let values: Vec<String> = values.map(toml_number).collect();
        for line in values.chunks(4) {
            self.text.push_str(&format!("  {},\n", line.join(", ")));
        }
        self.text.push_str("]\n");
    }

    fn curve(&mut self, source: &str, keys: [&str; 2], points: &[[f64; 2]]) {
        self.string("source", source, None);
        self.array(keys[0], points.iter().map(|p| p[0]));
        self.array(keys[1], points.iter().map(|p| p[1]));
    }
}

/// The text of `muscle`'s parameter file: `header` lines (without comment markers) first, then
/// the top-level keys and the three model tables, with the generic values of `params`.
pub fn parameter_file_text(
    muscle: &HumanMuscle,
    params: &ParamsSheet,
    header: &[String],
) -> String {
    let mut doc = Document {
        text: String::new(),
    };
    for line in header {
        doc.comment(line);
    }
    let sides = muscle.sheet_names.join(", ");
    doc.comment("");
    doc.comment(&format!(
        "Human {} ({sides}: same architecture, one file; {}) of human_body.json: Fmax {} N,",
        muscle.name, muscle.group, muscle.max_isometric_force_n
    ));
    doc.comment(&format!(
        "l_opt {} m, l_ts {} m, alpha {} rad; reference path length {} m (every joint angle 0).",
        muscle.optimal_fibre_length_m,
        muscle.tendon_slack_length_m,
        muscle.pennation_angle_at_optimal_rad,
        muscle.reference_pose_path_length_m
    ));
    doc.comment(
        "Generic human values and per-muscle rules: the default [C] choices of human_muscle_params.md.",
    );
    doc.comment(
        "Sources: §n = section of human_muscle_params.md, JSON = key of human_muscle_params.json,",
    );
    doc.comment(
        "sheet = the muscle's field in human_body.json; `choice:` marks a value the human set does",
    );
    doc.comment(
        "not give. Units are SI (m, N, s) unless a key says otherwise. No value here is a fit to",
    );
    doc.comment("human data (§5.6).");
    doc.string(
        "description",
        &format!(
            "Human {} ({sides}) of human_body.json, generic human parameters of human_muscle_params.md",
            muscle.name
        ),
        None,
    );
    doc.string("variant", &muscle.name, None);
    write_mat156(&mut doc, muscle, params);
    write_ehtm(&mut doc, muscle, params);
    write_vexat(&mut doc, muscle, params);
    doc.text
}

fn write_mat156(doc: &mut Document, muscle: &HumanMuscle, params: &ParamsSheet) {
    let p = &params.mat156;
    let m = muscle;
    let right = &m.sheet_names[0];
    doc.table(
        "mat156",
        &[
            "LS-DYNA *MAT_156 (*MAT_MUSCLE): ehtm_mat156.md Part A; human_muscle_params.md §3. The",
            "tendon is rigid at l_ts and the curves are used in fibre units along the tendon (§3.3).",
        ],
    );
    doc.string(
        "source",
        &format!(
            "human_muscle_params.json MAT_156: per_muscle_rule, curve_sets.{MAT156_CURVES}, \
             activation_filter.{MAT156_FILTER} (human_muscle_params.md §3); architecture of \
             {right} in human_body.json"
        ),
        None,
    );
    doc.number(
        "optimal_length_along_tendon_m",
        m.optimal_length_along_tendon_m(),
        &format!(
            "l_ref = l_opt*cos(alpha) = {} m * cos({}) (§3.3; JSON MAT_156.per_muscle_rule.l_ref)",
            m.optimal_fibre_length_m, m.pennation_angle_at_optimal_rad
        ),
    );
    doc.number(
        "peak_isometric_force_n",
        m.force_along_tendon_n(),
        &format!(
            "PIS = Fmax*cos(alpha) = {} N * cos({}), section area 1 (§3.3; JSON MAT_156.per_muscle_rule.PIS_N)",
            m.max_isometric_force_n, m.pennation_angle_at_optimal_rad
        ),
    );
    doc.number(
        "maximum_strain_rate_per_s",
        params.max_contraction_velocity_lo_per_s,
        "SRM = v_max = 10 l_ref/s along the tendon (§3.3; JSON muscle_inputs.v_max_lopt_per_s, MAT_156.per_muscle_rule.SRM_per_s)",
    );
    doc.number(
        "strain_rate_scale_factor",
        p.strain_rate_scale_factor,
        "SFR (§3.3; JSON MAT_156.per_muscle_rule.SFR)",
    );
    doc.number(
        "damping_n_s",
        p.damping,
        "DMP x section area 1 (§3.3; JSON MAT_156.per_muscle_rule.DMP)",
    );
    doc.number(
        "rigid_tendon_length_m",
        m.tendon_slack_length_m,
        "l_ts, sheet tendon_slack_length_m: lambda = (L_path - l_ts)/(l_opt*cos(alpha)) (§3.3; JSON MAT_156.per_muscle_rule.stretch)",
    );
    doc.number(
        "initial_path_length_m",
        m.reference_pose_path_length_m,
        &format!(
            "choice: sheet reference_pose_path_length_m (every joint angle 0); lambda there = {:.4}",
            m.mat156_stretch(m.reference_pose_path_length_m)
        ),
    );
    doc.number(
        "reference_time_step_s",
        MAT156_TIME_STEP_S,
        "choice: the benchmark's MAT_156 step, dtInt (ehtm_mat156.md §1); the human set gives none for MAT_156",
    );

    let f = &p.activation_filter;
    let path = format!("JSON MAT_156.activation_filter.{MAT156_FILTER}");
    doc.table(
        "mat156.activation_filter",
        &["ALM: the VIVA+ card's two-stage filter ode28990210(e, 35, 10, 40) ms (§3.2, ehtm_mat156.md A.5)"],
    );
    doc.number(
        "excitation_time_constant_s",
        f.tau_e_s,
        &format!("tau_e (§3.2; {path}.tau_e_s)"),
    );
    doc.number(
        "activation_rise_time_constant_s",
        f.tau_a_rise_s,
        &format!("tau_a rise (§3.2; {path}.tau_a_rise_s)"),
    );
    doc.number(
        "activation_fall_time_constant_s",
        f.tau_a_fall_s,
        &format!("tau_a fall (§3.2; {path}.tau_a_fall_s)"),
    );

    let curves = format!("MAT_156.curve_sets.{MAT156_CURVES}");
    doc.table(
        "mat156.active_force_length",
        &["SVS: umat43 human f^L at lambda, linear interpolation (§3.1 item 1)"],
    );
    doc.curve(
        &format!("human_muscle_params.json {curves}.SVS"),
        ["stretch_ratio", "multiplier"],
        &p.active_force_length,
    );
    doc.table(
        "mat156.passive_force_length",
        &["SSP: the total human VEXAT passive curve (ECM and titin, Q 0.5) at lambda (§3.1 item 1, §2.3)"],
    );
    doc.curve(
        &format!("human_muscle_params.json {curves}.SSP"),
        ["stretch_ratio", "multiplier"],
        &p.passive_force_length,
    );
    doc.table(
        "mat156.force_velocity",
        &["SVR: umat43 human f^V at the normalized strain rate -1...1; negative = shortening (§3.1 item 1)"],
    );
    doc.curve(
        &format!("human_muscle_params.json {curves}.SVR"),
        ["normalized_strain_rate", "multiplier"],
        &p.force_velocity,
    );
}

fn write_ehtm(doc: &mut Document, muscle: &HumanMuscle, params: &ParamsSheet) {
    let m = muscle;
    let s = &params.ehtm.shape;
    let right = &m.sheet_names[0];
    let set = format!("JSON EHTM.generic_sets.{EHTM_SET}");
    let generic = |key: &str, what: &str| format!("{what} (§1.1, set A; {set}.{key})");
    let strain = rounded(s.tendon_strain_at_max_force());
    doc.table(
        "ehtm",
        &[
            "EHTM, LS-DYNA user material 41, force-dependent serial damping: ehtm_mat156.md Part B;",
            "human_muscle_params.md §1. Generic set A (Haeufle et al. 2014 standard parameters); EHTM",
            "has no pennation, so force and optimal length are along the tendon (§1.3).",
        ],
    );
    doc.string(
        "source",
        &format!(
            "human_muscle_params.json EHTM: generic_sets.{EHTM_SET}, activation.{EHTM_ACTIVATION}, \
             numerics, per_muscle_rule (human_muscle_params.md §1); architecture of {right} in \
             human_body.json"
        ),
        None,
    );
    doc.number(
        "maximum_isometric_force_along_tendon_n",
        m.force_along_tendon_n(),
        &format!(
            "Fmax, cm(9) = Fmax*cos(alpha) = {} N * cos({}) (§1.3; JSON EHTM.per_muscle_rule.Fmax_card)",
            m.max_isometric_force_n, m.pennation_angle_at_optimal_rad
        ),
    );
    doc.number(
        "optimal_fibre_length_along_tendon_m",
        m.optimal_length_along_tendon_m(),
        &format!(
            "lCEopt, cm(10) = l_opt*cos(alpha) = {} m * cos({}) (§1.3; JSON EHTM.per_muscle_rule.lCEopt)",
            m.optimal_fibre_length_m, m.pennation_angle_at_optimal_rad
        ),
    );
    doc.number(
        "force_length_descending_width",
        s.dw_des,
        &generic("dWdes", "dWdes, cm(11)"),
    );
    doc.number(
        "force_length_descending_exponent",
        s.nu_ce_des,
        &generic("nuCEdes", "nuCEdes, cm(12)"),
    );
    doc.number(
        "force_length_ascending_width",
        s.dw_asc,
        &generic("dWasc", "dWasc, cm(13)"),
    );
    doc.number(
        "force_length_ascending_exponent",
        s.nu_ce_asc,
        &generic("nuCEasc", "nuCEasc, cm(14)"),
    );
    doc.number(
        "relative_hill_constant_a",
        s.a_rel0,
        &generic("Arel0", "Arel0, cm(15)"),
    );
    doc.number(
        "relative_hill_constant_b_per_s",
        s.b_rel0_per_s,
        &generic(
            "Brel0_per_s",
            &format!(
                "Brel0, cm(16), 1/s; v_max = Brel0/Arel0 = {} lCEopt/s",
                rounded(s.b_rel0_per_s / s.a_rel0)
            ),
        ),
    );
    doc.number(
        "eccentric_slope_ratio",
        s.s_ecc,
        &generic("Secc", "Secc, cm(17)"),
    );
    doc.number(
        "eccentric_asymptotic_force_ratio",
        s.f_ecc,
        &generic("Fecc", "Fecc, cm(18)"),
    );
    doc.number(
        "parallel_elastic_rest_length_normalized",
        s.l_pee0,
        &generic("LPEE0", "LPEE0, cm(19), times lCEopt"),
    );
    doc.number(
        "parallel_elastic_exponent",
        s.nu_pee,
        &generic("nuPEE", "nuPEE, cm(20)"),
    );
    doc.number(
        "parallel_elastic_reference_force_normalized",
        s.f_pee,
        &generic("FPEE", "FPEE, cm(21), times Fmax"),
    );
    doc.number(
        "tendon_slack_length_m",
        m.tendon_slack_length_m,
        "lSEE0, cm(22) = l_ts, sheet tendon_slack_length_m (§1.3; JSON EHTM.per_muscle_rule.lSEE0)",
    );
    doc.number(
        "tendon_transition_strain",
        s.du_see_nll,
        &generic("dUSEEnll", "dUSEEnll, cm(23)"),
    );
    doc.number(
        "tendon_linear_strain_per_transition_force",
        s.du_see_l,
        &generic(
            "dUSEEl",
            &format!("dUSEEl, cm(24); tendon strain at Fmax {strain}, not VEXAT's etIso: §4"),
        ),
    );
    doc.number(
        "tendon_transition_force_n",
        s.df_see0_rel_fmax * m.force_along_tendon_n(),
        &format!(
            "dFSEE0, cm(25) = {} * Fmax_card (§1.1, §1.3; {set}.dFSEE0_rel_Fmax, JSON EHTM.per_muscle_rule.dFSEE0_N)",
            s.df_see0_rel_fmax
        ),
    );
    doc.number(
        "serial_damping_factor",
        s.d_se,
        &generic(
            "D_SE",
            "D_SE, cm(27); cm(26) damping_method = 3, force-dependent serial damping",
        ),
    );
    doc.number(
        "serial_damping_minimum_ratio",
        s.r_se,
        &generic("R_SE", "R_SE, cm(28)"),
    );
    doc.number(
        "initial_path_length_m",
        m.reference_pose_path_length_m,
        "choice: sheet reference_pose_path_length_m (every joint angle 0); initial l_CE by static equilibrium (§1.3, ehtm_mat156.md B.9)",
    );
    doc.number(
        "reference_time_step_s",
        params.ehtm.time_step_s,
        "dt, the benchmark value, kept for fibres down to ~0.04 m (§1.3; JSON EHTM.numerics.dt_s)",
    );
    doc.string(
        "activation_dynamics",
        "hatze",
        Some(&format!(
            "ActOpt, cm(1) = 2: Hatze's law, the default (§1.2; JSON EHTM.activation.{EHTM_ACTIVATION})"
        )),
    );

    let h = &params.ehtm.hatze;
    let law = format!("JSON EHTM.activation.{EHTM_ACTIVATION}");
    doc.table(
        "ehtm.activation",
        &[
            "Constants of ActOpt = 2, after Kistemaker 2006 (§1.2). The exponent nu = 3 (JSON",
            "nu_exponent) is built into the law (ehtm_mat156.md B.10) and has no key.",
        ],
    );
    doc.number(
        "minimum_activation",
        h.q0,
        &format!("q0, cm(3) (§1.2; {law}.q0)"),
    );
    doc.number(
        "calcium_scale_mol_per_l",
        h.c_mol_per_l,
        &format!("c, cm(4), mol/l (§1.2; {law}.c_mol_per_l)"),
    );
    doc.number(
        "calcium_sensitivity_l_per_mol",
        h.eta_l_per_mol,
        &format!("eta, cm(5), l/mol (§1.2; {law}.eta_l_per_mol)"),
    );
    doc.number(
        "length_dependence_constant",
        h.k,
        &format!("k, cm(6) (§1.2; {law}.k)"),
    );
    doc.number(
        "calcium_rate_constant_per_s",
        h.m_per_s,
        &format!("m, cm(7), 1/s (§1.2; {law}.m_per_s)"),
    );
}

fn write_vexat(doc: &mut Document, muscle: &HumanMuscle, params: &ParamsSheet) {
    let m = muscle;
    let g = &params.vexat.generic;
    let right = &m.sheet_names[0];
    let generic = |cm: &str, key: &str, what: &str| {
        format!("{cm} {what} (§2.1, generic human set; JSON VEXAT.generic_set.{key})")
    };
    let ehtm_strain = rounded(params.ehtm.shape.tendon_strain_at_max_force());
    doc.table(
        "vexat",
        &[
            "VEXAT, LS-DYNA user material 43 (umat43), human curves (aniType 0): vexat.md;",
            "human_muscle_params.md §2. cm(i) is the i-th value of the 34-entry card (vexat.md §2.4).",
            "VEXAT takes the fibre values and the pennation itself (§2.3).",
        ],
    );
    doc.string(
        "source",
        &format!(
            "human_muscle_params.json VEXAT: generic_set, per_muscle_rule (human_muscle_params.md \
             §2); architecture of {right} in human_body.json"
        ),
        None,
    );
    doc.string(
        "curve_file",
        VEXAT_CURVE_FILE,
        Some("the curve set of aniType = 0, relative to this file (vexat.md §3)"),
    );
    doc.string(
        "animal",
        "human",
        Some("cm(28) aniType = 0: human sarcomere geometry and curves (§2.1; JSON VEXAT.generic_set.aniType)"),
    );
    doc.number(
        "initial_path_length_m",
        m.reference_pose_path_length_m,
        "choice: sheet reference_pose_path_length_m (every joint angle 0)",
    );
    doc.number(
        "reference_time_step_s",
        params.vexat.time_step_s,
        "dt, the benchmark's step (JSON VEXAT.generic_set.dt_s)",
    );
    doc.number(
        "default_excitation",
        0.0,
        "choice: cm(2) exDefault = 0, the cat card literal (the human set has none): a relaxed start",
    );
    doc.number(
        "control_onset_time_s",
        0.0,
        "choice: cm(32) ctlOnTime = 0, the cat card literal (the human set has none): the control applies from t > 0",
    );
    doc.number(
        "activation_time_constant_s",
        g.tau_act_s,
        &generic("cm(3)", "tauAct_s", "tauAct"),
    );
    doc.number(
        "deactivation_time_constant_s",
        g.tau_deact_s,
        &generic("cm(4)", "tauDeact_s", "tauDeact"),
    );
    doc.number(
        "max_isometric_force_n",
        m.max_isometric_force_n,
        "cm(5) fceOptIso = Fmax, sheet max_isometric_force_N (§2.3; JSON VEXAT.per_muscle_rule.fceOptIso)",
    );
    doc.number(
        "optimal_fibre_length_m",
        m.optimal_fibre_length_m,
        "cm(6) lceOpt = l_opt, sheet key optimal_fiber_length_m (§2.3; JSON VEXAT.per_muscle_rule.lceOpt)",
    );
    doc.number(
        "optimal_pennation_angle_deg",
        m.pennation_angle_deg(),
        &format!(
            "cm(7) alphaOptD = alpha*180/pi, alpha = {} rad, sheet pennation_angle_at_optimal_rad (§2.3; JSON VEXAT.per_muscle_rule.alphaOptD)",
            m.pennation_angle_at_optimal_rad
        ),
    );
    doc.boolean(
        "rigid_tendon",
        g.use_rigid_tendon,
        &generic(
            "cm(8)",
            "useRgdTdn",
            if g.use_rigid_tendon {
                "useRgdTdn = 1: rigid tendon"
            } else {
                "useRgdTdn = 0: elastic tendon"
            },
        ),
    );
    doc.number(
        "tendon_slack_length_m",
        m.tendon_slack_length_m,
        "cm(9) ltSlk = l_ts, sheet tendon_slack_length_m (§2.3; JSON VEXAT.per_muscle_rule.ltSlk)",
    );
    doc.number(
        "tendon_strain_at_isometric_force",
        g.et_iso,
        &generic(
            "cm(10)",
            "etIso",
            &format!(
                "etIso, VEX human soleus (Magnusson 2001 fit); EHTM set A gives {ehtm_strain} at Fmax, each model keeps its own (§4)"
            ),
        ),
    );
    doc.number(
        "tendon_damping_s",
        g.dt_n_s,
        &generic("cm(11)", "dtN_s", "dtN, s"),
    );
    doc.number(
        "passive_force_scale",
        g.scale_pee,
        &generic("cm(12)", "scalePEE", "scalePEE"),
    );
    doc.number(
        "passive_length_shift_norm",
        g.shift_pee,
        &generic("cm(13)", "shiftPEE", "shiftPEE, [C] no human fit exists"),
    );
    doc.number(
        "ecm_force_fraction",
        g.lambda_ecm,
        &generic("cm(14)", "lambdaECM", "lambdaECM"),
    );
    doc.number(
        "titin_bond_location_in_pevk",
        g.l_pevk_pt_n,
        &generic("cm(15)", "lPevkPtN", "lPevkPtN (Q)"),
    );
    doc.number(
        "titin_bond_min_half_ce_length_norm",
        g.lce_hn_lb1a,
        &generic(
            "cm(16)",
            "lceHNLb1A",
            "lceHNLb1A, VIVA SCM card literal (derivation unverified)",
        ),
    );
    doc.number(
        "titin_bond_activation_threshold",
        g.act1_ahn,
        &generic("cm(17)", "act1AHN", "act1AHN"),
    );
    doc.number(
        "titin_active_damping_s",
        g.beta1_ahn_s,
        &generic("cm(18)", "beta1AHN_s", "beta1AHN, s"),
    );
    doc.number(
        "titin_passive_damping_s",
        g.beta1_phn_s,
        &generic(
            "cm(19)",
            "beta1PHN_s",
            "beta1PHN, s, [C] the cat card literal",
        ),
    );
    doc.number(
        "crossbridge_stiffness_nn",
        g.kx_opt_iso_n,
        &generic("cm(20)", "kxOptIsoN", "kxOptIsoN, fceOptIso per lceOpt"),
    );
    doc.number(
        "crossbridge_damping_s",
        g.dx_opt_iso_n_s,
        &generic("cm(21)", "dxOptIsoN_s", "dxOptIsoN, s"),
    );
    doc.number(
        "tracking_gain_per_s2",
        g.gain_track_per_s2,
        &generic("cm(22)", "gainTrack_per_s2", "gainTrack, 1/s^2"),
    );
    doc.number(
        "tracking_activation_scale",
        g.act_track,
        &generic("cm(23)", "actTrack", "actTrack"),
    );
    doc.number(
        "max_contraction_velocity_per_s",
        params.vexat.max_contraction_velocity_lo_per_s,
        "cm(24) vceMax, lceOpt/s (§2.1, §2.3; JSON VEXAT.per_muscle_rule.vceMax_lopt_per_s)",
    );
    doc.number(
        "hill_tracking_time_constant_s2",
        g.taudvsdt_s2,
        &generic("cm(25)", "taudvsdt_s2", "taudvsdt, s^2"),
    );
    doc.number(
        "attachment_damping_per_s2",
        g.dvs_beta,
        &generic("cm(26)", "dvsBeta", "dvsBeta"),
    );
    doc.number(
        "numerical_damping_s",
        g.beta_num_n_s,
        &generic("cm(27)", "betaNumN_s", "dtNumN, s"),
    );

    doc.table(
        "vexat.card_only",
        &[
            "Card values outside the model's equations: the deck's input routing and output (not used),",
            "and the delay and threshold of the reflex of ctrlType 3 (control mode umat43-reflex).",
            "The human set gives only ctrlType.",
        ],
    );
    doc.integer(
        "stimulus_curve_id",
        0,
        "choice: cm(1) stimId = 0, no load curve: there is no LS-DYNA deck, the control comes with each input",
    );
    doc.integer(
        "control_type",
        u32::from(g.ctrl_type),
        &generic(
            "cm(29)",
            "ctrlType",
            "ctrlType (0 excitation, 1 activation, 2 force, 3 reflex), [C]; here the kind of Control decides",
        ),
    );
    doc.number(
        "reflex_delay_s",
        0.025,
        "choice: cm(30) ctlDelay, the cat card literal (ctrlType 3 only: umat43-reflex)",
    );
    doc.number(
        "reflex_threshold",
        0.075,
        "choice: cm(31) ctlThrsh, the cat card literal (ctrlType 3 only: umat43-reflex)",
    );
    doc.integer(
        "output_level",
        0,
        "choice: cm(33) output = 0, no musout file",
    );
    doc.number(
        "output_interval_s",
        0.01,
        "choice: cm(34) dtout, the cat parameter file's dtOut (unused with output 0)",
    );
}
