// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// A small static server for the browser tests and the viewer: web/ at /, and
// optionally a data folder at /data/. GET with Range requests (a progressive
// loader fetches layer prefixes), nothing outside the two folders (symbolic
// links included), to requests for 127.0.0.1 or localhost only. With
// `throttle` (bytes per second) the data folder's files go out over one
// simulated link of that rate, shared by all requests, each request first
// waiting `latency` ms (a slow connection, for time-to-first-picture).
//
//   node web/test/serve.js [--port N] [--data DIR] [--throttle BYTES_PER_S] [--latency MS]
'use strict';
const http = require('http');
const fs = require('fs');
const path = require('path');

const TYPES = {'.html': 'text/html', '.js': 'text/javascript', '.mjs': 'text/javascript', '.json': 'application/json',
               '.glb': 'model/gltf-binary', '.gltf': 'model/gltf+json', '.bin': 'application/octet-stream',
               '.png': 'image/png', '.jpg': 'image/jpeg', '.wasm': 'application/wasm', '.css': 'text/css'};

// Sends `bytes` in 16 KB pieces at the link's rate; `link.free` is when the
// link has sent what was queued before.
function sendThrottled(res, bytes, link, latency) {
  const piece = 16384;
  let at = 0;
  const next = () => {
    if (at >= bytes.length || res.destroyed) return res.end();
    const n = Math.min(piece, bytes.length - at);
    const now = Date.now();
    link.free = Math.max(link.free, now) + (1000 * n) / link.rate;
    const chunk = bytes.subarray(at, at + n);
    at += n;
    setTimeout(() => { res.write(chunk); next(); }, Math.max(0, link.free - now));
  };
  setTimeout(next, latency);
}

// `ranges: false` answers every request with the whole file (a server
// without Range support, for the tests).
function start({port = 0, data = null, root = path.join(__dirname, '..'), throttle = 0, latency = 0, ranges = true} = {}) {
  const roots = [['/data/', data], ['/', root]].filter(([, dir]) => dir);
  const link = {rate: throttle, free: 0};
  const server = http.createServer((req, res) => {
    // Only this machine's names (a page elsewhere cannot rebind a name to it).
    if (!/^(127\.0\.0\.1|localhost)(:\d+)?$/.test(req.headers.host || '')) return res.writeHead(421).end();
    let url;
    try {
      url = decodeURIComponent(new URL(req.url, 'http://x').pathname);
    } catch (e) {
      return res.writeHead(400).end();
    }
    if (url.includes('\0')) return res.writeHead(400).end();
    // draco3d's WebAssembly decoder under the names three.js's DRACOLoader asks for.
    const draco = {'/draco3d/draco_wasm_wrapper.js': 'draco_decoder_nodejs.js', '/draco3d/draco_decoder.wasm': 'draco_decoder.wasm'}[url];
    if (draco) url = '/node_modules/draco3d/' + draco;
    // The data folder's glTF files, for the viewer's list.
    if (url === '/data/' && data) {
      return fs.readdir(data, (err, names) => {
        const list = err ? [] : names.filter((n) => /\.(glb|gltf)$/i.test(n)).sort();
        res.writeHead(200, {'Content-Type': 'application/json', 'Cache-Control': 'no-store'}).end(JSON.stringify(list));
      });
    }
    const entry = roots.find(([prefix]) => url.startsWith(prefix));
    if (!entry) return res.writeHead(404).end();
    const send = (res, file, start, end) => {
      if (end < start) return res.end();  // an empty file
      if (!link.rate || entry[0] !== '/data/') {
        return fs.createReadStream(file, {start, end}).on('error', () => res.destroy()).pipe(res);
      }
      fs.readFile(file, (err, all) => (err ? res.destroy() : sendThrottled(res, all.subarray(start, end + 1), link, latency)));
    };
    const inside = (base, file) => file === base || file.startsWith(base + path.sep);
    const base = path.resolve(entry[1]);
    const file = path.resolve(base, '.' + url.slice(entry[0].length - 1) + (url.endsWith('/') ? 'index.html' : ''));
    if (!inside(base, file)) return res.writeHead(403).end();
    // Symbolic links are followed only when they stay inside.
    let real;
    try {
      real = fs.realpathSync(file);
      if (!inside(fs.realpathSync(base), real)) return res.writeHead(403).end();
    } catch (e) {
      return res.writeHead(404).end();
    }
    fs.stat(real, (err, st) => {
      if (err || !st.isFile()) return res.writeHead(404).end();
      // Readable from pages of other origins (a viewer served elsewhere), Content-Range included.
      const headers = {'Content-Type': TYPES[path.extname(file)] || 'application/octet-stream', 'Accept-Ranges': 'bytes',
                       'Cache-Control': 'no-store', 'Access-Control-Allow-Origin': '*',
                       'Access-Control-Expose-Headers': 'Content-Range, Content-Length'};
      const range = ranges ? /^bytes=(\d+)-(\d*)$/.exec(req.headers.range || '') : null;
      if (range) {
        const start = Number(range[1]);
        const end = range[2] ? Math.min(Number(range[2]), st.size - 1) : st.size - 1;
        if (start > end) return res.writeHead(416, {'Content-Range': `bytes */${st.size}`}).end();
        res.writeHead(206, {...headers, 'Content-Range': `bytes ${start}-${end}/${st.size}`, 'Content-Length': end - start + 1});
        send(res, file, start, end);
        return;
      }
      res.writeHead(200, {...headers, 'Content-Length': st.size});
      send(res, file, 0, st.size - 1);
    });
  });
  return new Promise((resolve) => server.listen(port, '127.0.0.1', () => resolve(server)));
}

module.exports = {start};

if (require.main === module) {
  const args = process.argv.slice(2);
  const opt = {};
  for (let i = 0; i < args.length; ++i) {
    if (args[i] === '--port') opt.port = Number(args[++i]);
    else if (args[i] === '--data') opt.data = args[++i];
    else if (args[i] === '--throttle') opt.throttle = Number(args[++i]);
    else if (args[i] === '--latency') opt.latency = Number(args[++i]);
  }
  start({port: opt.port === undefined ? 8080 : opt.port, data: opt.data, throttle: opt.throttle, latency: opt.latency})
    .then((s) => console.log(`http://127.0.0.1:${s.address().port}/viewer/`));
}
