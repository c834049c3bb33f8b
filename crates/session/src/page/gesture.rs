//! Mouse, touch and keys on the 3D view, as moves of its camera: drag to orbit, shift-, right-
//! or two-finger drag to pan, wheel or pinch to zoom, arrows, + and − on the focused view; and
//! which press is a click on a leg (a mouse's or pen's click, a finger's long press).

/// A finger must rest this long on a leg to hold it, ms (a tap only turns the view).
pub const LONG_PRESS_MS: f64 = 500.0;
/// Pixels a press may wander and still be a click: a finger wobbles more than a mouse.
const STILL_MOUSE: f32 = 4.0;
const STILL_TOUCH: f32 = 10.0;
/// Pixels one arrow key turns or pans the view.
const KEY_STEP: f32 = 12.0;
/// Zoom factor of one + key (− undoes it).
const KEY_ZOOM: f32 = 0.9;

/// A move of the camera, in CSS pixels of the view (zoom: a distance factor).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CameraMove {
    Orbit(f32, f32),
    Pan(f32, f32),
    Zoom(f32),
}

/// The pointers pressed on the view.
#[derive(Clone, Debug, Default)]
pub struct Gesture {
    pointers: Vec<(i32, f32, f32)>,
    moved: f32,
    spread: Option<f32>,
    /// When the last pointer went down, ms.
    down_at: f64,
}

impl Gesture {
    /// Pointer `id` went down at (x, y) at time `t` ms.
    pub fn down(&mut self, id: i32, x: f32, y: f32, t: f64) {
        self.pointers.push((id, x, y));
        self.moved = 0.0;
        self.spread = None;
        self.down_at = t;
    }

    /// Pointer `id` moved to (x, y); `pan` if shift or the right button is held. The camera's
    /// moves: one pointer orbits (or pans), two pan by half their motion and zoom by their
    /// spread.
    pub fn moved(&mut self, id: i32, x: f32, y: f32, pan: bool) -> Vec<CameraMove> {
        let Some(k) = self.pointers.iter().position(|p| p.0 == id) else {
            return Vec::new();
        };
        let (dx, dy) = (x - self.pointers[k].1, y - self.pointers[k].2);
        self.pointers[k] = (id, x, y);
        self.moved += dx.abs() + dy.abs();
        if self.pointers.len() >= 2 {
            let (p, q) = (self.pointers[0], self.pointers[1]);
            let spread = ((p.1 - q.1).powi(2) + (p.2 - q.2).powi(2)).sqrt();
            let zoom = self
                .spread
                .map(|old| CameraMove::Zoom(old / spread.max(1.0)));
            self.spread = Some(spread);
            zoom.into_iter()
                .chain([CameraMove::Pan(dx / 2.0, dy / 2.0)])
                .collect()
        } else if pan {
            vec![CameraMove::Pan(dx, dy)]
        } else {
            vec![CameraMove::Orbit(dx, dy)]
        }
    }

    /// Pointer `id` (a finger if `touch`) went up (`released`) or was cancelled at time `t` ms:
    /// true if that was a click on the view, which holds the leg under it.
    pub fn up(&mut self, id: i32, touch: bool, t: f64, released: bool) -> bool {
        let still = self.moved < if touch { STILL_TOUCH } else { STILL_MOUSE };
        let click = released && self.pointers.len() == 1 && still && holds(touch, t - self.down_at);
        self.pointers.retain(|p| p.0 != id);
        click
    }
}

/// Whether a still press lasting `pressed_ms` holds the leg under it: a click of a mouse or pen,
/// a long press of a finger.
pub fn holds(touch: bool, pressed_ms: f64) -> bool {
    !touch || pressed_ms >= LONG_PRESS_MS
}

/// The zoom of a wheel turned by `delta_y` pixels.
pub fn wheel(delta_y: f64) -> CameraMove {
    CameraMove::Zoom((delta_y as f32 * 0.001).exp())
}

/// The camera's move for a key pressed on the focused view: arrows turn it (with shift: pan
/// it), + and − zoom.
pub fn view_key(key: &str, shift: bool) -> Option<CameraMove> {
    let (dx, dy) = match key {
        "ArrowLeft" => (-KEY_STEP, 0.0),
        "ArrowRight" => (KEY_STEP, 0.0),
        "ArrowUp" => (0.0, -KEY_STEP),
        "ArrowDown" => (0.0, KEY_STEP),
        "+" | "=" => return Some(CameraMove::Zoom(KEY_ZOOM)),
        "-" | "_" => return Some(CameraMove::Zoom(1.0 / KEY_ZOOM)),
        _ => return None,
    };
    Some(if shift {
        CameraMove::Pan(dx, dy)
    } else {
        CameraMove::Orbit(dx, dy)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_click_is_a_still_press_a_finger_s_a_long_one() {
        let mut g = Gesture::default();
        g.down(1, 10.0, 10.0, 0.0);
        assert!(g.up(1, false, 50.0, true), "a mouse click");
        g.down(1, 10.0, 10.0, 0.0);
        assert!(!g.up(1, true, 200.0, true), "a tap only turns the view");
        g.down(1, 10.0, 10.0, 0.0);
        assert!(g.up(1, true, 600.0, true), "a long press holds");
        g.down(1, 10.0, 10.0, 0.0);
        assert_eq!(
            g.moved(1, 20.0, 10.0, false),
            vec![CameraMove::Orbit(10.0, 0.0)]
        );
        assert!(!g.up(1, false, 50.0, true), "a drag is no click");
        g.down(1, 10.0, 10.0, 0.0);
        assert!(
            !g.up(1, false, 50.0, false),
            "a cancelled press is no click"
        );
    }

    #[test]
    fn two_fingers_pan_and_pinch_to_zoom() {
        let mut g = Gesture::default();
        g.down(1, 0.0, 0.0, 0.0);
        g.down(2, 100.0, 0.0, 0.0);
        assert_eq!(
            g.moved(2, 100.0, 0.0, false),
            vec![CameraMove::Pan(0.0, 0.0)]
        );
        let moves = g.moved(2, 200.0, 0.0, false);
        assert_eq!(
            moves,
            vec![CameraMove::Zoom(0.5), CameraMove::Pan(50.0, 0.0)]
        );
        assert!(!g.up(2, true, 900.0, true), "two fingers are no click");
        assert_eq!(g.moved(1, 0.0, 4.0, true), vec![CameraMove::Pan(0.0, 4.0)]);
    }

    #[test]
    fn keys_turn_pan_and_zoom_the_view() {
        assert_eq!(
            view_key("ArrowLeft", false),
            Some(CameraMove::Orbit(-12.0, 0.0))
        );
        assert_eq!(
            view_key("ArrowDown", true),
            Some(CameraMove::Pan(0.0, 12.0))
        );
        assert_eq!(view_key("+", false), Some(CameraMove::Zoom(0.9)));
        assert_eq!(view_key("x", false), None);
        assert!(matches!(wheel(100.0), CameraMove::Zoom(z) if z > 1.0));
    }
}
