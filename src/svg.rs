//! The SVG backend: a [`Scene`] as a standalone SVG document (the CLI's figures, the page's export).

use crate::geometry::Planar;
use crate::geometry::Vec2;
use crate::scene::{Anchor, Prim, Scene, Style};
use std::fmt::Write;

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn style_attrs(st: &Style) -> String {
    let mut a = String::new();
    match st.fill {
        Some(c) => {
            let _ = write!(a, " fill=\"{}\"", c.css());
        }
        None => a.push_str(" fill=\"none\""),
    }
    if let Some(c) = st.stroke {
        let _ = write!(
            a,
            " stroke=\"{}\" stroke-width=\"{:.2}\"",
            c.css(),
            st.width
        );
        a.push_str(" stroke-linejoin=\"round\" stroke-linecap=\"round\"");
    }
    if let Some((on, off)) = st.dash {
        let _ = write!(a, " stroke-dasharray=\"{on:.1} {off:.1}\"");
    }
    a
}

fn pts(points: &[Vec2]) -> String {
    let mut s = String::with_capacity(points.len() * 14);
    for p in points {
        let _ = write!(s, "{:.2},{:.2} ", p.x, p.y);
    }
    s.trim_end().to_string()
}

/// The scene as an SVG document.
pub fn to_svg(scene: &Scene) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w:.0}\" height=\"{h:.0}\" viewBox=\"0 0 {w:.0} {h:.0}\" font-family=\"Helvetica, Arial, sans-serif\">",
        w = scene.width,
        h = scene.height
    );
    if let Some(bg) = scene.background {
        let _ = writeln!(
            out,
            "<rect width=\"100%\" height=\"100%\" fill=\"{}\"/>",
            bg.css()
        );
    }
    if let Some([a, b]) = scene.clip {
        let _ = writeln!(
            out,
            "<defs><clipPath id=\"world\"><rect x=\"{:.2}\" y=\"{:.2}\" width=\"{:.2}\" height=\"{:.2}\"/></clipPath></defs>",
            a.x,
            a.y,
            b.x - a.x,
            b.y - a.y
        );
    }
    let mut clipped = false;
    for item in scene.ordered() {
        if scene.clip.is_some() && item.layer.clipped() != clipped {
            out.push_str(if clipped {
                "</g>\n"
            } else {
                "<g clip-path=\"url(#world)\">\n"
            });
            clipped = !clipped;
        }
        let st = style_attrs(&item.style);
        match &item.prim {
            Prim::Circle { center, radius } => {
                let _ = writeln!(
                    out,
                    "<circle cx=\"{:.2}\" cy=\"{:.2}\" r=\"{:.2}\"{st}/>",
                    center.x, center.y, radius
                );
            }
            Prim::Discs { centers, radius } => {
                for c in centers {
                    let _ = writeln!(
                        out,
                        "<circle cx=\"{:.2}\" cy=\"{:.2}\" r=\"{:.2}\"{st}/>",
                        c.x, c.y, radius
                    );
                }
            }
            Prim::Path { points, closed } => {
                let tag = if *closed { "polygon" } else { "polyline" };
                let _ = writeln!(out, "<{tag} points=\"{}\"{st}/>", pts(points));
            }
            Prim::Segments { points } => {
                let mut d = String::new();
                for pair in points.chunks_exact(2) {
                    let _ = write!(
                        d,
                        "M{:.2},{:.2}L{:.2},{:.2}",
                        pair[0].x, pair[0].y, pair[1].x, pair[1].y
                    );
                }
                if !d.is_empty() {
                    let _ = writeln!(out, "<path d=\"{d}\"{st}/>");
                }
            }
            Prim::Raster {
                min,
                max,
                nx,
                ny,
                cells,
            } => {
                let (w, h) = ((max.x - min.x) / *nx as f64, (max.y - min.y) / *ny as f64);
                for (k, c) in cells.iter().enumerate().take(nx * ny) {
                    let (i, j) = (k % nx, k / nx);
                    let _ = writeln!(
                        out,
                        "<rect x=\"{:.2}\" y=\"{:.2}\" width=\"{:.2}\" height=\"{:.2}\" fill=\"{}\"/>",
                        min.x + i as f64 * w,
                        min.y + j as f64 * h,
                        // A hair of overlap hides the seams between cells.
                        w + 0.3,
                        h + 0.3,
                        c.css()
                    );
                }
            }
            Prim::Arrow { from, to } => {
                let (left, right) = arrow_head(*from, *to);
                let _ = writeln!(
                    out,
                    "<path d=\"M{:.2},{:.2}L{:.2},{:.2}M{:.2},{:.2}L{:.2},{:.2}L{:.2},{:.2}\"{st}/>",
                    from.x, from.y, to.x, to.y, left.x, left.y, to.x, to.y, right.x, right.y
                );
            }
            Prim::Text {
                at,
                text,
                size,
                anchor,
                vertical,
            } => {
                let anchor = match anchor {
                    Anchor::Start => "start",
                    Anchor::Middle => "middle",
                    Anchor::End => "end",
                };
                let rot = if *vertical {
                    format!(" transform=\"rotate(-90 {:.2} {:.2})\"", at.x, at.y)
                } else {
                    String::new()
                };
                let fill = item
                    .style
                    .fill
                    .map(|c| c.css())
                    .unwrap_or_else(|| "#222222".into());
                let _ = writeln!(
                    out,
                    "<text x=\"{:.2}\" y=\"{:.2}\" font-size=\"{size:.1}\" text-anchor=\"{anchor}\" fill=\"{fill}\"{rot}>{}</text>",
                    at.x,
                    at.y,
                    esc(text)
                );
            }
        }
    }
    if clipped {
        out.push_str("</g>\n");
    }
    out.push_str("</svg>\n");
    out
}

/// The two back corners of an arrow head at `to`.
pub fn arrow_head(from: Vec2, to: Vec2) -> (Vec2, Vec2) {
    let d = (to - from).unit_or_zero();
    let size = 8.0_f64.min((to - from).length() * 0.5).max(3.0);
    let back = to - d * size;
    (
        back + d.perp() * (size * 0.5),
        back - d.perp() * (size * 0.5),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{palette, Layer};

    #[test]
    fn text_is_escaped_and_layers_are_ordered() {
        let mut s = Scene::new(100.0, 50.0);
        s.text(Vec2::new(1.0, 2.0), "a < b & c", 10.0, Anchor::Start);
        s.push(
            Layer::Background,
            Prim::Circle {
                center: Vec2::new(5.0, 5.0),
                radius: 2.0,
            },
            Style::fill(palette::KEY),
        );
        let svg = to_svg(&s);
        assert!(svg.contains("a &lt; b &amp; c"));
        assert!(svg.find("<circle").unwrap() < svg.find("<text").unwrap());
    }

    #[test]
    fn the_world_layers_are_clipped_to_the_world_and_the_labels_are_not() {
        use crate::scene::world_scene;
        let w = crate::World::new(crate::preset("paper").unwrap()).unwrap();
        let svg = to_svg(&world_scene(&w, 800.0, 480.0, Default::default()));
        let open = svg
            .find("<g clip-path=\"url(#world)\">")
            .expect("a clipped group");
        let close = svg[open..].find("</g>").unwrap() + open;
        assert!(svg.contains("<clipPath id=\"world\"><rect"));
        // The obstacles (two polygons) are inside the group, the world's rectangle before it, the
        // labels after it.
        assert!(svg[open..close].matches("<polygon").count() >= 2);
        assert!(svg[..open].contains("<polygon"));
        let text = svg.rfind("<text").unwrap();
        assert!(text > close, "labels stay unclipped");
        // Without a clip, no group.
        let plain = to_svg(&Scene::new(10.0, 10.0));
        assert!(!plain.contains("clip-path"));
    }
}
