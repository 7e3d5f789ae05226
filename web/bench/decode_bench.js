// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// WebAssembly decode time under Node: splinemesh's decoder on the stream of
// a GLB's first compressed primitive against draco3d's decoder on a .drc of
// the same mesh (make it at the same quantization, e.g. draco_encoder -qp 14
// -cl 7 next to splinemesh encode --mode tg --qp 14, for equal position
// error). Prints the median of N runs of each, and their ratio.
//
//   node web/bench/decode_bench.js FILE.glb FILE.drc [RUNS]
'use strict';
const fs = require('fs');
const path = require('path');
const {performance} = require('perf_hooks');
const {compressedStreams} = require('../test/glb.js');

const [glbPath, drcPath, runsArg] = process.argv.slice(2);
if (!glbPath || !drcPath) {
  console.error('usage: node web/bench/decode_bench.js FILE.glb FILE.drc [RUNS]');
  process.exit(2);
}
const runs = Number(runsArg || 20);

function median(xs) {
  const s = xs.slice().sort((a, b) => a - b);
  return s[Math.floor(s.length / 2)];
}

function time(fn) {
  fn();  // warm-up
  const t = [];
  for (let i = 0; i < runs; ++i) {
    const t0 = performance.now();
    fn();
    t.push(performance.now() - t0);
  }
  return median(t);
}

(async () => {
  const {createDecoder} = require(path.join(__dirname, '..', 'dist', 'splinemesh.js'));
  const draco3d = require(path.join(__dirname, '..', 'node_modules', 'draco3d'));
  const sm = await createDecoder();
  const draco = await draco3d.createDecoderModule({});
  const first = compressedStreams(new Uint8Array(fs.readFileSync(glbPath)))[0];
  if (!first) throw new Error('no EXT_bspline_mesh_compression primitive in ' + glbPath);
  const {bytes, layers} = first;
  const drc = new Uint8Array(fs.readFileSync(drcPath));

  let smMesh;
  const smMs = time(() => {
    smMesh = sm.decode(bytes);
  });
  let dracoVertices = 0;
  const dracoMs = time(() => {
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
    dracoVertices = positions.length / 3 + indices.length * 0;
    draco.destroy(mesh);
    draco.destroy(buffer);
    draco.destroy(decoder);
  });
  const result = {
    glb: path.basename(glbPath), mode: smMesh.mode, vertices: smMesh.vertexCount, faces: smMesh.faceCount,
    stream_bytes: bytes.length, drc_bytes: drc.length, draco_vertices: dracoVertices,
    splinemesh_ms: Number(smMs.toFixed(3)), draco3d_ms: Number(dracoMs.toFixed(3)),
    ratio: Number((smMs / dracoMs).toFixed(2)),
  };
  if (layers.length > 1) {
    result.first_layer_ms = Number(time(() => sm.decode(bytes, {prefixBytes: layers[0]})).toFixed(3));
  }
  console.log(JSON.stringify(result));
})().catch((e) => {
  console.error(e);
  process.exit(1);
});
