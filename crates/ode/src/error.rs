//! Error type of the integrator (kept apart from the normal [`StopReason`](crate::StopReason)s).

use thiserror::Error;

/// Failure of an integration. Normal ends (`t_end` reached, bound exceeded) are not errors;
/// see [`StopReason`](crate::StopReason).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum OdeError {
    /// An option is out of range (see [`Options::validate`](crate::Options::validate)).
    #[error("invalid integrator options: {0}")]
    InvalidOptions(&'static str),
    /// The integration interval is empty, reversed or not finite.
    #[error("invalid interval: t0 = {t0}, t_end = {t_end} (need finite t0 < t_end)")]
    InvalidInterval {
        /// Start time.
        t0: f64,
        /// Requested end time.
        t_end: f64,
    },
    /// The step-size controller asked for a step below the minimum (or below the
    /// floating-point resolution of `t`).
    #[error("step size underflow at t = {t}: h = {h:e} < h_min = {h_min:e}")]
    StepSizeUnderflow {
        /// Time at which the step failed.
        t: f64,
        /// Rejected step size.
        h: f64,
        /// Effective minimum step size.
        h_min: f64,
    },
    /// More than `max_steps` step attempts.
    #[error("maximum number of steps ({max_steps}) exceeded at t = {t}")]
    MaxStepsExceeded {
        /// Time reached.
        t: f64,
        /// The limit from the options.
        max_steps: usize,
    },
    /// The state or the vector field became NaN or infinite at an accepted point.
    #[error("non-finite state or derivative at t = {t}")]
    NonFinite {
        /// Time of the non-finite value.
        t: f64,
    },
    /// Region switches without progress in time (sliding / Zeno behaviour, not supported).
    #[error("chattering at t = {t}: {switches} switches without progress, last region {region}")]
    Chattering {
        /// Time of the last switch.
        t: f64,
        /// Number of consecutive switches without progress.
        switches: usize,
        /// `Debug` rendering of the last region.
        region: String,
    },
    /// The exact propagator would need more cells per output interval than it allows (a
    /// stiff system with a long output interval).
    #[error(
        "output interval {output_interval} s needs {cells} cells (spectral radius bound \
         {spectral_radius:.3e} 1/s), more than {max}: use a shorter output interval"
    )]
    TooManyCells {
        /// The output interval, s.
        output_interval: f64,
        /// The spectral-radius bound, 1/s.
        spectral_radius: f64,
        /// Cells needed.
        cells: f64,
        /// The limit.
        max: usize,
    },
    /// Tangent propagation was asked of a system whose fields jump at a band edge (the
    /// tangent map would need a saltation matrix).
    #[error("tangent flow needs fields continuous across the band edges")]
    Discontinuous,
}
