//! What a body looks like: the drawable shapes of the model, in body coordinates.
//! The renderer (in `rbkin-web`) reads them through the draw list; the core only stores them.

use crate::math::Vec2;

/// A drawable shape, body coordinates, metres.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// A bar (or bent bar) through the points, in order.
    Bar { points: Vec<Vec2> },
    /// A disk (filled circle).
    Disk { center: Vec2, radius: f64 },
    /// A wheel: a rim with spokes.
    Wheel { center: Vec2, radius: f64, spokes: u32 },
    /// A plate: a filled polygon.
    Plate { vertices: Vec<Vec2> },
    /// A slider block: a rectangle centred on a point, turned by `angle` in the body.
    Block { center: Vec2, width: f64, height: f64, angle: f64 },
}
