// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// The WebAssembly decoder under Node:
//   node web/test/node_decode_test.js DIST_DIR SOURCE_DIR [DAMAGE_DIR]
// 1. Every golden stream (tests/golden/*.splm) decodes to its recorded
//    digest (FNV-1a over positions, indices and attribute values, as
//    tests/mesh_digest.h), as the native decoder does.
// 2. Every strict prefix of each golden stream, and random damage, gives a
//    SplinemeshError (or, for a bspline prefix decoded as a prefix, a mesh),
//    never a crash, a hang or a dead module; the module decodes afterwards.
// 3. A prefix decode with prefixBytes at a layer end gives that layer's mesh.
// 4. DAMAGE_DIR: the damaged streams of the native robustness suite
//    (SPLINEMESH_DAMAGE_CORPUS=DIR build/tests/format_test
//    --gtest_filter='Robustness.*', tests/robustness_test.cc) give the
//    outcome the native decoder gave, each: the same status, or a mesh of
//    the same digest.
// 5. The warm-up streams decode (createDecoder({warmUp: true})).
// 6. The fuzz regressions (tests/fuzz_regressions/*.splm) are rejected quickly.
'use strict';
const fs = require('fs');
const path = require('path');
const assert = require('assert');

const [dist, source, damageDir] = process.argv.slice(2);
require('./requirements.js').require([
  [path.resolve(dist, 'splinemesh_decoder.js'), `no ${path.resolve(dist, 'splinemesh_decoder.js')} (web/build-wasm.sh)`],
]);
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
    assert.ok(mesh.timings.total > 0 && mesh.timings.connectivity >= 0, `${f}: no decode timings`);
    const got = digest(mesh);
    const ok = got === want.toLowerCase().replace(/^0+/, '') || got.padStart(16, '0') === want.toLowerCase().padStart(16, '0');
    console.log(`${ok ? 'ok  ' : 'FAIL'} ${f}: ${mesh.mode}, ${mesh.vertexCount} vertices, ${mesh.faceCount} faces, ` +
                `${mesh.attributes.length} attributes, digest ${got}${ok ? '' : ' want ' + want}`);
    if (!ok) ++failures;
    ++streams;

    // Prefixes: an error, or (as a prefix) a mesh of fewer layers. A prefix
    // that ends with a section (a refined stream cut after its control
    // section) is itself a whole stream: the mesh of its layers.
    const step = Math.max(1, Math.floor(bytes.length / 97));
    for (let n = 0; n < bytes.length; n += step) {
      try {
        const part = decoder.decode(bytes.subarray(0, n));
        const k = mesh.layers.indexOf(n);
        if (k < 0) throw new Error(`${f}: a ${n}-byte prefix decoded as a whole stream`);
        const fewer = decoder.decode(bytes, {layers: k + 1});
        assert.deepStrictEqual(part.positions, fewer.positions, `${f}: the ${n}-byte stream is not layer ${k + 1}`);
        continue;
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

  // The native robustness suite's damaged streams: the same outcome.
  const outcome = (bytes, options) => {
    try {
      return {status: 'OK', digest: digest(decoder.decode(bytes, options)).padStart(16, '0')};
    } catch (e) {
      if (!(e instanceof SplinemeshError)) throw e;
      return {status: e.code, digest: ''};
    }
  };
  if (damageDir) {
    // damage-PID.bin and .jsonl, one pair per process that wrote them.
    const cases = [];
    for (const f of fs.readdirSync(damageDir).filter((f) => /^damage-\d+\.jsonl$/.test(f)).sort()) {
      const bin = new Uint8Array(fs.readFileSync(path.join(damageDir, f.replace(/\.jsonl$/, '.bin'))));
      for (const line of fs.readFileSync(path.join(damageDir, f), 'utf8').split('\n')) {
        if (line) cases.push({...JSON.parse(line), bin});
      }
    }
    let differ = 0;
    const counts = {};
    for (const c of cases) {
      const bytes = c.bin.subarray(c.offset, c.offset + c.size);
      const got = outcome(bytes, c.prefix ? {layers: c.layers, prefixBytes: c.size} : {layers: c.layers});
      counts[c.status] = (counts[c.status] || 0) + 1;
      if (got.status !== c.status || got.digest !== c.digest) {
        if (++differ <= 10) console.log(`FAIL damage at ${c.offset}: native ${c.status} ${c.digest}, WebAssembly ${got.status} ${got.digest}`);
      }
    }
    console.log(`${differ === 0 ? 'ok  ' : 'FAIL'} ${cases.length} damaged streams of the native robustness suite: ` +
                `${differ} outcomes differ (${Object.entries(counts).map(([k, v]) => `${v} ${k}`).join(', ')})`);
    assert.ok(cases.length > 1000, 'the damage corpus is too small');
    failures += differ;
  }

  // The warm-up streams.
  const warm = await createDecoder({warmUp: 1});
  assert.ok(!warm.warmUpError, `the warm-up streams do not decode (node web/make-warmup-streams.js): ${warm.warmUpError}`);
  console.log(`ok   the warm-up streams decode (${warm.warmUpMs} ms)`);

  // The fuzz regressions: rejected, each in under 2 s.
  const regressions = path.join(source, 'tests', 'fuzz_regressions');
  for (const f of fs.readdirSync(regressions).filter((f) => f.endsWith('.splm')).sort()) {
    const t0 = Date.now();
    const got = outcome(new Uint8Array(fs.readFileSync(path.join(regressions, f))), {});
    const ms = Date.now() - t0;
    const ok = got.status !== 'OK' && got.status !== 'INTERNAL' && ms < 2000;
    console.log(`${ok ? 'ok  ' : 'FAIL'} ${f}: ${got.status} in ${ms} ms`);
    if (!ok) ++failures;
  }
  process.exit(failures === 0 ? 0 : 1);
})().catch((e) => {
  console.error(e);
  process.exit(1);
});
