//! The column of k lanes: the shape that passes a gap as wide as it allows (docs/METHOD.md §2).
//!
//! The leader leads alone at the origin; behind it come rows one spacing apart, each of k key points
//! one spacing apart across, centred on the leader's track (lane 0 on the left, +y). The last row,
//! if it is short, is centred too. One lane is the paper's line exactly: o_k = (−k·s, 0).
//!
//! How many lanes a gap takes: k lanes s apart with their hulls and the margin need
//! `(k − 1)·s + 2·r_auv + margin` of free width ([`needed_width`]); the column takes the most that
//! fit ([`lanes_for`]), never more than it has rows for (a column stays longer than it is wide).

use crate::geometry::Vec2;

/// Where slot `k ≥ 1` of a column of `lanes` sits: its row (1 = just behind the leader) and its
/// place across the row, with the row's length.
fn place(k: usize, n: usize, lanes: usize) -> (usize, usize, usize) {
    let row = (k - 1) / lanes + 1;
    let first = (row - 1) * lanes + 1;
    let in_row = lanes.min(n - first);
    (row, k - first, in_row)
}

/// The `n` offsets of a column of `lanes` at `spacing` into `out` (cleared first).
pub(super) fn offsets_into(n: usize, lanes: usize, spacing: f64, out: &mut Vec<Vec2>) {
    out.clear();
    let lanes = lanes.max(1);
    for k in 0..n {
        if k == 0 {
            out.push(Vec2::ZERO);
            continue;
        }
        let (row, lane, in_row) = place(k, n, lanes);
        let y = if in_row == 1 {
            0.0
        } else {
            ((in_row - 1) as f64 / 2.0 - lane as f64) * spacing
        };
        out.push(Vec2::new(-(row as f64) * spacing, y));
    }
}

/// The column's dashed lines: along each row, and from each key point to the nearest one of the row
/// ahead (the leader for the first row).
pub(super) fn edges(n: usize, lanes: usize) -> Vec<(usize, usize)> {
    let lanes = lanes.max(1);
    let mut offs = Vec::with_capacity(n);
    offsets_into(n, lanes, 1.0, &mut offs);
    let mut e = Vec::new();
    for k in 1..n {
        let (row, lane, _) = place(k, n, lanes);
        if lane > 0 {
            e.push((k - 1, k));
        }
        let ahead = if row == 1 {
            0
        } else {
            let first = (row - 2) * lanes + 1;
            (first..first + lanes)
                .min_by(|&a, &b| {
                    let d = |j: usize| (offs[j].y - offs[k].y).abs();
                    d(a).total_cmp(&d(b)).then(a.cmp(&b))
                })
                .unwrap_or(0)
        };
        e.push((ahead, k));
    }
    e
}

/// The free width a column of `lanes` needs: `(lanes − 1)·s + 2·r_auv + margin`, m.
pub fn needed_width(lanes: usize, spacing: f64, auv_radius: f64, margin: f64) -> f64 {
    lanes.saturating_sub(1) as f64 * spacing + 2.0 * auv_radius + margin
}

/// The most lanes of `n` key points that fit a free `width`: at least 1 (the line), at most as many
/// as leave the column at least as long as it is wide (⌊√(n − 1)⌋, so it has at least that many rows
/// behind the leader).
pub fn lanes_for(n: usize, width: f64, spacing: f64, auv_radius: f64, margin: f64) -> usize {
    let most = floor_sqrt(n.saturating_sub(1)).max(1);
    let mut k = 1;
    while k < most && needed_width(k + 1, spacing, auv_radius, margin) <= width {
        k += 1;
    }
    k
}

fn floor_sqrt(n: usize) -> usize {
    let mut c = 0;
    while (c + 1) * (c + 1) <= n {
        c += 1;
    }
    c
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_lane_is_the_line() {
        let mut o = Vec::new();
        offsets_into(7, 1, 4.0, &mut o);
        for (k, p) in o.iter().enumerate() {
            assert_eq!(*p, Vec2::new(-(k as f64) * 4.0, 0.0));
        }
        assert_eq!(edges(7, 1), (1..7).map(|k| (k - 1, k)).collect::<Vec<_>>());
    }

    #[test]
    fn rows_are_centred_and_a_spacing_apart() {
        let mut o = Vec::new();
        offsets_into(9, 3, 2.0, &mut o);
        assert_eq!(o[1], Vec2::new(-2.0, 2.0));
        assert_eq!(o[2], Vec2::new(-2.0, 0.0));
        assert_eq!(o[3], Vec2::new(-2.0, -2.0));
        // The short last row (slots 7 and 8) is centred.
        assert_eq!(o[7], Vec2::new(-6.0, 1.0));
        assert_eq!(o[8], Vec2::new(-6.0, -1.0));
    }

    #[test]
    fn lanes_fill_the_width_and_no_more() {
        // The paper's gap (5 m) at s = 4, r = 0.5, margin 1: one lane.
        assert_eq!(lanes_for(4, 5.0, 4.0, 0.5, 1.0), 1);
        for n in 2..200 {
            for w10 in 0..400 {
                let w = w10 as f64 / 10.0;
                let k = lanes_for(n, w, 3.0, 0.5, 1.0);
                assert!(k >= 1);
                assert!(
                    k == 1 || needed_width(k, 3.0, 0.5, 1.0) <= w,
                    "n {n} w {w} k {k}"
                );
                let rows = (n - 1).div_ceil(k);
                assert!(rows >= k || k == 1, "n {n} w {w}: {k} lanes, {rows} rows");
            }
        }
    }
}
