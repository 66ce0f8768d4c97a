// motion_edit.js - the motion file as the page edits it: a plain JSON object in the format
// of motions/README.md, serialised the way the files are written (Python's json.dumps with
// indent=2), so that a saved file differs from the loaded one only where it was edited.

export const LIMBS = ['left_foot_pos', 'right_foot_pos', 'left_foot_rot', 'right_foot_rot',
  'left_hand_pos', 'right_hand_pos'];
export const isRotation = (limb) => limb.endsWith('_rot');
const INT_KEYS = new Set(['com_preview_frames']);

// Python's float repr: shortest round trip, ".0" for integral values, 1e-05 style exponents.
function pyFloat(v) {
  if (!Number.isFinite(v)) throw new Error('non-finite number in the motion');
  if (Number.isInteger(v) && Math.abs(v) < 1e16) return (Object.is(v, -0) ? '-0' : String(v)) + '.0';
  const a = Math.abs(v);
  if (a < 1e-4 || a >= 1e16) {
    const [m, e] = v.toExponential().split('e');
    const n = parseInt(e, 10);
    return `${m}e${n < 0 ? '-' : '+'}${String(Math.abs(n)).padStart(2, '0')}`;
  }
  return String(v);
}

function pyString(s) {
  return JSON.stringify(s).replace(/[\u0080-\uffff]/g,
    (c) => '\\u' + c.charCodeAt(0).toString(16).padStart(4, '0'));
}

// style.inlineNumberArrays: [x, y, z] (and lists of names) on one line, inlineCurves:
// {"p2": [..], "p3": [..]} on one line (some files are written so); detectStyle
// reads it from a loaded file.
export function detectStyle(text) {
  return { inlineNumberArrays: /\[-?\d[^\n\]]*\]/.test(text), inlineCurves: /\{"p2": \[[^\n]*"p3"/.test(text) };
}

export function serialize(obj, style = {}) {
  const out = [];
  const write = (v, indent, key) => {
    const pad = '  '.repeat(indent + 1), end = '  '.repeat(indent);
    if (v === null) out.push('null');
    else if (typeof v === 'boolean') out.push(v ? 'true' : 'false');
    else if (typeof v === 'number') out.push(INT_KEYS.has(key) && Number.isInteger(v) ? String(v) : pyFloat(v));
    else if (typeof v === 'string') out.push(pyString(v));
    else if (Array.isArray(v)) {
      if (v.length === 0) { out.push('[]'); return; }
      if (style.inlineNumberArrays && v.every((x) => typeof x === 'number' || typeof x === 'string')) {
        out.push('[' + v.map((x) => (typeof x === 'string' ? pyString(x) : pyFloat(x))).join(', ') + ']');
        return;
      }
      out.push('[\n');
      v.forEach((x, i) => { out.push(pad); write(x, indent + 1, key); out.push(i + 1 < v.length ? ',\n' : '\n'); });
      out.push(end + ']');
    } else {
      const keys = Object.keys(v);
      if (keys.length === 0) { out.push('{}'); return; }
      if (style.inlineCurves && keys.every((k) => Array.isArray(v[k]) && v[k].every((x) => typeof x === 'number'))) {
        out.push('{' + keys.map((k) => pyString(k) + ': [' + v[k].map(pyFloat).join(', ') + ']').join(', ') + '}');
        return;
      }
      out.push('{\n');
      keys.forEach((k, i) => {
        out.push(pad + pyString(k) + ': ');
        write(v[k], indent + 1, k);
        out.push(i + 1 < keys.length ? ',\n' : '\n');
      });
      out.push(end + '}');
    }
  };
  write(obj, 0, '');
  return out.join('') + '\n';
}

export const clone = (o) => JSON.parse(JSON.stringify(o));
// Edited numbers are kept to 0.1 mm / 0.1 mrad / 0.1 ms: files stay readable.
export const round4 = (v) => Math.round(v * 1e4) / 1e4;

export function setControlPoint(obj, phase, limb, which, axis, value) {
  const o = clone(obj);
  o.phases[phase].curves[limb][which][axis] = round4(value);
  return o;
}

export function setDuration(obj, phase, value) {
  const o = clone(obj);
  o.phases[phase].duration = round4(value);
  return o;
}

// The motion for the other kicking foot, by the rule of bk_motion_mirror (bk_motion.c):
// left and right swapped, y of positions negated, roll and yaw of rotations negated, stand
// cases swapped, nominal ball y negated; names, durations and balance gains kept. The page
// checks the result against the engine's own mirror (bkd_mirror_difference) before using it.
export function mirrorMotion(obj) {
  const o = clone(obj);
  const other = (s) => s.replace(/^left_/, '\u0000').replace(/^right_/, 'left_').replace('\u0000', 'right_');
  const swapSide = (s) => (s === 'left' ? 'right' : s === 'right' ? 'left' : s);
  o.kicking_foot = swapSide(o.kicking_foot);
  o.nominal_ball[1] = o.nominal_ball[1] === 0 ? 0 : -o.nominal_ball[1];
  const neg = (v) => (v === 0 ? 0 : -v);
  for (const ph of o.phases) {
    ph.stand = swapSide(ph.stand);
    if (ph.dynamic) ph.dynamic = ph.dynamic.map(other);
    const curves = {};
    for (const limb of LIMBS) {
      const c = obj.phases[o.phases.indexOf(ph)].curves[limb];
      const m = (p) => (isRotation(limb) ? [neg(p[0]), p[1], neg(p[2])] : [p[0], neg(p[1]), p[2]]);
      curves[other(limb)] = { p2: m(c.p2), p3: m(c.p3) };
    }
    // keep the file's curve order
    ph.curves = Object.fromEntries(Object.keys(obj.phases[o.phases.indexOf(ph)].curves).map((k) => [k, curves[k]]));
  }
  return o;
}

// Line diff (longest common subsequence), as unified-style lines: ' ' same, '-' old, '+' new.
export function lineDiff(a, b) {
  const x = a.split('\n'), y = b.split('\n');
  const n = x.length, m = y.length;
  const w = m + 1, L = new Uint32Array((n + 1) * (m + 1));
  for (let i = n - 1; i >= 0; --i)
    for (let j = m - 1; j >= 0; --j)
      L[i * w + j] = x[i] === y[j] ? L[(i + 1) * w + j + 1] + 1 : Math.max(L[(i + 1) * w + j], L[i * w + j + 1]);
  const out = [];
  let i = 0, j = 0;
  while (i < n && j < m) {
    if (x[i] === y[j]) { out.push({ op: ' ', line: x[i], a: i + 1, b: j + 1 }); ++i; ++j; }
    else if (L[(i + 1) * w + j] >= L[i * w + j + 1]) { out.push({ op: '-', line: x[i], a: i + 1 }); ++i; }
    else { out.push({ op: '+', line: y[j], b: j + 1 }); ++j; }
  }
  for (; i < n; ++i) out.push({ op: '-', line: x[i], a: i + 1 });
  for (; j < m; ++j) out.push({ op: '+', line: y[j], b: j + 1 });
  return out;
}

// Only the changed lines with `context` lines around them, hunks separated by '...'.
export function diffHunks(d, context = 2) {
  const keep = new Array(d.length).fill(false);
  d.forEach((e, k) => { if (e.op !== ' ') for (let q = Math.max(0, k - context); q <= Math.min(d.length - 1, k + context); ++q) keep[q] = true; });
  const out = [];
  let gap = false;
  d.forEach((e, k) => {
    if (keep[k]) { if (gap && out.length) out.push({ op: '@', line: '...' }); gap = false; out.push(e); }
    else gap = true;
  });
  return out;
}
