// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
#include "mesh_convert.h"

#include <array>
#include <cmath>
#include <cstring>
#include <functional>

#include "gltf_io.h"

namespace splinemesh {

namespace {

using Mat4 = std::array<double, 16>;  // column-major, as glTF

Mat4 Identity() { return {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}; }

Mat4 Mul(const Mat4& a, const Mat4& b) {
  Mat4 r{};
  for (int c = 0; c < 4; ++c)
    for (int rr = 0; rr < 4; ++rr) {
      double s = 0;
      for (int k = 0; k < 4; ++k) s += a[k * 4 + rr] * b[c * 4 + k];
      r[c * 4 + rr] = s;
    }
  return r;
}

Mat4 NodeMatrix(const tinygltf::Node& n) {
  if (n.matrix.size() == 16) {
    Mat4 m;
    for (int i = 0; i < 16; ++i) m[i] = n.matrix[i];
    return m;
  }
  Mat4 t = Identity(), r = Identity(), s = Identity();
  if (n.translation.size() == 3) {
    t[12] = n.translation[0];
    t[13] = n.translation[1];
    t[14] = n.translation[2];
  }
  if (n.rotation.size() == 4) {
    const double x = n.rotation[0], y = n.rotation[1], z = n.rotation[2], w = n.rotation[3];
    r = {1 - 2 * (y * y + z * z), 2 * (x * y + z * w), 2 * (x * z - y * w), 0,
         2 * (x * y - z * w), 1 - 2 * (x * x + z * z), 2 * (y * z + x * w), 0,
         2 * (x * z + y * w), 2 * (y * z - x * w), 1 - 2 * (x * x + y * y), 0,
         0, 0, 0, 1};
  }
  if (n.scale.size() == 3) {
    s[0] = n.scale[0];
    s[5] = n.scale[1];
    s[10] = n.scale[2];
  }
  return Mul(t, Mul(r, s));
}

// Inverse transpose of the upper 3x3, for normals (row-major: [3 * row + col]); also the determinant.
std::array<double, 9> NormalMatrix(const Mat4& m, double* det) {
  const double a = m[0], b = m[4], c = m[8], d = m[1], e = m[5], f = m[9], g = m[2], h = m[6], i = m[10];
  *det = a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g);
  const double inv = std::abs(*det) > 1e-30 ? 1.0 / *det : 0.0;
  // Cofactor matrix / det = inverse transpose.
  return {(e * i - f * h) * inv, -(d * i - f * g) * inv, (d * h - e * g) * inv,
          -(b * i - c * h) * inv, (a * i - c * g) * inv, -(a * h - b * g) * inv,
          (b * f - c * e) * inv, -(a * f - c * d) * inv, (a * e - b * d) * inv};
}

int AddAccessor(tinygltf::Model* m, std::vector<uint8_t>* buf, const void* data, size_t bytes, int component_type,
                int type, size_t count, int target) {
  while (buf->size() % 4) buf->push_back(0);
  tinygltf::BufferView v;
  v.buffer = 0;
  v.byteOffset = buf->size();
  v.byteLength = bytes;
  v.target = target;
  const uint8_t* p = static_cast<const uint8_t*>(data);
  buf->insert(buf->end(), p, p + bytes);
  m->bufferViews.push_back(v);
  tinygltf::Accessor a;
  a.bufferView = int(m->bufferViews.size() - 1);
  a.componentType = component_type;
  a.type = type;
  a.count = count;
  m->accessors.push_back(a);
  return int(m->accessors.size() - 1);
}

}  // namespace

tinygltf::Model MeshToModel(const MeshData& mesh, const std::string& name) {
  tinygltf::Model m;
  m.asset.version = "2.0";
  m.asset.generator = "splinemesh";
  std::vector<uint8_t> buf;
  const uint32_t n = mesh.num_vertices();
  tinygltf::Primitive prim;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  const int pos = AddAccessor(&m, &buf, mesh.positions.data(), mesh.positions.size() * 4, TINYGLTF_COMPONENT_TYPE_FLOAT,
                              TINYGLTF_TYPE_VEC3, n, TINYGLTF_TARGET_ARRAY_BUFFER);
  ComputeMinMax(mesh.positions, 3, &m.accessors[pos].minValues, &m.accessors[pos].maxValues);
  prim.attributes["POSITION"] = pos;
  if (mesh.normals.size() == size_t(n) * 3) {
    prim.attributes["NORMAL"] = AddAccessor(&m, &buf, mesh.normals.data(), mesh.normals.size() * 4,
                                            TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, n,
                                            TINYGLTF_TARGET_ARRAY_BUFFER);
  }
  if (mesh.texcoords.size() == size_t(n) * 2) {
    prim.attributes["TEXCOORD_0"] = AddAccessor(&m, &buf, mesh.texcoords.data(), mesh.texcoords.size() * 4,
                                                TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC2, n,
                                                TINYGLTF_TARGET_ARRAY_BUFFER);
  }
  if (mesh.colors.size() == size_t(n) * 4) {
    prim.attributes["COLOR_0"] = AddAccessor(&m, &buf, mesh.colors.data(), mesh.colors.size() * 4,
                                             TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC4, n,
                                             TINYGLTF_TARGET_ARRAY_BUFFER);
  }
  if (mesh.indices.empty()) {
    // No faces: a point cloud, every vertex a point.
    prim.mode = TINYGLTF_MODE_POINTS;
  } else if (n <= 65535) {
    std::vector<uint16_t> idx(mesh.indices.begin(), mesh.indices.end());
    prim.indices = AddAccessor(&m, &buf, idx.data(), idx.size() * 2, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                               TINYGLTF_TYPE_SCALAR, idx.size(), TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
  } else {
    prim.indices = AddAccessor(&m, &buf, mesh.indices.data(), mesh.indices.size() * 4,
                               TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR, mesh.indices.size(),
                               TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
  }
  tinygltf::Buffer b;
  b.data = std::move(buf);
  m.buffers.push_back(std::move(b));
  tinygltf::Mesh gm;
  gm.name = name;
  gm.primitives.push_back(prim);
  m.meshes.push_back(gm);
  tinygltf::Node node;
  node.mesh = 0;
  node.name = name;
  m.nodes.push_back(node);
  tinygltf::Scene scene;
  scene.nodes.push_back(0);
  m.scenes.push_back(scene);
  m.defaultScene = 0;
  return m;
}

Result<MeshData> ModelToMesh(const tinygltf::Model& model, std::vector<std::string>* notes) {
  // (mesh, world matrix) instances.
  std::vector<std::pair<int, Mat4>> instances;
  const int scene = model.defaultScene >= 0 ? model.defaultScene : (model.scenes.empty() ? -1 : 0);
  if (scene >= 0 && size_t(scene) < model.scenes.size()) {
    std::vector<int> depth(model.nodes.size(), 0);
    std::function<Status(int, const Mat4&, int)> walk = [&](int n, const Mat4& parent, int level) -> Status {
      if (n < 0 || size_t(n) >= model.nodes.size()) return InvalidArgument("node " + std::to_string(n) + " does not exist");
      if (level > 256) return InvalidArgument("node hierarchy is too deep or cyclic");
      const Mat4 world = Mul(parent, NodeMatrix(model.nodes[n]));
      if (model.nodes[n].mesh >= 0) instances.emplace_back(model.nodes[n].mesh, world);
      for (int c : model.nodes[n].children) SM_RETURN_IF_ERROR(walk(c, world, level + 1));
      return Status::Ok();
    };
    for (int n : model.scenes[scene].nodes) SM_RETURN_IF_ERROR(walk(n, Identity(), 0));
  } else {
    for (size_t i = 0; i < model.meshes.size(); ++i) instances.emplace_back(int(i), Identity());
  }

  // Which attributes every triangle primitive has.
  bool all_n = true, all_t = true, all_c = true, any_n = false, any_t = false, any_c = false;
  int skipped = 0;
  for (const auto& [mi, mat] : instances) {
    if (mi < 0 || size_t(mi) >= model.meshes.size()) return InvalidArgument("mesh " + std::to_string(mi) + " does not exist");
    for (const auto& p : model.meshes[mi].primitives) {
      const int mode = p.mode < 0 ? 4 : p.mode;
      if ((mode != 4 && mode != 0) || !p.attributes.count("POSITION")) continue;
      const bool n = p.attributes.count("NORMAL"), t = p.attributes.count("TEXCOORD_0"), c = p.attributes.count("COLOR_0");
      all_n &= n;
      all_t &= t;
      all_c &= c;
      any_n |= n;
      any_t |= t;
      any_c |= c;
    }
  }
  MeshData out;
  for (const auto& [mi, mat] : instances) {
    double det;
    const std::array<double, 9> nm = NormalMatrix(mat, &det);
    for (const auto& p : model.meshes[mi].primitives) {
      const int mode = p.mode < 0 ? 4 : p.mode;
      if ((mode != 4 && mode != 0) || !p.attributes.count("POSITION")) {
        ++skipped;
        continue;
      }
      SM_ASSIGN_OR_RETURN(std::vector<float> pos, ReadAccessorFloats(model, p.attributes.at("POSITION")));
      const uint32_t base = out.num_vertices();
      const size_t n = pos.size() / 3;
      for (size_t v = 0; v < n; ++v) {
        for (int r = 0; r < 3; ++r) {
          const double x = mat[r] * pos[3 * v] + mat[4 + r] * pos[3 * v + 1] + mat[8 + r] * pos[3 * v + 2] + mat[12 + r];
          out.positions.push_back(float(x));
        }
      }
      if (all_n && any_n) {
        SM_ASSIGN_OR_RETURN(std::vector<float> nrm, ReadAccessorFloats(model, p.attributes.at("NORMAL")));
        if (nrm.size() != pos.size()) return InvalidArgument("NORMAL count differs from POSITION count");
        for (size_t v = 0; v < n; ++v) {
          double q[3];
          for (int r = 0; r < 3; ++r) q[r] = nm[3 * r] * nrm[3 * v] + nm[3 * r + 1] * nrm[3 * v + 1] + nm[3 * r + 2] * nrm[3 * v + 2];
          const double len = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
          for (int r = 0; r < 3; ++r) out.normals.push_back(float(len > 0 ? q[r] / len : q[r]));
        }
      }
      if (all_t && any_t) {
        SM_ASSIGN_OR_RETURN(std::vector<float> uv, ReadAccessorFloats(model, p.attributes.at("TEXCOORD_0")));
        if (uv.size() != 2 * n) return InvalidArgument("TEXCOORD_0 count differs from POSITION count");
        out.texcoords.insert(out.texcoords.end(), uv.begin(), uv.end());
      }
      if (all_c && any_c) {
        const int ca = p.attributes.at("COLOR_0");
        SM_ASSIGN_OR_RETURN(std::vector<float> col, ReadAccessorFloats(model, ca));
        const int nc = ComponentCount(model.accessors[ca].type);
        for (size_t v = 0; v < n; ++v) {
          for (int k = 0; k < 3; ++k) out.colors.push_back(col[nc * v + k]);
          out.colors.push_back(nc == 4 ? col[nc * v + 3] : 1.0f);
        }
      }
      if (mode == 0) continue;  // points: vertices only
      std::vector<uint32_t> idx;
      if (p.indices >= 0) {
        SM_ASSIGN_OR_RETURN(idx, ReadIndices(model, p.indices));
      } else {
        for (uint32_t i = 0; i < n; ++i) idx.push_back(i);
      }
      if (idx.size() % 3 != 0) return InvalidArgument("index count is not a multiple of 3");
      for (size_t f = 0; f < idx.size(); f += 3) {
        for (int k = 0; k < 3; ++k) {
          if (idx[f + k] >= n) return InvalidArgument("index out of range");
        }
        if (det < 0) {
          out.indices.insert(out.indices.end(), {base + idx[f], base + idx[f + 2], base + idx[f + 1]});
        } else {
          out.indices.insert(out.indices.end(), {base + idx[f], base + idx[f + 1], base + idx[f + 2]});
        }
      }
    }
  }
  if (skipped) notes->push_back(std::to_string(skipped) + " primitives that are neither triangles nor points were not written");
  if (any_n && !all_n) notes->push_back("normals were dropped: not every primitive has them");
  if (any_t && !all_t) notes->push_back("texture coordinates were dropped: not every primitive has them");
  if (any_c && !all_c) notes->push_back("vertex colours were dropped: not every primitive has them");
  if (instances.size() > 1 || !model.materials.empty() || !model.animations.empty() || !model.skins.empty()) {
    notes->push_back("the mesh file holds one triangle mesh with node transforms applied; materials, textures, "
                     "animations, skins and the node hierarchy are not stored");
  }
  return out;
}

}  // namespace splinemesh
