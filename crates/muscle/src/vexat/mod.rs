//! The VEXAT muscle model (Millard, Franklin & Herzog 2023/2024) as LS-DYNA's user material 43
//! (`umat43`) runs it in the benchmark of Millard, Stutzig, Fehr & Siebert (2024), reproduced
//! to the last digits (`vexat.md`).
//!
//! # What the model is made of
//!
//! The musculotendon path of length `lp` is a contractile element (CE, the fibre) in series
//! with a tendon. The fibre is pennated with a constant height `LceXT = lceOpt·sin αₒ`, so its
//! length `lce` and its projection on the tendon `lceAT` satisfy `lce² = lceAT² + LceXT²`.
//! The CE is modelled as **half a sarcomere**, scaled to half the fibre (`lceHN = lce/(2·lceOpt)`).
//! In it, in parallel:
//!
//! * **Cross-bridges (XE)**: a lumped spring–damper of stretch `lxHN` between myosin and an
//!   attachment point on actin at `lsHN` from the Z-line, `lceHN = lsHN + lxHN + LmHN`. Its
//!   stiffness and damping scale with `a·fal` (activation times the active force-length curve,
//!   evaluated at the filament overlap `2(lsHN + LmHN) + 2/kX`). The attachment point moves
//!   with its own velocity `vsHNN`, accelerated so that the XE force slowly tracks the Hill
//!   force `a·fal·fv` (§4.11); `fv` enters only there, never as a factor on the XE force.
//! * **Titin**, two springs in series between the Z-line and the myosin tip: a proximal
//!   segment `l1HN` and a distal one `l2HN` (`lceHN = LTiRigidHN + l1HN + l2HN`). Their joint,
//!   a point of the PEVK region, is bound to actin by a damper that is strong when the muscle
//!   is active (a smooth switch on activation, CE length and force direction, §4.10). This
//!   bond is what keeps force high after an active stretch.
//! * **Extracellular matrix (ECM)**: an elastic element across the whole half sarcomere.
//! * A small **numerical damper** and, along the tendon, a **compressive element** that stops
//!   the CE from collapsing.
//!
//! The **tendon** is a nonlinear spring with damping proportional to its stiffness (or rigid,
//! [`VexatParams::rigid_tendon`]). CE and tendon are massless, so the CE force along the tendon
//! equals the tendon force; this balance is linear in the fibre velocity and is solved in
//! closed form at every call (§4.5). The output is the tendon force `F = ftN·fceOptIso`.
//!
//! # States
//!
//! | index | name | Fortran | unit | derivative |
//! |---|---|---|---|---|
//! | 0 | `activation_state` | `a` | – (0..1) | `aDot` (§4.9); prescribed when the control is an activation |
//! | 1 | `ce_length_along_tendon_norm` | `lceATN` | lceOpt | `vceATN`, lceOpt/s |
//! | 2 | `half_proximal_titin_length_norm` | `l1HN` | lceOpt | `v1HN`, lceOpt/s |
//! | 3 | `half_crossbridge_attachment_position_norm` | `lsHN` | lceOpt | `vsHN`, lceOpt/s |
//! | 4 | `half_crossbridge_attachment_velocity_nn` | `vsHNN` | lceOpt·vceMax | `dvsHN/vceMax`, 1/s |
//!
//! Everything is normalised as in the Fortran: CE lengths by `lceOpt`, forces by `fceOptIso`,
//! tendon lengths by `ltSlk`. In the state and diagnostic names, `_norm` marks such a normalised
//! quantity (the spec's `N`; `_n` means newtons throughout the crate, as in
//! [`crate::MuscleOutput::force_n`]), `_nn` a velocity in `lceOpt·vceMax` (the spec's `NN`),
//! `half_` a quantity of the half sarcomere (the spec's `H`). [`Diagnostics`] lists every
//! internal quantity of a call with its Fortran symbol.
//!
//! # Stepping
//!
//! One forward-Euler step per call at the decks' 5·10⁻⁵ s (§6), after two initialisation calls
//! that solve the steady state by the original's pattern searches (§5); [`Vexat`] says how the
//! calls map onto [`crate::MuscleModel`]. [`crate::Initialization::AsCompiled`] (the default)
//! keeps the original binary's start-up quirks (§5.8: titin shifts ignored, search candidates
//! remembered from the previous initialisation of the same muscle) and reproduces its outputs;
//! [`crate::Initialization::Intended`] does what the source meant.
//!
//! # Files
//!
//! The card values are the `[vexat]` table of a parameter file ([`VexatParams`]); it names a
//! curve file (`models/vexat/curves_<animal>.toml`, [`VexatCurves`]) with every Bézier curve.
//!
//! # Control
//!
//! The [`crate::Control`] of each input is `ctrlType` 0 (excitation), 1 (activation) or 2
//! (force); [`Vexat::with_reflex`] gives the muscle the delayed stretch reflex of
//! `ctrlType = 3` (§7.13: [`DelayRingBuffer`], [`reflex_excitation`]), with the card's `ctlDelay` and
//! `ctlThrsh` ([`ReflexSettings::from_card`]).

mod curves;
mod derived;
mod diagnostics;
mod dynamics;
mod init;
mod model;
mod params;
mod reflex;

pub use curves::{Animal, TitinCurvePair, VexatCurves};
pub use derived::{
    DYNAMICS_CURVE_TOLERANCE, SQRT_MACHINE_EPSILON, SarcomereGeometry, VexatConstants,
    smooth_switch,
};
pub use diagnostics::{DIAGNOSTIC_COUNT, DIAGNOSTIC_NAMES, Diagnostics, diagnostic_index};
pub use dynamics::{
    CallOutput, Derivatives, States, activation_rate, control_force, control_signals, evaluate,
    titin_bond_activation,
};
pub use init::{InitializationRules, LengthCandidate, RememberedCandidates, initial_states};
pub use model::{STATE_NAMES, Vexat};
pub use params::{LsDynaCardFields, VexatParams};
pub use reflex::{
    DelayRingBuffer, HISTORY_VARIABLE_COUNT, RING_BUFFER_FIRST_HISTORY_VARIABLE, RING_BUFFER_LEN,
    ReflexSettings, reflex_excitation,
};
