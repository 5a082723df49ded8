//! The WebGPU bundle of the rbkin widget: `rbkin-web` with wgpu's WebGPU backend only
//! (about a tenth of the WebGL2 bundle's size). `js/rbkin.js` loads it where
//! `navigator.gpu` gives an adapter.
pub use rbkin_web::*;
