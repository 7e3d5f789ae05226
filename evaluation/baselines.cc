// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
#include "baselines.h"

#include <draco/compression/decode.h>
#include <draco/compression/encode.h>
#include <draco/mesh/mesh.h>
#include <meshoptimizer.h>
#include <zstd.h>

#include <algorithm>
#include <cmath>

namespace splinemesh {

std::vector<uint8_t> DracoEncode(const Mesh& mesh, int compression_level, int qp, int qn) {
  draco::Mesh dm;
  dm.set_num_points(mesh.num_vertices());
  draco::GeometryAttribute ga;
  ga.Init(draco::GeometryAttribute::POSITION, nullptr, 3, draco::DT_FLOAT32, false, sizeof(float) * 3, 0);
  const int att = dm.AddAttribute(ga, true, mesh.num_vertices());
  for (uint32_t v = 0; v < mesh.num_vertices(); ++v) {
    dm.attribute(att)->SetAttributeValue(draco::AttributeValueIndex(v), &mesh.positions[3 * v]);
  }
  const MeshAttribute* normals = nullptr;
  for (const MeshAttribute& a : mesh.attributes) {
    if (qn > 0 && normals == nullptr && a.kind == AttributeKind::kNormal && a.components == 3) normals = &a;
  }
  if (normals != nullptr) {
    draco::GeometryAttribute gn;
    gn.Init(draco::GeometryAttribute::NORMAL, nullptr, 3, draco::DT_FLOAT32, false, sizeof(float) * 3, 0);
    const int na = dm.AddAttribute(gn, true, mesh.num_vertices());
    for (uint32_t v = 0; v < mesh.num_vertices(); ++v) {
      const float n[3] = {float(normals->values[3 * size_t(v)]), float(normals->values[3 * size_t(v) + 1]),
                          float(normals->values[3 * size_t(v) + 2])};
      dm.attribute(na)->SetAttributeValue(draco::AttributeValueIndex(v), n);
    }
  }
  for (uint32_t f = 0; f < mesh.num_faces(); ++f) {
    draco::Mesh::Face face;
    for (int k = 0; k < 3; ++k) face[k] = draco::PointIndex(mesh.indices[3 * f + k]);
    dm.AddFace(face);
  }
  draco::Encoder enc;
  if (normals != nullptr) enc.SetAttributeQuantization(draco::GeometryAttribute::NORMAL, qn);
  const int speed = 10 - compression_level;
  enc.SetSpeedOptions(speed, speed);
  enc.SetAttributeQuantization(draco::GeometryAttribute::POSITION, qp);
  enc.SetEncodingMethod(draco::MESH_EDGEBREAKER_ENCODING);
  draco::EncoderBuffer buf;
  if (!enc.EncodeMeshToBuffer(dm, &buf).ok()) return {};
  return std::vector<uint8_t>(buf.data(), buf.data() + buf.size());
}

bool DracoDecodeData(const std::vector<uint8_t>& bytes, MeshData* out) {
  draco::DecoderBuffer buf;
  buf.Init(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  draco::Decoder dec;
  auto result = dec.DecodeMeshFromBuffer(&buf);
  if (!result.ok()) return false;
  const draco::Mesh& dm = *result.value();
  if (dm.GetNamedAttribute(draco::GeometryAttribute::POSITION) == nullptr) return false;
  auto read = [&](draco::GeometryAttribute::Type t, int comps, std::vector<float>* v) {
    v->clear();
    const draco::PointAttribute* a = dm.GetNamedAttribute(t);
    if (a == nullptr) return;
    v->assign(size_t(dm.num_points()) * comps, 0.0f);
    std::vector<float> tmp(size_t(a->num_components()), 0.0f);
    for (draco::PointIndex p(0); p < dm.num_points(); ++p) {
      a->GetMappedValue(p, tmp.data());
      for (int c = 0; c < comps && c < int(tmp.size()); ++c) (*v)[size_t(p.value()) * comps + c] = tmp[size_t(c)];
      if (comps == 4 && tmp.size() == 3) (*v)[size_t(p.value()) * 4 + 3] = 1.0f;
    }
  };
  read(draco::GeometryAttribute::POSITION, 3, &out->positions);
  read(draco::GeometryAttribute::NORMAL, 3, &out->normals);
  read(draco::GeometryAttribute::TEX_COORD, 2, &out->texcoords);
  read(draco::GeometryAttribute::COLOR, 4, &out->colors);
  out->indices.resize(size_t(dm.num_faces()) * 3);
  for (draco::FaceIndex f(0); f < dm.num_faces(); ++f) {
    for (int k = 0; k < 3; ++k) out->indices[3 * size_t(f.value()) + k] = dm.face(f)[k].value();
  }
  return true;
}

bool DracoDecode(const std::vector<uint8_t>& bytes, Mesh* mesh) {
  MeshData d;
  if (!DracoDecodeData(bytes, &d)) return false;
  mesh->positions = std::move(d.positions);
  mesh->indices = std::move(d.indices);
  return true;
}

Result<MeshoptEncoded> MeshoptEncode(const Mesh& mesh, int bits) {
  if (bits < 1 || bits > 16) return InvalidArgument("meshopt: bits must be 1..16");
  MeshoptEncoded out;
  const size_t nv = mesh.num_vertices(), ni = mesh.indices.size();
  // gltfpack's order: vertex cache, then vertex fetch.
  std::vector<uint32_t> indices(ni);
  meshopt_optimizeVertexCache(indices.data(), mesh.indices.data(), ni, nv);
  std::vector<unsigned int> remap(nv);
  const size_t used = meshopt_optimizeVertexFetchRemap(remap.data(), indices.data(), ni, nv);
  meshopt_remapIndexBuffer(indices.data(), indices.data(), ni, remap.data());
  std::vector<float> positions(mesh.positions.size());
  meshopt_remapVertexBuffer(positions.data(), mesh.positions.data(), nv, sizeof(float) * 3, remap.data());
  positions.resize(used * 3);
  out.vertex_map.assign(used, 0);
  for (size_t v = 0; v < nv; ++v) {
    if (remap[v] != ~0u) out.vertex_map[remap[v]] = uint32_t(v);
  }
  float lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  for (size_t v = 0; v < used; ++v) {
    for (int k = 0; k < 3; ++k) {
      const float x = positions[3 * v + k];
      lo[k] = v ? std::min(lo[k], x) : x;
      hi[k] = v ? std::max(hi[k], x) : x;
    }
  }
  const float extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  const uint32_t levels = (1u << bits) - 1;
  out.scale = extent > 0 ? extent / float(levels) : 1.0f;
  for (int k = 0; k < 3; ++k) out.origin[k] = lo[k];
  std::vector<uint16_t> q(used * 4, 0);  // 8-byte vertices, as EXT_meshopt_compression wants multiples of 4
  for (size_t v = 0; v < used; ++v) {
    for (int k = 0; k < 3; ++k) {
      const float t = (positions[3 * v + k] - lo[k]) / out.scale;
      q[4 * v + k] = uint16_t(std::clamp(std::lround(t), 0l, long(levels)));
    }
  }
  out.vertex_count = uint32_t(used);
  out.index_count = uint32_t(ni);
  out.index_bytes.resize(meshopt_encodeIndexBufferBound(ni, used));
  out.index_bytes.resize(meshopt_encodeIndexBuffer(out.index_bytes.data(), out.index_bytes.size(), indices.data(), ni));
  out.vertex_bytes.resize(meshopt_encodeVertexBufferBound(used, 8));
  out.vertex_bytes.resize(meshopt_encodeVertexBuffer(out.vertex_bytes.data(), out.vertex_bytes.size(), q.data(), used, 8));
  if (out.index_bytes.empty() && ni > 0) return Internal("meshopt: index encoding failed");
  std::vector<uint8_t> both(out.index_bytes);
  both.insert(both.end(), out.vertex_bytes.begin(), out.vertex_bytes.end());
  std::vector<uint8_t> z(ZSTD_compressBound(both.size()));
  const size_t zn = ZSTD_compress(z.data(), z.size(), both.data(), both.size(), 19);
  if (ZSTD_isError(zn)) return Internal(std::string("zstd: ") + ZSTD_getErrorName(zn));
  out.zstd_bytes = zn;
  return out;
}

Result<Mesh> MeshoptDecode(const MeshoptEncoded& e) {
  Mesh m;
  m.indices.resize(e.index_count);
  if (meshopt_decodeIndexBuffer(m.indices.data(), e.index_count, e.index_bytes.data(), e.index_bytes.size()) != 0) {
    return Corrupt("meshopt: index decoding failed");
  }
  std::vector<uint16_t> q(size_t(e.vertex_count) * 4);
  if (meshopt_decodeVertexBuffer(q.data(), e.vertex_count, 8, e.vertex_bytes.data(), e.vertex_bytes.size()) != 0) {
    return Corrupt("meshopt: vertex decoding failed");
  }
  m.positions.resize(size_t(e.vertex_count) * 3);
  for (size_t v = 0; v < e.vertex_count; ++v) {
    for (int k = 0; k < 3; ++k) m.positions[3 * v + k] = e.origin[k] + float(q[4 * v + k]) * e.scale;
  }
  return m;
}

}  // namespace splinemesh
