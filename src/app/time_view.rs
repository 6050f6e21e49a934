//! The time view: the static and dynamic runs of the traction controller together (Figs. 4-5),
//! on linked time axes with a shared cursor, and their key numbers.

use egui::{Grid, RichText, Ui};
use egui_plot::{Legend, Line, Plot, PlotPoints};

use super::derived::{Derived, Runs};
use super::help;
use super::theme;
use crate::sim::Series;

/// One plotted quantity.
struct Quantity {
    title: &'static str,
    unit: &'static str,
    get: fn(&Series) -> Vec<[f64; 2]>,
}

fn pairs(t: &[f64], y: impl Iterator<Item = f64>) -> Vec<[f64; 2]> {
    t.iter().copied().zip(y).map(|(t, y)| [t, y]).collect()
}

const QUANTITIES: [Quantity; 6] = [
    Quantity {
        title: "torque u",
        unit: "N m",
        get: |s| pairs(&s.t, s.torque.iter().copied()),
    },
    Quantity {
        title: "slip s",
        unit: "",
        get: |s| pairs(&s.t, s.s.iter().copied()),
    },
    Quantity {
        title: "friction force F",
        unit: "N",
        get: |s| pairs(&s.t, s.force.iter().copied()),
    },
    Quantity {
        title: "speed v",
        unit: "m/s",
        get: |s| pairs(&s.t, s.v.iter().copied()),
    },
    Quantity {
        title: "sliding variable S",
        unit: "m/s",
        get: |s| pairs(&s.t, s.sliding.iter().copied()),
    },
    Quantity {
        title: "distance x",
        unit: "m",
        get: |s| pairs(&s.t, s.x.iter().copied()),
    },
];

/// Draw the view.
pub fn show(ui: &mut Ui, derived: &Derived, show_help: bool, r: f64) {
    if show_help {
        help::panel(ui, help::TIME);
    }
    let runs = match &derived.runs {
        Some(Ok(runs)) => runs,
        Some(Err(e)) => {
            ui.label(RichText::new(format!("The run failed: {e}")).color(theme::WARN));
            return;
        }
        None => return,
    };
    numbers(ui, runs);
    let link = egui::Id::unique("time_link");
    let columns = if ui.available_width() > 700.0 { 2 } else { 1 };
    let plot_h = ((ui.available_height() - 20.0)
        / (QUANTITIES.len() as f32 / columns as f32).ceil())
    .clamp(120.0, 260.0);
    Grid::new("time_plots").num_columns(columns).show(ui, |ui| {
        for (i, q) in QUANTITIES.iter().enumerate() {
            let width = ui.available_width().min(if columns == 2 {
                0.5 * ui.ctx().content_rect().width()
            } else {
                f32::INFINITY
            });
            ui.vertical(|ui| {
                ui.set_width(width.max(200.0) - 20.0);
                Plot::new(q.title)
                    .height(plot_h)
                    .legend(Legend::default())
                    .link_axis(link, [true, false])
                    .link_cursor(link, [true, false])
                    .x_axis_label("t (s)")
                    .y_axis_label(if q.unit.is_empty() {
                        q.title.to_string()
                    } else {
                        format!("{} ({})", q.title, q.unit)
                    })
                    .allow_scroll(false)
                    .show(ui, |plot| {
                        plot.line(
                            Line::new(
                                "static (Fig. 4)",
                                PlotPoints::from((q.get)(&runs.runs.fixed.series)),
                            )
                            .color(theme::STATIC),
                        );
                        plot.line(
                            Line::new(
                                "dynamic (Fig. 5)",
                                PlotPoints::from((q.get)(&runs.runs.dynamic.series)),
                            )
                            .color(theme::DYNAMIC),
                        );
                        if q.title == "speed v" {
                            for (name, run, color) in [
                                ("rω static", &runs.runs.fixed.series, theme::STATIC),
                                ("rω dynamic", &runs.runs.dynamic.series, theme::DYNAMIC),
                            ] {
                                let pts = pairs(&run.t, run.omega.iter().map(|w| w * r));
                                plot.line(
                                    Line::new(name, PlotPoints::from(pts))
                                        .color(color.gamma_multiply(0.6))
                                        .style(egui_plot::LineStyle::dashed_loose()),
                                );
                            }
                        }
                    });
            });
            if (i + 1) % columns == 0 {
                ui.end_row();
            }
        }
    });
}

fn numbers(ui: &mut Ui, runs: &Runs) {
    let (a, b) = (&runs.fixed, &runs.dynamic);
    Grid::new("time_numbers").striped(true).show(ui, |ui| {
        ui.label("");
        ui.label(RichText::new("static (Fig. 4)").color(theme::STATIC));
        ui.label(RichText::new("dynamic (Fig. 5)").color(theme::DYNAMIC));
        ui.label("dynamic / static");
        ui.end_row();
        let row = |ui: &mut Ui, name: &str, x: f64, y: f64, unit: &str, digits: usize| {
            ui.label(name);
            ui.label(format!("{x:.digits$} {unit}"));
            ui.label(format!("{y:.digits$} {unit}"));
            ui.label(if x.abs() > 0.0 {
                format!("{:.2}", y / x)
            } else {
                "–".into()
            });
            ui.end_row();
        };
        row(
            ui,
            "peak |F| during the transient",
            a.peak_force.0,
            b.peak_force.0,
            "N",
            0,
        );
        row(
            ui,
            "steady-state F (last 20 %)",
            a.steady_force,
            b.steady_force,
            "N",
            0,
        );
        row(ui, "final slip", a.final_slip, b.final_slip, "", 4);
        row(ui, "distance travelled", a.distance, b.distance, "m", 3);
    });
}
