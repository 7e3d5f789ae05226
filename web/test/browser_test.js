// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// The three.js plugin in a real browser: Debian's chromium, headless, driven
// by puppeteer-core (web/package.json), three.js's GLTFLoader loading files
// the command line wrote (mode tg, mode bspline with layers, a refined
// stream, and every asset of ../shared/gltf that converts).
//   node web/test/browser_test.js SPLINEMESH_CLI SOURCE_DIR [OUT_DIR]
// For each file: vertex and index counts and positions equal the WebAssembly
// decoder's under Node (itself the native decoder's, bit for bit: the Node
// test), within 1e-6 of the bounding-box diagonal, after a whole load and at
// every layer of a progressive one; the render is not blank. A damaged stream
// rejects the load's promise and the page keeps working. Screenshots go to
// OUT_DIR.
'use strict';
const fs = require('fs');
const os = require('os');
const path = require('path');
const {execFileSync} = require('child_process');
const assert = require('assert');

const [cli, source, outArg] = process.argv.slice(2);
const web = path.resolve(source, 'web');
const out = outArg || fs.mkdtempSync(path.join(os.tmpdir(), 'splinemesh-browser-'));
fs.mkdirSync(out, {recursive: true});
const data = fs.mkdtempSync(path.join(os.tmpdir(), 'splinemesh-browser-data-'));
const puppeteer = require(path.join(web, 'node_modules', 'puppeteer-core'));
const {start} = require('./serve.js');
const {compressedStreams} = require('./glb.js');
const {createDecoder} = require(path.join(web, 'dist', 'splinemesh.js'));

function streams(file) {
  return compressedStreams(new Uint8Array(fs.readFileSync(file)));
}

function diagonal(positions) {
  const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i < positions.length; ++i) {
    lo[i % 3] = Math.min(lo[i % 3], positions[i]);
    hi[i % 3] = Math.max(hi[i % 3], positions[i]);
  }
  return Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
}

function maxDifference(a, b) {
  assert.strictEqual(a.length, b.length, 'position counts differ');
  let m = 0;
  for (let i = 0; i < a.length; ++i) m = Math.max(m, Math.abs(a[i] - b[i]));
  return m;
}

(async () => {
  // The files.
  const sample = path.join(source, 'samples', 'torus_knot.obj');
  const files = [];
  const encode = (input, name, args) => {
    const file = path.join(data, name);
    execFileSync(cli, ['encode', '--no-check', input, file, '-q', ...args]);
    files.push(name);
  };
  encode(sample, 'tg.glb', ['--mode', 'tg', '--qp', '12']);
  encode(sample, 'bspline.glb', ['--mode', 'bspline', '--layers', '3']);
  encode(sample, 'refined.glb', ['--mode', 'bspline', '--refine-qp', '12']);
  const shared = path.join(source, '..', 'shared', 'gltf');
  if (fs.existsSync(shared)) {
    for (const asset of ['Box/glTF/Box.gltf', 'VertexColorTest/glTF/VertexColorTest.gltf', 'simple_skin.gltf']) {
      const input = path.join(shared, asset);
      if (!fs.existsSync(input)) continue;
      try {
        encode(input, path.basename(asset).replace(/\.gltf$/, '.glb'), []);
      } catch (e) {
        console.log(`skip ${asset}: ${e.message.split('\n')[0]}`);
      }
    }
  }
  const damaged = new Uint8Array(fs.readFileSync(path.join(data, 'bspline.glb')));
  const s = streams(path.join(data, 'bspline.glb'))[0];
  for (let i = 24; i < s.bytes.length; i += 7) damaged[s.fileOffset + i] ^= 0x5a;
  fs.writeFileSync(path.join(data, 'damaged.glb'), damaged);

  const decoder = await createDecoder();
  const server = await start({data});
  const url = `http://127.0.0.1:${server.address().port}`;
  const browser = await puppeteer.launch({
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
    headless: true,
    args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist'],
  });
  let failures = 0;
  const check = (ok, what) => {
    console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
    if (!ok) ++failures;
  };
  try {
    const page = await browser.newPage();
    await page.setViewport({width: 480, height: 360});
    const errors = [];
    page.on('pageerror', (e) => errors.push(String(e)));
    await page.goto(`${url}/test/browser/test.html`);
    await page.waitForFunction('window.ready === true');
    for (const name of files) {
      const refs = streams(path.join(data, name)).map((st) => ({st, mesh: decoder.decode(st.bytes)}));
      for (const progressive of [false, true]) {
        const r = await page.evaluate((u, p) => window.loadModel(u, p), `${url}/data/${name}`, progressive);
        const label = `${name}${progressive ? ' progressive' : ''}`;
        check(r.meshes.length >= refs.length, `${label}: ${r.meshes.length} meshes for ${refs.length} compressed primitives`);
        // Single-primitive files: the mesh is the primitive.
        if (refs.length === 1 && r.meshes.length === 1) {
          const ref = refs[0].mesh, got = r.meshes[0];
          const d = maxDifference(got.positions, ref.positions) / diagonal(ref.positions);
          check(got.vertices === ref.vertexCount && got.indices === ref.indices.length && d <= 1e-6,
                `${label}: ${got.vertices} vertices, ${got.indices / 3} faces, positions within ${d.toExponential(1)} of the diagonal`);
          if (progressive) {
            const layers = refs[0].st.layers;
            check(r.events.length === Math.max(1, layers.length), `${label}: ${r.events.length} progress events for ${layers.length} layers`);
            for (const e of r.events) {
              const want = decoder.decode(refs[0].st.bytes, layers.length ? {prefixBytes: layers[e.layer - 1]} : {});
              const dl = maxDifference(e.positions, want.positions) / diagonal(ref.positions);
              check(dl <= 1e-6 && e.bytes === (layers.length ? layers[e.layer - 1] : refs[0].st.bytes.length),
                    `${label}: layer ${e.layer}/${e.layers} at ${e.bytes} bytes, within ${dl.toExponential(1)}, decoded in ${e.decodeMs.toFixed(1)} ms`);
            }
          }
        }
        check(r.covered > 0.01, `${label}: the render covers ${(100 * r.covered).toFixed(1)}% of the canvas`);
        if (!progressive) await page.screenshot({path: path.join(out, name.replace(/\.glb$/, '.png'))});
      }
    }
    // A damaged stream: a rejected promise, and the page still works.
    const bad = await page.evaluate((u) => window.loadModel(u, false).then(() => 'loaded', (e) => 'rejected: ' + e.code + ': ' + e.message),
                                    `${url}/data/damaged.glb`);
    check(bad.startsWith('rejected: '), `damaged.glb: ${bad.slice(0, 120)}`);
    const again = await page.evaluate((u) => window.loadModel(u, false).then((r) => r.meshes.length), `${url}/data/tg.glb`);
    check(again === 1, 'the page loads again after the damaged stream');
    check(errors.length === 0, `no page errors${errors.length ? ': ' + errors.join('; ') : ''}`);
  } finally {
    await browser.close();
    server.close();
  }
  console.log(`${failures} failures; screenshots in ${out}`);
  process.exit(failures === 0 ? 0 : 1);
})().catch((e) => {
  console.error(e);
  process.exit(1);
});
