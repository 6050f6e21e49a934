//! # tirelab
//!
//! An interactive lab for the dynamic tire/road friction models of Canudas de Wit & Tsiotras,
//! "Dynamic Tire Friction Models for Vehicle Traction Control" (CDC 1999): the magic formula, the
//! lumped and distributed LuGre models, the road factor θ, the one-wheel system and the
//! sliding-mode traction controller of the paper's numerical example.
//!
//! The layers depend one way:
//!
//! - [`model`]: friction laws, pure functions of state and parameters;
//! - [`sim`]: the wheel, the controller, the integrator, scenarios and time series;
//! - `cli` (feature `cli`): the command line over the two;
//! - `app` and `render` (feature `app`): the egui application and its wgpu wheel.
//!
//! `model` and `sim` build without any GUI dependency (`--no-default-features`).

#![cfg_attr(test, allow(clippy::float_cmp))]

pub mod export;
pub mod fit;
pub mod model;
pub mod sim;

#[cfg(feature = "cli")]
pub mod cli;

#[cfg(feature = "app")]
pub mod app;
#[cfg(feature = "app")]
pub mod render;
