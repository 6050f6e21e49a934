//! The wheel view (Fig. 6): both wheels of the comparison rolling at true scale, drawn by the wgpu
//! pass, with playback (play / pause, slow motion down to 1/100, scrubbing).

use egui::{Align2, FontId, RichText, Sense, Ui, Vec2};

use super::derived::Derived;
use super::help;
use super::state::Playback;
use super::theme;
use crate::render::wheel_pass::WheelCallback;
use crate::render::wheel_scene::{Lane, Palette, build};

/// Playback rates offered (simulated seconds per second).
const RATES: [(f64, &str); 6] = [
    (1.0, "1×"),
    (0.5, "1/2"),
    (0.2, "1/5"),
    (0.05, "1/20"),
    (0.02, "1/50"),
    (0.01, "1/100"),
];

/// Advance playback by the frame's time; returns whether a repaint is needed.
pub fn advance(playback: &mut Playback, dt_real: f64, t_end: f64) -> bool {
    if !playback.playing {
        return false;
    }
    playback.t += dt_real * playback.rate;
    if playback.t >= t_end {
        playback.t = t_end;
        playback.playing = false;
    }
    true
}

/// The playback controls.
pub fn controls(ui: &mut Ui, playback: &mut Playback, t_end: f64) {
    ui.horizontal_wrapped(|ui| {
        let label = if playback.playing {
            "⏸ pause"
        } else {
            "▶ play"
        };
        let button = ui.button(label).on_hover_text("Play or pause (space)");
        super::probe::record(ui, "button:play", button.rect);
        let space =
            ui.memory(|m| m.focused().is_none()) && ui.input(|i| i.key_pressed(egui::Key::Space));
        if button.clicked() || space {
            if !playback.playing && playback.t >= t_end {
                playback.t = 0.0;
            }
            playback.playing = !playback.playing;
        }
        if ui
            .button("⏮ start")
            .on_hover_text("Back to t = 0")
            .clicked()
        {
            playback.t = 0.0;
        }
        egui::ComboBox::from_id_salt("rate")
            .selected_text(
                RATES
                    .iter()
                    .find(|r| (r.0 - playback.rate).abs() < 1e-12)
                    .map_or("?", |r| r.1),
            )
            .show_ui(ui, |ui| {
                for (rate, label) in RATES {
                    ui.selectable_value(&mut playback.rate, rate, label);
                }
            })
            .response
            .on_hover_text("Playback speed: simulated time per real time");
        ui.label("speed");
        playback.t = playback.t.clamp(0.0, t_end);
        let scrub = ui
            .add(
                egui::Slider::new(&mut playback.t, 0.0..=t_end)
                    .text("t s")
                    .max_decimals(4),
            )
            .on_hover_text("Scrub through the run");
        super::probe::record(ui, "slider:t", scrub.rect);
    });
}

/// Draw the view.
pub fn show(ui: &mut Ui, derived: &Derived, playback: &mut Playback, show_help: bool, r: f64) {
    if show_help {
        help::panel(ui, help::WHEEL);
    }
    let Some(runs) = derived.ok_runs() else {
        if let Some(Err(e)) = &derived.runs {
            ui.label(RichText::new(format!("The run failed: {e}")).color(theme::WARN));
        }
        return;
    };
    let t_end = runs.runs.dynamic.series.t.last().copied().unwrap_or(0.0);
    controls(ui, playback, t_end);
    let size = Vec2::new(ui.available_width(), ui.available_height().max(160.0));
    wheel_canvas(ui, derived, playback.t, size, r);
}

/// The wgpu picture itself, `size` points large.
pub fn wheel_canvas(ui: &mut Ui, derived: &Derived, t: f64, size: Vec2, r: f64) {
    let Some(runs) = derived.ok_runs() else {
        return;
    };
    let (rect, _response) = ui.allocate_exact_size(size, Sense::hover());
    let dark = ui.visuals().dark_mode;
    let palette = if dark {
        Palette {
            ground: [150, 150, 150, 255],
            tire: [40, 40, 44, 255],
            rim: [95, 98, 105, 255],
            spokes: [210, 210, 215, 255],
        }
    } else {
        Palette {
            ground: [90, 90, 90, 255],
            tire: [45, 45, 50, 255],
            rim: [170, 172, 178, 255],
            spokes: [30, 30, 35, 255],
        }
    };
    let lanes = [
        Lane {
            series: &runs.runs.fixed.series,
            color: theme::rgba(theme::STATIC),
        },
        Lane {
            series: &runs.runs.dynamic.series,
            color: theme::rgba(theme::DYNAMIC),
        },
    ];
    let (mesh, layout) = build(
        &lanes,
        t,
        r,
        [f64::from(rect.width()), f64::from(rect.height())],
        &palette,
    );
    let Some(camera) = layout.camera else { return };
    let painter = ui.painter_at(rect);
    painter.add(
        WheelCallback {
            id: 1,
            rect,
            camera,
            mesh,
        }
        .into_shape(),
    );
    // labels on top, in egui
    let to_screen = |p: [f64; 2]| {
        egui::pos2(
            rect.min.x + ((p[0] - camera.world_min[0]) * camera.points_per_m) as f32,
            rect.max.y - ((p[1] - camera.world_min[1]) * camera.points_per_m) as f32,
        )
    };
    let text_color = ui.visuals().text_color();
    for (pos, metres) in &layout.markers {
        painter.text(
            to_screen(*pos) + Vec2::new(0.0, 2.0),
            Align2::CENTER_TOP,
            format!("{metres} m"),
            FontId::proportional(11.0),
            text_color,
        );
    }
    let names = [
        ("static (Fig. 4)", theme::STATIC, &runs.fixed),
        ("dynamic (Fig. 5)", theme::DYNAMIC, &runs.dynamic),
    ];
    for ((label_pos, _), (name, color, summary)) in layout.lanes.iter().zip(names) {
        let s = &runs.runs.fixed.series;
        let _ = s;
        painter.text(
            to_screen(*label_pos) + Vec2::new(6.0, 0.0),
            Align2::LEFT_TOP,
            format!("{name}: x(t_end) = {:.3} m", summary.distance),
            FontId::proportional(13.0),
            color,
        );
    }
    painter.text(
        rect.right_top() + Vec2::new(-6.0, 4.0),
        Align2::RIGHT_TOP,
        format!("t = {t:.4} s"),
        FontId::monospace(13.0),
        text_color,
    );
}
