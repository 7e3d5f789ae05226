// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
#include "resources.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "resource_paths.h"

namespace splinemesh::validator {

namespace {

int Base64Value(char c) {
  if (c >= 'A' && c <= 'Z') return c - 'A';
  if (c >= 'a' && c <= 'z') return c - 'a' + 26;
  if (c >= '0' && c <= '9') return c - '0' + 52;
  if (c == '+') return 62;
  if (c == '/') return 63;
  return -1;
}

bool StartsWith(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

}  // namespace

bool DecodeBase64(const std::string& in, size_t begin, std::vector<uint8_t>* out) {
  out->clear();
  size_t end = in.size();
  int padding = 0;
  while (end > begin && in[end - 1] == '=' && padding < 2) {
    --end;
    ++padding;
  }
  const size_t n = end - begin;
  if (n % 4 == 1 || (padding > 0 && (n + padding) % 4 != 0)) return false;
  out->reserve(n / 4 * 3 + 2);
  uint32_t acc = 0;
  int bits = 0;
  for (size_t i = begin; i < end; ++i) {
    const int v = Base64Value(in[i]);
    if (v < 0) return false;
    acc = (acc << 6) | uint32_t(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out->push_back(uint8_t(acc >> bits));
      acc &= (1u << bits) - 1;
    }
  }
  return true;
}

bool PercentDecode(const std::string& in, std::string* out) { return PercentDecodeUri(in, out); }

bool Resources::BufferViewBytes(uint64_t index, ViewBytes* out) {
  if (index >= CollectionSize(root_, "bufferViews")) return false;  // the caller resolved it
  const Json& view = (*Member(root_, "bufferViews"))[size_t(index)];
  if (!view.is_object()) return false;
  const std::string view_pointer = PointerAppend("/bufferViews", index);
  uint64_t buffer_index = 0, byte_length = 0, byte_offset = 0;
  bool has_offset = false;
  bool ok = true;
  const Json* buffer_ref = Member(view, "buffer");
  const Json* buffer = nullptr;
  if (buffer_ref == nullptr) {
    sink_->Add(IssueCode::kUndefinedProperty, view_pointer, {{"property", "buffer"}});
    ok = false;
  } else {
    buffer = ResolveReference(root_, "buffers", *buffer_ref, PointerAppend(view_pointer, "buffer"), sink_,
                              &buffer_index);
    ok = buffer != nullptr;
  }
  ok &= ReadRequiredUint(view, view_pointer, "byteLength", sink_, &byte_length);
  ok &= ReadOptionalUint(view, view_pointer, "byteOffset", sink_, &has_offset, &byte_offset);
  if (!ok) return false;

  const std::string buffer_pointer = PointerAppend("/buffers", buffer_index);
  uint64_t buffer_length = 0;
  if (!ReadRequiredUint(*buffer, buffer_pointer, "byteLength", sink_, &buffer_length)) return false;
  if (byte_offset > buffer_length || byte_length > buffer_length - byte_offset) {
    sink_->Add(IssueCode::kBufferViewTooLong, view_pointer,
               {{"buffer", std::to_string(buffer_index)}, {"length", std::to_string(buffer_length)}});
    return false;
  }
  const Buffer& b = LoadBuffer(buffer_index, *buffer, buffer_length);
  // A short buffer was reported when loaded; a view past its real end is unusable.
  if (!b.ok || byte_offset > b.size || byte_length > b.size - byte_offset) return false;
  out->data = b.data + byte_offset;
  out->size = size_t(byte_length);
  out->buffer = buffer_index;
  out->offset_in_buffer = byte_offset;
  if (b.file_offset) out->file_offset = *b.file_offset + byte_offset;
  return true;
}

const Resources::Buffer& Resources::LoadBuffer(uint64_t index, const Json& buffer, uint64_t byte_length) {
  auto found = buffers_.find(index);
  if (found != buffers_.end()) return found->second;
  Buffer& b = buffers_[index];
  const std::string pointer = PointerAppend("/buffers", index);
  const Json* uri = Member(buffer, "uri");
  if (uri == nullptr) {
    if (!input_.is_glb || index != 0 || !input_.has_bin) {
      sink_->Add(IssueCode::kBufferMissingGlbData, pointer);
      return b;
    }
    b.data = input_.bin;
    b.size = input_.bin_size;
    b.file_offset = input_.bin_offset;
    if (b.size > byte_length + 3) {
      sink_->Add(IssueCode::kBufferGlbChunkTooBig, pointer, {{"extra", std::to_string(b.size - byte_length)}});
    }
  } else if (!uri->is_string()) {
    sink_->Add(IssueCode::kTypeMismatch, PointerAppend(pointer, "uri"),
               {{"value", ValueForMessage(*uri)}, {"type", "string"}});
    return b;
  } else if (!LoadUri(uri->get<std::string>(), PointerAppend(pointer, "uri"), byte_length, &b)) {
    return b;
  }
  if (b.size < byte_length) {
    sink_->Add(IssueCode::kBufferByteLengthMismatch, pointer,
               {{"actual", std::to_string(b.size)}, {"declared", std::to_string(byte_length)}});
  }
  b.ok = true;
  return b;
}

bool Resources::LoadUri(const std::string& uri, const std::string& pointer, uint64_t byte_length, Buffer* b) {
  const std::string shown = ValueForMessage(Json(uri));  // quoted and cut
  if (StartsWith(uri, "data:")) {
    const size_t comma = uri.find(',');
    if (comma == std::string::npos || comma < 12 || uri.compare(comma - 7, 7, ";base64") != 0) {
      sink_->Add(IssueCode::kInvalidUri, pointer,
                 {{"uri", shown.substr(1, shown.size() - 2)}, {"error", "only base64 data URIs are supported"}});
      return false;
    }
    if (!DecodeBase64(uri, comma + 1, &b->owned)) {
      sink_->Add(IssueCode::kInvalidUri, pointer,
                 {{"uri", shown.substr(1, shown.size() - 2)}, {"error", "invalid base64 data"}});
      return false;
    }
    b->data = b->owned.data();
    b->size = b->owned.size();
    return true;
  }
  if (UriHasScheme(uri) || StartsWith(uri, "/") || StartsWith(uri, "\\")) {
    sink_->Add(IssueCode::kIoError, pointer,
               {{"error", "Non-relative URI " + shown + " is not loaded; the buffer cannot be validated."}});
    return false;
  }
  std::string path;
  if (!PercentDecode(uri, &path) || path.find('\0') != std::string::npos) {
    sink_->Add(IssueCode::kInvalidUri, pointer,
               {{"uri", shown.substr(1, shown.size() - 2)}, {"error", "malformed percent escape"}});
    return false;
  }
  namespace fs = std::filesystem;
  std::string confined;
  if (const Status st = ResolveResourceUri(uri, base_dir_, resource_root_, &confined); !st.ok()) {
    sink_->Add(IssueCode::kIoError, pointer, {{"error", st.message() + "; the buffer is not read."}});
    return false;
  }
  const fs::path full(confined);
  std::error_code ec;
  const bool regular = fs::is_regular_file(full, ec);
  const uint64_t file_size = regular ? uint64_t(fs::file_size(full, ec)) : 0;
  std::ifstream file;
  if (regular && !ec) file.open(full, std::ios::binary);
  if (!regular || ec || !file) {
    sink_->Add(IssueCode::kIoError, pointer,
               {{"error", "Cannot read external buffer " + ValueForMessage(Json(full.string())) + "."}});
    return false;
  }
  // Read no more than the declared length: that bounds memory by the JSON.
  const uint64_t want = std::min(file_size, byte_length);
  b->owned.resize(size_t(want));
  file.read(reinterpret_cast<char*>(b->owned.data()), std::streamsize(want));
  b->owned.resize(size_t(file.gcount()));
  b->data = b->owned.data();
  b->size = b->owned.size();
  return true;
}

}  // namespace splinemesh::validator
