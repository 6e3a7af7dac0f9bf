// The tileset viewer (docs/tiles.md): 3d-tiles-renderer draws tileset.json with three.js, refining
// as the camera moves; the shading switches between the tiles' own (enhanced) textures and the
// measures carried as vertex attributes _I1, _I2, _I3. window.terrainfoTiles is what the browser
// test reads.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { TilesRenderer } from '3d-tiles-renderer';

const state = window.terrainfoTiles = {
  ready: false, firstFrameMs: null, errors: [], mode: 'texture', frames: 0,
};
const status = document.getElementById('status');
const fail = (what) => {
  state.errors.push(String(what));
  document.getElementById('message').textContent = String(what);
};

if (location.protocol === 'file:') {
  fail('Open this page through a web server: python3 -m http.server in this folder, then http://127.0.0.1:8000/');
}

const tileset = await (await fetch('tileset.json')).json();
const extras = (tileset.asset && tileset.asset.extras) || {};
const measures = extras.measures || [];
const ranges = extras.measure_ranges || {};

const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio);
renderer.setSize(window.innerWidth, window.innerHeight);
renderer.setClearColor(0x20242a);
document.body.appendChild(renderer.domElement);
const scene = new THREE.Scene();
scene.add(new THREE.HemisphereLight(0xffffff, 0x444444, 2.0));
const sun = new THREE.DirectionalLight(0xffffff, 1.5);
sun.position.set(1, 2, 1);
scene.add(sun);

// The tileset's frame (z up: east, north, up metres, or the model's local frame) shown y up; the
// root transform (ENU -> ECEF) undone so that the model sits at the origin.
const rootToLocal = new THREE.Matrix4();
if (tileset.root.transform) rootToLocal.fromArray(tileset.root.transform).invert();
const zUpToYUp = new THREE.Matrix4().makeRotationX(-Math.PI / 2);
const frame = new THREE.Matrix4().multiplyMatrices(zUpToYUp, rootToLocal);

// The root box in the shown frame: where the camera starts.
const b = tileset.root.boundingVolume.box;
const centre = new THREE.Vector3(b[0], b[1], b[2]).applyMatrix4(zUpToYUp);
const radius = Math.max(1e-3, Math.hypot(b[3], b[4], b[5]) + Math.hypot(b[6], b[7], b[8]) +
                               Math.hypot(b[9], b[10], b[11]));

const camera = new THREE.PerspectiveCamera(50, window.innerWidth / window.innerHeight,
                                           radius / 1000, radius * 100);
const controls = new OrbitControls(camera, renderer.domElement);
controls.target.copy(centre);
camera.position.copy(centre).add(new THREE.Vector3(0.3, 1.2, 1.0).normalize().multiplyScalar(radius * 1.6));
controls.update();

// An absolute URL: 3d-tiles-renderer takes the folder of the tileset's URL as the contents' base.
const tiles = new TilesRenderer(new URL('tileset.json', window.location.href).href);
tiles.errorTarget = 4;  // screen-space error in pixels before a tile is refined
tiles.group.matrixAutoUpdate = false;
tiles.group.matrix.copy(frame);
tiles.group.updateMatrixWorld(true);
tiles.setCamera(camera);
tiles.setResolutionFromRenderer(camera, renderer);
scene.add(tiles.group);

// Measure shading: a thermal ramp of the scaled value (the tileset's 1-99 % range); -1 = unseen.
const measureMaterials = {};
for (const name of measures) {
  const attr = name.toLowerCase();  // three's GLTFLoader lower-cases application attributes
  const [lo, hi] = ranges[name] || [0, 1];
  measureMaterials[name] = new THREE.ShaderMaterial({
    uniforms: { lo: { value: lo }, hi: { value: hi > lo ? hi : lo + 1 } },
    side: THREE.DoubleSide,
    vertexShader: `attribute float ${attr}; varying float v;
      void main() { v = ${attr}; gl_Position = projectionMatrix * modelViewMatrix * vec4(position, 1.0); }`,
    fragmentShader: `uniform float lo, hi; varying float v;
      vec3 thermal(float s) {
        if (s < 0.25) return mix(vec3(0.0, 0.0, 1.0), vec3(0.0, 1.0, 1.0), s / 0.25);
        if (s < 0.5) return mix(vec3(0.0, 1.0, 1.0), vec3(0.0, 1.0, 0.0), (s - 0.25) / 0.25);
        if (s < 0.75) return mix(vec3(0.0, 1.0, 0.0), vec3(1.0, 1.0, 0.0), (s - 0.5) / 0.25);
        return mix(vec3(1.0, 1.0, 0.0), vec3(1.0, 0.0, 0.0), (s - 0.75) / 0.25);
      }
      void main() {
        if (v < 0.0) { gl_FragColor = vec4(0.45, 0.45, 0.45, 1.0); return; }  // unseen: grey
        gl_FragColor = vec4(thermal(clamp((v - lo) / (hi - lo), 0.0, 1.0)), 1.0);
      }`,
  });
  const o = document.createElement('option');
  o.value = name;
  o.textContent = name.slice(1) + ' (measure)';
  document.getElementById('mode').appendChild(o);
}

function shade(object) {
  object.traverse((c) => {
    if (!c.isMesh) return;
    if (!c.userData.textureMaterial) c.userData.textureMaterial = c.material;
    const m = measureMaterials[state.mode];
    c.material = m && c.geometry.getAttribute(state.mode.toLowerCase()) ? m : c.userData.textureMaterial;
  });
}
tiles.onLoadModel = (s) => shade(s);
tiles.onLoadTileSet = () => { state.tilesetLoaded = true; };

state.setMode = (mode) => {
  state.mode = mode;
  document.getElementById('mode').value = mode;
  document.getElementById('legend').style.display = mode === 'texture' ? 'none' : 'block';
  tiles.group.traverse((c) => { if (c.isMesh) shade(c); });
};
document.getElementById('mode').addEventListener('change', (e) => state.setMode(e.target.value));

// The visible tiles' depths (root = 0) and the loading state, for the test and the status line.
state.visible = () => {
  let maxDepth = -1, triangles = 0;
  for (const t of tiles.visibleTiles) {
    maxDepth = Math.max(maxDepth, t.__depth);
    if (t.cached && t.cached.scene) {
      t.cached.scene.traverse((c) => {
        if (c.isMesh && c.geometry.index) triangles += c.geometry.index.count / 3;
      });
    }
  }
  return { tiles: tiles.visibleTiles.size, maxDepth, triangles };
};
state.loading = () => tiles.stats.downloading + tiles.stats.parsing;
state.failed = () => tiles.stats.failed;
// Moves the camera towards the surface point at the centre of the view (the target moves there
// first): distance times `factor`; the near plane follows the distance.
const raycaster = new THREE.Raycaster();
state.zoom = (factor) => {
  raycaster.setFromCamera(new THREE.Vector2(0, 0), camera);
  const hit = raycaster.intersectObject(tiles.group, true)[0];
  if (hit) controls.target.copy(hit.point);
  const d = camera.position.clone().sub(controls.target).multiplyScalar(factor);
  camera.position.copy(controls.target).add(d);
  camera.near = Math.max(d.length() / 1000, 1e-3);
  camera.updateProjectionMatrix();
  controls.update();
};

window.addEventListener('resize', () => {
  camera.aspect = window.innerWidth / window.innerHeight;
  camera.updateProjectionMatrix();
  renderer.setSize(window.innerWidth, window.innerHeight);
  tiles.setResolutionFromRenderer(camera, renderer);
});

// One frame: tiles traversed (loads requested, refinement chosen) and the scene drawn. The
// animation loop runs it; state.tick lets a test drive frames where the browser's
// requestAnimationFrame stalls (headless Chromium can go seconds without one).
function drawFrame() {
  controls.update();
  camera.updateMatrixWorld();
  tiles.update();
  renderer.render(scene, camera);
  state.frames++;
  const v = state.visible();
  if (state.firstFrameMs === null && v.tiles > 0 && v.triangles > 0) {
    state.firstFrameMs = performance.now();
  }
  if (state.frames % 10 === 0) {
    status.textContent = `${v.tiles} tiles drawn (depth ≤ ${v.maxDepth}), ${v.triangles} triangles, ` +
      `${state.loading()} loading` + (extras.georeferenced ? '' : '; local frame (no CRS)');
  }
}
function frameLoop() {
  requestAnimationFrame(frameLoop);
  drawFrame();
}
state.tick = drawFrame;
state.tiles = tiles; state.camera = camera;
state.ready = true;
frameLoop();
