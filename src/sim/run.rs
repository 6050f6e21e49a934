//! The scenario runner: a setup and its initial state → a recorded time series.

use super::integrate::{LinearlyImplicit, Ros2};
use super::scenario::{Friction, Integrator};
use super::series::Series;
use super::setup::Setup;
use super::wheel::{Plant, WheelSystem};
use crate::model::ParamError;
use crate::model::dynamics::DynamicModel;
use crate::model::slip::signed_slip;

/// Most cell-profile snapshots recorded over a run.
const PROFILE_SNAPSHOTS: usize = 301;
/// Most values all cell-profile snapshots of a run may hold together.
const PROFILE_VALUES_MAX: usize = 2_000_000;
/// Step-size controller of the adaptive scheme: safety factor and growth limits.
const SAFETY: f64 = 0.9;
const GROW_MAX: f64 = 5.0;
const SHRINK_MAX: f64 = 0.2;
/// Smallest adaptive step, relative to `t_end`.
const H_MIN_RELATIVE: f64 = 1e-13;

/// Why a run stopped early.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum SimError {
    /// A parameter outside the valid box.
    #[error("{0}")]
    Param(#[from] ParamError),
    /// A state or the force became NaN or infinite.
    #[error(
        "at t = {t:.6} s the {quantity} became {value}; the run was stopped there \
         (a smaller dt, the adaptive integrator, or less extreme parameters may help)"
    )]
    NonFinite {
        /// When (s).
        t: f64,
        /// Which quantity.
        quantity: &'static str,
        /// Its value (NaN or ±∞).
        value: f64,
    },
    /// The adaptive scheme used up its step budget.
    #[error(
        "the adaptive integrator needed more than {limit} steps by t = {t:.6} s; the sgn law \
         chatters at every step (use sat), or raise max_steps / rtol"
    )]
    TooManySteps {
        /// The budget.
        limit: usize,
        /// How far it got (s).
        t: f64,
    },
    /// The adaptive step collapsed.
    #[error(
        "the adaptive step fell below {h:.1e} s at t = {t:.6} s (a discontinuity such as the sgn \
         law; use sat or the fixed-step integrator)"
    )]
    StepTooSmall {
        /// When (s).
        t: f64,
        /// The step (s).
        h: f64,
    },
}

/// A finished run.
#[derive(Clone, Debug)]
pub struct Run {
    /// The setup it ran.
    pub setup: Setup,
    /// What it recorded.
    pub series: Series,
    /// Accepted steps.
    pub steps: usize,
    /// Rejected steps (adaptive only).
    pub rejected: usize,
}

/// Run `setup` from its initial state to `t_end`.
pub fn run(setup: &Setup) -> Result<Run, SimError> {
    setup.validate()?;
    let sc = setup.scenario;
    let plant = match sc.friction {
        Friction::Static => Plant::Static(sc.static_map),
        f => Plant::Dynamic(f.dynamic().unwrap_or(DynamicModel::Lumped)),
    };
    let mut sys = WheelSystem::new(
        setup.tire(),
        setup.wheel,
        setup.controller,
        sc.mode,
        plant,
        sc.rig,
    );
    let dim = sys.dim();
    let cells = if sc.friction == Friction::Cells {
        sys.friction_states()
    } else {
        0
    };
    let r = setup.wheel.r;

    let mut y = vec![0.0; dim];
    y[0] = sc.v0;
    y[1] = sc.initial_omega(&setup.wheel);
    let mut y_new = vec![0.0; dim];
    let mut f0 = vec![0.0; dim];
    let mut ros = Ros2::new(dim);

    let fixed_steps = ((sc.t_end / sc.dt) - 1e-9).ceil().max(1.0) as usize;
    let rows = match sc.integrator {
        Integrator::Fixed => (fixed_steps + 1).min(sc.samples),
        Integrator::Adaptive => sc.samples.min(4096),
    };
    let mut rec = Recorder::new(sc.t_end, sc.samples, rows, cells);

    // adaptive tolerances: rtol times each state's natural scale
    let speed = sc.v0.abs().max((r * y[1]).abs()).max(1.0);
    let z_scale = setup.lugre.mu_max() / setup.lugre.sigma0;
    let atol: Vec<f64> = (0..dim)
        .map(|i| {
            sc.rtol
                * match i {
                    0 => speed,
                    1 => speed / r,
                    _ => z_scale,
                }
        })
        .collect();
    let groups = [2, dim - 2];

    let (mut t, mut x, mut phi) = (0.0, 0.0, 0.0);
    let (mut steps, mut rejected) = (0usize, 0usize);
    let mut h = sc.dt;
    let h_min = H_MIN_RELATIVE * sc.t_end;
    loop {
        sys.rhs(&y, &mut f0);
        check_finite(t, &y, sys.outputs.force)?;
        let done = match sc.integrator {
            Integrator::Fixed => steps >= fixed_steps,
            Integrator::Adaptive => t >= sc.t_end,
        };
        rec.record(t, &y, &sys, (x, phi), r, done);
        if done {
            break;
        }
        match sc.integrator {
            Integrator::Fixed => {
                let t_next = if steps + 1 == fixed_steps {
                    sc.t_end
                } else {
                    (steps + 1) as f64 * sc.dt
                };
                h = t_next - t;
                ros.step(&mut sys, &y, &f0, h, &mut y_new);
                (x, phi) = advance(x, phi, h, &y, &y_new);
                t = t_next;
            }
            Integrator::Adaptive => loop {
                if steps + rejected >= sc.max_steps {
                    return Err(SimError::TooManySteps {
                        limit: sc.max_steps,
                        t,
                    });
                }
                let last = t + h >= sc.t_end;
                let step = if last { sc.t_end - t } else { h };
                ros.step(&mut sys, &y, &f0, step, &mut y_new);
                let err = ros.error_norm(step, &y, &y_new, &atol, sc.rtol, &groups);
                let factor = if err == 0.0 {
                    GROW_MAX
                } else {
                    SAFETY * err.powf(-0.5)
                };
                if err <= 1.0 {
                    (x, phi) = advance(x, phi, step, &y, &y_new);
                    t = if last { sc.t_end } else { t + step };
                    h = step * factor.clamp(SHRINK_MAX, GROW_MAX);
                    break;
                }
                rejected += 1;
                h = step * factor.clamp(SHRINK_MAX, 1.0);
                if h < h_min {
                    return Err(SimError::StepTooSmall { t, h });
                }
            },
        }
        std::mem::swap(&mut y, &mut y_new);
        steps += 1;
    }
    Ok(Run {
        setup: *setup,
        series: rec.series,
        steps,
        rejected,
    })
}

/// Distance and wheel angle by the trapezoidal rule (second order, like ROS2).
#[inline]
fn advance(x: f64, phi: f64, h: f64, y: &[f64], y_new: &[f64]) -> (f64, f64) {
    (
        x + 0.5 * h * (y[0] + y_new[0]),
        phi + 0.5 * h * (y[1] + y_new[1]),
    )
}

fn check_finite(t: f64, y: &[f64], force: f64) -> Result<(), SimError> {
    let bad = [
        ("speed v", y[0]),
        ("wheel speed ω", y[1]),
        ("friction force F", force),
    ];
    match bad.into_iter().find(|(_, x)| !x.is_finite()) {
        Some((quantity, value)) => Err(SimError::NonFinite { t, quantity, value }),
        None => Ok(()),
    }
}

/// Records rows evenly in time (every step when steps are coarser than the sampling) and cell
/// profiles at a coarser interval.
struct Recorder {
    series: Series,
    interval: f64,
    next: f64,
    profile_interval: f64,
    next_profile: f64,
    cells: usize,
}

impl Recorder {
    fn new(t_end: f64, samples: usize, rows: usize, cells: usize) -> Self {
        let mut series = Series::with_capacity(rows);
        let snapshots = PROFILE_VALUES_MAX
            .checked_div(cells)
            .map_or(0, |n| PROFILE_SNAPSHOTS.min(n).max(2));
        series.profiles.cells = cells;
        series.profiles.t.reserve(snapshots);
        series.profiles.z.reserve(snapshots * cells);
        Self {
            series,
            interval: t_end / (samples - 1) as f64,
            next: 0.0,
            profile_interval: if snapshots > 1 {
                t_end / (snapshots - 1) as f64
            } else {
                f64::INFINITY
            },
            next_profile: 0.0,
            cells,
        }
    }

    /// Record the state at `t` (with the distance and wheel angle `(x, φ)`) if a sample is due.
    fn record(
        &mut self,
        t: f64,
        y: &[f64],
        sys: &WheelSystem,
        (x, phi): (f64, f64),
        r: f64,
        last: bool,
    ) {
        // a small slack so that rounding in t never skips a sample
        let slack = 1e-9 * self.interval;
        if !(last || t + slack >= self.next) {
            return;
        }
        while self.next <= t + slack {
            self.next += self.interval;
        }
        let o = sys.outputs;
        let s = &mut self.series;
        let z = &y[2..];
        s.t.push(t);
        s.v.push(y[0]);
        s.omega.push(y[1]);
        s.s.push(signed_slip(y[0], y[1], r));
        s.sliding.push(o.sliding);
        s.force.push(o.force);
        s.mu.push(o.mu);
        s.force_hat.push(o.force_hat);
        s.torque.push(o.torque);
        s.x.push(x);
        s.phi.push(phi);
        s.x_p.push(x - r * phi.sin());
        s.y_p.push(r - r * phi.cos());
        s.z.push(DynamicModel::mean(z));
        if self.cells > 0 && (last || t + slack >= self.next_profile) {
            while self.next_profile <= t + slack {
                self.next_profile += self.profile_interval;
            }
            s.profiles.t.push(t);
            s.profiles.z.extend_from_slice(z);
        }
    }
}
