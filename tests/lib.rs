//! Helpers of the lecture harness: load a lecture scene, load the reference answers and
//! check a computed quantity against them.
//!
//! The expected numbers come only from `tests/lecture/examples.json` (the course's
//! reference answers, copied into the repository), never from our own output. Each entry there gives the exact `value`
//! and, where the lecture prints one, the printed `lecture_value` / `lecture_str` and an
//! `agree` verdict. [`check`] asserts
//!
//! 1. agreement with the exact value to a relative 1e-9 (absolute 1e-9 where it is 0);
//!    the JSON keeps ten significant digits, so its own rounding is at most 5e-10; a value
//!    below [`ZERO`] is a computed zero and is compared absolutely too. Answers
//!    that need a time integration (Chapters 9 and 10) use [`check_within`] /
//!    [`Checks::check_within`] with [`INTEGRATED`] instead;
//! 2. agreement with the printed value within half a unit of its last printed digit, or,
//!    where `agree` says the lecture rounded an intermediate or slipped, that the printed
//!    value does **not** agree within its rounding (the lecture's error is real and stays
//!    visible). Nothing is checked against a value the lecture does not print.
//!
//! Values are passed in the example's unit (`unit` in the JSON): 8.3 and 8.5 are in cm,
//! while reports are SI, hence [`cm`]. Angles asked in degrees go through [`deg`].

use rbkin_core::report::{ContactReport, KineticsReport, ReactionReport};
use rbkin_core::simulate::Simulator;
use rbkin_core::spec::SceneSpec;
use rbkin_core::{Report, Scene};
use serde::Deserialize;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// Relative tolerance against the exact values (absolute where the value is 0).
pub const EXACT: f64 = 1e-9;

/// Below this magnitude an exact value of `examples.json` is a computed zero (the reference
/// solver's round-off, e.g. α = −1.8e-14 rad/s² of a translating plate, printed 0 by the
/// lecture), and the comparison is absolute, as for a stored 0.
pub const ZERO: f64 = 1e-12;

/// Relative tolerance against the exact values for answers that need a time integration
/// (absolute where the value is 0): the simulator's local tolerance is 1e-11, and the
/// reference values were integrated independently.
pub const INTEGRATED: f64 = 1e-6;

/// Tolerance of invariants that hold exactly in the model (m, m/s, m/s², rad/s): a few
/// hundred ulps of the problem's magnitudes.
pub const TIGHT: f64 = 1e-12;

/// `tests/lecture/examples.json`: a note on its provenance and the examples.
#[derive(Deserialize)]
struct ExamplesFile {
    #[allow(dead_code)]
    about: String,
    examples: Vec<Example>,
}

/// One worked example of `examples.json`.
#[derive(Clone, Debug, Deserialize)]
pub struct Example {
    /// "8.1", "9.6", …
    pub id: String,
    /// Short title.
    pub title: String,
    /// The quantities the lecture asks for (and a few it implies).
    pub asked: Vec<Asked>,
}

/// One asked quantity.
#[derive(Clone, Debug, Deserialize)]
pub struct Asked {
    /// Name, as the tests quote it.
    pub name: String,
    /// Exact value (reference solver, cross-checked a second way).
    pub value: f64,
    /// Unit of `value`.
    pub unit: String,
    /// The number the lecture prints, in the sign convention of `value`; `null` if none.
    pub lecture_value: Option<f64>,
    /// The printed digits.
    pub lecture_str: Option<String>,
    /// Remarks (signs, senses, why the lecture differs).
    #[serde(default)]
    pub note: String,
    /// `yes`, `rounding (…)`, `NO: …` or `n/a (not printed)`.
    pub agree: String,
}

/// What `agree` says about the printed value.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Agreement {
    /// The exact value rounds to the printed one.
    Yes,
    /// The lecture carried a rounded intermediate: the printed value is off.
    Rounding,
    /// A slip in the lecture: the printed value is wrong.
    Slip,
    /// Nothing printed.
    NotPrinted,
}

impl Asked {
    /// The `agree` verdict; panics on a verdict this harness does not know.
    pub fn agreement(&self) -> Agreement {
        let a = self.agree.trim();
        if self.lecture_value.is_none() {
            assert!(a.starts_with("n/a"), "{}: no printed value but agree = {a:?}", self.name);
            return Agreement::NotPrinted;
        }
        if a == "yes" {
            Agreement::Yes
        } else if a.starts_with("rounding") {
            Agreement::Rounding
        } else if a.starts_with("NO") {
            Agreement::Slip
        } else {
            panic!("{}: unknown agree verdict {a:?}", self.name)
        }
    }

    /// Half a unit in the last printed digit of `lecture_str`.
    pub fn printed_half_unit(&self) -> Option<f64> {
        let s = self.lecture_str.as_deref()?.trim();
        let decimals = s.split_once('.').map_or(0, |(_, f)| f.len());
        Some(0.5 * 10f64.powi(-(decimals as i32)))
    }
}

/// The workspace root (the parent of this crate).
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// Path of lecture scene `id` (e.g. `"ex8-3"`).
pub fn scene_path(id: &str) -> PathBuf {
    workspace_root().join("www/scenes/lecture").join(format!("{id}.json"))
}

/// Loads lecture scene `id` (e.g. `"ex8-3"`) from `www/scenes/lecture`.
pub fn scene(id: &str) -> Scene {
    let path = scene_path(id);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    rbkin_core::load(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The report of lecture scene `id` at time `t`.
pub fn report(id: &str, t: f64) -> Report {
    scene(id).analyze(t).unwrap_or_else(|e| panic!("{id} at t = {t}: {e}"))
}

/// The report of lecture scene `id` at the first occurrence of event `name`
/// ([`Scene::analyze_event`]); panics if it does not happen within the scene's duration.
pub fn event_report(id: &str, name: &str) -> Report {
    let s = scene(id);
    s.analyze_event(name)
        .unwrap_or_else(|e| panic!("{id}: event `{name}`: {e}"))
        .unwrap_or_else(|| panic!("{id}: event `{name}` does not happen within {} s", s.model.duration))
}

/// Every example of `examples.json`, read once.
pub fn examples() -> &'static [Example] {
    static EXAMPLES: OnceLock<Vec<Example>> = OnceLock::new();
    EXAMPLES.get_or_init(|| {
        let path = workspace_root().join("tests/lecture/examples.json");
        let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
        let file: ExamplesFile = serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        file.examples
    })
}

/// Example `id` (e.g. `"8.3"`).
pub fn example(id: &str) -> &'static Example {
    examples().iter().find(|e| e.id == id).unwrap_or_else(|| panic!("examples.json has no example {id}"))
}

/// Entry `name` of example `id`.
pub fn asked(id: &str, name: &str) -> &'static Asked {
    let ex = example(id);
    ex.asked.iter().find(|a| a.name == name).unwrap_or_else(|| {
        let names: Vec<&str> = ex.asked.iter().map(|a| a.name.as_str()).collect();
        panic!("example {id} asks no {name:?}; it asks {names:?}")
    })
}

/// Checks `ours` (in the entry's unit) against entry `name` of example `id`: the exact
/// value to [`EXACT`], and the printed value within its rounding, or, for an entry whose
/// `agree` marks a lecture rounding or slip, that the printed value is off by more than its
/// rounding. Use [`check_slip`] for those entries, to name the slip in the test.
pub fn check(id: &str, name: &str, ours: f64) {
    compare_entry(id, asked(id, name), ours, None, EXACT);
}

/// [`check`] with relative tolerance `tol` against the exact value (absolute where it is 0)
/// instead of [`EXACT`]: for answers that need a time integration ([`INTEGRATED`]). The
/// printed value is checked as in [`check`].
pub fn check_within(id: &str, name: &str, ours: f64, tol: f64) {
    compare_entry(id, asked(id, name), ours, None, tol);
}

/// [`check`] for an entry where the lecture rounds an intermediate or slips; `slip` says
/// how, and the entry must be marked so in `examples.json`.
pub fn check_slip(id: &str, name: &str, ours: f64, slip: &str) {
    check_slip_within(id, name, ours, slip, EXACT);
}

/// [`check_slip`] with relative tolerance `tol` against the exact value (see
/// [`check_within`]).
pub fn check_slip_within(id: &str, name: &str, ours: f64, slip: &str, tol: f64) {
    let a = asked(id, name);
    assert!(
        matches!(a.agreement(), Agreement::Rounding | Agreement::Slip),
        "Ex. {id} {name:?}: named as a lecture slip ({slip}) but examples.json says agree = {:?}",
        a.agree
    );
    compare_entry(id, a, ours, Some(slip), tol);
}

fn compare_entry(id: &str, a: &Asked, ours: f64, slip: Option<&str>, rel: f64) {
    let (name, unit) = (&a.name, &a.unit);
    assert!(ours.is_finite(), "Ex. {id} {name:?}: computed {ours} {unit}");
    let err = (ours - a.value).abs();
    assert!(rel > 0.0 && rel <= INTEGRATED, "Ex. {id} {name:?}: tolerance {rel:e} outside (0, {INTEGRATED:e}]");
    let tol = if a.value.abs() < ZERO { rel } else { rel * a.value.abs() };
    assert!(err <= tol, "Ex. {id} {name:?}: computed {ours:.12} {unit}, exact {:.12} {unit} (off by {err:.3e}, tolerance {tol:.1e})", a.value);

    let (Some(printed), Some(half)) = (a.lecture_value, a.printed_half_unit()) else {
        assert_eq!(a.agreement(), Agreement::NotPrinted, "Ex. {id} {name:?}: printed value without its digits");
        return;
    };
    let shown = a.lecture_str.as_deref().unwrap_or_default();
    let parsed: f64 = shown.trim().parse().unwrap_or_else(|e| panic!("Ex. {id} {name:?}: lecture_str {shown:?}: {e}"));
    assert_eq!(parsed, printed, "Ex. {id} {name:?}: lecture_str {shown:?} is not lecture_value {printed}");
    let off = (ours - printed).abs();
    match a.agreement() {
        Agreement::Yes => assert!(
            off <= half,
            "Ex. {id} {name:?}: computed {ours:.9} {unit} does not round to the lecture's {shown} (off by {off:.3e}, half a digit {half:e})"
        ),
        Agreement::Rounding | Agreement::Slip => assert!(
            off > half,
            "Ex. {id} {name:?}: the lecture's {shown} was expected NOT to match ({}; {}), yet computed {ours:.9} {unit} rounds to it",
            slip.unwrap_or(&a.agree),
            a.note
        ),
        Agreement::NotPrinted => unreachable!("a printed value was found above"),
    }
}

/// Checks several entries of one example and, through [`Checks::all`], that together they
/// cover every quantity the example asks for.
#[must_use = "finish with .all() so that every asked quantity is known to be checked"]
pub struct Checks {
    id: &'static str,
    done: BTreeSet<String>,
}

/// Starts checking example `id`.
pub fn checks(id: &'static str) -> Checks {
    example(id);
    Checks { id, done: BTreeSet::new() }
}

impl Checks {
    /// [`check`] of one entry.
    pub fn check(mut self, name: &str, ours: f64) -> Self {
        check(self.id, name, ours);
        self.done.insert(name.to_string());
        self
    }

    /// [`check_slip`] of one entry.
    pub fn slip(mut self, name: &str, ours: f64, slip: &str) -> Self {
        check_slip(self.id, name, ours, slip);
        self.done.insert(name.to_string());
        self
    }

    /// [`check_within`] of one entry (an answer that needs a time integration).
    pub fn check_within(mut self, name: &str, ours: f64, tol: f64) -> Self {
        check_within(self.id, name, ours, tol);
        self.done.insert(name.to_string());
        self
    }

    /// [`check_slip_within`] of one entry.
    pub fn slip_within(mut self, name: &str, ours: f64, slip: &str, tol: f64) -> Self {
        check_slip_within(self.id, name, ours, slip, tol);
        self.done.insert(name.to_string());
        self
    }

    /// Asserts that every asked quantity of the example was checked.
    pub fn all(self) {
        let missing: Vec<&str> = example(self.id).asked.iter().map(|a| a.name.as_str()).filter(|n| !self.done.contains(*n)).collect();
        assert!(missing.is_empty(), "Ex. {}: asked quantities not checked: {missing:?}", self.id);
    }
}

/// Metres (per second, per second squared) to centimetres.
pub fn cm(si: f64) -> f64 {
    100.0 * si
}

/// Radians to degrees.
pub fn deg(rad: f64) -> f64 {
    rad.to_degrees()
}

/// |v|.
pub fn norm(v: [f64; 2]) -> f64 {
    v[0].hypot(v[1])
}

/// a − b.
pub fn sub(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

/// a · b.
pub fn dot(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

/// Asserts |a − b| ≤ tol component-wise, naming `what`.
pub fn assert_close(what: &str, a: [f64; 2], b: [f64; 2], tol: f64) {
    let d = sub(a, b);
    assert!(d[0].abs() <= tol && d[1].abs() <= tol, "{what}: {a:?} vs {b:?} (tolerance {tol:e})");
}

/// Asserts |x| ≤ tol, naming `what`.
pub fn assert_small(what: &str, x: f64, tol: f64) {
    assert!(x.abs() <= tol, "{what}: {x:e} (tolerance {tol:e})");
}

/// Asserts that every relative instantaneous centre of the report found both geometrically
/// and from the velocities agrees to `tol` (the `check` field), and that the report's
/// body ICs are those of the ground pairs.
pub fn assert_ic_checks(r: &Report, tol: f64) {
    for ic in &r.ics {
        if let Some(c) = ic.check {
            assert!(c <= tol, "IC {:?}-{:?} ({:?}): geometric and velocity centres {c:e} apart (tolerance {tol:e})", ic.bodies[0], ic.bodies[1], ic.source);
        }
        if ic.bodies[0] == "ground" {
            let b = &r.bodies[&ic.bodies[1]];
            assert_eq!(b.ic, ic.position, "body {} IC differs from its ground pair", ic.bodies[1]);
        }
    }
}

/// The `check` of the relative centre of bodies `a` and `b`, which must have been found
/// both geometrically and from the velocities.
pub fn ic_check(r: &Report, a: &str, b: &str) -> f64 {
    let ic = r
        .ics
        .iter()
        .find(|c| (c.bodies[0] == a && c.bodies[1] == b) || (c.bodies[0] == b && c.bodies[1] == a))
        .unwrap_or_else(|| panic!("no IC of {a} and {b} in the report"));
    ic.check.unwrap_or_else(|| panic!("IC of {a} and {b} ({:?}) has no cross-check", ic.source))
}

/// The scene `s` with its file changed by `edit` (a variant of a lecture scene: another
/// angle, another coefficient, an extra action), validated again.
pub fn edited(s: &Scene, edit: impl FnOnce(&mut SceneSpec)) -> Scene {
    let mut spec = s.spec.clone();
    edit(&mut spec);
    rbkin_core::scene::from_spec(spec).unwrap_or_else(|e| panic!("edited scene `{}`: {e}", s.model.title))
}

/// A simulation of scene `s` from t = 0, run with the scene's event actions until a stop
/// action or the scene's end time (`simulation.until`, else `duration`).
pub fn simulate(s: &Scene) -> Simulator<'_> {
    let mut sim = Simulator::new(&s.model, Default::default()).unwrap_or_else(|e| panic!("{}: cannot start the simulation: {e}", s.model.title));
    sim.advance(s.model.duration).unwrap_or_else(|e| panic!("{}: simulation failed at t = {}: {e}", s.model.title, sim.t));
    sim
}

/// The report of a simulation's current state, with its kinetics in the simulation's current
/// masses and contact regimes (after a mass change, the new masses).
pub fn sim_report(s: &Scene, sim: &mut Simulator<'_>) -> Report {
    let state = sim.state().unwrap_or_else(|e| panic!("{}: state at t = {}: {e}", s.model.title, sim.t));
    let mut r = rbkin_core::report::build(&s.model, &s.structure, &state);
    r.dof = s.structure.dof;
    r.kinetics =
        Some(rbkin_core::report::kinetics(&s.model, &state, sim.kinetics()).unwrap_or_else(|e| panic!("{}: kinetics at t = {}: {e}", s.model.title, sim.t)));
    r
}

/// The event record `name` of a simulation (panics if it did not happen).
pub fn event_record<'a>(sim: &'a Simulator<'_>, name: &str) -> &'a rbkin_core::simulate::EventRecord {
    sim.events.iter().find(|e| e.name == name).unwrap_or_else(|| {
        let names: Vec<&str> = sim.events.iter().map(|e| e.name.as_str()).collect();
        panic!("event `{name}` did not happen (events: {names:?})")
    })
}

/// A body's ω in an event record's `omega_before` / `omega_after`.
pub fn omega_in(list: &[(String, f64)], body: &str) -> f64 {
    list.iter().find(|(n, _)| n == body).map(|x| x.1).unwrap_or_else(|| panic!("no body {body} in {list:?}"))
}

/// The kinetics section of a report (panics for a scene without masses).
pub fn kinetics(r: &Report) -> &KineticsReport {
    r.kinetics.as_ref().unwrap_or_else(|| panic!("report of `{}` has no kinetics section", r.title))
}

/// The reaction of joint `name`: the force and couple on its first body.
pub fn reaction<'a>(r: &'a Report, name: &str) -> &'a ReactionReport {
    let k = kinetics(r);
    k.reactions.iter().find(|x| x.joint == name).unwrap_or_else(|| {
        let names: Vec<&str> = k.reactions.iter().map(|x| x.joint.as_str()).collect();
        panic!("no reaction of joint {name:?} (joints: {names:?})")
    })
}

/// The contact report of rolling joint `name`.
pub fn contact<'a>(r: &'a Report, name: &str) -> &'a ContactReport {
    kinetics(r).contacts.iter().find(|x| x.joint == name).unwrap_or_else(|| panic!("no rolling contact {name:?}"))
}

/// Mass properties of body `name` as the model holds them (SI).
pub fn mass_of(s: &Scene, name: &str) -> rbkin_core::model::MassProps {
    let b = s.model.bodies.iter().find(|b| b.name == name).unwrap_or_else(|| panic!("no body {name}"));
    b.mass.unwrap_or_else(|| panic!("body {name} has no mass"))
}

/// Column of body `name`'s x coordinate in q (its y and φ follow).
pub fn col(s: &Scene, name: &str) -> usize {
    let k = s.model.bodies.iter().position(|b| b.name == name).unwrap_or_else(|| panic!("no body {name}"));
    assert!(k > 0, "the ground has no coordinates");
    3 * (k - 1)
}

/// Magnitude of gravity, m/s² (the scene's, 9.81 by default).
pub fn g(s: &Scene) -> f64 {
    s.model.gravity.norm()
}

/// a + b.
pub fn add(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] + b[0], a[1] + b[1]]
}

/// k a.
pub fn scale(k: f64, a: [f64; 2]) -> [f64; 2] {
    [k * a[0], k * a[1]]
}

/// a × b (the z component).
pub fn cross(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

/// k × a (a turned a quarter turn counter-clockwise).
pub fn perp(a: [f64; 2]) -> [f64; 2] {
    [-a[1], a[0]]
}

/// a / |a|.
pub fn unit(a: [f64; 2]) -> [f64; 2] {
    scale(1.0 / norm(a), a)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn entry(agree: &str, lecture: Option<&str>) -> Asked {
        Asked {
            name: "q".into(),
            value: 1.0,
            unit: "-".into(),
            lecture_value: lecture.map(|s| s.parse().unwrap_or(f64::NAN)),
            lecture_str: lecture.map(str::to_string),
            note: String::new(),
            agree: agree.into(),
        }
    }

    #[test]
    fn half_a_unit_of_the_last_printed_digit() {
        assert_eq!(entry("yes", Some("-10")).printed_half_unit(), Some(0.5));
        assert_eq!(entry("yes", Some("36.70")).printed_half_unit(), Some(0.005));
        assert_eq!(entry("yes", Some("0.873")).printed_half_unit(), Some(0.0005));
        assert_eq!(entry("n/a (not printed)", None).printed_half_unit(), None);
    }

    #[test]
    fn verdicts() {
        assert_eq!(entry("yes", Some("1")).agreement(), Agreement::Yes);
        assert_eq!(entry("rounding (0.045 %)", Some("1")).agreement(), Agreement::Rounding);
        assert_eq!(entry("NO: lecture slip", Some("1")).agreement(), Agreement::Slip);
        assert_eq!(entry("n/a (not printed)", None).agreement(), Agreement::NotPrinted);
    }

    // The checks can fail: a value 2e-9 off (relative) is rejected, ...
    #[test]
    #[should_panic(expected = "exact")]
    fn check_rejects_a_value_off_by_more_than_1e9() {
        let a = asked("8.3", "omega_BD");
        check("8.3", "omega_BD", a.value * (1.0 + 2e-9));
    }

    // ... so is one 2e-6 off under the integration tolerance, ...
    #[test]
    #[should_panic(expected = "exact")]
    fn check_within_rejects_a_value_off_by_more_than_its_tolerance() {
        compare_entry("test", &entry("yes", Some("1.00")), 1.0 + 2e-6, None, INTEGRATED);
    }

    // ... a tolerance looser than INTEGRATED is refused, ...
    #[test]
    #[should_panic(expected = "outside")]
    fn check_within_refuses_a_loose_tolerance() {
        compare_entry("test", &entry("yes", Some("1.00")), 1.0, None, 1e-3);
    }

    // ... a printed value the exact one does not round to is rejected, ...
    #[test]
    #[should_panic(expected = "does not round")]
    fn check_rejects_a_printed_value_that_does_not_round() {
        compare_entry("test", &entry("yes", Some("1.01")), 1.0, None, EXACT);
    }

    // ... and so is a value named a lecture slip that rounds to the printed one.
    #[test]
    #[should_panic(expected = "expected NOT to match")]
    fn a_named_slip_must_really_be_off() {
        compare_entry("test", &entry("NO: pretend", Some("1.00")), 1.0, Some("pretend"), EXACT);
    }

    // A computed zero (reference round-off) is compared absolutely; a small value that is
    // not a zero keeps its relative tolerance.
    #[test]
    fn round_off_zeros_are_absolute() {
        let mut z = entry("yes", Some("0"));
        z.value = -1.8e-14;
        compare_entry("test", &z, 3.0e-14, None, EXACT);
        compare_entry("test", &z, -5e-10, None, EXACT);
    }

    #[test]
    #[should_panic(expected = "exact")]
    fn small_nonzero_values_stay_relative() {
        let mut z = entry("n/a (not printed)", None);
        z.value = 1e-6;
        compare_entry("test", &z, 1e-6 + 1e-14, None, EXACT);
    }

    #[test]
    fn exact_and_printed_agreement_passes() {
        compare_entry("test", &entry("yes", Some("1.00")), 1.0, None, EXACT);
        compare_entry("test", &entry("rounding (1 %)", Some("1.01")), 1.0, Some("rounded"), EXACT);
        compare_entry("test", &entry("yes", Some("1.00")), 1.0 + 5e-7, None, INTEGRATED);
    }
}
