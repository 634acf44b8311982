//! Reading a [`NonlinearitySpec`] from its flat file form `{"dof": "flap", "gap_deg": 2.12}`:
//! `"dof"` is taken out of the object and the remaining keys are read as the law: an
//! angle's ([`FreeplaySpec`]: `gap_deg`, `offset_deg`) or a length's ([`LengthLawSpec`]:
//! `gap_m`, `offset_m`) by the keys given, with `preload` and `inner_stiffness_ratio` and
//! their defaults; both kinds of key in one object are refused. Whether the law's units
//! are its DOF's is checked by the model's validation, which names the field
//! (`nonlinearities[0].gap_deg` on plunge).
//!
//! `#[serde(flatten)]` cannot be used: it reads through a buffered map that ignores
//! `deny_unknown_fields`' wording and bypasses the strict reader (`strict.rs`). Here the
//! object is read key by key from the deserializer it came from, so the strict reader still
//! refuses an array for the object and a key given twice, and every error keeps its dotted
//! path (`nonlinearities[0].gap_deg`). A key that is neither `"dof"` nor one of the law's is
//! refused as unknown, naming the key, with the list of the keys allowed.

use std::fmt;

use serde::de::value::MapAccessDeserializer;
use serde::de::{self, DeserializeSeed, Deserializer, IntoDeserializer, MapAccess, Visitor};
use serde::Deserialize;

use super::nonlinearity::{LawSpec, LengthLawSpec, NonlinearDof, NonlinearitySpec};
use super::spec::FreeplaySpec;

/// The keys of the object: `"dof"`, then the laws' (those [`FreeplaySpec`] and
/// [`LengthLawSpec`] serialize; the unit test checks the lists agree).
const FIELDS: &[&str] = &[
    "dof",
    "gap_deg",
    "offset_deg",
    "preload",
    "inner_stiffness_ratio",
    "gap_m",
    "offset_m",
];

/// Every key of either law, as read (the kind is decided after the whole object).
#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename = "NonlinearitySpec")]
struct FileLaw {
    gap_deg: Option<f64>,
    offset_deg: Option<f64>,
    #[serde(default)]
    preload: f64,
    #[serde(default)]
    inner_stiffness_ratio: f64,
    gap_m: Option<f64>,
    offset_m: Option<f64>,
}

impl FileLaw {
    /// The law the keys given make: a length's with `gap_m` or `offset_m`, else an angle's;
    /// a missing gap is serde's "missing field" (`gap_m` for plunge, `gap_deg` else).
    fn law<E: de::Error>(self, dof: NonlinearDof) -> Result<LawSpec, E> {
        let angle = self.gap_deg.is_some() || self.offset_deg.is_some();
        let length = self.gap_m.is_some() || self.offset_m.is_some();
        if angle && length {
            return Err(E::custom(
                "give the gap in degrees (gap_deg, offset_deg: pitch, flap) or in metres (gap_m, offset_m: plunge), not both",
            ));
        }
        if length || (!angle && dof == NonlinearDof::Plunge) {
            Ok(LawSpec::Length(LengthLawSpec {
                gap_m: self.gap_m.ok_or_else(|| E::missing_field("gap_m"))?,
                offset_m: self.offset_m.unwrap_or(0.0),
                preload: self.preload,
                inner_stiffness_ratio: self.inner_stiffness_ratio,
            }))
        } else {
            Ok(LawSpec::Angle(FreeplaySpec {
                gap_deg: self.gap_deg.ok_or_else(|| E::missing_field("gap_deg"))?,
                offset_deg: self.offset_deg.unwrap_or(0.0),
                preload: self.preload,
                inner_stiffness_ratio: self.inner_stiffness_ratio,
            }))
        }
    }
}

impl<'de> Deserialize<'de> for NonlinearitySpec {
    fn deserialize<D: Deserializer<'de>>(de: D) -> Result<NonlinearitySpec, D::Error> {
        de.deserialize_struct("NonlinearitySpec", FIELDS, SpecVisitor)
    }
}

struct SpecVisitor;

impl<'de> Visitor<'de> for SpecVisitor {
    type Value = NonlinearitySpec;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("struct NonlinearitySpec")
    }

    fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<NonlinearitySpec, A::Error> {
        let mut without_dof = WithoutDof { map, dof: None };
        let file = FileLaw::deserialize(MapAccessDeserializer::new(&mut without_dof))?;
        let dof = without_dof
            .dof
            .ok_or_else(|| de::Error::missing_field("dof"))?;
        Ok(NonlinearitySpec {
            dof,
            law: file.law(dof)?,
        })
    }
}

/// The object's map with `"dof"` taken out (into `dof`) as the law's reader walks it.
struct WithoutDof<A> {
    map: A,
    dof: Option<NonlinearDof>,
}

impl<'de, A: MapAccess<'de>> MapAccess<'de> for &mut WithoutDof<A> {
    type Error = A::Error;

    fn next_key_seed<K: DeserializeSeed<'de>>(
        &mut self,
        seed: K,
    ) -> Result<Option<K::Value>, A::Error> {
        loop {
            match self.map.next_key_seed(KnownKey)? {
                None => return Ok(None),
                Some(key) if key == "dof" => self.dof = Some(self.map.next_value()?),
                Some(key) => return seed.deserialize(key.into_deserializer()).map(Some),
            }
        }
    }

    fn next_value_seed<V: DeserializeSeed<'de>>(&mut self, seed: V) -> Result<V::Value, A::Error> {
        self.map.next_value_seed(seed)
    }
}

/// A key of the object, refused (naming it, inside the key's own path) unless in [`FIELDS`].
struct KnownKey;

impl<'de> DeserializeSeed<'de> for KnownKey {
    type Value = String;

    fn deserialize<D: Deserializer<'de>>(self, de: D) -> Result<String, D::Error> {
        de.deserialize_identifier(self)
    }
}

impl<'de> Visitor<'de> for KnownKey {
    type Value = String;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("field identifier")
    }

    fn visit_str<E: de::Error>(self, key: &str) -> Result<String, E> {
        if FIELDS.contains(&key) {
            Ok(key.to_string())
        } else {
            Err(E::unknown_field(key, FIELDS))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::strict;

    /// [`FIELDS`] after `"dof"` are exactly the laws' keys (each law with every field set).
    #[test]
    fn fields_are_dof_and_the_laws() {
        let angle = LawSpec::Angle(FreeplaySpec {
            gap_deg: 1.0,
            offset_deg: 0.5,
            preload: 2.0,
            inner_stiffness_ratio: 0.25,
        });
        let length = LawSpec::Length(LengthLawSpec {
            gap_m: 1e-3,
            offset_m: 1e-4,
            preload: 2.0,
            inner_stiffness_ratio: 0.25,
        });
        let mut keys: Vec<String> = [angle, length]
            .iter()
            .flat_map(|law| {
                let value = serde_json::to_value(law).unwrap();
                value
                    .as_object()
                    .unwrap()
                    .keys()
                    .cloned()
                    .collect::<Vec<_>>()
            })
            .collect();
        keys.sort_unstable();
        keys.dedup();
        let mut expected = FIELDS[1..].to_vec();
        expected.sort_unstable();
        assert_eq!(keys, expected);
    }

    /// A plunge law reads in metres and writes back flat; the kind follows the keys given
    /// (the DOF's units are the validation's: `model::nonlinearity`), and both kinds of
    /// key at once are refused.
    #[test]
    fn plunge_law_reads_in_metres() {
        let text = r#"{"dof":"plunge","gap_m":0.001,"offset_m":0.0002,"preload":3.0}"#;
        let spec: NonlinearitySpec = strict::from_str(text).unwrap();
        assert_eq!(spec.dof, NonlinearDof::Plunge);
        let LawSpec::Length(l) = &spec.law else {
            panic!("{spec:?}")
        };
        assert_eq!((l.gap_m, l.offset_m, l.preload), (0.001, 0.0002, 3.0));
        assert_eq!(spec.law.law().half_gap, 0.001);
        assert_eq!(serde_json::to_string(&spec).unwrap(), text);
        let angle: NonlinearitySpec =
            strict::from_str(r#"{"dof":"plunge","gap_deg":0.5}"#).unwrap();
        assert!(matches!(angle.law, LawSpec::Angle(_)));
        let err =
            strict::from_str::<NonlinearitySpec>(r#"{"dof":"pitch","gap_deg":0.5,"gap_m":0.1}"#)
                .unwrap_err();
        assert!(err.message.contains("not both"), "{err}");
        let err = strict::from_str::<NonlinearitySpec>(r#"{"dof":"plunge"}"#).unwrap_err();
        assert!(err.message.contains("missing field `gap_m`"), "{err}");
        let err =
            strict::from_str::<NonlinearitySpec>(r#"{"dof":"plunge","offset_m":0.1}"#).unwrap_err();
        assert!(err.message.contains("missing field `gap_m`"), "{err}");
    }

    /// The flat form reads (in any key order, defaults filled) and writes back flat, the
    /// same text as before the law was a field of its own.
    #[test]
    fn flat_form_reads_and_writes() {
        for text in [
            r#"{"dof": "flap", "gap_deg": 2.12}"#,
            r#"{"gap_deg": 2.12, "dof": "flap"}"#,
        ] {
            let spec: NonlinearitySpec = strict::from_str(text).unwrap();
            assert_eq!(spec.dof, NonlinearDof::Flap);
            let law = spec.law.angle().unwrap();
            assert_eq!(law.gap_deg, 2.12);
            assert_eq!(law.preload, 0.0);
            assert_eq!(
                serde_json::to_string(&spec).unwrap(),
                r#"{"dof":"flap","gap_deg":2.12}"#
            );
        }
        let full = r#"{"dof":"pitch","gap_deg":1.0,"offset_deg":0.1,"preload":2.0,"inner_stiffness_ratio":0.5}"#;
        let spec: NonlinearitySpec = strict::from_str(full).unwrap();
        assert_eq!(serde_json::to_string(&spec).unwrap(), full);
    }

    /// Errors name the field by its path, with the wording of a derived struct's.
    #[test]
    fn errors_name_the_field() {
        let cases = [
            (r#"{"dof": "flap", "gap_deg": 1, "foo": 1}"#, "foo", "unknown field `foo`, expected one of `dof`, `gap_deg`, `offset_deg`, `preload`, `inner_stiffness_ratio`, `gap_m`, `offset_m`"),
            (r#"{"dof": "flap", "gap_deg": "x"}"#, "gap_deg", "invalid type: string \"x\", expected f64"),
            (r#"{"gap_deg": 1}"#, ".", "missing field `dof`"),
            (r#"{"dof": "flap"}"#, ".", "missing field `gap_deg`"),
            (r#"{"dof": "flap", "dof": "pitch", "gap_deg": 1}"#, "dof", "duplicate field `dof`"),
            (r#"{"dof": "flap", "gap_deg": 1, "gap_deg": 2}"#, "gap_deg", "duplicate field `gap_deg`"),
            (r#"["flap", 1]"#, ".", strict::ARRAY_FOR_OBJECT),
            (r#"{"dof": "wing", "gap_deg": 1}"#, "dof", "unknown variant `wing`"),
        ];
        for (text, path, message) in cases {
            let err = strict::from_str::<NonlinearitySpec>(text).unwrap_err();
            assert_eq!(err.path, path, "{text}: {err}");
            assert!(err.message.contains(message), "{text}: {err}");
        }
        // From a parsed value (a model inlined in a sweep spec) as from text.
        let value = serde_json::json!({"dof": "flap", "gap_deg": 1, "foo": 1});
        let err = strict::from_value::<NonlinearitySpec>(value).unwrap_err();
        assert_eq!(err.path, "foo", "{err}");
        assert!(err.message.contains("unknown field `foo`"), "{err}");
        let value = serde_json::json!({"gap_deg": 1, "dof": "pitch"});
        let spec = strict::from_value::<NonlinearitySpec>(value).unwrap();
        assert_eq!(spec.dof, NonlinearDof::Pitch);
    }
}
