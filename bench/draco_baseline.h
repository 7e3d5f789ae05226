// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Draco through libdraco, configured as `draco_encoder -cl N -qp Q` does:
// edgebreaker, speed 10 - N, positions quantized to Q bits.
#ifndef SPLINEMESH_BENCH_DRACO_BASELINE_H_
#define SPLINEMESH_BENCH_DRACO_BASELINE_H_

#include <cstdint>
#include <vector>

#include "splinemesh/splinemesh.h"

namespace splinemesh {

// Encodes positions and triangles only. Returns an empty vector on failure.
std::vector<uint8_t> DracoEncode(const Mesh& mesh, int compression_level, int qp);
// Decodes a Draco mesh; false on failure.
bool DracoDecode(const std::vector<uint8_t>& bytes, Mesh* mesh);

}  // namespace splinemesh

#endif  // SPLINEMESH_BENCH_DRACO_BASELINE_H_
