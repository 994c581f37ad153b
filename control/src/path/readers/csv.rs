//! User paths from CSV text (the FMU's `path` String parameter when it is not a built-in name).

use super::points::from_xy_lines;
use crate::path::{Path, PathError};

/// The accepted CSV format, for documentation and error messages.
pub const CSV_FORMAT: &str = "\
Path CSV format: UTF-8 text, comma-separated. The first non-empty line that is not a comment is \
the header and is required; it must contain the columns `x` and `y` (global position of the path \
point in metres, case-insensitive, in any order; other columns such as `s` or `kappa` are \
ignored: arc length, heading and curvature are recomputed). Each further line is one point in \
driving order. Blank lines and lines starting with `#` are skipped. At least 3 distinct points \
and 1 m total length; consecutive points must differ (by ≥ 1e-6 m) and must not reverse \
direction. Points are joined by a smooth cubic Hermite curve and resampled every 0.25 m.";

/// Read a path CSV file (see [`CSV_FORMAT`]).
pub fn from_csv_file(file: &str) -> Result<Path, PathError> {
    let text = std::fs::read_to_string(file).map_err(|e| PathError::Io {
        file: file.to_string(),
        message: e.to_string(),
    })?;
    from_csv_str(&text)
}

/// Parse path CSV text (see [`CSV_FORMAT`]).
pub fn from_csv_str(text: &str) -> Result<Path, PathError> {
    // A UTF-8 byte-order mark (spreadsheet programs write one) is not part of the header.
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let (_, header) = lines.next().ok_or(PathError::MissingHeader)?;
    let names: Vec<String> = header
        .split(',')
        .map(|h| h.trim().trim_matches('"').to_ascii_lowercase())
        .collect();
    let find = |name: &'static str| {
        names
            .iter()
            .position(|n| n == name)
            .ok_or_else(|| PathError::MissingColumn {
                name,
                header: header.to_string(),
            })
    };
    // A header made only of numbers is data, not a header.
    if names.iter().all(|n| n.parse::<f64>().is_ok()) {
        return Err(PathError::MissingHeader);
    }
    let (ix, iy) = (find("x")?, find("y")?);
    let need = ix.max(iy) + 1;
    let mut pts = Vec::new();
    let mut line_nos = Vec::new();
    for (ln, line) in lines {
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        if fields.len() < need {
            return Err(PathError::WrongFieldCount {
                line: ln,
                expected: need,
                found: fields.len(),
            });
        }
        let parse = |k: usize, col: &str| {
            fields[k]
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| PathError::Garbled {
                    line: ln,
                    column: col.to_string(),
                    text: fields[k].to_string(),
                })
        };
        pts.push((parse(ix, "x")?, parse(iy, "y")?));
        line_nos.push(ln);
    }
    from_xy_lines(&pts, Some(&line_nos))
}
