//! Named setups: the paper's figures, the literature parameter sets and the road surfaces, each
//! with its provenance.

use super::control::Controller;
use super::scenario::{Friction, Scenario};
use super::setup::Setup;
use crate::model::presets::{BURCKHARDT_PROVENANCE, PACEJKA_PROVENANCE, lugre_sets, surfaces};
use crate::model::{Mode, Pacejka, StaticMap, Wheel};

/// What a preset changes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PresetGroup {
    /// A figure of the paper: every parameter of its run.
    Figure,
    /// A literature LuGre parameter set: the LuGre parameters only.
    ParameterSet,
    /// A road surface: the magic-formula parameters only.
    Surface,
}

impl PresetGroup {
    /// A heading for lists.
    pub fn label(self) -> &'static str {
        match self {
            Self::Figure => "paper figures",
            Self::ParameterSet => "LuGre parameter sets",
            Self::Surface => "road surfaces (magic formula)",
        }
    }
}

/// A named change to a setup.
#[derive(Clone, Debug)]
pub struct Preset {
    /// Name for `--preset` and permalinks.
    pub name: &'static str,
    /// What it changes.
    pub group: PresetGroup,
    /// A title for menus.
    pub title: &'static str,
    /// Where its numbers come from.
    pub provenance: String,
    /// Apply it.
    pub apply: fn(&mut Setup),
}

impl Preset {
    /// The default setup with this preset applied.
    pub fn setup(&self) -> Setup {
        let mut s = Setup::default();
        (self.apply)(&mut s);
        s
    }
}

/// The paper's example (Section 4) with the friction given.
fn paper_example(s: &mut Setup, friction: Friction) {
    let lugre = lugre_sets()[0].params;
    *s = Setup {
        lugre,
        wheel: Wheel::default(),
        controller: Controller::default(),
        scenario: Scenario {
            friction,
            static_map: StaticMap::Distributed,
            ..Scenario::default()
        },
        ..*s
    };
}

const EXAMPLE_PROVENANCE: &str = "Section 4: m = 500 kg, J = 0.2344 kg m², r = 0.25 m, \
     s_d = 0.15, 0-0.3 s, the smoothed law, LuGre parameters of Table 1 (reconstructed). Not in \
     the text, so tirelab's defaults: v(0) = 10 m/s rolling (s(0) = 0), k = 10 000 N m (the paper's \
     initial torque), Φ = 0.1 m/s.";

/// Every preset, in menu order.
pub fn all() -> Vec<Preset> {
    let sets = lugre_sets();
    let mut v = vec![
        Preset {
            name: "fig3",
            group: PresetGroup::Figure,
            title: "Fig. 3: distributed model, braking at 20 m/s",
            provenance: format!(
                "Fig. 3: the steady state (12) of the distributed model, braking at v = 20 m/s, \
                 θ = 1, 0.8, 0.6, 0.4; Table 1 parameters. {}",
                sets[0].provenance
            ),
            apply: |s| {
                paper_example(s, Friction::Static);
                s.scenario.mode = Mode::Braking;
                s.scenario.v0 = 20.0;
            },
        },
        Preset {
            name: "fig4",
            group: PresetGroup::Figure,
            title: "Fig. 4: traction control, static friction (12)",
            provenance: format!("{EXAMPLE_PROVENANCE} The wheel obeys the steady-state map (12)."),
            apply: |s| paper_example(s, Friction::Static),
        },
        Preset {
            name: "fig5",
            group: PresetGroup::Figure,
            title: "Fig. 5: traction control, dynamic friction (4)-(5)",
            provenance: format!("{EXAMPLE_PROVENANCE} The wheel obeys the lumped model (4)-(5)."),
            apply: |s| paper_example(s, Friction::Lumped),
        },
        Preset {
            name: "fig6",
            group: PresetGroup::Figure,
            title: "Fig. 6: distance travelled and the rim point's trace",
            provenance: format!(
                "{EXAMPLE_PROVENANCE} The runs of Figs. 4 and 5; the app shows both wheels, the \
                 command line runs the dynamic one (columns x, x_p, y_p)."
            ),
            apply: |s| paper_example(s, Friction::Lumped),
        },
    ];
    for set in sets {
        v.push(Preset {
            name: set.name,
            group: PresetGroup::ParameterSet,
            title: set.title,
            provenance: set.provenance.to_string(),
            apply: match set.name {
                "cdc1999" => |s| s.lugre = lugre_sets()[0].params,
                _ => |s| s.lugre = lugre_sets()[1].params,
            },
        });
    }
    for (name, title, _) in surfaces() {
        v.push(Preset {
            name,
            group: PresetGroup::Surface,
            title,
            provenance: PACEJKA_PROVENANCE.to_string(),
            apply: match name {
                "dry" => |s| s.pacejka = Pacejka::DRY,
                "wet" => |s| s.pacejka = Pacejka::WET,
                "snow" => |s| s.pacejka = Pacejka::SNOW,
                _ => |s| s.pacejka = Pacejka::ICE,
            },
        });
    }
    let _ = BURCKHARDT_PROVENANCE;
    v
}

/// The preset called `name`.
pub fn find(name: &str) -> Option<Preset> {
    all().into_iter().find(|p| p.name == name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_preset_is_valid_and_names_are_unique() {
        let all = all();
        for p in &all {
            p.setup()
                .validate()
                .unwrap_or_else(|e| panic!("{}: {e}", p.name));
            assert_eq!(all.iter().filter(|q| q.name == p.name).count(), 1);
        }
        assert_eq!(find("ice").expect("ice").setup().pacejka, Pacejka::ICE);
        assert_eq!(find("deur2001").expect("deur").setup().lugre.sigma0, 200.0);
    }
}
