//! `freeplay continue MODEL.json (--from-run U,A0 | --from-df A_OVER_S) [--speed-range
//! LO:HI] [--max-points N] [--follow-period-doubling] [--output DIR [--branch N]] [--json]`:
//! limit-cycle branches by continuation.

use std::path::PathBuf;

use anyhow::Result;
use freeplay_core::continuation::{
    df_lco, follow, follow_period_doubling, orbit_from_df, orbit_from_run, Branch,
    ContinuationError, ContinuationOptions, DfLco,
};
use freeplay_core::response::ResponseOptions;
use serde_json::json;

use super::flutter::airfoil;
use crate::input::{read_model, InputError};

/// Arguments of `freeplay continue`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The model file (JSON); it must have a "freeplay".
    pub model: PathBuf,
    /// Start from the periodic orbit the time response at airspeed U (m/s) from α₀/s = A0
    /// settles on (the default 2-s record), e.g. `180,5`.
    #[arg(
        long,
        required_unless_present = "from_df",
        conflicts_with = "from_df",
        allow_hyphen_values = true
    )]
    pub from_run: Option<String>,
    /// Start from the describing-function LCO of amplitude A/s (> 1) at its DF speed,
    /// stable or unstable: its first harmonic corrected by Newton's method, e.g. `1.5`.
    #[arg(long, allow_negative_numbers = true)]
    pub from_df: Option<f64>,
    /// Airspeed range of the branch, m/s, `LO:HI` (default 0.5·U:1.5·U, U the start's).
    #[arg(long)]
    pub speed_range: Option<String>,
    /// Points per direction at most.
    #[arg(long, default_value_t = 200)]
    pub max_points: usize,
    /// Write the branch to `DIR/branches/part-NNNNN.parquet` (one row per point).
    #[arg(long)]
    pub output: Option<PathBuf>,
    /// The branch number NNNNN with `--output` (default: one more than the highest
    /// already in `DIR/branches/`, so that several families share one dataset); an existing
    /// file of that number is replaced.
    #[arg(long, requires = "output")]
    pub branch: Option<u32>,
    /// At every period doubling found (a Floquet multiplier through −1, refined), switch to
    /// the branch of period-2T orbits born there and continue it too: branch N+1, N+2, …
    /// after the first one's N (in `--output`, where an existing file of such a number is
    /// replaced, and in the JSON's `points`).
    #[arg(long)]
    pub follow_period_doubling: bool,
    /// Print one JSON object on stdout instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// Where the branch starts.
pub enum Start {
    /// The orbit a time response settles on.
    Run {
        /// Airspeed, m/s.
        velocity: f64,
        /// α₀/s of the response.
        a0_ratio: f64,
    },
    /// A describing-function LCO.
    Df(DfLco),
}

impl Start {
    fn velocity(&self) -> f64 {
        match self {
            Start::Run { velocity, .. } => *velocity,
            Start::Df(df) => df.velocity,
        }
    }
    fn option(&self) -> &'static str {
        match self {
            Start::Run { .. } => "--from-run",
            Start::Df(_) => "--from-df",
        }
    }
    fn describe(&self) -> serde_json::Value {
        match self {
            Start::Run { velocity, a0_ratio } => {
                json!({"from_run": {"velocity": velocity, "a0_ratio": a0_ratio}})
            }
            Start::Df(df) => json!({"from_df": df}),
        }
    }
}

fn pair(name: &str, text: &str, sep: char) -> Result<(f64, f64), InputError> {
    let bad = || {
        InputError(format!(
            "{name}: expected two numbers separated by `{sep}`, got `{text}`"
        ))
    };
    let (a, b) = text.split_once(sep).ok_or_else(bad)?;
    let a: f64 = a.trim().parse().map_err(|_| bad())?;
    let b: f64 = b.trim().parse().map_err(|_| bad())?;
    if !(a.is_finite() && b.is_finite()) {
        return Err(bad());
    }
    Ok((a, b))
}

/// Continue the LCO family through the starting orbit both ways in airspeed.
pub fn run(args: &Args) -> Result<()> {
    let spec = read_model(&args.model)?;
    if spec.freeplay.is_none() {
        return Err(InputError(format!(
            "{}: the model has no \"freeplay\" (continuation follows freeplay limit cycles)",
            args.model.display()
        ))
        .into());
    }
    if let Some(dir) = args.output.as_ref().filter(|d| d.exists() && !d.is_dir()) {
        return Err(InputError(format!(
            "--output: {} exists and is not a directory",
            dir.display()
        ))
        .into());
    }
    let airfoil = airfoil(&args.model, &spec)?;
    let start = match (&args.from_run, args.from_df) {
        (Some(text), _) => {
            let (velocity, a0_ratio) = pair("--from-run", text, ',')?;
            if !(velocity > 0.0 && a0_ratio > 0.0) {
                return Err(InputError(format!(
                    "--from-run: airspeed and α₀/s must be > 0, got {velocity},{a0_ratio}"
                ))
                .into());
            }
            Start::Run { velocity, a0_ratio }
        }
        (None, Some(a)) => {
            if !(a.is_finite() && a > 1.0) {
                return Err(InputError(format!(
                    "--from-df: A/s must be a finite number > 1 (A/s <= 1 stays inside the gap), got {a}"
                ))
                .into());
            }
            Start::Df(df_lco(&airfoil, a).map_err(|e| start_error("--from-df", e))?)
        }
        (None, None) => unreachable!("clap requires --from-run or --from-df"),
    };
    let speed_range = match &args.speed_range {
        Some(text) => Some(pair("--speed-range", text, ':')?),
        None => None,
    };
    let Family {
        summary,
        branch,
        doubled,
        written,
    } = family(&Request {
        spec: &spec,
        airfoil: &airfoil,
        start,
        speed_range,
        max_points: args.max_points,
        follow_period_doubling: args.follow_period_doubling,
        output: args.output.as_deref(),
        branch: args.branch,
    })?;
    let number_of = |i: usize| written.get(i).map_or(i as u32, |w| w.0);
    if args.json {
        let mut points = rows(&branch, number_of(0));
        let mut doubled_json = Vec::new();
        for (i, (b, s, _)) in doubled.iter().enumerate() {
            points.extend(rows(b, number_of(i + 1)));
            let mut s = s.clone();
            s["branch"] = json!(number_of(i + 1));
            s["period_doubling_of"]["branch"] = json!(number_of(0));
            doubled_json.push(s);
        }
        let mut out = summary;
        out["points"] = json!(points);
        out["period_doubled"] = json!(doubled_json);
        out["output"] = json!(written.first().map(|w| w.1.display().to_string()));
        println!("{}", serde_json::to_string(&out)?);
        return Ok(());
    }
    print_table(&branch);
    for (i, (b, _, born)) in doubled.iter().enumerate() {
        println!(
            "\nbranch {}: the period-doubled branch born at {born:.4} m/s",
            number_of(i + 1)
        );
        print_table(b);
    }
    for (number, path) in &written {
        println!("branch {number}: {}", path.display());
    }
    Ok(())
}

/// A continuation to run: the model, where the branch starts and how far it goes.
pub struct Request<'a> {
    /// The validated model.
    pub spec: &'a freeplay_core::ModelSpec,
    /// Its airfoil.
    pub airfoil: &'a freeplay_core::Airfoil,
    /// The starting orbit.
    pub start: Start,
    /// Airspeed range, m/s (default 0.5·U:1.5·U of the start's U).
    pub speed_range: Option<(f64, f64)>,
    /// Points per direction at most.
    pub max_points: usize,
    /// Switch onto the period-doubled branches and continue them too.
    pub follow_period_doubling: bool,
    /// Write the branches into `DIR/branches/`.
    pub output: Option<&'a std::path::Path>,
    /// The first branch's number in `output` (default: the next free one).
    pub branch: Option<u32>,
}

/// What a continuation found: the first branch with its summary (start, folds,
/// bifurcations, lowest LCO speed, stops), the period-doubled branches (each with its
/// summary and birth speed) and the files written (number, path).
pub struct Family {
    /// The first branch's summary (the JSON the command prints, without `points`).
    pub summary: serde_json::Value,
    /// The first branch.
    pub branch: Branch,
    /// The period-doubled branches: branch, summary, birth speed.
    pub doubled: Vec<(Branch, serde_json::Value, f64)>,
    /// The branch files written: number and path.
    pub written: Vec<(u32, PathBuf)>,
}

/// Continue the LCO family through the starting orbit of `request` both ways in airspeed
/// (and onto its period-doubled branches if asked), writing the branches if asked.
pub fn family(request: &Request<'_>) -> Result<Family> {
    let (spec, airfoil, start) = (request.spec, request.airfoil, &request.start);
    let u = start.velocity();
    let speed_range = request.speed_range.unwrap_or((0.5 * u, 1.5 * u));
    let options = ContinuationOptions {
        speed_range,
        max_points: request.max_points,
        ..ContinuationOptions::default()
    };
    options.validate().map_err(|e| {
        InputError(match e {
            ContinuationError::Option { field, problem } => {
                format!("--{}: {problem}", field.replace('_', "-"))
            }
            other => other.to_string(),
        })
    })?;
    if !(speed_range.0..=speed_range.1).contains(&u) {
        return Err(InputError(format!(
            "{}: the start's {u} m/s lies outside --speed-range {}:{}",
            start.option(),
            speed_range.0,
            speed_range.1
        ))
        .into());
    }
    let rfa = airfoil.fit_rfa(airfoil.mach_at(u))?;
    let orbit = match start {
        Start::Run { velocity, a0_ratio } => orbit_from_run(
            airfoil,
            &rfa,
            *velocity,
            *a0_ratio,
            &ResponseOptions::default(),
        ),
        Start::Df(df) => orbit_from_df(airfoil, &rfa, df),
    }
    .map_err(|e| start_error(start.option(), e))?;
    let branch = follow(airfoil, &rfa, &orbit, &options)?;
    let mut summary = json!({
        "start": start.describe(),
        "folds": branch.folds,
        "bifurcations": branch.bifurcations,
        "lowest_lco_speed": branch.lowest_speed(),
        "stops": branch.stops,
    });
    // The doubled branches, each with where it was born and its own summary; a switch that
    // finds no doubled orbit is reported, not fatal (the first branch stands).
    let mut doubled = Vec::new();
    if request.follow_period_doubling {
        let mut failures = Vec::new();
        for pd in &branch.period_doublings {
            let born = json!({"velocity": pd.velocity, "period": pd.period()});
            let doubled_branch = match follow_period_doubling(airfoil, &rfa, pd, &options) {
                Ok(b) => b,
                Err(e) => {
                    failures.push(json!({"velocity": pd.velocity, "error": e.to_string()}));
                    continue;
                }
            };
            let doubled_summary = json!({
                "period_doubling_of": born,
                "folds": doubled_branch.folds,
                "bifurcations": doubled_branch.bifurcations,
                "lowest_lco_speed": doubled_branch.lowest_speed(),
                "stops": doubled_branch.stops,
            });
            doubled.push((doubled_branch, doubled_summary, pd.velocity));
        }
        summary["period_doubling_switch_failures"] = json!(failures);
    }
    let mut written = Vec::new();
    if let Some(dir) = request.output {
        let first = write(dir, request.branch, spec, &branch, &summary)?;
        let mut number = first.0;
        written.push(first);
        for (b, s, _) in &doubled {
            number += 1;
            let mut s = s.clone();
            s["period_doubling_of"]["branch"] = json!(written[0].0);
            written.push(write(dir, Some(number), spec, b, &s)?);
        }
    }
    Ok(Family {
        summary,
        branch,
        doubled,
        written,
    })
}

/// The JSON rows of `branch` (without `multipliers`), numbered `number`.
fn rows(branch: &Branch, number: u32) -> Vec<serde_json::Value> {
    branch
        .points
        .iter()
        .map(|p| {
            let mut v = serde_json::to_value(p).expect("serialisable");
            if let Some(o) = v.as_object_mut() {
                o.remove("multipliers");
                o.insert("branch".into(), json!(number));
            }
            v
        })
        .collect()
}

/// The human-readable table of `branch`, its bifurcations, lowest speed and stops.
fn print_table(branch: &Branch) {
    println!("point  U (m/s)   max|α|/s  f (Hz)    stable  max|μ|    signature");
    for p in &branch.points {
        let s = &p.summary;
        println!(
            "{:5}  {:8.3}  {:8.4}  {:8.3}  {:6}  {:8.5}  {}{}",
            p.point,
            s.velocity,
            s.pitch_amplitude_ratio,
            s.frequency_hz,
            s.stable,
            s.max_multiplier_modulus,
            s.signature,
            p.bifurcation.map_or(String::new(), |b| format!("  <- {b}"))
        );
    }
    for b in &branch.bifurcations {
        println!(
            "{} at {:.4} m/s, max|α|/s {:.4}",
            b.kind, b.velocity, b.pitch_amplitude_ratio
        );
    }
    if let Some(low) = branch.lowest_speed() {
        println!("lowest LCO speed on the branch: {low:.4} m/s");
    }
    for s in &branch.stops {
        println!("stopped {s}");
    }
}

/// A start that could not be built is the user's choice of start (exit 2), naming the
/// option; numerical failures are not.
fn start_error(option: &str, e: ContinuationError) -> anyhow::Error {
    match e {
        ContinuationError::NoOrbit(why) => {
            anyhow::Error::new(InputError(format!("{option}: {why}")))
        }
        other => other.into(),
    }
}

/// Write `branch` to `DIR/branches/part-NNNNN.parquet` with the model, the version and
/// `summary` (start, folds, bifurcations, stops) as metadata; returns NNNNN and the path.
fn write(
    dir: &std::path::Path,
    number: Option<u32>,
    spec: &freeplay_core::ModelSpec,
    branch: &Branch,
    summary: &serde_json::Value,
) -> Result<(u32, PathBuf)> {
    use freeplay_sweep::dataset::{keys, next_branch, write_branch};
    let number = match number {
        Some(n) => n,
        None => next_branch(dir).map_err(|e| anyhow::anyhow!("--output: {e}"))?,
    };
    let metadata = vec![
        (
            keys::VERSION.to_string(),
            freeplay_sweep::VERSION.to_string(),
        ),
        (keys::MODEL.to_string(), serde_json::to_string(spec)?),
        (keys::CONTINUATION.to_string(), summary.to_string()),
    ];
    let path = write_branch(dir, number, &branch.points, &metadata)
        .map_err(|e| anyhow::anyhow!("--output: {e}"))?;
    Ok((number, path))
}
