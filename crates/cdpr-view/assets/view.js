// cdpr view: draws a `cdpr-view/1` scene (see crates/cdpr-view/src/lib.rs for the format)
// with three.js, which the page carries as text and loads from a blob URL (no network).

const meta = JSON.parse(document.getElementById('cdpr-scene').textContent);
const threeText = document.getElementById('three-src').textContent;
const THREE = await import(URL.createObjectURL(new Blob([threeText], { type: 'text/javascript' })));

// ---- data -------------------------------------------------------------------------------
function bytes(b64) {
  const s = atob(b64);
  const out = new Uint8Array(s.length);
  for (let i = 0; i < s.length; i++) out[i] = s.charCodeAt(i);
  return out;
}
const f32 = (b64) => new Float32Array(bytes(b64).buffer);
const A = meta.arrays;
const N = meta.nodes, M = meta.cables.length, K = meta.curve_points, KI = K - 2;
const data = {
  time: A.time_s ? f32(A.time_s) : null,
  pose: f32(A.pose),
  end: f32(A.end_m),
  curve: f32(A.curve),
  cable: f32(A.cable),
  cableStatus: bytes(A.cable_status),
  nodeStatus: bytes(A.node_status),
};
const FIELD = Object.fromEntries(meta.cable_fields.map((f, k) => [f, k]));
const NF = meta.cable_fields.length;
const messages = new Map(meta.messages);
const up = new THREE.Vector3(...meta.up);
const frameMin = new THREE.Vector3(...meta.frame_min_m), frameMax = new THREE.Vector3(...meta.frame_max_m);
const size = Math.max(frameMin.distanceTo(frameMax), 1e-3);
const centre = frameMin.clone().add(frameMax).multiplyScalar(0.5);

const cableValue = (node, i, field) => data.cable[NF * (node * M + i) + FIELD[field]];
const endPoint = (node, i, out) =>
  out.set(data.end[3 * (node * M + i)], data.end[3 * (node * M + i) + 1], data.end[3 * (node * M + i) + 2]);
const anchors = meta.cables.map((c) => new THREE.Vector3(...c.anchor_m));
//#if pulleys (blocks resolved by page.rs: only in pages of robots with guide pulleys)
// Guide pulleys (SPEC §7.3; crates/cdpr-view/src/pulley.rs). Per node and cable the array
// `pulley` holds the swivel û (3), the tangent angle φ and the free span's unstrained length
// (NaN: no pulley, or no platform point). Pulley i at a node is the circle
// p(θ) = c + r (cos θ û + sin θ e), c = A + r û, in the plane span(û, e): the cable enters at
// the anchor A = p(π), wraps the pulley to the tangent point C = p(φ), and its free span (the
// `curve` array, in chord coordinates relative to C) runs from C to the platform point.
const PF = 5;
const pulleyData = A.pulley ? f32(A.pulley) : new Float32Array(0);
const pulleys = meta.cables.map((c) => c.pulley && { r: c.pulley.radius_m, e: new THREE.Vector3(...c.pulley.axis) });
// The swivel û of cable i's pulley at `node`, into `out`; false without pulley or geometry.
function swivel(node, i, out) {
  const o = PF * (node * M + i);
  if (!pulleys[i] || !Number.isFinite(pulleyData[o])) return false;
  out.set(pulleyData[o], pulleyData[o + 1], pulleyData[o + 2]);
  return true;
}
const tangentAngle = (node, i) => pulleyData[PF * (node * M + i) + 3];
// p(θ) on cable i's pulley swivelled to û.
const circlePoint = (i, u, theta, out) => out.copy(anchors[i])
  .addScaledVector(u, pulleys[i].r * (1 + Math.cos(theta))).addScaledVector(pulleys[i].e, pulleys[i].r * Math.sin(theta));
const pulleyU = new THREE.Vector3();
// Where the drawn chord starts: the tangent point C on the cable's pulley, else the anchor.
const chordStart = (node, i, out) =>
  (swivel(node, i, pulleyU) ? circlePoint(i, pulleyU, tangentAngle(node, i), out) : out.copy(anchors[i]));
// The wrapped arc r (π − φ) of cable i at `node`, m (NaN without pulley).
const wrapLength = (node, i) => (swivel(node, i, pulleyU) ? pulleys[i].r * (Math.PI - tangentAngle(node, i)) : NaN);
// Unstrained length of the drawn curve: the free span's over a pulley, else the cable's.
const curveLength = (node, i) => (pulleys[i] ? pulleyData[PF * (node * M + i) + 4] : cableValue(node, i, 'length_m'));
//#else
// Where the drawn chord starts. Pulley hook (issue #16): with `meta.cables[i].pulley` and a
// per-node `pulley` array, this becomes the tangent point C on the pulley, and
// `pulleyArc(node, i)` draws the wrapped arc c + r (cos θ û + sin θ e), θ ∈ [φ, π].
const chordStart = (node, i, out) => out.copy(anchors[i]);
//#end

// ---- colours ----------------------------------------------------------------------------
const RAMP = [[0, 0x2166ac], [0.35, 0x1a9850], [0.7, 0xf4a100], [1, 0xc0002a]];
const BELOW = new THREE.Color(0x9b59d0), ABOVE = new THREE.Color(0xff00c8), UNSOLVED = new THREE.Color(0x9a9a9a);
const RAMP_COLOURS = RAMP.map(([r, c]) => [r, new THREE.Color(c)]);
const rampColour = (r, out) => {
  for (let k = 1; k < RAMP_COLOURS.length; k++) {
    if (r <= RAMP_COLOURS[k][0] || k === RAMP_COLOURS.length - 1) {
      const [r0, c0] = RAMP_COLOURS[k - 1], [r1, c1] = RAMP_COLOURS[k];
      return out.copy(c0).lerp(c1, Math.min(1, Math.max(0, (r - r0) / (r1 - r0))));
    }
  }
  return out;
};
// Colour of tension `t` for cable `i`, relative to its bounds.
function tensionColour(i, t, out) {
  const c = meta.cables[i];
  if (!Number.isFinite(t)) return out.copy(UNSOLVED);
  const span = Math.max(c.tension_max_n - c.tension_min_n, 1e-9);
  const r = (t - c.tension_min_n) / span;
  if (r < -1e-6) return out.copy(BELOW);
  if (r > 1 + 1e-6) return out.copy(ABOVE);
  return rampColour(r, out);
}

// ---- three.js scene ---------------------------------------------------------------------
const container = document.getElementById('view');
// No MSAA: in software rendering (headless Chromium, machines without a GPU) it halves the
// frame rate. Instead a still view is redrawn once at twice the resolution (see `frame`).
const renderer = new THREE.WebGLRenderer({ antialias: false });
const DPR = window.devicePixelRatio || 1;
renderer.setPixelRatio(DPR);
container.appendChild(renderer.domElement);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0xffffff);
const camera = new THREE.PerspectiveCamera(40, 1, size * 1e-3, size * 100);
camera.up.copy(up);
scene.add(new THREE.HemisphereLight(0xffffff, 0x8a8a8a, 2.2));
const sun = new THREE.DirectionalLight(0xffffff, 1.6);
sun.position.copy(centre).add(new THREE.Vector3(0.4, -0.6, 1).multiplyScalar(size));
scene.add(sun);

// Frame: the anchors' bounding box down to the floor, and a floor grid.
{
  const ext = frameMax.clone().sub(frameMin).max(new THREE.Vector3(1e-6, 1e-6, 1e-6).multiplyScalar(size));
  const box = new THREE.LineSegments(
    new THREE.EdgesGeometry(new THREE.BoxGeometry(ext.x, ext.y, ext.z)),
    new THREE.LineBasicMaterial({ color: 0x8c8c8c }));
  box.position.copy(centre);
  scene.add(box);
  const span = 1.2 * Math.max(ext.x, ext.y, 1e-3);
  const grid = new THREE.GridHelper(span, 12, 0xd0d0d0, 0xe6e6e6);
  grid.rotation.x = Math.PI / 2;
  grid.position.set(centre.x, centre.y, frameMin.z);
  scene.add(grid);
}
// Points (anchors, attachments): one instanced sphere mesh per kind, one draw call each.
function dots(points, radius, colour) {
  const mesh = new THREE.InstancedMesh(new THREE.SphereGeometry(radius, 14, 10),
    new THREE.MeshBasicMaterial({ color: colour }), points.length);
  points.forEach((p, k) => mesh.setMatrixAt(k, new THREE.Matrix4().makeTranslation(p.x, p.y, p.z)));
  return mesh;
}
//#if pulleys
// Anchors without pulley as dots (over a pulley the pulley is drawn: a dot would hide it).
if (pulleys.some((p) => !p)) scene.add(dots(anchors.filter((_, i) => !pulleys[i]), 0.007 * size, 0x303030));
//#else
scene.add(dots(anchors, 0.007 * size, 0x303030));
//#end

// Platform: a box over the attachments (in E) with the attachment points.
const platform = new THREE.Group();
const attachments = meta.cables.map((c) => new THREE.Vector3(...c.attachment_m));
const platformMid = new THREE.Vector3();
{
  const lo = new THREE.Vector3(...meta.platform_min_m), hi = new THREE.Vector3(...meta.platform_max_m);
  const ext = hi.clone().sub(lo);
  platformMid.copy(lo).add(hi).multiplyScalar(0.5);
  const geo = new THREE.BoxGeometry(ext.x, ext.y, ext.z);
  const body = new THREE.Mesh(geo, new THREE.MeshLambertMaterial({ color: 0x5b7fb0 }));
  body.position.copy(platformMid);
  const edges = new THREE.LineSegments(new THREE.EdgesGeometry(geo), new THREE.LineBasicMaterial({ color: 0x1f3556 }));
  edges.position.copy(platformMid);
  platform.add(body, edges, dots(attachments, 0.005 * size, 0xff8c1a));
}
scene.add(platform);

// Cables: tubes of K rings × R vertices, all in one mesh (one buffer update and one draw
// call per frame), updated in place; cable i owns vertices [i K R, (i + 1) K R).
//#if pulleys
// No thicker than a quarter of the smallest pulley's radius, so that the wraps show.
const R = 6, tubeRadius = Math.min(0.0035 * size, 0.25 * Math.min(...pulleys.filter(Boolean).map((p) => p.r))), VC = K * R;
//#else
const R = 6, tubeRadius = 0.0035 * size, VC = K * R;
//#end
const tubeGeometry = new THREE.BufferGeometry();
tubeGeometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(3 * M * VC), 3));
tubeGeometry.setAttribute('color', new THREE.BufferAttribute(new Float32Array(3 * M * VC), 3));
{
  const index = [];
  for (let i = 0; i < M; i++) {
    for (let k = 0; k + 1 < K; k++) {
      for (let j = 0; j < R; j++) {
        const a = i * VC + k * R + j, b = i * VC + k * R + (j + 1) % R, c = a + R, d = b + R;
        index.push(a, c, b, b, c, d);
      }
    }
  }
  tubeGeometry.setIndex(index);
  const mesh = new THREE.Mesh(tubeGeometry, new THREE.MeshBasicMaterial({ vertexColors: true }));
  mesh.frustumCulled = false;
  scene.add(mesh);
}
const tubes = meta.cables.map(() => ({ points: Array.from({ length: K }, () => new THREE.Vector3()) }));
//#if pulleys

// Pulleys: per pulley a disc in the pulley plane (normal û × e), placed per node, under the
// cable's centre line at radius r; per cable a tube of 1 + NA rings × R vertices: a lead-in
// of 4 r along the swivel axis into the entry point A, then the wrapped arc A → C (all in one
// mesh; pulley j of `pulleyCables` owns vertices [j VA, (j + 1) VA)).
const NA = 12, VA = (NA + 1) * R, PULLEY_COLOUR = new THREE.Color(0x8a8a8a);
const pulleyCables = pulleys.flatMap((p, i) => (p ? [i] : []));
const discs = pulleyCables.map((i) => {
  const r = pulleys[i].r;
  const disc = new THREE.Mesh(new THREE.CylinderGeometry(r - tubeRadius, r - tubeRadius, 1.6 * tubeRadius, 48),
    new THREE.MeshLambertMaterial({ color: PULLEY_COLOUR }));
  disc.matrixAutoUpdate = false;
  scene.add(disc);
  return disc;
});
const arcGeometry = new THREE.BufferGeometry();
arcGeometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(3 * pulleyCables.length * VA), 3));
arcGeometry.setAttribute('color', new THREE.BufferAttribute(new Float32Array(3 * pulleyCables.length * VA), 3));
{
  const index = [];
  for (let j = 0; j < pulleyCables.length; j++) {
    for (let k = 0; k < NA; k++) {
      for (let q = 0; q < R; q++) {
        const a = j * VA + k * R + q, b = j * VA + k * R + (q + 1) % R, c = a + R, d = b + R;
        index.push(a, c, b, b, c, d);
      }
    }
  }
  arcGeometry.setIndex(index);
  const mesh = new THREE.Mesh(arcGeometry, new THREE.MeshBasicMaterial({ vertexColors: true }));
  mesh.frustumCulled = false;
  scene.add(mesh);
}
// Per pulley cable: the lead-in's start, then the arc's NA points.
const arcs = pulleyCables.map(() => Array.from({ length: NA + 1 }, () => new THREE.Vector3()));
// Places the discs and the arcs at the current node: arc point k at θ = π + (φ − π) k/(NA − 1),
// its ring in the plane of the radius (cos θ û + sin θ e) and the disc's normal (the lead-in's
// ring as the entry point's, θ = π); coloured by the tension on the pulley, the free span's
// anchor-end tension.
const pv = { u: new THREE.Vector3(), n: new THREE.Vector3(), z: new THREE.Vector3(), rho: new THREE.Vector3() };
function updatePulleys() {
  const node = state.node, { u, n, z, rho } = pv;
  const pos = arcGeometry.attributes.position.array, col = arcGeometry.attributes.color.array;
  pulleyCables.forEach((i, j) => {
    const ok = swivel(node, i, u);
    discs[j].visible = ok;
    if (!ok) {
      pos.fill(0, 3 * j * VA, 3 * (j + 1) * VA);
      return;
    }
    const { r, e } = pulleys[i];
    n.copy(u).cross(e).normalize();
    z.copy(u).cross(n);
    discs[j].matrix.makeBasis(u, n, z).setPosition(tmp.q.copy(anchors[i]).addScaledVector(u, r));
    discs[j].matrixWorldNeedsUpdate = true;
    const phi = tangentAngle(node, i);
    tensionColour(i, cableValue(node, i, 'tension_anchor_n'), tmp.col);
    for (let k = 0; k <= NA; k++) {
      const th = k === 0 ? Math.PI : Math.PI + ((phi - Math.PI) * (k - 1)) / (NA - 1);
      const p = k === 0 ? arcs[j][0].copy(anchors[i]).addScaledVector(e, -4 * r) : circlePoint(i, u, th, arcs[j][k]);
      rho.copy(u).multiplyScalar(Math.cos(th)).addScaledVector(e, Math.sin(th));
      for (let q = 0; q < R; q++) {
        const a = (2 * Math.PI * q) / R, cs = Math.cos(a) * tubeRadius, sn = Math.sin(a) * tubeRadius;
        const o = 3 * (j * VA + k * R + q);
        pos[o] = p.x + cs * rho.x + sn * n.x;
        pos[o + 1] = p.y + cs * rho.y + sn * n.y;
        pos[o + 2] = p.z + cs * rho.z + sn * n.z;
        col[o] = tmp.col.r; col[o + 1] = tmp.col.g; col[o + 2] = tmp.col.b;
      }
    }
  });
  arcGeometry.attributes.position.needsUpdate = true;
  arcGeometry.attributes.color.needsUpdate = true;
}
//#end

// Path of the platform origin (trajectories).
// At most ~1000 vertices: every step-th node and the last (a 10,000-vertex line costs
// software renderers milliseconds per frame, and looks the same).
if (N > 1) {
  const step = Math.ceil(N / 1000), count = Math.ceil(N / step) + 1;
  const pts = new Float32Array(3 * count);
  for (let q = 0; q < count; q++) {
    const j = Math.min(q * step, N - 1);
    for (let d = 0; d < 3; d++) pts[3 * q + d] = data.pose[6 * j + d];
  }
  const geo = new THREE.BufferGeometry();
  geo.setAttribute('position', new THREE.BufferAttribute(pts, 3));
  scene.add(new THREE.Line(geo, new THREE.LineBasicMaterial({ color: 0x6d6d6d })));
}

// ---- state and drawing ------------------------------------------------------------------
const state = { node: 0, exaggeration: 1, playing: false, playTime: 0, dirty: true, frames: 0 };
const tmp = { a: new THREE.Vector3(), m: new THREE.Vector3(), c: new THREE.Vector3(), n: new THREE.Vector3(),
  b: new THREE.Vector3(), t: new THREE.Vector3(), q: new THREE.Vector3(), col: new THREE.Color() };

// Drawn point k of cable i at `node` with sag exaggeration s: a + t c + s δ n̂.
function curvePoints(node, i, s, out) {
  const a = chordStart(node, i, tmp.a), m = endPoint(node, i, tmp.m);
  const c = tmp.c.copy(m).sub(a), len = c.length();
  const n = tmp.n.set(0, 0, 0);
  if (len > 0) {
    const ch = tmp.q.copy(c).divideScalar(len);
    n.copy(up).addScaledVector(ch, -up.dot(ch));
    const nn = n.length();
    if (nn < 1e-12) n.set(0, 0, 0); else n.divideScalar(nn);
  }
  out[0].copy(a);
  out[K - 1].copy(m);
  const base = 2 * KI * (node * M + i);
  for (let k = 1; k < K - 1; k++) {
    const t = data.curve[base + 2 * (k - 1)], d = data.curve[base + 2 * (k - 1) + 1];
    out[k].copy(a).addScaledVector(c, t).addScaledVector(n, s * d);
  }
  return out;
}

function updateTube(i) {
  const { points } = tubes[i];
  const node = state.node;
  curvePoints(node, i, state.exaggeration, points);
  const pos = tubeGeometry.attributes.position.array, col = tubeGeometry.attributes.color.array;
  // Binormal: normal of the cable's plane (chord × vertical), or any normal of the chord.
  const chord = tmp.c.copy(points[K - 1]).sub(points[0]);
  const b = tmp.b.copy(chord).cross(up);
  if (b.lengthSq() < 1e-18 * Math.max(chord.lengthSq(), 1e-30)) b.set(1, 0, 0).cross(chord);
  if (b.lengthSq() === 0) b.set(0, 1, 0);
  b.normalize();
//#if pulleys
  const H = cableValue(node, i, 'H_n'), V = cableValue(node, i, 'V_n'), L0 = curveLength(node, i);
//#else
  const H = cableValue(node, i, 'H_n'), V = cableValue(node, i, 'V_n'), L0 = cableValue(node, i, 'length_m');
//#end
  const w = meta.cables[i].weight_per_m_n;
  const solved = Number.isFinite(H); // numbers are stored only for drawn curves
  for (let k = 0; k < K; k++) {
    const prev = points[Math.max(k - 1, 0)], next = points[Math.min(k + 1, K - 1)];
    const t = tmp.t.copy(next).sub(prev);
    const nrm = tmp.n.copy(b).cross(t);
    if (nrm.lengthSq() === 0) nrm.set(0, 0, 1);
    nrm.normalize();
    // Tension at unstrained arc coordinate s_k = L0 k/(K−1) from the anchor.
    const vz = V - w * L0 * (1 - k / (K - 1));
    const tension = solved ? Math.hypot(H, vz) : NaN;
    tensionColour(i, tension, tmp.col);
    for (let j = 0; j < R; j++) {
      const th = (2 * Math.PI * j) / R, cs = Math.cos(th) * tubeRadius, sn = Math.sin(th) * tubeRadius;
      const o = 3 * (i * VC + k * R + j), p = points[k];
      pos[o] = p.x + cs * nrm.x + sn * b.x;
      pos[o + 1] = p.y + cs * nrm.y + sn * b.y;
      pos[o + 2] = p.z + cs * nrm.z + sn * b.z;
      col[o] = tmp.col.r; col[o + 1] = tmp.col.g; col[o + 2] = tmp.col.b;
    }
  }
}

function updatePlatform() {
  const p = data.pose.subarray(6 * state.node, 6 * state.node + 6);
  platform.position.set(p[0], p[1], p[2]);
  platform.rotation.set(p[3], p[4], p[5], 'ZYX'); // R = Rz(rz)·Ry(ry)·Rx(rx)
  platform.visible = p.every(Number.isFinite);
}

// ---- controls ---------------------------------------------------------------------------
const $ = (id) => document.getElementById(id);
$('title').textContent = meta.labels.title || meta.robot;
$('info').textContent = [meta.robot, meta.motion, meta.cable_model, meta.labels.tension_method,
  meta.labels.coupling].filter(Boolean).join(' · ');

const exag = $('exag');
function setExaggeration(s) {
  state.exaggeration = Math.min(1000, Math.max(1, s));
  exag.value = String(Math.log10(state.exaggeration));
  const e = state.exaggeration;
  $('exag-label').textContent = '×' + (e < 10 && Math.abs(e - Math.round(e)) > 0.05 ? e.toFixed(1) : Math.round(e));
  state.dirty = true;
}
exag.addEventListener('input', () => setExaggeration(10 ** Number(exag.value)));
// Default: the largest deflection drawn at ~5 % of the frame, on a 1-2-5 step, within 1…1000.
{
  let worst = 0;
  for (let j = 0; j < N; j++) for (let i = 0; i < M; i++) {
    const d = cableValue(j, i, 'max_deflection_m');
    if (d > worst) worst = d;
  }
  let s = 1;
  if (worst > 0) {
    const want = (0.05 * size) / worst;
    for (const step of [1, 2, 5, 10, 20, 50, 100, 200, 500, 1000]) if (step <= want) s = step;
  }
  setExaggeration(s);
}

const timeSlider = $('time');
const nodeTime = (j) => (data.time ? data.time[j] : j / 30);
let labelShown = 0;
function setNode(j) {
  state.node = Math.min(N - 1, Math.max(0, Math.round(j)));
  state.dirty = true;
  // While playing, the slider and the label follow at ~8 Hz (repainting them costs frames).
  const now = performance.now();
  if (state.playing && now - labelShown < 120) return;
  labelShown = now;
  timeSlider.value = String(state.node);
  const st = meta.node_status_names[data.nodeStatus[state.node]];
  const t = data.time ? `, t = ${data.time[state.node].toFixed(3)} s` : '';
  const msg = messages.get(state.node);
  $('node').textContent = (N > 1 ? `node ${state.node + 1} / ${N}${t}\n` : '') +
    `status: ${st}` + (msg ? ` — ${msg}` : '');
  state.dirty = true;
}
if (N > 1) {
  $('player').hidden = false;
  timeSlider.max = String(N - 1);
  timeSlider.addEventListener('input', () => {
    const j = Number(timeSlider.value);
    pause();
    setNode(j);
  });
}
function play() {
  if (N < 2) return;
  if (state.node >= N - 1) setNode(0);
  state.playing = true;
  state.playTime = nodeTime(state.node);
  state.last = performance.now();
  playback.lastFrame = 0;
  playback.avgMs = 1000 / 60;
  $('play').textContent = '❚❚ pause';
}
function pause() {
  state.playing = false;
  $('play').textContent = '▶ play';
  setNode(state.node);
}
$('play').addEventListener('click', () => (state.playing ? pause() : play()));
function advance(now) {
  const dt = (now - state.last) / 1000;
  state.last = now;
  state.playTime += dt * Number($('speed').value);
  const end = nodeTime(N - 1);
  if (state.playTime > end) state.playTime = nodeTime(0) + (state.playTime - end);
  // Last node whose time is ≤ playTime (binary search; times are non-decreasing).
  let lo = 0, hi = N - 1;
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if (nodeTime(mid) <= state.playTime) lo = mid; else hi = mid - 1;
  }
  if (lo !== state.node) setNode(lo);
}

// Orbit / pan / zoom about a target (z up).
const orbit = { target: centre.clone(), radius: 1.45 * size, azimuth: -Math.PI / 3, elevation: 0.42 };
const e1 = new THREE.Vector3(1, 0, 0).addScaledVector(up, -up.x).normalize();
const e2 = up.clone().cross(e1);
function placeCamera() {
  const { radius: r, azimuth: az, elevation: el } = orbit;
  camera.position.copy(orbit.target)
    .addScaledVector(e1, r * Math.cos(el) * Math.cos(az))
    .addScaledVector(e2, r * Math.cos(el) * Math.sin(az))
    .addScaledVector(up, r * Math.sin(el));
  camera.lookAt(orbit.target);
  state.dirty = true;
}
const canvas = renderer.domElement;
let drag = null;
canvas.addEventListener('pointerdown', (e) => {
  drag = { x: e.clientX, y: e.clientY, pan: e.shiftKey || e.button === 2 };
  canvas.setPointerCapture(e.pointerId);
});
canvas.addEventListener('pointerup', (e) => { drag = null; canvas.releasePointerCapture(e.pointerId); });
canvas.addEventListener('contextmenu', (e) => e.preventDefault());
canvas.addEventListener('pointermove', (e) => {
  if (!drag) return hover(e);
  const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
  drag.x = e.clientX; drag.y = e.clientY;
  if (drag.pan) {
    const scale = (2 * orbit.radius * Math.tan((camera.fov * Math.PI) / 360)) / canvas.clientHeight;
    const right = new THREE.Vector3().setFromMatrixColumn(camera.matrix, 0);
    const camUp = new THREE.Vector3().setFromMatrixColumn(camera.matrix, 1);
    orbit.target.addScaledVector(right, -dx * scale).addScaledVector(camUp, dy * scale);
  } else {
    orbit.azimuth -= dx * 0.008;
    orbit.elevation = Math.min(1.55, Math.max(-1.55, orbit.elevation + dy * 0.008));
  }
  placeCamera();
});
canvas.addEventListener('wheel', (e) => {
  e.preventDefault();
  orbit.radius = Math.min(50 * size, Math.max(0.02 * size, orbit.radius * Math.exp(e.deltaY * 0.0012)));
  placeCamera();
}, { passive: false });

// Hover: the nearest drawn cable within 10 px of the pointer.
const tooltip = $('tooltip');
const project = (p) => {
  const v = p.clone().project(camera);
  return [(v.x + 1) * 0.5 * canvas.clientWidth, (1 - v.y) * 0.5 * canvas.clientHeight, v.z];
};
function segmentDistance(px, py, a, b) {
  const dx = b[0] - a[0], dy = b[1] - a[1], l2 = dx * dx + dy * dy;
  const u = l2 > 0 ? Math.min(1, Math.max(0, ((px - a[0]) * dx + (py - a[1]) * dy) / l2)) : 0;
  return Math.hypot(px - a[0] - u * dx, py - a[1] - u * dy);
}
const fmt = (x, unit, digits) => (Number.isFinite(x) ? `${x.toFixed(digits)} ${unit}` : '—');
function hover(e) {
  const r = canvas.getBoundingClientRect();
  const px = e.clientX - r.left, py = e.clientY - r.top;
  let best = null;
  for (let i = 0; i < M; i++) {
    const pts = tubes[i].points.map(project);
    for (let k = 0; k + 1 < K; k++) {
      if (pts[k][2] > 1 || pts[k + 1][2] > 1) continue;
      const d = segmentDistance(px, py, pts[k], pts[k + 1]);
      if (d < 10 && (!best || d < best.d)) best = { d, i };
    }
  }
  if (!best) { tooltip.hidden = true; return; }
  tooltip.textContent = cableText(state.node, best.i);
  tooltip.hidden = false;
  tooltip.style.left = `${Math.min(e.clientX + 14, window.innerWidth - tooltip.offsetWidth - 4)}px`;
  tooltip.style.top = `${Math.min(e.clientY + 14, window.innerHeight - tooltip.offsetHeight - 4)}px`;
}
function cableText(node, i) {
  const c = meta.cables[i], v = (f) => cableValue(node, i, f);
  const code = data.cableStatus[node * M + i];
  const status = code === 255 ? 'not solved (no tension)' : meta.cable_status_names[code];
  const chord = chordStart(node, i, new THREE.Vector3()).distanceTo(endPoint(node, i, new THREE.Vector3()));
  return [
    `cable ${i} — ${status}`,
    `unstrained length  ${fmt(v('length_m'), 'm', 4)}`,
//#if pulleys
    ...(pulleys[i] ? [`wrap on pulley     ${fmt(1000 * wrapLength(node, i), 'mm', 3)}`, `free span (chord)  ${fmt(chord, 'm', 4)}`]
      : [`chord              ${fmt(chord, 'm', 4)}`]),
//#else
    `chord              ${fmt(chord, 'm', 4)}`,
//#end
    `sag (arc − chord)  ${fmt(1000 * v('sag_correction_m'), 'mm', 3)}`,
    `max deflection     ${fmt(1000 * v('max_deflection_m'), 'mm', 2)}`,
    `tension platform   ${fmt(v('tension_n'), 'N', 1)}`,
    `tension anchor     ${fmt(v('tension_anchor_n'), 'N', 1)}`,
    `bounds             ${c.tension_min_n} … ${c.tension_max_n} N`,
  ].join('\n');
}

// Legend.
{
  const stops = [];
  for (let k = 0; k <= 10; k++) stops.push(`#${rampColour(k / 10, new THREE.Color()).getHexString()} ${k * 10}%`);
  const sw = (c, text) => `<div><span class="swatch" style="background:#${c.getHexString()}"></span>${text}</div>`;
  $('legend').innerHTML =
    '<b>cable tension</b>, relative to its bounds (anchor end → platform end)' +
    `<div class="bar" style="background:linear-gradient(to right,${stops.join(',')})"></div>` +
    '<div class="ends"><span>τ<sub>min</sub></span><span>τ<sub>max</sub></span></div>' +
    sw(BELOW, 'below τ<sub>min</sub>') + sw(ABOVE, 'above τ<sub>max</sub>') +
//#if pulleys
    sw(UNSOLVED, 'no curve (not solved): chord') + sw(PULLEY_COLOUR, 'guide pulley (to scale: zoom in)');
//#else
    sw(UNSOLVED, 'no curve (not solved): chord');
//#end
}

// ---- render loop ------------------------------------------------------------------------
function resize() {
  const w = container.clientWidth || window.innerWidth, h = container.clientHeight || window.innerHeight;
  renderer.setSize(w, h);
  camera.aspect = w / Math.max(h, 1);
  camera.updateProjectionMatrix();
  state.dirty = true;
}
window.addEventListener('resize', resize);
resize();
placeCamera();
setNode(0);
// A view unchanged for this long is redrawn once at 2× resolution (supersampled).
const SETTLE_MS = 250;
let changedAt = 0, sharp = false;
// While playing, a renderer that cannot keep up (software WebGL, no GPU) draws at a lower
// resolution: when frames take longer than 1/40 s on average, the pixel ratio drops by 15 %,
// down to half; a pause (or a still view) restores it.
const playback = { scale: 1, lastFrame: 0, avgMs: 1000 / 60 };
function setScale(scale) {
  playback.scale = scale;
  renderer.setPixelRatio(DPR * scale);
}
function adaptResolution(now) {
  const dt = now - playback.lastFrame;
  playback.lastFrame = now;
  if (dt <= 0 || dt > 500) return;
  playback.avgMs = 0.8 * playback.avgMs + 0.2 * dt;
  if (playback.avgMs > 25 && playback.scale > 0.5) {
    setScale(Math.max(0.5, playback.scale * 0.85));
    playback.avgMs = 1000 / 60;
  }
}
function frame(now) {
  if (state.playing) {
    advance(now);
    adaptResolution(now);
    state.dirty = true; // while playing, every frame is drawn
  } else if (playback.scale !== 1) {
    setScale(1);
    state.dirty = true;
  }
  if (state.dirty) {
    if (sharp) { renderer.setPixelRatio(DPR * playback.scale); sharp = false; }
    for (let i = 0; i < M; i++) updateTube(i);
//#if pulleys
    updatePulleys();
//#end
    tubeGeometry.attributes.position.needsUpdate = true;
    tubeGeometry.attributes.color.needsUpdate = true;
    updatePlatform();
    renderer.render(scene, camera);
    state.frames++;
    state.dirty = false;
    changedAt = now;
  } else if (!sharp && now - changedAt > SETTLE_MS) {
    renderer.setPixelRatio(2 * DPR);
    renderer.render(scene, camera);
    sharp = true;
  }
  requestAnimationFrame(frame);
}
requestAnimationFrame(frame);

// For tests and scripting: state, stepping, and where things are drawn.
window.cdprView = {
  meta,
  get ready() { return state.frames > 0; },
  // True once a still view has been redrawn at 2× resolution.
  get sharp() { return sharp; },
  // Drawing resolution while playing, relative to the display (1, or down to 0.5).
  get resolution() { return playback.scale; },
  get frames() { return state.frames; },
  get node() { return state.node; },
  get exaggeration() { return state.exaggeration; },
  get playing() { return state.playing; },
  setNode, setExaggeration, play, pause,
  // Drawn point k of cable i at the current node and exaggeration, world coordinates.
  cablePoint: (i, k) => tubes[i].points[k].toArray(),
  // Colour drawn at point k of cable i (sRGB, 0…255), as the tube's vertices hold it.
  cableColour: (i, k) => {
    const o = 3 * (i * VC + k * R), c = tubeGeometry.attributes.color.array;
    const { r, g, b } = new THREE.Color(c[o], c[o + 1], c[o + 2]).getRGB({}, THREE.SRGBColorSpace);
    return [r, g, b].map((x) => Math.round(255 * x));
  },
  // Point k of cable i at `node` and exaggeration s (the drawing formula, for checks).
  curvePoint: (node, i, k, s) => curvePoints(node, i, s, Array.from({ length: K }, () => new THREE.Vector3()))[k].toArray(),
  // Platform origin at node j (a point of the drawn path), world coordinates.
  pathPoint: (j) => Array.from(data.pose.subarray(6 * j, 6 * j + 3)),
  // World position of attachment i (through the platform's transform).
  attachmentWorld: (i) => { platform.updateMatrixWorld(); return platform.localToWorld(attachments[i].clone()).toArray(); },
  platformCentre: () => { platform.updateMatrixWorld(); return platform.localToWorld(platformMid.clone()).toArray(); },
  // CSS pixel position in the page of a world point.
  project: (p) => {
    const [x, y] = project(new THREE.Vector3(...p));
    const r = canvas.getBoundingClientRect();
    return [r.left + x, r.top + y];
  },
  cableText,
//#if pulleys
  // Cable i's pulley at the current node (null without one): swivel û, tangent angle φ,
  // radius, axis e; point k (0…arcPoints − 1, A → C) of its drawn wrapped arc.
  pulley: (i) => (swivel(state.node, i, pulleyU)
    ? { swivel: pulleyU.toArray(), phi: tangentAngle(state.node, i), radius: pulleys[i].r, axis: pulleys[i].e.toArray() }
    : null),
  arcPoints: NA,
  arcPoint: (i, k) => arcs[pulleyCables.indexOf(i)][k + 1].toArray(),
  // Aims the camera at world point `target` from `radius` m away.
  lookAt: (target, radius) => { orbit.target.set(...target); orbit.radius = radius; placeCamera(); },
//#end
};
