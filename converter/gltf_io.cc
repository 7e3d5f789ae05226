// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
#include "gltf_io.h"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <iterator>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <system_error>

#include "resource_paths.h"

namespace splinemesh {

namespace fs = std::filesystem;

namespace {

// tinygltf image callbacks: keep the encoded bytes, never decode; never
// write image files (the URI stays as it was).
bool KeepImageBytes(tinygltf::Image* image, const int, std::string*, std::string*, int, int,
                    const unsigned char* bytes, int size, void*) {
  image->image.assign(bytes, bytes + size);
  image->as_is = true;
  return true;
}

bool NoImageWrite(const std::string*, const std::string*, const tinygltf::Image*, bool, std::string*, void*) {
  return false;
}

// tinygltf file callbacks that open nothing outside the resource root (a
// second line behind CheckResources, at the point a file is opened).
bool ConfinedFileExists(const std::string& path, void* root) {
  std::error_code ec;
  return InsideResourceRoot(path, *static_cast<const std::string*>(root)) && fs::is_regular_file(path, ec);
}

std::string NoExpansion(const std::string& path, void*) { return path; }

bool ConfinedReadWholeFile(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* root) {
  if (!InsideResourceRoot(path, *static_cast<const std::string*>(root))) {
    if (err) *err += "refusing to read '" + path + "': outside the resource root\n";
    return false;
  }
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    if (err) *err += "cannot open '" + path + "'\n";
    return false;
  }
  out->assign(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  return !f.bad();
}

bool NoFileWrite(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err += "the loader writes no file\n";
  return false;
}

// Every buffer and image URI that is not a data URI must name a file inside
// the root. Images outside it are kept as references with keep_external:
// their URIs are swapped for an empty data URI while tinygltf loads (and
// restored after, `kept`).
Status CheckResources(nlohmann::json* j, const std::string& base_dir, const ResourcePolicy& policy,
                      std::vector<std::pair<int, std::string>>* kept, std::vector<std::string>* notes) {
  if (!j->is_object()) return Status::Ok();
  for (const char* kind : {"buffers", "images"}) {
    if (!j->contains(kind) || !(*j)[kind].is_array()) continue;
    nlohmann::json& list = (*j)[kind];
    for (size_t i = 0; i < list.size(); ++i) {
      if (!list[i].is_object() || !list[i].contains("uri") || !list[i]["uri"].is_string()) continue;
      const std::string uri = list[i]["uri"].get<std::string>();
      if (uri.rfind("data:", 0) == 0) continue;
      std::string path;
      const Status st = ResolveResourceUri(uri, base_dir, policy.root, &path);
      if (st.ok()) continue;
      const std::string what = std::string(kind).substr(0, std::string(kind).size() - 1) + " " + std::to_string(i);
      if (std::string(kind) == "images" && policy.keep_external) {
        kept->emplace_back(int(i), uri);
        list[i]["uri"] = "data:image/png;base64,AA==";  // one byte, dropped after the load
        notes->push_back(what + ": " + st.message() + "; kept as a URI reference, not read (--keep-external)");
        continue;
      }
      return InvalidArgument(what + ": " + st.message() +
                             (std::string(kind) == "images" ? " (--keep-external keeps it as a reference)" : ""));
    }
  }
  return Status::Ok();
}

std::string MimeForPath(const std::string& uri) {
  std::string ext = fs::path(uri).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".png") return "image/png";
  if (ext == ".jpg" || ext == ".jpeg") return "image/jpeg";
  if (ext == ".ktx2") return "image/ktx2";
  if (ext == ".webp") return "image/webp";
  return "";
}

bool IsDataUri(const std::string& uri) { return uri.compare(0, 5, "data:") == 0; }

// The format an image's bytes are, by their signature: image/png,
// image/jpeg, image/webp, image/ktx2, or empty.
std::string SniffImage(const std::vector<unsigned char>& b) {
  auto starts = [&](const char* sig, size_t n, size_t at = 0) {
    return b.size() >= at + n && std::memcmp(b.data() + at, sig, n) == 0;
  };
  if (starts("\x89PNG\r\n\x1a\n", 8)) return "image/png";
  if (starts("\xff\xd8\xff", 3)) return "image/jpeg";
  if (starts("RIFF", 4) && starts("WEBP", 4, 8)) return "image/webp";
  if (starts("\xabKTX 20\xbb\r\n\x1a\n", 12)) return "image/ktx2";
  return "";
}

// A note for each image whose bytes are not the format its mimeType (or,
// without one, its URI's extension) says, as the Khronos validator warns
// (IMAGE_MIME_TYPE_INVALID, IMAGE_UNRECOGNIZED_FORMAT); the bytes are
// carried unchanged.
void CheckImageFormats(const tinygltf::Model& m, std::vector<std::string>* notes) {
  for (size_t i = 0; i < m.images.size(); ++i) {
    const tinygltf::Image& img = m.images[i];
    if (img.image.empty()) continue;
    const std::string is = SniffImage(img.image);
    const std::string said = !img.mimeType.empty() ? img.mimeType : MimeForPath(img.uri);
    const std::string where = "image " + std::to_string(i) + (img.uri.empty() || IsDataUri(img.uri) ? "" : " ('" + img.uri + "')");
    if (is.empty()) {
      notes->push_back(where + ": its bytes are in no format glTF images use (PNG, JPEG, WebP, KTX2); carried unchanged");
    } else if (!said.empty() && is != said) {
      notes->push_back(where + ": its bytes are " + is + ", not the " + said + " its " +
                       (img.mimeType.empty() ? "file extension" : "mimeType") + " says; carried unchanged");
    }
  }
}


nlohmann::json ValueToJson(const tinygltf::Value& v) {
  switch (v.Type()) {
    case tinygltf::BOOL_TYPE: return v.Get<bool>();
    case tinygltf::INT_TYPE: return v.Get<int>();
    case tinygltf::REAL_TYPE: return v.Get<double>();
    case tinygltf::STRING_TYPE: return v.Get<std::string>();
    case tinygltf::ARRAY_TYPE: {
      nlohmann::json a = nlohmann::json::array();
      for (size_t i = 0; i < v.ArrayLen(); ++i) a.push_back(ValueToJson(v.Get(int(i))));
      return a;
    }
    case tinygltf::OBJECT_TYPE: {
      nlohmann::json o = nlohmann::json::object();
      for (const std::string& k : v.Keys()) o[k] = ValueToJson(v.Get(k));
      return o;
    }
    default: return nullptr;
  }
}

nlohmann::json ExtensionsToJson(const tinygltf::ExtensionMap& m) {
  nlohmann::json o = nlohmann::json::object();
  for (const auto& [k, v] : m) o[k] = ValueToJson(v);
  return o;
}

std::string Base64(const std::vector<unsigned char>& data) {
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((data.size() + 2) / 3 * 4);
  for (size_t i = 0; i < data.size(); i += 3) {
    const uint32_t n = (uint32_t(data[i]) << 16) | (i + 1 < data.size() ? uint32_t(data[i + 1]) << 8 : 0) |
                       (i + 2 < data.size() ? uint32_t(data[i + 2]) : 0);
    out.push_back(kAlphabet[(n >> 18) & 63]);
    out.push_back(kAlphabet[(n >> 12) & 63]);
    out.push_back(i + 1 < data.size() ? kAlphabet[(n >> 6) & 63] : '=');
    out.push_back(i + 2 < data.size() ? kAlphabet[n & 63] : '=');
  }
  return out;
}

void PutU32(std::string* s, uint32_t v) {
  for (int i = 0; i < 4; ++i) s->push_back(char((v >> (8 * i)) & 0xff));
}

}  // namespace

void AddExtensionName(std::vector<std::string>* list, const std::string& name) {
  if (std::find(list->begin(), list->end(), name) == list->end()) list->push_back(name);
}

void RemoveExtensionName(std::vector<std::string>* list, const std::string& name) {
  list->erase(std::remove(list->begin(), list->end(), name), list->end());
}

int ComponentSize(int component_type) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
    default: return 0;
  }
}

int ComponentCount(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR: return 1;
    case TINYGLTF_TYPE_VEC2: return 2;
    case TINYGLTF_TYPE_VEC3: return 3;
    case TINYGLTF_TYPE_VEC4: return 4;
    case TINYGLTF_TYPE_MAT2: return 4;
    case TINYGLTF_TYPE_MAT3: return 9;
    case TINYGLTF_TYPE_MAT4: return 16;
    default: return 0;
  }
}

namespace {

// tinygltf 2.7 (Debian 12) rejects an indices accessor without a bufferView,
// which glTF allows and every KHR_draco_mesh_compression or
// EXT_bspline_mesh_compression file has. Before parsing, such accessors get a
// placeholder bufferView (appended last, on a placeholder buffer if there is
// none); after parsing both are removed again.
struct Placeholders {
  std::vector<int> accessors;
  bool added_buffer = false;
  std::vector<int> fallback_buffers;
};

// tinygltf 2.7 also rejects a buffer without a URI other than a GLB's first
// (EXT_meshopt_compression's fallback buffer, which has no data): such
// buffers get a 4-byte data URI while parsing, and no data after it.
bool PatchMeshoptFallbacks(nlohmann::json* j, bool glb, Placeholders* ph) {
  if (!j->is_object() || !j->contains("buffers") || !(*j)["buffers"].is_array()) return false;
  nlohmann::json& buffers = (*j)["buffers"];
  for (size_t i = glb ? 1 : 0; i < buffers.size(); ++i) {
    nlohmann::json& b = buffers[i];
    if (!b.is_object() || b.contains("uri") || !b.contains("extensions") || !b["extensions"].is_object()) continue;
    for (const char* name : {"EXT_meshopt_compression", "KHR_meshopt_compression"}) {
      const nlohmann::json& e = b["extensions"];
      if (e.contains(name) && e[name].is_object() && e[name].value("fallback", false) == true) {
        b["uri"] = "data:application/octet-stream;base64,AAAAAA==";
        b["byteLength"] = 4;
        ph->fallback_buffers.push_back(int(i));
        break;
      }
    }
  }
  return !ph->fallback_buffers.empty();
}

bool PatchIndicesWithoutView(nlohmann::json* j, Placeholders* ph) {
  if (!j->is_object() || !j->contains("meshes") || !(*j)["meshes"].is_array()) return false;
  nlohmann::json& accessors = (*j)["accessors"];
  if (!accessors.is_array()) return false;
  std::set<int> targets;
  for (const auto& mesh : (*j)["meshes"]) {
    if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array()) continue;
    for (const auto& p : mesh["primitives"]) {
      if (!p.is_object() || !p.contains("indices") || !p["indices"].is_number_integer()) continue;
      const int a = p["indices"].get<int>();
      if (a >= 0 && size_t(a) < accessors.size() && accessors[a].is_object() && !accessors[a].contains("bufferView")) {
        targets.insert(a);
      }
    }
  }
  if (targets.empty()) return false;
  if (!j->contains("buffers") || !(*j)["buffers"].is_array() || (*j)["buffers"].empty()) {
    (*j)["buffers"] = nlohmann::json::array({{{"byteLength", 4}, {"uri", "data:application/octet-stream;base64,AAAAAA=="}}});
    ph->added_buffer = true;
  }
  if (!j->contains("bufferViews") || !(*j)["bufferViews"].is_array()) (*j)["bufferViews"] = nlohmann::json::array();
  const int view = int((*j)["bufferViews"].size());
  (*j)["bufferViews"].push_back({{"buffer", ph->added_buffer ? 0 : 0}, {"byteLength", 1}});
  for (int a : targets) {
    accessors[a]["bufferView"] = view;
    ph->accessors.push_back(a);
  }
  return true;
}

void RemovePlaceholders(const Placeholders& ph, tinygltf::Model* m) {
  for (int b : ph.fallback_buffers) {
    m->buffers[b].data.clear();
    m->buffers[b].uri.clear();
  }
  if (ph.accessors.empty()) return;
  for (int a : ph.accessors) m->accessors[a].bufferView = -1;
  m->bufferViews.pop_back();
  if (ph.added_buffer) m->buffers.pop_back();
}

}  // namespace

Result<LoadedModel> LoadGltf(const std::string& path, const ResourcePolicy& policy) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return IoError("cannot open " + path);
  std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (f.bad()) return IoError("cannot read " + path);
  return LoadGltfFromBytes(std::move(bytes), fs::path(path).parent_path().string(), path, policy);
}

namespace {

uint32_t GetU32(const std::string& b, size_t at) {
  uint32_t v;
  std::memcpy(&v, b.data() + at, 4);
  return v;
}

// The GLB container checked before tinygltf reads it (its reader trusts the
// chunk lengths): the header, a declared length within the file (bytes past
// it are dropped), and every chunk inside the declared length.
Status CheckGlbContainer(const std::string& name, std::string* bytes) {
  const auto bad = [&](const std::string& why) { return InvalidArgument("cannot read glTF " + name + ": GLB " + why); };
  if (bytes->size() < 20) return bad("file of " + std::to_string(bytes->size()) + " bytes is shorter than its header");
  if (GetU32(*bytes, 4) != 2) return bad("version " + std::to_string(GetU32(*bytes, 4)) + " is not 2");
  const uint32_t length = GetU32(*bytes, 8);
  if (length > bytes->size()) {
    return bad("header says " + std::to_string(length) + " bytes but the file has " + std::to_string(bytes->size()));
  }
  if (length < 20) return bad("header's length " + std::to_string(length) + " leaves no room for a chunk");
  bytes->resize(length);
  for (size_t at = 12; at < length;) {
    if (length - at < 8) return bad("chunk header at byte " + std::to_string(at) + " is cut short");
    const uint32_t chunk = GetU32(*bytes, at);
    if (chunk > length - at - 8) {
      return bad("chunk at byte " + std::to_string(at) + " of " + std::to_string(chunk) + " bytes runs past the end");
    }
    if (at == 12 && GetU32(*bytes, 16) != 0x4E4F534Au) return bad("first chunk is not JSON");
    at += 8 + size_t(chunk);
  }
  return Status::Ok();
}

}  // namespace

Result<LoadedModel> LoadGltfFromBytes(std::string bytes, const std::string& base_dir, const std::string& name,
                                      const ResourcePolicy& policy) {
  const bool glb = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
  if (glb) SM_RETURN_IF_ERROR(CheckGlbContainer(name, &bytes));
  LoadedModel out;
  out.base_dir = base_dir;

  // Find the JSON text (the first chunk of a GLB) and patch it if needed.
  Placeholders ph;
  std::vector<std::pair<int, std::string>> kept_images;  // outside the root, kept as references
  std::string json_text;
  size_t json_start = 0, json_len = 0;
  if (glb && bytes.size() >= 20) {
    uint32_t len0, type0;
    std::memcpy(&len0, bytes.data() + 12, 4);
    std::memcpy(&type0, bytes.data() + 16, 4);
    if (type0 == 0x4E4F534Au && size_t(len0) <= bytes.size() - 20) {
      json_start = 20;
      json_len = len0;
    }
  } else if (!glb) {
    json_start = 0;
    json_len = bytes.size();
  }
  if (json_len > 0) {
    nlohmann::json j = nlohmann::json::parse(bytes.begin() + json_start, bytes.begin() + json_start + json_len,
                                             nullptr, false);
    const size_t notes_before = out.notes.size();
    if (!j.is_discarded()) SM_RETURN_IF_ERROR(CheckResources(&j, base_dir, policy, &kept_images, &out.notes));
    const bool kept = out.notes.size() != notes_before || !kept_images.empty();
    const bool fallbacks = !j.is_discarded() && PatchMeshoptFallbacks(&j, glb, &ph);
    if (!j.is_discarded() && (PatchIndicesWithoutView(&j, &ph) || fallbacks || kept)) {
      json_text = j.dump();
      if (glb) {
        while (json_text.size() % 4) json_text.push_back(' ');
        std::string rebuilt = bytes.substr(0, 12);
        PutU32(&rebuilt, uint32_t(json_text.size()));
        PutU32(&rebuilt, 0x4E4F534Au);
        rebuilt += json_text;
        const size_t rest = json_start + ((json_len + 3) & ~size_t(3));
        if (rest < bytes.size()) rebuilt += bytes.substr(rest);
        const uint32_t total = uint32_t(rebuilt.size());
        std::memcpy(&rebuilt[8], &total, 4);
        bytes.swap(rebuilt);
      } else {
        bytes.swap(json_text);
      }
    }
  }

  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(KeepImageBytes, nullptr);
  std::string root = policy.root.empty() ? (base_dir.empty() ? std::string(".") : base_dir) : policy.root;
  loader.SetFsCallbacks({ConfinedFileExists, NoExpansion, ConfinedReadWholeFile, NoFileWrite, &root});
  std::string err, warn;
  const bool ok =
      glb ? loader.LoadBinaryFromMemory(&out.model, &err, &warn, reinterpret_cast<const unsigned char*>(bytes.data()),
                                        unsigned(bytes.size()), out.base_dir)
          : loader.LoadASCIIFromString(&out.model, &err, &warn, bytes.data(), unsigned(bytes.size()), out.base_dir);
  if (!ok) {
    std::string msg = err.empty() ? warn : err;
    while (!msg.empty() && msg.back() == '\n') msg.pop_back();
    return InvalidArgument("cannot read glTF " + name + ": " + msg);
  }
  RemovePlaceholders(ph, &out.model);
  CheckImageFormats(out.model, &out.notes);
  for (const auto& [i, uri] : kept_images) {
    if (size_t(i) >= out.model.images.size()) continue;
    out.model.images[size_t(i)].uri = uri;
    out.model.images[size_t(i)].image.clear();
  }
  if (!warn.empty()) {
    size_t start = 0;
    while (start < warn.size()) {
      size_t end = warn.find('\n', start);
      if (end == std::string::npos) end = warn.size();
      if (end > start) out.notes.push_back(warn.substr(start, end - start));
      start = end + 1;
    }
  }
  return out;
}

Status SaveGltf(tinygltf::Model model, const std::string& path, std::vector<std::string>* notes) {
  std::string ext = fs::path(path).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  const bool binary = ext == ".glb";
  if (!binary && ext != ".gltf") return InvalidArgument("cannot write '" + ext + "' as glTF (use .glb or .gltf)");
  const fs::path out_dir = fs::path(path).parent_path();

  // Images: embed what must be embedded, copy external files for .gltf.
  if (model.buffers.empty() && !model.images.empty()) model.buffers.emplace_back();
  for (size_t i = 0; i < model.images.size(); ++i) {
    tinygltf::Image& img = model.images[i];
    if (img.bufferView >= 0) continue;
    const bool external = !img.uri.empty() && !IsDataUri(img.uri);
    if (external && !binary) {
      // The bytes the loader read (inside its resource root) go next to the
      // output, at the same relative URI, or by file name when that URI
      // leaves the output's folder; nothing is read from disk here.
      if (img.image.empty()) {
        notes->push_back("image " + std::to_string(i) + ": '" + img.uri + "' was not read; its URI was kept as it was");
        continue;
      }
      fs::path dst = out_dir / img.uri;
      std::error_code ec;
      if (!InsideResourceRoot(dst.string(), out_dir.empty() ? "." : out_dir.string())) {
        const std::string name = fs::path(img.uri).filename().string();
        notes->push_back("image " + std::to_string(i) + ": '" + img.uri + "' would leave the output's folder; written as '" +
                         name + "' beside it");
        img.uri = name;
        dst = out_dir / name;
      }
      if (fs::exists(dst, ec)) continue;  // never overwrite a file (the source itself when it is beside the output)
      fs::create_directories(dst.parent_path(), ec);
      std::ofstream f(dst, std::ios::binary);
      f.write(reinterpret_cast<const char*>(img.image.data()), std::streamsize(img.image.size()));
      if (!f) notes->push_back("image " + std::to_string(i) + ": could not write '" + dst.string() + "'");
      continue;
    }
    if (img.image.empty()) {
      if (external) {
        notes->push_back("image " + std::to_string(i) + ": '" + img.uri +
                         "' was not read (missing, or outside the resource root), so it cannot be embedded; its URI "
                         "was kept as it was");
      }
      continue;
    }
    // Embed the image bytes as a bufferView of buffer 0.
    tinygltf::Buffer& buf = model.buffers[0];
    while (buf.data.size() % 4) buf.data.push_back(0);
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = buf.data.size();
    view.byteLength = img.image.size();
    buf.data.insert(buf.data.end(), img.image.begin(), img.image.end());
    img.bufferView = int(model.bufferViews.size());
    model.bufferViews.push_back(view);
    if (img.mimeType.empty()) img.mimeType = MimeForPath(img.uri);
    if (img.mimeType.empty()) img.mimeType = "image/png";
    img.uri.clear();
  }
  for (tinygltf::Image& img : model.images) img.image.clear();

  if (!model.buffers.empty()) {
    if (binary) {
      model.buffers[0].uri.clear();
    } else {
      model.buffers[0].uri = fs::path(path).stem().string() + ".bin";
    }
  }
  // tinygltf 2.7 writes neither the extensions of bufferViews and buffers
  // nor a buffer without data (EXT_meshopt_compression's fallback), so the
  // buffers are written here and the views' extensions added to its JSON.
  std::vector<tinygltf::Buffer> buffers = std::move(model.buffers);
  model.buffers.clear();
  // A trailing buffer without data that no view uses (images that were not
  // found) is dropped: glTF requires byteLength >= 1.
  while (!buffers.empty() && buffers.back().data.empty() && buffers.back().uri.empty() &&
         !buffers.back().extensions.count("EXT_meshopt_compression") &&
         std::none_of(model.bufferViews.begin(), model.bufferViews.end(),
                      [&](const tinygltf::BufferView& v) { return v.buffer == int(buffers.size() - 1); })) {
    buffers.pop_back();
  }
  tinygltf::TinyGLTF writer;
  writer.SetImageWriter(NoImageWrite, nullptr);
  std::ostringstream text;
  if (!writer.WriteGltfSceneToStream(&model, text, false, false)) return IoError("cannot write " + path);
  nlohmann::json j = nlohmann::json::parse(text.str(), nullptr, false);
  if (j.is_discarded()) return Internal("tinygltf wrote JSON that does not parse");
  for (size_t i = 0; i < model.bufferViews.size(); ++i) {
    if (!model.bufferViews[i].extensions.empty()) {
      j["bufferViews"][i]["extensions"] = ExtensionsToJson(model.bufferViews[i].extensions);
    }
  }
  std::string bin;
  const std::string stem = fs::path(path).stem().string();
  nlohmann::json jbuffers = nlohmann::json::array();
  for (size_t i = 0; i < buffers.size(); ++i) {
    const tinygltf::Buffer& b = buffers[i];
    nlohmann::json o = nlohmann::json::object();
    if (b.data.empty() && b.extensions.count("EXT_meshopt_compression")) {
      size_t length = 0;
      for (const tinygltf::BufferView& v : model.bufferViews) {
        if (v.buffer == int(i)) length = std::max(length, v.byteOffset + v.byteLength);
      }
      o["byteLength"] = length;
    } else if (binary && i == 0) {
      o["byteLength"] = b.data.size();
      bin.assign(b.data.begin(), b.data.end());
    } else if (binary) {
      o["byteLength"] = b.data.size();
      o["uri"] = "data:application/octet-stream;base64," + Base64(b.data);
    } else {
      const std::string name = stem + (i == 0 ? std::string() : "_" + std::to_string(i)) + ".bin";
      std::ofstream f(out_dir / name, std::ios::binary);
      f.write(reinterpret_cast<const char*>(b.data.data()), std::streamsize(b.data.size()));
      if (!f) return IoError("cannot write " + (out_dir / name).string());
      o["byteLength"] = b.data.size();
      o["uri"] = name;
    }
    if (!b.name.empty()) o["name"] = b.name;
    if (!b.extensions.empty()) o["extensions"] = ExtensionsToJson(b.extensions);
    if (b.extras.Type() != tinygltf::NULL_TYPE) o["extras"] = ValueToJson(b.extras);
    jbuffers.push_back(std::move(o));
  }
  if (!jbuffers.empty()) j["buffers"] = std::move(jbuffers);

  std::ofstream f(path, std::ios::binary);
  if (!f) return IoError("cannot write " + path);
  if (binary) {
    std::string json_text = j.dump();
    while (json_text.size() % 4) json_text.push_back(' ');
    while (bin.size() % 4) bin.push_back('\0');
    std::string glb = "glTF";
    PutU32(&glb, 2);
    PutU32(&glb, uint32_t(12 + 8 + json_text.size() + (bin.empty() ? 0 : 8 + bin.size())));
    PutU32(&glb, uint32_t(json_text.size()));
    PutU32(&glb, 0x4E4F534Au);
    glb += json_text;
    if (!bin.empty()) {
      PutU32(&glb, uint32_t(bin.size()));
      PutU32(&glb, 0x004E4942u);
      glb += bin;
    }
    f.write(glb.data(), std::streamsize(glb.size()));
  } else {
    const std::string json_text = j.dump(2) + "\n";
    f.write(json_text.data(), std::streamsize(json_text.size()));
  }
  if (!f) return IoError("cannot write " + path);
  return Status::Ok();
}

namespace {

// The values of accessor `a`, dense, read through `m`'s buffer views and
// buffers (`a` need not be one of `m`'s accessors: Finalize reads the output
// model's accessors through the input's views); `name` is for messages.
Result<std::vector<uint8_t>> ReadAccessorValues(const tinygltf::Model& m, const tinygltf::Accessor& a,
                                                const std::string& name) {
  const int csize = ComponentSize(a.componentType), ncomp = ComponentCount(a.type);
  if (csize == 0 || ncomp == 0) return InvalidArgument(name + ": unknown component type or type");
  const size_t elem = size_t(csize) * size_t(ncomp);
  if (a.count > (size_t(1) << 28)) return InvalidArgument(name + ": count too large");
  std::vector<uint8_t> out(a.count * elem, 0);
  auto view_range = [&](int view_index, size_t offset, size_t stride, size_t count, size_t el,
                        const uint8_t** base) -> Status {
    if (view_index < 0 || size_t(view_index) >= m.bufferViews.size()) return InvalidArgument(name + ": bad bufferView");
    const tinygltf::BufferView& v = m.bufferViews[view_index];
    if (v.buffer < 0 || size_t(v.buffer) >= m.buffers.size()) return InvalidArgument(name + ": bad buffer");
    const std::vector<unsigned char>& data = m.buffers[v.buffer].data;
    if (v.byteOffset > data.size() || v.byteLength > data.size() - v.byteOffset) {
      return InvalidArgument(name + ": bufferView " + std::to_string(view_index) + " exceeds its buffer");
    }
    if (count > 0) {
      const size_t need = offset + (count - 1) * stride + el;
      if (offset > v.byteLength || need > v.byteLength) return InvalidArgument(name + ": data exceeds its bufferView");
    }
    *base = data.data() + v.byteOffset + offset;
    return Status::Ok();
  };
  if (a.bufferView >= 0) {
    size_t stride = elem;
    if (size_t(a.bufferView) < m.bufferViews.size() && m.bufferViews[a.bufferView].byteStride > 0) {
      stride = m.bufferViews[a.bufferView].byteStride;
      if (stride < elem) return InvalidArgument(name + ": byteStride smaller than the element");
    }
    const uint8_t* base;
    SM_RETURN_IF_ERROR(view_range(a.bufferView, a.byteOffset, stride, a.count, elem, &base));
    if (stride == elem) {
      if (!out.empty()) std::memcpy(out.data(), base, out.size());
    } else {
      for (size_t i = 0; i < a.count; ++i) std::memcpy(&out[i * elem], base + i * stride, elem);
    }
  }
  if (a.sparse.isSparse) {
    const size_t n = size_t(a.sparse.count);
    if (a.sparse.count < 0 || n > a.count) return InvalidArgument(name + ": bad sparse count");
    const int ict = a.sparse.indices.componentType;
    const int isize = ComponentSize(ict);
    if (ict != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && ict != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        ict != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) {
      return InvalidArgument(name + ": bad sparse index type");
    }
    const uint8_t *ib, *vb;
    SM_RETURN_IF_ERROR(view_range(a.sparse.indices.bufferView, a.sparse.indices.byteOffset, isize, n, isize, &ib));
    SM_RETURN_IF_ERROR(view_range(a.sparse.values.bufferView, a.sparse.values.byteOffset, elem, n, elem, &vb));
    for (size_t i = 0; i < n; ++i) {
      uint32_t idx = 0;
      if (isize == 1) idx = ib[i];
      else if (isize == 2) idx = uint32_t(ib[2 * i] | (ib[2 * i + 1] << 8));
      else std::memcpy(&idx, ib + 4 * i, 4);
      if (idx >= a.count) return InvalidArgument(name + ": sparse index out of range");
      std::memcpy(&out[idx * elem], vb + i * elem, elem);
    }
  }
  return out;
}

}  // namespace

Result<std::vector<uint8_t>> ReadAccessorBytes(const tinygltf::Model& m, int index) {
  if (index < 0 || size_t(index) >= m.accessors.size()) return InvalidArgument("accessor " + std::to_string(index) + " does not exist");
  return ReadAccessorValues(m, m.accessors[index], "accessor " + std::to_string(index));
}

namespace {
double ComponentValue(const uint8_t* p, int ct, bool normalized) {
  switch (ct) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT: {
      float f;
      std::memcpy(&f, p, 4);
      return f;
    }
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      const double v = double(int8_t(*p));
      return normalized ? std::max(v / 127.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return normalized ? *p / 255.0 : double(*p);
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      int16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? std::max(v / 32767.0, -1.0) : double(v);
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      uint16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? v / 65535.0 : double(v);
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
      uint32_t v;
      std::memcpy(&v, p, 4);
      return double(v);
    }
  }
  return 0;
}
}  // namespace

Result<std::vector<float>> ReadAccessorFloats(const tinygltf::Model& m, int index) {
  SM_ASSIGN_OR_RETURN(std::vector<uint8_t> bytes, ReadAccessorBytes(m, index));
  const tinygltf::Accessor& a = m.accessors[index];
  const int csize = ComponentSize(a.componentType);
  std::vector<float> out(bytes.size() / size_t(csize));
  for (size_t i = 0; i < out.size(); ++i) {
    out[i] = float(ComponentValue(&bytes[i * size_t(csize)], a.componentType, a.normalized));
  }
  return out;
}

Result<std::vector<uint32_t>> ReadIndices(const tinygltf::Model& m, int index) {
  SM_ASSIGN_OR_RETURN(std::vector<uint8_t> bytes, ReadAccessorBytes(m, index));
  const tinygltf::Accessor& a = m.accessors[index];
  if (a.type != TINYGLTF_TYPE_SCALAR) return InvalidArgument("indices accessor is not SCALAR");
  const int ct = a.componentType;
  if (ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
      ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) {
    return InvalidArgument("indices accessor is not an unsigned integer type");
  }
  std::vector<uint32_t> out(a.count);
  for (size_t i = 0; i < out.size(); ++i) out[i] = uint32_t(ComponentValue(&bytes[i * ComponentSize(ct)], ct, false));
  return out;
}

void ComputeMinMax(const std::vector<float>& data, int n, std::vector<double>* min, std::vector<double>* max) {
  min->assign(size_t(n), 0.0);
  max->assign(size_t(n), 0.0);
  for (size_t i = 0; i < data.size(); ++i) {
    const int k = int(i % size_t(n));
    if (i < size_t(n) || data[i] < (*min)[k]) (*min)[k] = data[i];
    if (i < size_t(n) || data[i] > (*max)[k]) (*max)[k] = data[i];
  }
}

void ComputeMinMaxBytes(const std::vector<uint8_t>& bytes, int component_type, int n, bool normalized,
                        std::vector<double>* min, std::vector<double>* max) {
  const int csize = ComponentSize(component_type);
  min->assign(size_t(n), 0.0);
  max->assign(size_t(n), 0.0);
  const size_t count = bytes.size() / size_t(csize);
  for (size_t i = 0; i < count; ++i) {
    // min/max hold the stored values (not normalized) per the glTF spec.
    const double v = ComponentValue(&bytes[i * size_t(csize)], component_type, false);
    (void)normalized;
    const int k = int(i % size_t(n));
    if (i < size_t(n) || v < (*min)[k]) (*min)[k] = v;
    if (i < size_t(n) || v > (*max)[k]) (*max)[k] = v;
  }
}

Status Finalize(const tinygltf::Model& in, tinygltf::Model* out, PendingData pending,
                std::vector<std::string>* notes) {
  struct Piece {
    const uint8_t* data;
    size_t size;
    std::vector<uint8_t> owned;
    int byte_stride = 0;
    int target = 0;
    std::string name;
    const PendingData::MeshoptView* meshopt = nullptr;  // data = compressed bytes
  };
  std::vector<Piece> pieces;
  std::map<int, int> kept;  // old view -> new view
  auto keep = [&](int old_view, int* ref) -> Status {
    if (old_view < 0) return Status::Ok();
    if (size_t(old_view) >= in.bufferViews.size()) return InvalidArgument("bufferView " + std::to_string(old_view) + " does not exist");
    auto it = kept.find(old_view);
    if (it == kept.end()) {
      const tinygltf::BufferView& v = in.bufferViews[old_view];
      if (v.buffer < 0 || size_t(v.buffer) >= in.buffers.size()) return InvalidArgument("bufferView " + std::to_string(old_view) + " has no buffer");
      const auto& data = in.buffers[v.buffer].data;
      if (v.byteOffset > data.size() || v.byteLength > data.size() - v.byteOffset) {
        return InvalidArgument("bufferView " + std::to_string(old_view) + " exceeds its buffer");
      }
      Piece p;
      p.data = data.data() + v.byteOffset;
      p.size = v.byteLength;
      p.byte_stride = v.byteStride;
      p.target = v.target;
      p.name = v.name;
      pieces.push_back(std::move(p));
      it = kept.emplace(old_view, int(pieces.size() - 1)).first;
    }
    *ref = it->second;
    return Status::Ok();
  };
  auto add = [&](std::vector<uint8_t> bytes, int target, int stride) {
    Piece p;
    p.owned = std::move(bytes);
    p.data = nullptr;
    p.size = p.owned.size();
    p.target = target;
    p.byte_stride = stride;
    pieces.push_back(std::move(p));
    return int(pieces.size() - 1);
  };

  std::map<int, std::pair<int, size_t>> meshopt_accessors;  // accessor -> (piece, offset)
  for (const PendingData::MeshoptView& mv : pending.meshopt_views) {
    Piece p;
    p.data = mv.compressed.data();
    p.size = mv.compressed.size();
    p.meshopt = &mv;
    pieces.push_back(std::move(p));
    for (const auto& [a, offset] : mv.accessors) meshopt_accessors[a] = {int(pieces.size() - 1), offset};
  }
  // Accessors whose views may not have a byteStride, and the target they get.
  std::map<int, int> unstrided;
  for (const tinygltf::Skin& skin : out->skins) {
    if (skin.inverseBindMatrices >= 0) unstrided[skin.inverseBindMatrices] = 0;
  }
  for (const tinygltf::Animation& anim : out->animations) {
    for (const tinygltf::AnimationSampler& s : anim.samplers) {
      if (s.input >= 0) unstrided[s.input] = 0;
      if (s.output >= 0) unstrided[s.output] = 0;
    }
  }
  for (const tinygltf::Mesh& mesh : out->meshes) {
    for (const tinygltf::Primitive& prim : mesh.primitives) {
      if (prim.indices >= 0) unstrided[prim.indices] = TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER;
    }
  }
  int repacked = 0;
  for (size_t i = 0; i < out->accessors.size(); ++i) {
    tinygltf::Accessor& a = out->accessors[i];
    const auto no_stride = unstrided.find(int(i));
    if (no_stride != unstrided.end() && pending.accessors.count(int(i)) == 0 &&
        meshopt_accessors.count(int(i)) == 0 && !a.sparse.isSparse &&
        a.bufferView >= 0 && size_t(a.bufferView) < in.bufferViews.size() &&
        in.bufferViews[a.bufferView].byteStride > 0) {
      // `a` still names `in`'s views (accessor indices may differ between the models).
      Result<std::vector<uint8_t>> bytes = ReadAccessorValues(in, a, "accessor " + std::to_string(i));
      if (!bytes.ok()) return bytes.status();
      a.bufferView = add(std::move(bytes.value()), no_stride->second, 0);
      a.byteOffset = 0;
      ++repacked;
      continue;
    }
    if (auto m = meshopt_accessors.find(int(i)); m != meshopt_accessors.end()) {
      a.bufferView = m->second.first;
      a.byteOffset = m->second.second;
      a.sparse.isSparse = false;
      continue;
    }
    auto it = pending.accessors.find(int(i));
    if (it != pending.accessors.end()) {
      const int elem = ComponentSize(a.componentType) * ComponentCount(a.type);
      int stride = 0;
      std::vector<uint8_t> bytes = std::move(it->second.bytes);
      if (it->second.target == TINYGLTF_TARGET_ARRAY_BUFFER && elem % 4 != 0) {
        // Vertex attribute elements must start on 4-byte boundaries.
        stride = (elem + 3) & ~3;
        std::vector<uint8_t> padded(a.count * size_t(stride), 0);
        for (size_t e = 0; e < a.count; ++e) std::memcpy(&padded[e * stride], &bytes[e * elem], size_t(elem));
        bytes = std::move(padded);
      }
      a.bufferView = add(std::move(bytes), it->second.target, stride);
      a.byteOffset = 0;
      a.sparse.isSparse = false;
      continue;
    }
    SM_RETURN_IF_ERROR(keep(a.bufferView, &a.bufferView));
    if (a.sparse.isSparse) {
      SM_RETURN_IF_ERROR(keep(a.sparse.indices.bufferView, &a.sparse.indices.bufferView));
      SM_RETURN_IF_ERROR(keep(a.sparse.values.bufferView, &a.sparse.values.bufferView));
    }
  }
  for (tinygltf::Image& img : out->images) SM_RETURN_IF_ERROR(keep(img.bufferView, &img.bufferView));
  for (PendingData::Stream& s : pending.streams) {
    const int view = add(std::move(s.bytes), 0, 0);
    std::vector<std::pair<int, int>> users = {{s.mesh, s.primitive}};
    users.insert(users.end(), s.also.begin(), s.also.end());
    for (const auto& [mesh, primitive] : users) {
      tinygltf::Primitive& prim = out->meshes[mesh].primitives[primitive];
      tinygltf::Value::Object obj = prim.extensions[s.extension].Get<tinygltf::Value::Object>();
      obj["bufferView"] = tinygltf::Value(view);
      prim.extensions[s.extension] = tinygltf::Value(obj);
    }
  }

  // One buffer, 4-byte aligned pieces.
  tinygltf::Buffer buffer;
  size_t total = 0;
  for (const Piece& p : pieces) total = ((total + 3) & ~size_t(3)) + p.size;
  buffer.data.reserve(total);
  out->bufferViews.clear();
  size_t fallback_bytes = 0;
  for (const Piece& p : pieces) {
    while (buffer.data.size() % 4) buffer.data.push_back(0);
    tinygltf::BufferView v;
    v.buffer = 0;
    v.byteOffset = buffer.data.size();
    v.byteLength = p.size;
    v.byteStride = p.byte_stride;
    v.target = p.target;
    v.name = p.name;
    const uint8_t* src = p.data != nullptr ? p.data : p.owned.data();
    if (p.meshopt != nullptr) {
      tinygltf::Value::Object e;
      e["buffer"] = tinygltf::Value(0);
      e["byteOffset"] = tinygltf::Value(int(buffer.data.size()));
      e["byteLength"] = tinygltf::Value(int(p.size));
      e["byteStride"] = tinygltf::Value(p.meshopt->stride);
      e["count"] = tinygltf::Value(int(p.meshopt->count));
      e["mode"] = tinygltf::Value(std::string("ATTRIBUTES"));
      if (p.meshopt->filter != "NONE") e["filter"] = tinygltf::Value(p.meshopt->filter);
      v.extensions["EXT_meshopt_compression"] = tinygltf::Value(e);
      fallback_bytes = (fallback_bytes + 3) & ~size_t(3);
      v.buffer = 1;
      v.byteOffset = fallback_bytes;
      v.byteLength = p.meshopt->bytes.size();
      fallback_bytes += v.byteLength;
    }
    buffer.data.insert(buffer.data.end(), src, src + p.size);
    out->bufferViews.push_back(v);
  }
  out->buffers.clear();
  if (!pieces.empty()) out->buffers.push_back(std::move(buffer));
  if (repacked > 0 && notes != nullptr) {
    notes->push_back(std::to_string(repacked) +
                     " accessors of animation samplers, inverse bind matrices or indices were given views without "
                     "byteStride (glTF 2.0 allows byteStride only for vertex attributes); their values are unchanged");
  }
  if (!pending.meshopt_views.empty()) {
    tinygltf::Buffer fallback;
    tinygltf::Value::Object e;
    e["fallback"] = tinygltf::Value(true);
    fallback.extensions["EXT_meshopt_compression"] = tinygltf::Value(e);
    out->buffers.push_back(std::move(fallback));
    AddExtensionName(&out->extensionsUsed, "EXT_meshopt_compression");
    AddExtensionName(&out->extensionsRequired, "EXT_meshopt_compression");
  }
  return Status::Ok();
}

}  // namespace splinemesh
