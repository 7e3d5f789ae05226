// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
#include "container/stream_format.h"

#include <string>

#include "core/mesh_util.h"

namespace splinemesh {

const char* SectionName(uint8_t id) {
  switch (id) {
    case kSectionHeader: return "header";
    case kSectionConnectivity: return "connectivity";
    case kSectionTopology: return "topology";
    case kSectionGeometryTg: return "geometry_tg";
    case kSectionPatches: return "patches";
    case kSectionControl: return "control";
    case kSectionRefine: return "refine";
    case kSectionAttributes: return "attributes";
    default: return "unknown";
  }
}

int SectionRank(uint8_t id) {
  if (id == kSectionAttributes) return 4;
  return id <= kSectionTopology ? id : id + 1;
}

uint8_t StreamMinor(GeometryMode mode, bool refined, bool local_frames) {
  if (mode == GeometryMode::kTg) return local_frames ? 6 : 0;
  (void)refined;
  return kBsplineStreamMinor;  // bare codestreams; 1.3 refinement and 1.7 splits within
}

const char* GeometryModeName(GeometryMode mode) {
  switch (mode) {
    case GeometryMode::kTg: return "tg";
    case GeometryMode::kBspline: return "bspline";
  }
  return "unknown";
}

void WriteStreamStart(ByteWriter* out, GeometryMode mode, bool refined, bool local_frames) {
  out->PutBytes(kMagic, 4);
  out->PutU8(kStreamVersionMajor);
  out->PutU8(StreamMinor(mode, refined, local_frames));
}

void WriteSection(ByteWriter* out, uint8_t id, const std::vector<uint8_t>& payload) {
  out->PutU8(id);
  out->PutVarint(payload.size());
  out->PutBytes(payload);
}

void WriteHeader(const StreamHeader& h, ByteWriter* out) {
  out->PutU8(uint8_t(h.mode));
  out->PutVarint(h.num_vertices);
  out->PutVarint(h.num_faces);
  out->PutVarint(h.num_welded);
}

Status ReadSections(const uint8_t* data, size_t size, std::vector<Section>* sections, int* minor_out,
                    bool allow_prefix) {
  sections->clear();
  if (data == nullptr && size != 0) return InvalidArgument("null stream");
  ByteReader r(data, size, "stream");
  const uint8_t* magic;
  if (size < kPreambleBytes) {
    return Truncated("stream: " + std::to_string(size) + " bytes is shorter than the 6-byte preamble");
  }
  SM_RETURN_IF_ERROR(r.GetBytes(4, &magic));
  for (int i = 0; i < 4; ++i) {
    if (magic[i] != kMagic[i]) return Corrupt("stream: bad magic, not a splinemesh stream");
  }
  uint8_t major, minor;
  SM_RETURN_IF_ERROR(r.GetU8(&major));
  SM_RETURN_IF_ERROR(r.GetU8(&minor));
  if (major != kStreamVersionMajor || minor > kStreamVersionMinor) {
    return UnsupportedVersion("stream: version " + std::to_string(major) + "." + std::to_string(minor) +
                              " is not supported (this decoder reads " + std::to_string(kStreamVersionMajor) +
                              ".0 to " + std::to_string(kStreamVersionMajor) + "." +
                              std::to_string(kStreamVersionMinor) + ")");
  }
  if (minor_out) *minor_out = minor;
  uint8_t last_id = 0;
  uint8_t final_id = kSectionGeometryTg;  // known once the header is read
  while (r.remaining() > 0) {
    // Bytes after the last section that do not even form a section header
    // and payload are trailing data, not a truncated section.
    const size_t start = r.position();
    uint8_t id = 0;
    uint64_t length = 0;
    Status header = r.GetU8(&id);
    if (header.ok()) header = r.GetVarint(&length);
    if (header.ok() && length > r.remaining() && allow_prefix && final_id == kSectionRefine &&
        ((id == kSectionControl && last_id == kSectionPatches) || (id == kSectionRefine && last_id == kSectionControl))) {
      sections->push_back(Section{id, r.position(), data + r.position(), r.remaining(), true});
      last_id = id;
      break;
    }
    if (header.ok() && length > r.remaining()) {
      header = Truncated(std::string("stream: section ") + SectionName(id) + " declares " + std::to_string(length) +
                         " bytes, " + std::to_string(r.remaining()) + " remain");
    }
    // After the control section of a bspline stream only a refine section
    // (or optional ones) may follow.
    const bool after_control = final_id == kSectionRefine && last_id == kSectionControl;
    const bool refine_next = after_control && r.position() > start && data[start] == kSectionRefine;
    if (!header.ok() && refine_next && allow_prefix) break;  // cut inside the refine section's header
    if (!header.ok()) {
      if (last_id == final_id || (after_control && !refine_next)) {
        return Status(StatusCode::kTrailingData,
                      "stream: " + std::to_string(size - start) + " bytes after the last section");
      }
      return header;
    }
    if ((last_id == final_id || (after_control && id != kSectionRefine)) && !(id & kSectionOptionalFlag)) {
      return Status(StatusCode::kTrailingData,
                    "stream: " + std::to_string(size - start) + " bytes after the last section");
    }
    const size_t offset = r.position();
    const uint8_t* payload;
    SM_RETURN_IF_ERROR(r.GetBytes(size_t(length), &payload));
    if (id & kSectionOptionalFlag) continue;
    if (id > kSectionAttributes) return Corrupt("stream: unknown required section id " + std::to_string(id));
    if (SectionRank(id) <= SectionRank(last_id)) return Corrupt("stream: sections out of order or repeated");
    if (id == kSectionAttributes && minor < 3) {
      return Corrupt("stream: attributes in a version 1." + std::to_string(minor) + " stream");
    }
    if (id != kSectionHeader && id != kSectionAttributes &&
        (final_id == kSectionRefine ? id == kSectionGeometryTg : id > kSectionGeometryTg)) {
      return Corrupt(std::string("stream: section ") + SectionName(id) + " does not belong to mode " +
                     (final_id == kSectionRefine ? "bspline" : "tg"));
    }
    if (id == kSectionRefine && minor < 2) return Corrupt("stream: refinement layers in a version 1." +
                                                          std::to_string(minor) + " stream");
    if (id == kSectionHeader && length > 0) {
      final_id = payload[0] == uint8_t(GeometryMode::kBspline) ? kSectionRefine : kSectionGeometryTg;
    }
    last_id = id;
    sections->push_back(Section{id, offset, payload, size_t(length)});
  }
  std::vector<uint8_t> required = {kSectionHeader, kSectionConnectivity, kSectionTopology};
  if (final_id == kSectionRefine) {
    if (minor < 1) return Corrupt("stream: mode bspline in a version 1.0 stream");
    required.push_back(kSectionPatches);
    required.push_back(kSectionControl);
  }
  for (uint8_t id : required) {
    bool found = false;
    for (const Section& s : *sections) found |= s.id == id;
    if (!found) {
      return r.remaining() == 0 && sections->empty() ? Truncated("stream: no sections")
                                                      : Corrupt(std::string("stream: missing section ") +
                                                                SectionName(id));
    }
  }
  return Status::Ok();
}

const Section* FindSection(const std::vector<Section>& sections, uint8_t id) {
  for (const Section& s : sections) {
    if (s.id == id) return &s;
  }
  return nullptr;
}

Status CheckConsumed(const ByteReader& r, const char* name) {
  if (r.remaining() != 0) {
    return Corrupt(std::string(name) + ": " + std::to_string(r.remaining()) + " bytes left unread");
  }
  return Status::Ok();
}

Status ReadHeader(const Section& s, StreamHeader* h) {
  ByteReader r(s.data, s.size, "header");
  uint8_t mode;
  SM_RETURN_IF_ERROR(r.GetU8(&mode));
  if (mode > uint8_t(GeometryMode::kBspline)) return Unsupported("header: unknown geometry mode " + std::to_string(mode));
  h->mode = GeometryMode(mode);
  uint64_t v, f, w;
  SM_RETURN_IF_ERROR(r.GetCount(kMaxVertices, &v, "vertex count"));
  SM_RETURN_IF_ERROR(r.GetCount(kMaxFaces, &f, "face count"));
  SM_RETURN_IF_ERROR(r.GetVarint(&w));
  if (w > v) return Corrupt("header: more welded vertices than vertices");
  if (r.remaining() != 0) return Corrupt("header: " + std::to_string(r.remaining()) + " unexpected bytes");
  h->num_vertices = uint32_t(v);
  h->num_faces = uint32_t(f);
  h->num_welded = uint32_t(w);
  return Status::Ok();
}

}  // namespace splinemesh
