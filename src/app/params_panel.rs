//! The parameters panel: every parameter of the core, grouped, on a slider with its unit, exact
//! entry, a tooltip with its meaning and equation; presets with their provenance; reset and undo.

use egui::{ComboBox, RichText, Slider, SliderClamping, Ui};

use crate::model::spec::{Group, Spec};
use crate::model::{Burckhardt, Damping, Kappa, LuGre, Mode, Pacejka, StaticMap, Wheel};
use crate::sim::presets::{self, PresetGroup};
use crate::sim::{Controller, Estimate, Friction, Integrator, Law, Scenario, Setup};

/// One slider for `spec` on `target`; returns whether it changed. Typed values beyond the
/// slider's range are accepted as long as they are valid; invalid ones are refused.
fn spec_slider<T>(ui: &mut Ui, spec: &Spec<T>, target: &mut T) -> bool {
    let old = (spec.get)(target);
    let mut value = old;
    let unit = if spec.unit.is_empty() {
        String::new()
    } else {
        format!(" {}", spec.unit)
    };
    let response = ui
        .add(
            Slider::new(&mut value, spec.slider.0..=spec.slider.1)
                .logarithmic(spec.log)
                .clamping(SliderClamping::Never)
                .text(format!("{}{unit}", spec.symbol))
                .max_decimals(6),
        )
        .on_hover_text(spec.doc.split_whitespace().collect::<Vec<_>>().join(" "));
    super::probe::record(ui, format!("slider:{}", spec.key), response.rect);
    #[expect(
        clippy::float_cmp,
        reason = "an unchanged value is bit-for-bit the same"
    )]
    let changed = value != old;
    if changed && spec.is_valid(value) {
        (spec.set)(target, value);
        true
    } else {
        false
    }
}

fn group_sliders<T>(ui: &mut Ui, specs: &'static [Spec<T>], group: Group, target: &mut T) -> bool {
    let mut changed = false;
    for s in specs.iter().filter(|s| s.group == group) {
        changed |= spec_slider(ui, s, target);
    }
    changed
}

fn choice<T: PartialEq + Copy>(
    ui: &mut Ui,
    id: &str,
    label: &str,
    value: &mut T,
    options: &[(T, &str)],
    tooltip: &str,
) -> bool {
    let before = *value;
    let current = options
        .iter()
        .find(|(v, _)| *v == *value)
        .map_or("?", |(_, l)| *l);
    ComboBox::from_id_salt(id)
        .selected_text(current)
        .show_ui(ui, |ui| {
            for (v, l) in options {
                ui.selectable_value(value, *v, *l);
            }
        })
        .response
        .on_hover_text(tooltip);
    ui.label(label);
    before != *value
}

/// Draw the whole panel. A preset applied here writes its provenance into `notice` and is
/// returned by name (the app then shows the view it belongs to).
pub fn show(ui: &mut Ui, setup: &mut Setup, notice: &mut Option<String>) -> Option<&'static str> {
    let applied = presets_menu(ui, setup, notice);
    ui.separator();

    section(ui, "Road and tire: g(v_r), θ", true, |ui| {
        let mut p = setup.lugre;
        let mut changed = group_sliders(ui, LuGre::SPECS, Group::RoadTire, &mut p);
        // keep μc ≤ μs whichever one moved
        if changed && p.mu_c > p.mu_s {
            if (p.mu_s - setup.lugre.mu_s).abs() > 0.0 {
                p.mu_c = p.mu_s;
            } else {
                p.mu_s = p.mu_c;
            }
        }
        changed |= p != setup.lugre;
        if changed {
            setup.lugre = p;
        }
    });
    section(ui, "LuGre: σ0, σ1, σ2, L, κ, N", true, |ui| {
        group_sliders(ui, LuGre::SPECS, Group::LuGre, &mut setup.lugre);
        kappa_row(ui, &mut setup.lugre);
        let mut cells = setup.lugre.cells as f64;
        let r = ui
            .add(
                Slider::new(&mut cells, 1.0..=1000.0)
                    .logarithmic(true)
                    .clamping(SliderClamping::Never)
                    .integer()
                    .text("N cells"),
            )
            .on_hover_text(
                "Cells of the discretised distributed model (13)-(17), upwind. The steady state \
                 converges to (12) like 1/N; type up to 100 000.",
            );
        if r.changed() && cells.is_finite() {
            setup.lugre.cells = (cells.round() as usize).clamp(1, crate::model::params::CELLS_MAX);
        }
        ui.horizontal(|ui| {
            choice(
                ui,
                "damping",
                "σ1 reading",
                &mut setup.lugre.damping,
                &[
                    (Damping::Partial, "partial ∂δz/∂t"),
                    (Damping::Bristle, "bristle rate (1999 γ)"),
                ],
                "Which rate σ1 multiplies in the distributed model (7). Partial: zero in steady \
                 state. Bristle rate: the 1999 paper's γ = 1 − σ1|v_r|/g, which with σ1 of order \
                 1 s/m pushes |μ| above θμs.",
            );
        });
    });
    section(ui, "Magic formula: B, C, D, E", true, |ui| {
        group_sliders(ui, Pacejka::SPECS, Group::MagicFormula, &mut setup.pacejka);
        ui.horizontal_wrapped(|ui| {
            for (name, title, set) in crate::model::presets::surfaces() {
                if ui
                    .selectable_label(setup.pacejka == set, name)
                    .on_hover_text(title)
                    .clicked()
                {
                    setup.pacejka = set;
                    *notice = Some(format!(
                        "Magic formula: {title}. {}",
                        crate::model::presets::PACEJKA_PROVENANCE
                    ));
                }
            }
        });
    });
    section(ui, "Burckhardt: c1, c2, c3", false, |ui| {
        group_sliders(
            ui,
            Burckhardt::SPECS,
            Group::Burckhardt,
            &mut setup.burckhardt,
        );
    });
    section(ui, "Wheel: m, J, r", false, |ui| {
        group_sliders(ui, Wheel::SPECS, Group::Wheel, &mut setup.wheel);
    });
    section(ui, "Controller (18)-(21)", true, |ui| {
        ui.horizontal(|ui| {
            choice(
                ui,
                "law",
                "law",
                &mut setup.controller.law,
                &[
                    (Law::Sat, "k·sat(S/Φ)"),
                    (Law::Sgn, "k·sgn(S)"),
                    (Law::Off, "off (constant u)"),
                ],
                "The switching term of (18): the smoothed sat of the paper's figures, the \
                 discontinuous sgn of (21), or no controller at all.",
            );
        });
        group_sliders(
            ui,
            Controller::SPECS,
            Group::Controller,
            &mut setup.controller,
        );
        ui.horizontal(|ui| {
            let mut options: Vec<(Estimate, &str)> =
                vec![(Estimate::Plant, "the wheel's own force")];
            options.extend(
                StaticMap::ALL
                    .iter()
                    .map(|m| (Estimate::Map(*m), m.label())),
            );
            choice(
                ui,
                "estimate",
                "F̂",
                &mut setup.controller.estimate,
                &options,
                "The force F̂ the controller believes in (18). The paper gives it the true force; \
                 a static map here shows what happens when the controller's model is wrong.",
            );
        });
    });
    section(ui, "Scenario", true, |ui| {
        let sc = &mut setup.scenario;
        ui.horizontal(|ui| {
            choice(
                ui,
                "mode",
                "mode",
                &mut sc.mode,
                &[
                    (Mode::Driving, "driving (traction)"),
                    (Mode::Braking, "braking (ABS)"),
                ],
                "Traction (the paper's example) or its braking mirror.",
            );
        });
        ui.horizontal(|ui| {
            let options: Vec<(StaticMap, &str)> =
                StaticMap::ALL.iter().map(|m| (*m, m.label())).collect();
            choice(
                ui,
                "static_map",
                "static run",
                &mut sc.static_map,
                &options,
                "The map the static run obeys (Fig. 4 uses the distributed steady state (12)).",
            );
        });
        ui.horizontal(|ui| {
            if sc.friction == Friction::Static {
                sc.friction = Friction::Lumped;
            }
            choice(
                ui,
                "dynamic",
                "dynamic run",
                &mut sc.friction,
                &[
                    (Friction::Lumped, "lumped (4)-(5)"),
                    (Friction::Kappa, "κ-lumped"),
                    (Friction::Cells, "N cells (13)-(17)"),
                ],
                "The model the dynamic run obeys (Fig. 5 uses the lumped model).",
            );
        });
        group_sliders(ui, Scenario::SPECS, Group::Scenario, sc);
        omega0_row(ui, sc);
        ui.checkbox(&mut sc.rig, "test rig: hold v and ω").on_hover_text(
            "The tire on a test drum: v and ω stay at their initial values and only the friction \
             state evolves — the step response of the friction model at constant slip.",
        );
        ui.horizontal(|ui| {
            choice(
                ui,
                "integrator",
                "integrator",
                &mut sc.integrator,
                &[
                    (Integrator::Fixed, "ROS2, fixed Δt"),
                    (Integrator::Adaptive, "ROS2, adaptive"),
                ],
                "ROS2 is a 2nd-order L-stable linearly implicit scheme: stable at any step for \
                 the stiff bristle, damping and controller dynamics. Adaptive controls the step \
                 with its embedded 1st-order estimate to rtol.",
            );
        });
    });
    applied
}

fn omega0_row(ui: &mut Ui, sc: &mut Scenario) {
    ui.horizontal(|ui| {
        let mut set = sc.omega0.is_some();
        if ui
            .checkbox(&mut set, "set ω(0)")
            .on_hover_text("Give ω(0) directly (e.g. a wheel spinning at v = 0) instead of s(0).")
            .changed()
        {
            sc.omega0 = set.then_some(sc.v0 / 0.25);
        }
        if let Some(mut w) = sc.omega0 {
            let r = ui.add(
                Slider::new(&mut w, 0.0..=300.0)
                    .clamping(SliderClamping::Never)
                    .text("ω(0) rad/s"),
            );
            if r.changed() && w.is_finite() && w.abs() <= 1e5 {
                sc.omega0 = Some(w);
            }
        }
    });
}

fn kappa_row(ui: &mut Ui, p: &mut LuGre) {
    ui.horizontal(|ui| {
        let mut matched = p.kappa == Kappa::SteadyState;
        if ui
            .checkbox(&mut matched, "κ = κ_ss")
            .on_hover_text(
                "κ of the average lumped model ż̄ = v_r − (σ0|v_r|/g + κ r|ω|) z̄. κ_ss(v_r, ω) makes \
                 its steady state equal the distributed (12) exactly; a constant κ L ≈ 1.2–1.5 is \
                 the usual approximation.",
            )
            .changed()
        {
            p.kappa = if matched { Kappa::SteadyState } else { Kappa::Constant(1.2 / p.patch_length) };
        }
        if let Kappa::Constant(mut k) = p.kappa {
            let r = ui.add(
                Slider::new(&mut k, 0.0..=40.0).clamping(SliderClamping::Never).text("κ 1/m"),
            );
            if r.changed() && k.is_finite() && (0.0..=1e4).contains(&k) {
                p.kappa = Kappa::Constant(k);
            }
        }
    });
}

fn section(ui: &mut Ui, title: &str, open: bool, body: impl FnOnce(&mut Ui)) {
    egui::CollapsingHeader::new(RichText::new(title).strong())
        .default_open(open)
        .show(ui, body);
}

fn presets_menu(
    ui: &mut Ui,
    setup: &mut Setup,
    notice: &mut Option<String>,
) -> Option<&'static str> {
    let mut applied = None;
    ui.horizontal_wrapped(|ui| {
        ui.label("Presets:");
        for group in [
            PresetGroup::Figure,
            PresetGroup::ParameterSet,
            PresetGroup::Surface,
        ] {
            let title = match group {
                PresetGroup::Figure => "paper figures",
                PresetGroup::ParameterSet => "parameter sets",
                PresetGroup::Surface => "surfaces",
            };
            ui.menu_button(title, |ui| {
                for p in presets::all().into_iter().filter(|p| p.group == group) {
                    let button = ui.button(p.title).on_hover_text(&p.provenance);
                    if button.clicked() {
                        (p.apply)(setup);
                        *notice = Some(format!("{}. {}", p.title, p.provenance));
                        applied = Some(p.name);
                        ui.close();
                    }
                }
            })
            .response
            .on_hover_text(group.label());
        }
    });
    applied
}
