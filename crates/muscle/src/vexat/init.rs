//! Initialisation (`vexat.md` §5): the steady state of the CE states for a given path length,
//! path velocity and activation, found by the same fixed point and pattern searches as
//! `umat43`, so that the start of a run matches the original to the last digits.
//!
//! The steady state has the cross-bridge attachment point unaccelerated (a fixed point for the
//! cross-bridge stretch, §5.4), the two titin segments in force balance (a pattern search,
//! §5.5) and, with an elastic tendon, the CE force along the tendon equal to the tendon force
//! (a nested pattern search over CE length and velocity, §5.6).

use super::derived::{SQRT_MACHINE_EPSILON, VexatConstants};
use super::dynamics::States;
use super::params::VexatParams;
use crate::registry::Initialization;

/// Bézier root tolerance of every curve evaluation here (`numEpsSqrt`, §5.7).
const TOLERANCE: f64 = SQRT_MACHINE_EPSILON;
/// Halvings of every pattern search (§2.2).
const SEARCH_ITERATIONS: usize = 16;
/// Iterations of the cross-bridge fixed point (§2.2).
const CROSSBRIDGE_ITERATIONS: usize = 4;

/// The rules that differ between the as-compiled and the intended initialisation (§5.8).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InitializationRules {
    /// Titin shifts `(s1, s2)` used in the titin balance and the CE–tendon balance: zero as
    /// compiled (§5.8 item 1), `(shift1THN, shift2THN)` as intended.
    pub titin_shifts_n: [f64; 2],
    /// Bézier tolerance of the tendon-stiffness curve in the length search: 0 as compiled
    /// (an undefined integer, §5.8 item 4), `numEpsSqrt` as intended.
    pub tendon_stiffness_tolerance: f64,
    /// Whether the outer length search starts by comparing the final left and right candidates
    /// of the previous initialisation of the same muscle (§5.8 item 2).
    pub remember_candidates: bool,
}

impl InitializationRules {
    /// The rules of `mode` for a muscle with constants `c`.
    pub fn new(mode: Initialization, c: &VexatConstants) -> Self {
        match mode {
            Initialization::AsCompiled => Self {
                titin_shifts_n: [0.0, 0.0],
                tendon_stiffness_tolerance: 0.0,
                remember_candidates: true,
            },
            Initialization::Intended => Self {
                titin_shifts_n: [c.proximal_titin_shift_n, c.distal_titin_shift_n],
                tendon_stiffness_tolerance: TOLERANCE,
                remember_candidates: false,
            },
        }
    }
}

/// One candidate of the outer length search: the force imbalance of the best velocity at this
/// CE length, the CE length along the tendon it was evaluated at, and the states it implies.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LengthCandidate {
    /// `|C·vce + A + B|`, in fceOptIso: the CE–tendon force imbalance (§5.6).
    pub force_error_n: f64,
    /// `lceAT`, m.
    pub ce_length_along_tendon_m: f64,
    /// `(lceATN, l1HN, lsHN, vsHNN)`; the activation field is 0.
    pub states: States,
}

/// The left and right candidates of the last outer iteration of a muscle's previous
/// initialisation, which the as-compiled search compares first (§5.8 item 2). Zero-filled
/// before the first initialisation: two zero errors, neither strictly below the other, so they
/// never win.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RememberedCandidates {
    /// The left (shorter) candidate.
    pub left: LengthCandidate,
    /// The right (longer) candidate.
    pub right: LengthCandidate,
}

/// The initial states for path length `lp` (m), path velocity `vp` (m/s) and activation `a`
/// (which becomes the activation state), with the rigid-tendon (§5.3) or the elastic-tendon
/// (§5.6) procedure.
pub fn initial_states(
    p: &VexatParams,
    c: &VexatConstants,
    rules: &InitializationRules,
    remembered: &mut RememberedCandidates,
    lp: f64,
    vp: f64,
    a: f64,
) -> States {
    let solver = Solver {
        p,
        c,
        rules,
        lp,
        vp,
        a,
    };
    let mut states = if p.rigid_tendon {
        solver.rigid_tendon()
    } else {
        solver.elastic_tendon(remembered)
    };
    states.activation = a;
    states
}

/// The inputs shared by the searches of one initialisation.
struct Solver<'a> {
    p: &'a VexatParams,
    c: &'a VexatConstants,
    rules: &'a InitializationRules,
    lp: f64,
    vp: f64,
    a: f64,
}

/// One candidate of the inner velocity search.
#[derive(Clone, Copy)]
struct VelocityCandidate {
    force_error_n: f64,
    ce_velocity_along_tendon_m_per_s: f64,
    half_crossbridge_attachment_position_norm: f64,
    half_crossbridge_attachment_velocity_nn: f64,
}

/// The quantities of a length candidate that its velocity candidates share.
struct LengthTerms {
    cos_a: f64,
    lce_m: f64,
    half_ce_length_norm: f64,
    half_ecm_force_norm: f64,
    half_distal_titin_force_norm: f64,
    compressive_force_n: f64,
    tendon_elastic_force_norm: f64,
    tendon_damping_nn: f64,
}

impl Solver<'_> {
    /// The pennation angle's cosine at CE length along the tendon `lce_at_m` (§4.3).
    fn cos_pennation(&self, lce_at_m: f64) -> f64 {
        if self.c.pennated {
            self.c.fibre_height_m.atan2(lce_at_m).cos()
        } else {
            1.0
        }
    }

    /// `XE_INIT` (§5.4): the cross-bridge stretch `lxHN` at which the attachment point is not
    /// accelerated, for fibre length `lce_m` and attachment velocity `vs_hnn`, with the
    /// cross-bridge stretch rate 0 (which every caller passes, so the damping terms vanish).
    fn crossbridge_stretch(&self, lce_m: f64, vs_hnn: f64) -> f64 {
        let p = self.p;
        let (a, kx, lce_opt) = (self.a, p.crossbridge_stiffness_nn, p.optimal_fibre_length_m);
        let tau = p.hill_tracking_time_constant_s2;
        let fv_n = p.curves.force_velocity.value(2.0 * vs_hnn, TOLERANCE);
        let ka = a / p.tracking_activation_scale;
        let tracking = (-(ka * ka)).exp();
        let mut lx_hn = fv_n / kx;
        for _ in 0..CROSSBRIDGE_ITERATIONS {
            let la_n = (2.0 * (lce_m * 0.5 - lx_hn * lce_opt)) / lce_opt;
            let fal_n = p
                .curves
                .active_force_length
                .value(la_n + 2.0 / kx, TOLERANCE);
            let kx_hnn = a * fal_n * kx;
            let t0 = kx_hnn / tau + p.tracking_gain_per_s2 * tracking;
            let t1 = (a * fal_n * fv_n) / tau + vs_hnn * p.attachment_damping_per_s2;
            lx_hn = t1 / t0;
        }
        lx_hn
    }

    /// `TITIN_INIT` (§5.5): the proximal titin length `l1HN` that balances the two titin
    /// segments (unscaled curves) for half CE length `lce_hn`.
    fn titin_balance(&self, lce_hn: f64) -> f64 {
        let c = self.c;
        let [s1, s2] = self.rules.titin_shifts_n;
        let l12_hn = lce_hn - c.geometry.rigid_titin_length_n;
        let error = |l1: f64| {
            (c.distal_titin.value(l12_hn - l1 - s2, TOLERANCE)
                - c.proximal_titin.value(l1 - s1, TOLERANCE))
            .abs()
        };
        let mut best = 0.5 * l12_hn;
        let mut best_error = error(best);
        let mut step = 0.25;
        for _ in 0..SEARCH_ITERATIONS {
            let (left, right) = (best - step * l12_hn, best + step * l12_hn);
            let (left_error, right_error) = (error(left), error(right));
            if right_error < best_error && right_error < left_error {
                best = right;
                best_error = right_error;
            }
            if left_error < best_error && left_error < right_error {
                best = left;
                best_error = left_error;
            }
            step *= 0.5;
        }
        best
    }

    /// §5.3: the CE follows the path; the attachment point moves with half the fibre velocity.
    fn rigid_tendon(&self) -> States {
        let p = self.p;
        let lce_opt = p.optimal_fibre_length_m;
        let mut lce_at = self.lp - p.tendon_slack_length_m;
        let mut lce_at_n = lce_at / lce_opt;
        let mut vce_at = self.vp;
        // The lower bound is an undefined variable, effectively 0 (§5.8 item 3).
        if lce_at_n <= 0.0 {
            lce_at_n = 0.0;
            lce_at = 0.0;
            vce_at = 0.0;
        }
        let cos_a = self.cos_pennation(lce_at);
        let vce = vce_at * cos_a;
        let vs_hnn = (vce * 0.5) / (p.max_contraction_velocity_per_s * lce_opt);
        let h = self.c.fibre_height_m;
        let lce = (h * h + lce_at * lce_at).sqrt();
        let lce_hn = (lce / lce_opt) * 0.5;
        let lx_hn = self.crossbridge_stretch(lce, vs_hnn);
        States {
            activation: 0.0,
            ce_length_along_tendon_norm: lce_at_n,
            half_proximal_titin_length_norm: self.titin_balance(lce_hn),
            half_crossbridge_attachment_position_norm: lce_hn
                - self.c.geometry.half_myosin_length_n
                - lx_hn,
            half_crossbridge_attachment_velocity_nn: vs_hnn,
        }
    }

    /// §5.6: pattern search over the CE length along the tendon in `(lp/4, 3lp/4)`, each
    /// candidate with its own search over the CE velocity.
    fn elastic_tendon(&self, remembered: &mut RememberedCandidates) -> States {
        let mut best = self.length_candidate(self.lp * 0.5);
        let mut step = self.lp * 0.125;
        if self.rules.remember_candidates {
            best = better_of(best, remembered.left, remembered.right);
        }
        let mut last = (best, best);
        for _ in 0..SEARCH_ITERATIONS {
            let left = self.length_candidate(best.ce_length_along_tendon_m - step);
            let right = self.length_candidate(best.ce_length_along_tendon_m + step);
            best = better_of(best, left, right);
            last = (left, right);
            step *= 0.5;
        }
        if self.rules.remember_candidates {
            *remembered = RememberedCandidates {
                left: last.0,
                right: last.1,
            };
        }
        best.states
    }

    /// `EVAL_L` (§5.6): the best velocity candidate at CE length along the tendon `lce_at_m`.
    fn length_candidate(&self, lce_at_m: f64) -> LengthCandidate {
        let (p, c) = (self.p, self.c);
        let lce_opt = p.optimal_fibre_length_m;
        let mut lce_at = lce_at_m;
        let mut lce_at_n = lce_at / lce_opt;
        // The lower bound is an undefined variable, effectively 0 (§5.8 item 3).
        if lce_at_n <= 0.0 {
            lce_at_n = 0.0;
            lce_at = 0.0;
        }
        let cos_a = self.cos_pennation(lce_at);
        let h = c.fibre_height_m;
        let lce = (lce_at * lce_at + h * h).sqrt();
        let lce_hn = (lce / lce_opt) * 0.5;
        let et_n = ((self.lp - lce_at) / p.tendon_slack_length_m - 1.0)
            / p.tendon_strain_at_isometric_force;
        let passive_ecm = p.ecm_force_fraction * p.passive_force_scale;
        let passive_titin = (1.0 - p.ecm_force_fraction) * p.passive_force_scale;
        let kt_fcn_n = p
            .curves
            .tendon_stiffness
            .value(et_n, self.rules.tendon_stiffness_tolerance);
        let l1_hn = self.titin_balance(lce_hn);
        let l2_hn = (lce_hn - c.geometry.rigid_titin_length_n) - l1_hn;
        let terms = LengthTerms {
            cos_a,
            lce_m: lce,
            half_ce_length_norm: lce_hn,
            half_ecm_force_norm: passive_ecm
                * p.curves
                    .ecm_force_length
                    .value(lce_hn - c.ecm_shift_n, TOLERANCE),
            half_distal_titin_force_norm: passive_titin
                * c.distal_titin
                    .value(l2_hn - self.rules.titin_shifts_n[1], TOLERANCE),
            compressive_force_n: p.curves.compressive_force_length.value(lce_at_n, TOLERANCE),
            tendon_elastic_force_norm: p.curves.tendon_force_length.value(et_n, TOLERANCE),
            tendon_damping_nn: p.tendon_damping_s * kt_fcn_n + p.numerical_damping_s,
        };

        let vp = self.vp;
        let iterations = if vp.abs() <= TOLERANCE {
            1
        } else {
            SEARCH_ITERATIONS
        };
        let mut best = self.velocity_candidate(&terms, vp * 0.5);
        let mut step = vp * 0.125;
        for _ in 1..iterations {
            let left =
                self.velocity_candidate(&terms, best.ce_velocity_along_tendon_m_per_s - step);
            let right =
                self.velocity_candidate(&terms, best.ce_velocity_along_tendon_m_per_s + step);
            if left.force_error_n < best.force_error_n && left.force_error_n < right.force_error_n {
                best = left;
            }
            if right.force_error_n < best.force_error_n && right.force_error_n < left.force_error_n
            {
                best = right;
            }
            step *= 0.5;
        }
        LengthCandidate {
            force_error_n: best.force_error_n,
            ce_length_along_tendon_m: lce_at,
            states: States {
                activation: 0.0,
                ce_length_along_tendon_norm: lce_at_n,
                half_proximal_titin_length_norm: l1_hn,
                half_crossbridge_attachment_position_norm: best
                    .half_crossbridge_attachment_position_norm,
                half_crossbridge_attachment_velocity_nn: best
                    .half_crossbridge_attachment_velocity_nn,
            },
        }
    }

    /// `EVAL_V` (§5.6): the CE–tendon force imbalance at CE velocity along the tendon
    /// `vce_at_m_per_s`, with the cross-bridge stretch rate 0.
    fn velocity_candidate(&self, t: &LengthTerms, vce_at_m_per_s: f64) -> VelocityCandidate {
        let p = self.p;
        let (a, kx, lce_opt) = (self.a, p.crossbridge_stiffness_nn, p.optimal_fibre_length_m);
        let beta_num = p.numerical_damping_s;
        let vce = vce_at_m_per_s * t.cos_a;
        let vce_h = vce * 0.5;
        let vs_hn = (vce / lce_opt) * 0.5;
        let vs_hnn = vs_hn / p.max_contraction_velocity_per_s;
        let lx_hn = self.crossbridge_stretch(t.lce_m, vs_hnn);
        let ls_hn = t.half_ce_length_norm - self.c.geometry.half_myosin_length_n - lx_hn;
        let fal_n = p
            .curves
            .active_force_length
            .value((t.half_ce_length_norm - lx_hn) * 2.0 + 2.0 / kx, TOLERANCE);
        let kx_hnn = a * fal_n * kx;
        let beta_x_hnn = a * fal_n * p.crossbridge_damping_s;
        let a0 = -(kx_hnn * lx_hn - (beta_x_hnn * vce_h) / lce_opt
            + t.half_distal_titin_force_norm
            + t.half_ecm_force_norm)
            * t.cos_a
            + t.compressive_force_n;
        let b0 =
            t.tendon_elastic_force_norm + t.tendon_damping_nn * (self.vp / p.tendon_slack_length_m);
        let c0 = -((beta_x_hnn * 0.5 / lce_opt) + beta_num * (0.5 / lce_opt)) * t.cos_a
            - t.tendon_damping_nn / (t.cos_a * p.tendon_slack_length_m);
        VelocityCandidate {
            force_error_n: (-c0 * vce - (a0 + b0)).abs(),
            ce_velocity_along_tendon_m_per_s: vce_at_m_per_s,
            half_crossbridge_attachment_position_norm: ls_hn,
            half_crossbridge_attachment_velocity_nn: vs_hnn,
        }
    }
}

/// The pattern-search rule (§5.2): a trial replaces the best only if its error is strictly
/// smaller than the best's and than the other trial's; left is tried first.
fn better_of(
    best: LengthCandidate,
    left: LengthCandidate,
    right: LengthCandidate,
) -> LengthCandidate {
    let (eb, el, er) = (best.force_error_n, left.force_error_n, right.force_error_n);
    let mut chosen = best;
    if el < eb && el < er {
        chosen = left;
    }
    if er < chosen.force_error_n && er < el {
        chosen = right;
    }
    chosen
}

#[cfg(test)]
mod tests {
    use super::*;

    fn candidate(force_error_n: f64, length: f64) -> LengthCandidate {
        LengthCandidate {
            force_error_n,
            ce_length_along_tendon_m: length,
            states: States::default(),
        }
    }

    #[test]
    fn a_trial_must_beat_the_best_and_the_other_trial_strictly() {
        let best = candidate(1.0, 0.0);
        assert_eq!(
            better_of(best, candidate(0.5, -1.0), candidate(0.7, 1.0)).ce_length_along_tendon_m,
            -1.0
        );
        assert_eq!(
            better_of(best, candidate(0.7, -1.0), candidate(0.5, 1.0)).ce_length_along_tendon_m,
            1.0
        );
        // Two equal trials below the best: neither is strictly smaller than the other.
        assert_eq!(
            better_of(best, candidate(0.5, -1.0), candidate(0.5, 1.0)).ce_length_along_tendon_m,
            0.0
        );
        // The zero-filled remembered candidates of a first initialisation never win (§5.8).
        let zero = RememberedCandidates::default();
        assert_eq!(better_of(best, zero.left, zero.right), best);
    }
}
