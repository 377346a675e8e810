// A hand-written JavaScript step of Shoal's method, beside Shoal's own: the yardstick that
// says whether compiled Rust earns its keep. Run after `cargo build --release`:
//   node benches/js-step.mjs [N/M ...] [--steps S]
// (default: N = 4, 64, 1024, 16384 with M = 2 and 20; S = 2,000 ticks, fewer for 16,384 AUVs)
// For each N AUVs and M obstacles it reads the benchmark world's start from
// `shoal bench --agents N --obstacles M --start` (the scenario, every AUV's position, the key points'
// offsets) and runs `shoal bench --agents N --obstacles M --steps S` on the same machine; then it
// lets V8 compile the step on throwaway copies of the worlds, times S ticks of the JavaScript step
// on fresh ones after 10 ticks of warm-up (as Shoal's), and prints both in ns per AUV-step (each the
// best of three).
//
// The JavaScript step does the per-tick work Shoal does in that world, on typed arrays with no
// allocation per tick: the leader key point by formula (4) with the APF of formulas (2) and (3);
// the rigid shape's key points turned with the heading; the separation velocity from the close pairs
// (a uniform grid, half stencil, as `pairs.rs`); the improved PSO (formula 5 with each AUV's key
// point as its global best); the bounded obstacle repulsion, the v_max clamp and the no-penetration
// guard (first order, then the end of the step checked and halved); the pair guard's two passes;
// and the measurements (errors, their max and mean, clearance, minimum separation, formation error,
// path length, an FNV hash of the positions). What it leaves out, so it is a lower bound of the
// work: the switch to the line and back (the 1,024-AUV world is still forming after the timed ticks,
// as in Shoal; at 4 AUVs Shoal changes shape at the gap and the JavaScript step does not), the
// march along a step that might pass through a thin obstacle (a bound settles every step of
// v_max = 0.25 m here), the history, the events, the stall monitor and the follower watch. Its random
// numbers are its own (xoshiro128**), so its trajectories are not Shoal's; the work per tick is.
import { execFileSync } from 'node:child_process';
import { fileURLToPath } from 'node:url';

const shoal = fileURLToPath(new URL('../target/release/shoal', import.meta.url));

/** The world of `shoal bench --start`, stepped in JavaScript. */
class JsWorld {
  constructor(start) {
    const s = start.scenario;
    const p = (this.p = s.params);
    const n = (this.n = start.positions.length);
    const f = () => new Float64Array(n);
    Object.assign(this, {
      x: f(), y: f(), vx: f(), vy: f(), px: f(), py: f(), tx: f(), ty: f(), ox: f(), oy: f(),
      bx: f(), by: f(), err: f(), clr: f(), sx: f(), sy: f(), scale: f(), len: f(),
      movedIn: new Uint32Array(n), moved: new Int32Array(n), ofStart: new Int32Array(n + 1),
    });
    start.positions.forEach(([x, y], i) => {
      this.x[i] = x; this.y[i] = y; this.px[i] = x; this.py[i] = y;
    });
    start.offsets.forEach(([x, y], i) => { this.ox[i] = x; this.oy[i] = y; });
    [this.qx, this.qy] = start.leader_key;
    this.heading = start.heading;
    [this.gx, this.gy] = s.goal;
    this.obstacles = s.obstacles.map(prepare);
    this.near = { len: 0, idx: new Int32Array(64), d: new Float64Array(64), nx: new Float64Array(64), ny: new Float64Array(64) };
    this.pairs = new PairGrid(n);
    this.ofAuv = new Int32Array(2 * this.pairs.cap); this.frontier = new Int32Array(2 * this.pairs.cap);
    this.forming = true;
    this.converged = 0;
    this.tick = 0;
    this.hash = 0x811c9dc5;
    this.bits = new Uint32Array(new Float64Array([0]).buffer);
    this.bitsF = new Float64Array(this.bits.buffer);
    this.rng = new Uint32Array([0x9e3779b9, 0x243f6a88, 0xb7e15162, 0x12345678]);
    this.minSep = p.spacing;
    this.minClr = Infinity;
    this.cap = p.influence_distance + p.auv_radius;
  }

  random() {
    // xoshiro128**
    const s = this.rng;
    const r = Math.imul(rotl(Math.imul(s[1], 5), 7), 9);
    const t = s[1] << 9;
    s[2] ^= s[0]; s[3] ^= s[1]; s[1] ^= s[2]; s[0] ^= s[3]; s[2] ^= t; s[3] = rotl(s[3], 11);
    return (r >>> 0) / 4294967296;
  }

  step() {
    const { p, n, x, y, vx, vy, px, py, tx, ty, bx, by, err, clr, sx, sy } = this;
    this.tick++;
    if (!this.forming) this.advanceLeader();
    const c = Math.cos(this.heading), s = Math.sin(this.heading);
    for (let i = 0; i < n; i++) {
      tx[i] = this.qx + this.ox[i] * c - this.oy[i] * s;
      ty[i] = this.qy + this.ox[i] * s + this.oy[i] * c;
    }
    bx.set(x); by.set(y);
    this.separation();
    const { w, c1, c2, v_max: vmax } = p;
    for (let i = 0; i < n; i++) {
      const xi = x[i], yi = y[i], ti = tx[i], ui = ty[i];
      if (sq(xi - ti, yi - ui) < sq(px[i] - ti, py[i] - ui)) { px[i] = xi; py[i] = yi; }
      const r1x = this.random(), r1y = this.random(), r2x = this.random(), r2y = this.random();
      const rx = vx[i] * w + (px[i] - xi) * r1x * c1 + (ti - xi) * r2x * c2 + sx[i];
      const ry = vy[i] * w + (py[i] - yi) * r1y * c1 + (ui - yi) * r2y * c2 + sy[i];
      this.obstacleStep(xi, yi, rx, ry, vmax, true);
      vx[i] = OUT.vx; vy[i] = OUT.vy; clr[i] = OUT.c;
      x[i] = xi + OUT.vx; y[i] = yi + OUT.vy;
      err[i] = Math.sqrt(sq(x[i] - ti, y[i] - ui));
    }
    this.pairGuard();
    for (let i = 0; i < n; i++) {
      if (this.scale[i] < 1) {
        err[i] = Math.sqrt(sq(x[i] - tx[i], y[i] - ty[i]));
        clr[i] = this.clearance(x[i], y[i]);
      }
      this.len[i] += Math.sqrt(sq(x[i] - bx[i], y[i] - by[i]));
    }
    this.measure();
  }

  advanceLeader() {
    const { p } = this;
    const dx = this.gx - this.qx, dy = this.gy - this.qy;
    const rho = Math.sqrt(sq(dx, dy));
    const k = rho <= p.d_star ? p.xi : (p.d_star * p.xi) / rho;
    let fx = dx * k, fy = dy * k;
    for (const o of this.obstacles) {
      if (!within(o, this.qx, this.qy, p.auv_radius + p.influence_distance)) continue;
      const d = probe(o, this.qx, this.qy) - p.auv_radius;
      if (d > p.influence_distance) continue;
      const dd = d > p.d_min ? d : p.d_min;
      const m = (p.eta * (1 / dd - 1 / p.influence_distance)) / (dd * dd);
      fx += PR.nx * m; fy += PR.ny * m;
    }
    const l = Math.sqrt(sq(fx, fy));
    if (!(l > 0)) return;
    const mx = (fx / l) * p.step_len, my = (fy / l) * p.step_len;
    this.qx += mx; this.qy += my;
    let turn = Math.atan2(my, mx) - this.heading;
    turn = Math.atan2(Math.sin(turn), Math.cos(turn));
    if (Math.abs(turn) < Math.PI / 2) this.heading += p.heading_gain * turn;
  }

  separation() {
    const { p, n, x, y, sx, sy } = this;
    const twoR = 2 * p.auv_radius;
    const cut = Math.max(twoR + p.sep_range, twoR + p.sep_min_gap + 2 * p.v_max);
    this.pairs.find(x, y, n, cut);
    sx.fill(0); sy.fill(0);
    const pr = this.pairs, c2 = sq(twoR + p.sep_range, 0);
    for (let k = 0; k < pr.len; k++) {
      const d2 = pr.d2[k];
      if (d2 >= c2) continue;
      const i = pr.i[k], j = pr.j[k];
      const d = Math.sqrt(d2);
      const e = Math.max(d - twoR, p.sep_min_gap);
      const mag = p.k_sep * (1 / e - 1 / p.sep_range);
      if (mag > 0) {
        const ux = d > 0 ? (x[i] - x[j]) / d : 1, uy = d > 0 ? (y[i] - y[j]) / d : 0;
        sx[i] += ux * mag; sy[i] += uy * mag; sx[j] -= ux * mag; sy[j] -= uy * mag;
      }
    }
    for (let i = 0; i < n; i++) {
      const l2 = sq(sx[i], sy[i]);
      if (l2 > p.v_max * p.v_max) { const k = p.v_max / Math.sqrt(l2); sx[i] *= k; sy[i] *= k; }
    }
  }

  /** The obstacle step of one AUV at (x, y) from its raw step; the result in OUT. */
  obstacleStep(x, y, rx, ry, vmax, repel) {
    const { p, near } = this;
    const nearR = p.influence_distance + p.v_max + p.d_min;
    const reach = nearR + p.auv_radius;
    near.len = 0;
    for (let j = 0; j < this.obstacles.length; j++) {
      const o = this.obstacles[j];
      if (!within(o, x, y, reach)) continue;
      const d = probe(o, x, y) - p.auv_radius;
      if (d > nearR) continue;
      const k = near.len++;
      near.idx[k] = j; near.d[k] = d; near.nx[k] = PR.nx; near.ny[k] = PR.ny;
    }
    let vx = rx, vy = ry;
    if (repel && near.len > 0) {
      let fx = 0, fy = 0;
      for (let k = 0; k < near.len; k++) {
        const d = near.d[k];
        if (d > p.influence_distance) continue;
        const dd = d > p.d_min ? d : p.d_min;
        const m = (p.eta * (1 / dd - 1 / p.influence_distance)) / (dd * dd);
        fx += near.nx[k] * m; fy += near.ny[k] * m;
      }
      fx *= p.k_rep; fy *= p.k_rep;
      const l2 = sq(fx, fy);
      if (l2 > vmax * vmax) { const s = vmax / Math.sqrt(l2); fx *= s; fy *= s; }
      vx += fx; vy += fy;
    }
    const l2 = sq(vx, vy);
    if (l2 > vmax * vmax) { const s = vmax / Math.sqrt(l2); vx *= s; vy *= s; }
    if (near.len === 0) { OUT.vx = vx; OUT.vy = vy; OUT.c = this.cap; return; }
    for (let k = 0; k < near.len; k++) {
      const allowed = Math.max(near.d[k] - p.d_min, 0);
      const inward = -(vx * near.nx[k] + vy * near.ny[k]);
      if (inward > allowed) { vx += near.nx[k] * (inward - allowed); vy += near.ny[k] * (inward - allowed); }
    }
    const r = p.auv_radius;
    for (let round = 0; round < 9; round++) {
      let c = this.cap, enters = false;
      const len = Math.sqrt(sq(vx, vy));
      for (let k = 0; k < near.len; k++) {
        const o = this.obstacles[near.idx[k]], now = near.d[k];
        const end = probe(o, x + vx, y + vy);
        c = Math.min(c, end);
        // Ending too close, or a path the distance bound cannot clear (treated as touching).
        if ((end - r < now && end - r < p.d_min) || (now >= 0 && (now + r + end - len) / 2 < r)) enters = true;
      }
      if (!enters) { OUT.vx = vx; OUT.vy = vy; OUT.c = c; return; }
      vx *= 0.5; vy *= 0.5;
    }
    OUT.vx = 0; OUT.vy = 0; OUT.c = this.clearance(x, y);
  }

  clearance(x, y) {
    let c = this.cap;
    for (const o of this.obstacles) {
      if (c > 0 && !within(o, x, y, c)) continue;
      c = Math.min(c, probe(o, x, y));
    }
    return c;
  }

  pairGuard() {
    const { p, n, x, y, vx, vy, bx, by, scale, movedIn } = this;
    const pr = this.pairs;
    const twoR = 2 * p.auv_radius, limit = twoR + p.sep_min_gap;
    const g2 = sq(limit + 2 * p.v_max, 0);
    scale.fill(1);
    for (let k = 0; k < pr.len; k++) {
      if (pr.d2[k] >= g2) continue;
      const i = pr.i[k], j = pr.j[k];
      const d = Math.sqrt(sq(bx[i] - bx[j], by[i] - by[j]));
      const nx = d > 0 ? (bx[i] - bx[j]) / d : 1, ny = d > 0 ? (by[i] - by[j]) / d : 0;
      const vix = x[i] - bx[i], viy = y[i] - by[i], vjx = x[j] - bx[j], vjy = y[j] - by[j];
      const ai = -(vix * nx + viy * ny), aj = vjx * nx + vjy * ny;
      const allowed = Math.max(d - limit, 0);
      if (ai + aj > allowed) {
        const excess = ai + aj - allowed, pi = Math.max(ai, 0), pj = Math.max(aj, 0);
        const si = pi + pj > 0 ? pi / (pi + pj) : 0.5, sj = pi + pj > 0 ? pj / (pi + pj) : 0.5;
        x[i] = bx[i] + vix + nx * excess * si; y[i] = by[i] + viy + ny * excess * si;
        x[j] = bx[j] + vjx - nx * excess * sj; y[j] = by[j] + vjy - ny * excess * sj;
        if (si > 0) scale[i] = 0.5;
        if (sj > 0) scale[j] = 0.5;
      }
    }
    for (let i = 0; i < n; i++) {
      if (scale[i] < 1) {
        this.obstacleStep(bx[i], by[i], x[i] - bx[i], y[i] - by[i], p.v_max, false);
        vx[i] = OUT.vx; vy[i] = OUT.vy; x[i] = bx[i] + OUT.vx; y[i] = by[i] + OUT.vy;
      }
    }
    movedIn.fill(0);
    const l2 = limit * limit;
    // Rounds until no pair closes (as `separation.rs`); after the first, only the pairs of the AUVs
    // the round before moved, from each AUV's list of pairs (a counting sort, in the pairs' order).
    const { ofStart } = this;
    const { ofAuv, frontier } = this;
    ofStart.fill(0);
    let fl = 0;
    for (let k = 0; k < pr.len; k++) {
      if (pr.d2[k] >= g2) continue;
      ofStart[pr.i[k]]++; ofStart[pr.j[k]]++; frontier[fl++] = k;
    }
    let total = 0;
    for (let k = 0; k < n; k++) { total += ofStart[k]; ofStart[k] = total; }
    ofStart[n] = total;
    for (let q = fl - 1; q >= 0; q--) { const k = frontier[q]; ofAuv[--ofStart[pr.j[k]]] = k; ofAuv[--ofStart[pr.i[k]]] = k; }
    for (let round = 0; round < 5 + n; round++) {
      let closing = 0;
      this.movedLen = 0;
      for (let f = 0; f < fl; f++) {
        const k = frontier[f];
        const i = pr.i[k], j = pr.j[k];
        const d2 = sq(x[i] - x[j], y[i] - y[j]), b2 = sq(bx[i] - bx[j], by[i] - by[j]);
        if (!((d2 < l2 && d2 < b2) || (b2 >= twoR * twoR && crossed(this, i, j, twoR)))) continue;
        closing++;
        const b = Math.sqrt(b2), nx = b > 0 ? (bx[i] - bx[j]) / b : 0, ny = b > 0 ? (by[i] - by[j]) / b : 0;
        const ci = -((x[i] - bx[i]) * nx + (y[i] - by[i]) * ny) > 0;
        const cj = (x[j] - bx[j]) * nx + (y[j] - by[j]) * ny > 0;
        if (ci || !cj) this.giveWay(i, round);
        if (cj || !ci) this.giveWay(j, round);
      }
      if (closing === 0) return;
      fl = 0;
      for (let m = 0; m < this.movedLen; m++) {
        const k = this.moved[m];
        for (let a = ofStart[k]; a < ofStart[k + 1]; a++) frontier[fl++] = ofAuv[a];
      }
      const next = frontier.subarray(0, fl).sort();
      let u = 0;
      for (let a = 0; a < fl; a++) if (a === 0 || next[a] !== next[a - 1]) frontier[u++] = next[a];
      fl = u;
    }
    x.set(bx); y.set(by); vx.fill(0); vy.fill(0); scale.fill(0);
  }

  /** AUV k halves its step (cancels it from the fifth round), in round `round` of the exact pass. */
  giveWay(k, round) {
    const { x, y, vx, vy, bx, by } = this;
    const f = round < 4 ? 0.5 : 0;
    vx[k] = (x[k] - bx[k]) * f; vy[k] = (y[k] - by[k]) * f;
    x[k] = bx[k] + vx[k]; y[k] = by[k] + vy[k];
    this.scale[k] = 0;
    if (this.movedIn[k] !== round + 1) { this.movedIn[k] = round + 1; this.moved[this.movedLen++] = k; }
  }

  measure() {
    const { p, n, x, y, tx, ty, err, clr } = this;
    let maxE = 0, sumE = 0, minC = this.cap, hits = 0;
    let cx = 0, cy = 0, ctx = 0, cty = 0;
    for (let i = 0; i < n; i++) {
      maxE = Math.max(maxE, err[i]); sumE += err[i];
      if (clr[i] < p.auv_radius) hits++;
      minC = Math.min(minC, clr[i]);
      cx += x[i]; cy += y[i]; ctx += tx[i]; cty += ty[i];
    }
    cx /= n; cy /= n; ctx /= n; cty /= n;
    let fe = 0;
    for (let i = 0; i < n; i++) fe += sq(x[i] - cx - (tx[i] - ctx), y[i] - cy - (ty[i] - cty));
    this.formationError = Math.sqrt(fe / n);
    this.meanError = sumE / n;
    this.hits = hits;
    this.minClr = Math.min(this.minClr, minC);
    // The minimum separation: the close pairs settle it when a pair ends well inside their cut-off.
    const pr = this.pairs;
    let best = Infinity;
    for (let k = 0; k < pr.len; k++) best = Math.min(best, sq(x[pr.i[k]] - x[pr.j[k]], y[pr.i[k]] - y[pr.j[k]]));
    const sure = pr.cut - 2 * p.v_max;
    if (!(best < sure * sure)) {
      this.pairs.find(x, y, n, p.spacing);
      for (let k = 0; k < pr.len; k++) best = Math.min(best, pr.d2[k]);
    }
    this.minSep = Math.min(p.spacing, Math.sqrt(best));
    let h = this.hash;
    for (let i = 0; i < n; i++) {
      this.bitsF[0] = x[i];
      h = Math.imul(h ^ this.bits[0], 0x01000193); h = Math.imul(h ^ this.bits[1], 0x01000193);
      this.bitsF[0] = y[i];
      h = Math.imul(h ^ this.bits[0], 0x01000193); h = Math.imul(h ^ this.bits[1], 0x01000193);
    }
    this.hash = h;
    if (this.forming) {
      this.converged = maxE < p.eps_ratio * p.spacing ? this.converged + 1 : 0;
      if (this.converged >= p.converge_ticks) this.forming = false;
    }
  }
}

/** Close pairs on a uniform grid (`pairs.rs`): cells sorted by a counting sort, a half stencil. */
class PairGrid {
  constructor(n) {
    this.cap = 16 * n + 64;
    this.i = new Int32Array(this.cap); this.j = new Int32Array(this.cap); this.d2 = new Float64Array(this.cap);
    this.xs = new Float64Array(n); this.ys = new Float64Array(n); this.ids = new Int32Array(n);
    this.cellOf = new Int32Array(n);
    this.start = new Int32Array(4 * n + 18); this.fill = new Int32Array(4 * n + 18);
    this.len = 0; this.cut = 0;
  }

  find(x, y, n, cut) {
    this.len = 0; this.cut = cut;
    let lx = x[0], ly = y[0], hx = x[0], hy = y[0];
    for (let k = 1; k < n; k++) { lx = Math.min(lx, x[k]); ly = Math.min(ly, y[k]); hx = Math.max(hx, x[k]); hy = Math.max(hy, y[k]); }
    let cell = Math.max(cut, 1e-9);
    const limit = Math.max(4 * n, 16);
    while (((hx - lx) / cell + 1) * ((hy - ly) / cell + 1) > limit) cell *= 2;
    const cols = Math.floor((hx - lx) / cell) + 1, rows = Math.floor((hy - ly) / cell) + 1;
    const { start, fill, cellOf, xs, ys, ids } = this;
    start.fill(0, 0, cols * rows + 1);
    for (let k = 0; k < n; k++) {
      const c = Math.min(Math.floor((x[k] - lx) / cell), cols - 1), r = Math.min(Math.floor((y[k] - ly) / cell), rows - 1);
      cellOf[k] = r * cols + c; start[r * cols + c + 1]++;
    }
    for (let k = 0; k < cols * rows; k++) start[k + 1] += start[k];
    fill.set(start.subarray(0, cols * rows + 1));
    for (let k = 0; k < n; k++) { const s = fill[cellOf[k]]++; xs[s] = x[k]; ys[s] = y[k]; ids[s] = k; }
    const cut2 = cut * cut;
    for (let r = 0; r < rows; r++) {
      for (let c = 0; c < cols; c++) {
        const k = r * cols + c, a0 = start[k], a1 = start[k + 1];
        if (a0 === a1) continue;
        const rowEnd = start[k + 1 + (c + 1 < cols ? 1 : 0)];
        const b0 = r + 1 < rows ? start[(r + 1) * cols + Math.max(c - 1, 0)] : 0;
        const b1 = r + 1 < rows ? start[(r + 1) * cols + Math.min(c + 1, cols - 1) + 1] : 0;
        for (let a = a0; a < a1; a++) {
          this.scan(a, a + 1, rowEnd, cut2);
          this.scan(a, b0, b1, cut2);
        }
      }
    }
  }

  scan(a, from, to, cut2) {
    const { xs, ys, ids } = this, xa = xs[a], ya = ys[a], ia = ids[a];
    for (let b = from; b < to; b++) {
      const d2 = sq(xa - xs[b], ya - ys[b]);
      if (d2 < cut2 && this.len < this.cap) {
        const k = this.len++, ib = ids[b];
        this.i[k] = Math.min(ia, ib); this.j[k] = Math.max(ia, ib); this.d2[k] = d2;
      }
    }
  }
}

const OUT = { vx: 0, vy: 0, c: 0 };
const PR = { nx: 0, ny: 0 };
const sq = (a, b) => a * a + b * b;
const rotl = (v, k) => (v << k) | (v >>> (32 - k));

function within(o, x, y, extra) {
  const r = o.R + extra;
  return sq(x - o.cx, y - o.cy) <= r * r;
}

function crossed(w, i, j, twoR) {
  const d0x = w.bx[i] - w.bx[j], d0y = w.by[i] - w.by[j];
  const dvx = w.x[i] - w.bx[i] - (w.x[j] - w.bx[j]), dvy = w.y[i] - w.by[i] - (w.y[j] - w.by[j]);
  const vv = sq(dvx, dvy), toward = -(d0x * dvx + d0y * dvy);
  if (vv === 0 || toward <= 0) return false;
  const t = toward >= vv ? 1 : toward / vv;
  return sq(d0x + dvx * t, d0y + dvy * t) < twoR * twoR;
}

/** An obstacle ready for queries; every kind has the same fields, so V8 sees one object shape. */
function prepare(o) {
  const [cx, cy] = o.center;
  const q = { kind: 0, cx, cy, R: 0, r: 0, e0: 0, e1: 0, hx: 0, hy: 0, cos: 1, sin: 0 };
  if (o.kind === 'circle') return Object.assign(q, { R: o.radius, r: o.radius });
  if (o.kind === 'ellipse') {
    let [a, b] = o.semi_axes, angle = o.angle;
    if (b > a) { [a, b] = [b, a]; angle += Math.PI / 2; }
    return Object.assign(q, { kind: 1, R: a, e0: a, e1: b, cos: Math.cos(angle), sin: Math.sin(angle) });
  }
  if (o.kind === 'rectangle') {
    const [w, h] = o.size;
    return Object.assign(q, { kind: 2, R: Math.hypot(w / 2, h / 2), hx: w / 2, hy: h / 2, cos: Math.cos(o.angle), sin: Math.sin(o.angle) });
  }
  throw new Error(`the JavaScript step has no ${o.kind}`);
}

/** Signed distance from (x, y) to `o`; the outward normal in PR. */
function probe(o, x, y) {
  let dx = x - o.cx, dy = y - o.cy;
  if (o.kind === 0) {
    const l = Math.sqrt(sq(dx, dy));
    PR.nx = l > 0 ? dx / l : 1; PR.ny = l > 0 ? dy / l : 0;
    return l - o.r;
  }
  const lx = dx * o.cos + dy * o.sin, ly = -dx * o.sin + dy * o.cos;
  let d, nx, ny;
  if (o.kind === 2) {
    const ex = Math.abs(lx) - o.hx, ey = Math.abs(ly) - o.hy;
    if (ex > 0 || ey > 0) {
      const qx = Math.max(ex, 0), qy = Math.max(ey, 0);
      d = Math.sqrt(sq(qx, qy)); nx = (qx * Math.sign(lx)) / d; ny = (qy * Math.sign(ly)) / d;
    } else if (ex > ey) { d = ex; nx = Math.sign(lx); ny = 0; } else { d = ey; nx = 0; ny = Math.sign(ly); }
  } else {
    const { e0, e1 } = o, y0 = Math.abs(lx), y1 = Math.abs(ly);
    let px = e0, py = 0;
    if (y1 > 0 && y0 > 0) {
      const a2 = e0 * e0, b2 = e1 * e1, ey0 = e0 * y0, ey1 = e1 * y1;
      let t = Math.max(-b2 + ey1, -a2 + ey0);
      for (let k = 0; k < 100; k++) {
        const i0 = 1 / (t + a2), i1 = 1 / (t + b2), r0 = ey0 * i0, r1 = ey1 * i1;
        const f = r0 * r0 + r1 * r1 - 1;
        if (f <= 0) break;
        const dt = f / (2 * (r0 * r0 * i0 + r1 * r1 * i1));
        t += dt;
        if (dt <= 1e-15 * (t + a2)) break;
      }
      px = (a2 * y0) / (t + a2); py = (b2 * y1) / (t + b2);
    } else if (y0 > 0) {
      const numer = e0 * y0, denom = e0 * e0 - e1 * e1;
      if (numer < denom) { px = (e0 * numer) / denom; py = e1 * Math.sqrt(Math.max(1 - sq(px / e0, 0), 0)); }
    } else { px = 0; py = e1; }
    const inside = sq(y0 / e0, y1 / e1) < 1, s = inside ? -1 : 1;
    const l = Math.sqrt(sq(y0 - px, y1 - py));
    d = s * l;
    nx = l > 1e-12 ? ((y0 - px) * s) / l : px / (e0 * e0); ny = l > 1e-12 ? ((y1 - py) * s) / l : py / (e1 * e1);
    nx *= Math.sign(lx) || 1; ny *= Math.sign(ly) || 1;
  }
  PR.nx = nx * o.cos - ny * o.sin; PR.ny = nx * o.sin + ny * o.cos;
  return d;
}

const args = process.argv.slice(2);
const si = args.indexOf('--steps');
const given = si >= 0 ? Number(args.splice(si, 2)[1]) : null;
// Without --steps: 2,000 ticks, fewer for the largest swarms (4·10⁶ AUV-steps, at least 200 ticks).
const ticks = (n) => given ?? Math.max(200, Math.min(2000, Math.round(4e6 / n)));
const cases = args.length ? args : ['4/2', '4/20', '64/2', '64/20', '1024/2', '1024/20', '16384/2', '16384/20'];
console.log(`ns per AUV-step (best of 3), timed after 10 ticks of warm-up (JavaScript in Node ${process.version}; Shoal native, release)`);
const starts = cases.map((c) => {
  const [n, m] = c.split('/').map(Number);
  return { c, n, m, start: JSON.parse(execFileSync(shoal, ['bench', '--agents', `${n}`, '--obstacles', `${m}`, '--start'], { encoding: 'utf8', maxBuffer: 1 << 28 })) };
});
// Shoal first, each case the best of three runs of `shoal bench`, before V8 starts: its compiler
// and collector threads would otherwise share the cores with the native runs.
const native = starts.map(({ n, m }) => {
  let best = Infinity;
  for (let rep = 0; rep < 3; rep++) {
    const out = execFileSync(shoal, ['bench', '--agents', `${n}`, '--obstacles', `${m}`, '--steps', `${ticks(n)}`], { encoding: 'utf8' });
    best = Math.min(best, Number(/([0-9.]+) ns per AUV-step/.exec(out)[1]));
  }
  return best;
});
// V8 compiles the step while throwaway copies of every world run (a third of a second each, all
// before any timing: a case timed first would otherwise pay for the JIT); then each case is the best
// of three fresh worlds, timed after 10 ticks of warm-up like Shoal's.
for (const { start } of starts) {
  const hot = new JsWorld(start);
  for (const t = Date.now(); Date.now() - t < 330;) hot.step();
}
starts.forEach(({ c, n, m, start }, k) => {
  const steps = ticks(n);
  let js = Infinity, w;
  for (let rep = 0; rep < 3; rep++) {
    w = new JsWorld(start);
    for (let t = 0; t < 10; t++) w.step();
    const t0 = process.hrtime.bigint();
    for (let t = 0; t < steps; t++) w.step();
    js = Math.min(js, Number(process.hrtime.bigint() - t0) / (steps * n));
  }
  if (!Number.isFinite(w.minSep) || !Number.isFinite(w.formationError)) throw new Error(`${c}: the JavaScript step went non-finite`);
  const rust = native[k];
  console.log(`${String(n).padStart(6)} AUVs ${String(m).padStart(3)} obstacles, ${steps} ticks: JavaScript ${js.toFixed(1).padStart(7)}  Shoal ${rust.toFixed(1).padStart(7)}  (JavaScript / Shoal ${(js / rust).toFixed(2)}; JS ${w.forming ? 'forming' : 'tracking'}, min separation ${w.minSep.toFixed(2)} m, ${w.hits} in contact)`);
});
