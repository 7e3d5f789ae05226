// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// EXT_meshopt_compression bufferViews, through libmeshoptimizer's codecs and
// filters:
//  - decoding them to ordinary data, so that gltfpack's output (and ours
//    with --compress-animation) can be read, re-encoded and measured;
//  - choosing how animation samplers and skins' inverse bind matrices are
//    stored compressed (encode --compress-animation), as gltfpack does:
//    key times and matrices with the lossless vertex codec, rotations with
//    the quaternion filter, translations and scales with the exponential
//    filter. Morph target weights stay exact.
#ifndef SPLINEMESH_CONVERTER_MESHOPT_VIEWS_H_
#define SPLINEMESH_CONVERTER_MESHOPT_VIEWS_H_

#include <tiny_gltf.h>

#include <string>
#include <vector>

#include "gltf_io.h"
#include "splinemesh/status.h"

namespace splinemesh {

constexpr const char* kMeshoptExtensionName = "EXT_meshopt_compression";

// Replaces every bufferView with EXT_meshopt_compression by a plain view of
// its decoded bytes (on a new buffer), and drops the extension from the
// model's lists. Malformed data, or parameters the extension does not allow,
// fail with a message naming the view. `*decoded` counts the views.
// KHR_meshopt_compression (a later codec version) is refused.
Status DecodeMeshoptViews(tinygltf::Model* m, int* decoded);

// Bits of the lossy filters; 0 keeps the floats exact (lossless codec only).
struct AnimationBits {
  int rotation = 12;     // quaternion filter, 4..16 (gltfpack -ar)
  int translation = 16;  // exponential filter's mantissa, 1..24 (gltfpack -at)
  int scale = 16;        // (gltfpack -as)
};

struct AnimationCompressionReport {
  size_t accessors = 0;             // accessors stored compressed
  size_t raw_bytes = 0;             // their dense bytes before
  size_t compressed_bytes = 0;      // the compressed views' bytes
  std::vector<std::string> notes;   // what stayed as it was, and why
};

// Puts the animation and skin accessors of `m` that nothing else uses into
// `pending->meshopt_views` (grouped by layout, so that similar data shares
// one compressed view), changing rotations' component type to normalized
// short when the quaternion filter applies. Finalize then writes them.
Status PlanAnimationCompression(tinygltf::Model* m, const AnimationBits& bits, PendingData* pending,
                                AnimationCompressionReport* report);

// The EXT_meshopt_compression vertex codec over `bytes` (count x stride).
std::vector<uint8_t> MeshoptEncodeAttributes(const std::vector<uint8_t>& bytes, size_t count, int stride);

}  // namespace splinemesh

#endif  // SPLINEMESH_CONVERTER_MESHOPT_VIEWS_H_
