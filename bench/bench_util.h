// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// What the benches share: argument lists and the shared meshes.
#ifndef SPLINEMESH_BENCH_BENCH_UTIL_H_
#define SPLINEMESH_BENCH_BENCH_UTIL_H_

#include <string>
#include <vector>

#include "splinemesh/splinemesh.h"

namespace splinemesh {

// printf of one number, as a string.
std::string Fmt(const char* format, double x);
// "a,b,c" -> {"a", "b", "c"}; "" -> {""}.
std::vector<std::string> SplitCommas(const std::string& s);
// "1,2,3" -> {1, 2, 3}; empty items are skipped.
std::vector<int> ParseList(const std::string& s);
std::vector<double> ParseDoubles(const std::string& s);
// The .obj, .ply and .stl files of `dir`, sorted; prints why when there
// are none.
std::vector<std::string> MeshFiles(const std::string& dir);
// Those whose names without extension are in `names` (all when empty);
// prints why when there are none.
std::vector<std::string> MeshFiles(const std::string& dir, const std::vector<std::string>& names);
// The welded mesh of file `path` (positions welded, unused vertices
// dropped, as every codec gets it); prints why not and returns false when
// it cannot be read.
bool LoadWelded(const std::string& path, Mesh* mesh);
// The welded mesh `name` (.obj, .ply or .stl) of `dir`; the same.
bool LoadNamedMesh(const std::string& dir, const std::string& name, Mesh* mesh);

}  // namespace splinemesh

#endif  // SPLINEMESH_BENCH_BENCH_UTIL_H_
