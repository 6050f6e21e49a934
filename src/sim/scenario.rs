//! A run's own settings: the friction the wheel obeys, the initial state, the time span and the
//! integrator.

use serde::{Deserialize, Serialize};

use crate::model::error::{ParamError, check_range};
use crate::model::spec::{Group, Spec, check_all, closed, open};
use crate::model::{DynamicModel, Mode, StaticMap, Wheel};

/// The friction the wheel obeys.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Friction {
    /// A static map (`scenario.static_map`): the force follows the slip instantly (Fig. 4).
    Static,
    /// The lumped LuGre model (4)-(5) (Fig. 5).
    #[default]
    Lumped,
    /// The average lumped model with κ.
    Kappa,
    /// The N-cell distributed model (13)-(17).
    Cells,
}

impl Friction {
    /// All choices.
    pub const ALL: [Self; 4] = [Self::Static, Self::Lumped, Self::Kappa, Self::Cells];

    /// The name used on the command line and in JSON.
    pub fn name(self) -> &'static str {
        match self {
            Self::Static => "static",
            Self::Lumped => "lumped",
            Self::Kappa => "kappa",
            Self::Cells => "cells",
        }
    }

    /// Parse a command-line / JSON name.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|f| f.name() == name)
    }

    /// The dynamic model, or `None` for a static map.
    pub fn dynamic(self) -> Option<DynamicModel> {
        match self {
            Self::Static => None,
            Self::Lumped => Some(DynamicModel::Lumped),
            Self::Kappa => Some(DynamicModel::Kappa),
            Self::Cells => Some(DynamicModel::Cells),
        }
    }
}

/// How time is stepped.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Integrator {
    /// ROS2 (2nd-order, L-stable linearly implicit) at the fixed step `dt`.
    #[default]
    Fixed,
    /// ROS2 with its embedded 1st-order estimate controlling the step to `rtol`.
    Adaptive,
}

impl Integrator {
    /// Both.
    pub const ALL: [Self; 2] = [Self::Fixed, Self::Adaptive];

    /// The name used on the command line and in JSON.
    pub fn name(self) -> &'static str {
        match self {
            Self::Fixed => "fixed",
            Self::Adaptive => "adaptive",
        }
    }

    /// Parse a command-line / JSON name.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|i| i.name() == name)
    }
}

/// Most steps a run may take (fixed or adaptive) unless `max_steps` says otherwise.
pub const DEFAULT_MAX_STEPS: usize = 5_000_000;
/// Hard ceiling on `max_steps`.
pub const MAX_STEPS_CEILING: usize = 100_000_000;
/// Hard ceiling on the work of a run: steps × friction states.
pub const WORK_CEILING: f64 = 2e9;
/// Hard ceiling on recorded rows.
pub const SAMPLES_CEILING: usize = 2_000_000;

/// Initial state, time span and integration settings.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Scenario {
    /// Driving (traction) or braking.
    pub mode: Mode,
    /// The friction the wheel obeys.
    pub friction: Friction,
    /// The map used when `friction` is `static`.
    pub static_map: StaticMap,
    /// v(0) (m/s).
    pub v0: f64,
    /// s(0) (–): sets ω(0) from v(0) unless `omega0` is given.
    pub s0: f64,
    /// ω(0) (rad/s), overriding `s0` when set.
    pub omega0: Option<f64>,
    /// End time (s).
    pub t_end: f64,
    /// Step (s): the fixed step, or the first trial step of the adaptive scheme.
    pub dt: f64,
    /// Fixed or adaptive.
    pub integrator: Integrator,
    /// Relative tolerance of the adaptive scheme (–).
    pub rtol: f64,
    /// Most steps the run may take.
    pub max_steps: usize,
    /// Most rows recorded (evenly in time; every step when there are fewer).
    pub samples: usize,
    /// Test rig: hold v and ω at their initial values (the tire on a drum) so that only the
    /// friction state evolves — the step response of a friction model at constant slip.
    pub rig: bool,
}

impl Default for Scenario {
    fn default() -> Self {
        Self {
            mode: Mode::Driving,
            friction: Friction::Lumped,
            static_map: StaticMap::Distributed,
            v0: 10.0,
            s0: 0.0,
            omega0: None,
            t_end: 0.3,
            dt: 1e-4,
            integrator: Integrator::Fixed,
            rtol: 1e-6,
            max_steps: DEFAULT_MAX_STEPS,
            samples: 20_000,
            rig: false,
        }
    }
}

impl Scenario {
    /// The scalar parameters.
    pub const SPECS: &'static [Spec<Self>] = &[
        Spec {
            key: "v0",
            flag: "v0",
            symbol: "v(0)",
            unit: "m/s",
            group: Group::Scenario,
            doc: "Initial speed of the wheel centre (the vehicle).",
            min: closed(0.0),
            max: closed(1e3),
            slider: (0.0, 50.0),
            log: false,
            get: |s| s.v0,
            set: |s, x| s.v0 = x,
        },
        Spec {
            key: "s0",
            flag: "s0",
            symbol: "s(0)",
            unit: "",
            group: Group::Scenario,
            doc: "Initial slip (3), which sets ω(0) from v(0): rω = v/(1 − s) driving, \
                  rω = v(1 − s) braking.",
            min: closed(0.0),
            max: closed(0.999),
            slider: (0.0, 0.95),
            log: false,
            get: |s| s.s0,
            set: |s, x| s.s0 = x,
        },
        Spec {
            key: "t_end",
            flag: "t-end",
            symbol: "t_end",
            unit: "s",
            group: Group::Scenario,
            doc: "Length of the run. The paper's Figs. 4-6 span 0.3 s.",
            min: open(0.0),
            max: closed(1e4),
            slider: (0.01, 5.0),
            log: true,
            get: |s| s.t_end,
            set: |s, x| s.t_end = x,
        },
        Spec {
            key: "dt",
            flag: "dt",
            symbol: "Δt",
            unit: "s",
            group: Group::Scenario,
            doc: "Time step of the fixed-step ROS2 scheme (the first trial step when adaptive). \
                  ROS2 is L-stable, so any step is stable; smaller is more accurate.",
            min: closed(1e-8),
            max: closed(1.0),
            slider: (1e-6, 1e-2),
            log: true,
            get: |s| s.dt,
            set: |s, x| s.dt = x,
        },
        Spec {
            key: "rtol",
            flag: "rtol",
            symbol: "rtol",
            unit: "",
            group: Group::Scenario,
            doc: "Relative tolerance of the adaptive scheme (absolute tolerances are rtol times \
                  each state's natural scale).",
            min: closed(1e-12),
            max: closed(0.1),
            slider: (1e-10, 1e-2),
            log: true,
            get: |s| s.rtol,
            set: |s, x| s.rtol = x,
        },
    ];

    /// Validate every field and the cross rules (`dt ≤ t_end`, step and work budgets).
    pub fn validate(&self, states: usize) -> Result<(), ParamError> {
        check_all(Self::SPECS, self)?;
        if let Some(w) = self.omega0 {
            check_range("omega0", "rad/s", w, closed(-1e5), closed(1e5))?;
        }
        if self.dt > self.t_end {
            return Err(ParamError::new(
                "dt",
                "s",
                format!("be ≤ t_end = {} s", self.t_end),
                self.dt,
            ));
        }
        if self.max_steps == 0 || self.max_steps > MAX_STEPS_CEILING {
            return Err(ParamError::new(
                "max_steps",
                "",
                format!("lie in [1, {MAX_STEPS_CEILING}]"),
                self.max_steps as f64,
            ));
        }
        if self.samples < 2 || self.samples > SAMPLES_CEILING {
            return Err(ParamError::new(
                "samples",
                "",
                format!("lie in [2, {SAMPLES_CEILING}]"),
                self.samples as f64,
            ));
        }
        if self.integrator == Integrator::Fixed {
            let steps = (self.t_end / self.dt).ceil();
            if steps > self.max_steps as f64 {
                return Err(ParamError::new(
                    "dt",
                    "s",
                    format!(
                        "give at most max_steps = {} steps over t_end = {} s (that needs dt ≥ {:.3e} s)",
                        self.max_steps,
                        self.t_end,
                        self.t_end / self.max_steps as f64
                    ),
                    self.dt,
                ));
            }
        }
        if self.integrator == Integrator::Fixed {
            let work = (self.t_end / self.dt).ceil() * (states + 2) as f64;
            if work > WORK_CEILING {
                return Err(ParamError::new(
                    "cells",
                    "",
                    format!(
                        "keep steps × states below {WORK_CEILING:.0e} (raise dt or lower the cells); \
                         this run would need {work:.2e}"
                    ),
                    states as f64,
                ));
            }
        }
        Ok(())
    }

    /// ω(0) (rad/s): `omega0` if set, else from `v0` and `s0` by (3).
    pub fn initial_omega(&self, wheel: &Wheel) -> f64 {
        self.omega0.unwrap_or_else(|| match self.mode {
            Mode::Driving => self.v0 / ((1.0 - self.s0) * wheel.r),
            Mode::Braking => self.v0 * (1.0 - self.s0) / wheel.r,
        })
    }
}
