// plots.js - 2D canvas plots: the six curves against time with their control points (P2 and
// P3 dragged to edit, P0 and P1 derived by the engine and only shown; phase ends dragged to
// change durations), and the 25 joint angles against their limits, with unreachable /
// clamped frames and frames above the speed limit marked.
import { LIMBS, isRotation } from './motion_edit.js';

const AXIS_COLORS = ['#d62728', '#2ca02c', '#1f77b4'];
const AXES_POS = ['x', 'y', 'z'], AXES_ROT = ['roll', 'pitch', 'yaw'];

function setupCanvas(canvas) {
  const w = canvas.clientWidth, h = canvas.clientHeight;
  if (canvas.width !== w || canvas.height !== h) { canvas.width = w; canvas.height = h; }
  const g = canvas.getContext('2d');
  g.clearRect(0, 0, w, h);
  return { g, w, h };
}

function range(values, pad = 0.08) {
  let lo = Infinity, hi = -Infinity;
  for (const v of values) if (Number.isFinite(v)) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
  if (!Number.isFinite(lo)) { lo = -1; hi = 1; }
  if (hi - lo < 1e-3) { lo -= 0.005; hi += 0.005; }
  const p = (hi - lo) * pad;
  return [lo - p, hi + p];
}

export class CurvePlots {
  // onEdit({kind: 'point', phase, limb, which, axis, value} | {kind: 'duration', phase, value},
  //        final) - final is false while dragging, true on release
  constructor(canvas, onEdit, onSelectPhase) {
    this.canvas = canvas;
    this.onEdit = onEdit;
    this.onSelectPhase = onSelectPhase;
    this.handles = [];
    this.drag = null;
    canvas.addEventListener('pointerdown', (e) => this.down(e));
    canvas.addEventListener('pointermove', (e) => this.move(e));
    canvas.addEventListener('pointerup', (e) => this.up(e));
  }

  set(result, selectedPhase, time) {
    this.result = result;
    this.selected = selectedPhase;
    this.time = time;
    if (!this.drag) this.scales = null; // new scales unless a drag holds them
    this.draw();
  }

  layout() {
    const w = this.canvas.clientWidth, h = this.canvas.clientHeight;
    const cols = 2, rows = 3, left = 44, top = 16, gapX = 54, gapY = 26;
    const pw = (w - left - gapX * (cols - 1) - 10) / cols, ph = (h - top - gapY * rows) / rows;
    return LIMBS.map((limb, k) => {
      const c = k % cols, r = Math.floor(k / cols);
      return { limb, x: left + c * (pw + gapX), y: top + r * (ph + gapY), w: pw, h: ph };
    });
  }

  draw() {
    const { g } = setupCanvas(this.canvas);
    const res = this.result;
    if (!res) return;
    const T = res.motion.duration;
    this.handles = [];
    const boxes = this.layout();
    if (!this.scales) {
      this.scales = boxes.map((b, l) => {
        const vals = [];
        for (const f of res.frames) vals.push(...f.pos[l]);
        for (const ph of res.cp_authored) for (const p of ph[l]) vals.push(...p);
        for (const ph of res.cp) for (const p of ph[l]) vals.push(...p);
        return range(vals);
      });
    }
    g.font = '11px sans-serif';
    boxes.forEach((b, l) => {
      const [lo, hi] = this.scales[l];
      const X = (t) => b.x + (t / T) * b.w, Y = (v) => b.y + b.h - ((v - lo) / (hi - lo)) * b.h;
      b.X = X; b.Y = Y; b.lo = lo; b.hi = hi; b.T = T;
      // selected phase band, phase boundaries (draggable: the end of phase k sets its duration)
      const sp = res.phases[this.selected];
      if (sp) { g.fillStyle = '#eef3fb'; g.fillRect(X(sp.start), b.y, X(sp.start + sp.duration) - X(sp.start), b.h); }
      g.strokeStyle = '#c9d1d9';
      g.strokeRect(b.x, b.y, b.w, b.h);
      res.phases.forEach((ph, k) => {
        const xe = X(ph.start + ph.duration);
        g.strokeStyle = '#c9d1d9';
        g.beginPath(); g.moveTo(xe, b.y); g.lineTo(xe, b.y + b.h); g.stroke();
        if (l === 0) this.handles.push({ kind: 'duration', phase: k, x: xe, y: b.y + 4, box: b });
        g.fillStyle = '#8a96a3';
        g.fillRect(xe - 2, b.y, 4, 6);
      });
      g.fillStyle = '#333';
      g.fillText(`${LIMBS[l]} (${isRotation(LIMBS[l]) ? 'rad' : 'm'})`, b.x, b.y - 4);
      g.fillStyle = '#777';
      g.fillText(hi.toFixed(3), b.x - 42, b.y + 9);
      g.fillText(lo.toFixed(3), b.x - 42, b.y + b.h);
      const names = isRotation(LIMBS[l]) ? AXES_ROT : AXES_POS;
      for (let a = 0; a < 3; ++a) {
        // the authored curves (sampled by the engine) dashed under the bent ones
        if (res.authored_pos && res.authored_pos.length) {
          g.setLineDash([3, 3]);
          g.strokeStyle = AXIS_COLORS[a] + '77';
          g.beginPath();
          res.authored_pos.forEach((row, i) => { const x = X(row[0]), y = Y(row[1 + l][a]); if (i) g.lineTo(x, y); else g.moveTo(x, y); });
          g.stroke();
          g.setLineDash([]);
        }
        g.strokeStyle = AXIS_COLORS[a];
        g.lineWidth = 1.5;
        g.beginPath();
        res.frames.forEach((f, i) => { const x = X(f.t), y = Y(f.pos[l][a]); if (i) g.lineTo(x, y); else g.moveTo(x, y); });
        g.stroke();
        g.lineWidth = 1;
        g.fillStyle = AXIS_COLORS[a];
        // the axis names where the title leaves room for them
        if (g.measureText(`${LIMBS[l]} (rad)`).width + 84 <= b.w) g.fillText(names[a], b.x + b.w - 70 + a * 24, b.y - 4);
        // control polygons: P0..P3 at 0, 1/3, 2/3, 1 of the phase (a cubic Bezier in time is
        // its own graph's control polygon there), P2 and P3 draggable (the authored ones)
        res.phases.forEach((ph, k) => {
          const P = res.cp_authored[k][l];
          const xs = [0, 1, 2, 3].map((q) => X(ph.start + (q / 3) * ph.duration));
          g.strokeStyle = AXIS_COLORS[a] + '55';
          g.beginPath();
          for (let q = 0; q < 4; ++q) { if (q) g.lineTo(xs[q], Y(P[q][a])); else g.moveTo(xs[q], Y(P[q][a])); }
          g.stroke();
          for (let q = 0; q < 4; ++q) {
            const x = xs[q], y = Y(P[q][a]);
            g.beginPath();
            if (q >= 2) {
              g.fillStyle = AXIS_COLORS[a];
              g.rect(x - 3, y - 3, 6, 6);
              g.fill();
              this.handles.push({ kind: 'point', phase: k, limb: LIMBS[l], l, which: q === 2 ? 'p2' : 'p3', axis: a, x, y, box: b });
            } else {
              g.strokeStyle = AXIS_COLORS[a];
              g.arc(x, y, 2.5, 0, 2 * Math.PI);
              g.stroke();
            }
          }
        });
      }
      // frames the IK clamped (any limb): red ticks under the plot
      g.fillStyle = '#d62728';
      res.frames.forEach((f) => { if ((f.ik[0] | f.ik[1] | f.ik[2] | f.ik[3]) & 7) g.fillRect(X(f.t) - 1, b.y + b.h - 3, 2, 3); });
      // time cursor
      g.strokeStyle = '#000';
      g.beginPath(); g.moveTo(X(this.time), b.y); g.lineTo(X(this.time), b.y + b.h); g.stroke();
    });
  }

  // the screen position of a handle (for the browser test); limb null: the phase's end marker
  handlePosition(phase, limb, which, axis) {
    const h = this.handles.find((q) => (limb === null ? q.kind === 'duration' && q.phase === phase
      : q.kind === 'point' && q.phase === phase && q.limb === limb && q.which === which && q.axis === axis));
    return h ? { x: h.x, y: h.y } : null;
  }

  pick(e) {
    const r = this.canvas.getBoundingClientRect();
    const x = e.clientX - r.left, y = e.clientY - r.top;
    let best = null, bd = 8;
    for (const h of this.handles) {
      const d = Math.hypot(h.x - x, h.y - y);
      if (d < bd) { bd = d; best = h; }
    }
    return { best, x, y };
  }

  down(e) {
    const { best, x } = this.pick(e);
    if (!best) {
      // a click selects the phase under it
      const b = this.layout()[0];
      if (this.result) {
        const t = ((x - b.x) / b.w) * this.result.motion.duration;
        const k = this.result.phases.findIndex((p) => t >= p.start && t < p.start + p.duration);
        if (k >= 0) this.onSelectPhase(k);
      }
      return;
    }
    // grab offset kept: a press without a move leaves the point where it is
    const r = this.canvas.getBoundingClientRect();
    this.drag = { h: best, start: this.result.phases[best.phase], y0: e.clientY, off: best.y - (e.clientY - r.top) };
    this.canvas.setPointerCapture(e.pointerId);
  }

  value(e) {
    const r = this.canvas.getBoundingClientRect();
    const h = this.drag.h, b = h.box;
    if (h.kind === 'duration') {
      const t = ((e.clientX - r.left - b.x) / b.w) * b.T;
      return { kind: 'duration', phase: h.phase, value: Math.max(0.01, Math.round((t - this.drag.start.start) * 100) / 100) };
    }
    // shift: a tenth of the speed, for fine steps
    const y = e.shiftKey ? this.drag.y0 + (e.clientY - this.drag.y0) / 10 : e.clientY;
    const v = b.lo + ((b.y + b.h - (y - r.top + this.drag.off)) / b.h) * (b.hi - b.lo);
    return { kind: 'point', phase: h.phase, limb: h.limb, which: h.which, axis: h.axis, value: v };
  }

  move(e) {
    if (this.drag) this.onEdit(this.value(e), false);
    else {
      const { best } = this.pick(e);
      this.canvas.style.cursor = best ? (best.kind === 'duration' ? 'ew-resize' : 'ns-resize') : 'default';
    }
  }

  up(e) {
    if (!this.drag) return;
    const v = this.value(e);
    this.onEdit(v, true);
    this.drag = null;
    this.scales = null;
    this.draw();
  }
}

// joint index -> the IK report's limb (bk_ik_report.flags: left leg, right leg, left arm, right arm)
function jointLimb(j) {
  if (j >= 2 && j <= 6) return 2;
  if (j === 7) return -2; // HipYawPitch: both legs
  if (j >= 8 && j <= 12) return 0;
  if (j >= 13 && j <= 17) return 1;
  if (j >= 18 && j <= 22) return 3;
  return -1;
}
const HARD = 1 | 2 | 4; // BK_IK_OUT_OF_REACH | BK_IK_JOINT_LIMIT | BK_IK_BAD_INPUT

// Per-frame marks: clamped (the IK flags of that joint's limb) and too fast (|dq/dt| above
// the model's no-load speed between consecutive frames).
export function jointMarks(result) {
  const fr = result.frames, rb = result.robot;
  const marks = [];
  let clamped = 0, fast = 0;
  for (let j = 0; j < 25; ++j) {
    const m = { clamped: [], fast: [], peakSpeed: 0 };
    const lim = jointLimb(j);
    fr.forEach((f, i) => {
      const bad = lim === -2 ? (f.ik[0] | f.ik[1]) & HARD : lim >= 0 ? f.ik[lim] & HARD : 0;
      if (bad) m.clamped.push(i);
      if (i > 0) {
        const dt = f.t - fr[i - 1].t;
        const s = dt > 0 ? Math.abs(f.q[j] - fr[i - 1].q[j]) / dt : 0;
        m.peakSpeed = Math.max(m.peakSpeed, s);
        if (s > rb.joint_max_speed[j]) m.fast.push(i);
      }
    });
    clamped += m.clamped.length;
    fast += m.fast.length;
    marks.push(m);
  }
  return { marks, clamped, fast };
}

export class JointPlots {
  constructor(canvas) { this.canvas = canvas; }

  set(result, time) {
    this.result = result;
    this.time = time;
    this.marks = jointMarks(result);
    this.draw();
  }

  draw() {
    const { g, w, h } = setupCanvas(this.canvas);
    const res = this.result;
    if (!res) return;
    const rb = res.robot, T = res.motion.duration;
    const cols = 5, rows = 5, pw = (w - 8) / cols, ph = (h - 4) / rows;
    g.font = '10px sans-serif';
    for (let j = 0; j < 25; ++j) {
      const bx = 4 + (j % cols) * pw, by = 2 + Math.floor(j / cols) * ph;
      const b = { x: bx + 4, y: by + 13, w: pw - 10, h: ph - 20 };
      const lo = rb.joint_min[j], hi = rb.joint_max[j];
      const [a0, a1] = range(res.frames.map((f) => f.q[j]).concat([lo, hi]), 0.04);
      const X = (t) => b.x + (t / T) * b.w, Y = (v) => b.y + b.h - ((v - a0) / (a1 - a0)) * b.h;
      g.strokeStyle = '#d0d7de';
      g.strokeRect(b.x, b.y, b.w, b.h);
      g.setLineDash([4, 3]);
      g.strokeStyle = '#d62728';
      for (const v of [lo, hi]) { g.beginPath(); g.moveTo(b.x, Y(v)); g.lineTo(b.x + b.w, Y(v)); g.stroke(); }
      g.setLineDash([]);
      g.strokeStyle = '#1f77b4';
      g.beginPath();
      res.frames.forEach((f, i) => { if (i) g.lineTo(X(f.t), Y(f.q[j])); else g.moveTo(X(f.t), Y(f.q[j])); });
      g.stroke();
      const m = this.marks.marks[j];
      g.fillStyle = '#d62728';
      for (const i of m.clamped) g.fillRect(X(res.frames[i].t) - 1.5, Y(res.frames[i].q[j]) - 1.5, 3, 3);
      g.fillStyle = '#ff7f0e';
      for (const i of m.fast) g.fillRect(X(res.frames[i].t) - 1, b.y + b.h - 4, 2, 4);
      g.strokeStyle = '#000';
      g.beginPath(); g.moveTo(X(this.time), b.y); g.lineTo(X(this.time), b.y + b.h); g.stroke();
      g.fillStyle = m.clamped.length || m.fast.length ? '#b00' : '#333';
      // peak speed / the model's limit (rad/s)
      const speed = `${(m.peakSpeed).toFixed(1)}/${rb.joint_max_speed[j].toFixed(1)}`;
      g.fillText(rb.joint_names[j], bx + 4, by + 10);
      const sw = g.measureText(speed).width;
      if (g.measureText(rb.joint_names[j]).width + sw + 12 <= pw - 8) g.fillText(speed, bx + pw - 8 - sw, by + 10);
      else g.fillText(speed, b.x + b.w - sw - 2, b.y + b.h - 3); // narrow: inside the plot
    }
  }
}
