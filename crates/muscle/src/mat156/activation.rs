//! The two-stage activation filter of the benchmark's MAT_156 decks (`ehtm_mat156.md` §A.5).

/// Time constants of the filter (the OpenHBM/ViVA `ode` function of Putra et al. 2019).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActivationFilterParams {
    /// τ_e: time constant of the excitation stage, s (0.040 in the benchmark).
    pub excitation_time_constant_s: f64,
    /// τ used by the activation stage while the excitation stage is at or above it, s (0.040).
    pub activation_rise_time_constant_s: f64,
    /// τ used by the activation stage while the excitation stage is below it, s (0.080).
    pub activation_fall_time_constant_s: f64,
}

/// State of the filter: the excitation stage `n_e` and the activation stage `n_a`, both 0 at
/// the start.
///
/// One update per solver cycle, explicit Euler, in this order (§A.5):
///
/// ```text
/// n_e ← n_e + dt·(u − n_e)/τ_e
/// τ   = τ_fall if n_e < n_a else τ_rise     (with the new n_e)
/// n_a ← n_a + dt·(n_e − n_a)/τ
/// a   = clamp(n_a, 0, 1)
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ActivationFilter {
    /// `n_e`, the excitation stage.
    pub excitation_stage: f64,
    /// `n_a`, the activation stage (unclamped).
    pub activation_stage: f64,
}

impl ActivationFilter {
    /// Advances the filter by `dt_s` with the stimulation `u` at the new time and returns the
    /// activation `clamp(n_a, 0, 1)`.
    #[inline]
    pub fn update(&mut self, params: &ActivationFilterParams, u: f64, dt_s: f64) -> f64 {
        let ne = self.excitation_stage
            + dt_s * (u - self.excitation_stage) / params.excitation_time_constant_s;
        let tau = if ne < self.activation_stage {
            params.activation_fall_time_constant_s
        } else {
            params.activation_rise_time_constant_s
        };
        let na = self.activation_stage + dt_s * (ne - self.activation_stage) / tau;
        self.excitation_stage = ne;
        self.activation_stage = na;
        self.activation()
    }

    /// The current activation, `clamp(n_a, 0, 1)`.
    #[inline]
    pub fn activation(&self) -> f64 {
        self.activation_stage.clamp(0.0, 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const BENCHMARK: ActivationFilterParams = ActivationFilterParams {
        excitation_time_constant_s: 0.040,
        activation_rise_time_constant_s: 0.040,
        activation_fall_time_constant_s: 0.080,
    };

    #[test]
    fn first_steps_by_hand() {
        let mut f = ActivationFilter::default();
        // dt = 0 (the call at t = 0) leaves the state at 0.
        assert_eq!(f.update(&BENCHMARK, 1.0, 0.0), 0.0);
        // u = 1, dt = 1e-4: n_e = 1e-4/0.04 = 0.0025, rising: n_a = 1e-4·0.0025/0.04 = 6.25e-6.
        let a = f.update(&BENCHMARK, 1.0, 1e-4);
        assert!((f.excitation_stage - 0.0025).abs() < 1e-18);
        assert!((a - 6.25e-6).abs() < 1e-20);
    }

    #[test]
    fn falls_with_the_slow_time_constant() {
        let mut f = ActivationFilter {
            excitation_stage: 0.5,
            activation_stage: 0.5,
        };
        // u = 0: n_e = 0.5 − 1e-3·0.5/0.04 = 0.4875 < n_a, so τ = 0.08:
        // n_a = 0.5 + 1e-3·(0.4875 − 0.5)/0.08 = 0.5 − 1.5625e-4.
        let a = f.update(&BENCHMARK, 0.0, 1e-3);
        assert!((a - (0.5 - 1.5625e-4)).abs() < 1e-15);
    }

    #[test]
    fn settles_at_the_stimulation() {
        let mut f = ActivationFilter::default();
        for _ in 0..100_000 {
            f.update(&BENCHMARK, 0.215565, 1e-4);
        }
        assert!((f.activation() - 0.215565).abs() < 1e-12);
    }
}
