//! One module per subcommand.

pub mod modes;
