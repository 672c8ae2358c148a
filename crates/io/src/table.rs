//! CSV tables and JSON documents, written atomically.

use crate::atomic::{write_atomic, IoError};
use std::path::Path;

/// Write a CSV table with a header row and numeric rows.
pub fn write_csv<R: AsRef<[f64]>>(
    path: &Path,
    header: &[&str],
    rows: impl IntoIterator<Item = R>,
) -> Result<(), IoError> {
    let enc = |e: csv::Error| IoError::Encode {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(header).map_err(enc)?;
    for r in rows {
        w.write_record(r.as_ref().iter().map(|v| fmt_num(*v)))
            .map_err(enc)?;
    }
    let bytes = w.into_inner().map_err(|e| IoError::Encode {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    write_atomic(path, &bytes)
}

/// A number as CSV text: integers without a decimal point, others with up to 6 significant
/// decimals, non-finite values empty.
fn fmt_num(v: f64) -> String {
    if !v.is_finite() {
        String::new()
    } else if v.fract() == 0.0 && v.abs() < 1e15 {
        format!("{}", v as i64)
    } else {
        format!("{v:.6}").trim_end_matches('0').to_string()
    }
}

/// Write a JSON document, pretty-printed.
pub fn write_json(path: &Path, value: &serde_json::Value) -> Result<(), IoError> {
    let text = serde_json::to_string_pretty(value).map_err(|e| IoError::Encode {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    write_atomic(path, text.as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_has_header_and_formatted_numbers() {
        let tmp_dir = tempfile::tempdir().unwrap();
        let dir = tmp_dir.path();
        let p = dir.join("t.csv");
        write_csv(&p, &["t_s", "x"], [[0.0, 1.5], [2.0, f64::NAN]]).unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "t_s,x\n0,1.5\n2,\n");
    }
}
