//! One dynamics call of `umat43` (`vexat.md` §4), in the order and with the association of the
//! Fortran: control signals, kinematics, element forces, the closed-form CE–tendon force
//! balance, the output force, and the five state derivatives.
//!
//! Everything here is a pure function of the parameters, the states and the inputs; the
//! stepping (when to initialise, the Euler update) lives in [`super::model`].

use super::derived::{
    BOND_ACTIVATION_SWITCH_WIDTH, BOND_FORCE_SWITCH_WIDTH, BOND_LENGTH_SWITCH_WIDTH,
    DYNAMICS_CURVE_TOLERANCE, SQRT_MACHINE_EPSILON, VexatConstants, smooth_switch,
};
use super::diagnostics::Diagnostics;
use super::params::VexatParams;
use crate::model::{Control, MuscleInput};

/// The five states of a VEXAT muscle (`vexat.md` §1.2).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct States {
    /// `a`: chemical activation, in `[0, 1]`.
    pub activation: f64,
    /// `lceATN`, in lceOpt: CE length projected on the tendon (not divided by cos αₒ).
    pub ce_length_along_tendon_norm: f64,
    /// `l1HN`, in lceOpt: proximal titin segment of the half sarcomere (Z-line to the
    /// PEVK–actin bond point).
    pub half_proximal_titin_length_norm: f64,
    /// `lsHN`, in lceOpt: Z-line to the lumped cross-bridge attachment point on actin.
    pub half_crossbridge_attachment_position_norm: f64,
    /// `vsHNN`, in lceOpt·vceMax: velocity of the attachment point.
    pub half_crossbridge_attachment_velocity_nn: f64,
}

/// The time derivatives of the [`States`] (`vexat.md` §4.12), as the Fortran stores them.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Derivatives {
    /// `aDot`, 1/s.
    pub activation_rate_per_s: f64,
    /// `vceATN = d lceATN/dt`, 1/s.
    pub ce_velocity_along_tendon_norm_per_s: f64,
    /// `v1HN = d l1HN/dt`, 1/s.
    pub half_proximal_titin_velocity_norm_per_s: f64,
    /// `vsHN = d lsHN/dt`, 1/s.
    pub half_crossbridge_attachment_velocity_norm_per_s: f64,
    /// `dvsHN = vceMax · d vsHNN/dt`, 1/s².
    pub half_crossbridge_attachment_acceleration_per_s2: f64,
}

impl States {
    /// The states as an array, in the order of [`super::model::STATE_NAMES`].
    pub fn to_array(self) -> [f64; 5] {
        [
            self.activation,
            self.ce_length_along_tendon_norm,
            self.half_proximal_titin_length_norm,
            self.half_crossbridge_attachment_position_norm,
            self.half_crossbridge_attachment_velocity_nn,
        ]
    }

    /// One forward-Euler step of `dt_s` with the derivatives `d`, exactly as §4.12 writes it
    /// (`vsHNN ← vsHNN + (dvsHN·dt)/vceMax`).
    #[inline]
    pub fn advanced(self, d: &Derivatives, dt_s: f64, max_velocity_per_s: f64) -> Self {
        Self {
            activation: self.activation + d.activation_rate_per_s * dt_s,
            ce_length_along_tendon_norm: self.ce_length_along_tendon_norm
                + d.ce_velocity_along_tendon_norm_per_s * dt_s,
            half_proximal_titin_length_norm: self.half_proximal_titin_length_norm
                + d.half_proximal_titin_velocity_norm_per_s * dt_s,
            half_crossbridge_attachment_position_norm: self
                .half_crossbridge_attachment_position_norm
                + d.half_crossbridge_attachment_velocity_norm_per_s * dt_s,
            half_crossbridge_attachment_velocity_nn: self.half_crossbridge_attachment_velocity_nn
                + (d.half_crossbridge_attachment_acceleration_per_s2 * dt_s) / max_velocity_per_s,
        }
    }
}

/// Excitation and activation of a call, `vexat.md` §4.1: up to `ctrlOnTime` both are the
/// default excitation; afterwards an [`Control::Activation`] sets both (ctrlType 1), an
/// [`Control::Excitation`] sets `e` while `a` is the activation state (ctrlType 0), and a
/// [`Control::Force`] sets both to 0 (ctrlType 2: the states are integrated passively). Both
/// are clamped to `[0, 1]`. Returns `(e, a)`. (The reflex of ctrlType 3 reaches this function
/// as the excitation it computed, [`super::Vexat::with_reflex`].)
#[inline]
pub fn control_signals(
    params: &VexatParams,
    time_s: f64,
    control: Control,
    activation_state: f64,
) -> (f64, f64) {
    let (e, a) = if time_s <= params.control_onset_time_s {
        (params.default_excitation, params.default_excitation)
    } else {
        match control {
            Control::Activation(u) => (u, u),
            Control::Excitation(u) => (u, activation_state),
            Control::Force(_) => (0.0, 0.0),
        }
    };
    (e.clamp(0.0, 1.0), a.clamp(0.0, 1.0))
}

/// The output force of a force-controlled call (`ctrlType = 2`, `vexat.md` §1.3, §4.8), N: the
/// force of a [`Control::Force`] after `ctrlOnTime`, and 0 up to it (§4.1 sets `ctrlForce` only
/// in its branch after `ctrlOnTime`; the source starts every call with `ctrlForce = 0`).
/// `None` for the other controls, whose output is the tendon force.
#[inline]
pub fn control_force(params: &VexatParams, time_s: f64, control: Control) -> Option<f64> {
    match control {
        Control::Force(f) if time_s > params.control_onset_time_s => Some(f),
        Control::Force(_) => Some(0.0),
        Control::Activation(_) | Control::Excitation(_) => None,
    }
}

/// `aDot`, 1/s: first-order activation dynamics (Millard et al. 2013), `vexat.md` §4.9.
#[inline]
pub fn activation_rate(params: &VexatParams, excitation: f64, activation: f64) -> f64 {
    let (e, a) = (excitation, activation);
    if e >= a {
        (e - a) / (params.activation_time_constant_s * (0.5 + 1.5 * a))
    } else {
        (e - a) / (params.deactivation_time_constant_s / (0.5 + 1.5 * a))
    }
}

/// `actBond`: the activation switch of the titin–actin bond, a tanh centred on `act1AHN`
/// rescaled so that it is exactly 0 at `a = 0` and 1 at `a = 1` (`vexat.md` §4.10).
#[inline]
pub fn titin_bond_activation(params: &VexatParams, c: &VexatConstants, activation: f64) -> f64 {
    let raw = smooth_switch(
        activation - params.titin_bond_activation_threshold,
        BOND_ACTIVATION_SWITCH_WIDTH,
    );
    (raw - c.bond_switch_at_zero_activation)
        / (c.bond_switch_at_full_activation - c.bond_switch_at_zero_activation)
}

/// The result of one dynamics call.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CallOutput {
    /// `F = ftN·fceOptIso`, N: the tendon force along the path; with a [`Control::Force`]
    /// the force of [`control_force`] instead.
    pub force_n: f64,
    /// The state derivatives for the Euler update.
    pub derivatives: Derivatives,
    /// Every named internal quantity of the call.
    pub diagnostics: Diagnostics,
}

/// One dynamics call, `vexat.md` §4.1–4.13, with the inputs of §1.1 (`t`, `lp`, `vp`, and
/// the control as an activation, `ctrlType = 1`, an excitation, `ctrlType = 0`, or a force,
/// `ctrlType = 2`).
///
/// `states` enters as the states of this time; the call writes back what the Fortran writes
/// back before its Euler update: the control activation (§4.1), the rigid-tendon CE length
/// (§4.2), the lower bound of `lceATN` and the zeroed attachment velocity (§4.6).
pub fn evaluate(
    p: &VexatParams,
    c: &VexatConstants,
    states: &mut States,
    input: &MuscleInput,
) -> CallOutput {
    let tol = DYNAMICS_CURVE_TOLERANCE;
    let g = &c.geometry;
    let lce_opt = p.optimal_fibre_length_m;
    let lt_slk = p.tendon_slack_length_m;
    let vce_max = p.max_contraction_velocity_per_s;
    let kx = p.crossbridge_stiffness_nn;
    let beta_num = p.numerical_damping_s;
    let lp = input.path_length_m;
    let vp = input.path_velocity_m_per_s;

    // §4.1 control signals.
    let (e, a) = control_signals(p, input.time_s, input.control, states.activation);
    states.activation = a;

    // §4.2 length state, rigid-tendon override, lower bound.
    if p.rigid_tendon {
        states.ce_length_along_tendon_norm = (lp - lt_slk) / lce_opt;
    }
    let lower_bound_hit = states.ce_length_along_tendon_norm <= SQRT_MACHINE_EPSILON;
    if lower_bound_hit {
        states.ce_length_along_tendon_norm = SQRT_MACHINE_EPSILON;
    }
    let lce_at_n = states.ce_length_along_tendon_norm;
    let lce_at = lce_at_n * lce_opt;
    let l1_hn = states.half_proximal_titin_length_norm;
    let ls_hn = states.half_crossbridge_attachment_position_norm;
    let mut vs_hnn = states.half_crossbridge_attachment_velocity_nn;
    let mut vs_hn = vs_hnn * vce_max;
    let mut vs_h = vs_hnn * (lce_opt * vce_max);

    // §4.3 kinematics.
    let lt = lp - lce_at;
    let lt_n = lt / lt_slk;
    let et = lt_n - 1.0;
    let et_n = et / p.tendon_strain_at_isometric_force;
    let alpha = if c.pennated {
        c.fibre_height_m.atan2(lce_at)
    } else {
        0.0
    };
    let cos_a = alpha.cos();
    let sin_a = alpha.sin();
    let lce = (lce_at * lce_at + c.fibre_height_m * c.fibre_height_m).sqrt();
    let lce_n = lce / lce_opt;
    let lce_hn = lce_n * 0.5;
    let lx_hn = lce_hn - (g.half_myosin_length_n + ls_hn);
    let l12_hn = lce_hn - g.rigid_titin_length_n;
    let l2_hn = l12_hn - l1_hn;

    // §4.4 length-dependent forces.
    let passive_ecm = p.ecm_force_fraction * p.passive_force_scale;
    let passive_titin = (1.0 - p.ecm_force_fraction) * p.passive_force_scale;
    let la_n = 2.0 * (ls_hn + g.half_myosin_length_n);
    let la_n_xe_adj = la_n + 2.0 / kx;
    let fal_n = p.curves.active_force_length.value(la_n_xe_adj, tol);
    let fecm_hn = passive_ecm * p.curves.ecm_force_length.value(lce_hn - c.ecm_shift_n, tol);
    let f1_hn = passive_titin
        * c.proximal_titin
            .value(l1_hn - c.proximal_titin_shift_n, tol);
    let f2_hn = passive_titin * c.distal_titin.value(l2_hn - c.distal_titin_shift_n, tol);
    let kx_hnn = a * fal_n * kx;
    let beta_x_hnn = a * fal_n * p.crossbridge_damping_s;
    let fcp_n = p.curves.compressive_force_length.value(lce_at_n, tol);

    // §4.5 tendon and the CE–tendon force balance (rigid tendon: the path velocity).
    let (mut ft_fcn_n, mut beta_t_nn, mut vce_at) = (0.0, 0.0, vp);
    if !p.rigid_tendon {
        ft_fcn_n = p.curves.tendon_force_length.value(et_n, tol);
        let kt_fcn_n = p.curves.tendon_stiffness.value(et_n, tol);
        beta_t_nn = p.tendon_damping_s * kt_fcn_n + beta_num;
        let a0 =
            -(kx_hnn * lx_hn - (beta_x_hnn * vs_h) / lce_opt + f2_hn + fecm_hn) * cos_a + fcp_n;
        let b0 = ft_fcn_n + beta_t_nn * (vp / lt_slk);
        let c0 =
            -((beta_x_hnn + beta_num) * (0.5 / lce_opt)) * cos_a - beta_t_nn / (cos_a * lt_slk);
        let vce = -(a0 + b0) / c0;
        vce_at = vce / cos_a;
    }

    // §4.6 lower-bound velocity guard.
    if lower_bound_hit {
        if vce_at < 0.0 {
            vce_at = 0.0;
        }
        if vs_hn <= 0.0 {
            vs_hnn = 0.0;
            vs_hn = 0.0;
            vs_h = 0.0;
            states.half_crossbridge_attachment_velocity_nn = 0.0;
        }
    }

    // §4.7 velocity-dependent quantities.
    let va_nn = 2.0 * vs_hnn;
    let fv_n = p.curves.force_velocity.value(va_nn, tol);
    let dalpha = -sin_a * vce_at / lce;
    let vce = cos_a * vce_at;
    let vce_at_n = vce_at / lce_opt;
    let vce_n = vce / lce_opt;
    let vce_nn = vce_n / vce_max;
    let vce_hn = vce_n * 0.5;
    let vx_hn = vce_hn - vs_hn;
    let vt = vp - vce_at;
    let vt_n = vt / lt_slk;

    // §4.8 forces and the output.
    let fx_hn = kx_hnn * lx_hn + beta_x_hnn * vx_hn;
    let fce_n = (fx_hn + fecm_hn + beta_num * vce_hn + f2_hn) - fcp_n / cos_a;
    let fce_at_n = fce_n * cos_a;
    if p.rigid_tendon {
        ft_fcn_n = fce_at_n;
    }
    let ft_beta_n = beta_t_nn * vt_n;
    let ft_n = ft_fcn_n + ft_beta_n;
    let force_n =
        control_force(p, input.time_s, input.control).unwrap_or(ft_n * p.max_isometric_force_n);

    // §4.9 activation dynamics.
    let a_dot = activation_rate(p, e, a);

    // §4.10 titin: the PEVK–actin bond and the proximal segment velocity.
    let bond_activation = titin_bond_activation(p, c, a);
    let short_ce = smooth_switch(
        lce_hn - p.titin_bond_min_half_ce_length_norm,
        BOND_LENGTH_SWITCH_WIDTH,
    );
    let actin_tip = smooth_switch(
        g.actin_length_n - (l1_hn + g.z_line_to_t12_length_n),
        BOND_LENGTH_SWITCH_WIDTH,
    );
    let force_direction = smooth_switch(f2_hn - f1_hn, BOND_FORCE_SWITCH_WIDTH);
    let beta1 = p.titin_passive_damping_s
        + (short_ce * actin_tip * bond_activation * force_direction) * p.titin_active_damping_s;
    let v1_hn = (f2_hn - f1_hn) / beta1;

    // §4.11 acceleration of the attachment point.
    let dvs_hill = (fx_hn - a * fal_n * fv_n) / p.hill_tracking_time_constant_s2;
    let dvs_damping = -vs_hnn * p.attachment_damping_per_s2;
    let ka = a / p.tracking_activation_scale;
    let dvs_tracking = (-ka * ka).exp() * p.tracking_gain_per_s2 * (lx_hn + vx_hn);
    let dvs_hn = dvs_hill + dvs_damping + dvs_tracking;

    // §4.13 power balance and constraint residuals.
    let fo = p.max_isometric_force_n;
    let pt1 = 2.0 * v1_hn * lce_opt * f1_hn * fo;
    let pt2 = 2.0 * (vce_hn - v1_hn) * lce_opt * f2_hn * fo;
    let pt12 = -2.0 * v1_hn * lce_opt * (v1_hn * beta1) * fo;
    let pecm_k = 2.0 * vce_hn * lce_opt * fecm_hn * fo;
    let pecm_d = -2.0 * vce_hn * lce_opt * (vce_hn * beta_num) * fo;
    let pxe_k = 2.0 * vx_hn * lce_opt * (kx_hnn * lx_hn) * fo;
    let pxe_d = -2.0 * vx_hn * lce_opt * (beta_x_hnn * vx_hn) * fo;
    let pxe_a = -2.0 * vs_hn * lce_opt * fx_hn * fo;
    let pcp = -vce_at_n * lce_opt * fcp_n * fo;
    let ptk = vt_n * lt_slk * ft_fcn_n * fo;
    let ptd = -vt_n * lt_slk * (beta_t_nn * vt_n) * fo;
    let pp = vp * ft_n * fo;
    let power_balance_w =
        pt1 + pt2 - pt12 + pecm_k - pecm_d + pxe_k - pxe_d - pxe_a + pcp + ptk - ptd - pp;
    let vce_h = 0.5 * vce;
    let vx_h = vce_h - vs_h;
    let velocity_error = vp - (vce_at + vt) + (vce_h - (vs_h + vx_h));

    let derivatives = Derivatives {
        activation_rate_per_s: a_dot,
        ce_velocity_along_tendon_norm_per_s: vce_at_n,
        half_proximal_titin_velocity_norm_per_s: v1_hn,
        half_crossbridge_attachment_velocity_norm_per_s: vs_hn,
        half_crossbridge_attachment_acceleration_per_s2: dvs_hn,
    };
    let diagnostics = Diagnostics {
        path_length_m: lp,
        path_velocity_m_per_s: vp,
        excitation: e,
        activation: a,
        ce_length_along_tendon_norm: lce_at_n,
        half_proximal_titin_length_norm: l1_hn,
        half_crossbridge_attachment_position_norm: ls_hn,
        half_crossbridge_attachment_velocity_nn: vs_hnn,
        activation_rate_per_s: a_dot,
        ce_velocity_along_tendon_norm_per_s: vce_at_n,
        half_proximal_titin_velocity_norm_per_s: v1_hn,
        half_crossbridge_attachment_velocity_norm_per_s: vs_hn,
        half_crossbridge_attachment_acceleration_nn_per_s: dvs_hn / vce_max,
        ce_length_norm: lce_n,
        ce_velocity_nn: vce_nn,
        ce_force_norm: fce_n,
        pennation_angle_rad: alpha,
        pennation_angular_velocity_rad_per_s: dalpha,
        ce_force_along_tendon_norm: fce_at_n,
        tendon_length_norm: lt_n,
        tendon_velocity_norm_per_s: vt_n,
        tendon_force_norm: ft_n,
        overlap_length_norm: la_n,
        active_force_length_multiplier: fal_n,
        attachment_velocity_nn: va_nn,
        force_velocity_multiplier: fv_n,
        half_ce_length_norm: lce_hn,
        half_ecm_force_norm: fecm_hn,
        half_proximal_titin_force_norm: f1_hn,
        half_distal_titin_length_norm: l2_hn,
        half_distal_titin_force_norm: f2_hn,
        half_crossbridge_stretch_norm: lx_hn,
        half_crossbridge_stretch_rate_norm_per_s: vx_hn,
        half_crossbridge_force_norm: fx_hn,
        tendon_elastic_force_norm: ft_fcn_n,
        tendon_damping_force_norm: ft_beta_n,
        hill_tracking_acceleration_per_s2: dvs_hill,
        attachment_damping_acceleration_per_s2: dvs_damping,
        low_activation_tracking_acceleration_per_s2: dvs_tracking,
        power_balance_w,
        force_balance_error_norm: fce_at_n - ft_n,
        velocity_balance_error_m_per_s: velocity_error,
    };
    CallOutput {
        force_n,
        derivatives,
        diagnostics,
    }
}
