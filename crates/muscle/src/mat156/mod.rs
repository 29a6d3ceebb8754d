//! MAT_156, LS-DYNA's `*MAT_MUSCLE`: a stateless Hill-type contractile element with tabulated
//! curves and a rigid tendon (`ehtm_mat156.md` Part A).
//!
//! The whole path is the contractile element: the tendon slack length is zero and the curves
//! were re-fitted so that the CE alone reproduces the compliance of CE plus tendon (§A.6).
//! Per step (§A.3):
//!
//! ```text
//! λ   = L / l_ref                       stretch ratio, l_ref = lceOptAT (§A.2)
//! ε̇*  = (dL/dt) / (l_ref · SRM · SFR)   normalised strain rate, −1 = maximal shortening
//! F   = PIS · (a · SVS(λ) · SVR(ε̇*) + SSP(λ)) + DMP · ε̇
//! ```
//!
//! with the activation `a` from the two-stage filter of §A.5 ([`ActivationFilter`]) when the
//! control is an excitation, or prescribed directly.

mod activation;
mod model;
mod params;

pub use activation::{ActivationFilter, ActivationFilterParams};
pub use model::Mat156;
pub use params::Mat156Params;
