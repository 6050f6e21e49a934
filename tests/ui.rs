//! UI tests with egui_kittest on its wgpu renderer (lavapipe in CI): snapshots of the views and
//! interactions through AccessKit labels.
#![cfg(feature = "app")]
#![allow(clippy::float_cmp, reason = "exact values are asserted on purpose")]

use egui::accesskit::Role;
use egui_kittest::kittest::Queryable as _;
use egui_kittest::{Harness, SnapshotOptions};
use tirelab::app::TireLab;
use tirelab::app::state::{Family, State, View};

/// Snapshot comparison: dify's colour threshold and no failing pixel beyond it.
fn options() -> SnapshotOptions {
    SnapshotOptions::new().threshold(0.6).max_failed_pixels(0)
}

fn harness(state: State, size: [f32; 2]) -> Harness<'static, TireLab> {
    Harness::builder()
        .with_size(size)
        .with_pixels_per_point(1.0)
        .wgpu()
        .build_eframe(move |cc| {
            let mut app = TireLab::new(cc);
            app.state = state;
            app.show_timings = false;
            app
        })
}

#[test]
fn first_screen_snapshot() {
    let mut h = harness(
        State {
            show_help: false,
            ..State::default()
        },
        [1000.0, 640.0],
    );
    h.run();
    h.snapshot_options("maps_surfaces", &options());
}

#[test]
fn dragging_the_b_slider_changes_the_plotted_curve() {
    let mut h = harness(State::default(), [1000.0, 700.0]);
    h.run();
    let before = h.state().derived.curves[0].points.clone();
    let b_before = h.state().state.setup.pacejka.b;
    let rect = h.get_by_role_and_label(Role::Slider, "B").rect();
    let y = rect.center().y;
    h.drag_at(egui::pos2(rect.left() + 8.0, y));
    h.run();
    h.hover_at(egui::pos2(rect.left() + 60.0, y));
    h.run();
    h.drop_at(egui::pos2(rect.left() + 60.0, y));
    h.run();
    let app = h.state();
    assert!(
        app.state.setup.pacejka.b > b_before,
        "B did not grow: {}",
        app.state.setup.pacejka.b
    );
    let after = &app.derived.curves[0].points;
    assert_eq!(before.len(), after.len());
    let moved = before
        .iter()
        .zip(after)
        .filter(|(a, b)| (a.y - b.y).abs() > 1e-9)
        .count();
    assert!(
        moved > before.len() / 2,
        "only {moved} of {} points moved",
        before.len()
    );
}

#[test]
fn picking_a_preset_and_undoing_it() {
    let mut h = harness(State::default(), [1000.0, 700.0]);
    h.run();
    h.get_by_label("parameter sets").click();
    h.run();
    h.get_by_label("Deur 2001 (IFAC AAC)").click();
    h.run();
    assert_eq!(h.state().state.setup.lugre.sigma0, 200.0);
    assert!(h.state().notice.as_deref().unwrap_or("").contains("Deur"));
    h.get_by_label("⟲ Undo").click();
    h.run();
    assert_eq!(h.state().state.setup.lugre.sigma0, 40.0);
}

#[test]
fn views_switch_by_their_tabs() {
    let mut h = harness(State::default(), [1000.0, 700.0]);
    h.run();
    h.get_by_label("Time histories").click();
    h.run();
    assert_eq!(h.state().state.view, View::Time);
    assert!(h.state().derived.ok_runs().is_some());
    h.get_by_label("Wheel (Fig. 6)").click();
    h.run();
    assert_eq!(h.state().state.view, View::Wheel);
    let _ = Family::Theta;
}
