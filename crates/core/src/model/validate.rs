//! Validation of a parsed model: every rule names its field.

use super::spec::*;
use crate::error::ModelError;

/// Check that `value` is finite and satisfies `ok`; `rule` says what is required.
fn check(field: &str, value: f64, ok: bool, rule: &str) -> Result<(), ModelError> {
    if !value.is_finite() {
        return Err(ModelError::invalid(
            field,
            format!("must be a finite number, got {value}"),
        ));
    }
    if !ok {
        return Err(ModelError::invalid(field, format!("{rule}, got {value}")));
    }
    Ok(())
}

fn positive(field: &str, value: f64) -> Result<(), ModelError> {
    check(field, value, value > 0.0, "must be > 0")
}

fn required(field: &str, value: Option<f64>) -> Result<f64, ModelError> {
    value.ok_or_else(|| ModelError::invalid(field, "is required for kind \"flexible\""))
}

impl StripSpec {
    fn validate(&self, flexible: bool) -> Result<(), ModelError> {
        positive("structure.chord", self.chord)?;
        positive("structure.thickness", self.thickness)?;
        check(
            "structure.elastic_axis",
            self.elastic_axis,
            (0.0..=1.0).contains(&self.elastic_axis),
            "must be a chord fraction in [0, 1]",
        )?;
        positive("structure.density", self.density)?;
        positive("structure.plunge_stiffness", self.plunge_stiffness)?;
        positive("structure.pitch_stiffness", self.pitch_stiffness)?;
        check(
            "structure.damping_ratio",
            self.damping_ratio,
            (0.0..1.0).contains(&self.damping_ratio),
            "must be in [0, 1)",
        )?;
        if let Some(nu) = self.poisson_ratio {
            check(
                "structure.poisson_ratio",
                nu,
                (0.0..0.5).contains(&nu),
                "must be in [0, 0.5)",
            )?;
        }
        if let Some(e) = self.youngs_modulus {
            positive("structure.youngs_modulus", e)?;
        }
        if flexible {
            required("structure.youngs_modulus", self.youngs_modulus)?;
            let elements = self.elements.ok_or_else(|| {
                ModelError::invalid("structure.elements", "is required for kind \"flexible\"")
            })?;
            if elements == 0 {
                return Err(ModelError::invalid(
                    "structure.elements",
                    "must be >= 1, got 0",
                ));
            }
            let node = self.elastic_axis * elements as f64;
            if (node - node.round()).abs() > 1e-9 {
                return Err(ModelError::invalid(
                    "structure.elements",
                    format!(
                        "must put a node on the elastic axis (elastic_axis × elements = {} × {} = {node} is not a whole number)",
                        self.elastic_axis, elements
                    ),
                ));
            }
        }
        if let Some(flap) = &self.flap {
            flap.validate(self, if flexible { self.elements } else { None })?;
        }
        Ok(())
    }
}

impl TypicalSectionSpec {
    fn validate(&self) -> Result<(), ModelError> {
        positive("structure.semichord", self.semichord)?;
        positive("structure.mass_ratio", self.mass_ratio)?;
        check(
            "structure.a_h",
            self.a_h,
            (-1.0..=1.0).contains(&self.a_h),
            "must be in [-1, 1] semichords",
        )?;
        check("structure.x_alpha", self.x_alpha, true, "")?;
        positive("structure.r_alpha_squared", self.r_alpha_squared)?;
        if self.r_alpha_squared <= self.x_alpha * self.x_alpha {
            return Err(ModelError::invalid(
                "structure.r_alpha_squared",
                format!(
                    "must exceed x_alpha² = {} for a positive-definite mass matrix, got {}",
                    self.x_alpha * self.x_alpha,
                    self.r_alpha_squared
                ),
            ));
        }
        positive("structure.frequency_ratio", self.frequency_ratio)?;
        positive("structure.pitch_frequency", self.pitch_frequency)?;
        check(
            "structure.damping_ratio",
            self.damping_ratio,
            (0.0..1.0).contains(&self.damping_ratio),
            "must be in [0, 1)",
        )
    }
}

impl AeroSpec {
    fn validate(&self) -> Result<(), ModelError> {
        positive("aero.air_density", self.air_density)?;
        if let MachSpec::Fixed(m) = self.mach {
            check(
                "aero.mach",
                m,
                (0.0..1.0).contains(&m),
                "must be in [0, 1) (subsonic) or \"matched\"",
            )?;
        }
        positive("aero.speed_of_sound", self.speed_of_sound)?;
        positive("aero.aspect_ratio", self.aspect_ratio)?;
        if self.chordwise_boxes == 0 {
            return Err(ModelError::invalid(
                "aero.chordwise_boxes",
                "must be >= 1, got 0",
            ));
        }
        if self.spanwise_boxes < 2 || self.spanwise_boxes % 2 != 0 {
            return Err(ModelError::invalid(
                "aero.spanwise_boxes",
                format!(
                    "must be even and >= 2 (the half wing is modelled with symmetry), got {}",
                    self.spanwise_boxes
                ),
            ));
        }
        Ok(())
    }
}

impl ReductionSpec {
    fn validate(&self) -> Result<(), ModelError> {
        if let Some(modes) = self.modes.count().filter(|&n| n < 2) {
            return Err(ModelError::invalid(
                "reduction.modes",
                format!("must be >= 2 or \"converged\", got {modes}"),
            ));
        }
        if !(self.tolerance > 0.0 && self.tolerance < 1.0) {
            return Err(ModelError::invalid(
                "reduction.tolerance",
                format!(
                    "must be in (0, 1) (a relative change), got {}",
                    self.tolerance
                ),
            ));
        }
        if self.lag_roots > 12 {
            return Err(ModelError::invalid(
                "reduction.lag_roots",
                format!("must be <= 12, got {}", self.lag_roots),
            ));
        }
        positive(
            "reduction.fictitious_inertia_ratio",
            self.fictitious_inertia_ratio,
        )?;
        if let Some(ks) = &self.reduced_frequencies {
            if ks.len() < 2 {
                return Err(ModelError::invalid(
                    "reduction.reduced_frequencies",
                    format!("needs at least 2 values, got {}", ks.len()),
                ));
            }
            for (i, &k) in ks.iter().enumerate() {
                check(
                    &format!("reduction.reduced_frequencies[{i}]"),
                    k,
                    k >= 0.0,
                    "must be >= 0",
                )?;
                if i > 0 && k <= ks[i - 1] {
                    return Err(ModelError::invalid(
                        format!("reduction.reduced_frequencies[{i}]"),
                        format!("must be increasing, got {k} after {}", ks[i - 1]),
                    ));
                }
            }
        }
        Ok(())
    }
}

/// The smallest half-gap a law may have, degrees. A freeplay response without preload
/// scales with the gap (the same class and frequency at 0.5° and 1e-300°, checked by
/// hand on rigid K_α = 2400 at 200 m/s), but below about 1e-290 rad the states near the gap
/// edges are subnormal and lose their digits (1e-320° read "damped"); 1e-100° keeps every
/// state a normal number with a wide margin.
pub(crate) const MIN_GAP_DEG: f64 = 1e-100;

impl FreeplaySpec {
    /// Check the law's fields, named under `at` (`freeplay`, `nonlinearities[0]`).
    pub(crate) fn validate_at(&self, at: &str) -> Result<(), ModelError> {
        check(
            &format!("{at}.gap_deg"),
            self.gap_deg,
            self.gap_deg >= MIN_GAP_DEG && self.gap_deg < 90.0,
            "must be in [1e-100, 90) degrees (omit \"freeplay\" for the linear model; a \
             smaller gap puts the states near its edges among the subnormal numbers, where \
             they lose their precision)",
        )?;
        check(
            &format!("{at}.offset_deg"),
            self.offset_deg,
            self.offset_deg.abs() < 90.0,
            "must be in (-90, 90) degrees",
        )?;
        check(
            &format!("{at}.preload"),
            self.preload,
            true,
            "must be a finite number (N·m per metre span, positive nose up)",
        )?;
        check(
            &format!("{at}.inner_stiffness_ratio"),
            self.inner_stiffness_ratio,
            (0.0..=1.0).contains(&self.inner_stiffness_ratio),
            "must be in [0, 1] (the stiffness inside the gap over the pitch stiffness K_α)",
        )?;
        Ok(())
    }
}

impl ModelSpec {
    /// Check every value against the process-wide [`crate::limits::current`] limits; the
    /// first violation is returned with its field path.
    pub fn validate(&self) -> Result<(), ModelError> {
        self.validate_with(&crate::limits::current())
    }

    /// Check every value, sizes against `limits` (before anything is allocated).
    pub fn validate_with(&self, limits: &crate::limits::Limits) -> Result<(), ModelError> {
        if let StructureSpec::Flexible(s) | StructureSpec::Rigid(s) = &self.structure {
            if let Some(n) = s.elements.filter(|&n| n > limits.max_elements) {
                return Err(ModelError::invalid(
                    "structure.elements",
                    format!(
                        "is {n}, above the limit of {} elements (max_elements): use at most {}, or raise the limit (--max-elements N, or \"limits\": {{\"max_elements\": N}} in a sweep spec)",
                        limits.max_elements, limits.max_elements
                    ),
                ));
            }
        }
        let boxes = self
            .aero
            .chordwise_boxes
            .saturating_mul(self.aero.spanwise_boxes);
        if boxes > limits.max_boxes {
            return Err(ModelError::invalid(
                "aero.chordwise_boxes",
                format!(
                    "× aero.spanwise_boxes = {} × {} = {boxes} boxes, above the limit of {} (max_boxes): use at most {} boxes, or raise the limit (--max-boxes N, or \"limits\": {{\"max_boxes\": N}} in a sweep spec)",
                    self.aero.chordwise_boxes, self.aero.spanwise_boxes, limits.max_boxes, limits.max_boxes
                ),
            ));
        }
        match &self.structure {
            StructureSpec::Flexible(s) => s.validate(true)?,
            StructureSpec::Rigid(s) => s.validate(false)?,
            StructureSpec::TypicalSection(s) => s.validate()?,
            StructureSpec::TypicalSectionFlap(s) => s.validate(self.aero.air_density)?,
        }
        self.aero.validate()?;
        if let Some(fp) = &self.freeplay {
            fp.validate_at("freeplay")?;
        }
        self.validate_nonlinearities()?;
        self.reduction.validate()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SEED: &str = r#"{
      "structure": {"kind": "flexible", "chord": 0.156, "thickness": 0.002, "elastic_axis": 0.375,
        "youngs_modulus": 71e9, "poisson_ratio": 0.33, "density": 2700.0, "elements": 8,
        "plunge_stiffness": 5.0e5, "pitch_stiffness": 2400.0, "damping_ratio": 0.005},
      "aero": {"method": "dlm", "air_density": 1.225, "mach": 0.0},
      "freeplay": {"gap_deg": 0.5},
      "reduction": {"modes": 4, "lag_roots": 4}
    }"#;

    fn err(text: &str) -> String {
        ModelSpec::from_json(text).unwrap_err().to_string()
    }

    #[test]
    fn seed_model_parses_with_defaults() {
        let m = ModelSpec::from_json(SEED).unwrap();
        assert_eq!(m.aero.aspect_ratio, 20.0);
        assert_eq!(m.aero.chordwise_boxes, 10);
        assert_eq!(m.reduction.modes, ModeCount::Count(4));
        assert!((m.gap_rad() - 0.5f64.to_radians()).abs() < 1e-15);
        // Round trip through serde keeps the model.
        let again = ModelSpec::from_json(&serde_json::to_string(&m).unwrap()).unwrap();
        assert_eq!(again, m);
    }

    /// `reduction.modes` is a count or `"converged"`, the default when absent; the
    /// serialized model leaves out `"converged"` and the default tolerance, so a model
    /// reads back the same; mistakes name `reduction.modes` / `reduction.tolerance`.
    #[test]
    fn modes_take_a_count_or_converged() {
        let converged = SEED.replace(r#""modes": 4"#, r#""modes": "converged""#);
        let absent = SEED.replace(r#""modes": 4, "#, "");
        for text in [&converged, &absent] {
            let m = ModelSpec::from_json(text).unwrap();
            assert_eq!(m.reduction.modes, ModeCount::Converged);
            assert_eq!(m.reduction.tolerance, 1e-3);
            let json = serde_json::to_string(&m).unwrap();
            assert!(
                !json.contains("modes") && !json.contains("tolerance"),
                "{json}"
            );
            assert_eq!(ModelSpec::from_json(&json).unwrap(), m);
        }
        let m =
            ModelSpec::from_json(&SEED.replace(r#""modes": 4"#, r#""tolerance": 1e-4"#)).unwrap();
        assert_eq!(m.reduction.tolerance, 1e-4);
        let json = serde_json::to_string(&ModelSpec::from_json(SEED).unwrap()).unwrap();
        assert!(json.contains(r#""modes":4"#), "{json}");
        for (to, needle) in [
            (
                r#""modes": "many""#,
                r#"reduction.modes: invalid value: string "many", expected a number of modes (an integer >= 2) or "converged""#,
            ),
            (
                r#""modes": 4.5"#,
                "reduction.modes: invalid type: floating point `4.5`",
            ),
            (
                r#""modes": -1"#,
                "reduction.modes: invalid type: integer `-1`",
            ),
            (
                r#""modes": 0"#,
                r#"reduction.modes must be >= 2 or "converged", got 0"#,
            ),
            (
                r#""modes": 4, "tolerance": 0"#,
                "reduction.tolerance must be in (0, 1)",
            ),
            (
                r#""modes": 4, "tolerance": 2"#,
                "reduction.tolerance must be in (0, 1)",
            ),
            (
                r#""modes": 4, "tolerance": "tight""#,
                "reduction.tolerance: invalid type",
            ),
        ] {
            let e = err(&SEED.replace(r#""modes": 4"#, to));
            assert!(e.contains(needle), "expected `{needle}` in `{e}`");
        }
    }

    #[test]
    fn matched_mach_parses() {
        let t = SEED.replace(r#""mach": 0.0"#, r#""mach": "matched""#);
        let m = ModelSpec::from_json(&t).unwrap();
        assert_eq!(m.aero.mach, MachSpec::Matched(MatchedTag::Matched));
    }

    #[test]
    fn each_mistake_names_its_field() {
        let cases = [
            (
                SEED.replace("0.156", "-1"),
                "structure.chord must be > 0, got -1",
            ),
            (
                SEED.replace("\"chord\"", "\"chrd\""),
                "unknown field `chrd`",
            ),
            (
                SEED.replace("2400.0", "-5"),
                "structure.pitch_stiffness must be > 0",
            ),
            (
                SEED.replace("\"elements\": 8", "\"elements\": 5"),
                "structure.elements must put a node on the elastic axis",
            ),
            (
                SEED.replace("\"mach\": 0.0", "\"mach\": 1.2"),
                "aero.mach must be in [0, 1)",
            ),
            (
                SEED.replace("\"gap_deg\": 0.5", "\"gap_deg\": -0.5"),
                "freeplay.gap_deg",
            ),
            (
                SEED.replace("\"gap_deg\": 0.5", "\"gap_deg\": 1e-320"),
                "freeplay.gap_deg must be in [1e-100, 90) degrees",
            ),
            (
                SEED.replace("\"modes\": 4", "\"modes\": 1"),
                "reduction.modes must be >= 2",
            ),
            (
                SEED.replace("\"kind\": \"flexible\"", "\"kind\": \"bendy\""),
                "unknown variant `bendy`",
            ),
            (
                SEED.replace("\"lag_roots\": 4", "\"lag_roots\": 4, \"lags\": 2"),
                "reduction.lags: unknown field `lags`",
            ),
            (
                SEED.replace("\"air_density\": 1.225", "\"air_density\": \"thick\""),
                "aero.air_density",
            ),
            (
                SEED.replace("\"youngs_modulus\": 71e9,", ""),
                "structure.youngs_modulus is required",
            ),
            ("{".to_string(), "EOF"),
        ];
        for (text, needle) in cases {
            let e = err(&text);
            assert!(e.contains(needle), "expected `{needle}` in `{e}`");
        }
    }

    #[test]
    fn typical_section_parses_and_checks_mass_matrix() {
        let t = r#"{"structure": {"kind":"typical_section","semichord":1.0,"mass_ratio":20,"a_h":-0.2,
            "x_alpha":0.1,"r_alpha_squared":0.24,"frequency_ratio":0.4,"pitch_frequency":1.0,
            "damping_ratio":0.0}, "aero": {"method": "theodorsen"}}"#;
        assert!(ModelSpec::from_json(t).is_ok());
        let bad = t.replace("0.24", "0.005");
        assert!(err(&bad).contains("structure.r_alpha_squared must exceed"));
    }
}
