//! The static (steady-state, memory-less) friction maps, one enum over all of them.

use serde::{Deserialize, Serialize};

use super::params::{Burckhardt, LuGre, Pacejka};
use super::slip::{relative_velocity, signed_slip};
use super::{burckhardt, distributed, lugre, pacejka};

/// Every parameter a static map may need, bundled.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Tire {
    /// LuGre parameters (lumped, κ, distributed, cells).
    pub lugre: LuGre,
    /// Magic-formula parameters.
    pub pacejka: Pacejka,
    /// Burckhardt parameters.
    pub burckhardt: Burckhardt,
}

/// A static map `μ(v, ω)`: a function of the slip alone (magic formula, Burckhardt) or of the
/// speeds (the LuGre steady states).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum StaticMap {
    /// The magic formula (Section 2.1).
    Pacejka,
    /// Burckhardt's map.
    Burckhardt,
    /// Steady state of the lumped model (4)-(5): `sgn(v_r) g + σ2 v_r`.
    Lumped,
    /// Steady state of the average lumped model with κ.
    Kappa,
    /// The distributed closed form (12) — the paper's "static" model of Fig. 4.
    #[default]
    Distributed,
    /// The exact steady state of the N-cell discretisation.
    Cells,
}

impl StaticMap {
    /// All maps, in menu order.
    pub const ALL: [Self; 6] = [
        Self::Pacejka,
        Self::Burckhardt,
        Self::Lumped,
        Self::Kappa,
        Self::Distributed,
        Self::Cells,
    ];

    /// The name used on the command line and in JSON.
    pub fn name(self) -> &'static str {
        match self {
            Self::Pacejka => "pacejka",
            Self::Burckhardt => "burckhardt",
            Self::Lumped => "lumped",
            Self::Kappa => "kappa",
            Self::Distributed => "distributed",
            Self::Cells => "cells",
        }
    }

    /// A label for plots and menus.
    pub fn label(self) -> &'static str {
        match self {
            Self::Pacejka => "magic formula",
            Self::Burckhardt => "Burckhardt",
            Self::Lumped => "lumped LuGre (4)-(5)",
            Self::Kappa => "κ-lumped",
            Self::Distributed => "distributed (12)",
            Self::Cells => "N cells (13)-(17)",
        }
    }

    /// Parse a command-line / JSON name.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|m| m.name() == name)
    }

    /// Whether the map is a LuGre steady state (and so depends on θ and on the speed, not only on
    /// the slip).
    pub fn is_lugre(self) -> bool {
        !matches!(self, Self::Pacejka | Self::Burckhardt)
    }

    /// `μ = F/Fn` at the state `(v, ω)`, signed like `v_r`.
    #[inline]
    pub fn mu(self, tire: &Tire, v: f64, omega: f64, r: f64) -> f64 {
        let p = &tire.lugre;
        let v_r = relative_velocity(v, omega, r);
        match self {
            Self::Pacejka => pacejka::mu(&tire.pacejka, signed_slip(v, omega, r)),
            Self::Burckhardt => burckhardt::mu(&tire.burckhardt, signed_slip(v, omega, r)),
            Self::Lumped => lugre::steady_mu(p, v_r),
            Self::Kappa => lugre::kappa_steady_mu(p, v_r, omega, r),
            Self::Distributed => distributed::steady_mu(p, v_r, omega, r),
            Self::Cells => distributed::cells_steady_mu(p, v_r, omega, r, p.cells),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for m in StaticMap::ALL {
            assert_eq!(StaticMap::from_name(m.name()), Some(m));
            let json = serde_json::to_string(&m).expect("serialise");
            assert_eq!(json, format!("\"{}\"", m.name()));
        }
    }
}
