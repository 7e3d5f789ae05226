// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Writes an asset twice for the viewer's side-by-side mode: compressed by
// splinemesh (the command line), and by Draco at the same size (gltf-transform
// `draco`, npm @gltf-transform/cli from tools/baselines, whose position bits
// are searched for the file size nearest splinemesh's; the other attributes
// keep gltf-transform's defaults).
//
//   node web/viewer/pair.js INPUT [OUT_DIR] [-- splinemesh encode options]
//     -> OUT_DIR/NAME.glb, OUT_DIR/NAME.draco.glb (OUT_DIR: web/viewer/data)
//
// Environment: SPLINEMESH (the command; default build/converter/splinemesh),
// GLTF_TRANSFORM (default tools/baselines/node_modules/.bin/gltf-transform).
// A .obj, .ply or .stl input reaches Draco as the splinemesh decode of a
// 16-bit tg encode (gltf-transform reads only glTF); glTF input as it is.
'use strict';
const fs = require('fs');
const os = require('os');
const path = require('path');
const {execFileSync} = require('child_process');

const root = path.resolve(__dirname, '..', '..');
const defaults = {
  splinemesh: process.env.SPLINEMESH || path.join(root, 'build', 'converter', 'splinemesh'),
  gltfTransform: process.env.GLTF_TRANSFORM || path.join(root, 'tools', 'baselines', 'node_modules', '.bin', 'gltf-transform'),
};

function run(cmd, args) {
  return execFileSync(cmd, args, {stdio: ['ignore', 'pipe', 'pipe']}).toString();
}

// Draco at `bits` position bits; returns the file size.
function draco(gltfTransform, input, output, bits) {
  run(gltfTransform, ['draco', input, output, '--quantize-position', String(bits), '--method', 'edgebreaker', '--encode-speed', '0']);
  return fs.statSync(output).size;
}

// tools: {splinemesh, gltfTransform} (the defaults above).
function pair(input, outDir, encodeArgs = [], tools = {}) {
  const {splinemesh, gltfTransform} = {...defaults, ...tools};
  for (const [what, file] of [['splinemesh', splinemesh], ['gltf-transform', gltfTransform]]) {
    if (!fs.existsSync(file)) throw new Error(`${what} not found at ${file} (build it, or npm ci --prefix tools/baselines)`);
  }
  fs.mkdirSync(outDir, {recursive: true});
  const name = path.basename(input).replace(/\.[^.]+$/, '');
  const ours = path.join(outDir, name + '.glb');
  const theirs = path.join(outDir, name + '.draco.glb');
  for (const out of [ours, theirs]) {
    if (path.resolve(out) === path.resolve(input)) throw new Error(`${input} would be overwritten: choose another OUT_DIR`);
  }
  const tmp = fs.mkdtempSync(path.join(os.tmpdir(), 'splinemesh-pair-'));
  try {
    const oursTmp = path.join(tmp, 'splinemesh.glb');
    run(splinemesh, ['encode', '-q', '--no-check', input, oursTmp, ...encodeArgs]);
    const target = fs.statSync(oursTmp).size;
    let gltfInput = input;
    if (!/\.(glb|gltf)$/i.test(input)) {
      const tg = path.join(tmp, 'tg16.glb');
      gltfInput = path.join(tmp, 'input.glb');
      run(splinemesh, ['encode', '-q', '--no-check', '--mode', 'tg', '--qp', '16', input, tg]);
      run(splinemesh, ['decode', '-q', tg, gltfInput]);
    }
    // Size grows with the bits: the largest bits at most the target, and the
    // next, whichever is nearer.
    const sizes = new Map();
    const size = (bits) => {
      if (!sizes.has(bits)) sizes.set(bits, draco(gltfTransform, gltfInput, path.join(tmp, `draco${bits}.glb`), bits));
      return sizes.get(bits);
    };
    let lo = 4, hi = 16;
    if (size(lo) > target) hi = lo;
    else if (size(hi) <= target) lo = hi;
    while (hi - lo > 1) {
      const mid = (lo + hi) >> 1;
      if (size(mid) <= target) lo = mid;
      else hi = mid;
    }
    const bits = Math.abs(size(lo) - target) <= Math.abs(size(hi) - target) ? lo : hi;
    fs.copyFileSync(oursTmp, ours);
    fs.copyFileSync(path.join(tmp, `draco${bits}.glb`), theirs);
    return {splinemesh: ours, draco: theirs, splinemeshBytes: target, dracoBytes: size(bits), positionBits: bits};
  } finally {
    fs.rmSync(tmp, {recursive: true, force: true});
  }
}

module.exports = {pair};

if (require.main === module) {
  const args = process.argv.slice(2);
  const dash = args.indexOf('--');
  const positional = dash >= 0 ? args.slice(0, dash) : args;
  const encodeArgs = dash >= 0 ? args.slice(dash + 1) : [];
  if (positional.length < 1 || positional.length > 2) {
    console.error('usage: node web/viewer/pair.js INPUT [OUT_DIR] [-- splinemesh encode options]');
    process.exit(2);
  }
  try {
    const r = pair(positional[0], positional[1] || path.join(__dirname, 'data'), encodeArgs);
    console.log(`${r.splinemesh}: ${r.splinemeshBytes} bytes`);
    console.log(`${r.draco}: ${r.dracoBytes} bytes (Draco, ${r.positionBits} position bits)`);
    if (Math.abs(r.dracoBytes - r.splinemeshBytes) > 0.05 * r.splinemeshBytes) {
      console.log(`note: Draco's nearest size is ${(100 * r.dracoBytes / r.splinemeshBytes).toFixed(0)}% of splinemesh's ` +
                  '(its position bits are 4 to 16; the other attributes are not searched)');
    }
    const n = path.basename(r.splinemesh);
    console.log(`viewer: npm start --prefix web, then /viewer/?url=../data/${n}&draco=../data/${n.replace(/\.glb$/, '.draco.glb')}`);
  } catch (e) {
    const output = [e.stderr, e.stdout].map((b) => (b ? b.toString().trim() : '')).filter(Boolean).join('\n');
    console.error(`pair.js: ${output || e.message}`);
    process.exit(1);
  }
}
