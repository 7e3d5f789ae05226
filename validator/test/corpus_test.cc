// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// The corpus of invalid files (validator/test/corpus/), after the Khronos
// glTF-Validator's per-rule test assets: at least one file per rule of the
// issue catalog, named after the code it shows, each with its golden report
// (NAME.report.json: `splinemesh validate --no-core --json` without the
// timestamp), and the security cases (corpus/security/: resources outside the
// resource root). The files are committed, so that other validators of the
// extension can use them; this test checks every committed file against its
// report, and that the corpus covers the catalog. The cases below make the
// files: regenerate with SPLINEMESH_UPDATE_GOLDEN=1 after a change (then read
// the diff of the reports).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <set>
#include <utility>

#include "resources.h"
#include "test_assets.h"
#include "validate.h"

namespace splinemesh::validator::test {
namespace {

namespace fs = std::filesystem;

const std::string kCorpus = SPLINEMESH_SOURCE_DIR "/validator/test/corpus";

struct CaseFile {
  std::vector<uint8_t> bytes;
  std::string extension;  // ".gltf" or ".glb"
};

struct Case {
  Case(std::string n, std::function<CaseFile()> m, std::string c = "")
      : name(std::move(n)), make(std::move(m)), code(std::move(c)) {}
  std::string name;  // file stem; the code it shows, lower case, unless `code` says otherwise
  std::function<CaseFile()> make;
  std::string code;  // the issue the report must hold ("" : the name upper-cased)
};

std::vector<uint8_t> Bytes(const std::string& s) { return std::vector<uint8_t>(s.begin(), s.end()); }
CaseFile Gltf(const Asset& a) { return {ToGltf(a), ".gltf"}; }
CaseFile Glb(const std::vector<uint8_t>& bytes) { return {bytes, ".glb"}; }
CaseFile Text(const std::string& s) { return {Bytes(s), ".gltf"}; }

Json& Ext(Asset* a) { return a->gltf["meshes"][0]["primitives"][0]["extensions"][kExtensionName]; }
Json& Prim(Asset* a) { return a->gltf["meshes"][0]["primitives"][0]; }

// A tetrahedron, mutated.
CaseFile Tetra(const std::function<void(Asset*)>& mutate, AssetOptions o = {}) {
  Asset a = MakeAsset(Tetrahedron(), o);
  mutate(&a);
  return Gltf(a);
}

// test_assets' AttributeAsset with its texture coordinates named too.
Asset NamedAttributeAsset() {
  Asset a = AttributeAsset();
  Ext(&a)["attributes"]["TEXCOORD_0"] = 2;
  a.gltf["accessors"].push_back({{"componentType", 5126}, {"count", a.decoded.num_vertices()}, {"type", "VEC2"}});
  Prim(&a)["attributes"]["TEXCOORD_0"] = 3;
  return a;
}

AssetOptions Bspline() {
  AssetOptions o;
  o.codec.mode = GeometryMode::kBspline;
  o.codec.patches = 4;
  o.codec.grid = 6;
  o.codec.layers = 3;
  return o;
}

// A bspline grid with its layers, mutated.
CaseFile Layered(const std::function<void(Asset*, std::vector<size_t>*)>& mutate) {
  const AssetOptions o = Bspline();
  Asset a = MakeAsset(Grid(20, 20), o);
  std::vector<size_t> layers = Encode(Grid(20, 20), o.codec)->layer_prefix;
  Ext(&a)["mode"] = "bspline";
  mutate(&a, &layers);
  if (!layers.empty()) Ext(&a)["layers"] = layers;
  return Gltf(a);
}

AssetOptions WithFallback() {
  AssetOptions o;
  o.required = false;
  o.fallback = true;
  return o;
}

std::vector<Case> RuleCases() {
  std::vector<Case> c;
  const Asset tetra = MakeAsset(Tetrahedron());
  // GLB container.
  c.push_back({"glb_unexpected_end_of_header", [] { return Glb({'g', 'l', 'T', 'F', 2, 0, 0, 0}); }});
  c.push_back({"glb_invalid_magic", [tetra] { auto g = ToGlb(tetra); g[0] = 'X'; return Glb(g); }});
  c.push_back({"glb_invalid_version", [tetra] { auto g = ToGlb(tetra); g[4] = 1; return Glb(g); }});
  c.push_back({"glb_length_too_small", [] { return Glb(AssembleGlb({})); }});
  c.push_back({"glb_length_mismatch", [tetra] {
                 const size_t n = AssembleGlb({{kJsonChunk, JsonChunkData(tetra)}, {kBinChunk, BinChunkData(tetra)}}).size();
                 return Glb(AssembleGlb({{kJsonChunk, JsonChunkData(tetra)}, {kBinChunk, BinChunkData(tetra)}}, int64_t(n) + 4));
               }});
  c.push_back({"glb_unexpected_end_of_chunk_header", [tetra] {
                 auto g = ToGlb(tetra);
                 g.resize(12 + 8 + JsonChunkData(tetra).size() + 3);
                 return Glb(g);
               }});
  c.push_back({"glb_unexpected_end_of_chunk_data", [tetra] { auto g = ToGlb(tetra); g.resize(g.size() - 4); return Glb(g); }});
  c.push_back({"glb_chunk_length_unaligned", [tetra] {
                 std::vector<uint8_t> json = Bytes(tetra.gltf.dump());
                 if (json.size() % 4 == 0) json.push_back(' ');
                 return Glb(AssembleGlb({{kJsonChunk, json}}));
               }});
  c.push_back({"glb_chunk_too_big", [tetra] {
                 // The BIN chunk's length runs past the declared total.
                 std::vector<uint8_t> g = ToGlb(tetra);
                 const size_t bin_header = 12 + 8 + JsonChunkData(tetra).size();
                 const uint32_t len = uint32_t(BinChunkData(tetra).size() + 64);
                 for (int i = 0; i < 4; ++i) g[bin_header + i] = uint8_t(len >> (8 * i));
                 return Glb(g);
               }});
  c.push_back({"glb_unexpected_first_chunk", [tetra] {
                 return Glb(AssembleGlb({{kBinChunk, BinChunkData(tetra)}, {kJsonChunk, JsonChunkData(tetra)}}));
               }});
  c.push_back({"glb_empty_chunk", [] { return Glb(AssembleGlb({{kJsonChunk, {}}})); }});
  c.push_back({"glb_duplicate_chunk", [tetra] {
                 return Glb(AssembleGlb(
                     {{kJsonChunk, JsonChunkData(tetra)}, {kBinChunk, BinChunkData(tetra)}, {kBinChunk, {0, 0, 0, 0}}}));
               }});
  c.push_back({"glb_unexpected_bin_chunk", [tetra] {
                 return Glb(AssembleGlb(
                     {{kJsonChunk, JsonChunkData(tetra)}, {0x12345678, {1, 2, 3, 4}}, {kBinChunk, BinChunkData(tetra)}}));
               }});
  c.push_back({"glb_unknown_chunk_type", [tetra] {
                 return Glb(AssembleGlb(
                     {{kJsonChunk, JsonChunkData(tetra)}, {kBinChunk, BinChunkData(tetra)}, {0x12345678, {1, 2, 3, 4}}}));
               }});
  c.push_back({"glb_empty_bin_chunk", [tetra] {
                 Asset a = tetra;
                 a.gltf["buffers"][0]["uri"] = "data:application/octet-stream;base64," + Base64(a.bin);
                 return Glb(AssembleGlb({{kJsonChunk, JsonChunkData(a)}, {kBinChunk, {}}}));
               }});
  // JSON.
  c.push_back({"invalid_json", [] { return Text("{\"asset\": {\"version\": \"2.0\"} x"); }});
  c.push_back({"type_mismatch", [] { return Tetra([](Asset* a) { a->gltf["accessors"][1]["count"] = "12"; }); }});
  c.push_back({"undefined_property", [] { return Tetra([](Asset* a) { a->gltf["accessors"][0].erase("count"); }); }});
  c.push_back({"invalid_index", [] { return Tetra([](Asset* a) { Prim(a)["attributes"]["NORMAL"] = "2"; }); }});
  c.push_back({"unresolved_reference", [] { return Tetra([](Asset* a) { Prim(a)["indices"] = 99; }); }});
  // Buffers.
  c.push_back({"invalid_uri", [] {
                 return Tetra([](Asset* a) { a->gltf["buffers"][0]["uri"] = "data:application/octet-stream;base64,@@@@"; });
               }});
  c.push_back({"io_error", [] { return Tetra([](Asset* a) { a->gltf["buffers"][0]["uri"] = "missing.bin"; }); }});
  c.push_back({"buffer_missing_glb_data", [tetra] { return Text(tetra.gltf.dump()); }});
  c.push_back({"buffer_byte_length_mismatch",
               [] { return Tetra([](Asset* a) { a->gltf["buffers"][0]["byteLength"] = a->bin.size() + 8; }); }});
  c.push_back({"buffer_glb_chunk_too_big", [tetra] { return Glb(ToGlb(tetra, 8)); }});
  c.push_back({"buffer_view_too_long",
               [] { return Tetra([](Asset* a) { a->gltf["bufferViews"][0]["byteOffset"] = a->bin.size(); }); }});
  c.push_back({"accessor_too_long",
               [] { return Tetra([](Asset* a) { a->gltf["accessors"][0]["byteOffset"] = 4; }, WithFallback()); }});
  // Declarations.
  c.push_back({"ext_bspline_undeclared_extension",
               [] { return Tetra([](Asset* a) { a->gltf.erase("extensionsUsed"); }, WithFallback()); }});
  c.push_back({"ext_bspline_not_required", [] {
                 AssetOptions o;
                 o.required = false;
                 return Tetra([](Asset*) {}, o);
               }});
  c.push_back({"ext_bspline_unused_extension", [] {
                 AssetOptions o;
                 o.required = false;
                 return Tetra([](Asset* a) { Prim(a).erase("extensions"); }, o);
               }});
  // The extension object.
  c.push_back({"ext_bspline_invalid_extension_object", [] { return Tetra([](Asset* a) { Ext(a) = 5; }); }});
  c.push_back({"ext_bspline_missing_buffer_view", [] { return Tetra([](Asset* a) { Ext(a).erase("bufferView"); }); }});
  c.push_back({"ext_bspline_invalid_buffer_view", [] { return Tetra([](Asset* a) { Ext(a)["bufferView"] = 7; }); }});
  c.push_back({"ext_bspline_buffer_view_byte_stride",
               [] { return Tetra([](Asset* a) { a->gltf["bufferViews"][0]["byteStride"] = 4; }); }});
  c.push_back({"ext_bspline_buffer_view_target",
               [] { return Tetra([](Asset* a) { a->gltf["bufferViews"][0]["target"] = 34962; }); }});
  c.push_back({"ext_bspline_missing_attributes", [] { return Tetra([](Asset* a) { Ext(a).erase("attributes"); }); }});
  c.push_back({"ext_bspline_invalid_attributes",
               [] { return Tetra([](Asset* a) { Ext(a)["attributes"] = Json::array({0}); }); }});
  c.push_back({"ext_bspline_missing_position",
               [] { return Tetra([](Asset* a) { Ext(a)["attributes"] = Json::object(); }); }});
  c.push_back({"ext_bspline_invalid_attribute_id",
               [] { return Tetra([](Asset* a) { Ext(a)["attributes"]["POSITION"] = 1; }); }});
  c.push_back({"ext_bspline_attribute_not_in_stream", [] {
                 Asset a = NamedAttributeAsset();
                 Ext(&a)["attributes"]["TEXCOORD_0"] = 3;
                 return Gltf(a);
               }});
  c.push_back({"ext_bspline_duplicate_attribute_id", [] {
                 Asset a = NamedAttributeAsset();
                 Ext(&a)["attributes"]["TEXCOORD_0"] = 1;
                 return Gltf(a);
               }});
  c.push_back({"ext_bspline_invalid_targets", [] {
                 Asset a = NamedAttributeAsset();
                 Ext(&a)["targets"] = Json::array({Json::object({{"POSITION", 2}})});
                 return Gltf(a);
               }});
  c.push_back({"ext_bspline_attribute_unreferenced", [] {
                 Asset a = NamedAttributeAsset();
                 Ext(&a)["attributes"].erase("TEXCOORD_0");
                 return Gltf(a);
               }});
  c.push_back({"ext_bspline_invalid_mode", [] { return Tetra([](Asset* a) { Ext(a)["mode"] = 3; }); }});
  c.push_back({"ext_bspline_unknown_mode", [] { return Tetra([](Asset* a) { Ext(a)["mode"] = "voxels"; }); }});
  c.push_back({"ext_bspline_mode_mismatch", [] { return Tetra([](Asset* a) { Ext(a)["mode"] = "bspline"; }); }});
  c.push_back({"ext_bspline_invalid_layers",
               [] { return Layered([](Asset*, std::vector<size_t>* l) { std::swap((*l)[0], (*l)[1]); }); }});
  c.push_back({"ext_bspline_layers_missing", [] { return Layered([](Asset*, std::vector<size_t>* l) { l->clear(); }); }});
  c.push_back({"ext_bspline_layer_prefix_invalid",
               [] { return Layered([](Asset*, std::vector<size_t>* l) { (*l)[0] -= 1; }); }});
  // The primitive.
  c.push_back({"ext_bspline_primitive_not_triangles", [] { return Tetra([](Asset* a) { Prim(a)["mode"] = 5; }); }});
  c.push_back({"ext_bspline_missing_indices", [] { return Tetra([](Asset* a) { Prim(a).erase("indices"); }); }});
  c.push_back({"ext_bspline_points_with_indices", [] { return Tetra([](Asset* a) { Prim(a)["mode"] = 0; }); }});
  c.push_back({"ext_bspline_points_with_faces", [] {
                 return Tetra([](Asset* a) {
                   Prim(a)["mode"] = 0;
                   Prim(a).erase("indices");
                 });
               }});
  c.push_back({"ext_bspline_missing_position_accessor",
               [] { return Tetra([](Asset* a) { Prim(a)["attributes"].erase("POSITION"); }); }});
  // The stream.
  c.push_back({"ext_bspline_stream_decode_failed", [] {
                 return Tetra([](Asset* a) { a->bin[a->stream_offset] ^= 0xFF; });
               }});
  c.push_back({"ext_bspline_stream_decode_failed_version", [] {
                 return Tetra([](Asset* a) { a->bin[a->stream_offset + 4] = 9; });
               }, "EXT_BSPLINE_STREAM_DECODE_FAILED"});
  c.push_back({"ext_bspline_stream_decode_failed_truncated", [] {
                 Asset a = MakeAsset(Icosahedron());
                 a.gltf["bufferViews"][0]["byteLength"] = a.stream.size() - 3;
                 return Glb(ToGlb(a));
               }, "EXT_BSPLINE_STREAM_DECODE_FAILED"});
  // Accessors against the decoded stream.
  c.push_back({"ext_bspline_position_accessor_invalid_format",
               [] { return Tetra([](Asset* a) { a->gltf["accessors"][0]["componentType"] = 5123; }); }});
  c.push_back({"ext_bspline_position_count_mismatch", [] {
                 return Tetra([](Asset* a) { a->gltf["accessors"][0]["count"] = a->decoded.num_vertices() + 1; });
               }});
  c.push_back({"ext_bspline_position_bounds_missing",
               [] { return Tetra([](Asset* a) { a->gltf["accessors"][0].erase("min"); }); }});
  c.push_back({"ext_bspline_position_min_mismatch", [] {
                 return Tetra([](Asset* a) {
                   Json& min = a->gltf["accessors"][0]["min"];
                   min[1] = min[1].get<double>() - 0.01;
                 });
               }});
  c.push_back({"ext_bspline_position_max_mismatch", [] {
                 return Tetra([](Asset* a) {
                   Json& max = a->gltf["accessors"][0]["max"];
                   max[2] = max[2].get<double>() + 0.01;
                 });
               }});
  c.push_back({"ext_bspline_position_bounds_inexact", [] {
                 Asset a = MakeAsset(Icosahedron());
                 a.gltf["accessors"][0]["min"][0] = a.gltf["accessors"][0]["min"][0].get<double>() + 1e-6;
                 return Gltf(a);
               }});
  c.push_back({"ext_bspline_indices_accessor_invalid_format",
               [] { return Tetra([](Asset* a) { a->gltf["accessors"][1]["componentType"] = 5126; }); }});
  c.push_back({"ext_bspline_indices_count_mismatch", [] {
                 return Tetra([](Asset* a) { a->gltf["accessors"][1]["count"] = 3 * a->decoded.num_faces() - 3; });
               }});
  c.push_back({"ext_bspline_indices_component_type_too_small", [] {
                 AssetOptions o;
                 o.index_component_type = 5121;
                 return Gltf(MakeAsset(Grid(16, 16), o));
               }});
  c.push_back({"ext_bspline_attribute_count_mismatch",
               [] { return Tetra([](Asset* a) { a->gltf["accessors"][2]["count"] = 3; }); }});
  c.push_back({"ext_bspline_attribute_accessor_mismatch", [] {
                 Asset a = NamedAttributeAsset();
                 a.gltf["accessors"][2]["type"] = "VEC2";
                 return Gltf(a);
               }});
  c.push_back({"ext_bspline_attribute_bounds_mismatch", [] {
                 Asset a = NamedAttributeAsset();
                 a.gltf["accessors"][2]["min"] = Json::array({0.0, 0.0, 0.5});
                 a.gltf["accessors"][2]["max"] = Json::array({0.0, 0.0, 1.0});
                 return Gltf(a);
               }});
  c.push_back({"ext_bspline_required_accessor_has_data", [] {
                 AssetOptions o;
                 o.fallback = true;
                 return Tetra([](Asset*) {}, o);
               }});
  c.push_back({"ext_bspline_fallback_mismatch", [] {
                 Asset a = MakeAsset(Icosahedron(), WithFallback());
                 const size_t at = a.gltf["bufferViews"][2]["byteOffset"].get<size_t>();
                 a.bin[at + 12 * 3 + 4] ^= 1;
                 return Gltf(a);
               }});
  return c;
}

// Codes no file can show: the validator failing, the core rules (the goldens
// are reports without them), and a decoded index out of range, which the
// decoder rules out (rules_test checks the rule on its own).
const std::set<std::string> kNoFile = {"INTERNAL_ERROR", "CORE_RULES_NOT_CHECKED",
                                       "EXT_BSPLINE_DECODED_INDEX_OUT_OF_RANGE"};

std::string Upper(std::string s) {
  for (char& ch : s) ch = char(std::toupper(static_cast<unsigned char>(ch)));
  return s;
}

std::vector<uint8_t> ReadFile(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::vector<uint8_t>((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

void WriteFile(const fs::path& p, const std::vector<uint8_t>& bytes) {
  std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

bool Updating() { return std::getenv("SPLINEMESH_UPDATE_GOLDEN") != nullptr; }

// The corpus folder in a report is written <corpus>, so that reports do not
// depend on where the sources are.
std::string WithoutCorpusPath(std::string report) {
  for (const std::string& dir : {fs::weakly_canonical(kCorpus).string(), kCorpus}) {
    for (size_t at = report.find(dir); at != std::string::npos; at = report.find(dir)) {
      report.replace(at, dir.size(), "<corpus>");
    }
  }
  return report;
}

// A corpus file's report without the timestamp: the extension's rules, or
// (complete) the Khronos validator's too.
std::string CorpusReport(const fs::path& file, const std::string& root, bool complete) {
  const std::vector<uint8_t> bytes = ReadFile(file);
  ValidateOptions o;
  o.write_timestamp = false;
  o.resource_root = root;
  o.core_rules = complete;
  o.khronos_validator = kKhronosValidatorDir;
  return WithoutCorpusPath(ReportToJson(ValidateBytes(bytes.data(), bytes.size(), file.filename().string(),
                                                      file.parent_path().string(), o)) +
                           "\n");
}
std::string GoldenReport(const fs::path& file) { return CorpusReport(file, "", false); }
std::string CompleteReport(const fs::path& file, const std::string& root) { return CorpusReport(file, root, true); }

// Compares `report` with the golden file, or writes it when updating.
void CheckOrUpdate(const fs::path& golden, const std::string& report) {
  if (Updating()) {
    WriteFile(golden, Bytes(report));
    return;
  }
  ASSERT_TRUE(fs::exists(golden)) << golden << " missing (SPLINEMESH_UPDATE_GOLDEN=1 makes it)";
  const std::vector<uint8_t> want = ReadFile(golden);
  EXPECT_EQ(report, std::string(want.begin(), want.end())) << golden;
}

TEST(Corpus, EveryRuleFileHasItsGoldenReport) {
  std::set<std::string> shown;
  for (const Case& c : RuleCases()) {
    SCOPED_TRACE(c.name);
    if (Updating()) {
      for (const char* ext : {".gltf", ".glb"}) {
        fs::remove(kCorpus + "/" + c.name + ext);
        fs::remove(kCorpus + "/" + c.name + ext + ".report.json");
      }
      const CaseFile f = c.make();
      WriteFile(kCorpus + "/" + c.name + f.extension, f.bytes);
    }
    fs::path file = kCorpus + "/" + c.name + ".gltf";
    if (!fs::exists(file)) file = kCorpus + "/" + c.name + ".glb";
    ASSERT_TRUE(fs::exists(file)) << c.name << " is not in the corpus (SPLINEMESH_UPDATE_GOLDEN=1 makes it)";
    CheckOrUpdate(file.string() + ".report.json", GoldenReport(file));
    const Json report = Json::parse(GoldenReport(file));
    std::set<std::string> codes;
    for (const Json& m : report["issues"]["messages"]) codes.insert(m["code"].get<std::string>());
    const std::string code = c.code.empty() ? Upper(c.name) : c.code;
    EXPECT_TRUE(codes.count(code)) << c.name << " does not show " << code;
    shown.insert(codes.begin(), codes.end());
  }
  for (const IssueType& t : IssueCatalog()) {
    if (kNoFile.count(t.code) == 0) {
      EXPECT_TRUE(shown.count(t.code)) << "no corpus file shows " << t.code;
    }
  }
}

// ----------------------------------------------------------------------------
// Security: resources outside the resource root (README, security notes).
// corpus/security/root/ holds assets whose image or buffer URI leaves it;
// what they name (secret.png, stream.bin) lies in corpus/security/. Their
// golden reports are complete ones (the Khronos validator reads the images),
// with the corpus folder written as <corpus>.

const std::string kSecurity = kCorpus + "/security";
const char kSecret[] = "SPLINEMESH-CORPUS-SECRET";  // in what the URIs name

struct SecurityCase {
  std::string name;
  std::string image_uri;   // "" : none
  std::string buffer_uri;  // "" : the buffer is a data URI
};

const std::vector<SecurityCase>& SecurityCases() {
  static const std::vector<SecurityCase> cases = {
      {"image_parent", "../secret.png", ""},
      {"image_absolute", "/etc/hostname", ""},
      {"image_file_scheme", "file:///etc/hostname", ""},
      {"image_http_scheme", "http://example.com/secret.png", ""},
      {"image_percent_escape", "%2e%2e/secret.png", ""},
      {"image_symlink", "link.png", ""},
      {"buffer_parent", "", "../stream.bin"},
      {"buffer_absolute", "", "/etc/hostname"},
      {"buffer_file_scheme", "", "file:///etc/passwd"},
  };
  return cases;
}

std::vector<uint8_t> SecurityAsset(const SecurityCase& c) {
  Asset a = MakeAsset(Tetrahedron());
  if (!c.buffer_uri.empty()) a.gltf["buffers"][0]["uri"] = c.buffer_uri;
  if (!c.image_uri.empty()) {
    a.gltf["images"] = {{{"uri", c.image_uri}}};
    a.gltf["textures"] = {{{"source", 0}}};
  }
  return ToGltf(a);
}

TEST(Corpus, SecurityCasesAreRefusedInTheirReports) {
  if (Updating()) {
    fs::create_directories(kSecurity + "/root");
    fs::create_directories(kSecurity + "/scenes");
    fs::create_directories(kSecurity + "/textures");
    std::vector<uint8_t> secret = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    secret.insert(secret.end(), kSecret, kSecret + sizeof(kSecret) - 1);
    WriteFile(kSecurity + "/secret.png", secret);
    WriteFile(kSecurity + "/stream.bin", MakeAsset(Tetrahedron()).bin);
    std::error_code ec;
    fs::remove(kSecurity + "/root/link.png", ec);
    fs::create_symlink("../secret.png", kSecurity + "/root/link.png");
    for (const SecurityCase& c : SecurityCases()) WriteFile(kSecurity + "/root/" + c.name + ".gltf", SecurityAsset(c));
    // A legitimate ../ : inside a widened root only.
    std::vector<uint8_t> png;
    ASSERT_TRUE(DecodeBase64("iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAYAAAAfFcSJAAAADUlEQVR42mNk+M9QDwADhgGAWjR9awAAAABJRU5ErkJggg==", 0, &png));
    WriteFile(kSecurity + "/textures/ok.png", png);
    WriteFile(kSecurity + "/scenes/shared_texture.gltf", SecurityAsset({"shared_texture", "../textures/ok.png", ""}));
  }
  if (!KhronosValidatorAvailable()) {
    if (std::getenv("SPLINEMESH_REQUIRE_GLTF_VALIDATOR") != nullptr) FAIL() << "the Khronos validator is required";
    GTEST_SKIP() << "node or npm gltf-validator missing: the security reports are complete reports";
  }
  for (const SecurityCase& c : SecurityCases()) {
    SCOPED_TRACE(c.name);
    const fs::path file = kSecurity + "/root/" + c.name + ".gltf";
    ASSERT_TRUE(fs::exists(file));
    CheckOrUpdate(file.string() + ".report.json", CompleteReport(file, ""));
    const Json r = Json::parse(CompleteReport(file, ""));
    const std::string pointer = c.image_uri.empty() ? "/buffers/0/uri" : "/images/0/uri";
    bool refused = false;
    for (const Json& m : r["issues"]["messages"]) {
      refused |= m["code"] == "IO_ERROR" && m.value("pointer", "") == pointer;
    }
    EXPECT_TRUE(refused) << r.dump(1);
    // What the Khronos validator read: an image it read has its format and size.
    for (const Json& res : r["info"]["resources"]) {
      EXPECT_FALSE(res.contains("image") || (res.value("pointer", "") == "/images/0" && res.contains("mimeType")))
          << res.dump();
    }
  }
  const fs::path shared = kSecurity + "/scenes/shared_texture.gltf";
  CheckOrUpdate(shared.string() + ".report.json", CompleteReport(shared, ""));
  CheckOrUpdate(shared.string() + ".wide.report.json", CompleteReport(shared, kSecurity));
  EXPECT_NE(CompleteReport(shared, "").find("IO_ERROR"), std::string::npos);
  const Json wide = Json::parse(CompleteReport(shared, kSecurity));
  EXPECT_EQ(wide.dump().find("IO_ERROR"), std::string::npos);
  bool read = false;
  for (const Json& res : wide["info"]["resources"]) read |= res.value("pointer", "") == "/images/0" && res.contains("image");
  EXPECT_TRUE(read) << wide.dump(1);
}

// No file in the corpus is anything but a case: a stale one would go unchecked.
TEST(Corpus, HoldsOnlyTheCases) {
  std::set<std::string> names;
  for (const Case& c : RuleCases()) names.insert(c.name);
  for (const auto& entry : fs::directory_iterator(kCorpus)) {
    if (!entry.is_regular_file()) continue;
    const std::string f = entry.path().filename().string();
    if (f == "README.md") continue;
    const std::string stem = f.substr(0, f.find('.'));
    EXPECT_TRUE(names.count(stem)) << f << " is no case of corpus_test.cc";
  }
}

}  // namespace
}  // namespace splinemesh::validator::test
