// main.js - the kick designer page: state, controls, playback. The motion is edited as its
// JSON file; every change is serialised and handed to the firmware's loader and trajectory
// code in WebAssembly (engine.js), and only a change the loader accepts is kept.
import { loadEngine } from './engine.js';
import { LIMBS, isRotation, serialize, detectStyle, clone, round4, setControlPoint, setDuration, mirrorMotion,
  lineDiff, diffHunks } from './motion_edit.js';
import { View3D, REFUSAL_COLORS } from './view3d.js';
import { CurvePlots, JointPlots, jointMarks } from './plots.js';

const $ = (id) => document.getElementById(id);
const DT = 0.02; // the engine's frame, s

const st = {
  engine: null, doc: null, loadedText: '', loadedName: '', result: null, undo: [],
  frame: 0, playing: false, phase: 0, dragUndo: false, regionCells: null, regionTexts: null,
  savedText: null, style: {},
};

function status(msg, error = false) {
  const s = $('status');
  s.textContent = msg;
  s.classList.toggle('error', error);
}

function opts() {
  const useBall = $('use-ball').checked;
  const z = st.doc ? st.doc.nominal_ball[2] : -0.1925;
  return {
    // the kicking foot asked for; the other one than the file's runs the motion mirrored
    mirror: !!st.doc && $('kick-foot').value !== st.doc.kicking_foot,
    ball: useBall ? [parseFloat($('ball-x').value), parseFloat($('ball-y').value), z] : null,
    direction: (parseFloat($('ball-dir').value) || 0) * Math.PI / 180,
    dt: DT,
    robot: $('robot-select').value,
  };
}

// Evaluate a candidate document; keep it only when the firmware's loader accepts it.
function apply(doc, { pushUndo = false, quiet = false } = {}) {
  const o = opts();
  if (o.ball && !(Number.isFinite(o.ball[0]) && Number.isFinite(o.ball[1]))) {
    status('ball x and y must be numbers (m)', true);
    return false;
  }
  let text;
  try { text = serialize(doc, st.style); } catch (e) { status(e.message, true); return false; }
  const res = st.engine.evaluate(text, o);
  if (res.error) {
    status(`not applied: ${res.error}`, true);
    return false;
  }
  // an edit that changes nothing (the same number typed again) is not an undo step
  if (pushUndo && st.doc && text !== serialize(st.doc, st.style)) st.undo.push(st.doc);
  st.doc = doc;
  st.result = res;
  st.frame = Math.min(st.frame, res.frames.length - 1);
  st.phase = Math.min(st.phase, res.phases.length - 1);
  updateRegionGrid(o);
  if (!quiet) status(`${res.motion.name}: ${res.phases.length} phases, ${res.motion.duration.toFixed(3)} s, ${res.frames.length} frames - accepted by the firmware's loader`);
  refresh();
  return true;
}

function updateRegionGrid(o) {
  st.regionCells = null;
  if (!o.ball || !$('show-grid').checked) return;
  const reg = st.result.region;
  const c = reg && reg.kick_position ? reg.kick_position : st.result.motion.nominal_ball;
  const n = 41, h = 0.07;
  const g = st.engine.regionGrid(c[0] - h, c[0] + h, n, c[1] - h, c[1] + h, n, o.ball[2], o.direction, o.robot);
  if (g.error) return;
  st.regionTexts = g.texts;
  st.regionCells = g.codes.map((code, i) => ({
    x: c[0] - h + (2 * h * (i % n)) / (n - 1), y: c[1] - h + (2 * h * Math.floor(i / n)) / (n - 1), code,
  }));
}

function refresh() {
  const r = st.result;
  $('undo-btn').disabled = st.undo.length === 0;
  $('motion-info').textContent = `${r.motion.name}, ${r.motion.kicking_foot} foot, ${r.motion.duration.toFixed(3)} s`;
  // phase list
  const tb = $('phase-table').querySelector('tbody');
  tb.innerHTML = '';
  r.phases.forEach((ph, k) => {
    const tr = document.createElement('tr');
    tr.className = k === st.phase ? 'sel' : '';
    tr.title = ph.description;
    tr.innerHTML = `<td>${k}</td><td>${ph.name}<div class="pdesc"></div></td><td></td><td>${ph.stand}</td><td>${ph.dynamic.map((d) => d.replace('_pos', '')).join(' ')}</td>`;
    tr.querySelector('.pdesc').textContent = ph.description;
    const inp = document.createElement('input');
    inp.type = 'number'; inp.step = '0.01'; inp.min = '0.001'; inp.max = '10';
    inp.value = st.doc.phases[k].duration;
    inp.dataset.phase = k;
    inp.className = 'duration';
    inp.addEventListener('change', () => {
      const v = parseFloat(inp.value);
      if (!Number.isFinite(v)) { status('duration must be a number (s)', true); refresh(); return; }
      if (!apply(setDuration(st.doc, k, v), { pushUndo: true })) refresh();
    });
    tr.children[2].appendChild(inp);
    // on mousedown: before a focused number field's change (fired on blur) rebuilds the table
    tr.addEventListener('mousedown', (e) => { if (e.target !== inp) selectPhase(k); });
    tb.appendChild(tr);
  });
  $('phase-desc').textContent = `${r.phases[st.phase].name}: ${r.phases[st.phase].description}`;
  renderCpTable();
  // plan result, legend
  const pr = $('plan-result');
  if (r.plan) {
    const p = r.plan;
    pr.className = p.refused || p.bad_input ? 'refused' : 'ok';
    pr.textContent = p.refused || p.bad_input
      ? `refused: ${p.refusal_text} (ball ${(p.along * 1000).toFixed(1)} mm along, ${(p.side * 1000).toFixed(1)} mm across the kick position)`
      : `accepted: ${p.points.length} dynamic points, foot yaw ${(p.foot_yaw * 180 / Math.PI).toFixed(1)} deg, stand yaw ${(p.stand_yaw * 180 / Math.PI).toFixed(1)} deg, swing ${(p.swing_fraction * 100).toFixed(0)} %` +
        (p.ball_clamped ? `, contact moved ${(p.ball_clamp * 1000).toFixed(1)} mm by reach` : '') +
        (p.swing_clamped ? `, wind-up moved ${(p.swing_clamp * 1000).toFixed(1)} mm` : '');
  } else {
    pr.className = '';
    pr.textContent = r.region && r.region.refused ? `region: ${r.region.refused}` : '';
  }
  const lg = $('legend');
  lg.innerHTML = st.regionCells && st.regionTexts
    ? st.regionTexts.map((t, i) => `<span><i style="background:${REFUSAL_COLORS[i]}"></i>${i === 0 ? 'accepted' : t}</span>`).join('')
    : '';
  const jm = jointMarks(r);
  $('joint-summary').textContent = `${jm.clamped} clamped joint-frames, ${jm.fast} above the speed limit`;
  $('scrub').max = r.frames.length - 1;
  view.setScene(r, { ball: opts().ball, direction: opts().direction, regionCells: st.regionCells });
  updateHandles();
  showFrame();
}

function renderCpTable() {
  const r = st.result, k = st.phase, ph = st.doc.phases[k];
  $('cp-phase').textContent = `${k} ${ph.name}`;
  const tb = $('cp-table').querySelector('tbody');
  tb.innerHTML = '<tr><th>curve</th><th></th><th>x / roll</th><th>y / pitch</th><th>z / yaw</th></tr>';
  LIMBS.forEach((limb, l) => {
    const dyn = (r.phases[k].dynamic || []).includes(limb);
    const cp = r.cp_authored[k][l];
    const d = document.createElement('tr');
    d.className = dyn ? 'dyn' : '';
    d.innerHTML = `<td rowspan="3">${limb}${dyn ? ' (dynamic)' : ''}</td><td class="derived">P0, P1</td>` +
      `<td class="derived" colspan="3">${cp[0].map((v) => v.toFixed(4)).join(' ')}<br>${cp[1].map((v) => v.toFixed(4)).join(' ')}</td>`;
    tb.appendChild(d);
    for (const which of ['p2', 'p3']) {
      const tr = document.createElement('tr');
      tr.innerHTML = `<td>${which.toUpperCase()}</td>`;
      for (let a = 0; a < 3; ++a) {
        const td = document.createElement('td');
        const inp = document.createElement('input');
        inp.type = 'number';
        inp.step = isRotation(limb) ? '0.01' : '0.005';
        inp.value = ph.curves[limb][which][a];
        inp.dataset.cp = `${k}.${limb}.${which}.${a}`;
        inp.addEventListener('change', () => {
          const v = parseFloat(inp.value);
          if (!Number.isFinite(v)) { status('control point must be a number', true); renderCpTable(); return; }
          if (!apply(setControlPoint(st.doc, k, limb, which, a, v), { pushUndo: true })) renderCpTable();
        });
        td.appendChild(inp);
        tr.appendChild(td);
      }
      tb.appendChild(tr);
    }
  });
}

function selectPhase(k) {
  st.phase = k;
  st.frame = st.result.frames.findIndex((f) => f.phase === k);
  refresh();
}

function showFrame() {
  const r = st.result;
  const f = r.frames[st.frame];
  view.showFrame(f, r.robot);
  $('scrub').value = st.frame;
  $('time-label').textContent = `${f.t.toFixed(3)} s  frame ${st.frame}/${r.frames.length - 1}  phase ${f.phase} ${r.phases[f.phase].name}`;
  curves.set(r, st.phase, f.t);
  joints.set(r, f.t);
}

// Real-time playback: the frame whose time has been reached on the wall clock.
function play() {
  if (st.playing) { st.playing = false; $('play-btn').textContent = 'play'; return; }
  const r = st.result;
  if (st.frame >= r.frames.length - 1) st.frame = 0;
  st.playing = true;
  $('play-btn').textContent = 'pause';
  const t0 = performance.now() - r.frames[st.frame].t * 1000;
  const tick = () => {
    if (!st.playing) return;
    const t = (performance.now() - t0) / 1000;
    const fr = st.result.frames;
    let i = st.frame;
    while (i + 1 < fr.length && fr[i + 1].t <= t) ++i;
    if (i !== st.frame) { st.frame = i; showFrame(); }
    if (i >= fr.length - 1) { st.playing = false; $('play-btn').textContent = 'play'; document.body.dataset.played = '1'; return; }
    requestAnimationFrame(tick);
  };
  requestAnimationFrame(tick);
}

// A drag (in the plots or the 3D view) is one undo step: the document before it is pushed
// at its first move and dropped again when the drag changed nothing.
function dragEdit(makeDoc, final) {
  if (opts().mirror) { status("editing is off while the motion runs mirrored for the other foot than the file's ('mirror motion' makes the other foot's file)", true); return; }
  if (!st.dragUndo) { st.dragUndo = st.doc; st.undo.push(st.doc); }
  const doc = makeDoc();
  if (doc) apply(doc, { quiet: !final });
  if (final) {
    if (st.undo.length && st.undo[st.undo.length - 1] === st.dragUndo &&
        serialize(st.dragUndo, st.style) === serialize(st.doc, st.style)) st.undo.pop();
    st.dragUndo = false;
    refresh();
  }
}

function onPlotEdit(e, final) {
  if (e.kind === 'point') st.phase = e.phase;
  dragEdit(() => (e.kind === 'duration' ? setDuration(st.doc, e.phase, e.value)
    : setControlPoint(st.doc, e.phase, e.limb, e.which, e.axis, e.value)), final);
}

// 3D handle: key "limb|p2" or "limb|p3" of the selected phase, pos [x, y, z] m
function onHandleDrag(key, pos, final) {
  const [limb, which] = key.split('|');
  dragEdit(() => {
    if (!pos) return null;
    let d = st.doc;
    for (let a = 0; a < 3; ++a) d = setControlPoint(d, st.phase, limb, which, a, pos[a]);
    return d;
  }, final);
}

function updateHandles() {
  const r = st.result;
  const curves = [];
  if (!opts().mirror)
    LIMBS.forEach((limb, l) => {
      if (!isRotation(limb)) curves.push({ limb, points: r.cp_authored[st.phase][l], editable: true });
    });
  view.setHandles(curves);
}

async function loadText(name, text) {
  let doc;
  try { doc = JSON.parse(text); } catch (e) { status(`${name}: not JSON: ${e.message}`, true); return false; }
  const v = st.engine.validate(text);
  if (v.error) { status(`${name}: ${v.error.replace('<designer>: ', '')}`, true); return false; }
  const prev = { doc: st.doc, undo: st.undo, style: st.style, foot: $('kick-foot').value };
  st.style = detectStyle(text);
  $('kick-foot').value = doc.kicking_foot; // run the new file for its own foot
  st.doc = null;
  st.undo = [];
  st.frame = 0;
  st.phase = 0;
  if (!apply(doc)) {
    st.doc = prev.doc; st.undo = prev.undo; st.style = prev.style;
    if (st.doc) $('kick-foot').value = prev.foot;
    return false;
  }
  st.loadedText = text;
  st.loadedName = name;
  $('kick-foot').value = st.doc.kicking_foot;
  document.body.dataset.loaded = name;
  return true;
}

async function loadMotion(file) {
  const resp = await fetch(`motions/${file}`);
  if (!resp.ok) { status(`motions/${file}: HTTP ${resp.status}`, true); return false; }
  return loadText(file, await resp.text());
}

function save() {
  const text = serialize(st.doc, st.style);
  const v = st.engine.validate(text); // the firmware's loader decides, before anything is saved
  $('save-name').textContent = `${st.doc.name}.json`;
  const d = diffHunks(lineDiff(st.loadedText, text));
  $('diff').innerHTML = d.length === 0 ? 'no change against the loaded file'
    : d.map((e) => {
      const cls = e.op === '+' ? 'add' : e.op === '-' ? 'del' : e.op === '@' ? 'hunk' : '';
      const esc = e.line.replace(/&/g, '&amp;').replace(/</g, '&lt;');
      return `<span class="${cls}">${e.op === '@' ? '' : e.op} ${esc}</span>`;
    }).join('\n');
  if (v.error) {
    $('save-check').textContent = `not saved: the loader rejects it: ${v.error}`;
    $('save-download').disabled = true;
    st.savedText = null;
  } else {
    $('save-check').textContent = `WASM loader: ${v.ok}; diff against ${st.loadedName}:`;
    $('save-download').disabled = false;
    st.savedText = text;
  }
  $('save-dialog').showModal();
}

function download() {
  if (!st.savedText) return;
  const a = document.createElement('a');
  a.href = URL.createObjectURL(new Blob([st.savedText], { type: 'application/json' }));
  a.download = `${st.doc.name}.json`;
  document.body.appendChild(a);
  a.click();
  a.remove();
}

function mirror() {
  const m = mirrorMotion(st.doc);
  const d = st.engine.mirrorDifference(serialize(st.doc, st.style), serialize(m, st.style));
  if (d !== 0) { status(`mirror not applied: it differs from the engine's bk_motion_mirror by ${d}`, true); return; }
  const foot = $('kick-foot').value;
  $('kick-foot').value = m.kicking_foot; // show the new file for its own foot
  if (apply(m, { pushUndo: true, quiet: true }))
    status(`mirrored for the ${m.kicking_foot} foot; the engine's bk_motion_mirror agrees exactly`);
  else $('kick-foot').value = foot;
}

const view = new View3D($('view3d'));
view.onHandleDrag = onHandleDrag;
const curves = new CurvePlots($('curves'), onPlotEdit, (k) => selectPhase(k));
const joints = new JointPlots($('joints'));

async function main() {
  st.engine = await loadEngine();
  $('engine-version').textContent = `engine ${st.engine.version} (WebAssembly)`;
  const list = await (await fetch('motions/index.json')).json();
  const sel = $('motion-select');
  sel.innerHTML = list.map((f) => `<option>${f}</option>`).join('');
  sel.addEventListener('change', () => loadMotion(sel.value));
  $('file-input').addEventListener('change', async (e) => {
    const f = e.target.files[0];
    if (f) await loadText(f.name, await f.text());
  });
  const reeval = () => { if (st.doc) apply(st.doc, { quiet: false }); };
  for (const id of ['robot-select', 'kick-foot', 'use-ball', 'ball-x', 'ball-y', 'ball-dir', 'show-grid'])
    $(id).addEventListener('change', reeval);
  view.onGroundClick = (p) => {
    $('use-ball').checked = true;
    $('ball-x').value = round4(p.x);
    $('ball-y').value = round4(p.y);
    reeval();
  };
  $('play-btn').addEventListener('click', play);
  $('step-back').addEventListener('click', () => { st.frame = Math.max(0, st.frame - 1); showFrame(); });
  $('step-fwd').addEventListener('click', () => { st.frame = Math.min(st.result.frames.length - 1, st.frame + 1); showFrame(); });
  $('scrub').addEventListener('input', () => { st.frame = parseInt($('scrub').value, 10); showFrame(); });
  $('undo-btn').addEventListener('click', () => {
    const prev = st.undo.pop();
    if (!prev) return;
    if (prev.kicking_foot !== st.doc.kicking_foot) $('kick-foot').value = prev.kicking_foot; // undoing a mirror
    apply(prev);
  });
  $('mirror-btn').addEventListener('click', mirror);
  // keys (not while typing in a field): space play/pause, arrows step a frame, ctrl-z undo
  document.addEventListener('keydown', (e) => {
    if (!st.result || e.target.tagName === 'INPUT' || e.target.tagName === 'SELECT' || $('save-dialog').open) return;
    if (e.key === ' ') { e.preventDefault(); play(); }
    else if (e.key === 'ArrowRight') $('step-fwd').click();
    else if (e.key === 'ArrowLeft') $('step-back').click();
    else if (e.key === 'z' && (e.ctrlKey || e.metaKey)) { e.preventDefault(); $('undo-btn').click(); }
  });
  $('save-btn').addEventListener('click', save);
  $('save-download').addEventListener('click', download);
  $('save-close').addEventListener('click', () => $('save-dialog').close());
  const first = list.includes('kick_long.json') ? 'kick_long.json' : list[0];
  sel.value = first;
  await loadMotion(first);
  document.body.dataset.ready = '1';
}

// For the browser test (designer/test/designer_test.mjs): read-only views of the page state.
window.bkDesigner = {
  frames: () => st.result.frames.map((f) => [f.t, ...f.q]),
  motionName: () => st.result.motion.name,
  plan: () => st.result.plan,
  frame: () => st.frame,
  controlPoints: () => ({ cp: st.result.cp, cp_authored: st.result.cp_authored, phases: st.result.phases }),
  doc: () => clone(st.doc),
  handlePosition(phase, limb, which, axis) {
    const p = curves.handlePosition(phase, limb, which, axis);
    if (!p) return null;
    const r = $('curves').getBoundingClientRect();
    return { x: r.left + p.x, y: r.top + p.y };
  },
  handle3d: (key) => view.handleScreen(key),
  selectedPhase: () => st.phase,
  clampedFrames: () => st.result.frames.filter((f) => (f.ik[0] | f.ik[1] | f.ik[2] | f.ik[3]) & 7).length,
  firstClampedFrame: () => st.result.frames.findIndex((f) => (f.ik[0] | f.ik[1] | f.ik[2] | f.ik[3]) & 7),
  capsuleColors: () => view.capsules.map((m) => m.material.color.getHex()),
};

main().catch((e) => { status(`designer failed: ${e.message}`, true); console.error(e); });
