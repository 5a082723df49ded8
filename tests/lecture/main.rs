//! The lecture harness: every worked example of the lecture, solved headless from its scene
//! in `www/scenes/lecture` and checked against `../shared/lecture/examples.json`.
//! One module per chapter; helpers live in the crate's `lib.rs`.

// Chapter 8, plane kinematics of rigid bodies: Examples 8.1–8.6.
mod ch8;
