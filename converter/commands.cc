// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
#include "commands.h"

#include <unistd.h>

#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <map>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "gltf_io.h"
#include "gltf_transcode.h"
#include "mesh_convert.h"
#include "mesh_io.h"

namespace splinemesh {

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

using Clock = std::chrono::steady_clock;

std::string Fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, v);
  return buf;
}

size_t FileSize(const std::string& path) {
  std::error_code ec;
  const auto n = fs::file_size(path, ec);
  return ec ? 0 : size_t(n);
}

// The input as a glTF model, whatever its format.
Result<LoadedModel> LoadAny(const std::string& path, const ResourcePolicy& resources) {
  if (IsGltfPath(path)) return LoadGltf(path, resources);
  SM_ASSIGN_OR_RETURN(MeshData mesh, ReadMeshFile(path));
  if (mesh.num_vertices() == 0) return InvalidArgument(path + ": the file has no vertices");
  LoadedModel lm;
  lm.model = MeshToModel(mesh, fs::path(path).stem().string());
  lm.base_dir = fs::path(path).parent_path().string();
  lm.notes = mesh.notes;
  return lm;
}

double SectionBits(const StreamStats& s, const std::string& name) {
  double bits = 0;
  for (const auto& sec : s.sections) {
    // "geometry" stands for whatever codes positions in either mode.
    if (sec.name == name || (name == "geometry" && (sec.name == "patches" || sec.name == "control" || sec.name == "refine"))) {
      bits += 8.0 * double(sec.bytes);
    }
  }
  return bits;
}

// `from_encoder`: with what only the encoder knows (fit errors, times);
// without, what Inspect reads off a stream.
// One attribute of a stream's attributes section, for reports.
// From the encoder, also every prediction it tried ("tried": name -> payload
// bytes).
json AttributeJson(const AttributeStats& a, double num_vertices) {
  json j = {{"kind", AttributeKindName(a.kind)}, {"components", a.components},
            {"bits", a.bits},                    {"predictor", a.predictor},
            {"bytes", a.bytes},                  {"bits_per_vertex", 8.0 * double(a.bytes) / num_vertices}};
  if (!a.tried.empty()) {
    json tried = json::object();
    for (const auto& [name, bytes] : a.tried) tried[name] = bytes;
    j["tried"] = tried;
  }
  return j;
}

json StatsJson(const StreamStats& s, bool from_encoder) {
  json sections = json::object();
  for (const auto& sec : s.sections) sections[sec.name] = sec.bytes;
  json j = {{"mode", GeometryModeName(s.mode)},
          {"position_bits", s.position_bits},
          {"tangent_ratio", s.tangent_ratio},
          {"sections", sections},
          {"welded_vertices", s.welded_vertices},
          {"manifold_vertices", s.manifold_vertices},
          {"dummy_vertices", s.dummy_vertices},
          {"components", s.components},
          {"non_manifold_copies", s.non_manifold_copies},
          {"degenerate_faces", s.degenerate_faces},
          {"loose_vertices", s.loose_vertices},
          {"seam_vertices", s.seam_vertices},
          {"splits", s.splits},
          {"merges", s.merges},
          {"jumps", s.jumps}};
  if (s.mode == GeometryMode::kBspline) {
    const BsplineStats& b = s.bspline;
    j["bspline"] = {{"patches", b.patches},
                    {"grid", b.grid},
                    {"patch_faces", b.patch_faces},
                    {"patch_boundary", b.patch_boundary},
                    {"cut_paths", b.cut_paths},
                    {"cut_edges", b.cut_edges},
                    {"tg_components", b.tg_components},
                    {"tg_vertices", b.tg_vertices},
                    {"layer_codestream_bytes", b.layer_bytes},
                    {"refine_layers", b.refine_layers}};
    if (from_encoder) {
      j["bspline"]["patch_fit_max_error"] = b.patch_fit_max_error;
      j["bspline"]["merged_layers"] = b.merged_layers;
      j["bspline"]["times_ms"] = {{"segment", b.segment_ms},
                                  {"parameterize_cpu", b.parameterize_ms},
                                  {"fit_cpu", b.fit_ms},
                                  {"parameterize_and_fit", b.patches_wall_ms},
                                  {"images", b.image_ms},
                                  {"decode_layers", b.verify_ms}};
    }
  }
  return j;
}

void PrintNotes(const std::vector<std::string>& notes, std::ostream& log) {
  for (const std::string& n : notes) log << "  note: " << n << "\n";
}

}  // namespace

bool IsGltfPath(const std::string& path) {
  const std::string e = LowercaseExtension(path);
  return e == ".gltf" || e == ".glb";
}

bool IsMeshPath(const std::string& path) {
  const std::string e = LowercaseExtension(path);
  return e == ".obj" || e == ".ply" || e == ".stl";
}

namespace {

// A one-line progress report on a terminal (standard error) for encodes
// that run longer than two seconds: what is being encoded and the time so
// far, redrawn four times a second, erased when done.
class ProgressLine {
 public:
  explicit ProgressLine(bool enabled) : enabled_(enabled && isatty(STDERR_FILENO)), start_(Clock::now()) {
    if (enabled_) thread_ = std::thread([this] { Run(); });
  }
  ~ProgressLine() { Stop(); }
  // Erases the line; nothing is drawn after.
  void Stop() {
    if (!thread_.joinable()) return;
    {
      std::lock_guard<std::mutex> lock(mu_);
      done_ = true;
    }
    cv_.notify_all();
    thread_.join();
    if (shown_) std::fprintf(stderr, "\r\033[K");
  }
  void Set(const std::string& what) {
    std::lock_guard<std::mutex> lock(mu_);
    what_ = what;
  }

 private:
  void Run() {
    std::unique_lock<std::mutex> lock(mu_);
    while (!cv_.wait_for(lock, std::chrono::milliseconds(250), [this] { return done_; })) {
      const double s = std::chrono::duration<double>(Clock::now() - start_).count();
      if (s < 2.0) continue;
      std::fprintf(stderr, "\r\033[Ksplinemesh encode: %s, %.0f s", what_.c_str(), s);
      std::fflush(stderr);
      shown_ = true;
    }
  }

  const bool enabled_;
  const Clock::time_point start_;
  std::thread thread_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::string what_ = "reading";
  bool done_ = false, shown_ = false;
};

}  // namespace

Status RunEncode(const EncodeJob& job, std::ostream& log) {
  ProgressLine progress(!job.quiet);
  const auto t0 = Clock::now();
  SM_ASSIGN_OR_RETURN(LoadedModel in, LoadAny(job.input, job.resources));
  const auto t1 = Clock::now();
  TranscodeReport report;
  ModelEncodeOptions mo;
  mo.codec = job.options;
  mo.keep_unused = job.keep_unused;
  mo.attribute_bits = job.attribute_bits;
  mo.raw_attributes = job.raw_attributes;
  mo.compress_animation = job.compress_animation;
  mo.animation_bits = job.animation_bits;
  mo.progress = [&progress](const std::string& what) { progress.Set(what); };
  mo.goal = job.goal;
  mo.goal.measure |= !job.report.empty();
  SM_ASSIGN_OR_RETURN(tinygltf::Model out, EncodeModel(in.model, mo, &report));
  const auto t2 = Clock::now();
  std::vector<std::string> notes = in.notes;
  notes.insert(notes.end(), report.notes.begin(), report.notes.end());
  notes.insert(notes.end(), report.animation.notes.begin(), report.animation.notes.end());
  progress.Set("writing " + job.output);
  SM_RETURN_IF_ERROR(SaveGltf(std::move(out), job.output, &notes));
  const auto t3 = Clock::now();
  OutputCheck check;
  if (job.check_output) {
    progress.Set("checking " + job.output);
    check = job.check_output(job.output);
  }
  progress.Stop();

  const size_t in_bytes = FileSize(job.input), out_bytes = FileSize(job.output);
  size_t stream_bytes = 0, compressed = 0;
  json prims = json::array();
  for (const PrimitiveReport& p : report.primitives) {
    json j = {{"mesh", p.mesh}, {"primitive", p.primitive}, {"compressed", p.compressed}};
    if (!p.note.empty()) j["note"] = p.note;
    if (p.compressed) {
      ++compressed;
      j["shares_stream"] = p.shares_stream;
      if (!p.shares_stream) stream_bytes += p.stream_bytes;
      const double nv = std::max<double>(1, p.vertices);
      j["vertices"] = p.vertices;
      j["faces"] = p.faces;
      j["stream_bytes"] = p.stream_bytes;
      j["raw_bytes"] = p.raw_bytes;
      j["bits_per_vertex"] = 8.0 * double(p.stream_bytes) / nv;
      j["connectivity_bits_per_vertex"] =
          (SectionBits(p.stats, "connectivity") + SectionBits(p.stats, "topology")) / nv;
      j["geometry_bits_per_vertex"] = SectionBits(p.stats, "geometry") / nv;
      j["attributes_bits_per_vertex"] = SectionBits(p.stats, "attributes") / nv;
      json atts = json::array();
      for (size_t k = 0; k < p.attributes.size(); ++k) {
        const auto& [semantic, a] = p.attributes[k];
        json err = json::object();
        if (k < p.attribute_errors.size()) {
          const auto& e = p.attribute_errors[k];
          err = {{e.angle ? "max_degrees" : "max", e.max}, {e.angle ? "mean_degrees" : "mean", e.mean}};
          if (e.texture_width > 0) {
            err["texture"] = {e.texture_width, e.texture_height};
            err["max_texels"] = e.texel_max;
            err["mean_texels"] = e.texel_mean;
          }
        }
        json aj = AttributeJson(a, nv);
        aj["semantic"] = semantic;
        aj["error"] = err;
        atts.push_back(aj);
      }
      if (!atts.empty()) j["attributes"] = atts;
      j["mode"] = GeometryModeName(p.mode);
      if (p.mode == GeometryMode::kTg) j["qp"] = p.position_bits;
      if (!p.choice.empty()) j["choice"] = p.choice;
      j["progressive"] = p.layer_prefix.size() > 1;
      j["encode_ms"] = p.encode_ms;
      j["choose_ms"] = p.choose_ms;
      j["verify_decode_ms"] = p.decode_ms;
      j["stream"] = StatsJson(p.stats, true);
      auto distortion_json = [](const Distortion& d) {
        return json{{"hausdorff", d.hausdorff}, {"mean", d.mean},     {"rms", d.rms},
                    {"psnr", d.psnr},           {"diagonal", d.diagonal}, {"samples", d.forward.samples + d.backward.samples},
                    {"normal_angle_degrees", d.normal_angle}};
      };
      if (!p.distortion.empty()) j["distortion"] = distortion_json(p.distortion.back());
      if (!p.layer_prefix.empty()) {
        json layers = json::array();
        for (size_t k = 0; k < p.layer_prefix.size(); ++k) {
          const bool refine = k + p.stats.bspline.refine_layers >= p.layer_prefix.size();
          json l = {{"layer", k + 1},
                    {"kind", refine ? "refinement" : "control"},
                    {"prefix_bytes", p.layer_prefix[k]},
                    {"bits_per_vertex", 8.0 * double(p.layer_prefix[k]) / nv},
                    {"vertex_max_error", p.layer_max_error[k]},
                    {"vertex_rms_error", p.layer_rms_error[k]}};
          if (p.distortion.size() == p.layer_prefix.size()) l["distortion"] = distortion_json(p.distortion[k]);
          layers.push_back(l);
        }
        j["layers"] = layers;
      }
    }
    prims.push_back(j);
  }
  if (!job.quiet) {
    log << "splinemesh encode: " << job.input << " -> " << job.output << " (mode "
        << (job.goal.auto_mode ? "auto" : GeometryModeName(job.options.mode));
    if (job.goal.auto_mode || job.options.mode == GeometryMode::kBspline) {
      log << "; bspline: "
          << (job.options.patches ? std::to_string(job.options.patches) : std::string("auto")) << " patches, "
          << (job.options.grid ? std::to_string(job.options.grid) + "x" + std::to_string(job.options.grid)
                               : std::string("auto grid"))
          << ", degree " << job.options.degree << ", " << job.options.layers << " layers";
    }
    if (job.goal.max_error > 0) log << "; max error " << Fixed(100 * job.goal.max_error, 4) << "% of the diagonal";
    log << ")\n";
    for (const PrimitiveReport& p : report.primitives) {
      log << "  mesh " << p.mesh << " primitive " << p.primitive << ": ";
      if (p.compressed && p.shares_stream) {
        log << p.note;
      } else if (p.compressed) {
        const double nv = std::max<double>(1, p.vertices);
        log << p.vertices << " vertices, " << p.faces << " faces -> mode " << GeometryModeName(p.mode);
        if (p.mode == GeometryMode::kTg) log << " qp " << p.position_bits;
        if (p.mode == GeometryMode::kTg && p.stats.tangent_ratio > 0) {
          log << " on local frames (tangential step " << p.stats.tangent_ratio << "x)";
        }
        if (p.mode == GeometryMode::kBspline) {
          log << " (" << p.stats.bspline.patches << " patches of " << p.stats.bspline.grid << "x" << p.stats.bspline.grid;
          if (p.stats.bspline.tg_components > 0) {
            log << ", " << p.stats.bspline.tg_components << " small components in tg";
          }
          log << ")";
        }
        log << ", " << p.stream_bytes << " bytes ("
            << Fixed(8.0 * double(p.stream_bytes) / nv, 2) << " bits/vertex: connectivity "
            << Fixed((SectionBits(p.stats, "connectivity") + SectionBits(p.stats, "topology")) / nv, 2)
            << ", geometry " << Fixed(SectionBits(p.stats, "geometry") / nv, 2);
        if (!p.attributes.empty()) log << ", attributes " << Fixed(SectionBits(p.stats, "attributes") / nv, 2);
        log << ")";
        if (!p.note.empty()) log << "; " << p.note;
        for (size_t k = 0; k < p.attributes.size(); ++k) {
          const auto& [semantic, a] = p.attributes[k];
          log << "\n    " << semantic << ": " << a.bytes << " bytes (" << Fixed(8.0 * double(a.bytes) / nv, 2)
              << " bits/vertex; " << (a.bits > 0 ? std::to_string(a.bits) + " bits" : std::string("exact")) << ", "
              << a.predictor << ")";
          if (k < p.attribute_errors.size() && p.attribute_errors[k].max > 0) {
            const auto& e = p.attribute_errors[k];
            if (e.angle) {
              log << ", error max " << Fixed(e.max, 3) << "° mean " << Fixed(e.mean, 3) << "°";
            } else {
              log << ", error max " << Fixed(e.max, 6) << " mean " << Fixed(e.mean, 6)
                  << (a.kind == AttributeKind::kTexcoord ? " of the range" : "");
              if (e.texture_width > 0) {
                log << ", " << Fixed(e.texel_max, 3) << " texels max, " << Fixed(e.texel_mean, 3) << " mean of its "
                    << e.texture_width << "x" << e.texture_height << " texture";
              }
            }
          }
        }
        if (!p.distortion.empty() && p.distortion.size() != p.layer_prefix.size()) {
          log << "\n    surface error: Hausdorff " << Fixed(100 * p.distortion.back().hausdorff, 4) << "% rms "
              << Fixed(100 * p.distortion.back().rms, 5) << "% of the diagonal";
        }
        if (!p.choice.empty()) log << "\n    " << p.choice;
        if (p.layer_prefix.size() > 1) {
          log << "\n    progressive: " << p.layer_prefix.size() << " layers, the first after " << p.layer_prefix[0]
              << " bytes";
          const uint32_t merged = p.stats.bspline.merged_layers;
          if (merged > 0) {
            log << " (" << merged << " control layer" << (merged > 1 ? "s" : "")
                << " merged into the next: its vertex error was not above a later layer's)";
          }
        } else if (p.stats.bspline.merged_layers > 0) {
          log << "\n    one layer: the encoder merged the other " << p.stats.bspline.merged_layers
              << " into it (their vertex error was not above its)";
        } else {
          log << "\n    single-rate (not progressive" << (job.goal.auto_mode ? "; --progressive keeps auto to embedded streams" : "")
              << ")";
        }
        for (size_t k = 0; k < p.layer_prefix.size(); ++k) {
          const bool refine = k + p.stats.bspline.refine_layers >= p.layer_prefix.size();
          log << "\n    layer " << k + 1 << (refine ? " (refinement)" : "") << ": " << p.layer_prefix[k] << " bytes ("
              << Fixed(8.0 * double(p.layer_prefix[k]) / nv, 2) << " bits/vertex), vertex error max "
              << Fixed(100 * p.layer_max_error[k], 3) << "% rms " << Fixed(100 * p.layer_rms_error[k], 4)
              << "% of the diagonal";
          if (k > 0 && p.layer_max_error[k] > p.layer_max_error[k - 1]) {
            // The encoder merges control layers whose error would rise
            // unless the user placed them (--layer-bpv).
            const bool placed = !refine && (!job.options.layer_bpv.empty() || !job.goal.layer_errors.empty());
            log << " (max above the layer before's" << (placed ? ": placed as asked" : "") << ")";
          }
          if (p.distortion.size() == p.layer_prefix.size()) {
            log << "; surface Hausdorff " << Fixed(100 * p.distortion[k].hausdorff, 4) << "% rms "
                << Fixed(100 * p.distortion[k].rms, 5) << "%";
          }
        }
      } else {
        log << p.note;
      }
      log << "\n";
    }
    if (job.compress_animation) {
      const AnimationCompressionReport& a = report.animation;
      log << "  animation and skins: " << a.accessors << " accessors, " << a.raw_bytes << " -> " << a.compressed_bytes
          << " bytes (" << kMeshoptExtensionName << ")\n";
    }
    log << "  " << compressed << " of " << report.primitives.size() << " primitives compressed; file " << in_bytes
        << " -> " << out_bytes << " bytes\n";
    PrintNotes(notes, log);
    if (!check.summary.empty()) log << "  " << check.summary << "\n";
    for (const std::string& line : check.issues) log << "  warning: " << line << "\n";
  }
  if (!job.report.empty()) {
    json r = {{"input", job.input},
              {"output", job.output},
              {"options",
               {{"mode", job.goal.auto_mode ? "auto" : GeometryModeName(job.options.mode)},
                {"qp", job.options.position_bits},
                {"patches", job.options.patches},
                {"grid", job.options.grid},
                {"degree", job.options.degree},
                {"layers", job.options.layers},
                {"target_bytes", job.options.target_bytes},
                {"target_bpv", job.options.target_bpv},
                {"max_error", job.goal.max_error}}},
              {"input_bytes", in_bytes},
              {"output_bytes", out_bytes},
              {"stream_bytes", stream_bytes},
              {"primitives", prims},
              {"notes", notes},
              {"times_ms",
               {{"read", std::chrono::duration<double, std::milli>(t1 - t0).count()},
                {"encode", std::chrono::duration<double, std::milli>(t2 - t1).count()},
                {"write", std::chrono::duration<double, std::milli>(t3 - t2).count()}}}};
    if (!check.report_json.empty()) r["output_check"] = json::parse(check.report_json, nullptr, false);
    if (job.compress_animation) {
      r["animation"] = {{"accessors", report.animation.accessors},
                        {"raw_bytes", report.animation.raw_bytes},
                        {"compressed_bytes", report.animation.compressed_bytes}};
    }
    std::ofstream f(job.report);
    f << r.dump(2) << "\n";
    if (!f) return IoError("cannot write report " + job.report);
  }
  return Status::Ok();
}

Status RunDecode(const DecodeJob& job, std::ostream& log) {
  SM_ASSIGN_OR_RETURN(LoadedModel in, LoadGltf(job.input, job.resources));
  if (job.before_decode) {
    uint64_t vertices = 0;
    for (const tinygltf::Mesh& mesh : in.model.meshes) {
      for (const tinygltf::Primitive& p : mesh.primitives) {
        if (p.extensions.count(kExtensionName) == 0) continue;
        const auto pos = p.attributes.find("POSITION");
        if (pos != p.attributes.end() && pos->second >= 0 && size_t(pos->second) < in.model.accessors.size()) {
          vertices += in.model.accessors[size_t(pos->second)].count;
        }
      }
    }
    job.before_decode(vertices);
  }
  TranscodeReport report;
  SM_ASSIGN_OR_RETURN(tinygltf::Model out, DecodeModel(in.model, &report, job.layers, job.prefix_bytes));
  std::vector<std::string> notes = in.notes;
  notes.insert(notes.end(), report.notes.begin(), report.notes.end());
  if (IsGltfPath(job.output)) {
    SM_RETURN_IF_ERROR(SaveGltf(std::move(out), job.output, &notes));
  } else {
    SM_ASSIGN_OR_RETURN(MeshData mesh, ModelToMesh(out, &notes));
    SM_RETURN_IF_ERROR(WriteMeshFile(job.output, mesh));
  }
  if (!job.quiet) {
    log << "splinemesh decode: " << job.input << " -> " << job.output << "\n";
    for (const PrimitiveReport& p : report.primitives) {
      log << "  mesh " << p.mesh << " primitive " << p.primitive << ": " << p.stream_bytes << " bytes -> "
          << p.vertices << " vertices, " << p.faces << " faces (" << Fixed(p.decode_ms, 2) << " ms)\n";
    }
    if (report.primitives.empty()) log << "  no primitive uses " << kExtensionName << "\n";
    PrintNotes(notes, log);
  }
  return Status::Ok();
}

Status RunInfo(const std::string& input, bool as_json, std::ostream& out, const ResourcePolicy& resources) {
  SM_ASSIGN_OR_RETURN(LoadedModel in, LoadGltf(input, resources));
  const tinygltf::Model& m = in.model;
  json prims = json::array();
  for (size_t mi = 0; mi < m.meshes.size(); ++mi) {
    for (size_t pi = 0; pi < m.meshes[mi].primitives.size(); ++pi) {
      const tinygltf::Primitive& p = m.meshes[mi].primitives[pi];
      json j = {{"mesh", mi}, {"primitive", pi}};
      auto it = p.extensions.find(kExtensionName);
      if (it == p.extensions.end()) {
        j["compressed"] = false;
        prims.push_back(j);
        continue;
      }
      j["compressed"] = true;
      const tinygltf::Value& ext = it->second;
      const int view = ext.Has("bufferView") && ext.Get("bufferView").IsInt() ? ext.Get("bufferView").Get<int>() : -1;
      if (view < 0 || size_t(view) >= m.bufferViews.size()) {
        j["error"] = "bad bufferView";
        prims.push_back(j);
        continue;
      }
      const tinygltf::BufferView& bv = m.bufferViews[view];
      if (bv.buffer < 0 || size_t(bv.buffer) >= m.buffers.size() ||
          bv.byteOffset + bv.byteLength > m.buffers[bv.buffer].data.size()) {
        j["error"] = "bufferView outside its buffer";
        prims.push_back(j);
        continue;
      }
      const uint8_t* data = m.buffers[bv.buffer].data.data() + bv.byteOffset;
      Result<StreamStats> st = Inspect(data, bv.byteLength, InspectDepth::kStructure);
      if (!st.ok()) {
        j["error"] = st.status().ToString();
        prims.push_back(j);
        continue;
      }
      const double nv = std::max<double>(1, st->num_vertices);
      j["stream_bytes"] = bv.byteLength;
      j["vertices"] = st->num_vertices;
      j["faces"] = st->num_faces;
      j["bits_per_vertex"] = 8.0 * double(bv.byteLength) / nv;
      json secs = json::array();
      for (const auto& s : st->sections) {
        secs.push_back({{"name", s.name}, {"bytes", s.bytes}, {"bits_per_vertex", 8.0 * double(s.bytes) / nv}});
      }
      j["sections"] = secs;
      // The stream's attributes, by the semantic the extension gives them.
      std::map<int, std::string> semantic_of;
      if (ext.Has("attributes") && ext.Get("attributes").IsObject()) {
        for (const std::string& key : ext.Get("attributes").Keys()) {
          const tinygltf::Value& id = ext.Get("attributes").Get(key);
          if (id.IsInt()) semantic_of[id.Get<int>()] = key;
        }
      }
      if (ext.Has("targets") && ext.Get("targets").IsArray()) {
        const tinygltf::Value& list = ext.Get("targets");
        for (size_t t = 0; t < list.ArrayLen(); ++t) {
          if (!list.Get(int(t)).IsObject()) continue;
          for (const std::string& key : list.Get(int(t)).Keys()) {
            const tinygltf::Value& id = list.Get(int(t)).Get(key);
            if (id.IsInt()) semantic_of[id.Get<int>()] = "targets/" + std::to_string(t) + "/" + key;
          }
        }
      }
      json atts = json::array();
      for (size_t k = 0; k < st->attributes.size(); ++k) {
        const AttributeStats& a = st->attributes[k];
        const auto name = semantic_of.find(int(k + 1));
        json aj = AttributeJson(a, nv);
        aj["id"] = k + 1;
        aj["semantic"] = name != semantic_of.end() ? name->second : "";
        atts.push_back(aj);
      }
      if (!atts.empty()) j["attributes"] = atts;
      j["stream"] = StatsJson(*st, false);
      prims.push_back(j);
    }
  }
  if (as_json) {
    out << json({{"file", input}, {"bytes", FileSize(input)}, {"primitives", prims}}).dump(2) << "\n";
    return Status::Ok();
  }
  out << input << ": " << FileSize(input) << " bytes, " << m.meshes.size() << " meshes\n";
  for (const json& j : prims) {
    out << "  mesh " << j["mesh"].get<int>() << " primitive " << j["primitive"].get<int>() << ": ";
    if (!j["compressed"].get<bool>()) {
      out << "not compressed\n";
      continue;
    }
    if (j.contains("error")) {
      out << "error: " << j["error"].get<std::string>() << "\n";
      continue;
    }
    out << j["vertices"].get<uint32_t>() << " vertices, " << j["faces"].get<uint32_t>() << " faces, "
        << j["stream_bytes"].get<size_t>() << " bytes, " << Fixed(j["bits_per_vertex"].get<double>(), 3)
        << " bits/vertex (mode " << j["stream"]["mode"].get<std::string>() << ", qp "
        << j["stream"]["position_bits"].get<int>();
    if (j["stream"].value("tangent_ratio", 0.0) > 0) {
      out << ", local frames, tangential step " << j["stream"]["tangent_ratio"].get<double>() << "x";
    }
    out << ")\n";
    for (const json& s : j["sections"]) {
      char line[160];
      std::snprintf(line, sizeof(line), "    %-14s %10zu bytes %8.3f bits/vertex\n", s["name"].get<std::string>().c_str(),
                    s["bytes"].get<size_t>(), s["bits_per_vertex"].get<double>());
      out << line;
    }
    if (j.contains("attributes")) {
      for (const json& a : j["attributes"]) {
        char line[200];
        const int bits = a["bits"].get<int>();
        std::snprintf(line, sizeof(line), "      %-12s %10zu bytes %8.3f bits/vertex (%s, %s, %s)\n",
                      a["semantic"].get<std::string>().c_str(), a["bytes"].get<size_t>(),
                      a["bits_per_vertex"].get<double>(), a["kind"].get<std::string>().c_str(),
                      bits > 0 ? (std::to_string(bits) + " bits").c_str() : "exact", a["predictor"].get<std::string>().c_str());
        out << line;
      }
    }
  }
  return Status::Ok();
}

}  // namespace splinemesh
