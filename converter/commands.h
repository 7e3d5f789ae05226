// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// The work behind each `splinemesh` subcommand, as library functions that
// return a Status (main.cc only parses arguments and maps the Status to an
// exit code). Messages for the user go to `log`.
#ifndef SPLINEMESH_CONVERTER_COMMANDS_H_
#define SPLINEMESH_CONVERTER_COMMANDS_H_

#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "geometry_choice.h"
#include "gltf_transcode.h"
#include "splinemesh/splinemesh.h"

namespace splinemesh {

// What a check of the written file found (the command line runs the complete
// validator, validate.h): a summary line, one line per issue to list, and
// JSON for the report's "output_check".
struct OutputCheck {
  std::string summary;
  std::vector<std::string> issues;
  std::string report_json;  // a JSON object; "" for none
};

struct EncodeJob {
  std::string input;   // .gltf .glb .obj .ply .stl
  std::string output;  // .glb .gltf
  std::string report;  // optional JSON report path
  EncodeOptions options;
  GeometryGoal goal;  // auto mode, --max-error
  AttributeBits attribute_bits;  // --qn, --qtg, --qt, --qc, --qw, --qg
  bool raw_attributes = false;   // --raw-attributes
  bool compress_animation = false;  // --compress-animation
  AnimationBits animation_bits;     // --qar, --qat, --qas
  bool keep_unused = false;
  bool quiet = false;
  ResourcePolicy resources;  // --resource-root, --keep-external
  // Checks the output once written (unset: no check); its issues are listed
  // as warnings, since they are now in a new file.
  std::function<OutputCheck(const std::string& output)> check_output;
};
Status RunEncode(const EncodeJob& job, std::ostream& log);

struct DecodeJob {
  std::string input;   // .gltf .glb
  std::string output;  // .glb .gltf .obj .ply
  int layers = 0;      // bspline: layers to decode (control, then refinement); 0: all
  size_t prefix_bytes = 0;  // bspline: decode from the first N stream bytes only (prefix mode); 0: all
  bool quiet = false;
  ResourcePolicy resources;  // --resource-root, --keep-external
  // Called once the input is read, before anything is decoded or printed,
  // with the vertices its compressed primitives declare (their POSITION
  // accessors' counts); the command line may run itself again from there
  // (converter/main.cc).
  std::function<void(uint64_t)> before_decode;
};
Status RunDecode(const DecodeJob& job, std::ostream& log);

// Bytes and bits per vertex per section and per primitive.
Status RunInfo(const std::string& input, bool json, std::ostream& out, const ResourcePolicy& resources = {});

// True for extensions a command accepts (lowercase, with the dot).
bool IsGltfPath(const std::string& path);
bool IsMeshPath(const std::string& path);

}  // namespace splinemesh

#endif  // SPLINEMESH_CONVERTER_COMMANDS_H_
