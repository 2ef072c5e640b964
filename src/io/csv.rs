//! Minimal CSV reader for the numeric tables of `docs/formats.md`: a header line,
//! comma-separated values, `#` comment lines and blank lines skipped. Every
//! error names the file, the 1-based line and the column.

use crate::error::{Error, Result};
use std::path::{Path, PathBuf};

/// A parsed CSV table: header names and raw string cells with their line numbers.
#[derive(Debug, Clone)]
pub struct CsvTable {
    /// File the table was read from (for error messages).
    pub file: PathBuf,
    /// Column names, trimmed.
    pub header: Vec<String>,
    /// 1-based line of the header (after comment and blank lines).
    pub header_line: usize,
    /// Rows as (1-based line number, cells).
    pub rows: Vec<(usize, Vec<String>)>,
}

/// Read a CSV file. Fails if the file is missing, empty, or a row has a
/// different number of cells than the header.
pub fn read_csv(path: &Path) -> Result<CsvTable> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    CsvTable::parse(&text, path)
}

impl CsvTable {
    /// Parse CSV text; `file` is used in error messages only. A UTF-8 byte
    /// order mark (as spreadsheet programs write) is skipped, and CRLF
    /// line ends are accepted.
    pub fn parse(text: &str, file: &Path) -> Result<Self> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let mut header: Option<Vec<String>> = None;
        let mut header_line = 1;
        let mut rows = Vec::new();
        for (i, raw) in text.lines().enumerate() {
            let line_no = i + 1;
            let line = raw.trim();
            if line.is_empty() || line.starts_with('#') {
                continue;
            }
            let cells: Vec<String> = line.split(',').map(|c| c.trim().to_string()).collect();
            match &header {
                None => {
                    header = Some(cells);
                    header_line = line_no;
                }
                Some(h) => {
                    if cells.len() != h.len() {
                        return Err(Error::csv(
                            file,
                            line_no,
                            "*",
                            format!(
                                "expected {} comma-separated values (header: {}), found {}",
                                h.len(),
                                h.join(","),
                                cells.len()
                            ),
                        ));
                    }
                    rows.push((line_no, cells));
                }
            }
        }
        let header = header.ok_or_else(|| Error::csv(file, 1, "*", "file has no header line"))?;
        Ok(CsvTable {
            file: file.to_path_buf(),
            header,
            header_line,
            rows,
        })
    }

    /// Index of a column by name, or an error listing the columns found.
    pub fn column(&self, name: &str) -> Result<usize> {
        self.header.iter().position(|h| h == name).ok_or_else(|| {
            self.error(
                1,
                name,
                format!(
                    "required column is missing (found: {})",
                    self.header.join(",")
                ),
            )
        })
    }

    /// Index of an optional column.
    pub fn optional_column(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|h| h == name)
    }

    /// All values of a numeric column as finite f64, or an error naming the line.
    pub fn f64_column(&self, name: &str) -> Result<Vec<f64>> {
        let c = self.column(name)?;
        self.rows
            .iter()
            .map(|(line, cells)| self.parse_f64(*line, name, &cells[c]))
            .collect()
    }

    /// Parse one cell as a finite f64.
    pub fn parse_f64(&self, line: usize, column: &str, cell: &str) -> Result<f64> {
        let v: f64 = cell
            .parse()
            .map_err(|_| self.error(line, column, format!("'{cell}' is not a number")))?;
        if !v.is_finite() {
            return Err(self.error(line, column, format!("value '{cell}' is not finite")));
        }
        Ok(v)
    }

    /// Build a CSV error at a given line.
    pub fn error(&self, line: usize, column: &str, reason: impl Into<String>) -> Error {
        Error::csv(self.file.clone(), line, column, reason)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn byte_order_mark_and_crlf_are_accepted() {
        let t = CsvTable::parse("\u{feff}x_mm,y_mm\r\n1,2\r\n3,4\r\n", Path::new("c.csv")).unwrap();
        assert_eq!(t.column("x_mm").unwrap(), 0);
        assert_eq!(t.rows.len(), 2);
        assert_eq!(t.rows[1].1, vec!["3".to_string(), "4".to_string()]);
    }

    #[test]
    fn parses_comments_and_names_bad_line() {
        let t = CsvTable::parse("# c\nx,y\n1,2\n\n3,abc\n", Path::new("t.csv")).unwrap();
        assert_eq!(t.header, vec!["x", "y"]);
        assert_eq!(t.header_line, 2);
        assert_eq!(t.f64_column("x").unwrap(), vec![1.0, 3.0]);
        let e = t.f64_column("y").unwrap_err().to_string();
        assert!(e.contains("t.csv:5") && e.contains("'y'"), "{e}");
        let e = t.column("z").unwrap_err().to_string();
        assert!(e.contains("missing"), "{e}");
        let e = t.f64_column("x");
        assert!(e.is_ok());
        let nan = CsvTable::parse("x\nNaN\n", Path::new("n.csv")).unwrap();
        assert!(nan
            .f64_column("x")
            .unwrap_err()
            .to_string()
            .contains("n.csv:2"));
        let ragged = CsvTable::parse("x,y\n1\n", Path::new("r.csv")).unwrap_err();
        assert!(ragged.to_string().contains("r.csv:2"));
    }
}
