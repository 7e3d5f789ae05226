// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// splinemesh_bench paper [--meshes DIR] [--names a,b] [--out DIR] [--jobs N]
// [--rates 1,2,...]: the paper's comparison (its Figures 4 to 6) on the
// shared meshes (paper.cc).
#ifndef SPLINEMESH_BENCH_PAPER_H_
#define SPLINEMESH_BENCH_PAPER_H_

namespace splinemesh {

int RunPaper(int argc, char** argv);

}  // namespace splinemesh

#endif  // SPLINEMESH_BENCH_PAPER_H_
