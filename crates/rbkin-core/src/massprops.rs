//! Planar mass properties: the mass m, the mass centre G and the moment of inertia I_G
//! about the axis through G perpendicular to the plane of motion, of a body built from
//! textbook shapes.
//!
//! A [`MassSpec`] is what a scene file writes (serde + JSON Schema); [`evaluate`] (or
//! [`evaluate_with`]) validates it, converts it to SI and composes the parts.
//!
//! ## Equations
//!
//! Each shape has its textbook centroidal moment (below, at each variant). Parts are
//! composed by the parallel-axis theorem about the common mass centre:
//!
//! ```text
//! m   = Σ mᵢ
//! G   = Σ mᵢ Gᵢ / m
//! I_G = Σ (Iᵢ + mᵢ |Gᵢ − G|²)
//! ```
//!
//! and the moment about any other point O of the plane is
//!
//! ```text
//! I_O = I_G + m |O − G|²          (inertia_about)
//! ```
//!
//! ## Positions and units
//!
//! Every position (`at`, `axis`) is a **world point of the drawn pose**, in the scene's
//! length unit, like every other point of a scene file. A part that omits `at` has its
//! mass centre at the *default centre*: the body's position, which the loader passes in
//! [`EvalOptions::default_centre`] (SI); [`evaluate`] uses the world origin (0, 0).
//! Masses are in kg, dimensions in the length unit, a given `inertia` in
//! kg·(length unit)², an arc `angle` in the scene's angle unit
//! ([`EvalOptions::angle_to_si`]; [`evaluate`] reads radians). The result is SI.
//!
//! Errors are collected, never thrown: each is `(relative JSON path, message)`, the path
//! relative to the `MassSpec` value itself (`"radius"`, `"parts[2].radius"`,
//! `"parts[0].parts[1]"`; `""` is the value itself). Join it to the value's own path with
//! `.` (or use the value's path alone when the relative path is empty).

use crate::math::Vec2;
use crate::model::MassProps;
use schemars::JsonSchema;
use serde::Serialize;
use std::f64::consts::{PI, TAU};

/// Deepest nesting of composites: a composite inside a composite … at most this many
/// composites from the outermost to the innermost.
pub const MAX_DEPTH: usize = 8;
/// Most parts in one mass spec, counted over every `parts` list of the whole tree.
pub const MAX_PARTS: usize = 256;

/// Errors of [`evaluate`]: every problem found, as (relative JSON path, message).
pub type MassErrors = Vec<(String, String)>;

tagged_enum! {
/// The mass properties of one body (or part), as the scene file writes them.
///
/// `at`, where a variant has it, is the world position (drawn pose, length unit) of that
/// part's own mass centre G; omitted, the part's G is the body's position (see the module
/// documentation). The moment is always about the axis through G perpendicular to the
/// plane of motion.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub enum MassSpec {
    /// Slender rod turning in the plane: I_G = m L² / 12. G is the rod's midpoint.
    Rod {
        /// Mass, kg.
        mass: f64,
        /// Length L (length unit).
        length: f64,
        /// World position of the midpoint G in the drawn pose (default: the body's position).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        at: Option<[f64; 2]>,
    },
    /// Thin rectangular plate turning in its own plane: I_G = m (a² + b²) / 12.
    /// G is the rectangle's centre.
    Plate {
        /// Mass, kg.
        mass: f64,
        /// Side a (length unit).
        width: f64,
        /// Side b (length unit).
        height: f64,
        /// World position of the centre G in the drawn pose (default: the body's position).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        at: Option<[f64; 2]>,
    },
    /// Rectangular prism (block) turning about an axis parallel to its `depth` edge:
    /// I_G = m (a² + b²) / 12, the plate's formula (the depth does not enter).
    /// G is the block's centre; the plane of motion sees its width × height face.
    Prism {
        /// Mass, kg.
        mass: f64,
        /// Edge a in the plane (length unit).
        width: f64,
        /// Edge b in the plane (length unit).
        height: f64,
        /// Edge along the axis, perpendicular to the plane (length unit); checked, unused.
        depth: f64,
        /// World position of the centre G in the drawn pose (default: the body's position).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        at: Option<[f64; 2]>,
    },
    /// Thin disk turning in its plane about its centre: I_G = m r² / 2.
    Disk {
        /// Mass, kg.
        mass: f64,
        /// Radius r (length unit).
        radius: f64,
        /// World position of the centre G in the drawn pose (default: the body's position).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        at: Option<[f64; 2]>,
    },
    /// Thin ring (hoop) about its centre: I_G = m r².
    Ring {
        /// Mass, kg.
        mass: f64,
        /// Radius r (length unit).
        radius: f64,
        /// World position of the centre G in the drawn pose (default: the body's position).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        at: Option<[f64; 2]>,
    },
    /// Solid cylinder about its own axis (seen end-on): I_G = m r² / 2.
    Cylinder {
        /// Mass, kg.
        mass: f64,
        /// Radius r (length unit).
        radius: f64,
        /// World position where the axis pierces the plane (G projects there; default: the
        /// body's position).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        at: Option<[f64; 2]>,
    },
    /// Solid cylinder about a transverse axis through G (seen from the side, turning in
    /// the plane that contains its axis): I_G = m (3 r² + L²) / 12. G is the middle of the
    /// axis.
    CylinderTransverse {
        /// Mass, kg.
        mass: f64,
        /// Radius r (length unit).
        radius: f64,
        /// Length L along the cylinder's axis (length unit).
        length: f64,
        /// World position of G, the middle of the axis, in the drawn pose (default: the
        /// body's position).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        at: Option<[f64; 2]>,
    },
    /// Solid circular cone about its own axis (seen end-on): I_G = 3 m r² / 10, r the base
    /// radius. Its mass centre lies on the axis a quarter of the height above the base, not
    /// at the base centre; seen end-on it projects onto the axis, so `at` is where the axis
    /// pierces the plane.
    Cone {
        /// Mass, kg.
        mass: f64,
        /// Base radius r (length unit).
        radius: f64,
        /// World position where the axis pierces the plane (default: the body's position).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        at: Option<[f64; 2]>,
    },
    /// Solid sphere: I_G = 2 m r² / 5.
    Sphere {
        /// Mass, kg.
        mass: f64,
        /// Radius r (length unit).
        radius: f64,
        /// World position of the centre in the drawn pose (default: the body's position).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        at: Option<[f64; 2]>,
    },
    /// Thin spherical shell: I_G = 2 m r² / 3.
    SphericalShell {
        /// Mass, kg.
        mass: f64,
        /// Radius r (length unit).
        radius: f64,
        /// World position of the centre in the drawn pose (default: the body's position).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        at: Option<[f64; 2]>,
    },
    /// Thin circular shell of radius r seen end-on: by default a half pipe (semicircular
    /// arc), in general an arc subtending `angle` β at the pipe axis O.
    ///
    /// Its mass centre is **not** on the axis: it lies on the symmetry line, from O towards
    /// the arc's middle, at
    ///
    /// ```text
    /// d = r sin(β/2) / (β/2)        (half pipe, β = π: d = 2r/π)
    /// G = O + d û,  û = toward / |toward|
    /// ```
    ///
    /// Every element is at distance r from O, so I_O = m r², and by the parallel-axis
    /// theorem I_G = m r² − m d² (half pipe: I_G = m r² (1 − 4/π²)).
    HalfPipe {
        /// Mass, kg.
        mass: f64,
        /// Radius r (length unit).
        radius: f64,
        /// World position of the pipe axis O in the drawn pose (length unit).
        axis: [f64; 2],
        /// Direction from O to the middle of the arc in the drawn pose (any non-zero length).
        toward: [f64; 2],
        /// Angle β the arc subtends at O, in the scene's angle unit, 0 < β ≤ one turn
        /// (default a half turn: 180° or π rad).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        angle: Option<f64>,
    },
    /// A point mass: I_G = 0.
    Point {
        /// Mass, kg.
        mass: f64,
        /// World position in the drawn pose (default: the body's position).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        at: Option<[f64; 2]>,
    },
    /// A mass with a given centroidal radius of gyration k: I_G = m k².
    Gyration {
        /// Mass, kg.
        mass: f64,
        /// Radius of gyration about G (length unit).
        k: f64,
        /// World position of G in the drawn pose (default: the body's position).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        at: Option<[f64; 2]>,
    },
    /// A mass with a given centroidal moment of inertia.
    Inertia {
        /// Mass, kg.
        mass: f64,
        /// I_G, kg·(length unit)².
        inertia: f64,
        /// World position of G in the drawn pose (default: the body's position).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        at: Option<[f64; 2]>,
    },
    /// Several parts rigidly joined, each at its own `at` (parts may be composites, at most
    /// [`MAX_DEPTH`] deep, at most [`MAX_PARTS`] parts in all). m = Σ mᵢ,
    /// G = Σ mᵢ Gᵢ / m, I_G = Σ (Iᵢ + mᵢ |Gᵢ − G|²).
    Composite {
        /// The parts (at least one).
        parts: Vec<MassSpec>,
    },
}
}

/// Mass properties in SI, about the mass centre.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MassSummary {
    /// Mass, kg.
    pub mass: f64,
    /// Mass centre G, world coordinates of the drawn pose, m.
    pub centre: Vec2,
    /// Moment of inertia about G (axis perpendicular to the plane), kg·m².
    pub inertia: f64,
}

impl MassSummary {
    /// The model's mass properties (mass and centroidal inertia; the loader places the
    /// body's frame origin at [`MassSummary::centre`]).
    pub fn props(&self) -> MassProps {
        MassProps { mass: self.mass, inertia: self.inertia }
    }
}

/// How to read a [`MassSpec`]: unit factors and the default mass centre.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EvalOptions {
    /// Metres per scene length unit (`LengthUnit::to_si`).
    pub length_to_si: f64,
    /// Radians per scene angle unit (`AngleUnit::to_si`); used by `half_pipe.angle` only.
    pub angle_to_si: f64,
    /// Where a part without `at` has its mass centre: the body's position, world, SI.
    pub default_centre: Vec2,
}

impl EvalOptions {
    /// Length factor `length_to_si`, angles in radians, default centre at the world origin.
    pub fn new(length_to_si: f64) -> Self {
        EvalOptions { length_to_si, angle_to_si: 1.0, default_centre: Vec2::zeros() }
    }
}

/// The mass properties of `spec` in SI: lengths are multiplied by `length_to_si`, angles
/// are read in radians, and a part without `at` has its centre at the world origin. A
/// loader should prefer [`evaluate_with`], which takes the angle unit and the body's
/// position as the default centre.
pub fn evaluate(spec: &MassSpec, length_to_si: f64) -> Result<MassSummary, MassErrors> {
    evaluate_with(spec, &EvalOptions::new(length_to_si))
}

/// The mass properties of `spec` in SI, read with `options`. Every problem is collected:
/// negative or non-finite masses, dimensions and positions, a zero `toward`, an arc angle
/// out of (0, one turn], an empty composite, a composite of zero total mass whose parts
/// have a moment of inertia, nesting deeper than [`MAX_DEPTH`], more than [`MAX_PARTS`]
/// parts, and results that overflow.
pub fn evaluate_with(spec: &MassSpec, options: &EvalOptions) -> Result<MassSummary, MassErrors> {
    let mut ev = Eval { opt: *options, errors: Vec::new(), parts: 0, overflowed: false };
    let ok_factor = |k: f64| k.is_finite() && k > 0.0;
    if !ok_factor(options.length_to_si) {
        ev.err("", format!("the length unit factor must be positive and finite (found {})", options.length_to_si));
    }
    if !ok_factor(options.angle_to_si) {
        ev.err("", format!("the angle unit factor must be positive and finite (found {})", options.angle_to_si));
    }
    if !(options.default_centre.x.is_finite() && options.default_centre.y.is_finite()) {
        ev.err("", "the default centre (the body's position) must be finite");
    }
    if !ev.errors.is_empty() {
        return Err(ev.errors);
    }
    let s = ev.node(spec, "", 0);
    if ev.errors.is_empty() {
        Ok(s)
    } else {
        Err(ev.errors)
    }
}

/// The moment of inertia about the axis through `point` (world, SI) perpendicular to the
/// plane, by the parallel-axis theorem:
///
/// ```text
/// I_O = I_G + m d²,   d = |O − G|
/// ```
pub fn inertia_about(summary: &MassSummary, point: Vec2) -> f64 {
    summary.inertia + summary.mass * (point - summary.centre).norm_squared()
}

/// The relative JSON path of member `key` of the value at `path`.
fn join(path: &str, key: &str) -> String {
    if path.is_empty() {
        key.to_string()
    } else {
        format!("{path}.{key}")
    }
}

struct Eval {
    opt: EvalOptions,
    errors: MassErrors,
    /// Parts seen so far, over the whole tree.
    parts: usize,
    /// The part limit was reported; stop looking at further parts.
    overflowed: bool,
}

impl Eval {
    fn err(&mut self, path: &str, msg: impl Into<String>) {
        self.errors.push((path.to_string(), msg.into()));
    }

    /// A mass, kg: finite and not negative (0 on error).
    fn mass(&mut self, path: &str, m: f64) -> f64 {
        let p = join(path, "mass");
        if !m.is_finite() {
            self.err(&p, "the mass must be a finite number");
            0.0
        } else if m < 0.0 {
            self.err(&p, format!("the mass must not be negative (found {m})"));
            0.0
        } else {
            m
        }
    }

    /// A finite, non-negative quantity of the file, times `k` (0 on error).
    fn dim(&mut self, path: &str, key: &str, v: f64, k: f64, what: &str) -> f64 {
        let p = join(path, key);
        if !v.is_finite() {
            self.err(&p, format!("the {what} must be a finite number"));
            0.0
        } else if v < 0.0 {
            self.err(&p, format!("the {what} must not be negative (found {v})"));
            0.0
        } else {
            v * k
        }
    }

    /// A length of the file in metres.
    fn len(&mut self, path: &str, key: &str, v: f64, what: &str) -> f64 {
        let k = self.opt.length_to_si;
        self.dim(path, key, v, k, what)
    }

    /// A world point of the file in metres (the origin on error).
    fn point(&mut self, path: &str, key: &str, p: [f64; 2]) -> Vec2 {
        if p[0].is_finite() && p[1].is_finite() {
            Vec2::new(p[0], p[1]) * self.opt.length_to_si
        } else {
            self.err(&join(path, key), "coordinates must be finite numbers");
            Vec2::zeros()
        }
    }

    /// A part's mass centre: `at`, or the default centre.
    fn at(&mut self, path: &str, at: &Option<[f64; 2]>) -> Vec2 {
        match at {
            Some(p) => self.point(path, "at", *p),
            None => self.opt.default_centre,
        }
    }

    /// A simple shape: mass `m` at `centre`, centroidal moment `inertia`.
    fn leaf(&mut self, path: &str, m: f64, centre: Vec2, inertia: f64) -> MassSummary {
        if !(inertia.is_finite() && centre.x.is_finite() && centre.y.is_finite()) {
            self.err(path, "the mass properties overflow (a number is too large)");
            return MassSummary { mass: 0.0, centre: Vec2::zeros(), inertia: 0.0 };
        }
        MassSummary { mass: m, centre, inertia }
    }

    fn node(&mut self, spec: &MassSpec, path: &str, depth: usize) -> MassSummary {
        match spec {
            MassSpec::Rod { mass, length, at } => {
                // I_G = m L² / 12
                let m = self.mass(path, *mass);
                let l = self.len(path, "length", *length, "length");
                let g = self.at(path, at);
                self.leaf(path, m, g, m * l * l / 12.0)
            }
            MassSpec::Plate { mass, width, height, at } => {
                // I_G = m (a² + b²) / 12
                let m = self.mass(path, *mass);
                let a = self.len(path, "width", *width, "width");
                let b = self.len(path, "height", *height, "height");
                let g = self.at(path, at);
                self.leaf(path, m, g, m * (a * a + b * b) / 12.0)
            }
            MassSpec::Prism { mass, width, height, depth: d, at } => {
                // I_G = m (a² + b²) / 12, about an axis along the depth
                let m = self.mass(path, *mass);
                let a = self.len(path, "width", *width, "width");
                let b = self.len(path, "height", *height, "height");
                self.len(path, "depth", *d, "depth");
                let g = self.at(path, at);
                self.leaf(path, m, g, m * (a * a + b * b) / 12.0)
            }
            MassSpec::Disk { mass, radius, at } | MassSpec::Cylinder { mass, radius, at } => {
                // I_G = m r² / 2
                let m = self.mass(path, *mass);
                let r = self.len(path, "radius", *radius, "radius");
                let g = self.at(path, at);
                self.leaf(path, m, g, m * r * r / 2.0)
            }
            MassSpec::Ring { mass, radius, at } => {
                // I_G = m r²
                let m = self.mass(path, *mass);
                let r = self.len(path, "radius", *radius, "radius");
                let g = self.at(path, at);
                self.leaf(path, m, g, m * r * r)
            }
            MassSpec::CylinderTransverse { mass, radius, length, at } => {
                // I_G = m (3 r² + L²) / 12
                let m = self.mass(path, *mass);
                let r = self.len(path, "radius", *radius, "radius");
                let l = self.len(path, "length", *length, "length");
                let g = self.at(path, at);
                self.leaf(path, m, g, m * (3.0 * r * r + l * l) / 12.0)
            }
            MassSpec::Cone { mass, radius, at } => {
                // I_G = 3 m r² / 10
                let m = self.mass(path, *mass);
                let r = self.len(path, "radius", *radius, "radius");
                let g = self.at(path, at);
                self.leaf(path, m, g, 3.0 * m * r * r / 10.0)
            }
            MassSpec::Sphere { mass, radius, at } => {
                // I_G = 2 m r² / 5
                let m = self.mass(path, *mass);
                let r = self.len(path, "radius", *radius, "radius");
                let g = self.at(path, at);
                self.leaf(path, m, g, 2.0 * m * r * r / 5.0)
            }
            MassSpec::SphericalShell { mass, radius, at } => {
                // I_G = 2 m r² / 3
                let m = self.mass(path, *mass);
                let r = self.len(path, "radius", *radius, "radius");
                let g = self.at(path, at);
                self.leaf(path, m, g, 2.0 * m * r * r / 3.0)
            }
            MassSpec::HalfPipe { mass, radius, axis, toward, angle } => {
                // d = r sin(β/2)/(β/2), G = O + d û, I_G = I_O − m d² = m r² − m d²
                let m = self.mass(path, *mass);
                let r = self.len(path, "radius", *radius, "radius");
                let o = self.point(path, "axis", *axis);
                let u = if toward[0].is_finite() && toward[1].is_finite() && (toward[0] != 0.0 || toward[1] != 0.0) {
                    // Scale first so that the norm neither overflows nor underflows.
                    let t = Vec2::new(toward[0], toward[1]);
                    let t = t / t.amax();
                    t / t.norm()
                } else {
                    self.err(&join(path, "toward"), "the direction must be finite and not zero");
                    Vec2::zeros()
                };
                let beta = match angle {
                    None => PI,
                    Some(a) => {
                        let b = a * self.opt.angle_to_si;
                        if a.is_finite() && b > 0.0 && b <= TAU * (1.0 + 1e-12) {
                            b.min(TAU)
                        } else {
                            self.err(&join(path, "angle"), format!("the arc angle must be positive and at most one turn (found {a})"));
                            PI
                        }
                    }
                };
                let h = beta / 2.0;
                let d = r * h.sin() / h;
                // 1 − (sin h / h)² ≥ 0; written so that rounding cannot make it negative.
                let f = (1.0 - (h.sin() / h).powi(2)).max(0.0);
                self.leaf(path, m, o + u * d, m * r * r * f)
            }
            MassSpec::Point { mass, at } => {
                // I_G = 0
                let m = self.mass(path, *mass);
                let g = self.at(path, at);
                self.leaf(path, m, g, 0.0)
            }
            MassSpec::Gyration { mass, k, at } => {
                // I_G = m k²
                let m = self.mass(path, *mass);
                let k = self.len(path, "k", *k, "radius of gyration");
                let g = self.at(path, at);
                self.leaf(path, m, g, m * k * k)
            }
            MassSpec::Inertia { mass, inertia, at } => {
                // given I_G, kg·(length unit)²
                let m = self.mass(path, *mass);
                let s = self.opt.length_to_si;
                let i = self.dim(path, "inertia", *inertia, s * s, "moment of inertia");
                let g = self.at(path, at);
                self.leaf(path, m, g, i)
            }
            MassSpec::Composite { parts } => self.composite(parts, path, depth),
        }
    }

    /// m = Σ mᵢ, G = Σ mᵢ Gᵢ / m, I_G = Σ (Iᵢ + mᵢ |Gᵢ − G|²).
    fn composite(&mut self, parts: &[MassSpec], path: &str, depth: usize) -> MassSummary {
        let none = MassSummary { mass: 0.0, centre: self.opt.default_centre, inertia: 0.0 };
        if depth >= MAX_DEPTH {
            self.err(path, format!("composites are nested more than {MAX_DEPTH} deep"));
            return none;
        }
        if parts.is_empty() {
            self.err(&join(path, "parts"), "a composite needs at least one part");
            return none;
        }
        let mut subs = Vec::with_capacity(parts.len().min(MAX_PARTS));
        for (i, p) in parts.iter().enumerate() {
            if self.overflowed {
                return none;
            }
            let pp = format!("{}[{i}]", join(path, "parts"));
            self.parts += 1;
            if self.parts > MAX_PARTS {
                self.err(&pp, format!("more than {MAX_PARTS} parts in all"));
                self.overflowed = true;
                return none;
            }
            subs.push(self.node(p, &pp, depth + 1));
        }
        let m: f64 = subs.iter().map(|s| s.mass).sum();
        if !m.is_finite() {
            self.err(path, "the total mass overflows");
            return none;
        }
        if m == 0.0 {
            if subs.iter().any(|s| s.inertia > 0.0) {
                self.err(path, "the parts have no mass but a moment of inertia: the composite's mass centre is undefined");
                return none;
            }
            // Massless: no inertia; place the centre at the parts' mean so it stays defined.
            let c = subs.iter().map(|s| s.centre).sum::<Vec2>() / subs.len() as f64;
            return MassSummary { mass: 0.0, centre: c, inertia: 0.0 };
        }
        let g = subs.iter().map(|s| s.centre * (s.mass / m)).sum::<Vec2>();
        let i: f64 = subs.iter().map(|s| s.inertia + s.mass * (s.centre - g).norm_squared()).sum();
        if !(i.is_finite() && g.x.is_finite() && g.y.is_finite()) {
            self.err(path, "the mass properties overflow (a number is too large)");
            return none;
        }
        MassSummary { mass: m, centre: g, inertia: i }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-12 * (1.0 + a.abs().max(b.abs()))
    }

    #[track_caller]
    fn assert_close(a: f64, b: f64) {
        assert!(close(a, b), "{a} != {b}");
    }

    #[track_caller]
    fn ok(spec: &MassSpec) -> MassSummary {
        match evaluate(spec, 1.0) {
            Ok(s) => s,
            Err(e) => panic!("unexpected errors: {e:?}"),
        }
    }

    #[track_caller]
    fn errs(spec: &MassSpec) -> MassErrors {
        match evaluate(spec, 1.0) {
            Ok(s) => panic!("expected errors, got {s:?}"),
            Err(e) => e,
        }
    }

    fn parse(json: &str) -> MassSpec {
        match serde_json::from_str(json) {
            Ok(s) => s,
            Err(e) => panic!("{json}: {e}"),
        }
    }

    fn point(mass: f64, x: f64, y: f64) -> MassSpec {
        MassSpec::Point { mass, at: Some([x, y]) }
    }

    #[test]
    fn rod_centre_and_end() {
        // 2 kg, 3 m: 2·9/12 = 1.5 kg·m²; about an end 2·9/3 = 6 kg·m².
        let s = ok(&MassSpec::Rod { mass: 2.0, length: 3.0, at: Some([1.0, 0.0]) });
        assert_close(s.mass, 2.0);
        assert_eq!(s.centre, Vec2::new(1.0, 0.0));
        assert_close(s.inertia, 1.5);
        assert_close(inertia_about(&s, Vec2::new(-0.5, 0.0)), 6.0);
        assert_close(inertia_about(&s, Vec2::new(2.5, 0.0)), 6.0);
    }

    #[test]
    fn textbook_formulas() {
        // (spec, expected I_G) with the textbook numbers worked by hand.
        let cases: Vec<(MassSpec, f64)> = vec![
            // 3 kg, 0.4 × 0.3: 3 (0.16 + 0.09) / 12 = 0.0625
            (MassSpec::Plate { mass: 3.0, width: 0.4, height: 0.3, at: None }, 0.0625),
            (MassSpec::Prism { mass: 3.0, width: 0.4, height: 0.3, depth: 7.0, at: None }, 0.0625),
            // 2 kg, r 0.5: 2·0.25/2 = 0.25; ring 0.5
            (MassSpec::Disk { mass: 2.0, radius: 0.5, at: None }, 0.25),
            (MassSpec::Cylinder { mass: 2.0, radius: 0.5, at: None }, 0.25),
            (MassSpec::Ring { mass: 2.0, radius: 0.5, at: None }, 0.5),
            // 12 kg, r 1, L 2: 12 (3 + 4) / 12 = 7
            (MassSpec::CylinderTransverse { mass: 12.0, radius: 1.0, length: 2.0, at: None }, 7.0),
            // 10 kg, r 1: 3
            (MassSpec::Cone { mass: 10.0, radius: 1.0, at: None }, 3.0),
            // 5 kg, r 1: 2; shell 3 kg, r 1: 2
            (MassSpec::Sphere { mass: 5.0, radius: 1.0, at: None }, 2.0),
            (MassSpec::SphericalShell { mass: 3.0, radius: 1.0, at: None }, 2.0),
            (MassSpec::Point { mass: 3.0, at: None }, 0.0),
            // 4 kg, k 0.5: 1
            (MassSpec::Gyration { mass: 4.0, k: 0.5, at: None }, 1.0),
            (MassSpec::Inertia { mass: 4.0, inertia: 0.7, at: None }, 0.7),
        ];
        for (spec, want) in cases {
            let s = ok(&spec);
            assert!(close(s.inertia, want), "{spec:?}: {} != {want}", s.inertia);
            assert_eq!(s.centre, Vec2::zeros(), "{spec:?}");
        }
    }

    #[test]
    fn two_point_masses() {
        // m = 1 each, d = 2 apart: G midway, I_G = 2 · m (d/2)² = 2.
        let (m, d) = (1.0, 2.0);
        let s = ok(&MassSpec::Composite { parts: vec![point(m, 0.0, 0.0), point(m, d, 0.0)] });
        assert_close(s.mass, 2.0 * m);
        assert_eq!(s.centre, Vec2::new(1.0, 0.0));
        assert_close(s.inertia, m * d * d / 4.0 * 2.0);
    }

    #[test]
    fn t_of_two_rods() {
        // Bar 2 kg, 2 m, along y = 1 centred on x = 0; stem 2 kg, 2 m, along x = 0 from
        // y = −1 to 1. G = (0, 0.5). I_G = 2 · (2·4/12 + 2·0.5²) = 7/3.
        // About the stem's foot (0, −1): bar 2·4/12 + 2·2² = 26/3, stem 2·4/3 = 8/3: 34/3.
        let bar = MassSpec::Rod { mass: 2.0, length: 2.0, at: Some([0.0, 1.0]) };
        let stem = MassSpec::Rod { mass: 2.0, length: 2.0, at: Some([0.0, 0.0]) };
        let s = ok(&MassSpec::Composite { parts: vec![bar, stem] });
        assert_close(s.mass, 4.0);
        assert_close(s.centre.x, 0.0);
        assert_close(s.centre.y, 0.5);
        assert_close(s.inertia, 7.0 / 3.0);
        assert_close(inertia_about(&s, Vec2::new(0.0, -1.0)), 34.0 / 3.0);
    }

    /// The arc as n equal point masses (midpoint rule), composed by hand here.
    fn arc_by_points(m: f64, r: f64, o: Vec2, mid: f64, beta: f64, n: usize) -> (Vec2, f64) {
        let pts: Vec<Vec2> = (0..n)
            .map(|i| {
                let th = mid - beta / 2.0 + beta * (i as f64 + 0.5) / n as f64;
                o + Vec2::new(th.cos(), th.sin()) * r
            })
            .collect();
        let g = pts.iter().sum::<Vec2>() / n as f64;
        let i = pts.iter().map(|p| (p - g).norm_squared()).sum::<f64>() * m / n as f64;
        (g, i)
    }

    #[test]
    fn half_pipe() {
        // r = 1, m = 1: I_G = 1 − 4/π² = 0.594715…, G at 2/π from O towards the arc's middle.
        let s = ok(&MassSpec::HalfPipe { mass: 1.0, radius: 1.0, axis: [1.0, 1.0], toward: [0.0, -2.0], angle: None });
        assert_close(s.inertia, 1.0 - 4.0 / (PI * PI));
        assert!((s.inertia - 0.594_715).abs() < 1e-6);
        assert_close(s.centre.x, 1.0);
        assert_close(s.centre.y, 1.0 - 2.0 / PI);
        // About the axis every element is at r: I_O = m r².
        assert_close(inertia_about(&s, Vec2::new(1.0, 1.0)), 1.0);

        // Against the arc integrated as point masses (r = 0.3, m = 2, arc middle at 30°).
        let (m, r, o) = (2.0, 0.3, Vec2::new(-0.2, 0.5));
        let (c, sn) = (PI / 6.0).sin_cos();
        for beta in [PI, PI / 2.0, 1.0, TAU] {
            let s = ok(&MassSpec::HalfPipe { mass: m, radius: r, axis: [o.x, o.y], toward: [sn * 5.0, c * 5.0], angle: Some(beta) });
            let (g, i) = arc_by_points(m, r, o, PI / 6.0, beta, 20000);
            assert!((s.centre - g).norm() < 1e-8, "β = {beta}: {} vs {g}", s.centre);
            assert!((s.inertia - i).abs() < 1e-8, "β = {beta}: {} vs {i}", s.inertia);
        }
        // The full turn is a ring about O.
        let ring = ok(&MassSpec::HalfPipe { mass: m, radius: r, axis: [o.x, o.y], toward: [1.0, 0.0], angle: Some(TAU) });
        assert!((ring.centre - o).norm() < 1e-15);
        assert_close(ring.inertia, m * r * r);
    }

    #[test]
    fn half_pipe_angle_in_degrees() {
        let spec = parse(r#"{"type": "half_pipe", "mass": 1, "radius": 1, "axis": [0, 0], "toward": [1, 0], "angle": 90}"#);
        let opt = EvalOptions { angle_to_si: PI / 180.0, ..EvalOptions::new(1.0) };
        let s = evaluate_with(&spec, &opt).expect("valid");
        // β = π/2: d = sin(π/4)/(π/4) = 2√2/π.
        assert_close(s.centre.x, 2.0 * 2f64.sqrt() / PI);
        assert_close(s.inertia, 1.0 - 8.0 / (PI * PI));
    }

    #[test]
    fn plate_from_four_quarters() {
        // 4 kg, 2 × 1 centred at (3, −1) = four 1 kg quarters of 1 × 0.5.
        let whole = ok(&MassSpec::Plate { mass: 4.0, width: 2.0, height: 1.0, at: Some([3.0, -1.0]) });
        let q = |x: f64, y: f64| MassSpec::Plate { mass: 1.0, width: 1.0, height: 0.5, at: Some([x, y]) };
        let parts = vec![q(2.5, -1.25), q(3.5, -1.25), q(2.5, -0.75), q(3.5, -0.75)];
        let four = ok(&MassSpec::Composite { parts });
        assert_close(four.mass, whole.mass);
        assert_close(four.centre.x, whole.centre.x);
        assert_close(four.centre.y, whole.centre.y);
        assert_close(four.inertia, whole.inertia);
        assert_close(whole.inertia, 4.0 * (4.0 + 1.0) / 12.0);
    }

    #[test]
    fn nested_composite_equals_flat() {
        let a = point(1.0, 0.0, 0.0);
        let b = MassSpec::Disk { mass: 2.0, radius: 0.5, at: Some([1.0, 2.0]) };
        let c = MassSpec::Rod { mass: 3.0, length: 1.0, at: Some([-1.0, 1.0]) };
        let flat = ok(&MassSpec::Composite { parts: vec![a.clone(), b.clone(), c.clone()] });
        let nested = ok(&MassSpec::Composite { parts: vec![MassSpec::Composite { parts: vec![a, b] }, c] });
        assert_close(flat.mass, nested.mass);
        assert!((flat.centre - nested.centre).norm() < 1e-14);
        assert_close(flat.inertia, nested.inertia);
        // By hand: m = 6, G = ((0 + 2 − 3)/6, (0 + 4 + 3)/6) = (−1/6, 7/6);
        // Σ mᵢ |Gᵢ − G|² = 1·(1 + 49)/36 + 2·(49 + 25)/36 + 3·(25 + 1)/36 = 23/3,
        // Σ Iᵢ = 2·0.5²/2 + 3·1²/12 = 0.5.
        assert_close(flat.centre.x, -1.0 / 6.0);
        assert_close(flat.centre.y, 7.0 / 6.0);
        let want = 0.5 + 23.0 / 3.0;
        assert_close(flat.inertia, want);
    }

    #[test]
    fn centimetres() {
        // 2 kg disk, r = 50 cm: 2500 kg·cm² = 0.25 kg·m² (factor 1e-4); at in cm.
        let s = evaluate(&MassSpec::Disk { mass: 2.0, radius: 50.0, at: Some([10.0, -20.0]) }, 0.01).expect("valid");
        assert_close(s.inertia, 2500.0 * 1e-4);
        assert_close(s.centre.x, 0.1);
        assert_close(s.centre.y, -0.2);
        let given = evaluate(&MassSpec::Inertia { mass: 1.0, inertia: 2500.0, at: None }, 0.01).expect("valid");
        assert_close(given.inertia, 0.25);
        let k = evaluate(&MassSpec::Gyration { mass: 1.0, k: 50.0, at: None }, 0.01).expect("valid");
        assert_close(k.inertia, 0.25);
    }

    #[test]
    fn default_centre_is_the_body_position() {
        let spec = MassSpec::Composite { parts: vec![point(1.0, 2.0, 0.0), MassSpec::Point { mass: 1.0, at: None }] };
        let opt = EvalOptions { default_centre: Vec2::new(0.0, 4.0), ..EvalOptions::new(1.0) };
        let s = evaluate_with(&spec, &opt).expect("valid");
        assert_close(s.centre.x, 1.0);
        assert_close(s.centre.y, 2.0);
        assert_close(s.inertia, 2.0 * 5.0);
        // evaluate: the default is the world origin.
        assert_eq!(ok(&MassSpec::Disk { mass: 1.0, radius: 1.0, at: None }).centre, Vec2::zeros());
    }

    #[test]
    fn massless_composite() {
        let s = ok(&MassSpec::Composite { parts: vec![point(0.0, 0.0, 0.0), point(0.0, 2.0, 0.0)] });
        assert_eq!(s.mass, 0.0);
        assert_eq!(s.inertia, 0.0);
        assert_eq!(s.centre, Vec2::new(1.0, 0.0));
    }

    #[test]
    fn errors_name_their_paths() {
        let spec = MassSpec::Composite {
            parts: vec![
                MassSpec::Composite { parts: vec![point(1.0, 0.0, 0.0), MassSpec::Rod { mass: 1.0, length: -1.0, at: None }] },
                MassSpec::Disk { mass: 1.0, radius: -2.0, at: None },
                MassSpec::Ring { mass: f64::NAN, radius: 1.0, at: Some([0.0, f64::INFINITY]) },
                MassSpec::Composite { parts: vec![] },
                MassSpec::Composite { parts: vec![MassSpec::Inertia { mass: 0.0, inertia: 1.0, at: None }] },
                MassSpec::HalfPipe { mass: -1.0, radius: 1.0, axis: [0.0, 0.0], toward: [0.0, 0.0], angle: Some(7.0) },
            ],
        };
        let e = errs(&spec);
        let paths: Vec<&str> = e.iter().map(|(p, _)| p.as_str()).collect();
        assert_eq!(
            paths,
            [
                "parts[0].parts[1].length",
                "parts[1].radius",
                "parts[2].mass",
                "parts[2].at",
                "parts[3].parts",
                "parts[4]",
                "parts[5].mass",
                "parts[5].toward",
                "parts[5].angle",
            ],
            "{e:?}"
        );
        assert!(e[1].1.contains("negative"), "{e:?}");
        assert!(e[5].1.contains("no mass"), "{e:?}");
        // A leaf at the top reports its own field.
        assert_eq!(
            errs(&MassSpec::Sphere { mass: -1.0, radius: 1.0, at: None }),
            [("mass".to_string(), "the mass must not be negative (found -1)".to_string())]
        );
        // A bad unit factor.
        assert_eq!(evaluate(&point(1.0, 0.0, 0.0), 0.0).map_err(|e| e[0].0.clone()), Err(String::new()));
    }

    #[test]
    fn depth_limit() {
        let nest = |levels: usize| {
            let mut s = point(1.0, 0.0, 0.0);
            for _ in 0..levels {
                s = MassSpec::Composite { parts: vec![s] };
            }
            s
        };
        assert_close(ok(&nest(MAX_DEPTH)).mass, 1.0);
        let e = errs(&nest(MAX_DEPTH + 1));
        assert_eq!(e.len(), 1, "{e:?}");
        assert_eq!(e[0].0, ["parts[0]"; MAX_DEPTH].join("."));
    }

    #[test]
    fn part_limit() {
        let many = |n: usize| MassSpec::Composite { parts: (0..n).map(|i| point(1.0, i as f64, 0.0)).collect() };
        assert_close(ok(&many(MAX_PARTS)).mass, MAX_PARTS as f64);
        let e = errs(&many(MAX_PARTS + 1));
        assert_eq!(e.len(), 1, "{e:?}");
        assert_eq!(e[0].0, format!("parts[{MAX_PARTS}]"));
        // Counted over the whole tree: 2 composites of 128 points each plus themselves.
        let half = MassSpec::Composite { parts: (0..MAX_PARTS / 2).map(|_| point(1.0, 0.0, 0.0)).collect() };
        let e = errs(&MassSpec::Composite { parts: vec![half.clone(), half] });
        assert_eq!(e.len(), 1, "{e:?}");
    }

    #[test]
    fn json_of_every_variant() {
        let examples = [
            r#"{"type": "rod", "mass": 2, "length": 3, "at": [1, 0]}"#,
            r#"{"type": "plate", "mass": 3, "width": 0.4, "height": 0.3}"#,
            r#"{"type": "prism", "mass": 3, "width": 0.4, "height": 0.3, "depth": 0.1, "at": [0, 0]}"#,
            r#"{"type": "disk", "mass": 2, "radius": 0.5}"#,
            r#"{"type": "ring", "mass": 2, "radius": 0.5}"#,
            r#"{"type": "cylinder", "mass": 2, "radius": 0.5}"#,
            r#"{"type": "cylinder_transverse", "mass": 12, "radius": 1, "length": 2}"#,
            r#"{"type": "cone", "mass": 10, "radius": 1}"#,
            r#"{"type": "sphere", "mass": 5, "radius": 1}"#,
            r#"{"type": "spherical_shell", "mass": 3, "radius": 1}"#,
            r#"{"type": "half_pipe", "mass": 1, "radius": 1, "axis": [0, 0], "toward": [0, -1]}"#,
            r#"{"type": "half_pipe", "mass": 1, "radius": 1, "axis": [0, 0], "toward": [0, -1], "angle": 1.5}"#,
            r#"{"type": "point", "mass": 1, "at": [0.2, 0]}"#,
            r#"{"type": "gyration", "mass": 4, "k": 0.5}"#,
            r#"{"type": "inertia", "mass": 4, "inertia": 0.7}"#,
            r#"{"type": "composite", "parts": [{"type": "point", "mass": 1, "at": [0, 0]}, {"type": "composite", "parts": [{"type": "rod", "mass": 1, "length": 1, "at": [1, 0]}]}]}"#,
        ];
        for text in examples {
            let spec = parse(text);
            assert!(evaluate(&spec, 1.0).is_ok(), "{text}");
            // Round trip.
            let back: MassSpec = match serde_json::to_string(&spec).map(|t| serde_json::from_str(&t)) {
                Ok(Ok(s)) => s,
                other => panic!("{text}: {other:?}"),
            };
            assert_eq!(back, spec);
        }
        assert_eq!(parse(examples[0]), MassSpec::Rod { mass: 2.0, length: 3.0, at: Some([1.0, 0.0]) });
        // Unknown fields and a wrong `at` are refused.
        assert!(serde_json::from_str::<MassSpec>(r#"{"type": "disk", "mass": 1, "radius": 1, "colour": "red"}"#).is_err());
        assert!(serde_json::from_str::<MassSpec>(r#"{"type": "half_pipe", "mass": 1, "radius": 1, "axis": [0, 0], "toward": [0, 1], "at": [0, 0]}"#).is_err());
        // The schema lists every variant.
        let schema = serde_json::to_string(&schemars::schema_for!(MassSpec)).unwrap_or_default();
        for t in [
            "rod",
            "plate",
            "prism",
            "disk",
            "ring",
            "cylinder",
            "cylinder_transverse",
            "cone",
            "sphere",
            "spherical_shell",
            "half_pipe",
            "point",
            "gyration",
            "inertia",
            "composite",
        ] {
            assert!(schema.contains(&format!("\"{t}\"")), "{t}");
        }
    }
}
