//! The wgpu wheel of Fig. 6: geometry ([`mesh`], [`wheel_scene`]) and its paint callback
//! ([`wheel_pass`]).

pub mod mesh;
pub mod wheel_pass;
pub mod wheel_scene;
