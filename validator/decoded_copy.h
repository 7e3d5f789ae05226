// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Internal: the decoded copy that the Khronos glTF-Validator checks for the
// core glTF 2.0 rules. It is the input document with the data of every
// decodable compressed primitive filled in: each accessor of such a primitive
// that has no bufferView gets one, in a buffer appended after the asset's
// own, holding the decoded values in the accessor's declared format; the
// primitive loses the extension object, and the extension's declarations go
// once no primitive uses it. Nothing else changes, so that every index in the
// copy is the index in the original and the validator's JSON pointers name
// the same objects: only the appended buffer views and the buffer are new,
// and pointer_map takes them back to the accessor they were made for.
// Accessors with a bufferView (an uncompressed fallback) keep their data;
// EXT_BSPLINE_FALLBACK_MISMATCH compares it with the stream. Accessors with
// a byteOffset or sparse data, or whose format or count does not fit the
// stream (the extension's rules report why), are left as they are.
#ifndef SPLINEMESH_VALIDATOR_DECODED_COPY_H_
#define SPLINEMESH_VALIDATOR_DECODED_COPY_H_

#include <cstdint>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "gltf_input.h"
#include "json_util.h"

namespace splinemesh::validator {

struct DecodedStream;

// What the rules learnt about the data to fill in (RuleContext::plan).
struct CopyPlan {
  enum class Role { kPositions, kIndices, kAttribute };
  struct Fill {
    uint64_t accessor = 0;
    const DecodedStream* stream = nullptr;
    Role role = Role::kPositions;
    uint64_t attribute_id = 0;  // kAttribute: the stream attribute (1..)
  };
  std::vector<Fill> fills;
  // Compressed primitives whose stream decoded, as (mesh, primitive), and
  // the buffer views of their streams.
  std::vector<std::pair<uint64_t, uint64_t>> decoded_primitives;
  std::set<uint64_t> stream_views;
  uint64_t compressed_primitives = 0;  // all, decodable or not
};

struct DecodedCopy {
  bool rewritten = false;     // false: check the original bytes instead
  std::vector<uint8_t> file;  // the copy, GLB or JSON as the original
  std::string buffer_uri;     // the appended buffer's URI (an external file)
  std::string buffer_pointer;  // "/buffers/N": messages about it are about the copy only
  std::vector<uint8_t> buffer;
  // (pointer in the copy, pointer in the original): a message at the first,
  // or below it, is reported at the second.
  std::vector<std::pair<std::string, std::string>> pointer_map;
  std::set<uint64_t> stream_views;  // unused in the copy, used in the original
};

// Builds the copy of the document `root` read from `input`. Leaves
// copy->rewritten false when nothing decoded or the document's collections
// are not arrays (then the original is what the Khronos validator sees).
void BuildDecodedCopy(const Json& root, const GltfInput& input, const CopyPlan& plan, DecodedCopy* out);

// Every buffer and image URI of `root` that is not a data: URI, for the
// Khronos validator's resource list.
std::vector<std::string> ExternalUris(const Json& root);

}  // namespace splinemesh::validator

#endif  // SPLINEMESH_VALIDATOR_DECODED_COPY_H_
