// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
#include "draco_baseline.h"

#include <draco/compression/decode.h>
#include <draco/compression/encode.h>
#include <draco/mesh/mesh.h>

namespace splinemesh {

std::vector<uint8_t> DracoEncode(const Mesh& mesh, int compression_level, int qp) {
  draco::Mesh dm;
  dm.set_num_points(mesh.num_vertices());
  draco::GeometryAttribute ga;
  ga.Init(draco::GeometryAttribute::POSITION, nullptr, 3, draco::DT_FLOAT32, false, sizeof(float) * 3, 0);
  const int att = dm.AddAttribute(ga, true, mesh.num_vertices());
  for (uint32_t v = 0; v < mesh.num_vertices(); ++v) {
    dm.attribute(att)->SetAttributeValue(draco::AttributeValueIndex(v), &mesh.positions[3 * v]);
  }
  for (uint32_t f = 0; f < mesh.num_faces(); ++f) {
    draco::Mesh::Face face;
    for (int k = 0; k < 3; ++k) face[k] = draco::PointIndex(mesh.indices[3 * f + k]);
    dm.AddFace(face);
  }
  draco::Encoder enc;
  const int speed = 10 - compression_level;
  enc.SetSpeedOptions(speed, speed);
  enc.SetAttributeQuantization(draco::GeometryAttribute::POSITION, qp);
  enc.SetEncodingMethod(draco::MESH_EDGEBREAKER_ENCODING);
  draco::EncoderBuffer buf;
  if (!enc.EncodeMeshToBuffer(dm, &buf).ok()) return {};
  return std::vector<uint8_t>(buf.data(), buf.data() + buf.size());
}

bool DracoDecode(const std::vector<uint8_t>& bytes, Mesh* mesh) {
  draco::DecoderBuffer buf;
  buf.Init(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  draco::Decoder dec;
  auto result = dec.DecodeMeshFromBuffer(&buf);
  if (!result.ok()) return false;
  const draco::Mesh& dm = *result.value();
  const draco::PointAttribute* pos = dm.GetNamedAttribute(draco::GeometryAttribute::POSITION);
  if (pos == nullptr) return false;
  mesh->positions.resize(size_t(dm.num_points()) * 3);
  for (draco::PointIndex p(0); p < dm.num_points(); ++p) {
    pos->GetMappedValue(p, &mesh->positions[3 * p.value()]);
  }
  mesh->indices.resize(size_t(dm.num_faces()) * 3);
  for (draco::FaceIndex f(0); f < dm.num_faces(); ++f) {
    for (int k = 0; k < 3; ++k) mesh->indices[3 * f.value() + k] = dm.face(f)[k].value();
  }
  return true;
}

}  // namespace splinemesh
