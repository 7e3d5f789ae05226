// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Decoder pipeline: sections -> header -> connectivity -> topology -> geometry.
#include <memory>
#include <string>

#include "bspline/geometry_bspline.h"
#include "connectivity/tg_coder.h"
#include "connectivity/topology.h"
#include "container/byte_io.h"
#include "container/stream_format.h"
#include "refine/refine.h"
#include "splinemesh/splinemesh.h"
#include "tg/geometry_tg.h"

namespace splinemesh {

namespace {

const Section* Find(const std::vector<Section>& sections, uint8_t id) {
  for (const Section& s : sections) {
    if (s.id == id) return &s;
  }
  return nullptr;
}

// Every section payload must be consumed exactly.
Status CheckConsumed(const ByteReader& r, const char* name) {
  if (r.remaining() != 0) {
    return Corrupt(std::string(name) + ": " + std::to_string(r.remaining()) + " bytes left unread");
  }
  return Status::Ok();
}

}  // namespace

Result<Mesh> Decode(const uint8_t* data, size_t size, const DecodeOptions& options) {
  std::vector<Section> sections;
  SM_RETURN_IF_ERROR(ReadSections(data, size, &sections, nullptr, options.allow_prefix));
  StreamHeader header;
  SM_RETURN_IF_ERROR(ReadHeader(*Find(sections, kSectionHeader), &header));

  const Section& cs = *Find(sections, kSectionConnectivity);
  ByteReader cr(cs.data, cs.size, "connectivity");
  TgConnectivity tg;
  SM_RETURN_IF_ERROR(DecodeTgConnectivity(&cr, &tg));

  const Section& ts = *Find(sections, kSectionTopology);
  ByteReader tr(ts.data, ts.size, "topology");
  Layout layout;
  SM_RETURN_IF_ERROR(
      DecodeTopology(&tr, tg, header.num_vertices, header.num_faces, header.num_welded, &layout));
  SM_RETURN_IF_ERROR(CheckConsumed(tr, "topology"));

  std::vector<float> welded_positions;
  if (header.mode == GeometryMode::kBspline) {
    const Section* ps = Find(sections, kSectionPatches);
    const Section* ks = Find(sections, kSectionControl);
    const Section* rs = Find(sections, kSectionRefine);
    if (ps == nullptr || ks == nullptr) return Corrupt("stream: missing B-spline sections");
    ByteReader pr(ps->data, ps->size, "patches");
    ByteReader kr(ks->data, ks->size, "control");
    std::unique_ptr<ByteReader> rr;
    if (rs != nullptr) rr = std::make_unique<ByteReader>(rs->data, rs->size, "refine");
    SM_RETURN_IF_ERROR(DecodeGeometryBspline(&pr, &kr, rr.get(), (rs ? rs : ks)->truncated, tg, layout,
                                             options.layers, &welded_positions));
  } else {
    const Section* gs = Find(sections, kSectionGeometryTg);
    if (gs == nullptr) {
      if (layout.num_welded > 0) return Corrupt("stream: missing section geometry_tg");
    } else {
      ByteReader gr(gs->data, gs->size, "geometry");
      SM_RETURN_IF_ERROR(DecodeGeometryTg(&gr, tg, layout, &welded_positions));
    }
  }

  Mesh mesh;
  mesh.positions.resize(size_t(header.num_vertices) * 3);
  for (uint32_t w = 0; w < layout.num_welded; ++w) {
    for (uint32_t v = layout.first_output[w]; v < layout.first_output[w + 1]; ++v) {
      for (int k = 0; k < 3; ++k) mesh.positions[3 * v + k] = welded_positions[3 * w + k];
    }
  }
  mesh.indices = std::move(layout.output_faces);
  return mesh;
}

Result<StreamStats> Inspect(const uint8_t* data, size_t size) {
  std::vector<Section> sections;
  SM_RETURN_IF_ERROR(ReadSections(data, size, &sections));
  StreamHeader header;
  SM_RETURN_IF_ERROR(ReadHeader(*Find(sections, kSectionHeader), &header));
  StreamStats stats;
  stats.num_vertices = header.num_vertices;
  stats.num_faces = header.num_faces;
  stats.welded_vertices = header.num_welded;
  stats.mode = header.mode;
  size_t prev_end = 0;
  for (const Section& s : sections) {
    const size_t end = s.offset + s.size;
    stats.sections.push_back({s.id == kSectionHeader ? "header" : SectionName(s.id), end - prev_end});
    prev_end = end;
  }
  {
    const Section& cs = *Find(sections, kSectionConnectivity);
    ByteReader r(cs.data, cs.size, "connectivity");
    uint64_t v = 0, d = 0, f = 0, c = 0;
    SM_RETURN_IF_ERROR(r.GetVarint(&v));
    SM_RETURN_IF_ERROR(r.GetVarint(&d));
    SM_RETURN_IF_ERROR(r.GetVarint(&f));
    SM_RETURN_IF_ERROR(r.GetVarint(&c));
    stats.manifold_vertices = uint32_t(v - d);
    stats.dummy_vertices = uint32_t(d);
    stats.components = uint32_t(c);
  }
  {
    const Section& ts = *Find(sections, kSectionTopology);
    ByteReader r(ts.data, ts.size, "topology");
    uint64_t g = 0, l = 0, dg = 0;
    SM_RETURN_IF_ERROR(r.GetVarint(&g));
    SM_RETURN_IF_ERROR(r.GetVarint(&l));
    SM_RETURN_IF_ERROR(r.GetVarint(&dg));
    stats.non_manifold_copies = uint32_t(g);
    stats.loose_vertices = uint32_t(l);
    stats.degenerate_faces = uint32_t(dg);
    stats.manifold_vertices -= uint32_t(g);
  }
  stats.seam_vertices = header.num_vertices - header.num_welded;
  if (header.mode == GeometryMode::kBspline) {
    // The layer table: patches count from the patches section, then the
    // control header (flags, gutter, box, residual range, corner precision,
    // length-prefixed corner payload) and the table itself.
    const Section* ps = Find(sections, kSectionPatches);
    const Section* ks = Find(sections, kSectionControl);
    ByteReader pr(ps->data, ps->size, "patches");
    uint64_t patches = 0, grid = 0;
    uint8_t degree = 0;
    SM_RETURN_IF_ERROR(pr.GetVarint(&patches));
    SM_RETURN_IF_ERROR(pr.GetU8(&degree));
    SM_RETURN_IF_ERROR(pr.GetVarint(&grid));
    stats.bspline.grid = uint32_t(std::min<uint64_t>(grid, UINT32_MAX));
    ByteReader kr(ks->data, ks->size, "control");
    const uint8_t* skip;
    if (patches > ks->size) return Corrupt("control: more patches than bytes");
    SM_RETURN_IF_ERROR(kr.GetBytes(2 + 16 + 4 + 1, &skip));
    uint64_t corner_size = 0;
    SM_RETURN_IF_ERROR(kr.GetCount(kr.remaining(), &corner_size, "corner bytes"));
    SM_RETURN_IF_ERROR(kr.GetBytes(size_t(corner_size), &skip));
    uint64_t layers = 0;
    SM_RETURN_IF_ERROR(kr.GetVarint(&layers));
    if (layers > 16) return Corrupt("control: bad layer count");
    std::vector<uint32_t> ends;
    for (uint64_t k = 0; k < layers; ++k) {
      uint64_t e = 0;
      SM_RETURN_IF_ERROR(kr.GetVarint(&e));
      ends.push_back(uint32_t(std::min<uint64_t>(e, UINT32_MAX)));
    }
    const size_t codestream = ks->offset + kr.position();
    stats.bspline.layer_bytes = ends;
    for (uint32_t e : ends) stats.bspline.layer_prefix.push_back(codestream + e);
    stats.bspline.patches = uint32_t(patches);
    if (const Section* rs = Find(sections, kSectionRefine); rs != nullptr) {
      ByteReader rr(rs->data, rs->size, "refine");
      RefineHeader h;
      SM_RETURN_IF_ERROR(ReadRefineHeader(&rr, &h));
      for (size_t e : h.layer_end) stats.bspline.layer_prefix.push_back(rs->offset + e);
      stats.bspline.refine_layers = uint32_t(h.layers.size());
    }
  }
  if (const Section* gs = Find(sections, kSectionGeometryTg); gs != nullptr && gs->size > 0) {
    stats.position_bits = gs->data[0];
  }
  return stats;
}

}  // namespace splinemesh
