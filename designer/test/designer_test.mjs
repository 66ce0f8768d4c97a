// designer_test.mjs - make designer-test: the kick designer in a real browser (Debian's
// headless Chromium driven by playwright-core over CDP; no browser is downloaded).
//
//   node designer/test/designer_test.mjs --site build/designer/site --out build/designer
//        --motion-tool build/bin/bezkick-motion --bezkickd build/bin/bezkickd
//        --npm build/designer/npm/node_modules
//
// Loads motions/kick_long.json in the page, writes the page's joint angles of the unedited
// motion (every 20 ms, LoLA order) to OUT/joints.json and checks them against
// `bezkick-motion sample --joints` within 1e-4 rad; places a ball (by number and by
// shift-click), checks an accepted and a refused ball, plays at real speed, steps a frame,
// edits one control point by dragging its handle, rejects a bad duration, undoes an edit,
// saves through the page's save dialog (validated by the WASM loader) and checks the saved
// file with `bezkick-motion check` and by loading it in bezkickd (tools/netns-run.sh: a
// private network namespace, loopback only). Leaves OUT/screenshot.png and OUT/saved.json.
import { spawnSync } from 'node:child_process';
import fs from 'node:fs';
import http from 'node:http';
import os from 'node:os';
import path from 'node:path';
import { createRequire } from 'node:module';

const args = Object.fromEntries(process.argv.slice(2).reduce((acc, a, i, all) => {
  if (a.startsWith('--')) acc.push([a.slice(2), all[i + 1]]);
  return acc;
}, []));
for (const k of ['site', 'out', 'motion-tool', 'bezkickd', 'npm'])
  if (!args[k]) { console.error(`designer_test: --${k} missing`); process.exit(2); }
const require = createRequire(path.join(path.resolve(args.npm), 'x.js'));
const { chromium } = require('playwright-core');

const TOL = 1e-4; // rad
const failures = [];
const check = (ok, what) => { console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`); if (!ok) failures.push(what); };

// A static server on loopback for the built site.
const TYPES = { '.html': 'text/html', '.js': 'text/javascript', '.css': 'text/css', '.json': 'application/json', '.wasm': 'application/wasm' };
const site = path.resolve(args.site);
const server = http.createServer((req, res) => {
  const p = path.join(site, decodeURIComponent(new URL(req.url, 'http://x').pathname));
  const file = p.endsWith('/') ? path.join(p, 'index.html') : p;
  if (!file.startsWith(site) || !fs.existsSync(file) || !fs.statSync(file).isFile()) { res.writeHead(404); res.end(); return; }
  res.writeHead(200, { 'Content-Type': TYPES[path.extname(file)] || 'application/octet-stream' });
  fs.createReadStream(file).pipe(res);
});
await new Promise((r) => server.listen(0, '127.0.0.1', r));
const url = `http://127.0.0.1:${server.address().port}/`;

const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'bk-designer-chromium-'));
let ctx;
try {
  ctx = await chromium.launchPersistentContext(profile, {
    executablePath: '/usr/bin/chromium',
    headless: true,
    acceptDownloads: true,
    viewport: { width: 1600, height: 1000 },
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync',
      '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
  });
  const page = ctx.pages()[0] || await ctx.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  await page.goto(url);
  await page.waitForSelector('body[data-ready="1"]', { timeout: 30000 });
  const status = () => page.textContent('#status');

  // 1. load kick_long from the motion list (another motion first: the list really switches)
  await page.selectOption('#motion-select', 'kick_fast.json');
  await page.waitForSelector('body[data-loaded="kick_fast.json"]');
  await page.selectOption('#motion-select', 'kick_long.json');
  await page.waitForSelector('body[data-loaded="kick_long.json"]');
  check((await page.evaluate(() => window.bkDesigner.motionName())) === 'kick_long', 'kick_long.json loaded from the motion list');
  const phaseRows = await page.$$eval('#phase-table tbody tr', (rows) => rows.map((r) => r.children[1].firstChild.textContent));
  check(phaseRows.length === 7 && phaseRows[3] === 'kick', `phase list shows the 7 phases (${phaseRows.join(', ')})`);

  // 2. the page's joint angles of the unedited motion against the firmware's CLI
  const frames = await page.evaluate(() => window.bkDesigner.frames());
  fs.mkdirSync(args.out, { recursive: true });
  fs.writeFileSync(path.join(args.out, 'joints.json'), JSON.stringify({ motion: 'kick_long', frames }));
  const names = ['HeadYaw', 'HeadPitch', 'LShoulderPitch', 'LShoulderRoll', 'LElbowYaw', 'LElbowRoll', 'LWristYaw',
    'LHipYawPitch', 'LHipRoll', 'LHipPitch', 'LKneePitch', 'LAnklePitch', 'LAnkleRoll', 'RHipRoll', 'RHipPitch',
    'RKneePitch', 'RAnklePitch', 'RAnkleRoll', 'RShoulderPitch', 'RShoulderRoll', 'RElbowYaw', 'RElbowRoll',
    'RWristYaw', 'LHand', 'RHand'];
  const compareCli = (pageFrames, extra, label, file = 'motions/kick_long.json') => {
    const cli = spawnSync(args['motion-tool'], ['sample', file, '--joints', ...extra], { encoding: 'utf8' });
    check(cli.status === 0, `bezkick-motion sample --joints ${extra.join(' ')} ran${cli.error ? ': ' + cli.error.message : ''}`);
    if (cli.status !== 0) return;
    const lines = cli.stdout.trim().split('\n');
    const head = lines[0].split(',');
    const cols = names.map((n) => head.indexOf(n));
    check(cols.every((c) => c > 0), 'the CLI prints all 25 LoLA joint columns');
    const rows = lines.slice(1).map((l) => l.split(','));
    check(rows.length === pageFrames.length, `${label}: same frame count: page ${pageFrames.length}, CLI ${rows.length}`);
    let maxErr = 0, maxDt = 0;
    for (let i = 0; i < Math.min(rows.length, pageFrames.length); ++i) {
      maxDt = Math.max(maxDt, Math.abs(parseFloat(rows[i][0]) - pageFrames[i][0]));
      for (let j = 0; j < 25; ++j) maxErr = Math.max(maxErr, Math.abs(parseFloat(rows[i][cols[j]]) - pageFrames[i][1 + j]));
    }
    check(maxErr <= TOL && maxDt <= 1e-6, `${label}: page joints = bezkick-motion sample --joints ${extra.join(' ')}: max |dq| ${maxErr.toExponential(2)} rad (<= ${TOL}), max |dt| ${maxDt.toExponential(1)} s`);
  };
  compareCli(frames, [], 'kick_long');

  // every other motion of the list: the page agrees with the CLI, and saving it unedited
  // reproduces the file byte for byte (the diff is empty)
  const list = await page.$$eval('#motion-select option', (o) => o.map((x) => x.value));
  for (const f of list) {
    await page.selectOption('#motion-select', f);
    await page.waitForSelector(`body[data-loaded="${f}"]`);
    if (f !== 'kick_long.json') compareCli(await page.evaluate(() => window.bkDesigner.frames()), [], f.replace('.json', ''), `motions/${f}`);
    await page.click('#save-btn');
    const same = await page.textContent('#diff');
    check(same === 'no change against the loaded file', `${f}: saved unedited, the text is the file's byte for byte`);
    await page.click('#save-close');
  }
  await page.selectOption('#motion-select', 'kick_long.json');
  await page.waitForSelector('body[data-loaded="kick_long.json"]');
  check(frames.length > 100 && Math.abs(frames[1][0] - frames[0][0] - 0.02) < 1e-9, 'frames every 20 ms');

  // 3. a ball: accepted at the nominal position, refused too far ahead (reason shown)
  await page.check('#use-ball');
  await page.fill('#ball-x', '0.35');
  await page.dispatchEvent('#ball-x', 'change');
  const refused = await page.textContent('#plan-result');
  check(/refused: ball too far ahead/.test(refused), `ball 0.35 m ahead refused with its reason: "${refused.slice(0, 60)}"`);
  const canvas = await page.$('#view3d');
  const box = await canvas.boundingBox();
  const before = await page.inputValue('#ball-x');
  await page.keyboard.down('Shift');
  await page.mouse.click(box.x + box.width * 0.5, box.y + box.height * 0.62);
  await page.keyboard.up('Shift');
  check((await page.inputValue('#ball-x')) !== before, `shift-click placed the ball at (${await page.inputValue('#ball-x')}, ${await page.inputValue('#ball-y')})`);
  await page.fill('#ball-x', '0.175');
  await page.fill('#ball-y', '-0.045');
  await page.fill('#ball-dir', '10');
  await page.dispatchEvent('#ball-dir', 'change');
  const plan = await page.evaluate(() => window.bkDesigner.plan());
  check(plan && !plan.refused && plan.points.length > 0, `ball (0.175, -0.045) at 10 deg accepted: ${plan && plan.points.length} dynamic points, "${(await page.textContent('#plan-result')).slice(0, 70)}"`);
  check(await page.$$eval('#legend span', (s) => s.length) === 7, 'region map legend names every refusal reason');
  const cps = await page.evaluate(() => window.bkDesigner.controlPoints());
  const bentPhases = cps.phases.map((ph, k) => (JSON.stringify(cps.cp[k]) !== JSON.stringify(cps.cp_authored[k]) ? ph.name : null)).filter(Boolean);
  check(bentPhases.includes('kick') && bentPhases.includes('strike_out'), `the ball bends the curves of: ${bentPhases.join(', ')}`);
  // the page's joints for the planned ball against the CLI with the same ball and direction
  compareCli(await page.evaluate(() => window.bkDesigner.frames()), ['--ball', '0.175,-0.045,-0.1925', '--direction', '10'], 'planned ball');
  // the other kicking foot: the engine's mirror, as `sample --foot left`
  await page.uncheck('#use-ball');
  await page.selectOption('#kick-foot', 'left');
  compareCli(await page.evaluate(() => window.bkDesigner.frames()), ['--foot', 'left'], 'kicking foot left (mirrored)');
  await page.selectOption('#kick-foot', 'right');
  // another robot model: its own lengths and limits
  await page.selectOption('#robot-select', 'nao_v33');
  compareCli(await page.evaluate(() => window.bkDesigner.frames()), ['--robot', 'nao_v33'], 'robot nao_v33');
  await page.selectOption('#robot-select', 'nao_v5');
  await page.check('#use-ball');
  await page.dispatchEvent('#use-ball', 'change');

  // 4. play at real speed, then step one frame back
  const t0 = Date.now();
  await page.click('#play-btn');
  await page.waitForSelector('body[data-played="1"]', { timeout: 30000 });
  const played = (Date.now() - t0) / 1000;
  const duration = frames[frames.length - 1][0];
  check(played >= 0.95 * duration, `played ${duration.toFixed(2)} s of motion in ${played.toFixed(2)} s of wall time (real speed, not faster)`);
  const last = await page.evaluate(() => window.bkDesigner.frame());
  await page.click('#step-back');
  check((await page.evaluate(() => window.bkDesigner.frame())) === last - 1, 'frame step back');

  // 5. bad input is refused and leaves the motion as it was
  const doc0 = await page.evaluate(() => window.bkDesigner.doc());
  await page.fill('#phase-table input.duration[data-phase="0"]', '-1');
  await page.dispatchEvent('#phase-table input.duration[data-phase="0"]', 'change');
  check(/not applied: .*phases\[0\]\.duration/.test(await status()), `a negative duration is refused by the loader: "${(await status()).slice(0, 80)}"`);
  check(JSON.stringify(await page.evaluate(() => window.bkDesigner.doc())) === JSON.stringify(doc0), 'the motion is unchanged after the refused edit');

  // 6. undo: a typed edit, then undo restores it
  await page.fill('input[data-cp="0.left_hand_pos.p3.2"]', '0.01');
  await page.dispatchEvent('input[data-cp="0.left_hand_pos.p3.2"]', 'change');
  const typed = await page.evaluate(() => window.bkDesigner.doc().phases[0].curves.left_hand_pos.p3[2]);
  await page.click('#undo-btn');
  const undone = await page.evaluate(() => window.bkDesigner.doc());
  check(typed === 0.01 && JSON.stringify(undone) === JSON.stringify(doc0), 'typed edit applied, undo restored the motion');

  // 6b. an unreachable kick target: the page marks the clamped frames, as many as the CLI counts
  await page.uncheck('#use-ball');
  await page.dispatchEvent('#use-ball', 'change');
  await page.click('#phase-table tbody tr:nth-child(4) td:nth-child(2)');
  await page.fill('input[data-cp="3.right_foot_pos.p3.0"]', '0.3');
  await page.press('input[data-cp="3.right_foot_pos.p3.0"]', 'Tab');
  const nPage = await page.evaluate(() => window.bkDesigner.clampedFrames());
  const far = path.join(args.out, 'unreachable.json');
  fs.writeFileSync(far, JSON.stringify(await page.evaluate(() => window.bkDesigner.doc())));
  const farCli = spawnSync(args['motion-tool'], ['sample', far, '--joints'], { encoding: 'utf8' });
  const mCli = /(\d+) of (\d+) frames unreachable/.exec(farCli.stderr || '');
  check(nPage > 0 && mCli && parseInt(mCli[1], 10) === nPage, `kick P3 x = 0.3 m: ${nPage} clamped frames marked, the CLI counts ${mCli ? mCli[1] : '?'} unreachable`);
  check(/^[1-9]\d* clamped joint-frames/.test(await page.textContent('#joint-summary')), `joint plots: "${await page.textContent('#joint-summary')}"`);
  const kickFrame = await page.evaluate(() => window.bkDesigner.firstClampedFrame());
  await page.evaluate((i) => { const s = document.getElementById('scrub'); s.value = i; s.dispatchEvent(new Event('input')); }, kickFrame);
  check((await page.evaluate(() => window.bkDesigner.capsuleColors())).includes(0xd62728), 'the clamped leg is drawn red in the 3D view');
  fs.rmSync(far);
  await page.click('#undo-btn');
  check(JSON.stringify(await page.evaluate(() => window.bkDesigner.doc())) === JSON.stringify(doc0), 'undo restored the reachable kick');

  // 7. edit one control point by dragging its handle: kick phase, right foot P2, z
  await page.fill('#ball-dir', '0');
  await page.uncheck('#use-ball');
  await page.dispatchEvent('#use-ball', 'change');
  const h = await page.evaluate(() => window.bkDesigner.handlePosition(3, 'right_foot_pos', 'p2', 2));
  check(!!h, 'the kick phase right_foot_pos P2 z handle is drawn');
  await page.mouse.move(h.x, h.y);
  await page.mouse.down();
  await page.mouse.move(h.x, h.y - 6, { steps: 3 });
  await page.mouse.move(h.x, h.y - 12, { steps: 3 });
  await page.mouse.up();
  const doc1 = await page.evaluate(() => window.bkDesigner.doc());
  const z0 = doc0.phases[3].curves.right_foot_pos.p2[2], z1 = doc1.phases[3].curves.right_foot_pos.p2[2];
  const rest = JSON.parse(JSON.stringify(doc1));
  rest.phases[3].curves.right_foot_pos.p2[2] = z0;
  check(z1 > z0 && JSON.stringify(rest) === JSON.stringify(doc0), `dragging moved only that control point: z ${z0} -> ${z1} m`);
  check(!(await page.$eval('#status', (s) => s.classList.contains('error'))), `edit accepted: "${(await status()).slice(0, 80)}"`);
  // the joins stay C1 (equation 6): (P3 - P2) / d_k = (Q1 - Q0) / d_k+1 at every phase change
  const c1 = await page.evaluate(() => window.bkDesigner.controlPoints());
  let c1err = 0;
  for (let k = 0; k + 1 < c1.phases.length; ++k)
    for (let l = 0; l < 6; ++l)
      for (let a = 0; a < 3; ++a) {
        const P = c1.cp_authored[k][l], Q = c1.cp_authored[k + 1][l];
        c1err = Math.max(c1err, Math.abs(Q[0][a] - P[3][a]),
          Math.abs((P[3][a] - P[2][a]) / c1.phases[k].duration - (Q[1][a] - Q[0][a]) / c1.phases[k + 1].duration));
      }
  check(c1err < 1e-4, `after the drag every join is still C1: max velocity jump ${c1err.toExponential(1)} m/s or rad/s`);

  // 7a. drag the end of the kick phase in the curve plot: its duration (0.01 s steps), then undo
  const e3 = await page.evaluate(() => window.bkDesigner.handlePosition(3, null));
  await page.mouse.move(e3.x, e3.y);
  await page.mouse.down();
  await page.mouse.move(e3.x + 15, e3.y, { steps: 3 });
  await page.mouse.up();
  const dur = (await page.evaluate(() => window.bkDesigner.doc())).phases[3].duration;
  const total = await page.evaluate(() => window.bkDesigner.frames().slice(-1)[0][0]);
  check(dur > 0.15 && Math.abs(dur * 100 - Math.round(dur * 100)) < 1e-9 && Math.abs(total - (2.8 + dur)) < 1e-6,
    `dragging the kick phase's end: duration 0.15 -> ${dur} s, motion ${total.toFixed(2)} s`);
  await page.click('#undo-btn');
  check((await page.evaluate(() => window.bkDesigner.doc())).phases[3].duration === 0.15, 'undo restored the duration');

  // 7b. drag a control point in the 3D view: strike_out, right foot P3 (all three axes move
  // in the plane facing the camera); then undo it
  await page.click('#phase-table tbody tr:nth-child(3) td:nth-child(2)');
  const h3 = await page.evaluate(() => window.bkDesigner.handle3d('right_foot_pos|p3'));
  check(!!h3 && (await page.evaluate(() => window.bkDesigner.selectedPhase())) === 2, 'strike_out selected, its right_foot_pos P3 handle drawn in 3D');
  const docA = await page.evaluate(() => window.bkDesigner.doc());
  await page.mouse.move(h3.x, h3.y);
  await page.mouse.down();
  await page.mouse.move(h3.x + 5, h3.y - 4, { steps: 3 });
  await page.mouse.move(h3.x + 10, h3.y - 8, { steps: 3 });
  await page.mouse.up();
  const docB = await page.evaluate(() => window.bkDesigner.doc());
  const pA = docA.phases[2].curves.right_foot_pos.p3, pB = docB.phases[2].curves.right_foot_pos.p3;
  const restB = JSON.parse(JSON.stringify(docB));
  restB.phases[2].curves.right_foot_pos.p3 = pA;
  const moved = Math.hypot(pB[0] - pA[0], pB[1] - pA[1], pB[2] - pA[2]);
  check(moved > 0.003 && JSON.stringify(restB) === JSON.stringify(docA), `3D drag moved only strike_out right_foot_pos P3: [${pA}] -> [${pB}] (${(moved * 1000).toFixed(1)} mm)`);
  await page.click('#undo-btn');
  check(JSON.stringify(await page.evaluate(() => window.bkDesigner.doc())) === JSON.stringify(docA), 'undo took the 3D drag back in one step');

  // 8. save: validated by the WASM loader, diff shown, file written, checked by the CLI
  await page.click('#save-btn');
  const saveCheck = await page.textContent('#save-check');
  check(/WASM loader: ok \(kick_long, 7 phases/.test(saveCheck), `save dialog: "${saveCheck}"`);
  const diffAdds = await page.$$eval('#diff .add', (s) => s.map((x) => x.textContent.trim()));
  const diffDels = await page.$$eval('#diff .del', (s) => s.map((x) => x.textContent.trim()));
  check(diffAdds.length === 1 && diffDels.length === 1, `diff against the loaded file: ${diffDels.join(' | ')}  ->  ${diffAdds.join(' | ')}`);
  const [dl] = await Promise.all([page.waitForEvent('download'), page.click('#save-download')]);
  const saved = path.join(args.out, 'saved.json');
  await dl.saveAs(saved);
  const chk = spawnSync(args['motion-tool'], ['check', saved], { encoding: 'utf8' });
  check(chk.status === 0, `bezkick-motion check ${saved}: ${chk.error ? chk.error.message : chk.stdout.trim() + chk.stderr.trim()}`);
  const savedDoc = JSON.parse(fs.readFileSync(saved, 'utf8'));
  check(savedDoc.phases[3].curves.right_foot_pos.p2[2] === z1, 'the saved file carries the dragged value');
  // bezkickd loads it from its motion directory (exit 3 would mean the motions failed to load)
  const mdir = fs.mkdtempSync(path.join(path.resolve(args.out), 'saved-motions-'));
  fs.copyFileSync(saved, path.join(mdir, 'kick_long.json'));
  const daemon = spawnSync('tools/netns-run.sh', [args.bezkickd, '--motions', mdir, '--max-seconds', '0.5'], { encoding: 'utf8', timeout: 30000 });
  check(daemon.status === 0 && /1 motion\(s\) from/.test(daemon.stderr + daemon.stdout),
    `bezkickd --motions (the saved file): exit ${daemon.status}${daemon.status === 0 ? ', 1 motion loaded' : ': ' + (daemon.stderr || '').trim().split('\n').pop()}`);
  fs.rmSync(mdir, { recursive: true, force: true });
  await page.click('#save-close');

  // 9. mirror the motion (checked against the engine's bk_motion_mirror), then undo it
  const docEdited = await page.evaluate(() => window.bkDesigner.doc());
  await page.click('#mirror-btn');
  check(/mirrored for the left foot; the engine's bk_motion_mirror agrees exactly/.test(await status()), `mirror motion: "${(await status()).slice(0, 80)}"`);
  const mdoc = await page.evaluate(() => window.bkDesigner.doc());
  check(mdoc.kicking_foot === 'left' && mdoc.phases[1].stand === 'right', 'the mirrored motion kicks with the left foot, stands on the right');
  await page.click('#undo-btn');
  check(JSON.stringify(await page.evaluate(() => window.bkDesigner.doc())) === JSON.stringify(docEdited), 'undo restored the unmirrored motion');

  // 10. a broken file from the file picker: the loader's message, the loaded motion kept
  const bad = path.join(args.out, 'broken-motion.json');
  fs.writeFileSync(bad, JSON.stringify({ ...doc0, phases: [] }));
  await page.setInputFiles('#file-input', bad);
  await page.waitForFunction(() => document.getElementById('status').classList.contains('error'));
  check(/broken-motion\.json: phases/.test(await status()), `a broken file is refused: "${(await status()).slice(0, 80)}"`);
  check(JSON.stringify(await page.evaluate(() => window.bkDesigner.doc())) === JSON.stringify(docEdited), 'the loaded motion is kept');
  fs.rmSync(bad);
  // ... and undo of the drag brings the authored kick back for the screenshot
  await page.click('#undo-btn');
  check(JSON.stringify(await page.evaluate(() => window.bkDesigner.doc())) === JSON.stringify(doc0), 'undo of the drag restored the loaded motion');

  // 11. the screenshot: a ball, its region map, the kick under way
  await page.check('#use-ball');
  await page.fill('#ball-dir', '10');
  await page.press('#ball-dir', 'Tab');
  await page.click('#phase-table tbody tr:nth-child(4) td:nth-child(2)');
  check((await page.evaluate(() => window.bkDesigner.selectedPhase())) === 3, 'kick phase selected for the screenshot');
  await page.evaluate(() => { const s = document.getElementById('scrub'); s.value = 74; s.dispatchEvent(new Event('input')); });
  await page.screenshot({ path: path.join(args.out, 'screenshot.png') });
  check(errors.length === 0, `no page errors${errors.length ? ': ' + errors.join('; ') : ''}`);
} catch (e) {
  failures.push(String(e && e.stack || e));
  console.error(e);
} finally {
  if (ctx) await ctx.close();
  server.close();
  fs.rmSync(profile, { recursive: true, force: true });
}
if (failures.length) {
  console.error(`designer-test: ${failures.length} failure(s)`);
  process.exit(1);
}
console.log(`designer-test: all passed (${path.join(args.out, 'screenshot.png')}, joints.json, saved.json)`);
