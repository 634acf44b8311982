//! What the engine writes for a chunk: the rows of its tasks as the chunk's part files of
//! the dataset, with the sweep's metadata and the chunk's counts.

use std::path::Path;

use crate::dataset::{keys, write_part, BifurcationRow, Counts, MapRow, Shape};
use crate::error::SweepError;
use crate::plan::Chunk;
use crate::spec::{Kind, Sweep};

/// The chunk writer of one sweep: the metadata every part file carries and the tables'
/// shape.
pub(super) struct ChunkWriter<'a> {
    out: &'a Path,
    metadata: Vec<(String, String)>,
    shape: Shape,
}

impl<'a> ChunkWriter<'a> {
    /// For `sweep` of `chunks` chunks, into `out`.
    pub(super) fn new(
        out: &'a Path,
        sweep: &Sweep,
        chunks: usize,
    ) -> Result<ChunkWriter<'a>, SweepError> {
        let mut metadata = vec![
            (
                keys::VERSION.to_string(),
                env!("CARGO_PKG_VERSION").to_string(),
            ),
            (keys::SPEC.to_string(), sweep.spec_json.clone()),
            (keys::MODEL.to_string(), sweep.model_json.clone()),
            (keys::FINGERPRINT.to_string(), sweep.fingerprint.clone()),
            (keys::CHUNKS.to_string(), chunks.to_string()),
        ];
        let axes: Vec<String> = sweep.axes.iter().map(|a| a.path.clone()).collect();
        if !axes.is_empty() {
            metadata.push((keys::AXES.to_string(), serde_json::to_string(&axes)?));
        }
        Ok(ChunkWriter {
            out,
            metadata,
            shape: Shape {
                axes,
                with_branch: sweep.spec.kind == Kind::Bifurcation,
                amplitude_dofs: sweep.amplitude_dofs(),
            },
        })
    }

    /// Write `chunk`'s part files from its tasks' rows; returns its counts. The map file
    /// last: a chunk whose map file exists is complete (a resume checks every table).
    pub(super) fn write(
        &self,
        chunk: &Chunk,
        results: Vec<(Vec<MapRow>, Vec<BifurcationRow>)>,
    ) -> Result<(Counts, usize), SweepError> {
        let mut map_rows = Vec::new();
        let mut bif_rows = Vec::new();
        for (m, b) in results {
            map_rows.extend(m);
            bif_rows.extend(b);
        }
        let mut counts = Counts::default();
        for r in &map_rows {
            counts.add(r);
        }
        let mut metadata = self.metadata.clone();
        metadata.push((keys::CHUNK.to_string(), chunk.index.to_string()));
        metadata.push((keys::COUNTS.to_string(), counts.to_json().to_string()));
        if self.shape.with_branch {
            write_part(self.out, chunk.index, &bif_rows, &self.shape, &metadata)?;
        }
        write_part(self.out, chunk.index, &map_rows, &self.shape, &metadata)?;
        Ok((counts, map_rows.len()))
    }
}
