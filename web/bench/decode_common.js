// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// The decode benchmark's measurement, shared by Node (decode_bench.js) and
// the page it drives in headless Chromium (decode_bench.html): the median of
// `runs` decodes (after one warm-up) of each splinemesh stream, with the
// median time of each decoder stage (mesh.timings), and of draco3d's
// decoder on a .drc, positions and indices copied out as a loader does.
(function (root, factory) {
  if (typeof module === 'object' && module.exports) module.exports = factory();
  else root.SplinemeshDecodeBench = factory();
})(typeof self !== 'undefined' ? self : this, function () {
  'use strict';

  const now = () => (typeof performance !== 'undefined' ? performance.now() : Date.now());
  const median = (xs) => xs.slice().sort((a, b) => a - b)[Math.floor(xs.length / 2)];

  function decodeDraco(draco, drc) {
    const decoder = new draco.Decoder();
    const buffer = new draco.DecoderBuffer();
    buffer.Init(drc, drc.length);
    const mesh = new draco.Mesh();
    const status = decoder.DecodeBufferToMesh(buffer, mesh);
    if (!status.ok()) throw new Error('draco: ' + status.error_msg());
    const n = mesh.num_points();
    const attr = decoder.GetAttribute(mesh, decoder.GetAttributeId(mesh, draco.POSITION));
    const ptr = draco._malloc(n * 12);
    decoder.GetAttributeDataArrayForAllPoints(mesh, attr, draco.DT_FLOAT32, n * 12, ptr);
    const positions = new Float32Array(draco.HEAPF32.buffer, ptr, n * 3).slice();
    draco._free(ptr);
    const faces = mesh.num_faces();
    const iptr = draco._malloc(faces * 12);
    decoder.GetTrianglesUInt32Array(mesh, faces * 12, iptr);
    const indices = new Uint32Array(draco.HEAPU32.buffer, iptr, faces * 3).slice();
    draco._free(iptr);
    draco.destroy(mesh);
    draco.destroy(buffer);
    draco.destroy(decoder);
    return {vertices: n, faces, positions, indices};
  }

  // streams: [{name, bytes, options}]; drc: Uint8Array or null.
  function run(sm, draco, streams, drc, runs) {
    const result = {streams: [], draco: null};
    for (const s of streams) {
      const mesh = sm.decode(s.bytes, s.options);  // warm-up
      const times = [], stages = {};
      for (let i = 0; i < runs; ++i) {
        const t0 = now();
        const m = sm.decode(s.bytes, s.options);
        times.push(now() - t0);
        for (const [k, v] of Object.entries(m.timings || {})) (stages[k] = stages[k] || []).push(v);
      }
      const stageMs = {};
      for (const [k, v] of Object.entries(stages)) stageMs[k] = median(v);
      result.streams.push({name: s.name, mode: mesh.mode, vertices: mesh.vertexCount, faces: mesh.faceCount,
                           bytes: s.bytes.length, ms: median(times), stages: stageMs});
    }
    if (draco && drc) {
      const first = decodeDraco(draco, drc);
      const times = [];
      for (let i = 0; i < runs; ++i) {
        const t0 = now();
        decodeDraco(draco, drc);
        times.push(now() - t0);
      }
      result.draco = {vertices: first.vertices, faces: first.faces, bytes: drc.length, ms: median(times)};
    }
    return result;
  }

  return {run, decodeDraco};
});
