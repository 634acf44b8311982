//! One module per subcommand.

pub mod aero;
pub mod modes;
