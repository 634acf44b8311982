//! `freeplay.sweep(spec, out=DIR, ...)`: the engine of `freeplay sweep` run from Python:
//! the same dataset, the work on rayon threads while the calling thread (GIL released
//! between polls) reports progress and listens for Ctrl-C.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Duration;

use freeplay_sweep::dataset::{Counts, MapRow};
use freeplay_sweep::{Observer, RunOptions, Shard, StartInfo, Summary, Sweep, SweepError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::error::Error;
use crate::guard::{compute, panic_text};

/// A sweep error: bad input (with the spec field's path when one is named) or a runtime
/// failure.
fn sweep_error(e: SweepError) -> Error {
    if !e.is_input() {
        return Error::Runtime(e.to_string());
    }
    let mut source: &SweepError = &e;
    while let SweepError::InFile { source: inner, .. } = source {
        source = inner;
    }
    let path = match source {
        SweepError::Field(f) => Some(f.path.as_str()),
        _ => None,
    };
    Error::input(path, e.to_string())
}

/// What the engine thread tells the polling thread.
#[derive(Default)]
struct Shared {
    total: AtomicUsize,
    done: AtomicUsize,
    chunks: AtomicUsize,
    counts: Mutex<Counts>,
    messages: Mutex<Vec<String>>,
    cancel: AtomicBool,
}

impl Observer for Shared {
    fn started(&self, info: &StartInfo) {
        self.total.store(info.points_to_compute, Ordering::SeqCst);
        *self.counts.lock().unwrap() = info.skipped_counts.clone();
        self.messages.lock().unwrap().push(format!(
            "sweep {}: {} points in {} chunks; {} chunks on disk ({} points skipped); computing {} points on {} thread(s)",
            info.name,
            info.total_points,
            info.total_chunks,
            info.skipped_chunks,
            info.skipped_points,
            info.points_to_compute,
            info.threads
        ));
    }

    fn point_done(&self, row: &MapRow) {
        self.counts.lock().unwrap().add(row);
        self.done.fetch_add(1, Ordering::SeqCst);
    }

    fn chunk_written(&self, _chunk: usize, _points: usize) {
        self.chunks.fetch_add(1, Ordering::SeqCst);
    }

    fn warning(&self, message: &str) {
        self.messages
            .lock()
            .unwrap()
            .push(format!("warning: {message}"));
    }

    fn cancelled(&self) -> bool {
        self.cancel.load(Ordering::SeqCst)
    }
}

/// Call `progress(done, total, chunks, counts, messages)` with what is new.
fn report(progress: &Bound<'_, PyAny>, shared: &Shared) -> PyResult<()> {
    let messages = std::mem::take(&mut *shared.messages.lock().unwrap());
    let counts = shared.counts.lock().unwrap().to_string();
    progress.call1((
        shared.done.load(Ordering::SeqCst),
        shared.total.load(Ordering::SeqCst),
        shared.chunks.load(Ordering::SeqCst),
        counts,
        messages,
    ))?;
    Ok(())
}

/// Run `sweep` into `options.out` on a worker thread; poll every 100 ms with the GIL for
/// Ctrl-C (and an exception of `progress`), which stops the workers after their current
/// tasks: the finished chunks are kept and the exception is raised.
fn run_polled(
    py: Python<'_>,
    sweep: &Sweep,
    options: &RunOptions,
    progress: Option<&Bound<'_, PyAny>>,
) -> PyResult<Summary> {
    let shared = Shared::default();
    let finished = AtomicBool::new(false);
    std::thread::scope(|scope| {
        let worker = scope.spawn(|| {
            let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                freeplay_sweep::run(sweep, options, &shared)
            }));
            finished.store(true, Ordering::SeqCst);
            result
        });
        let mut interrupt = None;
        loop {
            py.detach(|| {
                for _ in 0..10 {
                    if finished.load(Ordering::SeqCst) {
                        break;
                    }
                    std::thread::sleep(Duration::from_millis(10));
                }
            });
            let polled = py
                .check_signals()
                .and_then(|()| progress.map_or(Ok(()), |p| report(p, &shared)));
            if let Err(e) = polled {
                shared.cancel.store(true, Ordering::SeqCst);
                interrupt = Some(e);
            }
            if interrupt.is_some() || finished.load(Ordering::SeqCst) {
                break;
            }
        }
        let result = py.detach(|| worker.join().expect("the sweep thread catches panics"));
        if let Some(e) = interrupt {
            return Err(e);
        }
        match result {
            Ok(r) => r.map_err(|e| sweep_error(e).into_pyerr(py)),
            Err(payload) => Err(Error::Internal(panic_text(payload.as_ref())).into_pyerr(py)),
        }
    })
}

/// Run the sweep of `spec_path` (a file; its model path relative to it) or `spec_json`
/// (its model path relative to the working directory) into `out` (default
/// `results/<name>`), as `freeplay sweep SPEC --out DIR [--threads N] [--resume]
/// [--shard K/N]` does; `progress(done, total, chunks, counts, messages)` is called about
/// every 100 ms. Returns a dict of the run (out, points computed and skipped, complete,
/// success, failed).
#[pyfunction]
#[pyo3(signature = (spec_path=None, spec_json=None, out=None, threads=None, resume=false, shard=None, progress=None))]
#[allow(clippy::too_many_arguments)]
pub fn sweep<'py>(
    py: Python<'py>,
    spec_path: Option<PathBuf>,
    spec_json: Option<String>,
    out: Option<PathBuf>,
    threads: Option<usize>,
    resume: bool,
    shard: Option<String>,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let (sweep, options) = compute(py, || {
        let sweep = match (&spec_path, &spec_json) {
            (Some(path), None) => Sweep::load(path),
            (None, Some(text)) => Sweep::from_json(text, Path::new("")),
            _ => return Err(Error::input(Some("spec"), "spec: give a path or a dict")),
        }
        .map_err(sweep_error)?;
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        let threads = match threads {
            Some(0) => return Err(Error::argument("threads", "must be >= 1")),
            Some(n) => n,
            None => cores,
        };
        let shard = match &shard {
            Some(s) => s
                .parse::<Shard>()
                .map_err(|e| Error::argument("shard", e))?,
            None => Shard::default(),
        };
        let out = out
            .clone()
            .unwrap_or_else(|| PathBuf::from("results").join(&sweep.spec.name));
        let options = RunOptions {
            out,
            threads,
            resume,
            shard,
            faults: freeplay_sweep::Faults::default(),
        };
        Ok((sweep, options))
    })?;
    let summary = run_polled(py, &sweep, &options, progress.as_ref())?;
    let mut success = summary.success;
    if summary.complete && !summary.success {
        success = compute(py, || {
            // The spec's continuation into DIR/branches, as `freeplay sweep` does it.
            freeplay_sweep::continuation::continue_into(
                &summary.out,
                &sweep,
                &freeplay_sweep::Silent,
            )
            .map_err(sweep_error)?;
            freeplay_sweep::boundary::boundaries_into(
                &summary.out,
                &sweep,
                &freeplay_sweep::Silent,
            )
            .map_err(sweep_error)?;
            let status = freeplay_sweep::finalize(&summary.out, &sweep).map_err(sweep_error)?;
            Ok(status.complete())
        })?;
    }
    let result = PyDict::new(py);
    result.set_item("out", summary.out.clone())?;
    result.set_item("points_computed", summary.points_computed)?;
    result.set_item("points_skipped", summary.points_skipped)?;
    result.set_item("chunks_written", summary.chunks_written)?;
    result.set_item("complete", summary.complete)?;
    result.set_item("success", success)?;
    result.set_item("failed", summary.failed())?;
    result.set_item("counts", summary.counts.to_string())?;
    Ok(result)
}
