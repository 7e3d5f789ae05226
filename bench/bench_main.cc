// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// splinemesh_bench: size and speed of the `tg` mode next to Draco (libdraco,
// edgebreaker, -cl 10) on every mesh of a directory.
//
//   splinemesh_bench tg [--meshes DIR] [--qp 8,10,12,14] [--repeat N] [--json FILE]
//
// Both codecs get the same input: positions welded (bitwise-equal positions
// become one vertex) and vertices no face uses removed, since Draco drops
// them. Times are the best of N in-process runs.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "draco_baseline.h"
#include "mesh_io.h"
#include "splinemesh/splinemesh.h"

namespace splinemesh {
namespace {

Mesh Prepare(const MeshData& in) {
  std::map<std::array<float, 3>, uint32_t> ids;
  Mesh m;
  std::vector<uint32_t> remap(in.num_vertices(), UINT32_MAX);
  for (uint32_t i : in.indices) {
    if (remap[i] != UINT32_MAX) continue;
    std::array<float, 3> p = {in.positions[3 * i], in.positions[3 * i + 1], in.positions[3 * i + 2]};
    auto [it, inserted] = ids.emplace(p, m.num_vertices());
    if (inserted) m.positions.insert(m.positions.end(), p.begin(), p.end());
    remap[i] = it->second;
  }
  for (uint32_t i : in.indices) m.indices.push_back(remap[i]);
  return m;
}

double BestMs(int repeat, const std::function<void()>& f) {
  double best = 1e30;
  for (int r = 0; r < repeat; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    const auto t1 = std::chrono::steady_clock::now();
    best = std::min(best, std::chrono::duration<double, std::milli>(t1 - t0).count());
  }
  return best;
}

std::vector<int> ParseList(const std::string& s) {
  std::vector<int> out;
  size_t start = 0;
  while (start < s.size()) {
    size_t comma = s.find(',', start);
    out.push_back(std::stoi(s.substr(start, comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

int RunTg(int argc, char** argv) {
  std::string dir = "../shared/meshes";
  std::vector<int> qps = {8, 10, 12, 14};
  int repeat = 3;
  std::string json_path;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--meshes" && i + 1 < argc) dir = argv[++i];
    else if (a == "--qp" && i + 1 < argc) qps = ParseList(argv[++i]);
    else if (a == "--repeat" && i + 1 < argc) repeat = std::max(1, std::stoi(argv[++i]));
    else if (a == "--json" && i + 1 < argc) json_path = argv[++i];
    else {
      std::fprintf(stderr, "unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    const std::string ext = LowercaseExtension(e.path().string());
    if (ext == ".obj" || ext == ".ply" || ext == ".stl") files.push_back(e.path().string());
  }
  if (ec || files.empty()) {
    std::fprintf(stderr, "no meshes in %s\n", dir.c_str());
    return 1;
  }
  std::sort(files.begin(), files.end());
  std::string json = "[\n";
  std::printf("| mesh | V | conn bpv (ours) | conn bpv (draco qp1) |");
  for (int q : qps) std::printf(" qp%d ours B | qp%d draco B | ratio |", q, q);
  std::printf(" enc ms ours/draco (qp12) | dec ms ours/draco (qp12) |\n|---|---|---|---|");
  for (size_t i = 0; i < qps.size(); ++i) std::printf("---|---|---|");
  std::printf("---|---|\n");
  bool all_smaller = true;
  for (const std::string& path : files) {
    auto data = ReadMeshFile(path);
    if (!data.ok()) {
      std::fprintf(stderr, "%s: %s\n", path.c_str(), data.status().ToString().c_str());
      return 1;
    }
    const Mesh mesh = Prepare(*data);
    const double nv = mesh.num_vertices();
    const std::string name = std::filesystem::path(path).stem().string();
    EncodeOptions o1;
    o1.position_bits = 1;
    auto e1 = Encode(mesh, o1);
    if (!e1.ok()) {
      std::fprintf(stderr, "%s: %s\n", name.c_str(), e1.status().ToString().c_str());
      return 1;
    }
    size_t conn = 0;
    for (const auto& s : e1->stats.sections) {
      if (s.name == "connectivity" || s.name == "topology") conn += s.bytes;
    }
    const auto d1 = DracoEncode(mesh, 10, 1);
    std::printf("| %s | %u | %.3f | %.3f |", name.c_str(), mesh.num_vertices(), 8.0 * conn / nv, 8.0 * d1.size() / nv);
    json += "  {\"mesh\": \"" + name + "\", \"vertices\": " + std::to_string(mesh.num_vertices()) +
            ", \"connectivity_bpv\": " + std::to_string(8.0 * conn / nv) +
            ", \"draco_qp1_bpv\": " + std::to_string(8.0 * d1.size() / nv) + ", \"qp\": [";
    double enc_ours = 0, enc_draco = 0, dec_ours = 0, dec_draco = 0;
    for (size_t qi = 0; qi < qps.size(); ++qi) {
      const int q = qps[qi];
      EncodeOptions o;
      o.position_bits = q;
      Result<EncodedMesh> ours = Status(StatusCode::kInternal, "not run");
      const double te = BestMs(repeat, [&] { ours = Encode(mesh, o); });
      if (!ours.ok()) {
        std::fprintf(stderr, "%s: %s\n", name.c_str(), ours.status().ToString().c_str());
        return 1;
      }
      const double td = BestMs(repeat, [&] { (void)Decode(ours->bytes.data(), ours->bytes.size()); });
      std::vector<uint8_t> dr;
      const double tde = BestMs(repeat, [&] { dr = DracoEncode(mesh, 10, q); });
      Mesh dm;
      const double tdd = BestMs(repeat, [&] { DracoDecode(dr, &dm); });
      if (q == 12) {
        enc_ours = te;
        enc_draco = tde;
        dec_ours = td;
        dec_draco = tdd;
      }
      const double ratio = double(ours->bytes.size()) / double(dr.size());
      all_smaller &= ours->bytes.size() < dr.size();
      std::printf(" %zu | %zu | %.3f |", ours->bytes.size(), dr.size(), ratio);
      json += std::string(qi ? ", " : "") + "{\"qp\": " + std::to_string(q) +
              ", \"ours_bytes\": " + std::to_string(ours->bytes.size()) +
              ", \"draco_bytes\": " + std::to_string(dr.size()) + ", \"ours_encode_ms\": " + std::to_string(te) +
              ", \"ours_decode_ms\": " + std::to_string(td) + ", \"draco_encode_ms\": " + std::to_string(tde) +
              ", \"draco_decode_ms\": " + std::to_string(tdd) + "}";
    }
    std::printf(" %.1f / %.1f | %.1f / %.1f |\n", enc_ours, enc_draco, dec_ours, dec_draco);
    json += "]},\n";
    std::fflush(stdout);
  }
  if (json.size() > 2) json.erase(json.size() - 2, 1);
  json += "]\n";
  if (!json_path.empty()) {
    std::ofstream(json_path) << json;
  }
  std::printf("\nsmaller than Draco everywhere: %s\n", all_smaller ? "yes" : "no");
  return 0;
}

}  // namespace
}  // namespace splinemesh

int main(int argc, char** argv) {
  if (argc >= 2 && std::strcmp(argv[1], "tg") == 0) return splinemesh::RunTg(argc - 2, argv + 2);
  std::fprintf(stderr,
               "usage: splinemesh_bench tg [--meshes DIR] [--qp 8,10,12,14] [--repeat N] [--json FILE]\n");
  return 2;
}
