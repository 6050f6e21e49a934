//! The fit view: identify a static map's parameters from μ–s data (a CSV file, or a
//! magic-formula surface preset taken as data) by Levenberg–Marquardt, show the fit over the data
//! with its residuals and the fitted values with their standard errors, and apply them to the lab.

use egui::{RichText, Ui};
use egui_plot::{Legend, Line, LineStyle, Plot, PlotPoint, Points};
use serde::{Deserialize, Serialize};

use super::files::{self, Picked, Picker};
use super::help;
use super::theme;
use crate::fit::{self, DATA_BYTES_MAX, Data, Fit, Request, free_params};
use crate::model::presets::surfaces;
use crate::model::{Curve, Mode, StaticMap};
use crate::sim::Setup;

/// Points of the drawn model curves.
const CURVE_POINTS: usize = 201;
/// Room for a plot's axis labels (points).
const PLOT_LABELS: f32 = 24.0;
/// Default data points sampled from a surface preset.
const SURFACE_POINTS: usize = 50;

/// Where the data comes from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Source {
    /// A magic-formula surface preset (index into [`surfaces`]) sampled as data.
    Surface(usize),
    /// The loaded file.
    #[default]
    File,
}

/// The fit view's settings (persisted and in links).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct FitSettings {
    /// The data.
    pub source: Source,
    /// The map fitted.
    pub model: StaticMap,
    /// Braking or driving (the slip definition (3)).
    pub mode: Mode,
    /// Slip reference speed of points without their own (m/s).
    pub speed: f64,
    /// The free parameters, by key.
    pub free: Vec<String>,
}

impl Default for FitSettings {
    fn default() -> Self {
        Self {
            source: Source::Surface(0),
            model: StaticMap::Distributed,
            mode: Mode::Braking,
            speed: 20.0,
            free: vec!["sigma0".into(), "mu_c".into(), "mu_s".into()],
        }
    }
}

/// A finished fit and what to draw of it.
pub struct Outcome {
    /// The fit.
    pub fit: Fit,
    /// What was fitted to.
    pub label: String,
    /// The data, as `(s, |μ|)`.
    pub data: Vec<PlotPoint>,
    /// The model before the fit.
    pub before: Vec<PlotPoint>,
    /// The fitted model.
    pub after: Vec<PlotPoint>,
    /// `(s, residual)`.
    pub residuals: Vec<PlotPoint>,
    /// The fitted map.
    pub model: StaticMap,
}

/// What the fit view holds between frames (not persisted).
#[derive(Default)]
pub struct FitLab {
    /// The loaded file's name and data.
    pub file: Option<(String, Data)>,
    /// The last fit, or why it failed / why the file was refused.
    pub outcome: Option<Result<Outcome, String>>,
    /// The browser's file picker.
    pub picker: Picker,
    /// Native: the path typed in.
    pub path: String,
}

impl FitLab {
    /// Take a picked or dropped file: parse it, or say why not.
    pub fn accept(&mut self, picked: Picked, settings: &mut FitSettings) {
        let parsed = picked
            .bytes
            .and_then(|b| fit::parse_csv(&b).map_err(|e| e.to_string()));
        match parsed {
            Ok(data) => {
                self.file = Some((picked.name, data));
                settings.source = Source::File;
                self.outcome = None;
            }
            Err(e) => {
                let name = if picked.name.is_empty() {
                    "the file".to_string()
                } else {
                    picked.name
                };
                self.outcome = Some(Err(format!("{name}: {e}")));
            }
        }
    }

    /// The data the settings name, with a label.
    pub fn data(&self, setup: &Setup, settings: &FitSettings) -> Option<(String, Data)> {
        match settings.source {
            Source::Surface(i) => {
                let (name, title, pacejka) = surfaces().get(i).copied()?;
                let mut tire = setup.tire();
                tire.pacejka = pacejka;
                let curve = curve(StaticMap::Pacejka, settings, setup.wheel.r);
                let _ = name;
                Some((
                    format!("the {title} magic formula"),
                    Data::sample(&curve, &tire, SURFACE_POINTS),
                ))
            }
            Source::File => self.file.clone(),
        }
    }

    /// The last fit's rms residual after and before, when it succeeded.
    pub fn rms(&self) -> Option<(f64, f64)> {
        match &self.outcome {
            Some(Ok(o)) => Some((o.fit.rms, o.fit.initial_rms)),
            _ => None,
        }
    }

    /// Fit now.
    pub fn run(&mut self, setup: &Setup, settings: &FitSettings) {
        self.outcome = Some(match self.data(setup, settings) {
            None => Err("load a CSV file first (columns s, mu and optionally v)".to_string()),
            Some((label, data)) => outcome(setup, settings, label, &data),
        });
    }
}

fn curve(model: StaticMap, settings: &FitSettings, r: f64) -> Curve {
    Curve {
        model,
        mode: settings.mode,
        speed: settings.speed,
        r,
    }
}

fn sampled(setup: &Setup, c: &Curve) -> Vec<PlotPoint> {
    let tire = setup.tire();
    (0..CURVE_POINTS)
        .map(|i| {
            let s = i as f64 / (CURVE_POINTS - 1) as f64;
            PlotPoint::new(s, c.mu(&tire, s).abs())
        })
        .collect()
}

fn outcome(
    setup: &Setup,
    settings: &FitSettings,
    label: String,
    data: &Data,
) -> Result<Outcome, String> {
    let request = Request {
        model: settings.model,
        mode: settings.mode,
        speed: settings.speed,
        free: settings.free.clone(),
    };
    let mut fit = fit::fit(setup, data, &request).map_err(|e| e.to_string())?;
    fit.setup.scenario.static_map = settings.model;
    let c = curve(settings.model, settings, setup.wheel.r);
    Ok(Outcome {
        data: data
            .s
            .iter()
            .zip(&data.mu)
            .map(|(&s, &m)| PlotPoint::new(s, m.abs()))
            .collect(),
        before: sampled(setup, &c),
        after: sampled(&fit.setup, &c),
        residuals: data
            .s
            .iter()
            .zip(&fit.residuals)
            .map(|(&s, &r)| PlotPoint::new(s, r))
            .collect(),
        model: settings.model,
        label,
        fit,
    })
}

/// Draw the view; returns a setup to apply to the lab when the user asks for it.
pub fn show(
    ui: &mut Ui,
    lab: &mut FitLab,
    settings: &mut FitSettings,
    setup: &Setup,
    show_help: bool,
) -> Option<Setup> {
    if show_help {
        help::panel(ui, help::FIT);
    }
    let dropped = ui.input(|i| i.raw.dropped_files.first().cloned());
    if let Some(f) = dropped {
        files::dropped(&f, &lab.picker, ui.ctx(), DATA_BYTES_MAX);
    }
    if let Some(p) = lab.picker.take() {
        lab.accept(p, settings);
    }
    data_row(ui, lab, settings);
    ui.horizontal_wrapped(|ui| {
        let label = ui.label("model:");
        egui::ComboBox::from_id_salt("fit_model")
            .selected_text(settings.model.label())
            .show_ui(ui, |ui| {
                for m in StaticMap::ALL {
                    ui.selectable_value(&mut settings.model, m, m.label());
                }
            })
            .response
            .labelled_by(label.id)
            .on_hover_text("The static map whose parameters are fitted.");
        ui.selectable_value(&mut settings.mode, Mode::Braking, "braking");
        ui.selectable_value(&mut settings.mode, Mode::Driving, "driving");
        ui.add(
            egui::Slider::new(&mut settings.speed, 0.5..=60.0)
                .logarithmic(true)
                .text("m/s"),
        )
        .on_hover_text(
            "Slip reference speed of the points without a v column (LuGre maps depend on it).",
        );
    });
    ui.horizontal_wrapped(|ui| {
        ui.label("free:");
        for p in free_params()
            .into_iter()
            .filter(|p| p.enters(settings.model))
        {
            let mut on = settings.free.iter().any(|k| k == p.key);
            let label = if p.unit.is_empty() {
                p.symbol.to_string()
            } else {
                format!("{} ({})", p.symbol, p.unit)
            };
            if ui
                .checkbox(&mut on, label)
                .on_hover_text(format!("Fit {} (now {})", p.key, p.get(setup)))
                .changed()
            {
                if on {
                    settings.free.push(p.key.to_string());
                } else {
                    settings.free.retain(|k| k != p.key);
                }
            }
        }
    });
    let mut apply = None;
    ui.horizontal_wrapped(|ui| {
        let fit = ui.button("▶ Fit").on_hover_text("Levenberg–Marquardt from the lab's current values");
        super::probe::record(ui, "button:fit", fit.rect);
        if fit.clicked() {
            lab.run(setup, settings);
        }
        if let Some(Ok(o)) = &lab.outcome
            && ui
                .button("Apply to the lab")
                .on_hover_text("Use the fitted values (and this map as the static map) in every view; Undo reverts")
                .clicked()
        {
            apply = Some(o.fit.setup);
        }
    });
    match &lab.outcome {
        None => {
            ui.label(RichText::new("Choose the data and the free parameters, then Fit.").weak());
        }
        Some(Err(e)) => {
            ui.label(RichText::new(format!("⚠ {e}")).color(theme::WARN));
        }
        Some(Ok(o)) => results(ui, o),
    }
    apply
}

fn data_row(ui: &mut Ui, lab: &mut FitLab, settings: &mut FitSettings) {
    ui.horizontal_wrapped(|ui| {
        let label = ui.label("data:");
        let current = match settings.source {
            Source::Surface(i) => surfaces().get(i).map_or("?", |s| s.1).to_string() + " (magic formula)",
            Source::File => lab.file.as_ref().map_or("no file loaded".to_string(), |(n, d)| format!("{n} ({} points)", d.len())),
        };
        egui::ComboBox::from_id_salt("fit_data").selected_text(current).show_ui(ui, |ui| {
            for (i, s) in surfaces().iter().enumerate() {
                ui.selectable_value(&mut settings.source, Source::Surface(i), format!("{} (magic formula)", s.1));
            }
            if let Some((n, _)) = &lab.file {
                ui.selectable_value(&mut settings.source, Source::File, n.as_str());
            }
        })
        .response
        .labelled_by(label.id)
        .on_hover_text("The μ–s data to fit: a surface preset of the magic formula, or the loaded file");
        #[cfg(target_arch = "wasm32")]
        {
            let open = ui.button("Open CSV…").on_hover_text(
                "A CSV file with columns s (or slip), mu and optionally v (m/s); it stays on this computer",
            );
            super::probe::record(ui, "button:open-csv", open.rect);
            if open.clicked() {
                lab.picker.open(ui.ctx(), DATA_BYTES_MAX);
            }
        }
        #[cfg(not(target_arch = "wasm32"))]
        {
            ui.add(egui::TextEdit::singleline(&mut lab.path).hint_text("path/to/data.csv").desired_width(180.0));
            if ui.button("Load").clicked() {
                let p = files::read_path(lab.path.trim(), DATA_BYTES_MAX);
                lab.accept(p, settings);
            }
        }
        ui.label(RichText::new("or drop a CSV file here").weak());
    });
}

fn results(ui: &mut Ui, o: &Outcome) {
    ui.label(format!(
        "{} fitted to {}: rms residual {:.2e} (before {:.2e}), {} evaluations, {}.",
        o.model.label(),
        o.label,
        o.fit.rms,
        o.fit.initial_rms,
        o.fit.evaluations,
        o.fit.termination
    ));
    egui::Grid::new("fit_table").striped(true).show(ui, |ui| {
        for h in ["parameter", "before", "fitted", "± std error", "unit"] {
            ui.label(RichText::new(h).strong());
        }
        ui.end_row();
        for e in &o.fit.estimates {
            ui.label(format!("{} ({})", e.symbol, e.key));
            ui.label(format!("{:.6}", e.initial));
            ui.label(format!("{:.6}", e.value));
            ui.label(
                e.std_error
                    .map_or_else(|| "undetermined".to_string(), |s| format!("{s:.3e}")),
            );
            ui.label(e.unit);
            ui.end_row();
        }
    });
    // the two plots share what is left: residuals a third, each at least a readable height
    let left = ui.available_height() - 2.0 * PLOT_LABELS;
    let height = (left * 2.0 / 3.0).max(120.0);
    let residual_height = (left / 3.0).max(70.0);
    Plot::new("fit_plot")
        .legend(Legend::default())
        .height(height)
        .x_axis_label("slip s")
        .y_axis_label("|μ|")
        .include_x(0.0)
        .include_y(0.0)
        .allow_scroll(false)
        .link_axis(egui::Id::unique("fit_x"), [true, false])
        .show(ui, |plot| {
            plot.line(
                Line::new("before", o.before.as_slice())
                    .color(egui::Color32::GRAY)
                    .style(LineStyle::dashed_dense()),
            );
            plot.points(
                Points::new("data", o.data.as_slice())
                    .radius(2.5)
                    .color(theme::STATIC),
            );
            plot.line(
                Line::new("fitted", o.after.as_slice())
                    .color(theme::DYNAMIC)
                    .width(2.0),
            );
        });
    Plot::new("fit_residuals")
        .height(residual_height)
        .x_axis_label("slip s")
        .y_axis_label("residual")
        .include_x(0.0)
        .allow_scroll(false)
        .link_axis(egui::Id::unique("fit_x"), [true, false])
        .show(ui, |plot| {
            plot.points(
                Points::new("residual", o.residuals.as_slice())
                    .radius(2.0)
                    .color(theme::DYNAMIC),
            );
        });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_surface_fit_improves_and_a_bad_file_is_a_sentence() {
        let mut lab = FitLab::default();
        let mut settings = FitSettings::default();
        let setup = Setup::default();
        lab.run(&setup, &settings);
        let o = lab.outcome.as_ref().expect("ran").as_ref().expect("fit");
        assert!(
            o.fit.rms < 0.5 * o.fit.initial_rms,
            "{} vs {}",
            o.fit.rms,
            o.fit.initial_rms
        );
        assert_eq!(o.data.len(), SURFACE_POINTS);

        lab.accept(
            Picked {
                name: "bad.csv".into(),
                bytes: Ok(b"s,mu\n0.1,abc\n".to_vec()),
            },
            &mut settings,
        );
        let e = lab
            .outcome
            .as_ref()
            .expect("message")
            .as_ref()
            .err()
            .expect("error");
        assert!(e.starts_with("bad.csv: line 2"), "{e}");
        assert_eq!(
            settings.source,
            Source::Surface(0),
            "a bad file does not replace the data"
        );

        lab.accept(
            Picked {
                name: "good.csv".into(),
                bytes: Ok(b"s,mu\n0.05,0.5\n0.1,0.8\n0.2,0.9\n0.4,0.85\n0.8,0.8\n".to_vec()),
            },
            &mut settings,
        );
        assert_eq!(settings.source, Source::File);
        lab.run(&setup, &settings);
        assert!(matches!(lab.outcome, Some(Ok(_))));
    }
}
