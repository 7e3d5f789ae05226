// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// glTF models in and out of EXT_bspline_mesh_compression.
//
// Encoding compresses the positions, the triangles and every other vertex
// attribute of each triangle primitive into a stream (stream 1.3's
// attributes section; matrices, and with --raw-attributes everything, stay
// ordinary accessors rewritten in decoded vertex order, as do morph
// targets). Points without indices become a stream of vertices without
// faces (mode tg). Primitives that are lines, indexed points or have no
// POSITION are left as they were,
// with a note. Strips and fans become triangle lists, primitives without
// indices get them. KHR_draco_mesh_compression input is decoded (libdraco)
// first, and so is EXT_bspline_mesh_compression input, and
// EXT_meshopt_compression bufferViews (libmeshoptimizer).
//
// Every compressed primitive is decoded again before the model is returned
// and its triangles compared with the input's: a mismatch is an internal
// error, never silently wrong output.
#ifndef SPLINEMESH_CONVERTER_GLTF_TRANSCODE_H_
#define SPLINEMESH_CONVERTER_GLTF_TRANSCODE_H_

#include <tiny_gltf.h>

#include <functional>
#include <string>
#include <vector>

#include "geometry_choice.h"
#include "meshopt_views.h"
#include "splinemesh/splinemesh.h"

namespace splinemesh {

constexpr const char* kExtensionName = "EXT_bspline_mesh_compression";
constexpr const char* kDracoExtensionName = "KHR_draco_mesh_compression";

struct PrimitiveReport {
  int mesh = 0, primitive = 0;
  bool compressed = false;
  bool shares_stream = false;   // refers to the stream of an earlier primitive with the same accessors
  std::string note;             // why it was left alone, if it was
  uint32_t vertices = 0, faces = 0;
  size_t stream_bytes = 0;      // compressed stream
  size_t raw_bytes = 0;         // float positions + 32-bit indices it replaces
  double encode_ms = 0, decode_ms = 0;  // of the stream written
  double choose_ms = 0;                 // all the encodes and measurements that chose it
  StreamStats stats;
  // The stream's attributes: semantic and coding, in stream order (id k + 1).
  std::vector<std::pair<std::string, AttributeStats>> attributes;
  // Per stream attribute, the decoded values against the input's: normals
  // and tangents the angle in degrees, other kinds the difference per
  // component (texture coordinates in units of their range's largest
  // side); max and mean over the vertices.
  struct AttributeError {
    double max = 0, mean = 0;
    bool angle = false;
    // Texture coordinates: the largest texture bound to this set (0 when
    // none, or its image's size is not known), and the error in its texels
    // (per vertex the larger of |du| x width and |dv| x height).
    int texture_width = 0, texture_height = 0;
    double texel_max = 0, texel_mean = 0;
  };
  std::vector<AttributeError> attribute_errors;
  // Mode bspline: stream prefix bytes holding layers 1..K, and per layer the
  // largest and RMS distance of a decoded vertex from its input position,
  // relative to the diagonal of the input's bounding box.
  std::vector<size_t> layer_prefix;
  std::vector<double> layer_max_error, layer_rms_error;
  GeometryMode mode = GeometryMode::kTg;  // what the primitive was coded with
  int position_bits = 0;                  // mode tg
  std::string choice;                     // why that mode and rate (auto, --max-error)
  // Surface distortion against the input, per layer (bspline) or one entry
  // (tg), when it was measured (auto mode, --max-error, or a report).
  std::vector<Distortion> distortion;
  // Encoding only: decoded vertex i is vertex vertex_order[i] of the input
  // accessors; decoded triangle j is input triangle face_map[j] (counted in
  // the input's triangle list, after any strip or fan conversion).
  std::vector<uint32_t> vertex_order;
  std::vector<uint32_t> face_map;
};

struct TranscodeReport {
  std::vector<PrimitiveReport> primitives;
  std::vector<std::string> notes;  // model-level notes for the user
  AnimationCompressionReport animation;  // encode --compress-animation
  int meshopt_views_decoded = 0;         // EXT_meshopt_compression input
};

// Quantization bits of float attributes by kind, Draco's option names
// (--qn, --qtg, --qt, --qc, --qw, --qg); 0 keeps them bit-exact. The
// defaults are gltf-transform's Draco defaults (tangents as normals).
struct AttributeBits {
  int normal = 10, tangent = 10, texcoord = 12, color = 8, weights = 12, generic = 12;
};

struct ModelEncodeOptions {
  EncodeOptions codec;
  AttributeBits attribute_bits;
  bool raw_attributes = false;  // keep every attribute but POSITION an ordinary accessor
  // Keep vertices that no triangle of their primitive uses (by default they
  // are removed, and the report says how many).
  bool keep_unused = false;
  GeometryGoal goal;  // auto mode, --max-error, measuring for reports
  // Store animation samplers and inverse bind matrices with
  // EXT_meshopt_compression (see meshopt_views.h).
  bool compress_animation = false;
  AnimationBits animation_bits;
  // Called before each primitive is encoded (what is being done, for a
  // progress line); may be empty.
  std::function<void(const std::string&)> progress;
};

Result<tinygltf::Model> EncodeModel(const tinygltf::Model& in, const ModelEncodeOptions& options,
                                    TranscodeReport* report);

// Decodes every primitive that uses the extension (and KHR_draco_mesh_compression),
// and every EXT_meshopt_compression bufferView.
// `layers`: bspline layers to decode (0: all); `prefix_bytes` > 0: decode
// each bspline stream from only its first prefix_bytes bytes (prefix mode).
Result<tinygltf::Model> DecodeModel(const tinygltf::Model& in, TranscodeReport* report, int layers = 0,
                                    size_t prefix_bytes = 0);

}  // namespace splinemesh

#endif  // SPLINEMESH_CONVERTER_GLTF_TRANSCODE_H_
