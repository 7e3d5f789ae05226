// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Runs the Khronos glTF-Validator (npm gltf-validator, installed by .ci/run
// into tools/gltf-validator) on files, through node.
#ifndef SPLINEMESH_TESTS_KHRONOS_VALIDATOR_H_
#define SPLINEMESH_TESTS_KHRONOS_VALIDATOR_H_

#include <map>
#include <set>
#include <string>
#include <vector>

namespace splinemesh::test {

struct KhronosReport {
  int num_errors = 0;
  std::set<std::string> errors;  // "CODE at POINTER"
};

// True if node and the npm package are installed. When they are not and
// SPLINEMESH_REQUIRE_GLTF_VALIDATOR is set (CI sets it), tests fail instead
// of skipping.
bool KhronosValidatorAvailable();
bool KhronosValidatorRequired();

// One report per file; a file the tool could not read gets an error entry.
std::map<std::string, KhronosReport> RunKhronosValidator(const std::vector<std::string>& files);

}  // namespace splinemesh::test

#endif  // SPLINEMESH_TESTS_KHRONOS_VALIDATOR_H_
