//! The EHTM behind [`MuscleModel`]: initialisation (§B.9), and per cycle the activation
//! update, the hill model and the explicit Euler step of the CE length (§B.8).

use super::activation::ActivationDynamics;
use super::contraction::{Contraction, ContractionBranch, solve_contraction};
use super::init::equilibrium_contractile_length_m;
use super::params::{DerivedConstants, EhtmParams};
use crate::error::ModelError;
use crate::model::{
    Control, MuscleInput, MuscleModel, MuscleOutput, OutOfRange, ensure_finite, validate_input,
    validate_time_step,
};

const NAME: &str = "ehtm";

/// State names: the first two for the first-order law, all three for Hatze's. The activation
/// state is `activation_level` (umat41's name for q), distinct from the `activation` column that
/// outputs carry for every model.
static STATE_NAMES: [&str; 3] = [
    "contractile_element_length_m",
    "activation_level",
    "relative_calcium_concentration",
];

const DIAGNOSTIC_NAMES: &[&str] = &[
    "tendon_length_m",
    "normalized_contractile_element_length",
    "contraction_velocity_m_per_s",
    "isometric_force_length_multiplier",
    "relative_hill_constant_a",
    "relative_hill_constant_b_per_s",
    "eccentric_branch_flag",
    "contractile_element_force_n",
    "parallel_elastic_force_n",
    "serial_elastic_force_n",
    "serial_damping_force_n",
];

/// An EHTM muscle, LS-DYNA user material 41 with force-dependent serial damping
/// (`ehtm_mat156.md` Part B).
///
/// States: the CE length, the activation q and, with Hatze's law, the free calcium γ.
/// [`MuscleModel::initialize`] sets q = q0 (or the prescribed activation), γ = 0 and the CE
/// length at the static equilibrium (§B.9), then evaluates the hill model with u = 0 (the
/// input's velocity is not used there). [`MuscleModel::step`] to `t_n` first moves the CE
/// length with the velocity of `t_{n−1}`, `l_n = l_{n−1} + Δt·v_{n−1}`, then updates the
/// activation with the control at `t_n` (Hatze's law with `l_n`), then solves the hill model
/// at `(l_n, L_n, u_n, q_n)` (§B.8).
///
/// ```
/// use muscle::ehtm::{Ehtm, EhtmParams};
/// use muscle::{Control, MuscleInput, MuscleModel};
///
/// let file = concat!(env!("CARGO_MANIFEST_DIR"), "/../../models/catsoleus/hl1997.toml");
/// let params = EhtmParams::load(file)?;
/// let mut input = MuscleInput {
///     time_s: 0.0,
///     path_length_m: params.initial_path_length_m,
///     path_velocity_m_per_s: 0.0,
///     control: Control::Excitation(0.0),
/// };
/// let dt = params.reference_time_step_s;
/// let mut muscle = Ehtm::new(params);
/// let rest = muscle.initialize(&input)?.force_n.unwrap();
/// assert!((rest - 0.00351689614927).abs() < 1e-12); // ehtm_mat156.md E.2
/// input.time_s = dt;
/// input.control = Control::Excitation(1.0);
/// let out = muscle.step(&input, dt)?;
/// assert!((out.activation - (1e-4 + dt / 0.025)).abs() < 1e-15); // one Euler step, §B.10
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone)]
pub struct Ehtm {
    params: EhtmParams,
    derived: DerivedConstants,
    contractile_length_m: f64,
    contraction_velocity_m_per_s: f64,
    activation: f64,
    calcium: f64,
    state: [f64; 3],
    diagnostics: [f64; 11],
    initialized: bool,
}

impl Ehtm {
    /// A muscle with these parameters, not yet initialised; computes the constants of §B.2.
    pub fn new(params: EhtmParams) -> Self {
        let derived = DerivedConstants::new(&params);
        Self {
            params,
            derived,
            contractile_length_m: f64::NAN,
            contraction_velocity_m_per_s: f64::NAN,
            activation: f64::NAN,
            calcium: f64::NAN,
            state: [f64::NAN; 3],
            diagnostics: [f64::NAN; 11],
            initialized: false,
        }
    }

    /// The parameters.
    pub fn params(&self) -> &EhtmParams {
        &self.params
    }

    /// The derived constants of §B.2.
    pub fn derived(&self) -> &DerivedConstants {
        &self.derived
    }

    /// Solves the hill model at `(l, L, u, q)`, checks the results and, only if they are all
    /// finite, commits them as the new state.
    fn evaluate(
        &mut self,
        input: &MuscleInput,
        contractile_length_m: f64,
        path_velocity_m_per_s: f64,
        activation: f64,
        calcium: f64,
    ) -> Result<MuscleOutput, ModelError> {
        let time_s = input.time_s;
        ensure_finite(NAME, "activation", activation, time_s)?;
        ensure_finite(
            NAME,
            "contractile_element_length_m",
            contractile_length_m,
            time_s,
        )?;
        let c = solve_contraction(
            &self.params,
            &self.derived,
            contractile_length_m,
            input.path_length_m,
            path_velocity_m_per_s,
            activation,
        );
        ensure_finite(
            NAME,
            "contraction_velocity_m_per_s",
            c.velocity_m_per_s,
            time_s,
        )?;
        let force_n = ensure_finite(NAME, "force_n", c.force_n, time_s)?;
        self.contractile_length_m = contractile_length_m;
        self.contraction_velocity_m_per_s = c.velocity_m_per_s;
        self.activation = activation;
        self.calcium = calcium;
        self.state = [contractile_length_m, activation, calcium];
        self.record(&c, contractile_length_m);
        Ok(MuscleOutput {
            force_n: Some(force_n),
            activation,
        })
    }

    fn record(&mut self, c: &Contraction, contractile_length_m: f64) {
        self.diagnostics = [
            c.tendon_length_m,
            contractile_length_m / self.params.optimal_fibre_length_along_tendon_m,
            c.velocity_m_per_s,
            c.isometric_multiplier,
            c.hill.a_relative,
            c.hill.b_per_s,
            if c.branch == ContractionBranch::Eccentric {
                1.0
            } else {
                0.0
            },
            c.contractile_force_n,
            c.parallel_elastic_force_n,
            c.serial_elastic_force_n,
            c.serial_damping_force_n,
        ];
    }

    fn state_count(&self) -> usize {
        match self.params.activation_dynamics {
            ActivationDynamics::FirstOrder(_) => 2,
            ActivationDynamics::Hatze(_) => 3,
        }
    }
}

impl MuscleModel for Ehtm {
    fn name(&self) -> &'static str {
        NAME
    }

    fn reference_time_step_s(&self) -> f64 {
        self.params.reference_time_step_s
    }

    /// q = q0 for an excitation (umat41 v2.0; v1.0 computes it from the excitation at t_0,
    /// the same whenever that is 0), or the prescribed activation; γ = 0; CE length at the
    /// static equilibrium; one hill-model evaluation with u = 0 (§B.9).
    fn initialize(&mut self, input: &MuscleInput) -> Result<MuscleOutput, ModelError> {
        validate_input(NAME, input)?;
        self.initialized = false;
        let activation = match input.control {
            Control::Excitation(_) => self.params.activation_dynamics.minimum_activation(),
            Control::Activation(a) => a,
            Control::Force(_) => {
                return Err(ModelError::UnsupportedControl {
                    model: NAME,
                    control: input.control.kind_name(),
                });
            }
        };
        let length = equilibrium_contractile_length_m(
            &self.params,
            &self.derived,
            input.path_length_m,
            activation,
        );
        let output = self.evaluate(input, length, 0.0, activation, 0.0)?;
        self.initialized = true;
        Ok(output)
    }

    fn step(&mut self, input: &MuscleInput, dt_s: f64) -> Result<MuscleOutput, ModelError> {
        if !self.initialized {
            return Err(ModelError::NotInitialized { model: NAME });
        }
        validate_input(NAME, input)?;
        validate_time_step(NAME, input.time_s, dt_s)?;
        let length = self.contractile_length_m + dt_s * self.contraction_velocity_m_per_s;
        let (activation, calcium) = match (input.control, &self.params.activation_dynamics) {
            (Control::Activation(a), _) => (a, self.calcium),
            (Control::Excitation(s), ActivationDynamics::FirstOrder(law)) => {
                (law.advance(self.activation, s, dt_s), self.calcium)
            }
            (Control::Excitation(s), ActivationDynamics::Hatze(law)) => {
                let calcium = law.advance_calcium(self.calcium, s, dt_s);
                let normalized = length / self.params.optimal_fibre_length_along_tendon_m;
                (law.activation(calcium, normalized), calcium)
            }
            (Control::Force(_), _) => {
                return Err(ModelError::UnsupportedControl {
                    model: NAME,
                    control: input.control.kind_name(),
                });
            }
        };
        self.evaluate(
            input,
            length,
            input.path_velocity_m_per_s,
            activation,
            calcium,
        )
    }

    fn state_names(&self) -> &'static [&'static str] {
        match self.params.activation_dynamics {
            ActivationDynamics::FirstOrder(_) => &STATE_NAMES[..2],
            ActivationDynamics::Hatze(_) => &STATE_NAMES,
        }
    }

    fn state(&self) -> &[f64] {
        &self.state[..self.state_count()]
    }

    fn diagnostic_names(&self) -> &'static [&'static str] {
        DIAGNOSTIC_NAMES
    }

    /// The path against the contractile element: a path shorter than `l_CE` inverts the tendon
    /// (umat41 v2.0 takes it as slack, `ehtm_mat156.md` §B.3, §B.7). The EHTM's element laws
    /// are defined for every positive length, so there is no curve domain to leave.
    fn out_of_range(&self) -> Option<OutOfRange> {
        (self.diagnostics[0] < 0.0).then_some(OutOfRange::PathShorterThanFibre)
    }

    fn diagnostics(&self) -> &[f64] {
        &self.diagnostics
    }
}
