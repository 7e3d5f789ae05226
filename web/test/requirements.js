// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// What the web tests need, checked first: a missing piece skips the test
// (exit 77, which ctest reports as skipped), or fails it when
// SPLINEMESH_REQUIRE_WEB is set (CI).
'use strict';
const fs = require('fs');

function require_(checks) {
  const missing = checks.filter(([file]) => !fs.existsSync(file)).map(([, why]) => why);
  if (missing.length === 0) return;
  const text = missing.join('; ');
  if (process.env.SPLINEMESH_REQUIRE_WEB) {
    console.error(`FAIL: ${text} (SPLINEMESH_REQUIRE_WEB is set)`);
    process.exit(1);
  }
  console.log(`skip: ${text}`);
  process.exit(77);
}

module.exports = {require: require_};
