//! `freeplay simulate MODEL.json --velocity U --a0-ratio R [--duration T] [--transient T0]
//! [--json]`.

use std::path::PathBuf;

use anyhow::Result;
use freeplay_classify::{classify, ClassifyOptions, ResponseInput, Section, SectionPoint};
use freeplay_core::simulate::{simulate, SimulationOptions, Stop};
use freeplay_core::statespace::StateSpace;
use freeplay_core::Airfoil;
use serde_json::json;

use crate::input::{read_model, InputError};

/// Arguments of `freeplay simulate`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The model file (JSON).
    pub model: PathBuf,
    /// Airspeed U, m/s (0 = in vacuo, no aerodynamic forces).
    #[arg(long)]
    pub velocity: f64,
    /// Initial pitch α₀ as a ratio to the freeplay half-gap s (seed eq. 21); for a model
    /// without freeplay α₀ is this many degrees.
    #[arg(long)]
    pub a0_ratio: f64,
    /// Simulated time, s.
    #[arg(long, default_value_t = 2.0)]
    pub duration: f64,
    /// Time after which the response is analysed, s.
    #[arg(long, default_value_t = 1.0)]
    pub transient: f64,
    /// Print one JSON object on stdout instead of a summary.
    #[arg(long)]
    pub json: bool,
}

/// Simulate from the seed's initial condition and report the response.
pub fn run(args: &Args) -> Result<()> {
    let spec = read_model(&args.model)?;
    for (name, v, ok) in [
        ("--velocity", args.velocity, args.velocity >= 0.0),
        ("--a0-ratio", args.a0_ratio, args.a0_ratio > 0.0),
        ("--duration", args.duration, args.duration > 0.0),
        (
            "--transient",
            args.transient,
            args.transient >= 0.0 && args.transient < args.duration,
        ),
    ] {
        if !(v.is_finite() && ok) {
            return Err(InputError(format!(
                "{name} out of range, got {v} (velocity ≥ 0, a0-ratio > 0, duration > 0, 0 ≤ transient < duration)"
            ))
            .into());
        }
    }
    let airfoil =
        Airfoil::new(&spec).map_err(|e| InputError(format!("{}: {e}", args.model.display())))?;
    let gap = spec.gap_rad();
    let reference = if gap > 0.0 { gap } else { 1f64.to_radians() };
    let alpha0 = args.a0_ratio * reference;
    let rfa = airfoil.fit_rfa(airfoil.mach_at(args.velocity))?;
    let ss = StateSpace::new(&airfoil, &rfa, args.velocity, gap)?;
    let x0 = ss.initial_state(&airfoil, alpha0)?;
    let bound = 100.0 * reference.max(alpha0);
    let options = SimulationOptions::new(args.duration, bound)?;
    let sim = simulate(&ss, &x0, &options)?;
    let after: Vec<_> = sim
        .samples
        .iter()
        .filter(|s| s.t >= args.transient)
        .collect();
    let amplitude_ratio = after.iter().map(|s| s.alpha.abs()).fold(0.0, f64::max) / reference;
    let poincare: Vec<f64> = sim
        .poincare
        .iter()
        .filter(|p| p.t >= args.transient)
        .map(|p| p.alpha / reference)
        .collect();
    let maxima_times: Vec<f64> = sim
        .poincare
        .iter()
        .filter(|p| p.t >= args.transient && p.maximum)
        .map(|p| p.t)
        .collect();
    let frequency_hz = if maxima_times.len() >= 2 {
        Some(
            (maxima_times.len() - 1) as f64
                / (maxima_times[maxima_times.len() - 1] - maxima_times[0]),
        )
    } else {
        None
    };
    let t: Vec<f64> = sim.samples.iter().map(|s| s.t).collect();
    let y: Vec<f64> = sim.samples.iter().map(|s| s.alpha / reference).collect();
    let point = |p: &freeplay_core::simulate::PoincarePoint| SectionPoint {
        t: p.t,
        y: p.alpha / reference,
    };
    let section = Section::from_crossings(
        sim.poincare
            .iter()
            .filter(|p| p.maximum)
            .map(point)
            .collect(),
        sim.poincare
            .iter()
            .filter(|p| !p.maximum)
            .map(point)
            .collect(),
    );
    let classification = ResponseInput::new(&t, &y).and_then(|input| {
        let input = match section {
            Ok(s) => input.with_section(s),
            Err(_) => input,
        };
        let options = ClassifyOptions {
            transient_time: Some(args.transient),
            ..ClassifyOptions::default()
        };
        classify(
            &input.with_divergent_stop(sim.stop == Stop::Divergent),
            &options,
        )
    });
    let stop = match sim.stop {
        Stop::End => "end",
        Stop::Divergent => "divergent",
    };
    let (class, period, class_error) = match &classification {
        Ok(c) => (serde_json::to_value(c.class)?, json!(c.period), None),
        Err(e) => (
            serde_json::Value::Null,
            serde_json::Value::Null,
            Some(e.to_string()),
        ),
    };
    if args.json {
        let out = json!({
            "velocity": args.velocity,
            "a0_ratio": args.a0_ratio,
            "gap_rad": gap,
            "final_time": sim.final_time,
            "stop": stop,
            "pitch_amplitude_ratio": amplitude_ratio,
            "frequency_hz": frequency_hz,
            "steps": sim.stats.steps,
            "rejections": sim.stats.rejections,
            "rhs_evaluations": sim.stats.rhs_evaluations,
            "switches": sim.stats.switches,
            "poincare": poincare,
            "class": class,
            "period": period,
            "largest_lyapunov": serde_json::Value::Null,
            "class_error": class_error,
            "state_size": ss.size(),
            "lag_roots": rfa.lag_roots,
        });
        println!("{}", serde_json::to_string(&out)?);
        return Ok(());
    }
    println!(
        "U = {} m/s, α₀/s = {}: stop {stop} at t = {:.4} s; max|α|/s after {} s = {amplitude_ratio:.4}; frequency {}",
        args.velocity,
        args.a0_ratio,
        sim.final_time,
        args.transient,
        frequency_hz.map_or("—".into(), |f| format!("{f:.2} Hz"))
    );
    println!(
        "class {}; {} steps, {} rejections, {} RHS evaluations, {} switches, {} Poincaré points",
        class_error.unwrap_or_else(|| class.to_string()),
        sim.stats.steps,
        sim.stats.rejections,
        sim.stats.rhs_evaluations,
        sim.stats.switches,
        poincare.len()
    );
    Ok(())
}
