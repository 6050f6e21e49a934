//! What the views show, computed from the state by the core — exactly as the command line
//! computes it — and recomputed only when its inputs change.

use egui_plot::PlotPoint;

use super::state::{Family, MapsSettings};
use crate::model::presets::surfaces;
use crate::model::{Curve, StaticMap, Tire};
use crate::sim::chatter::{ChatterRow, sweep};
use crate::sim::compare::{Comparison, compare};
use crate::sim::{Friction, Run, Series, Setup, Summary, run};

/// Points per μ–s curve.
pub const CURVE_POINTS: usize = 401;
/// The θ family of Fig. 3.
pub const THETAS: [f64; 4] = [1.0, 0.8, 0.6, 0.4];
/// The speed family (m/s).
pub const SPEEDS: [f64; 4] = [5.0, 10.0, 20.0, 40.0];
/// Tolerance on `|μ| > θμs` before a curve is flagged unphysical.
const BOUND_SLACK: f64 = 1e-9;

/// One curve of the μ–s view.
#[derive(Clone, Debug)]
pub struct CurveData {
    /// Legend label.
    pub label: String,
    /// Index into the palette.
    pub color: usize,
    /// Whether it is the curve the sliders edit (drawn bold).
    pub primary: bool,
    /// `(s, μ)` with μ signed like v_r.
    pub points: Vec<PlotPoint>,
    /// The optimal slip and μ there.
    pub peak: (f64, f64),
    /// The model, for the unphysical check.
    pub model: StaticMap,
    /// The largest `|μ|` above the bound `θμs`, when there is one (LuGre models only).
    pub excess: Option<f64>,
}

/// The quantities of the time view, in plot order.
pub const QUANTITIES: [(&str, &str); 6] = [
    ("torque u", "N m"),
    ("slip s", ""),
    ("friction force F", "N"),
    ("speed v and rω", "m/s"),
    ("sliding variable S", "m/s"),
    ("distance x", "m"),
];

/// One run's curves for the time view, `[quantity] → (t, y)` points, plus rω for the speed plot.
pub struct TimeCurves {
    /// The quantities of [`QUANTITIES`].
    pub quantities: [Vec<PlotPoint>; 6],
    /// rω (m/s), drawn dashed on the speed plot.
    pub surface_speed: Vec<PlotPoint>,
    /// The run's path on the μ–s plane, `(s, μ)` with μ signed like v_r.
    pub path: Vec<PlotPoint>,
    /// The same path as `(s, |μ|)`, for the μ–s view's |μ| mode.
    pub path_abs: Vec<PlotPoint>,
    /// The sliding variable's phase portrait `(S, Ṡ)`, Ṡ by differences of the samples.
    pub phase: Vec<PlotPoint>,
}

impl TimeCurves {
    fn of(s: &Series, r: f64) -> Self {
        let col = |y: &[f64]| {
            s.t.iter()
                .zip(y)
                .map(|(&t, &y)| PlotPoint::new(t, y))
                .collect()
        };
        Self {
            quantities: [
                col(&s.torque),
                col(&s.s),
                col(&s.force),
                col(&s.v),
                col(&s.sliding),
                col(&s.x),
            ],
            surface_speed: s
                .t
                .iter()
                .zip(&s.omega)
                .map(|(&t, &w)| PlotPoint::new(t, r * w))
                .collect(),
            phase: s
                .t
                .windows(2)
                .zip(s.sliding.windows(2))
                .filter(|(t, _)| t[1] > t[0])
                .map(|(t, y)| PlotPoint::new(0.5 * (y[0] + y[1]), (y[1] - y[0]) / (t[1] - t[0])))
                .collect(),
            path: s
                .s
                .iter()
                .zip(&s.mu)
                .map(|(&slip, &mu)| PlotPoint::new(slip, mu))
                .collect(),
            path_abs: s
                .s
                .iter()
                .zip(&s.mu)
                .map(|(&slip, &mu)| PlotPoint::new(slip, mu.abs()))
                .collect(),
        }
    }
}

/// The comparison runs and their key numbers.
pub struct Runs {
    /// Both runs.
    pub runs: Comparison,
    /// Summary of the static run.
    pub fixed: Summary,
    /// Summary of the dynamic run.
    pub dynamic: Summary,
    /// Plot data of the static run.
    pub fixed_curves: TimeCurves,
    /// Plot data of the dynamic run.
    pub dynamic_curves: TimeCurves,
}

impl Runs {
    /// The end of the runs (s).
    pub fn t_end(&self) -> f64 {
        self.runs.dynamic.series.t.last().copied().unwrap_or(0.0)
    }
}

/// The runs of the contact-patch panel: the same setup on the N-cell and the κ-lumped model.
pub struct PatchRuns {
    /// N-cell model (13)-(17): the deflection profile δz(ζ, t).
    pub cells: Run,
    /// κ-lumped model: the mean deflection z̄(t).
    pub kappa: Run,
}

/// Cached results.
#[derive(Default)]
pub struct Derived {
    chatter_key: Option<Setup>,
    /// The chattering sweep of the controller lab, or why it failed.
    pub chatter: Option<Result<Vec<ChatterRow>, String>>,
    patch_key: Option<Setup>,
    /// The contact-patch runs, or why they failed (computed only while the panel is open).
    pub patch: Option<Result<PatchRuns, String>>,
    maps_key: Option<(Tire, f64, MapsSettings)>,
    /// The μ–s curves.
    pub curves: Vec<CurveData>,
    runs_key: Option<Setup>,
    /// The comparison, or why it failed.
    pub runs: Option<Result<Runs, String>>,
    /// Milliseconds the last recomputation of the maps took.
    pub maps_ms: f64,
    /// Milliseconds the last recomputation of the runs took.
    pub runs_ms: f64,
}

impl Derived {
    /// Bring the curves up to date with `setup` and `maps`.
    pub fn update_maps(&mut self, setup: &Setup, maps: &MapsSettings) {
        let key = (setup.tire(), setup.wheel.r, *maps);
        if self.maps_key == Some(key) {
            return;
        }
        let start = web_time::Instant::now();
        self.curves = curves(setup, maps);
        self.maps_key = Some(key);
        self.maps_ms = start.elapsed().as_secs_f64() * 1e3;
    }

    /// Bring the comparison runs up to date with `setup`.
    pub fn update_runs(&mut self, setup: &Setup) {
        if self.runs_key == Some(*setup) {
            return;
        }
        let start = web_time::Instant::now();
        let r = setup.wheel.r;
        self.runs = Some(compare(setup).map_err(|e| e.to_string()).map(|runs| Runs {
            fixed: Summary::of(&runs.fixed),
            dynamic: Summary::of(&runs.dynamic),
            fixed_curves: TimeCurves::of(&runs.fixed.series, r),
            dynamic_curves: TimeCurves::of(&runs.dynamic.series, r),
            runs,
        }));
        self.runs_key = Some(*setup);
        self.runs_ms = start.elapsed().as_secs_f64() * 1e3;
    }

    /// Bring the contact-patch runs up to date with `setup`.
    pub fn update_patch(&mut self, setup: &Setup) {
        if self.patch_key == Some(*setup) {
            return;
        }
        let with = |friction| {
            let mut s = *setup;
            s.scenario.friction = friction;
            run(&s).map_err(|e| e.to_string())
        };
        self.patch = Some(with(Friction::Cells).and_then(|cells| {
            let kappa = with(Friction::Kappa)?;
            Ok(PatchRuns { cells, kappa })
        }));
        self.patch_key = Some(*setup);
    }

    /// Bring the controller lab's chattering sweep up to date with `setup`.
    pub fn update_chatter(&mut self, setup: &Setup) {
        if self.chatter_key == Some(*setup) {
            return;
        }
        self.chatter = Some(sweep(setup).map_err(|e| e.to_string()));
        self.chatter_key = Some(*setup);
    }

    /// The comparison when it succeeded.
    pub fn ok_runs(&self) -> Option<&Runs> {
        self.runs.as_ref().and_then(|r| r.as_ref().ok())
    }
}

fn curve(
    tire: &Tire,
    c: &Curve,
    label: String,
    color: usize,
    primary: bool,
    magnitude: bool,
) -> CurveData {
    let points = (0..CURVE_POINTS)
        .map(|i| {
            let s = i as f64 / (CURVE_POINTS - 1) as f64;
            let mu = c.mu(tire, s);
            PlotPoint::new(s, if magnitude { mu.abs() } else { mu })
        })
        .collect::<Vec<_>>();
    let bound = tire.lugre.mu_max();
    let worst = points.iter().fold(0.0f64, |m, p| m.max(p.y.abs()));
    let excess = (c.model.is_lugre() && worst > bound * (1.0 + BOUND_SLACK)).then_some(worst);
    let (s_peak, mu_peak) = c.peak(tire);
    let peak = (s_peak, if magnitude { mu_peak.abs() } else { mu_peak });
    CurveData {
        label,
        color,
        primary,
        points,
        peak,
        model: c.model,
        excess,
    }
}

/// The curves of the μ–s view for these settings.
pub fn curves(setup: &Setup, maps: &MapsSettings) -> Vec<CurveData> {
    let tire = setup.tire();
    let base = Curve {
        model: maps.model,
        mode: maps.mode,
        speed: maps.speed,
        r: setup.wheel.r,
    };
    let m = maps.magnitude;
    match maps.family {
        Family::Surfaces => {
            let c = Curve {
                model: StaticMap::Pacejka,
                ..base
            };
            let mut v = vec![curve(&tire, &c, "current B, C, D, E".into(), 0, true, m)];
            for (i, (_, title, set)) in surfaces().into_iter().enumerate() {
                let t = Tire {
                    pacejka: set,
                    ..tire
                };
                v.push(curve(&t, &c, title.to_string(), i + 1, false, m));
            }
            v
        }
        Family::Theta => {
            let mut v = vec![curve(
                &tire,
                &base,
                format!("{} θ = {} (current)", maps.model.label(), setup.lugre.theta),
                0,
                true,
                m,
            )];
            for (i, theta) in THETAS.into_iter().enumerate() {
                let mut t = tire;
                t.lugre.theta = theta;
                v.push(curve(&t, &base, format!("θ = {theta}"), i + 1, false, m));
            }
            v
        }
        Family::Speed => {
            let mut v = vec![curve(
                &tire,
                &base,
                format!("{} at {} m/s (current)", maps.model.label(), maps.speed),
                0,
                true,
                m,
            )];
            for (i, speed) in SPEEDS.into_iter().enumerate() {
                let c = Curve { speed, ..base };
                v.push(curve(&tire, &c, format!("{speed} m/s"), i + 1, false, m));
            }
            v
        }
        Family::Models => StaticMap::ALL
            .into_iter()
            .enumerate()
            .filter(|(i, _)| maps.overlay[*i])
            .map(|(i, model)| {
                let c = Curve { model, ..base };
                curve(
                    &tire,
                    &c,
                    model.label().to_string(),
                    i,
                    model == maps.model,
                    m,
                )
            })
            .collect(),
    }
}
