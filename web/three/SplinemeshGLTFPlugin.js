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
      decoder = await self.SplinemeshDecoder.createDecoder({warmUp: true});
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
    self.postMessage({id, ok: false, code: e.code || 'INTERNAL', message: String(e.detail || e.message || e)});
  }
};`;

// As web/splinemesh.js's: `code` is the library's status, `detail` where;
// the message is both.
export class SplinemeshError extends Error {
  constructor(code, detail) {
    super(code + ': ' + detail);
    this.name = 'SplinemeshError';
    this.code = code;
    this.detail = detail;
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
    this.affinity = new Map();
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

  // `affinity`: decodes with the same key go to the same worker (its
  // decoder keeps what a stream's layers share, with options.cache).
  async decode(bytes, options = {}, affinity = undefined) {
    let best = affinity !== undefined ? this.affinity.get(affinity) : undefined;
    if (best === undefined || !this.workers.includes(best)) {
      best = this._worker(0);
      for (let i = 1; i < this.size; ++i) {
        const w = this.workers[i] || (best.load > 0 ? this._worker(i) : null);
        if (w && w.load < best.load) best = w;
      }
      if (affinity !== undefined) {
        if (this.affinity.size > 64) this.affinity.clear();
        this.affinity.set(affinity, best);
      }
    }
    await best.ready;
    const copy = bytes.slice();  // transferred to the worker
    return this._call(best, {type: 'decode', bytes: copy.buffer, options}, [copy.buffer]);
  }

  // Starts every worker and loads the decoder in each; resolves when they are ready.
  preload() {
    const ready = [];
    for (let i = 0; i < this.size; ++i) ready.push(this._worker(i).ready);
    return Promise.all(ready);
  }

  dispose() {
    for (const w of this.workers) if (w) w.worker.terminate();
    this.workers = [];
    URL.revokeObjectURL(this.url);
  }
}

const INDEX_ARRAYS = {5121: Uint8Array, 5123: Uint16Array, 5125: Uint32Array};
let nextPluginId = 0;

// The values of attribute `id` of a decoded mesh (the extension's ids count
// from 1), or null when the mesh has no such attribute.
function attributeArray(mesh, id) {
  return id > 0 && id <= mesh.attributes.length ? mesh.attributes[id - 1].array : null;
}

// The extension's layer ends, if they are usable: strictly increasing
// integers within the buffer view (else none: the stream is decoded whole,
// and the validator reports the table).
function LayerEnds(ext, view) {
  const layers = ext && Array.isArray(ext.layers) ? ext.layers : [];
  const size = view ? view.byteLength : 0;
  for (let i = 0; i < layers.length; ++i) {
    if (!Number.isInteger(layers[i]) || layers[i] <= (i ? layers[i - 1] : 0) || layers[i] > size) return [];
  }
  return layers;
}

// Reads a .glb or .gltf file's buffers by HTTP Range requests, so that a
// progressive load fetches only what it shows: the JSON first, then every
// buffer view the scene needs (textures, animations, ...) and the first
// layer of each compressed stream, then each further layer's bytes. Bytes
// are fetched once and kept. A server that ignores Range (200) gives the
// whole file, which is then used for everything (data: URIs likewise).
//
//   const source = await SplinemeshRangeSource.open(url);
//   loader.register((parser) => new SplinemeshGLTFPlugin(parser, {pool, progressive: true, source}));
//   const gltf = await loader.parseAsync(source.json, source.resourcePath);
//
// source.fetchedBytes counts the bytes received, source.requests the
// requests, source.fileBytes the files' sizes.
export class SplinemeshRangeSource {
  static async open(url, options = {}) {
    const source = new SplinemeshRangeSource(url, options);
    await source._open();
    return source;
  }

  constructor(url, options = {}) {
    const base = typeof location !== 'undefined' ? location.href : undefined;
    this.url = new URL(url, base).href;
    this.resourcePath = this.url.slice(0, this.url.lastIndexOf('/') + 1);
    this.fetch = options.fetch || ((...args) => fetch(...args));
    this.headBytes = options.headBytes || 4096;
    this.fetchedBytes = 0;
    this.requests = 0;
    this.files = new Map();  // url -> {whole: Uint8Array | null, chunks: [{start, bytes}], size}
    this.buffers = [];       // per buffer: {url, offset}
  }

  async _get(url, start, end) {
    const headers = end !== undefined ? {Range: `bytes=${start}-${end - 1}`} : {};
    ++this.requests;
    const response = await this.fetch(url, {headers});
    if (!response.ok) throw new Error(`SplinemeshRangeSource: ${url}: HTTP ${response.status}`);
    const bytes = new Uint8Array(await response.arrayBuffer());
    this.fetchedBytes += bytes.length;
    const file = this._file(url);
    if (response.status === 206) {
      file.ranges = true;
      const total = /\/(\d+)$/.exec(response.headers.get('Content-Range') || '');
      if (total) file.size = Number(total[1]);
      const at = Number((/bytes (\d+)-/.exec(response.headers.get('Content-Range') || '') || [0, start])[1]);
      this._keep(file, at, bytes);
    } else {
      file.whole = bytes;  // the server ignored the Range header
      file.size = bytes.length;
    }
    return file;
  }

  _file(url) {
    if (!this.files.has(url)) this.files.set(url, {whole: null, chunks: [], inflight: [], size: undefined, ranges: false});
    return this.files.get(url);
  }

  // Keeps [at, at + bytes.length), merging it with the chunks it touches.
  _keep(file, at, bytes) {
    let start = at, end = at + bytes.length;
    const touching = file.chunks.filter((c) => c.start <= end && c.start + c.bytes.length >= start);
    for (const c of touching) { start = Math.min(start, c.start); end = Math.max(end, c.start + c.bytes.length); }
    const merged = new Uint8Array(end - start);
    for (const c of touching) merged.set(c.bytes, c.start - start);
    merged.set(bytes, at - start);
    file.chunks = file.chunks.filter((c) => touching.indexOf(c) < 0);
    file.chunks.push({start, bytes: merged});
    file.chunks.sort((a, b) => a.start - b.start);
  }

  // The cached bytes [start, end) of a file, or null when some are missing.
  _cached(file, start, end) {
    if (file.whole) return end <= file.whole.length ? file.whole.subarray(start, end) : null;
    const c = file.chunks.find((c) => c.start <= start && c.start + c.bytes.length >= end);
    return c ? c.bytes.subarray(start - c.start, end - c.start) : null;
  }

  async _read(url, start, end) {
    const file = this._file(url);
    let hit = this._cached(file, start, end);
    if (hit) return hit;
    // A request under way for part of the range comes first; every one, until
    // the server has shown it answers Range requests (a server that ignores
    // them sends the whole file each time).
    const overlapping = file.inflight.filter((f) => !file.ranges || (f.start < end && f.end > start));
    if (overlapping.length) {
      await Promise.all(overlapping.map((f) => f.done));
      return this._read(url, start, end);
    }
    // Fetch only the gaps between the cached chunks (the first one only,
    // while the server's Range support is unknown).
    const gaps = [];
    let at = start;
    for (const c of file.chunks) {
      const cEnd = c.start + c.bytes.length;
      if (cEnd <= at) continue;
      if (c.start >= end) break;
      if (c.start > at) gaps.push([at, c.start]);
      at = Math.max(at, cEnd);
    }
    if (at < end) gaps.push([at, end]);
    const requests = (file.ranges ? gaps : gaps.slice(0, 1)).map(([from, to]) => {
      const entry = {start: from, end: to};
      entry.done = this._get(url, from, to).finally(() => { file.inflight.splice(file.inflight.indexOf(entry), 1); });
      file.inflight.push(entry);
      return entry.done;
    });
    await Promise.all(requests);
    if (!file.whole && gaps.length > requests.length) return this._read(url, start, end);
    hit = this._cached(file, start, end);
    if (!hit) throw new Error(`SplinemeshRangeSource: ${url}: bytes ${start}-${end} are past the end`);
    return hit;
  }

  // The file's first bytes tell a GLB (magic "glTF") from glTF JSON.
  async _open() {
    const file = await this._get(this.url, 0, this.headBytes);
    const first = file.whole || (file.chunks.length && file.chunks[0].start === 0 ? file.chunks[0].bytes : new Uint8Array(0));
    const glb = first.length >= 4 && first[0] === 0x67 && first[1] === 0x6c && first[2] === 0x54 && first[3] === 0x46;
    if (!glb) {
      // JSON: all of it (the rest in one more request, unless the first had it all).
      const all = file.whole || (file.size !== undefined ? await this._read(this.url, 0, file.size) : (await this._get(this.url)).whole);
      this.json = new TextDecoder().decode(all);
    } else {
      const dv = new DataView(first.buffer, first.byteOffset, first.byteLength);
      if (first.length < 20 || dv.getUint32(16, true) !== 0x4e4f534a) {
        throw new Error(`SplinemeshRangeSource: ${this.url} is not a GLB whose first chunk is JSON`);
      }
      const jsonLength = dv.getUint32(12, true);
      const jsonBytes = await this._read(this.url, 20, 20 + jsonLength);
      this.json = new TextDecoder().decode(jsonBytes);
      this.binOffset = 20 + jsonLength + 8;
    }
    const json = JSON.parse(this.json);
    this.buffers = (json.buffers || []).map((b, i) => {
      if (b.uri === undefined && i === 0 && glb) return {url: this.url, offset: this.binOffset, byteLength: b.byteLength};
      // No uri (an EXT_meshopt_compression fallback buffer): no data to read.
      return {url: b.uri === undefined ? null : new URL(b.uri, this.resourcePath).href, offset: 0, byteLength: b.byteLength};
    });
  }

  // The size of every file read (as its server said), in bytes.
  get fileBytes() {
    let n = 0;
    for (const f of this.files.values()) n += f.size || 0;
    return n;
  }

  // Whether buffer `index` has bytes to read.
  readable(index) {
    return Number.isInteger(index) && this.buffers[index] !== undefined && this.buffers[index].url !== null;
  }

  // Bytes [start, end) of buffer `index` (a Uint8Array view; do not change it).
  read(index, start, end) {
    if (!this.readable(index)) return Promise.reject(new Error(`SplinemeshRangeSource: buffer ${index} has no data to read`));
    const b = this.buffers[index];
    return this._read(b.url, b.offset + start, b.offset + end);
  }

  // Fetches several ranges of buffers at once ([{buffer, start, end}]),
  // ranges closer than `gap` bytes in one request.
  async prefetch(ranges, gap = 16384) {
    const sorted = ranges.filter((r) => r.end > r.start).sort((a, b) => a.buffer - b.buffer || a.start - b.start);
    const merged = [];
    for (const r of sorted) {
      const last = merged[merged.length - 1];
      if (last && last.buffer === r.buffer && r.start <= last.end + gap) last.end = Math.max(last.end, r.end);
      else merged.push({...r});
    }
    await Promise.all(merged.map((r) => this.read(r.buffer, r.start, r.end)));
  }
}

export class SplinemeshGLTFPlugin {
  // options: pool (a SplinemeshDecoderPool, or anything with decode(bytes,
  // options) -> Promise), progressive (bool), onProgress (function), source
  // (a SplinemeshRangeSource: every buffer view is read through it, and a
  // progressive load fetches each layer when it decodes it).
  constructor(parser, options = {}) {
    this.name = NAME;
    this.parser = parser;
    this.pool = options.pool;
    this.progressive = !!options.progressive;
    this.source = options.source || null;
    this.id = nextPluginId++;
    this.cancelled = false;
    if (this.source) {
      // Whole buffers (EXT_meshopt_compression's views ask for them) through
      // the source too: GLTFLoader has no plugin hook for buffers.
      const source = this.source, loadBuffer = parser.loadBuffer.bind(parser);
      parser.loadBuffer = (index) => {
        const b = source.buffers[index];
        if (!source.readable(index) || !(b.byteLength > 0)) return loadBuffer(index);
        return source.read(index, 0, b.byteLength).then((bytes) => bytes.slice().buffer);
      };
    }
    this.onProgress = options.onProgress || null;
    this.slots = [];
    this.primitives = [];
  }

  beforeRoot() {
    const json = this.parser.json;
    const used = (json.extensionsUsed || []).indexOf(NAME) >= 0;
    if (!used) return this.source ? this._prefetch([]) : null;
    if (!this.pool) throw new Error('SplinemeshGLTFPlugin: pass {pool: new SplinemeshDecoderPool(...)}');
    const found = [];
    (json.meshes || []).forEach((mesh, m) => {
      (mesh.primitives || []).forEach((prim, p) => {
        const ext = prim.extensions && prim.extensions[NAME];
        if (ext) found.push({m, p, prim, ext});
      });
    });
    const start = this.source ? this._prefetch(found) : Promise.resolve();
    return start.then(() => Promise.all(found.map((f) => this._prepare(f.m, f.p, f.prim, f.ext))));
  }

  // The bytes [start, end) of a stream's buffer view.
  async _streamBytes(record, end) {
    if (!this.source) return record.bytes.subarray(0, end);
    const view = this.parser.json.bufferViews[record.view];
    const offset = view.byteOffset || 0;
    return this.source.read(view.buffer, offset, offset + end);
  }

  // One round of requests for what the first picture needs: every buffer
  // view but the streams, and each stream's first layer (its whole bytes
  // when not progressive).
  _prefetch(found) {
    const json = this.parser.json;
    const streams = new Map(found.map((f) => [f.ext.bufferView, f.ext]));
    const ranges = [];
    (json.bufferViews || []).forEach((view, i) => {
      // Views of no readable buffer fail when (if) they are used.
      if (!this.source.readable(view.buffer) || !(view.byteLength > 0)) return;
      const start = view.byteOffset || 0;
      let length = view.byteLength;
      const ext = streams.get(i);
      const layers = ext ? LayerEnds(ext, view) : [];
      if (this.progressive && layers.length > 1) length = layers[0];
      ranges.push({buffer: view.buffer, start, end: start + length});
    });
    return this.source.prefetch(ranges);
  }

  async _prepare(m, p, prim, ext) {
    const layers = LayerEnds(ext, this.parser.json.bufferViews[ext.bufferView]);
    const partial = this.progressive && layers.length > 1;
    const record = {m, p, view: ext.bufferView, layers, layer: partial ? 1 : Math.max(1, layers.length)};
    if (this.source) {
      record.totalBytes = this.parser.json.bufferViews[ext.bufferView].byteLength;
    } else {
      record.bytes = new Uint8Array(await this.parser.getDependency('bufferView', ext.bufferView));
      record.totalBytes = record.bytes.length;
    }
    const t0 = performance.now();
    const bytes = await this._streamBytes(record, partial ? layers[0] : record.totalBytes);
    record.key = `${this.id}/${m}/${p}`;
    const mesh = await this.pool.decode(bytes, partial ? {prefixBytes: layers[0], cache: true} : {}, record.key);
    record.vertexCount = mesh.vertexCount;
    this._fill(prim, ext, mesh, record);
    this.primitives.push(record);
    this._report(record, mesh, performance.now() - t0, true);
  }

  // `first`: the decode the first picture shows (before the scene is built).
  _report(record, mesh, ms, first = false) {
    if (!this.onProgress) return;
    const n = Math.max(1, record.layers.length);
    this.onProgress({
      first, mesh: record.m, primitive: record.p, layer: record.layer, layers: n,
      bytes: record.layers.length ? record.layers[record.layer - 1] : record.totalBytes,
      totalBytes: record.totalBytes, fetchedBytes: this.source ? this.source.fetchedBytes : undefined, decodeMs: mesh.decodeMs !== undefined ? mesh.decodeMs : ms,
      vertices: mesh.vertexCount, faces: mesh.faceCount, positions: mesh.positions,
    });
  }

  // Gives each accessor of the primitive that has no data a view of the decoded values.
  _fill(prim, ext, mesh, record) {
    const json = this.parser.json;
    const ids = ext.attributes || {};
    const data = (semantic, ids) => (semantic === 'POSITION' ? mesh.positions : attributeArray(mesh, ids[semantic]));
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
      for (const [semantic, accessorIndex] of Object.entries(target)) give(accessorIndex, attributeArray(mesh, targetIds[semantic]));
    });
    if (prim.indices !== undefined) {
      const accessor = json.accessors[prim.indices];
      const Type = accessor && INDEX_ARRAYS[accessor.componentType];
      if (Type) give(prim.indices, Type === Uint32Array ? mesh.indices : Type.from(mesh.indices));
    }
    record.ids = ids;
  }

  loadBufferView(index) {
    const view = this.parser.json.bufferViews[index];
    const e = view && view.extensions && view.extensions[NAME];
    if (e && e.decoded !== undefined) return Promise.resolve(this.slots[e.decoded]);
    if (this.source && view && this.source.readable(view.buffer)) {
      const start = view.byteOffset || 0;
      return this.source.read(view.buffer, start, start + view.byteLength).then((bytes) => bytes.slice().buffer);
    }
    return null;
  }

  // After the scene is built: gltf.userData.splinemesh = {primitives, layers,
  // layer(), showLayer(k)}: showLayer(k) decodes every layered primitive from
  // the prefix ending at its layer k (its last when it has fewer) and writes
  // the values into its geometry in place (POSITION, and NORMAL and TANGENT
  // when they are compressed too); it resolves when all are shown. With
  // `progressive`, gltf.userData.splinemeshRefined shows the layers one by one.
  afterRoot(result) {
    const targets = new Map();  // 'mesh/primitive' -> three.js meshes
    const seen = new Set();
    for (const scene of result.scenes || []) scene.traverse((object) => {
      if (seen.has(object)) return;
      seen.add(object);
      const a = this.parser.associations.get(object);
      if (object.isMesh && a && a.meshes !== undefined && a.primitives !== undefined) {
        const key = a.meshes + '/' + a.primitives;
        if (!targets.has(key)) targets.set(key, []);
        targets.get(key).push(object);
      }
    });
    const layered = this.primitives.filter((r) => r.layers.length > 1);
    let queue = Promise.resolve();
    // One change at a time, in the order asked; a failed one does not stop the next.
    const enqueue = (job) => {
      const run = queue.catch(() => {}).then(job);
      queue = run;
      return run;
    };
    const showLayer = (k) => {
      k = Math.trunc(Number(k));
      if (!(k >= 1)) return Promise.reject(new RangeError(`showLayer: layer ${k} is not 1 or more`));
      return enqueue(() => Promise.all(layered.map((r) => this._show(r, Math.min(k, r.layers.length), targets))));
    };
    result.userData.splinemesh = {
      primitives: this.primitives,
      layers: layered.reduce((n, r) => Math.max(n, r.layers.length), 1),
      layer: () => layered.reduce((n, r) => Math.max(n, r.layer), 1),
      showLayer,
      // Stops a progressive load after the layers under way (when a viewer moves on).
      cancel: () => { this.cancelled = true; },
    };
    const pending = layered.filter((r) => r.layer < r.layers.length);
    if (!this.progressive || pending.length === 0) {
      result.userData.splinemeshRefined = Promise.resolve();
      return null;
    }
    const refine = async (record) => {
      for (let k = record.layer + 1; k <= record.layers.length && !this.cancelled; ++k) await this._show(record, k, targets);
    };
    result.userData.splinemeshRefined = enqueue(() => Promise.all(pending.map(refine)));
    return null;
  }

  async _show(record, k, targets) {
    if (record.layer === k) return;
    const t0 = performance.now();
    const bytes = await this._streamBytes(record, record.layers[k - 1]);
    const mesh = await this.pool.decode(bytes, {prefixBytes: record.layers[k - 1], cache: true}, record.key);
    record.layer = k;
    const changed = [['position', mesh.positions]];
    for (const [semantic, name] of [['NORMAL', 'normal'], ['TANGENT', 'tangent']]) {
      const array = attributeArray(mesh, record.ids[semantic]);
      if (array) changed.push([name, array]);
    }
    const done = new Set();
    for (const object of targets.get(record.m + '/' + record.p) || []) {
      const geometry = object.geometry;
      if (done.has(geometry)) continue;
      done.add(geometry);
      for (const [name, array] of changed) {
        const attribute = geometry.getAttribute(name);
        if (attribute && !attribute.isInterleavedBufferAttribute && attribute.array.length === array.length &&
            attribute.array.constructor === array.constructor) {
          attribute.array.set(array);
          attribute.needsUpdate = true;
        }
      }
      geometry.computeBoundingBox();
      geometry.computeBoundingSphere();
    }
    this._report(record, mesh, performance.now() - t0);
  }
}
