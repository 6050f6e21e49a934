//! Literature parameter sets, each with where it comes from.

use super::params::{Burckhardt, Kappa, LuGre, Pacejka};

/// A LuGre parameter set from the literature.
#[derive(Clone, Copy, Debug)]
pub struct LuGreSet {
    /// Short name (command line, JSON, menus).
    pub name: &'static str,
    /// A title for menus.
    pub title: &'static str,
    /// Where the numbers come from, and which of them are reconstructed.
    pub provenance: &'static str,
    /// The parameters.
    pub params: LuGre,
}

/// The LuGre sets of MODEL.md.
pub fn lugre_sets() -> [LuGreSet; 2] {
    [
        LuGreSet {
            name: "cdc1999",
            title: "CDC 1999, Table 1 (reconstructed)",
            provenance: "Canudas de Wit & Tsiotras, CDC 1999, Table 1: σ2 = 0.0018 s/m, μs = 0.9 and \
                         v_s = 12.5 m/s are read from the paper; σ0 = 40 1/m, σ1 = 4.9487 s/m, \
                         μc = 0.5 and L = 0.25 m come from a public reconstruction of Fig. 3 (the \
                         OCR lost the rest of the table).",
            params: LuGre::default(),
        },
        LuGreSet {
            name: "deur2001",
            title: "Deur 2001 (IFAC AAC)",
            provenance: "Deur, IFAC Advances in Automotive Control 2001, via secondary sources: \
                         σ0 = 200 1/m, σ1 = 0.25 s/m, σ2 = 0, μc = 0.5, μs = 0.9, v_s = 12.5 m/s, \
                         L = 0.25 m; κ·L ≈ 1.2 and N = 11 cells.",
            params: LuGre {
                sigma0: 200.0,
                sigma1: 0.25,
                sigma2: 0.0,
                kappa: Kappa::Constant(1.2 / 0.25),
                cells: 11,
                ..LuGre::DEFAULT_CONST
            },
        },
    ]
}

/// Where the magic-formula surface sets come from.
pub const PACEJKA_PROVENANCE: &str = "Longitudinal magic-formula sets for dry tarmac, wet tarmac, \
     snow and ice as published in MathWorks' documentation (Tire-Road Interaction) and widely \
     copied.";

/// Where the Burckhardt set comes from.
pub const BURCKHARDT_PROVENANCE: &str =
    "Burckhardt (1993), dry asphalt: c1 = 1.2801, c2 = 23.99, c3 = 0.52.";

/// The magic-formula surface sets, with a title each.
pub fn surfaces() -> [(&'static str, &'static str, Pacejka); 4] {
    [
        ("dry", "dry tarmac", Pacejka::DRY),
        ("wet", "wet tarmac", Pacejka::WET),
        ("snow", "snow", Pacejka::SNOW),
        ("ice", "ice", Pacejka::ICE),
    ]
}

/// Burckhardt's sets (only dry asphalt is shipped).
pub fn burckhardt_sets() -> [(&'static str, Burckhardt); 1] {
    [("dry asphalt", Burckhardt::DRY_ASPHALT)]
}
