// Runs the Khronos glTF-Validator on each file given and prints one JSON
// line per file: {"file", "numErrors", "numWarnings", "messages": [errors]}.
// Exit status: 0 if no file has errors, 1 otherwise, 2 on bad usage.
'use strict';
const fs = require('fs');
const path = require('path');
const validator = require('gltf-validator');

async function validate(file) {
  const bytes = new Uint8Array(fs.readFileSync(file));
  const report = await validator.validateBytes(bytes, {
    uri: path.basename(file),
    writeTimestamp: false,
    maxIssues: 0,
    externalResourceFunction: (uri) =>
      new Promise((resolve, reject) => {
        const p = path.resolve(path.dirname(file), decodeURIComponent(uri));
        fs.readFile(p, (err, data) => (err ? reject(err.toString()) : resolve(new Uint8Array(data))));
      }),
  });
  const errors = report.issues.messages.filter((m) => m.severity === 0);
  return {file, numErrors: report.issues.numErrors, numWarnings: report.issues.numWarnings, messages: errors};
}

(async () => {
  const files = process.argv.slice(2);
  if (files.length === 0) {
    console.error('usage: node validate.js FILE...');
    process.exit(2);
  }
  let failed = false;
  for (const f of files) {
    try {
      const r = await validate(f);
      console.log(JSON.stringify(r));
      failed = failed || r.numErrors > 0;
    } catch (e) {
      console.log(JSON.stringify({file: f, numErrors: 1, messages: [{code: 'VALIDATOR_FAILED', message: String(e)}]}));
      failed = true;
    }
  }
  process.exit(failed ? 1 : 0);
})();
