//! The whole setup of a run: every parameter, as the app saves it and `--params FILE.json` reads it.

use serde::{Deserialize, Serialize};

use super::control::Controller;
use super::scenario::Scenario;
use crate::model::{Burckhardt, LuGre, Pacejka, ParamError, Tire, Wheel};

/// The version written into saved setups. Older versions are read with defaults for what they
/// lack.
pub const SETUP_VERSION: u32 = 1;

/// Every parameter of tirelab, grouped as in MODEL.md.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Setup {
    /// Format version ([`SETUP_VERSION`]).
    pub version: u32,
    /// LuGre friction and the Stribeck curve.
    pub lugre: LuGre,
    /// The magic formula.
    pub pacejka: Pacejka,
    /// Burckhardt's map.
    pub burckhardt: Burckhardt,
    /// The one-wheel system.
    pub wheel: Wheel,
    /// The traction / braking controller.
    pub controller: Controller,
    /// Initial state, time span, integration.
    pub scenario: Scenario,
}

impl Default for Setup {
    fn default() -> Self {
        Self {
            version: SETUP_VERSION,
            lugre: LuGre::default(),
            pacejka: Pacejka::default(),
            burckhardt: Burckhardt::default(),
            wheel: Wheel::default(),
            controller: Controller::default(),
            scenario: Scenario::default(),
        }
    }
}

/// Why a setup file could not be used.
#[derive(Debug, thiserror::Error)]
pub enum SetupError {
    /// Not JSON, or a field of the wrong type.
    #[error("not a valid tirelab setup: {0}")]
    Json(#[from] serde_json::Error),
    /// Keys tirelab does not know (likely typos).
    #[error("unknown parameter{} {}", if .0.len() > 1 { "s" } else { "" }, .0.join(", "))]
    Unknown(Vec<String>),
    /// Written by a newer tirelab.
    #[error(
        "written by a newer tirelab (format version {0}; this one reads up to {SETUP_VERSION})"
    )]
    Version(u32),
    /// A value outside the valid box.
    #[error("{0}")]
    Param(#[from] ParamError),
}

impl Setup {
    /// The static-map parameter bundle.
    pub fn tire(&self) -> Tire {
        Tire {
            lugre: self.lugre,
            pacejka: self.pacejka,
            burckhardt: self.burckhardt,
        }
    }

    /// Validate everything, in one place.
    pub fn validate(&self) -> Result<(), ParamError> {
        self.lugre.validate()?;
        self.pacejka.validate()?;
        self.burckhardt.validate()?;
        self.wheel.validate()?;
        self.controller.validate()?;
        let states = self
            .scenario
            .friction
            .dynamic()
            .map_or(0, |d| d.states(&self.lugre));
        self.scenario.validate(states)
    }

    /// Parse a JSON setup strictly: unknown keys are an error (they are usually typos), missing
    /// keys take their defaults, and the result is validated.
    pub fn from_json_strict(text: &str) -> Result<Self, SetupError> {
        let mut unknown = Vec::new();
        let mut de = serde_json::Deserializer::from_str(text);
        let setup: Self =
            serde_ignored::deserialize(&mut de, |path| unknown.push(path.to_string()))?;
        de.end()?;
        if !unknown.is_empty() {
            return Err(SetupError::Unknown(unknown));
        }
        if setup.version > SETUP_VERSION {
            return Err(SetupError::Version(setup.version));
        }
        setup.validate()?;
        Ok(Self {
            version: SETUP_VERSION,
            ..setup
        })
    }

    /// Parse a JSON setup leniently (saved app state): unknown keys are ignored, missing keys take
    /// defaults; the result is still validated.
    pub fn from_json_lenient(text: &str) -> Result<Self, SetupError> {
        let setup: Self = serde_json::from_str(text)?;
        if setup.version > SETUP_VERSION {
            return Err(SetupError::Version(setup.version));
        }
        setup.validate()?;
        Ok(Self {
            version: SETUP_VERSION,
            ..setup
        })
    }

    /// Pretty JSON (what `--params` reads).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn json_round_trips_and_is_strict() {
        let s = Setup::default();
        assert_eq!(
            Setup::from_json_strict(&s.to_json()).expect("round trip"),
            s
        );
        let e = Setup::from_json_strict(r#"{"lugre": {"sigma_0": 3}}"#).expect_err("typo");
        assert_eq!(e.to_string(), "unknown parameter lugre.sigma_0");
        let e = Setup::from_json_strict(r#"{"wheel": {"m": -1}}"#).expect_err("negative mass");
        assert_eq!(e.to_string(), "m must be > 0 (got -1 kg)");
        assert!(Setup::from_json_strict("{").is_err());
        assert!(Setup::from_json_strict(r#"{"version": 99}"#).is_err());
        let lenient = Setup::from_json_lenient(r#"{"lugre": {"sigma_0": 3}, "extra": 1}"#);
        assert_eq!(lenient.expect("lenient"), s);
    }
}
