// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// The splinemesh viewer (web/viewer/index.html). The main view loads a glTF
// file with three.js's GLTFLoader and the splinemesh plugin: from a URL by
// HTTP Range requests (SplinemeshRangeSource), showing the first layer of
// each bspline stream as soon as it is decoded and then each further layer;
// from local files, from memory. The Draco view loads a second file as any
// three.js application loads a KHR_draco_mesh_compression file (the whole
// file, then DRACOLoader with draco3d's decoder). Both views share one camera.
//
//   ?url=FILE        the main file (relative to the page, or absolute)
//   ?draco=FILE      the Draco side
//   ?layer=K         after the progressive load, show layer K
//   ?preload=0       start the decoders when the first file needs them
//
// For tests and benchmarks: window.viewer.load(url, dracoUrl) resolves with
// each view's stats once every layer is shown; window.viewer.stats() and
// setWireframe / setFlat / showLayer.
import * as THREE from 'three';
import {GLTFLoader} from 'three/addons/loaders/GLTFLoader.js';
import {DRACOLoader} from 'three/addons/loaders/DRACOLoader.js';
import {OrbitControls} from 'three/addons/controls/OrbitControls.js';
import {RoomEnvironment} from 'three/addons/environments/RoomEnvironment.js';
import {MeshoptDecoder} from 'three/addons/libs/meshopt_decoder.module.js';
import {SplinemeshDecoderPool, SplinemeshGLTFPlugin, SplinemeshRangeSource} from '../three/SplinemeshGLTFPlugin.js';

const $ = (id) => document.getElementById(id);
const params = new URLSearchParams(location.search);
const pool = new SplinemeshDecoderPool({decoderPath: new URL('../dist/', location.href).href});
const dracoLoader = new DRACOLoader().setDecoderPath(new URL('../draco3d/', location.href).href);
dracoLoader.setDecoderConfig({type: 'wasm'});
// Both decoders start with the page (?preload=0: when the first file needs
// them): the pool's workers compile and warm up; DRACOLoader.preload()
// fetches Draco's decoder (its workers start with the first file).
const preloaded = params.get('preload') === '0' ? Promise.resolve()
  : Promise.all([pool.preload(), dracoLoader.preload().decoderPending]);

const camera = new THREE.PerspectiveCamera(40, 1, 0.01, 1000);
let framed = false;
let wireframe = false;
let flat = false;

function message(text, info = false) {
  $('message').textContent = text || '';
  $('message').className = info ? 'info' : '';
  $('message').title = text || '';
}

const kb = (n) => (n === undefined || n === null ? '–' : n < 10240 ? `${n} B` : `${(n / 1024).toFixed(1)} KB`);
const ms = (t) => (t === undefined || t === null ? '–' : `${t.toFixed(0)} ms`);
const count = (n) => (n === undefined ? '–' : n.toLocaleString('en-US'));

// The compressed mesh data of a glTF document: the bytes of its splinemesh
// streams and of its Draco buffer views.
function meshDataBytes(json) {
  let bytes = 0;
  const views = json.bufferViews || [];
  for (const mesh of json.meshes || []) {
    for (const p of mesh.primitives || []) {
      const ext = p.extensions || {};
      for (const name of ['EXT_bspline_mesh_compression', 'KHR_draco_mesh_compression']) {
        if (ext[name] && views[ext[name].bufferView]) bytes += views[ext[name].bufferView].byteLength;
      }
    }
  }
  return bytes;
}

class View {
  constructor(section, label) {
    this.section = section;
    this.label = label;
    this.canvas = section.querySelector('canvas');
    this.table = section.querySelector('.stats');
    this.renderer = new THREE.WebGLRenderer({canvas: this.canvas, antialias: true, preserveDrawingBuffer: true});
    this.renderer.setPixelRatio(Math.min(2, window.devicePixelRatio || 1));
    this.renderer.toneMapping = THREE.NeutralToneMapping;
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0xe8eaed);
    this.scene.environment = new THREE.PMREMGenerator(this.renderer).fromScene(new RoomEnvironment(), 0.04).texture;
    this.scene.environmentIntensity = 0.5;
    // A key light from above the camera, which follows it, so that the shape reads from every side.
    this.light = new THREE.DirectionalLight(0xffffff, 1.6);
    this.scene.add(this.light, this.light.target);
    this.model = null;
    this.gltf = null;
    this.stats = {};
    this.generation = 0;
    new ResizeObserver(() => this.resize()).observe(section);
  }

  resize() {
    const w = this.section.clientWidth, h = this.section.clientHeight;
    if (w === 0 || h === 0) return;
    this.renderer.setSize(w, h, false);
    if (this === views.main) {
      camera.aspect = w / h;
      camera.updateProjectionMatrix();
    }
    requestRender();
  }

  clear() {
    if (this.model) {
      this.scene.remove(this.model);
      this.model.traverse((o) => {
        if (o.geometry) o.geometry.dispose();
        for (const m of [].concat(o.material || [])) {
          for (const v of Object.values(m)) if (v && v.isTexture) v.dispose();
          m.dispose();
        }
      });
    }
    this.model = null;
    this.gltf = null;
    this.stats = {};
    this.showStats();
  }

  setModel(gltf) {
    this.gltf = gltf;
    this.model = gltf.scene || gltf.scenes[0];
    this.scene.add(this.model);
    this.model.traverse((o) => {
      for (const m of [].concat(o.material || [])) m.userData.flatShadingOfFile = m.flatShading;
    });
    applyMaterialToggles(this);
    const meshes = new Set();
    let vertices = 0, faces = 0;
    this.model.traverse((o) => {
      if (!o.isMesh || meshes.has(o.geometry)) return;
      meshes.add(o.geometry);
      const position = o.geometry.getAttribute('position');
      vertices += position ? position.count : 0;
      faces += o.geometry.index ? o.geometry.index.count / 3 : position ? position.count / 3 : 0;
    });
    Object.assign(this.stats, {vertices, faces, meshData: meshDataBytes(gltf.parser.json)});
  }

  showStats() {
    const s = this.stats;
    const rows = [
      ['file', s.name || '–'],
      ['file size', kb(s.fileBytes)],
      ['fetched', kb(s.fetchedBytes)],
      ['mesh data', kb(s.meshData)],
      ['layer', s.layers > 1 ? `${s.layer} / ${s.layers}` : s.layers === 1 ? '1 / 1' : '–'],
      ['decode', ms(s.decodeMs)],
      ['first picture', ms(s.firstPictureMs)],
      ['all layers', ms(s.allLayersMs)],
      ['vertices', count(s.vertices)],
      ['faces', count(s.faces)],
    ];
    this.table.innerHTML = '';
    for (const [k, v] of rows) {
      const tr = this.table.insertRow();
      tr.insertCell().textContent = k;
      tr.insertCell().textContent = v;
    }
    this.section.querySelector('.title').textContent = this.label + (s.name ? ': ' + s.name : '');
  }

  render() {
    this.light.position.copy(camera.position).add(camera.up.clone().multiplyScalar(camera.position.distanceTo(controls.target) * 0.5));
    this.light.target.position.copy(controls.target);
    this.renderer.render(this.scene, camera);
  }
}

const views = {};
views.main = new View($('view-main'), 'splinemesh');
views.draco = new View($('view-draco'), 'Draco');
const controls = new OrbitControls(camera, $('views'));
controls.addEventListener('change', () => requestRender());

let renderQueued = false;
function requestRender() {
  if (renderQueued) return;
  renderQueued = true;
  requestAnimationFrame(() => {
    renderQueued = false;
    views.main.render();
    if (!views.draco.section.hidden) views.draco.render();
  });
}

// Resolves after the next frame has been drawn.
function nextFrame() {
  requestRender();
  return new Promise((resolve) => requestAnimationFrame(() => resolve()));
}

function frame(model) {
  const box = new THREE.Box3().setFromObject(model);
  if (box.isEmpty()) return;
  const size = box.getSize(new THREE.Vector3()).length();
  const center = box.getCenter(new THREE.Vector3());
  camera.near = size / 200;
  camera.far = size * 20;
  camera.position.copy(center).add(new THREE.Vector3(0.6, 0.45, 1).normalize().multiplyScalar(size * 1.3));
  camera.updateProjectionMatrix();
  controls.target.copy(center);
  controls.update();
  framed = true;
}

function applyMaterialToggles(view) {
  if (!view.model) return;
  view.model.traverse((o) => {
    for (const m of [].concat(o.material || [])) {
      m.wireframe = wireframe;
      const f = flat || !!m.userData.flatShadingOfFile;
      if (m.flatShading !== f) {
        m.flatShading = f;
        m.needsUpdate = true;
      }
    }
  });
}

// The files a local .gltf refers to are given by name from the selection.
function localInput(files) {
  const main = files.find((f) => /\.(glb|gltf)$/i.test(f.name));
  if (!main) throw new Error('choose a .glb or .gltf file (and the .bin and images of a .gltf)');
  return {name: main.name, file: main, files};
}

// Loads `input` ({url} or {file, files}) into `view`; with the splinemesh
// plugin (progressive) for the main view. Resolves when every layer is shown.
async function load(view, input) {
  const generation = ++view.generation;
  const t0 = performance.now();
  view.clear();
  let name = input.name || String(input.url).split(/[?#]/)[0].split('/').pop();
  try {
    name = decodeURIComponent(name);
  } catch (e) {
    // shown as it is
  }
  if (view.api) view.api.cancel();  // the previous file's layers stop
  view.api = null;
  const stats = view.stats = {name};
  view.showStats();
  const manager = new THREE.LoadingManager();
  // Draco and meshopt files too (splinemesh encode --compress-animation writes EXT_meshopt_compression).
  const loader = new GLTFLoader(manager).setDRACOLoader(dracoLoader).setMeshoptDecoder(MeshoptDecoder);
  const last = new Map();
  let source = null;
  const stopAt = Number(params.get('layer')) || 0;
  const onProgress = (e) => {
    if (generation !== view.generation) return;
    last.set(e.mesh + '/' + e.primitive, e);
    // What the first picture needed: fetched by the last of its decodes.
    if (e.first && source) stats.firstPictureBytes = Math.max(stats.firstPictureBytes || 0, e.fetchedBytes);
    stats.decodeTotalMs = (stats.decodeTotalMs || 0) + e.decodeMs;
    const events = [...last.values()];
    stats.layer = events.reduce((k, x) => Math.max(k, x.layer), 0);
    stats.layers = events.reduce((k, x) => Math.max(k, x.layers), 1);
    stats.decodeMs = events.reduce((t, x) => t + x.decodeMs, 0);
    if (source) stats.fetchedBytes = source.fetchedBytes;
    view.showStats();
    syncLayerSlider();
    requestRender();
  };
  const plugin = (options) => (parser) => new SplinemeshGLTFPlugin(parser, {pool, onProgress, ...options});
  let gltf;
  const urls = [];
  try {
    if (input.url && view === views.main) {
      source = await SplinemeshRangeSource.open(input.url);
      loader.register(plugin({progressive: true, source}));
      gltf = await loader.parseAsync(source.json, source.resourcePath);
      stats.fileBytes = source.fileBytes || undefined;
      stats.fetchedBytes = source.fetchedBytes;
    } else if (input.url) {
      // As a three.js application loads a file: all of it, then parse.
      const response = await fetch(input.url);
      if (!response.ok) throw new Error(`${input.url}: HTTP ${response.status}`);
      const buffer = await response.arrayBuffer();
      stats.fileBytes = stats.fetchedBytes = buffer.byteLength;
      const url = new URL(input.url, location.href).href;
      loader.register(plugin({progressive: false}));
      gltf = await loader.parseAsync(buffer, url.slice(0, url.lastIndexOf('/') + 1));
    } else {
      const byName = new Map();
      for (const f of input.files) {
        const u = URL.createObjectURL(f);
        urls.push(u);
        byName.set(f.name, u);
      }
      manager.setURLModifier((u) => byName.get(decodeURIComponent(u.split(/[?#]/)[0].split('/').pop())) || u);
      const buffer = await input.file.arrayBuffer();
      stats.fileBytes = stats.fetchedBytes = buffer.byteLength;
      loader.register(plugin({progressive: view === views.main}));
      gltf = await loader.parseAsync(/\.gltf$/i.test(input.file.name) ? new TextDecoder().decode(buffer) : buffer, '');
    }
    stats.parsedMs = performance.now() - t0;
    if (generation !== view.generation) {
      if (gltf.userData.splinemesh) gltf.userData.splinemesh.cancel();
      return stats;
    }
    view.api = gltf.userData.splinemesh || null;
    view.setModel(gltf);
    if (view === views.main || !framed) frame(view.model);
    await nextFrame();
    stats.firstPictureMs = performance.now() - t0;
    if (!source) stats.firstPictureBytes = stats.fetchedBytes;
    view.showStats();
    syncLayerSlider();
    await gltf.userData.splinemeshRefined;
    if (stopAt > 0 && gltf.userData.splinemesh) await gltf.userData.splinemesh.showLayer(stopAt);
    await nextFrame();
    if (generation !== view.generation) return stats;
    if (source) stats.fetchedBytes = source.fetchedBytes;
    stats.allLayersMs = performance.now() - t0;
    view.showStats();
    syncLayerSlider();
    return stats;
  } catch (e) {
    if (generation === view.generation) {
      stats.error = String(e.message || e);
      message(`${view.label}: ${stats.error}`);
      view.showStats();
    }
    throw e;
  } finally {
    for (const u of urls) URL.revokeObjectURL(u);
  }
}

function syncLayerSlider() {
  const api = views.main.gltf && views.main.gltf.userData.splinemesh;
  const slider = $('layer');
  if (!api || api.layers <= 1) {
    slider.disabled = true;
    slider.max = 1;
    $('layer-label').textContent = '–';
    return;
  }
  slider.max = api.layers;
  slider.value = api.layer();
  slider.disabled = views.main.stats.allLayersMs === undefined;
  $('layer-label').textContent = `${api.layer()} / ${api.layers}`;
}

async function showLayer(k) {
  const api = views.main.gltf && views.main.gltf.userData.splinemesh;
  if (!api) return;
  await api.showLayer(k);
  syncLayerSlider();
  await nextFrame();
}

async function open(mainInput, dracoInput) {
  message('');
  document.querySelector('.hint').hidden = true;
  const main = mainInput ? load(views.main, mainInput) : null;
  let draco = null;
  if (dracoInput) {
    views.draco.section.hidden = false;
    views.draco.resize();
    draco = load(views.draco, dracoInput);
  }
  // Each load's own stats (a later load replaces the view's).
  const results = await Promise.allSettled([main, draco]);
  const failed = results.find((r) => r.status === 'rejected');
  if (failed) throw failed.reason;
  return {main: main ? {...results[0].value} : null, draco: draco ? {...results[1].value} : null};
}

function openFromQuery() {
  const url = params.get('url'), draco = params.get('draco');
  if (!url && !draco) return;
  document.querySelector('.hint').hidden = true;
  open(url ? {url} : null, draco ? {url: draco} : null).catch((e) => console.error(e));
}

function setQuery(url, draco) {
  const q = new URLSearchParams();
  if (url) q.set('url', url);
  if (draco) q.set('draco', draco);
  history.replaceState(null, '', '?' + q.toString());
}

// Controls.
$('wireframe').addEventListener('change', (e) => {
  wireframe = e.target.checked;
  applyMaterialToggles(views.main);
  applyMaterialToggles(views.draco);
  requestRender();
});
$('flat').addEventListener('change', (e) => {
  flat = e.target.checked;
  applyMaterialToggles(views.main);
  applyMaterialToggles(views.draco);
  requestRender();
});
$('layer').addEventListener('input', (e) => {
  $('layer-label').textContent = `${e.target.value} / ${e.target.max}`;
  showLayer(Number(e.target.value)).catch((err) => message(String(err.message || err)));
});
const openFiles = (files, draco) => {
  if (!files.length) return;
  document.querySelector('.hint').hidden = true;
  let input;
  try {
    input = localInput(files);
  } catch (e) {
    message(e.message);
    return;
  }
  setQuery(null, null);
  open(draco ? null : input, draco ? input : null).catch((e) => console.error(e));
};
$('file').addEventListener('change', (e) => openFiles([...e.target.files], false));
$('draco-file').addEventListener('change', (e) => openFiles([...e.target.files], true));
let dragDepth = 0;
window.addEventListener('dragenter', (e) => { e.preventDefault(); ++dragDepth; $('drop').hidden = false; });
window.addEventListener('dragleave', () => { if (--dragDepth <= 0) { dragDepth = 0; $('drop').hidden = true; } });
window.addEventListener('dragover', (e) => e.preventDefault());
window.addEventListener('drop', (e) => {
  e.preventDefault();
  dragDepth = 0;
  $('drop').hidden = true;
  openFiles([...e.dataTransfer.files], e.shiftKey);
});

// The served data folder's files (`npm start` serves one), for the menu:
// choosing NAME.glb opens NAME.draco.glb beside it when there is one.
fetch(new URL('../data/', location.href)).then((r) => (r.ok ? r.json() : [])).then((names) => {
  if (!Array.isArray(names) || names.length === 0) return;
  const select = $('samples');
  for (const n of names.filter((n) => !/\.draco\.gl(b|tf)$/i.test(n))) select.add(new Option(n, n));
  select.hidden = false;
  select.addEventListener('change', () => {
    const n = select.value;
    if (!n) return;
    const twin = n.replace(/\.(glb|gltf)$/i, '.draco.$1');
    const url = '../data/' + encodeURIComponent(n), draco = names.includes(twin) ? '../data/' + encodeURIComponent(twin) : null;
    setQuery(url, draco);
    document.querySelector('.hint').hidden = true;
    open({url}, draco ? {url: draco} : null).catch((e) => console.error(e));
  });
}).catch(() => {});

window.viewer = {
  load: (url, dracoUrl) => open(url ? {url} : null, dracoUrl ? {url: dracoUrl} : null),
  stats: () => ({main: {...views.main.stats}, draco: {...views.draco.stats}}),
  setWireframe: (b) => { $('wireframe').checked = b; $('wireframe').dispatchEvent(new Event('change')); return nextFrame(); },
  setFlat: (b) => { $('flat').checked = b; $('flat').dispatchEvent(new Event('change')); return nextFrame(); },
  showLayer,
  // The main view's mesh positions (each mesh's, in scene order).
  positions: () => {
    const list = [];
    if (views.main.model) views.main.model.traverse((o) => { if (o.isMesh) list.push(Array.from(o.geometry.getAttribute('position').array)); });
    return list;
  },
  preloaded: () => preloaded.then(() => true),
  ready: true,
};
views.main.resize();
openFromQuery();
