//! `freeplay`: nonlinear aeroelastic analysis of airfoils with freeplay.
//!
//! Exit codes: 0 success, 2 bad input (unreadable or invalid file, bad arguments),
//! 1 any other failure; `freeplay sweep` adds 3 (dataset incomplete, `--finalize`) and
//! 100 + n (n points failed).

mod commands;
mod input;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Nonlinear aeroelastic analysis of a chordwise-flexible airfoil with a pitch freeplay
/// (after Kim & Lee, J. Sound Vib. 193(4), 1996).
#[derive(Debug, Parser)]
#[command(name = "freeplay", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Natural frequencies of the linear model, the uncoupled ones and the fictitious-mass
    /// reduced model's.
    Modes(commands::modes::Args),
    /// Section coefficients of rigid motion and the Roger fit of the modal aerodynamics.
    Aero(commands::aero::Args),
    /// Linear flutter (V-g or p-k) and static divergence.
    Flutter(commands::flutter::Args),
    /// Describing-function limit-cycle speeds and frequencies against amplitude.
    Lco(commands::lco::Args),
    /// Limit-cycle branches by continuation: folds, stability (Floquet multipliers).
    Continue(commands::continuation::Args),
    /// Frequencies and flutter/divergence speeds against pitch stiffness or thickness.
    Study(commands::study::Args),
    /// Classify a measured or simulated signal from a CSV file.
    Classify(commands::classify::Args),
    /// Time response from the seed's initial condition (exact piecewise-affine flow, or
    /// Verner 6(5)).
    Simulate(commands::simulate::Args),
    /// Export the piecewise-linear state-space system at one airspeed as JSON.
    Model(commands::model::Args),
    /// Parallel parameter sweep (stability map or bifurcation diagram) into Parquet.
    Sweep(commands::sweep::Args),
    /// Figures (PNG or SVG) from sweep datasets, runs and models.
    Plot(commands::plot::Args),
}

/// Die quietly when stdout is a closed pipe (`freeplay ... | head`), as Unix tools do,
/// instead of panicking in `println!` (Rust ignores SIGPIPE by default).
fn restore_sigpipe() {
    #[cfg(unix)]
    // SAFETY: sets one signal's disposition to the default, at the start of `main`, before
    // any other thread exists; no handler code runs.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}

fn main() -> ExitCode {
    restore_sigpipe();
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Modes(args) => commands::modes::run(&args),
        Command::Aero(args) => commands::aero::run(&args),
        Command::Flutter(args) => commands::flutter::run(&args),
        Command::Lco(args) => commands::lco::run(&args),
        Command::Continue(args) => commands::continuation::run(&args),
        Command::Study(args) => commands::study::run(&args),
        Command::Classify(args) => commands::classify::run(&args),
        Command::Simulate(args) => commands::simulate::run(&args),
        Command::Model(args) => commands::model::run(&args),
        Command::Sweep(args) => commands::sweep::run(&args),
        Command::Plot(args) => commands::plot::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            if let Some(exit) = error.downcast_ref::<input::ExitWith>() {
                if let Some(message) = &exit.message {
                    eprintln!("error: {message}");
                }
                return ExitCode::from(exit.code);
            }
            eprintln!("error: {error:#}");
            if error.downcast_ref::<input::InputError>().is_some() {
                ExitCode::from(2)
            } else {
                ExitCode::from(1)
            }
        }
    }
}
