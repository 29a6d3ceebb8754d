//! The named internal quantities of one VEXAT call: the `musout` record of `umat43`
//! (`vexat.md` §1.3) plus the two constraint residuals of §4.13.
//!
//! Suffixes: `_norm` normalised as the Fortran's `N` (CE lengths by `lceOpt`, forces by
//! `fceOptIso`, tendon lengths by `ltSlk`), `_nn` velocities in `lceOpt·vceMax`,
//! `_norm_per_s` velocities in `lceOpt/s` (tendon: `ltSlk/s`), `half_` the half sarcomere the
//! model is built on (the Fortran's `H`). Across the crate `_n` means newtons.

/// Defines [`Diagnostics`], its field names as [`DIAGNOSTIC_NAMES`] and the copy into a slice,
/// from one list, so that names and values cannot drift apart.
macro_rules! diagnostics {
    ($( $(#[doc = $doc:literal])+ $field:ident, )+) => {
        /// The internal quantities of the last call, each named after its field (the names
        /// [`crate::MuscleModel::diagnostic_names`] returns, in this order).
        #[derive(Debug, Clone, Copy, PartialEq)]
        pub struct Diagnostics {
            $( $(#[doc = $doc])+ pub $field: f64, )+
        }

        /// The field names of [`Diagnostics`], in order.
        pub const DIAGNOSTIC_NAMES: &[&str] = &[$(stringify!($field)),+];

        impl Diagnostics {
            /// Every quantity NaN: "not computed by this call".
            pub const NOT_COMPUTED: Self = Self { $( $field: f64::NAN, )+ };

            /// Copies the values into `out`, in the order of [`DIAGNOSTIC_NAMES`].
            pub fn write_to(&self, out: &mut [f64; DIAGNOSTIC_COUNT]) {
                let values = [$(self.$field),+];
                *out = values;
            }
        }
    };
}

diagnostics! {
    /// `lp`, m: path length.
    path_length_m,
    /// `vp`, m/s: path lengthening velocity.
    path_velocity_m_per_s,
    /// `e`: excitation, in `[0, 1]`.
    excitation,
    /// `a`: activation used by this call, in `[0, 1]`.
    activation,
    /// `lceATN`, in lceOpt: CE length projected on the tendon (state, as used by this call).
    ce_length_along_tendon_norm,
    /// `l1HN`, in lceOpt: proximal titin segment of the half sarcomere (state).
    half_proximal_titin_length_norm,
    /// `lsHN`, in lceOpt: Z-line to the cross-bridge attachment point on actin (state).
    half_crossbridge_attachment_position_norm,
    /// `vsHNN`, in lceOpt·vceMax: velocity of the attachment point (state).
    half_crossbridge_attachment_velocity_nn,
    /// `aDot`, 1/s: activation rate (§4.9).
    activation_rate_per_s,
    /// `vceATN`, lceOpt/s: CE velocity along the tendon.
    ce_velocity_along_tendon_norm_per_s,
    /// `v1HN`, lceOpt/s: velocity of the proximal titin segment (§4.10).
    half_proximal_titin_velocity_norm_per_s,
    /// `vsHN`, lceOpt/s: velocity of the attachment point.
    half_crossbridge_attachment_velocity_norm_per_s,
    /// `dvsHN/vceMax`, 1/s: acceleration of the attachment point in lceOpt·vceMax per s.
    half_crossbridge_attachment_acceleration_nn_per_s,
    /// `lceN`, in lceOpt: CE (fibre) length.
    ce_length_norm,
    /// `vceNN`, in lceOpt·vceMax: CE (fibre) velocity.
    ce_velocity_nn,
    /// `fceN`, in fceOptIso: CE force along the fibre.
    ce_force_norm,
    /// `alpha`, rad: pennation angle.
    pennation_angle_rad,
    /// `dalpha`, rad/s: pennation angular velocity.
    pennation_angular_velocity_rad_per_s,
    /// `fceATN`, in fceOptIso: CE force along the tendon.
    ce_force_along_tendon_norm,
    /// `ltN`, in ltSlk: tendon length.
    tendon_length_norm,
    /// `vtN`, ltSlk/s: tendon lengthening velocity.
    tendon_velocity_norm_per_s,
    /// `ftN`, in fceOptIso: tendon force, elastic plus damping (the output over fceOptIso).
    tendon_force_norm,
    /// `laN`, in lceOpt: CE length seen by the filament overlap, `2(lsHN + LmHN)`.
    overlap_length_norm,
    /// `falN`: active force-length multiplier at `laN + 2/kX` (§4.4).
    active_force_length_multiplier,
    /// `vaNN`, in lceOpt·vceMax: velocity of the attachment point over the whole CE.
    attachment_velocity_nn,
    /// `fvN`: force-velocity multiplier at `vaNN` (used only by the Hill tracking, §4.11).
    force_velocity_multiplier,
    /// `lceHN`, in lceOpt: half CE length.
    half_ce_length_norm,
    /// `fecmHN`, in fceOptIso: extracellular-matrix force.
    half_ecm_force_norm,
    /// `f1HN`, in fceOptIso: proximal titin force.
    half_proximal_titin_force_norm,
    /// `l2HN`, in lceOpt: distal titin segment length.
    half_distal_titin_length_norm,
    /// `f2HN`, in fceOptIso: distal titin force.
    half_distal_titin_force_norm,
    /// `lxHN`, in lceOpt: stretch of the lumped cross-bridge.
    half_crossbridge_stretch_norm,
    /// `vxHN`, lceOpt/s: stretch rate of the lumped cross-bridge.
    half_crossbridge_stretch_rate_norm_per_s,
    /// `fxHN`, in fceOptIso: cross-bridge force.
    half_crossbridge_force_norm,
    /// `ftFcnN`, in fceOptIso: elastic tendon force (CE force along the tendon if rigid).
    tendon_elastic_force_norm,
    /// `ftBetaN = betaTNN·vtN`, in fceOptIso: tendon damping force.
    tendon_damping_force_norm,
    /// `dvsHNHill`, 1/s²: Hill-tracking part of the attachment acceleration (§4.11).
    hill_tracking_acceleration_per_s2,
    /// `dvsHNDamping`, 1/s²: damping part of the attachment acceleration.
    attachment_damping_acceleration_per_s2,
    /// `dvsHNTracking`, 1/s²: low-activation tracking part of the attachment acceleration.
    low_activation_tracking_acceleration_per_s2,
    /// `D_TpVmW_Dt`, W: rate of change of the stored energy minus the work and dissipation
    /// terms (§4.13); 0 up to the Euler discretisation.
    power_balance_w,
    /// `errForce = fceATN − ftN`, in fceOptIso: residual of the CE–tendon force balance (§4.13).
    force_balance_error_norm,
    /// `errVelocity`, m/s: residual of the path velocity decomposition (§4.13).
    velocity_balance_error_m_per_s,
}

/// Number of diagnostic quantities.
pub const DIAGNOSTIC_COUNT: usize = DIAGNOSTIC_NAMES.len();

/// The position of `name` in [`DIAGNOSTIC_NAMES`], found at compile time (a name that is not
/// there stops the build).
pub const fn diagnostic_index(name: &str) -> usize {
    let mut i = 0;
    while i < DIAGNOSTIC_NAMES.len() {
        let candidate = DIAGNOSTIC_NAMES[i].as_bytes();
        let wanted = name.as_bytes();
        if candidate.len() == wanted.len() {
            let mut k = 0;
            while k < wanted.len() && candidate[k] == wanted[k] {
                k += 1;
            }
            if k == wanted.len() {
                return i;
            }
        }
        i += 1;
    }
    panic!("no such VEXAT diagnostic")
}
