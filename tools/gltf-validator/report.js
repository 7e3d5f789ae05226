// Runs the Khronos glTF-Validator on one file and prints its whole report
// (every message, and "info") as one line of JSON. Used by
// `splinemesh validate` for the core glTF 2.0 rules.
//
//   node report.js FILE RESOURCES.json
//
// RESOURCES.json maps each external URI the asset names, exactly as written
// in its JSON, to {"path": FILE} (read it) or {"error": REASON} (report it as
// not readable); a URI not listed is not read either. So the caller decides
// which files may be read (splinemesh keeps them inside the resource root).
// The validator asks for a URI in its normalized form ("%2e%2e/a.png" as
// "../a.png", "my a.png" as "my%20a.png"), so URIs are matched after
// percent-decoding both sides.
// Exit status: 0 with a report, 1 if the validator failed, 2 on bad usage.
'use strict';
const fs = require('fs');
const path = require('path');
const validator = require('gltf-validator');

(async () => {
  const [file, resourcesFile] = process.argv.slice(2);
  if (!file || !resourcesFile) {
    console.error('usage: node report.js FILE RESOURCES.json');
    process.exit(2);
  }
  const resources = JSON.parse(fs.readFileSync(resourcesFile, 'utf8'));
  const decode = (u) => {
    try {
      return decodeURIComponent(u);
    } catch (e) {
      return u;
    }
  };
  const byDecoded = new Map();
  for (const [k, v] of Object.entries(resources)) byDecoded.set(decode(k), v);
  const bytes = new Uint8Array(fs.readFileSync(file));
  const report = await validator.validateBytes(bytes, {
    uri: path.basename(file),
    writeTimestamp: false,
    maxIssues: 0,
    externalResourceFunction: (uri) =>
      new Promise((resolve, reject) => {
        const r = Object.prototype.hasOwnProperty.call(resources, uri)
          ? resources[uri]
          : byDecoded.has(decode(uri)) ? byDecoded.get(decode(uri)) : null;
        if (r === null || typeof r.path !== 'string') {
          reject(r !== null && r.error ? r.error : 'not a resource of this asset');
          return;
        }
        fs.readFile(r.path, (err, data) => (err ? reject(err.message) : resolve(new Uint8Array(data))));
      }),
  });
  process.stdout.write(JSON.stringify(report) + '\n');
})().catch((e) => {
  console.error(String((e && e.stack) || e));
  process.exit(1);
});
