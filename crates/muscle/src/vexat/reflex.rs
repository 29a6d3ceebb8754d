//! The delayed stretch reflex of `umat43`'s `ctrlType = 3` (`vexat.md` §4.1, §7.13): a ring
//! buffer of past CE lengths `(t, lceATN)`, the delayed length read from it by linear
//! interpolation, and the latching on/off law that turns it into an excitation.
//!
//! The reflex compares the CE length of `ctrlDelay` seconds ago with a reference length `ref`
//! (the CE length at the start): above `(1 + ctrlThresh)·ref` the excitation is 1; it stays 1
//! while the delayed length is at least `ref` (the latch); otherwise it is the default
//! excitation `exDefault`. When and how the model calls these pieces (the first cycles, the
//! reference length) is in [`super::Vexat`].

use super::params::VexatParams;
use crate::error::ParamError;

/// `nhv`, the number of history variables of the benchmark's material card (`vexat.md` §2.1),
/// which sets the size of the ring buffer.
pub const HISTORY_VARIABLE_COUNT: usize = 1000;

/// The history variable where the ring buffer starts, 150 (`vexat.md` §1.3, §7.13).
pub const RING_BUFFER_FIRST_HISTORY_VARIABLE: usize = 150;

/// `N = floor((nhv − 150 − 4)/2)`: the number of samples the ring buffer holds, 423 for
/// `nhv = 1000` (`vexat.md` §7.13; two blocks of N values, times and lengths, fit in the
/// history variables from 150 on with spare slots at their ends).
pub const RING_BUFFER_LEN: usize =
    (HISTORY_VARIABLE_COUNT - RING_BUFFER_FIRST_HISTORY_VARIABLE - 4) / 2;

/// The card values of the reflex controller (`vexat.md` §2.4, §7.13).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReflexSettings {
    /// `ctrlDelay`, `cm(30)`, s: how long ago the CE length is that the reflex reacts to
    /// (0: the current length).
    pub reflex_delay_s: f64,
    /// `ctrlThresh`, `cm(31)`: the reflex switches on when the delayed CE length exceeds the
    /// reference length by this fraction.
    pub reflex_threshold: f64,
    /// `exDefault`, `cm(2)`, in `[0, 1]`: the excitation while the reflex is off (and, as for
    /// every control type, before `ctrlOnTime` and at initialisation).
    pub default_excitation: f64,
}

impl ReflexSettings {
    /// The settings of the card: `ctlDelay` and `ctlThrsh` of the `[vexat.card_only]` table,
    /// `exDefault` of the `[vexat]` table.
    pub fn from_card(params: &VexatParams) -> Self {
        Self {
            reflex_delay_s: params.card_only.reflex_delay_s,
            reflex_threshold: params.card_only.reflex_threshold,
            default_excitation: params.default_excitation,
        }
    }

    /// Checks the values (delay finite and non-negative, threshold finite, default
    /// excitation in `[0, 1]`); the error names the parameter file of `params`.
    pub fn validate(&self, params: &VexatParams) -> Result<(), ParamError> {
        let out_of_range = |field: &str, value: f64, expected: &str| ParamError::OutOfRange {
            file: params.file.clone(),
            table: "the reflex settings of this [vexat] table".to_string(),
            field: field.to_string(),
            value,
            expected: expected.to_string(),
        };
        if !(self.reflex_delay_s.is_finite() && self.reflex_delay_s >= 0.0) {
            return Err(out_of_range(
                "reflex_delay_s",
                self.reflex_delay_s,
                "[0, ∞) s",
            ));
        }
        if !self.reflex_threshold.is_finite() {
            return Err(out_of_range(
                "reflex_threshold",
                self.reflex_threshold,
                "the finite numbers",
            ));
        }
        if !(0.0..=1.0).contains(&self.default_excitation) {
            return Err(out_of_range(
                "default_excitation",
                self.default_excitation,
                "[0, 1]",
            ));
        }
        Ok(())
    }
}

/// The reflex's excitation law (`vexat.md` §7.13) at time `time_s`, from the CE length the
/// reflex sees (`lceATN` delayed by `ctrlDelay`, or the current one without delay), the
/// reference length `ref` and the previous call's excitation:
///
/// * before `ctrlDelay`: `exDefault`;
/// * `1` if the length is at least `(1 + ctrlThresh)·ref`;
/// * else `1` if the length is at least `ref` and the previous excitation was at least 1 (the
///   latch);
/// * else `exDefault`.
#[inline]
pub fn reflex_excitation(
    settings: &ReflexSettings,
    time_s: f64,
    seen_ce_length_norm: f64,
    reference_ce_length_norm: f64,
    previous_excitation: f64,
) -> f64 {
    let on = seen_ce_length_norm >= (1.0 + settings.reflex_threshold) * reference_ce_length_norm;
    let latched = seen_ce_length_norm >= reference_ce_length_norm && previous_excitation >= 1.0;
    if time_s >= settings.reflex_delay_s && (on || latched) {
        1.0
    } else {
        settings.default_excitation
    }
}

/// The ring buffer of `(t, value)` samples from which the reflex reads the CE length of
/// `ctrlDelay` seconds ago (`vexat.md` §7.13, history variables 50–55, 60 and 150…).
///
/// It holds [`RING_BUFFER_LEN`] samples, allocated once by [`DelayRingBuffer::new`]. The
/// first [`DelayRingBuffer::record`] after creation or [`DelayRingBuffer::clear`] zeroes the
/// buffer and stores its sample at index 0; later ones store a sample, at the next index
/// (cyclically), whenever `t ≥ t_last + 1.1·ctrlDelay/N`, so that the N samples span 1.1 times
/// the delay. [`DelayRingBuffer::delayed_value`] scans forward, cyclically, from the interval
/// it used last for the interval `[t_i, t_{i+1})` that holds `t − ctrlDelay` and interpolates
/// linearly in it.
#[derive(Debug, Clone, PartialEq)]
pub struct DelayRingBuffer {
    delay_s: f64,
    sample_interval_s: f64,
    times_s: Box<[f64]>,
    values: Box<[f64]>,
    /// Index of the newest sample (history variable 53).
    newest: usize,
    /// Start index of the interval the last look-up found (history variable 54).
    scan: usize,
    /// Whether the first sample has been stored (history variable 52 set to 150).
    started: bool,
}

impl DelayRingBuffer {
    /// An empty buffer for a delay of `delay_s` (≥ 0): the one allocation of the reflex.
    pub fn new(delay_s: f64) -> Self {
        Self {
            delay_s,
            // Association as in the source: (ctrlDelay·1.1)/N.
            sample_interval_s: delay_s * 1.1 / RING_BUFFER_LEN as f64,
            times_s: vec![0.0; RING_BUFFER_LEN].into_boxed_slice(),
            values: vec![0.0; RING_BUFFER_LEN].into_boxed_slice(),
            newest: 0,
            scan: 1,
            started: false,
        }
    }

    /// The delay, s.
    pub fn delay_s(&self) -> f64 {
        self.delay_s
    }

    /// `1.1·ctrlDelay/N`, s: the least time between two samples.
    pub fn sample_interval_s(&self) -> f64 {
        self.sample_interval_s
    }

    /// Empties the buffer: the next [`DelayRingBuffer::record`] starts it again.
    pub fn clear(&mut self) {
        self.started = false;
    }

    /// The newest sample `(t, value)`, if any.
    pub fn newest_sample(&self) -> Option<(f64, f64)> {
        self.started
            .then(|| (self.times_s[self.newest], self.values[self.newest]))
    }

    /// Offers the value at `time_s`: stored if the buffer is empty (after zeroing it, at
    /// index 0, where the scan for the delayed value starts one index later) or if at least
    /// [`DelayRingBuffer::sample_interval_s`] has passed since the newest sample.
    pub fn record(&mut self, time_s: f64, value: f64) {
        if !self.started {
            self.times_s.fill(0.0);
            self.values.fill(0.0);
            self.newest = 0;
            self.scan = 1;
            self.times_s[0] = time_s;
            self.values[0] = value;
            self.started = true;
        }
        if time_s >= self.times_s[self.newest] + self.sample_interval_s {
            self.newest = (self.newest + 1) % RING_BUFFER_LEN;
            self.times_s[self.newest] = time_s;
            self.values[self.newest] = value;
        }
    }

    /// The value at `time_s − delay`, interpolated linearly in the first interval
    /// `[t_i, t_{i+1})` (indices taken cyclically) that holds it, scanning at most N intervals
    /// forward from the one found last. `None` if the buffer is empty or no interval holds it
    /// (time that went backwards). Slots never written hold `(0, 0)`, as the zeroed history
    /// variables of the source do, and take part in the scan like stored samples.
    pub fn delayed_value(&mut self, time_s: f64) -> Option<f64> {
        if !self.started {
            return None;
        }
        let delayed_time_s = time_s - self.delay_s;
        for _ in 0..RING_BUFFER_LEN {
            let i0 = self.scan;
            let i1 = (i0 + 1) % RING_BUFFER_LEN;
            let (t0, t1) = (self.times_s[i0], self.times_s[i1]);
            if delayed_time_s >= t0 && delayed_time_s < t1 {
                let fraction = (delayed_time_s - t0) / (t1 - t0);
                let (v0, v1) = (self.values[i0], self.values[i1]);
                return Some(v0 + fraction * (v1 - v0));
            }
            self.scan = i1;
        }
        None
    }
}
