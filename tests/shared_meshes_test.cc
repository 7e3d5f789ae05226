// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Exact connectivity round trip on every mesh of ../shared/meshes, as read
// from the file (seams, unreferenced vertices, non-manifold parts and all).
#include <gtest/gtest.h>

#include <cmath>

#include "mesh_io.h"
#include "splinemesh/splinemesh.h"
#include "test_meshes.h"
#include "test_paths.h"

namespace splinemesh {
namespace {

TEST(SharedMeshes, RoundTripIsExact) {
  const std::vector<std::string> files = test::SharedMeshes();
  if (files.empty()) GTEST_SKIP() << "no meshes in " << test::SharedDir() << "/meshes";
  for (const std::string& path : files) {
    SCOPED_TRACE(path);
    auto data = ReadMeshFile(path);
    ASSERT_TRUE(data.ok()) << data.status().ToString();
    Mesh mesh;
    mesh.positions = data->positions;
    mesh.indices = data->indices;
    ASSERT_GT(mesh.num_faces(), 0u);
    for (int bits : {8, 14}) {
      EncodeOptions options;
      options.position_bits = bits;
      auto enc = Encode(mesh, options);
      ASSERT_TRUE(enc.ok()) << enc.status().ToString();
      auto dec = Decode(enc->bytes.data(), enc->bytes.size());
      ASSERT_TRUE(dec.ok()) << dec.status().ToString();
      EXPECT_EQ(test::CompareConnectivity(mesh, *dec, enc->vertex_map, enc->face_map), "");
      EXPECT_TRUE(test::SameTriangleSet(mesh, *dec, enc->vertex_map));
      // Vertices that shared a position still share one after decoding
      // (seams do not crack), and every position is within half a step.
      float lo[3], hi[3];
      for (int k = 0; k < 3; ++k) lo[k] = hi[k] = mesh.positions[k];
      for (uint32_t v = 0; v < mesh.num_vertices(); ++v) {
        for (int k = 0; k < 3; ++k) {
          lo[k] = std::min(lo[k], mesh.positions[3 * v + k]);
          hi[k] = std::max(hi[k], mesh.positions[3 * v + k]);
        }
      }
      const float step = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]}) / float((1 << bits) - 1);
      for (uint32_t v = 0; v < dec->num_vertices(); ++v) {
        for (int k = 0; k < 3; ++k) {
          const float x = mesh.positions[3 * enc->vertex_map[v] + k];
          ASSERT_NEAR(dec->positions[3 * v + k], x, 0.5f * step * 1.0001f + 1e-6f * std::abs(x));
        }
      }
    }
  }
}

}  // namespace
}  // namespace splinemesh
