//! One evaluation of the EHTM's hill model: the contraction velocity from the closed-form force
//! balance (`ehtm_mat156.md` §B.4–§B.6) and the element forces at it.
//!
//! The balance `F_SEE + F_SDE = F_CE + F_PEE`, multiplied by `(l_CE,opt·B − v)`, is a quadratic
//! in the CE velocity v (§B.5). It is solved with the concentric Hill parameters first; a
//! lengthening result is re-solved with the eccentric ones (§B.6). The branch order and the
//! guards are the source's, step for step.

use super::elements::{
    isometric_force_length_multiplier, parallel_elastic_force_n,
    parallel_elastic_stiffness_n_per_m, serial_damping_force_n, serial_elastic_force_n,
    tendon_length_m, tendon_toe_stiffness_n_per_m,
};
use super::params::{DerivedConstants, EhtmParams};

/// Hill's constants in the relative form of §B.4: `a` in units of F_max, `b` in l_CE,opt/s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HillParameters {
    /// A_rel: Hill's a relative to F_max.
    pub a_relative: f64,
    /// B_rel, 1/s: Hill's b relative to l_CE,opt.
    pub b_per_s: f64,
}

/// The concentric Hill parameters (`ehtm_mat156.md` §B.4), always computed first:
///
/// ```text
/// A_rel = A_rel,0 · L_Arel · (1 + 3q)/4,   L_Arel = 1 if l < l_CE,opt else F_isom(l)
/// B_rel = B_rel,0 · (3 + 4q)/7
/// ```
#[inline]
pub fn concentric_hill_parameters(
    params: &EhtmParams,
    contractile_length_m: f64,
    activation: f64,
    isometric_multiplier: f64,
) -> HillParameters {
    let length_factor = if contractile_length_m < params.optimal_fibre_length_along_tendon_m {
        1.0
    } else {
        isometric_multiplier
    };
    HillParameters {
        a_relative: params.relative_hill_constant_a * length_factor * (1.0 + 3.0 * activation)
            / 4.0,
        b_per_s: params.relative_hill_constant_b_per_s * (3.0 + 4.0 * activation) / 7.0,
    }
}

/// The eccentric Hill parameters built from the concentric ones (`ehtm_mat156.md` §B.4, van
/// Soest & Bobbert 1993):
///
/// ```text
/// B_rel,e = (q·F_isom·(1 − F_ecc)/(q·F_isom + A_rel)) · B_rel/S_ecc
/// A_rel,e = −F_ecc·q·F_isom
/// ```
#[inline]
pub fn eccentric_hill_parameters(
    params: &EhtmParams,
    activation: f64,
    isometric_multiplier: f64,
    concentric: HillParameters,
) -> HillParameters {
    let active = activation * isometric_multiplier;
    let f_ecc = params.eccentric_asymptotic_force_ratio;
    HillParameters {
        a_relative: -f_ecc * active,
        b_per_s: (active * (1.0 - f_ecc) / (active + concentric.a_relative)) * concentric.b_per_s
            / params.eccentric_slope_ratio,
    }
}

/// The coefficients of the velocity quadratic `C2·v² + C1·v + C0 = 0` and the damping term
/// D0 (`ehtm_mat156.md` §B.5).
#[derive(Debug, Clone, Copy, PartialEq)]
struct QuadraticCoefficients {
    /// D0 = l_CE,opt·B·d_SE,max·[R_SE + (1 − R_SE)·(q·F_isom + F_PEE/F_max)].
    d0: f64,
    /// C2 = d_SE,max·[R_SE − (A − F_PEE/F_max)·(1 − R_SE)].
    c2: f64,
    /// C1 = −C2·u − D0 − F_SEE + F_PEE − F_max·A.
    c1: f64,
    /// C0 = D0·u + l_CE,opt·B·(F_SEE − F_PEE − F_max·q·F_isom).
    c0: f64,
}

impl QuadraticCoefficients {
    /// C1² − 4·C2·C0.
    #[inline]
    fn discriminant(&self) -> f64 {
        self.c1 * self.c1 - 4.0 * self.c2 * self.c0
    }
}

/// The terms of the balance that do not depend on v, at one CE length: q·F_isom, F_PEE, F_SEE.
#[derive(Debug, Clone, Copy, PartialEq)]
struct ElasticState {
    active_fraction: f64,
    parallel_elastic_force_n: f64,
    serial_elastic_force_n: f64,
}

/// The coefficients of §B.5 for the Hill parameters `hill`.
#[inline]
fn quadratic_coefficients(
    params: &EhtmParams,
    derived: &DerivedConstants,
    hill: HillParameters,
    elastic: &ElasticState,
    path_velocity_m_per_s: f64,
) -> QuadraticCoefficients {
    let f_max = params.maximum_isometric_force_along_tendon_n;
    let r = params.serial_damping_minimum_ratio;
    let d_max = derived.maximum_serial_damping_n_s_per_m;
    let fp = elastic.parallel_elastic_force_n;
    let fs = elastic.serial_elastic_force_n;
    let u = path_velocity_m_per_s;
    let lb = params.optimal_fibre_length_along_tendon_m * hill.b_per_s;
    let d0 = lb * d_max * (r + (1.0 - r) * (elastic.active_fraction + fp / f_max));
    let c2 = d_max * (r - (hill.a_relative - fp / f_max) * (1.0 - r));
    let c1 = -c2 * u - d0 - fs + fp - f_max * hill.a_relative;
    let c0 = d0 * u + lb * (fs - fp - f_max * elastic.active_fraction);
    QuadraticCoefficients { d0, c2, c1, c0 }
}

/// Which Hill parameters are in force after §B.6 step 2.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ContractionBranch {
    /// The concentric parameters (the first solution was not lengthening).
    Concentric,
    /// The eccentric parameters (the concentric solution was lengthening, v > 0).
    Eccentric,
}

/// How the contraction velocity was obtained (`ehtm_mat156.md` §B.6).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VelocityRule {
    /// A root of the quadratic: the force balance holds to rounding.
    QuadraticRoot,
    /// The source's branch for `D0 = C2 = 0` (only reachable without damping terms).
    LinearRoot,
    /// The discriminant was negative: v = 0.
    NoRealRoot,
    /// Step 3: l_CE < 0.01·l_CE,opt, so v = 0.
    ShortLengthGuard,
    /// Step 4: l_CE > 1.99·l_CE,opt, so the path velocity is split by the stiffness ratio of
    /// PEE and SEE.
    LongLengthSplit,
}

/// The result of one hill-model evaluation (`ehtm_mat156.md` §B.6 step 5).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contraction {
    /// v = dl_CE/dt, m/s (positive = lengthening).
    pub velocity_m_per_s: f64,
    /// How v was obtained.
    pub rule: VelocityRule,
    /// Which Hill parameters were in force.
    pub branch: ContractionBranch,
    /// The Hill parameters in force (those F_CE was computed with).
    pub hill: HillParameters,
    /// F_isom(l_CE).
    pub isometric_multiplier: f64,
    /// l_SEE = |L − l_CE|, m.
    pub tendon_length_m: f64,
    /// F_CE, N.
    pub contractile_force_n: f64,
    /// F_PEE, N.
    pub parallel_elastic_force_n: f64,
    /// F_SEE, N.
    pub serial_elastic_force_n: f64,
    /// F_SDE, N (evaluated with the final F_CE).
    pub serial_damping_force_n: f64,
    /// F_MTC = F_SEE + F_SDE, N: the force along the path.
    pub force_n: f64,
}

/// Solves the hill model at CE length `contractile_length_m`, path length `path_length_m`,
/// path lengthening velocity `path_velocity_m_per_s` and activation q, in the order of
/// `ehtm_mat156.md` §B.6:
///
/// 1. concentric A, B; D0, C2, C1, C0; v = 0 if the discriminant is negative, `C0/C1` if
///    D0 = C2 = 0, else `(−C1 − √disc)/(2·C2)`;
/// 2. if v > 0: eccentric A, B, new coefficients; v = 0, `−C0/C1`, or `(−C1 + √disc)/(2·C2)`
///    (a negative result is kept);
/// 3. v = 0 if l_CE < 0.01·l_CE,opt;
/// 4. v = u/(1 + k_PEE/k_SEE) if l_CE > 1.99·l_CE,opt (A, B as step 1/2 left them);
/// 5. F_CE, F_SDE with the final v; F_MTC = F_SEE + F_SDE.
///
/// Two degenerate cases where the source's arithmetic gives NaN take the limit instead: in
/// step 4 a slack tendon (stiffness 0) gives v = 0, and in the eccentric branch with
/// `q·F_isom = 0` (a prescribed activation of 0) F_CE is 0, the eccentric force's factor.
pub fn solve_contraction(
    params: &EhtmParams,
    derived: &DerivedConstants,
    contractile_length_m: f64,
    path_length_m: f64,
    path_velocity_m_per_s: f64,
    activation: f64,
) -> Contraction {
    let l = contractile_length_m;
    let u = path_velocity_m_per_s;
    let l_opt = params.optimal_fibre_length_along_tendon_m;
    let f_max = params.maximum_isometric_force_along_tendon_n;
    let isometric_multiplier = isometric_force_length_multiplier(params, l);
    let tendon = tendon_length_m(path_length_m, l);
    let elastic = ElasticState {
        active_fraction: activation * isometric_multiplier,
        parallel_elastic_force_n: parallel_elastic_force_n(params, derived, l),
        serial_elastic_force_n: serial_elastic_force_n(params, derived, tendon),
    };

    // Step 1: concentric.
    let concentric = concentric_hill_parameters(params, l, activation, isometric_multiplier);
    let k = quadratic_coefficients(params, derived, concentric, &elastic, u);
    let disc = k.discriminant();
    let (mut v, mut rule) = if disc < 0.0 {
        (0.0, VelocityRule::NoRealRoot)
    } else if k.d0 == 0.0 && k.c2 == 0.0 {
        (k.c0 / k.c1, VelocityRule::LinearRoot)
    } else {
        (
            (-k.c1 - disc.sqrt()) / (2.0 * k.c2),
            VelocityRule::QuadraticRoot,
        )
    };
    let mut hill = concentric;
    let mut branch = ContractionBranch::Concentric;

    // Step 2: eccentric re-solution.
    if v > 0.0 {
        hill = eccentric_hill_parameters(params, activation, isometric_multiplier, concentric);
        branch = ContractionBranch::Eccentric;
        let k = quadratic_coefficients(params, derived, hill, &elastic, u);
        let disc = k.discriminant();
        (v, rule) = if disc < 0.0 {
            (0.0, VelocityRule::NoRealRoot)
        } else if k.d0 == 0.0 && k.c2 == 0.0 {
            (-k.c0 / k.c1, VelocityRule::LinearRoot)
        } else {
            (
                (-k.c1 + disc.sqrt()) / (2.0 * k.c2),
                VelocityRule::QuadraticRoot,
            )
        };
    }

    // Steps 3 and 4: guards at extreme CE lengths.
    if l < 0.01 * l_opt {
        v = 0.0;
        rule = VelocityRule::ShortLengthGuard;
    }
    if l > 1.99 * l_opt {
        let tendon_stiffness = tendon_toe_stiffness_n_per_m(params, derived, tendon);
        v = if tendon_stiffness > 0.0 {
            u / (1.0 + parallel_elastic_stiffness_n_per_m(params, derived, l) / tendon_stiffness)
        } else {
            0.0
        };
        rule = VelocityRule::LongLengthSplit;
    }

    // Step 5: forces with the final v.
    let contractile_force_n =
        if branch == ContractionBranch::Eccentric && elastic.active_fraction == 0.0 {
            0.0
        } else {
            f_max
                * ((elastic.active_fraction + hill.a_relative) / (1.0 - v / (l_opt * hill.b_per_s))
                    - hill.a_relative)
        };
    let serial_damping_force_n = serial_damping_force_n(
        params,
        derived,
        contractile_force_n,
        elastic.parallel_elastic_force_n,
        u,
        v,
    );
    Contraction {
        velocity_m_per_s: v,
        rule,
        branch,
        hill,
        isometric_multiplier,
        tendon_length_m: tendon,
        contractile_force_n,
        parallel_elastic_force_n: elastic.parallel_elastic_force_n,
        serial_elastic_force_n: elastic.serial_elastic_force_n,
        serial_damping_force_n,
        force_n: elastic.serial_elastic_force_n + serial_damping_force_n,
    }
}
