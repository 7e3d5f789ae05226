// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Writes the warm-up streams of web/splinemesh.js (between its
// "warm-up streams" markers): a 48 x 24 torus (1,152 vertices) encoded by
// the command line in mode bspline (2 layers) and in mode tg. Decoding them
// a few times when a decoder is created makes the engine compile the
// decoder's hot functions with its optimizing tier before the first real
// stream arrives (WebAssembly starts in a baseline tier, and a function
// runs its whole first call in it). Run after a bitstream change:
//
//   node web/make-warmup-streams.js [build/converter/splinemesh]
'use strict';
const fs = require('fs');
const os = require('os');
const path = require('path');
const {execFileSync} = require('child_process');
const {compressedStreams} = require('./test/glb.js');

const cli = process.argv[2] || path.join(__dirname, '..', 'build', 'converter', 'splinemesh');
const tmp = fs.mkdtempSync(path.join(os.tmpdir(), 'splinemesh-warmup-'));
try {
  const lines = [];
  const nu = 48, nv = 24;
  for (let i = 0; i < nu; ++i) {
    for (let j = 0; j < nv; ++j) {
      const u = (2 * Math.PI * i) / nu, v = (2 * Math.PI * j) / nv;
      lines.push(`v ${((1 + 0.35 * Math.cos(v)) * Math.cos(u)).toFixed(6)} ${((1 + 0.35 * Math.cos(v)) * Math.sin(u)).toFixed(6)} ${(0.35 * Math.sin(v)).toFixed(6)}`);
    }
  }
  for (let i = 0; i < nu; ++i) {
    for (let j = 0; j < nv; ++j) {
      const a = i * nv + j + 1, b = ((i + 1) % nu) * nv + j + 1, c = ((i + 1) % nu) * nv + ((j + 1) % nv) + 1, d = i * nv + ((j + 1) % nv) + 1;
      lines.push(`f ${a} ${b} ${c}`, `f ${a} ${c} ${d}`);
    }
  }
  const obj = path.join(tmp, 'torus.obj');
  fs.writeFileSync(obj, lines.join('\n') + '\n');
  const streams = [];
  for (const args of [['--mode', 'bspline', '--layers', '2'], ['--mode', 'tg']]) {
    const glb = path.join(tmp, 'torus.glb');
    execFileSync(cli, ['encode', '-q', '--no-check', obj, glb, ...args]);
    streams.push(Buffer.from(compressedStreams(new Uint8Array(fs.readFileSync(glb)))[0].bytes).toString('base64'));
  }
  const file = path.join(__dirname, 'splinemesh.js');
  const source = fs.readFileSync(file, 'utf8');
  const begin = source.indexOf('  // warm-up streams: begin');
  const end = source.indexOf('  // warm-up streams: end');
  if (begin < 0 || end < begin) throw new Error(`${file} has no warm-up stream markers`);
  const block = ['  // warm-up streams: begin (written by web/make-warmup-streams.js)', '  const WARM_UP_STREAMS = ['];
  for (const s of streams) {
    block.push('    \'' + s.match(/.{1,100}/g).join('\' +\n      \'') + '\',');
  }
  block.push('  ];', '');
  fs.writeFileSync(file, source.slice(0, begin) + block.join('\n') + source.slice(end));
  console.log(`${file}: ${streams.length} warm-up streams, ${streams.map((s) => Buffer.from(s, 'base64').length).join(' and ')} bytes`);
} finally {
  fs.rmSync(tmp, {recursive: true, force: true});
}
