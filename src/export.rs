//! CSV and JSON writers for columns of numbers, shared by the command line and the app's export.
//! Everything is formatted into one buffer first, so a failure never leaves half a table behind.

use std::fmt::Write as _;

/// Output format.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Comma-separated, one header line.
    Csv,
    /// One JSON object.
    Json,
}

/// A named column of numbers with its unit.
pub struct Col<'a> {
    /// Header.
    pub name: &'a str,
    /// SI unit.
    pub unit: &'a str,
    /// Values.
    pub data: &'a [f64],
}

/// The columns of a run's time series (what `tirelab sim` prints).
pub fn series_cols(series: &crate::sim::Series) -> Vec<Col<'_>> {
    series
        .columns()
        .iter()
        .map(|c| Col {
            name: c.name,
            unit: c.unit,
            data: c.data,
        })
        .collect()
}

/// A JSON number: shortest round-trip digits; non-finite values as `null` (JSON has none).
fn json_number(out: &mut String, x: f64) {
    if x.is_finite() {
        let _ = write!(out, "{x}");
    } else {
        out.push_str("null");
    }
}

/// CSV: a header line and one line per row; every value with the shortest digits that read back
/// to the same `f64`.
pub fn csv(cols: &[Col<'_>]) -> String {
    let rows = cols.iter().map(|c| c.data.len()).min().unwrap_or(0);
    let mut out = String::with_capacity(rows * cols.len() * 12 + 64);
    let header: Vec<&str> = cols.iter().map(|c| c.name).collect();
    out.push_str(&header.join(","));
    out.push('\n');
    for i in 0..rows {
        for (j, c) in cols.iter().enumerate() {
            if j > 0 {
                out.push(',');
            }
            let _ = write!(out, "{}", c.data[i]);
        }
        out.push('\n');
    }
    out
}

/// JSON: `{"meta": …, "units": {name: unit}, "columns": {name: [values]}}`.
pub fn json(cols: &[Col<'_>], meta: &serde_json::Value) -> String {
    let mut out =
        String::with_capacity(cols.iter().map(|c| c.data.len() * 12).sum::<usize>() + 256);
    out.push_str("{\n  \"meta\": ");
    out.push_str(&serde_json::to_string(meta).unwrap_or_else(|_| "null".into()));
    out.push_str(",\n  \"units\": {");
    for (j, c) in cols.iter().enumerate() {
        if j > 0 {
            out.push_str(", ");
        }
        let _ = write!(out, "\"{}\": \"{}\"", c.name, c.unit);
    }
    out.push_str("},\n  \"columns\": {\n");
    for (j, c) in cols.iter().enumerate() {
        let _ = write!(out, "    \"{}\": [", c.name);
        for (i, &x) in c.data.iter().enumerate() {
            if i > 0 {
                out.push(',');
            }
            json_number(&mut out, x);
        }
        out.push(']');
        out.push_str(if j + 1 < cols.len() { ",\n" } else { "\n" });
    }
    out.push_str("  }\n}\n");
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_and_json_round_trip_numbers() {
        let a = [0.1, 1.0 / 3.0, -2.5e-300];
        let b = [1.0, f64::NAN, 3.0];
        let cols = [
            Col {
                name: "a",
                unit: "m",
                data: &a,
            },
            Col {
                name: "b",
                unit: "",
                data: &b,
            },
        ];
        let text = csv(&cols);
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], "a,b");
        let back: f64 = lines[2]
            .split(',')
            .next()
            .expect("cell")
            .parse()
            .expect("number");
        assert_eq!(back.to_bits(), (1.0f64 / 3.0).to_bits());
        let j: serde_json::Value =
            serde_json::from_str(&json(&cols, &serde_json::json!({"k": 1}))).expect("valid JSON");
        assert_eq!(j["columns"]["a"][2].as_f64(), Some(-2.5e-300));
        assert!(j["columns"]["b"][1].is_null());
        assert_eq!(j["units"]["a"], "m");
    }
}
