// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Golden streams of bitstream version 1.0 (tests/golden/): the encoder must
// still write them byte for byte, and the decoder must still decode them to
// the same mesh (a digest of its positions and indices). Regenerate only on
// purpose: SPLINEMESH_UPDATE_GOLDEN=1 ctest -R Golden, and if the decoded
// digest changes, the stream version must change too.
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "mesh_digest.h"
#include "splinemesh/splinemesh.h"
#include "test_meshes.h"
#include "test_paths.h"

namespace splinemesh {
namespace {

struct Golden {
  const char* name;
  Mesh mesh;
  int bits;
};

std::vector<Golden> Goldens() {
  return {{"icosphere2_q12", test::Icosphere(2), 12},
          {"seams_q10", test::SplitSeams(), 10},
          {"genus2_q14", test::HolePlate(2, 3), 14},
          {"nonmanifold_q8", test::Concat({test::Bowtie(), test::FinEdge(4), test::WithDegenerateFaces()}), 8}};
}

using test::Digest;

std::string Path(const std::string& name, const char* ext) {
  return test::SourceDir() + "/tests/golden/" + name + ext;
}

TEST(Golden, StreamsOfVersion1_0) {
  const bool update = std::getenv("SPLINEMESH_UPDATE_GOLDEN") != nullptr;
  for (const Golden& g : Goldens()) {
    SCOPED_TRACE(g.name);
    EncodeOptions o;
    o.position_bits = g.bits;
    auto enc = Encode(g.mesh, o);
    ASSERT_TRUE(enc.ok());
    if (update) {
      auto dec = Decode(enc->bytes.data(), enc->bytes.size());
      ASSERT_TRUE(dec.ok());
      std::ofstream(Path(g.name, ".splm"), std::ios::binary)
          .write(reinterpret_cast<const char*>(enc->bytes.data()), std::streamsize(enc->bytes.size()));
      std::ofstream(Path(g.name, ".digest")) << std::hex << Digest(*dec) << "\n";
      continue;
    }
    std::ifstream f(Path(g.name, ".splm"), std::ios::binary);
    ASSERT_TRUE(f) << "missing " << Path(g.name, ".splm");
    std::vector<uint8_t> golden((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    uint64_t digest = 0;
    std::ifstream(Path(g.name, ".digest")) >> std::hex >> digest;
    // Old files keep decoding to the same mesh.
    auto dec = Decode(golden.data(), golden.size());
    ASSERT_TRUE(dec.ok()) << dec.status().ToString();
    EXPECT_EQ(Digest(*dec), digest) << "the decoder reads a version 1.0 stream differently";
    // The encoder is deterministic and unchanged.
    EXPECT_EQ(enc->bytes, golden) << "the encoder output changed; regenerate on purpose";
  }
}

}  // namespace
}  // namespace splinemesh
