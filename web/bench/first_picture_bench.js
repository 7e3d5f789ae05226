// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Time to first picture over a slow connection, in headless Chromium: the
// viewer (web/viewer/) loads a splinemesh file progressively (HTTP Range
// requests: the first layer of each stream, then the others) and the same
// asset compressed with Draco (the whole file, then DRACOLoader), from
// web/test/serve.js throttled to one link of RATE bytes per second with
// LATENCY ms before each response.
//
//   node web/bench/first_picture_bench.js SPLINEMESH.glb DRACO.glb [--rate 1000000] [--latency 40] [--runs 3] [--idle 2000]
//
// Prints, for each, the median over the runs of: the time to the first
// picture and the bytes fetched by then, and (splinemesh) the time until
// every layer is shown, in a new page each time: "preloaded", the viewer's
// default, where the page starts both decoders when it opens (the
// splinemesh pool compiles and warms up its workers, DRACOLoader.preload()
// fetches Draco's) and the load starts IDLE ms (default 2000) after they are
// done (the engine compiles the warmed-up code in the background); "cold"
// (?preload=0), where the load starts them.
'use strict';
const fs = require('fs');
const os = require('os');
const path = require('path');

const args = process.argv.slice(2);
const option = (name, value) => {
  const i = args.indexOf(name);
  return i >= 0 ? Number(args.splice(i, 2)[1]) : value;
};
const rate = option('--rate', 1000000);
const latency = option('--latency', 40);
const runs = option('--runs', 3);
const idle = option('--idle', 2000);
const [ours, draco] = args;
if (!ours || !draco) {
  console.error('usage: node web/bench/first_picture_bench.js SPLINEMESH.glb DRACO.glb [--rate B/s] [--latency MS] [--runs N]');
  process.exit(2);
}
const web = path.join(__dirname, '..');
const {launch} = require(path.join(web, 'test', 'chromium.js'));
const {start} = require(path.join(web, 'test', 'serve.js'));

const median = (xs) => xs.slice().sort((a, b) => a - b)[Math.floor(xs.length / 2)];

(async () => {
  const data = fs.mkdtempSync(path.join(os.tmpdir(), 'splinemesh-fp-'));
  fs.copyFileSync(ours, path.join(data, 'a.glb'));
  fs.copyFileSync(draco, path.join(data, 'a.draco.glb'));
  const server = await start({data, throttle: rate, latency});
  const url = `http://127.0.0.1:${server.address().port}`;
  const browser = await launch();
  const results = {splinemesh: {preloaded: [], cold: []}, draco: {preloaded: [], cold: []}};
  try {
    for (let run = 0; run < runs; ++run) {
      for (const [name, main, side] of [['splinemesh', '../data/a.glb', null], ['draco', null, '../data/a.draco.glb']]) {
        for (const when of ['preloaded', 'cold']) {
          const page = await browser.newPage();
          await page.setViewport({width: 800, height: 600});
          await page.goto(`${url}/viewer/${when === 'cold' ? '?preload=0' : ''}`);
          await page.waitForFunction('window.viewer && window.viewer.ready');
          await page.evaluate(() => window.viewer.preloaded());
          if (when === 'preloaded') await new Promise((resolve) => setTimeout(resolve, idle));
          const r = await page.evaluate((a, b) => window.viewer.load(a, b), main, side);
          results[name][when].push(main ? r.main : r.draco);
          await page.close();
        }
      }
    }
  } finally {
    await browser.close();
    server.close();
    fs.rmSync(data, {recursive: true, force: true});
  }
  console.log(`throttled to ${(rate / 1e6).toFixed(2)} MB/s, ${latency} ms latency per request; median of ${runs} runs`);
  console.log(`splinemesh ${path.basename(ours)}: ${fs.statSync(ours).size} bytes; Draco ${path.basename(draco)}: ${fs.statSync(draco).size} bytes`);
  console.log('| file | load | first picture | bytes by then | every layer | bytes | decode (all layers) |');
  console.log('|---|---|---|---|---|---|---|');
  for (const name of ['splinemesh', 'draco']) {
    for (const when of ['preloaded', 'cold']) {
      const list = results[name][when];
      const m = (k) => median(list.map((s) => s[k]));
      const all = name === 'splinemesh' ? `${m('allLayersMs').toFixed(0)} ms` : '(one picture)';
      const decode = name === 'splinemesh' ? `${m('decodeTotalMs').toFixed(0)} ms` : '–';
      console.log(`| ${name} | ${when} | ${m('firstPictureMs').toFixed(0)} ms | ${m('firstPictureBytes')} | ${all} | ${m('fetchedBytes')} | ${decode} |`);
    }
  }
})().catch((e) => {
  console.error(e);
  process.exit(1);
});
