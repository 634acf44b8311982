//! Running a sweep: what is already on disk (the dataset's resume scan), the points to
//! compute (`point.rs`), the work queue (`schedule.rs`) and each finished chunk's part
//! files (`chunk.rs`).

mod chunk;
mod point;
mod schedule;

use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use freeplay_core::family::FamilyCounts;

use crate::dataset::scan::{
    boundaries_state, branches_state, lock_shard, remove_stale_temps, scan, tables, write_success,
    Existing,
};
use crate::dataset::{part_path, remove_stale_staging, verify_part, Counts, MapRow};
use crate::error::SweepError;
use crate::faults::Faults;
use crate::plan::{chunks, Chunk, Shard};
use crate::spec::{Kind, Sweep};
use chunk::ChunkWriter;
use point::{Aero, Runner};

/// How to run a sweep.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// Output directory.
    pub out: PathBuf,
    /// Worker threads (≥ 1).
    pub threads: usize,
    /// Skip chunks already on disk.
    pub resume: bool,
    /// Which chunks this process computes.
    pub shard: Shard,
    /// Points that fail on purpose (the fault-isolation tests; none otherwise).
    pub faults: Faults,
}

/// What a run is about to do (passed to [`Observer::started`]).
#[derive(Debug, Clone)]
pub struct StartInfo {
    /// Sweep name.
    pub name: String,
    /// Grid points of the whole sweep.
    pub total_points: usize,
    /// Models of the sweep (combinations of the model-field axes' values; 1 without).
    pub models: usize,
    /// Chunks of the whole sweep.
    pub total_chunks: usize,
    /// This process's shard.
    pub shard: Shard,
    /// Chunks of this shard.
    pub shard_chunks: usize,
    /// Chunks of this shard already on disk and skipped (`--resume`).
    pub skipped_chunks: usize,
    /// Points in the skipped chunks.
    pub skipped_points: usize,
    /// Their counts.
    pub skipped_counts: Counts,
    /// Points to compute now.
    pub points_to_compute: usize,
    /// Worker threads.
    pub threads: usize,
}

/// The result of a run.
#[derive(Debug, Clone)]
pub struct Summary {
    /// Points computed by this run.
    pub points_computed: usize,
    /// Points skipped (already on disk).
    pub points_skipped: usize,
    /// Chunk files written.
    pub chunks_written: usize,
    /// Counts over this shard's chunks (computed and skipped).
    pub counts: Counts,
    /// Wall time of the run.
    pub elapsed: Duration,
    /// Whether every chunk of the sweep (all shards) is on disk and verified.
    pub complete: bool,
    /// Whether every table is complete and `DIR/_SUCCESS` written: `complete`, and the
    /// branches of a spec's `continuation` are there (without them the caller computes
    /// them, then calls [`crate::finalize`]).
    pub success: bool,
    /// The output directory.
    pub out: PathBuf,
    /// The expensive parts this run built (airfoils, fits, aerodynamic matrices), each
    /// once per distinct value of what it depends on.
    pub built: FamilyCounts,
}

impl Summary {
    /// Failed points of this shard (the CLI's exit code).
    pub fn failed(&self) -> u64 {
        self.counts.failed
    }
}

/// Progress reports from a running sweep. Methods are called from worker threads; the
/// library prints nothing itself.
pub trait Observer: Sync {
    /// Before the first point.
    fn started(&self, _info: &StartInfo) {}
    /// After each computed point.
    fn point_done(&self, _row: &MapRow) {}
    /// After a chunk's files are on disk.
    fn chunk_written(&self, _chunk: usize, _points: usize) {}
    /// Something worth telling the user (a damaged chunk file being recomputed, ...).
    fn warning(&self, _message: &str) {}
    /// A step of the spec's continuation ([`crate::continuation::continue_into`]).
    fn continuation(&self, _event: &crate::continuation::ContinuationEvent<'_>) {}
    /// A step of the spec's boundaries ([`crate::boundary::boundaries_into`]).
    fn boundary(&self, _event: &crate::boundary::BoundaryEvent<'_>) {}
    /// Whether to stop (a user's interrupt in the Python package): polled before each
    /// task; tasks already started finish and their complete chunks are written, the
    /// rest is left for a resume.
    fn cancelled(&self) -> bool {
        false
    }
}

/// An observer that ignores everything.
#[derive(Debug, Default, Clone, Copy)]
pub struct Silent;

impl Observer for Silent {}

/// Run (or resume) `sweep` into `options.out`.
///
/// Errors: [`SweepError::ForeignChunks`] when the directory holds another sweep (nothing is
/// written then); I/O or Parquet errors when writing fails (chunks already renamed stay).
/// Failed points are not errors: they are `status = "failed"` rows, counted in the summary.
pub fn run(
    sweep: &Sweep,
    options: &RunOptions,
    observer: &dyn Observer,
) -> Result<Summary, SweepError> {
    let started = Instant::now();
    let out = &options.out;
    let threads = options.threads.max(1);
    let all = chunks(sweep);
    let tables = tables(sweep);
    let mut existing = Vec::new();
    for table in tables {
        existing.push(scan(out, table, sweep, &all)?);
    }
    // A chunk is done when all its tables are valid files of this sweep.
    let done = |c: usize| -> Option<Counts> {
        let mut counts = None;
        for (t, found) in existing.iter().enumerate() {
            match found.get(&c) {
                Some(Existing::Valid(k)) => {
                    if t == 0 {
                        counts = Some(k.counts.clone());
                    }
                }
                _ => return None,
            }
        }
        counts
    };
    let mut pending: Vec<&Chunk> = Vec::new();
    let mut skipped_counts = Counts::default();
    let mut skipped_chunks = 0;
    let mut skipped_points = 0;
    let mut warnings = Vec::new();
    for chunk in all.iter().filter(|c| options.shard.owns(c.index)) {
        match done(chunk.index).filter(|_| options.resume) {
            Some(counts) => {
                skipped_counts.merge(&counts);
                skipped_chunks += 1;
                skipped_points += chunk.points();
            }
            None => {
                if options.resume {
                    for found in &existing {
                        if let Some(Existing::Damaged(why)) = found.get(&chunk.index) {
                            warnings.push(format!(
                                "chunk {} is damaged ({why}); computing it again",
                                chunk.index
                            ));
                        }
                    }
                }
                pending.push(chunk);
            }
        }
    }
    let aero = Aero::new(sweep, !pending.is_empty())?;

    // Nothing is written before this point. A complete dataset being resumed is not
    // written at all (read-only storage).
    let branches_done =
        branches_state(out, sweep)?.complete() && boundaries_state(out, sweep)?.complete();
    let _lock = if pending.is_empty() && branches_done && out.join("_SUCCESS").exists() {
        // Best effort: on read-only storage the removal fails and nothing else is tried.
        for table in tables {
            remove_stale_temps(&out.join(table), &options.shard);
        }
        stale_staging(out, &mut warnings);
        None
    } else {
        std::fs::create_dir_all(out)
            .map_err(|e| SweepError::io(format!("creating {}", out.display()), e))?;
        let lock = lock_shard(out, &options.shard)?;
        for table in tables {
            let dir = out.join(table);
            std::fs::create_dir_all(&dir)
                .map_err(|e| SweepError::io(format!("creating {}", dir.display()), e))?;
            // Temporary files left by killed runs (their process no longer exists).
            remove_stale_temps(&dir, &options.shard);
        }
        stale_staging(out, &mut warnings);
        Some(lock)
    };
    let success = out.join("_SUCCESS");
    // A `_SUCCESS` over missing chunks or branches is stale.
    if (!pending.is_empty() || !branches_done) && success.exists() {
        std::fs::remove_file(&success)
            .map_err(|e| SweepError::io(format!("removing {}", success.display()), e))?;
    }

    let info = StartInfo {
        name: sweep.spec.name.clone(),
        total_points: all.iter().map(Chunk::points).sum(),
        models: sweep.variants.len(),
        total_chunks: all.len(),
        shard: options.shard,
        shard_chunks: skipped_chunks + pending.len(),
        skipped_chunks,
        skipped_points,
        skipped_counts: skipped_counts.clone(),
        points_to_compute: pending.iter().map(|c| c.points()).sum(),
        threads,
    };
    observer.started(&info);
    for w in &warnings {
        observer.warning(w);
    }

    let runner = Runner {
        sweep,
        aero,
        bifurcation: sweep.spec.kind == Kind::Bifurcation,
        faults: &options.faults,
        amplitudes: !sweep.amplitude_dofs().is_empty(),
    };
    let writer = ChunkWriter::new(out, sweep, all.len())?;
    let counts = Mutex::new(skipped_counts);
    let written = AtomicUsize::new(0);
    // The chunks written now: the pending ones, unless the observer cancelled the run.
    let written_now = Mutex::new(std::collections::BTreeSet::new());
    schedule::execute(
        &pending,
        threads,
        &|| observer.cancelled(),
        |task| runner.task(task, observer),
        |chunk, results| {
            let (chunk_counts, rows) = writer.write(chunk, results)?;
            counts.lock().unwrap().merge(&chunk_counts);
            written.fetch_add(1, Ordering::SeqCst);
            written_now.lock().unwrap().insert(chunk.index);
            observer.chunk_written(chunk.index, rows);
            Ok(())
        },
    )?;

    // Complete when every chunk of every shard is on disk and verified: valid at the
    // start, written now, or (another shard's, written meanwhile) verified now.
    let written_now = written_now.into_inner().unwrap();
    let mut complete = true;
    'chunks: for c in &all {
        if written_now.contains(&c.index) {
            continue;
        }
        for (t, table) in tables.iter().enumerate() {
            if matches!(existing[t].get(&c.index), Some(Existing::Valid(_))) {
                continue;
            }
            let path = part_path(out, table, c.index);
            if !path.exists() || verify_part(&path, table, c.index, sweep, &all)?.is_err() {
                complete = false;
                break 'chunks;
            }
        }
    }
    // `_SUCCESS` only when every table is complete: a spec's `continuation` adds the
    // branches, computed after the last chunk (see `freeplay_sweep::finalize`).
    let success = complete
        && branches_state(out, sweep)?.complete()
        && boundaries_state(out, sweep)?.complete();
    if success {
        write_success(out, sweep, info.total_points, all.len())?;
    }
    Ok(Summary {
        points_computed: info.points_to_compute,
        points_skipped: skipped_points,
        chunks_written: written.into_inner(),
        counts: counts.into_inner().unwrap(),
        elapsed: started.elapsed(),
        complete,
        success,
        out: out.clone(),
        built: runner.aero.family.counts(),
    })
}

/// Remove the stale continuation staging directories of `out`, with a warning.
fn stale_staging(out: &std::path::Path, warnings: &mut Vec<String>) {
    let removed = remove_stale_staging(out);
    if removed > 0 {
        warnings.push(format!(
            "removed {removed} continuation staging director{} (.continuation-*.tmp) left by a killed run",
            if removed == 1 { "y" } else { "ies" }
        ));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;
    use std::sync::atomic::AtomicU64;
    use std::sync::Arc;

    #[derive(Default)]
    struct Count {
        points: AtomicU64,
        chunks: AtomicU64,
        started: Mutex<Option<StartInfo>>,
    }

    impl Observer for Count {
        fn started(&self, info: &StartInfo) {
            *self.started.lock().unwrap() = Some(info.clone());
        }
        fn point_done(&self, _row: &MapRow) {
            self.points.fetch_add(1, Ordering::SeqCst);
        }
        fn chunk_written(&self, _chunk: usize, _points: usize) {
            self.chunks.fetch_add(1, Ordering::SeqCst);
        }
    }

    fn sweep() -> Sweep {
        let text = r#"{"name": "unit", "model": "models/rigid-ka2400.json",
            "velocity": {"values": [120, 230]}, "a0_ratio": {"values": [1, 2, 3]},
            "duration": 0.4, "transient": 0.2, "chunk_size": 2}"#;
        Sweep::from_json(
            text,
            &Path::new(env!("CARGO_MANIFEST_DIR")).join("../../sweeps"),
        )
        .unwrap()
    }

    /// A run reports every point and chunk; a resume computes nothing and carries the
    /// counts (including the failed point) over from the chunk files' metadata.
    #[test]
    fn run_then_resume_reports_through_the_observer() {
        let out =
            std::env::temp_dir().join(format!("freeplay-sweep-engine-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&out);
        let sweep = sweep();
        let mut options = RunOptions {
            out: out.clone(),
            threads: 2,
            resume: false,
            shard: Shard::default(),
            faults: Faults::parse(
                r#"[{"velocity": 120, "a0_ratio": 3, "mode": "panic"}]"#,
                "test",
                &sweep,
            )
            .unwrap(),
        };
        let count = Count::default();
        let first = run(&sweep, &options, &count).unwrap();
        assert_eq!(count.points.load(Ordering::SeqCst), 6);
        assert_eq!(count.chunks.load(Ordering::SeqCst), 3);
        assert_eq!(first.points_computed, 6);
        assert_eq!(first.failed(), 1);
        assert_eq!(first.counts.total(), 6);
        assert!(first.complete && out.join("_SUCCESS").exists());

        options.resume = true;
        let again = Count::default();
        let second = run(&sweep, &options, &again).unwrap();
        assert_eq!(again.points.load(Ordering::SeqCst), 0);
        assert_eq!(second.points_computed, 0);
        assert_eq!(second.points_skipped, 6);
        assert_eq!(second.counts, first.counts);
        let info = again.started.lock().unwrap().clone().unwrap();
        assert_eq!(info.skipped_chunks, 3);
        assert_eq!(info.skipped_counts, first.counts);

        // Shard 1 of 2 alone after removing its chunk: only chunk 1 is computed again.
        std::fs::remove_file(out.join("map/part-00001.parquet")).unwrap();
        options.shard = Shard::new(1, 2).unwrap();
        let third = run(&sweep, &options, &Silent).unwrap();
        assert_eq!(third.points_computed, 2);
        assert_eq!(third.points_skipped, 0);
        assert!(third.complete);
        std::fs::remove_dir_all(&out).unwrap();
    }

    /// With `"mach": "matched"` each velocity gets its own aerodynamic fit (built once, on
    /// first use, shared by that velocity's points).
    #[test]
    fn matched_mach_fits_per_velocity() {
        let model = std::fs::read_to_string(
            Path::new(env!("CARGO_MANIFEST_DIR")).join("../../sweeps/models/rigid-ka2400.json"),
        )
        .unwrap()
        .replace("\"mach\": 0.0", "\"mach\": \"matched\"");
        assert!(model.contains("matched"));
        let text = format!(
            r#"{{"name": "matched", "model": {model},
                "velocity": {{"values": [120, 140]}}, "a0_ratio": {{"values": [1, 2]}},
                "duration": 0.3, "transient": 0.1}}"#
        );
        let sweep = Sweep::from_json(&text, Path::new(".")).unwrap();
        let aero = Aero::new(&sweep, true).unwrap();
        assert_eq!(aero.family.counts().rational_fits, 0);
        let a = aero.system(0, 0).unwrap();
        let b = aero.system(0, 0).unwrap();
        assert!(Arc::ptr_eq(&a, &b), "one system per velocity");
        let out =
            std::env::temp_dir().join(format!("freeplay-sweep-matched-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&out);
        let options = RunOptions {
            out: out.clone(),
            threads: 2,
            resume: false,
            shard: Shard::default(),
            faults: Default::default(),
        };
        let summary = run(&sweep, &options, &Silent).unwrap();
        assert_eq!(summary.points_computed, 4);
        assert_eq!(summary.failed(), 0, "{}", summary.counts);
        std::fs::remove_dir_all(&out).unwrap();
    }
}
