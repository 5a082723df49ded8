//! The analysis report: what `rbkin analyze --json` prints, what the widget's `report()`
//! returns and what the textbook reads. SI units throughout; angles in radians,
//! counter-clockwise positive. Field names are a contract: add fields, never rename.

use crate::ic::{self, Source};
use crate::kinematics::{State, Structure};
use crate::math::{perp, Vec2};
use crate::model::{BodyId, Frame, Model};
use indexmap::IndexMap;
use serde::Serialize;

/// The whole report at one instant.
#[derive(Clone, Debug, Serialize)]
pub struct Report {
    /// Time, s.
    pub t: f64,
    /// Degrees of freedom left after the drivers.
    pub dof: usize,
    /// Scene title.
    pub title: String,
    /// Mobility and redundancy.
    pub structure: Structure,
    /// Per body, in scene order.
    pub bodies: IndexMap<String, BodyReport>,
    /// Per named point, keyed `"body.point"`.
    pub points: IndexMap<String, PointReport>,
    /// Relative instantaneous centres of every pair of bodies.
    pub ics: Vec<IcReport>,
    /// Relative motion of each pair of named points of a body (v_B/A, a_B/A split).
    pub relative: Vec<RelativeReport>,
    /// Caveats (free coordinates whose motion is not determined, …).
    pub warnings: Vec<String>,
}

/// One body.
#[derive(Clone, Debug, Serialize)]
pub struct BodyReport {
    /// Frame origin (the mass centre when the body has a mass), m.
    pub position: [f64; 2],
    /// φ, rad.
    pub angle: f64,
    /// ω, rad/s.
    pub omega: f64,
    /// α, rad/s².
    pub alpha: f64,
    /// Velocity of the frame origin, m/s.
    pub velocity: [f64; 2],
    /// Acceleration of the frame origin, m/s².
    pub acceleration: [f64; 2],
    /// Instantaneous centre relative to the ground, or `null` (translation or rest).
    pub ic: Option<[f64; 2]>,
    /// Direction of the centre at infinity for a translating body, else `null`.
    pub ic_direction: Option<[f64; 2]>,
    /// Acceleration of the body's material point at its centre, m/s² (not zero in general).
    pub ic_acceleration: Option<[f64; 2]>,
}

/// One point.
#[derive(Clone, Debug, Serialize)]
pub struct PointReport {
    /// m.
    pub position: [f64; 2],
    /// m/s.
    pub velocity: [f64; 2],
    /// m/s².
    pub acceleration: [f64; 2],
    /// |v|, m/s.
    pub speed: f64,
}

/// One relative centre.
#[derive(Clone, Debug, Serialize)]
pub struct IcReport {
    /// The two bodies.
    pub bodies: [String; 2],
    /// Finite position, or `null`.
    pub position: Option<[f64; 2]>,
    /// Direction at infinity, or `null`.
    pub direction: Option<[f64; 2]>,
    /// `joint`, `kennedy` or `velocity`.
    pub source: Source,
    /// Separation of the geometric and the velocity centre where both exist (m, or rad
    /// between directions).
    pub check: Option<f64>,
}

/// Motion of point B relative to point A of the same body.
#[derive(Clone, Debug, Serialize)]
pub struct RelativeReport {
    /// The body.
    pub body: String,
    /// Reference point A.
    pub from: String,
    /// Point B.
    pub to: String,
    /// r_B/A, m.
    pub r: [f64; 2],
    /// v_B/A = ω k × r_B/A, m/s.
    pub velocity: [f64; 2],
    /// (a_B/A)_n = −ω² r_B/A, m/s².
    pub acceleration_normal: [f64; 2],
    /// (a_B/A)_t = α k × r_B/A, m/s².
    pub acceleration_tangential: [f64; 2],
}

fn arr(v: Vec2) -> [f64; 2] {
    [v.x, v.y]
}

/// Motion of any body point (given in body coordinates) at a state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointMotion {
    /// m.
    pub position: Vec2,
    /// m/s.
    pub velocity: Vec2,
    /// m/s².
    pub acceleration: Vec2,
}

/// The motion of body point `local` of `frame`.
pub fn point_motion(frame: &Frame, local: Vec2) -> PointMotion {
    PointMotion { position: frame.pos(local), velocity: frame.vel(local), acceleration: frame.acc(local) }
}

/// Relative motion of B with respect to A, both on the body of `frame`:
/// v_B/A = ω k×r, (a_B/A)_n = −ω² r, (a_B/A)_t = α k×r with r = r_B − r_A.
pub fn relative(frame: &Frame, a_local: Vec2, b_local: Vec2) -> (Vec2, Vec2, Vec2, Vec2) {
    let r = frame.rotate(b_local - a_local);
    (r, perp(r) * frame.omega, -r * (frame.omega * frame.omega), perp(r) * frame.alpha)
}

/// Builds the report of a solved state.
pub fn build(model: &Model, structure: &Structure, s: &State) -> Report {
    let frames = s.frames(model.bodies.len());
    let centres = ic::all(model, &frames);
    let mut bodies = IndexMap::new();
    let mut points = IndexMap::new();
    let mut relative_reports = Vec::new();
    for (id, b) in model.moving_bodies() {
        let f = &frames[id.0];
        let c = centres.iter().find(|c| c.a == BodyId::GROUND && c.b == id).and_then(|c| c.point);
        let icp = c.as_ref().and_then(ic::finite);
        bodies.insert(
            b.name.clone(),
            BodyReport {
                position: arr(f.r),
                angle: f.phi,
                omega: f.omega,
                alpha: f.alpha,
                velocity: arr(f.v),
                acceleration: arr(f.a),
                ic: icp.map(arr),
                ic_direction: c.as_ref().and_then(ic::direction).map(arr),
                ic_acceleration: icp.map(|p| arr(f.acc(f.to_local(p)))),
            },
        );
        for p in &b.points {
            let m = point_motion(f, p.local);
            points.insert(
                format!("{}.{}", b.name, p.name),
                PointReport { position: arr(m.position), velocity: arr(m.velocity), acceleration: arr(m.acceleration), speed: m.velocity.norm() },
            );
        }
        for (x, pa) in b.points.iter().enumerate() {
            for pb in &b.points[x + 1..] {
                let (r, v, an, at) = relative(f, pa.local, pb.local);
                relative_reports.push(RelativeReport {
                    body: b.name.clone(),
                    from: pa.name.clone(),
                    to: pb.name.clone(),
                    r: arr(r),
                    velocity: arr(v),
                    acceleration_normal: arr(an),
                    acceleration_tangential: arr(at),
                });
            }
        }
    }
    let ics = centres
        .iter()
        .map(|c| IcReport {
            bodies: [model.body(c.a).name.clone(), model.body(c.b).name.clone()],
            position: c.point.as_ref().and_then(ic::finite).map(arr),
            direction: c.point.as_ref().and_then(ic::direction).map(arr),
            source: c.source,
            check: c.check,
        })
        .collect();
    let mut warnings = Vec::new();
    if s.dof > 0 {
        warnings.push(format!(
            "{} degree(s) of freedom are not driven: velocities are the stated initial ones made consistent with the joints, and accelerations the smallest the joints allow (kinetics determines them)",
            s.dof
        ));
    }
    Report { t: s.t, dof: s.dof, title: model.title.clone(), structure: structure.clone(), bodies, points, ics, relative: relative_reports, warnings }
}
