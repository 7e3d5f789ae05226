// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// GLB layout (glTF 2.0 spec, "Binary glTF Layout"), all little-endian:
//   header := u32 magic "glTF" | u32 version (2) | u32 length (whole file)
//   chunk  := u32 chunkLength | u32 chunkType | chunkData[chunkLength]
// The first chunk is JSON (0x4E4F534A); an optional BIN chunk (0x004E4942)
// follows; chunks of other types are skipped.
#include "gltf_input.h"

#include <algorithm>
#include <cstdio>
#include <exception>

namespace splinemesh::validator {

namespace {

constexpr uint32_t kGlbMagic = 0x46546C67;  // "glTF"
constexpr uint32_t kGlbVersion = 2;
constexpr uint32_t kChunkJson = 0x4E4F534A;
constexpr uint32_t kChunkBin = 0x004E4942;
constexpr size_t kHeaderLength = 12;
constexpr size_t kChunkHeaderLength = 8;

uint32_t ReadU32(const uint8_t* p) {
  return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}

std::string Hex32(uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof(buf), "0x%08x", v);
  return buf;
}

}  // namespace

bool LooksLikeGlb(const uint8_t* data, size_t size, const std::string& uri) {
  if (data != nullptr && size >= 4 && ReadU32(data) == kGlbMagic) return true;
  if (uri.size() < 4) return false;
  std::string ext = uri.substr(uri.size() - 4);
  for (char& c : ext) c = char(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
  return ext == ".glb";
}

void ReadGlb(const uint8_t* data, size_t size, IssueSink* sink, GltfInput* in) {
  in->is_glb = true;
  if (data == nullptr || size < kHeaderLength) {
    sink->AddAtOffset(IssueCode::kGlbUnexpectedEndOfHeader, size);
    return;
  }
  const uint32_t magic = ReadU32(data);
  if (magic != kGlbMagic) {
    sink->AddAtOffset(IssueCode::kGlbInvalidMagic, 0, {{"magic", std::to_string(magic)}});
    return;
  }
  const uint32_t version = ReadU32(data + 4);
  if (version != kGlbVersion) {
    sink->AddAtOffset(IssueCode::kGlbInvalidVersion, 4, {{"version", std::to_string(version)}});
    return;
  }
  const uint64_t declared = ReadU32(data + 8);
  if (declared <= kHeaderLength) {
    sink->AddAtOffset(IssueCode::kGlbLengthTooSmall, 8, {{"length", std::to_string(declared)}});
  }

  // Chunks are read up to the end of the actual bytes; the declared length
  // only produces issues.
  size_t pos = kHeaderLength;
  int chunk_number = 0;
  bool has_json = false;
  const uint8_t* json = nullptr;
  size_t json_size = 0;
  uint64_t json_offset = 0;
  bool complete = true;
  while (pos < size) {
    if (size - pos < kChunkHeaderLength) {
      sink->AddAtOffset(IssueCode::kGlbUnexpectedEndOfChunkHeader, size);
      complete = false;
      break;
    }
    const uint64_t length = ReadU32(data + pos);
    const uint32_t type = ReadU32(data + pos + 4);
    const std::string name = Hex32(type);
    if (length & 3) sink->AddAtOffset(IssueCode::kGlbChunkLengthUnaligned, pos, {{"chunk", name}});
    if (pos + kChunkHeaderLength + length > declared) {
      sink->AddAtOffset(IssueCode::kGlbChunkTooBig, pos, {{"chunk", name}, {"length", std::to_string(length)}});
    }
    if (chunk_number == 0 && type != kChunkJson) {
      sink->AddAtOffset(IssueCode::kGlbUnexpectedFirstChunk, pos, {{"chunk", name}});
    }
    const size_t data_offset = pos + kChunkHeaderLength;
    const bool fits = length <= size - data_offset;
    if (type == kChunkJson) {
      if (length == 0) sink->AddAtOffset(IssueCode::kGlbEmptyChunk, pos, {{"chunk", name}});
      if (has_json) {
        sink->AddAtOffset(IssueCode::kGlbDuplicateChunk, pos, {{"chunk", name}});
      } else if (fits) {
        has_json = true;
        json = data + data_offset;
        json_size = size_t(length);
        json_offset = data_offset;
      }
    } else if (type == kChunkBin) {
      if (chunk_number > 1 && !in->has_bin) {
        sink->AddAtOffset(IssueCode::kGlbUnexpectedBinChunk, pos, {{"chunk", name}});
      }
      if (in->has_bin) {
        sink->AddAtOffset(IssueCode::kGlbDuplicateChunk, pos, {{"chunk", name}});
      } else if (fits) {
        if (length == 0) sink->AddAtOffset(IssueCode::kGlbEmptyBinChunk, pos);
        in->has_bin = true;
        in->bin = data + data_offset;
        in->bin_size = size_t(length);
        in->bin_offset = data_offset;
      }
    } else {
      sink->AddAtOffset(IssueCode::kGlbUnknownChunkType, pos, {{"chunk", name}});
    }
    ++chunk_number;
    if (!fits) {
      sink->AddAtOffset(IssueCode::kGlbUnexpectedEndOfChunkData, size);
      complete = false;
      break;
    }
    pos = data_offset + size_t(length);
  }
  if (chunk_number == 0 && complete) sink->AddAtOffset(IssueCode::kGlbUnexpectedEndOfChunkHeader, size);
  if (complete && declared != size) {
    sink->AddAtOffset(IssueCode::kGlbLengthMismatch, size,
                      {{"declared", std::to_string(declared)}, {"actual", std::to_string(size)}});
  }
  if (has_json) ReadJson(json, json_size, json_offset, sink, in);
}

void ReadJson(const uint8_t* data, size_t size, uint64_t file_offset, IssueSink* sink, GltfInput* in) {
  static const uint8_t kEmpty[1] = {0};
  if (data == nullptr) data = kEmpty;
  try {
    in->root = Json::parse(data, data + size, /*cb=*/nullptr, /*allow_exceptions=*/true, /*ignore_comments=*/false);
    in->has_json = true;
  } catch (const Json::parse_error& e) {
    // e.byte counts from 1 and may point one past the end.
    const uint64_t at = e.byte == 0 ? 0 : std::min<uint64_t>(e.byte - 1, size);
    sink->AddAtOffset(IssueCode::kInvalidJson, file_offset + at, {{"error", e.what()}});
  } catch (const std::exception& e) {  // number overflow (out_of_range), out of memory
    sink->AddAtOffset(IssueCode::kInvalidJson, file_offset, {{"error", e.what()}});
  }
}

}  // namespace splinemesh::validator
