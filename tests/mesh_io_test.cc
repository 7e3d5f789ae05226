// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "mesh_io.h"

namespace splinemesh {
namespace {

TEST(MeshIo, ObjQuadsPolygonsAndNegativeIndices) {
  const std::string obj =
      "# a quad and a pentagon\n"
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 3 1 0\nv 2 2 0\n"
      "f 1 2 3 4\n"
      "f -3 -2 -1 3 2\n"
      "l 1 2\n";
  auto m = ReadObj(obj);
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  EXPECT_EQ(m->num_vertices(), 7u);
  EXPECT_EQ(m->num_faces(), 2u + 3u);  // quad -> 2, pentagon -> 3
  EXPECT_EQ(std::vector<uint32_t>(m->indices.begin(), m->indices.begin() + 6), (std::vector<uint32_t>{0, 1, 2, 0, 2, 3}));
  EXPECT_EQ(m->indices[6], 4u);
  EXPECT_FALSE(m->notes.empty());  // the line element was dropped, and said so
}

TEST(MeshIo, ObjAttributesMakeVerticesPerCorner) {
  const std::string obj =
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 5 5 5\n"
      "vt 0 0\nvt 1 0\nvt 0 1\nvt 0.5 0.5\n"
      "vn 0 0 1\n"
      "f 1/1/1 2/2/1 3/3/1\n"
      "f 1/4/1 3/3/1 2/2/1\n";
  auto m = ReadObj(obj);
  ASSERT_TRUE(m.ok());
  // (1,1) (2,2) (3,3) (1,4) distinct; vertex 4 is unreferenced and kept.
  EXPECT_EQ(m->num_vertices(), 5u);
  EXPECT_EQ(m->texcoords.size(), 10u);
  EXPECT_EQ(m->normals.size(), 15u);
  EXPECT_FLOAT_EQ(m->texcoords[1], 1.0f);  // v flipped to glTF convention
}

TEST(MeshIo, ObjErrors) {
  EXPECT_FALSE(ReadObj("v 0 0 0\nf 1 2 3\n").ok());
  EXPECT_FALSE(ReadObj("v 0 0\n").ok());
  EXPECT_FALSE(ReadObj("v 0 0 0\nv 1 0 0\nf 1 2\n").ok());
  EXPECT_FALSE(ReadObj("v 0 0 0\nf 1/x/1 1 1\n").ok());
}

TEST(MeshIo, PlyAsciiAndBinaryRoundTrip) {
  const std::string ascii =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
      "property uchar red\nproperty uchar green\nproperty uchar blue\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0 255 0 0\n1 0 0 0 255 0\n1 1 0 0 0 255\n0 1 0 10 20 30\n4 0 1 2 3\n";
  auto m = ReadPly(ascii);
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  EXPECT_EQ(m->num_vertices(), 4u);
  EXPECT_EQ(m->num_faces(), 2u);
  ASSERT_EQ(m->colors.size(), 16u);
  EXPECT_FLOAT_EQ(m->colors[0], 1.0f);
  auto back = ReadPly(WritePly(*m));
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(back->positions, m->positions);
  EXPECT_EQ(back->indices, m->indices);
  EXPECT_EQ(back->colors.size(), m->colors.size());
}

TEST(MeshIo, PlyTruncatedIsAnError) {
  const std::string header =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  std::string body(36, '\0');
  EXPECT_FALSE(ReadPly(header + body).ok());                   // no face data
  EXPECT_FALSE(ReadPly(header + body.substr(0, 10)).ok());     // short vertices
  EXPECT_FALSE(ReadPly("ply\nformat ascii 1.0\nelement vertex 1000000000\nend_header\n").ok());
}

// Found by fuzz_mesh_readers: a float list length or face index that is NaN
// passed the range checks (NaN fails every comparison) and was converted to
// an integer (undefined behaviour); a fractional index was truncated.
TEST(MeshIo, PlyNonIntegerListLengthsAndIndicesAreErrors) {
  const std::string header =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list float float vertex_indices\nend_header\n";
  const std::string vertices(36, '\0');
  auto f32 = [](float v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
  const float nan = std::nanf("");
  const std::string good = f32(3) + f32(0) + f32(1) + f32(2);
  ASSERT_TRUE(ReadPly(header + vertices + good).ok());
  EXPECT_FALSE(ReadPly(header + vertices + f32(nan) + f32(0) + f32(1) + f32(2)).ok());    // NaN length
  EXPECT_FALSE(ReadPly(header + vertices + f32(2.5f) + f32(0) + f32(1) + f32(2)).ok());  // fractional length
  EXPECT_FALSE(ReadPly(header + vertices + f32(3) + f32(0) + f32(nan) + f32(2)).ok());    // NaN index
  EXPECT_FALSE(ReadPly(header + vertices + f32(3) + f32(0) + f32(1.5f) + f32(2)).ok());  // fractional index
}

TEST(MeshIo, StlBinaryAndAsciiWeldCorners) {
  std::string bin(84, '\0');
  const uint32_t n = 2;
  std::memcpy(&bin[80], &n, 4);
  const float tris[2][9] = {{0, 0, 0, 1, 0, 0, 0, 1, 0}, {1, 0, 0, 1, 1, 0, 0, 1, 0}};
  for (const auto& t : tris) {
    std::string rec(50, '\0');
    std::memcpy(&rec[12], t, 36);
    bin += rec;
  }
  auto m = ReadStl(bin);
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  EXPECT_EQ(m->num_faces(), 2u);
  EXPECT_EQ(m->num_vertices(), 4u);
  const std::string ascii =
      "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n"
      "endsolid t\n";
  auto a = ReadStl(ascii);
  ASSERT_TRUE(a.ok()) << a.status().ToString();
  EXPECT_EQ(a->num_faces(), 1u);
  EXPECT_FALSE(ReadStl("solid t\nfacet\nvertex 0 0 0\nendfacet\n").ok());
}

TEST(MeshIo, ObjWriterRoundTrip) {
  MeshData m;
  m.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  m.texcoords = {0, 0, 1, 0, 0, 1};
  m.normals = {0, 0, 1, 0, 0, 1, 0, 0, 1};
  m.indices = {0, 1, 2};
  auto back = ReadObj(WriteObj(m));
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back->positions, m.positions);
  EXPECT_EQ(back->indices, m.indices);
  EXPECT_EQ(back->texcoords, m.texcoords);
  EXPECT_EQ(back->normals, m.normals);
}

}  // namespace
}  // namespace splinemesh
