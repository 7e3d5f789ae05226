// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// A small static server for the browser tests and the viewer: web/ at /, and
// optionally a data folder at /data/. GET with Range requests (a progressive
// loader fetches layer prefixes), nothing outside the two folders.
//
//   node web/test/serve.js [--port N] [--data DIR]     (prints the URL)
'use strict';
const http = require('http');
const fs = require('fs');
const path = require('path');

const TYPES = {'.html': 'text/html', '.js': 'text/javascript', '.mjs': 'text/javascript', '.json': 'application/json',
               '.glb': 'model/gltf-binary', '.gltf': 'model/gltf+json', '.bin': 'application/octet-stream',
               '.png': 'image/png', '.jpg': 'image/jpeg', '.wasm': 'application/wasm', '.css': 'text/css'};

function start({port = 0, data = null, root = path.join(__dirname, '..')} = {}) {
  const roots = [['/data/', data], ['/', root]].filter(([, dir]) => dir);
  const server = http.createServer((req, res) => {
    const url = decodeURIComponent(new URL(req.url, 'http://x').pathname);
    const entry = roots.find(([prefix]) => url.startsWith(prefix));
    if (!entry) return res.writeHead(404).end();
    const base = path.resolve(entry[1]);
    const file = path.resolve(base, '.' + url.slice(entry[0].length - 1));
    if (file !== base && !file.startsWith(base + path.sep)) return res.writeHead(403).end();
    fs.stat(file, (err, st) => {
      if (err || !st.isFile()) return res.writeHead(404).end();
      const headers = {'Content-Type': TYPES[path.extname(file)] || 'application/octet-stream', 'Accept-Ranges': 'bytes',
                       'Cache-Control': 'no-store'};
      const range = /^bytes=(\d+)-(\d*)$/.exec(req.headers.range || '');
      if (range) {
        const start = Number(range[1]);
        const end = range[2] ? Math.min(Number(range[2]), st.size - 1) : st.size - 1;
        if (start > end) return res.writeHead(416, {'Content-Range': `bytes */${st.size}`}).end();
        res.writeHead(206, {...headers, 'Content-Range': `bytes ${start}-${end}/${st.size}`, 'Content-Length': end - start + 1});
        fs.createReadStream(file, {start, end}).pipe(res);
        return;
      }
      res.writeHead(200, {...headers, 'Content-Length': st.size});
      fs.createReadStream(file).pipe(res);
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
  }
  start({port: opt.port || 8080, data: opt.data}).then((s) => console.log(`http://127.0.0.1:${s.address().port}/`));
}
