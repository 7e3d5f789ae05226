// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Internal: runs the Khronos glTF-Validator (tools/gltf-validator/report.js
// under node) on bytes held in memory and returns its JSON report. The bytes
// and any extra files go to a private temporary folder that is removed
// afterwards; the validator reads only the resources it is given.
#ifndef SPLINEMESH_VALIDATOR_KHRONOS_H_
#define SPLINEMESH_VALIDATOR_KHRONOS_H_

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "json_util.h"

namespace splinemesh::validator {

// One external URI of the asset: the file to read, or why it is not read.
struct KhronosResource {
  std::string path;   // empty: not read
  std::string error;  // the reason, when `path` is empty
};

struct KhronosRun {
  std::string node = "node";
  std::string validator_dir;  // holds report.js and node_modules/gltf-validator
  std::string file_name;      // name for the bytes, e.g. "asset.glb"
  const uint8_t* data = nullptr;
  size_t size = 0;
  std::map<std::string, KhronosResource> resources;  // by URI as written in the JSON
  // Files to write beside the asset and serve under their URI (the decoded
  // copy's buffer).
  std::map<std::string, const std::vector<uint8_t>*> extra_files;
  int timeout_seconds = 900;  // then the process is killed and the run fails
};

// Runs the validator; on success stores its report in *report. Otherwise
// returns false with a sentence for the user in *why (node or the validator
// missing, the validator failing).
bool RunKhronosValidator(const KhronosRun& run, Json* report, std::string* why);

}  // namespace splinemesh::validator

#endif  // SPLINEMESH_VALIDATOR_KHRONOS_H_
