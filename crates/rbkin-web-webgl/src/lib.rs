//! The WebGL2 bundle of the rbkin widget: `rbkin-web` with wgpu's WebGL2 backend (wgpu-core
//! and naga included). `js/rbkin.js` fetches it only where WebGPU is missing.
pub use rbkin_web::*;
