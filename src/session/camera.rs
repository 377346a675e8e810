//! The camera: zoom about a point, pan, follow the formation, fit the world. The view is
//! the world fitted to the canvas, `zoom` times closer, centred on `center` (or on the formation's
//! middle while following). Every pointer edit maps pixels through the same view, so it hits in
//! world coordinates at any zoom; the drawing is vector, so it stays crisp.

use super::Session;
use crate::geometry::Vec2;
use crate::scene::View;

/// Closest and farthest zoom.
pub const ZOOM_RANGE: (f64, f64) = (1.0, 64.0);

/// Where the camera looks.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Times closer than the fitted world (1: the whole world).
    pub zoom: f64,
    /// The world point at the canvas's centre, m.
    pub center: Vec2,
    /// Centre on the formation every frame.
    pub follow: bool,
}

impl Session {
    /// The fitted view zoomed and centred by the camera.
    pub(super) fn camera_view(&self, fit: View) -> View {
        let Some(c) = self.camera else {
            return fit;
        };
        let center = if c.follow {
            self.world.leader_key()
        } else {
            c.center
        };
        let scale = fit.scale * c.zoom;
        View {
            bounds: fit.bounds,
            scale,
            ox: self.width / 2.0 - (center.x - fit.bounds.min.x) * scale,
            oy: self.height / 2.0 - (fit.bounds.max.y - center.y) * scale,
        }
    }

    fn camera_or_fit(&self) -> Camera {
        self.camera.unwrap_or(Camera {
            zoom: 1.0,
            center: {
                let b = self.world.bounds();
                (b.min + b.max) * 0.5
            },
            follow: false,
        })
    }

    fn set_camera(&mut self, c: Camera) {
        let zoom = c.zoom.clamp(ZOOM_RANGE.0, ZOOM_RANGE.1);
        let b = self.world.bounds();
        let center = Vec2::new(
            c.center.x.clamp(b.min.x, b.max.x),
            c.center.y.clamp(b.min.y, b.max.y),
        );
        self.camera = Some(Camera { zoom, center, ..c });
        self.field_version += 1;
    }

    /// Zooms by `factor` keeping the world point under canvas pixel `px` where it is.
    pub fn zoom_at(&mut self, px: Vec2, factor: f64) {
        if !(factor.is_finite() && factor > 0.0 && px.is_finite()) {
            return;
        }
        let before = self.view();
        let at = before.world(px);
        let mut c = self.camera_or_fit();
        c.zoom = (c.zoom * factor).clamp(ZOOM_RANGE.0, ZOOM_RANGE.1);
        // The centre that puts `at` back under `px` at the new scale.
        let scale = before.scale / self.camera_or_fit().zoom * c.zoom;
        let mid = Vec2::new(self.width / 2.0, self.height / 2.0);
        let d = px - mid;
        c.center = at - Vec2::new(d.x, -d.y) / scale;
        c.follow = false;
        self.set_camera(c);
    }

    /// Moves the view by `(dx, dy)` canvas pixels (the world follows the pointer).
    pub fn pan(&mut self, dx: f64, dy: f64) {
        if !(dx.is_finite() && dy.is_finite()) {
            return;
        }
        let scale = self.view().scale;
        let mut c = self.camera_or_fit();
        if c.follow {
            c.center = self.world.leader_key();
            c.follow = false;
        }
        c.center -= Vec2::new(dx, -dy) / scale;
        self.set_camera(c);
    }

    /// Follows the formation (or stops following, where it is).
    pub fn set_follow(&mut self, on: bool) {
        let mut c = self.camera_or_fit();
        if !on && c.follow {
            c.center = self.world.leader_key();
        }
        c.follow = on;
        if on && c.zoom < 4.0 {
            c.zoom = 4.0;
        }
        self.set_camera(c);
    }

    /// The whole world again.
    pub fn fit_world(&mut self) {
        self.camera = None;
        self.field_version += 1;
    }

    /// The camera's zoom (1: the world fitted).
    pub fn zoom(&self) -> f64 {
        self.camera.map_or(1.0, |c| c.zoom)
    }

    /// Whether the camera follows the formation.
    pub fn following(&self) -> bool {
        self.camera.is_some_and(|c| c.follow)
    }
}
