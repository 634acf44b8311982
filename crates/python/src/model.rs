//! `freeplay.Model`: a validated model file and the frequency-domain analyses of it.

use std::path::PathBuf;

use freeplay_core::aero::AeroSummary;
use freeplay_core::convergence::{modes_used, modes_used_at, WithModesUsed};
use freeplay_core::export::ExportedSystem;
use freeplay_core::flutter::{
    flutter_analysis, lco_study, multi_lco_study, with_parameter, AeroTable, FlutterMethod,
    FlutterOptions, FlutterSystem, LcoOptions, LcoStudy, MultiLcoOptions, MultiLcoStudy,
    ParameterStudy, PkDamping, QEvaluation, StudyParameter, VgOptions,
};
use freeplay_core::model::MachSpec;
use freeplay_core::structure::{NaturalFrequencies, StructuralModel};
use freeplay_core::{Airfoil, ModelSpec};
use pyo3::prelude::*;

use crate::args;
use crate::boundary;
use crate::cache::Cache;
use crate::continuation;
use crate::convert::to_python;
use crate::error::Error;
use crate::guard::compute;
use crate::simulate;
use crate::table::arrow_table;
use freeplay_sweep::dataset::{self, Shape};

/// An aeroelastic model (the JSON model file of the CLI), validated.
///
/// Build it with `Model.load(path)`, `Model.from_json(text)` or `Model.from_dict(d)`; a
/// bad field raises `freeplay.InputError` whose `.path` is the field's dotted path.
#[pyclass(module = "freeplay", frozen)]
pub struct Model {
    pub(crate) spec: ModelSpec,
    /// Where the model came from (the file's path), prefixed to error messages as the
    /// CLI does.
    pub(crate) label: String,
    /// The airfoils and fits built so far.
    cache: Cache,
}

impl Model {
    fn parse(py: Python<'_>, text: String, label: String) -> PyResult<Model> {
        let spec = compute(py, || {
            ModelSpec::from_json(&text).map_err(|e| Error::model(Some(&label), e))
        })?;
        Ok(Model {
            spec,
            label,
            cache: Cache::default(),
        })
    }

    fn airfoil(&self) -> Result<Airfoil, Error> {
        Airfoil::new(&self.spec).map_err(|e| Error::model(Some(&self.label), e))
    }
}

#[pymethods]
impl Model {
    /// Read and validate the model file at `path` (JSON, the CLI's model file).
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<Model> {
        let label = path.display().to_string();
        let text = std::fs::read_to_string(&path).map_err(|e| {
            Error::input(None, format!("cannot read model file {label}: {e}")).into_pyerr(py)
        })?;
        Model::parse(py, text, label)
    }

    /// Parse and validate a model from its JSON text.
    #[staticmethod]
    fn from_json(py: Python<'_>, text: String) -> PyResult<Model> {
        Model::parse(py, text, "model".into())
    }

    /// Validate a model given as a dict (what `json.load` of a model file gives).
    #[staticmethod]
    fn from_dict(py: Python<'_>, d: &Bound<'_, PyAny>) -> PyResult<Model> {
        let text: String = py.import("json")?.call_method1("dumps", (d,))?.extract()?;
        Model::parse(py, text, "model".into())
    }

    /// The model as JSON text (the parsed file with every default filled in).
    fn to_json(&self) -> PyResult<String> {
        serde_json::to_string(&self.spec)
            .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))
    }

    fn __repr__(&self) -> String {
        format!("freeplay.Model({:?})", self.label)
    }

    /// Natural frequencies, Hz: the full-order linear model's, the uncoupled pitch and
    /// plunge (seed eq. 22) and the fictitious-mass reduced model's with the pitch spring
    /// restored. The dict of `freeplay modes MODEL --json`.
    fn modes(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let f = compute(py, || {
            let model =
                StructuralModel::from_spec(&self.spec).map_err(|e| Error::model(None, e))?;
            let f = freeplay_core::convergence::modes_for(&self.spec, &model)
                .and_then(|modes| NaturalFrequencies::new(&model, modes, &self.spec.reduction))
                .map_err(|e| Error::model(Some(&self.label), e))?;
            let n = modes_used(&self.spec).map_err(|e| Error::model(Some(&self.label), e))?;
            Ok((f, n))
        })?;
        to_python(py, &WithModesUsed::new(&f.0, f.1))
    }

    /// Section coefficients of rigid motion (c_l = L/(qc), c_m = M_EA/(qc²), per rad and
    /// per h/b) at the reduced frequencies k = ωb/U (each ≥ 0) and the Roger fit of the
    /// modal aerodynamic matrix, at Mach `mach` (default the model's; required when the
    /// model says "matched"). The dict of `freeplay aero MODEL --json`.
    #[pyo3(signature = (reduced_frequencies=None, mach=None))]
    fn aero(
        &self,
        py: Python<'_>,
        reduced_frequencies: Option<Vec<f64>>,
        mach: Option<f64>,
    ) -> PyResult<Py<PyAny>> {
        let ks = reduced_frequencies.unwrap_or_else(|| vec![0.0, 0.1, 0.5, 1.0]);
        let summary = compute(py, || {
            args::positive_list("reduced_frequencies", &ks, false, 1)?;
            let mach = match (mach, self.spec.aero.mach) {
                (Some(m), _) if !(0.0..1.0).contains(&m) => {
                    return Err(Error::argument(
                        "mach",
                        format!("must be in [0, 1), got {m}"),
                    ))
                }
                (Some(m), _) => m,
                (None, MachSpec::Fixed(m)) => m,
                (None, MachSpec::Matched(_)) => {
                    return Err(Error::argument(
                        "mach",
                        "aero.mach is \"matched\": give the Mach number",
                    ))
                }
            };
            AeroSummary::new(&self.airfoil()?, mach, &ks).map_err(|e| Error::model(None, e))
        })?;
        to_python(py, &summary)
    }

    /// Linear flutter and static divergence: `method` "vg" (the k method over the reduced
    /// frequencies `reduced_frequencies`, each > 0; default 81 log-spaced from 2 to 0.01)
    /// or "pk" (roots at the airspeeds `speeds` = (start, stop, count) in m/s; default 50
    /// steps up to 1.25 × the V-g flutter/divergence speed; structural `damping`
    /// "hysteretic" or "viscous"); `order` "reduced" or "full". Mode numbers are 1-based
    /// as in the CLI's JSON; `q_evaluation` "interpolated" (the default: Q(k) tabulated
    /// once per Mach number and interpolated, as the CLI's `--q-evaluation`) or "direct"
    /// (the DLM at every k). The dict of `freeplay flutter MODEL --json`.
    #[pyo3(signature = (method="vg", order="reduced", reduced_frequencies=None, speeds=None, damping="hysteretic", q_evaluation="interpolated"))]
    #[allow(clippy::too_many_arguments)]
    fn flutter(
        &self,
        py: Python<'_>,
        method: &str,
        order: &str,
        reduced_frequencies: Option<Vec<f64>>,
        speeds: Option<(f64, f64, i64)>,
        damping: &str,
        q_evaluation: &str,
    ) -> PyResult<Py<PyAny>> {
        let (method, order, damping) = (method.to_string(), order.to_string(), damping.to_string());
        let q_evaluation = q_evaluation.to_string();
        let analysis = compute(py, || {
            let table = AeroTable::with_evaluation(args::q_evaluation(&q_evaluation)?);
            let mut options = FlutterOptions {
                method: match method.as_str() {
                    "vg" => FlutterMethod::Vg,
                    "pk" => FlutterMethod::Pk,
                    other => {
                        return Err(Error::argument(
                            "method",
                            format!("expected \"vg\" or \"pk\", got {other:?}"),
                        ))
                    }
                },
                ..FlutterOptions::default()
            };
            options.pk.damping = match damping.as_str() {
                "hysteretic" => PkDamping::Hysteretic,
                "viscous" => PkDamping::Viscous,
                other => {
                    return Err(Error::argument(
                        "damping",
                        format!("expected \"hysteretic\" or \"viscous\", got {other:?}"),
                    ))
                }
            };
            let pk = options.method == FlutterMethod::Pk;
            if let Some(ks) = reduced_frequencies {
                if pk {
                    return Err(Error::argument(
                        "reduced_frequencies",
                        "applies to method=\"vg\" only",
                    ));
                }
                args::positive_list("reduced_frequencies", &ks, true, 2)?;
                options.vg.reduced_frequencies = Some(ks);
            }
            if let Some(range) = speeds {
                if !pk {
                    return Err(Error::argument("speeds", "applies to method=\"pk\" only"));
                }
                let values = args::range("speeds", range, 2)?;
                if range.1 <= range.0 {
                    return Err(Error::argument("speeds", "need START < STOP"));
                }
                options.pk.speeds = Some(values);
            }
            let order = args::order(&order)?;
            let airfoil = self.airfoil()?;
            let system = FlutterSystem::new(&airfoil, order);
            let analysis = flutter_analysis(&system, &table, &options)
                .map_err(|e| Error::model(Some(&self.label), e))?;
            Ok((analysis, airfoil.modes_used_at(order)))
        })?;
        to_python(py, &WithModesUsed::new(&analysis.0, analysis.1))
    }

    /// Describing-function limit cycles (seed §2.1): for each pitch amplitude ratio A/s
    /// (> 1, s the freeplay half-gap) the flutter point of the model with the pitch spring
    /// N(A)·K_α (LCO speed, m/s, and frequency, Hz), and the linear flutter point; the
    /// minimum LCO speed refined between the grid amplitudes unless `refine` is False.
    /// The model must have a "freeplay". `q_evaluation` as for `flutter`. The dict of
    /// `freeplay lco MODEL --json`.
    #[pyo3(signature = (amplitude_ratios=None, order="reduced", refine=true, q_evaluation="interpolated"))]
    fn lco(
        &self,
        py: Python<'_>,
        amplitude_ratios: Option<Vec<f64>>,
        order: &str,
        refine: bool,
        q_evaluation: &str,
    ) -> PyResult<Py<PyAny>> {
        let ratios = amplitude_ratios.unwrap_or_else(|| vec![1.2, 1.5, 2.0, 2.5, 3.0, 5.0, 10.0]);
        let order = order.to_string();
        let q_evaluation = q_evaluation.to_string();
        let study = compute(py, || {
            let table = AeroTable::with_evaluation(args::q_evaluation(&q_evaluation)?);
            if self.spec.nonlinearity().is_none() {
                return Err(Error::input(
                    Some("freeplay"),
                    format!(
                        "{}: the model has no \"freeplay\" nor \"nonlinearities\"",
                        self.label
                    ),
                ));
            }
            if let Some(bad) = ratios.iter().find(|r| !(r.is_finite() && **r > 1.0)) {
                return Err(Error::argument(
                    "amplitude_ratios",
                    format!("each value must be > 1 (A/s <= 1 stays inside the gap), got {bad}"),
                ));
            }
            let options = LcoOptions {
                vg: VgOptions::default(),
                order: args::order(&order)?,
                refine_minimum: refine,
            };
            let airfoil = self.airfoil()?;
            let model_error = |e| Error::model(Some(&self.label), e);
            // Tabulated once before the amplitudes run in parallel on the table.
            table.prepare(&airfoil).map_err(model_error)?;
            let modes = airfoil.modes_used_at(options.order);
            // Several nonlinearities: the multi-input describing function, as `freeplay lco`.
            if self.spec.nonlinearity_list().len() > 1 {
                let options = MultiLcoOptions {
                    lco: LcoOptions {
                        refine_minimum: false,
                        ..options
                    },
                    ..MultiLcoOptions::default()
                };
                let study =
                    multi_lco_study(&airfoil, &table, &ratios, &options).map_err(model_error)?;
                return Ok((LcoOutcome::Several(study), modes));
            }
            let study = lco_study(&airfoil, &table, &ratios, &options).map_err(model_error)?;
            Ok((LcoOutcome::One(study), modes))
        })?;
        to_python(py, &WithModesUsed::new(&study.0, study.1))
    }

    /// Natural frequencies (Hz) and V-g flutter and divergence speeds (m/s) against one
    /// parameter: `pitch_stiffness` K_α (N·m/rad) or `thickness` (m), each given as
    /// (start, stop, count), equally spaced and inclusive (a strip model only). The dict
    /// of `freeplay study MODEL --json`; `q_evaluation` as for `flutter`.
    #[pyo3(signature = (pitch_stiffness=None, thickness=None, order="reduced", q_evaluation="interpolated"))]
    fn study(
        &self,
        py: Python<'_>,
        pitch_stiffness: Option<(f64, f64, i64)>,
        thickness: Option<(f64, f64, i64)>,
        order: &str,
        q_evaluation: &str,
    ) -> PyResult<Py<PyAny>> {
        let order = order.to_string();
        let q_evaluation = q_evaluation.to_string();
        let study = compute(py, || {
            let evaluation = args::q_evaluation(&q_evaluation)?;
            let table = AeroTable::with_evaluation(evaluation);
            let (parameter, name, range) = match (pitch_stiffness, thickness) {
                (Some(r), None) => (StudyParameter::PitchStiffness, "pitch_stiffness", r),
                (None, Some(r)) => (StudyParameter::Thickness, "thickness", r),
                _ => {
                    return Err(Error::input(
                        None,
                        "give exactly one of pitch_stiffness, thickness",
                    ))
                }
            };
            let values = args::range(name, range, 1)?;
            for &v in &values {
                with_parameter(&self.spec, parameter, v)
                    .map_err(|e| Error::argument(name, format!("value {v}: {e}")))?;
            }
            let order = args::order(&order)?;
            let model_error = |e| Error::model(Some(&self.label), e);
            if evaluation == QEvaluation::Interpolated {
                // Tabulated once before the values run in parallel on the table.
                table.prepare(&self.airfoil()?).map_err(model_error)?;
            }
            let study = ParameterStudy::new(
                &self.spec,
                parameter,
                &values,
                &table,
                order,
                &VgOptions::default(),
            )
            .map_err(model_error)?;
            Ok((
                study,
                modes_used_at(&self.spec, order).map_err(model_error)?,
            ))
        })?;
        to_python(py, &WithModesUsed::new(&study.0, study.1))
    }

    /// The piecewise-linear state-space system at airspeed `velocity` (m/s, ≥ 0; 0 = in
    /// vacuo) with the initial state at α₀/s = `a0_ratio` (degrees for a model without
    /// freeplay), every structural DOF kept when `full_order`: the dict that
    /// `freeplay model MODEL --velocity U --a0-ratio R --export FILE` writes.
    #[pyo3(signature = (velocity, a0_ratio=1.0, full_order=false))]
    fn export(
        &self,
        py: Python<'_>,
        velocity: f64,
        a0_ratio: f64,
        full_order: bool,
    ) -> PyResult<Py<PyAny>> {
        let system = compute(py, || {
            if !(velocity.is_finite() && velocity >= 0.0) {
                return Err(Error::argument(
                    "velocity",
                    format!("must be >= 0, got {velocity}"),
                ));
            }
            if !(a0_ratio.is_finite() && a0_ratio > 0.0) {
                return Err(Error::argument(
                    "a0_ratio",
                    format!("must be > 0, got {a0_ratio}"),
                ));
            }
            let mut airfoil = self.airfoil()?;
            if full_order {
                airfoil = airfoil.full_order().map_err(|e| Error::model(None, e))?;
            }
            ExportedSystem::new(&airfoil, velocity, a0_ratio).map_err(|e| Error::model(None, e))
        })?;
        to_python(py, &system)
    }

    /// Simulate the response from the seed's initial condition (α₀ = `a0_ratio` · s, s the
    /// freeplay half-gap; degrees for a model without freeplay) at airspeed `velocity`
    /// (m/s, ≥ 0; 0 = in vacuo) for `duration` s, analysing it after `transient` s, with
    /// `integrator` "exact" (closed-form piecewise-affine flow) or "verner" (adaptive
    /// Verner 6(5), rtol 1e-8); `lyapunov_spectrum` also gives the whole spectrum from the
    /// tangent flow (exact only); `full_order` keeps every structural DOF.
    ///
    /// Returns a `freeplay.Run`: `run.summary` is the dict of `freeplay simulate --json`,
    /// `run.t`, `run.alpha`, `run.alpha_dot`, `run.h`, `run.h_dot`, `run.w_le` the time
    /// history (s, rad, rad/s, m, m/s, m) as NumPy float64 arrays and `run.table` the same
    /// as the pyarrow Table `simulate --out` writes. A duration whose samples exceed the
    /// `max_samples` limit raises InputError (path "duration").
    #[pyo3(signature = (velocity, a0_ratio, duration=2.0, transient=1.0, integrator="exact", lyapunov_spectrum=false, full_order=false))]
    #[allow(clippy::too_many_arguments)]
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        velocity: f64,
        a0_ratio: f64,
        duration: f64,
        transient: f64,
        integrator: &str,
        lyapunov_spectrum: bool,
        full_order: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        let integrator = integrator.to_string();
        let run = compute(py, || {
            let request = simulate::Request {
                velocity,
                a0_ratio,
                duration,
                transient,
                integrator: simulate::integrator(&integrator)?,
                lyapunov_spectrum,
                full_order,
            };
            simulate::simulate(&self.spec, &self.label, &self.cache, &request)
        })?;
        let summary = to_python(py, &run.summary)?;
        let metadata = run.metadata.pairs();
        let table = match &run.flap {
            // The run file of a section with a flap: `beta`, `beta_dot` after the others.
            Some((beta, beta_dot)) => {
                let rows = dataset::flap_run_rows(&run.samples, (beta, beta_dot))
                    .map_err(|e| Error::Runtime(e.to_string()).into_pyerr(py))?;
                arrow_table(py, &rows, &Shape::default(), &metadata)?
            }
            None => arrow_table(py, &run.samples, &Shape::default(), &metadata)?,
        };
        py.import("freeplay.run")?
            .getattr("Run")?
            .call1((summary, table))
    }

    /// Limit-cycle branches by continuation (pseudo-arclength in airspeed with shooting on
    /// the piecewise-linear system, Floquet multipliers for stability): the family through
    /// the periodic orbit the response at `from_run` = (U m/s, α₀/s) settles on, or through
    /// the describing-function LCO of amplitude `from_df` = A/s (> 1; with two
    /// nonlinearities the multi-input DF's, A/s the classified one's), followed both ways
    /// within `speed_range` = (lo, hi) m/s (default 0.5·U to 1.5·U), at most `max_points`
    /// points per direction; with `follow_period_doubling` the period-2T branches born at
    /// its period doublings too. The model must have a "freeplay".
    ///
    /// Returns `(report, branches)`: the dict of `freeplay continue --json` and a pyarrow
    /// Table of the branch files' columns (`continue --out DIR`'s
    /// `DIR/branches/part-*.parquet`: branch 0 the first, then the doubled ones; velocity
    /// m/s, period s, frequency_hz, pitch_amplitude_ratio, stable, multipliers, state, ...).
    #[pyo3(signature = (from_run=None, from_df=None, speed_range=None, max_points=200, follow_period_doubling=false))]
    fn continue_lco<'py>(
        &self,
        py: Python<'py>,
        from_run: Option<(f64, f64)>,
        from_df: Option<f64>,
        speed_range: Option<(f64, f64)>,
        max_points: usize,
        follow_period_doubling: bool,
    ) -> PyResult<(Py<PyAny>, Bound<'py, PyAny>)> {
        let (family, rows, metadata) = compute(py, || {
            let from = continuation::From::given(from_run, from_df)?;
            let request = continuation::Request {
                from,
                speed_range,
                max_points,
                follow_period_doubling,
            };
            let family = continuation::continue_family(&self.spec, &self.label, &request)?;
            let (rows, metadata) = continuation::branch_rows(&self.spec, &family)?;
            let n = modes_used(&self.spec).map_err(|e| Error::model(Some(&self.label), e))?;
            Ok(((family, n), rows, metadata))
        })?;
        let (family, n) = family;
        let report = to_python(py, &WithModesUsed::new(&family.report(0, None), n))?;
        let table = arrow_table(py, &rows, &Shape::default(), &metadata)?;
        Ok((report, table))
    }

    /// A stability boundary by two-parameter continuation, as `freeplay boundary`: the LCO
    /// branch from `from_run` = (U m/s, α₀/s) or `from_df` = A/s is continued in airspeed
    /// (within `speed_range` = (lo, hi) m/s, default 0.5·U to 1.5·U) to its first
    /// `bifurcation` ("fold", "period_doubling", "neimark_sacker" or "grazing"), which is then followed in
    /// (`parameter`, airspeed): `parameter` a numeric model field by its dotted path (e.g.
    /// "structure.pitch_stiffness"), `range` = (lo, hi) in its units holding the model's
    /// value, at most `max_points` points per direction. The model must have one
    /// nonlinearity.
    ///
    /// Returns `(report, curve)`: the dict of `freeplay boundary --json` and a pyarrow
    /// Table of the curve file's columns (`boundary --out DIR`'s
    /// `DIR/boundaries/part-00000.parquet`: curve, point, kind, parameter_path, parameter,
    /// velocity m/s, period s, frequency_hz, pitch_amplitude_ratio, signature,
    /// test_function, state).
    #[pyo3(signature = (bifurcation, parameter, range, from_run=None, from_df=None, speed_range=None, max_points=50))]
    #[allow(clippy::too_many_arguments)]
    fn boundary<'py>(
        &self,
        py: Python<'py>,
        bifurcation: String,
        parameter: String,
        range: (f64, f64),
        from_run: Option<(f64, f64)>,
        from_df: Option<f64>,
        speed_range: Option<(f64, f64)>,
        max_points: usize,
    ) -> PyResult<(Py<PyAny>, Bound<'py, PyAny>)> {
        let (found, n) = compute(py, || {
            let from = continuation::From::given(from_run, from_df)?;
            let request = boundary::Request {
                bifurcation: &bifurcation,
                parameter: freeplay_core::continuation::boundary::Parameter {
                    path: parameter.clone(),
                    range,
                },
                from,
                speed_range,
                max_points,
            };
            let found = boundary::continue_boundary(&self.spec, &self.label, &request)?;
            let n = modes_used(&self.spec).map_err(|e| Error::model(Some(&self.label), e))?;
            Ok((found, n))
        })?;
        let report = to_python(py, &WithModesUsed::new(&found.report, n))?;
        let table = arrow_table(py, &found.rows, &Shape::default(), &found.metadata)?;
        Ok((report, table))
    }
}

/// What `Model.lco` returns: the describing-function study of one nonlinearity, or the
/// multi-input one of several (each serialised as `freeplay lco --json` prints it).
#[derive(serde::Serialize)]
#[serde(untagged)]
enum LcoOutcome {
    One(LcoStudy),
    Several(MultiLcoStudy),
}
