//! Contour CSV files (`x_mm,y_mm`: one closed polyline in mm, the world
//! frame of [`Contour`]): the one reader and writer that the contour,
//! photos and mesh commands use.

use super::CsvTable;
use crate::error::{Error, Result};
use crate::geometry::{collinear, segments_collinear, segments_cross, Contour, MIN_CONTOUR_POINTS};
use std::fmt::Write;
use std::path::Path;

/// Parse contour CSV text (header `x_mm,y_mm`, one closed polyline in mm).
/// Consecutive duplicate points are dropped; the result is counter-clockwise.
/// Errors name the file and line: missing columns, non-numbers, NaN, too few
/// points, crossing segments.
pub fn parse_contour_csv(text: &str, file: &Path) -> Result<Contour> {
    let t = CsvTable::parse(text, file)?;
    let (cx, cy) = (t.column("x_mm")?, t.column("y_mm")?);
    let mut pts: Vec<[f64; 2]> = Vec::with_capacity(t.rows.len());
    let mut lines: Vec<usize> = Vec::with_capacity(t.rows.len());
    for (line, cells) in &t.rows {
        let p = [
            t.parse_f64(*line, "x_mm", &cells[cx])?,
            t.parse_f64(*line, "y_mm", &cells[cy])?,
        ];
        if pts.last() != Some(&p) {
            pts.push(p);
            lines.push(*line);
        }
    }
    while pts.len() > 1 && pts.first() == pts.last() {
        pts.pop();
        lines.pop();
    }
    if pts.len() < MIN_CONTOUR_POINTS {
        return Err(Error::csv(
            file,
            t.rows.last().map_or(1, |r| r.0),
            "*",
            format!(
                "the contour has {} distinct points, at least {MIN_CONTOUR_POINTS} are needed",
                pts.len()
            ),
        ));
    }
    if collinear(&pts) {
        return Err(Error::csv(
            file,
            lines[0],
            "*",
            format!(
                "the contour's {} distinct points (lines {} to {}) are collinear, all on one line: it is degenerate, it encloses no area",
                pts.len(),
                lines[0],
                lines[lines.len() - 1]
            ),
        ));
    }
    if let Some((i, j, at)) = segments_cross(&pts) {
        let m = pts.len();
        let what = if segments_collinear(&pts, i, j) {
            "the contour runs back along itself (degenerate: collinear segments that overlap)"
        } else {
            "the contour crosses itself"
        };
        return Err(Error::csv(
            file,
            lines[i],
            "*",
            format!(
                "{what} at ({:.4}, {:.4}) mm: the segment from line {} to line {} meets the segment from line {} to line {}",
                at[0],
                at[1],
                lines[i],
                lines[(i + 1) % m],
                lines[j],
                lines[(j + 1) % m]
            ),
        ));
    }
    Ok(Contour::new(pts))
}

/// Read `contour.csv` (see [`parse_contour_csv`]).
pub fn read_contour_csv(path: &Path) -> Result<Contour> {
    let text = crate::io::read_text(path)?;
    parse_contour_csv(&text, path)
}

/// Contour CSV text: header `x_mm,y_mm`, one row per point, with
/// `decimals` digits after the point, or the shortest text that reads back
/// to the same number (`None`).
pub fn write_contour_csv(c: &Contour, decimals: Option<usize>) -> String {
    let mut s = String::from("x_mm,y_mm\n");
    for p in &c.points {
        let _ = match decimals {
            Some(d) => writeln!(s, "{:.d$},{:.d$}", p[0], p[1]),
            None => writeln!(s, "{},{}", p[0], p[1]),
        };
    }
    s
}
