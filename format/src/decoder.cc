// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Decoder pipeline: sections -> header -> connectivity -> topology -> geometry.
#include <memory>
#include <string>

#include "attributes/attributes.h"
#include "bspline/geometry_bspline.h"
#include "connectivity/tg_coder.h"
#include "connectivity/topology.h"
#include "container/byte_io.h"
#include "container/stream_format.h"
#include "core/stage_clock.h"
#include "refine/refine.h"
#include "splinemesh/splinemesh.h"
#include "tg/geometry_tg.h"

namespace splinemesh {

namespace {

Result<Mesh> DecodeStages(const uint8_t* data, size_t size, const DecodeOptions& options, StageClock* clock) {
  std::vector<Section> sections;
  int minor = 0;
  SM_RETURN_IF_ERROR(ReadSections(data, size, &sections, &minor, options.allow_prefix));
  StreamHeader header;
  SM_RETURN_IF_ERROR(ReadHeader(*FindSection(sections, kSectionHeader), &header));
  clock->Lap(&DecodeTimings::sections);

  const Section& cs = *FindSection(sections, kSectionConnectivity);
  ByteReader cr(cs.data, cs.size, "connectivity");
  TgConnectivity tg;
  SM_RETURN_IF_ERROR(DecodeTgConnectivity(&cr, &tg));

  const Section& ts = *FindSection(sections, kSectionTopology);
  ByteReader tr(ts.data, ts.size, "topology");
  Layout layout;
  SM_RETURN_IF_ERROR(
      DecodeTopology(&tr, tg, header.num_vertices, header.num_faces, header.num_welded, &layout));
  SM_RETURN_IF_ERROR(CheckConsumed(tr, "topology"));
  clock->Lap(&DecodeTimings::connectivity);

  std::vector<float> welded_positions;
  const Section* as = FindSection(sections, kSectionAttributes);
  SurfaceFrames frames;  // mode bspline with attributes: what their predictions read
  if (header.mode == GeometryMode::kBspline && as != nullptr) {
    // The surface normals cost a decode of the first layer: only for a
    // section that predicts from them (DecodeAttributes checks the header).
    ByteReader peek(as->data, as->size, "attributes");
    AttributesHeader ah;
    frames.with_normals = false;
    if (ah.Read(&peek, minor).ok()) {
      for (const AttributeHeader& a : ah.attributes) {
        frames.with_normals |= (a.predictor & ~kPredictCopiesFlag) == uint8_t(AttributePredictor::kSurfaceNormal);
      }
    }
  }
  if (header.mode == GeometryMode::kBspline) {
    const Section* ps = FindSection(sections, kSectionPatches);
    const Section* ks = FindSection(sections, kSectionControl);
    const Section* rs = FindSection(sections, kSectionRefine);
    if (ps == nullptr || ks == nullptr) return Corrupt("stream: missing B-spline sections");
    ByteReader pr(ps->data, ps->size, "patches");
    ByteReader kr(ks->data, ks->size, "control");
    std::unique_ptr<ByteReader> rr;
    if (rs != nullptr) rr = std::make_unique<ByteReader>(rs->data, rs->size, "refine");
    SM_RETURN_IF_ERROR(DecodeGeometryBspline(&pr, &kr, rr.get(), minor, (rs ? rs : ks)->truncated, tg, layout,
                                             options, &welded_positions, nullptr, as ? &frames : nullptr, clock));
  } else {
    const Section* gs = FindSection(sections, kSectionGeometryTg);
    if (gs == nullptr) {
      if (layout.num_welded > 0) return Corrupt("stream: missing section geometry_tg");
    } else {
      ByteReader gr(gs->data, gs->size, "geometry");
      SM_RETURN_IF_ERROR(DecodeGeometryTg(&gr, tg, layout, &welded_positions));
    }
    clock->Lap(&DecodeTimings::geometry_tg);
  }

  Mesh mesh;
  mesh.positions = OutputPositions(layout, welded_positions, header.num_vertices);
  mesh.indices = std::move(layout.output_faces);
  if (as != nullptr) {
    ByteReader ar(as->data, as->size, "attributes");
    AttributeGeometry geometry;
    std::vector<double> surface_normals;
    if (header.mode == GeometryMode::kTg) {
      geometry.positions = &mesh.positions;
    } else {
      if (frames.with_normals) {
        surface_normals = OutputNormals(layout, frames.normals);
        geometry.surface_normals = &surface_normals;
      }
      geometry.corner_uv = &frames.corner_uv;
    }
    SM_RETURN_IF_ERROR(DecodeAttributes(&ar, minor, mesh.indices, LaterCopies(layout), geometry, &mesh.attributes));
  }
  clock->Lap(&DecodeTimings::attributes);
  return mesh;
}

}  // namespace

Result<Mesh> Decode(const uint8_t* data, size_t size, const DecodeOptions& options) {
  StageClock clock(options.timings);
  Result<Mesh> mesh = DecodeStages(data, size, options, &clock);
  clock.Finish();
  return mesh;
}

}  // namespace splinemesh
