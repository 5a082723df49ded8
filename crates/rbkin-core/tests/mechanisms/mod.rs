//! Random mechanisms shared by the kinetics property tests of both integrators
//! (`kinetics_properties.rs`, `midpoint.rs`): a pinned chain of rods with optional
//! springs, the same chain cut free and set spinning, and the energy and momenta read
//! from a simulator.

#![allow(dead_code)]

use rbkin_core::math::Vec2;
use rbkin_core::simulate::Simulator;
use serde_json::json;

/// Loads a scene, panicking with the scene and the error when it does not load.
pub fn load(v: serde_json::Value) -> rbkin_core::Scene {
    match rbkin_core::load(&v.to_string()) {
        Ok(s) => s,
        Err(e) => panic!("scene does not load: {e}\n{v}"),
    }
}

/// A chain of `lens.len()` rods (1 kg/m) pinned to the ground at the origin, laid out at
/// the given angles, with optional springs from each link's end to a ground point
/// ([`rbkin_fixtures::chain`]).
pub fn chain(lens: &[f64], angles: &[f64], spring: Option<f64>, gravity: bool) -> serde_json::Value {
    rbkin_fixtures::chain(&rbkin_fixtures::Chain { lens: lens.to_vec(), angles: angles.to_vec(), density: Some(1.0), gravity, spring, harmonic: false })
}

/// The energy scale of [`chain`]: m g L of the whole chain (ρ = 1 kg/m) plus ½ k (1 m)² for
/// the springs.
pub fn chain_energy_scale(lens: &[f64], spring: Option<f64>) -> f64 {
    lens.iter().sum::<f64>().powi(2) * 9.81 + spring.unwrap_or(0.0) * 0.5
}

/// The chain without its ground pin and without gravity, its links given velocities and
/// spins from `v` (8 numbers): no external force acts on it.
pub fn free_chain(lens: &[f64], angles: &[f64], v: &[f64]) -> serde_json::Value {
    let mut sc = chain(lens, angles, None, false);
    sc["joints"].as_array_mut().expect("joints").remove(0);
    for (i, b) in sc["bodies"].as_array_mut().expect("bodies").iter_mut().enumerate() {
        b["velocity"] = json!([v[2 * i], v[2 * i + 1]]);
        b["omega"] = json!(v[(2 * i + 3) % 8] * 3.0);
    }
    sc
}

/// Σ m v and the angular momentum about the origin now.
pub fn momenta(sim: &mut Simulator) -> (Vec2, f64) {
    let mass = sim.kinetics().mass.clone();
    (rbkin_core::dynamics::linear_momentum(&mass, &sim.qd), rbkin_core::dynamics::angular_momentum(&mass, &sim.q, &sim.qd, Default::default()))
}

/// The largest |T + V − (T + V)(0)| seen when the simulator is advanced to `every`,
/// 2 `every`, … `times` × `every`.
pub fn worst_energy_drift(sim: &mut Simulator, every: f64, times: usize) -> f64 {
    let e0 = sim.mechanical_energy();
    (1..=times)
        .map(|k| {
            sim.advance(k as f64 * every).expect("advances");
            (sim.mechanical_energy() - e0).abs()
        })
        .fold(0.0, f64::max)
}

/// The largest velocity-constraint residual |Φq q̇ + Φₜ| now (m/s for a pin's rows): the
/// joints' relative velocity where they should have none.
pub fn velocity_defect(sim: &Simulator) -> f64 {
    let mut kin = rbkin_core::kinematics::Kinematics::new(sim.model(), Default::default());
    let rows = kin.eval(&sim.q, &sim.qd, sim.t).expect("rows evaluate");
    rows.iter().map(|r| (rbkin_core::linalg::row_dot(r, &sim.qd) + r.phi_t).abs()).fold(0.0, f64::max)
}

/// [`worst_energy_drift`] together with the largest [`velocity_defect`] at the same times.
pub fn worst_drift_and_defect(sim: &mut Simulator, every: f64, times: usize) -> (f64, f64) {
    let e0 = sim.mechanical_energy();
    (1..=times)
        .map(|k| {
            sim.advance(k as f64 * every).expect("advances");
            ((sim.mechanical_energy() - e0).abs(), velocity_defect(sim))
        })
        .fold((0.0, 0.0), |(a, b), (x, y)| (a.max(x), b.max(y)))
}
