// The tetherplan view page (docs/viewer.md): a plan, its scene and its flights in three.js.
// Everything the page shows comes from the JSON block `tetherplan-data` that `tetherplan view`
// wrote; nothing is fetched.  window.tetherplanView is what the browser test reads back.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

const data = JSON.parse(document.getElementById('tetherplan-data').textContent);
const api = { ready: false, error: null };
window.tetherplanView = api;

// The reel frame is x east, y up, z north (left-handed); three.js is right-handed with y up, so
// north is three's -z.  Every reel-frame point goes through here, and back through reelFrame().
const toThree = (x, y, z) => new THREE.Vector3(x, y, -z);
const reelFrame = (v) => [v.x, v.y, -v.z];
function flatToThree(flat) {
  const out = new Float32Array(flat.length);
  for (let i = 0; i < flat.length; i += 3) {
    out[i] = flat[i];
    out[i + 1] = flat[i + 1];
    out[i + 2] = -flat[i + 2];
  }
  return out;
}

const COLORS = {
  reference: 0x111111, position: 0xe66101, velocity: 0x1f78b4, acceptance: 0x999999,
  obstacle: 0x7f7f7f, cone: 0xd62728, limits: 0x6a3d9a, reel: 0x333333, incomplete: 0xdd0000,
  tether: 0x444444, contact: 0xff7f00,
};
// Trials: hues a golden angle apart, so neighbours differ however many there are.
const trialColor = (k) => new THREE.Color().setHSL(((k * 0.381966) % 1 + 1) % 1, 0.75, 0.45);
const hex = (c) => '#' + new THREE.Color(c).getHexString();
const fmt = (v, digits) => (v === null || v === undefined || !Number.isFinite(v) ? '\u2014' : v.toFixed(digits));

function tag(kind, object) {
  object.userData.kind = kind;
  return object;
}

function line(points, color, kind, dashed) {
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(points, 3));
  const material = dashed
    ? new THREE.LineDashedMaterial({ color, dashSize: 0.06, gapSize: 0.04 })
    : new THREE.LineBasicMaterial({ color });
  const l = new THREE.Line(geometry, material);
  if (dashed) l.computeLineDistances();
  return tag(kind, l);
}

function translucent(color, opacity) {
  return new THREE.MeshLambertMaterial({ color, transparent: true, opacity, depthWrite: false, side: THREE.DoubleSide });
}

function label(text, color) {
  const canvas = document.createElement('canvas');
  const ctx = canvas.getContext('2d');
  ctx.font = 'bold 28px sans-serif';
  canvas.width = Math.ceil(ctx.measureText(text).width) + 12;
  canvas.height = 40;
  ctx.font = 'bold 28px sans-serif';
  ctx.fillStyle = 'rgba(255,255,255,0.85)';
  ctx.fillRect(0, 0, canvas.width, canvas.height);
  ctx.fillStyle = color;
  ctx.fillText(text, 6, 30);
  const sprite = new THREE.Sprite(new THREE.SpriteMaterial({ map: new THREE.CanvasTexture(canvas), depthTest: false }));
  sprite.scale.set(canvas.width / canvas.height * 0.12, 0.12, 1);
  sprite.renderOrder = 10;
  return sprite;
}

// ---------------------------------------------------------------------------------------------
// The scene
const container = document.getElementById('view');
let renderer;
try {
  renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
} catch (e) {
  api.error = 'WebGL is not available: ' + e.message;
  document.getElementById('message').textContent = api.error;
  throw e;
}
renderer.setPixelRatio(window.devicePixelRatio || 1);
container.appendChild(renderer.domElement);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0xf4f4f2);
scene.add(new THREE.AmbientLight(0xffffff, 1.6));
const sun = new THREE.DirectionalLight(0xffffff, 1.4);
sun.position.set(3, 8, 5);
scene.add(sun);

const s = data.scene;
const groups = {};
for (const name of ['limits', 'cone', 'obstacles', 'acceptance', 'sensed']) {
  groups[name] = new THREE.Group();
  scene.add(groups[name]);
}

// The extent of what is flown: the camera frames it, the grid and the cone are sized by it.
const box = new THREE.Box3();
box.expandByPoint(new THREE.Vector3(0, 0, 0));
const expandFlat = (flat) => {
  for (let i = 0; i < flat.length; i += 3) box.expandByPoint(toThree(flat[i], flat[i + 1], flat[i + 2]));
};
expandFlat(data.plan.reference);
for (const w of data.plan.waypoints) box.expandByPoint(toThree(...w.p));
for (const t of data.trials) expandFlat(t.truth);
for (const o of s.obstacles) {
  if (o.type === 'box') {
    box.expandByPoint(toThree(...o.min));
    box.expandByPoint(toThree(...o.max));
  } else {
    box.expandByPoint(toThree(o.base[0] - o.radius, o.base[1], o.base[2] - o.radius));
    box.expandByPoint(toThree(o.base[0] + o.radius, o.base[1] + o.height, o.base[2] + o.radius));
  }
}
const size = box.getSize(new THREE.Vector3());
const center = box.getCenter(new THREE.Vector3());
const extent = Math.max(1, size.x, size.y, size.z);

// The reel and the ground (y = 0), 1 m cells.
const reach = Math.ceil(Math.max(Math.abs(box.min.x), Math.abs(box.max.x), Math.abs(box.min.z), Math.abs(box.max.z)) + 1);
scene.add(tag('ground', new THREE.GridHelper(2 * reach, 2 * reach, 0x999999, 0xd0d0d0)));
// Which way is north and east on the ground (the reel frame's +z and +x).
for (const [text, x, z] of [['N', 0, reach], ['E', reach, 0]]) {
  const mark = tag('compass', label(text, '#555'));
  mark.position.copy(toThree(x, 0.05, z));
  mark.scale.multiplyScalar(Math.max(1.5, reach / 2));
  scene.add(mark);
}
const reel = new THREE.Mesh(new THREE.CylinderGeometry(0.12, 0.12, 0.08, 24), new THREE.MeshLambertMaterial({ color: COLORS.reel }));
reel.position.y = -0.04;
scene.add(tag('reel', reel));

// The tether's length limits: spheres round the reel, the upper halves (the UAV flies above y = 0).
for (const [radius, opacity] of [[s.min_length_m, 0.18], [s.max_length_m, 0.06]]) {
  const sphere = new THREE.Mesh(new THREE.SphereGeometry(radius, 48, 16, 0, 2 * Math.PI, 0, Math.PI / 2),
    translucent(COLORS.limits, opacity));
  groups.limits.add(tag('length-limit', sphere));
}

// The singular cone: elevation above 90 deg - kappa, a vertical cone with its apex at the reel.
{
  const h = Math.min(s.max_length_m, Math.max(box.max.y, 1) * 1.25);
  const radius = h * Math.tan(s.singular_cone_half_angle_deg * Math.PI / 180);
  const geometry = new THREE.ConeGeometry(radius, h, 48, 1, true);
  geometry.rotateX(Math.PI);          // apex down
  geometry.translate(0, h / 2, 0);    // apex at the reel
  groups.cone.add(tag('singular-cone', new THREE.Mesh(geometry, translucent(COLORS.cone, 0.22))));
}

// Obstacles: translucent solids with their edges.
for (const o of s.obstacles) {
  let geometry;
  const at = new THREE.Vector3();
  if (o.type === 'box') {
    const a = toThree(...o.min), b = toThree(...o.max);
    geometry = new THREE.BoxGeometry(Math.abs(b.x - a.x), Math.abs(b.y - a.y), Math.abs(b.z - a.z));
    at.addVectors(a, b).multiplyScalar(0.5);
  } else {
    geometry = new THREE.CylinderGeometry(o.radius, o.radius, o.height, 32);
    at.copy(toThree(o.base[0], o.base[1] + o.height / 2, o.base[2]));
  }
  const mesh = new THREE.Mesh(geometry, translucent(COLORS.obstacle, 0.45));
  mesh.position.copy(at);
  mesh.add(new THREE.LineSegments(new THREE.EdgesGeometry(geometry), new THREE.LineBasicMaterial({ color: 0x333333 })));
  groups.obstacles.add(tag('obstacle', mesh));
}

// The reference and the waypoints, coloured by the mode of the leg ending at each.
scene.add(line(flatToThree(data.plan.reference), COLORS.reference, 'reference'));
const dot = new THREE.SphereGeometry(Math.max(0.03, extent / 150), 12, 8);
for (const w of data.plan.waypoints) {
  const mesh = new THREE.Mesh(dot, new THREE.MeshLambertMaterial({ color: COLORS[w.mode] }));
  mesh.position.copy(toThree(...w.p));
  scene.add(tag('waypoint', mesh));
  const sphere = new THREE.Mesh(new THREE.SphereGeometry(w.acceptance_radius, 24, 16),
    translucent(COLORS[w.mode], data.plan.waypoints.length > 20 ? 0.04 : 0.07));
  sphere.position.copy(mesh.position);
  groups.acceptance.add(tag('acceptance', sphere));
}

// A contact plan: the points where each waypoint's planned tether touches an obstacle's edge, and
// that tether (reel, contacts, waypoint) where its chain changes and at the end.
const contactDot = new THREE.SphereGeometry(Math.max(0.035, extent / 120), 12, 8);
const contactMaterial = new THREE.MeshLambertMaterial({ color: COLORS.contact });
data.plan.waypoints.forEach((w, i) => {
  const chain = w.contacts || [];
  for (let k = 0; k < chain.length; k += 3) {
    const mesh = new THREE.Mesh(contactDot, contactMaterial);
    mesh.position.copy(toThree(chain[k], chain[k + 1], chain[k + 2]));
    scene.add(tag('contact', mesh));
  }
  const next = data.plan.waypoints[i + 1];
  const changes = !next || (next.contacts || []).length !== chain.length;
  if (chain.length && changes)
    scene.add(line(flatToThree([0, 0, 0, ...chain, ...w.p]), COLORS.contact, 'planned-tether', true));
});
for (const e of data.plan.contact_edges || [])
  scene.add(line(flatToThree([...e.a, ...e.b]), COLORS.contact, 'contact-edge'));
const mostContacts = Math.max(0, ...data.trials.map((t) => Math.max(0, ...(t.chain || []).map((c) => c.length / 3))));

// The flights: the ground truth (and the sensed one, on a toggle); the UAV and its straight
// tether at the slider's time; where a trial did not complete, a marker with its status.
const uavGeometry = new THREE.SphereGeometry(s.uav_radius_m, 20, 12);
const flights = data.trials.map((t, k) => {
  const color = trialColor(k);
  const g = new THREE.Group();
  const truth = flatToThree(t.truth);
  g.add(line(truth, color, 'trial'));
  const sensed = line(flatToThree(t.sensed), color, 'sensed', true);
  groups.sensed.add(sensed);
  const uav = tag('uav', new THREE.Mesh(uavGeometry, new THREE.MeshLambertMaterial({ color, transparent: true, opacity: 0.55 })));
  g.add(uav);
  const tetherGeometry = new THREE.BufferGeometry();
  // Reel, the contacts it holds (a contact plan's flights), UAV.
  tetherGeometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(3 * (mostContacts + 2)), 3));
  const tether = tag('tether', new THREE.Line(tetherGeometry, new THREE.LineBasicMaterial({ color: COLORS.tether })));
  g.add(tether);
  // A trial the metrics list but the trajectory does not: nothing to draw but its table row.
  uav.visible = tether.visible = truth.length >= 3;
  if (t.completed === false && truth.length >= 3) {
    const n = truth.length - 3;
    const end = new THREE.Vector3(truth[n], truth[n + 1], truth[n + 2]);
    const marker = tag('incomplete', new THREE.Mesh(new THREE.OctahedronGeometry(Math.max(0.05, extent / 80)),
      new THREE.MeshLambertMaterial({ color: COLORS.incomplete })));
    marker.position.copy(end);
    const text = label('trial ' + t.trial + ': ' + t.status, hex(COLORS.incomplete));
    text.position.set(0, Math.max(0.1, extent / 40), 0);
    marker.add(text);
    g.add(marker);
  }
  scene.add(g);
  return { data: t, group: g, sensed, uav, tether, truth };
});
const duration = Math.max(0, ...data.trials.map((t) => (t.t.length ? t.t[t.t.length - 1] : 0)));

// The last logged sample at or before `time` (0 before the first).
function sampleAt(f, time) {
  const ts = f.data.t;
  const last = ts.length - 1;
  if (last <= 0 || time <= ts[0]) return 0;
  if (time >= ts[last]) return last;
  let lo = 0, hi = last;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (ts[mid] <= time) lo = mid; else hi = mid;
  }
  return lo;
}

// The UAV at time `time`: linear between logged samples, held at the last one after the end.
function positionAt(f, time) {
  const ts = f.data.t, p = f.truth;
  if (ts.length === 0) return new THREE.Vector3();
  if (time <= ts[0]) return new THREE.Vector3(p[0], p[1], p[2]);
  const last = ts.length - 1;
  if (time >= ts[last]) return new THREE.Vector3(p[3 * last], p[3 * last + 1], p[3 * last + 2]);
  const lo = sampleAt(f, time), hi = lo + 1;
  const u = (time - ts[lo]) / (ts[hi] - ts[lo]);
  const a = new THREE.Vector3(p[3 * lo], p[3 * lo + 1], p[3 * lo + 2]);
  return a.lerp(new THREE.Vector3(p[3 * hi], p[3 * hi + 1], p[3 * hi + 2]), u);
}

let now = 0;
const slider = document.getElementById('time');
const timeLabel = document.getElementById('time-label');
function setTime(time) {
  now = Math.min(Math.max(0, time), duration);
  for (const f of flights) {
    const at = positionAt(f, now);
    f.uav.position.copy(at);
    const pos = f.tether.geometry.attributes.position;
    pos.setXYZ(0, 0, 0, 0);  // the tether leaves the reel at the origin, taut
    // Through the contacts it holds at the sample before (none: straight).
    const chain = f.data.chain ? f.data.chain[sampleAt(f, now)] || [] : [];
    let n = 1;
    for (let k = 0; k < chain.length; k += 3) pos.setXYZ(n++, chain[k], chain[k + 1], -chain[k + 2]);
    pos.setXYZ(n++, at.x, at.y, at.z);
    f.tether.geometry.setDrawRange(0, n);
    pos.needsUpdate = true;
    f.tether.geometry.computeBoundingSphere();
  }
  slider.value = duration > 0 ? Math.round(1000 * now / duration) : 0;
  timeLabel.textContent = now.toFixed(1) + ' s';
  render();
}
slider.addEventListener('input', () => setTime(duration * slider.value / 1000));

// ---------------------------------------------------------------------------------------------
// Camera, views and controls
const camera = new THREE.PerspectiveCamera(45, 1, 0.02, 2000);
const controls = new OrbitControls(camera, renderer.domElement);
controls.addEventListener('change', () => render());
const radius = box.getBoundingSphere(new THREE.Sphere()).radius;
// Close enough that the flights fill the view: the bounding sphere is loose round a box.
const distance = Math.max(1.5, radius / Math.sin(camera.fov * Math.PI / 360) * 0.8);
function setView(name) {
  let target = center.clone(), from;
  if (name === 'top') from = new THREE.Vector3(0, distance, 1e-3);        // north up on the screen
  else if (name === 'side') from = new THREE.Vector3(0, 0.15 * distance, distance);  // from the south
  else if (name === 'reel') {
    // From just behind the reel, looking past it along the tether to the flights: outside the
    // minimum-length sphere and the cone, which would otherwise tint the whole view.
    const away = new THREE.Vector3(-center.x, 0, -center.z);
    if (away.lengthSq() < 1e-6) away.set(0, 0, 1);
    away.normalize().multiplyScalar(s.min_length_m + 0.4);
    camera.position.set(away.x, 0.25, away.z);
    controls.target.copy(target);
    controls.update();
    render();
    return;
  } else from = new THREE.Vector3(0.6, 0.55, 0.9).normalize().multiplyScalar(distance);
  camera.position.copy(target).add(from);
  controls.target.copy(target);
  controls.update();
  render();
}
for (const name of ['fit', 'top', 'side', 'reel'])
  document.getElementById('view-' + name).addEventListener('click', () => setView(name));

function resize() {
  const w = Math.max(1, container.clientWidth), h = Math.max(1, container.clientHeight);
  renderer.setSize(w, h);
  camera.aspect = w / h;
  camera.updateProjectionMatrix();
  render();
}
let pending = false;
function render() {
  if (pending) return;
  pending = true;
  requestAnimationFrame(() => {
    pending = false;
    renderer.render(scene, camera);
  });
}

// Play: the flights in real time, looping at the end.
let playing = false, last = 0;
const play = document.getElementById('play');
function tick(ms) {
  if (!playing) return;
  const dt = last ? (ms - last) / 1000 : 0;
  last = ms;
  setTime(now + dt >= duration ? 0 : now + dt);
  requestAnimationFrame(tick);
}
play.addEventListener('click', () => {
  playing = !playing;
  play.innerHTML = playing ? '&#10073;&#10073;' : '&#9654;';
  last = 0;
  if (playing) requestAnimationFrame(tick);
});

// ---------------------------------------------------------------------------------------------
// The panel: toggles, trial selection, legend and figures
const toggle = (id, group) => {
  const box = document.getElementById(id);
  const apply = () => { group.visible = box.checked; render(); };
  box.addEventListener('change', apply);
  apply();
};
toggle('show-sensed', groups.sensed);
toggle('show-acceptance', groups.acceptance);
toggle('show-limits', groups.limits);
toggle('show-cone', groups.cone);
toggle('show-obstacles', groups.obstacles);

const select = document.getElementById('trial-select');
for (const t of data.trials) {
  const option = document.createElement('option');
  option.value = String(t.trial);
  option.textContent = 'trial ' + t.trial + (t.status ? ' (' + t.status + ')' : '');
  select.appendChild(option);
}
function showTrials(which) {
  for (const f of flights) {
    const on = which === 'all' || String(f.data.trial) === which;
    f.group.visible = on;
    f.sensed.visible = on;
  }
  render();
}
select.addEventListener('change', () => showTrials(select.value));

document.getElementById('title').textContent = data.title;
document.title = data.title;
document.getElementById('subtitle').textContent = data.subtitle;

const legend = document.getElementById('legend');
const legendItem = (color, text, style) => {
  const li = document.createElement('li');
  const sw = document.createElement('span');
  sw.className = 'swatch';
  sw.style.background = color;
  if (style) sw.style.cssText += style;
  li.appendChild(sw);
  li.appendChild(document.createTextNode(text));
  legend.appendChild(li);
};
legendItem(hex(COLORS.reference), 'reference path');
legendItem(hex(COLORS.position), 'waypoint, position-control leg');
legendItem(hex(COLORS.velocity), 'waypoint, velocity-control leg');
legendItem('#e8eef2', 'acceptance sphere (the waypoint\'s colour, faint)');
legendItem('linear-gradient(90deg,' + [0, 1, 2, 3].map((k) => hex(trialColor(k))).join(',') + ')',
  'ground-truth flight, one colour a trial (dashed: sensed)');
legendItem(hex(COLORS.tether), 'UAV (its radius) and its taut tether at the slider time');
if (data.plan.waypoints.some((w) => w.contacts))
  legendItem(hex(COLORS.contact), 'the edges the plan wraps the tether round, its contact points on them ' +
    '(dashed: the planned tether where its chain changes)');
legendItem(hex(COLORS.incomplete), 'where a trial that did not complete ended');
legendItem(hex(COLORS.obstacle), 'obstacle');
legendItem(hex(COLORS.cone), 'singular cone (elevation > ' + (90 - s.singular_cone_half_angle_deg).toFixed(1) + '\u00b0)');
legendItem(hex(COLORS.limits), 'tether length limits ' + s.min_length_m + '\u2013' + s.max_length_m + ' m');

const table = (id, rows) => {
  const el = document.getElementById(id);
  for (const [i, cells] of rows.entries()) {
    const tr = document.createElement('tr');
    for (const c of cells.values) {
      const cell = document.createElement(i === 0 ? 'th' : 'td');
      cell.textContent = c;
      tr.appendChild(cell);
    }
    if (cells.className) tr.className = cells.className;
    el.appendChild(tr);
  }
};
const p = data.plan.predicted, m = data.measured;
table('figures', [
  { values: ['', 'predicted', 'measured'] },
  { values: ['cross-track error, mean (m)', fmt(p.cross_track_error_m, 3), fmt(m.cross_track_error_mean_m, 3)] },
  { values: ['cross-track error, max (m)', '', fmt(m.cross_track_error_max_m, 3)] },
  { values: ['angular difference (deg)', fmt(p.angular_difference_deg, 2), fmt(m.angular_difference_mean_deg, 2)] },
  { values: ['objective J', fmt(p.objective, 3), fmt(m.objective, 3)] },
  { values: ['completed', p.trials ? fmt(100 * p.completion_rate, 1) + ' %' : '',
    m.trials ? (m.completed === null ? '' : m.completed + ' of ' + m.trials) : ''] },
  { values: ['UAV clearance, least (m)', fmt(data.plan.safety_uav_clearance_min_m, 3), fmt(m.uav_clearance_min_m, 3)] },
  { values: ['tether clearance, least (m)', fmt(data.plan.safety_tether_clearance_min_m, 3), fmt(m.tether_clearance_min_m, 3)] },
]);
document.getElementById('trials-note').textContent = data.trials.length
  ? (data.decimation.stride > 1
    ? 'Drawn at ' + data.decimation.rate_hz.toFixed(1) + ' Hz (every ' + data.decimation.stride + 'th of ' +
      data.decimation.samples + ' logged samples); the figures are from every sample.'
    : 'Every logged sample drawn.') + ' Measured figures: ' + m.source + '.'
  : 'No flights: run with --trajectory to see them.';
table('trials', [{ values: ['trial', 'status', 'time (s)', 'CTE (m)', 'ang (deg)', 'clear (m)'] },
  ...data.trials.map((t) => ({
    values: [String(t.trial), t.status || '\u2014', fmt(t.time_s, 1), fmt(t.cross_track_error_mean_m, 3),
      fmt(t.angular_difference_mean_deg, 2), fmt(t.clearance_m, 3)],
    className: t.completed === false ? 'incomplete' : '',
  }))]);
document.getElementById('notes').textContent = data.notes.join(' ');

// ---------------------------------------------------------------------------------------------
// What the browser test reads back: counts from the scene graph itself, not from the data.
function count(kind) {
  let n = 0;
  scene.traverse((o) => { if (o.userData.kind === kind) n += 1; });
  return n;
}
Object.assign(api, {
  counts: () => Object.fromEntries(['waypoint', 'acceptance', 'obstacle', 'trial', 'sensed', 'uav', 'tether',
    'incomplete', 'reference', 'singular-cone', 'length-limit', 'reel', 'ground', 'contact', 'planned-tether', 'contact-edge']
    .map((k) => [k, count(k)])),
  duration,
  setTime: (t) => { setTime(t); renderer.render(scene, camera); return now; },
  setTimeFromSlider: (value) => { slider.value = value; slider.dispatchEvent(new Event('input')); return now; },
  time: () => now,
  uavPosition: (k) => reelFrame(flights[k].uav.position),
  // Every contact point the plan's waypoints carry (reel frame).
  // The edges the plan wraps round, [a, b] each (reel frame).
  contactEdges: () => (data.plan.contact_edges || []).map((e) => [e.a, e.b]),
  // The tether drawn at the slider time: reel, contacts, UAV (reel frame).
  tetherPoints: (k) => {
    const t = flights[k].tether.geometry;
    const a = t.attributes.position;
    const n = Math.min(a.count, t.drawRange.count);
    return Array.from({ length: n }, (_, i) => [a.getX(i), a.getY(i), -a.getZ(i)]);
  },
  tetherEnds: (k) => {
    const t = flights[k].tether.geometry;
    const a = t.attributes.position;
    const last = Math.min(a.count, t.drawRange.count) - 1;
    return [[a.getX(0), a.getY(0), -a.getZ(0)], [a.getX(last), a.getY(last), -a.getZ(last)]];
  },
  setView: (name) => { setView(name); renderer.render(scene, camera); return reelFrame(camera.position); },
  // Where a reel-frame point lands on the screen: [x right, y up] in -1..1.
  screenOf: (p) => { const v = toThree(...p).project(camera); return [v.x, v.y]; },
  // Of a grid of pixels read back from WebGL: how many differ from the background, how many colours.
  pixelStats: () => {
    renderer.render(scene, camera);
    const gl = renderer.getContext();
    const w = gl.drawingBufferWidth, h = gl.drawingBufferHeight;
    const px = new Uint8Array(4 * w * h);
    gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, px);
    const bg = [0xf4, 0xf4, 0xf2];
    let differing = 0, total = 0;
    const colours = new Set();
    for (let y = 0; y < h; y += 4)
      for (let x = 0; x < w; x += 4) {
        const i = 4 * (y * w + x);
        total += 1;
        if (Math.abs(px[i] - bg[0]) + Math.abs(px[i + 1] - bg[1]) + Math.abs(px[i + 2] - bg[2]) > 24) differing += 1;
        colours.add((px[i] >> 4) << 8 | (px[i + 1] >> 4) << 4 | px[i + 2] >> 4);
      }
    return { width: w, height: h, sampled: total, differing, colours: colours.size };
  },
});

window.addEventListener('resize', resize);
resize();
setView('fit');
setTime(0);
api.ready = true;
