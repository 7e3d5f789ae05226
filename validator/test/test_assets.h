// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Tiny glTF assets for the validator tests, built in memory: a small mesh is
// encoded with splinemesh::Encode, the stream goes into buffer 0 (as a base64
// data URI, or the BIN chunk of a GLB assembled here), and the JSON describes
// one compressed primitive the way the converter writes it.
#ifndef SPLINEMESH_VALIDATOR_TEST_TEST_ASSETS_H_
#define SPLINEMESH_VALIDATOR_TEST_TEST_ASSETS_H_

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "splinemesh/splinemesh.h"
#include "validate.h"

namespace splinemesh::validator::test {

using Json = nlohmann::json;

Mesh Tetrahedron();
Mesh Icosahedron();
Mesh Grid(int nx, int ny);  // (nx + 1) * (ny + 1) vertices, open

struct AssetOptions {
  EncodeOptions codec;  // how the stream is encoded
  bool required = true;   // list the extension in extensionsRequired
  bool fallback = false;  // POSITION and indices accessors get bufferViews of raw decoded data
  bool normals = true;    // add a NORMAL accessor (bufferView 1) in decoded vertex order
  int index_component_type = 5123;
};

// The asset: JSON plus the bytes of buffer 0.
//   bufferView 0: the stream;  1: normals;  2, 3: fallback positions, indices
//   accessor 0: POSITION;  1: indices;  2: NORMAL (if normals)
struct Asset {
  Json gltf;
  std::vector<uint8_t> bin;
  std::vector<uint8_t> stream;
  size_t stream_offset = 0;  // of the stream in bin
  Mesh decoded;              // what the stream decodes to
};

Asset MakeAsset(const Mesh& mesh, const AssetOptions& options = {});

// A tetrahedron whose stream has an attributes section (stream 1.3): a
// normal and texture coordinates. The NORMAL accessor (2) becomes the
// stream's attribute 1, without data; the texture coordinates are not named.
Asset AttributeAsset();

std::string Base64(const std::vector<uint8_t>& bytes);

// The asset as .gltf text, with bin embedded as a data URI in buffers[0].uri
// (unless the JSON already gives buffer 0 a uri or no buffers).
std::vector<uint8_t> ToGltf(const Asset& asset);

// The asset as .glb: the JSON chunk (space-padded), then the BIN chunk
// (zero-padded) plus `extra_bin` more zero bytes.
std::vector<uint8_t> ToGlb(const Asset& asset, size_t extra_bin = 0);

// The JSON and BIN chunks' data of the asset's GLB: the JSON space-padded,
// the BIN chunk zero-padded to 4 bytes.
std::vector<uint8_t> JsonChunkData(const Asset& asset);
std::vector<uint8_t> BinChunkData(const Asset& asset);

// The Khronos validator's folder (tools/gltf-validator), and whether node and
// its npm package are there to run it.
extern const char kKhronosValidatorDir[];
bool KhronosValidatorAvailable();

// Assembles a GLB from raw chunks: {type, data}; lengths written as given
// (data not padded), total length = the real size unless `declared_length` >= 0.
struct Chunk {
  uint32_t type;
  std::vector<uint8_t> data;
};
std::vector<uint8_t> AssembleGlb(const std::vector<Chunk>& chunks, int64_t declared_length = -1);
constexpr uint32_t kJsonChunk = 0x4E4F534A;
constexpr uint32_t kBinChunk = 0x004E4942;

// Validates bytes without a timestamp and checks the report's invariants
// (EXPECT failures): every message is from the catalog with its severity and
// location kind, no placeholder is left, counts add up, JSON pointers
// resolve in `parsed` (when given), and ReportToJson is valid JSON.
ValidationReport ValidateChecked(const std::vector<uint8_t>& bytes, const std::string& uri,
                                 const std::string& base_dir = "", const Json* parsed = nullptr,
                                 const ValidateOptions& options = {});
ValidationReport ValidateGltf(const Asset& asset);
ValidationReport ValidateGlb(const Asset& asset);

// "CODE@/pointer" or "CODE@offset" for each message, for EXPECT_EQ.
std::vector<std::string> Issues(const ValidationReport& report);

}  // namespace splinemesh::validator::test

#endif  // SPLINEMESH_VALIDATOR_TEST_TEST_ASSETS_H_
