//! Setting a numeric field of a model by its dotted path: the model-field axes of a sweep,
//! the parameter of a study.

use serde_json::{Map, Value};

use super::spec::ModelSpec;
use crate::error::ModelError;
use crate::limits::Limits;

impl ModelSpec {
    /// This model with the numeric field at the dotted `path` (`structure.pitch_stiffness`,
    /// `freeplay.preload`) set to `value`, validated against the process-wide
    /// [`crate::limits::current`] limits. See [`ModelSpec::with_fields`].
    pub fn with_field(&self, path: &str, value: f64) -> Result<ModelSpec, ModelError> {
        self.with_fields(&[(path, value)], &crate::limits::current())
    }

    /// This model with each `(path, value)` of `fields` set, validated once, with sizes
    /// against `limits`.
    ///
    /// A field left at its default (absent from the file, as `freeplay.preload`) can be
    /// set, and so can one inside an absent object (`freeplay.gap_deg` of a linear model
    /// makes a freeplay). A whole `value` is written as an integer, so integer fields such
    /// as `structure.elements` take it. Errors name the field: not a dotted path, not
    /// finite, not numeric (`aero.method is not a numeric field of the model (it is "dlm")`),
    /// unknown to the model, or a value the model does not allow.
    pub fn with_fields(
        &self,
        fields: &[(&str, f64)],
        limits: &Limits,
    ) -> Result<ModelSpec, ModelError> {
        let mut json = serde_json::to_value(self).map_err(|e| ModelError::Numerical {
            what: "writing the model as JSON",
            detail: e.to_string(),
        })?;
        let mut created = Vec::new();
        for &(path, value) in fields {
            if let Some(object) = set_number(&mut json, path, value)? {
                created.push((object, path));
            }
        }
        ModelSpec::from_value_with(json, limits).map_err(|e| match e {
            // An object the model did not have, made by these fields, still lacks a
            // required one: say so, not only serde's "missing field".
            ModelError::Parse(f) if f.message.starts_with("missing field") => {
                match created.iter().find(|(object, _)| *object == f.path) {
                    Some((object, by)) => ModelError::invalid(
                        object.clone(),
                        format!(
                            "is absent from the model, and setting {by} does not make one: {} (give it in the model file, or as another axis)",
                            f.message
                        ),
                    ),
                    None => ModelError::Parse(f),
                }
            }
            other => other,
        })
    }
}

/// Set the number at the dotted `path` of the object `json`, creating absent objects on the
/// way (the path of the first one created is returned); a field that is present must be a
/// number.
fn set_number(json: &mut Value, path: &str, value: f64) -> Result<Option<String>, ModelError> {
    let parts: Vec<&str> = path.split('.').collect();
    let Some((last, parents)) = parts
        .split_last()
        .filter(|_| parts.iter().all(|p| !p.is_empty()))
    else {
        return Err(ModelError::invalid(
            path,
            "is not a dotted path of a model field such as \"structure.pitch_stiffness\"",
        ));
    };
    if !value.is_finite() {
        return Err(ModelError::invalid(
            path,
            format!("must be a finite number, got {value}"),
        ));
    }
    let mut node = json;
    let mut created = None;
    for (depth, part) in parents.iter().enumerate() {
        let map = object(node, &parts[..depth])?;
        if created.is_none() && !map.contains_key(*part) {
            created = Some(parts[..=depth].join("."));
        }
        node = map
            .entry(part.to_string())
            .or_insert_with(|| Value::Object(Map::new()));
    }
    put(object(node, parents)?, path, last, value)?;
    Ok(created)
}

/// `node`, the value at the path `at`, as an object.
fn object<'a>(node: &'a mut Value, at: &[&str]) -> Result<&'a mut Map<String, Value>, ModelError> {
    match node {
        Value::Object(map) => Ok(map),
        _ => Err(ModelError::invalid(
            at.join("."),
            "is not an object of the model",
        )),
    }
}

/// `map[key] = value`, an integer when `value` is whole; `path` names the field.
fn put(map: &mut Map<String, Value>, path: &str, key: &str, value: f64) -> Result<(), ModelError> {
    if let Some(old) = map.get(key).filter(|old| !old.is_number()) {
        return Err(ModelError::invalid(
            path,
            format!("is not a numeric field of the model (it is {old})"),
        ));
    }
    let whole = value.fract() == 0.0 && value.abs() < 9.0e15;
    let number = if whole {
        Value::from(value as i64)
    } else {
        Value::from(value)
    };
    map.insert(key.to_string(), number);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::StructureSpec;
    use crate::test_support::model_text;

    fn model(name: &str) -> ModelSpec {
        ModelSpec::from_json(&model_text(name)).unwrap()
    }

    fn invalid(e: ModelError) -> (String, String) {
        match e {
            ModelError::Invalid { field, problem } => (field, problem),
            other => panic!("expected ModelError::Invalid, got {other:?}"),
        }
    }

    #[test]
    fn sets_a_nested_field_and_keeps_the_rest() {
        let base = model("rigid-ka2400");
        let m = base.with_field("structure.pitch_stiffness", 812.5).unwrap();
        let StructureSpec::Rigid(strip) = &m.structure else {
            panic!("a rigid strip");
        };
        assert_eq!(strip.pitch_stiffness, 812.5);
        let mut want = base.clone();
        if let StructureSpec::Rigid(s) = &mut want.structure {
            s.pitch_stiffness = 812.5;
        }
        assert_eq!(m, want);
        let m = base.with_field("aero.air_density", 0.9).unwrap();
        assert_eq!(m.aero.air_density, 0.9);
    }

    /// A field left at its default is written, and so is one inside an absent object.
    #[test]
    fn creates_a_defaulted_field() {
        let m = model("rigid-ka2400")
            .with_field("freeplay.preload", 2.5)
            .unwrap();
        let fp = m.freeplay.as_ref().unwrap();
        assert_eq!((fp.gap_deg, fp.preload), (0.5, 2.5));
        let linear = model("typical-section-hodges");
        assert!(linear.freeplay.is_none());
        let m = linear.with_field("freeplay.gap_deg", 0.25).unwrap();
        assert_eq!(m.freeplay.unwrap().gap_deg, 0.25);
        // The object alone is no model: its required fields still are, and the error
        // says the object is absent (not only "missing field").
        let e = linear.with_field("freeplay.preload", 1.0).unwrap_err();
        assert_eq!(
            e.to_string(),
            "freeplay is absent from the model, and setting freeplay.preload does not make one: missing field `gap_deg` (give it in the model file, or as another axis)"
        );
        // With the required field among the fields set, the object is made.
        let m = linear
            .with_fields(
                &[("freeplay.offset_deg", 0.1), ("freeplay.gap_deg", 0.5)],
                &Limits::default(),
            )
            .unwrap();
        let fp = m.freeplay.unwrap();
        assert_eq!((fp.gap_deg, fp.offset_deg), (0.5, 0.1));
    }

    #[test]
    fn whole_values_set_integer_fields() {
        let m = model("flexible-ka2400")
            .with_field("structure.elements", 16.0)
            .unwrap();
        let StructureSpec::Flexible(strip) = &m.structure else {
            panic!("a flexible strip");
        };
        assert_eq!(strip.elements, Some(16));
        let m = m.with_field("reduction.modes", 6.0).unwrap();
        assert_eq!(m.reduction.modes, crate::model::ModeCount::Count(6));
        let e = model("flexible-ka2400")
            .with_field("structure.elements", 4.5)
            .unwrap_err();
        let ModelError::Parse(e) = e else {
            panic!("a parse error, got {e:?}");
        };
        assert_eq!(e.path, "structure.elements");
        assert!(e.message.contains("expected usize"), "{e}");
    }

    #[test]
    fn non_numeric_and_unknown_fields_are_named() {
        let base = model("rigid-ka2400");
        let e = base.with_field("aero.method", 1.0).unwrap_err();
        assert_eq!(
            e.to_string(),
            "aero.method is not a numeric field of the model (it is \"dlm\")"
        );
        assert_eq!(invalid(e).0, "aero.method");
        let e = base.with_field("structure.chord.x", 1.0).unwrap_err();
        assert_eq!(
            invalid(e),
            (
                "structure.chord".into(),
                "is not an object of the model".into()
            )
        );
        let e = base
            .with_field("structure.pitch_stifness", 1.0)
            .unwrap_err();
        let ModelError::Parse(e) = e else {
            panic!("a parse error, got {e:?}");
        };
        assert_eq!(e.path, "structure.pitch_stifness");
        assert!(
            e.message.starts_with("unknown field `pitch_stifness`"),
            "{e}"
        );
        let e = base.with_field("structure..chord", 1.0).unwrap_err();
        assert_eq!(invalid(e).0, "structure..chord");
    }

    #[test]
    fn a_value_the_model_refuses_names_the_field() {
        let base = model("rigid-ka2400");
        let e = base
            .with_field("structure.pitch_stiffness", -5.0)
            .unwrap_err();
        assert_eq!(
            e.to_string(),
            "structure.pitch_stiffness must be > 0, got -5"
        );
        let e = base
            .with_field("structure.thickness", f64::NAN)
            .unwrap_err();
        assert_eq!(
            e.to_string(),
            "structure.thickness must be a finite number, got NaN"
        );
        // Sizes against the given limits.
        let tight = Limits {
            max_elements: 4,
            ..Limits::default()
        };
        let e = base
            .with_fields(&[("structure.elements", 16.0)], &tight)
            .unwrap_err();
        assert_eq!(invalid(e).0, "structure.elements");
    }

    /// Several fields are set before the model is validated once: a combination valid only
    /// as a whole is accepted.
    #[test]
    fn fields_are_validated_together() {
        let base = model("flexible-ka2400");
        let limits = Limits::default();
        assert!(base.with_field("structure.elements", 4.0).is_err());
        let m = base
            .with_fields(
                &[
                    ("structure.elements", 4.0),
                    ("structure.elastic_axis", 0.25),
                ],
                &limits,
            )
            .unwrap();
        let StructureSpec::Flexible(strip) = &m.structure else {
            panic!("a flexible strip");
        };
        assert_eq!((strip.elements, strip.elastic_axis), (Some(4), 0.25));
    }
}
