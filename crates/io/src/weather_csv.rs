//! Weather time series as CSV: one row per time, columns named with their units.
//!
//! ```text
//! time_s,wind_speed_20ft_mph,wind_from_deg,temperature_c,rh_pct,m1_pct,m10_pct,m100_pct
//! 0,30,40,22,12,5.8,6.8,7.8
//! 3600,34,42,21,11,5.2,6.2,7.2
//! ```
//!
//! - time: `time_s`, `time_min` or `time_h` (first column), strictly increasing;
//! - wind speed, exactly one of: `wind_speed_10m_mps`, `wind_speed_10m_kmh`,
//!   `wind_speed_20ft_mph`, `wind_speed_20ft_mps` (20-ft winds are converted to the 10-m open
//!   wind by x 1.15, Turner & Lawson 1978, "Weather in the Canadian Forest Fire Danger Rating
//!   System", BC-X-177; both heights above the vegetation);
//! - `wind_from_deg`: where the wind blows from, degrees clockwise from north;
//! - optional `temperature_c` (or `temperature_f`) and `rh_pct`;
//! - optional dead fuel moisture `m1_pct`, `m10_pct`, `m100_pct` (percent of dry mass).
//!
//! Read with the `csv` crate: cells are trimmed, a UTF-8 byte-order mark is accepted, blank
//! lines and lines starting with `#` are skipped. Errors name the file, the line, the column and
//! the value, and what is allowed.

use crate::atomic::IoError;
use std::path::Path;

/// A weather series with its columns converted to SI-like units.
#[derive(Clone, Debug, PartialEq)]
pub struct WeatherSeries {
    /// Times, s, strictly increasing.
    pub time_s: Vec<f64>,
    /// 10-m open wind speed, m/s.
    pub wind_10m_mps: Vec<f64>,
    /// Direction the wind blows from, degrees clockwise from north.
    pub wind_from_deg: Vec<f64>,
    /// Air temperature, degrees C.
    pub temperature_c: Option<Vec<f64>>,
    /// Relative humidity, percent.
    pub rh_pct: Option<Vec<f64>>,
    /// 1-h dead fuel moisture, percent.
    pub m1_pct: Option<Vec<f64>>,
    /// 10-h dead fuel moisture, percent.
    pub m10_pct: Option<Vec<f64>>,
    /// 100-h dead fuel moisture, percent.
    pub m100_pct: Option<Vec<f64>>,
    /// How the wind column was converted, for the user.
    pub wind_note: String,
}

use airattack_core::units::{MPS_PER_KMH, MPS_PER_MPH, U10_OVER_U20FT};

/// The column names a weather CSV may have.
const KNOWN: [&str; 14] = [
    "time_s",
    "time_min",
    "time_h",
    "wind_speed_10m_mps",
    "wind_speed_10m_kmh",
    "wind_speed_20ft_mph",
    "wind_speed_20ft_mps",
    "wind_from_deg",
    "temperature_c",
    "temperature_f",
    "rh_pct",
    "m1_pct",
    "m10_pct",
    "m100_pct",
];

/// The table as read: lower-case column names, the values column by column and the line each
/// row came from.
struct Table {
    names: Vec<String>,
    cols: Vec<Vec<f64>>,
    lines: Vec<u64>,
}

impl Table {
    fn col(&self, n: &str) -> Option<usize> {
        self.names.iter().position(|c| c == n)
    }

    fn pick(&self, n: &str) -> Option<Vec<f64>> {
        self.col(n).map(|i| self.cols[i].clone())
    }
}

/// True for a record to skip: blank, or a comment that starts after blanks.
fn skipped(r: &csv::StringRecord) -> bool {
    r.iter().all(str::is_empty) || r.get(0).is_some_and(|c| c.starts_with('#'))
}

/// Read the header and the numbers of every row.
fn read_table(text: &str, bad: &dyn Fn(String) -> IoError) -> Result<Table, IoError> {
    let mut rdr = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_reader(text.as_bytes());
    let mut records = rdr.records().filter(|r| !r.as_ref().is_ok_and(skipped));
    let csv_err = |e: csv::Error| bad(format!("not readable as CSV: {e}"));
    let header = records
        .next()
        .ok_or_else(|| bad("empty: needs a header line and at least one row".into()))?
        .map_err(csv_err)?;
    let names: Vec<String> = header.iter().map(str::to_ascii_lowercase).collect();
    for (i, n) in names.iter().enumerate() {
        if !KNOWN.contains(&n.as_str()) {
            return Err(bad(format!(
                "unknown column `{n}` (allowed: {})",
                KNOWN.join(", ")
            )));
        }
        if names[..i].contains(n) {
            return Err(bad(format!("column `{n}` appears twice")));
        }
    }
    let mut cols: Vec<Vec<f64>> = vec![Vec::new(); names.len()];
    let mut lines = Vec::new();
    for rec in records {
        let rec = rec.map_err(csv_err)?;
        let line = rec.position().map_or(0, csv::Position::line);
        if rec.len() != names.len() {
            return Err(bad(format!(
                "line {line}: {} values for {} columns",
                rec.len(),
                names.len()
            )));
        }
        for (c, cell) in rec.iter().enumerate() {
            let v: f64 = cell.parse().map_err(|_| {
                bad(format!(
                    "line {line}, column `{}`: `{cell}` is not a number",
                    names[c]
                ))
            })?;
            if !v.is_finite() {
                return Err(bad(format!(
                    "line {line}, column `{}`: {v} is not finite",
                    names[c]
                )));
            }
            cols[c].push(v);
        }
        lines.push(line);
    }
    if lines.is_empty() {
        return Err(bad("no data rows".into()));
    }
    Ok(Table { names, cols, lines })
}

/// The time column in seconds, strictly increasing.
fn times_s(t: &Table, bad: &dyn Fn(String) -> IoError) -> Result<Vec<f64>, IoError> {
    let (t_idx, t_scale) = match (t.col("time_s"), t.col("time_min"), t.col("time_h")) {
        (Some(i), None, None) => (i, 1.0),
        (None, Some(i), None) => (i, 60.0),
        (None, None, Some(i)) => (i, 3600.0),
        _ => {
            return Err(bad(
                "needs exactly one time column: time_s, time_min or time_h".into(),
            ))
        }
    };
    let time_s: Vec<f64> = t.cols[t_idx].iter().map(|v| v * t_scale).collect();
    if let Some(k) = time_s.windows(2).position(|w| w[1] <= w[0]) {
        return Err(bad(format!(
            "times must increase strictly: line {} (row {}) has {} s after {} s",
            t.lines[k + 1],
            k + 2,
            time_s[k + 1],
            time_s[k]
        )));
    }
    Ok(time_s)
}

/// The wind speed column as the 10-m open wind in m/s, with a note on its conversion.
fn wind_10m_mps(
    t: &Table,
    bad: &dyn Fn(String) -> IoError,
) -> Result<(Vec<f64>, &'static str), IoError> {
    let speeds = [
        ("wind_speed_10m_mps", 1.0, "10-m wind in m/s"),
        ("wind_speed_10m_kmh", MPS_PER_KMH, "10-m wind in km/h"),
        (
            "wind_speed_20ft_mph",
            MPS_PER_MPH * U10_OVER_U20FT,
            "20-ft wind in mph x 0.44704 m/s per mph x 1.15 (Turner & Lawson 1978) = 10-m wind",
        ),
        (
            "wind_speed_20ft_mps",
            U10_OVER_U20FT,
            "20-ft wind in m/s x 1.15 (Turner & Lawson 1978) = 10-m wind",
        ),
    ];
    let given: Vec<_> = speeds
        .iter()
        .filter_map(|s| t.col(s.0).map(|i| (i, s)))
        .collect();
    let [(i, (sname, sscale, snote))] = given.as_slice() else {
        return Err(bad(format!(
            "needs exactly one wind speed column ({}); found {}",
            speeds.map(|s| s.0).join(", "),
            given.len()
        )));
    };
    let wind: Vec<f64> = t.cols[*i].iter().map(|v| v * sscale).collect();
    if let Some(v) = wind.iter().find(|v| !(0.0..=60.0).contains(*v)) {
        return Err(bad(format!(
            "column `{sname}`: {v} m/s at 10 m is outside 0 to 60 m/s"
        )));
    }
    Ok((wind, snote))
}

/// Read a weather CSV (see the module documentation).
pub fn read_weather_csv(path: &Path) -> Result<WeatherSeries, IoError> {
    let text = std::fs::read_to_string(path).map_err(|source| IoError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let bad = |message: String| IoError::Parse {
        path: path.to_path_buf(),
        message,
    };
    // A UTF-8 byte-order mark (as spreadsheet programs write) is not part of the first name.
    let t = read_table(text.strip_prefix('\u{feff}').unwrap_or(&text), &bad)?;
    let time_s = times_s(&t, &bad)?;
    let (wind_10m_mps, wind_note) = wind_10m_mps(&t, &bad)?;
    let dir = t
        .col("wind_from_deg")
        .ok_or_else(|| bad("needs a `wind_from_deg` column".into()))?;
    let temperature_c = match (t.pick("temperature_c"), t.pick("temperature_f")) {
        (Some(_), Some(_)) => {
            return Err(bad("give temperature_c or temperature_f, not both".into()))
        }
        (Some(c), None) => Some(c),
        (None, Some(f)) => Some(f.iter().map(|f| (f - 32.0) * 5.0 / 9.0).collect()),
        (None, None) => None,
    };
    let check = |name: &str, v: &Option<Vec<f64>>, lo: f64, hi: f64| -> Result<(), IoError> {
        if let Some(x) = v
            .as_ref()
            .and_then(|v| v.iter().find(|x| !(lo..=hi).contains(*x)))
        {
            return Err(bad(format!("column `{name}`: {x} outside [{lo}, {hi}]")));
        }
        Ok(())
    };
    let s = WeatherSeries {
        time_s,
        wind_10m_mps,
        wind_from_deg: t.cols[dir].clone(),
        temperature_c,
        rh_pct: t.pick("rh_pct"),
        m1_pct: t.pick("m1_pct"),
        m10_pct: t.pick("m10_pct"),
        m100_pct: t.pick("m100_pct"),
        wind_note: wind_note.to_string(),
    };
    check(
        "wind_from_deg",
        &Some(s.wind_from_deg.clone()),
        -360.0,
        360.0,
    )?;
    check("temperature", &s.temperature_c, -60.0, 60.0)?;
    check("rh_pct", &s.rh_pct, 0.0, 100.0)?;
    for (n, v) in [
        ("m1_pct", &s.m1_pct),
        ("m10_pct", &s.m10_pct),
        ("m100_pct", &s.m100_pct),
    ] {
        check(n, v, 0.5, 300.0)?;
    }
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Write `text` to `name` in a fresh temporary folder (kept alive by the returned guard).
    fn write(name: &str, text: &str) -> (tempfile::TempDir, std::path::PathBuf) {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        (dir, p)
    }

    fn err(name: &str, text: &str) -> String {
        let (_d, p) = write(name, text);
        read_weather_csv(&p).unwrap_err().to_string()
    }

    #[test]
    fn weather_csv_converts_20ft_mph_to_10m_mps_and_hours_to_seconds() {
        let (_d, p) = write(
            "ok.csv",
            "# Tubbs-like\ntime_h,wind_speed_20ft_mph,wind_from_deg,m1_pct,m10_pct,m100_pct\n0,30,40,5.8,6.8,7.8\n1,20,45,5.2,6.2,7.2\n",
        );
        let s = read_weather_csv(&p).unwrap();
        assert_eq!(s.time_s, vec![0.0, 3600.0]);
        assert!((s.wind_10m_mps[0] - 30.0 * 0.44704 * 1.15).abs() < 1e-12);
        assert_eq!(s.m10_pct.as_ref().unwrap()[1], 6.2);
        assert!(s.temperature_c.is_none());
    }

    #[test]
    fn weather_csv_accepts_a_bom_blanks_comments_and_upper_case_names() {
        let (_d, p) = write(
            "bom.csv",
            "\u{feff}Time_S , Wind_Speed_10m_KMH, wind_from_deg ,temperature_f\n\n  # a comment after blanks\n0, 36 ,90, 50\n   \n# another\n60,18,180,32\n",
        );
        let s = read_weather_csv(&p).unwrap();
        assert_eq!(s.time_s, vec![0.0, 60.0]);
        assert!(
            (s.wind_10m_mps[0] - 10.0).abs() < 1e-12 && (s.wind_10m_mps[1] - 5.0).abs() < 1e-12
        );
        assert_eq!(s.wind_from_deg, vec![90.0, 180.0]);
        let t = s.temperature_c.unwrap();
        assert!((t[0] - 10.0).abs() < 1e-12 && t[1].abs() < 1e-12);
        assert_eq!(s.wind_note, "10-m wind in km/h");
    }

    #[test]
    fn weather_csv_errors_name_the_line_column_and_value() {
        let e = err(
            "bad.csv",
            "time_s,wind_speed_10m_mps,wind_from_deg\n0,5,10\n60,fast,10\n",
        );
        assert!(
            e.contains("bad.csv") && e.contains("line 3") && e.contains("fast"),
            "{e}"
        );
        assert!(e.contains("`wind_speed_10m_mps`"), "{e}");
        let e = err(
            "order.csv",
            "time_s,wind_speed_10m_mps,wind_from_deg\n60,5,10\n0,5,10\n",
        );
        assert!(e.contains("increase") && e.contains("line 3"), "{e}");
        let e = err("col.csv", "time_s,gust,wind_from_deg\n0,5,10\n");
        assert!(e.contains("gust") && e.contains("allowed: time_s"), "{e}");
        let e = err(
            "two.csv",
            "time_s,wind_speed_10m_mps,wind_speed_20ft_mph,wind_from_deg\n0,5,5,10\n",
        );
        assert!(e.contains("exactly one wind speed"), "{e}");
        let e = err(
            "short.csv",
            "# header next\ntime_s,wind_speed_10m_mps,wind_from_deg\n0,5\n",
        );
        assert!(e.contains("line 3: 2 values for 3 columns"), "{e}");
        let e = err(
            "dup.csv",
            "time_s,wind_speed_10m_mps,wind_from_deg,time_s\n0,5,10,0\n",
        );
        assert!(e.contains("`time_s` appears twice"), "{e}");
        let e = err(
            "rh.csv",
            "time_s,wind_speed_10m_mps,wind_from_deg,rh_pct\n0,5,10,120\n",
        );
        assert!(e.contains("`rh_pct`: 120 outside [0, 100]"), "{e}");
        let e = err("empty.csv", "# nothing\n\n");
        assert!(e.contains("empty"), "{e}");
        let e = err("header.csv", "time_s,wind_speed_10m_mps,wind_from_deg\n");
        assert!(e.contains("no data rows"), "{e}");
    }
}
