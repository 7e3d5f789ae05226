// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Refinement layers (mode bspline, stream 1.2): after the control layers,
// per-vertex corrections that take the positions the surfaces give towards
// the input, as far as the encoder chose. Each vertex's corrections are
// expressed in a frame both sides know: the unit normal of the base mesh (the
// positions after every control layer) and two tangents. Three kinds of layer:
//
//   sparse  a significance bit per vertex, and for the significant ones a
//           correction in steps of `step` (the encoder flags the vertices
//           farther from the input than a threshold: the worst first);
//   cells   every vertex: a residual against a prediction (the current
//           position, plus the mean correction of the neighbours already
//           decoded in this layer with predictor 1), quantized with step_n
//           along the normal and step_t along the tangents; the vertex is then
//           known to lie in the cell (a box in its frame) around the
//           reconstruction;
//   split   every vertex's cell is split into 2^bits_n by 2^bits_t by 2^bits_t
//           (bit planes) and the part holding the vertex is coded.
//
// Any number of sparse layers, then at most one cells layer followed by split
// layers; 16 layers at most. After the cells layer the error of every vertex
// is at most half its cell's diagonal. Values are range coded with adaptive
// models; contexts come from the neighbours already decoded in the layer and
// from integers only, so a decoder stays in step with its encoder whatever
// its floating point does.
#ifndef SPLINEMESH_REFINE_REFINE_H_
#define SPLINEMESH_REFINE_REFINE_H_

#include <cstdint>
#include <vector>

#include "connectivity/surface.h"
#include "container/byte_io.h"
#include "splinemesh/status.h"

namespace splinemesh {

constexpr uint32_t kMaxRefineLayers = 16;

enum class RefineKind : uint8_t { kSparse = 0, kCells = 1, kSplit = 2 };

// Predictions of a vertex in cells and split layers, from the positions
// before the layer (y), the base (b: before any refinement) and the
// neighbours already decoded in the layer (x):
enum RefinePredictor : uint8_t {
  kPredictCurrent = 0,        // y(v)
  kPredictMeanCorrection = 1, // y(v) + mean over decoded neighbours u of x(u) - y(u)
  kPredictCorrectionParallelogram = 2,  // y(v) + mean over parallelograms (a, b, o) of the same difference
  kPredictParallelogramNormal = 3,      // the parallelograms' mean x(a) + x(b) - x(o), moved along the normal to y(v)
  kPredictParallelogramBase = 4,        // the same, moved along the normal to b(v)
  kPredictParallelogram = 5,            // the parallelograms' mean
  kPredictParallelogramHalfBase = 6,    // the parallelograms' mean, moved half way along the normal to b(v)
  kPredictParallelogramSubset = 7,      // cells only: the mean of a coded subset of the first 4 parallelograms
  kNumPredictors = 8,
};

// The axes of a cells layer's corrections: the base frame, or the normal
// of the faces across the vertex's parallelograms decoded in the layer
// (the base frame when there is none).
constexpr uint8_t kFrameBase = 0, kFrameLocal = 1;

struct RefineLayer {
  RefineKind kind = RefineKind::kCells;
  uint8_t predictor = 0;            // cells, split: a RefinePredictor
  uint8_t frame = kFrameBase;       // cells
  float step_n = 0, step_t = 0;     // sparse (step_n only), cells
  uint8_t bits_n = 0, bits_t = 0;   // split
};

// What both sides derive from the connectivity and the base positions.
struct RefineGeometry {
  std::vector<uint32_t> order;                // refinable welded vertices, in coding order
  std::vector<uint32_t> nbr_start, nbr;       // welded vertex -> refinable neighbours (CSR)
  std::vector<double> frame;                  // 9 per welded vertex: normal, tangent 1, tangent 2
  std::vector<uint32_t> par_start, par;       // welded vertex -> parallelograms (a, b, o), 3 ids each (CSR)
  uint32_t num_welded = 0;
};

// `surface`: faces over welded ids through its welded_of; `base`: welded
// positions after the control layers; `refinable`: per welded vertex;
// `order`: every welded vertex in coding order (mode tg's traversal).
RefineGeometry BuildRefineGeometry(const Surface& surface, const std::vector<float>& base,
                                   const std::vector<uint8_t>& refinable, const std::vector<uint32_t>& order);

// The encoder's plan, turned into layers by PlanRefinement.
struct RefinePlan {
  double step = 0;            // final step along the normal (input units); 0: no refinement
  int tangent_shift = 0;      // tangent steps are the normal's times 2^tangent_shift (0..4)
  int splits = 2;             // split layers after the cells layer, one bit each (0..8)
  double sparse_threshold = 0;  // > 0: first a sparse layer correcting the vertices farther than this
};

struct RefineEncoding {
  std::vector<uint8_t> section;                // the refine section payload
  std::vector<size_t> layer_end;               // payload bytes up to the end of each layer
  std::vector<std::vector<float>> decoded;     // welded positions after each layer
};

// Codes `plan` (checked; kInvalidArgument on bad values). `input`: the
// positions to approach; `base`: what the decoder has before refinement.
Status EncodeRefinement(const RefineGeometry& g, const std::vector<float>& input, const std::vector<float>& base,
                        const RefinePlan& plan, RefineEncoding* out);

// The section's header: its layers and where each ends in the payload.
struct RefineHeader {
  std::vector<RefineLayer> layers;
  std::vector<size_t> layer_end;   // bytes from the start of the section payload
};
Status ReadRefineHeader(ByteReader* r, RefineHeader* h);

// Decodes the first `layers` refinement layers (0: all) onto `positions`
// (welded, the base on entry). `truncated`: the section was cut short;
// decode the complete layers it holds (none when the cut is inside its
// header or first layer). Safe on untrusted input.
Status DecodeRefinement(const RefineGeometry& g, ByteReader* r, bool truncated, int layers,
                        std::vector<float>* positions);

}  // namespace splinemesh

#endif  // SPLINEMESH_REFINE_REFINE_H_
