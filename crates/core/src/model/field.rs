//! Setting a numeric field of a model by its dotted path: the model-field axes of a sweep,
//! the parameter of a study.

use serde_json::{Map, Value};

use super::spec::ModelSpec;
use crate::error::ModelError;
use crate::limits::Limits;

impl ModelSpec {
    /// This model with the numeric field at the dotted `path` (`structure.pitch_stiffness`,
    /// `freeplay.preload`; an entry of the `nonlinearities` list by its 0-based index in
    /// the list, `nonlinearities.1.gap_deg`) set to `value`, validated against the process-wide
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
    /// unknown to the model, or a value the model does not allow; for a list entry also an
    /// index that is not a number or past the end (the list's length given), and a model
    /// without the `nonlinearities` list (with the `"freeplay"` shorthand: use
    /// `freeplay.gap_deg`). A list entry is never created.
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
            // A list entry's field, named by validation as `nonlinearities[0].gap_deg`: by
            // the path set.
            ModelError::Invalid { field, problem } => match as_set(&field, fields) {
                Some(path) => ModelError::invalid(path, problem),
                None => ModelError::Invalid { field, problem },
            },
            ModelError::Parse(mut f) => {
                if let Some(path) = as_set(&f.path, fields) {
                    f.path = path.to_string();
                }
                ModelError::Parse(f)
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
        // A list's entry by its 0-based index (`nonlinearities.1.gap_deg`).
        if let Value::Array(list) = node {
            node = list_entry(list, &parts[..depth], part, path)?;
            continue;
        }
        let map = object(node, &parts[..depth])?;
        if depth == 0 && *part == NONLINEARITIES && !map.contains_key(*part) {
            return Err(no_list(map, path, last));
        }
        if created.is_none() && !map.contains_key(*part) {
            created = Some(parts[..=depth].join("."));
        }
        node = map
            .entry(part.to_string())
            .or_insert_with(|| Value::Object(Map::new()));
    }
    if node.is_array() {
        return Err(ModelError::invalid(
            path,
            format!(
                "is an entry of the list {}, not a numeric field: name a numeric field of an entry, as nonlinearities.0.gap_deg",
                parents.join(".")
            ),
        ));
    }
    put(object(node, parents)?, path, last, value)?;
    Ok(created)
}

/// The model's list of nonlinearities, whose entries are addressed by index.
const NONLINEARITIES: &str = "nonlinearities";

/// The entry `index` (a 0-based position) of `list`, the value at the path `at`; `path`
/// names the field.
fn list_entry<'a>(
    list: &'a mut [Value],
    at: &[&str],
    index: &str,
    path: &str,
) -> Result<&'a mut Value, ModelError> {
    let at = at.join(".");
    let n = list.len();
    let Ok(i) = index.parse::<usize>() else {
        return Err(ModelError::invalid(
            path,
            format!("{index:?} is not an index of the list {at}: give an entry's 0-based position, e.g. {at}.0"),
        ));
    };
    let entries = if n == 1 { "entry" } else { "entries" };
    list.get_mut(i).ok_or_else(|| {
        ModelError::invalid(
            path,
            format!(
                "index {i} is out of range: {at} has {n} {entries} (indices 0 to {})",
                n.saturating_sub(1)
            ),
        )
    })
}

/// The error for a `nonlinearities.…` path on a model without the list (`model`, `path`,
/// its `last` part): the `freeplay` shorthand's field, or none.
fn no_list(model: &Map<String, Value>, path: &str, last: &str) -> ModelError {
    let why = if model.contains_key("freeplay") {
        format!("cannot be set: the model has no \"{NONLINEARITIES}\" list, it uses the \"freeplay\" shorthand (one on pitch): use freeplay.{last}")
    } else {
        format!(
            "cannot be set: the model has no \"{NONLINEARITIES}\" list (give it in the model file)"
        )
    };
    ModelError::invalid(path, why)
}

/// `field` of an error from the model's validation, which names a list's entry as
/// `nonlinearities[1].gap_deg`, in the dotted form of the path set, when it is one of
/// `fields`.
fn as_set<'a>(field: &str, fields: &[(&'a str, f64)]) -> Option<&'a str> {
    let dotted = field.replace('[', ".").replace(']', "");
    fields
        .iter()
        .map(|(p, _)| *p)
        .find(|p| dotted != field && *p == dotted)
}

impl ModelSpec {
    /// The number at the dotted `path`, a list's entry by its 0-based index
    /// (`nonlinearities.0.gap_deg`), as the model writes it; `None` when the path holds no
    /// number (absent, or not numeric: [`ModelSpec::with_field`] says which).
    pub fn field_number(&self, path: &str) -> Option<f64> {
        let json = serde_json::to_value(self).ok()?;
        path.split('.')
            .try_fold(&json, |node, part| match node {
                Value::Array(list) => list.get(part.parse::<usize>().ok()?),
                _ => node.get(part),
            })
            .and_then(Value::as_f64)
    }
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

    /// Conner's section with the flap freeplay and, second, a pitch freeplay.
    fn two_nonlinearities() -> ModelSpec {
        let text = model_text("conner-1997").replace(
            r#"[{ "dof": "flap", "gap_deg": 2.12 }]"#,
            r#"[{ "dof": "flap", "gap_deg": 2.12 }, { "dof": "pitch", "gap_deg": 0.5 }]"#,
        );
        ModelSpec::from_json(&text).unwrap()
    }

    /// A `nonlinearities` entry by its 0-based index: set (a defaulted field too) and read.
    #[test]
    fn sets_and_gets_a_list_entry_by_index() {
        let base = two_nonlinearities();
        assert_eq!(base.field_number("nonlinearities.0.gap_deg"), Some(2.12));
        assert_eq!(base.field_number("nonlinearities.1.gap_deg"), Some(0.5));
        assert_eq!(base.field_number("nonlinearities.2.gap_deg"), None);
        assert_eq!(base.field_number("nonlinearities.x.gap_deg"), None);
        assert_eq!(base.field_number("structure.semichord"), Some(0.127));
        let m = base.with_field("nonlinearities.1.gap_deg", 0.75).unwrap();
        let list = m.nonlinearity_list();
        assert_eq!(
            (list[0].1.gap_field().1, list[1].1.gap_field().1),
            (2.12, 0.75)
        );
        assert_eq!(m.field_number("nonlinearities.1.gap_deg"), Some(0.75));
        let mut want = base.clone();
        want.nonlinearities.as_mut().unwrap()[1].law =
            crate::model::LawSpec::Angle(crate::model::FreeplaySpec {
                gap_deg: 0.75,
                ..want.nonlinearity_list()[1].1.angle().unwrap().clone()
            });
        assert_eq!(m, want);
        let m = base.with_field("nonlinearities.0.preload", 1.5).unwrap();
        assert_eq!(m.nonlinearity_list()[0].1.law().preload, 1.5);
        let m = model("conner-1997")
            .with_field("nonlinearities.0.gap_deg", 1.0)
            .unwrap();
        assert_eq!(m.nonlinearity().unwrap().1.gap_field().1, 1.0);
    }

    /// Each wrong list path is named, with why.
    #[test]
    fn list_entry_errors_name_the_path() {
        let base = two_nonlinearities();
        let err = |m: &ModelSpec, path: &str| m.with_field(path, 1.0).unwrap_err().to_string();
        assert_eq!(
            err(&base, "nonlinearities.2.gap_deg"),
            "nonlinearities.2.gap_deg index 2 is out of range: nonlinearities has 2 entries (indices 0 to 1)"
        );
        assert_eq!(
            err(&model("conner-1997"), "nonlinearities.1.gap_deg"),
            "nonlinearities.1.gap_deg index 1 is out of range: nonlinearities has 1 entry (indices 0 to 0)"
        );
        assert_eq!(
            err(&base, "nonlinearities.flap.gap_deg"),
            "nonlinearities.flap.gap_deg \"flap\" is not an index of the list nonlinearities: give an entry's 0-based position, e.g. nonlinearities.0"
        );
        assert_eq!(
            err(&base, "nonlinearities.0.dof"),
            "nonlinearities.0.dof is not a numeric field of the model (it is \"flap\")"
        );
        assert!(err(&base, "nonlinearities.0").starts_with(
            "nonlinearities.0 is an entry of the list nonlinearities, not a numeric field"
        ));
        // The model's refusal names the path set, not `nonlinearities[0].gap_deg`.
        let e = base
            .with_field("nonlinearities.0.gap_deg", -1.0)
            .unwrap_err();
        assert_eq!(invalid(e).0, "nonlinearities.0.gap_deg");
        let e = base.with_field("nonlinearities.0.gap", 1.0).unwrap_err();
        let ModelError::Parse(e) = e else {
            panic!("a parse error, got {e:?}");
        };
        assert!(e.path.starts_with("nonlinearities"), "{e}");
        // No list: the freeplay shorthand's field, or none.
        assert_eq!(
            err(&model("rigid-ka2400"), "nonlinearities.0.gap_deg"),
            "nonlinearities.0.gap_deg cannot be set: the model has no \"nonlinearities\" list, it uses the \"freeplay\" shorthand (one on pitch): use freeplay.gap_deg"
        );
        assert_eq!(
            err(&model("typical-section-hodges"), "nonlinearities.0.gap_deg"),
            "nonlinearities.0.gap_deg cannot be set: the model has no \"nonlinearities\" list (give it in the model file)"
        );
    }
}
