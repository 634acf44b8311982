//! Comparing two stability maps point by point (`freeplay sweep --compare`): what a CI job
//! gates on when a model or the code changed.
//!
//! Two datasets are comparable when they hold the same grid points (the same airspeeds,
//! α₀/s and, for bifurcation datasets, branches, bit for bit); a point has changed when
//! its status, class or period differs, or its `pitch_amplitude_ratio` moved by more than
//! `amplitude_tolerance · max(|a|, |b|, 1)`. `elapsed_s`, `steps`, `switches`, `note` and
//! the Lyapunov exponent are not compared (wall time and work counts differ between
//! machines and builds; the exponent of a regular response is a finite-time estimate).

use std::collections::BTreeMap;

use serde::Serialize;

use std::path::Path;

use crate::dataset::{part_path, read_file, MapRow, MapTable, Record};
use crate::error::SweepError;
use crate::status::{inspect, sweep_of_dataset, DatasetStatus};
use freeplay_classify::ResponseClass;

/// Settings of [`compare_maps`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CompareOptions {
    /// Relative change of `pitch_amplitude_ratio` above which a point has changed: the
    /// default 1e-3 is far above the round-off of a regular response (identical builds
    /// give identical bits) and far below a change anyone would act on.
    pub amplitude_tolerance: f64,
}

impl Default for CompareOptions {
    fn default() -> Self {
        CompareOptions {
            amplitude_tolerance: 1e-3,
        }
    }
}

impl CompareOptions {
    /// Options with this amplitude tolerance (finite, ≥ 0).
    pub fn new(amplitude_tolerance: f64) -> Result<CompareOptions, SweepError> {
        if !(amplitude_tolerance.is_finite() && amplitude_tolerance >= 0.0) {
            return Err(SweepError::InvalidOption {
                option: "amplitude tolerance".into(),
                problem: format!("must be a finite number >= 0, got {amplitude_tolerance}"),
            });
        }
        Ok(CompareOptions {
            amplitude_tolerance,
        })
    }
}

/// What changed at one point: `(baseline, current)` of each compared column that differs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PointChange {
    /// Airspeed, m/s.
    pub velocity: f64,
    /// α₀/s.
    pub a0_ratio: f64,
    /// The model-field axes' values by path (datasets with such axes).
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub parameters: BTreeMap<String, f64>,
    /// `none`, `up` or `down` (bifurcation datasets).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub branch: Option<&'static str>,
    /// `ok` / `failed`, when it changed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub status: Option<(&'static str, &'static str)>,
    /// The class, when it changed (`null` for a failed point).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub class: Option<(Option<&'static str>, Option<&'static str>)>,
    /// The period, when it changed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub period: Option<(Option<i32>, Option<i32>)>,
    /// `pitch_amplitude_ratio`, when it moved by more than the tolerance.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pitch_amplitude_ratio: Option<(Option<f64>, Option<f64>)>,
}

/// The result of [`compare_maps`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Comparison {
    /// Points compared.
    pub points: usize,
    /// The amplitude tolerance used.
    pub amplitude_tolerance: f64,
    /// Points whose class changed.
    pub class_changes: usize,
    /// Points whose period changed.
    pub period_changes: usize,
    /// Points whose amplitude moved by more than the tolerance.
    pub amplitude_changes: usize,
    /// Points whose status changed.
    pub status_changes: usize,
    /// Every changed point, in the baseline's order.
    pub changed: Vec<PointChange>,
    /// Points of one dataset left out because the other, incomplete, lacks them
    /// (`--allow-incomplete`; 0 otherwise, and then not in the JSON).
    #[serde(skip_serializing_if = "is_zero")]
    pub not_compared: usize,
}

fn is_zero(n: &usize) -> bool {
    *n == 0
}

impl Comparison {
    /// Whether no point changed.
    pub fn identical(&self) -> bool {
        self.changed.is_empty()
    }
}

type Key = (Vec<u64>, u64, u64, Option<&'static str>);

fn key(row: &MapRow) -> Key {
    (
        row.parameters.iter().map(|p| p.to_bits()).collect(),
        row.velocity.to_bits(),
        row.a0_ratio.to_bits(),
        row.branch.map(|b| b.as_str()),
    )
}

fn describe(row: &MapRow, axes: &[String]) -> String {
    let branch = row
        .branch
        .map_or(String::new(), |b| format!(", branch {}", b.as_str()));
    let parameters: String = axes
        .iter()
        .zip(&row.parameters)
        .map(|(a, v)| format!(", {a} = {v}"))
        .collect();
    format!(
        "U = {} m/s, a0/s = {}{parameters}{branch}",
        row.velocity, row.a0_ratio
    )
}

fn index(table: &MapTable, name: &str) -> Result<BTreeMap<Key, usize>, SweepError> {
    let mut map = BTreeMap::new();
    for (i, row) in table.rows.iter().enumerate() {
        if map.insert(key(row), i).is_some() {
            return Err(SweepError::GridsDiffer(format!(
                "{name} holds the point {} twice (two sweeps in one directory?)",
                describe(row, &table.axes)
            )));
        }
    }
    Ok(map)
}

/// Compare `current` with `baseline` point by point; an error (bad input) when their
/// grids differ, naming the count and the first point missing on each side.
pub fn compare_maps(
    baseline: &MapTable,
    current: &MapTable,
    options: &CompareOptions,
) -> Result<Comparison, SweepError> {
    if baseline.axes != current.axes {
        return Err(SweepError::GridsDiffer(format!(
            "the grids differ: baseline axes velocity, a0_ratio{}; dataset axes velocity, a0_ratio{}",
            baseline.axes.iter().map(|a| format!(", {a}")).collect::<String>(),
            current.axes.iter().map(|a| format!(", {a}")).collect::<String>()
        )));
    }
    let base = index(baseline, "the baseline")?;
    let cur = index(current, "the dataset")?;
    let missing = |from: &BTreeMap<Key, usize>, table: &MapTable, other: &BTreeMap<Key, usize>| {
        let absent: Vec<usize> = from
            .iter()
            .filter(|(k, _)| !other.contains_key(k))
            .map(|(_, &i)| i)
            .collect();
        absent
            .iter()
            .min()
            .map(|&first| (absent.len(), describe(&table.rows[first], &table.axes)))
    };
    let only_base = missing(&base, baseline, &cur);
    let only_cur = missing(&cur, current, &base);
    if only_base.is_some() || only_cur.is_some() {
        let side = |what: &str, m: Option<(usize, String)>| {
            m.map_or(String::new(), |(n, first)| {
                format!("; {n} point(s) only in {what} (first: {first})")
            })
        };
        return Err(SweepError::GridsDiffer(format!(
            "the grids differ: baseline {} points, dataset {} points{}{}",
            baseline.rows.len(),
            current.rows.len(),
            side("the baseline", only_base),
            side("the dataset", only_cur)
        )));
    }
    let mut out = Comparison {
        points: baseline.rows.len(),
        amplitude_tolerance: options.amplitude_tolerance,
        class_changes: 0,
        period_changes: 0,
        amplitude_changes: 0,
        status_changes: 0,
        changed: Vec::new(),
        not_compared: 0,
    };
    for a in &baseline.rows {
        let b = &current.rows[cur[&key(a)]];
        let mut change = PointChange {
            velocity: a.velocity,
            a0_ratio: a.a0_ratio,
            parameters: baseline
                .axes
                .iter()
                .cloned()
                .zip(a.parameters.iter().copied())
                .collect(),
            branch: a.branch.map(|x| x.as_str()),
            status: None,
            class: None,
            period: None,
            pitch_amplitude_ratio: None,
        };
        if a.status != b.status {
            change.status = Some((a.status.as_str(), b.status.as_str()));
            out.status_changes += 1;
        }
        if a.class != b.class {
            change.class = Some((
                a.class.map(ResponseClass::name),
                b.class.map(ResponseClass::name),
            ));
            out.class_changes += 1;
        }
        if a.period != b.period {
            change.period = Some((a.period, b.period));
            out.period_changes += 1;
        }
        let moved = match (a.pitch_amplitude_ratio, b.pitch_amplitude_ratio) {
            (Some(x), Some(y)) => {
                let scale = x.abs().max(y.abs()).max(1.0);
                // NaN on either side counts as moved unless both are NaN.
                !((x - y).abs() <= options.amplitude_tolerance * scale
                    || (x.is_nan() && y.is_nan()))
            }
            (None, None) => false,
            _ => true,
        };
        if moved {
            change.pitch_amplitude_ratio = Some((a.pitch_amplitude_ratio, b.pitch_amplitude_ratio));
            out.amplitude_changes += 1;
        }
        if change.status.is_some()
            || change.class.is_some()
            || change.period.is_some()
            || change.pitch_amplitude_ratio.is_some()
        {
            out.changed.push(change);
        }
    }
    Ok(out)
}

/// Any failure to read a dataset for a comparison is bad input: the directory is not a
/// (readable) dataset of this program.
fn unreadable(dir: &Path) -> impl Fn(SweepError) -> SweepError + '_ {
    move |e| match e {
        e if e.is_input() => e,
        e => SweepError::NotADataset {
            path: dir.to_path_buf(),
            problem: format!("not a readable dataset ({e})"),
        },
    }
}

/// The map of dataset `dir` for a comparison, with its status: its sweep read from its
/// own chunk files, every chunk verified ([`inspect`]), and the rows of its verified
/// chunks only. An incomplete dataset is refused unless `allow_incomplete`.
///
/// Errors: always bad input (exit 2): [`SweepError::NotADirectory`], not a readable
/// dataset (no readable chunk, a chunk of another sweep, …), [`SweepError::Incomplete`].
pub fn read_verified_map(
    dir: &Path,
    allow_incomplete: bool,
) -> Result<(MapTable, DatasetStatus), SweepError> {
    if !dir.is_dir() {
        return Err(SweepError::NotADirectory(dir.to_path_buf()));
    }
    let sweep = sweep_of_dataset(dir).map_err(unreadable(dir))?;
    let status = inspect(dir, &sweep).map_err(unreadable(dir))?;
    if !status.complete() && !allow_incomplete {
        return Err(SweepError::Incomplete {
            dir: dir.to_path_buf(),
            incomplete: status.incomplete_chunks().len(),
            total: status.total_chunks,
            branches_missing: !status.branches.complete(),
        });
    }
    let mut table = MapTable {
        metadata: BTreeMap::new(),
        axes: sweep.axes.iter().map(|a| a.path.clone()).collect(),
        rows: Vec::new(),
    };
    for &c in &status.done_chunks {
        let part =
            read_file::<MapRow>(&part_path(dir, MapRow::TABLE, c)).map_err(unreadable(dir))?;
        if table.metadata.is_empty() {
            table.metadata = part.metadata;
        }
        table.rows.extend(part.rows);
    }
    Ok((table, status))
}

/// Compare dataset `dir` with the baseline dataset `baseline_dir` ([`read_verified_map`]
/// for each, then [`compare_maps`]). With `allow_incomplete`, an incomplete dataset is
/// compared on the points it holds: the other's points it lacks are left out
/// ([`Comparison::not_compared`]); two complete datasets must hold the same grid.
pub fn compare_datasets(
    baseline_dir: &Path,
    dir: &Path,
    options: &CompareOptions,
    allow_incomplete: bool,
) -> Result<Comparison, SweepError> {
    let (mut base, base_status) = read_verified_map(baseline_dir, allow_incomplete)?;
    let (mut current, current_status) = read_verified_map(dir, allow_incomplete)?;
    let mut not_compared = 0;
    let mut restrict = |table: &mut MapTable, other: &MapTable| {
        let keys: std::collections::BTreeSet<Key> = other.rows.iter().map(key).collect();
        let before = table.rows.len();
        table.rows.retain(|r| keys.contains(&key(r)));
        not_compared += before - table.rows.len();
    };
    if !base_status.complete() {
        restrict(&mut current, &base);
    }
    if !current_status.complete() {
        restrict(&mut base, &current);
    }
    let mut comparison =
        compare_maps(&base, &current, options).map_err(|e| SweepError::Compare {
            dataset: dir.to_path_buf(),
            baseline: baseline_dir.to_path_buf(),
            source: Box::new(e),
        })?;
    comparison.not_compared = not_compared;
    Ok(comparison)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dataset::Status;

    fn row(u: f64, a: f64, class: ResponseClass, amp: f64) -> MapRow {
        MapRow {
            class: Some(class),
            period: Some(1),
            pitch_amplitude_ratio: Some(amp),
            frequency_hz: Some(10.0),
            status: Status::Ok,
            steps: Some(10),
            switches: Some(2),
            elapsed_s: 0.1,
            ..MapRow::failed(u, a, Vec::new())
        }
    }

    fn table(rows: Vec<MapRow>) -> MapTable {
        MapTable {
            metadata: BTreeMap::new(),
            axes: Vec::new(),
            rows,
        }
    }

    #[test]
    fn changes_are_found_and_only_they() {
        let base = table(vec![
            row(100.0, 1.0, ResponseClass::Damped, 0.1),
            row(100.0, 2.0, ResponseClass::Lco, 3.0),
            row(200.0, 1.0, ResponseClass::Lco, 3.0),
        ]);
        let mut rows = base.rows.clone();
        rows.reverse(); // order does not matter
        rows[0].elapsed_s = 9.0; // wall time and work counts are not compared
        rows[0].steps = Some(99);
        rows[1].pitch_amplitude_ratio = Some(3.0 * (1.0 + 0.5e-3)); // inside 1e-3
        let same = compare_maps(&base, &table(rows.clone()), &CompareOptions::default()).unwrap();
        assert!(same.identical(), "{same:?}");
        rows[1].pitch_amplitude_ratio = Some(3.0 * (1.0 + 2e-3)); // outside
        rows[2].class = Some(ResponseClass::Lco);
        let diff = compare_maps(&base, &table(rows), &CompareOptions::default()).unwrap();
        assert_eq!(diff.changed.len(), 2, "{diff:?}");
        assert_eq!((diff.class_changes, diff.amplitude_changes), (1, 1));
        assert_eq!(diff.changed[0].class, Some((Some("damped"), Some("lco"))));
        assert_eq!(diff.changed[1].a0_ratio, 2.0);
    }

    #[test]
    fn different_grids_are_refused() {
        let base = table(vec![row(100.0, 1.0, ResponseClass::Damped, 0.1)]);
        let other = table(vec![row(100.0, 1.5, ResponseClass::Damped, 0.1)]);
        let e = compare_maps(&base, &other, &CompareOptions::default()).unwrap_err();
        assert!(e.is_input());
        let text = e.to_string();
        assert!(
            text.contains("grids differ") && text.contains("a0/s = 1.5"),
            "{text}"
        );
        assert!(CompareOptions::new(f64::NAN).is_err());
    }
}
