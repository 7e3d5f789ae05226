// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Inspect: what a stream holds, from its section headers (each read by the
// section's own reader) and, with InspectDepth::kStructure, from its decoded
// connectivity, topology and patches sections.
#include <algorithm>
#include <string>

#include "attributes/attributes.h"
#include "bspline/control_section.h"
#include "bspline/patch_disc.h"
#include "bspline/patches_section.h"
#include "connectivity/tg_coder.h"
#include "connectivity/topology.h"
#include "container/byte_io.h"
#include "container/stream_format.h"
#include "refine/refine.h"
#include "splinemesh/splinemesh.h"

namespace splinemesh {

namespace {

// Patch faces and boundary lengths from a decoded patches section.
void PatchShapes(const Patches& P, BsplineStats* b) {
  const std::vector<std::vector<FaceId>> faces = FacesByPatch(P.face_patch, P.num_patches);
  for (uint32_t p = 0; p < P.num_patches; ++p) {
    b->patch_faces.push_back(uint32_t(faces[p].size()));
    const PatchDisc d = BuildPatchDisc(P.surface, P.face_patch, p, faces[p], P.cut);
    b->patch_boundary.push_back(d.loops.empty() ? 0 : uint32_t(d.loops[0].size()));
  }
}

}  // namespace

Result<StreamStats> Inspect(const uint8_t* data, size_t size, InspectDepth depth) {
  std::vector<Section> sections;
  int minor = 0;
  SM_RETURN_IF_ERROR(ReadSections(data, size, &sections, &minor));
  StreamHeader header;
  SM_RETURN_IF_ERROR(ReadHeader(*FindSection(sections, kSectionHeader), &header));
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
  const Section& cs = *FindSection(sections, kSectionConnectivity);
  const Section& ts = *FindSection(sections, kSectionTopology);
  ByteReader cr(cs.data, cs.size, "connectivity");
  ByteReader tr(ts.data, ts.size, "topology");
  ConnectivityHeader ch;
  SM_RETURN_IF_ERROR(ch.Read(&cr));
  TopologyHeader th;
  SM_RETURN_IF_ERROR(th.Read(&tr, ch.num_vertices, header.num_welded, header.num_faces));
  stats.dummy_vertices = uint32_t(ch.num_dummies);
  stats.components = uint32_t(ch.num_components);
  stats.manifold_vertices = uint32_t(ch.num_vertices - ch.num_dummies - th.num_glued);
  stats.non_manifold_copies = uint32_t(th.num_glued);
  stats.loose_vertices = uint32_t(th.num_loose);
  stats.degenerate_faces = uint32_t(th.num_degenerate);
  stats.seam_vertices = header.num_vertices - header.num_welded;

  TgConnectivity tg;
  Layout layout;
  if (depth == InspectDepth::kStructure) {
    ByteReader cr2(cs.data, cs.size, "connectivity");
    SM_RETURN_IF_ERROR(DecodeTgConnectivity(&cr2, &tg));
    stats.splits = tg.num_splits;
    stats.merges = tg.num_merges;
    stats.jumps = tg.num_jumps;
    ByteReader tr2(ts.data, ts.size, "topology");
    SM_RETURN_IF_ERROR(DecodeTopology(&tr2, tg, header.num_vertices, header.num_faces, header.num_welded, &layout));
    SM_RETURN_IF_ERROR(CheckConsumed(tr2, "topology"));
  }
  if (header.mode == GeometryMode::kBspline) {
    const Section* ps = FindSection(sections, kSectionPatches);
    const Section* ks = FindSection(sections, kSectionControl);
    ByteReader pr(ps->data, ps->size, "patches");
    BsplineStats& b = stats.bspline;
    if (depth == InspectDepth::kStructure) {
      Patches P;
      std::vector<float> fixed;
      PatchesInfo info;
      SM_RETURN_IF_ERROR(ReadPatchesSection(&pr, minor, tg, layout, &P, &fixed, &info));
      b.patches = P.num_patches;
      b.grid = P.grid;
      b.cut_paths = info.cut_paths;
      b.cut_edges = info.cut_edges;
      b.tg_components = uint32_t(P.split.tg_components.size());
      b.tg_vertices = info.tg_vertices;
      PatchShapes(P, &b);
    } else {
      PatchesHeader ph;
      SM_RETURN_IF_ERROR(ph.Read(&pr, std::max<uint64_t>(header.num_faces, 1)));
      b.patches = ph.num_patches;
      b.grid = ph.grid;
    }
    ByteReader kr(ks->data, ks->size, "control");
    ControlHeader kh;
    SM_RETURN_IF_ERROR(kh.Read(&kr, minor));
    const size_t codestream = ks->offset + kr.position();
    b.layer_bytes = kh.layer_end;
    for (uint32_t e : kh.layer_end) b.layer_prefix.push_back(codestream + e);
    if (const Section* rs = FindSection(sections, kSectionRefine); rs != nullptr) {
      ByteReader rr(rs->data, rs->size, "refine");
      RefineHeader h;
      SM_RETURN_IF_ERROR(ReadRefineHeader(&rr, minor, &h));
      for (size_t e : h.layer_end) b.layer_prefix.push_back(rs->offset + e);
      b.refine_layers = uint32_t(h.layers.size());
    }
  }
  if (const Section* gs = FindSection(sections, kSectionGeometryTg); gs != nullptr && gs->size > 0) {
    stats.position_bits = gs->data[0];
    // bits, min and range (17 bytes), flags; with local frames (bit 4) the
    // steps: the position bits are the lattice's less log2 of the normal step.
    if (minor >= 6 && gs->size >= 22 && (gs->data[17] & 16) != 0) {
      const uint32_t normal = gs->data[18] | uint32_t(gs->data[19]) << 8;
      const uint32_t tangent = gs->data[20] | uint32_t(gs->data[21]) << 8;
      if (normal > 0 && gs->data[0] > 0) {
        int shift = 0;
        while ((2u << shift) <= normal) ++shift;
        stats.position_bits = std::max(1, gs->data[0] - shift);
        stats.tangent_ratio = double(tangent) / double(normal);
      }
    }
  }
  if (const Section* as = FindSection(sections, kSectionAttributes); as != nullptr) {
    ByteReader ar(as->data, as->size, "attributes");
    AttributesHeader ah;
    SM_RETURN_IF_ERROR(ah.Read(&ar, minor));
    for (const AttributeHeader& h : ah.attributes) {
      AttributeStats a;
      a.kind = h.kind;
      a.components = h.components;
      a.bits = h.bits;
      a.predictor = AttributePredictorName(h.predictor);
      a.bytes = h.EntryBytes() + size_t(h.size);
      stats.attributes.push_back(a);
    }
  }
  return stats;
}

}  // namespace splinemesh
