//! # rbkin-web
//!
//! The browser widget: the rbkin core compiled to WebAssembly, drawing its world-space draw
//! list ([`rbkin_core::draw`]) with wgpu. [`tess`] (lyon tessellation of the draw list in
//! device pixels) is plain Rust and tested natively; everything that touches the browser
//! (`web`: the wasm-bindgen `Widget`, the GPU, the DOM overlay, pointer dragging) is compiled
//! only for `wasm32`, so `cargo test --workspace` builds this crate on any host.

pub mod tess;

#[cfg(target_arch = "wasm32")]
pub mod api;
#[cfg(target_arch = "wasm32")]
mod gpu;
#[cfg(target_arch = "wasm32")]
mod web;
#[cfg(target_arch = "wasm32")]
pub use web::Widget;
