//! Resolution of a parsed spec into a [`Sweep`]: the model (file or inline), the grids,
//! the model-field axes and their models, the response options and limits.

use std::path::{Path, PathBuf};

use freeplay_classify::ClassifyOptions;
use freeplay_core::limits::Limits;
use freeplay_core::model::{strict, NonlinearDof};
use freeplay_core::response::{LyapunovSettings, ResponseOptions};
use freeplay_core::simulate::Integrator;
use freeplay_core::{Airfoil, ModelSpec};
use serde_json::Value;

use super::classifier::resolve_classifier;
use super::fingerprint::fingerprint;
use super::{AxisSpec, Follow, Kind, SweepSpec, DEFAULT_CHUNK_SIZE};
use crate::error::SweepError;

/// At most this many model-field axes (besides velocity and α₀/s).
pub const MAX_MODEL_AXES: usize = 3;

/// A resolved model-field axis.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// Dotted path of the model field, also the dataset column's name.
    pub path: String,
    /// Its values, in grid order.
    pub values: Vec<f64>,
}

/// One model of a sweep: a combination of axis values and the model it makes.
#[derive(Debug, Clone)]
pub struct Variant {
    /// The value of each axis, in the spec's axis order (empty without axes).
    pub values: Vec<f64>,
    /// The validated model with those values.
    pub model: ModelSpec,
}

/// A validated spec with everything resolved: the model, the grids, the options.
#[derive(Debug, Clone)]
pub struct Sweep {
    /// The spec with defaults filled in (`model` is the model object, `classifier` the
    /// full classifier options).
    pub spec: SweepSpec,
    /// The validated model.
    pub model: ModelSpec,
    /// The assembled airfoil.
    pub airfoil: Airfoil,
    /// Velocity grid, m/s.
    pub velocities: Vec<f64>,
    /// α₀/s grid.
    pub a0_ratios: Vec<f64>,
    /// The model-field axes.
    pub axes: Vec<Axis>,
    /// The models of the sweep: one per combination of axis values, the last axis
    /// varying fastest (just the model without axes).
    pub variants: Vec<Variant>,
    /// Options of every response.
    pub options: ResponseOptions,
    /// Points per chunk.
    pub chunk_size: usize,
    /// The resolved spec as JSON (stored in every chunk file).
    pub spec_json: String,
    /// The model as JSON (stored in every chunk file).
    pub model_json: String,
    /// Hash of `spec_json`: chunk files of one sweep carry the same one.
    pub fingerprint: String,
}

impl Sweep {
    /// The map table's per-DOF amplitude columns ([`crate::dataset::Shape::amplitude_dofs`]):
    /// each nonlinear DOF's name in the model's order for a model with several
    /// nonlinearities or one off pitch; empty for a pitch-only model (its table as before).
    pub fn amplitude_dofs(&self) -> Vec<String> {
        let list = self.model.nonlinearity_list();
        if list.len() > 1 || list.iter().any(|(dof, _)| *dof != NonlinearDof::Pitch) {
            list.iter().map(|(dof, _)| dof.name().to_string()).collect()
        } else {
            Vec::new()
        }
    }

    /// Read and resolve the spec file at `path` (a relative `model` path is relative to
    /// the spec file's directory).
    pub fn load(path: &Path) -> Result<Sweep, SweepError> {
        let text = std::fs::read_to_string(path).map_err(|source| SweepError::ReadSpec {
            file: path.to_path_buf(),
            source,
        })?;
        let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
        Sweep::from_json(&text, &base).map_err(|e| match e {
            // An internal error is not the file's.
            e @ SweepError::Json(_) => e,
            e => SweepError::InFile {
                file: path.to_path_buf(),
                source: Box::new(e),
            },
        })
    }

    /// Parse and resolve spec text; relative model paths are relative to `base`.
    pub fn from_json(text: &str, base: &Path) -> Result<Sweep, SweepError> {
        let de = &mut serde_json::Deserializer::from_str(text);
        let spec: SweepSpec = strict::deserialize(&mut *de)?;
        de.end().map_err(SweepError::Trailing)?;
        Sweep::resolve(spec, base)
    }

    /// Validate and resolve a parsed spec.
    pub fn resolve(mut spec: SweepSpec, base: &Path) -> Result<Sweep, SweepError> {
        if spec.name.is_empty()
            || spec.name.starts_with('.')
            || !spec
                .name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || "-_.".contains(c))
        {
            return Err(SweepError::spec(
                "name",
                format!(
                    "must be non-empty, of letters, digits, '-', '_', '.', not starting with '.', got {:?}",
                    spec.name
                ),
            ));
        }
        let model_value = match &spec.model {
            Value::String(p) => {
                let path: PathBuf = base.join(p);
                let text = std::fs::read_to_string(&path).map_err(|e| {
                    SweepError::spec("model", format!("cannot read {}: {e}", path.display()))
                })?;
                strict::from_str::<Value>(&text)
                    .map_err(|e| SweepError::spec("model", format!("{}: {e}", path.display())))?
            }
            v @ Value::Object(_) => v.clone(),
            _ => {
                return Err(SweepError::spec(
                    "model",
                    "must be a model file path (string) or an inline model object".into(),
                ))
            }
        };
        let limits = effective_limits(spec.limits.as_ref());
        let model = ModelSpec::from_value_with(model_value, &limits)?;
        // Sizes before anything is allocated.
        if spec.axes.len() > MAX_MODEL_AXES {
            return Err(SweepError::spec(
                "axes",
                format!(
                    "at most {MAX_MODEL_AXES} model-field axes besides velocity and a0_ratio, got {}",
                    spec.axes.len()
                ),
            ));
        }
        // The true size (u128, not saturated), "more than 2¹²⁸ − 1" if even that overflows.
        let points = spec.axes.iter().fold(
            (spec.velocity.len() as u128).checked_mul(spec.a0_ratio.len() as u128),
            |n, a| n.and_then(|n| n.checked_mul(a.grid.len() as u128)),
        );
        if points.map_or(true, |n| n > u128::from(limits.max_points)) {
            let points =
                points.map_or_else(|| format!("more than {}", u128::MAX), |n| n.to_string());
            let axes: String = spec
                .axes
                .iter()
                .map(|a| format!(" × {} {} values", a.path, a.grid.len()))
                .collect();
            return Err(SweepError::spec(
                "velocity",
                format!(
                    "{} values × a0_ratio {} values{axes} = {points} grid points, above the limit of {} (max_points): use fewer values, or raise the limit (--max-grid-points N, or \"limits\": {{\"max_points\": N}})",
                    spec.velocity.len(),
                    spec.a0_ratio.len(),
                    limits.max_points
                ),
            ));
        }
        limits.check_samples(
            "duration",
            spec.duration,
            "integrator.output_interval",
            spec.integrator.output_interval,
        )?;
        if spec.integrator.method == Integrator::Verner && spec.lyapunov.enabled {
            limits.check_lyapunov(
                "lyapunov",
                spec.lyapunov.duration,
                spec.lyapunov.renorm_interval,
            )?;
        }
        let velocities = spec.velocity.resolve("velocity")?;
        if let Some(v) = velocities.iter().find(|v| **v < 0.0) {
            return Err(SweepError::spec(
                "velocity",
                format!("values must be ≥ 0 m/s, got {v}"),
            ));
        }
        let a0_ratios = spec.a0_ratio.resolve("a0_ratio")?;
        if let Some(v) = a0_ratios.iter().find(|v| **v <= 0.0) {
            return Err(SweepError::spec(
                "a0_ratio",
                format!("values must be > 0, got {v}"),
            ));
        }
        if spec.kind == Kind::Map && spec.follow != Follow::None {
            return Err(SweepError::spec(
                "follow",
                "is only for \"kind\": \"bifurcation\"".into(),
            ));
        }
        let chunk_size = spec.chunk_size.unwrap_or(DEFAULT_CHUNK_SIZE);
        if chunk_size == 0 {
            return Err(SweepError::spec("chunk_size", "must be ≥ 1".into()));
        }
        spec.chunk_size = Some(chunk_size);
        let classify = resolve_classifier(spec.classifier.as_ref())?;
        spec.classifier = Some(serde_json::to_value(&classify)?);
        spec.lyapunov.validate()?;
        let options = response_options(&spec, classify);
        options.validate().map_err(|e| match e {
            // The options' field in the spec: `duration` and `transient` at the top, the
            // integrator's settings under `integrator`.
            freeplay_core::ModelError::Invalid { field, problem } => {
                let field = match field.as_str() {
                    "duration" | "transient" => field,
                    other => format!("integrator.{other}"),
                };
                SweepError::spec(&field, problem)
            }
            other => SweepError::spec("integrator", other.to_string()),
        })?;
        if let Some(c) = &spec.continuation {
            c.validate(&spec, &model, &velocities)?;
        }
        for (i, b) in spec.boundaries.iter().enumerate() {
            b.validate(i, &model)?;
        }
        if spec.initial_dof == Some(NonlinearDof::Flap) && !model.structure.has_flap() {
            return Err(SweepError::spec(
                "initial_dof",
                "\"flap\" needs a model with a flap (structure.kind \"typical_section_flap\", or a strip with structure.flap)"
                    .into(),
            ));
        }
        if spec.check_modes.is_some() {
            crate::check_modes::applicable(spec.kind, spec.initial_dof)?;
        }
        let axes = resolve_axes(&spec.axes)?;
        // A "converged" model's count is chosen once, for the base model, before any
        // point runs: every variant has that basis and no worker searches. The spec's
        // model then gives the count, which the dataset's metadata and fingerprint carry;
        // a model that gives a count (or keeps every DOF) is unchanged.
        let model = freeplay_core::convergence::pinned(&model)?;
        let variants = variants(&model, &axes, &limits)?;
        let airfoil = Airfoil::new(&model)?;
        let model_json_value = serde_json::to_value(&model)?;
        spec.model = model_json_value.clone();
        let spec_json = serde_json::to_string(&spec)?;
        let model_json = serde_json::to_string(&model_json_value)?;
        let fingerprint = fingerprint(&spec)?;
        Ok(Sweep {
            spec,
            model,
            airfoil,
            velocities,
            a0_ratios,
            axes,
            variants,
            options,
            chunk_size,
            spec_json,
            model_json,
            fingerprint,
        })
    }
}

/// The axes' grids, their paths checked: not empty, not `velocity` or `a0_ratio` (always
/// axes), each once.
fn resolve_axes(specs: &[AxisSpec]) -> Result<Vec<Axis>, SweepError> {
    let mut axes: Vec<Axis> = Vec::with_capacity(specs.len());
    for (i, a) in specs.iter().enumerate() {
        let field = format!("axes[{i}]");
        let path = a.path.trim();
        if path.is_empty() || path.split('.').any(str::is_empty) {
            return Err(SweepError::spec(
                &format!("{field}.path"),
                format!("must be a dotted path of a model field such as \"structure.pitch_stiffness\", got {:?}", a.path),
            ));
        }
        if path == "velocity" || path == "a0_ratio" {
            return Err(SweepError::spec(
                &format!("{field}.path"),
                format!("{path} is an axis of every sweep: give its grid as \"{path}\""),
            ));
        }
        if let Some(j) = axes.iter().position(|b| b.path == path) {
            return Err(SweepError::spec(
                &format!("{field}.path"),
                format!("{path} is already axes[{j}]"),
            ));
        }
        axes.push(Axis {
            path: path.to_string(),
            values: a.grid.resolve(&field)?,
        });
    }
    Ok(axes)
}

/// Every combination of the axes' values (the last axis fastest), each a validated model
/// ([`ModelSpec::with_fields`]). The combinations are validated, not each value against the
/// base model: `structure.elastic_axis` × `structure.elements` may hold values that only
/// some element counts put on a node. An error names the combination, and the axis when
/// the field at fault is an axis's.
fn variants(model: &ModelSpec, axes: &[Axis], limits: &Limits) -> Result<Vec<Variant>, SweepError> {
    if axes.is_empty() {
        return Ok(vec![Variant {
            values: Vec::new(),
            model: model.clone(),
        }]);
    }
    // At most max_points (checked before): the product fits.
    let count: usize = axes.iter().map(|a| a.values.len()).product();
    let mut out = Vec::with_capacity(count);
    for n in 0..count {
        let mut rest = n;
        let mut values = vec![0.0; axes.len()];
        for (i, axis) in axes.iter().enumerate().rev() {
            values[i] = axis.values[rest % axis.values.len()];
            rest /= axis.values.len();
        }
        let assign: Vec<(&str, f64)> = axes
            .iter()
            .zip(&values)
            .map(|(a, v)| (a.path.as_str(), *v))
            .collect();
        let model = model.with_fields(&assign, limits).map_err(|e| {
            let at: Vec<String> = assign.iter().map(|(p, v)| format!("{p} = {v}")).collect();
            let field = match &e {
                freeplay_core::ModelError::Invalid { field, .. } => Some(field.as_str()),
                freeplay_core::ModelError::Parse(f) => Some(f.path.as_str()),
                _ => None,
            };
            let axis = field
                .and_then(|f| axes.iter().position(|a| a.path == f))
                .map_or_else(|| "axes".to_string(), |i| format!("axes[{i}]"));
            SweepError::spec(&axis, format!("{}: {e}", at.join(", ")))
        })?;
        out.push(Variant { values, model });
    }
    Ok(out)
}

/// The response options of `spec`, field by field over the defaults so that settings the
/// spec does not expose keep them (and new ones in freeplay-core need no change here).
#[allow(clippy::field_reassign_with_default)]
fn response_options(spec: &SweepSpec, classify: ClassifyOptions) -> ResponseOptions {
    let mut options = ResponseOptions::default();
    options.duration = spec.duration;
    options.transient = spec.transient;
    options.divergence_ratio = spec.integrator.divergence_ratio;
    options.rtol = spec.integrator.rtol;
    options.output_interval = spec.integrator.output_interval;
    options.integrator = spec.integrator.method;
    options.classify = classify;
    let l = &spec.lyapunov;
    options.lyapunov = l.enabled.then_some(LyapunovSettings {
        duration: l.duration,
        renorm_interval: l.renorm_interval,
        separation_ratio: l.separation_ratio,
    });
    options
}

/// Each limit the larger of the process-wide one and the spec's.
fn effective_limits(spec: Option<&Limits>) -> Limits {
    let mut l = freeplay_core::limits::current();
    if let Some(s) = spec {
        l.max_samples = l.max_samples.max(s.max_samples);
        l.max_elements = l.max_elements.max(s.max_elements);
        l.max_boxes = l.max_boxes.max(s.max_boxes);
        l.max_points = l.max_points.max(s.max_points);
        l.max_lyapunov_time = l.max_lyapunov_time.max(s.max_lyapunov_time);
        l.max_rows = l.max_rows.max(s.max_rows);
    }
    l
}
