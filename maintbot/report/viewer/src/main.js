// maintbot's replay viewer (issue 22), bundled with three.js into report.html's viewer.js.
// A trial's replay is a classic script beside the report (replay/<key>.js, written by
// maintbot/report/replay.cpp) that puts its document into window.MAINTBOT_REPLAYS[key]; the
// page loads it with <script src> when the hash names it:
//   report.html#replay=<key>[&t=<s>|end][&speed=<x>][&paused][&only=<kinds>][&solo|&bare]
// (kinds: cell, arm, tool, component; solo: the viewer alone on the page; bare: its canvas alone).
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { decodeFrames } from './frames.js';

const MODE_COLOURS = { path: '#4e79a7', vsc: '#59a14f', ftc: '#e15759', idle: '#bab0ac' };
const STYLE = `
#maintbot-replay { margin: 1em 0; font: 13px system-ui, sans-serif; }
#maintbot-replay.solo { position: fixed; inset: 0; margin: 0; background: #fff; z-index: 10; }
#maintbot-replay .mr-canvas { width: 100%; height: 560px; background: #eef0f3; display: block; }
#maintbot-replay.solo .mr-canvas { height: calc(100vh - 130px); }
#maintbot-replay.bare > :not(.mr-canvas) { display: none; }
#maintbot-replay.bare .mr-canvas { height: 100vh; }
#maintbot-replay .mr-bar { display: flex; gap: .6em; align-items: center; margin: .4em 0; }
#maintbot-replay .mr-bar input[type=range] { flex: 1; }
#maintbot-replay .mr-timeline { position: relative; height: 18px; background: #f4f4f4; }
#maintbot-replay .mr-timeline span { position: absolute; top: 0; height: 12px; }
#maintbot-replay .mr-timeline i { position: absolute; top: 0; width: 2px; height: 18px; background: #000; }
#maintbot-replay .mr-cursor { position: absolute; top: -2px; width: 1px; height: 22px; background: #f28e2b; }
#maintbot-replay .mr-label { font-family: ui-monospace, monospace; white-space: pre; }
#maintbot-replay .mr-legend span { display: inline-block; width: 10px; height: 10px; margin: 0 .2em 0 .8em; }
`;

function parseHash() {
  const params = {};
  for (const part of window.location.hash.replace(/^#/, '').split('&')) {
    if (!part) continue;
    const eq = part.indexOf('=');
    const key = decodeURIComponent(eq < 0 ? part : part.slice(0, eq));
    params[key] = eq < 0 ? true : decodeURIComponent(part.slice(eq + 1));
  }
  return params;
}

// One THREE.Object3D per geom, in MuJoCo's size convention (z along cylinders and capsules).
function geomObject(geom, meshes) {
  const [sx, sy, sz] = geom.size;
  let g;
  switch (geom.shape) {
    case 'box': g = new THREE.BoxGeometry(2 * sx, 2 * sy, 2 * sz); break;
    case 'sphere': g = new THREE.SphereGeometry(sx, 24, 16); break;
    case 'ellipsoid': g = new THREE.SphereGeometry(1, 24, 16); g.scale(sx, sy, sz); break;
    case 'cylinder': g = new THREE.CylinderGeometry(sx, sx, 2 * sy, 32); g.rotateX(Math.PI / 2); break;
    case 'capsule': g = new THREE.CapsuleGeometry(sx, 2 * sy, 8, 24); g.rotateX(Math.PI / 2); break;
    case 'plane': g = new THREE.PlaneGeometry(2 * (sx || 1), 2 * (sy || 1)); break;
    case 'mesh': {
      const m = meshes[geom.mesh];
      g = new THREE.BufferGeometry();
      g.setAttribute('position', new THREE.Float32BufferAttribute(m.vertices, 3));
      g.setIndex(m.triangles);
      g.computeVertexNormals();
      break;
    }
    default: return null;
  }
  const [r, gr, b, a] = geom.rgba;
  const material = new THREE.MeshStandardMaterial({
    color: new THREE.Color(r, gr, b), roughness: 0.7, metalness: 0.1,
    transparent: a < 1, opacity: a, side: geom.shape === 'plane' ? THREE.DoubleSide : THREE.FrontSide,
  });
  const mesh = new THREE.Mesh(g, material);
  mesh.position.set(...geom.pos);
  const [w, x, y, z] = geom.quat;
  mesh.quaternion.set(x, y, z, w);
  return mesh;
}

function setPose(object, p) {
  object.position.set(p[0], p[1], p[2]);
  object.quaternion.set(p[4], p[5], p[6], p[3]).normalize();
}

class Viewer {
  constructor(root) {
    this.root = root;
    root.innerHTML = `
      <div class="mr-bar"><b class="mr-title">Replay</b><span class="mr-status"></span></div>
      <canvas class="mr-canvas"></canvas>
      <div class="mr-bar">
        <button class="mr-play">play</button>
        <input class="mr-scrub" type="range" min="0" max="1000" value="0" step="1">
        <span class="mr-time">0.0 s</span>
        <label>speed <select class="mr-speed">
          <option>0.25</option><option>0.5</option><option selected>1</option><option>2</option>
          <option>5</option><option>10</option><option>20</option></select></label>
      </div>
      <div class="mr-timeline"><div class="mr-cursor"></div></div>
      <div class="mr-bar mr-label"></div>
      <div class="mr-legend">${Object.entries(MODE_COLOURS)
        .map(([m, c]) => `<span style="background:${c}"></span>${m}`).join('')}
        <span style="background:#000"></span>event</div>`;
    this.canvas = root.querySelector('.mr-canvas');
    this.renderer = new THREE.WebGLRenderer({ canvas: this.canvas, antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(1);
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0xeef0f3);
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x667788, 1.6));
    const sun = new THREE.DirectionalLight(0xffffff, 1.8);
    sun.position.set(1.5, -1.0, 3.0);
    this.scene.add(sun);
    this.camera = new THREE.PerspectiveCamera(40, 1, 0.01, 50);
    this.camera.up.set(0, 0, 1);
    this.controls = new OrbitControls(this.camera, this.canvas);
    this.controls.addEventListener('change', () => this.draw());
    this.playing = false;
    this.t = 0;
    root.querySelector('.mr-play').onclick = () => this.setPlaying(!this.playing);
    root.querySelector('.mr-scrub').oninput = (e) => {
      this.seek(this.t0 + (this.t1 - this.t0) * e.target.value / 1000);
    };
    this.speedSelect = root.querySelector('.mr-speed');
    window.addEventListener('resize', () => this.draw());
  }

  show(replay, params) {
    this.replay = replay;
    this.frames = decodeFrames(replay.frames);
    this.t0 = this.frames.t.length ? this.frames.t[0] : 0;
    this.t1 = this.frames.t.length ? this.frames.t[this.frames.t.length - 1] : 0;
    this.root.querySelector('.mr-title').textContent = `Replay ${replay.title}`;
    this.root.querySelector('.mr-status').textContent = replay.success
      ? `succeeded, t_exe ${replay.t_exe.toFixed(1)} s`
      : `failed: ${replay.reason}`;
    if (this.group) this.scene.remove(this.group);
    this.group = new THREE.Group();
    const only = params.only;
    this.bodies = replay.bodies.map((body, i) => {
      const object = new THREE.Group();
      if (!only || only.split(',').includes(body.kind)) {
        for (const geom of body.geoms) {
          const o = geomObject(geom, replay.meshes);
          if (o) object.add(o);
        }
      }
      if (replay.pose0[i].length === 7) setPose(object, replay.pose0[i]);
      this.group.add(object);
      return object;
    });
    this.scene.add(this.group);
    this.buildTimeline();
    this.aim();
    if (params.speed) this.speedSelect.value = String(params.speed);
    const t = params.t === 'end' ? this.t1 : params.t !== undefined ? Number(params.t) : this.t0;
    this.seek(Number.isFinite(t) ? t : this.t0);
    this.setPlaying(!params.paused && params.t === undefined);
    document.body.dataset.replay = replay.key;
  }

  // The camera looks at the arm, its tools and the work piece as they stand at the start, from
  // the front right, whatever `only` hides (so views with and without it match).
  aim() {
    const box = new THREE.Box3();
    const corner = new THREE.Vector3();
    this.replay.bodies.forEach((body, i) => {
      if (body.kind === 'cell' || this.replay.pose0[i].length !== 7) return;
      box.expandByPoint(corner.set(...this.replay.pose0[i].slice(0, 3)));
    });
    if (box.isEmpty()) box.setFromObject(this.group);
    const parts = new THREE.Box3();
    this.replay.bodies.forEach((body, i) => {
      if (body.kind === 'component') parts.expandByPoint(corner.set(...this.replay.pose0[i].slice(0, 3)));
    });
    // Half way between the middle of everything and the work piece, which is what a user watches.
    const centre = box.getCenter(new THREE.Vector3());
    if (!parts.isEmpty()) centre.lerp(parts.getCenter(new THREE.Vector3()), 0.5);
    const size = Math.max(box.getSize(new THREE.Vector3()).length(), 0.4);
    this.controls.target.copy(centre);
    this.camera.position.copy(centre).add(new THREE.Vector3(1.3, -1.1, 0.9).normalize().multiplyScalar(size * 1.6));
    this.controls.update();
  }

  buildTimeline() {
    const bar = this.root.querySelector('.mr-timeline');
    bar.querySelectorAll('span, i').forEach((e) => e.remove());
    const span = Math.max(this.t1 - this.t0, 1e-9);
    const x = (t) => `${(100 * (t - this.t0)) / span}%`;
    for (const e of this.replay.timeline) {
      const s = document.createElement('span');
      s.style.left = x(e.t0);
      s.style.width = `${(100 * Math.max(e.t1 - e.t0, 0)) / span}%`;
      s.style.background = MODE_COLOURS[e.mode] || '#999';
      s.title = `${e.stage} ${e.primitive} ${e.component} ${e.axes} ${e.outcome}`;
      bar.appendChild(s);
    }
    for (const e of this.replay.events) {
      const i = document.createElement('i');
      i.style.left = x(e.t);
      i.title = `${e.t.toFixed(1)} s ${e.component}: ${e.signal} (${e.cause}) → ${e.recovery}`;
      bar.appendChild(i);
    }
    this.cursor = bar.querySelector('.mr-cursor');
  }

  frameAt(t) {
    const ts = this.frames.t;
    let lo = 0;
    let hi = ts.length - 1;
    while (lo < hi) {
      const mid = (lo + hi + 1) >> 1;
      if (ts[mid] <= t) lo = mid; else hi = mid - 1;
    }
    return lo;
  }

  seek(t) {
    this.t = Math.min(Math.max(t, this.t0), this.t1);
    if (this.frames.t.length) {
      const f = this.frameAt(this.t);
      const poses = this.frames.poses[f];
      this.frames.moving.forEach((body, k) => setPose(this.bodies[body], poses.subarray(7 * k, 7 * k + 7)));
    }
    const entry = this.replay.timeline.filter((e) => e.t0 <= this.t).pop();
    this.root.querySelector('.mr-label').textContent = entry
      ? `${entry.stage.padEnd(12)}${entry.primitive.padEnd(10)}${(entry.component || '').padEnd(14)}` +
        `${(entry.tool || '/').padEnd(12)}${entry.mode.padEnd(5)} ${entry.axes}  ${entry.outcome}`
      : '';
    const span = Math.max(this.t1 - this.t0, 1e-9);
    this.root.querySelector('.mr-time').textContent = `${this.t.toFixed(1)} s / ${this.t1.toFixed(1)} s`;
    this.root.querySelector('.mr-scrub').value = String(Math.round((1000 * (this.t - this.t0)) / span));
    if (this.cursor) this.cursor.style.left = `${(100 * (this.t - this.t0)) / span}%`;
    this.draw();
  }

  setPlaying(playing) {
    this.playing = playing;
    this.root.querySelector('.mr-play').textContent = playing ? 'pause' : 'play';
    if (!playing) return;
    if (this.t >= this.t1) this.seek(this.t0);
    let last = performance.now();
    const tick = (now) => {
      if (!this.playing) return;
      const dt = ((now - last) / 1000) * Number(this.speedSelect.value);
      last = now;
      this.seek(this.t + dt);
      if (this.t >= this.t1) { this.setPlaying(false); return; }
      requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
  }

  draw() {
    const w = this.canvas.clientWidth || 960;
    const h = this.canvas.clientHeight || 540;
    if (this.canvas.width !== w || this.canvas.height !== h) {
      this.renderer.setSize(w, h, false);
      this.camera.aspect = w / h;
      this.camera.updateProjectionMatrix();
    }
    this.renderer.render(this.scene, this.camera);
  }
}

let viewer = null;

function open() {
  const params = parseHash();
  const key = params.replay;
  const root = document.getElementById('maintbot-replay');
  if (!key || !root) return;
  root.hidden = false;
  root.classList.toggle('solo', Boolean(params.solo || params.bare));
  root.classList.toggle('bare', Boolean(params.bare));
  if (params.solo || params.bare) document.body.style.overflow = 'hidden';
  const show = () => {
    if (!viewer) viewer = new Viewer(root);
    viewer.show(window.MAINTBOT_REPLAYS[key], params);
    if (!params.solo) root.scrollIntoView();
  };
  if (window.MAINTBOT_REPLAYS && window.MAINTBOT_REPLAYS[key]) { show(); return; }
  const script = document.createElement('script');
  script.src = `replay/${encodeURIComponent(key)}.js`;
  script.onload = show;
  script.onerror = () => {
    root.textContent = `No replay recorded for ${key} (replay/${key}.js is not beside this report).`;
  };
  document.head.appendChild(script);
}

const style = document.createElement('style');
style.textContent = STYLE;
document.head.appendChild(style);
window.MAINTBOT_REPLAYS = window.MAINTBOT_REPLAYS || {};
window.addEventListener('hashchange', open);
if (document.readyState === 'loading') document.addEventListener('DOMContentLoaded', open); else open();
