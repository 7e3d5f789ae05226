// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// WebAssembly decode time, under Node and in headless Chromium: splinemesh's
// decoder on the first compressed primitive of each GLB (and on its first
// layer, and on its second with the decoder's cache, as a progressive load
// decodes it, for a layered stream) against draco3d's decoder on a .drc of the
// same mesh (make them at equal position error, e.g. draco_encoder -qp 14
// -cl 7 next to splinemesh encode --mode tg --qp 14). Prints the median of
// RUNS decodes of each, the ratio to draco3d, and the median time of each
// decoder stage (DecodeTimings).
//
//   node web/bench/decode_bench.js [--runs 20] [--env node,chromium] FILE.drc FILE.glb [FILE.glb ...]
'use strict';
const fs = require('fs');
const os = require('os');
const path = require('path');
const {compressedStreams} = require('../test/glb.js');
const {run} = require('./decode_common.js');

const args = process.argv.slice(2);
const option = (name, value) => {
  const i = args.indexOf(name);
  return i >= 0 ? args.splice(i, 2)[1] : value;
};
const runs = Number(option('--runs', 20));
const envs = option('--env', 'node,chromium').split(',');
const [drcPath, ...glbs] = args;
if (!drcPath || glbs.length === 0) {
  console.error('usage: node web/bench/decode_bench.js [--runs N] [--env node,chromium] FILE.drc FILE.glb [FILE.glb ...]');
  process.exit(2);
}
const web = path.join(__dirname, '..');

// [{name, bytes, options}] for the benchmark, and files for the browser.
function streamsOf() {
  const list = [];
  for (const glb of glbs) {
    const first = compressedStreams(new Uint8Array(fs.readFileSync(glb)))[0];
    if (!first) throw new Error('no EXT_bspline_mesh_compression primitive in ' + glb);
    const name = path.basename(glb);
    list.push({name, bytes: first.bytes, options: {}});
    if (first.layers.length > 1) {
      list.push({name: `${name} (layer 1 of ${first.layers.length})`, bytes: first.bytes.slice(0, first.layers[0]),
                 options: {prefixBytes: first.layers[0]}});
      // A layer after the first of a progressive load: the decoder's cache
      // holds what the layers share (the warm-up decode fills it).
      list.push({name: `${name} (layer 2, cached)`, bytes: first.bytes.slice(0, first.layers[1]),
                 options: {prefixBytes: first.layers[1], cache: true}});
    }
  }
  return list;
}

async function inNode(streams, drc) {
  const {createDecoder} = require(path.join(web, 'dist', 'splinemesh.js'));
  const draco3d = require(path.join(web, 'node_modules', 'draco3d'));
  return run(await createDecoder(), await draco3d.createDecoderModule({}), streams, drc, runs);
}

async function inChromium(streams, drc) {
  const {launch} = require(path.join(web, 'test', 'chromium.js'));
  const {start} = require(path.join(web, 'test', 'serve.js'));
  const data = fs.mkdtempSync(path.join(os.tmpdir(), 'splinemesh-decode-bench-'));
  const list = streams.map((s, i) => {
    fs.writeFileSync(path.join(data, `${i}.splm`), s.bytes);
    return {name: s.name, url: `/data/${i}.splm`, options: s.options};
  });
  fs.writeFileSync(path.join(data, 'mesh.drc'), drc);
  const server = await start({data});
  const browser = await launch();
  try {
    const page = await browser.newPage();
    await page.goto(`http://127.0.0.1:${server.address().port}/bench/decode_bench.html`);
    await page.waitForFunction('window.ready === true');
    return await page.evaluate((l, r) => window.bench(l, '/data/mesh.drc', r), list, runs);
  } finally {
    await browser.close();
    server.close();
    fs.rmSync(data, {recursive: true, force: true});
  }
}

(async () => {
  const streams = streamsOf();
  const drc = new Uint8Array(fs.readFileSync(drcPath));
  for (const env of envs) {
    const r = env === 'chromium' ? await inChromium(streams, drc) : await inNode(streams, drc);
    console.log(`\n${env}: median of ${runs} decodes; draco3d ${r.draco.ms.toFixed(2)} ms ` +
                `(${path.basename(drcPath)}, ${r.draco.bytes} bytes, ${r.draco.vertices} vertices)`);
    console.log('| stream | mode | vertices | bytes | ms | / draco3d |');
    console.log('|---|---|---|---|---|---|');
    for (const s of r.streams) {
      console.log(`| ${s.name} | ${s.mode} | ${s.vertices} | ${s.bytes} | ${s.ms.toFixed(2)} | ${(s.ms / r.draco.ms).toFixed(2)} |`);
    }
    const stages = Object.keys(r.streams[0].stages).filter((k) => k !== 'total');
    console.log(`\n| stream (ms per stage) | ${stages.join(' | ')} |`);
    console.log(`|---|${stages.map(() => '---').join('|')}|`);
    for (const s of r.streams) console.log(`| ${s.name} | ${stages.map((k) => s.stages[k].toFixed(2)).join(' | ')} |`);
  }
})().catch((e) => {
  console.error(e);
  process.exit(1);
});
