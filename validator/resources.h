// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Internal: buffer data for the buffer views the extension reads. Buffers are
// loaded lazily, once each, only when a rule needs their bytes, so a missing
// file matters only for buffers that hold streams. Sources: the GLB BIN chunk
// (buffer 0 without uri), base64 data URIs, and relative file URIs resolved
// against the asset's directory, inside the resource root.
#ifndef SPLINEMESH_VALIDATOR_RESOURCES_H_
#define SPLINEMESH_VALIDATOR_RESOURCES_H_

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "gltf_input.h"
#include "issue_sink.h"
#include "json_util.h"

namespace splinemesh::validator {

// The bytes of one buffer view.
struct ViewBytes {
  const uint8_t* data = nullptr;
  size_t size = 0;
  uint64_t buffer = 0;
  uint64_t offset_in_buffer = 0;
  std::optional<uint64_t> file_offset;  // where the view starts in the file (GLB BIN chunk only)
};

// Decodes standard base64 (RFC 4648, '=' padding optional). False on any
// other character or an impossible length.
bool DecodeBase64(const std::string& in, size_t begin, std::vector<uint8_t>* out);

// Decodes %XX escapes of a URI path. False on a malformed escape.
bool PercentDecode(const std::string& in, std::string* out);

class Resources {
 public:
  // `root` and `input` must outlive this object.
  // External buffers are read only inside `resource_root` (empty:
  // `base_dir`; converter/resource_paths.h).
  Resources(const Json& root, const GltfInput& input, std::string base_dir, IssueSink* sink,
            std::string resource_root = "")
      : root_(root), input_(input), base_dir_(std::move(base_dir)), resource_root_(std::move(resource_root)),
        sink_(sink) {}

  // The bytes of buffer view `index`, which must be an object in bufferViews.
  // Checks the view's buffer, byteOffset and byteLength and loads the buffer;
  // on any problem reports it (generic codes, at the view or the buffer) and
  // returns false.
  bool BufferViewBytes(uint64_t index, ViewBytes* out);

 private:
  struct Buffer {
    bool ok = false;
    std::vector<uint8_t> owned;  // decoded data URI or file contents
    const uint8_t* data = nullptr;
    size_t size = 0;
    std::optional<uint64_t> file_offset;
  };
  const Buffer& LoadBuffer(uint64_t index, const Json& buffer, uint64_t byte_length);
  bool LoadUri(const std::string& uri, const std::string& pointer, uint64_t byte_length, Buffer* b);

  const Json& root_;
  const GltfInput& input_;
  std::string base_dir_;
  std::string resource_root_;
  IssueSink* sink_;
  std::map<uint64_t, Buffer> buffers_;
};

}  // namespace splinemesh::validator

#endif  // SPLINEMESH_VALIDATOR_RESOURCES_H_
