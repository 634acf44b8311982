//! The sweep spec as written in the file (`sweeps/*.json`): its fields, their defaults
//! and how they parse. Unknown fields are rejected.

use freeplay_core::limits::Limits;
use freeplay_core::model::strict;
use freeplay_core::response::ResponseOptions;
use freeplay_core::simulate::Integrator;
use serde::{Deserialize, Serialize};
use serde_json::Value;

/// Points per chunk when the spec does not say.
pub const DEFAULT_CHUNK_SIZE: usize = 32;

/// A sweep spec as written in the file. Unknown fields are rejected.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    /// Name of the sweep: the default output directory is `results/<name>/`.
    pub name: String,
    /// Free text, ignored by the engine.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// A model file path relative to the spec file, or an inline model object.
    pub model: Value,
    /// `"map"` (default) or `"bifurcation"`.
    #[serde(default)]
    pub kind: Kind,
    /// Airspeeds U, m/s.
    pub velocity: Grid,
    /// Initial pitch α₀/s (seed eq. 21): the classified nonlinearity's DOF at this ratio of
    /// its half-gap, or `initial_dof`'s.
    pub a0_ratio: Grid,
    /// The DOF whose initial displacement the `a0_ratio` axis gives (`"pitch"`, `"flap"`,
    /// `"plunge"`): by default the classified nonlinearity's (seed eq. 21, every spec's
    /// output as before); another DOF starts at rest displaced by the ratio of its own
    /// half-gap, or of the classified one's for a DOF without one (plunge: that arc at one
    /// semichord, m), as `freeplay simulate --initial DOF=RATIO`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub initial_dof: Option<freeplay_core::model::NonlinearDof>,
    /// Up to three more axes, each a numeric model field by its dotted path
    /// (`structure.pitch_stiffness`, `freeplay.preload`, `aero.air_density`, …) with its
    /// grid; every combination of their values is a model of the sweep.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub axes: Vec<AxisSpec>,
    /// Simulated time per point, s.
    #[serde(default = "default_duration")]
    pub duration: f64,
    /// Time after which the response is analysed, s.
    #[serde(default = "default_transient")]
    pub transient: f64,
    /// Bifurcation kind only: start each speed from the previous speed's final state.
    #[serde(default)]
    pub follow: Follow,
    /// Grid points per chunk file (a followed branch is never split).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub chunk_size: Option<usize>,
    /// Integrator settings.
    #[serde(default)]
    pub integrator: IntegratorSpec,
    /// Largest Lyapunov exponent for responses without a period.
    #[serde(default)]
    pub lyapunov: LyapunovSpec,
    /// Classifier settings overriding the airfoil responses' defaults
    /// (`ResponseOptions::default().classify` = [`ClassifyOptions::default`](freeplay_classify::ClassifyOptions::default), Lyapunov
    /// threshold 0.1 per cycle) field by field.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub classifier: Option<Value>,
    /// Bifurcation kind only: limit-cycle branches to continue once the sweep is complete,
    /// written to `DIR/branches/` as by `freeplay continue --output DIR`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub continuation: Option<ContinuationSpec>,
    /// Stability boundaries to continue once the sweep is complete, written to
    /// `DIR/boundaries/` (curve `i` = entry `i`) as by `freeplay boundary --out DIR`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub boundaries: Vec<BoundarySpec>,
    /// Resource limits raised for this sweep (each the larger of this and the CLI's, see
    /// [`freeplay_core::limits`]); not part of the fingerprint.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub limits: Option<Limits>,
    /// Map kind only: once the sweep is complete, re-run this many points with twice the
    /// modes and at the full order and compare their classes ([`crate::check_modes`];
    /// `--check-modes K` overrides it). Not part of the fingerprint.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub check_modes: Option<usize>,
}

fn default_duration() -> f64 {
    2.0
}
fn default_transient() -> f64 {
    1.0
}

/// What a sweep computes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Kind {
    /// One classified response per (velocity, α₀/s) grid point.
    #[default]
    Map,
    /// As `map`, plus every α/s at α̇ = 0 after the transient, per velocity.
    Bifurcation,
}

/// Branch following in bifurcation sweeps.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Follow {
    /// Every speed starts from the seed's initial condition.
    #[default]
    None,
    /// Increasing speed, each from the previous speed's final state.
    Up,
    /// Decreasing speed, each from the previous speed's final state.
    Down,
    /// Both an `up` and a `down` branch.
    Both,
}

/// A grid: `{"start", "stop", "count"}` (evenly spaced, both ends included) or
/// `{"values": [...]}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Grid {
    /// First value.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub start: Option<f64>,
    /// Last value.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stop: Option<f64>,
    /// Number of values (≥ 1; 1 means just `start`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub count: Option<usize>,
    /// Explicit values.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub values: Option<Vec<f64>>,
}

/// A model-field axis as written: `{"path": "structure.pitch_stiffness", ...grid}` with the
/// grid's fields as in [`Grid`] (unknown fields are rejected).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AxisSpec {
    /// Dotted path of a numeric field of the model file.
    pub path: String,
    /// Its values.
    #[serde(flatten)]
    pub grid: Grid,
}

impl<'de> Deserialize<'de> for AxisSpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::Error;
        let mut fields = serde_json::Map::deserialize(d)?;
        let path = fields
            .remove("path")
            .ok_or_else(|| D::Error::missing_field("path"))?;
        let path = String::deserialize(path).map_err(D::Error::custom)?;
        let grid = strict::from_value::<Grid>(Value::Object(fields)).map_err(|e| {
            match e.path.as_str() {
                "." => D::Error::custom(e.message),
                _ => D::Error::custom(e),
            }
        })?;
        Ok(AxisSpec { path, grid })
    }
}

/// The limit-cycle families a bifurcation study continues (`"continuation"`): each start
/// as `freeplay continue --from-run U,A0` or `--from-df A_OVER_S`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContinuationSpec {
    /// Starts from the orbit a time response settles on: `[U (m/s), α₀/s]` each.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub from_run: Vec<[f64; 2]>,
    /// Starts from describing-function LCOs of these A/s (> 1).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub from_df: Vec<f64>,
    /// Airspeed range of every branch, `[LO, HI]` m/s (default: the sweep's velocity range).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_range: Option<[f64; 2]>,
    /// Points per direction at most.
    #[serde(default = "default_branch_points")]
    pub max_points: usize,
    /// Switch onto period-doubled branches and continue them too.
    #[serde(default)]
    pub follow_period_doubling: bool,
}

fn default_branch_points() -> usize {
    freeplay_core::continuation::ContinuationOptions::default().max_points
}

impl ContinuationSpec {
    /// The speed range: the given one, else the sweep's velocity range.
    pub fn speed_range_or(&self, velocities: &[f64]) -> (f64, f64) {
        self.speed_range.map_or_else(
            || {
                let lo = velocities.iter().copied().fold(f64::INFINITY, f64::min);
                let hi = velocities.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                (lo, hi)
            },
            |[lo, hi]| (lo, hi),
        )
    }
}

/// A stability boundary to continue (`"boundaries"` entry), with the options of
/// `freeplay boundary`: the bifurcation `kind` over the model field `parameter` in `range`,
/// from one start (`from_run` or `from_df`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoundarySpec {
    /// `"fold"` or `"period_doubling"`.
    pub bifurcation: String,
    /// A numeric model field by its dotted path, e.g. `structure.pitch_stiffness`.
    pub parameter: String,
    /// The parameter's range `[LO, HI]`; it must hold the model's value, where the curve
    /// starts.
    pub range: [f64; 2],
    /// Start from the orbit a time response settles on: `[U (m/s), α₀/s]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub from_run: Option<[f64; 2]>,
    /// Start from the describing-function LCO of this A/s (> 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub from_df: Option<f64>,
    /// Airspeed range of the branch and the curve, `[LO, HI]` m/s (default 0.5·U:1.5·U
    /// of the start's U).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_range: Option<[f64; 2]>,
    /// Points per direction of the curve at most.
    #[serde(default = "default_boundary_points")]
    pub max_points: usize,
}

fn default_boundary_points() -> usize {
    freeplay_core::continuation::boundary::BoundaryOptions::default().max_points
}

/// Integrator settings; defaults are [`ResponseOptions::default`]'s.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct IntegratorSpec {
    /// `"exact"` (the closed-form piecewise-affine flow, the default) or `"verner"`
    /// (adaptive Verner 6(5), for comparison).
    pub method: Integrator,
    /// Relative tolerance (Verner only).
    pub rtol: f64,
    /// Output sample interval, s.
    pub output_interval: f64,
    /// Divergence bound as a multiple of the reference angle (s, or α₀ if larger).
    pub divergence_ratio: f64,
}

impl Default for IntegratorSpec {
    fn default() -> Self {
        let d = ResponseOptions::default();
        IntegratorSpec {
            method: d.integrator,
            rtol: d.rtol,
            output_interval: d.output_interval,
            divergence_ratio: d.divergence_ratio,
        }
    }
}

/// The largest Lyapunov exponent computed for responses the Poincaré section leaves
/// undecided: from the tangent flow along the record after the transient with the exact
/// integrator, or the two-trajectory Benettin estimate from the end of the run (these
/// settings; defaults are [`LyapunovSettings::default`](freeplay_core::response::LyapunovSettings::default)'s) with Verner. `"enabled": false` never computes it (faster, but
/// chaos is then recognised from the spectrum and the 0–1 test only).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LyapunovSpec {
    /// Compute it at all.
    pub enabled: bool,
    /// Measured time, s.
    pub duration: f64,
    /// Time between renormalisations, s.
    pub renorm_interval: f64,
    /// Initial separation as a fraction of the state's norm.
    pub separation_ratio: f64,
}

impl Default for LyapunovSpec {
    fn default() -> Self {
        let d = ResponseOptions::default().lyapunov;
        let s = d.clone().unwrap_or_default();
        LyapunovSpec {
            enabled: d.is_some(),
            duration: s.duration,
            renorm_interval: s.renorm_interval,
            separation_ratio: s.separation_ratio,
        }
    }
}
