//! Line plots as scenes (the paper's Figs. 4 and 5, the page's live error plot): axes with "nice"
//! ticks, units in the labels, a legend, optional reference lines.

use crate::geometry::Vec2;
use crate::scene::{palette, text_width, Anchor, Color, Layer, Prim, Scene, Style};

/// One curve.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// Colour.
    pub color: Color,
    /// `(x, y)` points in data units.
    pub points: Vec<(f64, f64)>,
    /// Drawn dashed (a second run's curves beside the first's, in Compare).
    pub dashed: bool,
}

/// What the plot shows around its curves.
#[derive(Clone, Debug, PartialEq)]
pub struct PlotSpec {
    /// Title above the plot.
    pub title: String,
    /// x-axis label with unit.
    pub x_label: String,
    /// y-axis label with unit.
    pub y_label: String,
    /// Size, px.
    pub width: f64,
    /// Size, px.
    pub height: f64,
    /// Fixed y range; `None` fits the data (from 0).
    pub y_range: Option<(f64, f64)>,
    /// Horizontal reference lines `(y, label)`.
    pub references: Vec<(f64, String)>,
}

/// About `target` round tick values covering `[lo, hi]`.
pub fn nice_ticks(lo: f64, hi: f64, target: usize) -> Vec<f64> {
    if !(lo.is_finite() && hi.is_finite()) || hi <= lo {
        return vec![lo];
    }
    let raw = (hi - lo) / target.max(1) as f64;
    let mag = libm::pow(10.0, libm::floor(libm::log10(raw)));
    let step = [1.0, 2.0, 2.5, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag);
    let first = libm::ceil(lo / step - 1e-9) * step;
    let mut v = Vec::new();
    let mut t = first;
    while t <= hi + step * 1e-9 && v.len() < 50 {
        v.push(if t.abs() < step * 1e-9 { 0.0 } else { t });
        t += step;
    }
    v
}

fn fmt_tick(v: f64) -> String {
    if v == libm::round(v) && v.abs() < 1e7 {
        format!("{v:.0}")
    } else if v.abs() >= 0.1 {
        format!("{v:.1}")
    } else {
        format!("{v:.2}")
    }
}

/// Where a plot's parts go: the plotting area and each legend entry's place.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// The plotting area's left edge, px.
    pub left: f64,
    /// Its top edge, px.
    pub top: f64,
    /// Its width, px.
    pub width: f64,
    /// Its height, px.
    pub height: f64,
    /// Each legend entry's start (its line's left end, on the text's middle), in series order.
    pub legend: Vec<Vec2>,
}

/// Margins around the plotting area, px: left (tick labels), right, bottom (tick labels and the
/// x-axis name).
const MARGIN: (f64, f64, f64) = (56.0, 12.0, 40.0);
/// A legend or title row, px.
const ROW: f64 = 16.0;

/// The layout of a plot: the title left on the top row, the legend after it in rows as wide as the
/// plot, the plotting area below (so the legend never covers a curve and costs a row, not a band
/// per four curves).
pub fn frame(spec: &PlotSpec, labels: &[&str]) -> Frame {
    let (left, right, bottom) = MARGIN;
    let x_end = spec.width - right;
    let mut x = left + text_width(&spec.title, 14.0) + 16.0;
    let mut row = 0.0;
    let mut legend = Vec::with_capacity(labels.len());
    for l in labels {
        let w = 28.0 + text_width(l, 11.0) + 14.0;
        if x + w > x_end && x > left {
            row += 1.0;
            x = left;
        }
        legend.push(Vec2::new(x, 16.0 + row * ROW));
        x += w;
    }
    let top = 28.0 + row * ROW;
    Frame {
        left,
        top,
        width: (spec.width - left - right).max(1.0),
        height: (spec.height - top - bottom).max(1.0),
        legend,
    }
}

fn dash(s: Style, dashed: bool) -> Style {
    if dashed {
        s.dashed(6.0, 4.0)
    } else {
        s
    }
}

/// A line plot of `series` as a scene.
pub fn line_plot(spec: &PlotSpec, series: &[Series]) -> Scene {
    let mut s = Scene::new(spec.width, spec.height);
    let labels: Vec<&str> = series.iter().map(|se| se.label.as_str()).collect();
    let f = frame(spec, &labels);
    let (left, top, pw, ph) = (f.left, f.top, f.width, f.height);
    let mut x_max: f64 = 1.0;
    let mut y_max: f64 = 0.0;
    let mut x_min = f64::INFINITY;
    for se in series {
        for &(x, y) in &se.points {
            if x.is_finite() && y.is_finite() {
                x_max = x_max.max(x);
                x_min = x_min.min(x);
                y_max = y_max.max(y);
            }
        }
    }
    let x_min = if x_min.is_finite() {
        x_min.min(0.0)
    } else {
        0.0
    };
    let (y_lo, y_hi) = spec
        .y_range
        .unwrap_or((0.0, if y_max > 0.0 { y_max * 1.05 } else { 1.0 }));
    let xs = |x: f64| left + (x - x_min) / (x_max - x_min).max(1e-12) * pw;
    let ys = |y: f64| top + ph - (y.clamp(y_lo, y_hi) - y_lo) / (y_hi - y_lo).max(1e-12) * ph;
    // Grid and ticks.
    let mut grid = Vec::new();
    let mut ticks = Vec::new();
    for t in nice_ticks(x_min, x_max, 8) {
        let x = xs(t);
        grid.extend([Vec2::new(x, top), Vec2::new(x, top + ph)]);
        ticks.extend([Vec2::new(x, top + ph), Vec2::new(x, top + ph + 5.0)]);
        s.text(
            Vec2::new(x, top + ph + 16.0),
            fmt_tick(t),
            11.0,
            Anchor::Middle,
        );
    }
    for t in nice_ticks(y_lo, y_hi, 6) {
        let y = ys(t);
        grid.extend([Vec2::new(left, y), Vec2::new(left + pw, y)]);
        ticks.extend([Vec2::new(left - 5.0, y), Vec2::new(left, y)]);
        s.text(
            Vec2::new(left - 8.0, y + 4.0),
            fmt_tick(t),
            11.0,
            Anchor::End,
        );
    }
    s.push(
        Layer::Background,
        Prim::Segments { points: grid },
        Style::stroke(palette::GRID, 1.0),
    );
    s.push(
        Layer::Overlay,
        Prim::Segments { points: ticks },
        Style::stroke(palette::INK, 1.0),
    );
    s.push(
        Layer::Overlay,
        Prim::Path {
            points: vec![
                Vec2::new(left, top),
                Vec2::new(left, top + ph),
                Vec2::new(left + pw, top + ph),
            ],
            closed: false,
        },
        Style::stroke(palette::INK, 1.2),
    );
    for (y, label) in &spec.references {
        if *y >= y_lo && *y <= y_hi {
            let yy = ys(*y);
            s.push(
                Layer::Paths,
                Prim::Segments {
                    points: vec![Vec2::new(left, yy), Vec2::new(left + pw, yy)],
                },
                Style::stroke(palette::GOAL, 1.0).dashed(4.0, 3.0),
            );
            s.text(
                Vec2::new(left + pw - 4.0, yy - 4.0),
                label.clone(),
                10.0,
                Anchor::End,
            );
        }
    }
    // About two points per pixel of width is all a line can show.
    let max_points = (2.0 * pw).max(16.0) as usize;
    for se in series {
        let stride = se.points.len().div_ceil(max_points).max(1);
        let pts: Vec<Vec2> = se
            .points
            .iter()
            .step_by(stride)
            .chain(se.points.last().filter(|_| stride > 1))
            .filter(|(x, y)| x.is_finite() && y.is_finite())
            .map(|&(x, y)| Vec2::new(xs(x), ys(y)))
            .collect();
        if pts.len() > 1 {
            s.push(
                Layer::Formation,
                Prim::Path {
                    points: pts,
                    closed: false,
                },
                dash(Style::stroke(se.color, 1.8), se.dashed),
            );
        }
    }
    s.text(
        Vec2::new(left, 20.0),
        spec.title.clone(),
        14.0,
        Anchor::Start,
    );
    s.text(
        Vec2::new(left + pw / 2.0, top + ph + 34.0),
        spec.x_label.clone(),
        12.0,
        Anchor::Middle,
    );
    s.vertical_text(Vec2::new(16.0, top + ph / 2.0), spec.y_label.clone(), 12.0);
    for (se, at) in series.iter().zip(&f.legend) {
        s.push(
            Layer::Labels,
            Prim::Segments {
                points: vec![*at, *at + Vec2::new(22.0, 0.0)],
            },
            dash(Style::stroke(se.color, 2.5), se.dashed),
        );
        s.text(
            *at + Vec2::new(28.0, 4.0),
            se.label.clone(),
            11.0,
            Anchor::Start,
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_plotting_area_keeps_most_of_the_canvas_and_the_legend_wraps() {
        let spec = PlotSpec {
            title: "Tracking error per AUV".into(),
            x_label: String::new(),
            y_label: String::new(),
            width: 985.0,
            height: 315.0,
            y_range: None,
            references: Vec::new(),
        };
        let labels: Vec<String> = (1..=8).map(|i| format!("AUV {i}")).collect();
        let labels: Vec<&str> = labels.iter().map(String::as_str).collect();
        let f = frame(&spec, &labels);
        assert!(
            f.width * f.height >= 0.7 * spec.width * spec.height,
            "{f:?}"
        );
        // Every entry inside the canvas, none overlapping the next on its row.
        for (k, (a, l)) in f.legend.iter().zip(&labels).enumerate() {
            assert!(
                a.x >= 0.0 && a.x + 28.0 + text_width(l, 11.0) <= spec.width,
                "{k}"
            );
            if let Some(b) = f.legend.get(k + 1).filter(|b| b.y == a.y) {
                assert!(b.x >= a.x + 28.0 + text_width(l, 11.0), "{k}");
            }
        }
        // A phone's plot wraps the legend onto rows above the area, and the area shrinks by them.
        let narrow = PlotSpec {
            width: 330.0,
            height: 200.0,
            ..spec
        };
        let g = frame(&narrow, &labels);
        assert!(g.legend.last().unwrap().y > g.legend[0].y);
        assert!(g.top > f.top && g.legend.iter().all(|a| a.y < g.top));
    }

    #[test]
    fn ticks_are_round_and_cover_the_range() {
        assert_eq!(
            nice_ticks(0.0, 10.0, 5),
            vec![0.0, 2.0, 4.0, 6.0, 8.0, 10.0]
        );
        let t = nice_ticks(0.0, 873.0, 8);
        assert_eq!(t[0], 0.0);
        assert!(*t.last().unwrap() <= 873.0 && *t.last().unwrap() >= 700.0);
        assert_eq!(nice_ticks(5.0, 5.0, 4), vec![5.0]);
    }
}
