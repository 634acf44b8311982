//! Checks of spec sections against the rest of the spec and the model: the
//! continuation's starts and ranges, the Lyapunov settings.

use freeplay_core::ModelSpec;

use super::{ContinuationSpec, Kind, LyapunovSpec, SweepSpec};
use crate::error::SweepError;

impl ContinuationSpec {
    pub(super) fn validate(
        &self,
        spec: &SweepSpec,
        model: &ModelSpec,
        velocities: &[f64],
    ) -> Result<(), SweepError> {
        let bad = |field: &str, m: String| SweepError::spec(&format!("continuation{field}"), m);
        if spec.kind != Kind::Bifurcation {
            return Err(bad("", "is only for \"kind\": \"bifurcation\"".into()));
        }
        if !spec.axes.is_empty() {
            return Err(bad(
                "",
                "continues the branches of one model: not with \"axes\"".into(),
            ));
        }
        // One nonlinearity, on pitch or a flap hinge (the branch's rows are that DOF's).
        match model.nonlinearity_list().len() {
            0 => {
                return Err(bad(
                    "",
                    "the model has no \"freeplay\" (continuation follows freeplay limit cycles)".into(),
                ))
            }
            1 => {}
            n => {
                return Err(bad(
                    "",
                    format!("the model has {n} \"nonlinearities\": continuation follows one nonlinearity for now"),
                ))
            }
        }
        if self.from_run.is_empty() && self.from_df.is_empty() {
            return Err(bad(
                "",
                "give at least one start in \"from_run\" or \"from_df\"".into(),
            ));
        }
        let range = self.speed_range_or(velocities);
        let options = freeplay_core::continuation::ContinuationOptions {
            speed_range: range,
            max_points: self.max_points,
            ..Default::default()
        };
        options.validate().map_err(|e| match e {
            freeplay_core::continuation::ContinuationError::Option { field, problem } => {
                bad(&format!(".{field}"), problem)
            }
            other => bad("", other.to_string()),
        })?;
        for (i, [u, a0]) in self.from_run.iter().enumerate() {
            if !(u.is_finite() && a0.is_finite() && *u > 0.0 && *a0 > 0.0) {
                return Err(bad(
                    &format!(".from_run[{i}]"),
                    format!("airspeed and α₀/s must be > 0, got [{u}, {a0}]"),
                ));
            }
            if !(range.0..=range.1).contains(u) {
                return Err(bad(
                    &format!(".from_run[{i}]"),
                    format!(
                        "{u} m/s lies outside the speed range {}:{}",
                        range.0, range.1
                    ),
                ));
            }
        }
        if let Some((i, a)) = self
            .from_df
            .iter()
            .enumerate()
            .find(|(_, a)| !(a.is_finite() && **a > 1.0))
        {
            return Err(bad(
                &format!(".from_df[{i}]"),
                format!("A/s must be a finite number > 1 (A/s <= 1 stays inside the gap), got {a}"),
            ));
        }
        Ok(())
    }
}

impl LyapunovSpec {
    pub(super) fn validate(&self) -> Result<(), SweepError> {
        let l = self;
        for (field, v, ok, rule) in [
            ("duration", l.duration, l.duration > 0.0, "must be > 0 s"),
            (
                "renorm_interval",
                l.renorm_interval,
                l.renorm_interval > 0.0 && l.renorm_interval <= l.duration,
                "must be in (0, duration]",
            ),
            (
                "separation_ratio",
                l.separation_ratio,
                l.separation_ratio > 0.0 && l.separation_ratio < 1.0,
                "must be in (0, 1)",
            ),
        ] {
            if !(v.is_finite() && ok) {
                return Err(SweepError::spec(
                    &format!("lyapunov.{field}"),
                    format!("{rule}, got {v}"),
                ));
            }
        }
        Ok(())
    }
}
