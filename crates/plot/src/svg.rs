//! A minimal SVG writer: a document, axes with ticks, polylines, rectangles and text. Numbers
//! are written with two decimals (path points with one), finer than a pixel at any sensible size.

use std::fmt::Write;

/// Colours of the six legs, L1 … R3: left legs warm, right legs cool, front dark to hind light.
pub const LEG_COLOURS: [&str; 6] = [
    "#b2182b", "#d6604d", "#f4a582", "#2166ac", "#4393c3", "#92c5de",
];

/// Colours of the seven rule paths, in the order of `PathId::ALL`: one hue per rule
/// (1 orange, 2 teal, 3 purple, 4 magenta), the contralateral path lighter. The 3D view uses
/// the same.
pub const RULE_COLOURS: carausius_sim::coordination::PerPath<&str> = [
    "#d95f02", "#fdb863", "#1b9e77", "#7fcdbb", "#7570b3", "#bcbddc", "#e7298a",
];

/// Plot margins, pixels.
#[derive(Clone, Copy, Debug)]
pub struct Margins {
    pub left: f64,
    pub right: f64,
    pub top: f64,
    pub bottom: f64,
}

pub const MARGINS: Margins = Margins {
    left: 56.0,
    right: 16.0,
    top: 28.0,
    bottom: 40.0,
};

/// A linear map from data to pixels.
#[derive(Clone, Copy, Debug)]
pub struct Scale {
    pub d0: f64,
    pub d1: f64,
    pub p0: f64,
    pub p1: f64,
}

impl Scale {
    pub fn new((d0, d1): (f64, f64), (p0, p1): (f64, f64)) -> Scale {
        let d1 = if (d1 - d0).abs() < 1e-12 {
            d0 + 1.0
        } else {
            d1
        };
        Scale { d0, d1, p0, p1 }
    }

    pub fn at(&self, d: f64) -> f64 {
        self.p0 + (d - self.d0) / (self.d1 - self.d0) * (self.p1 - self.p0)
    }

    /// About `n` round tick values within the domain.
    pub fn ticks(&self, n: usize) -> Vec<f64> {
        let (lo, hi) = (self.d0.min(self.d1), self.d0.max(self.d1));
        let raw = (hi - lo) / n.max(1) as f64;
        let mag = 10f64.powf(raw.log10().floor());
        let step = [1.0, 2.0, 2.5, 5.0, 10.0]
            .iter()
            .map(|m| m * mag)
            .find(|s| *s >= raw)
            .unwrap_or(10.0 * mag);
        let mut t = (lo / step).ceil() * step;
        let mut out = Vec::new();
        while t <= hi + step * 1e-9 {
            out.push(if t.abs() < step * 1e-9 { 0.0 } else { t });
            t += step;
        }
        out
    }
}

/// An SVG document being written.
pub struct Svg {
    pub width: f64,
    pub height: f64,
    body: String,
    /// The smallest font size of its text, px.
    smallest_font: f64,
}

/// The smallest text a figure shows on any screen, CSS px: each figure says in its root's
/// `min-width` how wide it must be drawn for that (a page scrolls it sideways rather than
/// shrink it further).
pub const MIN_TEXT_PX: f64 = 12.0;

/// Escapes text for SVG.
pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Formats a tick label without trailing zeros.
pub fn label(v: f64) -> String {
    let s = format!("{v:.2}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.into() }
}

impl Svg {
    pub fn new(width: f64, height: f64, title: &str) -> Svg {
        let mut body = String::new();
        let _ = write!(
            body,
            r#"<title>{}</title><rect class="ground" width="100%" height="100%" fill="white"/>"#,
            escape(title)
        );
        Svg {
            width,
            height,
            body,
            smallest_font: f64::INFINITY,
        }
    }

    pub fn raw(&mut self, s: &str) {
        self.body.push_str(s);
    }

    pub fn text(&mut self, x: f64, y: f64, anchor: &str, size: f64, s: &str) {
        self.smallest_font = self.smallest_font.min(size);
        let _ = write!(
            self.body,
            r#"<text x="{x:.2}" y="{y:.2}" text-anchor="{anchor}" font-size="{size}">{}</text>"#,
            escape(s)
        );
    }

    pub fn line(&mut self, x0: f64, y0: f64, x1: f64, y1: f64, style: &str) {
        let _ = write!(
            self.body,
            r#"<line x1="{x0:.2}" y1="{y0:.2}" x2="{x1:.2}" y2="{y1:.2}" {style}/>"#
        );
    }

    pub fn rect(&mut self, x: f64, y: f64, w: f64, h: f64, style: &str) {
        let _ = write!(
            self.body,
            r#"<rect x="{x:.2}" y="{y:.2}" width="{:.2}" height="{:.2}" {style}/>"#,
            w.max(0.0),
            h.max(0.0)
        );
    }

    pub fn circle(&mut self, x: f64, y: f64, r: f64, style: &str) {
        let _ = write!(
            self.body,
            r#"<circle cx="{x:.2}" cy="{y:.2}" r="{r}" {style}/>"#
        );
    }

    /// A polyline through finite points; a non-finite point breaks the line.
    pub fn polyline(&mut self, points: impl Iterator<Item = (f64, f64)>, style: &str) {
        let mut d = String::new();
        let mut pen_down = false;
        for (x, y) in points {
            if !(x.is_finite() && y.is_finite()) {
                pen_down = false;
                continue;
            }
            let _ = write!(d, "{}{x:.1},{y:.1}", if pen_down { 'L' } else { 'M' });
            pen_down = true;
        }
        if !d.is_empty() {
            let _ = write!(self.body, r#"<path d="{d}" fill="none" {style}/>"#);
        }
    }

    /// An x axis along the bottom of the plot area `y`, with ticks and a label.
    pub fn x_axis(&mut self, x: &Scale, y: f64, label_text: &str) {
        self.line(x.p0, y, x.p1, y, r#"stroke="black""#);
        for t in x.ticks(8) {
            let px = x.at(t);
            self.line(px, y, px, y + 4.0, r#"stroke="black""#);
            self.text(px, y + 16.0, "middle", MIN_TEXT_PX, &label(t));
        }
        self.text(0.5 * (x.p0 + x.p1), y + 32.0, "middle", 12.0, label_text);
    }

    /// A y axis along the left of the plot area `x`, with ticks and a label.
    pub fn y_axis(&mut self, y: &Scale, x: f64, label_text: &str) {
        self.line(x, y.p0, x, y.p1, r#"stroke="black""#);
        for t in y.ticks(5) {
            let py = y.at(t);
            self.line(x - 4.0, py, x, py, r#"stroke="black""#);
            self.text(x - 6.0, py + 4.0, "end", MIN_TEXT_PX, &label(t));
        }
        let cy = 0.5 * (y.p0 + y.p1);
        let _ = write!(
            self.body,
            r#"<text x="14" y="{cy:.2}" text-anchor="middle" font-size="12" transform="rotate(-90 14 {cy:.2})">{}</text>"#,
            escape(label_text)
        );
    }

    /// The width below which its smallest text would be drawn smaller than [`MIN_TEXT_PX`], px
    /// (its own width if it has no text, or none smaller). Text written with [`Svg::raw`] is not
    /// counted: the figures' raw text (rotated axis labels) is never their smallest.
    pub fn min_width(&self) -> f64 {
        if self.smallest_font.is_finite() && self.smallest_font > 0.0 {
            self.width * (MIN_TEXT_PX / self.smallest_font).max(1.0)
        } else {
            self.width
        }
    }

    /// The figure: an SVG document of its size, never drawn narrower than
    /// [`Svg::min_width`], on a white ground (`class="ground"`, which a page that gives the
    /// figure its own white ground may hide, so that a contrast checker sees the text on it).
    pub fn finish(self) -> String {
        format!(
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" style="min-width:{m:.0}px" font-family="Helvetica, Arial, sans-serif">{}</svg>
"#,
            self.body,
            w = self.width,
            h = self.height,
            m = self.min_width(),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_figure_says_how_narrow_it_may_be_drawn_for_its_smallest_text() {
        let mut svg = Svg::new(360.0, 200.0, "t");
        assert_eq!(svg.min_width(), 360.0);
        svg.text(0.0, 0.0, "start", 12.0, "a");
        assert_eq!(svg.min_width(), 360.0);
        svg.text(0.0, 0.0, "start", 9.0, "b");
        assert!((svg.min_width() - 480.0).abs() < 1e-9);
        let out = svg.finish();
        assert!(out.starts_with("<svg ") && out.contains(r#"style="min-width:480px""#));
        assert!(out.contains(r#"<rect class="ground""#));
    }

    #[test]
    fn ticks_are_round_and_inside() {
        let s = Scale::new((0.0, 7.3), (0.0, 100.0));
        let t = s.ticks(8);
        assert_eq!(t.first(), Some(&0.0));
        assert!(t.iter().all(|v| *v <= 7.3));
        assert_eq!(label(2.50), "2.5");
        assert_eq!(label(-0.0001), "0");
    }

    #[test]
    fn polyline_breaks_at_non_finite_points() {
        let mut s = Svg::new(10.0, 10.0, "t");
        s.polyline([(0.0, 0.0), (1.0, f64::NAN), (2.0, 2.0)].into_iter(), "");
        let out = s.finish();
        assert!(out.contains("M0.0,0.0M2.0,2.0"));
        assert!(!out.contains("NaN"));
    }
}
