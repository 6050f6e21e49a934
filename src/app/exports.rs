//! What the Export menu writes: the setup as JSON (the command line's `--params`), the μ–s curves
//! and both runs' time series as CSV, and a view as PNG (from egui's screenshot event).

use super::derived::{CurveData, Runs};
use crate::export::{Col, csv, series_cols};
use crate::sim::{Series, Setup};

/// One export: file name, MIME type and contents.
pub struct Export {
    /// File name.
    pub name: String,
    /// MIME type.
    pub mime: &'static str,
    /// Contents.
    pub bytes: Vec<u8>,
}

/// The setup, loadable by `tirelab … --params FILE`.
pub fn setup_json(setup: &Setup) -> Export {
    Export {
        name: "tirelab-setup.json".into(),
        mime: "application/json",
        bytes: (setup.to_json() + "\n").into_bytes(),
    }
}

/// The μ–s curves on their common slip grid: `s` then one μ column per curve.
pub fn curves_csv(curves: &[CurveData]) -> Result<Export, String> {
    let first = curves.first().ok_or("there are no curves to export")?;
    let s: Vec<f64> = first.points.iter().map(|p| p.x).collect();
    let columns: Vec<(String, Vec<f64>)> = curves
        .iter()
        .filter(|c| c.points.len() == s.len())
        .map(|c| {
            let name: String = c
                .label
                .chars()
                .map(|ch| {
                    if ch == ',' || ch == '"' || ch.is_control() {
                        ' '
                    } else {
                        ch
                    }
                })
                .collect();
            (
                format!("mu [{}]", name.trim()),
                c.points.iter().map(|p| p.y).collect(),
            )
        })
        .collect();
    let mut cols = vec![Col {
        name: "s",
        unit: "",
        data: &s,
    }];
    cols.extend(columns.iter().map(|(n, d)| Col {
        name: n,
        unit: "",
        data: d,
    }));
    Ok(Export {
        name: "tirelab-mu-s.csv".into(),
        mime: "text/csv",
        bytes: csv(&cols).into_bytes(),
    })
}

fn series_csv(series: &Series) -> String {
    csv(&series_cols(series))
}

/// Both runs' time series (the columns of `tirelab sim`), one file each.
pub fn runs_csv(runs: &Runs) -> [Export; 2] {
    [
        Export {
            name: "tirelab-run-static.csv".into(),
            mime: "text/csv",
            bytes: series_csv(&runs.runs.fixed.series).into_bytes(),
        },
        Export {
            name: "tirelab-run-dynamic.csv".into(),
            mime: "text/csv",
            bytes: series_csv(&runs.runs.dynamic.series).into_bytes(),
        },
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::app::derived::{Derived, curves};
    use crate::app::state::MapsSettings;

    #[test]
    fn exports_read_back() {
        let setup = Setup::default();
        let json = setup_json(&setup);
        let back = Setup::from_json_strict(std::str::from_utf8(&json.bytes).expect("utf8"))
            .expect("loads");
        assert_eq!(back, setup);

        let c = curves(&setup, &MapsSettings::default());
        let e = curves_csv(&c).expect("curves");
        let text = String::from_utf8(e.bytes).expect("utf8");
        let header: Vec<&str> = text.lines().next().expect("header").split(',').collect();
        assert_eq!(header.len(), c.len() + 1);
        assert_eq!(text.lines().count(), c[0].points.len() + 1);
        assert!(curves_csv(&[]).is_err());

        let mut d = Derived::default();
        d.update_runs(&setup);
        let [fixed, dynamic] = runs_csv(d.ok_runs().expect("runs"));
        let text = String::from_utf8(dynamic.bytes).expect("utf8");
        assert!(
            text.starts_with("t,v,omega,s,S,F,mu,u,x,phi"),
            "{}",
            &text[..60]
        );
        assert_eq!(
            text.lines().count(),
            d.ok_runs().expect("runs").runs.dynamic.series.t.len() + 1
        );
        assert!(!fixed.bytes.is_empty());
    }
}
