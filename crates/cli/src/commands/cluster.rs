//! `freeplay sweep` on a cluster: `--emit-sbatch` (a SLURM job array for the sweep),
//! `--finalize` (write `_SUCCESS` or name the missing chunks) and `--status DIR` (what the
//! dataset holds, the morning after).

use std::io::Write;
use std::path::{Component, Path, PathBuf};

use anyhow::{Context, Result};
use freeplay_sweep::dataset::Branches;
use freeplay_sweep::slurm::{recorded_tasks, ArrayOptions};
use freeplay_sweep::{DatasetStatus, Sweep};

use super::sweep_args::{out_dir, Args};
use crate::input::{ExitWith, InputError};

/// Exit code of `--finalize` when chunks are missing or damaged.
pub const INCOMPLETE: u8 = 3;

/// Failed points listed in the text report (all of them are in `--json`).
const FAILED_SHOWN: usize = 10;

/// The sweep of `dir`: from SPEC when given, else from the dataset's own chunk files.
fn sweep_for(args: &Args, dir: &Path) -> Result<Sweep> {
    match &args.spec {
        Some(spec) => Ok(Sweep::load(spec)?),
        None => Ok(freeplay_sweep::sweep_of_dir(dir)?),
    }
}

/// `--tasks 0` names no task: refused (exit 2) with --status and --finalize.
fn check_tasks(args: &Args) -> Result<()> {
    if args.tasks == Some(0) {
        return Err(InputError("--tasks must be ≥ 1 (the array's task count)".into()).into());
    }
    Ok(())
}

/// What makes `s` incomplete, in words.
pub(super) fn incompleteness(s: &DatasetStatus) -> String {
    let mut parts = Vec::new();
    let chunks = s.incomplete_chunks();
    if !chunks.is_empty() {
        parts.push(format!(
            "{} of {} chunks missing or damaged",
            chunks.len(),
            s.total_chunks
        ));
    }
    match &s.branches {
        Branches::Missing => parts.push("the continuation's branches are missing".into()),
        Branches::Damaged(why) => parts.push(format!("a continuation branch is damaged: {why}")),
        Branches::NotExpected | Branches::Present(_) => {}
    }
    match &s.boundaries {
        Branches::Missing => parts.push("the spec's boundaries are missing".into()),
        Branches::Damaged(why) => parts.push(format!("a boundary curve is damaged: {why}")),
        Branches::NotExpected | Branches::Present(_) => {}
    }
    parts.join("; ")
}

/// `--status DIR`.
pub fn status(args: &Args, dir: &Path) -> Result<()> {
    check_tasks(args)?;
    let sweep = sweep_for(args, dir)?;
    let status = freeplay_sweep::inspect(dir, &sweep)?;
    report(args, dir, &status)
}

/// `--finalize`: exit 0 with `_SUCCESS` written, or 3 naming the missing chunks.
pub fn finalize(args: &Args) -> Result<()> {
    check_tasks(args)?;
    let sweep = match (&args.spec, &args.out) {
        (None, None) => {
            return Err(
                InputError("--finalize needs the sweep spec or --out DIR (or both)".into()).into(),
            )
        }
        (None, Some(dir)) => sweep_for(args, dir)?,
        (Some(_), _) => sweep_for(args, Path::new("."))?,
    };
    let dir = out_dir(args, &sweep);
    let status = freeplay_sweep::finalize(&dir, &sweep)?;
    report(args, &dir, &status)?;
    if status.complete() {
        return Ok(());
    }
    Err(ExitWith {
        code: INCOMPLETE,
        message: Some(format!(
            "{} incomplete: {}; _SUCCESS not written",
            dir.display(),
            incompleteness(&status)
        )),
    }
    .into())
}

/// The task count to name tasks by: `--tasks`, else `DIR/slurm/array.json`'s.
fn tasks(args: &Args, dir: &Path) -> Option<usize> {
    args.tasks
        .filter(|n| *n > 0)
        .or_else(|| recorded_tasks(dir))
}

/// Comma-separated numbers.
fn list(items: &[usize]) -> String {
    items
        .iter()
        .map(usize::to_string)
        .collect::<Vec<_>>()
        .join(",")
}

fn report(args: &Args, dir: &Path, s: &DatasetStatus) -> Result<()> {
    let tasks = tasks(args, dir);
    let script = dir.join("slurm").join("sweep.sbatch");
    let check = freeplay_sweep::check_modes::read(dir);
    if args.json {
        let mut v = s.to_json();
        if let Some(n) = tasks {
            v["tasks"] = n.into();
            v["incomplete_tasks"] = s.incomplete_shards(n).into();
        }
        if let Some(check) = &check {
            v["mode_check"] = serde_json::to_value(check)?;
        }
        println!("{v}");
        return Ok(());
    }
    let mut text = format!(
        "sweep {} (fingerprint {}) in {}\n  points: {}/{} done ({:.0} %), chunks {}/{}\n  rows: {}\n",
        s.name,
        s.fingerprint,
        dir.display(),
        s.done_points,
        s.total_points,
        100.0 * s.done_points as f64 / s.total_points.max(1) as f64,
        s.done_chunks.len(),
        s.total_chunks,
        s.counts
    );
    if !s.missing_chunks.is_empty() {
        text += &format!("  missing chunks: {}\n", list(&s.missing_chunks));
    }
    for (c, why) in &s.damaged_chunks {
        text += &format!("  damaged chunk {c}: {why} (recomputed by --resume)\n");
    }
    match &s.branches {
        Branches::NotExpected => {}
        Branches::Present(n) => text += &format!("  continuation branches: {n} file(s)\n"),
        Branches::Missing => {
            text += "  continuation branches: missing (computed by the run that completes the chunks, or --resume)\n"
        }
        Branches::Damaged(why) => {
            text += &format!("  continuation branches: damaged ({why}); --resume computes them again\n")
        }
    }
    match &s.boundaries {
        Branches::NotExpected => {}
        Branches::Present(n) => text += &format!("  boundaries: {n} curve(s)\n"),
        Branches::Missing => text +=
            "  boundaries: missing (computed by the run that completes the chunks, or --resume)\n",
        Branches::Damaged(why) => {
            text += &format!("  boundaries: damaged ({why}); --resume computes them again\n")
        }
    }
    if s.staging_dirs > 0 {
        text += &format!(
            "  continuation staging directories: {} (.continuation-*.tmp: a continuation in progress, or left by a killed run: the next run or --resume removes those whose process no longer runs)\n",
            s.staging_dirs
        );
    }
    if !s.incomplete_chunks().is_empty() {
        match tasks {
            Some(n) => {
                let t = list(&s.incomplete_shards(n));
                text += &format!(
                    "  array tasks (of {n}) owning them: {t}\n  resubmit: sbatch --array={t} {}\n",
                    script.display()
                );
            }
            None => {
                text += "  shard K/N owns chunk c when c mod N = K; rerun those with --resume\n"
            }
        }
    }
    if !s.failed_points.is_empty() {
        text += &format!("  failed points: {}\n", s.failed_points.len());
        for f in s.failed_points.iter().take(FAILED_SHOWN) {
            let branch = f
                .branch
                .as_deref()
                .map(|b| format!(", branch {b}"))
                .unwrap_or_default();
            text += &format!(
                "    U = {} m/s, a0/s = {}{branch}: {}\n",
                f.velocity, f.a0_ratio, f.error
            );
        }
        if s.failed_points.len() > FAILED_SHOWN {
            text += "    ... (all of them: --json, or the status = \"failed\" rows)\n";
        }
    }
    if s.temporary_files > 0 {
        text += &format!(
            "  temporary files: {} (a chunk being written, or left by a killed task: --resume of its shard removes those whose process no longer runs)\n",
            s.temporary_files
        );
    }
    text += &format!(
        "  state: {}; _SUCCESS {}\n",
        if s.complete() {
            "complete"
        } else {
            "incomplete"
        },
        if s.success { "present" } else { "absent" }
    );
    if let Some(check) = &check {
        text += &format!("  {}\n", check.summary());
    }
    std::io::stdout().write_all(text.as_bytes())?;
    Ok(())
}

/// `path` made absolute against the current directory, `.` components dropped.
fn absolute(path: &Path) -> Result<PathBuf> {
    let base = if path.is_absolute() {
        PathBuf::new()
    } else {
        std::env::current_dir().context("reading the current directory")?
    };
    Ok(base
        .join(path)
        .components()
        .filter(|c| *c != Component::CurDir)
        .collect())
}

/// `--emit-sbatch`: validate everything, then write the scripts into `DIR/slurm/`.
pub fn emit_sbatch(args: &Args, sweep: &Sweep) -> Result<()> {
    let out = absolute(&out_dir(args, sweep))?;
    let all = freeplay_sweep::plan::chunks(sweep);
    let binary = std::env::current_exe()
        .and_then(|p| p.canonicalize())
        .context("locating the freeplay binary")?;
    let options = ArrayOptions {
        name: sweep.spec.name.clone(),
        binary,
        out: out.clone(),
        tasks: args.tasks.unwrap_or(0),
        cpus_per_task: args.cpus_per_task,
        time: args.time.clone(),
        partition: args.partition.clone(),
        points: all.iter().map(|c| c.points()).sum(),
        chunks: all.len(),
    };
    let dir = freeplay_sweep::slurm::emit(sweep, &options)?;
    let per_task = options.points as f64 / options.tasks as f64;
    println!(
        "wrote {}/{{sweep.sbatch,finalize.sbatch,submit.sh,spec.json}}: {} array tasks × {} CPU{} for {} points in {} chunks (about {:.0} points per task)",
        dir.display(),
        options.tasks,
        options.cpus_per_task,
        if options.cpus_per_task == 1 { "" } else { "s" },
        options.points,
        options.chunks,
        per_task
    );
    println!("submit: bash {}", dir.join("submit.sh").display());
    println!(
        "status: {} sweep --status {}",
        options.binary.display(),
        out.display()
    );
    if per_task < 2.0 * options.cpus_per_task as f64 {
        eprintln!(
            "warning: about {per_task:.1} points per task for {} CPUs each: a task should hold many points per CPU (fewer --tasks, or a larger chunk_size)",
            options.cpus_per_task
        );
    }
    Ok(())
}
