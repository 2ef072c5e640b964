//! File formats shared by all stages: CSV tables with comments, staged
//! (atomic) output folders, photos, TOML. Stages never touch files; the
//! pipeline uses these.

mod contour;
mod csv;
mod image;
mod outdir;

pub use contour::{parse_contour_csv, read_contour_csv, write_contour_csv};
pub use csv::{read_csv, CsvTable};
pub use image::{png_bytes, read_photo, MAX_PHOTO_PIXELS};
pub use outdir::{
    check_target, final_path, remove_all_staging, write_error, write_file, OutDir, MARKER,
};

use crate::error::{Error, Result};
use std::path::Path;

/// Read a whole file to a string, naming the file on failure.
pub fn read_text(path: &Path) -> Result<String> {
    std::fs::read_to_string(path).map_err(|e| Error::io(path, e))
}

/// Read and parse a TOML file into `T`, naming the file on failure (the
/// typed input files are read by `crate::config`, with the key's line).
pub fn read_toml<T: serde::de::DeserializeOwned>(path: &Path) -> Result<T> {
    let text = read_text(path)?;
    toml::from_str(&text).map_err(|e| Error::config(path, e.to_string()))
}
