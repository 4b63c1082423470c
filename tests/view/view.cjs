// Opens `coplanc view` pages in headless Chromium (Debian's /usr/bin/chromium,
// driven by playwright-core) and checks them against the program `coplanc
// build` wrote (run by run.sh):
//   - the scene holds every robot, the object and every obstacle of the
//     program's cell (the program lists them), each with drawn meshes;
//   - at the end of the motion the object is at the GOAL within 1 mm / 0.1°:
//     the program's result record (as `coplanc verify` reads it) and, when the
//     task fixes one, the GOAL of the task page (computed from the task alone);
//   - the planner's intermediate goal spaces are drawn where the program's
//     planning record puts them, the formal time at the slider follows the
//     record (0 at START, 1 at the end, the record's value mid-motion) and
//     the kinematic states are the program's;
//   - no console errors, no network request; the time to open is measured
//     (from navigation to `coplanView.ready`; VIEW_MAX_OPEN_MS bounds it);
//   - a screenshot (640×400) is saved.
// Usage: node view.cjs --out SUMMARY.json --shots DIR TASK:PAGE:TASK_PAGE:PROGRAM.json ...
'use strict';
const fs = require('fs');
const path = require('path');
const { chromium } = require('playwright-core');

const CHROMIUM = process.env.COPLAN_CHROMIUM || '/usr/bin/chromium';
const POSITION_TOLERANCE_M = 1e-3;
const ANGLE_TOLERANCE_RAD = (0.1 * Math.PI) / 180;

const argv = process.argv.slice(2);
const opt = (name) => {
  const i = argv.indexOf(name);
  return i >= 0 ? argv.splice(i, 2)[1] : undefined;
};
const summaryFile = opt('--out');
const shots = opt('--shots');
const cases = argv.map((a) => {
  const [task, page, taskPage, program] = a.split(':');
  return { task, page, taskPage, program };
});

// Paul RPY (T = Rz·Ry·Rx) as a quaternion [x, y, z, w].
function quatRpy([rx, ry, rz]) {
  const [cx, sx] = [Math.cos(rx / 2), Math.sin(rx / 2)];
  const [cy, sy] = [Math.cos(ry / 2), Math.sin(ry / 2)];
  const [cz, sz] = [Math.cos(rz / 2), Math.sin(rz / 2)];
  return [
    sx * cy * cz - cx * sy * sz,
    cx * sy * cz + sx * cy * sz,
    cx * cy * sz - sx * sy * cz,
    cx * cy * cz + sx * sy * sz,
  ];
}
function rotate([x, y, z, w], v) {
  const t = [2 * (y * v[2] - z * v[1]), 2 * (z * v[0] - x * v[2]), 2 * (x * v[1] - y * v[0])];
  return [
    v[0] + w * t[0] + (y * t[2] - z * t[1]),
    v[1] + w * t[1] + (z * t[0] - x * t[2]),
    v[2] + w * t[2] + (x * t[1] - y * t[0]),
  ];
}
function inverse({ position, quaternion: [x, y, z, w] }) {
  const q = [-x, -y, -z, w];
  return { position: rotate(q, position).map((c) => -c), quaternion: q };
}
function poseError(a, b) {
  const d = Math.hypot(...a.position.map((c, i) => c - b.position[i]));
  const dot = Math.abs(a.quaternion.reduce((s, c, i) => s + c * b.quaternion[i], 0));
  return { positionMm: d * 1000, angleDeg: (2 * Math.acos(Math.min(1, dot)) * 180) / Math.PI };
}
const within = (e) => e.positionMm <= POSITION_TOLERANCE_M * 1000 && e.angleDeg <= (ANGLE_TOLERANCE_RAD * 180) / Math.PI;
const fromArray7 = (p) => ({ position: p.slice(0, 3), quaternion: p.slice(3, 7) });

function check(ok, message, failures) {
  if (!ok) failures.push(message);
}

async function openPage(browser, file) {
  const page = await browser.newPage({ viewport: { width: 640, height: 400 } });
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  page.on('request', (r) => { if (!r.url().startsWith('file:')) errors.push(`network request: ${r.url()}`); });
  const t0 = Date.now();
  await page.goto(`file://${path.resolve(file)}`, { waitUntil: 'load' });
  await page.waitForFunction(() => window.coplanView && window.coplanView.ready, null, { timeout: 30_000 });
  const openMs = Date.now() - t0;
  return { page, errors, openMs };
}

// The page's goal spaces, formal times and kinematic states, read back.
async function readPlanning(page) {
  return page.evaluate(() => {
    const v = window.coplanView;
    const formalAt = (s) => { v.setTime(s); return v.formalTime(); };
    const mid = v.duration / 2;
    return {
      goalSpaces: v.goalSpaces,
      states: v.states,
      clock: (v.setTime(mid), document.getElementById('clock').textContent),
      hud: document.getElementById('hud').textContent,
      formal: { start: formalAt(0), mid: formalAt(mid), end: formalAt(v.duration) },
      mid,
    };
  });
}

// The formal time of the program's sample at real time s (linear between samples).
function recordFormalAt(program, s) {
  const samples = program.trajectory.samples;
  const formal = program.planning.formal_time;
  let k = samples.findIndex((x) => x.time_s >= s);
  if (k <= 0) return formal[Math.max(k, 0)];
  const [a, b] = [samples[k - 1].time_s, samples[k].time_s];
  return formal[k - 1] + ((formal[k] - formal[k - 1]) * (s - a)) / (b - a);
}

function checkPlanningRecord(seen, program, failures) {
  const record = program.planning;
  check(record && record.formal_time.length === program.trajectory.samples.length, 'the program records a formal time per sample', failures);
  if (!record) return;
  const spaces = record.goal_spaces;
  check(seen.goalSpaces.length === spaces.length, `${seen.goalSpaces.length} goal spaces drawn, the program has ${spaces.length}`, failures);
  spaces.forEach((g, k) => {
    const drawn = seen.goalSpaces[k];
    if (!drawn) return;
    const point = [0, 1, 2].map((i) => (g.dofs[i] === null ? g.reached.translation_m[i] : g.dofs[i]));
    const offMm = Math.hypot(...point.map((c, i) => c - drawn.position[i])) * 1000;
    check(drawn.meshes > 0 && offMm <= POSITION_TOLERANCE_M * 1000, `goal space ${k + 1} drawn ${offMm.toFixed(3)} mm off (${drawn.meshes} meshes)`, failures);
    check(Math.abs(drawn.reachedT - g.reached_t) < 1e-5, `goal space ${k + 1} reached at t = ${drawn.reachedT}, the program says ${g.reached_t}`, failures);
  });
  if (spaces.length) check(/intermediate goal space/.test(seen.hud), `the info panel names the goal spaces: ${seen.hud}`, failures);
  check(Math.abs(seen.formal.start) < 1e-6 && Math.abs(seen.formal.end - 1) < 1e-6, `formal time ${seen.formal.start} at START and ${seen.formal.end} at the end`, failures);
  // Frames are sparser than samples: the page interpolates between frames.
  const expected = recordFormalAt(program, seen.mid);
  check(Math.abs(seen.formal.mid - expected) < 2e-3, `formal time mid-motion ${seen.formal.mid}, the program's ${expected}`, failures);
  check(/t = \d\.\d{3}/.test(seen.clock), `the slider shows the formal time: ${seen.clock}`, failures);
  const states = program.robots.map((r) => `${r.name} ${r.kinematic_state}`);
  check(JSON.stringify(seen.states) === JSON.stringify(states), `kinematic states ${JSON.stringify(seen.states)} != ${JSON.stringify(states)}`, failures);
  check(states.every((s) => seen.hud.includes(s)), `the info panel names the kinematic states: ${seen.hud}`, failures);
}

async function checkCase(browser, c) {
  const failures = [];
  const program = JSON.parse(fs.readFileSync(c.program, 'utf8')).program;
  const { page, errors, openMs } = await openPage(browser, c.page);
  const view = await page.evaluate(() => {
    const v = window.coplanView;
    return { robots: v.robots, objects: v.objects, obstacles: v.obstacles, duration: v.duration, frameCount: v.frameCount, frames: v.frames };
  });
  // The scene holds what the cell holds.
  const names = (xs) => xs.filter((x) => x.meshes > 0).map((x) => x.name).sort();
  const expectRobots = program.robots.map((r) => r.name).sort();
  const expectObstacles = program.obstacles.map((o) => o.name).sort();
  const expectObjects = program.objects.map((o) => o.name).sort();
  check(JSON.stringify(names(view.robots)) === JSON.stringify(expectRobots), `robots ${names(view.robots)} != ${expectRobots}`, failures);
  check(view.robots.every((r) => r.bodies >= 6), `every robot has its links: ${JSON.stringify(view.robots)}`, failures);
  check(JSON.stringify(names(view.obstacles)) === JSON.stringify(expectObstacles), `obstacles ${names(view.obstacles)} != ${expectObstacles}`, failures);
  check(JSON.stringify(names(view.objects)) === JSON.stringify(expectObjects), `objects ${names(view.objects)} != ${expectObjects}`, failures);
  const samples = program.trajectory.samples;
  const programDuration = samples[samples.length - 1].time_s;
  check(Math.abs(view.duration - programDuration) < 1e-9, `duration ${view.duration} != ${programDuration}`, failures);
  // START at 0, GOAL at the end.
  await page.evaluate(() => window.coplanView.setTime(0));
  const atStart = await page.evaluate(() => window.coplanView.objectPose());
  const o = program.objects[0].world_from_object;
  const startError = poseError(atStart, { position: o.translation_m, quaternion: quatRpy(o.rpy_rad) });
  check(within(startError), `START missed by ${JSON.stringify(startError)}`, failures);
  await page.evaluate(() => window.coplanView.setTime(window.coplanView.duration));
  const atEnd = await page.evaluate(() => window.coplanView.objectPose());
  const g = program.result.relations[0].pose;
  const goal = { position: g.translation_m, quaternion: quatRpy(g.rpy_rad) };
  const goalError = [poseError(atEnd, goal), poseError(atEnd, inverse(goal))]
    .sort((a, b) => a.positionMm - b.positionMm)[0];
  check(within(goalError), `GOAL (result record) missed by ${JSON.stringify(goalError)}`, failures);
  checkPlanningRecord(await readPlanning(page), program, failures);
  // The task's own GOAL, from the task page (no build involved).
  const task = await openPage(browser, c.taskPage);
  const taskGoal = await task.page.evaluate(() => window.coplanView.goal);
  let taskGoalError = null;
  if (taskGoal) {
    taskGoalError = poseError(atEnd, fromArray7(taskGoal));
    check(within(taskGoalError), `GOAL (task) missed by ${JSON.stringify(taskGoalError)}`, failures);
  }
  const taskView = await task.page.evaluate(() => ({ robots: window.coplanView.robots, obstacles: window.coplanView.obstacles, objects: window.coplanView.objects }));
  check(names(taskView.obstacles).length === expectObstacles.length && names(taskView.robots).length === expectRobots.length && names(taskView.objects).length === 1,
    `task page holds the cell: ${JSON.stringify(taskView)}`, failures);
  await task.page.close();
  errors.push(...task.errors);
  // The screenshot, in the middle of the motion.
  if (shots) {
    await page.evaluate(() => window.coplanView.setTime(window.coplanView.duration / 2));
    fs.mkdirSync(shots, { recursive: true });
    await page.screenshot({ path: path.join(shots, `${c.task}.png`) });
  }
  await page.close();
  check(errors.length === 0, `console errors: ${errors.join(' | ')}`, failures);
  const maxOpenMs = Number(process.env.VIEW_MAX_OPEN_MS || 0);
  check(!maxOpenMs || openMs <= maxOpenMs, `opened in ${openMs} ms, more than VIEW_MAX_OPEN_MS = ${maxOpenMs}`, failures);
  const bytes = fs.statSync(c.page).size;
  const goalSpaces = (program.planning || { goal_spaces: [] }).goal_spaces.length;
  return { task: c.task, bytes, openMs, taskOpenMs: task.openMs, frames: view.frameCount, samples: samples.length, goalSpaces, goalError, taskGoalError, failures };
}

(async () => {
  const browser = await chromium.launch({
    executablePath: CHROMIUM,
    headless: true,
    // WebGL on the CPU (no GPU in CI).
    args: ['--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist', '--no-sandbox'],
  });
  const results = [];
  let blankMs = null;
  try {
    // The same measurement on an empty page: what the machine and browser take anyway.
    const blank = path.join(require('os').tmpdir(), `coplan-view-blank-${process.pid}.html`);
    fs.writeFileSync(blank, '<!DOCTYPE html><script>window.coplanView = { ready: true }</script>');
    const b = await openPage(browser, blank);
    blankMs = b.openMs;
    await b.page.close();
    fs.rmSync(blank);
    for (const c of cases) results.push(await checkCase(browser, c));
  } finally {
    await browser.close();
  }
  console.log(`[view test] an empty page opens in ${blankMs} ms`);
  for (const r of results) {
    console.log(`[view test] ${r.task}: ${(r.bytes / 1e6).toFixed(2)} MB, opened in ${r.openMs} ms, ${r.frames} frames of ${r.samples} samples, ${r.goalSpaces} goal spaces, ` +
      `GOAL off by ${r.goalError.positionMm.toFixed(4)} mm / ${r.goalError.angleDeg.toFixed(4)}°` +
      (r.taskGoalError ? ` (task GOAL ${r.taskGoalError.positionMm.toFixed(4)} mm / ${r.taskGoalError.angleDeg.toFixed(4)}°)` : '') +
      (r.failures.length ? `\n  FAILED: ${r.failures.join('\n  FAILED: ')}` : ': ok'));
  }
  if (summaryFile) fs.writeFileSync(summaryFile, JSON.stringify({ blankMs, results }, null, 2));
  process.exit(results.every((r) => r.failures.length === 0) ? 0 : 1);
})().catch((e) => {
  console.error(e);
  process.exit(1);
});
