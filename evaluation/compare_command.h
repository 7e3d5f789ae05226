// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// `splinemesh compare`: loads one mesh, runs compare.h over it and prints
// (and with an output folder writes) the results.
#ifndef SPLINEMESH_EVALUATION_COMPARE_COMMAND_H_
#define SPLINEMESH_EVALUATION_COMPARE_COMMAND_H_

#include <ostream>
#include <string>
#include <vector>

#include "splinemesh/status.h"

namespace splinemesh {

struct CompareJob {
  std::string input;    // .gltf .glb .obj .ply .stl
  std::string out_dir;  // results.json, results.csv, rd.png/svg, renders/, index.html; empty: table only
  std::vector<double> rates = {2, 3, 4, 6, 8, 12, 16};
  std::vector<std::string> codecs;  // empty: all
  int jobs = 2;
  bool quiet = false;
  std::string resource_root;  // glTF inputs: external resources only inside it (empty: the input's folder)
};
// Prints the savings table (and a progress line on a terminal).
Status RunCompareCommand(const CompareJob& job, std::ostream& log);

}  // namespace splinemesh

#endif  // SPLINEMESH_EVALUATION_COMPARE_COMMAND_H_
