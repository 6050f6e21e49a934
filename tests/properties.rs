//! Property tests over the whole parameter box the UI offers (its sliders' ranges).

#![allow(clippy::float_cmp, reason = "exact values are asserted on purpose")]

use proptest::prelude::*;
use tirelab::model::distributed::steady_mu;
use tirelab::model::spec::Spec;
use tirelab::model::{Burckhardt, Damping, LuGre, Mode, Pacejka, StaticMap, Tire, Wheel};
use tirelab::sim::{Controller, Friction, Law, Scenario, Setup, run};

fn in_slider<T>(specs: &'static [Spec<T>]) -> impl Strategy<Value = Vec<f64>> {
    specs
        .iter()
        .map(|s| {
            let (lo, hi) = s.slider;
            if s.log {
                (lo.ln()..=hi.ln()).prop_map(f64::exp).boxed()
            } else {
                (lo..=hi).boxed()
            }
        })
        .collect::<Vec<_>>()
}

fn apply<T>(specs: &'static [Spec<T>], values: &[f64], target: &mut T) {
    for (s, &x) in specs.iter().zip(values) {
        (s.set)(target, x);
    }
}

prop_compose! {
    /// A tire anywhere in the UI's box (μc ≤ μs enforced as the UI does).
    fn tire()(l in in_slider(LuGre::SPECS), p in in_slider(Pacejka::SPECS), b in in_slider(Burckhardt::SPECS),
              bristle in any::<bool>(), cells in 1usize..200) -> Tire {
        let mut t = Tire::default();
        apply(LuGre::SPECS, &l, &mut t.lugre);
        apply(Pacejka::SPECS, &p, &mut t.pacejka);
        apply(Burckhardt::SPECS, &b, &mut t.burckhardt);
        if t.lugre.mu_c > t.lugre.mu_s { std::mem::swap(&mut t.lugre.mu_c, &mut t.lugre.mu_s); }
        t.lugre.damping = if bristle { Damping::Bristle } else { Damping::Partial };
        t.lugre.cells = cells;
        t
    }
}

/// States including the corners: at rest, locked, spinning, reversing.
fn state() -> impl Strategy<Value = (f64, f64)> {
    prop_oneof![
        Just((0.0, 0.0)),
        (0.0..60.0f64).prop_map(|v| (v, 0.0)),
        (0.0..240.0f64).prop_map(|w| (0.0, w)),
        (-60.0..60.0f64, -240.0..240.0f64),
        (1e-12..1e-6f64, 1e-12..1e-6f64),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

    #[test]
    fn every_static_map_is_finite_and_odd(t in tire(), (v, w) in state(), r in 0.1..0.6f64) {
        for m in StaticMap::ALL {
            let mu = m.mu(&t, v, w, r);
            prop_assert!(mu.is_finite(), "{m:?} at v={v}, ω={w}: {mu}");
            let mirrored = m.mu(&t, -v, -w, r);
            prop_assert!((mu + mirrored).abs() <= 1e-12 * mu.abs().max(1.0), "{m:?}: {mu} vs {mirrored}");
        }
    }

    #[test]
    fn partial_steady_state_is_bounded_by_theta_mu_s(t in tire(), (v, w) in state(), r in 0.1..0.6f64) {
        let p = LuGre { damping: Damping::Partial, ..t.lugre };
        let v_r = r * w - v;
        let mu = steady_mu(&p, v_r, w, r);
        prop_assert!(mu.abs() <= p.theta * p.mu_s + (p.sigma2 * v_r).abs() + 1e-12, "{mu}");
    }
}

prop_compose! {
    fn setup()(t in tire(), wheel in in_slider(Wheel::SPECS), ctrl in in_slider(Controller::SPECS),
               law in prop_oneof![Just(Law::Sat), Just(Law::Sgn), Just(Law::Off)],
               friction in prop_oneof![Just(Friction::Static), Just(Friction::Lumped), Just(Friction::Kappa), Just(Friction::Cells)],
               map in prop_oneof![Just(StaticMap::Pacejka), Just(StaticMap::Burckhardt), Just(StaticMap::Lumped),
                                  Just(StaticMap::Kappa), Just(StaticMap::Distributed), Just(StaticMap::Cells)],
               braking in any::<bool>(), v0 in 0.0..50.0f64, s0 in 0.0..0.95f64) -> Setup {
        let mut s = Setup { lugre: t.lugre, pacejka: t.pacejka, burckhardt: t.burckhardt, ..Setup::default() };
        apply(Wheel::SPECS, &wheel, &mut s.wheel);
        apply(Controller::SPECS, &ctrl, &mut s.controller);
        s.controller.law = law;
        s.lugre.cells = s.lugre.cells.min(40);
        s.scenario = Scenario {
            friction, static_map: map, mode: if braking { Mode::Braking } else { Mode::Driving },
            v0, s0, t_end: 0.05, dt: 1e-4, ..Scenario::default()
        };
        s
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    #[test]
    fn closed_loop_runs_stay_finite_over_the_ui_box(s in setup()) {
        prop_assert!(s.validate().is_ok(), "{:?}", s.validate());
        let r = run(&s);
        prop_assert!(r.is_ok(), "{:?}", r.err());
        let r = r.expect("ok");
        for c in r.series.columns() {
            prop_assert!(c.data.iter().all(|x| x.is_finite()), "{} not finite", c.name);
        }
    }
}
