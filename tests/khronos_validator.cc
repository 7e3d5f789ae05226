// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
#include "khronos_validator.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "test_paths.h"

namespace splinemesh::test {

namespace {
std::string ToolDir() { return SourceDir() + "/tools/gltf-validator"; }

std::string Quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'') q += "'\\''";
    else q += c;
  }
  return q + "'";
}
}  // namespace

bool KhronosValidatorAvailable() {
  std::error_code ec;
  if (!std::filesystem::exists(ToolDir() + "/node_modules/gltf-validator/package.json", ec)) return false;
  return std::system("node --version > /dev/null 2>&1") == 0;
}

bool KhronosValidatorRequired() { return std::getenv("SPLINEMESH_REQUIRE_GLTF_VALIDATOR") != nullptr; }

std::map<std::string, KhronosReport> RunKhronosValidator(const std::vector<std::string>& files) {
  std::map<std::string, KhronosReport> out;
  std::string cmd = "node " + Quote(ToolDir() + "/validate.js");
  for (const std::string& f : files) cmd += " " + Quote(f);
  cmd += " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return out;
  std::string text;
  char buf[4096];
  while (size_t n = fread(buf, 1, sizeof(buf), p)) text.append(buf, n);
  pclose(p);
  size_t start = 0;
  while (start < text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    nlohmann::json j = nlohmann::json::parse(text.substr(start, end - start), nullptr, false);
    start = end + 1;
    if (j.is_discarded() || !j.is_object() || !j.contains("file")) continue;
    KhronosReport& r = out[j["file"].get<std::string>()];
    r.num_errors = j.value("numErrors", 0);
    for (const auto& m : j["messages"]) {
      r.errors.insert(m.value("code", std::string("?")) + " at " + m.value("pointer", std::string("")));
    }
  }
  for (const std::string& f : files) {
    if (out.count(f)) continue;
    out[f].num_errors = 1;
    out[f].errors.insert("NO_REPORT: " + text.substr(0, 300));
  }
  return out;
}

}  // namespace splinemesh::test
