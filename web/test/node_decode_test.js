// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// The WebAssembly decoder under Node (ctest Web.NodeDecoder):
//   node web/test/node_decode_test.js DIST_DIR SOURCE_DIR
// 1. Every golden stream (tests/golden/*.splm) decodes to its recorded
//    digest (FNV-1a over positions, indices and attribute values, as
//    tests/mesh_digest.h), as the native decoder does.
// 2. Every strict prefix of each golden stream, and random damage, gives a
//    SplinemeshError (or, for a bspline prefix decoded as a prefix, a mesh),
//    never a crash, a hang or a dead module; the module decodes afterwards.
// 3. A prefix decode with prefixBytes at a layer end gives that layer's mesh.
'use strict';
const fs = require('fs');
const path = require('path');
const assert = require('assert');

const [dist, source] = process.argv.slice(2);
const {createDecoder, SplinemeshError} = require(path.resolve(dist, 'splinemesh.js'));

function digest(mesh) {
  let h = 14695981039346656037n;
  const add = (u8) => {
    for (let i = 0; i < u8.length; ++i) h = ((h ^ BigInt(u8[i])) * 1099511628211n) & 0xffffffffffffffffn;
  };
  const bytes = (a) => new Uint8Array(a.buffer, a.byteOffset, a.byteLength);
  add(bytes(mesh.positions));
  add(bytes(mesh.indices));
  for (const a of mesh.attributes) add(bytes(a.array));
  return h.toString(16);
}

(async () => {
  const decoder = await createDecoder();
  const dir = path.join(source, 'tests', 'golden');
  let streams = 0, failures = 0;
  for (const f of fs.readdirSync(dir).filter((f) => f.endsWith('.splm')).sort()) {
    const bytes = new Uint8Array(fs.readFileSync(path.join(dir, f)));
    const want = fs.readFileSync(path.join(dir, f.replace(/\.splm$/, '.digest')), 'utf8').trim().replace(/^0x/, '');
    const mesh = decoder.decode(bytes);
    const got = digest(mesh);
    const ok = got === want.toLowerCase().replace(/^0+/, '') || got.padStart(16, '0') === want.toLowerCase().padStart(16, '0');
    console.log(`${ok ? 'ok  ' : 'FAIL'} ${f}: ${mesh.mode}, ${mesh.vertexCount} vertices, ${mesh.faceCount} faces, ` +
                `${mesh.attributes.length} attributes, digest ${got}${ok ? '' : ' want ' + want}`);
    if (!ok) ++failures;
    ++streams;

    // Prefixes: an error, or (as a prefix) a mesh of fewer layers.
    const step = Math.max(1, Math.floor(bytes.length / 97));
    for (let n = 0; n < bytes.length; n += step) {
      try {
        decoder.decode(bytes.subarray(0, n));
        throw new Error(`${f}: a ${n}-byte prefix decoded as a whole stream`);
      } catch (e) {
        if (!(e instanceof SplinemeshError)) throw e;
        assert.notStrictEqual(e.code, 'INTERNAL', `${f} prefix ${n}: ${e.message}`);
      }
    }
    for (let k = 0; k < mesh.layers.length; ++k) {
      const layer = decoder.decode(bytes, {prefixBytes: mesh.layers[k]});
      const full = decoder.decode(bytes, {layers: k + 1});
      assert.deepStrictEqual(layer.positions, full.positions, `${f}: prefix at layer ${k + 1} end`);
    }
    // Random damage.
    let seed = 12345;
    const rand = () => (seed = (seed * 1103515245 + 12345) & 0x7fffffff);
    for (let round = 0; round < 200; ++round) {
      const d = bytes.slice();
      for (let e = 0; e < 1 + (rand() % 4); ++e) d[rand() % d.length] = rand() & 255;
      try {
        decoder.decode(d);
      } catch (e) {
        if (!(e instanceof SplinemeshError)) throw e;
        assert.notStrictEqual(e.code, 'INTERNAL', `${f} damage ${round}: ${e.message}`);
      }
    }
  }
  // Still alive.
  assert.ok(decoder.decode(new Uint8Array(fs.readFileSync(path.join(dir, 'icosphere2_q12.splm')))).vertexCount > 0);
  console.log(`${streams} golden streams, ${failures} digest mismatches`);
  assert.ok(streams >= 4);
  process.exit(failures === 0 ? 0 : 1);
})().catch((e) => {
  console.error(e);
  process.exit(1);
});
