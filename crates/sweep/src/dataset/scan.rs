//! What a dataset directory already holds, for a resume, `--status` and `--finalize`:
//! the part files of this sweep (valid or damaged), the `_SUCCESS` marker, temporary files
//! left by killed runs, and the per-shard lock.

use std::collections::BTreeMap;
use std::path::Path;

use super::bifurcation::BifurcationRow;
use super::boundaries::BoundaryRow;
use super::branches::BranchRow;
use super::file::{is_stale_temp, process_alive, write_atomic};
use super::map::MapRow;
use super::table::{part_number, temp_part_number, Record};
use super::verify::{verify_boundary, verify_branch, verify_part, Verified};
use crate::error::SweepError;
use crate::plan::{Chunk, Shard};
use crate::spec::{Kind, Sweep};

/// An existing part file: what [`verify_part`] found.
pub(crate) enum Existing {
    Valid(Verified),
    Damaged(String),
}

/// The tables of a sweep's dataset, the map table first.
pub(crate) fn tables(sweep: &Sweep) -> &'static [&'static str] {
    if sweep.spec.kind == Kind::Bifurcation {
        &[MapRow::TABLE, BifurcationRow::TABLE]
    } else {
        &[MapRow::TABLE]
    }
}

/// Scan `DIR/<table>/` for part files, each verified ([`verify_part`]: identity and
/// content); any of another sweep is an input error.
pub(crate) fn scan(
    dir: &Path,
    table: &str,
    sweep: &Sweep,
    all: &[Chunk],
) -> Result<BTreeMap<usize, Existing>, SweepError> {
    let mut found = BTreeMap::new();
    let path = dir.join(table);
    let entries = match std::fs::read_dir(&path) {
        Ok(e) => e,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(found),
        Err(e) => return Err(SweepError::io(format!("reading {}", path.display()), e)),
    };
    for entry in entries {
        let entry = entry.map_err(|e| SweepError::io(format!("reading {}", path.display()), e))?;
        let name = entry.file_name().to_string_lossy().into_owned();
        let Some(n) = part_number(&name) else {
            continue;
        };
        let file = entry.path();
        let state = match verify_part(&file, table, n, sweep, all)? {
            Ok(verified) => Existing::Valid(verified),
            Err(why) => Existing::Damaged(why),
        };
        found.insert(n, state);
    }
    Ok(found)
}

/// Write `DIR/_SUCCESS` (JSON: name, fingerprint, version, chunks, points) atomically,
/// unless a valid one for this sweep is already there (then nothing is written, so a
/// complete dataset on read-only storage can be resumed or finalized).
pub(crate) fn write_success(
    out: &Path,
    sweep: &Sweep,
    points: usize,
    chunks: usize,
) -> Result<(), SweepError> {
    let summary = serde_json::json!({
        "name": sweep.spec.name,
        "fingerprint": sweep.fingerprint,
        "version": env!("CARGO_PKG_VERSION"),
        "chunks": chunks,
        "points": points,
    });
    let path = out.join("_SUCCESS");
    let present = std::fs::read_to_string(&path)
        .ok()
        .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok());
    if present.is_some_and(|p| {
        ["name", "fingerprint", "chunks", "points"]
            .iter()
            .all(|k| p.get(k) == summary.get(k))
    }) {
        return Ok(());
    }
    write_atomic(&path, &format!("{summary}\n"))
}

/// Remove from `DIR/<table>/` the temporary files of `shard`'s chunks (complete or not)
/// left by processes that no longer run; never those of a live writer (another shard's
/// chunks are not touched: their writer may run on another node).
pub(crate) fn remove_stale_temps(dir: &Path, shard: &Shard) {
    if let Ok(entries) = std::fs::read_dir(dir) {
        for entry in entries.flatten() {
            let name = entry.file_name().to_string_lossy().into_owned();
            if is_stale_temp(&name) && temp_part_number(&name).is_some_and(|c| shard.owns(c)) {
                let _ = std::fs::remove_file(entry.path());
            }
        }
    }
}

/// The advisory lock of one shard of one output directory, held while the process runs
/// (`flock` on `DIR/.lock-shard-K-of-N`; the kernel releases it when the process exits,
/// however it exits, so a stale lock file is never a problem).
pub(crate) struct ShardLock {
    _file: std::fs::File,
}

/// Take `shard`'s lock in `out`, or fail with [`SweepError::Busy`] when another process
/// holds it.
pub(crate) fn lock_shard(out: &Path, shard: &Shard) -> Result<ShardLock, SweepError> {
    use std::os::fd::AsRawFd;
    let path = out.join(format!(".lock-shard-{}-of-{}", shard.index, shard.count));
    let file = std::fs::OpenOptions::new()
        .create(true)
        .truncate(false)
        .write(true)
        .open(&path)
        .map_err(|e| SweepError::io(format!("opening {}", path.display()), e))?;
    // SAFETY: flock on a file descriptor we own for the lifetime of `file`.
    let r = unsafe { libc::flock(file.as_raw_fd(), libc::LOCK_EX | libc::LOCK_NB) };
    if r != 0 {
        let e = std::io::Error::last_os_error();
        if e.raw_os_error() == Some(libc::EWOULDBLOCK) {
            return Err(SweepError::Busy(format!(
                "another process is computing shard {shard} of {} (it holds {}); wait for it to finish, or use another --out or --shard",
                out.display(),
                path.display()
            )));
        }
        return Err(SweepError::io(format!("locking {}", path.display()), e));
    }
    Ok(ShardLock { _file: file })
}

/// A table computed after the map: the branches of a sweep with a `continuation`, or the
/// boundaries of one with `boundaries`; moved into `DIR/branches/` (`DIR/boundaries/`) in
/// one rename once every chunk is there, so it is all there or absent.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Branches {
    /// The spec has no `continuation` (`boundaries`): no such table.
    NotExpected,
    /// Its part files, every one verified.
    Present(usize),
    /// No part file yet.
    Missing,
    /// A part file that does not verify (and why).
    Damaged(String),
}

impl Branches {
    /// Whether the table needs nothing more (absent from the spec, or present).
    pub fn complete(&self) -> bool {
        matches!(self, Branches::NotExpected | Branches::Present(_))
    }
}

/// The state of `DIR/branches/` for `sweep`: every part file verified by its identity and
/// content ([`verify_branch`](super::verify_branch)) against the sweep's model.
pub fn branches_state(out: &Path, sweep: &Sweep) -> Result<Branches, SweepError> {
    if sweep.spec.continuation.is_none() {
        return Ok(Branches::NotExpected);
    }
    let numbers = super::table::part_numbers(out, BranchRow::TABLE)?;
    if numbers.is_empty() {
        return Ok(Branches::Missing);
    }
    let model: serde_json::Value =
        serde_json::from_str(&sweep.model_json).map_err(SweepError::StoredModel)?;
    for &n in &numbers {
        let path = super::table::part_path(out, BranchRow::TABLE, n);
        if let Err(why) = verify_branch(&path, n, Some(&model)) {
            return Ok(Branches::Damaged(why));
        }
    }
    Ok(Branches::Present(numbers.len()))
}

/// The state of `DIR/boundaries/` for `sweep`: one part file per entry of its
/// `boundaries`, curve `i` of entry `i`, each verified against the entry and the sweep's
/// model ([`verify_boundary`](super::verify_boundary)).
pub fn boundaries_state(out: &Path, sweep: &Sweep) -> Result<Branches, SweepError> {
    let entries = &sweep.spec.boundaries;
    if entries.is_empty() {
        return Ok(Branches::NotExpected);
    }
    let numbers = super::table::part_numbers(out, BoundaryRow::TABLE)?;
    if numbers.is_empty() {
        return Ok(Branches::Missing);
    }
    let model: serde_json::Value =
        serde_json::from_str(&sweep.model_json).map_err(SweepError::StoredModel)?;
    let expected: Vec<usize> = (0..entries.len()).collect();
    if numbers != expected {
        return Ok(Branches::Damaged(format!(
            "{}: curves {numbers:?}, the spec's boundaries are curves 0..{}",
            out.join(BoundaryRow::TABLE).display(),
            entries.len()
        )));
    }
    for (n, entry) in entries.iter().enumerate() {
        let path = super::table::part_path(out, BoundaryRow::TABLE, n);
        if let Err(why) = verify_boundary(&path, n, &entry.bifurcation, &entry.parameter, &model) {
            return Ok(Branches::Damaged(why));
        }
    }
    Ok(Branches::Present(numbers.len()))
}

/// Compute the table `name` of `out` (the branches, the boundaries) into this process's
/// staging directory ([`staging_dir`]) with `compute` and move it into `out/name` in one
/// rename, so that a dataset holds all of it or none. `state` is the table's: present,
/// nothing is done (`Ok(None)`); damaged, `damaged(why)` is told and the table removed
/// first. The staging directory is removed in any case.
pub fn stage_table<T>(
    out: &Path,
    name: &str,
    state: Branches,
    damaged: impl FnOnce(&str),
    compute: impl FnOnce(&Path) -> Result<T, SweepError>,
) -> Result<Option<T>, SweepError> {
    let target = out.join(name);
    match state {
        Branches::Present(_) => return Ok(None),
        Branches::Damaged(why) => {
            damaged(&why);
            std::fs::remove_dir_all(&target).map_err(|e| {
                SweepError::io(format!("removing the damaged {}", target.display()), e)
            })?;
        }
        Branches::Missing | Branches::NotExpected => {}
    }
    remove_stale_staging(out);
    let tmp = staging_dir(out);
    let _ = std::fs::remove_dir_all(&tmp);
    let result = (|| -> Result<T, SweepError> {
        let value = compute(&tmp)?;
        if target.exists() {
            // An empty table directory (no part files): replaced.
            std::fs::remove_dir(&target).map_err(|e| {
                SweepError::io(format!("removing the empty {}", target.display()), e)
            })?;
        }
        std::fs::rename(tmp.join(name), &target)
            .map_err(|e| SweepError::io(format!("moving the {name} to {}", target.display()), e))?;
        Ok(value)
    })();
    let _ = std::fs::remove_dir_all(&tmp);
    result.map(Some)
}

/// The staging directory of this process's continuation, `DIR/.continuation-<pid>.tmp/`
/// (its `branches/` is renamed to `DIR/branches/` when every branch is written).
pub fn staging_dir(out: &Path) -> std::path::PathBuf {
    out.join(format!(".continuation-{}.tmp", std::process::id()))
}

/// The continuation staging directories in `out` and whether each is stale (its process
/// no longer runs).
pub fn staging_dirs(out: &Path) -> Vec<(std::path::PathBuf, bool)> {
    let Ok(entries) = std::fs::read_dir(out) else {
        return Vec::new();
    };
    let mut found: Vec<_> = entries
        .flatten()
        .filter_map(|e| {
            let name = e.file_name().to_string_lossy().into_owned();
            let pid: u32 = name
                .strip_prefix(".continuation-")?
                .strip_suffix(".tmp")?
                .parse()
                .ok()?;
            let stale = pid != std::process::id() && !process_alive(pid);
            Some((e.path(), stale))
        })
        .collect();
    found.sort();
    found
}

/// Remove the stale continuation staging directories of `out` (left by a killed run);
/// never one of a live process. Returns how many were removed.
pub fn remove_stale_staging(out: &Path) -> usize {
    staging_dirs(out)
        .into_iter()
        .filter(|(path, stale)| *stale && std::fs::remove_dir_all(path).is_ok())
        .count()
}
