// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Debian's chromium, headless, through puppeteer-core (web/package.json),
// with WebGL in software (SwiftShader): what the browser test, the
// benchmarks and the viewer's screenshots run in. CHROMIUM overrides the
// executable.
'use strict';
const path = require('path');

function launch() {
  const puppeteer = require(path.join(__dirname, '..', 'node_modules', 'puppeteer-core'));
  return puppeteer.launch({
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
    headless: true,
    args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist'],
  });
}

module.exports = {launch};
