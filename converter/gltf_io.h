// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// glTF / GLB reading and writing through tinygltf, and bounds-checked
// accessor access. Images are never decoded or re-encoded: their bytes are
// carried as they are (a dangling image URI is kept, with a note).
#ifndef SPLINEMESH_CONVERTER_GLTF_IO_H_
#define SPLINEMESH_CONVERTER_GLTF_IO_H_

#include <tiny_gltf.h>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "splinemesh/status.h"

namespace splinemesh {

struct LoadedModel {
  tinygltf::Model model;
  std::string base_dir;             // directory of the input file, for external resources
  std::vector<std::string> notes;   // warnings worth telling the user
};

// Where external resources may be read from (resource_paths.h).
struct ResourcePolicy {
  std::string root;  // empty: the input file's folder (base_dir)
  // An image outside the root (or with a scheme) is kept as a URI reference,
  // not read, with a note, instead of failing the load. (A buffer never is:
  // its data is needed.)
  bool keep_external = false;
};

// Reads .gltf or .glb (by content: GLB starts with "glTF"). Buffers and
// images are read only inside the policy's root: another URI (a scheme, an
// absolute path, a `..` or a symbolic link that leaves the root) is an error
// naming it.
Result<LoadedModel> LoadGltf(const std::string& path, const ResourcePolicy& policy = {});
// The same from bytes in memory; external resources are read relative to
// `base_dir`; `name` is used in messages. Safe on untrusted input.
Result<LoadedModel> LoadGltfFromBytes(std::string bytes, const std::string& base_dir, const std::string& name,
                                      const ResourcePolicy& policy = {});

// Writes .glb or .gltf (by extension). A .gltf gets its buffer in
// "<stem>.bin" next to it and its external images written beside it from
// the bytes the loader read, at their URIs (by file name when a URI would
// leave the output's folder; an existing file is never overwritten). A .glb
// embeds every image whose bytes are known. Appends notes about anything it
// could not carry.
Status SaveGltf(tinygltf::Model model, const std::string& path, std::vector<std::string>* notes);

// Bytes per component, components per element; 0 for an unknown value.
int ComponentSize(int component_type);
int ComponentCount(int type);

// Dense element bytes of an accessor (count x element size), with
// byteStride applied and sparse values substituted. Fails on any reference
// or range that does not fit the buffers.
Result<std::vector<uint8_t>> ReadAccessorBytes(const tinygltf::Model& m, int accessor);
// The same as floats (normalized integers mapped as the glTF spec says).
Result<std::vector<float>> ReadAccessorFloats(const tinygltf::Model& m, int accessor);
// Index data as 32-bit values (scalar unsigned accessors only).
Result<std::vector<uint32_t>> ReadIndices(const tinygltf::Model& m, int accessor);

// Per-component min / max of dense float data with `n` components.
void ComputeMinMax(const std::vector<float>& data, int n, std::vector<double>* min, std::vector<double>* max);
// Per-component min / max of dense accessor bytes, as doubles.
void ComputeMinMaxBytes(const std::vector<uint8_t>& bytes, int component_type, int n, bool normalized,
                        std::vector<double>* min, std::vector<double>* max);

// New data for an output model, attached when it is finalized.
struct PendingData {
  // Accessor -> its new dense bytes (the accessor's layout, tightly packed).
  // Vertex attributes are padded to 4-byte elements when needed.
  struct AccessorData {
    std::vector<uint8_t> bytes;
    int target = 0;  // 34962 vertex data, 34963 indices, 0 other
  };
  std::map<int, AccessorData> accessors;
  // Streams for primitive extensions: the extension object gets "bufferView".
  struct Stream {
    int mesh, primitive;
    std::string extension;
    std::vector<uint8_t> bytes;
    // Other primitives that refer to the same stream (the same geometry).
    std::vector<std::pair<int, int>> also;
  };
  std::vector<Stream> streams;
  // EXT_meshopt_compression views (mode ATTRIBUTES): the accessors' dense
  // bytes after the filter, one after another, and the codec's output.
  // Finalize stores `compressed` in the buffer and gives the view a fallback
  // buffer without data.
  struct MeshoptView {
    std::string filter = "NONE";
    int stride = 0;
    size_t count = 0;
    std::vector<uint8_t> bytes, compressed;
    std::vector<std::pair<int, size_t>> accessors;  // accessor, byte offset in the view
  };
  std::vector<MeshoptView> meshopt_views;
};

// extensionsUsed / extensionsRequired: add `name` once, or remove it.
void AddExtensionName(std::vector<std::string>* list, const std::string& name);
void RemoveExtensionName(std::vector<std::string>* list, const std::string& name);

// Rebuilds `out`'s bufferViews and buffers: one buffer holding the pending
// data and every bufferView of `in` that `out` still references (through
// accessors, sparse parts and images), 4-byte aligned. Views nothing
// references any more are dropped. `out` must have been copied from `in`.
// With meshopt views, a second buffer without data is their fallback
// (EXT_meshopt_compression's "fallback": true); SaveGltf writes it.
// Accessors of animation samplers, inverse bind matrices and indices whose
// view has a byteStride (which glTF 2.0 allows only for vertex attributes;
// the Khronos validator's *_WITH_BYTESTRIDE errors) get a tightly packed view
// of their own, the same values; a note in `notes` says how many.
Status Finalize(const tinygltf::Model& in, tinygltf::Model* out, PendingData pending,
                std::vector<std::string>* notes = nullptr);

}  // namespace splinemesh

#endif  // SPLINEMESH_CONVERTER_GLTF_IO_H_
