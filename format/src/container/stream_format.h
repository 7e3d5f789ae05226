// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// The stream container, in one place: magic, version, section ids and the
// parsed header. See spec/README.md, "Bitstream".
//
//   stream  := magic "SPLM" | u8 major | u8 minor | section*
//   section := u8 id | varint length | payload[length]
//
// Sections appear once each, in the order of SectionRank. An id with bit 0x80 set marks an
// optional section a decoder may skip; any other unknown id is an error.
#ifndef SPLINEMESH_CONTAINER_STREAM_FORMAT_H_
#define SPLINEMESH_CONTAINER_STREAM_FORMAT_H_

#include <cstdint>
#include <vector>

#include "container/byte_io.h"
#include "splinemesh/splinemesh.h"

namespace splinemesh {

constexpr uint8_t kMagic[4] = {'S', 'P', 'L', 'M'};
constexpr size_t kPreambleBytes = 6;  // magic, major, minor

// A section's bytes with its framing (id, varint length).
inline size_t SectionBytes(size_t payload) { return 1 + VarintSize(payload) + payload; }
// The framing of a section shorter than 2^35 bytes is at most this.
constexpr size_t kMaxSectionFramingBytes = 1 + kMaxVarint32Bytes;

enum SectionId : uint8_t {
  kSectionHeader = 1,
  kSectionConnectivity = 2,
  kSectionTopology = 3,
  kSectionGeometryTg = 4,   // mode tg
  kSectionPatches = 5,      // mode bspline (version 1.1)
  kSectionControl = 6,      // mode bspline (version 1.1)
  kSectionRefine = 7,       // mode bspline, optional: refinement layers (version 1.2; exact layers 1.3)
  kSectionAttributes = 8,   // both modes, optional: vertex attributes (version 1.3), right after topology
  kSectionOptionalFlag = 0x80,
};
// Sections come in this order (attributes before the geometry, so that
// every prefix of a bspline stream that holds a control layer has them).
int SectionRank(uint8_t id);
const char* SectionName(uint8_t id);

struct StreamHeader {
  // A bound on the header payload (mode, three varints) that rate targets
  // budget for; it keeps three bytes of slack (1 + 3 * 5 would do), kept so
  // that streams made for a target stay as they were.
  static constexpr size_t kPayloadBound = 4 + 3 * kMaxVarint32Bytes;

  GeometryMode mode = GeometryMode::kTg;
  uint32_t num_vertices = 0;  // decoded vertices
  uint32_t num_faces = 0;     // decoded faces
  uint32_t num_welded = 0;    // distinct positions
};

struct Section {
  uint8_t id;
  size_t offset;  // of the payload, from the start of the stream
  const uint8_t* data;
  size_t size;
  bool truncated = false;  // a control or refine section cut short (prefix decoding)
};

// Version 1.0 for mode tg (so that 1.0 decoders read it), 1.9 for bspline
// (bare codestreams; 1.1 to 1.8 streams still decode).
void WriteStreamStart(ByteWriter* out, GeometryMode mode, bool refined = false, bool local_frames = false);
// The minor version of every mode bspline stream the encoder writes (its
// patches section codes the labels as boundaries, kPatchBoundariesMinor; its
// control section may hold a bare codestream, kBareCodestreamMinor).
constexpr uint8_t kBsplineStreamMinor = 9;
// The minor version WriteStreamStart writes: mode tg 1.0, or 1.6 with local
// frames; mode bspline 1.9, refined or not (`refined` is kept for the
// callers; the attributes section no longer raises a bspline stream).
uint8_t StreamMinor(GeometryMode mode, bool refined, bool local_frames = false);
void WriteSection(ByteWriter* out, uint8_t id, const std::vector<uint8_t>& payload);
void WriteHeader(const StreamHeader& h, ByteWriter* out);

// Checks magic and version and splits the stream into its known sections
// (optional unknown ones are skipped). Fails on a missing required section;
// anything but optional sections after the mode's last section is
// kTrailingData.
// With `allow_prefix`, the last section of a bspline stream (control or
// refine) may end early.
Status ReadSections(const uint8_t* data, size_t size, std::vector<Section>* sections, int* minor = nullptr,
                    bool allow_prefix = false);
Status ReadHeader(const Section& s, StreamHeader* h);

// The section with `id`, or null. ReadSections guarantees the mode's
// required sections.
const Section* FindSection(const std::vector<Section>& sections, uint8_t id);
// kCorrupt unless every byte of a section payload was read.
Status CheckConsumed(const ByteReader& r, const char* name);

}  // namespace splinemesh

#endif  // SPLINEMESH_CONTAINER_STREAM_FORMAT_H_
