//! The forcelab controller SDK: write a controller plugin in safe Rust.
//!
//! A plugin is a `cdylib` that implements [`Controller`] and exports it with
//! [`export_controller!`]; the host loads it and drives create → step* (→ reset → step*)* →
//! destroy through the C ABI of `controllers/include/forcelab_controller.h`.
//!
//! Modules:
//! - [`abi`]: `#[repr(C)]` mirror of the C header (shared with the host).
//! - [`controller`]: the [`Controller`] trait, [`StepStatus`], [`ControllerError`], [`Channel`],
//!   [`CreateContext`], [`StepInput`], [`StepOutput`].
//! - [`params`]: [`Params`], the scene's parameters with strict name and type checks.
//! - [`param_spec`]: [`ParamSpec`], a declared parameter (ABI 1.2), and [`DeclView`], its
//!   checker shared with the host.
//! - [`robot`]: [`RobotInfo`] and [`CommandKind`].
//! - [`model`]: [`Model`], safe wrapper of the host's model services.
//! - [`velocity`]: [`DifferencingVelocity`], Volpe & Khosla eq. 27.
//! - [`export`]: the glue behind [`export_controller!`] (panic-safe `extern "C"` entry points).
//!
//! A complete controller that holds the joints at their start position with a stiffness from
//! the scene:
//!
//! ```
//! use forcelab_sdk::{
//!     export_controller, Channel, Controller, ControllerError, CreateContext, StepInput,
//!     StepOutput, StepStatus,
//! };
//!
//! struct Hold {
//!     stiffness_nm_rad: f64,
//!     start: Option<Vec<f64>>,
//! }
//!
//! impl Controller for Hold {
//!     fn create(ctx: &mut CreateContext<'_>) -> Result<Self, ControllerError> {
//!         let stiffness_nm_rad = ctx.params().number_or("stiffness_nm_rad", 50.0)?;
//!         ctx.params().finish()?; // rejects parameters never asked for
//!         Ok(Self { stiffness_nm_rad, start: None })
//!     }
//!
//!     fn channels(&self) -> Vec<Channel> {
//!         vec![Channel::new("q_err_0", "rad")]
//!     }
//!
//!     fn step(
//!         &mut self,
//!         input: &StepInput<'_>,
//!         output: &mut StepOutput<'_>,
//!     ) -> Result<StepStatus, ControllerError> {
//!         let start = self.start.get_or_insert_with(|| input.q().to_vec());
//!         for ((tau, q), q0) in output.commands().iter_mut().zip(input.q()).zip(start.iter()) {
//!             *tau = self.stiffness_nm_rad * (q0 - q);
//!         }
//!         let err = start.first().zip(input.q().first()).map_or(0.0, |(a, b)| a - b);
//!         output.channels()[0] = err;
//!         Ok(StepStatus::Ok)
//!     }
//!
//!     fn reset(&mut self) -> Result<(), ControllerError> {
//!         self.start = None;
//!         Ok(())
//!     }
//! }
//!
//! export_controller!(Hold);
//! # fn main() {}
//! ```
#![deny(unsafe_op_in_unsafe_fn)]
#![warn(clippy::undocumented_unsafe_blocks)]

pub mod abi;
pub mod controller;
pub mod export;
mod host;
pub mod model;
pub mod param_spec;
pub mod params;
pub mod robot;
pub mod velocity;

pub use controller::{
    Channel, ChannelRole, Controller, ControllerError, CreateContext, StepInput, StepOutput,
    StepStatus,
};
pub use model::Model;
pub use param_spec::{DeclView, ParamKind, ParamSpec};
pub use params::{ParamValue, Params};
pub use robot::{CommandKind, RobotInfo};
pub use velocity::DifferencingVelocity;

/// Exports a [`Controller`] as a forcelab plugin.
///
/// Generates the static descriptor and
/// `#[no_mangle] pub extern "C" fn forcelab_controller_descriptor() -> *const FlDescriptor`,
/// with the plugin's name and version from `CARGO_PKG_NAME` and `CARGO_PKG_VERSION`. Use it once
/// per `cdylib` crate. See the crate docs for a complete example.
#[macro_export]
macro_rules! export_controller {
    ($controller:ty) => {
        /// The plugin marker the export macro generated.
        struct __ForcelabPlugin;

        impl $crate::export::Plugin for __ForcelabPlugin {
            type Controller = $controller;
            const NAME: &'static ::core::ffi::CStr =
                $crate::export::c_str(concat!(env!("CARGO_PKG_NAME"), "\0"));
            const VERSION: &'static ::core::ffi::CStr =
                $crate::export::c_str(concat!(env!("CARGO_PKG_VERSION"), "\0"));
        }

        /// The plugin's entry table (forcelab controller ABI).
        #[unsafe(no_mangle)]
        pub extern "C" fn forcelab_controller_descriptor() -> *const $crate::abi::FlDescriptor {
            static DESCRIPTOR: $crate::export::Descriptor =
                $crate::export::descriptor::<__ForcelabPlugin>();
            DESCRIPTOR.as_ptr()
        }
    };
}
