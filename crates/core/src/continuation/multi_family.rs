//! The limit-cycle family of a model with several nonlinearities: its first branch from a
//! settled time response, with every output's amplitudes.

use super::{
    follow_multi, multi_orbit_from_df, multi_orbit_from_run, ContinuationError,
    ContinuationOptions, Family, Start,
};
use crate::aero::RationalApproximation;
use crate::response::ResponseOptions;
use crate::Airfoil;

/// Whether `airfoil`'s model has several nonlinearities (its orbits switch on several
/// outputs: [`multi_family`]).
pub fn several_nonlinearities(airfoil: &Airfoil) -> bool {
    airfoil.spec.nonlinearity_list().len() > 1
}

/// The family through the start of a model with several nonlinearities: the orbit the
/// time response from [`Start::Run`] settles on ([`multi_orbit_from_run`]), or the
/// multi-input describing function's LCO of [`Start::Df`] corrected
/// ([`multi_orbit_from_df`], the path it took in [`Family::df_start`]), followed both ways
/// in airspeed ([`follow_multi`]); its points carry every output's amplitude
/// ([`Family::amplitudes`]). No period-doubled branch is followed.
pub fn multi_family(
    airfoil: &Airfoil,
    rfa: &RationalApproximation,
    start: Start,
    options: &ContinuationOptions,
) -> Result<Family, ContinuationError> {
    super::require_freeplay(airfoil)?;
    options.validate()?;
    let (orbit, df_start) = match start {
        Start::Run { velocity, a0_ratio } => (
            multi_orbit_from_run(
                airfoil,
                rfa,
                velocity,
                a0_ratio,
                &ResponseOptions::default(),
            )?,
            None,
        ),
        Start::Df(df) => {
            let (orbit, path) = multi_orbit_from_df(airfoil, rfa, &df)?;
            (orbit, Some(path))
        }
    };
    let found = follow_multi(airfoil, rfa, &orbit, options)?;
    Ok(Family {
        start,
        branch: found.branch,
        doubled: Vec::new(),
        switch_failures: None,
        amplitudes: Some(found.amplitudes),
        df_start,
    })
}
