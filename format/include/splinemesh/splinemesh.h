// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// splinemesh format library: triangle meshes in, EXT_bspline_mesh_compression
// streams out, and back. No glTF dependency; the stream layout is specified in
// spec/README.md ("Bitstream").
//
// Connectivity is lossless: the decoded triangles are the input triangles up
// to a permutation of the vertices, a permutation of the faces and a rotation
// of each face's corners; orientation is kept. Vertices that share a position
// are coded once (welded) and rebuilt on decode, so a vertex split at a UV or
// normal seam decodes to as many vertices as it had, all at one position.
// Unreferenced vertices, degenerate and duplicate triangles and non-manifold
// configurations all round-trip.
//
// Geometry is lossy: in mode kTg positions are quantized to `position_bits`
// on the largest side of the bounding box (as Draco's -qp does).
//
// Thread safety: all functions are reentrant; nothing is global.
#ifndef SPLINEMESH_SPLINEMESH_H_
#define SPLINEMESH_SPLINEMESH_H_

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "splinemesh/status.h"

namespace splinemesh {

// The stream version this library writes. It decodes every version with the
// same major number and a minor number up to this one.
constexpr int kStreamVersionMajor = 1;
// 1.1 adds geometry mode bspline, 1.2 its refinement layers, 1.3 exact ones
// and the attributes section, 1.4 its tangent-from-normal prediction, 1.5
// the predictions from mode bspline's surfaces, 1.6 mode tg's local frames,
// 1.7 integer split predictors, 1.8 the patch boundaries of mode bspline, 1.9
// its bare JPEG 2000 codestreams.
constexpr int kStreamVersionMinor = 9;

// Vertex attributes other than the position (stream 1.3, the attributes
// section). The kind chooses the coding: normals (VEC3) and tangents (VEC4,
// w the handedness) of float type on an octahedral grid, everything else
// component by component.
enum class AttributeKind : uint8_t {
  kGeneric = 0,   // custom attributes (_NAME), morph-free data
  kNormal = 1,
  kTangent = 2,
  kTexcoord = 3,
  kColor = 4,
  kJoints = 5,
  kWeights = 6,
};
const char* AttributeKindName(AttributeKind kind);

// glTF's accessor component types (5126, 5120, 5121, 5122, 5123, 5125).
enum class ComponentType : uint8_t { kFloat = 0, kInt8 = 1, kUint8 = 2, kInt16 = 3, kUint16 = 4, kUint32 = 5 };

struct MeshAttribute {
  AttributeKind kind = AttributeKind::kGeneric;
  ComponentType type = ComponentType::kFloat;
  bool normalized = false;  // integer types: glTF's flag, kept (the integers are coded exactly)
  int components = 1;       // 1..4
  // Float attributes: 0 keeps every value bit for bit; otherwise bits of
  // uniform quantization on the attribute's box (1..24), or for normals and
  // tangents of each octahedral coordinate (2..16). Integer attributes are
  // always exact (bits 0). After decoding: what the stream holds.
  int bits = 0;
  std::vector<double> values;  // #V by components, each exactly a value of `type`
};

struct Mesh {
  std::vector<float> positions;   // #V by 3, x y z
  std::vector<uint32_t> indices;  // #F by 3, counter-clockwise, each < #V
  // One value per vertex each (decoded: in decoded vertex order).
  std::vector<MeshAttribute> attributes;

  uint32_t num_vertices() const { return uint32_t(positions.size() / 3); }
  uint32_t num_faces() const { return uint32_t(indices.size() / 3); }
};

enum class GeometryMode : uint8_t {
  kTg = 0,       // quantization + parallelogram prediction in Touma-Gotsman order
  kBspline = 1,  // multi-patch B-spline surfaces, JPEG 2000 control points, quality layers
};
const char* GeometryModeName(GeometryMode mode);

struct EncodeOptions {
  GeometryMode mode = GeometryMode::kTg;
  int position_bits = 12;  // 1..16 (mode tg)
  // Mode tg: 0 codes positions on the box's grid (stream 1.0). From 1 to
  // 64 (stream 1.6): each residual on a local frame (estimated normal and
  // two tangents), the normal part at the step of position_bits, the
  // tangential parts at tangent_ratio times it; the surface moves about as
  // much as on the grid while its vertices may slide along it by up to
  // tangent_ratio / 2 steps.
  double tangent_ratio = 0;

  // Mode bspline.
  // Requested patch count (more result from splits) and control points per
  // side; 0: automatic, the paper's 50 patches of 24 x 24 from 30000 vertices
  // up, one patch per 600 vertices with 16 x 16 below.
  uint32_t patches = 0;
  int grid = 0;
  int degree = 2;             // B-spline degree
  int layers = 4;             // JPEG 2000 quality layers
  std::vector<uint32_t> layer_bytes;  // cumulative codestream bytes per layer; empty: from control_bytes
  uint32_t control_bytes = 0;         // codestream bytes of the last layer; 0: see target_*
  // Whole-stream bits per decoded vertex at which each control layer ends
  // (cumulative, increasing: the prefixes a progressive loader shows); sets
  // the layers and their bytes from the same estimate of the other bytes as
  // target_bpv (met from below, about 3%). Not with layer_bytes,
  // control_bytes or a target_*. A rate field.
  std::vector<double> layer_bpv;
  // Where the encoder places the control layers (no layer_bytes or
  // layer_bpv), the error never rises from one layer to the next: a layer
  // whose largest vertex error is below a later layer's is merged into the
  // next one (BsplineStats::merged_layers counts them). Layers the caller
  // places stay as asked. A rate field.
  bool monotone_layers = true;
  uint64_t target_bytes = 0;          // whole stream; sets control_bytes (met from below, about 3%)
  double target_bpv = 0;              // whole stream, bits per decoded vertex; same
  double smoothing = 1e-3;            // fit regularization (relative)
  // The paper's fit (resample the parameter square on a regular grid, then
  // Piegl and Tiller's cross-sectional fit) instead of the default direct
  // regularized least squares at the vertices; kept for comparison (it
  // measured no better at 2.5-4 bpv and has higher floors: Hausdorff 0.69%
  // vs 0.55% on the bunny, 1.88% vs 0.99% on homer; `splinemesh_bench
  // bspline --resampled-fit`). Encoder only: the stream is the same kind.
  bool resampled_fit = false;
  double cap_cut_curvature = 1.0;     // radians; < 0 disables the cap cuts
  int stretch_steps = 2;              // stretch-reducing steps after Tutte
  // Analysis (splinemesh_bench errors): also fit every patch on a map whose
  // stretch steps see the input's triangles (which no decoder can
  // recompute) and report that fit's error in BsplineStats::geometric_fit_*;
  // the stream is the same.
  bool measure_geometric_map = false;
  int corner_bits = 8;                // patch corner control points: bits on their box (1..16)
  // Refinement layers (mode bspline; stream 1.3): after the control layers,
  // per-vertex corrections on a lattice in world axes (a cells layer, then
  // `refine_splits` bit-plane layers), so that every coordinate ends within
  // refine_step / 2 of the input's. 0: no refinement. With refine_sparse > 0
  // a first layer corrects only the vertices farther than that from the
  // input. Input units. Rate fields (EncoderSession::Encode).
  double refine_step = 0;
  int refine_splits = 0;         // 0..8; each split layer costs 0.05-1.2 bits/vertex more than coding its precision in the cells layer (bench refine; stream 1.7's integer split predictors)
  double refine_sparse = 0;
  // Connected components with fewer welded vertices than this are coded in
  // mode tg (at position_bits) inside the bspline stream; -1: grid * grid.
  int tg_component_vertices = -1;

  // Attributes: predictions to code with, as Draco's
  // SetAttributePredictionScheme (the spec's predictor numbers, + 128 for a
  // copies form): each attribute gets the first that applies to it; the
  // others, and all when empty, the smallest of predictions 0 to 5. The
  // surface predictions of mode bspline (6, 7) are used only when listed
  // here: they read floating-point maps and surfaces that another decoder
  // need not reproduce bit for bit.
  std::vector<int> attribute_predictors;
};

struct BsplineStats {
  uint32_t patches = 0;
  uint32_t grid = 0;                     // control points per side
  std::vector<uint32_t> patch_faces;     // per patch
  std::vector<uint32_t> patch_boundary;  // per patch: wedges on its boundary loop
  // Per patch: the largest distance of a vertex from the fitted surface at
  // its (u, v), before the control points are quantized (input units).
  std::vector<double> patch_fit_max_error;
  // The same over every patch wedge: the RMS and the largest (input
  // units); and, with EncodeOptions::measure_geometric_map, those of the
  // fit on the geometric map (else -1, and with resampled_fit or no patch).
  double fit_rms_error = 0, fit_max_error = 0;
  double geometric_fit_rms_error = -1, geometric_fit_max_error = -1;
  // Per decoded vertex (encoder only): the patch wedges whose surface
  // points the decoder averages at it, saturating at 255. 0: on no patch (a
  // tg component or a loose vertex); 1: inside a patch or on the mesh's
  // boundary; 2 or more: on a seam between patches.
  std::vector<uint8_t> vertex_wedges;
  uint32_t cut_paths = 0, cut_edges = 0;
  uint32_t tg_components = 0, tg_vertices = 0;  // components too small for patches, coded in mode tg
  std::vector<uint32_t> layer_bytes;     // codestream bytes up to each layer
  uint32_t merged_layers = 0;            // control layers merged into the next so that the error does not rise
  std::vector<size_t> layer_prefix;      // stream bytes up to each layer, control then refinement (what a loader fetches)
  uint32_t refine_layers = 0;            // of which refinement layers (the last ones)
  // Wall times, except parameterize and fit: CPU time summed over the
  // patches, which run in parallel within patches_wall_ms.
  double segment_ms = 0, parameterize_ms = 0, fit_ms = 0, patches_wall_ms = 0, image_ms = 0, verify_ms = 0;
};

// Sizes of the parts of a stream, for reports.
struct SectionSize {
  std::string name;
  size_t bytes = 0;
};

// One attribute of the attributes section.
struct AttributeStats {
  AttributeKind kind = AttributeKind::kGeneric;
  int components = 0;
  int bits = 0;
  std::string predictor;  // the prediction the encoder chose (the smallest)
  size_t bytes = 0;       // its header entry and payload
  // Encoder only: every prediction it tried and the payload bytes of each.
  std::vector<std::pair<std::string, size_t>> tried;
};

struct StreamStats {
  uint32_t num_vertices = 0;         // decoded vertex count (= input count)
  uint32_t num_faces = 0;            // decoded face count (= input count)
  uint32_t welded_vertices = 0;      // distinct positions
  uint32_t manifold_vertices = 0;    // welded vertices after non-manifold cuts (referenced ones)
  uint32_t dummy_vertices = 0;       // one per boundary loop
  uint32_t components = 0;
  uint32_t non_manifold_copies = 0;  // extra vertex copies made by the cuts
  uint32_t degenerate_faces = 0;
  uint32_t loose_vertices = 0;       // welded vertices in no non-degenerate face
  uint32_t seam_vertices = 0;        // decoded vertices beyond the welded count
  uint32_t splits = 0, merges = 0, jumps = 0;
  GeometryMode mode = GeometryMode::kTg;
  int position_bits = 0;
  double tangent_ratio = 0;           // mode tg: 0 on the grid; local frames (1.6): tangential / normal step
  std::vector<SectionSize> sections;  // in stream order; header bytes included in "header"
  BsplineStats bspline;               // mode bspline only
  std::vector<AttributeStats> attributes;  // the attributes section's, in order
};

struct EncodedMesh {
  std::vector<uint8_t> bytes;
  // Decoded vertex i is input vertex vertex_map[i]; decoded face j is input
  // face face_map[j] (its corners possibly rotated). Use these to carry other
  // per-vertex attributes into decoded order.
  std::vector<uint32_t> vertex_map;
  std::vector<uint32_t> face_map;
  StreamStats stats;
  // Mode bspline: for each layer count k = 1..K (control layers, then
  // refinement layers), the stream prefix (bytes) that decodes with k
  // layers, and the positions of the decoded vertices (#V by 3, decoded
  // order) it gives.
  std::vector<size_t> layer_prefix;
  std::vector<std::vector<float>> layer_positions;
};

// Where a decode's wall time went, in milliseconds (DecodeOptions::timings).
// The stages of the mode a stream does not use stay 0.
struct DecodeTimings {
  double sections = 0;      // the framing and the header
  double connectivity = 0;  // TG connectivity and topology
  double geometry_tg = 0;   // mode tg: the positions (and the output arrays)
  double patches = 0;       // mode bspline: the patches and control sections' headers
  double parameterize = 0;  // mode bspline: the patches' parameterization (Tutte, stretch steps)
  double image = 0;         // mode bspline: JPEG 2000 decoding of the control image
  double surfaces = 0;      // mode bspline: surface evaluation at the vertices, the surface frames, the output arrays
  double refine = 0;        // mode bspline: refinement layers
  double attributes = 0;    // the attributes section
  double total = 0;         // all of Decode
};

// Successive decodes of prefixes of one mode-bspline stream (a progressive
// load decodes layer after layer) share what does not depend on the layers:
// the connectivity, the topology, the patches and their parameterization.
// A decode given a cache (DecodeOptions::cache) reuses them when the
// stream's bytes before its control section are those of an earlier
// successful decode, byte for byte (and the options that shape them are
// the same); the mesh is the one Decode gives without a cache. Holds the
// `capacity` most recent streams. Not for several threads at once.
class DecodeCache {
 public:
  explicit DecodeCache(size_t capacity = 4);
  ~DecodeCache();
  DecodeCache(const DecodeCache&) = delete;
  DecodeCache& operator=(const DecodeCache&) = delete;
  uint64_t hits() const { return hits_; }
  uint64_t misses() const { return misses_; }
  void Clear() { entries_.clear(); }

  // For the decoder: the state of one stream, and its lookup.
  struct Entry;
  std::shared_ptr<Entry> Find(const uint8_t* key, size_t size, uint32_t flags);
  void Insert(std::shared_ptr<Entry> entry);

 private:
  size_t capacity_;
  std::vector<std::shared_ptr<Entry>> entries_;  // most recent first
  uint64_t hits_ = 0, misses_ = 0;
};

struct DecodeOptions {
  // Mode bspline: layers to use, control layers first, then refinement
  // layers; 0 = all there are.
  int layers = 0;
  // Mode bspline: accept a stream cut short inside its control or refine
  // section, as a progressive loader has it, and decode the complete layers
  // it holds.
  bool allow_prefix = false;
  // Conformance testing: solve mode bspline's parameterization systems with
  // another fill-reducing ordering than the reference's (they round
  // differently). The positions then differ from the reference decoder's by
  // no more than the spec's bound ("Numerical accuracy").
  bool second_solver_ordering = false;
  // Conformance testing: before the refinement layers, move every base
  // coordinate by a deterministic pseudo-random amount of at most this
  // fraction of the base's bounding-box diagonal, as the base of another
  // decoder may differ ("Numerical accuracy"). 0: none.
  double base_perturbation = 0;
  // When set, Decode fills it (the results do not depend on it).
  DecodeTimings* timings = nullptr;
  // When set, a mode-bspline decode reuses and keeps what DecodeCache says.
  DecodeCache* cache = nullptr;
};

// Fails with kInvalidArgument on an index out of range, a non-finite position,
// or bad options; with kLimitExceeded beyond 2^28 vertices or 2^29 faces.
Result<EncodedMesh> Encode(const Mesh& mesh, const EncodeOptions& options);

// Encodes one mesh at several rates, for rate control and rate-distortion
// sweeps: Create does the connectivity and, in mode bspline, the
// segmentation, parameterization and fits once; each Encode only codes the
// geometry at a rate. Encode(mesh, options) is Create + Encode(options).
class EncoderSession {
 public:
  static Result<std::unique_ptr<EncoderSession>> Create(const Mesh& mesh, const EncodeOptions& options);
  ~EncoderSession();
  EncoderSession(const EncoderSession&) = delete;
  EncoderSession& operator=(const EncoderSession&) = delete;

  // Takes only the rate fields of `rate`: position_bits and tangent_ratio (mode tg); layers,
  // layer_bytes, control_bytes, target_bytes, target_bpv and refine_*
  // (mode bspline).
  // Everything else is Create's.
  Result<EncodedMesh> Encode(const EncodeOptions& rate) const;
  const EncodeOptions& options() const;
  // The faces every stream of the session decodes to (decoded vertex ids,
  // decoded face order), for AttachAttributes.
  const std::vector<uint32_t>& decoded_indices() const;

 private:
  EncoderSession();
  struct State;
  std::unique_ptr<State> state_;
};

// Adds `attributes` (one value per decoded vertex, in decoded order) to a
// stream `encoded` that has none: the attributes section goes after the
// topology section, the layer prefixes move by its size and the stream
// becomes version 1.3. `decoded_mesh`: what the stream decodes to (its
// faces; in mode tg also its positions, from which normals are predicted).
// Encode(mesh, options) does this with mesh.attributes; a caller that
// chose the geometry by several encodes (rate control) adds them once.
// `decoded` (optional): the attributes a decoder of the stream gets.
// `predictors`: EncodeOptions::attribute_predictors.
Status AttachAttributes(const Mesh& decoded_mesh, const std::vector<MeshAttribute>& attributes, EncodedMesh* encoded,
                        std::vector<MeshAttribute>* decoded = nullptr, const std::vector<int>& predictors = {});

// Decodes a whole stream. Safe on untrusted input: every failure is a Status
// (kTruncated, kCorrupt, kLimitExceeded, kUnsupportedVersion, kTrailingData),
// never a crash; memory stays proportional to the declared counts, which are
// checked against the stream size first.
Result<Mesh> Decode(const uint8_t* data, size_t size, const DecodeOptions& options = DecodeOptions());

enum class InspectDepth {
  kHeaders,    // the section table and every section's header: fast, constant work per section
  kStructure,  // also decodes the connectivity, topology and patches sections (linear time; no
               // parameterization, image or geometry decoding) for what only they hold: splits,
               // merges and jumps, cut paths and edges, tg components, patch sizes
};

// What a stream holds, for reports: sizes, counts, the layer table. Fields
// only the encoder knows (times, fit errors) stay 0 / empty, and so do those
// `depth` does not reach. Safe on untrusted input.
Result<StreamStats> Inspect(const uint8_t* data, size_t size, InspectDepth depth = InspectDepth::kHeaders);

}  // namespace splinemesh

#endif  // SPLINEMESH_SPLINEMESH_H_
