//! What a dataset directory already holds, for a resume, `--status` and `--finalize`:
//! the part files of this sweep (valid or damaged), the `_SUCCESS` marker, temporary files
//! left by killed runs, and the per-shard lock.

use std::collections::BTreeMap;
use std::path::Path;

use super::bifurcation::BifurcationRow;
use super::file::{is_stale_temp, read_footer, write_atomic};
use super::keys;
use super::map::{Counts, MapRow};
use super::table::{part_number, temp_part_number, Record};
use crate::error::SweepError;
use crate::plan::{Chunk, Shard};
use crate::spec::{Kind, Sweep};

/// An existing part file: its counts when readable and of this sweep.
pub(crate) enum Existing {
    Valid(Counts),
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

/// Scan `DIR/<table>/` for part files; any of another sweep is an input error.
pub(crate) fn scan(
    dir: &Path,
    table: &str,
    sweep: &Sweep,
    all: &[Chunk],
) -> Result<BTreeMap<usize, Existing>, SweepError> {
    let chunk_count = all.len();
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
        let foreign = |why: String| {
            SweepError::Input(format!(
                "{} holds chunks of another sweep ({}: {why}); use another --out or remove it",
                dir.display(),
                file.display()
            ))
        };
        match read_footer(&file) {
            Ok((kv, rows)) => {
                let fp = kv.get(keys::FINGERPRINT).map(String::as_str);
                if fp != Some(sweep.fingerprint.as_str()) {
                    return Err(foreign(format!(
                        "spec fingerprint {} ≠ {}",
                        fp.unwrap_or("none"),
                        sweep.fingerprint
                    )));
                }
                if n >= chunk_count {
                    return Err(foreign(format!(
                        "chunk {n} beyond the sweep's {chunk_count}"
                    )));
                }
                let counts = kv.get(keys::COUNTS).and_then(|c| Counts::from_json(c));
                // The rows actually in the file (its row groups), not only what the
                // writer's metadata claims: a map chunk has one row per point.
                let points = all[n].points() as i64;
                let state = match counts {
                    None => Existing::Damaged("no counts in its metadata".into()),
                    Some(_) if table == MapRow::TABLE && rows != points => Existing::Damaged(
                        format!("{rows} rows in its row groups, the chunk has {points} points"),
                    ),
                    Some(c) if table == MapRow::TABLE && c.total() as i64 != rows => {
                        Existing::Damaged(format!(
                            "its metadata counts {} rows, its row groups hold {rows}",
                            c.total()
                        ))
                    }
                    Some(c) => Existing::Valid(c),
                };
                found.insert(n, state);
            }
            Err(e) => {
                found.insert(n, Existing::Damaged(e.to_string()));
            }
        }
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
