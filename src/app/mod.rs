//! The eframe application: the persisted state, the panels and the views.
//!
//! The app asks the core for maps and runs exactly as the command line does ([`derived`]), so
//! what a script prints is what the screen shows.

mod controller_view;
pub mod derived;
pub mod exports;
pub mod files;
pub mod fit_view;
pub mod fonts;
mod help;
mod maps_view;
pub mod params_panel;
pub mod permalink;
pub mod probe;
pub mod state;
pub mod storage;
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

/// Seconds between saves of a changed state.
const SAVE_INTERVAL: f64 = 1.0;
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
    /// Whether the state is saved (the real app; not the tests).
    persist: bool,
    saved: Option<State>,
    last_save: Option<web_time::Instant>,
    /// The fit view's data and result.
    pub fit: fit_view::FitLab,
    /// The "Open link" field.
    link_text: String,
    /// Where the central view was drawn (the PNG export's region).
    central_rect: egui::Rect,
    /// A PNG export waiting for its screenshot: file name, and whether it was requested.
    pending_shot: Option<(String, bool)>,
    /// Where the screenshot arrives.
    shot: std::sync::Arc<std::sync::Mutex<Option<std::sync::Arc<egui::ColorImage>>>>,
    /// The permalink of the last state it was computed for.
    link: Option<(State, String)>,
}

impl TireLab {
    /// The app from eframe's creation context: registers the wheel pipeline and restores the
    /// saved state (defaults with a notice when it is unreadable); saves it as it changes.
    pub fn new(cc: &eframe::CreationContext<'_>) -> Self {
        Self::prepare(cc);
        #[allow(unused_mut)]
        let (mut state, mut notice) = State::restore(storage::load().as_deref());
        #[cfg(target_arch = "wasm32")]
        if let Some(link) = web::location_hash() {
            match permalink::decode(&link, &state) {
                Ok(s) => {
                    state = s;
                    notice = Some("Opened the setup from the link.".to_string());
                }
                Err(e) => {
                    state = State {
                        show_help: state.show_help,
                        ..State::default()
                    };
                    notice = Some(format!(
                        "The link could not be opened: {e}. Defaults were loaded."
                    ));
                }
            }
        }
        let mut app = Self::with_state(state, notice);
        app.persist = true;
        app
    }

    /// The app with `state` that neither reads nor writes the saved state (tests).
    pub fn ephemeral(cc: &eframe::CreationContext<'_>, state: State) -> Self {
        Self::prepare(cc);
        Self::with_state(state, None)
    }

    /// Fonts and the wheel pipeline.
    fn prepare(cc: &eframe::CreationContext<'_>) {
        fonts::install(&cc.egui_ctx);
        if let Some(rs) = cc.wgpu_render_state.as_ref() {
            WheelPipeline::register(rs);
            #[cfg(target_arch = "wasm32")]
            web::set_backend(match rs.adapter.get_info().backend {
                wgpu::Backend::BrowserWebGpu => "BrowserWebGpu",
                wgpu::Backend::Gl => "Gl",
                _ => "other",
            });
        }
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
            persist: false,
            saved: None,
            last_save: None,
            fit: fit_view::FitLab::default(),
            link_text: String::new(),
            central_rect: egui::Rect::NOTHING,
            pending_shot: None,
            shot: std::sync::Arc::default(),
            link: None,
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
            ui.separator();
            self.link_menu(ui);
            self.export_menu(ui);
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
            View::Controller => controller_view::show(
                ui,
                &mut self.state.setup,
                &self.derived,
                self.state.show_help,
            ),
            View::Fit => {
                let applied = fit_view::show(
                    ui,
                    &mut self.fit,
                    &mut self.state.fit,
                    &self.state.setup,
                    self.state.show_help,
                );
                if let Some(s) = applied {
                    self.state.setup = s;
                    self.notice = Some(
                        "The fitted values are now the lab's parameters (Undo reverts)."
                            .to_string(),
                    );
                }
            }
        }
    }

    /// The permalink fragment of the current state, encoded again only when the state changed.
    fn link_fragment(&mut self) -> &str {
        if self.link.as_ref().is_none_or(|(s, _)| *s != self.state) {
            self.link = Some((self.state.clone(), permalink::encode(&self.state)));
        }
        self.link.as_ref().map_or("", |(_, f)| f.as_str())
    }

    /// "Copy link" and "Open link": the whole setup as a URL (see [`permalink`]).
    fn link_menu(&mut self, ui: &mut Ui) {
        let menu = ui.menu_button("Link", |ui| {
            let fragment = self.link_fragment().to_string();
            let copy = ui
                .button("Copy link to this setup")
                .on_hover_text("The URL reopens exactly this setup, view and settings");
            probe::record(ui, "button:copy-link", copy.rect);
            if copy.clicked() {
                #[cfg(target_arch = "wasm32")]
                let link =
                    web::set_location_hash(&fragment).unwrap_or_else(|| format!("#{fragment}"));
                #[cfg(not(target_arch = "wasm32"))]
                let link = format!("#{fragment}");
                ui.ctx().copy_text(link.clone());
                self.notice = Some(format!("Link copied ({} characters).", link.len()));
                ui.close();
            }
            ui.label(RichText::new("Open a link (paste it here):").small());
            let edit = ui.add(
                egui::TextEdit::singleline(&mut self.link_text)
                    .hint_text("https://…/#1.…")
                    .desired_width(240.0),
            );
            let enter = edit.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
            if ui.button("Open").clicked() || enter {
                match permalink::decode(&self.link_text, &self.state) {
                    Ok(s) => {
                        self.state = s;
                        self.notice = Some("Opened the setup from the link.".to_string());
                        self.link_text.clear();
                        ui.close();
                    }
                    Err(e) => self.notice = Some(format!("The link could not be opened: {e}.")),
                }
            }
        });
        probe::record(ui, "button:link", menu.response.rect);
    }

    /// Export the setup, the curves, the runs or a picture of the view.
    fn export_menu(&mut self, ui: &mut Ui) {
        let menu = ui.menu_button("⬇ Export", |ui| {
            let mut out = Vec::new();
            if export_button(
                ui,
                "Setup (JSON)",
                "setup",
                "Loadable by the command line: tirelab sim --params tirelab-setup.json",
            ) {
                out.push(Ok(exports::setup_json(&self.state.setup)));
            }
            if export_button(
                ui,
                "μ–s curves (CSV)",
                "curves",
                "The curves of the μ–s view",
            ) {
                out.push(exports::curves_csv(&self.derived.curves));
            }
            if export_button(
                ui,
                "Time series (CSV)",
                "runs",
                "Both runs of the time view, the columns of 'tirelab sim'",
            ) {
                self.derived.update_runs(&self.state.setup);
                match &self.derived.runs {
                    Some(Ok(runs)) => out.extend(exports::runs_csv(runs).into_iter().map(Ok)),
                    Some(Err(e)) => out.push(Err(format!("the runs failed: {e}"))),
                    None => out.push(Err("the runs have not been computed".to_string())),
                }
            }
            if export_button(
                ui,
                "This view (PNG)",
                "png",
                "A picture of the plots or the wheel, at the screen's resolution",
            ) {
                let name = format!(
                    "tirelab-{}.png",
                    match self.state.view {
                        View::Maps => "mu-s",
                        View::Time => "time",
                        View::Wheel => "wheel",
                        View::Controller => "controller",
                        View::Fit => "fit",
                    }
                );
                // the picture is taken next frame, once this menu has closed
                self.pending_shot = Some((name, false));
                ui.ctx().request_repaint();
                ui.close();
            }
            if !out.is_empty() {
                self.notice = Some(
                    out.into_iter()
                        .map(|e| e.and_then(|e| files::save(&e.name, e.mime, &e.bytes)))
                        .map(|r| r.unwrap_or_else(|e| format!("Export failed: {e}.")))
                        .collect::<Vec<_>>()
                        .join(" "),
                );
                ui.close();
            }
        });
        probe::record(ui, "button:export", menu.response.rect);
    }

    /// Turn a requested screenshot into the PNG of the central view.
    fn take_screenshot(&mut self, ui: &Ui) {
        match &mut self.pending_shot {
            None => return,
            Some((_, requested)) if !*requested => {
                *requested = true;
                let slot = self.shot.clone();
                let ctx = ui.ctx().clone();
                ui.ctx().request_screenshot(move |image| {
                    if let Ok(mut s) = slot.lock() {
                        *s = Some(image);
                    }
                    ctx.request_repaint();
                });
                return;
            }
            Some(_) => {}
        }
        let image = self.shot.lock().ok().and_then(|mut s| s.take());
        let Some(image) = image else {
            return;
        };
        let Some((name, _)) = self.pending_shot.take() else {
            return;
        };
        let ppp = ui.ctx().pixels_per_point();
        let region = image.region(&self.central_rect, Some(ppp));
        self.notice = Some(
            files::png(&region)
                .and_then(|bytes| files::save(&name, "image/png", &bytes))
                .unwrap_or_else(|e| format!("Export failed: {e}.")),
        );
    }

    /// Save the state when it changed (at most every [`SAVE_INTERVAL`] unless `now`; a later
    /// frame is requested for a change that has to wait).
    fn save_state(&mut self, ctx: Option<&egui::Context>, now: bool) {
        if !self.persist || self.saved.as_ref() == Some(&self.state) {
            return;
        }
        let waited = self
            .last_save
            .map_or(f64::INFINITY, |t| t.elapsed().as_secs_f64());
        if !now && waited < SAVE_INTERVAL {
            if let Some(ctx) = ctx {
                ctx.request_repaint_after(std::time::Duration::from_secs_f64(
                    SAVE_INTERVAL - waited,
                ));
            }
            return;
        }
        if let Ok(text) = serde_json::to_string(&self.state)
            && let Err(e) = storage::save(&text)
        {
            self.notice = Some(format!("The state could not be saved: {e}."));
        }
        self.saved = Some(self.state.clone());
        self.last_save = Some(web_time::Instant::now());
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
        if !matches!(self.state.view, View::Maps | View::Fit) || self.state.maps.paths {
            self.derived.update_runs(&self.state.setup);
        }
        if self.state.view == View::Controller {
            self.derived.update_chatter(&self.state.setup);
        }
        if self.state.view == View::Wheel && self.state.playback.patch {
            self.derived.update_patch(&self.state.setup);
        }
    }
}

/// A button of the Export menu (its rectangle published as `button:export-{name}`).
fn export_button(ui: &mut Ui, label: &str, name: &str, hover: &str) -> bool {
    let r = ui.button(label).on_hover_text(hover);
    probe::record(ui, format!("button:export-{name}"), r.rect);
    r.clicked()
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
        self.take_screenshot(ui);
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
                    self.central_rect = ui.clip_rect();
                    self.central(ui);
                });
            });
        } else {
            egui::Panel::left("params")
                .resizable(true)
                .default_size(330.0)
                .show(ui, |ui| {
                    let applied = egui::ScrollArea::vertical()
                        .show(ui, |ui| {
                            params_panel::show(ui, &mut self.state.setup, &mut self.notice)
                        })
                        .inner;
                    self.after_preset(applied);
                });
            egui::CentralPanel::default().show(ui, |ui| {
                self.central_rect = ui.max_rect();
                self.central(ui);
            });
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
        self.save_state(Some(ui.ctx()), false);
        let widgets = probe::take(ui.ctx());
        #[cfg(target_arch = "wasm32")]
        {
            self.link_fragment();
            web::publish_stats(
                self.frame_ms,
                &self.derived,
                &widgets,
                self.notice.as_deref(),
                self.link.as_ref().map_or("", |(_, f)| f.as_str()),
                self.fit.rms(),
            );
        }
        let _ = widgets;
    }

    fn on_exit(&mut self) {
        self.save_state(None, true);
    }
}
