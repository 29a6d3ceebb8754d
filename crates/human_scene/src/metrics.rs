//! What a run measures: for the sled, the forward excursions relative to the sled, the head
//! pitch and the upper-neck section loads; for the falls, the impact velocities, the time to
//! pelvis contact and the hip contact force.
//!
//! * Excursions are the forward (x) displacements of a point relative to the sled, from its
//!   position at t = 0: head centre of mass, T1 (the C7/T1 joint centre, the neck link's
//!   origin) and pelvis centre of mass.
//! * Head pitch is the head's rotation about the medio-lateral axis from its initial
//!   orientation, forward flexion positive.
//! * Upper-neck loads are the section force and moment that the neck transmits to the head at
//!   the C0/C1 joint centre, muscles included, by Newton–Euler on the head (the way the
//!   volunteer studies compute them from head kinematics): `F = m(a − g)`,
//!   `M = dH/dt + (r_com − r_C0C1) × F`. Accelerations and `dH/dt` are central differences of
//!   the step-end velocities, low-pass filtered by a zero-phase second-order Butterworth filter
//!   run forwards and backwards at [`NECK_LOAD_CUTOFF_HZ`] (the −3 dB frequency of SAE J211
//!   channel class 60).
//! * Fall impact velocities are the vertical velocities of the pelvis, head and hand (the
//!   forearm-and-hand segment's centre of mass) at the step before each first touches the
//!   floor; the hip contact force is the floor's contact force on the pelvis and thighs.

use serde::Serialize;

/// Cut-off of the neck-load filter, Hz.
pub const NECK_LOAD_CUTOFF_HZ: f64 = 100.0;

/// A peak value and when it occurs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Peak {
    /// The value.
    pub value: f64,
    /// Its time, s.
    pub time_s: f64,
}

impl Peak {
    /// The largest of `values` (paired with `times`), or `None` for no samples.
    pub fn max_of(times: &[f64], values: impl IntoIterator<Item = f64>) -> Option<Self> {
        times
            .iter()
            .zip(values)
            .filter(|(_, v)| v.is_finite())
            .fold(None, |best: Option<Peak>, (&t, v)| match best {
                Some(b) if b.value >= v => Some(b),
                _ => Some(Peak {
                    value: v,
                    time_s: t,
                }),
            })
    }
}

/// The sled run's summary quantities.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SledMetrics {
    /// Peak forward excursion of the head centre of mass relative to the sled, m.
    pub head_excursion_m: Peak,
    /// Peak forward excursion of T1 relative to the sled, m.
    pub t1_excursion_m: Peak,
    /// Peak forward excursion of the pelvis centre of mass relative to the sled, m.
    pub pelvis_excursion_m: Peak,
    /// Peak forward head pitch (flexion), deg.
    pub head_pitch_deg: Peak,
    /// Peak magnitude of the upper-neck section force, N.
    pub neck_force_n: Peak,
    /// Peak magnitude of the upper-neck section moment, N·m.
    pub neck_moment_n_m: Peak,
    /// Largest drift of the head, T1 and pelvis relative to the sled before the pulse, m.
    pub pre_pulse_drift_m: f64,
    /// Peak belt tension of each band, N.
    pub belt_tension_n: Vec<(String, Peak)>,
}

/// The fall run's summary quantities.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FallMetrics {
    /// Vertical velocity of the pelvis centre of mass at its first floor contact, m/s
    /// (negative: downwards); `None` if it never touches.
    pub pelvis_impact_velocity_m_per_s: Option<f64>,
    /// The same for the head.
    pub head_impact_velocity_m_per_s: Option<f64>,
    /// The same for the first hand to touch (forearm-and-hand centre of mass).
    pub hand_impact_velocity_m_per_s: Option<f64>,
    /// Time from the perturbation (t = 0) to the first pelvis contact, s.
    pub time_to_pelvis_contact_s: Option<f64>,
    /// Time of the first hand contact, s.
    pub time_to_hand_contact_s: Option<f64>,
    /// Peak floor contact force on the pelvis and thighs, N.
    pub hip_contact_force_n: Option<Peak>,
}

/// The quantities of one run.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Metrics {
    /// A sled run.
    Sled(SledMetrics),
    /// A fall.
    Fall(FallMetrics),
}

/// Coefficients of a second-order Butterworth low-pass biquad (bilinear transform with
/// pre-warping) for sampling interval `dt_s` and cut-off `cutoff_hz`.
fn butterworth(dt_s: f64, cutoff_hz: f64) -> ([f64; 3], [f64; 2]) {
    let k = (std::f64::consts::PI * cutoff_hz * dt_s).tan();
    let q = std::f64::consts::FRAC_1_SQRT_2;
    let norm = 1.0 / (1.0 + k / q + k * k);
    let b0 = k * k * norm;
    (
        [b0, 2.0 * b0, b0],
        [2.0 * (k * k - 1.0) * norm, (1.0 - k / q + k * k) * norm],
    )
}

fn biquad(x: &[f64], b: [f64; 3], a: [f64; 2]) -> Vec<f64> {
    let mut y = vec![0.0; x.len()];
    // Start at rest at the first sample's value (no start-up transient for a constant).
    let (mut x1, mut x2) = (
        x.first().copied().unwrap_or(0.0),
        x.first().copied().unwrap_or(0.0),
    );
    let (mut y1, mut y2) = (x1, x1);
    for (i, &xi) in x.iter().enumerate() {
        let yi = b[0] * xi + b[1] * x1 + b[2] * x2 - a[0] * y1 - a[1] * y2;
        y[i] = yi;
        x2 = x1;
        x1 = xi;
        y2 = y1;
        y1 = yi;
    }
    y
}

/// `x` low-pass filtered with zero phase: the Butterworth biquad forwards, then backwards.
pub fn zero_phase_low_pass(x: &[f64], dt_s: f64, cutoff_hz: f64) -> Vec<f64> {
    let (b, a) = butterworth(dt_s, cutoff_hz);
    let mut forward = biquad(x, b, a);
    forward.reverse();
    let mut both = biquad(&forward, b, a);
    both.reverse();
    both
}

/// Central differences of `x` sampled every `dt_s` (one-sided at the ends).
pub fn derivative(x: &[f64], dt_s: f64) -> Vec<f64> {
    let n = x.len();
    (0..n)
        .map(|i| match (i, n) {
            (_, 0 | 1) => 0.0,
            (0, _) => (x[1] - x[0]) / dt_s,
            (i, n) if i == n - 1 => (x[n - 1] - x[n - 2]) / dt_s,
            (i, _) => (x[i + 1] - x[i - 1]) / (2.0 * dt_s),
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn filter_passes_slow_and_stops_fast_signals() {
        let dt = 5e-4;
        let n = 2000;
        let sine = |f: f64| -> Vec<f64> {
            (0..n)
                .map(|i| (2.0 * std::f64::consts::PI * f * i as f64 * dt).sin())
                .collect()
        };
        let amplitude = |x: &[f64]| x[500..1500].iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        // 10 Hz passes almost unchanged; 1 kHz is cut by the 4th order (two passes) roll-off.
        assert!((amplitude(&zero_phase_low_pass(&sine(10.0), dt, 100.0)) - 1.0).abs() < 0.01);
        assert!(amplitude(&zero_phase_low_pass(&sine(1000.0), dt, 100.0)) < 0.02);
        // At the cut-off a forward-backward pass gives the square of −3 dB: 0.5.
        let at_cutoff = amplitude(&zero_phase_low_pass(&sine(100.0), dt, 100.0));
        assert!((at_cutoff - 0.5).abs() < 0.03, "{at_cutoff}");
        // A constant stays constant.
        assert!(
            zero_phase_low_pass(&[3.0; 50], dt, 100.0)
                .iter()
                .all(|v| (v - 3.0).abs() < 1e-12)
        );
    }

    #[test]
    fn derivative_of_a_parabola() {
        let dt = 0.01;
        let x: Vec<f64> = (0..10).map(|i| (i as f64 * dt).powi(2)).collect();
        let d = derivative(&x, dt);
        assert!((d[5] - 2.0 * 0.05).abs() < 1e-12);
    }

    #[test]
    fn peak_of_samples() {
        let p = Peak::max_of(&[0.0, 1.0, 2.0], [1.0, 3.0, 2.0]).unwrap();
        assert_eq!((p.value, p.time_s), (3.0, 1.0));
        assert!(Peak::max_of(&[], []).is_none());
    }
}
