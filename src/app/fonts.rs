//! The app's fonts: subsets of Noto (SIL OFL 1.1, see `assets/fonts/LICENSE.txt`) covering the
//! Latin, Greek and mathematical characters tirelab shows — a twentieth of egui's default fonts,
//! which matters for the size of the web build.

use std::sync::Arc;

use egui::{FontData, FontDefinitions, FontFamily};

const SANS: &[u8] = include_bytes!("../../assets/fonts/NotoSans-Subset.ttf");
const MATH: &[u8] = include_bytes!("../../assets/fonts/NotoSansMath-Subset.ttf");
const SYMBOLS: &[u8] = include_bytes!("../../assets/fonts/NotoSansSymbols2-Subset.ttf");

/// The font definitions: Noto Sans with math and symbol fallbacks, for both families.
pub fn definitions() -> FontDefinitions {
    let mut defs = FontDefinitions::empty();
    for (name, bytes) in [("sans", SANS), ("math", MATH), ("symbols", SYMBOLS)] {
        defs.font_data
            .insert(name.to_owned(), Arc::new(FontData::from_static(bytes)));
    }
    let fallbacks = ["math", "symbols"].map(str::to_owned);
    let family = |first: &str| {
        std::iter::once(first.to_owned())
            .chain(fallbacks.clone())
            .collect()
    };
    defs.families
        .insert(FontFamily::Proportional, family("sans"));
    // no monospace font: tirelab shows no code, and the web build is smaller without one
    defs.families.insert(FontFamily::Monospace, family("sans"));
    defs
}

/// Install the fonts in `ctx`.
pub fn install(ctx: &egui::Context) {
    ctx.set_fonts(definitions());
}
