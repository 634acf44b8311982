//! Figures of freeplay: stability maps, bifurcation diagrams, time histories with phase
//! planes and spectra, V-g/V-f diagrams and describing-function LCO diagrams.
//!
//! Rendered with plotters to PNG or SVG (chosen by the output file's extension) with a
//! bundled font (DejaVu Sans, `assets/`), so no system font is needed. Library only: the
//! data come from [`data`]'s readers or from the caller (frequency-domain results).

pub mod data;
mod draw;

use std::path::Path;

pub use data::{
    read_bifurcation, read_map, read_run, spectrum, BifurcationData, BifurcationPoint, LcoData,
    LcoPoint, MapData, MapPoint, RunData, VgCurve, VgData,
};

/// Errors of reading data or rendering a figure.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// A file could not be read or written.
    #[error("{0}")]
    Io(String),
    /// The data are missing or malformed.
    #[error("{0}")]
    Data(String),
    /// The output file's extension is neither `.png` nor `.svg`.
    #[error("{0}: unsupported figure format (use a .png or .svg file name)")]
    Format(String),
    /// Drawing failed.
    #[error("drawing {path}: {message}")]
    Draw {
        /// The output file.
        path: String,
        /// What plotters reported.
        message: String,
    },
}

/// Output format of a figure.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// Raster (RGB, 8 bit).
    Png,
    /// Vector.
    Svg,
}

impl Format {
    /// The format of a file name (`.png` or `.svg`, any case).
    pub fn of(path: &Path) -> Result<Format, PlotError> {
        match path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
            .as_deref()
        {
            Some("png") => Ok(Format::Png),
            Some("svg") => Ok(Format::Svg),
            _ => Err(PlotError::Format(path.display().to_string())),
        }
    }
}

/// Figure size in pixels (width, height).
pub type Size = (u32, u32);

/// Default size of the stability map and bifurcation diagram.
pub const MAP_SIZE: Size = (1200, 800);
/// Default size of the run figure (3 × 2 panels).
pub const RUN_SIZE: Size = (1400, 1300);
/// Default size of the V-g and LCO figures (2 panels stacked).
pub const STACKED_SIZE: Size = (1200, 1000);

/// What was rendered: size and a summary of the colours, for checks that a figure is not
/// blank.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rendered {
    /// Width, px.
    pub width: u32,
    /// Height, px.
    pub height: u32,
    /// Distinct colours: of the pixels (PNG) or of the `#rrggbb` values used (SVG).
    pub colours: usize,
    /// Fraction of non-white pixels (PNG; `None` for SVG).
    pub ink: Option<f64>,
}

impl Rendered {
    /// Of an RGB8 buffer.
    pub fn of_rgb(buf: &[u8], (width, height): Size) -> Rendered {
        let mut seen = std::collections::HashSet::new();
        let mut ink = 0usize;
        for px in buf.chunks_exact(3) {
            let c = (px[0], px[1], px[2]);
            if c != (255, 255, 255) {
                ink += 1;
            }
            seen.insert(c);
        }
        Rendered {
            width,
            height,
            colours: seen.len(),
            ink: Some(ink as f64 / (buf.len() / 3).max(1) as f64),
        }
    }

    /// Of an SVG text.
    pub fn of_svg(text: &str, (width, height): Size) -> Rendered {
        let mut seen = std::collections::HashSet::new();
        let bytes = text.as_bytes();
        for (i, _) in text.match_indices('#') {
            if let Some(hex) = bytes.get(i + 1..i + 7) {
                if hex.iter().all(u8::is_ascii_hexdigit) {
                    seen.insert(hex.to_ascii_lowercase());
                }
            }
        }
        Rendered {
            width,
            height,
            colours: seen.len(),
            ink: None,
        }
    }
}

/// Draw the stability map to `path` (PNG or SVG).
pub fn map(data: &MapData, path: &Path) -> Result<Rendered, PlotError> {
    draw::render(&draw::Map(data), path, MAP_SIZE)
}

/// Draw the bifurcation diagram (α/s at α̇ = 0 against airspeed) to `path`.
pub fn bifurcation(data: &BifurcationData, path: &Path) -> Result<Rendered, PlotError> {
    draw::render(&draw::Bifurcation(data), path, MAP_SIZE)
}

/// Draw a run: α and h against time, phase planes after the transient, spectra.
pub fn run(data: &RunData, path: &Path) -> Result<Rendered, PlotError> {
    if data.t.len() < 2 {
        return Err(PlotError::Data("a run needs at least 2 samples".into()));
    }
    draw::render(&draw::Run(data), path, RUN_SIZE)
}

/// Draw the V-g (damping) and V-f (frequency) diagrams.
pub fn vg(data: &VgData, path: &Path) -> Result<Rendered, PlotError> {
    draw::render(&draw::Vg(data), path, STACKED_SIZE)
}

/// Draw the describing-function LCO speed and frequency against A/s.
pub fn lco(data: &LcoData, path: &Path) -> Result<Rendered, PlotError> {
    draw::render(&draw::Lco(data), path, STACKED_SIZE)
}
