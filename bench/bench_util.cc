// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
#include "bench_util.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "mesh_io.h"

namespace splinemesh {

std::string Fmt(const char* format, double x) {
  char b[64];
  std::snprintf(b, sizeof b, format, x);
  return b;
}

// "a,b,c" -> {"a", "b", "c"}; "" -> {""}.
std::vector<std::string> SplitCommas(const std::string& s) {
  std::vector<std::string> out;
  for (size_t start = 0;;) {
    const size_t comma = s.find(',', start);
    out.push_back(s.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

std::vector<int> ParseList(const std::string& s) {
  std::vector<int> out;
  for (const std::string& x : SplitCommas(s)) {
    if (!x.empty()) out.push_back(std::stoi(x));
  }
  return out;
}

std::vector<double> ParseDoubles(const std::string& s) {
  std::vector<double> out;
  for (const std::string& x : SplitCommas(s)) {
    if (!x.empty()) out.push_back(std::stod(x));
  }
  return out;
}

// The .obj, .ply and .stl files of `dir`, sorted; prints why when there
// are none.
std::vector<std::string> MeshFiles(const std::string& dir) {
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    const std::string ext = LowercaseExtension(e.path().string());
    if (ext == ".obj" || ext == ".ply" || ext == ".stl") files.push_back(e.path().string());
  }
  if (ec || files.empty()) {
    std::fprintf(stderr, "no meshes in %s\n", dir.c_str());
    return {};
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::vector<std::string> MeshFiles(const std::string& dir, const std::vector<std::string>& names) {
  std::vector<std::string> files;
  for (const std::string& f : MeshFiles(dir)) {
    const std::string stem = std::filesystem::path(f).stem().string();
    if (names.empty() || std::find(names.begin(), names.end(), stem) != names.end()) files.push_back(f);
  }
  if (files.empty() && !names.empty()) std::fprintf(stderr, "none of the named meshes in %s\n", dir.c_str());
  return files;
}

// The welded mesh of file `path`; prints why not and returns false when it
// cannot be read.
bool LoadWelded(const std::string& path, Mesh* mesh) {
  auto data = ReadMeshFile(path);
  if (!data.ok()) {
    std::fprintf(stderr, "%s: %s\n", path.c_str(), data.status().ToString().c_str());
    return false;
  }
  *mesh = WeldedMesh(*data);
  return true;
}

// The welded mesh `name` (.obj, .ply or .stl) of `dir`; prints why not and
// returns false when it cannot be read.
bool LoadNamedMesh(const std::string& dir, const std::string& name, Mesh* mesh) {
  std::string path;
  for (const char* ext : {".obj", ".ply", ".stl"}) {
    if (std::filesystem::exists(dir + "/" + name + ext)) path = dir + "/" + name + ext;
  }
  if (path.empty()) {
    std::fprintf(stderr, "%s: not found in %s\n", name.c_str(), dir.c_str());
    return false;
  }
  return LoadWelded(path, mesh);
}

}  // namespace splinemesh
