//! The one-wheel system (1)-(2) closed by the controller, with any friction model, as a
//! [`LinearlyImplicit`] system for ROS2.
//!
//! State `y = [v, ω, z_1 … z_n]` (`n = 0` for a static map). The Jacobian has the block form
//!
//! ```text
//!     ⎡ M  B ⎤   M: 2×2, ∂(v̇, ω̇)/∂(v, ω)      B = b βᵀ: the force is linear in z
//! J = ⎣ C  T ⎦   C: n×2, ∂ż/∂(v, ω)          T: lower bidiagonal (transport along the patch)
//! ```
//!
//! so `(I − cJ) x = b` is solved through the 2×2 Schur complement with O(n) forward sweeps and no
//! n×n matrix. The friction's dependence on `(v, ω)` comes from the models' scalar rates by
//! finite differences; the controller's switching term enters through its secant slope
//! ([`Controller::switching_secant`]).

use super::control::{Controller, Estimate, Law};
use super::integrate::{Inverse2, LinearlyImplicit};
use crate::model::dynamics::Rates;
use crate::model::params::Damping;
use crate::model::slip::relative_velocity;
use crate::model::{DynamicModel, LuGre, Mode, StaticMap, Tire, Wheel};

/// Relative size of the finite-difference steps in `v` and `ω`.
const FD_RELATIVE: f64 = 1e-7;
/// Smallest finite-difference step in velocity (m/s).
const FD_FLOOR: f64 = 1e-9;

/// What the wheel's friction is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Plant {
    /// A static map.
    Static(StaticMap),
    /// A dynamic model with its states.
    Dynamic(DynamicModel),
}

/// The outputs of one evaluation of the right-hand side.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Outputs {
    /// Friction force F (N).
    pub force: f64,
    /// μ = F/Fn.
    pub mu: f64,
    /// The force the controller believes, F̂ (N).
    pub force_hat: f64,
    /// Axle torque u (N m).
    pub torque: f64,
    /// Sliding variable S (m/s).
    pub sliding: f64,
}

/// The closed-loop wheel.
pub struct WheelSystem {
    tire: Tire,
    wheel: Wheel,
    controller: Controller,
    mode: Mode,
    plant: Plant,
    rig: bool,
    normal_force: f64,
    feedforward: f64,
    n: usize,
    /// The last [`LinearlyImplicit::rhs`] outputs.
    pub outputs: Outputs,
    // The factorisation of I − cJ.
    c: f64,
    /// 1 / (1 + c (a + c_loss)): the constant diagonal of I − cT, inverted.
    diag_inv: f64,
    /// c · c_up: the sub-diagonal of I − cT is −this.
    sub: f64,
    /// β = ∂μ/∂z_i for i < n and for i = n (times Fn gives ∂F/∂z_i).
    beta: (f64, f64),
    /// Fn (1/m, (K_z − r)/J): B = b βᵀ.
    b: [f64; 2],
    /// W = (I − cT)⁻¹ C, interleaved [W_v, W_ω] per state.
    w: Vec<[f64; 2]>,
    /// βᵀ W.
    beta_w: [f64; 2],
    schur: Inverse2,
}

impl WheelSystem {
    /// A system for these parameters (assumed valid). With `rig`, v and ω are held fixed and only
    /// the friction states evolve.
    pub fn new(
        tire: Tire,
        wheel: Wheel,
        controller: Controller,
        mode: Mode,
        plant: Plant,
        rig: bool,
    ) -> Self {
        let n = match plant {
            Plant::Static(_) => 0,
            Plant::Dynamic(d) => d.states(&tire.lugre),
        };
        Self {
            tire,
            wheel,
            controller,
            mode,
            plant,
            rig,
            normal_force: wheel.normal_force(),
            feedforward: controller.feedforward(mode, &wheel),
            n,
            outputs: Outputs::default(),
            c: 0.0,
            diag_inv: 1.0,
            sub: 0.0,
            beta: (0.0, 0.0),
            b: [0.0; 2],
            w: vec![[0.0; 2]; n],
            beta_w: [0.0; 2],
            schur: Inverse2::new([[1.0, 0.0], [0.0, 1.0]]),
        }
    }

    /// The number of friction states.
    pub fn friction_states(&self) -> usize {
        self.n
    }

    fn lugre(&self) -> &LuGre {
        &self.tire.lugre
    }

    /// `μ` of the plant at `(v, ω)` for a static plant, and `μ̂` of the controller's map.
    #[inline]
    fn static_mu(&self, map: StaticMap, v: f64, omega: f64) -> f64 {
        map.mu(&self.tire, v, omega, self.wheel.r)
    }

    /// Finite-difference steps in v (m/s) and ω (rad/s) around `(v, ω)`.
    #[inline]
    fn fd_steps(&self, v: f64, omega: f64) -> (f64, f64) {
        let scale = v.abs().max((self.wheel.r * omega).abs());
        let dv = (FD_RELATIVE * scale).max(FD_FLOOR);
        (dv, dv / self.wheel.r)
    }

    /// `∂μ̂/∂v, ∂μ̂/∂ω` of a static map.
    fn static_gradient(&self, map: StaticMap, v: f64, omega: f64, mu: f64) -> (f64, f64) {
        let (dv, dw) = self.fd_steps(v, omega);
        (
            (self.static_mu(map, v + dv, omega) - mu) / dv,
            (self.static_mu(map, v, omega + dw) - mu) / dw,
        )
    }
}

impl LinearlyImplicit for WheelSystem {
    fn dim(&self) -> usize {
        2 + self.n
    }

    fn rhs(&mut self, y: &[f64], dy: &mut [f64]) {
        let (v, omega) = (y[0], y[1]);
        let r = self.wheel.r;
        let mu = match self.plant {
            Plant::Static(map) => self.static_mu(map, v, omega),
            Plant::Dynamic(d) => {
                let k = d.rates(self.lugre(), relative_velocity(v, omega, r), omega, r);
                d.derivative(&self.tire.lugre, &k, &y[2..], &mut dy[2..])
            }
        };
        let force = self.normal_force * mu;
        let force_hat = match self.controller.estimate {
            Estimate::Plant => force,
            Estimate::Map(map) => self.normal_force * self.static_mu(map, v, omega),
        };
        let sliding = self
            .controller
            .sliding_variable(self.mode, &self.wheel, v, omega);
        let torque = self
            .controller
            .torque(self.mode, &self.wheel, force_hat, sliding);
        if self.rig {
            dy[0] = 0.0;
            dy[1] = 0.0;
        } else {
            dy[0] = force / self.wheel.m;
            dy[1] = (torque - r * force) / self.wheel.j;
        }
        self.outputs = Outputs {
            force,
            mu,
            force_hat,
            torque,
            sliding,
        };
    }

    fn factor(&mut self, y: &[f64], c: f64) {
        let (v, omega) = (y[0], y[1]);
        let (r, fn_) = (self.wheel.r, self.normal_force);
        let v_r = relative_velocity(v, omega, r);
        self.c = c;
        // ∂μ/∂v and ∂μ/∂ω at fixed z, and the z-blocks
        let (mu_v, mu_w) = match self.plant {
            Plant::Static(map) => {
                let mu = self.static_mu(map, v, omega);
                self.diag_inv = 1.0;
                self.sub = 0.0;
                self.beta = (0.0, 0.0);
                self.beta_w = [0.0; 2];
                self.static_gradient(map, v, omega, mu)
            }
            Plant::Dynamic(d) => self.factor_dynamic(d, &y[2..], v, omega, v_r, c),
        };
        // the controller's force estimate and its gradient
        let uses_plant_force =
            self.controller.estimate == Estimate::Plant && self.controller.law != Law::Off;
        let (fh_v, fh_w) = match self.controller.estimate {
            _ if self.controller.law == Law::Off => (0.0, 0.0),
            Estimate::Plant => (fn_ * mu_v, fn_ * mu_w),
            Estimate::Map(map) => {
                let mu = self.static_mu(map, v, omega);
                let (a, b) = self.static_gradient(map, v, omega, mu);
                (fn_ * a, fn_ * b)
            }
        };
        let sliding = self
            .controller
            .sliding_variable(self.mode, &self.wheel, v, omega);
        let slope = self.controller.switching_secant(sliding);
        let (s_v, s_w) = self.controller.sliding_gradient(self.mode, &self.wheel);
        let k_sw = self.mode.sign() * self.controller.k * slope;
        let ff = if self.controller.law == Law::Off {
            0.0
        } else {
            self.feedforward
        };
        let u_v = ff * fh_v - k_sw * s_v;
        let u_w = ff * fh_w - k_sw * s_w;
        let (m, j) = (self.wheel.m, self.wheel.j);
        let jac = if self.rig {
            [[0.0; 2]; 2]
        } else {
            [
                [fn_ * mu_v / m, fn_ * mu_w / m],
                [(u_v - r * fn_ * mu_v) / j, (u_w - r * fn_ * mu_w) / j],
            ]
        };
        let k_z = if uses_plant_force {
            self.feedforward
        } else {
            0.0
        };
        self.b = if self.rig {
            [0.0; 2]
        } else {
            [fn_ / m, fn_ * (k_z - r) / j]
        };
        let bw = self.beta_w;
        let mut a = [
            [1.0 - c * jac[0][0], -c * jac[0][1]],
            [-c * jac[1][0], 1.0 - c * jac[1][1]],
        ];
        for (i, row) in a.iter_mut().enumerate() {
            for (k, entry) in row.iter_mut().enumerate() {
                *entry -= c * c * self.b[i] * bw[k];
            }
        }
        self.schur = Inverse2::new(a);
    }

    fn solve(&mut self, b: &mut [f64]) {
        let (bm, bz) = b.split_at_mut(2);
        // w = (I − cT)⁻¹ b_z, forward sweep, and βᵀw on the way. Written as
        // x_i = a·x_{i−1} + d·b_i (a = sub·d, d = 1/diag), only one multiply and one add are on
        // the serial chain; d·b_i is computed off it. (No `mul_add`: without a hardware FMA,
        // as on wasm32 and baseline x86-64, it is a library call.)
        // Cells go in pairs, x_{i+1} = a²·x_{i−1} + (a·d·b_i + d·b_{i+1}), so the chain advances
        // two cells per multiply-add.
        let (a, d) = (self.sub * self.diag_inv, self.diag_inv);
        let a2 = a * a;
        let (mut prev, mut sum) = (0.0, 0.0);
        let mut pairs = bz.chunks_exact_mut(2);
        for pair in &mut pairs {
            let (b0, b1) = (pair[0] * d, pair[1] * d);
            let x0 = a * prev + b0;
            let x1 = a2 * prev + (a * b0 + b1);
            pair[0] = x0;
            pair[1] = x1;
            sum += x0 + x1;
            prev = x1;
        }
        for zi in pairs.into_remainder() {
            let x = a * prev + *zi * d;
            *zi = x;
            sum += x;
            prev = x;
        }
        let bw = if self.n > 0 {
            self.beta.0 * sum + (self.beta.1 - self.beta.0) * prev
        } else {
            0.0
        };
        let c = self.c;
        let p = self
            .schur
            .apply([bm[0] + c * self.b[0] * bw, bm[1] + c * self.b[1] * bw]);
        bm[0] = p[0];
        bm[1] = p[1];
        for (zi, w) in bz.iter_mut().zip(&self.w) {
            *zi += c * (w[0] * p[0] + w[1] * p[1]);
        }
    }
}

impl WheelSystem {
    /// The dynamic plant's part of [`LinearlyImplicit::factor`]: T, β, W; returns `∂μ/∂(v, ω)`.
    fn factor_dynamic(
        &mut self,
        d: DynamicModel,
        z: &[f64],
        v: f64,
        omega: f64,
        v_r: f64,
        c: f64,
    ) -> (f64, f64) {
        let r = self.wheel.r;
        let p = self.tire.lugre;
        let n = self.n as f64;
        let (dv, dw) = self.fd_steps(v, omega);
        let k: Rates = d.rates(&p, v_r, omega, r);
        let k_r = d.rates(&p, v_r + dv, omega, r);
        let k_w = d.rates(&p, v_r, omega + dw, r);
        let a_r = (k_r.a - k.a) / dv;
        let loss_r = a_r + (k_r.c - k.c) / dv;
        let loss_w = (k_w.c - k.c) / dw;
        let transports = d.transports();
        let up = if transports { k.c } else { 0.0 };
        let (up_r, up_w) = if transports {
            ((k_r.c - k.c) / dv, loss_w)
        } else {
            (0.0, 0.0)
        };
        let loss = k.a + k.c;
        self.diag_inv = 1.0 / (1.0 + c * loss);
        self.sub = c * up;
        let bristle = transports && p.damping == Damping::Bristle;
        self.beta = if bristle {
            let b = (p.sigma0 - p.sigma1 * k.a) / n;
            (b, b)
        } else {
            (
                (p.sigma0 + p.sigma1 * (up - loss)) / n,
                (p.sigma0 - p.sigma1 * loss) / n,
            )
        };
        let a = self.sub * self.diag_inv;
        // C_i = ∂ż_i/∂(v, ω) and W = (I − cT)⁻¹ C in one sweep; Σz and z_n for ∂μ/∂(v, ω)
        let (mut z_prev, mut w_prev, mut sum_z, mut sum_w) = (0.0, [0.0; 2], 0.0, [0.0; 2]);
        for (zi, wi) in z.iter().zip(self.w.iter_mut()) {
            let d_vr = 1.0 - loss_r * zi + up_r * z_prev;
            let d_w = -loss_w * zi + up_w * z_prev;
            let col = [-d_vr, r * d_vr + d_w];
            // as in `solve`: one multiply and one add per component on the serial chain
            *wi = [
                a * w_prev[0] + col[0] * self.diag_inv,
                a * w_prev[1] + col[1] * self.diag_inv,
            ];
            w_prev = *wi;
            sum_w[0] += w_prev[0];
            sum_w[1] += w_prev[1];
            sum_z += zi;
            z_prev = *zi;
        }
        let z_last = z_prev;
        let (bc, bl) = self.beta;
        self.beta_w = [
            bc * sum_w[0] + (bl - bc) * w_prev[0],
            bc * sum_w[1] + (bl - bc) * w_prev[1],
        ];
        let (sum_d_vr, sum_d_w) = if bristle {
            (n - a_r * sum_z, 0.0)
        } else {
            (
                n - loss_r * sum_z + up_r * (sum_z - z_last),
                -loss_w * sum_z + up_w * (sum_z - z_last),
            )
        };
        let mu_vr = p.sigma1 * sum_d_vr / n + p.sigma2;
        let mu_wvr = p.sigma1 * sum_d_w / n;
        (-mu_vr, r * mu_vr + mu_wvr)
    }
}
