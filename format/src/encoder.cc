// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Encoder pipeline: weld -> set degenerate faces apart -> cut to a manifold
// -> close boundaries -> Touma-Gotsman connectivity -> topology -> geometry.
#include <cmath>
#include <memory>
#include <mutex>
#include <cstring>
#include <string>
#include <unordered_map>

#include "attributes/attributes.h"
#include "bspline/geometry_bspline.h"
#include "connectivity/manifold.h"
#include "connectivity/tg_coder.h"
#include "connectivity/topology.h"
#include "container/byte_io.h"
#include "container/stream_format.h"
#include "splinemesh/splinemesh.h"
#include "tg/geometry_tg.h"

namespace splinemesh {

namespace {

struct PositionKey {
  uint32_t bits[3];
  bool operator==(const PositionKey& o) const {
    return bits[0] == o.bits[0] && bits[1] == o.bits[1] && bits[2] == o.bits[2];
  }
};
struct PositionHash {
  size_t operator()(const PositionKey& k) const {
    uint64_t h = 0x9E3779B97F4A7C15ull;
    for (uint32_t b : k.bits) h = (h ^ b) * 0xBF58476D1CE4E5B9ull;
    return size_t(h ^ (h >> 31));
  }
};

// Input vertex -> welded id (first occurrence order) for equal positions
// (bitwise, except that -0 and +0 are one).
uint32_t Weld(const std::vector<float>& positions, std::vector<uint32_t>* welded_of,
              std::vector<float>* welded_positions) {
  const uint32_t n = uint32_t(positions.size() / 3);
  std::unordered_map<PositionKey, uint32_t, PositionHash> ids;
  ids.reserve(n);
  welded_of->resize(n);
  welded_positions->clear();
  for (uint32_t v = 0; v < n; ++v) {
    PositionKey key;
    std::memcpy(key.bits, &positions[3 * v], 12);
    for (uint32_t& b : key.bits) {
      if (b == 0x80000000u) b = 0;  // -0 and +0 are the same place
    }
    auto [it, inserted] = ids.emplace(key, uint32_t(ids.size()));
    if (inserted) welded_positions->insert(welded_positions->end(), &positions[3 * v], &positions[3 * v] + 3);
    (*welded_of)[v] = it->second;
  }
  return uint32_t(ids.size());
}

}  // namespace

// What Create computes once: everything but the geometry's rate.
struct EncoderSession::State {
  EncodeOptions options;
  uint32_t num_vertices = 0, num_faces = 0;
  std::vector<uint32_t> vertex_map, face_map;
  ByteWriter connectivity, topology;
  TgConnectivity tg;
  Layout layout;
  std::vector<float> welded_positions;
  std::shared_ptr<const BsplineAnalysis> bspline;  // mode bspline
  // The last control encoding (mode bspline), so that rate searches over
  // refinement alone do not code the images again.
  struct ControlKey {
    int layers = 0;
    std::vector<uint32_t> layer_bytes;
    uint32_t control_bytes = 0;
    bool monotone_layers = true;
    bool operator==(const ControlKey& o) const {
      return layers == o.layers && layer_bytes == o.layer_bytes && control_bytes == o.control_bytes &&
             monotone_layers == o.monotone_layers;
    }
  };
  mutable std::mutex cache_mutex;
  mutable ControlKey cache_key;
  mutable std::shared_ptr<const BsplineEncoding> cache;
};

EncoderSession::EncoderSession() : state_(std::make_unique<State>()) {}
EncoderSession::~EncoderSession() = default;
const EncodeOptions& EncoderSession::options() const { return state_->options; }
const std::vector<uint32_t>& EncoderSession::decoded_indices() const { return state_->layout.output_faces; }

Result<std::unique_ptr<EncoderSession>> EncoderSession::Create(const Mesh& mesh, const EncodeOptions& options) {
  if (mesh.positions.size() % 3 != 0) return InvalidArgument("positions size is not a multiple of 3");
  if (mesh.indices.size() % 3 != 0) return InvalidArgument("indices size is not a multiple of 3");
  if (mesh.num_vertices() > kMaxVertices) return LimitExceeded("more than 2^28 vertices");
  if (mesh.num_faces() > kMaxFaces) return LimitExceeded("more than 2^29 faces");
  if (options.mode != GeometryMode::kTg && options.mode != GeometryMode::kBspline) {
    return InvalidArgument("unknown geometry mode");
  }
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    if (!std::isfinite(mesh.positions[i])) {
      return InvalidArgument("vertex " + std::to_string(i / 3) + " has a non-finite coordinate");
    }
  }
  const uint32_t num_vertices = mesh.num_vertices();
  for (size_t i = 0; i < mesh.indices.size(); ++i) {
    if (mesh.indices[i] >= num_vertices) {
      return InvalidArgument("face " + std::to_string(i / 3) + " uses vertex " + std::to_string(mesh.indices[i]) +
                             " of " + std::to_string(num_vertices));
    }
  }

  std::unique_ptr<EncoderSession> session(new EncoderSession());
  State& S = *session->state_;
  S.options = options;
  S.num_vertices = num_vertices;
  S.num_faces = mesh.num_faces();

  std::vector<uint32_t> welded_of_input;
  std::vector<float> input_welded_positions;
  const uint32_t num_input_welded = Weld(mesh.positions, &welded_of_input, &input_welded_positions);

  // Faces with a repeated welded vertex stay out of the manifold.
  const WeldedFaces welded = SetDegenerateApart(mesh.indices, welded_of_input);
  const std::vector<uint32_t>& degenerate = welded.degenerate;

  ManifoldMesh manifold = CutToManifold(num_input_welded, welded.faces);
  for (uint32_t& f : manifold.source_face) f = welded.input_face[f];
  CloseBoundaries(&manifold);
  if (manifold.num_vertices > kMaxVertices || manifold.num_faces() > kMaxFaces) {
    return LimitExceeded("mesh too large: " + std::to_string(manifold.num_vertices) + " vertices and " +
                         std::to_string(manifold.num_faces()) + " faces after closing its boundaries");
  }

  SM_RETURN_IF_ERROR(EncodeTgConnectivity(manifold, &S.connectivity, &S.tg));

  std::vector<uint32_t> welded_input_of;
  TopologyEncoderInput tin{&S.tg,
                           &manifold.source,
                           &welded_of_input,
                           num_input_welded,
                           &mesh.indices,
                           &manifold.source_face,
                           &degenerate};
  SM_RETURN_IF_ERROR(EncodeTopology(tin, &S.topology, &S.layout, &S.vertex_map, &S.face_map, &welded_input_of));

  S.welded_positions.resize(size_t(S.layout.num_welded) * 3);
  for (uint32_t w = 0; w < S.layout.num_welded; ++w) {
    for (int k = 0; k < 3; ++k) S.welded_positions[3 * w + k] = input_welded_positions[3 * welded_input_of[w] + k];
  }
  if (options.mode == GeometryMode::kBspline) {
    SM_RETURN_IF_ERROR(AnalyzeBspline(S.welded_positions, S.tg, S.layout, options, &S.bspline));
  }
  return session;
}

Result<EncodedMesh> EncoderSession::Encode(const EncodeOptions& rate) const {
  const State& S = *state_;
  EncodeOptions options = S.options;
  options.position_bits = rate.position_bits;
  options.tangent_ratio = rate.tangent_ratio;
  options.layers = rate.layers;
  options.layer_bytes = rate.layer_bytes;
  options.layer_bpv = rate.layer_bpv;
  options.monotone_layers = rate.monotone_layers;
  options.control_bytes = rate.control_bytes;
  options.target_bytes = rate.target_bytes;
  options.target_bpv = rate.target_bpv;
  options.refine_step = rate.refine_step;
  options.refine_splits = rate.refine_splits;
  options.refine_sparse = rate.refine_sparse;
  if (options.mode == GeometryMode::kTg && (options.position_bits < 1 || options.position_bits > 16)) {
    return InvalidArgument("position bits must be in 1..16, got " + std::to_string(options.position_bits));
  }
  const uint32_t num_vertices = S.num_vertices;
  const Layout& layout = S.layout;
  const TgConnectivity& tg = S.tg;

  EncodedMesh result;
  result.vertex_map = S.vertex_map;
  result.face_map = S.face_map;
  StreamStats& stats = result.stats;
  const ByteWriter& connectivity = S.connectivity;
  const ByteWriter& topology = S.topology;

  ByteWriter geometry;
  std::vector<float> decoded_positions;
  BsplineEncoding bspline;
  if (options.mode == GeometryMode::kTg) {
    SM_RETURN_IF_ERROR(
        EncodeGeometryTg(S.welded_positions, options.position_bits, tg, layout, &geometry, &decoded_positions, nullptr,
                         options.tangent_ratio));
  } else {
    // Bytes before the patches section: preamble, header, connectivity and
    // topology sections.
    const size_t fixed = kPreambleBytes + SectionBytes(StreamHeader::kPayloadBound) +
                         SectionBytes(connectivity.size()) + SectionBytes(topology.size());
    const bool targets = options.target_bytes > 0 || options.target_bpv > 0 || !options.layer_bpv.empty();
    State::ControlKey key{options.layers, options.layer_bytes, options.control_bytes, options.monotone_layers};
    std::shared_ptr<const BsplineEncoding> cached;
    if (!targets) {
      std::lock_guard<std::mutex> lock(S.cache_mutex);
      if (S.cache && S.cache_key == key) cached = S.cache;
    }
    if (targets) {
      SM_RETURN_IF_ERROR(EncodeBsplineControl(*S.bspline, options, fixed, num_vertices, &bspline));
    } else {
      if (!cached) {
        // The control layers alone, kept for the next rate.
        EncodeOptions control_only = options;
        control_only.refine_step = control_only.refine_sparse = 0;
        auto control = std::make_shared<BsplineEncoding>();
        SM_RETURN_IF_ERROR(EncodeBsplineControl(*S.bspline, control_only, fixed, num_vertices, control.get()));
        cached = control;
        std::lock_guard<std::mutex> lock(S.cache_mutex);
        S.cache_key = key;
        S.cache = std::move(control);
      }
      bspline = *cached;
      SM_RETURN_IF_ERROR(EncodeBsplineRefine(*S.bspline, options, &bspline));
    }
  }

  StreamHeader header;
  header.mode = options.mode;
  header.num_vertices = num_vertices;
  header.num_faces = S.num_faces;
  header.num_welded = layout.num_welded;
  ByteWriter header_bytes;
  WriteHeader(header, &header_bytes);

  ByteWriter out;
  const bool refined = options.mode == GeometryMode::kBspline && !bspline.refine.empty();
  WriteStreamStart(&out, options.mode, refined, options.mode == GeometryMode::kTg && options.tangent_ratio > 0);
  WriteSection(&out, kSectionHeader, header_bytes.bytes());
  const size_t after_header = out.size();
  WriteSection(&out, kSectionConnectivity, connectivity.bytes());
  const size_t after_connectivity = out.size();
  WriteSection(&out, kSectionTopology, topology.bytes());
  const size_t after_topology = out.size();
  size_t after_patches = after_topology;
  if (options.mode == GeometryMode::kTg) {
    WriteSection(&out, kSectionGeometryTg, geometry.bytes());
  } else {
    WriteSection(&out, kSectionPatches, bspline.patches);
    after_patches = out.size();
    WriteSection(&out, kSectionControl, bspline.control);
  }
  const size_t after_control = out.size();
  if (refined) WriteSection(&out, kSectionRefine, bspline.refine);
  const size_t total = out.size();
  result.bytes = out.Take();
  if (refined) result.bytes[5] = std::max<uint8_t>(result.bytes[5], uint8_t(bspline.refine_minor));
  if (options.mode == GeometryMode::kBspline) {
    // The prefix that holds k layers ends inside the control section.
    const size_t codestream_start = after_control - (bspline.control.size() - bspline.codestream_offset);
    for (size_t k = 0; k < bspline.layer_end.size(); ++k) result.layer_prefix.push_back(codestream_start + bspline.layer_end[k]);
    // ... and refinement layer k ends inside the refine section.
    const size_t refine_start = total - bspline.refine.size();
    for (size_t end : bspline.refine_end) result.layer_prefix.push_back(refine_start + end);
    for (size_t k = 0; k < bspline.decoded.size(); ++k) {
      result.layer_positions.push_back(OutputPositions(layout, bspline.decoded[k], num_vertices));
    }
    stats.bspline = bspline.stats;
    stats.bspline.layer_prefix = result.layer_prefix;
    // Per welded vertex from the analysis; per decoded vertex here.
    stats.bspline.vertex_wedges = OutputVertexBytes(layout, bspline.stats.vertex_wedges, num_vertices);
  }

  stats.num_vertices = num_vertices;
  stats.num_faces = S.num_faces;
  stats.welded_vertices = layout.num_welded;
  stats.manifold_vertices = layout.num_welded - layout.num_loose;
  stats.dummy_vertices = tg.num_dummies;
  stats.components = tg.num_components;
  stats.non_manifold_copies = layout.num_glued;
  stats.degenerate_faces = layout.num_degenerate;
  stats.loose_vertices = layout.num_loose;
  stats.seam_vertices = num_vertices - layout.num_welded;
  stats.splits = tg.num_splits;
  stats.merges = tg.num_merges;
  stats.jumps = tg.num_jumps;
  stats.mode = options.mode;
  stats.position_bits = options.position_bits;
  if (options.mode == GeometryMode::kTg && options.tangent_ratio > 0) {
    stats.tangent_ratio = std::round(8 * options.tangent_ratio) / 8;  // the steps the stream holds
  }
  stats.sections = {{"header", after_header},
                    {"connectivity", after_connectivity - after_header},
                    {"topology", after_topology - after_connectivity}};
  if (options.mode == GeometryMode::kTg) {
    stats.sections.push_back({"geometry", total - after_topology});
  } else {
    stats.sections.push_back({"patches", after_patches - after_topology});
    stats.sections.push_back({"control", after_control - after_patches});
    if (refined) stats.sections.push_back({"refine", total - after_control});
  }
  return result;
}

Status AttachAttributes(const Mesh& decoded_mesh, const std::vector<MeshAttribute>& attributes, EncodedMesh* encoded,
                        std::vector<MeshAttribute>* decoded, const std::vector<int>& predictors) {
  if (attributes.empty()) return Status::Ok();
  const uint32_t nv = uint32_t(encoded->vertex_map.size());
  for (uint32_t i : decoded_mesh.indices) {
    if (i >= nv) return InvalidArgument("attributes: a decoded index out of range");
  }
  // Positions only where every decoder has them exactly.
  const bool exact = encoded->stats.mode == GeometryMode::kTg;
  if (exact && decoded_mesh.positions.size() != size_t(nv) * 3) {
    return InvalidArgument("attributes: the decoded positions of a mode tg stream are needed");
  }
  // The copies of each position, from the stream's connectivity and
  // topology.
  std::vector<Section> sections;
  int stream_minor = 0;
  SM_RETURN_IF_ERROR(ReadSections(encoded->bytes.data(), encoded->bytes.size(), &sections, &stream_minor));
  StreamHeader header;
  SM_RETURN_IF_ERROR(ReadHeader(*FindSection(sections, kSectionHeader), &header));
  const Section* cs = FindSection(sections, kSectionConnectivity);
  const Section* ts = FindSection(sections, kSectionTopology);
  ByteReader cr(cs->data, cs->size, "connectivity");
  TgConnectivity tg;
  SM_RETURN_IF_ERROR(DecodeTgConnectivity(&cr, &tg));
  ByteReader tr(ts->data, ts->size, "topology");
  Layout layout;
  SM_RETURN_IF_ERROR(DecodeTopology(&tr, tg, header.num_vertices, header.num_faces, header.num_welded, &layout));
  if (layout.num_output_vertices() != nv) return InvalidArgument("attributes: the stream's vertex count differs");
  AttributeGeometry geometry;
  std::vector<double> surface_normals;
  SurfaceFrames frames;
  // The surface predictions (6, 7) only when asked for, and the normals
  // (a second codestream decode) only for 6.
  bool want_surface = false, want_normals = false;
  for (int p : predictors) {
    want_surface |= (p & 127) == 6 || (p & 127) == 7;
    want_normals |= (p & 127) == 6;
  }
  if (exact) {
    geometry.positions = &decoded_mesh.positions;
  } else if (want_surface) {
    // What every decoder of the whole stream reads from its surfaces (the
    // refinement layers do not change it).
    frames.with_normals = want_normals;
    const Section* ps = FindSection(sections, kSectionPatches);
    const Section* ks = FindSection(sections, kSectionControl);
    if (ps == nullptr || ks == nullptr) return InvalidArgument("attributes: a bspline stream without its sections");
    ByteReader pr(ps->data, ps->size, "patches");
    ByteReader kr(ks->data, ks->size, "control");
    std::vector<float> welded;
    SM_RETURN_IF_ERROR(DecodeGeometryBspline(&pr, &kr, nullptr, stream_minor, false, tg, layout, DecodeOptions(),
                                             &welded, nullptr, &frames));
    if (want_normals) {
      surface_normals = OutputNormals(layout, frames.normals);
      geometry.surface_normals = &surface_normals;
    }
    geometry.corner_uv = &frames.corner_uv;
  }
  std::vector<uint8_t> payload;
  std::vector<AttributeStats> stats;
  int minor = 0;  // the section's: 1.3, 1.4 or 1.5, after the predictions it uses
  SM_RETURN_IF_ERROR(
      EncodeAttributes(decoded_mesh.indices, LaterCopies(layout), geometry, attributes, &payload, &stats, &minor, decoded,
                       predictors));
  // Put the attributes after the topology section.
  if (FindSection(sections, kSectionAttributes) != nullptr) return InvalidArgument("the stream has attributes already");
  const size_t at = ts->offset + ts->size;
  ByteWriter section;
  WriteSection(&section, kSectionAttributes, payload);
  std::vector<uint8_t>& b = encoded->bytes;
  b.insert(b.begin() + std::ptrdiff_t(at), section.bytes().begin(), section.bytes().end());
  b[5] = std::max<uint8_t>(b[5], uint8_t(minor));
  const size_t added = section.size();
  for (size_t& p : encoded->layer_prefix) p += added;
  StreamStats& st = encoded->stats;
  for (size_t& p : st.bspline.layer_prefix) p += added;
  st.attributes = std::move(stats);
  for (size_t i = 0; i < st.sections.size(); ++i) {
    if (st.sections[i].name == "topology") {
      st.sections.insert(st.sections.begin() + std::ptrdiff_t(i) + 1, SectionSize{"attributes", added});
      break;
    }
  }
  return Status::Ok();
}

Result<EncodedMesh> Encode(const Mesh& mesh, const EncodeOptions& options) {
  SM_ASSIGN_OR_RETURN(std::unique_ptr<EncoderSession> session, EncoderSession::Create(mesh, options));
  SM_ASSIGN_OR_RETURN(EncodedMesh encoded, session->Encode(options));
  if (!mesh.attributes.empty()) {
    // Into decoded order, over the decoded faces.
    std::vector<MeshAttribute> decoded_order = mesh.attributes;
    for (size_t k = 0; k < mesh.attributes.size(); ++k) {
      const MeshAttribute& a = mesh.attributes[k];
      const size_t c = size_t(a.components);
      if (c < 1 || c > 4 || a.values.size() != size_t(mesh.num_vertices()) * c) {
        return InvalidArgument("attribute " + std::to_string(k) + ": not one value per vertex");
      }
      std::vector<double>& out = decoded_order[k].values;
      out.resize(encoded.vertex_map.size() * c);
      for (size_t i = 0; i < encoded.vertex_map.size(); ++i) {
        std::copy(&a.values[encoded.vertex_map[i] * c], &a.values[encoded.vertex_map[i] * c] + c, &out[i * c]);
      }
    }
    Mesh decoded_mesh;
    if (options.mode == GeometryMode::kTg) {
      SM_ASSIGN_OR_RETURN(decoded_mesh, Decode(encoded.bytes.data(), encoded.bytes.size()));
    } else {
      decoded_mesh.indices = session->decoded_indices();
    }
    SM_RETURN_IF_ERROR(AttachAttributes(decoded_mesh, decoded_order, &encoded, nullptr, options.attribute_predictors));
  }
  return encoded;
}

}  // namespace splinemesh
