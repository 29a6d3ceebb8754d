//! VEXAT's force control (`ctrlType = 2`) and delayed stretch reflex (`ctrlType = 3`,
//! `vexat.md` §7.13), checked against values worked out by hand from the spec's rules.

use muscle::params::ParameterFile;
use muscle::registry::{Initialization, ModelId, ModelOptions, build_model};
use muscle::vexat::{
    DelayRingBuffer, RING_BUFFER_LEN, ReflexSettings, Vexat, VexatParams, reflex_excitation,
};
use muscle::{Control, ModelError, MuscleInput, MuscleModel};

const DT: f64 = 5e-5;

fn hl2002_file() -> String {
    format!(
        "{}/../../models/catsoleus/hl2002.toml",
        env!("CARGO_MANIFEST_DIR")
    )
}

fn params() -> VexatParams {
    VexatParams::load(hl2002_file()).unwrap_or_else(|e| panic!("{e}"))
}

fn input(
    k: usize,
    path_length_m: f64,
    path_velocity_m_per_s: f64,
    control: Control,
) -> MuscleInput {
    MuscleInput {
        time_s: k as f64 * DT,
        path_length_m,
        path_velocity_m_per_s,
        control,
    }
}

fn diagnostic(model: &Vexat, name: &str) -> f64 {
    let i = model
        .diagnostic_names()
        .iter()
        .position(|n| *n == name)
        .unwrap();
    model.diagnostics()[i]
}

// ---------------------------------------------------------------- ring buffer

#[test]
fn ring_buffer_holds_423_samples_at_least_1_1_delay_over_n_apart() {
    // N = floor((1000 − 150 − 4)/2) = floor(846/2) = 423.
    assert_eq!(RING_BUFFER_LEN, 423);
    let mut buffer = DelayRingBuffer::new(0.025);
    // 1.1·0.025/423 = 0.0275/423 = 6.5011820330969…e-5 s.
    assert!((buffer.sample_interval_s() - 6.501_182_033_096_927e-5).abs() < 1e-18);
    assert_eq!(buffer.newest_sample(), None);
    assert_eq!(buffer.delayed_value(1.0), None);
    // At 5e-5 s per call the interval (6.5e-5 s) takes two calls: the first offer is stored,
    // then every second one (1e-4 s apart ≥ 6.5e-5 s, 5e-5 s is not).
    let mut stored = Vec::new();
    for k in 3..20 {
        let t = k as f64 * DT;
        buffer.record(t, k as f64);
        let newest = buffer.newest_sample().unwrap();
        if stored.last() != Some(&newest) {
            stored.push(newest);
        }
    }
    let kept: Vec<f64> = stored.iter().map(|s| s.1).collect();
    assert_eq!(kept, [3.0, 5.0, 7.0, 9.0, 11.0, 13.0, 15.0, 17.0, 19.0]);
}

#[test]
fn ring_buffer_interpolates_linearly_between_the_bracketing_samples() {
    // delay 0.1005 s at 1 ms per call: the interval 0.11055/423 s = 0.26 ms is shorter than
    // a call, so every call stores a sample; t − delay falls half-way between two samples.
    let delay = 0.1005;
    let mut buffer = DelayRingBuffer::new(delay);
    let value = |t: f64| t * t;
    for k in 0..=1000 {
        let t = k as f64 * 1e-3;
        buffer.record(t, value(t));
        if k == 300 {
            // t − delay = 0.1995 in [0.199, 0.200): (0.199² + 0.200²)/2 = 0.0398005.
            let got = buffer.delayed_value(t).unwrap();
            assert!((got - 0.0398005).abs() < 1e-12, "{got}");
        }
    }
    // After 1001 samples the buffer of 423 has wrapped twice: t = 1 s reads 0.8995, between
    // 0.899 and 0.900: (0.808201 + 0.81)/2 = 0.8091005.
    let got = buffer.delayed_value(1.0).unwrap();
    assert!((got - 0.8091005).abs() < 1e-12, "{got}");
    // A linear signal is reproduced exactly: 1 + 2·(0.9502 − 0.1005) = 2.6994 (t = 0.9502 s
    // falls between the samples of 0.950 and 0.951, offered 0.2 ms later than the last).
    let mut ramp = DelayRingBuffer::new(delay);
    for k in 0..=950 {
        let t = k as f64 * 1e-3;
        ramp.record(t, 1.0 + 2.0 * t);
    }
    let got = ramp.delayed_value(0.9502).unwrap();
    assert!((got - 2.6994).abs() < 1e-12, "{got}");
    // Time that went back before the oldest sample: no interval holds it.
    assert_eq!(ramp.delayed_value(0.2), None);
}

#[test]
fn ring_buffer_reads_the_zeroed_slots_before_its_first_sample() {
    // First sample (t = 0.01 s, value 1) at index 0, the scan starting at index 1: a delayed
    // time of 0.005 s, before the first sample, is found in the interval from the last,
    // never written slot (t = 0, value 0) to index 0: 0 + (0.005/0.01)·(1 − 0) = 0.5.
    let mut buffer = DelayRingBuffer::new(0.1005);
    for k in 10..=105 {
        buffer.record(k as f64 * 1e-3, 1.0);
    }
    let got = buffer.delayed_value(0.1055).unwrap();
    assert!((got - 0.5).abs() < 1e-12, "{got}");
    buffer.clear();
    assert_eq!(buffer.newest_sample(), None);
}

// ---------------------------------------------------------------- reflex law

#[test]
fn reflex_law_switches_on_above_the_threshold_and_latches_down_to_the_reference() {
    let s = ReflexSettings {
        reflex_delay_s: 0.025,
        reflex_threshold: 0.075,
        default_excitation: 0.02,
    };
    let law = |t, seen, previous| reflex_excitation(&s, t, seen, 1.0, previous);
    // Before the delay: the default whatever the length.
    assert_eq!(law(0.024, 2.0, 1.0), 0.02);
    // Above (1 + 0.075)·1.0 = 1.075: on, whatever came before.
    assert_eq!(law(0.025, 1.08, 0.02), 1.0);
    // Between ref and 1.075·ref: on only if the last excitation was on (the latch).
    assert_eq!(law(0.1, 1.05, 1.0), 1.0);
    assert_eq!(law(0.1, 1.0, 1.0), 1.0);
    assert_eq!(law(0.1, 1.05, 0.02), 0.02);
    assert_eq!(law(0.1, 1.05, 0.99), 0.02);
    // Below ref: off.
    assert_eq!(law(0.1, 0.99, 1.0), 0.02);
}

// ---------------------------------------------------------------- force control

#[test]
fn force_control_outputs_the_force_and_integrates_the_states_passively() {
    // ctrlType 2 integrates with e = a = 0 (§7.14): the states are those of ctrlType 1 with
    // u = 0, while the output is the given force; up to ctrlOnTime (here 1 ms) the output is 0
    // (§4.1 sets ctrlForce only after it) and e = a = exDefault for both.
    let mut p = params();
    p.control_onset_time_s = 1e-3;
    let mut forced = Vexat::new(p.clone(), Initialization::AsCompiled).unwrap();
    let mut passive = Vexat::new(p.clone(), Initialization::AsCompiled).unwrap();
    let lp0 = p.initial_path_length_m;
    let mut lp_previous = lp0;
    for k in 0..4000 {
        // Stretch by 2 mm over 0.1 s from t = 0.05 s.
        let t = k as f64 * DT;
        let lp = lp0 + 0.002 * ((t - 0.05) / 0.1).clamp(0.0, 1.0);
        let vp = if k == 0 { 0.0 } else { (lp - lp_previous) / DT };
        lp_previous = lp;
        let (a, b) = if k == 0 {
            (
                forced.initialize(&input(k, lp, vp, Control::Force(12.5))),
                passive.initialize(&input(k, lp, vp, Control::Activation(0.0))),
            )
        } else {
            (
                forced.step(&input(k, lp, vp, Control::Force(12.5)), DT),
                passive.step(&input(k, lp, vp, Control::Activation(0.0)), DT),
            )
        };
        let (a, b) = (a.unwrap(), b.unwrap());
        assert_eq!(forced.state(), passive.state(), "states at k = {k}");
        assert_eq!(a.activation, b.activation);
        match k {
            0 | 1 => assert_eq!(a.force_n, None),
            _ if t <= 1e-3 => assert_eq!(a.force_n, Some(0.0), "k = {k}"),
            _ => assert_eq!(a.force_n, Some(12.5), "k = {k}"),
        }
        if k >= 2 {
            // The tendon force is still computed (and is the passive one).
            let ft = diagnostic(&forced, "tendon_force_norm") * p.max_isometric_force_n;
            assert_eq!(Some(ft), b.force_n);
        }
    }
    assert_eq!(forced.state()[0], 0.0, "activation stays 0");
}

#[test]
fn force_control_is_a_clear_error_for_the_other_models_and_must_be_finite() {
    let file = ParameterFile::load(hl2002_file()).unwrap();
    let options = ModelOptions::default();
    let force = MuscleInput {
        time_s: 0.0,
        path_length_m: 0.08,
        path_velocity_m_per_s: 0.0,
        control: Control::Force(5.0),
    };
    for (kind, name) in [(ModelId::MAT156, "mat156"), (ModelId::EHTM, "ehtm")] {
        let mut m = build_model(kind, &file, &options).unwrap();
        let want = ModelError::UnsupportedControl {
            model: name,
            control: "force",
        };
        assert_eq!(m.initialize(&force), Err(want.clone()));
        let mut started = build_model(kind, &file, &options).unwrap();
        started
            .initialize(&MuscleInput {
                control: Control::Activation(0.0),
                ..force
            })
            .unwrap();
        let later = MuscleInput {
            time_s: 1e-4,
            ..force
        };
        assert_eq!(started.step(&later, 1e-4), Err(want));
    }
    let mut v = Vexat::new(params(), Initialization::AsCompiled).unwrap();
    let bad = MuscleInput {
        control: Control::Force(f64::NAN),
        ..force
    };
    assert!(matches!(
        v.initialize(&bad),
        Err(ModelError::InvalidInput {
            quantity: "control",
            ..
        })
    ));
    // Forces outside [0, 1] are fine.
    v.initialize(&MuscleInput {
        control: Control::Force(-40.0),
        ..force
    })
    .unwrap();
}

// ---------------------------------------------------------------- the reflex in the model

fn reflex_model_with(initialization: Initialization, default_excitation: f64) -> Vexat {
    let p = params();
    let settings = ReflexSettings {
        default_excitation,
        ..ReflexSettings::from_card(&p)
    };
    Vexat::new(p, initialization)
        .unwrap()
        .with_reflex(settings)
        .unwrap()
}

fn reflex_model(default_excitation: f64) -> Vexat {
    reflex_model_with(Initialization::AsCompiled, default_excitation)
}

#[test]
fn reflex_settings_come_from_the_card_and_are_checked() {
    let p = params();
    let s = ReflexSettings::from_card(&p);
    // hl2002.toml: ctlDelay 0.025, ctlThrsh 0.075, exDefault 0.0 (vexat.md §2.4).
    assert_eq!(
        s,
        ReflexSettings {
            reflex_delay_s: 0.025,
            reflex_threshold: 0.075,
            default_excitation: 0.0,
        }
    );
    let m = reflex_model(0.05);
    assert_eq!(m.params().default_excitation, 0.05);
    for bad in [
        ReflexSettings {
            reflex_delay_s: -1.0,
            ..s
        },
        ReflexSettings {
            reflex_threshold: f64::INFINITY,
            ..s
        },
        ReflexSettings {
            default_excitation: 1.5,
            ..s
        },
    ] {
        let built = Vexat::new(p.clone(), Initialization::AsCompiled)
            .unwrap()
            .with_reflex(bad);
        assert!(built.is_err(), "{bad:?}");
    }
}

#[test]
fn reflex_skips_the_second_initialisation_within_five_percent() {
    let p = params();
    let lp0 = p.initial_path_length_m;
    // The intended start-up: its search does not stop at the remembered candidates of the
    // first call (§5.8), so a second initialisation with other inputs moves the states.
    let mut reflex = reflex_model_with(Initialization::Intended, 0.0);
    let mut plain = Vexat::new(p, Initialization::Intended).unwrap();
    // The second call comes with a path 0.1 mm longer and moving at 2 m/s: the plain model
    // solves its states again (§5.1), the reflex keeps those of the first call (§5.1 item 1).
    let first = input(0, lp0, 0.0, Control::Activation(0.0));
    let second = input(1, lp0 + 1e-4, 2.0, Control::Activation(0.0));
    reflex.initialize(&first).unwrap();
    plain.initialize(&first).unwrap();
    let after_first = reflex.state().to_vec();
    assert_eq!(after_first, plain.state());
    assert_eq!(reflex.step(&second, DT).unwrap().force_n, None);
    plain.step(&second, DT).unwrap();
    assert_eq!(reflex.state(), after_first);
    assert_ne!(plain.state(), after_first);
    // More than 5 % away (1.06·lp0): initialised again.
    let mut far = reflex_model_with(Initialization::Intended, 0.0);
    far.initialize(&first).unwrap();
    let before = far.state().to_vec();
    far.step(&input(1, 1.06 * lp0, 0.0, Control::Activation(0.0)), DT)
        .unwrap();
    assert_ne!(far.state(), before);
}

/// One call of a reflex run, as the test sees it.
struct Call {
    time_s: f64,
    /// `lceATN` the call found (the state it was evaluated at).
    ce_length: f64,
    excitation: f64,
}

#[test]
fn reflex_fires_after_the_delay_latches_and_releases_below_the_reference() {
    // HL2002 at lp0, passive; the path is stretched by 8 mm over 50 ms from t = 0.1 s, held,
    // and shortened to 4 mm below lp0 over 50 ms from t = 0.3 s. exDefault = 0.02.
    let p = params();
    let lp0 = p.initial_path_length_m;
    let path = |t: f64| {
        lp0 + 0.008 * ((t - 0.1) / 0.05).clamp(0.0, 1.0)
            - 0.012 * ((t - 0.3) / 0.05).clamp(0.0, 1.0)
    };
    let default = 0.02;
    let mut m = reflex_model(default);
    let mut calls = Vec::new();
    let steps = 10_000; // 0.5 s
    for k in 0..=steps {
        let t = k as f64 * DT;
        let lp = path(t);
        let vp = if k == 0 {
            0.0
        } else {
            (lp - path((k - 1) as f64 * DT)) / DT
        };
        // The input's control is ignored by the reflex.
        let x = input(k, lp, vp, Control::Activation(0.7));
        let out = if k == 0 {
            m.initialize(&x)
        } else {
            m.step(&x, DT)
        }
        .unwrap();
        if k >= 2 {
            calls.push(Call {
                time_s: t,
                ce_length: diagnostic(&m, "ce_length_along_tendon_norm"),
                excitation: diagnostic(&m, "excitation"),
            });
            assert_eq!(out.activation, m.state()[0]);
        }
        if k == 3 {
            // ref is the CE length of cycle 3, then frozen.
            assert_eq!(m.reflex_reference_length_norm(), Some(calls[1].ce_length));
        }
    }
    let reference = calls[1].ce_length;
    assert_eq!(m.reflex_reference_length_norm(), Some(reference));

    // The expected excitation, from the rules: cycle 2 (calls[0]) and t < 25 ms use the
    // default; the buffer keeps the CE length of cycle 3 and then of every second call (5e-5
    // s per call, 6.5e-5 s between samples), and the delayed length is the linear
    // interpolation of those samples at t − 25 ms.
    let samples: Vec<(f64, f64)> = calls[1..]
        .iter()
        .step_by(2)
        .map(|c| (c.time_s, c.ce_length))
        .collect();
    let delayed = |t: f64| {
        let td = t - 0.025;
        let i = samples.iter().rposition(|s| s.0 <= td).unwrap();
        let ((t0, v0), (t1, v1)) = (samples[i], samples[i + 1]);
        v0 + (td - t0) / (t1 - t0) * (v1 - v0)
    };
    let mut previous = default;
    let (mut fired, mut latched, mut released) = (None, false, false);
    for (n, c) in calls.iter().enumerate() {
        let expected = if n == 0 || c.time_s < 0.025 {
            default
        } else if c.time_s - 0.025 < samples[0].0 {
            // Before the first sample the zeroed slot (t = 0, length 0) brackets: below ref.
            default
        } else {
            let seen = delayed(c.time_s);
            if seen >= 1.075 * reference {
                1.0
            } else if seen >= reference && previous >= 1.0 {
                latched = true;
                1.0
            } else {
                if previous >= 1.0 {
                    released = true;
                }
                default
            }
        };
        assert_eq!(c.excitation, expected, "t = {}", c.time_s);
        if expected == 1.0 && fired.is_none() {
            fired = Some(c.time_s);
        }
        previous = expected;
    }
    // The stretch passes 7.5 % of the CE length during the ramp; the reflex fires 25 ms
    // later, holds through the latch while the active fibre shortens against the tendon, and
    // lets go once the delayed length is back below ref (after the shortening at 0.3 s).
    let fired = fired.expect("the reflex fires");
    assert!(fired > 0.125 && fired < 0.2, "fired at {fired}");
    assert!(latched, "the latch holds the excitation at some point");
    assert!(released, "the excitation drops back to the default");
    assert_eq!(calls.last().unwrap().excitation, default);
    // The activation followed through the activation dynamics (§4.9), never prescribed.
    assert!(m.state()[0] < 1.0 && m.state()[0] > default);
}
