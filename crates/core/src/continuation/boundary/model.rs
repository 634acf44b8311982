//! The model as a function of one numeric field: the airfoil and its Roger fit at a value
//! of the field, each rebuilt only when the field changes what it depends on (as
//! [`crate::family::ModelFamily`] keys its parts), and the last few kept.

use std::cell::RefCell;
use std::sync::Arc;

use crate::aero::RationalApproximation;
use crate::family::{fit_key, key_without};
use crate::flutter::AeroTable;
use crate::{Airfoil, ModelError, ModelSpec};

/// How many parameter values are kept (the corrector asks for `p` and `p ± δp`, twice).
const KEPT: usize = 6;

/// An airfoil and its fit at one value of the parameter.
pub(crate) type Built = (Arc<Airfoil>, Arc<RationalApproximation>);

/// The model of `base` with the field at `path` free.
pub(crate) struct ParameterModel {
    base: ModelSpec,
    path: String,
    mach: f64,
    table: AeroTable,
    base_built: Built,
    airfoil_key: String,
    fit_key: String,
    kept: RefCell<Vec<(u64, Built)>>,
    /// Airfoils and fits built after the base's.
    pub(crate) builds: RefCell<(usize, usize)>,
}

/// What the airfoil does not depend on.
const NOT_AIRFOIL: [&str; 1] = ["freeplay"];

/// The number at the dotted `path` of `spec`; the error names the field.
pub(crate) fn field_value(spec: &ModelSpec, path: &str) -> Result<f64, ModelError> {
    // Setting the field to itself checks the path (dotted, numeric, known to the model).
    match spec.field_number(path) {
        Some(v) => {
            spec.with_field(path, v)?;
            Ok(v)
        }
        None => {
            // Absent (a default) or not a number: `with_field` says which, else the
            // field is absent and its value is not in the file.
            spec.with_field(path, 0.0)?;
            Err(ModelError::invalid(
                path,
                "is not given in the model file: give its starting value there",
            ))
        }
    }
}

impl ParameterModel {
    /// The model of `base` over the field at `path`, its fits at Mach `mach`.
    pub(crate) fn new(base: &ModelSpec, path: &str, mach: f64) -> Result<Self, ModelError> {
        field_value(base, path)?;
        // A "converged" count chosen once, for the base model (as a study's): every
        // parameter value then has that basis, and no value searches again.
        let base = &crate::convergence::pinned(base)?;
        let table = AeroTable::new();
        let airfoil = Airfoil::new(base)?;
        let rfa = airfoil.fit_rfa_with(mach, &table)?;
        Ok(ParameterModel {
            base: base.clone(),
            path: path.to_string(),
            mach,
            table,
            airfoil_key: key_without(base, &NOT_AIRFOIL),
            fit_key: fit_key(base),
            base_built: (Arc::new(airfoil), Arc::new(rfa)),
            kept: RefCell::new(Vec::new()),
            builds: RefCell::new((0, 0)),
        })
    }

    /// The airfoil (its spec with the field at `value`) and fit at `value`.
    pub(crate) fn at(&self, value: f64) -> Result<Built, ModelError> {
        let bits = value.to_bits();
        if let Some((_, built)) = self.kept.borrow().iter().find(|(b, _)| *b == bits) {
            return Ok(built.clone());
        }
        let spec = self.base.with_field(&self.path, value)?;
        let airfoil = if key_without(&spec, &NOT_AIRFOIL) == self.airfoil_key {
            Airfoil {
                spec: spec.clone(),
                ..(*self.base_built.0).clone()
            }
        } else {
            self.builds.borrow_mut().0 += 1;
            Airfoil::new(&spec)?
        };
        let rfa = if fit_key(&spec) == self.fit_key {
            self.base_built.1.clone()
        } else {
            self.builds.borrow_mut().1 += 1;
            // The table holds one aerodynamic geometry: a field that changes it (the
            // chord, the mesh) is fitted on its own.
            let fit = airfoil
                .fit_rfa_with(self.mach, &self.table)
                .or_else(|_| airfoil.fit_rfa(self.mach))?;
            Arc::new(fit)
        };
        let built = (Arc::new(airfoil), rfa);
        let mut kept = self.kept.borrow_mut();
        if kept.len() == KEPT {
            kept.remove(0);
        }
        kept.push((bits, built.clone()));
        Ok(built)
    }
}
