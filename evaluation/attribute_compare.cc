// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
#include "attribute_compare.h"

#include <draco/compression/encode.h>
#include <draco/mesh/mesh.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <sstream>
#include <unordered_map>

#include "baselines.h"
#include "scale.h"
#include "splinemesh/splinemesh.h"

namespace splinemesh {

AttributeErrors MeasureAttributes(const MeshData& ref, const MeshData& test, const std::vector<uint32_t>* map) {
  AttributeErrors e;
  const bool normals = !ref.normals.empty() && !test.normals.empty();
  const bool uvs = !ref.texcoords.empty() && !test.texcoords.empty();
  const bool colors = !ref.colors.empty() && !test.colors.empty();
  if ((!normals && !uvs && !colors) || ref.num_vertices() == 0 || test.num_vertices() == 0) return e;
  Mesh rm;
  rm.positions = ref.positions;
  const double diag = ScaleOf(rm).diagonal;
  if (!(diag > 0)) return e;
  // A hash grid of the reference positions.
  const double cell = diag / 256;
  auto key = [&](double x, double y, double z) {
    const int64_t i = int64_t(std::floor(x / cell)), j = int64_t(std::floor(y / cell)), k = int64_t(std::floor(z / cell));
    return (uint64_t(i) * 73856093u) ^ (uint64_t(j) * 19349663u) ^ (uint64_t(k) * 83492791u);
  };
  std::unordered_map<uint64_t, std::vector<uint32_t>> grid;
  for (uint32_t v = 0; v < ref.num_vertices(); ++v) {
    const float* p = &ref.positions[3 * size_t(v)];
    grid[key(p[0], p[1], p[2])].push_back(v);
  }
  double uv_range = 0;
  if (uvs) {
    for (int k = 0; k < 2; ++k) {
      double lo = 1e300, hi = -1e300;
      for (size_t v = 0; v < ref.texcoords.size() / 2; ++v) {
        lo = std::min(lo, double(ref.texcoords[2 * v + k]));
        hi = std::max(hi, double(ref.texcoords[2 * v + k]));
      }
      uv_range = std::max(uv_range, hi - lo);
    }
    if (!(uv_range > 0)) uv_range = 1;
  }
  double n_sum = 0, uv_sum = 0;
  size_t matched = 0;
  e.normal_max = normals ? 0 : -1;
  e.uv_max = uvs ? 0 : -1;
  e.color_max = colors ? 0 : -1;
  std::vector<std::pair<double, uint32_t>> near;
  for (uint32_t v = 0; v < test.num_vertices(); ++v) {
    const float* p = &test.positions[3 * size_t(v)];
    near.clear();
    double best = 1e300;
    if (map != nullptr) {
      if (v < map->size() && (*map)[v] < ref.num_vertices()) near.emplace_back(0.0, (*map)[v]);
      best = 0;
    }
    for (int dx = -1; dx <= 1 && map == nullptr; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dz = -1; dz <= 1; ++dz) {
          auto it = grid.find(key(p[0] + dx * cell, p[1] + dy * cell, p[2] + dz * cell));
          if (it == grid.end()) continue;
          for (uint32_t r : it->second) {
            const float* q = &ref.positions[3 * size_t(r)];
            const double d = std::sqrt(double(p[0] - q[0]) * (p[0] - q[0]) + double(p[1] - q[1]) * (p[1] - q[1]) +
                                       double(p[2] - q[2]) * (p[2] - q[2]));
            near.emplace_back(d, r);
            best = std::min(best, d);
          }
        }
      }
    }
    if (near.empty()) continue;
    double n_err = 1e300, uv_err = 1e300, c_err = 1e300;
    for (const auto& [d, r] : near) {
      if (d > best + 1e-6 * diag) continue;
      if (normals) {
        const float* a = &ref.normals[3 * size_t(r)];
        const float* b = &test.normals[3 * size_t(v)];
        const double dot = double(a[0]) * b[0] + double(a[1]) * b[1] + double(a[2]) * b[2];
        const double la = std::sqrt(double(a[0]) * a[0] + double(a[1]) * a[1] + double(a[2]) * a[2]);
        const double lb = std::sqrt(double(b[0]) * b[0] + double(b[1]) * b[1] + double(b[2]) * b[2]);
        const double c = la > 0 && lb > 0 ? dot / (la * lb) : 1.0;  // a zero normal has no direction to miss
        n_err = std::min(n_err, std::acos(std::clamp(c, -1.0, 1.0)) * 180 / 3.14159265358979323846);
      }
      if (uvs) {
        const double du = std::abs(double(ref.texcoords[2 * size_t(r)]) - test.texcoords[2 * size_t(v)]);
        const double dv = std::abs(double(ref.texcoords[2 * size_t(r) + 1]) - test.texcoords[2 * size_t(v) + 1]);
        uv_err = std::min(uv_err, std::max(du, dv) / uv_range);
      }
      if (colors) {
        double d = 0;
        for (int k = 0; k < 4; ++k) {
          d = std::max(d, std::abs(double(ref.colors[4 * size_t(r) + k]) - test.colors[4 * size_t(v) + k]));
        }
        c_err = std::min(c_err, d);
      }
    }
    ++matched;
    if (normals) {
      e.normal_max = std::max(e.normal_max, n_err);
      n_sum += n_err;
    }
    if (uvs) {
      e.uv_max = std::max(e.uv_max, uv_err);
      uv_sum += uv_err;
    }
    if (colors) e.color_max = std::max(e.color_max, c_err);
  }
  if (matched == 0) return AttributeErrors();
  if (normals) e.normal_mean = n_sum / double(matched);
  if (uvs) e.uv_mean = uv_sum / double(matched);
  return e;
}

namespace {

constexpr int kQn = 10, kQt = 12, kQc = 8;  // gltf-transform draco's defaults

// The input as a mesh with its attributes (kinds normal, texcoord, color).
Mesh WithAttributes(const MeshData& d) {
  Mesh m;
  m.positions = d.positions;
  m.indices = d.indices;
  const uint32_t n = d.num_vertices();
  if (d.normals.size() == size_t(n) * 3) {
    m.attributes.push_back({AttributeKind::kNormal, ComponentType::kFloat, false, 3, kQn, {}});
    m.attributes.back().values.assign(d.normals.begin(), d.normals.end());
  }
  if (d.texcoords.size() == size_t(n) * 2) {
    m.attributes.push_back({AttributeKind::kTexcoord, ComponentType::kFloat, false, 2, kQt, {}});
    m.attributes.back().values.assign(d.texcoords.begin(), d.texcoords.end());
  }
  if (d.colors.size() == size_t(n) * 4) {
    m.attributes.push_back({AttributeKind::kColor, ComponentType::kFloat, false, 4, kQc, {}});
    m.attributes.back().values.assign(d.colors.begin(), d.colors.end());
  }
  return m;
}

MeshData ToMeshData(const Mesh& m) {
  MeshData d;
  d.positions = m.positions;
  d.indices = m.indices;
  for (const MeshAttribute& a : m.attributes) {
    std::vector<float>* out = a.kind == AttributeKind::kNormal     ? &d.normals
                              : a.kind == AttributeKind::kTexcoord ? &d.texcoords
                              : a.kind == AttributeKind::kColor    ? &d.colors
                                                                   : nullptr;
    if (out != nullptr && out->empty()) out->assign(a.values.begin(), a.values.end());
  }
  return d;
}

draco::GeometryAttribute::Type DracoType(AttributeKind k) {
  return k == AttributeKind::kNormal     ? draco::GeometryAttribute::NORMAL
         : k == AttributeKind::kTexcoord ? draco::GeometryAttribute::TEX_COORD
                                         : draco::GeometryAttribute::COLOR;
}

// libdraco as draco_encoder -cl 7 -qp qp -qn 10 -qt 12 -qc 8, with the
// attributes of `m` but `skip` (an index into m.attributes, or -1).
std::vector<uint8_t> DracoWith(const Mesh& m, int qp, int skip) {
  draco::Mesh dm;
  dm.set_num_points(m.num_vertices());
  draco::GeometryAttribute ga;
  ga.Init(draco::GeometryAttribute::POSITION, nullptr, 3, draco::DT_FLOAT32, false, sizeof(float) * 3, 0);
  const int pa = dm.AddAttribute(ga, true, m.num_vertices());
  for (uint32_t v = 0; v < m.num_vertices(); ++v) {
    dm.attribute(pa)->SetAttributeValue(draco::AttributeValueIndex(v), &m.positions[3 * size_t(v)]);
  }
  for (size_t k = 0; k < m.attributes.size(); ++k) {
    if (int(k) == skip) continue;
    const MeshAttribute& a = m.attributes[k];
    draco::GeometryAttribute g;
    g.Init(DracoType(a.kind), nullptr, uint8_t(a.components), draco::DT_FLOAT32, false,
           int64_t(sizeof(float)) * a.components, 0);
    const int id = dm.AddAttribute(g, true, m.num_vertices());
    std::vector<float> value(size_t(a.components));
    for (uint32_t v = 0; v < m.num_vertices(); ++v) {
      for (int c = 0; c < a.components; ++c) value[size_t(c)] = float(a.values[size_t(v) * a.components + c]);
      dm.attribute(id)->SetAttributeValue(draco::AttributeValueIndex(v), value.data());
    }
  }
  for (uint32_t f = 0; f < m.num_faces(); ++f) {
    draco::Mesh::Face face;
    for (int k = 0; k < 3; ++k) face[k] = draco::PointIndex(m.indices[3 * size_t(f) + k]);
    dm.AddFace(face);
  }
  draco::Encoder enc;
  enc.SetSpeedOptions(3, 3);  // -cl 7
  enc.SetAttributeQuantization(draco::GeometryAttribute::POSITION, qp);
  enc.SetAttributeQuantization(draco::GeometryAttribute::NORMAL, kQn);
  enc.SetAttributeQuantization(draco::GeometryAttribute::TEX_COORD, kQt);
  enc.SetAttributeQuantization(draco::GeometryAttribute::COLOR, kQc);
  enc.SetEncodingMethod(draco::MESH_EDGEBREAKER_ENCODING);
  draco::EncoderBuffer buf;
  if (!enc.EncodeMeshToBuffer(dm, &buf).ok()) return {};
  return std::vector<uint8_t>(buf.data(), buf.data() + buf.size());
}

std::string Fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), f, v);
  return buf;
}

}  // namespace

std::vector<AttributeRun> CompareAttributes(const MeshData& data, int qp) {
  const Mesh m = WithAttributes(data);
  std::vector<AttributeRun> runs;
  if (m.attributes.empty() || m.num_faces() == 0) return runs;
  const std::string bits = " qn " + std::to_string(kQn) + " qt " + std::to_string(kQt) + " qc " + std::to_string(kQc);
  for (int mode = 0; mode < 2; ++mode) {
    AttributeRun run;
    run.codec = mode ? "splinemesh bspline" : "splinemesh tg";
    run.parameter = (mode ? std::string("defaults") : "qp " + std::to_string(qp)) + bits;
    EncodeOptions o;
    o.mode = mode ? GeometryMode::kBspline : GeometryMode::kTg;
    o.position_bits = qp;
    auto enc = Encode(m, o);
    if (!enc.ok()) {
      run.note = enc.status().ToString();
      runs.push_back(run);
      continue;
    }
    auto dec = Decode(enc->bytes.data(), enc->bytes.size());
    if (!dec.ok()) {
      run.note = dec.status().ToString();
      runs.push_back(run);
      continue;
    }
    run.bytes = enc->bytes.size();
    for (const AttributeStats& a : enc->stats.attributes) run.parts.push_back({AttributeKindName(a.kind), a.bytes, a.predictor});
    run.errors = MeasureAttributes(data, ToMeshData(*dec), &enc->vertex_map);
    runs.push_back(run);
  }
  AttributeRun d;
  d.codec = "draco";
  d.parameter = "-cl 7 -qp " + std::to_string(qp) + bits;
  const std::vector<uint8_t> all = DracoWith(m, qp, -1);
  MeshData dd;
  if (all.empty() || !DracoDecodeData(all, &dd)) {
    d.note = "libdraco failed";
  } else {
    d.bytes = all.size();
    for (size_t k = 0; k < m.attributes.size(); ++k) {
      const std::vector<uint8_t> without = DracoWith(m, qp, int(k));
      d.parts.push_back({AttributeKindName(m.attributes[k].kind),
                         without.empty() || without.size() > all.size() ? 0 : all.size() - without.size(), ""});
    }
    d.errors = MeasureAttributes(data, dd);
    d.note = "attribute bytes: the stream with the attribute less the stream without it";
  }
  runs.push_back(d);
  return runs;
}

std::string AttributeTable(const std::vector<AttributeRun>& runs, uint32_t vertices) {
  if (runs.empty()) return "";
  std::ostringstream o;
  const double nv = vertices > 0 ? double(vertices) : 1.0;
  o << "Attributes (bytes and bits per vertex of each; errors against the input):\n";
  o << "| codec | settings | stream bytes | attributes | normal max / mean | UV max / mean (of range) | colour max |\n";
  o << "|---|---|---|---|---|---|---|\n";
  for (const AttributeRun& r : runs) {
    std::string parts;
    for (const AttributeRun::Part& p : r.parts) {
      if (!parts.empty()) parts += "; ";
      parts += p.attribute + " " + std::to_string(p.bytes) + " B (" + Fmt("%.2f", 8.0 * double(p.bytes) / nv) + " bpv" +
               (p.predictor.empty() ? "" : ", " + p.predictor) + ")";
    }
    const AttributeErrors& e = r.errors;
    o << "| " << r.codec << " | " << r.parameter << " | " << (r.bytes ? std::to_string(r.bytes) : r.note) << " | "
      << parts << " | "
      << (e.normal_max >= 0 ? Fmt("%.3f°", e.normal_max) + " / " + Fmt("%.3f°", e.normal_mean) : "—") << " | "
      << (e.uv_max >= 0 ? Fmt("%.6f", e.uv_max) + " / " + Fmt("%.6f", e.uv_mean) : "—") << " | "
      << (e.color_max >= 0 ? Fmt("%.4f", e.color_max) : "—") << " |\n";
  }
  return o.str();
}

}  // namespace splinemesh
