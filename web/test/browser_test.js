// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// The three.js plugin in a real browser: Debian's chromium, headless, driven
// by puppeteer-core (web/package.json), three.js's GLTFLoader loading files
// the command line wrote (mode tg, mode bspline with layers, a refined
// stream, three assets of ../shared/gltf and the largest mesh of
// ../shared/meshes when they are there).
//   node web/test/browser_test.js SPLINEMESH_CLI SOURCE_DIR [OUT_DIR]
// For each file: vertex and index counts and positions equal the WebAssembly
// decoder's under Node (itself the native decoder's, bit for bit: the Node
// test), within 1e-6 of the bounding-box diagonal, after a whole load and at
// every layer of a progressive one, from the loaded file and by HTTP Range
// requests (which fetch no byte twice, and less than the file for the first
// layer); the render is not blank and matches, pixel for pixel within a
// tolerance, the render of the command line's decode of the file loaded
// without the plugin. A damaged stream rejects the load's promise and the
// page keeps working. The viewer (web/viewer/) loads a pair (splinemesh and
// Draco at the same size, web/viewer/pair.js) with its stats, toggles and
// layer slider. Screenshots go to OUT_DIR.
'use strict';
const fs = require('fs');
const os = require('os');
const path = require('path');
const {execFileSync} = require('child_process');
const assert = require('assert');

const [cli, source, outArg] = process.argv.slice(2);
const web = path.resolve(source, 'web');
require('./requirements.js').require([
  [path.join(web, 'dist', 'splinemesh_decoder.js'), 'no web/dist/splinemesh_decoder.js (web/build-wasm.sh)'],
  [path.join(web, 'node_modules', 'puppeteer-core'), "no web/node_modules (npm ci --prefix web)"],
  [process.env.CHROMIUM || '/usr/bin/chromium', 'no chromium (apt-get install chromium)'],
]);
const out = outArg || fs.mkdtempSync(path.join(os.tmpdir(), 'splinemesh-browser-'));
fs.mkdirSync(out, {recursive: true});
const data = fs.mkdtempSync(path.join(os.tmpdir(), 'splinemesh-browser-data-'));
const {launch} = require('./chromium.js');
const {start} = require('./serve.js');
const {compressedStreams} = require('./glb.js');
const {createDecoder} = require(path.join(web, 'dist', 'splinemesh.js'));

// glTF attribute semantics as GLTFLoader names them.
const THREE_NAMES = {POSITION: 'position', NORMAL: 'normal', TANGENT: 'tangent', TEXCOORD_0: 'uv', TEXCOORD_1: 'uv1',
                     TEXCOORD_2: 'uv2', TEXCOORD_3: 'uv3', COLOR_0: 'color', WEIGHTS_0: 'skinWeight', JOINTS_0: 'skinIndex'};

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

// Two loads of a file gave the same meshes and the same progress events,
// positions for positions.
function sameLoad(a, b) {
  return a.meshes.length === b.meshes.length && a.events.length === b.events.length &&
         a.meshes.every((m, i) => maxDifference(m.positions, b.meshes[i].positions) === 0) &&
         a.events.every((e, i) => maxDifference(e.positions, b.events[i].positions) === 0);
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
  // An animated file whose samplers the converter stores with EXT_meshopt_compression
  // (GLTFLoader's meshopt plugin reads whole buffers: through the Range source too).
  {
    const n = 4000, times = new Float32Array(n), rotations = new Float32Array(4 * n);
    for (let i = 0; i < n; ++i) {
      times[i] = i / 30;
      const a = i * 0.01;
      rotations.set([0, Math.sin(a / 2), 0, Math.cos(a / 2)], 4 * i);
    }
    const positions = new Float32Array([0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1]);
    const indices = new Uint16Array([0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3]);
    const bin = Buffer.concat([Buffer.from(positions.buffer), Buffer.from(indices.buffer), Buffer.from(times.buffer),
                               Buffer.from(rotations.buffer)]);
    const gltf = {
      asset: {version: '2.0'}, scene: 0, scenes: [{nodes: [0]}], nodes: [{mesh: 0}],
      meshes: [{primitives: [{attributes: {POSITION: 0}, indices: 1}]}],
      buffers: [{byteLength: bin.length, uri: 'data:application/octet-stream;base64,' + bin.toString('base64')}],
      bufferViews: [{buffer: 0, byteOffset: 0, byteLength: 48}, {buffer: 0, byteOffset: 48, byteLength: 24},
                    {buffer: 0, byteOffset: 72, byteLength: 4 * n}, {buffer: 0, byteOffset: 72 + 4 * n, byteLength: 16 * n}],
      accessors: [{bufferView: 0, componentType: 5126, count: 4, type: 'VEC3', min: [0, 0, 0], max: [1, 1, 1]},
                  {bufferView: 1, componentType: 5123, count: 12, type: 'SCALAR'},
                  {bufferView: 2, componentType: 5126, count: n, type: 'SCALAR', min: [0], max: [(n - 1) / 30]},
                  {bufferView: 3, componentType: 5126, count: n, type: 'VEC4'}],
      animations: [{samplers: [{input: 2, output: 3}], channels: [{sampler: 0, target: {node: 0, path: 'rotation'}}]}],
    };
    const input = path.join(data, 'animated-input.gltf');
    fs.writeFileSync(input, JSON.stringify(gltf));
    execFileSync(cli, ['encode', '--no-check', input, path.join(data, 'animated.glb'), '-q', '--compress-animation']);
    fs.unlinkSync(input);
  }
  // A .gltf with its .bin, for the JSON path of the Range source.
  execFileSync(cli, ['encode', '--no-check', sample, path.join(data, 'layers.gltf'), '-q', '--mode', 'bspline', '--layers', '3']);
  const bunny = path.join(source, '..', 'shared', 'meshes', 'stanford-bunny.obj');
  if (fs.existsSync(bunny)) encode(bunny, 'stanford-bunny.glb', ['--mode', 'bspline']);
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

  // The native decoder's output of each file, as plain glTF.
  for (const name of files) execFileSync(cli, ['decode', '-q', path.join(data, name), path.join(data, name.replace(/\.glb$/, '.native.glb'))]);
  // The viewer's pair: splinemesh and Draco at the same size (gltf-transform, tools/baselines).
  let pair = null;
  try {
    pair = require(path.join(web, 'viewer', 'pair.js')).pair(sample, path.join(data, 'pair'), ['--mode', 'bspline', '--layers', '4'],
                                                             {splinemesh: cli});
  } catch (e) {
    if (process.env.SPLINEMESH_REQUIRE_WEB) throw e;
    console.log(`skip the viewer's Draco side: ${e.message.split('\n')[0]}`);
  }
  const decoder = await createDecoder();
  const server = await start({data});
  const url = `http://127.0.0.1:${server.address().port}`;
  const browser = await launch();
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
          // Every compressed attribute: the decoder's values, under three.js's name.
          const semantics = Object.entries(refs[0].st.attributes).filter(([k, id]) => k !== 'POSITION' && id > 0);
          let same = 0;
          for (const [semantic, id] of semantics) {
            const a = ref.attributes[id - 1];
            const values = got.values[THREE_NAMES[semantic] || semantic.toLowerCase()];
            if (a && values && values.length === a.array.length && values.every((v, i) => v === a.array[i])) ++same;
          }
          if (semantics.length) {
            check(same === semantics.length, `${label}: ${same} of ${semantics.length} attributes (${semantics.map(([k]) => k).join(', ')}) equal the decoder's`);
          }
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
      // By Range requests, a small first request: the same events and positions.
      const size = fs.statSync(path.join(data, name)).size;
      const r = await page.evaluate((u) => window.loadModel(u, true, {ranges: true, headBytes: 1024}), `${url}/data/${name}`);
      const whole = await page.evaluate((u) => window.loadModel(u, true), `${url}/data/${name}`);
      check(sameLoad(r, whole) && r.fetched.size === size && r.fetched.bytes <= size,
            `${name} by Range requests: the same ${r.events.length} layers, ${r.fetched.bytes} of ${size} bytes in ${r.fetched.requests} requests`);
      const layered = refs.length === 1 && refs[0].st.layers.length > 1;
      if (layered) {
        const first = r.events[0];
        check(first.fetchedBytes < size, `${name} by Range requests: the first layer shown after ${first.fetchedBytes} of ${size} bytes`);
      }
      // Against a render of the native decoder's output.
      const native = await page.evaluate((u, v) => window.compareWithNative(u, v, 8), `${url}/data/${name}`,
                                         `${url}/data/${name.replace(/\.glb$/, '.native.glb')}`);
      check(native.covered > 0.01 && native.differing <= 0.002,
            `${name}: the render and the native decode's differ in ${(100 * native.differing).toFixed(3)}% of the pixels (largest ${native.largest})`);
    }
    // A .gltf and its .bin by Range requests, and a server that ignores Range: the same layers.
    const gltfWhole = await page.evaluate((u) => window.loadModel(u, true), `${url}/data/layers.gltf`);
    const gltfRanges = await page.evaluate((u) => window.loadModel(u, true, {ranges: true, headBytes: 1024}), `${url}/data/layers.gltf`);
    const bin = fs.readdirSync(data).find((f) => /^layers.*\.bin$/.test(f));
    const gltfSize = fs.statSync(path.join(data, 'layers.gltf')).size + (bin ? fs.statSync(path.join(data, bin)).size : 0);
    check(gltfWhole.events.length === 3 && sameLoad(gltfRanges, gltfWhole) && gltfRanges.fetched.bytes <= gltfSize &&
          gltfRanges.events[0].fetchedBytes < gltfSize,
          `layers.gltf by Range requests: the same ${gltfRanges.events.length} layers, ${gltfRanges.fetched.bytes} of ${gltfSize} bytes, ` +
          `the first layer after ${gltfRanges.events[0].fetchedBytes}`);
    const animated = fs.readFileSync(path.join(data, 'animated.glb'));
    const meshopt = JSON.parse(animated.subarray(20, 20 + animated.readUInt32LE(12)).toString()).extensionsUsed || [];
    const animWhole = await page.evaluate((u) => window.loadModel(u, false), `${url}/data/animated.glb`);
    const animRanges = await page.evaluate((u) => window.loadModel(u, false, {ranges: true, headBytes: 1024}), `${url}/data/animated.glb`);
    const track = animWhole.animations[0] && animWhole.animations[0][0];
    check(meshopt.includes('EXT_meshopt_compression') && track && track.times.length === 4000 &&
          JSON.stringify(animRanges.animations) === JSON.stringify(animWhole.animations) && animRanges.fetched.bytes <= animated.length,
          `animated.glb (${meshopt.join(', ')}): ${track ? track.times.length : 0} keyframes, the same by Range requests ` +
          `(${animRanges.fetched ? animRanges.fetched.bytes : 0} of ${animated.length} bytes)`);
    const plainServer = await start({data, ranges: false});
    try {
      const plainUrl = `http://127.0.0.1:${plainServer.address().port}`;
      const wholeRef = await page.evaluate((u) => window.loadModel(u, true), `${url}/data/refined.glb`);
      const noRanges = await page.evaluate((u) => window.loadModel(u, true, {ranges: true, headBytes: 1024}), `${plainUrl}/data/refined.glb`);
      const size = fs.statSync(path.join(data, 'refined.glb')).size;
      check(sameLoad(noRanges, wholeRef) && noRanges.fetched.bytes === size && noRanges.fetched.requests === 1,
            `refined.glb from a server without Range: the same ${noRanges.events.length} layers, ${noRanges.fetched.bytes} bytes in ${noRanges.fetched.requests} request`);
    } finally {
      plainServer.close();
    }

    // A damaged stream: a rejected promise, and the page still works.
    const bad = await page.evaluate((u) => window.loadModel(u, false).then(() => 'loaded', (e) => 'rejected: ' + e.message),
                                    `${url}/data/damaged.glb`);
    check(bad.startsWith('rejected: '), `damaged.glb: ${bad.slice(0, 120)}`);
    const again = await page.evaluate((u) => window.loadModel(u, false).then((r) => r.meshes.length), `${url}/data/tg.glb`);
    check(again === 1, 'the page loads again after the damaged stream');
    check(errors.length === 0, `no page errors${errors.length ? ': ' + errors.join('; ') : ''}`);

    // The viewer.
    const viewer = await browser.newPage();
    await viewer.setViewport({width: 1200, height: 600});
    const viewerErrors = [];
    viewer.on('pageerror', (e) => viewerErrors.push(String(e)));
    await viewer.goto(`${url}/viewer/`);
    await viewer.waitForFunction('window.viewer && window.viewer.ready');
    const main = pair ? '../data/pair/torus_knot.glb' : '../data/bspline.glb';
    const mainFile = pair ? pair.splinemesh : path.join(data, 'bspline.glb');
    const st = await viewer.evaluate((a, b) => window.viewer.load(a, b), main, pair ? '../data/pair/torus_knot.draco.glb' : null);
    const ref = streams(mainFile).map((x) => ({x, mesh: decoder.decode(x.bytes)}))[0];
    check(st.main.vertices === ref.mesh.vertexCount && st.main.faces === ref.mesh.faceCount &&
          st.main.layer === ref.x.layers.length && st.main.layers === ref.x.layers.length &&
          st.main.fileBytes === fs.statSync(mainFile).size && st.main.fetchedBytes <= st.main.fileBytes &&
          st.main.firstPictureBytes < st.main.fetchedBytes && st.main.firstPictureMs > 0 && st.main.allLayersMs >= st.main.firstPictureMs,
          `viewer: ${st.main.vertices} vertices, ${st.main.faces} faces, layer ${st.main.layer}/${st.main.layers}, ` +
          `${st.main.fetchedBytes} of ${st.main.fileBytes} bytes fetched (${st.main.firstPictureBytes} for the first picture), first picture ${st.main.firstPictureMs.toFixed(0)} ms`);
    if (pair) {
      check(st.draco && st.draco.vertices > 0 && st.draco.fetchedBytes === pair.dracoBytes,
            `viewer: Draco side ${st.draco.vertices} vertices, ${st.draco.fetchedBytes} bytes (splinemesh ${pair.splinemeshBytes}), ${pair.positionBits} position bits`);
    }
    const shot = async (file) => {
      const png = await viewer.screenshot({path: path.join(out, file)});
      return Buffer.from(png);
    };
    const plain = await shot('viewer.png');
    await viewer.evaluate(() => window.viewer.setWireframe(true));
    const wire = await shot('viewer-wireframe.png');
    await viewer.evaluate(() => window.viewer.setWireframe(false));
    await viewer.evaluate(() => window.viewer.setFlat(true));
    const flatShot = await shot('viewer-flat.png');
    await viewer.evaluate(() => window.viewer.setFlat(false));
    check(!wire.equals(plain) && !flatShot.equals(plain), 'viewer: the wireframe and flat-shading toggles change the picture');
    await viewer.evaluate(() => window.viewer.showLayer(1));
    const layer1 = await viewer.evaluate(() => window.viewer.positions());
    const want1 = decoder.decode(ref.x.bytes, {prefixBytes: ref.x.layers[0]});
    const slider = await viewer.evaluate(() => [document.getElementById('layer').value, document.getElementById('layer').disabled]);
    const d1 = maxDifference(layer1[0], want1.positions) / diagonal(want1.positions);
    await shot('viewer-layer1.png');
    check(d1 <= 1e-6 && slider[0] === '1' && !slider[1], `viewer: the layer slider shows layer 1 (within ${d1.toExponential(1)})`);
    const badViewer = await viewer.evaluate(() => window.viewer.load('../data/damaged.glb', null).then(() => 'loaded', (e) => 'rejected: ' + e.code));
    const shown = await viewer.evaluate(() => document.getElementById('message').textContent);
    check(badViewer === 'rejected: CORRUPT' && /CORRUPT/.test(shown), `viewer: a damaged file is reported: "${shown.slice(0, 100)}"`);
    check(viewerErrors.length === 0, `viewer: no page errors${viewerErrors.length ? ': ' + viewerErrors.join('; ') : ''}`);
  } finally {
    await browser.close();
    server.close();
    fs.rmSync(data, {recursive: true, force: true});
  }
  console.log(`${failures} failures; screenshots in ${out}`);
  process.exit(failures === 0 ? 0 : 1);
})().catch((e) => {
  console.error(e);
  process.exit(1);
});
