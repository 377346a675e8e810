//! Which obstacles can be near a point (ours): a uniform grid over the world's obstacles, each cell
//! listing, in index order, the obstacles whose bounding circle grown by a reach meets the cell.
//!
//! Every per-AUV obstacle query of a tick (the repulsion and the guard's near set, the clearance after
//! a guarded step) first culls each obstacle by its bounding circle, `|x − c| ≤ R + reach`. An
//! obstacle missing from the cell of `x` fails that test for any reach up to the grid's, so a query
//! over the cell's list instead of all obstacles finds the same obstacles in the same order: the
//! same sums, bit for bit. Points outside the grid are near none. The cells are tested with a margin
//! (a millionth of a cell and a nanometre), so a point's cell found by rounded arithmetic never misses
//! an obstacle. Worlds of a few obstacles skip the grid: a scan of them all is as cheap.

use super::Prepared;
use crate::geometry::Vec2;

/// Fewest obstacles worth a grid.
const GRID_MIN: usize = 8;

/// The grid and its lists.
#[derive(Clone, Debug, Default)]
pub struct ObstacleGrid {
    origin: Vec2,
    inv_cell: f64,
    cols: usize,
    rows: usize,
    /// `list[start[k]..start[k + 1]]`: the obstacles near cell `k`.
    start: Vec<u32>,
    fill: Vec<u32>,
    list: Vec<u32>,
    /// The reach the grid was built for; 0 when there is no grid.
    reach: f64,
    /// What it was built from (each obstacle's centre and bounding radius, then the reach): a
    /// world whose obstacles stand still keeps its grid from tick to tick.
    built_from: Vec<f64>,
    key: Vec<f64>,
}

impl ObstacleGrid {
    /// No grid: every query gets all obstacles.
    pub fn clear(&mut self) {
        self.reach = 0.0;
        self.built_from.clear();
    }

    /// Builds the grid over `obstacles` for queries reaching up to `reach` beyond their bounding
    /// circles.
    pub fn build<O: AsRef<Prepared>>(&mut self, obstacles: &[O], reach: f64) {
        let m = obstacles.len();
        self.key.clear();
        for o in obstacles.iter().map(AsRef::as_ref) {
            self.key.extend([o.center.x, o.center.y, o.bound_radius]);
        }
        self.key.push(reach);
        if self.key == self.built_from {
            return;
        }
        std::mem::swap(&mut self.key, &mut self.built_from);
        self.list.clear();
        self.start.clear();
        self.reach = 0.0;
        if m < GRID_MIN || !(reach.is_finite() && reach >= 0.0) {
            return;
        }
        let grown = |o: &Prepared| o.bound_radius + reach;
        let (mut lo, mut hi) = (Vec2::splat(f64::INFINITY), Vec2::splat(f64::NEG_INFINITY));
        for o in obstacles.iter().map(AsRef::as_ref) {
            lo = lo.min(o.center - Vec2::splat(grown(o)));
            hi = hi.max(o.center + Vec2::splat(grown(o)));
        }
        if !(lo.is_finite() && hi.is_finite()) {
            return;
        }
        let ext = hi - lo;
        // Cells about the size of a grown obstacle, at most about 16 per obstacle.
        let mut cell = (2.0 * reach).max(ext.x.max(ext.y) / 4096.0).max(1e-6);
        while (ext.x / cell + 1.0) * (ext.y / cell + 1.0) > (16 * m) as f64 {
            cell *= 2.0;
        }
        self.origin = lo;
        self.inv_cell = 1.0 / cell;
        self.cols = (ext.x / cell) as usize + 1;
        self.rows = (ext.y / cell) as usize + 1;
        let cells = self.cols * self.rows;
        // Two passes (count, then fill) over the cells each grown circle's box covers, kept only
        // where the circle meets the cell (with the margin).
        let margin = cell * 1e-6 + 1e-9;
        self.start.clear();
        self.start.resize(cells + 1, 0);
        for pass in 0..2 {
            if pass == 1 {
                for k in 0..cells {
                    self.start[k + 1] += self.start[k];
                }
                self.list.resize(self.start[cells] as usize, 0);
                self.fill.clone_from(&self.start);
            }
            for (j, o) in obstacles.iter().map(AsRef::as_ref).enumerate() {
                let r = grown(o) + margin;
                let (c0, r0) = self.cell_of(o.center - Vec2::splat(r));
                let (c1, r1) = self.cell_of(o.center + Vec2::splat(r));
                for row in r0..=r1 {
                    for col in c0..=c1 {
                        let min =
                            lo + Vec2::new(col as f64, row as f64) * cell - Vec2::splat(margin);
                        let max = min + Vec2::splat(cell + 2.0 * margin);
                        let nearest = o.center.clamp(min, max);
                        if nearest.distance_squared(o.center) > r * r {
                            continue;
                        }
                        let k = row * self.cols + col;
                        if pass == 0 {
                            self.start[k + 1] += 1;
                        } else {
                            self.list[self.fill[k] as usize] = j as u32;
                            self.fill[k] += 1;
                        }
                    }
                }
            }
        }
        self.reach = reach;
    }

    /// The cell holding `x` (clamped to the grid).
    fn cell_of(&self, x: Vec2) -> (usize, usize) {
        let g = (x - self.origin) * self.inv_cell;
        let col = (g.x.max(0.0) as usize).min(self.cols - 1);
        let row = (g.y.max(0.0) as usize).min(self.rows - 1);
        (col, row)
    }

    /// The obstacles, in index order, that a query at `x` reaching `reach` (at most the grid's)
    /// beyond their bounding circles can find; `None` (all of them) without a grid or for a longer
    /// reach.
    pub fn near(&self, x: Vec2, reach: f64) -> Option<&[u32]> {
        if self.reach <= 0.0 || reach > self.reach || !x.is_finite() {
            return None;
        }
        let g = (x - self.origin) * self.inv_cell;
        if g.x < 0.0 || g.y < 0.0 || g.x >= self.cols as f64 || g.y >= self.rows as f64 {
            // Outside the grid: beyond every grown circle (the grid covers them all).
            return Some(&[]);
        }
        let k = g.y as usize * self.cols + g.x as usize;
        Some(&self.list[self.start[k] as usize..self.start[k + 1] as usize])
    }
}

/// The obstacles a query looks at, with their indices: those of `among` (an [`ObstacleGrid`]'s
/// answer), or all of them.
#[inline(always)]
pub fn each<'a, O: AsRef<Prepared>>(obstacles: &'a [O], among: Option<&'a [u32]>) -> Each<'a, O> {
    Each {
        obstacles,
        among,
        k: 0,
    }
}

/// The iterator of [`each`] (a plain type with its `next` inlined by force: the size-optimised wasm
/// build would otherwise call an adapter and a closure per obstacle, for every AUV).
#[derive(Clone, Debug)]
pub struct Each<'a, O> {
    obstacles: &'a [O],
    among: Option<&'a [u32]>,
    k: usize,
}

impl<'a, O: AsRef<Prepared>> Iterator for Each<'a, O> {
    type Item = (usize, &'a Prepared);

    #[inline(always)]
    fn next(&mut self) -> Option<Self::Item> {
        let j = match self.among {
            Some(list) => *list.get(self.k)? as usize,
            None if self.k < self.obstacles.len() => self.k,
            None => return None,
        };
        self.k += 1;
        Some((j, self.obstacles.get(j)?.as_ref()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::obstacle::Obstacle;
    use crate::rng::SimRng;

    /// The lists hold every obstacle a point's bounding-circle test can pass, in index order, for
    /// random worlds and points (near the circles' edges too).
    #[test]
    fn a_cell_lists_every_obstacle_a_point_can_be_near() {
        let mut rng = SimRng::new(11);
        let mut g = ObstacleGrid::default();
        for case in 0..60 {
            let m = [3usize, 8, 20, 100, 256][case % 5];
            let span = [20.0, 100.0, 2000.0][case % 3];
            let obstacles: Vec<Prepared> = (0..m)
                .map(|_| {
                    Prepared::new(&Obstacle::Circle {
                        center: Vec2::new(rng.range(0.0, span), rng.range(0.0, span * 0.6)),
                        radius: rng.range(0.2, 6.0),
                    })
                })
                .collect();
            let reach = [0.0, 1.5, 8.8][case % 3];
            g.build(&obstacles, reach);
            for _ in 0..400 {
                // Points anywhere, and points on the grown circles' edges.
                let x = if rng.uniform() < 0.5 {
                    Vec2::new(
                        rng.range(-20.0, span + 20.0),
                        rng.range(-20.0, span * 0.6 + 20.0),
                    )
                } else {
                    let o = &obstacles[(rng.uniform() * m as f64) as usize % m];
                    let a = rng.range(0.0, std::f64::consts::TAU);
                    o.center
                        + <Vec2 as crate::geometry::Planar>::from_heading(a)
                            * (o.bound_radius + reach)
                };
                let r = reach * rng.uniform();
                let want: Vec<u32> = (0..m as u32)
                    .filter(|&j| obstacles[j as usize].within(x, r))
                    .collect();
                let got: Vec<u32> = each(&obstacles, g.near(x, r))
                    .filter(|(_, o)| o.within(x, r))
                    .map(|(j, _)| j as u32)
                    .collect();
                assert_eq!(got, want, "case {case}: m={m} at {x}");
                if let Some(list) = g.near(x, r) {
                    assert!(list.windows(2).all(|w| w[0] < w[1]), "index order");
                }
            }
            // Without a grid (few obstacles, no reach) or for a longer reach: all of them.
            assert_eq!(g.near(Vec2::ZERO, reach + 1.0), None);
            assert_eq!(
                g.near(Vec2::ZERO, 0.0).is_none(),
                m < GRID_MIN || reach == 0.0
            );
        }
    }
}
