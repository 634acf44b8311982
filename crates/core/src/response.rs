//! One response of the airfoil: simulate from the seed's initial condition (eq. 21) and
//! classify the pitch history after the transient. The building block of `simulate` and
//! of every sweep point.

use freeplay_classify::{
    classify, Classification, ClassifyOptions, ResponseClass, ResponseInput, Section, SectionPoint,
};

use crate::error::ModelError;
use crate::simulate::{
    simulate, PoincarePoint, Simulation, SimulationError, SimulationOptions, Stop,
};
use crate::statespace::StateSpace;
use crate::Airfoil;

/// Options of [`respond`].
#[derive(Debug, Clone)]
pub struct ResponseOptions {
    /// Simulated time, s.
    pub duration: f64,
    /// Time after which the response is analysed, s.
    pub transient: f64,
    /// Divergence bound as a multiple of the reference angle (s, or α₀ if larger).
    pub divergence_ratio: f64,
    /// Relative tolerance of the integrator.
    pub rtol: f64,
    /// Output sample interval, s.
    pub output_interval: f64,
    /// Classifier settings (its `transient_time` is set from `transient`).
    pub classify: ClassifyOptions,
}

impl Default for ResponseOptions {
    /// The seed's runs: 2 s, transient 1 s, bound 100·s, rtol 1e-8, samples every 1e-4 s.
    fn default() -> Self {
        ResponseOptions {
            duration: 2.0,
            transient: 1.0,
            divergence_ratio: 100.0,
            rtol: 1e-8,
            output_interval: 1e-4,
            classify: ClassifyOptions::default(),
        }
    }
}

impl ResponseOptions {
    /// Check the options (field names as in sweep specs).
    pub fn validate(&self) -> Result<(), ModelError> {
        let check = |field: &str, v: f64, ok: bool, rule: &str| {
            if v.is_finite() && ok {
                Ok(())
            } else {
                Err(ModelError::invalid(field, format!("{rule}, got {v}")))
            }
        };
        check(
            "duration",
            self.duration,
            self.duration > 0.0,
            "must be > 0 s",
        )?;
        check(
            "transient",
            self.transient,
            self.transient >= 0.0 && self.transient < self.duration,
            "must be in [0, duration)",
        )?;
        check(
            "divergence_ratio",
            self.divergence_ratio,
            self.divergence_ratio > 1.0,
            "must be > 1",
        )?;
        check(
            "rtol",
            self.rtol,
            self.rtol > 0.0 && self.rtol < 1e-2,
            "must be in (0, 1e-2)",
        )?;
        check(
            "output_interval",
            self.output_interval,
            self.output_interval > 0.0 && self.output_interval < self.duration,
            "must be in (0, duration)",
        )
    }
}

/// A classified response.
#[derive(Debug, Clone)]
pub struct Response {
    /// The raw simulation.
    pub simulation: Simulation,
    /// The reference angle amplitudes are divided by: the half-gap s, or 1° for a linear
    /// model.
    pub reference: f64,
    /// The class, `None` when the classifier could not decide (see `note`).
    pub class: Option<ResponseClass>,
    /// Period n of a periodic orbit.
    pub period: Option<usize>,
    /// max |α|/s after the transient.
    pub pitch_amplitude_ratio: f64,
    /// Dominant frequency after the transient, Hz (`None` at rest).
    pub frequency_hz: Option<f64>,
    /// α/s at every α̇ = 0 after the transient (one point, the rest angle, when damped).
    pub poincare: Vec<f64>,
    /// The classifier's full result, when it ran.
    pub classification: Option<Classification>,
    /// Why the class is what it is, or why there is none.
    pub note: String,
}

/// Simulate `ss` from seed eq. (21) with `α₀ = a0_ratio·s` and classify α/s after the
/// transient.
pub fn respond(
    airfoil: &Airfoil,
    ss: &StateSpace,
    a0_ratio: f64,
    options: &ResponseOptions,
) -> Result<Response, SimulationError> {
    let reference = reference_angle(ss);
    let x0 = ss
        .initial_state(airfoil, a0_ratio * reference)
        .map_err(|e| SimulationError::Option {
            field: "initial_state",
            problem: e.to_string(),
        })?;
    respond_from(ss, &x0, a0_ratio * reference, options)
}

/// The angle amplitudes are divided by: the half-gap s, or 1° for a linear model.
pub fn reference_angle(ss: &StateSpace) -> f64 {
    if ss.gap > 0.0 {
        ss.gap
    } else {
        1f64.to_radians()
    }
}

/// Simulate `ss` from the state `x0` (e.g. the previous speed's final state, to follow a
/// branch in a bifurcation diagram) and classify. `alpha0` (rad) sets the divergence bound
/// with the reference angle: `divergence_ratio · max(reference, alpha0)`.
pub fn respond_from(
    ss: &StateSpace,
    x0: &nalgebra::DVector<f64>,
    alpha0: f64,
    options: &ResponseOptions,
) -> Result<Response, SimulationError> {
    options.validate().map_err(|e| SimulationError::Option {
        field: "response",
        problem: e.to_string(),
    })?;
    let reference = reference_angle(ss);
    let mut sim_options = SimulationOptions::new(
        options.duration,
        options.divergence_ratio * reference.max(alpha0),
    )?;
    sim_options.rtol = options.rtol;
    sim_options.output_interval = options.output_interval;
    let simulation = simulate(ss, x0, &sim_options)?;
    let after: Vec<_> = simulation
        .samples
        .iter()
        .filter(|s| s.t >= options.transient)
        .collect();
    let pitch_amplitude_ratio = after.iter().map(|s| s.alpha.abs()).fold(0.0, f64::max) / reference;
    let mut poincare: Vec<f64> = simulation
        .poincare
        .iter()
        .filter(|p| p.t >= options.transient)
        .map(|p| p.alpha / reference)
        .collect();
    if simulation.stop == Stop::Divergent {
        return Ok(Response {
            reference,
            class: Some(ResponseClass::Divergent),
            period: None,
            pitch_amplitude_ratio: simulation
                .samples
                .iter()
                .map(|s| s.alpha.abs())
                .fold(0.0, f64::max)
                / reference,
            frequency_hz: None,
            poincare,
            classification: None,
            note: format!(
                "|α| exceeded {}·s at t = {:.4} s",
                options.divergence_ratio, simulation.final_time
            ),
            simulation,
        });
    }
    let t: Vec<f64> = simulation.samples.iter().map(|s| s.t).collect();
    let y: Vec<f64> = simulation
        .samples
        .iter()
        .map(|s| s.alpha / reference)
        .collect();
    let point = |p: &PoincarePoint| SectionPoint {
        t: p.t,
        y: p.alpha / reference,
    };
    let section = Section::from_crossings(
        simulation
            .poincare
            .iter()
            .filter(|p| p.maximum)
            .map(point)
            .collect(),
        simulation
            .poincare
            .iter()
            .filter(|p| !p.maximum)
            .map(point)
            .collect(),
    );
    let mut classify_options = options.classify.clone();
    classify_options.transient_time = Some(options.transient);
    let result = ResponseInput::new(&t, &y).and_then(|input| {
        let input = match section {
            Ok(s) => input.with_section(s),
            Err(_) => input,
        };
        classify(&input, &classify_options)
    });
    let (class, period, frequency_hz, classification, note) = match result {
        Ok(c) => (
            Some(c.class),
            c.period,
            (c.class != ResponseClass::Damped
                && c.frequency_hz.is_finite()
                && c.frequency_hz > 0.0)
                .then_some(c.frequency_hz),
            Some(c.clone()),
            c.reason.clone(),
        ),
        Err(e) => {
            // Too little motion to classify: at rest if the pitch after the transient
            // varies by less than 1e-6·s.
            let (lo, hi) = after
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), s| {
                    (lo.min(s.alpha), hi.max(s.alpha))
                });
            if after.len() >= 2 && hi - lo < 1e-6 * reference {
                (
                    Some(ResponseClass::Damped),
                    None,
                    None,
                    None,
                    format!("at rest ({e})"),
                )
            } else {
                (None, None, None, None, e.to_string())
            }
        }
    };
    if class == Some(ResponseClass::Damped) {
        poincare = simulation
            .samples
            .last()
            .map(|s| vec![s.alpha / reference])
            .unwrap_or_default();
    }
    Ok(Response {
        simulation,
        reference,
        class,
        period,
        pitch_amplitude_ratio,
        frequency_hz,
        poincare,
        classification,
        note,
    })
}
