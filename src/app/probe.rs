//! Where the main widgets are, for the browser end-to-end test: the web build publishes these
//! rectangles (in CSS pixels) as `window.tirelabStats.widgets`, so the test can drag a real slider
//! on the canvas. Natively the tests use AccessKit instead, and nothing is recorded.

use egui::{Id, Rect, Ui};

/// The frame's widget rectangles, by name.
#[derive(Clone, Default)]
pub struct Probe(pub Vec<(String, Rect)>);

fn id() -> Id {
    Id::unique("tirelab_probe")
}

/// Remember `rect` under `name` for this frame (web only).
pub fn record(ui: &Ui, name: impl Into<String>, rect: Rect) {
    if cfg!(target_arch = "wasm32") {
        let name = name.into();
        ui.ctx().data_mut(|d| {
            d.get_temp_mut_or_default::<Probe>(id())
                .0
                .push((name, rect));
        });
    }
}

/// Take this frame's rectangles (and start the next frame empty).
pub fn take(ctx: &egui::Context) -> Probe {
    ctx.data_mut(|d| d.remove_temp::<Probe>(id()))
        .unwrap_or_default()
}
