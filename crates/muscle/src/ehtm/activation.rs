//! Activation dynamics of the EHTM (`ehtm_mat156.md` §B.10): the first-order law (`ActOpt = 1`,
//! the benchmark's) and Hatze's law (`ActOpt = 2`, the archived cat and piglet runs).
//!
//! Both are advanced by one explicit Euler step per cycle with the excitation at the new time
//! (§B.8). A prescribed activation (`ActOpt = 0`) bypasses them.

/// How excitation becomes activation (`ActOpt`, cm 1, with its constants in cm 3–7).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ActivationDynamics {
    /// `ActOpt = 1`: the first-order ODE (called "Zajac" in the source).
    FirstOrder(FirstOrderActivation),
    /// `ActOpt = 2`: Hatze's law through the free calcium concentration γ.
    Hatze(HatzeActivation),
}

impl ActivationDynamics {
    /// q0 (cm 3): the activation at rest, and the initial activation (§B.9).
    pub fn minimum_activation(&self) -> f64 {
        match self {
            Self::FirstOrder(law) => law.minimum_activation,
            Self::Hatze(law) => law.minimum_activation,
        }
    }
}

/// The first-order activation law, `ActOpt = 1` (`ehtm_mat156.md` §B.10):
///
/// ```text
/// dq/dt = (1/τ_q)·[S − S·(1 − β_q)·(q − q0) − β_q·(q − q0)]
/// ```
///
/// Rise time constant τ_q, decay time constant τ_q/β_q; the activation does not saturate at 1:
/// its steady state is `q0 + S/(S·(1 − β_q) + β_q)` (1 + q0 at S = 1).
///
/// ```
/// use muscle::ehtm::FirstOrderActivation;
/// let law = FirstOrderActivation {
///     minimum_activation: 1e-4,
///     time_constant_s: 0.025,
///     deactivation_rate_ratio: 0.5,
/// };
/// assert!((law.steady_state(1.0) - 1.0001).abs() < 1e-15);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FirstOrderActivation {
    /// q0 (cm 3): activation at zero excitation, in (0, 1). 1e-4 in the benchmark.
    pub minimum_activation: f64,
    /// τ_q (cm 4), s: activation (rise) time constant. 0.025 in the benchmark.
    pub time_constant_s: f64,
    /// β_q (cm 5): ratio of the deactivation to the activation rate, so deactivation has the
    /// time constant τ_q/β_q. 0.5 in the benchmark.
    pub deactivation_rate_ratio: f64,
}

impl FirstOrderActivation {
    /// dq/dt, 1/s, at activation `q` and excitation `s` (§B.10).
    #[inline]
    pub fn rate_per_s(&self, activation: f64, excitation: f64) -> f64 {
        let above_rest = activation - self.minimum_activation;
        let s = excitation;
        (s - s * (1.0 - self.deactivation_rate_ratio) * above_rest
            - self.deactivation_rate_ratio * above_rest)
            / self.time_constant_s
    }

    /// One explicit Euler step: `q_n = q_{n−1} + Δt·dq/dt(q_{n−1}, S_n)` (§B.10).
    #[inline]
    pub fn advance(&self, activation: f64, excitation: f64, dt_s: f64) -> f64 {
        activation + dt_s * self.rate_per_s(activation, excitation)
    }

    /// The activation that a constant excitation `s` settles at:
    /// `q0 + S/(S·(1 − β_q) + β_q)` (§B.10).
    pub fn steady_state(&self, excitation: f64) -> f64 {
        let s = excitation;
        self.minimum_activation
            + s / (s * (1.0 - self.deactivation_rate_ratio) + self.deactivation_rate_ratio)
    }
}

/// Hatze's activation law, `ActOpt = 2` (`ehtm_mat156.md` §B.10), per cycle:
///
/// ```text
/// γ_n = γ_{n−1} + Δt·m·(S_n − γ_{n−1})
/// ρ_n = c·η·(k − 1)/(k − l_n/l_CE,opt) · (l_n/l_CE,opt)
/// q_n = (q0 + (ρ_n·γ_n)³) / (1 + (ρ_n·γ_n)³)
/// ```
///
/// with `l_n` the stored CE length (already advanced to `t_n`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HatzeActivation {
    /// q0 (cm 3): activation at zero calcium, in (0, 1). 1e-4 (cat card) or 0.005 (piglet).
    pub minimum_activation: f64,
    /// c (cm 4), mol/l: Hatze's calcium constant. 1.373e-4 in the archived runs.
    pub calcium_scale_mol_per_l: f64,
    /// η (cm 5), l/mol: Hatze's calcium sensitivity. 5.27e4 in the archived runs.
    pub calcium_sensitivity_l_per_mol: f64,
    /// k (cm 6): length-dependence constant of ρ, greater than 1 and than l_CE/l_CE,opt.
    /// 2.9 in the archived runs.
    pub length_dependence_constant: f64,
    /// m (cm 7), 1/s: rate constant of the free calcium concentration. 22.54 (cat) or 11.3
    /// (piglet).
    pub calcium_rate_constant_per_s: f64,
}

impl HatzeActivation {
    /// One explicit Euler step of the relative free calcium concentration γ with the
    /// excitation `s` at the new time.
    #[inline]
    pub fn advance_calcium(&self, calcium: f64, excitation: f64, dt_s: f64) -> f64 {
        calcium + dt_s * self.calcium_rate_constant_per_s * (excitation - calcium)
    }

    /// The activation q at calcium γ and normalised CE length `l/l_CE,opt`.
    #[inline]
    pub fn activation(&self, calcium: f64, normalized_contractile_length: f64) -> f64 {
        let k = self.length_dependence_constant;
        let x = normalized_contractile_length;
        let rho = self.calcium_scale_mol_per_l * self.calcium_sensitivity_l_per_mol * (k - 1.0)
            / (k - x)
            * x;
        let drive = rho * calcium;
        let cubed = drive * drive * drive;
        (self.minimum_activation + cubed) / (1.0 + cubed)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const BENCHMARK: FirstOrderActivation = FirstOrderActivation {
        minimum_activation: 1e-4,
        time_constant_s: 0.025,
        deactivation_rate_ratio: 0.5,
    };

    #[test]
    fn first_order_step_by_hand() {
        // q = q0, S = 1: dq/dt = 1/τ_q = 40 1/s; one step of 5e-5 s adds 2e-3.
        let q = BENCHMARK.advance(1e-4, 1.0, 5e-5);
        assert!((q - (1e-4 + 2e-3)).abs() < 1e-17);
        // S = 0 from q0 + 0.5: dq/dt = −β_q·0.5/τ_q = −10 1/s.
        assert!((BENCHMARK.rate_per_s(0.5001, 0.0) + 10.0).abs() < 1e-12);
    }

    #[test]
    fn first_order_settles_at_its_steady_state() {
        let mut q = BENCHMARK.minimum_activation;
        for _ in 0..200_000 {
            q = BENCHMARK.advance(q, 0.3, 5e-5);
        }
        assert!((q - BENCHMARK.steady_state(0.3)).abs() < 1e-13);
    }

    #[test]
    fn hatze_at_zero_calcium_is_the_floor() {
        let law = HatzeActivation {
            minimum_activation: 0.005,
            calcium_scale_mol_per_l: 1.373e-4,
            calcium_sensitivity_l_per_mol: 5.27e4,
            length_dependence_constant: 2.9,
            calcium_rate_constant_per_s: 11.3,
        };
        assert_eq!(law.activation(0.0, 1.0), 0.005);
        // ρ(1) = c·η, and γ = 1/ρ gives (ργ)³ = 1: q = (q0 + 1)/2.
        let rho = 1.373e-4 * 5.27e4;
        assert!((law.activation(1.0 / rho, 1.0) - 1.005 / 2.0).abs() < 1e-15);
        // γ relaxes towards S with rate m: one step of 0.01 s from 0 with S = 1 gives 0.113.
        assert!((law.advance_calcium(0.0, 1.0, 0.01) - 0.113).abs() < 1e-16);
    }
}
