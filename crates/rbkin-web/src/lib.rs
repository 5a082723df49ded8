//! # rbkin-web
//!
//! The browser widget: the rbkin core compiled to WebAssembly, drawing its world-space draw
//! list ([`rbkin_core::draw`]) with wgpu. [`tess`] (lyon tessellation of the draw list in
//! device pixels), [`live`] (the mechanism a widget shows: scene, state, drags, simulation)
//! [`options`] (the widget's typed options) and [`camera`] (fit, zoom, pan) are plain Rust and tested natively;
//! everything that touches the browser (`web`: the wasm-bindgen `Widget`, its camera, DOM
//! labels and input; `gpu`; `panic`, the panic router) is compiled only for `wasm32`,
//! so `cargo test --workspace` builds this crate on any host.

pub mod camera;
pub mod live;
pub mod options;
pub mod tess;

#[cfg(target_arch = "wasm32")]
mod gpu;
#[cfg(target_arch = "wasm32")]
mod panic;
#[cfg(any(test, all(target_arch = "wasm32", feature = "webgl")))]
mod shader_ir;
#[cfg(target_arch = "wasm32")]
mod web;
#[cfg(target_arch = "wasm32")]
pub use web::Widget;

#[cfg(all(target_arch = "wasm32", not(any(feature = "webgpu", feature = "webgl"))))]
compile_error!("build rbkin-web for wasm32 with its `webgpu` or `webgl` feature (or build crates/rbkin-web-webgpu or crates/rbkin-web-webgl)");
