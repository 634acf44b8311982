//! `freeplay`: nonlinear aeroelastic analysis of airfoils with freeplay.
//!
//! Exit codes (see [`exit`] and the README): 0 success; 1 runtime failure (I/O, a full
//! disk, a numerical failure of the whole command); 2 bad input (unreadable or invalid
//! file, bad arguments, a resource limit); 3 dataset incomplete (`--finalize`); 4 another
//! process is computing the same shard of the output directory; 10 + n for n = 1..=59
//! failed sweep points (69 for 59 or more); 70 internal error (a caught panic: a bug).
//! A Rust panic never escapes as 101.

mod commands;
mod input;
mod modes_used;
mod report;
mod spinner;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Nonlinear aeroelastic analysis of a chordwise-flexible airfoil with a pitch freeplay
/// (after Kim & Lee, J. Sound Vib. 193(4), 1996).
#[derive(Debug, Parser)]
#[command(name = "freeplay", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// Resource limit: output samples per run (duration / output_interval).
    #[arg(long, global = true, value_name = "N", default_value_t = freeplay_core::limits::DEFAULT_MAX_SAMPLES)]
    max_samples: u64,
    /// Resource limit: beam elements of a flexible model.
    #[arg(long, global = true, value_name = "N", default_value_t = freeplay_core::limits::DEFAULT_MAX_ELEMENTS)]
    max_elements: usize,
    /// Resource limit: doublet-lattice boxes (chordwise × spanwise).
    #[arg(long, global = true, value_name = "N", default_value_t = freeplay_core::limits::DEFAULT_MAX_BOXES)]
    max_boxes: usize,
    /// Resource limit: grid points of a sweep (and COUNT of `study` / `flutter --speeds`).
    #[arg(long = "max-grid-points", global = true, value_name = "N", default_value_t = freeplay_core::limits::DEFAULT_MAX_POINTS)]
    max_grid_points: u64,
    /// Resource limit: measured time of the Verner Lyapunov estimate, s.
    #[arg(long, global = true, value_name = "S", default_value_t = freeplay_core::limits::DEFAULT_MAX_LYAPUNOV_TIME)]
    max_lyapunov_time: f64,
    /// Resource limit: data rows of a `classify` input file.
    #[arg(long, global = true, value_name = "N", default_value_t = freeplay_core::limits::DEFAULT_MAX_ROWS)]
    max_rows: u64,
}

/// The exit codes.
pub mod exit {
    /// Success.
    pub const OK: u8 = 0;
    /// Runtime failure: I/O, a full disk, a numerical failure of the whole command.
    pub const RUNTIME: u8 = 1;
    /// Bad input: file, JSON, field, argument, resource limit.
    pub const INPUT: u8 = 2;
    /// `--finalize`: the dataset is incomplete.
    pub const INCOMPLETE: u8 = 3;
    /// Another process holds the lock of the shard (same chunks, same directory).
    pub const BUSY: u8 = 4;
    /// n failed sweep points exit with `FAILED_BASE + min(n, FAILED_MAX)`: 11..=69.
    pub const FAILED_BASE: u8 = 10;
    /// The largest count the exit code tells (59 means 59 or more).
    pub const FAILED_MAX: u8 = 59;
    /// Internal error: a panic (a bug), caught and reported.
    pub const INTERNAL: u8 = 70;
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
    /// Stability boundaries by two-parameter continuation: a bifurcation (the fold, the LCO
    /// onset) followed over a model field.
    Boundary(commands::boundary::Args),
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
/// Print `value` as one line of JSON with the keys of every object sorted: the order the
/// JSON of `simulate`, `continue`, `plot` and `classify` has always had.
fn print_sorted_json<T: serde::Serialize>(value: &T) -> anyhow::Result<()> {
    println!("{}", serde_json::to_value(value)?);
    Ok(())
}

fn restore_sigpipe() {
    #[cfg(unix)]
    // SAFETY: sets one signal's disposition to the default, at the start of `main`, before
    // any other thread exists; no handler code runs.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}

thread_local! {
    static PANIC: std::cell::RefCell<Option<String>> = const { std::cell::RefCell::new(None) };
}

/// Record a panic's message and location instead of printing Rust's default text; `main`
/// reports it as an internal error (exit 70).
fn install_panic_hook() {
    std::panic::set_hook(Box::new(|info| {
        let payload = info.payload();
        let message = payload
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "non-string panic payload".into());
        let at = info
            .location()
            .map(|l| format!(" at {}:{}", l.file(), l.line()))
            .unwrap_or_default();
        let text = format!("{message}{at}");
        let main = std::thread::current().name() == Some("main");
        if !main {
            eprintln!(
                "error: internal error in thread {:?}: {text}",
                std::thread::current().name().unwrap_or("?")
            );
        }
        PANIC.with(|p| *p.borrow_mut() = Some(text));
    }));
}

fn main() -> ExitCode {
    restore_sigpipe();
    install_panic_hook();
    match std::panic::catch_unwind(parse_and_run) {
        Ok(code) => code,
        Err(_) => {
            let text = PANIC
                .with(|p| p.borrow_mut().take())
                .unwrap_or_else(|| "unknown panic".into());
            eprintln!(
                "error: internal error (a bug in freeplay, please report it): panicked: {text}"
            );
            ExitCode::from(exit::INTERNAL)
        }
    }
}

/// Parse the command line (inside the panic guard, so that even a panic while parsing is
/// reported as an internal error), set the limits and run the command.
fn parse_and_run() -> ExitCode {
    let cli = Cli::parse();
    if !(cli.max_lyapunov_time.is_finite() && cli.max_lyapunov_time > 0.0) {
        eprintln!(
            "error: --max-lyapunov-time must be a positive number of seconds, got {}",
            cli.max_lyapunov_time
        );
        return ExitCode::from(exit::INPUT);
    }
    freeplay_core::limits::set(freeplay_core::limits::Limits {
        max_samples: cli.max_samples,
        max_elements: cli.max_elements,
        max_boxes: cli.max_boxes,
        max_points: cli.max_grid_points,
        max_lyapunov_time: cli.max_lyapunov_time,
        max_rows: cli.max_rows,
    });
    run(cli.command)
}

fn run(command: Command) -> ExitCode {
    if std::env::var_os("FREEPLAY_TEST_PANIC").is_some() {
        // Test hook of the exit-code contract: a panic must exit with 70, not 101.
        panic!("FREEPLAY_TEST_PANIC is set");
    }
    let result = match command {
        Command::Modes(args) => commands::modes::run(&args),
        Command::Aero(args) => commands::aero::run(&args),
        Command::Flutter(args) => commands::flutter::run(&args),
        Command::Lco(args) => commands::lco::run(&args),
        Command::Continue(args) => commands::continuation::run(&args),
        Command::Boundary(args) => commands::boundary::run(&args),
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
            match error.downcast_ref::<input::ExitWith>() {
                // The command has said everything already.
                Some(input::ExitWith { message: None, .. }) => {}
                _ => eprintln!("error: {}", report::message(&error)),
            }
            ExitCode::from(report::exit_code(&error))
        }
    }
}
