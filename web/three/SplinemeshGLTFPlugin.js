// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// three.js GLTFLoader plugin for EXT_bspline_mesh_compression, registered as
// three.js registers EXT_meshopt_compression:
//
//   import {GLTFLoader} from 'three/addons/loaders/GLTFLoader.js';
//   import {SplinemeshDecoderPool, SplinemeshGLTFPlugin} from './SplinemeshGLTFPlugin.js';
//   const pool = new SplinemeshDecoderPool({decoderPath: '/splinemesh/dist/'});
//   const loader = new GLTFLoader();
//   loader.register((parser) => new SplinemeshGLTFPlugin(parser, {pool, progressive: true,
//     onProgress: (e) => console.log(e.mesh, e.primitive, e.layer, '/', e.layers, e.bytes)}));
//   // e: {mesh, primitive, layer, layers, bytes, totalBytes, decodeMs, vertices, faces, positions}
//   const gltf = await loader.loadAsync('model.glb');
//   await gltf.userData.splinemeshRefined;  // progressive: every layer shown
//
// How: before the scene is built (beforeRoot) every compressed primitive's
// stream is decoded in a pool of Web Workers, and each of its accessors
// without data gets a buffer view of the decoded values, which the plugin
// serves (loadBufferView). GLTFLoader then builds materials, skins, morph
// targets and nodes as for any file. With `progressive`, a bspline stream
// is first decoded from its first layer only (the extension's `layers`),
// and after the scene is built the next layers are decoded one by one and
// swapped into the geometry in place, each reported to onProgress.
const NAME = 'EXT_bspline_mesh_compression';

// The worker: loads the decoder and decodes on request; the typed arrays go
// back transferred.
const WORKER_SOURCE = `
let decoder = null;
self.onmessage = async (event) => {
  const {id, type, decoderPath, bytes, options} = event.data;
  try {
    if (type === 'init') {
      importScripts(decoderPath + 'splinemesh_decoder.js', decoderPath + 'splinemesh.js');
      decoder = await self.SplinemeshDecoder.createDecoder();
      self.postMessage({id, ok: true});
      return;
    }
    const t0 = performance.now();
    const mesh = decoder.decode(new Uint8Array(bytes), options);
    mesh.decodeMs = performance.now() - t0;
    const transfer = [mesh.positions.buffer, mesh.indices.buffer];
    for (const a of mesh.attributes) transfer.push(a.array.buffer);
    self.postMessage({id, ok: true, mesh}, transfer);
  } catch (e) {
    self.postMessage({id, ok: false, code: e.code || 'INTERNAL', message: String(e.message || e)});
  }
};`;

export class SplinemeshError extends Error {
  constructor(code, message) {
    super(message);
    this.name = 'SplinemeshError';
    this.code = code;
  }
}

// Decodes streams in up to `workers` Web Workers (default: the hardware
// threads, at most 4). decode(bytes, {layers, prefixBytes}) -> Promise of the
// mesh web/splinemesh.js returns; a stream that does not decode rejects with
// a SplinemeshError. dispose() ends the workers.
export class SplinemeshDecoderPool {
  constructor(options = {}) {
    const base = typeof location !== 'undefined' ? location.href : undefined;
    this.decoderPath = new URL(options.decoderPath || './', base).href;
    const threads = typeof navigator !== 'undefined' && navigator.hardwareConcurrency ? navigator.hardwareConcurrency : 2;
    this.size = Math.max(1, options.workers || Math.min(4, threads));
    this.workers = [];
    this.pending = new Map();
    this.next = 0;
    this.url = URL.createObjectURL(new Blob([WORKER_SOURCE], {type: 'application/javascript'}));
  }

  _worker(i) {
    if (!this.workers[i]) {
      const worker = new Worker(this.url);
      const state = {worker, load: 0};
      worker.onmessage = (event) => {
        const {id, ok, mesh, code, message} = event.data;
        const p = this.pending.get(id);
        if (!p) return;
        this.pending.delete(id);
        state.load--;
        if (ok) p.resolve(mesh);
        else p.reject(new SplinemeshError(code, message));
      };
      worker.onerror = (event) => {
        for (const [id, p] of this.pending) {
          if (p.state === state) {
            this.pending.delete(id);
            p.reject(new SplinemeshError('INTERNAL', 'decoder worker failed: ' + (event.message || 'error')));
          }
        }
      };
      state.ready = this._call(state, {type: 'init', decoderPath: this.decoderPath});
      this.workers[i] = state;
    }
    return this.workers[i];
  }

  _call(state, message, transfer) {
    const id = this.next++;
    state.load++;
    return new Promise((resolve, reject) => {
      this.pending.set(id, {resolve, reject, state});
      state.worker.postMessage({id, ...message}, transfer || []);
    });
  }

  async decode(bytes, options = {}) {
    let best = this._worker(0);
    for (let i = 1; i < this.size; ++i) {
      const w = this.workers[i] || (best.load > 0 ? this._worker(i) : null);
      if (w && w.load < best.load) best = w;
    }
    await best.ready;
    const copy = bytes.slice();  // transferred to the worker
    return this._call(best, {type: 'decode', bytes: copy.buffer, options}, [copy.buffer]);
  }

  dispose() {
    for (const w of this.workers) if (w) w.worker.terminate();
    this.workers = [];
    URL.revokeObjectURL(this.url);
  }
}

const INDEX_ARRAYS = {5121: Uint8Array, 5123: Uint16Array, 5125: Uint32Array};

export class SplinemeshGLTFPlugin {
  // options: pool (a SplinemeshDecoderPool, or anything with decode(bytes,
  // options) -> Promise), progressive (bool), onProgress (function).
  constructor(parser, options = {}) {
    this.name = NAME;
    this.parser = parser;
    this.pool = options.pool;
    this.progressive = !!options.progressive;
    this.onProgress = options.onProgress || null;
    this.slots = [];
    this.primitives = [];
  }

  beforeRoot() {
    const json = this.parser.json;
    const used = (json.extensionsUsed || []).indexOf(NAME) >= 0;
    if (!used) return null;
    if (!this.pool) throw new Error('SplinemeshGLTFPlugin: pass {pool: new SplinemeshDecoderPool(...)}');
    const tasks = [];
    (json.meshes || []).forEach((mesh, m) => {
      (mesh.primitives || []).forEach((prim, p) => {
        const ext = prim.extensions && prim.extensions[NAME];
        if (ext) tasks.push(this._prepare(m, p, prim, ext));
      });
    });
    return Promise.all(tasks);
  }

  async _prepare(m, p, prim, ext) {
    const view = await this.parser.getDependency('bufferView', ext.bufferView);
    const bytes = new Uint8Array(view);
    const layers = Array.isArray(ext.layers) ? ext.layers : [];
    const partial = this.progressive && layers.length > 1;
    const t0 = performance.now();
    const mesh = await this.pool.decode(partial ? bytes.subarray(0, layers[0]) : bytes,
                                        partial ? {prefixBytes: layers[0]} : {});
    const record = {m, p, bytes, layers, layer: partial ? 1 : Math.max(1, layers.length), vertexCount: mesh.vertexCount};
    this._fill(prim, ext, mesh, record);
    this.primitives.push(record);
    this._report(record, mesh, performance.now() - t0);
  }

  _report(record, mesh, ms) {
    if (!this.onProgress) return;
    const n = Math.max(1, record.layers.length);
    this.onProgress({
      mesh: record.m, primitive: record.p, layer: record.layer, layers: n,
      bytes: record.layers.length ? record.layers[record.layer - 1] : record.bytes.length,
      totalBytes: record.bytes.length, decodeMs: mesh.decodeMs !== undefined ? mesh.decodeMs : ms,
      vertices: mesh.vertexCount, faces: mesh.faceCount, positions: mesh.positions,
    });
  }

  // Gives each accessor of the primitive that has no data a view of the decoded values.
  _fill(prim, ext, mesh, record) {
    const json = this.parser.json;
    const ids = ext.attributes || {};
    const data = (semantic, ids) => {
      if (semantic === 'POSITION') return mesh.positions;
      const id = ids[semantic];
      return id > 0 && id <= mesh.attributes.length ? mesh.attributes[id - 1].array : null;
    };
    const give = (accessorIndex, array) => {
      const accessor = json.accessors[accessorIndex];
      if (!accessor || accessor.bufferView !== undefined || !array) return;
      const slot = this.slots.push(array.buffer.slice(array.byteOffset, array.byteOffset + array.byteLength)) - 1;
      json.bufferViews = json.bufferViews || [];
      json.bufferViews.push({buffer: 0, byteLength: array.byteLength, extensions: {[NAME]: {decoded: slot}}});
      accessor.bufferView = json.bufferViews.length - 1;
    };
    for (const [semantic, accessorIndex] of Object.entries(prim.attributes || {})) {
      give(accessorIndex, data(semantic, ids));
    }
    (prim.targets || []).forEach((target, t) => {
      const targetIds = (ext.targets && ext.targets[t]) || {};
      for (const [semantic, accessorIndex] of Object.entries(target)) {
        const id = targetIds[semantic];
        give(accessorIndex, id > 0 && id <= mesh.attributes.length ? mesh.attributes[id - 1].array : null);
      }
    });
    if (prim.indices !== undefined) {
      const accessor = json.accessors[prim.indices];
      const Type = accessor && INDEX_ARRAYS[accessor.componentType];
      if (Type) give(prim.indices, Type === Uint32Array ? mesh.indices : Type.from(mesh.indices));
    }
    record.positionAccessor = prim.attributes ? prim.attributes.POSITION : undefined;
  }

  loadBufferView(index) {
    const view = this.parser.json.bufferViews[index];
    const e = view && view.extensions && view.extensions[NAME];
    if (e && e.decoded !== undefined) return Promise.resolve(this.slots[e.decoded]);
    return null;
  }

  afterRoot(result) {
    const pending = this.primitives.filter((r) => r.layer < r.layers.length);
    if (!this.progressive || pending.length === 0) {
      result.userData.splinemeshRefined = Promise.resolve();
      return null;
    }
    // The three.js meshes of each compressed primitive.
    const targets = new Map();
    result.scene.traverse((object) => {
      const a = this.parser.associations.get(object);
      if (object.isMesh && a && a.meshes !== undefined && a.primitives !== undefined) {
        const key = a.meshes + '/' + a.primitives;
        if (!targets.has(key)) targets.set(key, []);
        targets.get(key).push(object);
      }
    });
    const refine = async (record) => {
      for (let k = record.layer; k < record.layers.length; ++k) {
        const t0 = performance.now();
        const mesh = await this.pool.decode(record.bytes.subarray(0, record.layers[k]), {prefixBytes: record.layers[k]});
        record.layer = k + 1;
        const done = new Set();
        for (const object of targets.get(record.m + '/' + record.p) || []) {
          const geometry = object.geometry;
          if (done.has(geometry)) continue;
          done.add(geometry);
          const position = geometry.getAttribute('position');
          if (position && position.array.length === mesh.positions.length) {
            position.array.set(mesh.positions);
            position.needsUpdate = true;
            geometry.computeBoundingBox();
            geometry.computeBoundingSphere();
          }
        }
        this._report(record, mesh, performance.now() - t0);
      }
    };
    result.userData.splinemeshRefined = Promise.all(pending.map(refine));
    return null;
  }
}
