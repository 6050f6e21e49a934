//! The eframe application: the persisted state, the panels and the views.
//!
//! The app asks the core for maps and runs exactly as the command line does ([`derived`]), so
//! what a script prints is what the screen shows.

pub mod derived;
pub mod fonts;
mod help;
mod maps_view;
pub mod params_panel;
pub mod probe;
pub mod state;
mod theme;
mod time_view;
pub mod wheel_view;

#[cfg(not(target_arch = "wasm32"))]
pub mod native;
#[cfg(target_arch = "wasm32")]
pub mod web;

use egui::{RichText, Ui};

use derived::Derived;
use state::{State, View};

use crate::render::wheel_pass::WheelPipeline;
use crate::sim::Setup;

/// Key of the persisted state in eframe's storage.
pub const STORAGE_KEY: &str = "tirelab_state";
/// Most undo steps kept.
const UNDO_DEPTH: usize = 100;
/// Below this width (points) the panels stack.
pub const NARROW: f32 = 760.0;

/// The app.
pub struct TireLab {
    /// Everything persisted.
    pub state: State,
    /// Cached results.
    pub derived: Derived,
    undo: Vec<Setup>,
    redo: Vec<Setup>,
    committed: Setup,
    /// A message for the user (a restored-state notice, a preset's provenance).
    pub notice: Option<String>,
    /// Smoothed CPU time of the last frames (ms).
    pub frame_ms: f64,
    last_frame: Option<web_time::Instant>,
    show_params_narrow: bool,
    /// Whether the status bar shows timings (off in snapshot tests, where they would differ).
    pub show_timings: bool,
}

impl TireLab {
    /// The app from eframe's creation context: registers the wheel pipeline and restores the
    /// saved state (defaults with a notice when it is unreadable).
    pub fn new(cc: &eframe::CreationContext<'_>) -> Self {
        fonts::install(&cc.egui_ctx);
        if let Some(rs) = cc.wgpu_render_state.as_ref() {
            WheelPipeline::register(rs);
            #[cfg(target_arch = "wasm32")]
            web::set_backend(format!("{:?}", rs.adapter.get_info().backend));
        }
        let saved = cc.storage.and_then(|s| s.get_string(STORAGE_KEY));
        let (state, notice) = State::restore(saved.as_deref());
        Self::with_state(state, notice)
    }

    /// The app with a given state (tests, permalinks).
    pub fn with_state(state: State, notice: Option<String>) -> Self {
        Self {
            committed: state.setup,
            state,
            derived: Derived::default(),
            undo: Vec::new(),
            redo: Vec::new(),
            notice,
            frame_ms: 0.0,
            last_frame: None,
            show_params_narrow: false,
            show_timings: true,
        }
    }

    /// Record the setup for undo once a change is complete (not at every frame of a drag).
    fn commit(&mut self, ui: &Ui) {
        let dragging = ui.input(|i| i.pointer.any_down());
        if !dragging && self.state.setup != self.committed {
            self.undo.push(self.committed);
            if self.undo.len() > UNDO_DEPTH {
                self.undo.remove(0);
            }
            self.redo.clear();
            self.committed = self.state.setup;
        }
    }

    /// Undo the last change.
    pub fn undo(&mut self) {
        if let Some(prev) = self.undo.pop() {
            self.redo.push(self.state.setup);
            self.state.setup = prev;
            self.committed = prev;
        }
    }

    /// Redo the last undone change.
    pub fn redo(&mut self) {
        if let Some(next) = self.redo.pop() {
            self.undo.push(self.state.setup);
            self.state.setup = next;
            self.committed = next;
        }
    }

    fn top_bar(&mut self, ui: &mut Ui) {
        ui.horizontal_wrapped(|ui| {
            ui.heading("tirelab");
            ui.label(RichText::new("dynamic tire friction, Canudas de Wit & Tsiotras 1999").weak());
            ui.separator();
            for v in View::ALL {
                let r = ui.selectable_value(&mut self.state.view, v, v.label());
                probe::record(ui, format!("tab:{}", v.label()), r.rect);
            }
            ui.separator();
            ui.toggle_value(&mut self.state.show_help, "❓ Explain")
                .on_hover_text("Show what each view is and what to try");
            if ui
                .add_enabled(!self.undo.is_empty(), egui::Button::new("⟲ Undo"))
                .on_hover_text("Undo the last change (Ctrl+Z)")
                .clicked()
            {
                self.undo();
            }
            if ui
                .add_enabled(!self.redo.is_empty(), egui::Button::new("⟳ Redo"))
                .on_hover_text("Redo (Ctrl+Shift+Z)")
                .clicked()
            {
                self.redo();
            }
            if ui
                .button("Reset")
                .on_hover_text("All parameters back to the paper's example")
                .clicked()
            {
                self.state.setup = Setup::default();
            }
        });
        if let Some(n) = self.notice.clone() {
            ui.horizontal_wrapped(|ui| {
                ui.label(RichText::new(n).small());
                if ui.small_button("✕").on_hover_text("Dismiss").clicked() {
                    self.notice = None;
                }
            });
        }
    }

    fn diagnostics(&self, ui: &mut Ui) {
        if !self.show_timings {
            ui.label(RichText::new("timings hidden").small().weak());
            return;
        }
        ui.label(
            RichText::new(format!(
                "frame {:.2} ms · maps {:.2} ms · runs {:.2} ms",
                self.frame_ms, self.derived.maps_ms, self.derived.runs_ms
            ))
            .small()
            .weak(),
        )
        .on_hover_text("CPU time of the last frame and of the last recomputations");
    }

    fn central(&mut self, ui: &mut Ui) {
        let r = self.state.setup.wheel.r;
        match self.state.view {
            View::Maps => maps_view::show(
                ui,
                &mut self.state.setup,
                &mut self.state.maps,
                &self.derived,
                self.state.show_help,
            ),
            View::Time => {
                time_view::show(
                    ui,
                    &self.derived,
                    &mut self.state.playback,
                    self.state.show_help,
                );
            }
            View::Wheel => {
                wheel_view::show(
                    ui,
                    &self.derived,
                    &mut self.state.playback,
                    self.state.show_help,
                    r,
                );
            }
        }
    }

    /// A figure preset also shows its figure.
    fn after_preset(&mut self, applied: Option<&'static str>) {
        use crate::model::{Mode, StaticMap};
        match applied {
            Some("fig3") => {
                self.state.view = View::Maps;
                self.state.maps.family = state::Family::Theta;
                self.state.maps.model = StaticMap::Distributed;
                self.state.maps.mode = Mode::Braking;
                self.state.maps.speed = 20.0;
            }
            Some("fig4" | "fig5") => self.state.view = View::Time,
            Some("fig6") => {
                self.state.view = View::Wheel;
                self.state.playback.t = self.state.setup.scenario.t_end;
            }
            _ => {}
        }
    }

    fn keyboard(&mut self, ui: &Ui) {
        let (undo, redo) = ui.input_mut(|i| {
            let redo = i.consume_key(
                egui::Modifiers::COMMAND | egui::Modifiers::SHIFT,
                egui::Key::Z,
            );
            let undo = i.consume_key(egui::Modifiers::COMMAND, egui::Key::Z);
            (undo, redo)
        });
        if redo {
            self.redo();
        } else if undo {
            self.undo();
        }
    }

    fn update_derived(&mut self) {
        self.derived
            .update_maps(&self.state.setup, &self.state.maps);
        if self.state.view != View::Maps {
            self.derived.update_runs(&self.state.setup);
        }
    }
}

impl eframe::App for TireLab {
    fn ui(&mut self, ui: &mut Ui, _frame: &mut eframe::Frame) {
        let start = web_time::Instant::now();
        let now = start;
        let dt = self
            .last_frame
            .map_or(0.0, |l| (now - l).as_secs_f64())
            .min(0.1);
        self.last_frame = Some(now);
        self.keyboard(ui);
        self.update_derived();
        if let Some(runs) = self.derived.ok_runs() {
            let t_end = runs.runs.dynamic.series.t.last().copied().unwrap_or(0.0);
            if self.state.view == View::Wheel
                && wheel_view::advance(&mut self.state.playback, dt, t_end)
            {
                ui.ctx().request_repaint();
            }
        }

        let narrow = ui.available_width() < NARROW;
        egui::Panel::top("top").show(ui, |ui| self.top_bar(ui));
        egui::Panel::bottom("status").show(ui, |ui| self.diagnostics(ui));
        if narrow {
            egui::CentralPanel::default().show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| {
                    ui.toggle_value(&mut self.show_params_narrow, "☰ Parameters")
                        .on_hover_text("Show or hide every parameter");
                    if self.show_params_narrow {
                        let applied =
                            params_panel::show(ui, &mut self.state.setup, &mut self.notice);
                        self.after_preset(applied);
                        ui.separator();
                    }
                    ui.set_min_height(480.0);
                    self.central(ui);
                });
            });
        } else {
            egui::Panel::left("params")
                .resizable(true)
                .default_size(330.0)
                .show(ui, |ui| {
                    egui::ScrollArea::vertical().show(ui, |ui| {
                        params_panel::show(ui, &mut self.state.setup, &mut self.notice);
                    });
                });
            egui::CentralPanel::default().show(ui, |ui| self.central(ui));
        }
        self.commit(ui);
        // what the sliders changed this frame shows in this frame
        if self.state.setup != self.committed || self.derived.curves.is_empty() {
            self.update_derived();
        }
        let ms = start.elapsed().as_secs_f64() * 1e3;
        self.frame_ms = if self.frame_ms == 0.0 {
            ms
        } else {
            0.8 * self.frame_ms + 0.2 * ms
        };
        let widgets = probe::take(ui.ctx());
        #[cfg(target_arch = "wasm32")]
        web::publish_stats(
            self.frame_ms,
            &self.derived,
            &widgets,
            self.notice.as_deref(),
        );
        let _ = widgets;
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        if let Ok(text) = serde_json::to_string(&self.state) {
            storage.set_string(STORAGE_KEY, text);
        }
    }
}
