//! Filled shapes (docs/METHOD.md §2): past its outline's size a shape is the part of a hexagonal
//! lattice that its outline, grown about the leader, holds.
//!
//! The lattice has spacing 1 here (the caller scales by the spacing s): rows across the heading,
//! √3/2 apart, each row's sites 1 apart and shifted half a spacing from the row in front. A site is
//! `(r, l)`: row r behind the leader (x = −r·√3/2) and l half spacings to the left (y = l/2), r + l
//! even; the leader is the site (0, 0). Every neighbour of a site is exactly one spacing from it,
//! so a filled shape feels no separation force and its lattice edges make a rigid framework
//! (triangles).
//!
//! An outline is a union of convex pieces, each holding the origin on its boundary or inside, with
//! nothing ahead of the leader (x ≤ 0). Grown by λ about the origin, a piece takes in a point p at
//! the least λ with p ∈ λ·piece: for each edge with outward unit normal a at distance b from the
//! origin, λ ≥ a·p / b; an edge through the origin (b = 0) bounds a cone, whatever λ. The shape of n
//! points is the n sites taken in first as λ grows — ties go to the front rows, then to the middle —
//! numbered in slot order: front rows first, then from the middle outwards, left before right.
//! Slot 0 is always the leader.

use crate::geometry::Vec2;

/// Row spacing of the unit hexagonal lattice.
pub(super) const ROW: f64 = 0.866_025_403_784_438_6;

/// A lattice site: row `r` behind the leader, `l` half spacings to the left (r + l even).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub(super) struct Site {
    pub r: i64,
    pub l: i64,
}

impl Site {
    /// The site's offset at unit spacing.
    pub fn at(self) -> Vec2 {
        Vec2::new(-(self.r as f64) * ROW, self.l as f64 * 0.5)
    }

    /// The slot order: front rows first, then from the middle outwards, left before right.
    fn order(self) -> (i64, i64, i64) {
        (self.r, self.l.abs(), -self.l)
    }

    /// The site nearest to the unit-spacing point `p`.
    pub fn nearest(p: Vec2) -> Site {
        let r = (-p.x / ROW).round() as i64;
        let mut l = (2.0 * p.y).round() as i64;
        if (r + l).rem_euclid(2) != 0 {
            // Of the two sites of row r on either side, the nearer.
            l += if 2.0 * p.y > l as f64 { 1 } else { -1 };
        }
        Site { r, l }
    }
}

/// A convex piece of an outline: its vertices counter-clockwise (x ahead, y to the left), at unit
/// scale.
pub(super) type Piece = &'static [Vec2];

/// The scale at which the union of `pieces`, grown about the origin, takes in `p` (∞: never).
fn entry_scale(pieces: &[Piece], p: Vec2) -> f64 {
    pieces
        .iter()
        .map(|piece| piece_scale(piece, p))
        .fold(f64::INFINITY, f64::min)
}

fn piece_scale(piece: Piece, p: Vec2) -> f64 {
    let mut scale = 0.0_f64;
    for (i, &a) in piece.iter().enumerate() {
        let edge = piece[(i + 1) % piece.len()] - a;
        let normal = Vec2::new(edge.y, -edge.x) / edge.length();
        let (reach, along) = (normal.dot(a), normal.dot(p));
        if reach <= 1e-9 {
            // An edge through the origin: a cone that no growth widens.
            if along > 1e-9 {
                return f64::INFINITY;
            }
        } else {
            scale = scale.max(along / reach);
        }
    }
    scale
}

/// The `n` sites that the outline of `pieces` takes in first as it grows, in slot order.
pub(super) fn lattice_fill(pieces: &[Piece], n: usize) -> Vec<Site> {
    let corners = pieces.iter().flat_map(|p| p.iter().copied());
    let (lo, hi) = corners.fold((Vec2::ZERO, Vec2::ZERO), |(lo, hi), c| {
        (lo.min(c), hi.max(c))
    });
    let area: f64 = pieces.iter().map(|p| polygon_area(p)).sum();
    // The sum of the pieces' areas is at least their union's, so this first guess is low or right;
    // each round grows it until the outline holds n sites.
    let mut grown = (n as f64 * ROW / area.max(1e-9)).sqrt() + 2.0;
    loop {
        let rows = (grown * -lo.x / ROW).ceil() as i64 + 1;
        let (l_lo, l_hi) = (
            (2.0 * grown * lo.y).floor() as i64 - 1,
            (2.0 * grown * hi.y).ceil() as i64 + 1,
        );
        let mut taken: Vec<(i64, Site)> = Vec::new();
        for r in 0..=rows {
            for l in (l_lo..=l_hi).filter(|l| (r + l).rem_euclid(2) == 0) {
                let site = Site { r, l };
                let scale = entry_scale(pieces, site.at());
                if scale <= grown {
                    // Scales equal but for round-off are ties, settled by the slot order.
                    taken.push(((scale * 1e9).round() as i64, site));
                }
            }
        }
        if taken.len() >= n {
            taken.sort_unstable_by_key(|(scale, site)| (*scale, site.order()));
            let mut sites: Vec<Site> = taken.into_iter().take(n).map(|(_, s)| s).collect();
            sites.sort_unstable_by_key(|s| s.order());
            return sites;
        }
        grown *= 1.5;
    }
}

/// The area of a convex polygon given counter-clockwise.
fn polygon_area(p: &[Vec2]) -> f64 {
    let twice: f64 = (0..p.len())
        .map(|i| p[i].perp_dot(p[(i + 1) % p.len()]))
        .sum();
    0.5 * twice
}

/// The lattice's edges among `sites` (each pair of neighbours one spacing apart), as pairs of
/// their indices in `sites`, the smaller first, sorted.
pub(super) fn lattice_edges(sites: &[Site]) -> Vec<(usize, usize)> {
    let mut sorted: Vec<(Site, usize)> = sites.iter().copied().zip(0..).collect();
    sorted.sort_unstable();
    let find = |s: Site| {
        sorted
            .binary_search_by(|(t, _)| t.cmp(&s))
            .ok()
            .map(|k| sorted[k].1)
    };
    let mut edges = Vec::with_capacity(3 * sites.len());
    for (i, s) in sites.iter().enumerate() {
        let ahead = [(0, 2), (1, -1), (1, 1)];
        for (dr, dl) in ahead {
            if let Some(j) = find(Site {
                r: s.r + dr,
                l: s.l + dl,
            }) {
                edges.push((i.min(j), i.max(j)));
            }
        }
    }
    edges.sort_unstable();
    edges
}

#[cfg(test)]
mod tests {
    use super::*;

    const TRIANGLE: &[Piece] = &[&[
        Vec2::new(0.0, 0.0),
        Vec2::new(-ROW, 0.5),
        Vec2::new(-ROW, -0.5),
    ]];

    /// A triangle on the lattice fills row by row: the first T(k) sites are its k full rows.
    #[test]
    fn a_triangle_fills_whole_rows_first() {
        for rows in 1..=12_i64 {
            let n = (rows * (rows + 1) / 2) as usize;
            let sites = lattice_fill(TRIANGLE, n);
            assert_eq!(sites.len(), n);
            for r in 0..rows {
                let in_row = sites.iter().filter(|s| s.r == r).count() as i64;
                assert_eq!(in_row, r + 1, "{n} sites, row {r}");
            }
        }
    }

    #[test]
    fn the_leader_is_slot_zero_and_sites_are_distinct() {
        for n in 1..200 {
            let sites = lattice_fill(TRIANGLE, n);
            assert_eq!(sites[0], Site { r: 0, l: 0 });
            let mut s = sites.clone();
            s.sort_unstable();
            s.dedup();
            assert_eq!(s.len(), n);
        }
    }

    #[test]
    fn lattice_edges_join_exactly_the_pairs_one_spacing_apart() {
        let sites = lattice_fill(TRIANGLE, 40);
        let mut want = Vec::new();
        for i in 0..sites.len() {
            for j in i + 1..sites.len() {
                if (sites[i].at().distance(sites[j].at()) - 1.0).abs() < 1e-9 {
                    want.push((i, j));
                }
            }
        }
        assert_eq!(lattice_edges(&sites), want);
    }

    #[test]
    fn nearest_site_rounds_to_the_lattice() {
        for r in 0..6 {
            for l in -6..6_i64 {
                if (r + l).rem_euclid(2) == 0 {
                    let s = Site { r, l };
                    assert_eq!(Site::nearest(s.at() + Vec2::new(0.1, -0.2)), s);
                }
            }
        }
    }
}
