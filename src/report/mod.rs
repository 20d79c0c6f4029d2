//! Reporting: PNG charts (via `plotters` with an embedded font) and CSV tables.
//!
//! The types here are plain data so that scene/driver code never needs to
//! know about `plotters`.  Text is rendered with the DejaVu Sans font that is
//! embedded into the binary (`assets/DejaVuSans.ttf`), so PNGs render on a
//! machine without any system fonts.

pub mod csv;
pub mod figure;
pub mod plot;
pub mod progress;
pub mod vtk;

pub use csv::{write_csv, Cell, Table};
pub use figure::write_figure;
pub use plot::{
    write_category_grid, write_png, write_png_grid, CategoryGrid, Chart, Series, Style,
};

/// Errors of the reporting layer.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// File-system error (creating directories, writing files).
    #[error("I/O error: {0}")]
    Io(#[from] std::io::Error),
    /// Error from the plotting backend (drawing, font, image encoding).
    #[error("plotting error: {0}")]
    Plot(String),
    /// A NaN or infinite number was about to be written to a CSV table.
    #[error("non-finite value in column `{column}`, data row {row}")]
    NonFinite { column: String, row: usize },
    /// A row does not have as many cells as the header.
    #[error("row has {got} cells, header has {expected}")]
    RowLength { expected: usize, got: usize },
    /// A figure's legend names series that are not groups of the CSVs it is drawn from.
    #[error("{figure}: legend series {labels:?} are not groups of the figure's CSV")]
    NotInCsv { figure: String, labels: Vec<String> },
}

/// Create the parent directory of `path` (if any) so that a file can be written there.
pub(crate) fn ensure_parent(path: &std::path::Path) -> Result<(), ReportError> {
    if let Some(parent) = path.parent() {
        if !parent.as_os_str().is_empty() {
            std::fs::create_dir_all(parent)?;
        }
    }
    Ok(())
}
