//! Model files: the JSON contract users and other tools write.
//!
//! ```json
//! {
//!   "structure": {
//!     "kind": "flexible",
//!     "chord": 0.156, "thickness": 0.002, "elastic_axis": 0.375,
//!     "youngs_modulus": 71e9, "poisson_ratio": 0.33, "density": 2700.0,
//!     "elements": 8, "plunge_stiffness": 5.0e5, "pitch_stiffness": 2400.0,
//!     "damping_ratio": 0.005
//!   },
//!   "aero": { "method": "dlm", "air_density": 1.225, "mach": 0.0 },
//!   "freeplay": { "gap_deg": 0.5 },
//!   "reduction": { "modes": 4, "lag_roots": 4 }
//! }
//! ```
//! Unknown fields are rejected; every optional field has a documented default. Parse with
//! [`ModelSpec::from_json`], which also validates; set a numeric field by its dotted path
//! with [`ModelSpec::with_field`].

mod field;
mod flap;
pub mod nonlinearity;
mod nonlinearity_law;
mod nonlinearity_serde;
mod spec;
pub mod strict;
mod strip_flap;
mod validate;

pub use flap::{FlapDampingRatios, FlapSectionProperties, TypicalSectionFlapSpec};
pub use nonlinearity::{LawSpec, LengthLawSpec, NonlinearDof, NonlinearitySpec};
pub use spec::*;
pub use strip_flap::StripFlapSpec;
