//! The sliding-mode traction controller (18)-(21) and its braking mirror.

use serde::{Deserialize, Serialize};

use crate::model::error::{ParamError, check_range};
use crate::model::spec::{Group, Spec, check_all, closed, open};
use crate::model::{Mode, StaticMap, Wheel};

/// The switching term of the law.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Law {
    /// `k sat(S/Φ)`: the smoothed law with boundary layer Φ (the paper's Figs. 4-5).
    #[default]
    Sat,
    /// `k sgn(S)`: the discontinuous law (21); chatters.
    Sgn,
    /// No controller: the constant torque `u = torque`.
    Off,
}

impl Law {
    /// All laws.
    pub const ALL: [Self; 3] = [Self::Sat, Self::Sgn, Self::Off];

    /// The name used on the command line and in JSON.
    pub fn name(self) -> &'static str {
        match self {
            Self::Sat => "sat",
            Self::Sgn => "sgn",
            Self::Off => "off",
        }
    }

    /// Parse a command-line / JSON name.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|l| l.name() == name)
    }
}

/// The force `F̂` the controller believes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Estimate {
    /// The true force of the model the wheel runs on (the paper's choice).
    #[default]
    Plant,
    /// A static map, whatever the wheel obeys (e.g. a controller that believes the magic formula
    /// while the wheel follows the dynamic model).
    Map(StaticMap),
}

impl Estimate {
    /// The name used on the command line and in JSON: `plant` or a static map's name.
    pub fn name(self) -> &'static str {
        match self {
            Self::Plant => "plant",
            Self::Map(m) => m.name(),
        }
    }

    /// Parse a command-line / JSON name.
    pub fn from_name(name: &str) -> Option<Self> {
        if name == "plant" {
            Some(Self::Plant)
        } else {
            StaticMap::from_name(name).map(Self::Map)
        }
    }
}

impl Serialize for Estimate {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

impl<'de> Deserialize<'de> for Estimate {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let name = String::deserialize(d)?;
        Self::from_name(&name).ok_or_else(|| {
            serde::de::Error::custom(format!(
                "estimate must be \"plant\" or a static map name (pacejka, burckhardt, lumped, \
                 kappa, distributed, cells), not \"{name}\""
            ))
        })
    }
}

/// Parameters of the controller.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Controller {
    /// sat, sgn or off.
    pub law: Law,
    /// s_d, desired slip (–).
    pub s_d: f64,
    /// k, switching gain (N m).
    pub k: f64,
    /// Φ, boundary layer of `sat(S/Φ)` (m/s).
    pub phi: f64,
    /// Constant torque when the law is `off` (N m).
    pub torque: f64,
    /// Where `F̂` comes from.
    pub estimate: Estimate,
}

impl Default for Controller {
    fn default() -> Self {
        Self {
            law: Law::Sat,
            s_d: 0.15,
            k: 10_000.0,
            phi: 0.1,
            torque: 1_000.0,
            estimate: Estimate::Plant,
        }
    }
}

/// Smallest |S| the sgn law's secant slope is taken at (m/s).
pub const SECANT_FLOOR: f64 = 1e-12;

/// Largest switching gain and open-loop torque accepted (N m).
const TORQUE_MAX: f64 = 1e7;

impl Controller {
    /// The scalar parameters.
    pub const SPECS: &'static [Spec<Self>] = &[
        Spec {
            key: "s_d",
            flag: "sd",
            symbol: "s_d",
            unit: "",
            group: Group::Controller,
            doc: "Desired slip of the sliding-mode law (18): the controller drives \
                  S = (s − s_d)·rω to zero. The paper uses 0.15 (maximum traction).",
            min: open(0.0),
            max: open(1.0),
            slider: (0.01, 0.6),
            log: false,
            get: |c| c.s_d,
            set: |c, x| c.s_d = x,
        },
        Spec {
            key: "k",
            flag: "k",
            symbol: "k",
            unit: "N m",
            group: Group::Controller,
            doc: "Switching gain of (18): with F̂ = F it gives Ṡ = −η·sgn(S), η = k(1 − s_d)r/J \
                  (21), so S reaches 0 within |S(0)|/η. The paper's initial torque of 10 000 N m \
                  is k when the wheel starts rolling.",
            min: closed(0.0),
            max: closed(TORQUE_MAX),
            slider: (0.0, 50_000.0),
            log: false,
            get: |c| c.k,
            set: |c, x| c.k = x,
        },
        Spec {
            key: "phi",
            flag: "phi",
            symbol: "Φ",
            unit: "m/s",
            group: Group::Controller,
            doc: "Boundary layer of the smoothed law: k·sgn(S) becomes k·sat(S/Φ), which removes \
                  the chattering of (21) at the price of a small slip error inside |S| < Φ.",
            min: open(0.0),
            max: closed(1e3),
            slider: (0.001, 10.0),
            log: true,
            get: |c| c.phi,
            set: |c, x| c.phi = x,
        },
        Spec {
            key: "torque",
            flag: "torque",
            symbol: "u₀",
            unit: "N m",
            group: Group::Controller,
            doc: "Constant axle torque when the controller is off (drive > 0, brake < 0), for \
                  open-loop experiments with (1)-(2).",
            min: closed(-TORQUE_MAX),
            max: closed(TORQUE_MAX),
            slider: (-5_000.0, 5_000.0),
            log: false,
            get: |c| c.torque,
            set: |c, x| c.torque = x,
        },
    ];

    /// Validate every field.
    pub fn validate(&self) -> Result<(), ParamError> {
        check_all(Self::SPECS, self)?;
        check_range("s_d", "", self.s_d, open(0.0), open(1.0))
    }

    /// The sliding variable: driving `S = (1 − s_d) rω − v` (20); braking
    /// `S = (1 − s_d) v − rω` (m/s).
    #[inline]
    pub fn sliding_variable(&self, mode: Mode, wheel: &Wheel, v: f64, omega: f64) -> f64 {
        match mode {
            Mode::Driving => (1.0 - self.s_d) * wheel.r * omega - v,
            Mode::Braking => (1.0 - self.s_d) * v - wheel.r * omega,
        }
    }

    /// `∂S/∂v` and `∂S/∂ω`.
    #[inline]
    pub fn sliding_gradient(&self, mode: Mode, wheel: &Wheel) -> (f64, f64) {
        match mode {
            Mode::Driving => (-1.0, (1.0 - self.s_d) * wheel.r),
            Mode::Braking => (1.0 - self.s_d, -wheel.r),
        }
    }

    /// The feed-forward gain on `F̂` (m): `J / (m r (1 − s_d)) + r` driving (18),
    /// `J (1 − s_d) / (m r) + r` braking.
    #[inline]
    pub fn feedforward(&self, mode: Mode, wheel: &Wheel) -> f64 {
        match mode {
            Mode::Driving => wheel.j / (wheel.m * wheel.r * (1.0 - self.s_d)) + wheel.r,
            Mode::Braking => wheel.j * (1.0 - self.s_d) / (wheel.m * wheel.r) + wheel.r,
        }
    }

    /// The reaching rate η of (21) (m/s²): `k (1 − s_d) r / J` driving, `k r / J` braking.
    pub fn eta(&self, mode: Mode, wheel: &Wheel) -> f64 {
        match mode {
            Mode::Driving => self.k * (1.0 - self.s_d) * wheel.r / wheel.j,
            Mode::Braking => self.k * wheel.r / wheel.j,
        }
    }

    /// The switching function `sgn(S)` or `sat(S/Φ)`.
    #[inline]
    pub fn switching(&self, s: f64) -> f64 {
        match self.law {
            Law::Sgn => crate::model::numerics::sgn(s),
            Law::Sat => (s / self.phi).clamp(-1.0, 1.0),
            Law::Off => 0.0,
        }
    }

    /// The secant slope of the switching function through the origin, `sw(S)/S`:
    /// `1/max(|S|, Φ)` for sat, `1/|S|` for sgn (floored at [`SECANT_FLOOR`]).
    ///
    /// This is what the integrator's Jacobian uses for the switching term. Its local derivative
    /// is 0 outside the boundary layer, which would let a step overshoot the layer from either
    /// side (with ROS2 the two stages then cancel and S freezes); the secant makes the step treat
    /// the switching term implicitly, which converges onto the layer for any step — for sgn onto
    /// the sliding (Filippov) motion itself, with the torque switching at every step.
    #[inline]
    pub fn switching_secant(&self, s: f64) -> f64 {
        match self.law {
            Law::Sgn => 1.0 / s.abs().max(SECANT_FLOOR),
            Law::Sat => 1.0 / s.abs().max(self.phi),
            Law::Off => 0.0,
        }
    }

    /// The torque `u` (N m) for the believed force `f_hat` (N) and sliding variable `s`:
    /// driving `u = K F̂ − k sw(S)` (18), braking `u = K F̂ + k sw(S)`; `torque` when off.
    #[inline]
    pub fn torque(&self, mode: Mode, wheel: &Wheel, f_hat: f64, s: f64) -> f64 {
        if self.law == Law::Off {
            return self.torque;
        }
        let sw = self.switching(s);
        self.feedforward(mode, wheel) * f_hat - mode.sign() * self.k * sw
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// With `F̂ = F`, (1)-(2) under the law give `Ṡ = −η sw(S)` whatever F is.
    #[test]
    fn law_gives_the_reaching_condition_21() {
        let wheel = Wheel::default();
        let c = Controller {
            law: Law::Sgn,
            ..Controller::default()
        };
        for mode in Mode::ALL {
            let (dsv, dsw) = c.sliding_gradient(mode, &wheel);
            for &(v, omega, f) in &[(10.0, 30.0, 2000.0), (10.0, 50.0, -3000.0), (3.0, 9.0, 0.0)] {
                let s = c.sliding_variable(mode, &wheel, v, omega);
                let u = c.torque(mode, &wheel, f, s);
                let v_dot = f / wheel.m;
                let omega_dot = (u - wheel.r * f) / wheel.j;
                let s_dot = dsv * v_dot + dsw * omega_dot;
                let expected = -c.eta(mode, &wheel) * crate::model::numerics::sgn(s);
                assert!(
                    (s_dot - expected).abs() < 1e-9 * expected.abs().max(1.0),
                    "{mode:?}"
                );
            }
        }
    }

    #[test]
    fn estimate_names_round_trip() {
        for e in [Estimate::Plant, Estimate::Map(StaticMap::Pacejka)] {
            let json = serde_json::to_string(&e).expect("serialise");
            assert_eq!(serde_json::from_str::<Estimate>(&json).expect("parse"), e);
        }
        assert!(serde_json::from_str::<Estimate>("\"magic\"").is_err());
    }
}
