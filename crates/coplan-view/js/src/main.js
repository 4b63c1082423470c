// The viewer of `coplanc view`: reads the page data (crates/coplan-view/src/data.rs),
// draws the cell with three.js and replays the motion. Bundled by ../build.sh.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { ConvexGeometry } from 'three/addons/geometries/ConvexGeometry.js';
import { drawClearance, clearanceAt, timeAtPlotX } from './plot.js';

const ROBOT_COLORS = [0xe07a2f, 0x3b7dd8, 0x8e5bd6, 0x2aa198];
const OBSTACLE_COLOR = 0x9aa0a6;
const OBJECT_COLOR = 0xd4a017;
const START_COLOR = 0x22aa44;
const GOAL_COLOR = 0xdd3344;
const GOAL_SPACE_COLOR = 0x8e44ad;
const GOAL_SPACE_SIZE = 0.06;
const SPEEDS = [0.1, 0.25, 0.5, 1, 2, 4];

performance.mark('coplan-view:script');
const data = JSON.parse(document.getElementById('coplan-view-data').textContent);
const motion = data.motion;
const frameCount = motion.times.length;
const duration = motion.duration;

function pose(group, p) {
  group.position.set(p[0], p[1], p[2]);
  group.quaternion.set(p[3], p[4], p[5], p[6]);
}

function geometryOf(shape) {
  switch (shape.kind) {
    case 'box':
      return new THREE.BoxGeometry(shape.size[0], shape.size[1], shape.size[2]);
    case 'cylinder':
      // three's cylinders stand along y; the cell's along z.
      return new THREE.CylinderGeometry(shape.radius, shape.radius, shape.length, 28).rotateX(Math.PI / 2);
    case 'sphere':
      return new THREE.SphereGeometry(shape.radius, 24, 16);
    case 'mesh': {
      const points = [];
      for (let i = 0; i + 2 < shape.vertices.length; i += 3) {
        points.push(new THREE.Vector3(shape.vertices[i], shape.vertices[i + 1], shape.vertices[i + 2]));
      }
      return new ConvexGeometry(points);
    }
    default:
      return null;
  }
}

function material(color, ghost) {
  return new THREE.MeshLambertMaterial({
    color,
    transparent: ghost,
    opacity: ghost ? 0.3 : 1,
    depthWrite: !ghost,
  });
}

// A group holding the body's shapes (and its named frames as small axes).
function bodyGroup(body, kind, mat, withFrames) {
  const group = new THREE.Group();
  group.name = body.name;
  group.userData = { kind, name: body.name };
  for (const shape of body.shapes) {
    const geometry = geometryOf(shape);
    if (!geometry) continue;
    const mesh = new THREE.Mesh(geometry, mat);
    pose(mesh, shape.pose);
    group.add(mesh);
  }
  if (withFrames) {
    for (const f of body.frames) {
      const axes = new THREE.AxesHelper(0.08);
      axes.name = `${body.name}.${f.name}`;
      axes.userData = { kind: 'frame', name: axes.name };
      pose(axes, f.pose);
      group.add(axes);
    }
  }
  if (body.pose) pose(group, body.pose);
  return group;
}

const container = document.getElementById('scene');
const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio || 1);
container.appendChild(renderer.domElement);
performance.mark('coplan-view:renderer');
const scene = new THREE.Scene();
scene.background = new THREE.Color(0xf4f5f7);
scene.add(new THREE.HemisphereLight(0xffffff, 0x808890, 2.2));
const sun = new THREE.DirectionalLight(0xffffff, 1.6);
sun.position.set(2, -3, 5);
scene.add(sun);

// Robots: one group per robot, one child group per body.
const robotBodies = [];
data.robots.forEach((robot, r) => {
  const group = new THREE.Group();
  group.name = robot.name;
  group.userData = { kind: 'robot', name: robot.name };
  const link = material(ROBOT_COLORS[r % ROBOT_COLORS.length], false);
  const tool = material(new THREE.Color(ROBOT_COLORS[r % ROBOT_COLORS.length]).multiplyScalar(0.6), false);
  for (const body of robot.bodies) {
    const g = bodyGroup(body, 'robot-body', body.name.endsWith('/tool') ? tool : link, false);
    group.add(g);
    robotBodies.push(g);
  }
  scene.add(group);
});
const obstacleMaterial = material(OBSTACLE_COLOR, false);
for (const o of data.obstacles) scene.add(bodyGroup(o, 'obstacle', obstacleMaterial, true));
let objectGroup = null;
if (data.object) {
  objectGroup = bodyGroup(data.object, 'object', material(OBJECT_COLOR, false), true);
  scene.add(objectGroup);
  for (const [which, p, color] of [['START', data.start, START_COLOR], ['GOAL', data.goal, GOAL_COLOR]]) {
    if (!p) continue;
    const ghost = bodyGroup({ ...data.object, name: `${data.object.name} ${which}`, pose: p }, 'ghost', material(color, true), false);
    ghost.userData.which = which;
    scene.add(ghost);
  }
}
if (data.object && frameCount > 1) {
  const points = [];
  for (let i = 0; i < frameCount; i++) {
    const o = motion.object;
    points.push(new THREE.Vector3(o[7 * i], o[7 * i + 1], o[7 * i + 2]));
  }
  const path = new THREE.Line(new THREE.BufferGeometry().setFromPoints(points), new THREE.LineBasicMaterial({ color: 0x444444 }));
  path.userData = { kind: 'path' };
  scene.add(path);
}

// The planner's intermediate goal spaces: a translucent cube at each one's
// point, its edges drawn through everything (the rotation it leaves free is
// not drawn).
const goalSpaceMaterial = material(GOAL_SPACE_COLOR, true);
const goalSpaceEdges = new THREE.LineBasicMaterial({ color: GOAL_SPACE_COLOR, depthTest: false, transparent: true });
data.goalSpaces.forEach((g, k) => {
  const geometry = new THREE.BoxGeometry(GOAL_SPACE_SIZE, GOAL_SPACE_SIZE, GOAL_SPACE_SIZE);
  const cube = new THREE.Mesh(geometry, goalSpaceMaterial);
  cube.add(new THREE.LineSegments(new THREE.EdgesGeometry(geometry), goalSpaceEdges));
  cube.position.set(g.position[0], g.position[1], g.position[2]);
  cube.name = `goal space ${k + 1}`;
  cube.userData = { kind: 'goal-space', name: cube.name };
  scene.add(cube);
});

performance.mark('coplan-view:scene');

// Pose of every moving body at time t: frames are interpolated (lerp, slerp).
const qa = new THREE.Quaternion();
const qb = new THREE.Quaternion();
function frameAt(t) {
  if (frameCount <= 1 || t <= motion.times[0]) return [0, 0];
  if (t >= motion.times[frameCount - 1]) return [frameCount - 1, 0];
  let lo = 0;
  let hi = frameCount - 1;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (motion.times[mid] <= t) lo = mid; else hi = mid;
  }
  return [lo, (t - motion.times[lo]) / (motion.times[hi] - motion.times[lo])];
}
function place(group, values, stride, index, k, alpha) {
  const a = index * stride + 7 * k;
  const b = Math.min(index + 1, frameCount - 1) * stride + 7 * k;
  group.position.set(
    values[a] + (values[b] - values[a]) * alpha,
    values[a + 1] + (values[b + 1] - values[a + 1]) * alpha,
    values[a + 2] + (values[b + 2] - values[a + 2]) * alpha,
  );
  qa.set(values[a + 3], values[a + 4], values[a + 5], values[a + 6]);
  qb.set(values[b + 3], values[b + 4], values[b + 5], values[b + 6]);
  group.quaternion.copy(alpha === 0 ? qa : qa.slerp(qb, alpha)).normalize();
}

// The formal time at real time t (linear between frames), or null.
function formalAt(t) {
  if (!motion.formal.length) return null;
  const [index, alpha] = frameAt(t);
  const next = Math.min(index + 1, motion.formal.length - 1);
  return motion.formal[index] + (motion.formal[next] - motion.formal[index]) * alpha;
}

let time = 0;
let playing = false;
let speed = 1;
function applyTime(t) {
  time = Math.min(Math.max(t, 0), duration);
  const [index, alpha] = frameAt(time);
  const stride = 7 * robotBodies.length;
  robotBodies.forEach((g, k) => place(g, motion.bodies, stride, index, k, alpha));
  if (objectGroup && motion.object.length) place(objectGroup, motion.object, 7, index, 0, alpha);
}

// Camera on the cell's bounding box, z up.
applyTime(0);
const box = new THREE.Box3().setFromObject(scene);
const center = box.getCenter(new THREE.Vector3());
const size = Math.max(box.getSize(new THREE.Vector3()).length(), 0.5);
const camera = new THREE.PerspectiveCamera(40, 1, 0.01, 100);
camera.up.set(0, 0, 1);
camera.position.set(center.x + 0.45 * size, center.y - 0.8 * size, center.z + 0.45 * size);
const controls = new OrbitControls(camera, renderer.domElement);
controls.target.copy(center);
controls.update();
const grid = new THREE.GridHelper(Math.ceil(size * 1.5), Math.ceil(size * 1.5) * 4, 0xb0b4ba, 0xd5d8dc);
grid.rotateX(Math.PI / 2);
scene.add(grid);

// Controls, time read-out, clearance plot.
const hud = document.getElementById('hud');
const bar = document.getElementById('controls');
const plot = document.getElementById('plot');
bar.innerHTML = `<button id="play" type="button">▶</button>
<input id="slider" type="range" min="0" max="${Math.round(duration * 1000)}" step="1" value="0">
<span id="clock"></span>
<label>speed <select id="speed">${SPEEDS.map((s) => `<option value="${s}"${s === 1 ? ' selected' : ''}>${s}×</option>`).join('')}</select></label>`;
const playButton = document.getElementById('play');
const slider = document.getElementById('slider');
const clock = document.getElementById('clock');
const static_ = frameCount <= 1;
playButton.disabled = static_;
slider.disabled = static_;
if (!motion.clearance) plot.style.display = 'none';

function text(s) {
  return String(s).replace(/[&<>]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;' })[c]);
}
function updateReadout() {
  slider.value = String(Math.round(time * 1000));
  const formal = formalAt(time);
  clock.textContent = (static_ ? 'START' : `${time.toFixed(3)} / ${duration.toFixed(3)} s`) +
    (formal === null ? '' : ` · t = ${formal.toFixed(3)}`);
  const c = clearanceAt(motion, time);
  const states = 'kinematic states: ' +
    data.robots.map((r) => `${text(r.name)}${r.state ? ` <i>${text(r.state)}</i>` : ''}`).join(' · ');
  const passed = formal === null ? 0 : data.goalSpaces.filter((g) => g.reachedT <= formal + 1e-9).length;
  const spaces = data.goalSpaces.length
    ? `<br><span style="color:#8e44ad">${data.goalSpaces.length} intermediate goal space${data.goalSpaces.length > 1 ? 's' : ''}</span>` +
      ` (${passed} passed; free ${text(data.goalSpaces[0].free.join(' ') || 'nothing')})`
    : '';
  const samples = motion.samples ? `, ${motion.samples} samples shown as ${frameCount} frames` : '';
  const ghosts = [data.start && '<span style="color:#22aa44">START</span>', data.goal && '<span style="color:#dd3344">GOAL</span>']
    .filter(Boolean).join(' ');
  hud.innerHTML = `<b>${text(data.task)}</b> in <b>${text(data.cell)}</b>${samples}<br>${states}` +
    (ghosts ? `<br>${ghosts}` : '') + spaces +
    (c ? `<br>clearance ${c.distanceMm.toFixed(1)} mm: ${text(c.a)} – ${text(c.b)}` : '');
  if (motion.clearance) drawClearance(plot, motion, time);
}

function resize() {
  const w = container.clientWidth;
  const h = container.clientHeight;
  renderer.setSize(w, h);
  camera.aspect = w / Math.max(h, 1);
  camera.updateProjectionMatrix();
  if (motion.clearance) drawClearance(plot, motion, time);
  schedule();
}
window.addEventListener('resize', resize);

function render() {
  renderer.render(scene, camera);
}
function setTime(s) {
  applyTime(s);
  updateReadout();
  render();
}
function setPlaying(on) {
  playing = on && !static_;
  if (playing && time >= duration) applyTime(0);
  playButton.textContent = playing ? '❚❚' : '▶';
  last = 0;
  if (playing) schedule();
}
playButton.addEventListener('click', () => setPlaying(!playing));
slider.addEventListener('input', () => {
  setPlaying(false);
  setTime(Number(slider.value) / 1000);
});
document.getElementById('speed').addEventListener('change', (e) => {
  speed = Number(e.target.value);
});
plot.addEventListener('click', (e) => {
  setPlaying(false);
  setTime(timeAtPlotX(plot, motion, e.offsetX));
});
controls.addEventListener('change', schedule);

// Frames are drawn on demand: while playing, and after a change.
let last = 0;
let scheduled = false;
function tick(now) {
  scheduled = false;
  if (playing) {
    const dt = last ? (now - last) / 1000 : 0;
    last = now;
    applyTime(time + dt * speed);
    if (time >= duration) setPlaying(false);
    updateReadout();
    schedule();
  }
  render();
}
function schedule() {
  if (!scheduled) {
    scheduled = true;
      }
}

// The page's state, for tests and tools (docs/view.md).
function members(kind) {
  return scene.children
    .filter((g) => g.userData.kind === kind)
    .map((g) => {
      let meshes = 0;
      g.traverse((m) => { if (m.isMesh) meshes += 1; });
      return { name: g.userData.name, meshes, bodies: g.children.filter((c) => c.userData.kind === 'robot-body').length };
    });
}
function objectPose() {
  if (!objectGroup) return null;
  objectGroup.updateWorldMatrix(true, false);
  const p = new THREE.Vector3();
  const q = new THREE.Quaternion();
  objectGroup.matrixWorld.decompose(p, q, new THREE.Vector3());
  return { position: [p.x, p.y, p.z], quaternion: [q.x, q.y, q.z, q.w] };
}
const frames = [];
scene.traverse((o) => { if (o.userData.kind === 'frame') frames.push(o.name); });

resize();
performance.mark('coplan-view:layout');
setTime(0);
performance.mark('coplan-view:first-frame');
window.coplanView = {
  task: data.task,
  cell: data.cell,
  kind: data.kind,
  robots: data.robots.map((r, i) => ({ ...members('robot')[i], state: r.state })),
  objects: members('object'),
  obstacles: members('obstacle'),
  ghosts: members('ghost').map((g) => g.name),
  frames,
  duration,
  frameCount,
  samples: motion.samples,
  start: data.start,
  goal: data.goal,
  goalSpaces: members('goal-space').map((g, k) => ({ ...g, ...data.goalSpaces[k] })),
  states: data.robots.map((r) => (r.state ? `${r.name} ${r.state}` : null)),
  time: () => time,
  formalTime: () => formalAt(time),
  setTime,
  play: () => setPlaying(true),
  pause: () => setPlaying(false),
  setSpeed: (s) => { speed = s; },
  objectPose,
  clearance: () => clearanceAt(motion, time),
  ready: true,
};
performance.mark('coplan-view:ready');
