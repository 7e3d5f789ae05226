// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
#include "test_meshes.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <tuple>

#include "scale.h"

namespace splinemesh::test {

namespace {

constexpr float kPi = 3.14159265358979f;
constexpr uint32_t kInvalidId = 0xFFFFFFFFu;

void AddVertex(Mesh* m, float x, float y, float z) { m->positions.insert(m->positions.end(), {x, y, z}); }
void AddFace(Mesh* m, uint32_t a, uint32_t b, uint32_t c) { m->indices.insert(m->indices.end(), {a, b, c}); }

}  // namespace

Mesh UvSphere(int rings, int segments, float radius) {
  Mesh m;
  AddVertex(&m, 0, 0, radius);
  for (int r = 1; r < rings; ++r) {
    const float th = kPi * float(r) / float(rings);
    for (int s = 0; s < segments; ++s) {
      const float ph = 2 * kPi * float(s) / float(segments);
      AddVertex(&m, radius * std::sin(th) * std::cos(ph), radius * std::sin(th) * std::sin(ph), radius * std::cos(th));
    }
  }
  AddVertex(&m, 0, 0, -radius);
  const uint32_t south = m.num_vertices() - 1;
  auto ring = [&](int r, int s) { return uint32_t(1 + (r - 1) * segments + (s % segments)); };
  for (int s = 0; s < segments; ++s) AddFace(&m, 0, ring(1, s), ring(1, s + 1));
  for (int r = 1; r + 1 < rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      AddFace(&m, ring(r, s), ring(r + 1, s), ring(r + 1, s + 1));
      AddFace(&m, ring(r, s), ring(r + 1, s + 1), ring(r, s + 1));
    }
  }
  for (int s = 0; s < segments; ++s) AddFace(&m, ring(rings - 1, s), south, ring(rings - 1, s + 1));
  return m;
}

Mesh Icosphere(int subdivisions) {
  Mesh m;
  const float t = (1.0f + std::sqrt(5.0f)) / 2.0f;
  const float v[12][3] = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                          {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : v) AddVertex(&m, p[0], p[1], p[2]);
  const uint32_t f[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                             {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                             {3, 8, 9},  {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (auto& tri : f) AddFace(&m, tri[0], tri[1], tri[2]);
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> mid;
    auto midpoint = [&](uint32_t a, uint32_t b) {
      auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      const uint32_t id = m.num_vertices();
      AddVertex(&m, (m.positions[3 * a] + m.positions[3 * b]) / 2, (m.positions[3 * a + 1] + m.positions[3 * b + 1]) / 2,
                (m.positions[3 * a + 2] + m.positions[3 * b + 2]) / 2);
      mid[key] = id;
      return id;
    };
    std::vector<uint32_t> old = m.indices;
    m.indices.clear();
    for (size_t i = 0; i < old.size(); i += 3) {
      const uint32_t a = old[i], b = old[i + 1], c = old[i + 2];
      const uint32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
      AddFace(&m, a, ab, ca);
      AddFace(&m, b, bc, ab);
      AddFace(&m, c, ca, bc);
      AddFace(&m, ab, bc, ca);
    }
  }
  for (uint32_t i = 0; i < m.num_vertices(); ++i) {
    float* p = &m.positions[3 * i];
    const float n = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    for (int k = 0; k < 3; ++k) p[k] /= n;
  }
  return m;
}

Mesh Torus(int major, int minor, float r_major, float r_minor) {
  Mesh m;
  for (int i = 0; i < major; ++i) {
    const float u = 2 * kPi * float(i) / float(major);
    for (int j = 0; j < minor; ++j) {
      const float v = 2 * kPi * float(j) / float(minor);
      AddVertex(&m, (r_major + r_minor * std::cos(v)) * std::cos(u), (r_major + r_minor * std::cos(v)) * std::sin(u),
                r_minor * std::sin(v));
    }
  }
  auto id = [&](int i, int j) { return uint32_t((i % major) * minor + (j % minor)); };
  for (int i = 0; i < major; ++i) {
    for (int j = 0; j < minor; ++j) {
      AddFace(&m, id(i, j), id(i + 1, j), id(i + 1, j + 1));
      AddFace(&m, id(i, j), id(i + 1, j + 1), id(i, j + 1));
    }
  }
  return m;
}

Mesh HolePlate(int holes, int cells_per_hole) {
  // A grid of (2 * holes + 1) x 3 blocks of cells; every other block of the
  // middle row is a hole. A top and a bottom sheet joined by walls along
  // every boundary loop make a closed surface of genus `holes`.
  const int bw = cells_per_hole;
  const int nx = (2 * holes + 1) * bw, ny = 3 * bw;
  auto is_hole = [&](int cx, int cy) { return cy / bw == 1 && ((cx / bw) % 2) == 1; };
  Mesh sheet;
  std::vector<uint32_t> id((nx + 1) * (ny + 1), kInvalidId);
  auto vertex = [&](int x, int y) {
    uint32_t& v = id[y * (nx + 1) + x];
    if (v == kInvalidId) {
      v = sheet.num_vertices();
      AddVertex(&sheet, float(x) / float(bw), float(y) / float(bw), 0.2f);
    }
    return v;
  };
  for (int cy = 0; cy < ny; ++cy) {
    for (int cx = 0; cx < nx; ++cx) {
      if (is_hole(cx, cy)) continue;
      const uint32_t a = vertex(cx, cy), b = vertex(cx + 1, cy), c = vertex(cx + 1, cy + 1), d = vertex(cx, cy + 1);
      AddFace(&sheet, a, b, c);
      AddFace(&sheet, a, c, d);
    }
  }
  const uint32_t n = sheet.num_vertices();
  Mesh m = sheet;
  for (uint32_t v = 0; v < n; ++v) AddVertex(&m, sheet.positions[3 * v], sheet.positions[3 * v + 1], -0.2f);
  for (size_t f = 0; f < sheet.indices.size(); f += 3) {
    AddFace(&m, n + sheet.indices[f], n + sheet.indices[f + 2], n + sheet.indices[f + 1]);
  }
  // Walls along the sheet's boundary half-edges (those without a reverse).
  std::map<std::pair<uint32_t, uint32_t>, int> half_edges;
  for (size_t f = 0; f < sheet.indices.size(); f += 3) {
    for (int k = 0; k < 3; ++k) half_edges[{sheet.indices[f + k], sheet.indices[f + (k + 1) % 3]}]++;
  }
  for (const auto& [e, count] : half_edges) {
    if (half_edges.count({e.second, e.first})) continue;
    const uint32_t a = e.first, b = e.second;
    AddFace(&m, b, a, n + a);
    AddFace(&m, b, n + a, n + b);
  }
  return m;
}

Mesh SharedRimPillow(int n) {
  // Two grids sharing their boundary vertices: closed, genus 0, and the
  // diagonals of two corner cells join two rim vertices in both sheets, so
  // those vertex pairs carry two distinct edges each.
  Mesh m;
  std::vector<uint32_t> top((n + 1) * (n + 1)), bottom((n + 1) * (n + 1));
  for (int y = 0; y <= n; ++y) {
    for (int x = 0; x <= n; ++x) {
      const int i = y * (n + 1) + x;
      const bool rim = x == 0 || y == 0 || x == n || y == n;
      top[i] = m.num_vertices();
      AddVertex(&m, float(x), float(y), rim ? 0.0f : 0.5f);
      if (rim) {
        bottom[i] = top[i];
      } else {
        bottom[i] = m.num_vertices();
        AddVertex(&m, float(x), float(y), -0.5f);
      }
    }
  }
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      const int a = y * (n + 1) + x, b = a + 1, c = a + n + 2, d = a + n + 1;
      AddFace(&m, top[a], top[b], top[c]);
      AddFace(&m, top[a], top[c], top[d]);
      AddFace(&m, bottom[a], bottom[c], bottom[b]);
      AddFace(&m, bottom[a], bottom[d], bottom[c]);
    }
  }
  return m;
}

Mesh Disc(int rings, int segments) {
  Mesh m;
  AddVertex(&m, 0, 0, 0);
  for (int r = 1; r <= rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      const float ph = 2 * kPi * float(s) / float(segments);
      const float rad = float(r) / float(rings);
      AddVertex(&m, rad * std::cos(ph), rad * std::sin(ph), 0.1f * rad * rad);
    }
  }
  auto ring = [&](int r, int s) { return uint32_t(1 + (r - 1) * segments + (s % segments)); };
  for (int s = 0; s < segments; ++s) AddFace(&m, 0, ring(1, s), ring(1, s + 1));
  for (int r = 1; r < rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      AddFace(&m, ring(r, s), ring(r + 1, s), ring(r + 1, s + 1));
      AddFace(&m, ring(r, s), ring(r + 1, s + 1), ring(r, s + 1));
    }
  }
  return m;
}

Mesh Grid(int nx, int ny) {
  Mesh m;
  for (int y = 0; y <= ny; ++y)
    for (int x = 0; x <= nx; ++x) AddVertex(&m, float(x), float(y), 0.05f * float((x * 7 + y * 3) % 5));
  for (int y = 0; y < ny; ++y) {
    for (int x = 0; x < nx; ++x) {
      const uint32_t a = uint32_t(y * (nx + 1) + x), b = a + 1, c = a + uint32_t(nx) + 2, d = a + uint32_t(nx) + 1;
      AddFace(&m, a, b, c);
      AddFace(&m, a, c, d);
    }
  }
  return m;
}

Mesh Concat(const std::vector<Mesh>& parts, float spacing) {
  Mesh m;
  for (size_t p = 0; p < parts.size(); ++p) {
    const uint32_t base = m.num_vertices();
    for (uint32_t v = 0; v < parts[p].num_vertices(); ++v) {
      AddVertex(&m, parts[p].positions[3 * v] + spacing * float(p), parts[p].positions[3 * v + 1],
                parts[p].positions[3 * v + 2]);
    }
    for (uint32_t i : parts[p].indices) m.indices.push_back(base + i);
  }
  return m;
}

Mesh FinEdge(int fins) {
  Mesh m;
  AddVertex(&m, 0, 0, 0);
  AddVertex(&m, 0, 0, 1);
  for (int i = 0; i < fins; ++i) {
    const float ph = 2 * kPi * float(i) / float(fins);
    AddVertex(&m, std::cos(ph), std::sin(ph), 0.5f);
    // Alternate orientations so that some pairs are consistent and some not.
    if (i % 2 == 0) AddFace(&m, 0, 1, uint32_t(2 + i));
    else AddFace(&m, 1, 0, uint32_t(2 + i));
  }
  return m;
}

Mesh Bowtie() {
  Mesh m;
  AddVertex(&m, 0, 0, 0);
  for (int side = 0; side < 2; ++side) {
    const float s = side == 0 ? 1.0f : -1.0f;
    const uint32_t base = m.num_vertices();
    for (int i = 0; i < 5; ++i) {
      const float ph = 2 * kPi * float(i) / 5.0f;
      AddVertex(&m, s, 0.5f * std::cos(ph), 0.5f * std::sin(ph));
    }
    for (int i = 0; i < 5; ++i) {
      if (side == 0) AddFace(&m, 0, base + uint32_t(i), base + uint32_t((i + 1) % 5));
      else AddFace(&m, 0, base + uint32_t((i + 1) % 5), base + uint32_t(i));
    }
  }
  return m;
}

Mesh WithDegenerateFaces() {
  Mesh m = Icosphere(1);
  AddFace(&m, 0, 0, 1);
  AddFace(&m, 2, 3, 3);
  AddFace(&m, 4, 4, 4);
  const uint32_t lonely = m.num_vertices();
  AddVertex(&m, 5, 5, 5);
  AddFace(&m, lonely, 1, lonely);  // its only face is degenerate
  return m;
}

Mesh WithDuplicateFaces() {
  Mesh m = Icosphere(1);
  AddFace(&m, m.indices[0], m.indices[1], m.indices[2]);  // same face again
  AddFace(&m, m.indices[5], m.indices[4], m.indices[3]);  // reversed copy
  AddFace(&m, m.indices[0], m.indices[1], m.indices[2]);  // third copy
  return m;
}

Mesh WithIsolatedVertices() {
  Mesh m = Torus(12, 8);
  AddVertex(&m, 3, 3, 3);
  AddVertex(&m, -3, 3, 3);
  // An isolated vertex at the same position as a used one (welds onto it).
  AddVertex(&m, m.positions[0], m.positions[1], m.positions[2]);
  return m;
}

Mesh WithFlippedFace() {
  Mesh m = Icosphere(2);
  std::swap(m.indices[31], m.indices[32]);
  return m;
}

Mesh Mobius(int segments) {
  Mesh m;
  for (int i = 0; i < segments; ++i) {
    const float u = 2 * kPi * float(i) / float(segments);
    for (int j = 0; j < 2; ++j) {
      const float w = j == 0 ? -0.3f : 0.3f;
      AddVertex(&m, (1 + w * std::cos(u / 2)) * std::cos(u), (1 + w * std::cos(u / 2)) * std::sin(u),
                w * std::sin(u / 2));
    }
  }
  for (int i = 0; i < segments; ++i) {
    const uint32_t a = uint32_t(2 * i), b = a + 1;
    uint32_t c, d;
    if (i + 1 < segments) {
      c = a + 2;
      d = a + 3;
    } else {
      c = 1;  // the twist: the strip closes with its sides swapped
      d = 0;
    }
    AddFace(&m, a, c, d);
    AddFace(&m, a, d, b);
  }
  return m;
}

Mesh SplitSeams() {
  // A UV sphere with the meridian s = 0 duplicated, as a UV seam would.
  const int rings = 8, segments = 12;
  Mesh m = UvSphere(rings, segments);
  const uint32_t n = m.num_vertices();
  std::vector<uint32_t> dup(n, kInvalidId);
  for (int r = 1; r < rings; ++r) {
    const uint32_t v = uint32_t(1 + (r - 1) * segments);
    dup[v] = m.num_vertices();
    AddVertex(&m, m.positions[3 * v], m.positions[3 * v + 1], m.positions[3 * v + 2]);
  }
  // Faces on the last segment column use the duplicates.
  for (size_t f = 0; f < m.indices.size(); f += 3) {
    bool last_column = false;
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = m.indices[f + k];
      if (v >= 1 && v < n - 1 && (v - 1) % segments == uint32_t(segments - 1)) last_column = true;
    }
    if (!last_column) continue;
    for (int k = 0; k < 3; ++k) {
      uint32_t& v = m.indices[f + k];
      if (v < n && dup[v] != kInvalidId) v = dup[v];
    }
  }
  return m;
}

Mesh SingleTriangle() {
  Mesh m;
  AddVertex(&m, 0, 0, 0);
  AddVertex(&m, 1, 0, 0);
  AddVertex(&m, 0, 1, 0);
  AddFace(&m, 0, 1, 2);
  return m;
}

Mesh Tetrahedron() {
  Mesh m;
  AddVertex(&m, 1, 1, 1);
  AddVertex(&m, -1, -1, 1);
  AddVertex(&m, -1, 1, -1);
  AddVertex(&m, 1, -1, -1);
  AddFace(&m, 0, 1, 2);
  AddFace(&m, 0, 3, 1);
  AddFace(&m, 0, 2, 3);
  AddFace(&m, 1, 3, 2);
  return m;
}

Mesh Pillow() {
  Mesh m = SingleTriangle();
  AddFace(&m, 0, 2, 1);
  return m;
}

std::vector<std::pair<std::string, Mesh>> AllGeneratedMeshes() {
  std::vector<std::pair<std::string, Mesh>> all;
  all.emplace_back("uv_sphere", UvSphere(16, 24));
  all.emplace_back("icosphere", Icosphere(3));
  all.emplace_back("torus", Torus(32, 16));
  all.emplace_back("genus3", HolePlate(3));
  all.emplace_back("disc", Disc(8, 20));
  all.emplace_back("multi_edge", SharedRimPillow(4));
  all.emplace_back("grid", Grid(20, 13));
  all.emplace_back("components", Concat({Icosphere(2), Torus(16, 8), Disc(4, 10), SingleTriangle()}));
  all.emplace_back("fin_edge3", FinEdge(3));
  all.emplace_back("fin_edge6", FinEdge(6));
  all.emplace_back("bowtie", Bowtie());
  all.emplace_back("degenerate", WithDegenerateFaces());
  all.emplace_back("duplicates", WithDuplicateFaces());
  all.emplace_back("isolated", WithIsolatedVertices());
  all.emplace_back("flipped_face", WithFlippedFace());
  all.emplace_back("mobius", Mobius(24));
  all.emplace_back("seams", SplitSeams());
  all.emplace_back("single_triangle", SingleTriangle());
  all.emplace_back("tetrahedron", Tetrahedron());
  all.emplace_back("pillow", Pillow());
  Mesh empty;
  all.emplace_back("empty", empty);
  Mesh points;
  AddVertex(&points, 1, 2, 3);
  AddVertex(&points, 4, 5, 6);
  all.emplace_back("points_only", points);
  return all;
}

namespace {
std::array<uint32_t, 3> Normalize(uint32_t a, uint32_t b, uint32_t c) {
  // Rotate so the smallest id comes first; orientation is kept.
  if (b < a && b <= c) return {b, c, a};
  if (c < a && c < b) return {c, a, b};
  return {a, b, c};
}
}  // namespace

std::string CompareConnectivity(const Mesh& input, const Mesh& decoded, const std::vector<uint32_t>& vertex_map,
                                const std::vector<uint32_t>& face_map) {
  if (decoded.num_vertices() != input.num_vertices()) {
    return "vertex count " + std::to_string(decoded.num_vertices()) + " != " + std::to_string(input.num_vertices());
  }
  if (decoded.num_faces() != input.num_faces()) {
    return "face count " + std::to_string(decoded.num_faces()) + " != " + std::to_string(input.num_faces());
  }
  if (vertex_map.size() != input.num_vertices() || face_map.size() != input.num_faces()) return "bad map sizes";
  std::vector<bool> seen_v(input.num_vertices(), false), seen_f(input.num_faces(), false);
  for (uint32_t v : vertex_map) {
    if (v >= input.num_vertices() || seen_v[v]) return "vertex_map is not a permutation";
    seen_v[v] = true;
  }
  for (uint32_t f : face_map) {
    if (f >= input.num_faces() || seen_f[f]) return "face_map is not a permutation";
    seen_f[f] = true;
  }
  for (uint32_t j = 0; j < decoded.num_faces(); ++j) {
    const uint32_t f = face_map[j];
    auto got = Normalize(vertex_map[decoded.indices[3 * j]], vertex_map[decoded.indices[3 * j + 1]],
                         vertex_map[decoded.indices[3 * j + 2]]);
    auto want = Normalize(input.indices[3 * f], input.indices[3 * f + 1], input.indices[3 * f + 2]);
    if (got != want) {
      return "decoded face " + std::to_string(j) + " (" + std::to_string(got[0]) + "," + std::to_string(got[1]) + "," +
             std::to_string(got[2]) + ") != input face " + std::to_string(f) + " (" + std::to_string(want[0]) + "," +
             std::to_string(want[1]) + "," + std::to_string(want[2]) + ")";
    }
  }
  return "";
}

bool SameTriangleSet(const Mesh& input, const Mesh& decoded, const std::vector<uint32_t>& vertex_map) {
  if (input.num_faces() != decoded.num_faces() || vertex_map.size() != decoded.num_vertices()) return false;
  std::vector<std::array<uint32_t, 3>> a, b;
  for (uint32_t f = 0; f < input.num_faces(); ++f)
    a.push_back(Normalize(input.indices[3 * f], input.indices[3 * f + 1], input.indices[3 * f + 2]));
  for (uint32_t f = 0; f < decoded.num_faces(); ++f) {
    const uint32_t* t = &decoded.indices[3 * f];
    if (t[0] >= vertex_map.size() || t[1] >= vertex_map.size() || t[2] >= vertex_map.size()) return false;
    b.push_back(Normalize(vertex_map[t[0]], vertex_map[t[1]], vertex_map[t[2]]));
  }
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  return a == b;
}

std::string CrackedVertex(const Mesh& input, const std::vector<float>& decoded, const std::vector<uint32_t>& vertex_map) {
  std::map<std::array<float, 3>, std::array<float, 3>> seen;
  for (size_t v = 0; v < vertex_map.size(); ++v) {
    const uint32_t s = vertex_map[v];
    const std::array<float, 3> key = {input.positions[3 * s], input.positions[3 * s + 1], input.positions[3 * s + 2]};
    const std::array<float, 3> got = {decoded[3 * v], decoded[3 * v + 1], decoded[3 * v + 2]};
    auto [it, inserted] = seen.emplace(key, got);
    if (!inserted && it->second != got) return "vertex " + std::to_string(v) + " cracks away from its twin";
  }
  return "";
}

double Diagonal(const Mesh& mesh) { return ScaleOf(mesh).diagonal; }

}  // namespace splinemesh::test
