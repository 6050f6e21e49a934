//! One table per parameter struct: name, symbol, unit, meaning, validity box and the slider range.
//!
//! Validation, the command line's flags, the JSON keys and the app's sliders and tooltips all read
//! these tables, so a parameter is described and checked in exactly one place.

use super::error::{ParamError, check_range};

/// Where a parameter is shown in the app's parameters panel.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Group {
    /// Road condition and the Stribeck curve (θ, μc, μs, v_s, exponent).
    RoadTire,
    /// The LuGre bristle parameters (σ0, σ1, σ2, L, κ).
    LuGre,
    /// The Pacejka magic formula (B, C, D, E).
    MagicFormula,
    /// Burckhardt's static map (c1, c2, c3).
    Burckhardt,
    /// The one-wheel system (m, J, r).
    Wheel,
    /// The traction / braking controller (s_d, k, Φ, open-loop torque).
    Controller,
    /// Initial state, time span and integration.
    Scenario,
}

/// One scalar parameter of a struct `T`.
pub struct Spec<T> {
    /// Name in JSON, in error messages and in MODEL.md (`sigma0`, `mu_c`, `J`).
    pub key: &'static str,
    /// Long command-line flag without the dashes (`sigma0`, `mu-c`, `J`).
    pub flag: &'static str,
    /// The symbol the paper uses, for labels (`σ0`, `μc`).
    pub symbol: &'static str,
    /// SI unit, `""` when dimensionless.
    pub unit: &'static str,
    /// Panel group.
    pub group: Group,
    /// What it is and which equation uses it (the app's tooltip, the CLI's help).
    pub doc: &'static str,
    /// Valid values: lower bound and whether it is excluded.
    pub min: (f64, bool),
    /// Valid values: upper bound and whether it is excluded.
    pub max: (f64, bool),
    /// The slider's range, inside the valid box (exact entry may go beyond it, within the box).
    pub slider: (f64, f64),
    /// Whether the slider is logarithmic.
    pub log: bool,
    /// Read the value.
    pub get: fn(&T) -> f64,
    /// Write the value.
    pub set: fn(&mut T, f64),
}

impl<T> Spec<T> {
    /// Check `value` against this parameter's valid box.
    pub fn check(&self, value: f64) -> Result<(), ParamError> {
        check_range(self.key, self.unit, value, self.min, self.max)
    }

    /// Whether `value` lies in the valid box.
    pub fn is_valid(&self, value: f64) -> bool {
        self.check(value).is_ok()
    }
}

/// Check every entry of `specs` on `t`.
pub fn check_all<T>(specs: &[Spec<T>], t: &T) -> Result<(), ParamError> {
    specs.iter().try_for_each(|s| s.check((s.get)(t)))
}

/// Find the entry whose key or flag is `name`.
pub fn find<'a, T>(specs: &'a [Spec<T>], name: &str) -> Option<&'a Spec<T>> {
    specs.iter().find(|s| s.key == name || s.flag == name)
}

/// Open bound.
pub(crate) const fn open(x: f64) -> (f64, bool) {
    (x, true)
}
/// Closed bound.
pub(crate) const fn closed(x: f64) -> (f64, bool) {
    (x, false)
}
/// No upper bound.
pub(crate) const UNBOUNDED: (f64, bool) = (f64::INFINITY, false);
