//! The arguments of `freeplay sweep` (shared by the sweep itself and its cluster modes,
//! [`super::cluster`]) and the output directory they name.

use std::path::PathBuf;

use freeplay_sweep::Sweep;

/// Arguments of `freeplay sweep`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The sweep spec (JSON; see sweeps/*.json). Optional with --status and --finalize,
    /// which then read it from the dataset's chunk files; with --compare, the dataset
    /// directory to compare with the baseline.
    pub spec: Option<PathBuf>,
    /// Output directory (a Parquet dataset). Default: results/NAME/ (NAME: the spec's name).
    #[arg(long, short, value_name = "DIR", alias = "output")]
    pub out: Option<PathBuf>,
    /// Worker threads. Default: SLURM_CPUS_PER_TASK when set, else the number of cores.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Skip chunks already in the output directory.
    #[arg(long)]
    pub resume: bool,
    /// Compute only chunks c with c mod N = K (K from 0). Default from
    /// SLURM_ARRAY_TASK_ID − SLURM_ARRAY_TASK_MIN and SLURM_ARRAY_TASK_COUNT when set.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,
    /// Print nothing (the exit code still tells how many points failed).
    #[arg(long)]
    pub quiet: bool,
    /// Check the spec and print the plan (points, chunks) without computing or writing.
    #[arg(long)]
    pub dry_run: bool,
    /// Print what DIR holds (points and chunks done, rows per class, failed points,
    /// missing chunks and the array tasks to resubmit) and exit; writes nothing.
    #[arg(long, value_name = "DIR", conflicts_with_all = ["out", "resume", "shard", "dry_run", "finalize", "emit_sbatch"])]
    pub status: Option<PathBuf>,
    /// Check that every chunk of the sweep is in --out: write DIR/_SUCCESS, or list the
    /// missing chunks and exit with 3. Computes nothing.
    #[arg(long, conflicts_with_all = ["resume", "shard", "dry_run", "emit_sbatch"])]
    pub finalize: bool,
    /// Write a SLURM job array for this sweep into DIR/slurm/ (sweep.sbatch,
    /// finalize.sbatch, submit.sh, spec.json) and print how to submit it. Computes nothing.
    #[arg(long, requires = "tasks", conflicts_with_all = ["resume", "shard", "dry_run"])]
    pub emit_sbatch: bool,
    /// Array tasks (shards) of --emit-sbatch; with --status/--finalize, the task count
    /// whose tasks to name for resubmission (default: DIR/slurm/array.json's).
    #[arg(long, value_name = "N")]
    pub tasks: Option<usize>,
    /// --emit-sbatch: CPUs (and worker threads) per array task.
    #[arg(long, value_name = "C", default_value_t = 1)]
    pub cpus_per_task: usize,
    /// --emit-sbatch: time limit per array task (SLURM syntax, e.g. 02:00:00).
    #[arg(long)]
    pub time: Option<String>,
    /// --emit-sbatch: SLURM partition.
    #[arg(long)]
    pub partition: Option<String>,
    /// Compare the map of the dataset given in place of SPEC (`freeplay sweep --compare
    /// BASELINE_DIR DIR`) with this baseline: list the points whose status, class or
    /// period changed or whose amplitude ratio moved by more than --amplitude-tolerance;
    /// exit 0 when none, 1 otherwise, 2 when the grids differ.
    #[arg(long, value_name = "BASELINE_DIR", conflicts_with_all = ["out", "resume", "shard", "dry_run", "finalize", "emit_sbatch", "status"])]
    pub compare: Option<PathBuf>,
    /// --compare: relative change of pitch_amplitude_ratio (of max(|a|, |b|, 1)) that
    /// counts as a change.
    #[arg(long, value_name = "REL", default_value_t = freeplay_sweep::CompareOptions::default().amplitude_tolerance, requires = "compare")]
    pub amplitude_tolerance: f64,
    /// --compare: compare incomplete datasets on the points both hold (by default an
    /// incomplete dataset is refused, exit 2).
    #[arg(long, requires = "compare")]
    pub allow_incomplete: bool,
    /// --status/--finalize/--compare: print the result as one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
    /// Keep a --threads above the number of cores (by default it is capped, with a
    /// warning).
    #[arg(long)]
    pub oversubscribe: bool,
    /// Once the map is complete, re-run K points chosen over the grid (every class
    /// present) with twice the fictitious-mass modes and at the full order, and report
    /// whether their classes agree (written to DIR/mode_check.json, shown by --status);
    /// overrides the spec's `check_modes`.
    #[arg(long, value_name = "K")]
    pub check_modes: Option<usize>,
    /// --dry-run: skip the estimate of the run time (it computes a few calibration
    /// points).
    #[arg(long)]
    pub no_estimate: bool,
    /// Seconds between progress lines when stderr is not a terminal.
    #[arg(long, default_value_t = 10.0, hide = true)]
    pub log_interval: f64,
}

/// `--out`, or `results/<name>/`.
pub fn out_dir(args: &Args, sweep: &Sweep) -> PathBuf {
    args.out
        .clone()
        .unwrap_or_else(|| PathBuf::from("results").join(&sweep.spec.name))
}
