//! The paper's comparison (Section 4): the same setup run once on a static map (Fig. 4) and once
//! on a dynamic model (Fig. 5). The command line's `paper` and the app's time and wheel views both
//! come from here.

use super::run::{Run, SimError, run};
use super::scenario::Friction;
use super::setup::Setup;

/// The static and the dynamic variant of `setup`: the static one runs on
/// `scenario.static_map`; the dynamic one on `scenario.friction`, or the lumped model when that
/// is `static`.
pub fn pair(setup: &Setup) -> (Setup, Setup) {
    let mut fixed = *setup;
    fixed.scenario.friction = Friction::Static;
    let mut dynamic = *setup;
    if dynamic.scenario.friction == Friction::Static {
        dynamic.scenario.friction = Friction::Lumped;
    }
    (fixed, dynamic)
}

/// Both runs of the comparison.
#[derive(Clone, Debug)]
pub struct Comparison {
    /// On the static map (Fig. 4).
    pub fixed: Run,
    /// On the dynamic model (Fig. 5).
    pub dynamic: Run,
}

/// Run both variants of `setup`.
pub fn compare(setup: &Setup) -> Result<Comparison, SimError> {
    let (a, b) = pair(setup);
    Ok(Comparison {
        fixed: run(&a)?,
        dynamic: run(&b)?,
    })
}
