//! The camera of a widget: the world box it fits (the mechanism over its motion) and the
//! user's zoom and pan on top of the fit. Plain Rust, tested natively; the widget asks it
//! for the [`View`] of each frame and moves it on wheel, pinch, drag and keys.

use crate::tess::View;

/// The user zoom's range (× the fitted scale).
pub const ZOOM: (f64, f64) = (0.05, 200.0);

/// Margin of the fitted view, as a fraction of the canvas.
const MARGIN: f64 = 0.12;

/// What the widget looks at.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// The world box fitted into the canvas (lower-left, upper-right corners, m).
    pub world: ([f64; 2], [f64; 2]),
    /// User zoom, × the fitted scale, within [`ZOOM`].
    pub zoom: f64,
    /// User pan: the world offset of the view's centre from the fitted centre, m.
    pub pan: [f64; 2],
}

impl Default for Camera {
    fn default() -> Self {
        Camera { world: ([-1.0, -1.0], [1.0, 1.0]), zoom: 1.0, pan: [0.0, 0.0] }
    }
}

impl Camera {
    /// The view of a canvas of `css` pixels at `dpr` device pixels per CSS pixel.
    pub fn view(&self, css: [f64; 2], dpr: f64) -> View {
        let mut v = View::fit(self.world.0, self.world.1, css, dpr, MARGIN);
        v.scale *= self.zoom;
        v.center = [v.center[0] + self.pan[0], v.center[1] + self.pan[1]];
        v
    }

    /// Back to the fit (no user zoom or pan).
    pub fn refit(&mut self) {
        self.zoom = 1.0;
        self.pan = [0.0, 0.0];
    }

    /// Sets zoom (clamped to [`ZOOM`]) and pan.
    pub fn set(&mut self, zoom: f64, pan: [f64; 2]) {
        self.zoom = zoom.clamp(ZOOM.0, ZOOM.1);
        self.pan = pan;
    }

    /// Zooms by `factor` (the result clamped to [`ZOOM`]) keeping the world point under CSS
    /// point `c` of view `v` (this camera's current view) where it is on the canvas.
    pub fn zoom_at(&mut self, v: &View, c: [f64; 2], factor: f64) {
        let before = v.to_world(c);
        let zoom = (self.zoom * factor).clamp(ZOOM.0, ZOOM.1);
        let mut nv = *v;
        nv.scale = v.scale / self.zoom * zoom;
        let after = nv.to_world(c);
        self.zoom = zoom;
        self.pan = [self.pan[0] + before[0] - after[0], self.pan[1] + before[1] - after[1]];
    }

    /// Pans so that the view's centre, which was `center` when a drag started, follows the
    /// pointer's move of (`dx`, `dy`) CSS px (y down) in view `v`.
    pub fn pan_by(&mut self, v: &View, center: [f64; 2], dx: f64, dy: f64) {
        let fit = self.view(v.css, v.dpr);
        let base = [fit.center[0] - self.pan[0], fit.center[1] - self.pan[1]];
        let want = [center[0] - dx / v.scale, center[1] + dy / v.scale];
        self.pan = [want[0] - base[0], want[1] - base[1]];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cam() -> Camera {
        Camera { world: ([0.0, 0.0], [2.0, 1.0]), ..Camera::default() }
    }

    #[test]
    fn zooming_keeps_the_point_under_the_pointer() {
        let mut c = cam();
        let css = [400.0, 300.0];
        for (at, f) in [([100.0, 80.0], 2.0), ([390.0, 10.0], 0.3), ([200.0, 150.0], 1.7)] {
            let v = c.view(css, 2.0);
            let w = v.to_world(at);
            c.zoom_at(&v, at, f);
            let after = c.view(css, 2.0).to_css(w);
            assert!((after[0] - at[0]).abs() < 1e-9 && (after[1] - at[1]).abs() < 1e-9, "{after:?} vs {at:?}");
        }
        c.zoom_at(&c.view(css, 1.0), [0.0, 0.0], 1e9);
        assert_eq!(c.zoom, ZOOM.1);
        c.refit();
        assert_eq!(c.view(css, 1.0), cam().view(css, 1.0));
    }

    #[test]
    fn panning_moves_the_world_with_the_pointer() {
        let mut c = cam();
        let css = [400.0, 300.0];
        let v = c.view(css, 1.0);
        let grabbed = v.to_world([120.0, 90.0]);
        c.pan_by(&v, v.center, 30.0, -20.0);
        let now = c.view(css, 1.0).to_css(grabbed);
        assert!((now[0] - 150.0).abs() < 1e-9 && (now[1] - 70.0).abs() < 1e-9, "{now:?}");
    }
}
