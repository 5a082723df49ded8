//! The lecture harness: every worked example of the lecture, solved headless from its scene
//! in `www/scenes/lecture` and checked against `tests/lecture/examples.json`.
//! One module per chapter; helpers live in the crate's `lib.rs`.

// Chapter 8, plane kinematics of rigid bodies: Examples 8.1–8.6.
mod ch8;

// Chapter 9, plane motion and Newton's second law: Examples 9.1–9.6.
mod ch9;

// Chapter 10, energy and momentum: Examples 10.1–10.4 and 10.6 (the lecture has no 10.5).
mod ch10;
