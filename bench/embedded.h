// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// splinemesh_bench embedded [--meshes DIR] [--names a,b] [--bpv 4,6,8,12]
// [--from 1] [--splits 0]: how good each prefix of a mode bspline stream is next to the
// best single-rate stream of its size (embedded.cc).
#ifndef SPLINEMESH_BENCH_EMBEDDED_H_
#define SPLINEMESH_BENCH_EMBEDDED_H_

namespace splinemesh {

int RunEmbedded(int argc, char** argv);

}  // namespace splinemesh

#endif  // SPLINEMESH_BENCH_EMBEDDED_H_
