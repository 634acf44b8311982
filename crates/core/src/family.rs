//! A family of models that differ in a few fields (a sweep over model parameters), with
//! each expensive part built once per distinct value of what it depends on:
//!
//! | part | depends on | built once per |
//! |---|---|---|
//! | full-order `Q(k)` (the DLM lattice solutions, or Theodorsen) | aerodynamic geometry and options, Mach, `k` | aero key × (M, k) |
//! | structure, modes, fictitious-mass basis ([`Airfoil`]) | the model without the freeplay law (and the `nonlinearities` entries' laws) | airfoil key |
//! | Roger approximation of `Q̄(k) = φ_bᵀQφ_b` | the airfoil without the air density, and M | RFA key × M |
//!
//! The keys are the model's JSON with the fields a part does not depend on removed, so a
//! sweep over `freeplay.preload` builds one airfoil and one fit, a sweep over
//! `structure.pitch_stiffness` one airfoil and one fit per value but the lattice once, and
//! a sweep over `aero.air_density` one fit for all densities. Every part is the same bit
//! for bit as when built alone ([`Airfoil::new`], [`Airfoil::fit_rfa`]).
//!
//! Safe to share between threads: two threads asking for the same part wait for one build.

use std::collections::HashMap;
use std::sync::{Arc, Mutex, OnceLock};

use serde_json::Value;

use crate::aero::RationalApproximation;
use crate::error::ModelError;
use crate::flutter::AeroTable;
use crate::{Airfoil, ModelSpec};

/// How many of each part a [`ModelFamily`] has built.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct FamilyCounts {
    /// Airfoils (structure, modes, basis).
    pub airfoils: usize,
    /// Roger fits.
    pub rational_fits: usize,
    /// Distinct aerodynamic geometries (one [`AeroTable`] each).
    pub aero_geometries: usize,
    /// Full-order `Q(k)` evaluations over all geometries (for the DLM: lattice solutions).
    pub aero_matrices: usize,
}

impl std::fmt::Display for FamilyCounts {
    /// `2 airfoils, 2 aerodynamic fits, 16 matrices Q(k) of 1 aerodynamic geometry`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let s = |n: usize| if n == 1 { "" } else { "s" };
        write!(
            f,
            "{} airfoil{}, {} aerodynamic fit{}, {} matrices Q(k) of {} aerodynamic geometr{}",
            self.airfoils,
            s(self.airfoils),
            self.rational_fits,
            s(self.rational_fits),
            self.aero_matrices,
            self.aero_geometries,
            if self.aero_geometries == 1 {
                "y"
            } else {
                "ies"
            }
        )
    }
}

type Slot<T> = Arc<OnceLock<Result<Arc<T>, ModelError>>>;

/// The shared parts of a family of models (see the module docs).
#[derive(Debug, Default)]
pub struct ModelFamily {
    airfoils: Mutex<HashMap<String, Slot<Airfoil>>>,
    fits: Mutex<HashMap<(String, u64), Slot<RationalApproximation>>>,
    tables: Mutex<HashMap<String, Arc<AeroTable>>>,
}

/// The slot of `key` in `map` (created empty on first use).
fn slot<K: std::hash::Hash + Eq, T>(map: &Mutex<HashMap<K, Slot<T>>>, key: K) -> Slot<T> {
    map.lock()
        .expect("model family lock")
        .entry(key)
        .or_default()
        .clone()
}

/// What the Roger fit of `spec` depends on, as a key: the whole model but the freeplay
/// and, for rigid and flexible airfoils (whose mass is given, not scaled by the air), the
/// air density, which `F = q·Q(k)·u` takes through `q`. A typical section's mass is
/// `μπρb²` (and a flap section's may be), so its mass-normalized basis, and the fit of
/// `φᵀQφ` in it, change with the density: there it stays in the key.
pub(crate) fn fit_key(spec: &ModelSpec) -> String {
    use crate::model::StructureSpec;
    let density_free = matches!(
        spec.structure,
        StructureSpec::Rigid(_) | StructureSpec::Flexible(_)
    );
    if density_free {
        key_without(spec, &["freeplay", "aero.air_density"])
    } else {
        key_without(spec, &["freeplay"])
    }
}

/// The structure's part of an aerodynamic geometry's key: what the full-order `Q(k)`
/// depends on besides the aerodynamic options (the kind, chord, elastic axis, mesh and a
/// flap's hinge line).
pub(crate) fn structure_geometry_key(s: &crate::structure::StructuralModel) -> String {
    format!(
        "{:?}|{}|{}|{:?}|{:?}",
        s.kind,
        s.chord,
        s.elastic_axis_x,
        s.mesh.as_ref().map(|m| (m.length, m.elements)),
        s.flap.as_ref().map(|f| f.hinge_x)
    )
}

/// `spec` as JSON without the fields at `remove` (dotted paths) and without the laws of
/// the `nonlinearities` entries (each keeps its `dof`, which the structure's switched
/// spring depends on): no part depends on a law, as on `"freeplay"`, so a sweep over
/// `nonlinearities.0.gap_deg` builds one airfoil, fit and table.
pub(crate) fn key_without(spec: &ModelSpec, remove: &[&str]) -> String {
    let mut value = serde_json::to_value(spec).unwrap_or(Value::Null);
    if let Some(Value::Array(list)) = value.get_mut("nonlinearities") {
        for entry in list.iter_mut() {
            if let Value::Object(map) = entry {
                map.retain(|k, _| k == "dof");
            }
        }
    }
    for path in remove {
        let mut parts: Vec<&str> = path.split('.').collect();
        let last = parts.pop().unwrap_or_default();
        let mut node = Some(&mut value);
        for p in parts {
            node = node.and_then(|n| n.get_mut(p));
        }
        if let Some(Value::Object(map)) = node {
            map.remove(last);
        }
    }
    value.to_string()
}

impl ModelFamily {
    /// An empty family.
    pub fn new() -> ModelFamily {
        ModelFamily::default()
    }

    /// The airfoil of `spec` (validated), built on first use.
    pub fn airfoil(&self, spec: &ModelSpec) -> Result<Arc<Airfoil>, ModelError> {
        slot(&self.airfoils, key_without(spec, &["freeplay"]))
            .get_or_init(|| Airfoil::new(spec).map(Arc::new))
            .clone()
    }

    /// The Roger fit of `airfoil` at Mach `mach`, built on first use, its `Q(k)` from the
    /// table of the airfoil's aerodynamic geometry.
    pub fn rational_fit(
        &self,
        airfoil: &Airfoil,
        mach: f64,
    ) -> Result<Arc<RationalApproximation>, ModelError> {
        slot(&self.fits, (fit_key(&airfoil.spec), mach.to_bits()))
            .get_or_init(|| {
                let table = self.table(airfoil);
                airfoil.fit_rfa_with(mach, &table).map(Arc::new)
            })
            .clone()
    }

    /// The aerodynamic table of `airfoil`'s geometry: the aero options but the density,
    /// speed of sound and Mach setting, and [`structure_geometry_key`] (what the
    /// full-order `Q(k)` depends on).
    fn table(&self, airfoil: &Airfoil) -> Arc<AeroTable> {
        let key = format!(
            "{}|{}",
            key_without(
                &airfoil.spec,
                &[
                    "structure",
                    "freeplay",
                    "reduction",
                    "aero.air_density",
                    "aero.speed_of_sound",
                    "aero.mach"
                ]
            ),
            structure_geometry_key(&airfoil.structure)
        );
        self.tables
            .lock()
            .expect("model family lock")
            .entry(key)
            .or_default()
            .clone()
    }

    /// What has been built so far.
    pub fn counts(&self) -> FamilyCounts {
        let airfoils = self.airfoils.lock().expect("model family lock");
        let fits = self.fits.lock().expect("model family lock");
        let tables = self.tables.lock().expect("model family lock");
        FamilyCounts {
            airfoils: airfoils.values().filter(|s| s.get().is_some()).count(),
            rational_fits: fits.values().filter(|s| s.get().is_some()).count(),
            aero_geometries: tables.len(),
            aero_matrices: tables.values().map(|t| t.evaluations()).sum(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The seed's rigid K_α = 2400 model with `edit` applied.
    fn model(edit: impl Fn(&mut Value)) -> ModelSpec {
        shipped("rigid-ka2400.json", edit)
    }

    /// Shared parts equal parts built alone, bit for bit, and each is built once per
    /// distinct key: three pitch stiffnesses share one lattice (the 11 + 1 reduced
    /// frequencies of the fit grid evaluated once), two preloads share one airfoil and fit,
    /// two densities share one fit.
    #[test]
    fn parts_are_shared_by_what_they_depend_on() {
        let family = ModelFamily::new();
        let ks = [800.0, 1600.0, 2400.0];
        for &k in &ks {
            let spec = model(|v| v["structure"]["pitch_stiffness"] = k.into());
            let a = family.airfoil(&spec).unwrap();
            let fit = family.rational_fit(&a, 0.0).unwrap();
            let alone = Airfoil::new(&spec).unwrap().fit_rfa(0.0).unwrap();
            assert_eq!(fit.lag_roots, alone.lag_roots, "K_α = {k}");
            assert_eq!(fit.coefficients, alone.coefficients, "K_α = {k}");
        }
        let grid = Airfoil::new(&model(|_| {})).unwrap().rfa_grid().len();
        let after_stiffness = family.counts();
        assert_eq!(after_stiffness.airfoils, 3);
        assert_eq!(after_stiffness.rational_fits, 3);
        assert_eq!(after_stiffness.aero_geometries, 1);
        // The fit grid plus k = 0 when the grid does not start there.
        assert!(
            (grid..=grid + 1).contains(&after_stiffness.aero_matrices),
            "{after_stiffness:?}, grid {grid}"
        );
        for preload in [0.0, 5.0] {
            let spec = model(|v| v["freeplay"]["preload"] = preload.into());
            let a = family.airfoil(&spec).unwrap();
            family.rational_fit(&a, 0.0).unwrap();
        }
        for density in [1.0, 1.225] {
            let spec = model(|v| v["aero"]["air_density"] = density.into());
            let a = family.airfoil(&spec).unwrap();
            family.rational_fit(&a, 0.0).unwrap();
        }
        let after = family.counts();
        // K_α = 2400 is the file's value: preload 0 and 5 and density 1.225 are its
        // airfoil; density 1.0 is one more airfoil but not one more fit.
        assert_eq!(after.airfoils, 4, "{after:?}");
        assert_eq!(after.rational_fits, 3, "{after:?}");
        assert_eq!(after.aero_matrices, after_stiffness.aero_matrices);
        // Another chord is another geometry.
        let spec = model(|v| v["structure"]["chord"] = 0.2.into());
        let a = family.airfoil(&spec).unwrap();
        family.rational_fit(&a, 0.0).unwrap();
        assert_eq!(family.counts().aero_geometries, 2);
    }

    /// A model file of `sweeps/models/` with `edit` applied.
    fn shipped(name: &str, edit: impl Fn(&mut Value)) -> ModelSpec {
        let text = std::fs::read_to_string(format!(
            "{}/../../sweeps/models/{name}",
            env!("CARGO_MANIFEST_DIR")
        ))
        .unwrap();
        let mut v: Value = serde_json::from_str(&text).unwrap();
        edit(&mut v);
        ModelSpec::from_value_with(v, &crate::limits::Limits::default()).unwrap()
    }

    /// A typical section's mass is μπρb², so its mass-normalized basis and fit change with
    /// the air density: two densities are two fits, each equal to the fit built alone
    /// (the rigid airfoil shares one, above). A flap section's hinge line is part of its
    /// aerodynamic geometry: two hinges are two tables.
    #[test]
    fn density_and_hinge_split_what_depends_on_them() {
        let family = ModelFamily::new();
        for density in [1.0, 1.225] {
            let spec = shipped("typical-section-hodges.json", |v| {
                v["aero"]["air_density"] = density.into()
            });
            let a = family.airfoil(&spec).unwrap();
            let fit = family.rational_fit(&a, 0.0).unwrap();
            let alone = Airfoil::new(&spec).unwrap().fit_rfa(0.0).unwrap();
            assert_eq!(fit.coefficients, alone.coefficients, "density {density}");
        }
        assert_eq!(family.counts().rational_fits, 2);
        let conner = |hinge: f64| {
            shipped("conner-1997.json", |v| {
                v["structure"]["hinge"] = hinge.into()
            })
        };
        let (a, b) = (
            Airfoil::new(&conner(0.5)).unwrap(),
            Airfoil::new(&conner(0.6)).unwrap(),
        );
        assert!(!Arc::ptr_eq(&family.table(&a), &family.table(&b)));
        assert!(Arc::ptr_eq(&family.table(&a), &family.table(&a)));
    }
}
