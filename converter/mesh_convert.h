// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Between single meshes (OBJ / PLY / STL) and glTF models.
#ifndef SPLINEMESH_CONVERTER_MESH_CONVERT_H_
#define SPLINEMESH_CONVERTER_MESH_CONVERT_H_

#include <tiny_gltf.h>

#include <string>
#include <vector>

#include "mesh_io.h"
#include "splinemesh/status.h"

namespace splinemesh {

// One mesh, one triangle primitive with POSITION (and NORMAL, TEXCOORD_0,
// COLOR_0 when present), one node, one scene. A mesh without faces becomes
// a points primitive (no indices).
tinygltf::Model MeshToModel(const MeshData& mesh, const std::string& name);

// Flattens the triangle and point primitives of the default scene (every
// mesh, in order, if the model has no scene) into one mesh, node transforms
// applied (points become vertices without faces).
// Attributes are kept only when every primitive has them. Appends to
// `notes` what the mesh formats cannot hold (materials, animations, ...).
Result<MeshData> ModelToMesh(const tinygltf::Model& model, std::vector<std::string>* notes);

}  // namespace splinemesh

#endif  // SPLINEMESH_CONVERTER_MESH_CONVERT_H_
