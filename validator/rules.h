// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Internal: the EXT_bspline_mesh_compression rules, in three files:
//   rules.cc           - the document: declarations, the walk over meshes
//   primitive_rules.cc - one compressed primitive: extension object, mode,
//                        indices, attributes; its stream, inspected and decoded
//   accessor_rules.cc  - the primitive's accessors against the decoded stream
//   fallback_rules.cc  - uncompressed fallback data against the decoded stream
// Every rule reports through the IssueSink with a catalog code (issues.h).
#ifndef SPLINEMESH_VALIDATOR_RULES_H_
#define SPLINEMESH_VALIDATOR_RULES_H_

#include <cstdint>
#include <map>
#include <string>
#include <tuple>

#include "decoded_copy.h"
#include "issue_sink.h"
#include "json_util.h"
#include "resources.h"
#include "splinemesh/splinemesh.h"
#include "validate.h"

namespace splinemesh::validator {

// What the stream in one byte range decoded to (shared by every primitive
// and buffer view over the same bytes: each stream is decoded once).
struct DecodedStream {
  bool have_bytes = false;  // the view's bytes were available
  bool inspected = false;
  bool decoded = false;
  Status inspect_status;
  Status decode_status;
  ViewBytes bytes;
  StreamStats stats;
  std::string version;  // "major.minor", "" without a preamble
  Mesh mesh;  // the decoded mesh, when decoded
  uint32_t vertices = 0, faces = 0;
  float min[3] = {0, 0, 0}, max[3] = {0, 0, 0};  // of the decoded positions (vertices > 0)
  uint32_t max_index = 0;                         // largest decoded index (faces > 0)
  // First decoded index >= vertices, if any.
  bool index_out_of_range = false;
  uint64_t bad_index_position = 0;
  uint32_t bad_index_value = 0;
};

// State shared by the rules while one document is checked.
struct RuleContext {
  RuleContext(const Json& r, Resources* res, IssueSink* s, AssetInfo* i) : root(r), resources(res), sink(s), info(i) {}

  const Json& root;
  Resources* resources;
  IssueSink* sink;
  AssetInfo* info;
  bool ext_used = false;        // the extension is in extensionsUsed
  uint64_t ext_used_index = 0;  // its position there
  bool ext_required = false;    // the extension is in extensionsRequired
  bool any_use = false;         // some primitive has the extension
  // An accessor of a compressed primitive without bufferView, for EXT_BSPLINE_NOT_REQUIRED.
  std::string accessor_without_fallback;
  // Streams by (buffer, byteOffset, byteLength), and buffer views to them.
  std::map<std::tuple<uint64_t, uint64_t, uint64_t>, DecodedStream> streams;
  std::map<uint64_t, const DecodedStream*> views;
  DecodedStream unavailable;  // for views whose bytes could not be read
  CopyPlan plan;              // for the decoded copy
};

// Checks a parsed document whose root is a JSON object; fills `info`. With
// `copy`, also builds the decoded copy of the document read from `input`
// (decoded_copy.h).
void CheckDocument(const Json& root, Resources* resources, IssueSink* sink, AssetInfo* info,
                   const GltfInput* input = nullptr, DecodedCopy* copy = nullptr);

// Checks one primitive that has the extension; appends to ctx->info.
void CheckCompressedPrimitive(RuleContext* ctx, uint64_t mesh, uint64_t primitive, const Json& prim,
                              const Json& ext);

// Reads and decodes the stream in buffer view `view_index` (cached).
const DecodedStream& DecodeView(RuleContext* ctx, uint64_t view_index);

// The accessor fields the rules read; `ok` is false when the reference did
// not resolve to an accessor object (already reported).
struct AccessorFacts {
  bool ok = false;
  uint64_t index = 0;
  std::string pointer;  // "/accessors/N"
  const Json* obj = nullptr;
  bool has_count = false;
  uint64_t count = 0;
  bool has_type = false;
  std::string type;
  bool has_component_type = false;
  uint64_t component_type = 0;
  bool has_buffer_view = false;
  bool has_byte_offset = false;
  bool has_sparse = false;
  bool normalized = false;
};
AccessorFacts ReadAccessor(RuleContext* ctx, const Json& ref, const std::string& ref_pointer);

// Accessor rules. `ref_pointer` is where the primitive references the
// accessor; `stream` is null when the stream did not decode (then only the
// rules that need no decoded data run).
void CheckPositionAccessor(RuleContext* ctx, const AccessorFacts& a, const std::string& ref_pointer,
                           const DecodedStream* stream);
void CheckIndicesAccessor(RuleContext* ctx, const AccessorFacts& a, const std::string& ref_pointer,
                          const DecodedStream* stream);
void CheckVertexCountAccessor(RuleContext* ctx, const AccessorFacts& a, const std::string& ref_pointer,
                              const DecodedStream* stream);
// The accessor of stream attribute `id` (1..): the stream's format, the
// decoded count and bounds, no data when the extension is required.
void CheckStreamAttributeAccessor(RuleContext* ctx, const AccessorFacts& a, const std::string& ref_pointer,
                                  const std::string& semantic, uint64_t id, const DecodedStream* stream);

// Compares the uncompressed fallback data of a POSITION (role "POSITION") or
// indices (role "indices") accessor that has a bufferView with the decoded
// stream; reports EXT_BSPLINE_FALLBACK_MISMATCH at the first difference, or
// the reason the data cannot be read. The accessor's format and count must
// already match the stream.
void CheckFallback(RuleContext* ctx, const AccessorFacts& a, const char* role, const DecodedStream& stream);

// Finds the first index of `mesh` that is >= its vertex count, storing it in
// `out`. Decode() guarantees there is none; the validator checks anyway.
void FindIndexOutOfRange(const Mesh& mesh, DecodedStream* out);

// Shortest decimal text that reads back as the same double / float.
std::string FormatDouble(double v);
std::string FormatFloat(float v);

}  // namespace splinemesh::validator

#endif  // SPLINEMESH_VALIDATOR_RULES_H_
