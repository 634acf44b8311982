//! What a dataset directory holds — chunks done, missing and damaged, rows per class,
//! failed points — and finalizing it (`_SUCCESS` only when every chunk is there).
//!
//! This is what `freeplay sweep --status DIR` prints the morning after a cluster run, and
//! what the dependent job of a SLURM array (`--finalize`) checks. Sharded runs write their
//! chunks independently; nothing but the chunk files themselves records progress, so the
//! status is read from their footers (and, for failed points, their rows).

use std::collections::BTreeSet;
use std::path::Path;

use crate::dataset::scan::{
    boundaries_state, branches_state, scan, tables, write_success, Existing,
};
use crate::dataset::{
    keys, part_path, read_footer, staging_dirs, Branches, Counts, FailedPoint, MapRow, Record,
};
use crate::error::SweepError;
use crate::plan::chunks;
use crate::spec::Sweep;

/// The state of a sweep's output directory.
#[derive(Debug, Clone, PartialEq)]
pub struct DatasetStatus {
    /// Sweep name.
    pub name: String,
    /// Fingerprint of the resolved spec.
    pub fingerprint: String,
    /// Grid points of the whole sweep.
    pub total_points: usize,
    /// Chunks of the whole sweep.
    pub total_chunks: usize,
    /// Chunks whose files (every table) are valid files of this sweep.
    pub done_chunks: Vec<usize>,
    /// Points in those chunks.
    pub done_points: usize,
    /// Chunks with no file in some table.
    pub missing_chunks: Vec<usize>,
    /// Chunks with an unreadable file (and why): recomputed by `--resume`.
    pub damaged_chunks: Vec<(usize, String)>,
    /// Rows per class and failed rows over the done chunks.
    pub counts: Counts,
    /// The failed rows of the done chunks.
    pub failed_points: Vec<FailedPoint>,
    /// Temporary chunk files (`.part-*.tmp`): a write in progress, or left by a killed run.
    pub temporary_files: usize,
    /// Whether `DIR/_SUCCESS` exists.
    pub success: bool,
    /// The branches table of a spec's `continuation` (computed once every chunk is
    /// there; [`Branches::NotExpected`] without one).
    pub branches: Branches,
    /// The boundaries table of a spec's `boundaries` (computed once every chunk is
    /// there; [`Branches::NotExpected`] without any).
    pub boundaries: Branches,
    /// Continuation staging directories (`.continuation-<pid>.tmp/`): a continuation in
    /// progress, or left by a killed run (removed by the next run or `--resume`).
    pub staging_dirs: usize,
}

impl DatasetStatus {
    /// Every chunk is on disk and verified, and every table is there (the branches of a
    /// spec's `continuation`, the curves of its `boundaries`).
    pub fn complete(&self) -> bool {
        self.missing_chunks.is_empty()
            && self.damaged_chunks.is_empty()
            && self.branches.complete()
            && self.boundaries.complete()
    }

    /// Missing and damaged chunks, sorted.
    pub fn incomplete_chunks(&self) -> Vec<usize> {
        let mut all: BTreeSet<usize> = self.missing_chunks.iter().copied().collect();
        all.extend(self.damaged_chunks.iter().map(|(c, _)| *c));
        all.into_iter().collect()
    }

    /// The shards `K` of `K/shards` (array task ids of a `shards`-task SLURM array) that
    /// own an incomplete chunk: the tasks to resubmit.
    pub fn incomplete_shards(&self, shards: usize) -> Vec<usize> {
        let shards = shards.max(1);
        let set: BTreeSet<usize> = self
            .incomplete_chunks()
            .iter()
            .map(|c| c % shards)
            .collect();
        set.into_iter().collect()
    }

    /// As JSON (the CLI's `--json`); `branches` only for a spec with a `continuation`,
    /// `boundaries` only for one with `boundaries`,
    /// `staging_dirs` only when there are some.
    pub fn to_json(&self) -> serde_json::Value {
        let mut v = serde_json::json!({
            "name": self.name,
            "fingerprint": self.fingerprint,
            "total_points": self.total_points,
            "done_points": self.done_points,
            "total_chunks": self.total_chunks,
            "done_chunks": self.done_chunks.len(),
            "missing_chunks": self.missing_chunks,
            "damaged_chunks": self.damaged_chunks.iter()
                .map(|(c, why)| serde_json::json!({"chunk": c, "reason": why}))
                .collect::<Vec<_>>(),
            "counts": self.counts.to_json(),
            "failed_points": self.failed_points.iter()
                .map(|f| serde_json::json!({
                    "velocity": f.velocity,
                    "a0_ratio": f.a0_ratio,
                    "branch": f.branch,
                    "error": f.error,
                }))
                .collect::<Vec<_>>(),
            "temporary_files": self.temporary_files,
            "complete": self.complete(),
            "success": self.success,
        });
        for (key, table) in [
            ("branches", &self.branches),
            ("boundaries", &self.boundaries),
        ] {
            let state = match table {
                Branches::NotExpected => None,
                Branches::Present(n) => Some(serde_json::json!({"state": "present", "files": n})),
                Branches::Missing => Some(serde_json::json!({"state": "missing"})),
                Branches::Damaged(why) => {
                    Some(serde_json::json!({"state": "damaged", "reason": why}))
                }
            };
            if let Some(b) = state {
                v[key] = b;
            }
        }
        if self.staging_dirs > 0 {
            v["staging_dirs"] = self.staging_dirs.into();
        }
        v
    }
}

/// Inspect `out` as the dataset of `sweep`: every part file verified (identity and
/// content, [`crate::dataset::verify_part`]); writes nothing.
///
/// Errors: [`SweepError::ForeignChunks`] when `out` holds chunks of another sweep.
pub fn inspect(out: &Path, sweep: &Sweep) -> Result<DatasetStatus, SweepError> {
    let all = chunks(sweep);
    let tables = tables(sweep);
    let mut found = Vec::new();
    for table in tables {
        found.push(scan(out, table, sweep, &all)?);
    }
    let mut status = DatasetStatus {
        name: sweep.spec.name.clone(),
        fingerprint: sweep.fingerprint.clone(),
        total_points: all.iter().map(|c| c.points()).sum(),
        total_chunks: all.len(),
        done_chunks: Vec::new(),
        done_points: 0,
        missing_chunks: Vec::new(),
        damaged_chunks: Vec::new(),
        counts: Counts::default(),
        failed_points: Vec::new(),
        temporary_files: 0,
        success: out.join("_SUCCESS").exists(),
        branches: branches_state(out, sweep)?,
        boundaries: boundaries_state(out, sweep)?,
        staging_dirs: staging_dirs(out).len(),
    };
    for chunk in &all {
        let mut damaged = None;
        let mut missing = false;
        for table in &found {
            match table.get(&chunk.index) {
                None => missing = true,
                Some(Existing::Damaged(why)) => damaged = damaged.or(Some(why.clone())),
                Some(Existing::Valid(_)) => {}
            }
        }
        if let Some(why) = damaged {
            status.damaged_chunks.push((chunk.index, why));
        } else if missing {
            status.missing_chunks.push(chunk.index);
        } else {
            let Some(Existing::Valid(verified)) = found[0].get(&chunk.index) else {
                unreachable!("the map table's chunk was checked above");
            };
            status.done_chunks.push(chunk.index);
            status.done_points += chunk.points();
            status.counts.merge(&verified.counts);
            status.failed_points.extend(verified.failed.iter().cloned());
        }
    }
    for table in tables {
        if let Ok(entries) = std::fs::read_dir(out.join(table)) {
            status.temporary_files += entries
                .flatten()
                .filter(|e| {
                    let name = e.file_name().to_string_lossy().into_owned();
                    name.starts_with(".part-") && name.ends_with(".tmp")
                })
                .count();
        }
    }
    Ok(status)
}

/// Inspect `out` and write `DIR/_SUCCESS` when every chunk is there; when some are not,
/// remove a stale `_SUCCESS` (a dataset is never marked complete while chunks are
/// missing). The returned status tells which chunks are missing.
pub fn finalize(out: &Path, sweep: &Sweep) -> Result<DatasetStatus, SweepError> {
    let mut status = inspect(out, sweep)?;
    let success = out.join("_SUCCESS");
    if status.complete() {
        write_success(out, sweep, status.total_points, status.total_chunks)?;
        status.success = true;
    } else if status.success {
        std::fs::remove_file(&success)
            .map_err(|e| SweepError::io(format!("removing {}", success.display()), e))?;
        status.success = false;
    }
    Ok(status)
}

/// The sweep of the dataset directory `dir` when no spec is given (`--status DIR`,
/// `--finalize --out DIR`): [`sweep_of_dataset`], else, before the first chunk, the spec
/// frozen by `--emit-sbatch` into `DIR/slurm/spec.json`.
///
/// Errors (bad input): [`SweepError::NotADirectory`]; the chunks' error, or
/// [`SweepError::NoSweep`] with both when the frozen spec does not load either.
pub fn sweep_of_dir(dir: &Path) -> Result<Sweep, SweepError> {
    if !dir.is_dir() {
        return Err(SweepError::NotADirectory(dir.to_path_buf()));
    }
    let frozen = dir.join("slurm/spec.json");
    match sweep_of_dataset(dir) {
        Ok(sweep) => Ok(sweep),
        Err(e) if frozen.is_file() => Sweep::load(&frozen).map_err(|f| SweepError::NoSweep {
            dataset: Box::new(e),
            frozen: Box::new(f),
        }),
        Err(e) => Err(e),
    }
}

/// The sweep whose chunks are in `out`, from the resolved spec stored in the footer of its
/// lowest-numbered readable map chunk (the spec's model is inline there, so no other file
/// is needed).
///
/// Errors: [`SweepError::NoChunks`] when `out` has no readable chunk, or when the stored spec
/// no longer resolves to the stored fingerprint (written by another version).
pub fn sweep_of_dataset(out: &Path) -> Result<Sweep, SweepError> {
    let parts = crate::dataset::part_numbers(out, MapRow::TABLE)?;
    for n in parts {
        let path = part_path(out, MapRow::TABLE, n);
        let Ok((kv, _)) = read_footer(&path) else {
            continue;
        };
        let (Some(spec), Some(fingerprint)) = (kv.get(keys::SPEC), kv.get(keys::FINGERPRINT))
        else {
            continue;
        };
        let sweep = Sweep::from_json(spec, out).map_err(|e| SweepError::NotADataset {
            path: out.to_path_buf(),
            problem: format!(
                "the spec stored in {} does not resolve ({e})",
                path.display()
            ),
        })?;
        if &sweep.fingerprint != fingerprint {
            return Err(SweepError::NotADataset {
                path: out.to_path_buf(),
                problem: format!(
                    "the spec stored in {} resolves to fingerprint {} ≠ its {fingerprint} \
                     (written by freeplay {}); pass the spec file",
                    path.display(),
                    sweep.fingerprint,
                    kv.get(keys::VERSION).map_or("?", String::as_str)
                ),
            });
        }
        return Ok(sweep);
    }
    Err(SweepError::NoChunks(out.to_path_buf()))
}

/// Check, before a dataset's rows are read for drawing, that what is there is sound:
/// when the map's chunks name their sweep, every chunk file is verified
/// ([`crate::dataset::verify_part`]) and a damaged one (another chunk's rows, duplicate
/// rows, counts that disagree, …) or one of another sweep is refused; missing chunks are
/// allowed (a partial map), and the branches of a spec's `continuation` must be of its
/// model. A directory whose chunks name no sweep is left to the reader.
///
/// Errors: [`SweepError::NotADataset`] naming the damaged chunk and why.
pub fn check_readable(dir: &Path) -> Result<(), SweepError> {
    let Ok(sweep) = sweep_of_dataset(dir) else {
        return Ok(());
    };
    let status = inspect(dir, &sweep)?;
    if let Some((c, why)) = status.damaged_chunks.first() {
        return Err(SweepError::NotADataset {
            path: dir.to_path_buf(),
            problem: format!(
                "chunk {c} is damaged ({why}); freeplay sweep --resume --out {} computes it again",
                dir.display()
            ),
        });
    }
    if let Branches::Damaged(why) = &status.branches {
        return Err(SweepError::NotADataset {
            path: dir.to_path_buf(),
            problem: why.clone(),
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::{run, RunOptions, Silent};
    use crate::plan::Shard;

    fn sweep() -> Sweep {
        let model = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../sweeps/models/rigid-ka2400.json"
        );
        let text = format!(
            r#"{{"name": "status", "model": {model:?}, "velocity": {{"values": [100, 240, 250]}},
               "a0_ratio": {{"values": [1, 2]}}, "duration": 0.2, "transient": 0.1,
               "chunk_size": 2}}"#
        );
        Sweep::from_json(&text, Path::new(".")).unwrap()
    }

    /// A dataset directory's sweep: refused when it is no directory; before the first
    /// chunk the frozen spec, whose failure is reported beside the chunks'.
    #[test]
    fn the_sweep_of_a_directory() {
        let dir =
            std::env::temp_dir().join(format!("freeplay-sweep-of-dir-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let e = sweep_of_dir(&dir).unwrap_err();
        assert!(matches!(e, SweepError::NotADirectory(_)), "{e}");
        std::fs::create_dir_all(dir.join("slurm")).unwrap();
        assert!(matches!(sweep_of_dir(&dir), Err(SweepError::NoChunks(_))));
        std::fs::write(dir.join("slurm/spec.json"), "{").unwrap();
        let e = sweep_of_dir(&dir).unwrap_err();
        assert!(
            matches!(e, SweepError::NoSweep { .. }) && e.is_input(),
            "{e}"
        );
        let given = sweep();
        let frozen = serde_json::to_string_pretty(&given.spec).unwrap();
        std::fs::write(dir.join("slurm/spec.json"), frozen).unwrap();
        assert_eq!(sweep_of_dir(&dir).unwrap().fingerprint, given.fingerprint);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// The point (240, 2) fails (an injected integration error).
    fn faults(sweep: &Sweep) -> crate::Faults {
        crate::Faults::parse(
            r#"[{"velocity": 240, "a0_ratio": 2, "mode": "error"}]"#,
            "test",
            sweep,
        )
        .unwrap()
    }

    /// Run all of `sweep` into `out` on one thread with `faults`.
    fn run_whole(sweep: &Sweep, out: &Path, faults: crate::Faults) {
        let options = RunOptions {
            out: out.to_path_buf(),
            threads: 1,
            resume: false,
            shard: Shard::default(),
            faults,
        };
        run(sweep, &options, &Silent).unwrap();
    }

    fn dir(name: &str) -> std::path::PathBuf {
        let d = std::env::temp_dir().join(format!("freeplay-status-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        d
    }

    #[test]
    fn the_status_follows_the_shards_and_finalize_waits_for_all() {
        let sweep = sweep();
        let out = dir("shards");
        let empty = inspect(&out, &sweep).unwrap();
        assert_eq!((empty.total_chunks, empty.total_points), (3, 6));
        assert_eq!(empty.missing_chunks, vec![0, 1, 2]);
        assert!(!empty.complete());
        assert!(
            sweep_of_dataset(&out).is_err(),
            "no chunk: the spec is unknown"
        );
        // Shard 1/2 only: chunk 1 (velocity 240, with the injected failure).
        let options = RunOptions {
            out: out.clone(),
            threads: 1,
            resume: false,
            shard: Shard::new(1, 2).unwrap(),
            faults: faults(&sweep),
        };
        run(&sweep, &options, &Silent).unwrap();
        let half = finalize(&out, &sweep).unwrap();
        assert_eq!(half.done_chunks, vec![1]);
        assert_eq!(half.missing_chunks, vec![0, 2]);
        assert_eq!(half.incomplete_shards(2), vec![0]);
        assert_eq!(half.done_points, 2);
        assert_eq!(half.counts.failed, 1);
        assert_eq!(half.failed_points.len(), 1);
        assert_eq!(
            (
                half.failed_points[0].velocity,
                half.failed_points[0].a0_ratio
            ),
            (240.0, 2.0)
        );
        assert!(!half.success && !out.join("_SUCCESS").exists());
        // The spec read back from the footer is the same sweep.
        assert_eq!(
            sweep_of_dataset(&out).unwrap().fingerprint,
            sweep.fingerprint
        );
        // A stale _SUCCESS is removed by finalize while chunks are missing.
        std::fs::write(out.join("_SUCCESS"), "{}").unwrap();
        assert!(!finalize(&out, &sweep).unwrap().success);
        assert!(!out.join("_SUCCESS").exists());
        // A damaged chunk is reported as such.
        std::fs::write(part_path(&out, "map", 2), b"not parquet").unwrap();
        let damaged = inspect(&out, &sweep).unwrap();
        assert_eq!(damaged.missing_chunks, vec![0]);
        assert_eq!(damaged.damaged_chunks.len(), 1);
        assert_eq!(damaged.incomplete_chunks(), vec![0, 2]);
        // The other shard, resumed: complete, and finalize writes _SUCCESS.
        let options = RunOptions {
            resume: true,
            shard: Shard::new(0, 2).unwrap(),
            ..options
        };
        run(&sweep, &options, &Silent).unwrap();
        let done = finalize(&out, &sweep).unwrap();
        assert!(done.complete() && done.success && out.join("_SUCCESS").exists());
        assert_eq!(done.done_points, 6);
        assert_eq!(done.counts.total(), 6);
        assert_eq!(done.temporary_files, 0);
        std::fs::remove_dir_all(&out).unwrap();
    }

    /// A chunk rewritten with fewer rows than its points, under the
    /// original key–value metadata (counts included), is damaged: `--status` does not count
    /// it done and `--finalize` writes no `_SUCCESS`.
    #[test]
    fn status_counts_rows_in_the_footer_not_the_metadata() {
        let sweep = sweep();
        let out = dir("rows");
        run_whole(&sweep, &out, faults(&sweep));
        assert!(finalize(&out, &sweep).unwrap().complete());
        std::fs::remove_file(out.join("_SUCCESS")).unwrap();
        let path = part_path(&out, "map", 0);
        let (kv, rows) = crate::dataset::read_footer(&path).unwrap();
        assert_eq!(rows, 2);
        let metadata: Vec<(String, String)> = kv.into_iter().collect();
        let row = MapRow::failed(100.0, 1.0, Vec::new());
        crate::dataset::write_file(&path, &[row], &Default::default(), &metadata).unwrap();
        let status = finalize(&out, &sweep).unwrap();
        assert_eq!(
            status.damaged_chunks.len(),
            1,
            "{:?}",
            status.damaged_chunks
        );
        assert!(
            status.damaged_chunks[0].1.contains("1 rows"),
            "{:?}",
            status.damaged_chunks
        );
        assert_eq!(status.done_points, 4);
        assert!(!status.complete() && !out.join("_SUCCESS").exists());
        std::fs::remove_dir_all(&out).unwrap();
    }

    /// A flap model's map chunk written before the `amplitude_ratio_<dof>` columns (the
    /// same rows and metadata without them, as session 10's datasets are) still verifies:
    /// `--finalize` completes, while a chunk missing another column is damaged.
    #[test]
    fn a_flap_chunk_without_the_amplitude_columns_stays_valid() {
        let model = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../sweeps/models/conner-1997.json"
        );
        let text = format!(
            r#"{{"name": "flap-status", "model": {model:?}, "velocity": {{"values": [12, 16]}},
               "a0_ratio": {{"values": [2]}}, "duration": 0.5, "transient": 0.25,
               "chunk_size": 1}}"#
        );
        let sweep = Sweep::from_json(&text, Path::new(".")).unwrap();
        assert_eq!(sweep.amplitude_dofs(), ["flap"]);
        let out = dir("flap-columns");
        run_whole(&sweep, &out, crate::Faults::default());
        std::fs::remove_file(out.join("_SUCCESS")).unwrap();
        let path = part_path(&out, "map", 0);
        let (kv, _) = crate::dataset::read_footer(&path).unwrap();
        let metadata: Vec<(String, String)> = kv.into_iter().collect();
        let mut rows = crate::dataset::read_file::<MapRow>(&path).unwrap().rows;
        assert_eq!(rows[0].amplitude_ratios.len(), 1);
        rows[0].amplitude_ratios.clear();
        crate::dataset::write_file(&path, &rows, &Default::default(), &metadata).unwrap();
        assert!(finalize(&out, &sweep).unwrap().complete());
        // Without the flap's column and with a stray one: not this sweep's schema.
        std::fs::remove_file(out.join("_SUCCESS")).unwrap();
        let stray = crate::dataset::Shape {
            amplitude_dofs: vec!["pitch".into()],
            ..Default::default()
        };
        rows[0].amplitude_ratios = vec![Some(1.0)];
        crate::dataset::write_file(&path, &rows, &stray, &metadata).unwrap();
        let status = finalize(&out, &sweep).unwrap();
        assert_eq!(
            status.damaged_chunks.len(),
            1,
            "{:?}",
            status.damaged_chunks
        );
        std::fs::remove_dir_all(&out).unwrap();
    }

    /// A bifurcation dataset has two tables: a chunk whose map file is there but whose
    /// bifurcation file is not is missing, and finalize waits for it.
    #[test]
    fn a_bifurcation_chunk_needs_both_tables() {
        let model = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../sweeps/models/rigid-ka2400.json"
        );
        let text = format!(
            r#"{{"name": "status-bif", "model": {model:?}, "kind": "bifurcation",
               "velocity": {{"values": [170, 180]}}, "a0_ratio": {{"values": [2]}},
               "duration": 0.4, "transient": 0.2, "chunk_size": 1}}"#
        );
        let sweep = Sweep::from_json(&text, Path::new(".")).unwrap();
        let out = dir("bifurcation");
        run_whole(&sweep, &out, crate::Faults::default());
        let full = inspect(&out, &sweep).unwrap();
        assert!(full.complete() && full.success, "{full:?}");
        assert_eq!(full.total_chunks, 2);
        std::fs::remove_file(part_path(&out, "bifurcation", 1)).unwrap();
        let half = finalize(&out, &sweep).unwrap();
        assert_eq!(half.missing_chunks, vec![1]);
        assert_eq!(half.done_chunks, vec![0]);
        assert!(!half.success && !out.join("_SUCCESS").exists());
        std::fs::remove_dir_all(&out).unwrap();
    }
}
