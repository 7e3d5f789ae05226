// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// splinemesh_bench assets: whole glTF assets next to the tools users compare
// with. For every .gltf / .glb under --gltf DIR: the non-image bytes (every
// bufferView no image uses) of the input, of splinemesh at its defaults and
// at Draco's position precision (--qp 14; the attribute defaults already are
// gltf-transform's), of `gltf-transform draco` (npm @gltf-transform/cli,
// its defaults), of Debian's `draco_transcoder` (its defaults) and of
// `gltfpack -cc` (npm gltfpack), and the symmetric Hausdorff distance of
// each output's triangles (all primitives of the default scene, node
// transforms applied) to the input's, relative to the diagonal (metrics/).
// A third table gives the normal angle and the TEXCOORD_0 error of each
// output against the input: every output vertex matched with the input
// vertices at its position (see MeasureAttributes; a maximum may come from
// a vertex matched to its neighbour, when quantization moved it closer to
// that one).
// gltfpack's output (EXT_meshopt_compression, KHR_mesh_quantization) is
// decoded with libmeshoptimizer for its error column. A second table gives
// the mesh bytes: non-image bytes less the animation samplers' and skins'
// data (what the 30% target counts), and splinemesh with
// --compress-animation next to gltfpack, which always compresses that data.
//
// The npm tools are pinned in tools/baselines (npm ci --prefix
// tools/baselines); a tool that is missing or fails leaves its columns
// empty.
#include "assets.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <cmath>
#include <set>
#include <unordered_map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "attribute_compare.h"
#include "distortion.h"
#include "gltf_io.h"
#include "gltf_transcode.h"
#include "mesh_convert.h"
#include "mesh_io.h"
#include "scale.h"

namespace splinemesh {

namespace {

namespace fs = std::filesystem;

// The bytes a file stores that are not images: every buffer's bytes, less
// the bufferViews images use. Buffers marked as EXT_meshopt_compression
// fallbacks hold nothing (their views are decompressed from other buffers)
// and count 0. Read from the JSON, since tinygltf does not load fallback
// buffers. 0 when the file cannot be read.
// The JSON of a .gltf or .glb file; null when it cannot be read.
nlohmann::json ReadJson(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  std::string text = bytes;
  if (bytes.size() >= 20 && bytes.compare(0, 4, "glTF") == 0) {
    uint32_t len = 0;
    std::memcpy(&len, bytes.data() + 12, 4);
    if (20 + size_t(len) > bytes.size()) return nullptr;
    text = bytes.substr(20, len);
  }
  nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return nullptr;
  return j;
}

size_t NonImageBytes(const std::string& path) {
  const nlohmann::json j = ReadJson(path);
  if (j.is_null()) return 0;
  std::vector<bool> counted;
  size_t total = 0;
  for (const auto& b : j.value("buffers", nlohmann::json::array())) {
    const bool fallback = b.contains("extensions") && b["extensions"].contains("EXT_meshopt_compression") &&
                          b["extensions"]["EXT_meshopt_compression"].value("fallback", false);
    counted.push_back(!fallback);
    if (!fallback) total += b.value("byteLength", size_t(0));
  }
  const auto views = j.value("bufferViews", nlohmann::json::array());
  for (const auto& img : j.value("images", nlohmann::json::array())) {
    if (!img.contains("bufferView")) continue;
    const size_t v = img["bufferView"].get<size_t>();
    if (v >= views.size()) continue;
    const size_t buffer = views[v].value("buffer", size_t(0));
    if (buffer < counted.size() && counted[buffer]) total -= std::min(total, views[v].value("byteLength", size_t(0)));
  }
  return total;
}

// Stored bytes of the bufferViews that animation samplers and skins' inverse
// bind matrices use (a compressed view counts its compressed bytes).
size_t AnimationBytes(const std::string& path) {
  const nlohmann::json j = ReadJson(path);
  if (j.is_null()) return 0;
  const auto accessors = j.value("accessors", nlohmann::json::array());
  const auto views = j.value("bufferViews", nlohmann::json::array());
  std::set<size_t> used;
  auto use = [&](const nlohmann::json& o, const char* key) {
    if (!o.contains(key) || !o[key].is_number_unsigned()) return;
    const size_t a = o[key].get<size_t>();
    if (a < accessors.size() && accessors[a].contains("bufferView")) used.insert(accessors[a]["bufferView"].get<size_t>());
  };
  for (const auto& s : j.value("skins", nlohmann::json::array())) use(s, "inverseBindMatrices");
  for (const auto& an : j.value("animations", nlohmann::json::array())) {
    for (const auto& s : an.value("samplers", nlohmann::json::array())) {
      use(s, "input");
      use(s, "output");
    }
  }
  size_t total = 0;
  for (size_t v : used) {
    if (v >= views.size()) continue;
    const auto& view = views[v];
    if (view.contains("extensions") && view["extensions"].contains("EXT_meshopt_compression")) {
      total += view["extensions"]["EXT_meshopt_compression"].value("byteLength", size_t(0));
    } else {
      total += view.value("byteLength", size_t(0));
    }
  }
  return total;
}

// KHR_texture_transform (gltfpack's dequantization of texture
// coordinates) applied to TEXCOORD_0 of each primitive whose material's
// base colour texture (or, without one, first texture of set 0) has it:
// uv' = offset + R(rotation) (scale * uv). Each such primitive gets its own
// float accessor.
void ApplyTextureTransforms(tinygltf::Model* m) {
  for (tinygltf::Mesh& mesh : m->meshes) {
    for (tinygltf::Primitive& p : mesh.primitives) {
      if (p.material < 0 || size_t(p.material) >= m->materials.size() || !p.attributes.count("TEXCOORD_0")) continue;
      const tinygltf::Material& mat = m->materials[p.material];
      const tinygltf::ExtensionMap* ext = nullptr;
      for (const tinygltf::ExtensionMap* e :
           {&mat.pbrMetallicRoughness.baseColorTexture.extensions, &mat.normalTexture.extensions,
            &mat.pbrMetallicRoughness.metallicRoughnessTexture.extensions, &mat.occlusionTexture.extensions,
            &mat.emissiveTexture.extensions}) {
        if (ext == nullptr && e->count("KHR_texture_transform")) ext = e;
      }
      if (ext == nullptr) continue;
      const tinygltf::Value& t = ext->at("KHR_texture_transform");
      double offset[2] = {0, 0}, scale[2] = {1, 1}, rotation = 0;
      auto read2 = [&](const char* key, double* out) {
        if (!t.Has(key) || !t.Get(key).IsArray() || t.Get(key).ArrayLen() != 2) return;
        for (int k = 0; k < 2; ++k) out[k] = t.Get(key).Get(k).GetNumberAsDouble();
      };
      read2("offset", offset);
      read2("scale", scale);
      if (t.Has("rotation")) rotation = t.Get("rotation").GetNumberAsDouble();
      auto uv = ReadAccessorFloats(*m, p.attributes.at("TEXCOORD_0"));
      if (!uv.ok()) continue;
      const double c = std::cos(rotation), s = std::sin(rotation);
      std::vector<float> out(uv->size());
      for (size_t i = 0; i + 1 < uv->size(); i += 2) {
        const double x = scale[0] * (*uv)[i], y = scale[1] * (*uv)[i + 1];
        out[i] = float(offset[0] + c * x + s * y);
        out[i + 1] = float(offset[1] - s * x + c * y);
      }
      tinygltf::Buffer b;
      b.data.resize(out.size() * 4);
      std::memcpy(b.data.data(), out.data(), b.data.size());
      m->buffers.push_back(std::move(b));
      tinygltf::BufferView v;
      v.buffer = int(m->buffers.size() - 1);
      v.byteLength = out.size() * 4;
      m->bufferViews.push_back(v);
      tinygltf::Accessor a;
      a.bufferView = int(m->bufferViews.size() - 1);
      a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
      a.type = TINYGLTF_TYPE_VEC2;
      a.count = out.size() / 2;
      m->accessors.push_back(a);
      p.attributes["TEXCOORD_0"] = int(m->accessors.size() - 1);
    }
  }
}

// A model's triangles, decoded (Draco, meshopt and our extension) and
// flattened (node transforms applied), with their normals and texture
// coordinates when every primitive has them.
Result<MeshData> Flatten(const tinygltf::Model& model) {
  TranscodeReport report;
  SM_ASSIGN_OR_RETURN(tinygltf::Model plain, DecodeModel(model, &report));
  ApplyTextureTransforms(&plain);
  std::vector<std::string> notes;
  return ModelToMesh(plain, &notes);
}

Mesh Triangles(const MeshData& data) {
  Mesh m;
  m.positions = data.positions;
  m.indices = data.indices;
  return m;
}

struct Column {
  bool ok = false;
  size_t bytes = 0;
  size_t animation_bytes = 0;  // of `bytes`
  double hausdorff = -1;  // relative to the diagonal; -1: not measured
  AttributeErrors attributes;
  double decode_ms = -1;  // the whole model in process (DecodeModel: ours, libdraco, libmeshoptimizer), best of 3
};

// Size and error of the file at `path` against `reference`.
Column Measure(const std::string& path, const MeshData& reference, bool decodable) {
  Column c;
  if (!fs::exists(path)) return c;
  c.ok = true;
  c.bytes = NonImageBytes(path);
  c.animation_bytes = AnimationBytes(path);
  if (!decodable || reference.num_faces() == 0) return c;
  auto loaded = LoadGltf(path);
  if (!loaded.ok()) return c;
  for (int r = 0; r < 3; ++r) {
    TranscodeReport report;
    const auto t0 = std::chrono::steady_clock::now();
    auto plain = DecodeModel(loaded->model, &report);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (!plain.ok()) break;
    c.decode_ms = c.decode_ms < 0 ? ms : std::min(c.decode_ms, ms);
  }
  auto flat = Flatten(loaded->model);
  if (!flat.ok() || flat->num_faces() == 0) return c;
  auto d = MeasureDistortion(Triangles(reference), Triangles(*flat));
  if (d.ok()) c.hausdorff = d->hausdorff;
  c.attributes = MeasureAttributes(reference, *flat);
  return c;
}

std::string ErrorCell(const Column& c) {
  if (!c.ok || (c.attributes.normal_max < 0 && c.attributes.uv_max < 0)) return "| — ";
  char buf[96];
  std::string s = "| ";
  if (c.attributes.normal_max >= 0) {
    std::snprintf(buf, sizeof(buf), "%.2f° / %.3f°", c.attributes.normal_max, c.attributes.normal_mean);
    s += buf;
  } else {
    s += "—";
  }
  s += ", ";
  if (c.attributes.uv_max >= 0) {
    std::snprintf(buf, sizeof(buf), "%.2g / %.2g", c.attributes.uv_max, c.attributes.uv_mean);
    s += buf;
  } else {
    s += "—";
  }
  return s + " ";
}

bool RunTool(const std::string& command) {
  const std::string quiet = command + " > /dev/null 2>&1";
  return std::system(quiet.c_str()) == 0;
}

std::string Quote(const std::string& s) { return "'" + s + "'"; }

std::string Cell(const Column& c) {
  if (!c.ok) return "| — | — ";
  char buf[64];
  if (c.hausdorff >= 0) {
    std::snprintf(buf, sizeof(buf), "| %zu | %.4f ", c.bytes, 100 * c.hausdorff);
  } else {
    std::snprintf(buf, sizeof(buf), "| %zu | — ", c.bytes);
  }
  return buf;
}

}  // namespace

int RunAssets(int argc, char** argv) {
  std::string dir = "../shared/gltf", tools = "tools/baselines/node_modules/.bin";
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--gltf" && i + 1 < argc) dir = argv[++i];
    else if (a == "--tools" && i + 1 < argc) tools = argv[++i];
    else {
      std::fprintf(stderr, "unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  std::vector<std::string> files;
  if (fs::is_directory(dir)) {
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
      const std::string ext = e.path().extension().string();
      if (e.is_regular_file() && (ext == ".gltf" || ext == ".glb")) files.push_back(e.path().string());
    }
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) {
    std::fprintf(stderr, "no .gltf or .glb under %s\n", dir.c_str());
    return 1;
  }
  const fs::path tmp = fs::temp_directory_path() / "splinemesh_bench_assets";
  fs::create_directories(tmp);
  const std::string gt = tools + "/gltf-transform", gp = tools + "/gltfpack";
  std::printf("Non-image bytes, and the symmetric Hausdorff distance of the triangles to the input's (%% of the "
              "diagonal).\n\n");
  std::printf("| asset | vertices | input | splinemesh | H %% | splinemesh --qp 14 | H %% | gltf-transform draco | H %% "
              "| draco_transcoder | H %% | gltfpack -cc | H %% | splinemesh / draco |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  constexpr int kColumns = 6;  // the five above, then splinemesh --compress-animation
  Column sum[kColumns];
  size_t sum_input = 0, sum_input_animation = 0;
  int counted = 0;
  std::vector<std::string> mesh_rows, error_rows, decode_rows;
  double decode_sum[2] = {0, 0};  // splinemesh, gltf-transform draco: over the assets both decoded
  for (const std::string& path : files) {
    auto loaded = LoadGltf(path);
    if (!loaded.ok()) {
      std::fprintf(stderr, "%s: %s (skipped)\n", path.c_str(), loaded.status().ToString().c_str());
      continue;
    }
    auto reference = Flatten(loaded->model);
    if (!reference.ok()) {
      std::fprintf(stderr, "%s: %s (skipped)\n", path.c_str(), reference.status().ToString().c_str());
      continue;
    }
    const std::string stem = (tmp / fs::path(path).stem()).string();
    Column col[kColumns];
    for (int q : {0, 1, 5}) {
      ModelEncodeOptions o;
      if (q == 1) o.codec.position_bits = 14;
      o.compress_animation = q == 5;
      TranscodeReport report;
      auto enc = EncodeModel(loaded->model, o, &report);
      std::vector<std::string> notes;
      const std::string out = stem + (q == 0 ? "_sm.glb" : q == 1 ? "_sm14.glb" : "_smca.glb");
      if (enc.ok() && SaveGltf(*enc, out, &notes).ok()) col[q] = Measure(out, *reference, q != 5);
    }
    if (RunTool(Quote(gt) + " draco " + Quote(path) + " " + Quote(stem + "_gt.glb"))) {
      col[2] = Measure(stem + "_gt.glb", *reference, true);
    }
    if (RunTool("draco_transcoder -i " + Quote(path) + " -o " + Quote(stem + "_dt.glb"))) {
      col[3] = Measure(stem + "_dt.glb", *reference, true);
    }
    if (RunTool(Quote(gp) + " -i " + Quote(path) + " -o " + Quote(stem + "_gp.glb") + " -cc")) {
      col[4] = Measure(stem + "_gp.glb", *reference, true);
    }
    const size_t input = NonImageBytes(path), input_animation = AnimationBytes(path);
    const std::string name = fs::relative(path, dir).string();
    std::printf("| %s | %u | %zu ", name.c_str(), Triangles(*reference).num_vertices(), input);
    {
      std::string row = "| " + name + " ";
      for (int k = 0; k < 5; ++k) row += ErrorCell(col[k]);
      error_rows.push_back(row + "|\n");
      char buf[256];
      auto ms = [](const Column& c) { return c.decode_ms >= 0 ? std::to_string(c.decode_ms).substr(0, 6) : std::string("—"); };
      std::snprintf(buf, sizeof buf, "| %s | %s | %s | %s | %s |\n", name.c_str(), ms(col[0]).c_str(), ms(col[1]).c_str(),
                    ms(col[2]).c_str(), ms(col[4]).c_str());
      decode_rows.push_back(buf);
      if (col[0].decode_ms >= 0 && col[2].decode_ms >= 0) {
        decode_sum[0] += col[0].decode_ms;
        decode_sum[1] += col[2].decode_ms;
      }
    }
    for (int k = 0; k < 5; ++k) std::printf("%s", Cell(col[k]).c_str());
    {
      char row[512];
      auto mesh = [](const Column& c) { return c.ok ? std::to_string(c.bytes - std::min(c.bytes, c.animation_bytes)) : std::string("—"); };
      auto anim = [](const Column& c) { return c.ok ? std::to_string(c.animation_bytes) : std::string("—"); };
      std::snprintf(row, sizeof(row), "| %s | %zu | %zu | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n", name.c_str(),
                    input - std::min(input, input_animation), input_animation, mesh(col[0]).c_str(),
                    mesh(col[1]).c_str(), mesh(col[2]).c_str(), mesh(col[3]).c_str(), mesh(col[4]).c_str(),
                    anim(col[2]).c_str(), anim(col[0]).c_str(), anim(col[5]).c_str(), anim(col[4]).c_str());
      mesh_rows.push_back(row);
    }
    if (col[0].ok && col[2].ok && col[2].bytes > 0) {
      std::printf("| %.2f |\n", double(col[0].bytes) / double(col[2].bytes));
    } else {
      std::printf("| — |\n");
    }
    // The sum over the assets every tool converted.
    bool all = true;
    for (const Column& c : col) all &= c.ok;
    if (all) {
      ++counted;
      sum_input += input;
      sum_input_animation += input_animation;
      for (int k = 0; k < kColumns; ++k) {
        sum[k].bytes += col[k].bytes;
        sum[k].animation_bytes += col[k].animation_bytes;
      }
    }
    std::fflush(stdout);
  }
  std::printf("| **sum of the %d assets every tool converted** | | %zu ", counted, sum_input);
  for (int k = 0; k < 5; ++k) std::printf("| %zu | ", sum[k].bytes);
  std::printf("| %.2f |\n", sum[2].bytes > 0 ? double(sum[0].bytes) / double(sum[2].bytes) : 0.0);

  std::printf("\nMesh bytes (non-image bytes less animation and skin data), and the animation and skin data's bytes.\n\n");
  std::printf("| asset | input mesh | input anim | splinemesh | splinemesh --qp 14 | gltf-transform draco | "
              "draco_transcoder | gltfpack -cc | anim: draco | anim: splinemesh | anim: splinemesh "
              "--compress-animation | anim: gltfpack |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string& r : mesh_rows) std::printf("%s", r.c_str());
  auto mesh_sum = [&](int k) { return sum[k].bytes - std::min(sum[k].bytes, sum[k].animation_bytes); };
  std::printf("| **sum of the %d assets every tool converted** | %zu | %zu | %zu | %zu | %zu | %zu | %zu | %zu | %zu | %zu | %zu |\n",
              counted, sum_input - sum_input_animation, sum_input_animation, mesh_sum(0), mesh_sum(1), mesh_sum(2),
              mesh_sum(3), mesh_sum(4), sum[2].animation_bytes, sum[0].animation_bytes, sum[5].animation_bytes,
              sum[4].animation_bytes);
  std::printf("\nsplinemesh mesh bytes / gltf-transform draco's: %.3f (default), %.3f (--qp 14); non-image bytes with "
              "--compress-animation: %zu against gltfpack -cc's %zu\n",
              mesh_sum(2) > 0 ? double(mesh_sum(0)) / double(mesh_sum(2)) : 0.0,
              mesh_sum(2) > 0 ? double(mesh_sum(1)) / double(mesh_sum(2)) : 0.0, sum[5].bytes, sum[4].bytes);

  std::printf("\nNormal angle (max / mean, degrees) and TEXCOORD_0 error (max / mean, in units of the input's UV "
              "range; KHR_texture_transform applied), each output vertex against the input vertices at its "
              "position.\n\n");
  std::printf("| asset | splinemesh | splinemesh --qp 14 | gltf-transform draco | draco_transcoder | gltfpack -cc |\n");
  std::printf("|---|---|---|---|---|---|\n");
  for (const std::string& r : error_rows) std::printf("%s", r.c_str());

  std::printf("\nWhole-model decode time in process (ms, best of 3: DecodeModel, which runs our decoder, libdraco "
              "for KHR_draco_mesh_compression and libmeshoptimizer for EXT_meshopt_compression).\n\n");
  std::printf("| asset | splinemesh | splinemesh --qp 14 | gltf-transform draco | gltfpack -cc |\n|---|---|---|---|---|\n");
  for (const std::string& r : decode_rows) std::printf("%s", r.c_str());
  std::printf("| **sum where both decoded** | %.1f | | %.1f | |\n", decode_sum[0], decode_sum[1]);
  return 0;
}

}  // namespace splinemesh
