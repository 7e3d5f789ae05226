// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// The patches section of a bspline stream (spec/README.md, "Patches
// section"): which faces form which patch, where each patch is cut to a disc,
// the B-spline parameters, the loose vertices and the connected components
// coded in mode tg instead of as surfaces.
//
//   header       PatchesHeader (patch count, degree, grid, stretch steps)
//   loose        varint count; if > 0: Box (3 f32 min, f32 range), u16 x 3 each
//   tg           varint count; varint id gaps; if > 0: varint size, geometry_tg payload
//   labels       range coded to the end of the section: the patch labels
//                (1.8: the patch boundaries and a label per region; 1.7 and
//                earlier: the patch of every surface face), then every
//                patch's cut paths (1.8: each first vertex among the patch's
//                border vertices where it is one) (CodePatchLabels)
#ifndef SPLINEMESH_BSPLINE_PATCHES_SECTION_H_
#define SPLINEMESH_BSPLINE_PATCHES_SECTION_H_

#include <cstdint>
#include <vector>

#include "connectivity/surface.h"
#include "connectivity/tg_coder.h"
#include "connectivity/topology.h"
#include "container/byte_io.h"
#include "splinemesh/status.h"

namespace splinemesh {

constexpr uint32_t kMaxGrid = 64;        // control points per side
constexpr int kMaxStretchSteps = 64;
// The stream minor version from which the patch labels are coded as patch
// boundaries (every bspline stream the encoder writes).
constexpr int kPatchBoundariesMinor = 8;

struct PatchesHeader {
  uint32_t num_patches = 0;
  uint8_t degree = 2;
  uint32_t grid = 24;
  uint8_t stretch_steps = 0;

  void Write(ByteWriter* w) const;
  // Checks every field's range; `max_patches` caps the patch count (the
  // surface's faces, at least 1). Safe on untrusted input.
  Status Read(ByteReader* r, uint64_t max_patches);
};

// The split of the surface between patches and mode tg: whole connected
// components too small for a patch are coded with the tg geometry coder.
struct ComponentSplit {
  Surface full;                         // every surface face
  std::vector<uint32_t> component;      // per face of `full`
  uint32_t num_components = 0;
  std::vector<uint32_t> tg_components;  // increasing ids
  std::vector<uint8_t> tg_vertex;       // per welded vertex: in a tg component
};

// `full` and `component` from the connectivity; no tg component yet.
ComponentSplit SplitComponents(const TgConnectivity& tg, const Layout& layout);

// What both sides know once the connectivity and the patches section are
// decoded.
struct Patches {
  Surface surface;                 // the faces the patches partition (no tg component)
  uint32_t num_patches = 0;
  int degree = 2;
  uint32_t grid = 24;
  int stretch_steps = 0;
  std::vector<uint32_t> face_patch;  // per face of `surface`
  std::vector<uint8_t> cut;          // per corner of `surface`: the opposite edge is cut
  std::vector<uint32_t> loose;       // welded vertices no surface face uses, increasing
  ComponentSplit split;

  PatchesHeader header() const {
    return {num_patches, uint8_t(degree), grid, uint8_t(stretch_steps)};
  }
};

// Sets split.tg_vertex and `surface` (the faces outside tg components) from
// split.tg_components.
void ApplySplit(Patches* P, uint32_t num_welded);

// The welded vertices no face of `full` uses, increasing (Patches::loose).
std::vector<uint32_t> LooseVertices(const Surface& full, uint32_t num_welded);

// Cut paths of every patch: per patch, paths of surface vertex ids along
// patch edges (as SegmentSurface gives them).
using CutPaths = std::vector<std::vector<std::vector<VertexId>>>;

// Writes the section as version 1.8 codes it (kPatchBoundariesMinor). `positions`: welded positions (loose vertices are
// quantized from them); `tg_payload`: geometry_tg of the tg components (when
// there are some).
Status WritePatchesSection(const Patches& P, const CutPaths& paths, const std::vector<float>& positions,
                           const std::vector<uint8_t>& tg_payload, ByteWriter* w);

// The loose vertices' positions as the section stores them (16 bits on
// their box), for the encoder's picture of what the decoder has.
std::vector<float> LooseAsDecoded(const Patches& P, const std::vector<float>& positions);

// What the section says beyond `Patches`, for reports.
struct PatchesInfo {
  uint32_t cut_paths = 0, cut_edges = 0;
  uint32_t tg_vertices = 0;
};

// Reads the section of a stream of version 1.`minor` into `P` and the
// welded positions it gives (loose and tg component vertices; 0 elsewhere)
// into `fixed`, 3 per welded vertex. Safe on untrusted input.
Status ReadPatchesSection(ByteReader* r, int minor, const TgConnectivity& tg, const Layout& layout, Patches* P,
                          std::vector<float>* fixed, PatchesInfo* info = nullptr);

// The range-coded part of the section alone (the patch labels, then the
// cut paths), as a stream of version 1.`minor` codes it (labels face by
// face before 1.8, as boundaries from 1.8; paths' first vertices on the
// border from 1.8): what Write/ReadPatchesSection code last, and what tests
// and benches call alone. `face_patch`: per face of `s`,
// labels numbered in order of their first face, every one of
// 0 .. num_patches - 1 used; `paths`: per patch, walks along edges inside it
// (null: none).
Status EncodePatchLabels(const Surface& s, uint32_t num_patches, const std::vector<uint32_t>& face_patch, int minor,
                         std::vector<uint8_t>* out, const CutPaths* paths = nullptr);
// Decodes them, and the corners whose opposite edge the paths cut (`cut`,
// optional); the data must be consumed exactly. Safe on untrusted data for
// a consistent surface (`opposite` symmetric, as BuildSurface makes it from
// decoded connectivity); the surface itself is trusted.
Status DecodePatchLabels(const uint8_t* data, size_t size, const Surface& s, uint32_t num_patches, int minor,
                         std::vector<uint32_t>* face_patch, CutPaths* paths = nullptr,
                         std::vector<uint8_t>* cut = nullptr);

}  // namespace splinemesh

#endif  // SPLINEMESH_BSPLINE_PATCHES_SECTION_H_
