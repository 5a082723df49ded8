//! The energy-conserving midpoint method ([`rbkin_core::midpoint`]):
//! - T + V is conserved to rounding at any step, also at steps far too long to resolve
//!   the motion, and joints stay closed;
//! - the ledger T + V − ΣU holds with drivers, dampers and forces doing work;
//! - the motion converges at second order to the Dormand–Prince reference;
//! - without external forces linear momentum is conserved exactly (to rounding) and
//!   angular momentum to the error of the discrete gradients (third order per step);
//! - what it cannot run is refused with a clear error.
#![cfg(feature = "midpoint")]

mod mechanisms;

use mechanisms::{chain, chain_energy_scale, free_chain, load, momenta, velocity_defect, worst_drift_and_defect};
use proptest::prelude::*;
use rbkin_core::midpoint::MidpointOptions;
use rbkin_core::simulate::{Method, SimOptions, Simulator};
use rbkin_core::SolveError;
use serde_json::json;

fn midpoint(step: f64) -> SimOptions {
    SimOptions { method: Method::Midpoint(MidpointOptions { max_step: step, ..MidpointOptions::default() }), ..SimOptions::default() }
}

/// The model simulated to `until` by the midpoint method at 1/240 s steps and by
/// Dormand–Prince at its defaults.
fn both_methods(model: &rbkin_core::Model, until: f64) -> (Simulator<'_>, Simulator<'_>) {
    let mut mid = Simulator::new(model, midpoint(1.0 / 240.0)).expect("starts");
    let mut dp = Simulator::new(model, SimOptions::default()).expect("starts");
    mid.advance(until).expect("advances");
    dp.advance(until).expect("advances");
    (mid, dp)
}

/// A pendulum released from rest: its first step has no free motion to take the step's
/// energy defect, which must be carried to the next step rather than left in the run (left
/// there, the drift is 2.3e-13 of the scale over 2 s at 1/240 s steps; carried, 4e-15).
#[test]
fn a_pendulum_released_from_rest_keeps_its_energy_to_rounding() {
    let (lens, angles) = ([0.4738417737449656], [-2.0763783015362427]);
    let scene = load(chain(&lens, &angles, None, true));
    let mut sim = Simulator::new(&scene.model, midpoint(1.0 / 240.0)).expect("starts");
    let scale = chain_energy_scale(&lens, None);
    let (worst, _) = worst_drift_and_defect(&mut sim, 0.05, 40);
    assert!(worst <= 2e-14 * scale, "energy drift {worst} (scale {scale})");
    assert!(sim.energy().residual.abs() <= 2e-14 * scale, "ledger residual {}", sim.energy().residual);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(16))]

    // Conservative chains with springs, at 1/30 s steps (the fastest motions here turn
    // several radians per step): T + V stays within 1e-13 of its start over 2 s, relative
    // to m g L + the springs' scale (rounding: the accepted iterate's energy defect is
    // taken out exactly; before that, the Newton tolerance let it reach 1.7e-11), and the
    // joints stay closed. Dormand–Prince's property test allows 1e-7 at its tightest
    // tolerance. The velocities meet the joints' velocity constraints too: the trapezoidal
    // velocities alone do not (one case here had joints sliding apart at 0.014 m/s, and
    // the 128-link chain of WORKLOADS.md reaches 66 m/s).
    #[test]
    fn energy_is_conserved_at_any_step(
        lens in prop::collection::vec(0.1f64..0.6, 1..4),
        angles in prop::collection::vec(-3.0f64..3.0, 4),
        k in prop::option::of(1.0f64..200.0),
        step in prop::sample::select(vec![1.0 / 30.0, 1.0 / 240.0]),
    ) {
        let scene = load(chain(&lens, &angles[..lens.len()], k, true));
        let mut sim = Simulator::new(&scene.model, midpoint(step)).expect("starts");
        let scale = chain_energy_scale(&lens, k);
        let (worst, defect) = worst_drift_and_defect(&mut sim, 0.05, 40);
        prop_assert!(worst <= 1e-13 * scale, "energy drift {worst} (scale {scale})");
        prop_assert!(defect <= 1e-10, "velocity constraints off by {defect} m/s");
        prop_assert!(sim.energy().residual.abs() <= 1e-13 * scale);
        prop_assert!(sim.max_violation <= 1e-11, "violation {}", sim.max_violation);
    }

    // A free chain (no ground joint, no gravity), spinning and drifting, at 1/240 s steps:
    // Σ m v stays constant to rounding, and so does the energy. The angular momentum about
    // the origin changes by the error of the discrete gradients, which is second order in
    // the step over a run: a quarter of the step must cut the largest change seen over 1 s
    // at least fivefold (16× asymptotically, 4× for a first-order error; one 3-link chain
    // spinning at about 1 rad/s moves it by 1.5e-6, 5.4e-7, 1.4e-7 and 3.4e-8 at 1/240 …
    // 1/1920 s), unless it is already below 1e-9 of the momentum scale. A fixed bound (1e-6
    // of the scale) was exceeded by that chain, 2.3e-6; the order is what the scheme
    // promises. (Halving the step is not enough to tell the orders apart: one case here cut
    // a change of 7.5e-11 only to 3.9e-11.)
    #[test]
    fn momentum_is_conserved_without_external_forces(
        lens in prop::collection::vec(0.1f64..0.6, 2..4),
        angles in prop::collection::vec(-3.0f64..3.0, 4),
        v in prop::collection::vec(-1.0f64..1.0, 8),
    ) {
        let scene = load(free_chain(&lens, &angles[..lens.len()], &v));
        // The momenta and energy at the start, the largest change of the angular momentum
        // over 1 s, seen every 1/48 s (a whole number of steps), and the simulator at the end.
        let run = |step: f64| {
            let mut sim = Simulator::new(&scene.model, midpoint(step)).expect("starts");
            let ((p0, h0), e0) = (momenta(&mut sim), sim.mechanical_energy());
            let mut worst = 0.0f64;
            for k in 1..=48 {
                sim.advance(k as f64 / 48.0).expect("advances");
                worst = worst.max((momenta(&mut sim).1 - h0).abs());
            }
            (p0, h0, e0, worst, sim)
        };
        let (p0, h0, e0, coarse, mut sim) = run(1.0 / 240.0);
        let (.., fine, _) = run(1.0 / 960.0);
        let scale = 1.0 + p0.norm() + h0.abs();
        let (p1, _) = momenta(&mut sim);
        prop_assert!((p1 - p0).norm() <= 1e-12 * scale, "linear momentum {p0:?} -> {p1:?}");
        prop_assert!(coarse <= 1e-4 * scale, "angular momentum {h0} moved by {coarse}");
        prop_assert!(coarse <= 1e-9 * scale || fine <= 0.2 * coarse, "angular momentum {h0} moved by {coarse} at 1/240 s and {fine} at 1/960 s");
        let e1 = sim.mechanical_energy();
        prop_assert!((e1 - e0).abs() <= 1e-13 * (1.0 + e0.abs()), "energy {e0} -> {e1}");
        prop_assert!(velocity_defect(&sim) <= 1e-10, "velocity constraints off by {} m/s", velocity_defect(&sim));
    }
}

/// A driven rotor (constant rate) carrying a pendulum through a pin, with a rotary damper
/// between them, a couple and a force on the pendulum: the ledger's residual stays at the
/// Newton tolerance while the driver, the damper and the loads do work, and the work
/// totals agree with Dormand–Prince's to the method's second-order error.
#[test]
fn the_ledger_balances_with_drivers_and_dampers() {
    let scene = load(json!({
        "format": "rbkin-scene", "version": 1, "gravity": [0.0, -9.81],
        "ground": { "points": { "O": [0, 0] } },
        "bodies": [
            { "name": "rotor", "position": [0, 0], "mass": 2.0, "inertia": 0.02, "points": { "O": [0, 0], "A": [0.1, 0] } },
            { "name": "bob", "position": [0.1, -0.15], "mass": 0.5, "inertia": 0.004, "points": { "A": [0.1, 0], "B": [0.1, -0.3] } }
        ],
        "joints": [
            { "type": "pin", "name": "axle", "a": "rotor.O", "b": "ground.O" },
            { "type": "pin", "name": "hinge", "a": "bob.A", "b": "rotor.A" }
        ],
        "drivers": [ { "name": "motor", "target": { "type": "angle", "body": "rotor" }, "law": { "type": "rate", "rate": 4.0 } } ],
        "loads": [
            { "type": "rotary_damper", "name": "friction", "a": "bob", "b": "rotor", "coefficient": 0.01 },
            { "type": "couple", "name": "twist", "body": "bob", "moment": 0.05 },
            { "type": "force", "name": "push", "at": "bob.B", "vector": [0.3, 0.0] }
        ]
    }));
    let (mid, dp) = both_methods(&scene.model, 2.0);
    let (em, ed) = (mid.energy(), dp.energy());
    assert!(em.residual.abs() <= 1e-10, "ledger residual {}", em.residual);
    assert_eq!(em.work.len(), 4, "{:?}", em.work);
    for ((name, wm), (_, wd)) in em.work.iter().zip(&ed.work) {
        assert!(wm.abs() > 1e-4, "{name} did no work");
        assert!((wm - wd).abs() <= 5e-3 * wd.abs().max(0.01), "{name}: midpoint {wm} J, Dormand–Prince {wd} J");
    }
    assert!(mid.max_violation <= 1e-11, "violation {}", mid.max_violation);
    assert!(velocity_defect(&mid) <= 1e-10, "velocity constraints (with the driver's) off by {}", velocity_defect(&mid));
}

/// The workloads' four-bar with masses (rods of 1 kg/m under gravity), its crank driven at
/// `rate` rad/s if given.
fn four_bar(rate: Option<f64>) -> rbkin_core::Scene {
    load(rbkin_fixtures::workload_four_bar(true, rate))
}

/// The four-bar of WORKLOADS.md at t = 0.5 s against Dormand–Prince at rtol 1e-11: the
/// error falls by 4 (between 3 and 5) each time the step is halved, and it is small.
#[test]
fn the_motion_converges_at_second_order() {
    let scene = four_bar(None);
    let mut reference = Simulator::new(&scene.model, SimOptions::default()).expect("starts");
    reference.advance(0.5).expect("advances");
    let error = |step: f64| {
        let mut sim = Simulator::new(&scene.model, midpoint(step)).expect("starts");
        sim.advance(0.5).expect("advances");
        sim.q.iter().zip(&reference.q).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
    };
    let errors: Vec<f64> = [1.0 / 60.0, 1.0 / 120.0, 1.0 / 240.0].iter().map(|h| error(*h)).collect();
    for w in errors.windows(2) {
        let ratio = w[0] / w[1];
        assert!((3.0..=5.0).contains(&ratio), "errors {errors:?}: ratio {ratio}");
    }
    assert!(errors[2] < 1e-3, "errors {errors:?}");
}

/// The same four-bar with its crank driven (no free motion at all): the end-velocity step
/// has no free motion to give the defect's energy to, so the driver takes it (with its
/// share of the projection's work); the ledger closes, the velocities meet the
/// constraints, the driver's work is Dormand–Prince's, and steps are not split (22 702
/// splits in 1200 steps when the defect had to fit the energy tolerance instead).
#[test]
fn a_fully_driven_mechanism_keeps_its_ledger_and_its_velocity_constraints() {
    let scene = four_bar(Some(6.0));
    let (mid, dp) = both_methods(&scene.model, 5.0);
    let (em, ed) = (mid.energy(), dp.energy());
    assert!(em.residual.abs() <= 1e-9, "ledger residual {} J", em.residual);
    assert!(velocity_defect(&mid) <= 1e-10, "velocity constraints off by {}", velocity_defect(&mid));
    // The motion is imposed, so the driver's work is the same for both methods up to the
    // midpoint method's phase error in the energy (second order).
    let (wm, wd) = (em.work[0].1, ed.work[0].1);
    assert!((wm - wd).abs() <= 1e-3 * wd.abs().max(0.01), "driver work: midpoint {wm} J, Dormand–Prince {wd} J");
    assert!(mid.stats.midpoint.splits < 50, "{:?}", mid.stats.midpoint);
}

/// A very stiff spring at a step 30 times its period: Newton's method needs the step
/// split, and the energy is still conserved and the joint closed.
#[test]
fn unresolved_stiff_motion_is_split_and_still_conserves_energy() {
    let mut sc = chain(&[0.3], &[-0.5], Some(5e4), true);
    sc["bodies"][0]["omega"] = json!(2.0);
    let scene = load(sc);
    let mut sim = Simulator::new(&scene.model, midpoint(0.2)).expect("starts");
    let e0 = sim.mechanical_energy();
    sim.advance(2.0).expect("advances");
    let e1 = sim.mechanical_energy();
    assert!((e1 - e0).abs() <= 1e-9 * e0.abs().max(1.0), "energy {e0} -> {e1}");
    assert!(sim.max_violation <= 1e-11, "violation {}", sim.max_violation);
    assert!(sim.stats.midpoint.splits > 0, "{:?}", sim.stats.midpoint);
}

/// Scenes the method cannot run are refused by name, never simulated wrongly.
#[test]
fn what_it_cannot_run_is_refused_by_name() {
    let mut with_event = chain(&[0.3], &[0.0], None, true);
    with_event["events"] = json!([{ "name": "down", "quantity": { "type": "angle", "body": "L0" }, "equals": -1.0 }]);
    let scene = load(with_event);
    match Simulator::new(&scene.model, midpoint(0.01)) {
        Err(e @ SolveError::Unsupported { .. }) => assert!(e.to_string().contains("event down"), "{e}"),
        Err(e) => panic!("wrong error: {e}"),
        Ok(_) => panic!("an event was accepted"),
    }
    let mut massless = chain(&[0.3, 0.2, 0.2], &[0.0, 0.5, -0.5], None, true);
    massless["bodies"][1].as_object_mut().expect("body").remove("mass");
    massless["bodies"][1].as_object_mut().expect("body").remove("inertia");
    let scene = load(massless);
    match Simulator::new(&scene.model, midpoint(0.01)) {
        Err(e @ SolveError::Unsupported { .. }) => assert!(e.to_string().contains("body L1 without mass"), "{e}"),
        Err(e) => panic!("wrong error: {e}"),
        Ok(_) => panic!("a massless body was accepted"),
    }
    let scene = load(chain(&[0.3], &[0.0], None, true));
    assert!(matches!(Simulator::new(&scene.model, midpoint(0.0)), Err(SolveError::Unsupported { .. })));
}

/// Every lecture and concept scene the method accepts, run for 1 s (or its duration) by
/// both methods: the midpoint run keeps its ledger balanced and its joints closed, and its
/// kinetic energy at the end agrees with Dormand–Prince's to the second-order (phase)
/// error of 1/960 s steps (at 1/240 s, the bar swinging against a spring at 12 rad/s is
/// 0.5 % off after 1 s, and 0.01 % at 1/3840 s: the error of the method, not of its
/// solve). Every scene it refuses is refused with `Unsupported`, not
/// another error.
#[test]
fn lecture_scenes_agree_with_dormand_prince() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../www/scenes");
    let mut ran = Vec::new();
    for dir in ["lecture", "concepts"] {
        let mut files: Vec<_> = std::fs::read_dir(root.join(dir)).expect("scene folder").flatten().map(|e| e.path()).collect();
        files.sort();
        for path in files.into_iter().filter(|p| p.extension().is_some_and(|x| x == "json")) {
            let text = std::fs::read_to_string(&path).expect("scene");
            let scene = rbkin_core::load(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            if !scene.is_dynamic() {
                continue;
            }
            let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
            let mut mid = match Simulator::new(&scene.model, midpoint(1.0 / 960.0)) {
                Ok(s) => s,
                Err(SolveError::Unsupported { .. }) => continue,
                Err(e) => panic!("{name}: {e}"),
            };
            let mut dp = Simulator::new(&scene.model, SimOptions::default()).expect("starts");
            let until = scene.model.duration.min(1.0);
            mid.advance(until).unwrap_or_else(|e| panic!("{name}: {e}"));
            dp.advance(until).unwrap_or_else(|e| panic!("{name}: {e}"));
            let (em, ed) = (mid.energy(), dp.energy());
            let scale = 1.0 + ed.kinetic.abs() + ed.gravity.abs();
            assert!(em.residual.abs() <= 1e-9 * scale, "{name}: ledger residual {} J", em.residual);
            assert!(mid.max_violation <= 1e-10, "{name}: violation {}", mid.max_violation);
            assert!((em.kinetic - ed.kinetic).abs() <= 1e-3 * scale, "{name}: T {} J, Dormand–Prince {} J", em.kinetic, ed.kinetic);
            ran.push(name);
        }
    }
    assert!(ran.len() >= 8, "only {ran:?} ran");
}
