// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
#include "mesh_io.h"

#include <array>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <tuple>
#include <unordered_map>

namespace splinemesh {

namespace {

constexpr uint64_t kMaxElements = 1ull << 28;

// ---------------------------------------------------------------- text lexing

class Lexer {
 public:
  explicit Lexer(const std::string& s) : p_(s.data()), end_(s.data() + s.size()) {}
  bool AtEnd() const { return p_ >= end_; }
  int line() const { return line_; }
  // Skips spaces and tabs (not newlines).
  void SkipBlanks() {
    while (p_ < end_ && (*p_ == ' ' || *p_ == '\t' || *p_ == '\r')) ++p_;
  }
  bool AtEol() {
    SkipBlanks();
    return p_ >= end_ || *p_ == '\n' || *p_ == '#';
  }
  void NextLine() {
    while (p_ < end_ && *p_ != '\n') ++p_;
    if (p_ < end_) ++p_;
    ++line_;
  }
  // A whitespace-delimited token on the current line.
  std::string_view Token() {
    SkipBlanks();
    const char* s = p_;
    while (p_ < end_ && *p_ != ' ' && *p_ != '\t' && *p_ != '\r' && *p_ != '\n') ++p_;
    return std::string_view(s, size_t(p_ - s));
  }
  bool Float(float* v) {
    std::string_view t = Token();
    if (t.empty()) return false;
    const char* b = t.data();
    if (*b == '+') ++b;
    auto r = std::from_chars(b, t.data() + t.size(), *v);
    return r.ec == std::errc() && r.ptr == t.data() + t.size();
  }

 private:
  const char* p_;
  const char* end_;
  int line_ = 1;
};

bool ParseInt(std::string_view t, int64_t* v) {
  if (t.empty()) return false;
  const char* b = t.data();
  if (*b == '+') ++b;
  auto r = std::from_chars(b, t.data() + t.size(), *v);
  return r.ec == std::errc() && r.ptr == t.data() + t.size();
}

Status ParseError(const char* format, int line, const std::string& what) {
  return InvalidArgument(std::string(format) + " line " + std::to_string(line) + ": " + what);
}

}  // namespace

// ------------------------------------------------------------------------ OBJ

Result<MeshData> ReadObj(const std::string& text) {
  std::vector<float> v, vt, vn, vc;  // vc: per-v colour (x y z r g b)
  bool any_color = false;
  struct Corner {
    int64_t v, t, n;
  };
  std::vector<Corner> corners;     // triangulated, 3 per face
  bool uses_t = false, uses_n = false;
  int lines_skipped = 0, points_skipped = 0, materials = 0;
  Lexer lx(text);
  std::vector<Corner> poly;
  while (!lx.AtEnd()) {
    if (lx.AtEol()) {
      lx.NextLine();
      continue;
    }
    const std::string_view key = lx.Token();
    if (key == "v") {
      float x, y, z;
      if (!lx.Float(&x) || !lx.Float(&y) || !lx.Float(&z)) return ParseError("OBJ", lx.line(), "bad vertex");
      v.insert(v.end(), {x, y, z});
      float c[3];
      if (!lx.AtEol()) {
        // "v x y z w" or "v x y z r g b": colours need all three.
        int n = 0;
        while (n < 3 && !lx.AtEol() && lx.Float(&c[n])) ++n;
        if (n == 3) {
          vc.resize(v.size() - 3, 1.0f);
          vc.insert(vc.end(), {c[0], c[1], c[2]});
          any_color = true;
        }
      }
      if (any_color) vc.resize(v.size(), 1.0f);
    } else if (key == "vt") {
      float a, b = 0;
      if (!lx.Float(&a)) return ParseError("OBJ", lx.line(), "bad texture coordinate");
      if (!lx.AtEol() && !lx.Float(&b)) return ParseError("OBJ", lx.line(), "bad texture coordinate");
      vt.insert(vt.end(), {a, b});
    } else if (key == "vn") {
      float x, y, z;
      if (!lx.Float(&x) || !lx.Float(&y) || !lx.Float(&z)) return ParseError("OBJ", lx.line(), "bad normal");
      vn.insert(vn.end(), {x, y, z});
    } else if (key == "f") {
      poly.clear();
      while (!lx.AtEol()) {
        std::string_view t = lx.Token();
        Corner c{0, 0, 0};
        int64_t* fields[3] = {&c.v, &c.t, &c.n};
        size_t start = 0;
        for (int k = 0; k < 3 && start <= t.size(); ++k) {
          size_t slash = t.find('/', start);
          std::string_view part = t.substr(start, slash == std::string_view::npos ? t.npos : slash - start);
          if (!part.empty() && !ParseInt(part, fields[k])) return ParseError("OBJ", lx.line(), "bad face index");
          if (k == 0 && part.empty()) return ParseError("OBJ", lx.line(), "face corner without a vertex");
          if (slash == std::string_view::npos) break;
          start = slash + 1;
        }
        // Resolve relative (negative) indices to 1-based absolute ones.
        auto resolve = [](int64_t i, size_t count) { return i < 0 ? int64_t(count) + i + 1 : i; };
        c.v = resolve(c.v, v.size() / 3);
        c.t = c.t == 0 ? 0 : resolve(c.t, vt.size() / 2);
        c.n = c.n == 0 ? 0 : resolve(c.n, vn.size() / 3);
        if (c.v < 1 || c.v > int64_t(v.size() / 3)) return ParseError("OBJ", lx.line(), "vertex index out of range");
        if (c.t < 0 || c.t > int64_t(vt.size() / 2)) return ParseError("OBJ", lx.line(), "texcoord index out of range");
        if (c.n < 0 || c.n > int64_t(vn.size() / 3)) return ParseError("OBJ", lx.line(), "normal index out of range");
        uses_t |= c.t != 0;
        uses_n |= c.n != 0;
        poly.push_back(c);
      }
      if (poly.size() < 3) return ParseError("OBJ", lx.line(), "face with fewer than 3 corners");
      for (size_t k = 1; k + 1 < poly.size(); ++k) {
        corners.push_back(poly[0]);
        corners.push_back(poly[k]);
        corners.push_back(poly[k + 1]);
      }
      if (corners.size() > 3 * kMaxElements) return InvalidArgument("OBJ: too many faces");
    } else if (key == "l") {
      ++lines_skipped;
    } else if (key == "p") {
      ++points_skipped;
    } else if (key == "usemtl") {
      ++materials;
    }
    // o, g, s, mtllib and unknown keywords: ignored.
    lx.NextLine();
  }

  MeshData mesh;
  const size_t nv = v.size() / 3;
  if (!uses_t && !uses_n) {
    // Vertices are the v lines, unreferenced ones included.
    mesh.positions = std::move(v);
    if (any_color) {
      for (size_t i = 0; i < nv; ++i) mesh.colors.insert(mesh.colors.end(), {vc[3 * i], vc[3 * i + 1], vc[3 * i + 2], 1.0f});
    }
    mesh.indices.reserve(corners.size());
    for (const Corner& c : corners) mesh.indices.push_back(uint32_t(c.v - 1));
  } else {
    // One vertex per distinct (v, vt, vn); unreferenced v lines follow.
    std::map<std::tuple<int64_t, int64_t, int64_t>, uint32_t> ids;
    std::vector<bool> referenced(nv, false);
    auto add = [&](int64_t pv, int64_t pt, int64_t pn) {
      const size_t i = size_t(pv - 1);
      mesh.positions.insert(mesh.positions.end(), {v[3 * i], v[3 * i + 1], v[3 * i + 2]});
      if (any_color) mesh.colors.insert(mesh.colors.end(), {vc[3 * i], vc[3 * i + 1], vc[3 * i + 2], 1.0f});
      if (uses_t) {
        if (pt > 0) {
          mesh.texcoords.insert(mesh.texcoords.end(), {vt[2 * (pt - 1)], 1.0f - vt[2 * (pt - 1) + 1]});
        } else {
          mesh.texcoords.insert(mesh.texcoords.end(), {0.0f, 0.0f});
        }
      }
      if (uses_n) {
        if (pn > 0) {
          mesh.normals.insert(mesh.normals.end(), {vn[3 * (pn - 1)], vn[3 * (pn - 1) + 1], vn[3 * (pn - 1) + 2]});
        } else {
          mesh.normals.insert(mesh.normals.end(), {0.0f, 0.0f, 0.0f});
        }
      }
    };
    for (const Corner& c : corners) {
      auto [it, inserted] = ids.emplace(std::make_tuple(c.v, c.t, c.n), uint32_t(ids.size()));
      if (inserted) add(c.v, c.t, c.n);
      referenced[size_t(c.v - 1)] = true;
      mesh.indices.push_back(it->second);
    }
    size_t unreferenced = 0;
    for (size_t i = 0; i < nv; ++i) {
      if (referenced[i]) continue;
      add(int64_t(i + 1), 0, 0);
      ++unreferenced;
    }
    if (unreferenced > 0) {
      mesh.notes.push_back(std::to_string(unreferenced) +
                           " vertices no face uses were kept with zero normal / texture coordinate");
    }
    bool missing_t = false, missing_n = false;
    for (const Corner& c : corners) {
      missing_t |= uses_t && c.t == 0;
      missing_n |= uses_n && c.n == 0;
    }
    if (missing_t) mesh.notes.push_back("some face corners had no texture coordinate; they were given (0, 0)");
    if (missing_n) mesh.notes.push_back("some face corners had no normal; they were given (0, 0, 0)");
  }
  if (lines_skipped) mesh.notes.push_back(std::to_string(lines_skipped) + " line elements (l) were dropped");
  if (points_skipped) mesh.notes.push_back(std::to_string(points_skipped) + " point elements (p) were dropped");
  if (materials) mesh.notes.push_back("OBJ materials (usemtl / mtllib) are not converted");
  return mesh;
}

std::string WriteObj(const MeshData& m) {
  std::ostringstream o;
  o.precision(9);
  o << "# written by splinemesh\n";
  const uint32_t n = m.num_vertices();
  const bool t = m.texcoords.size() == size_t(n) * 2, nn = m.normals.size() == size_t(n) * 3;
  const bool c = m.colors.size() == size_t(n) * 4;
  for (uint32_t i = 0; i < n; ++i) {
    o << "v " << m.positions[3 * i] << ' ' << m.positions[3 * i + 1] << ' ' << m.positions[3 * i + 2];
    if (c) o << ' ' << m.colors[4 * i] << ' ' << m.colors[4 * i + 1] << ' ' << m.colors[4 * i + 2];
    o << '\n';
  }
  if (t) {
    for (uint32_t i = 0; i < n; ++i) o << "vt " << m.texcoords[2 * i] << ' ' << 1.0f - m.texcoords[2 * i + 1] << '\n';
  }
  if (nn) {
    for (uint32_t i = 0; i < n; ++i) {
      o << "vn " << m.normals[3 * i] << ' ' << m.normals[3 * i + 1] << ' ' << m.normals[3 * i + 2] << '\n';
    }
  }
  for (uint32_t f = 0; f < m.num_faces(); ++f) {
    o << 'f';
    for (int k = 0; k < 3; ++k) {
      const uint32_t i = m.indices[3 * f + k] + 1;
      o << ' ' << i;
      if (t && nn) o << '/' << i << '/' << i;
      else if (t) o << '/' << i;
      else if (nn) o << "//" << i;
    }
    o << '\n';
  }
  return o.str();
}

// ------------------------------------------------------------------------ PLY

namespace {

enum class PlyType { kI8, kU8, kI16, kU16, kI32, kU32, kF32, kF64, kInvalid };

PlyType ParsePlyType(std::string_view s) {
  if (s == "char" || s == "int8") return PlyType::kI8;
  if (s == "uchar" || s == "uint8") return PlyType::kU8;
  if (s == "short" || s == "int16") return PlyType::kI16;
  if (s == "ushort" || s == "uint16") return PlyType::kU16;
  if (s == "int" || s == "int32") return PlyType::kI32;
  if (s == "uint" || s == "uint32") return PlyType::kU32;
  if (s == "float" || s == "float32") return PlyType::kF32;
  if (s == "double" || s == "float64") return PlyType::kF64;
  return PlyType::kInvalid;
}

int PlyTypeSize(PlyType t) {
  switch (t) {
    case PlyType::kI8: case PlyType::kU8: return 1;
    case PlyType::kI16: case PlyType::kU16: return 2;
    case PlyType::kI32: case PlyType::kU32: case PlyType::kF32: return 4;
    case PlyType::kF64: return 8;
    default: return 0;
  }
}

struct PlyProperty {
  std::string name;
  PlyType type;
  bool is_list = false;
  PlyType count_type = PlyType::kInvalid;
};
struct PlyElement {
  std::string name;
  uint64_t count;
  std::vector<PlyProperty> props;
};

// Reads scalar values from the body in any of the three encodings.
class PlyReader {
 public:
  PlyReader(const std::string& bytes, size_t pos, int format) : b_(bytes), pos_(pos), format_(format) {}
  // format: 0 ascii, 1 binary little endian, 2 binary big endian
  bool Read(PlyType t, double* out) {
    if (format_ == 0) {
      while (pos_ < b_.size() && std::isspace(static_cast<unsigned char>(b_[pos_]))) ++pos_;
      size_t s = pos_;
      while (pos_ < b_.size() && !std::isspace(static_cast<unsigned char>(b_[pos_]))) ++pos_;
      if (s == pos_) return false;
      auto r = std::from_chars(b_.data() + s, b_.data() + pos_, *out);
      return r.ec == std::errc() && r.ptr == b_.data() + pos_;
    }
    const int n = PlyTypeSize(t);
    if (n == 0 || pos_ + size_t(n) > b_.size()) return false;
    unsigned char raw[8];
    std::memcpy(raw, b_.data() + pos_, size_t(n));
    pos_ += size_t(n);
    if (format_ == 2) std::reverse(raw, raw + n);
    switch (t) {
      case PlyType::kI8: *out = double(int8_t(raw[0])); break;
      case PlyType::kU8: *out = double(raw[0]); break;
      case PlyType::kI16: { int16_t x; std::memcpy(&x, raw, 2); *out = x; break; }
      case PlyType::kU16: { uint16_t x; std::memcpy(&x, raw, 2); *out = x; break; }
      case PlyType::kI32: { int32_t x; std::memcpy(&x, raw, 4); *out = x; break; }
      case PlyType::kU32: { uint32_t x; std::memcpy(&x, raw, 4); *out = x; break; }
      case PlyType::kF32: { float x; std::memcpy(&x, raw, 4); *out = x; break; }
      case PlyType::kF64: { double x; std::memcpy(&x, raw, 8); *out = x; break; }
      default: return false;
    }
    return true;
  }
  size_t remaining() const { return b_.size() - pos_; }

 private:
  const std::string& b_;
  size_t pos_;
  int format_;
};

}  // namespace

Result<MeshData> ReadPly(const std::string& bytes) {
  if (bytes.compare(0, 3, "ply") != 0) return InvalidArgument("PLY: missing 'ply' magic");
  const size_t header_end = bytes.find("end_header");
  if (header_end == std::string::npos) return InvalidArgument("PLY: no end_header");
  size_t body = bytes.find('\n', header_end);
  if (body == std::string::npos) return InvalidArgument("PLY: header not terminated");
  ++body;
  std::istringstream header(bytes.substr(0, header_end));
  std::string line;
  int format = -1;
  std::vector<PlyElement> elements;
  while (std::getline(header, line)) {
    std::istringstream ls(line);
    std::string word;
    ls >> word;
    if (word == "format") {
      std::string f;
      ls >> f;
      if (f == "ascii") format = 0;
      else if (f == "binary_little_endian") format = 1;
      else if (f == "binary_big_endian") format = 2;
      else return InvalidArgument("PLY: unknown format " + f);
    } else if (word == "element") {
      PlyElement e;
      ls >> e.name >> e.count;
      if (!ls || e.count > kMaxElements) return InvalidArgument("PLY: bad element count");
      elements.push_back(e);
    } else if (word == "property") {
      if (elements.empty()) return InvalidArgument("PLY: property before element");
      PlyProperty p;
      std::string t;
      ls >> t;
      if (t == "list") {
        std::string ct, it;
        ls >> ct >> it >> p.name;
        p.is_list = true;
        p.count_type = ParsePlyType(ct);
        p.type = ParsePlyType(it);
        if (p.count_type == PlyType::kInvalid) return InvalidArgument("PLY: bad list count type " + ct);
      } else {
        p.type = ParsePlyType(t);
        ls >> p.name;
      }
      if (p.type == PlyType::kInvalid) return InvalidArgument("PLY: bad property type in '" + line + "'");
      elements.back().props.push_back(p);
    }
  }
  if (format < 0) return InvalidArgument("PLY: no format line");

  MeshData mesh;
  PlyReader r(bytes, body, format);
  for (const PlyElement& e : elements) {
    const bool is_vertex = e.name == "vertex", is_face = e.name == "face";
    int ix = -1, iy = -1, iz = -1, inx = -1, iny = -1, inz = -1, iu = -1, iv = -1, ir = -1, ig = -1, ib = -1, ia = -1;
    int ilist = -1;
    for (size_t k = 0; k < e.props.size(); ++k) {
      const std::string& n = e.props[k].name;
      const int i = int(k);
      if (n == "x") ix = i;
      else if (n == "y") iy = i;
      else if (n == "z") iz = i;
      else if (n == "nx") inx = i;
      else if (n == "ny") iny = i;
      else if (n == "nz") inz = i;
      else if (n == "u" || n == "s" || n == "texture_u" || n == "texture_s") iu = i;
      else if (n == "v" || n == "t" || n == "texture_v" || n == "texture_t") iv = i;
      else if (n == "red" || n == "r") ir = i;
      else if (n == "green" || n == "g") ig = i;
      else if (n == "blue" || n == "b") ib = i;
      else if (n == "alpha" || n == "a") ia = i;
      if (e.props[k].is_list && (n == "vertex_indices" || n == "vertex_index")) ilist = i;
    }
    if (is_vertex && (ix < 0 || iy < 0 || iz < 0)) return InvalidArgument("PLY: vertex element lacks x, y or z");
    const bool normals = is_vertex && inx >= 0 && iny >= 0 && inz >= 0;
    const bool uvs = is_vertex && iu >= 0 && iv >= 0;
    const bool colors = is_vertex && ir >= 0 && ig >= 0 && ib >= 0;
    if (is_vertex) {
      // Sanity: the body must hold at least one byte (or char) per property.
      if (e.count * e.props.size() > r.remaining()) return InvalidArgument("PLY: file too short for its vertex count");
      mesh.positions.reserve(size_t(e.count) * 3);
    }
    std::vector<double> vals(e.props.size());
    std::vector<double> list;
    for (uint64_t i = 0; i < e.count; ++i) {
      list.clear();
      for (size_t k = 0; k < e.props.size(); ++k) {
        const PlyProperty& p = e.props[k];
        if (!p.is_list) {
          if (!r.Read(p.type, &vals[k])) return InvalidArgument("PLY: truncated " + e.name + " data");
          continue;
        }
        double count;
        // NaN fails every comparison: test for the good range, not the bad.
        if (!r.Read(p.count_type, &count) || !(count >= 0 && count <= 1e6) || count != std::floor(count)) {
          return InvalidArgument("PLY: bad list length in " + e.name);
        }
        for (int j = 0; j < int(count); ++j) {
          double x;
          if (!r.Read(p.type, &x)) return InvalidArgument("PLY: truncated " + e.name + " list");
          if (int(k) == ilist) list.push_back(x);
        }
      }
      if (is_vertex) {
        mesh.positions.insert(mesh.positions.end(), {float(vals[ix]), float(vals[iy]), float(vals[iz])});
        if (normals) mesh.normals.insert(mesh.normals.end(), {float(vals[inx]), float(vals[iny]), float(vals[inz])});
        if (uvs) mesh.texcoords.insert(mesh.texcoords.end(), {float(vals[iu]), 1.0f - float(vals[iv])});
        if (colors) {
          const bool bytes_color = e.props[ir].type == PlyType::kU8;
          const float s = bytes_color ? 1.0f / 255.0f : 1.0f;
          mesh.colors.insert(mesh.colors.end(), {float(vals[ir]) * s, float(vals[ig]) * s, float(vals[ib]) * s,
                                                 ia >= 0 ? float(vals[ia]) * s : 1.0f});
        }
      } else if (is_face && ilist >= 0) {
        if (list.size() < 3) return InvalidArgument("PLY: face with fewer than 3 vertices");
        for (double x : list) {
          if (!(x >= 0 && x < double(mesh.num_vertices())) || x != std::floor(x)) {
            return InvalidArgument("PLY: face index out of range or not an integer");
          }
        }
        for (size_t k = 1; k + 1 < list.size(); ++k) {
          mesh.indices.insert(mesh.indices.end(), {uint32_t(list[0]), uint32_t(list[k]), uint32_t(list[k + 1])});
        }
      }
    }
    if (!is_vertex && !is_face && e.count > 0) {
      mesh.notes.push_back("PLY element '" + e.name + "' was dropped");
    }
  }
  return mesh;
}

std::string WritePly(const MeshData& m) {
  const uint32_t n = m.num_vertices();
  const bool t = m.texcoords.size() == size_t(n) * 2, nn = m.normals.size() == size_t(n) * 3;
  const bool c = m.colors.size() == size_t(n) * 4;
  std::ostringstream h;
  h << "ply\nformat binary_little_endian 1.0\ncomment written by splinemesh\n";
  h << "element vertex " << n << "\nproperty float x\nproperty float y\nproperty float z\n";
  if (nn) h << "property float nx\nproperty float ny\nproperty float nz\n";
  if (t) h << "property float s\nproperty float t\n";
  if (c) h << "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty uchar alpha\n";
  h << "element face " << m.num_faces() << "\nproperty list uchar uint vertex_indices\nend_header\n";
  std::string out = h.str();
  auto put = [&](const void* p, size_t size) { out.append(static_cast<const char*>(p), size); };
  for (uint32_t i = 0; i < n; ++i) {
    put(&m.positions[3 * i], 12);
    if (nn) put(&m.normals[3 * i], 12);
    if (t) {
      const float st[2] = {m.texcoords[2 * i], 1.0f - m.texcoords[2 * i + 1]};
      put(st, 8);
    }
    if (c) {
      for (int k = 0; k < 4; ++k) {
        const uint8_t b = uint8_t(std::lround(std::clamp(m.colors[4 * i + k], 0.0f, 1.0f) * 255.0f));
        put(&b, 1);
      }
    }
  }
  for (uint32_t f = 0; f < m.num_faces(); ++f) {
    const uint8_t three = 3;
    put(&three, 1);
    put(&m.indices[3 * f], 12);
  }
  return out;
}

// ------------------------------------------------------------------------ STL

Result<MeshData> ReadStl(const std::string& bytes) {
  MeshData mesh;
  std::unordered_map<std::string, uint32_t> ids;  // exact position bits -> vertex
  auto vertex = [&](const float p[3]) {
    std::string key(reinterpret_cast<const char*>(p), 12);
    auto [it, inserted] = ids.emplace(key, uint32_t(ids.size()));
    if (inserted) mesh.positions.insert(mesh.positions.end(), p, p + 3);
    return it->second;
  };
  bool binary = false;
  if (bytes.size() >= 84) {
    uint32_t n;
    std::memcpy(&n, bytes.data() + 80, 4);
    binary = uint64_t(n) * 50 + 84 == bytes.size();
  }
  if (binary) {
    uint32_t n;
    std::memcpy(&n, bytes.data() + 80, 4);
    for (uint32_t f = 0; f < n; ++f) {
      const char* rec = bytes.data() + 84 + size_t(f) * 50;
      for (int k = 0; k < 3; ++k) {
        float p[3];
        std::memcpy(p, rec + 12 + 12 * k, 12);
        mesh.indices.push_back(vertex(p));
      }
    }
  } else {
    if (bytes.compare(0, 5, "solid") != 0) return InvalidArgument("STL: neither binary nor ASCII ('solid')");
    Lexer lx(bytes);
    float p[3];
    int in_facet = 0;
    while (!lx.AtEnd()) {
      if (lx.AtEol()) {
        lx.NextLine();
        continue;
      }
      std::string_view key = lx.Token();
      if (key == "vertex") {
        if (!lx.Float(&p[0]) || !lx.Float(&p[1]) || !lx.Float(&p[2])) {
          return ParseError("STL", lx.line(), "bad vertex");
        }
        mesh.indices.push_back(vertex(p));
        ++in_facet;
      } else if (key == "endfacet") {
        if (in_facet != 3) return ParseError("STL", lx.line(), "facet without exactly 3 vertices");
        in_facet = 0;
      }
      lx.NextLine();
    }
    if (mesh.indices.size() % 3 != 0) return InvalidArgument("STL: incomplete facet");
  }
  if (mesh.num_faces() > 0) mesh.notes.push_back("STL facet normals are not kept (they follow from the faces)");
  return mesh;
}

// --------------------------------------------------------------------- files

std::string LowercaseExtension(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  const size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string e = path.substr(dot);
  for (char& c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

Result<std::string> ReadFileBytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return IoError("cannot open " + path);
  std::ostringstream ss;
  ss << f.rdbuf();
  if (f.bad()) return IoError("cannot read " + path);
  return ss.str();
}

Status WriteFileBytes(const std::string& path, const std::string& bytes) {
  std::ofstream f(path, std::ios::binary);
  if (!f) return IoError("cannot create " + path);
  f.write(bytes.data(), std::streamsize(bytes.size()));
  if (!f) return IoError("cannot write " + path);
  return Status::Ok();
}

Result<MeshData> ReadMeshFile(const std::string& path) {
  SM_ASSIGN_OR_RETURN(std::string bytes, ReadFileBytes(path));
  const std::string ext = LowercaseExtension(path);
  if (ext == ".obj") return ReadObj(bytes);
  if (ext == ".ply") return ReadPly(bytes);
  if (ext == ".stl") return ReadStl(bytes);
  return InvalidArgument("unknown mesh file extension '" + ext + "' (expected .obj, .ply or .stl)");
}

Status WriteMeshFile(const std::string& path, const MeshData& mesh) {
  const std::string ext = LowercaseExtension(path);
  if (ext == ".obj") return WriteFileBytes(path, WriteObj(mesh));
  if (ext == ".ply") return WriteFileBytes(path, WritePly(mesh));
  return InvalidArgument("cannot write mesh file extension '" + ext + "' (expected .obj or .ply)");
}

Mesh WeldedMesh(const MeshData& in) {
  std::map<std::array<float, 3>, uint32_t> ids;
  Mesh m;
  std::vector<uint32_t> remap(in.num_vertices(), UINT32_MAX);
  for (uint32_t i : in.indices) {
    if (i >= in.num_vertices()) continue;  // readers never produce these
    if (remap[i] == UINT32_MAX) {
      const std::array<float, 3> p = {in.positions[3 * size_t(i)], in.positions[3 * size_t(i) + 1],
                                      in.positions[3 * size_t(i) + 2]};
      auto [it, inserted] = ids.emplace(p, m.num_vertices());
      if (inserted) m.positions.insert(m.positions.end(), p.begin(), p.end());
      remap[i] = it->second;
    }
  }
  for (size_t f = 0; f + 2 < in.indices.size(); f += 3) {
    if (in.indices[f] >= in.num_vertices() || in.indices[f + 1] >= in.num_vertices() ||
        in.indices[f + 2] >= in.num_vertices()) {
      continue;
    }
    for (int k = 0; k < 3; ++k) m.indices.push_back(remap[in.indices[f + k]]);
  }
  return m;
}

}  // namespace splinemesh
