// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
#include "geometry_choice.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <future>
#include <map>
#include <mutex>
#include <optional>
#include <tuple>
#include <utility>

namespace splinemesh {
namespace {

std::string Percent(double relative) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g%%", 100 * relative);
  return buf;
}

struct Trial {
  EncodedMesh encoded;
  Mesh decoded;
  EncodeOptions options;
  std::vector<Distortion> distortion;  // filled by Measure
  double encode_ms = 0, decode_ms = 0;
  bool verified = false;  // `decoded` comes from decoding `encoded`
  std::string note;       // what a search tried, for the report
};

using Clock = std::chrono::steady_clock;

// Encodes through one session per mode and bspline layout (patches, grid),
// so that rate searches repeat only the rate-dependent part (in mode
// bspline, the images).
class Coder {
 public:
  Coder(const Mesh& mesh, const EncodeOptions& options) : mesh_(mesh), reference_(mesh), options_(options) {}

  // Creates the session of this mode and layout now (so that it can be
  // made while another runs). Thread-safe like Run.
  Status Prepare(const EncodeOptions& options) { return SessionFor(options).status(); }

  // Safe to call from several threads at once (EncoderSession::Encode is).
  Result<Trial> Run(const EncodeOptions& options) {
    const bool bs = options.mode == GeometryMode::kBspline;
    SM_ASSIGN_OR_RETURN(std::shared_ptr<Session> s, SessionFor(options));
    std::vector<uint32_t> indices;
    {
      std::lock_guard<std::mutex> lock(s->mutex);
      indices = s->indices;
    }
    Trial t;
    t.options = options;
    const auto t0 = Clock::now();
    SM_ASSIGN_OR_RETURN(t.encoded, s->session->Encode(options));
    const auto t1 = Clock::now();
    // What one encode at this rate costs: the session's setup plus this.
    t.encode_ms = s->setup_ms + std::chrono::duration<double, std::milli>(t1 - t0).count();
    if (bs && !indices.empty() && !t.encoded.layer_positions.empty()) {
      // The encoder says what the decoder gets (tests hold it to that), and
      // the triangles are the session's: no need to decode while searching.
      t.decoded.indices = std::move(indices);
      t.decoded.positions = t.encoded.layer_positions.back();
      t.verified = false;
      return t;
    }
    SM_RETURN_IF_ERROR(Verify(&t));
    if (bs) {
      std::lock_guard<std::mutex> lock(s->mutex);
      s->indices = t.decoded.indices;
    }
    return t;
  }

  // Decodes the stream for real.
  static Status Verify(Trial* t) {
    const auto t0 = Clock::now();
    SM_ASSIGN_OR_RETURN(t->decoded, Decode(t->encoded.bytes.data(), t->encoded.bytes.size()));
    t->decode_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    t->verified = true;
    return Status::Ok();
  }
  const Mesh& mesh() const { return mesh_; }
  // The input, prepared once for measuring every candidate against it.
  const DistortionReference& reference() const { return reference_; }
  // Frees the session of this mode and layout once no thread uses it (a
  // Run or Prepare in progress keeps it).
  void Drop(const EncodeOptions& options) {
    std::lock_guard<std::mutex> lock(mutex_);
    sessions_.erase(Key(options));
  }

 private:
  static std::tuple<int, uint32_t, int> Key(const EncodeOptions& o) {
    const bool bs = o.mode == GeometryMode::kBspline;
    return {int(o.mode), bs ? o.patches : 0, bs ? o.grid : 0};
  }
  struct Session {
    std::mutex mutex;  // guards the fields below; held while the session is made
    std::unique_ptr<EncoderSession> session;
    double setup_ms = 0;
    std::vector<uint32_t> indices;  // decoded triangles (bspline)
  };
  // The session of this mode and layout, made on first use; encodes of
  // other sessions go on meanwhile. The map's lock is held only to find the
  // entry; the caller shares the session, so a Drop meanwhile frees it only
  // when the caller is done.
  Result<std::shared_ptr<Session>> SessionFor(const EncodeOptions& options) {
    std::shared_ptr<Session> s;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      std::shared_ptr<Session>& slot = sessions_[Key(options)];
      if (!slot) slot = std::make_shared<Session>();
      s = slot;
    }
    std::lock_guard<std::mutex> lock(s->mutex);
    if (!s->session) {
      // One session made at a time: two at once on two cores measured
      // slower than one after the other (their parameterization and fit
      // are parallel inside).
      std::lock_guard<std::mutex> create(create_mutex_);
      EncodeOptions o = options_;
      o.mode = options.mode;
      o.patches = options.patches;
      o.grid = options.grid;
      const auto t0 = Clock::now();
      SM_ASSIGN_OR_RETURN(s->session, EncoderSession::Create(mesh_, o));
      s->setup_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    }
    return s;
  }
  const Mesh& mesh_;
  DistortionReference reference_;
  EncodeOptions options_;
  std::map<std::tuple<int, uint32_t, int>, std::shared_ptr<Session>> sessions_;
  std::mutex mutex_;         // guards sessions_
  std::mutex create_mutex_;  // held while a session is made
};

// Distortion of every layer (bspline; only the last with `last_only`) or of
// the stream (tg).
// Sampling for ranking candidates against each other (2 samples per
// vertex, at least 20,000): sparser than a report's; callers measure the
// winner as they need.
DistortionOptions RankingSamples(const Mesh& mesh) {
  DistortionOptions sparse;
  sparse.samples = std::max<size_t>(20000, 2 * size_t(mesh.num_vertices()));
  return sparse;
}

Status Measure(const DistortionReference& reference, Trial* t, const DistortionOptions& dopt = DistortionOptions(),
               bool last_only = false) {
  t->distortion.clear();
  DistortionOptions with_map = dopt;
  with_map.vertex_map = &t->encoded.vertex_map;
  with_map.face_map = &t->encoded.face_map;  // bounds the searches: faster, the same figures
  if (t->encoded.layer_positions.empty() || last_only) {
    SM_ASSIGN_OR_RETURN(Distortion d, MeasureDistortion(reference, t->decoded, with_map));
    t->distortion.push_back(d);
    return Status::Ok();
  }
  Mesh layer;
  layer.indices = t->decoded.indices;
  for (const std::vector<float>& pos : t->encoded.layer_positions) {
    layer.positions = pos;
    SM_ASSIGN_OR_RETURN(Distortion d, MeasureDistortion(reference, layer, with_map));
    t->distortion.push_back(d);
  }
  return Status::Ok();
}

double FinalHausdorff(const Trial& t) { return t.distortion.empty() ? 0 : t.distortion.back().hausdorff; }
double FinalNormalDeviation(const Trial& t) { return t.distortion.empty() ? 0 : t.distortion.back().normal_deviation; }

// The visual guard. At one rate the candidates are ranked by symmetric
// Hausdorff error, but one whose normal deviation (the visual metric,
// metrics/distortion.h) is more than kNoisier times another's, and more
// than kNoisierDegrees above it, is visibly noisier: it loses to that one
// whatever its Hausdorff error. (A coarse refinement of a tiny base can
// have the lower Hausdorff error and look speckled all over.) Below a
// degree no shading shows the difference: at 0.5 degrees a B-spline stream
// of the flat alligator (0.64 degrees, 1.18% Hausdorff) lost to mode tg's
// (0.00 degrees on its plane, 3.24%).
constexpr double kNoisier = 1.25;
constexpr double kNoisierDegrees = 1.0;
bool VisiblyNoisier(const Trial& a, const Trial& b) {
  const double na = FinalNormalDeviation(a), nb = FinalNormalDeviation(b);
  return na > kNoisier * nb && na > nb + kNoisierDegrees;
}
// Of several candidates at one rate (all measured), the index of the pick:
// the lowest Hausdorff error among those not visibly noisier than the
// least noisy one (so not visibly noisier than any); the first on ties.
size_t PickAtRate(const std::vector<const Trial*>& c) {
  size_t smoothest = 0;
  for (size_t i = 1; i < c.size(); ++i) {
    if (FinalNormalDeviation(*c[i]) < FinalNormalDeviation(*c[smoothest])) smoothest = i;
  }
  size_t pick = smoothest;
  for (size_t i = 0; i < c.size(); ++i) {
    if (VisiblyNoisier(*c[i], *c[smoothest])) continue;
    if (FinalHausdorff(*c[i]) < FinalHausdorff(*c[pick]) ||
        (FinalHausdorff(*c[i]) == FinalHausdorff(*c[pick]) && i < pick)) {
      pick = i;
    }
  }
  return pick;
}
std::string Degrees(double d) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f°", d);
  return buf;
}

EncodeOptions WithoutTargets(EncodeOptions o) {
  o.target_bytes = 0;
  o.target_bpv = 0;
  o.control_bytes = 0;
  o.layer_bytes.clear();
  o.layer_bpv.clear();
  o.refine_step = 0;
  o.refine_sparse = 0;
  return o;
}

// The farthest any vertex moved, relative to the diagonal.
double VertexError(const Mesh& mesh, const Trial& t, double diagonal) {
  return diagonal > 0 ? MaxVertexError(mesh, t.decoded.positions, t.encoded.vertex_map) / diagonal : 0;
}

uint32_t ControlBytesAt(double bpv, uint32_t num_vertices) {
  return std::max<uint32_t>(128, uint32_t(std::lround(bpv * num_vertices / 8.0)));
}

// The bases refined candidates start from: the layout `layout` (the plain
// stream's) over a quarter and one bit per vertex of control codestream,
// and, on meshes of kSmallBaseMinVertices or more, 6 patches of 8 x 8 over a
// quarter bit per vertex. Measured (`splinemesh_bench refine`): below a
// quarter bit the surfaces predict too little, above a bit they cost more
// than they save; and under refinement a few small patches beat the
// automatic layout, whose patch labels and control points cost more than
// the prediction they add (bunny at the step of qp 8: 4.90 against 5.82
// bits/vertex at the same Hausdorff error; rocker-arm at qp 10: 14.57
// against 14.81).
std::string BaseName(const EncodeOptions& o) {
  return o.patches == 0 && o.grid == 0 ? std::string("auto layout")
                                       : std::to_string(o.patches) + "x" + std::to_string(o.grid) + "^2";
}

struct RefineBase {
  EncodeOptions layout;
  double control_bpv;
};
// The user left the layout to the encoder (automatic patch count and grid).
bool LayoutChosen(const EncodeOptions& o) { return o.patches == 0 && o.grid == 0; }
constexpr uint32_t kSmallBasePatches = 6;
constexpr int kSmallBaseGrid = 8;
constexpr uint32_t kSmallBaseMinVertices = 2000;
// Above GeometryGoal::search_max_vertices (`large`), only the small base:
// each refined encode costs about 25 s per million vertices. `chosen`: the
// layout is the encoder's (the user left patches and grid automatic); a
// layout the user gave is kept, without the small base (above `large`, over
// a quarter bit only).
std::vector<RefineBase> RefineBases(const EncodeOptions& layout, uint32_t num_vertices, bool large, bool chosen) {
  std::vector<RefineBase> out;
  if (!chosen) {
    if (large) return {{layout, 0.25}};
    return {{layout, 0.25}, {layout, 1.0}};
  }
  if (!large) out = {{layout, 0.25}, {layout, 1.0}};
  if ((large || num_vertices >= kSmallBaseMinVertices) &&
      !(layout.patches == kSmallBasePatches && layout.grid == kSmallBaseGrid)) {
    EncodeOptions small = layout;
    small.patches = kSmallBasePatches;
    small.grid = std::max(kSmallBaseGrid, layout.degree + 1);
    out.push_back({small, 0.25});
  }
  return out;
}

// tg, largest qp whose stream fits in `bytes`.
Result<Trial> TgAtRate(Coder& coder, const EncodeOptions& options, uint64_t bytes) {
  EncodeOptions o = WithoutTargets(options);
  o.mode = GeometryMode::kTg;
  std::map<int, Trial> tried;
  auto size_at = [&](int qp) -> Result<size_t> {
    auto it = tried.find(qp);
    if (it == tried.end()) {
      o.position_bits = qp;
      SM_ASSIGN_OR_RETURN(Trial t, coder.Run(o));
      it = tried.emplace(qp, std::move(t)).first;
    }
    return it->second.encoded.bytes.size();
  };
  SM_ASSIGN_OR_RETURN(size_t smallest, size_at(1));
  if (smallest > bytes) {
    return InvalidArgument("mode tg needs at least " + std::to_string(smallest) + " bytes here (qp 1); asked for " +
                           std::to_string(bytes));
  }
  int lo = 1, hi = 16;  // size_at(lo) fits
  while (lo < hi) {
    const int mid = (lo + hi + 1) / 2;
    SM_ASSIGN_OR_RETURN(size_t s, size_at(mid));
    if (s <= bytes) lo = mid;
    else hi = mid - 1;
  }
  return std::move(tried.at(lo));
}

// tg, smallest qp within `max_error`.
Result<Trial> TgAtError(Coder& coder, const EncodeOptions& options, double max_error) {
  EncodeOptions o = WithoutTargets(options);
  o.mode = GeometryMode::kTg;
  std::map<int, Trial> tried;
  auto error_at = [&](int qp) -> Result<double> {
    auto it = tried.find(qp);
    if (it == tried.end()) {
      o.position_bits = qp;
      SM_ASSIGN_OR_RETURN(Trial t, coder.Run(o));
      SM_RETURN_IF_ERROR(Measure(coder.reference(), &t));
      it = tried.emplace(qp, std::move(t)).first;
    }
    return FinalHausdorff(it->second);
  };
  SM_ASSIGN_OR_RETURN(double best, error_at(16));
  if (best > max_error) {
    return InvalidArgument("mode tg reaches " + Percent(best) + " Hausdorff at best (qp 16); asked for " +
                           Percent(max_error));
  }
  int lo = 1, hi = 16;  // error_at(hi) is within the bound
  while (lo < hi) {
    const int mid = (lo + hi) / 2;
    SM_ASSIGN_OR_RETURN(double e, error_at(mid));
    if (e <= max_error) hi = mid;
    else lo = mid + 1;
  }
  return std::move(tried.at(hi));
}

std::string LayoutName(const Trial& t) {
  const BsplineStats& b = t.encoded.stats.bspline;
  return std::to_string(b.patches) + "x" + std::to_string(b.grid) + "^2";
}

constexpr uint32_t kPaperPatches = 50;
constexpr int kPaperGrid = 24;

// Layouts worth trying next to the automatic one (which `first` used): its
// patch count times 3/4 and 3/2, its grid 4 smaller, and the paper's 50
// patches of 24 x 24. Hausdorff error at
// a given rate varies by tens of percent between neighbouring layouts, and
// not in a pattern a rule of thumb captures (bench bspline sweeps), so the
// search measures them. Only when both patches and grid are automatic.
std::vector<std::pair<uint32_t, int>> OtherLayouts(const EncodeOptions& options, const Trial& first) {
  std::vector<std::pair<uint32_t, int>> out;
  if (options.patches != 0 || options.grid != 0) return out;
  const uint32_t p = first.encoded.stats.bspline.patches;
  const int g = int(first.encoded.stats.bspline.grid);
  if (p == 0) return out;
  auto add = [&](uint32_t pp, int gg) {
    pp = std::max<uint32_t>(1, pp);
    gg = std::max(gg, options.degree + 1);
    if (pp == p && gg == g) return;
    for (const auto& e : out) {
      if (e.first == pp && e.second == gg) return;
    }
    out.emplace_back(pp, gg);
  };
  add((3 * p + 2) / 4, g);
  add((3 * p + 1) / 2, g);
  add(p, g - 4);
  // The paper's layout, whose approximation floor is the lowest of these on
  // small meshes too (it wins only at high rates there).
  add(kPaperPatches, kPaperGrid);
  return out;
}

// Layouts to fall back to, largest first, when the automatic one's
// connectivity and patches section alone exceed the byte target: fewer
// patches cost fewer patch labels and cut paths (bunny at 5,878 bytes: the
// automatic 50 x 24^2 needs 7,043 bytes before its first control point, 6 x
// 8^2 fits with 5.2% Hausdorff where tg's qp 1 has 40%).
constexpr std::pair<uint32_t, int> kFallbackLayouts[] = {{12, 8}, {6, 8}, {3, 6}, {1, 4}};

// bspline at a byte target on the automatic layout (or the options' one);
// when that does not fit and both are automatic, the best of the smaller
// kFallbackLayouts that fit.
Result<Trial> FittingLayoutAtRate(Coder& coder, const EncodeOptions& o, uint64_t bytes, bool* fell_back) {
  *fell_back = false;
  Result<Trial> first = coder.Run(o);
  if (first.ok() || first.status().code() != StatusCode::kInvalidArgument || o.patches != 0 || o.grid != 0) {
    return first;
  }
  const DistortionOptions sparse = RankingSamples(coder.mesh());
  std::optional<Trial> best;
  std::string note = "bspline: the automatic layout does not fit " + std::to_string(bytes) + " bytes; smaller:";
  for (const auto& [patches, grid] : kFallbackLayouts) {
    EncodeOptions c = o;
    c.patches = patches;
    c.grid = std::max(grid, o.degree + 1);
    Result<Trial> t = coder.Run(c);
    // The codec checks its fixed bytes, not the codestream's own headers:
    // at these sizes a stream can end above the target.
    if (!t.ok() || t->encoded.bytes.size() > bytes) {
      if (!t.ok() && t.status().code() != StatusCode::kInvalidArgument) return t.status();
      note += " " + BaseName(c) + " does not fit either,";
      coder.Drop(c);
      continue;
    }
    SM_RETURN_IF_ERROR(Measure(coder.reference(), &*t, sparse, true));
    note += " " + LayoutName(*t) + " " + Percent(FinalHausdorff(*t)) + ",";
    if (!best || FinalHausdorff(*t) < FinalHausdorff(*best)) {
      if (best) coder.Drop(best->options);
      best = std::move(*t);
    } else {
      coder.Drop(t->options);
    }
  }
  if (!best) return first;
  coder.Drop(o);  // the automatic layout's session (memory grows with the mesh)
  note.pop_back();
  best->note = note + " (kept " + LayoutName(*best) + ")";
  best->distortion.clear();
  *fell_back = true;
  return std::move(*best);
}

Result<Trial> BsplineAtRate(Coder& coder, const EncodeOptions& options, uint64_t bytes, bool search) {
  EncodeOptions o = WithoutTargets(options);
  o.mode = GeometryMode::kBspline;
  o.target_bytes = bytes;
  bool fell_back = false;
  SM_ASSIGN_OR_RETURN(Trial best, FittingLayoutAtRate(coder, o, bytes, &fell_back));
  if (fell_back) return best;  // the fallback layouts were the search
  const std::vector<std::pair<uint32_t, int>> others = search ? OtherLayouts(options, best) : decltype(others)();
  if (others.empty()) return best;
  auto layout = [&](size_t i) {
    EncodeOptions c = o;
    c.patches = others[i].first;
    c.grid = others[i].second;
    return c;
  };
  // The next layout's session is made while this one is encoded and
  // measured: making one is mostly its segmentation, on one core. One ahead
  // at most, so that at most two sessions are held besides the best.
  auto prepare = [&](size_t i) {
    return i < others.size() ? std::async(std::launch::async, [&coder, c = layout(i)] { return coder.Prepare(c); })
                             : std::future<Status>();
  };
  std::future<Status> next = prepare(0);
  // Ranking needs no dense sampling; callers measure the winner as they need.
  const DistortionOptions sparse = RankingSamples(coder.mesh());
  SM_RETURN_IF_ERROR(Measure(coder.reference(), &best, sparse, true));
  std::string note = "bspline layouts at " + std::to_string(bytes) + " bytes: " + LayoutName(best) + " " +
                     Percent(FinalHausdorff(best));
  for (size_t i = 0; i < others.size(); ++i) {
    const EncodeOptions c = layout(i);
    const Status prepared = next.get();
    next = prepare(i + 1);
    Result<Trial> t = prepared.ok() ? coder.Run(c) : Result<Trial>(prepared);
    if (!t.ok()) {
      note += ", " + std::to_string(c.patches) + "x" + std::to_string(c.grid) + "^2 failed";
      continue;
    }
    SM_RETURN_IF_ERROR(Measure(coder.reference(), &*t, sparse, true));
    note += ", " + LayoutName(*t) + " " + Percent(FinalHausdorff(*t));
    // Within the byte target either way; the lower Hausdorff wins. The
    // loser's session is freed (memory grows with the mesh).
    if (FinalHausdorff(*t) < FinalHausdorff(best)) std::swap(best, *t);
    coder.Drop(t->options);
  }
  best.note = note + " (kept " + LayoutName(best) + ")";
  best.distortion.clear();
  return best;
}

// The step of q-bit quantization on the largest side, for continuous q.
double StepAt(const MeshScale& sc, double q) { return sc.side / (std::exp2(q) - 1); }

// The finest of a one-parameter family of encodes that fits in `bytes`:
// `set(o, x)` sets the refinement for parameter x, and sizes grow from
// `coarse` towards `fine`. The coarse end first (nothing if it does not
// fit), then a search of the bracket between the finest that fits and the
// coarsest that does not, until it is no wider than a bisection of `steps`
// encodes would leave it or the stream that fits is within 1.5% of `bytes`,
// with at most `steps` encodes. The next parameter
// is where the line through the two nearest sizes meets `bytes` (sizes grow
// about linearly with the refinement's bits), kept at least a tenth of the
// bracket from its ends; after a step that did not halve the bracket, a
// bisection, so the bracket at least halves every two encodes. Returns the
// stream and its parameter.
Result<std::optional<std::pair<Trial, double>>> FinestThatFits(Coder& coder, EncodeOptions o, uint64_t bytes,
                                                               double coarse, double fine, int steps,
                                                               void (*set)(EncodeOptions*, double, const MeshScale&),
                                                               const MeshScale& sc) {
  std::optional<std::pair<Trial, double>> fit;
  double good = coarse, bad = fine;
  double good_size = 0, bad_size = -1;  // bad_size < 0: not encoded
  double prev_x = coarse, prev_size = 0;  // the encode before the latest that fits (for the secant)
  const double tolerance = std::abs(fine - coarse) / std::exp2(double(steps - 1));
  double last_width = std::abs(fine - coarse) * 2;  // the bracket before the latest encode
  for (int it = 0; it < steps; ++it) {
    double x = coarse;
    if (it > 0) {
      const double width = std::abs(bad - good);
      // Done when the bracket is as narrow as a bisection would leave it,
      // or the stream that fits is within 1.5% of the budget.
      if (width <= tolerance || good_size >= 0.985 * double(bytes)) break;
      x = 0.5 * (good + bad);
      // A secant step, unless the latest did not halve the bracket (a
      // one-sided run on a curved size): then this one bisects.
      const bool secant = width <= 0.5 * last_width;
      last_width = width;
      // The secant through the bracket's ends, else through the two latest
      // that fit.
      double x0 = good, s0 = good_size, x1 = bad, s1 = bad_size;
      if (bad_size < 0) {
        x1 = prev_x;
        s1 = prev_size;
      }
      if (secant && s1 != s0 && x1 != x0) {
        const double guess = x0 + (double(bytes) - s0) * (x1 - x0) / (s1 - s0);
        const double lo = std::min(good, bad) + 0.1 * width;
        const double hi = std::max(good, bad) - 0.1 * width;
        if (std::isfinite(guess)) x = std::clamp(guess, lo, hi);
      }
    }
    set(&o, x, sc);
    SM_ASSIGN_OR_RETURN(Trial t, coder.Run(o));
    const double size = double(t.encoded.bytes.size());
    if (t.encoded.bytes.size() <= bytes) {
      prev_x = good;
      prev_size = good_size;
      good = x;
      good_size = size;
      fit.emplace(std::move(t), x);
    } else if (it == 0) {
      break;  // even the coarsest does not fit
    } else {
      bad = x;
      bad_size = size;
    }
  }
  return fit;
}

// Refined bspline streams within `bytes` on the layout of `layout` (mode
// bspline, no targets): for each base of RefineBases, the
// finest refinement step that fits (FinestThatFits on the step, sizes only),
// and a sparse layer over 60% of the plain stream's control bytes with the
// smallest threshold that fits. The one with the lowest Hausdorff error
// (sparse samples) wins; `plain` is the plain stream to beat (measured).
Result<Trial> RefinedAtRate(Coder& coder, const EncodeOptions& layout, bool chosen, uint64_t bytes, Trial plain,
                            const MeshScale& sc) {
  const DistortionOptions sparse = RankingSamples(coder.mesh());
  const double plain_error = FinalHausdorff(plain);
  Trial best = std::move(plain);
  std::string note;
  char buf[160];
  const std::string plain_note = best.note;
  // Every candidate is kept until all are measured: the visual guard ranks
  // them together (PickAtRate), which pairwise swaps cannot do.
  std::vector<Trial> candidates;
  auto consider = [&](Trial t, const std::string& what) -> Status {
    if (t.distortion.empty()) SM_RETURN_IF_ERROR(Measure(coder.reference(), &t, sparse, true));
    note += (note.empty() ? "" : ", ") + what + " " + std::to_string(t.encoded.bytes.size()) + " bytes " +
            Percent(FinalHausdorff(t)) + " " + Degrees(FinalNormalDeviation(t));
    candidates.push_back(std::move(t));
    return Status::Ok();
  };
  const uint32_t nv = coder.mesh().num_vertices();
  // The bases' searches (and the measures of what they find) are
  // independent: those of different layouts run at once (the streams do not
  // depend on it), those of one layout one after the other (its session
  // keeps one control encoding), then all are considered in order.
  const std::vector<RefineBase> bases = RefineBases(layout, nv, false, chosen);
  using Fit = Result<std::optional<std::pair<Trial, double>>>;
  std::vector<EncodeOptions> base_options;
  std::vector<std::vector<size_t>> groups;  // indices into bases, by layout
  for (size_t i = 0; i < bases.size(); ++i) {
    EncodeOptions o = WithoutTargets(bases[i].layout);
    o.control_bytes = ControlBytesAt(bases[i].control_bpv, nv);
    base_options.push_back(o);
    size_t g = 0;
    while (g < groups.size() && !(base_options[groups[g][0]].patches == o.patches &&
                                  base_options[groups[g][0]].grid == o.grid)) {
      ++g;
    }
    if (g == groups.size()) groups.emplace_back();
    groups[g].push_back(i);
  }
  std::vector<std::optional<Fit>> fits(bases.size());
  std::vector<std::future<void>> searches;
  for (const std::vector<size_t>& group : groups) {
    searches.push_back(std::async(std::launch::async, [&, group] {
      for (size_t i : group) {
        // The step of q-bit quantization, q from 2 (coarse) to 20.
        Fit fit = FinestThatFits(
            coder, base_options[i], bytes, 2, 20, 8,
            [](EncodeOptions* e, double q, const MeshScale& m) { e->refine_step = StepAt(m, q); }, sc);
        if (fit.ok() && *fit) {
          const Status st = Measure(coder.reference(), &(*fit)->first, sparse, true);
          if (!st.ok()) fit = st;
        }
        fits[i] = std::move(fit);
      }
    }));
  }
  for (auto& f : searches) f.get();
  for (size_t i = 0; i < bases.size(); ++i) {
    const double cbpv = bases[i].control_bpv;
    const EncodeOptions& o = base_options[i];
    Fit& result = *fits[i];
    if (!result.ok()) return result.status();
    auto fit = std::move(*result);
    if (!fit) continue;
    std::snprintf(buf, sizeof buf, "%s, control %.2g bpv + refinement to %.1f bits", BaseName(o).c_str(), cbpv,
                  fit->second);
    SM_RETURN_IF_ERROR(consider(std::move(fit->first), buf));
  }
  // A sparse layer: the worst vertices corrected, over fewer control bytes.
  if (!best.encoded.stats.bspline.layer_bytes.empty() && sc.diagonal > 0) {
    EncodeOptions o = WithoutTargets(layout);
    o.control_bytes = std::max<uint32_t>(128, uint32_t(0.6 * best.encoded.stats.bspline.layer_bytes.back()));
    // The threshold, relative to the diagonal, in log from 5% (coarse) to 0.01%.
    SM_ASSIGN_OR_RETURN(auto fit, FinestThatFits(
                                      coder, o, bytes, std::log(0.05), std::log(1e-4), 7,
                                      [](EncodeOptions* e, double x, const MeshScale& m) {
                                        e->refine_sparse = std::exp(x) * m.diagonal;
                                      },
                                      sc));
    if (fit) {
      std::snprintf(buf, sizeof buf, "sparse refinement beyond %s", Percent(std::exp(fit->second)).c_str());
      SM_RETURN_IF_ERROR(consider(std::move(fit->first), buf));
    }
  }
  if (!candidates.empty()) {
    candidates.insert(candidates.begin(), std::move(best));  // the plain stream first: it wins ties
    std::vector<const Trial*> all;
    for (const Trial& t : candidates) all.push_back(&t);
    best = std::move(candidates[PickAtRate(all)]);
  }
  if (!note.empty()) {
    best.note = (plain_note.empty() ? "" : plain_note + "; ") + "refined at " + std::to_string(bytes) + " bytes: " +
                note + " (plain " + Percent(plain_error) + (best.options.refine_step > 0 || best.options.refine_sparse > 0
                                                                ? ", refined kept)"
                                                                : ", kept)");
  }
  return best;
}

// A bspline probe: 12 layers from 64 codestream bytes to 24 bits per
// vertex, measured, bracketing the size at which a layout gets within
// `max_error`.
struct Probe {
  Trial trial;
  bool reaches = false;
  double floor = 1e30;         // best Hausdorff of any layer
  uint32_t good = 0, bad = 0;  // codestream bytes: first layer within, and the one before (0: none)
};

// The probe's encode at the layout of `o`, every layer measured (sparse
// samples: the probe only brackets sizes).
Result<Trial> RunProbe(Coder& coder, const EncodeOptions& o) {
  EncodeOptions probe = o;
  const double lo = 64, hi = std::max(8192.0, 3.0 * coder.mesh().num_vertices());
  constexpr int kProbeLayers = 12;
  probe.layers = kProbeLayers;
  for (int k = 0; k < kProbeLayers; ++k) {
    probe.layer_bytes.push_back(uint32_t(std::lround(lo * std::pow(hi / lo, k / double(kProbeLayers - 1)))));
  }
  SM_ASSIGN_OR_RETURN(Trial t, coder.Run(probe));
  SM_RETURN_IF_ERROR(Measure(coder.reference(), &t, RankingSamples(coder.mesh())));
  return t;
}

// Where the measured probe `t` crosses `max_error`: r's floor, reaches,
// good and bad (not its trial).
void BracketError(const Trial& t, double max_error, Probe* r) {
  const std::vector<uint32_t>& ends = t.encoded.stats.bspline.layer_bytes;
  if (ends.size() != t.distortion.size()) {
    // No patch (a layout whose grid is too large for every component codes
    // them all in mode tg): no layers, nothing to bracket.
    for (const Distortion& d : t.distortion) r->floor = std::min(r->floor, d.hausdorff);
    return;
  }
  size_t first = t.distortion.size();
  for (size_t k = 0; k < t.distortion.size(); ++k) {
    r->floor = std::min(r->floor, t.distortion[k].hausdorff);
    if (first == t.distortion.size() && t.distortion[k].hausdorff <= max_error) first = k;
  }
  if (first == t.distortion.size()) return;
  r->reaches = true;
  r->good = ends[first];
  r->bad = first > 0 ? ends[first - 1] : 0;
  if (first > 0) {
    // Start where the probe's curve, log error against log size, crosses
    // the bound: usually within a few percent of the answer.
    const double e0 = std::log(t.distortion[first - 1].hausdorff), e1 = std::log(t.distortion[first].hausdorff);
    const double s0 = std::log(double(std::max<uint32_t>(r->bad, 1))), s1 = std::log(double(r->good));
    if (e0 > e1) {
      const double x = s0 + (s1 - s0) * (e0 - std::log(max_error)) / (e0 - e1);
      r->good = std::clamp(uint32_t(std::exp(x) * 1.03), r->bad + 1, r->good);
    }
  }
}

Result<Probe> ProbeAtError(Coder& coder, const EncodeOptions& o, double max_error) {
  Probe r;
  SM_ASSIGN_OR_RETURN(r.trial, RunProbe(coder, o));
  BracketError(r.trial, max_error, &r);
  return r;
}

// bspline, smallest stream within `max_error`: a probe per layout (the
// automatic one and, with `search`, OtherLayouts), then, on the layout whose
// probe needs the fewest bytes, growth from the probe's estimate until a
// stream holds and a bisection towards the last size that did not, each
// step a full encode at that size.
constexpr double kHopelessFloor = 1.5;

Result<Trial> BsplineAtError(Coder& coder, const EncodeOptions& options, double max_error, bool search) {
  EncodeOptions o = WithoutTargets(options);
  o.mode = GeometryMode::kBspline;
  SM_ASSIGN_OR_RETURN(Probe chosen, ProbeAtError(coder, o, max_error));
  std::string note;
  // Layout floors differ by tens of percent, not by factors: when the
  // automatic layout's floor is far above the bound, the others will not
  // reach it either (refinement layers will), and probing them costs
  // seconds per 100k vertices.
  const bool hopeless = !chosen.reaches && chosen.floor > kHopelessFloor * max_error;
  const std::vector<std::pair<uint32_t, int>> others =
      search && !hopeless ? OtherLayouts(options, chosen.trial) : decltype(others)();
  auto describe = [&](const Probe& p) {
    return LayoutName(p.trial) + (p.reaches ? " about " + std::to_string(p.good) + " codestream bytes"
                                            : " floor " + Percent(p.floor));
  };
  if (!others.empty()) note = "bspline layouts within " + Percent(max_error) + ": " + describe(chosen);
  double floor = chosen.floor;
  for (const auto& [patches, grid] : others) {
    EncodeOptions c = o;
    c.patches = patches;
    c.grid = grid;
    Result<Probe> p = ProbeAtError(coder, c, max_error);
    if (!p.ok()) {
      note += ", " + std::to_string(patches) + "x" + std::to_string(grid) + "^2 failed";
      continue;
    }
    note += ", " + describe(*p);
    floor = std::min(floor, p->floor);
    if (p->reaches && (!chosen.reaches || p->good < chosen.good)) {
      std::swap(chosen, *p);
      std::swap(o, c);
    }
    coder.Drop(c);  // the layout that lost
  }
  if (!chosen.reaches) {
    return InvalidArgument("mode bspline reaches " + Percent(floor) + " Hausdorff at best here (its approximation " +
                           "floor with these patches and grid); asked for " + Percent(max_error) +
                           "; try --mode tg or auto, more --patches or a larger --grid");
  }
  uint32_t good = chosen.good, bad = chosen.bad;
  Trial best;
  for (int grow = 0;; ++grow) {
    o.control_bytes = good;
    SM_ASSIGN_OR_RETURN(best, coder.Run(o));
    SM_RETURN_IF_ERROR(Measure(coder.reference(), &best, DistortionOptions(), true));
    if (FinalHausdorff(best) <= max_error) break;
    if (grow == 8) {
      return InvalidArgument("mode bspline could not get within " + Percent(max_error) + " (reached " +
                             Percent(FinalHausdorff(best)) + " at " + std::to_string(best.encoded.bytes.size()) +
                             " bytes)");
    }
    bad = good;
    good = good + good / 4 + 16;
  }
  for (int step = 0; step < 4 && good - bad > std::max<uint32_t>(16, good / 32); ++step) {
    o.control_bytes = bad + (good - bad) / 2;
    SM_ASSIGN_OR_RETURN(Trial c, coder.Run(o));
    SM_RETURN_IF_ERROR(Measure(coder.reference(), &c, DistortionOptions(), true));
    if (FinalHausdorff(c) <= max_error) {
      good = o.control_bytes;
      best = std::move(c);
    } else {
      bad = o.control_bytes;
    }
  }
  if (!note.empty()) best.note = note + " (kept " + LayoutName(best) + ")";
  return best;
}

// Refined bspline streams within `max_error` on the layout of `layout`: for
// each base of RefineBases, refinement with equal steps of
// 2 E / sqrt(3) (every vertex then within E of its input), then, unless
// `vertex_bound`, steps growing by sqrt(2) while the measured Hausdorff error
// stays within E; and a sparse layer (threshold 0.7 E) over half the control
// bytes `plain` used, if there is a plain stream. The smallest stream within
// the bound wins; kInvalidArgument if none is.
Result<Trial> RefinedAtError(Coder& coder, const EncodeOptions& layout, bool chosen, double max_error,
                             bool vertex_bound, const Trial* plain, const MeshScale& sc, bool large) {
  std::optional<Trial> best;
  std::string note;
  char buf[160];
  auto within = [&](Trial* t) -> Result<bool> {
    if (vertex_bound && VertexError(coder.mesh(), *t, sc.diagonal) > max_error) return false;
    SM_RETURN_IF_ERROR(Measure(coder.reference(), t, DistortionOptions(), true));
    return FinalHausdorff(*t) <= max_error;
  };
  auto keep = [&](Trial t, const std::string& what) {
    note += (note.empty() ? "" : ", ") + what + " " + std::to_string(t.encoded.bytes.size()) + " bytes";
    if (!best || t.encoded.bytes.size() < best->encoded.bytes.size()) best = std::move(t);
  };
  const uint32_t nv = coder.mesh().num_vertices();
  // Equal steps of 2E/sqrt(3): a vertex in its cell is within E (a hair
  // less, for the float rounding of the output).
  const double bound_step = 2 * max_error * sc.diagonal / std::sqrt(3.0) * (1 - 1e-6);
  const int max_grow = vertex_bound ? 1 : large ? 2 : 5;
  for (const RefineBase& base : RefineBases(layout, nv, large, chosen)) {
    const double cbpv = base.control_bpv;
    EncodeOptions o = WithoutTargets(base.layout);
    o.control_bytes = ControlBytesAt(cbpv, nv);
    std::optional<Trial> good;
    int grow = 0;
    for (; grow < max_grow; ++grow) {
      o.refine_step = bound_step * std::pow(std::sqrt(2.0), grow);
      SM_ASSIGN_OR_RETURN(Trial t, coder.Run(o));
      SM_ASSIGN_OR_RETURN(bool ok, within(&t));
      if (!ok) break;
      good = std::move(t);
    }
    if (good && !vertex_bound && !large && grow < max_grow) {
      // Between the last step within the bound and the first beyond it.
      o.refine_step = bound_step * std::pow(std::sqrt(2.0), grow - 0.5);
      SM_ASSIGN_OR_RETURN(Trial t, coder.Run(o));
      SM_ASSIGN_OR_RETURN(bool ok, within(&t));
      if (ok) good = std::move(t);
    }
    if (good) {
      std::snprintf(buf, sizeof buf, "%s, control %.2g bpv + refinement step %.3g", BaseName(o).c_str(), cbpv,
                    good->options.refine_step);
      keep(std::move(*good), buf);
    }
  }
  if (plain != nullptr && !vertex_bound && !large && !plain->encoded.stats.bspline.layer_bytes.empty()) {
    EncodeOptions o = WithoutTargets(layout);
    o.control_bytes = std::max<uint32_t>(128, plain->encoded.stats.bspline.layer_bytes.back() / 2);
    o.refine_sparse = 0.7 * max_error * sc.diagonal;
    SM_ASSIGN_OR_RETURN(Trial t, coder.Run(o));
    SM_ASSIGN_OR_RETURN(bool ok, within(&t));
    if (ok) keep(std::move(t), "sparse refinement over half the control bytes");
  }
  if (!best) return InvalidArgument("no refined bspline stream within " + Percent(max_error));
  best->note = "refined within " + Percent(max_error) + ": " + note;
  return std::move(*best);
}

// tg, smallest qp whose cells keep every vertex within `max_error`.
Result<Trial> TgAtVertexBound(Coder& coder, const EncodeOptions& options, double max_error, const MeshScale& sc) {
  EncodeOptions o = WithoutTargets(options);
  o.mode = GeometryMode::kTg;
  for (int qp = 1; qp <= 16; ++qp) {
    if (QuantizationError(coder.mesh(), qp) > max_error) continue;
    o.position_bits = qp;
    SM_ASSIGN_OR_RETURN(Trial t, coder.Run(o));
    if (!t.verified) SM_RETURN_IF_ERROR(Coder::Verify(&t));
    if (VertexError(coder.mesh(), t, sc.diagonal) <= max_error) {
      SM_RETURN_IF_ERROR(Measure(coder.reference(), &t));
      return t;
    }
  }
  return InvalidArgument("mode tg cannot keep every vertex within " + Percent(max_error) + " (qp 16 at most)");
}

// bspline at a rate: the plain stream (with the layout search) and, unless
// the goal says no, the refined ones; the lowest Hausdorff error wins.
Result<Trial> BsplineBestAtRate(Coder& coder, const EncodeOptions& options, uint64_t bytes, const GeometryGoal& goal,
                                bool search) {
  // Without a layout search the refinement bases are known now: their
  // sessions are made while the plain stream is searched.
  std::vector<std::future<Status>> warm;
  if (!search && !goal.no_refine && coder.mesh().num_vertices() <= goal.search_max_vertices) {
    EncodeOptions layout = WithoutTargets(options);
    layout.mode = GeometryMode::kBspline;
    for (const RefineBase& base : RefineBases(layout, coder.mesh().num_vertices(), false, LayoutChosen(options))) {
      if (base.layout.patches == layout.patches && base.layout.grid == layout.grid) continue;
      warm.push_back(std::async(std::launch::async, [&coder, o = base.layout] { return coder.Prepare(o); }));
    }
  }
  Result<Trial> plain_or = BsplineAtRate(coder, options, bytes, search);
  for (auto& w : warm) SM_RETURN_IF_ERROR(w.get());
  SM_ASSIGN_OR_RETURN(Trial plain, std::move(plain_or));
  if (goal.no_refine) return plain;
  if (coder.mesh().num_vertices() > goal.search_max_vertices) {
    // A bisection of refined encodes costs minutes per million vertices.
    plain.note = (plain.note.empty() ? "" : plain.note + "; ") + "refinement not searched above " +
                 std::to_string(goal.search_max_vertices) + " vertices (--mode bspline --refine-qp N sets it)";
    return plain;
  }
  const DistortionOptions sparse = RankingSamples(coder.mesh());
  SM_RETURN_IF_ERROR(Measure(coder.reference(), &plain, sparse, true));
  const EncodeOptions layout = plain.options;
  SM_ASSIGN_OR_RETURN(Trial best, RefinedAtRate(coder, layout, LayoutChosen(options), bytes, std::move(plain),
                                                ScaleOf(coder.mesh())));
  best.distortion.clear();  // sparse samples: callers measure as they need
  return best;
}

// bspline control layers ending at errors (GeometryGoal::layer_errors).
Result<Trial> LayersAtErrors(Coder& coder, const EncodeOptions& options, const std::vector<double>& errors,
                             bool search) {
  Result<Trial> last = BsplineAtError(coder, options, errors.back(), search);
  if (!last.ok()) {
    if (last.status().code() != StatusCode::kInvalidArgument) return last.status();
    return InvalidArgument("--layer-error: " + last.status().message() +
                           " (the layers are control layers; refinement reaches lower errors with --max-error)");
  }
  EncodeOptions o = WithoutTargets(last->options);
  o.mode = GeometryMode::kBspline;
  const std::vector<uint32_t>& last_ends = last->encoded.stats.bspline.layer_bytes;
  if (last_ends.empty()) return std::move(*last);  // no patch: nothing to place
  std::vector<uint32_t> ends;
  std::vector<double> bound;  // per layer of `ends`
  std::string note = "layers by error:";
  // Where the layout's probe curve crosses each bound (its estimate, as
  // BsplineAtError starts from): one probe for all of them.
  SM_ASSIGN_OR_RETURN(const Trial probe, RunProbe(coder, o));
  for (size_t k = 0; k + 1 < errors.size(); ++k) {
    Probe p;
    BracketError(probe, errors[k], &p);
    const uint32_t at = p.good;
    note += " " + Percent(errors[k]) + " at about " + std::to_string(at) + " codestream bytes,";
    if (!p.reaches || at + 64 > last_ends.back() || (!ends.empty() && at <= ends.back() + 16)) {
      note += " (merged into the next: too close)";
      continue;
    }
    ends.push_back(at);
    bound.push_back(errors[k]);
  }
  ends.push_back(last_ends.back());
  bound.push_back(errors.back());
  o.layers = int(ends.size());
  o.layer_bytes = ends;
  SM_ASSIGN_OR_RETURN(Trial t, coder.Run(o));
  // The probe's estimate comes from sparse samples and an interpolation,
  // and the last layer's truncation shifts a little with the layer count: a
  // layer still above its bound gets more bytes (an earlier one 15%, while
  // it stays before the next layer; the last 2%), up to four times.
  for (int pass = 0;; ++pass) {
    SM_RETURN_IF_ERROR(Measure(coder.reference(), &t));
    if (pass == 4 || t.distortion.size() != ends.size()) break;
    bool grown = false;
    for (size_t k = 0; k < ends.size(); ++k) {
      if (t.distortion[k].hausdorff <= bound[k]) continue;
      const bool last_layer = k + 1 == ends.size();
      const uint32_t more = last_layer ? uint32_t(std::lround(1.02 * ends[k])) + 1
                                       : std::min<uint32_t>(uint32_t(std::lround(1.15 * ends[k])), ends[k + 1] - 16);
      if (more > ends[k] && (k == 0 || more > ends[k - 1] + 16)) {
        ends[k] = more;
        grown = true;
      }
    }
    if (!grown) break;
    o.layer_bytes = ends;
    SM_ASSIGN_OR_RETURN(t, coder.Run(o));
  }
  if (t.distortion.size() == ends.size()) {
    for (size_t k = 0; k < ends.size(); ++k) {
      if (t.distortion[k].hausdorff > bound[k]) {
        note += " layer " + std::to_string(k + 1) + " stays at " + Percent(t.distortion[k].hausdorff) + ", above " +
                Percent(bound[k]) + ",";
      }
    }
  }
  t.note = note + " " + Percent(errors.back()) + " the smallest stream within it" +
           (last->note.empty() ? "" : "; " + last->note);
  return t;
}

// bspline within an error bound: the smaller of the plain stream and the
// refined ones (only refined ones keep every vertex within a bound).
Result<Trial> BsplineBestAtError(Coder& coder, const EncodeOptions& options, double max_error, const GeometryGoal& goal,
                                 bool search) {
  Result<Trial> plain = goal.vertex_bound
                            ? Result<Trial>(InvalidArgument("plain bspline streams do not bound each vertex"))
                            : BsplineAtError(coder, options, max_error, search);
  if (goal.no_refine) return plain;
  EncodeOptions layout = WithoutTargets(plain.ok() ? plain->options : options);
  layout.mode = GeometryMode::kBspline;
  Result<Trial> refined =
      RefinedAtError(coder, layout, LayoutChosen(options), max_error, goal.vertex_bound, plain.ok() ? &*plain : nullptr,
                     ScaleOf(coder.mesh()), coder.mesh().num_vertices() > goal.search_max_vertices);
  if (!refined.ok()) {
    if (plain.ok()) return plain;
    return goal.vertex_bound ? refined.status()
                             : InvalidArgument(plain.status().message() + "; " + refined.status().message());
  }
  if (plain.ok() && plain->encoded.bytes.size() <= refined->encoded.bytes.size()) {
    plain->note = (plain->note.empty() ? "" : plain->note + "; ") + refined->note + " (plain kept)";
    return plain;
  }
  return refined;
}

// One mode's rate control: its stream for each kind of goal.
class ModeSearcher {
 public:
  virtual ~ModeSearcher() = default;
  // The stream of a whole-stream size in bytes.
  virtual Result<Trial> AtRate(uint64_t bytes) = 0;
  // The smallest stream whose surface is within max_error (symmetric
  // Hausdorff, relative to the diagonal).
  virtual Result<Trial> AtError(double max_error) = 0;
  // The smallest stream that keeps every vertex within max_error.
  virtual Result<Trial> AtVertexBound(double max_error) = 0;
  // No goal: the mode's own defaults.
  virtual Result<Trial> Default() = 0;

  Result<Trial> Within(double max_error, bool vertex_bound) {
    return vertex_bound ? AtVertexBound(max_error) : AtError(max_error);
  }
  // The goal: an error bound, else a rate, else the defaults.
  Result<Trial> At(const GeometryGoal& goal, uint64_t rate) {
    if (goal.max_error > 0) return Within(goal.max_error, goal.vertex_bound);
    return rate > 0 ? AtRate(rate) : Default();
  }
};

// tg: whole qp steps (TgAtRate, TgAtError, TgAtVertexBound); by default --qp.
// At a rate or an error bound, unless the options fix tangent_ratio, both
// the grid (stream 1.0) and local frames at kLocalTangentRatio (1.6): the
// lower Hausdorff error at the rate, the smaller stream within the bound.
// Every vertex within a bound: the grid (its cells are the bound).
class TgSearcher : public ModeSearcher {
 public:
  TgSearcher(Coder& coder, const EncodeOptions& options, const GeometryGoal& goal)
      : coder_(coder),
        options_(options),
        // Points (no faces) have no candidates: local frames would only be
        // the world axes, and nothing measures a surface.
        try_local_(goal.tg_local_frames && options.tangent_ratio == 0 && coder.mesh().num_faces() > 0) {}
  Result<Trial> AtRate(uint64_t bytes) override {
    Result<Trial> grid = TgAtRate(coder_, options_, bytes);
    if (!try_local_ || !grid.ok()) return grid;
    Result<Trial> local = TgAtRate(coder_, Local(), bytes);
    if (!local.ok()) return grid;
    auto grid_measure = std::async(std::launch::async, [&] { return Measure(coder_.reference(), &*grid); });
    const Status local_status = Measure(coder_.reference(), &*local);
    SM_RETURN_IF_ERROR(grid_measure.get());
    SM_RETURN_IF_ERROR(local_status);
    const bool pick_local = PickAtRate({&*grid, &*local}) == 1;
    Trial& t = pick_local ? *local : *grid;
    t.note = std::string(pick_local ? "local frames" : "the grid") + " kept: grid qp " +
             std::to_string(grid->options.position_bits) + " " + Percent(FinalHausdorff(*grid)) + ", local frames qp " +
             std::to_string(local->options.position_bits) + " " + Percent(FinalHausdorff(*local)) + " Hausdorff";
    return std::move(t);
  }
  Result<Trial> AtError(double max_error) override {
    Result<Trial> grid = TgAtError(coder_, options_, max_error);
    if (!try_local_) return grid;
    Result<Trial> local = TgAtError(coder_, Local(), max_error);
    if (!local.ok()) return grid;
    if (!grid.ok()) return local;
    const bool pick_local = local->encoded.bytes.size() < grid->encoded.bytes.size();
    Trial& t = pick_local ? *local : *grid;
    t.note = std::string(pick_local ? "local frames" : "the grid") + " kept: grid " +
             std::to_string(grid->encoded.bytes.size()) + " bytes, local frames " +
             std::to_string(local->encoded.bytes.size()) + " bytes";
    return std::move(t);
  }
  Result<Trial> AtVertexBound(double max_error) override {
    EncodeOptions o = options_;
    o.tangent_ratio = 0;
    return TgAtVertexBound(coder_, o, max_error, ScaleOf(coder_.mesh()));
  }
  Result<Trial> Default() override {
    EncodeOptions o = WithoutTargets(options_);
    o.mode = GeometryMode::kTg;
    return coder_.Run(o);
  }

 private:
  EncodeOptions Local() const {
    EncodeOptions o = options_;
    o.tangent_ratio = kLocalTangentRatio;
    return o;
  }
  Coder& coder_;
  EncodeOptions options_;
  bool try_local_;
};

// bspline: plain streams with the layout search and refined ones, as the
// goal allows (BsplineBestAtRate, BsplineBestAtError); by default the
// options' layout and rate.
class BsplineSearcher : public ModeSearcher {
 public:
  BsplineSearcher(Coder& coder, const EncodeOptions& options, const GeometryGoal& goal, bool search)
      : coder_(coder), options_(options), goal_(goal), search_(search) {}
  Result<Trial> AtRate(uint64_t bytes) override { return BsplineBestAtRate(coder_, options_, bytes, goal_, search_); }
  Result<Trial> AtError(double max_error) override {
    GeometryGoal g = goal_;
    g.vertex_bound = false;
    return BsplineBestAtError(coder_, options_, max_error, g, search_);
  }
  Result<Trial> AtVertexBound(double max_error) override {
    GeometryGoal g = goal_;
    g.vertex_bound = true;
    return BsplineBestAtError(coder_, options_, max_error, g, search_);
  }
  Result<Trial> Default() override {
    EncodeOptions o = options_;
    o.mode = GeometryMode::kBspline;
    return coder_.Run(o);
  }

 private:
  Coder& coder_;
  EncodeOptions options_;
  GeometryGoal goal_;
  bool search_;
};

std::string Describe(const Trial& t);

// A choice and why.
struct Pick {
  Trial trial;
  std::string why;
};

// The comparator across modes (auto): both at the goal, and the better.
// Within an error bound: the smaller stream. At a rate (with none: at the
// size of tg's default stream): the lower Hausdorff error, a larger bspline
// stream only if it also beats tg's curve at its own size.
Result<Pick> CompareModes(Coder& coder, ModeSearcher& tg_search, ModeSearcher& bs_search,
                          const GeometryGoal& goal, uint64_t rate) {
  if (goal.max_error > 0) {
    Result<Trial> tg = tg_search.Within(goal.max_error, goal.vertex_bound);
    Result<Trial> bs = bs_search.Within(goal.max_error, goal.vertex_bound);
    if (!tg.ok() && !bs.ok()) {
      return InvalidArgument("no mode reaches " + Percent(goal.max_error) + ": " + tg.status().message() + "; " +
                             bs.status().message());
    }
    const bool pick_bs = bs.ok() && (!tg.ok() || bs->encoded.bytes.size() < tg->encoded.bytes.size());
    const std::string why = "auto, within " + Percent(goal.max_error) + ": " +
                            (tg.ok() ? Describe(*tg) : "tg cannot") + " / " + (bs.ok() ? Describe(*bs) : "bspline cannot");
    return Pick{std::move(pick_bs ? *bs : *tg), why};
  }
  Result<Trial> tg = rate > 0 ? tg_search.AtRate(rate) : tg_search.Default();
  const uint64_t bytes = rate > 0 ? rate : (tg.ok() ? tg->encoded.bytes.size() : 0);
  Result<Trial> bs = bs_search.AtRate(bytes);
  if (!tg.ok() && !bs.ok()) {
    return InvalidArgument("no mode fits " + std::to_string(bytes) + " bytes: " + tg.status().message() + "; " +
                           bs.status().message());
  }
  if (!bs.ok()) {
    SM_RETURN_IF_ERROR(Measure(coder.reference(), &*tg));
    // The reason first: a braced list initializes in order, and the trial
    // is moved from before a later clause would read it.
    std::string why = "auto: " + Describe(*tg) + " (bspline: " + bs.status().message() + ")";
    return Pick{std::move(*tg), std::move(why)};
  }
  if (!tg.ok()) {
    SM_RETURN_IF_ERROR(Measure(coder.reference(), &*bs, DistortionOptions(), true));
    std::string why = "auto: " + Describe(*bs) + " (tg: " + tg.status().message() + ")";
    return Pick{std::move(*bs), std::move(why)};
  }
  {
    // Both at once (independent).
    auto tg_measure = std::async(std::launch::async, [&] {
      return tg->distortion.empty() ? Measure(coder.reference(), &*tg) : Status::Ok();
    });
    const Status bs_status = Measure(coder.reference(), &*bs, DistortionOptions(), true);
    const Status tg_status = tg_measure.get();
    SM_RETURN_IF_ERROR(tg_status);
    SM_RETURN_IF_ERROR(bs_status);
  }
  bool pick_bs = FinalHausdorff(*bs) < FinalHausdorff(*tg);
  std::string why = "auto, at " + std::to_string(bytes) + " bytes: " + Describe(*tg) + " / " + Describe(*bs);
  if (pick_bs && tg->options.position_bits < 16 && bs->encoded.bytes.size() > tg->encoded.bytes.size()) {
    // tg meets a rate in whole qp steps, so its stream may be well below the
    // rate. bspline, larger, must also beat tg's curve at its own size (log
    // error interpolated between qp and qp + 1), or the smaller tg stream,
    // nearly as good, is the better trade.
    EncodeOptions next = tg->options;
    next.position_bits += 1;
    SM_ASSIGN_OR_RETURN(Trial t1, coder.Run(next));
    SM_RETURN_IF_ERROR(Measure(coder.reference(), &t1));
    const double b0 = double(tg->encoded.bytes.size()), b1 = double(t1.encoded.bytes.size());
    const double e0 = std::log(std::max(FinalHausdorff(*tg), 1e-300)), e1 = std::log(std::max(FinalHausdorff(t1), 1e-300));
    const double at = b1 > b0 ? std::exp(e0 + (e1 - e0) * (double(bs->encoded.bytes.size()) - b0) / (b1 - b0))
                              : FinalHausdorff(*tg);
    if (!(FinalHausdorff(*bs) < at)) {
      pick_bs = false;
      why += " (tg's curve reaches " + Percent(at) + " at the bspline size: tg kept)";
    }
  }
  // The visual guard (VisiblyNoisier) over the Hausdorff ranking.
  Trial& picked = pick_bs ? *bs : *tg;
  Trial& other = pick_bs ? *tg : *bs;
  if (VisiblyNoisier(picked, other)) {
    why += " (" + std::string(pick_bs ? "bspline" : "tg") + " is visibly noisier: normal deviation " +
           Degrees(FinalNormalDeviation(picked)) + " against " + Degrees(FinalNormalDeviation(other)) + "; " +
           (pick_bs ? "tg" : "bspline") + " kept)";
    pick_bs = !pick_bs;
  }
  return Pick{std::move(pick_bs ? *bs : *tg), why};
}

Result<ChosenGeometry> Finish(Trial t, std::string reason) {
  if (!t.verified) SM_RETURN_IF_ERROR(Coder::Verify(&t));
  ChosenGeometry c;
  c.encoded = std::move(t.encoded);
  c.decoded = std::move(t.decoded);
  c.options = t.options;
  c.distortion = std::move(t.distortion);
  c.reason = std::move(reason);
  c.encode_ms = t.encode_ms;
  c.decode_ms = t.decode_ms;
  return c;
}

std::string Describe(const Trial& t) {
  std::string s = t.options.mode == GeometryMode::kTg ? "tg qp " + std::to_string(t.options.position_bits)
                                                      : std::string("bspline");
  if (t.options.mode == GeometryMode::kTg && t.options.tangent_ratio > 0) s += " (local frames)";
  s += " " + std::to_string(t.encoded.bytes.size()) + " bytes";
  if (!t.distortion.empty()) {
    s += ", " + Percent(FinalHausdorff(t)) + " Hausdorff, " + Degrees(FinalNormalDeviation(t)) + " normal deviation";
  }
  return s;
}

}  // namespace

uint64_t TargetBytes(const EncodeOptions& options, uint32_t num_vertices) {
  if (options.target_bytes > 0) return options.target_bytes;
  if (options.target_bpv > 0) return uint64_t(std::llround(options.target_bpv * num_vertices / 8.0));
  return 0;
}

Result<ChosenGeometry> ChooseAndEncodeAtGoal(const Mesh& mesh, const EncodeOptions& options,
                                             const GeometryGoal& goal);

Result<ChosenGeometry> ChooseAndEncode(const Mesh& mesh, const EncodeOptions& options, const GeometryGoal& in_goal) {
  GeometryGoal goal = in_goal;
  if (goal.near_lossless_qp > 0) {
    if (goal.max_error > 0) return InvalidArgument("give --near-lossless or --max-error, not both");
    goal.max_error = QuantizationError(mesh, goal.near_lossless_qp);
    goal.vertex_bound = true;
    if (!(goal.max_error > 0)) return InvalidArgument("near-lossless: the mesh has no extent");
  }
  SM_ASSIGN_OR_RETURN(ChosenGeometry c, ChooseAndEncodeAtGoal(mesh, options, goal));
  const uint64_t rate = goal.max_error > 0 ? 0 : TargetBytes(options, mesh.num_vertices());
  const size_t got = c.encoded.bytes.size();
  // tg meets a rate from below in whole qp steps; it misses it only at qp 16.
  const bool tg_saturated = c.options.mode == GeometryMode::kTg && c.options.position_bits >= 16;
  if (rate > 0 && double(got) < 0.97 * double(rate) && (c.options.mode == GeometryMode::kBspline || tg_saturated)) {
    const double nv = std::max<uint32_t>(1, mesh.num_vertices());
    char buf[512];
    if (c.options.mode == GeometryMode::kBspline) {
      const BsplineStats& b = c.encoded.stats.bspline;
      std::snprintf(buf, sizeof buf,
                    "below the target: %zu of %llu bytes (%.2f of %.2f bits/vertex); %u patches of %ux%u control "
                    "points reach their approximation floor there (more --patches, a larger --grid, or --mode tg "
                    "go further)",
                    got, (unsigned long long)rate, 8.0 * double(got) / nv, 8.0 * double(rate) / nv, b.patches, b.grid,
                    b.grid);
    } else {
      std::snprintf(buf, sizeof buf,
                    "below the target: %zu of %llu bytes (%.2f of %.2f bits/vertex); tg at qp %d is the finest "
                    "quantization",
                    got, (unsigned long long)rate, 8.0 * double(got) / nv, 8.0 * double(rate) / nv,
                    c.options.position_bits);
    }
    c.warning = buf;
  }
  return c;
}

Result<ChosenGeometry> ChooseAndEncodeAtGoal(const Mesh& mesh, const EncodeOptions& options,
                                             const GeometryGoal& goal) {
  const uint64_t rate = TargetBytes(options, mesh.num_vertices());
  if (rate > 0 && goal.max_error > 0) return InvalidArgument("give a rate (--bytes, --bpv) or --max-error, not both");
  if (goal.max_error < 0 || !std::isfinite(goal.max_error)) return InvalidArgument("--max-error must be positive");
  const bool explicit_refine = goal.refine_qp > 0 || goal.refine_sparse > 0;
  if (explicit_refine && (rate > 0 || goal.max_error > 0)) {
    return InvalidArgument("--refine-qp and --refine-sparse set the refinement themselves; with --bytes, --bpv or "
                           "--max-error the rate control chooses it (leave them out)");
  }
  if (explicit_refine && (goal.auto_mode || options.mode != GeometryMode::kBspline)) {
    return InvalidArgument("refinement layers are a bspline feature: add --mode bspline");
  }
  if (goal.vertex_bound && !(goal.max_error > 0)) return InvalidArgument("a vertex bound needs --max-error");
  const bool explicit_layers = !options.layer_bpv.empty();
  if (explicit_layers && (rate > 0 || goal.max_error > 0)) {
    return InvalidArgument("--layer-bpv sets the size (its last layer): leave out --bytes, --bpv and --max-error");
  }
  if (explicit_layers && (goal.auto_mode || options.mode != GeometryMode::kBspline)) {
    return InvalidArgument("--layer-bpv places the layers of mode bspline: add --mode bspline");
  }
  if (!goal.layer_errors.empty()) {
    if (rate > 0 || goal.max_error > 0 || explicit_refine || explicit_layers) {
      return InvalidArgument("--layer-error sets the layers and the size (its last bound): leave out --bytes, --bpv, "
                             "--max-error, --layer-bpv and refinement");
    }
    if (goal.auto_mode || options.mode != GeometryMode::kBspline) {
      return InvalidArgument("--layer-error places the layers of mode bspline: add --mode bspline");
    }
    if (goal.layer_errors.size() > 16) return InvalidArgument("--layer-error: at most 16 layers");
    for (size_t k = 0; k < goal.layer_errors.size(); ++k) {
      const double e = goal.layer_errors[k];
      if (!(e > 0 && e <= 1)) return InvalidArgument("--layer-error: each bound must be in (0, 1] of the diagonal");
      if (k > 0 && !(e < goal.layer_errors[k - 1])) return InvalidArgument("--layer-error: the bounds must decrease");
    }
    Coder coder(mesh, options);
    const bool search = goal.search_layouts && mesh.num_vertices() <= goal.search_max_vertices;
    // Every layer measured (LayersAtErrors): the log gives each layer's error.
    SM_ASSIGN_OR_RETURN(Trial t, LayersAtErrors(coder, options, goal.layer_errors, search));
    std::string why = t.note;
    return Finish(std::move(t), std::move(why));
  }
  const MeshScale scale = ScaleOf(mesh);
  if (explicit_refine || explicit_layers) {
    EncodeOptions o = options;
    if (goal.refine_qp > 0) o.refine_step = scale.side / double((1 << goal.refine_qp) - 1);
    if (goal.refine_sparse > 0) o.refine_sparse = goal.refine_sparse * scale.diagonal;
    Coder coder(mesh, o);
    SM_ASSIGN_OR_RETURN(Trial t, coder.Run(o));
    const size_t layers = std::max<size_t>(1, t.encoded.layer_positions.size());
    if (goal.measure && t.distortion.size() != layers) SM_RETURN_IF_ERROR(Measure(coder.reference(), &t));
    return Finish(std::move(t), "");
  }
  const bool try_bspline = !goal.auto_mode || mesh.num_vertices() >= goal.auto_min_vertices;
  // Layouts are searched only for a goal the user gave: at auto's default
  // (tg's size at --qp, a high rate where the refinement layers set the
  // error) the neighbouring layouts measured the same bspline error on every
  // shared mesh at twice the time.
  const bool search = goal.search_layouts && (rate > 0 || goal.max_error > 0) &&
                      mesh.num_vertices() <= goal.search_max_vertices;
  Coder coder(mesh, options);
  auto measured = [&](Trial t, std::string why) -> Result<ChosenGeometry> {
    const size_t layers = std::max<size_t>(1, t.encoded.layer_positions.size());
    if (goal.measure && t.distortion.size() != layers) SM_RETURN_IF_ERROR(Measure(coder.reference(), &t));
    if (!t.note.empty()) why = why.empty() ? t.note : why + "; " + t.note;
    return Finish(std::move(t), std::move(why));
  };
  TgSearcher tg(coder, options, goal);
  BsplineSearcher bs(coder, options, goal, search);

  if (!goal.auto_mode || goal.progressive) {
    const bool is_tg = !goal.auto_mode && options.mode == GeometryMode::kTg;
    ModeSearcher& searcher = is_tg ? static_cast<ModeSearcher&>(tg) : bs;
    SM_ASSIGN_OR_RETURN(Trial t, searcher.At(goal, rate));
    std::string why;
    if (goal.max_error > 0) {
      why = "smallest " + std::string(is_tg ? "tg" : "bspline") + " stream within " + Percent(goal.max_error) + ": " +
            Describe(t);
    }
    if (goal.auto_mode) why = "auto, progressive: bspline only" + (why.empty() ? "" : "; " + why);
    return measured(std::move(t), why);
  }
  if (!try_bspline) {
    SM_ASSIGN_OR_RETURN(Trial t, tg.At(goal, rate));
    const std::string why = "auto: tg (" + std::to_string(mesh.num_vertices()) + " vertices, fewer than the " +
                            std::to_string(goal.auto_min_vertices) + " that bspline patches need)";
    return measured(std::move(t), why);
  }
  SM_ASSIGN_OR_RETURN(Pick pick, CompareModes(coder, tg, bs, goal, rate));
  return measured(std::move(pick.trial), pick.why);
}

}  // namespace splinemesh
