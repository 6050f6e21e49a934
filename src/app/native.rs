//! The native window.

use std::process::ExitCode;

/// Open the app in a native window.
pub fn run() -> ExitCode {
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("tirelab")
            .with_inner_size([1280.0, 800.0])
            .with_min_inner_size([360.0, 480.0]),
        renderer: eframe::Renderer::Wgpu,
        ..Default::default()
    };
    match eframe::run_native(
        "tirelab",
        options,
        Box::new(|cc| Ok(Box::new(super::TireLab::new(cc)))),
    ) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!(
                "tirelab: cannot open the window: {e} (for headless use, see 'tirelab --help')"
            );
            ExitCode::from(1)
        }
    }
}
