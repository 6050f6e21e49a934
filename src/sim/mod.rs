//! Time: the one-wheel system, the controller, integration, scenarios and their time series.
//!
//! Imports only [`crate::model`].

pub mod chatter;
pub mod compare;
pub mod control;
pub mod integrate;
pub mod presets;
pub mod run;
pub mod scenario;
pub mod series;
pub mod setup;
pub mod summary;
pub mod wheel;

pub use control::{Controller, Estimate, Law};
pub use run::{Run, SimError, run};
pub use scenario::{Friction, Integrator, Scenario};
pub use series::Series;
pub use setup::{Setup, SetupError};
pub use summary::Summary;
