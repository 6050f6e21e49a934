//! The model parameter structs, in SI units, with their defaults and validation.
//!
//! Defaults are the reconstructed Table 1 of the 1999 paper (see [`crate::model::presets`] for the
//! provenance of each value). Every struct deserialises with `serde(default)`, so a JSON file (or an
//! old saved state) that lacks a field gets its default.

use serde::{Deserialize, Serialize};

use super::error::{ParamError, check_range};
use super::spec::{Group, Spec, check_all, closed, open};

/// Gravitational acceleration used for the normal force `Fn = m g₀` (m/s²).
pub const G0: f64 = 9.81;

/// Which rate the damping term `σ1 D` of the distributed model (7) uses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Damping {
    /// `D = ∂δz/∂t` at a fixed place in the patch: zero in steady state (the 2003 reading).
    #[default]
    Partial,
    /// `D = v_r − σ0|v_r|δz/g`, the rate of a travelling tread element: the 1999 paper's γ term.
    Bristle,
}

impl Damping {
    /// Both readings, for menus.
    pub const ALL: [Self; 2] = [Self::Partial, Self::Bristle];

    /// The name used on the command line and in JSON.
    pub fn name(self) -> &'static str {
        match self {
            Self::Partial => "partial",
            Self::Bristle => "bristle",
        }
    }

    /// Parse a command-line / JSON name.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|d| d.name() == name)
    }
}

/// The trailing-edge coefficient κ of the average lumped model.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Kappa {
    /// A constant κ (1/m); `κ L ≈ 1.2–1.5` is the usual choice.
    Constant(f64),
    /// `κ_ss(v_r, ω)`, matched so that the steady state equals the distributed closed form (12).
    #[default]
    SteadyState,
}

impl Serialize for Kappa {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match *self {
            Self::Constant(k) => s.serialize_f64(k),
            Self::SteadyState => s.serialize_str("ss"),
        }
    }
}

impl<'de> Deserialize<'de> for Kappa {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Raw {
            Number(f64),
            Name(String),
        }
        match Raw::deserialize(d)? {
            Raw::Number(k) => Ok(Self::Constant(k)),
            Raw::Name(n) if n == "ss" => Ok(Self::SteadyState),
            Raw::Name(n) => Err(serde::de::Error::custom(format!(
                "kappa must be a number (1/m) or \"ss\", not \"{n}\""
            ))),
        }
    }
}

/// Bounds on κ when constant (1/m).
const KAPPA_MAX: f64 = 1e4;
/// Most cells the N-cell model accepts.
pub const CELLS_MAX: usize = 100_000;

/// The LuGre tire/road friction parameters (4)-(7) and the Stribeck curve `g_θ`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct LuGre {
    /// σ0, normalised rubber longitudinal stiffness (1/m).
    pub sigma0: f64,
    /// σ1, normalised rubber longitudinal damping (s/m).
    pub sigma1: f64,
    /// σ2, normalised viscous relative damping (s/m).
    pub sigma2: f64,
    /// μc, normalised Coulomb friction (–).
    pub mu_c: f64,
    /// μs, normalised static friction (–), `μc ≤ μs`.
    pub mu_s: f64,
    /// v_s, Stribeck relative velocity (m/s).
    pub v_s: f64,
    /// The exponent α of `exp(−|v_r/v_s|^α)` (1/2 in the paper, 2 in classic LuGre).
    pub stribeck_exponent: f64,
    /// θ, road-condition factor: `g_θ = θ g` (1 dry, smaller is more slippery).
    pub theta: f64,
    /// L, contact-patch length (m).
    pub patch_length: f64,
    /// Reading of the damping term in the distributed model.
    pub damping: Damping,
    /// κ of the average lumped model.
    pub kappa: Kappa,
    /// N, cells of the discretised distributed model (13)-(17).
    pub cells: usize,
}

impl Default for LuGre {
    fn default() -> Self {
        Self::DEFAULT_CONST
    }
}

impl LuGre {
    /// The default (reconstructed CDC 1999 Table 1) as a constant.
    pub const DEFAULT_CONST: Self = Self {
        sigma0: 40.0,
        sigma1: 4.9487,
        sigma2: 0.0018,
        mu_c: 0.5,
        mu_s: 0.9,
        v_s: 12.5,
        stribeck_exponent: 0.5,
        theta: 1.0,
        patch_length: 0.25,
        damping: Damping::Partial,
        kappa: Kappa::SteadyState,
        cells: 50,
    };

    /// The scalar parameters.
    pub const SPECS: &'static [Spec<Self>] = &[
        Spec {
            key: "theta",
            flag: "theta",
            symbol: "θ",
            unit: "",
            group: Group::RoadTire,
            doc: "Road-condition factor: the Stribeck curve becomes g_θ = θ·g. θ = 1 is the nominal \
                  dry road, smaller is more slippery (Fig. 3 uses 1, 0.8, 0.6, 0.4). The 1999 form; \
                  later papers write g/θ with θ ≥ 1.",
            min: open(0.0),
            max: closed(10.0),
            slider: (0.1, 1.5),
            log: false,
            get: |p| p.theta,
            set: |p, x| p.theta = x,
        },
        Spec {
            key: "mu_c",
            flag: "mu-c",
            symbol: "μc",
            unit: "",
            group: Group::RoadTire,
            doc: "Normalised Coulomb friction: the level g(v_r) falls to at large sliding speed. \
                  Used by g in (4) and (6); μc ≤ μs.",
            min: open(0.0),
            max: closed(10.0),
            slider: (0.05, 1.5),
            log: false,
            get: |p| p.mu_c,
            set: |p, x| p.mu_c = x,
        },
        Spec {
            key: "mu_s",
            flag: "mu-s",
            symbol: "μs",
            unit: "",
            group: Group::RoadTire,
            doc: "Normalised static friction: g(0). The bristle bound |z| ≤ θμs/σ0 and the peak of \
                  every physical μ–s curve follow from it. Used by g in (4) and (6).",
            min: open(0.0),
            max: closed(10.0),
            slider: (0.05, 1.5),
            log: false,
            get: |p| p.mu_s,
            set: |p, x| p.mu_s = x,
        },
        Spec {
            key: "v_s",
            flag: "v-s",
            symbol: "v_s",
            unit: "m/s",
            group: Group::RoadTire,
            doc: "Stribeck relative velocity: how fast g(v_r) = μc + (μs − μc)·exp(−|v_r/v_s|^α) \
                  falls from μs to μc. Sets the speed dependence of the curves (Fig. 1, bottom).",
            min: open(0.0),
            max: closed(1e4),
            slider: (0.5, 100.0),
            log: true,
            get: |p| p.v_s,
            set: |p, x| p.v_s = x,
        },
        Spec {
            key: "stribeck_exponent",
            flag: "stribeck-exponent",
            symbol: "α",
            unit: "",
            group: Group::RoadTire,
            doc: "Exponent α in exp(−|v_r/v_s|^α). The paper uses 1/2 (its footnote 2) to match the \
                  magic formula's shape; classic LuGre uses 2.",
            min: open(0.0),
            max: closed(10.0),
            slider: (0.25, 2.0),
            log: false,
            get: |p| p.stribeck_exponent,
            set: |p, x| p.stribeck_exponent = x,
        },
        Spec {
            key: "sigma0",
            flag: "sigma0",
            symbol: "σ0",
            unit: "1/m",
            group: Group::LuGre,
            doc: "Normalised rubber longitudinal stiffness: the bristle spring in (4)-(7). It sets the \
                  slip stiffness dμ/ds = σ0·L/2 at small slip of the distributed model (12).",
            min: open(0.0),
            max: closed(1e6),
            slider: (1.0, 2000.0),
            log: true,
            get: |p| p.sigma0,
            set: |p, x| p.sigma0 = x,
        },
        Spec {
            key: "sigma1",
            flag: "sigma1",
            symbol: "σ1",
            unit: "s/m",
            group: Group::LuGre,
            doc: "Normalised rubber longitudinal damping: the σ1·ż term of the force (5), (7). No \
                  effect on a steady state in the partial reading; the bristle-rate reading's γ term \
                  in (12) makes it matter, and with σ1 ≈ 1 s/m drives |μ| above θμs.",
            min: closed(0.0),
            max: closed(1e3),
            slider: (0.0, 10.0),
            log: false,
            get: |p| p.sigma1,
            set: |p, x| p.sigma1 = x,
        },
        Spec {
            key: "sigma2",
            flag: "sigma2",
            symbol: "σ2",
            unit: "s/m",
            group: Group::LuGre,
            doc: "Normalised viscous relative damping: the σ2·v_r term of (5), (7); adds a force \
                  proportional to the sliding speed.",
            min: closed(0.0),
            max: closed(10.0),
            slider: (0.0, 0.02),
            log: false,
            get: |p| p.sigma2,
            set: |p, x| p.sigma2 = x,
        },
        Spec {
            key: "patch_length",
            flag: "patch-length",
            symbol: "L",
            unit: "m",
            group: Group::LuGre,
            doc: "Contact-patch length of the distributed model (6)-(7) and of its N-cell \
                  discretisation (13)-(17). Longer patches build force more slowly with slip.",
            min: open(0.0),
            max: closed(10.0),
            slider: (0.02, 0.5),
            log: false,
            get: |p| p.patch_length,
            set: |p, x| p.patch_length = x,
        },
    ];

    /// The normal-force-independent static friction level `θ μs` (the bristle bound is this over σ0).
    pub fn mu_max(&self) -> f64 {
        self.theta * self.mu_s
    }

    /// Validate every field and the cross rules (`μc ≤ μs`, `1 ≤ N ≤ CELLS_MAX`, κ).
    pub fn validate(&self) -> Result<(), ParamError> {
        check_all(Self::SPECS, self)?;
        if self.mu_c > self.mu_s {
            return Err(ParamError::new(
                "mu_c",
                "",
                format!("be ≤ mu_s = {}", self.mu_s),
                self.mu_c,
            ));
        }
        if let Kappa::Constant(k) = self.kappa {
            check_range("kappa", "1/m", k, closed(0.0), closed(KAPPA_MAX))?;
        }
        if self.cells == 0 || self.cells > CELLS_MAX {
            return Err(ParamError::new(
                "cells",
                "",
                format!("lie in [1, {CELLS_MAX}]"),
                self.cells as f64,
            ));
        }
        Ok(())
    }
}

/// The Pacejka magic formula `μ(s) = D sin(C atan(B s − E (B s − atan(B s))))`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Pacejka {
    /// B, stiffness factor (–).
    #[serde(rename = "B")]
    pub b: f64,
    /// C, shape factor (–).
    #[serde(rename = "C")]
    pub c: f64,
    /// D, peak value (–).
    #[serde(rename = "D")]
    pub d: f64,
    /// E, curvature factor (–).
    #[serde(rename = "E")]
    pub e: f64,
}

impl Default for Pacejka {
    fn default() -> Self {
        Self::DRY
    }
}

impl Pacejka {
    /// Dry tarmac.
    pub const DRY: Self = Self {
        b: 10.0,
        c: 1.9,
        d: 1.0,
        e: 0.97,
    };
    /// Wet tarmac.
    pub const WET: Self = Self {
        b: 12.0,
        c: 2.3,
        d: 0.82,
        e: 1.0,
    };
    /// Snow.
    pub const SNOW: Self = Self {
        b: 5.0,
        c: 2.0,
        d: 0.3,
        e: 1.0,
    };
    /// Ice.
    pub const ICE: Self = Self {
        b: 4.0,
        c: 2.0,
        d: 0.1,
        e: 1.0,
    };

    /// The four surface sets with their names.
    pub const SURFACES: [(&'static str, Self); 4] = [
        ("dry", Self::DRY),
        ("wet", Self::WET),
        ("snow", Self::SNOW),
        ("ice", Self::ICE),
    ];

    /// The scalar parameters.
    pub const SPECS: &'static [Spec<Self>] = &[
        Spec {
            key: "B",
            flag: "B",
            symbol: "B",
            unit: "",
            group: Group::MagicFormula,
            doc: "Stiffness factor of the magic formula (c3 in the paper): B·C·D is the slope of \
                  μ(s) at s = 0.",
            min: open(0.0),
            max: closed(1e3),
            slider: (1.0, 30.0),
            log: false,
            get: |p| p.b,
            set: |p, x| p.b = x,
        },
        Spec {
            key: "C",
            flag: "C",
            symbol: "C",
            unit: "",
            group: Group::MagicFormula,
            doc: "Shape factor (c2): how far the curve falls after its peak (C > 1 gives a peak).",
            min: open(0.0),
            max: closed(10.0),
            slider: (0.5, 3.0),
            log: false,
            get: |p| p.c,
            set: |p, x| p.c = x,
        },
        Spec {
            key: "D",
            flag: "D",
            symbol: "D",
            unit: "",
            group: Group::MagicFormula,
            doc: "Peak value (c1/Fn): the largest μ the curve reaches.",
            min: open(0.0),
            max: closed(10.0),
            slider: (0.05, 1.5),
            log: false,
            get: |p| p.d,
            set: |p, x| p.d = x,
        },
        Spec {
            key: "E",
            flag: "E",
            symbol: "E",
            unit: "",
            group: Group::MagicFormula,
            doc: "Curvature factor (c4): moves and sharpens the peak; E ≤ 1.",
            min: closed(-100.0),
            max: closed(1.0),
            slider: (-2.0, 1.0),
            log: false,
            get: |p| p.e,
            set: |p, x| p.e = x,
        },
    ];

    /// Validate every field.
    pub fn validate(&self) -> Result<(), ParamError> {
        check_all(Self::SPECS, self)
    }
}

/// Burckhardt's static map `μ(s) = c1 (1 − e^(−c2 s)) − c3 s`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Burckhardt {
    /// c1 (–).
    pub c1: f64,
    /// c2 (–).
    pub c2: f64,
    /// c3 (–).
    pub c3: f64,
}

impl Default for Burckhardt {
    fn default() -> Self {
        Self::DRY_ASPHALT
    }
}

impl Burckhardt {
    /// Burckhardt's dry asphalt.
    pub const DRY_ASPHALT: Self = Self {
        c1: 1.2801,
        c2: 23.99,
        c3: 0.52,
    };

    /// The scalar parameters.
    pub const SPECS: &'static [Spec<Self>] = &[
        Spec {
            key: "c1",
            flag: "c1",
            symbol: "c1",
            unit: "",
            group: Group::Burckhardt,
            doc: "Burckhardt's c1: the level the exponential rise approaches.",
            min: open(0.0),
            max: closed(10.0),
            slider: (0.05, 1.5),
            log: false,
            get: |p| p.c1,
            set: |p, x| p.c1 = x,
        },
        Spec {
            key: "c2",
            flag: "c2",
            symbol: "c2",
            unit: "",
            group: Group::Burckhardt,
            doc: "Burckhardt's c2: how fast μ rises with slip.",
            min: open(0.0),
            max: closed(1e4),
            slider: (1.0, 100.0),
            log: true,
            get: |p| p.c2,
            set: |p, x| p.c2 = x,
        },
        Spec {
            key: "c3",
            flag: "c3",
            symbol: "c3",
            unit: "",
            group: Group::Burckhardt,
            doc: "Burckhardt's c3: the linear fall of μ at large slip.",
            min: closed(0.0),
            max: closed(10.0),
            slider: (0.0, 1.0),
            log: false,
            get: |p| p.c3,
            set: |p, x| p.c3 = x,
        },
    ];

    /// Validate every field.
    pub fn validate(&self) -> Result<(), ParamError> {
        check_all(Self::SPECS, self)
    }
}

/// The one-wheel system (1)-(2): a quarter of the vehicle on one wheel.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Wheel {
    /// m, mass carried by the wheel (kg).
    pub m: f64,
    /// J, wheel inertia (kg m²).
    #[serde(rename = "J")]
    pub j: f64,
    /// r, wheel radius (m).
    pub r: f64,
}

impl Default for Wheel {
    fn default() -> Self {
        Self {
            m: 500.0,
            j: 0.2344,
            r: 0.25,
        }
    }
}

impl Wheel {
    /// The scalar parameters.
    pub const SPECS: &'static [Spec<Self>] = &[
        Spec {
            key: "m",
            flag: "m",
            symbol: "m",
            unit: "kg",
            group: Group::Wheel,
            doc: "Mass carried by the wheel (a quarter of the vehicle): m·v̇ = F (1); also sets the \
                  normal force Fn = m·g₀.",
            min: open(0.0),
            max: closed(1e6),
            slider: (50.0, 2000.0),
            log: true,
            get: |p| p.m,
            set: |p, x| p.m = x,
        },
        Spec {
            key: "J",
            flag: "J",
            symbol: "J",
            unit: "kg m²",
            group: Group::Wheel,
            doc: "Wheel inertia: J·ω̇ = −r·F + u (2).",
            min: open(0.0),
            max: closed(1e4),
            slider: (0.02, 5.0),
            log: true,
            get: |p| p.j,
            set: |p, x| p.j = x,
        },
        Spec {
            key: "r",
            flag: "r",
            symbol: "r",
            unit: "m",
            group: Group::Wheel,
            doc: "Wheel radius: the relative velocity is v_r = r·ω − v, and (2) has the lever r·F.",
            min: open(0.0),
            max: closed(10.0),
            slider: (0.1, 0.6),
            log: false,
            get: |p| p.r,
            set: |p, x| p.r = x,
        },
    ];

    /// The normal force `Fn = m g₀` (N).
    pub fn normal_force(&self) -> f64 {
        self.m * G0
    }

    /// Validate every field.
    pub fn validate(&self) -> Result<(), ParamError> {
        check_all(Self::SPECS, self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_slider_ranges_lie_in_the_valid_box() {
        LuGre::default().validate().expect("LuGre default");
        Pacejka::default().validate().expect("Pacejka default");
        Burckhardt::default()
            .validate()
            .expect("Burckhardt default");
        Wheel::default().validate().expect("Wheel default");
        fn slider_ok<T>(specs: &[Spec<T>]) {
            for s in specs {
                assert!(
                    s.is_valid(s.slider.0) && s.is_valid(s.slider.1),
                    "{}",
                    s.key
                );
                assert!(s.slider.0 < s.slider.1, "{}", s.key);
                assert!(!s.log || s.slider.0 > 0.0, "{}", s.key);
            }
        }
        slider_ok(LuGre::SPECS);
        slider_ok(Pacejka::SPECS);
        slider_ok(Burckhardt::SPECS);
        slider_ok(Wheel::SPECS);
    }

    #[test]
    fn cross_rules_are_checked() {
        let p = LuGre {
            mu_c: 1.0,
            mu_s: 0.9,
            ..LuGre::default()
        };
        assert_eq!(
            p.validate().expect_err("mu_c > mu_s").to_string(),
            "mu_c must be ≤ mu_s = 0.9 (got 1)"
        );
        let p = LuGre {
            cells: 0,
            ..LuGre::default()
        };
        assert!(p.validate().is_err());
        let p = LuGre {
            kappa: Kappa::Constant(-1.0),
            ..LuGre::default()
        };
        assert!(p.validate().is_err());
        let p = Wheel {
            m: -500.0,
            ..Wheel::default()
        };
        assert_eq!(
            p.validate().expect_err("m < 0").to_string(),
            "m must be > 0 (got -500 kg)"
        );
    }

    #[test]
    fn kappa_round_trips_through_json() {
        for k in [Kappa::SteadyState, Kappa::Constant(4.8)] {
            let s = serde_json::to_string(&k).expect("serialise");
            assert_eq!(serde_json::from_str::<Kappa>(&s).expect("parse"), k);
        }
        assert!(serde_json::from_str::<Kappa>("\"steady\"").is_err());
    }

    #[test]
    fn missing_fields_take_their_defaults() {
        let p: LuGre = serde_json::from_str(r#"{"sigma0": 200}"#).expect("partial JSON");
        assert_eq!(
            p,
            LuGre {
                sigma0: 200.0,
                ..LuGre::default()
            }
        );
    }
}
