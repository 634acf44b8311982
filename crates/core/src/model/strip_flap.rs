//! The trailing-edge flap of a plate strip (`"structure": {"kind": "flexible" | "rigid",
//! …, "flap": {…}}`): a hinge line across the strip with a rotational hinge spring.
//!
//! The flexible strip gets a hinge node (the beam's slope released there, see
//! [`crate::structure::HingedBeam`]); the rigid strip becomes the 3-DOF section `[h, α, β]`
//! of a uniform plate. The flap is the plate aft of the hinge: length `L_f = c − x_h`, mass
//! per unit length `μ = ρ_s t` (kg/m², per metre span), so about the hinge its static moment
//! is `S_β = μL_f²/2` and its inertia (rigid) `I_β = μL_f³/3`.

use serde::{Deserialize, Serialize};

use super::spec::StripSpec;
use crate::error::ModelError;

/// The `"flap"` block of a strip.
///
/// Give the hinge spring as `stiffness` (`K_β`, N·m/rad per metre span) or as `frequency`
/// (`ω_β = √(K_β/I_β)`, rad/s, with the rigid flap's `I_β = μL_f³/3`), not both. Damping is
/// the strip's modal `damping_ratio` (every mode, the hinge mode included); the flap has no
/// damping of its own.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StripFlapSpec {
    /// Hinge line as a chord fraction from the leading edge, aft of the elastic axis and
    /// ahead of the trailing edge. On the flexible strip it must fall on a beam node
    /// (`hinge × elements` a whole number), as the elastic axis must.
    pub hinge: f64,
    /// Hinge spring `K_β`, N·m/rad per metre span; give this or `frequency`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stiffness: Option<f64>,
    /// Uncoupled flap frequency `ω_β = √(K_β/I_β)`, rad/s (`I_β` of the rigid flap about
    /// the hinge); give this or `stiffness`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frequency: Option<f64>,
}

impl StripFlapSpec {
    /// Hinge line from the leading edge, m.
    pub fn hinge_x(&self, strip: &StripSpec) -> f64 {
        self.hinge * strip.chord
    }

    /// Flap length `L_f = c − x_h`, m.
    pub fn length(&self, strip: &StripSpec) -> f64 {
        strip.chord - self.hinge_x(strip)
    }

    /// The flap's static moment about the hinge `S_β = μL_f²/2`, kg (per metre span).
    pub fn static_moment(&self, strip: &StripSpec) -> f64 {
        0.5 * strip.density * strip.thickness * self.length(strip).powi(2)
    }

    /// The rigid flap's inertia about the hinge `I_β = μL_f³/3`, kg·m (per metre span).
    pub fn inertia(&self, strip: &StripSpec) -> f64 {
        strip.density * strip.thickness * self.length(strip).powi(3) / 3.0
    }

    /// The hinge spring `K_β`, N·m/rad per metre span (`stiffness`, or `I_β ω_β²`).
    pub fn hinge_stiffness(&self, strip: &StripSpec) -> f64 {
        match (self.stiffness, self.frequency) {
            (Some(k), _) => k,
            (None, Some(w)) => self.inertia(strip) * w * w,
            (None, None) => f64::NAN,
        }
    }

    /// The beam node of the hinge on a mesh of `elements` elements, if it falls on an
    /// interior one (`1 ..= elements − 1`: a hinge within round-off of the trailing edge
    /// would leave the flap no element).
    pub fn node(&self, elements: usize) -> Option<usize> {
        let node = self.hinge * elements as f64;
        ((node - node.round()).abs() <= 1e-9)
            .then(|| node.round() as usize)
            .filter(|&n| n >= 1 && n < elements)
    }

    /// Check the block (names under `structure.flap.`); `elements` is the flexible strip's
    /// mesh (`None` for the rigid strip).
    pub(crate) fn validate(
        &self,
        strip: &StripSpec,
        elements: Option<usize>,
    ) -> Result<(), ModelError> {
        let hinge = self.hinge;
        if !(hinge.is_finite() && hinge > strip.elastic_axis && hinge < 1.0) {
            return Err(ModelError::invalid(
                "structure.flap.hinge",
                format!(
                    "must be a chord fraction aft of the elastic axis and ahead of the trailing edge (elastic_axis = {} < hinge < 1), got {hinge}",
                    strip.elastic_axis
                ),
            ));
        }
        if let Some(n) = elements {
            if self.node(n).is_none() {
                let nearest = (hinge * n as f64).round() / n as f64;
                return Err(ModelError::invalid(
                    "structure.flap.hinge",
                    format!(
                        "must fall on a beam node (hinge × elements = {hinge} × {n} = {} is not a whole number): the nearest node is at {nearest}",
                        hinge * n as f64
                    ),
                ));
            }
        }
        let positive = |field: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(ModelError::invalid(
                    format!("structure.flap.{field}"),
                    format!("must be a finite number > 0, got {v}"),
                ))
            }
        };
        match (self.stiffness, self.frequency) {
            (Some(k), None) => positive("stiffness", k),
            (None, Some(w)) => positive("frequency", w),
            (Some(_), Some(_)) => Err(ModelError::invalid(
                "structure.flap.stiffness",
                "give either stiffness (K_β, N·m/rad) or frequency (ω_β, rad/s), not both",
            )),
            (None, None) => Err(ModelError::invalid(
                "structure.flap.stiffness",
                "is required (the hinge spring K_β, N·m/rad per metre span; or give frequency, ω_β in rad/s)",
            )),
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::ModelSpec;

    fn shipped() -> String {
        std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../sweeps/models/flexible-flap.json"
        ))
        .unwrap()
    }

    fn error_of(from: &str, to: &str) -> String {
        let text = shipped();
        assert!(text.contains(from), "{from}");
        match ModelSpec::from_json(&text.replacen(from, to, 1)) {
            Ok(_) => panic!("accepted: {to}"),
            Err(e) => e.to_string(),
        }
    }

    /// The shipped file parses, reads back the same, and every mistake in the flap block
    /// (a hinge off the beam's nodes, outside the chord or ahead of the elastic axis, both
    /// or neither of stiffness and frequency, an unknown field) or a flap nonlinearity on a
    /// strip without one is refused naming the field.
    #[test]
    fn flap_block_errors_name_the_field() {
        let spec = ModelSpec::from_json(&shipped()).unwrap();
        let again = ModelSpec::from_json(&serde_json::to_string(&spec).unwrap()).unwrap();
        assert_eq!(again, spec);
        let hinge = "\"hinge\": 0.75";
        for (from, to, needle) in [
            (
                hinge,
                "\"hinge\": 0.8",
                "structure.flap.hinge must fall on a beam node (hinge × elements = 0.8 × 8 = 6.4",
            ),
            (hinge, "\"hinge\": 0.8", "the nearest node is at 0.75"),
            (hinge, "\"hinge\": 1.0", "structure.flap.hinge must be a chord fraction aft of the elastic axis and ahead of the trailing edge"),
            (hinge, "\"hinge\": 1.5", "structure.flap.hinge"),
            (hinge, "\"hinge\": 0.25", "structure.flap.hinge must be a chord fraction"),
            (hinge, "\"hinge\": -0.25", "structure.flap.hinge"),
            (
                "\"frequency\": 1500.0",
                "\"frequency\": 1500.0, \"stiffness\": 200",
                "structure.flap.stiffness give either stiffness",
            ),
            (
                ", \"frequency\": 1500.0",
                "",
                "structure.flap.stiffness is required",
            ),
            (
                "\"frequency\": 1500.0",
                "\"frequency\": -3",
                "structure.flap.frequency must be a finite number > 0, got -3",
            ),
            (
                "\"frequency\": 1500.0",
                "\"frequency\": 1500.0, \"damping\": 0.1",
                "structure.flap.damping: unknown field `damping`",
            ),
            (
                ",\n    \"flap\": { \"hinge\": 0.75, \"frequency\": 1500.0 }",
                "",
                "nonlinearities[0].dof \"flap\" needs structure.kind \"typical_section_flap\" or a strip's structure.flap",
            ),
        ] {
            let e = error_of(from, to);
            assert!(e.contains(needle), "expected `{needle}` in `{e}`");
        }
        // On the rigid strip the hinge need not fall on a node (there is no mesh).
        let rigid = shipped()
            .replace("\"kind\": \"flexible\"", "\"kind\": \"rigid\"")
            .replace(hinge, "\"hinge\": 0.8");
        assert!(ModelSpec::from_json(&rigid).is_ok());
    }
}
