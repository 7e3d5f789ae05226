// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Writes the project's own sample meshes (samples/ holds nothing else):
//   torus_knot.obj  a (2,3) torus-knot tube with a bumpy surface and texture
//                   coordinates, so that the UV seams split vertices.
// Usage: make_samples OUTPUT_DIR
#include <cmath>
#include <cstdio>
#include <string>

#include "mesh_io.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_samples OUTPUT_DIR\n");
    return 2;
  }
  const double kPi = 3.14159265358979323846;
  const int along = 360, around = 24;
  splinemesh::MeshData m;
  auto curve = [&](double t, double* p) {
    p[0] = (2 + std::cos(3 * t)) * std::cos(2 * t);
    p[1] = (2 + std::cos(3 * t)) * std::sin(2 * t);
    p[2] = -std::sin(3 * t);
  };
  // Vertices on an (along + 1) x (around + 1) grid: the last row and column
  // repeat the first positions with other texture coordinates.
  double up[3] = {0, 0, 1};
  for (int i = 0; i <= along; ++i) {
    const double t = 2 * kPi * (i % along) / along;
    double c[3], n[3], d[3];
    curve(t, c);
    curve(t + 1e-4, n);
    for (int k = 0; k < 3; ++k) d[k] = n[k] - c[k];
    const double dl = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    for (double& x : d) x /= dl;
    // Frame: b = d x up, n = b x d.
    double b[3] = {d[1] * up[2] - d[2] * up[1], d[2] * up[0] - d[0] * up[2], d[0] * up[1] - d[1] * up[0]};
    const double bl = std::sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
    for (double& x : b) x /= bl;
    double nn[3] = {b[1] * d[2] - b[2] * d[1], b[2] * d[0] - b[0] * d[2], b[0] * d[1] - b[1] * d[0]};
    for (int j = 0; j <= around; ++j) {
      const double a = 2 * kPi * (j % around) / around;
      const double r = 0.45 + 0.04 * std::sin(5 * t) * std::cos(3 * a) + 0.015 * std::sin(40 * t + 2 * a);
      for (int k = 0; k < 3; ++k) m.positions.push_back(float(c[k] + r * (std::cos(a) * nn[k] + std::sin(a) * b[k])));
      m.texcoords.push_back(float(i) / along);
      m.texcoords.push_back(float(j) / around);
    }
  }
  auto id = [&](int i, int j) { return uint32_t(i * (around + 1) + j); };
  for (int i = 0; i < along; ++i) {
    for (int j = 0; j < around; ++j) {
      m.indices.insert(m.indices.end(), {id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.indices.insert(m.indices.end(), {id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  }
  const std::string path = std::string(argv[1]) + "/torus_knot.obj";
  const splinemesh::Status s = splinemesh::WriteMeshFile(path, m);
  if (!s.ok()) {
    std::fprintf(stderr, "make_samples: %s\n", s.ToString().c_str());
    return 1;
  }
  std::printf("wrote %s: %u vertices, %u faces\n", path.c_str(), m.num_vertices(), m.num_faces());
  return 0;
}
