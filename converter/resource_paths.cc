// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
#include "resource_paths.h"

#include <algorithm>
#include <filesystem>
#include <system_error>

namespace splinemesh {
namespace {

namespace fs = std::filesystem;

int HexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// The absolute path with every symbolic link of its existing part followed
// and every `.` and `..` resolved.
fs::path Resolved(const fs::path& p) {
  std::error_code ec;
  fs::path abs = fs::absolute(p, ec);
  if (ec) abs = p;
  fs::path r = fs::weakly_canonical(abs, ec);
  return ec ? abs.lexically_normal() : r;
}

bool Inside(const fs::path& path, const fs::path& root) {
  const fs::path p = Resolved(path), r = Resolved(root);
  auto pi = p.begin();
  for (auto ri = r.begin(); ri != r.end(); ++ri, ++pi) {
    if (ri->empty()) continue;  // a trailing separator
    if (pi == p.end() || *pi != *ri) return false;
  }
  return true;
}

std::string Quoted(const std::string& uri) {
  std::string s = uri.size() > 200 ? uri.substr(0, 200) + "..." : uri;
  return "'" + s + "'";
}

}  // namespace

bool UriHasScheme(const std::string& uri) {
  for (size_t i = 0; i < uri.size(); ++i) {
    const char c = uri[i];
    const bool alpha = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z');
    if (c == ':') return i > 0;
    if (!alpha && (i == 0 || !((c >= '0' && c <= '9') || c == '+' || c == '-' || c == '.'))) return false;
  }
  return false;
}

bool PercentDecodeUri(const std::string& in, std::string* out) {
  out->clear();
  for (size_t i = 0; i < in.size(); ++i) {
    if (in[i] != '%') {
      *out += in[i];
      continue;
    }
    if (i + 2 >= in.size()) return false;
    const int hi = HexValue(in[i + 1]), lo = HexValue(in[i + 2]);
    if (hi < 0 || lo < 0) return false;
    *out += char(hi * 16 + lo);
    i += 2;
  }
  return true;
}

Status ResolveResourceUri(const std::string& uri, const std::string& base_dir, const std::string& root,
                          std::string* path) {
  if (UriHasScheme(uri)) {
    return InvalidArgument("URI " + Quoted(uri) + " has a scheme (" + uri.substr(0, uri.find(':') + 1) +
                           "); only relative paths inside the resource root are read");
  }
  std::string decoded;
  if (!PercentDecodeUri(uri, &decoded) || decoded.find('\0') != std::string::npos) {
    return InvalidArgument("URI " + Quoted(uri) + " has a malformed percent escape");
  }
  if (decoded.empty()) return InvalidArgument("an empty URI names no file");
  if (decoded[0] == '/' || decoded[0] == '\\') {
    return InvalidArgument("URI " + Quoted(uri) + " is an absolute path; only relative paths inside the resource "
                           "root are read");
  }
  const fs::path base = base_dir.empty() ? fs::path(".") : fs::path(base_dir);
  const fs::path full = base / decoded;
  const fs::path limit = root.empty() ? base : fs::path(root);
  if (!Inside(full, limit)) {
    return InvalidArgument("URI " + Quoted(uri) + " leads outside the resource root '" + Resolved(limit).string() +
                           "' (--resource-root DIR widens it)");
  }
  *path = full.string();
  return Status::Ok();
}

bool InsideResourceRoot(const std::string& path, const std::string& root) {
  return Inside(fs::path(path), root.empty() ? fs::path(".") : fs::path(root));
}

}  // namespace splinemesh
