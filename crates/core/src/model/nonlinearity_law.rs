//! The law of one entry of `"nonlinearities"` in the units of its DOF: an angle's
//! ([`FreeplaySpec`]: `gap_deg`, `offset_deg` in degrees, `preload` in N·m per metre span)
//! for pitch and the flap hinge, a length's ([`LengthLawSpec`]: `gap_m`, `offset_m` in
//! metres, `preload` in N per metre span) for plunge. Both are the general law of
//! [`crate::freeplay::FreeplayLaw`] (gap, offset, preload, inner stiffness ratio), which in
//! SI units is the same for either: [`LawSpec::law`].

use serde::Serialize;

use super::spec::FreeplaySpec;
use super::validate::MIN_GAP_DEG;
use crate::error::ModelError;
use crate::freeplay::FreeplayLaw;

/// The law of a plunge nonlinearity, in metres: the gap is `|h − offset_m| ≤ gap_m` of the
/// plunge `h` (at the elastic axis, positive down), the stiffness `inner_stiffness_ratio ·
/// K_h` inside it and the plunge spring `K_h` outside, plus a constant force `preload`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LengthLawSpec {
    /// Half-gap `s_h`, m.
    pub gap_m: f64,
    /// Centre of the gap relative to h = 0, m (positive down, the sign of h). Default 0.
    #[serde(skip_serializing_if = "is_zero")]
    pub offset_m: f64,
    /// Constant force on the plunge DOF, N per metre span, positive down (the sign of h).
    /// Default 0.
    #[serde(skip_serializing_if = "is_zero")]
    pub preload: f64,
    /// `M_f`: the stiffness inside the gap over `K_h`, in `[0, 1]`. Default 0 (slack).
    #[serde(skip_serializing_if = "is_zero")]
    pub inner_stiffness_ratio: f64,
}

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

/// The smallest plunge half-gap, m: the angle's floor ([`MIN_GAP_DEG`]) in the same
/// spirit (every state near the edges a normal number).
const MIN_GAP_M: f64 = MIN_GAP_DEG;

/// The largest plunge half-gap and offset, m: a gap of a kilometre is no freeplay of an
/// airfoil section (and keeps the divergence bound, 100 half-gaps, finite and sensible).
const MAX_LENGTH_M: f64 = 1e3;

/// A nonlinearity's law in its DOF's units (serialized flat, as its fields).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum LawSpec {
    /// An angle's (pitch, flap): degrees.
    Angle(FreeplaySpec),
    /// A length's (plunge): metres.
    Length(LengthLawSpec),
}

impl LawSpec {
    /// The law in SI units: rad and N·m per metre span for an angle, m and N per metre
    /// span for a length.
    pub fn law(&self) -> FreeplayLaw {
        match self {
            LawSpec::Angle(fp) => fp.law(),
            LawSpec::Length(l) => FreeplayLaw {
                half_gap: l.gap_m,
                offset: l.offset_m,
                preload: l.preload,
                inner_stiffness_ratio: l.inner_stiffness_ratio,
            },
        }
    }

    /// The half-gap in SI units: rad for an angle ([`FreeplaySpec::gap_rad`]), m for a
    /// length.
    pub fn half_gap(&self) -> f64 {
        match self {
            LawSpec::Angle(fp) => fp.gap_rad(),
            LawSpec::Length(l) => l.gap_m,
        }
    }

    /// `M_f`, the inner stiffness ratio.
    pub fn inner_stiffness_ratio(&self) -> f64 {
        match self {
            LawSpec::Angle(fp) => fp.inner_stiffness_ratio,
            LawSpec::Length(l) => l.inner_stiffness_ratio,
        }
    }

    /// The gap's field name and value as in the file (`gap_deg` in degrees, `gap_m` in
    /// metres).
    pub fn gap_field(&self) -> (&'static str, f64) {
        match self {
            LawSpec::Angle(fp) => ("gap_deg", fp.gap_deg),
            LawSpec::Length(l) => ("gap_m", l.gap_m),
        }
    }

    /// The half-gap as text with its unit: `0.5°`, `0.001 m`.
    pub fn gap_text(&self) -> String {
        match self {
            LawSpec::Angle(fp) => format!("{}°", fp.gap_deg),
            LawSpec::Length(l) => format!("{} m", l.gap_m),
        }
    }

    /// The angle law, `None` for a length.
    pub fn angle(&self) -> Option<&FreeplaySpec> {
        match self {
            LawSpec::Angle(fp) => Some(fp),
            LawSpec::Length(_) => None,
        }
    }

    /// Check the fields, named under `at` (`nonlinearities[0]`).
    pub(crate) fn validate_at(&self, at: &str) -> Result<(), ModelError> {
        match self {
            LawSpec::Angle(fp) => fp.validate_at(at),
            LawSpec::Length(l) => l.validate_at(at),
        }
    }
}

impl LengthLawSpec {
    /// Check the fields, named under `at` (`nonlinearities[0].gap_m`, …).
    pub(crate) fn validate_at(&self, at: &str) -> Result<(), ModelError> {
        let check = |field: &str, value: f64, ok: bool, rule: &str| {
            let field = format!("{at}.{field}");
            if !value.is_finite() {
                Err(ModelError::invalid(
                    field,
                    format!("must be a finite number, got {value}"),
                ))
            } else if !ok {
                Err(ModelError::invalid(field, format!("{rule}, got {value}")))
            } else {
                Ok(())
            }
        };
        check(
            "gap_m",
            self.gap_m,
            self.gap_m >= MIN_GAP_M && self.gap_m < MAX_LENGTH_M,
            "must be in [1e-100, 1000) metres (the plunge half-gap; omit the entry for a linear plunge spring)",
        )?;
        check(
            "offset_m",
            self.offset_m,
            self.offset_m.abs() < MAX_LENGTH_M,
            "must be in (-1000, 1000) metres",
        )?;
        check(
            "preload",
            self.preload,
            true,
            "must be a finite number (N per metre span, positive down)",
        )?;
        check(
            "inner_stiffness_ratio",
            self.inner_stiffness_ratio,
            (0.0..=1.0).contains(&self.inner_stiffness_ratio),
            "must be in [0, 1] (the stiffness inside the gap over the plunge stiffness K_h)",
        )
    }
}
