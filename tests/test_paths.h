// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Where tests find third-party data (../shared) and project tools. Tests
// that need ../shared skip cleanly when it is absent.
#ifndef SPLINEMESH_TESTS_TEST_PATHS_H_
#define SPLINEMESH_TESTS_TEST_PATHS_H_

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

namespace splinemesh::test {

inline std::string SharedDir() { return SPLINEMESH_SHARED_DIR; }
inline std::string SourceDir() { return SPLINEMESH_SOURCE_DIR; }

// Files under dir (recursively) whose extension is in `exts`, sorted.
inline std::vector<std::string> FilesWithExtensions(const std::string& dir, const std::vector<std::string>& exts,
                                                    bool recursive = true) {
  std::vector<std::string> out;
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return out;
  auto consider = [&](const std::filesystem::path& p) {
    std::string e = p.extension().string();
    for (char& c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
    for (const std::string& x : exts) {
      if (e == x) out.push_back(p.string());
    }
  };
  if (recursive) {
    for (const auto& e : std::filesystem::recursive_directory_iterator(dir, ec)) consider(e.path());
  } else {
    for (const auto& e : std::filesystem::directory_iterator(dir, ec)) consider(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

inline std::vector<std::string> SharedMeshes() {
  return FilesWithExtensions(SharedDir() + "/meshes", {".obj", ".ply", ".stl"}, false);
}

}  // namespace splinemesh::test

#endif  // SPLINEMESH_TESTS_TEST_PATHS_H_
