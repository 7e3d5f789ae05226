// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Screenshots of the viewer in headless Chromium (the pictures in docs/images):
// a pair from pair.js side by side, at the first layer and at the last.
//
//   node web/viewer/screenshot.js DATA_DIR NAME.glb NAME.draco.glb OUT_PREFIX
//     -> OUT_PREFIX-layer1.png, OUT_PREFIX-layerN.png
'use strict';
const path = require('path');
const web = path.join(__dirname, '..');
const {launch} = require(path.join(web, 'test', 'chromium.js'));
const {start} = require(path.join(web, 'test', 'serve.js'));

(async () => {
  const [data, main, draco, out] = process.argv.slice(2);
  if (!out) {
    console.error('usage: node web/viewer/screenshot.js DATA_DIR NAME.glb NAME.draco.glb OUT_PREFIX');
    process.exit(2);
  }
  const server = await start({data});
  const browser = await launch();
  try {
    const page = await browser.newPage();
    await page.setViewport({width: 1280, height: 640});
    const q = new URLSearchParams({url: '../data/' + main, draco: '../data/' + draco});
    await page.goto(`http://127.0.0.1:${server.address().port}/viewer/?${q}`);
    await page.waitForFunction('window.viewer && window.viewer.ready');
    await page.waitForFunction(() => {
      const s = window.viewer.stats();
      return s.main.allLayersMs !== undefined && s.draco.allLayersMs !== undefined;
    }, {timeout: 120000});
    const layers = (await page.evaluate(() => window.viewer.stats())).main.layers || 1;
    await page.screenshot({path: `${out}-layer${layers}.png`});
    await page.evaluate(() => window.viewer.showLayer(1));
    await page.screenshot({path: `${out}-layer1.png`});
    console.log(`${out}-layer1.png, ${out}-layer${layers}.png`);
  } finally {
    await browser.close();
    server.close();
  }
})().catch((e) => {
  console.error(e);
  process.exit(1);
});
