// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// splinemesh_bench errors [--meshes DIR] [--names a,b] [--bpv 2,3,4,6]
// [--out DIR] [--figures a,b] [--figure-bpv 3]: where mode bspline's error
// comes from, per mesh, next to spectral coding (errors.cc).
#ifndef SPLINEMESH_BENCH_ERRORS_H_
#define SPLINEMESH_BENCH_ERRORS_H_

namespace splinemesh {

int RunErrors(int argc, char** argv);

}  // namespace splinemesh

#endif  // SPLINEMESH_BENCH_ERRORS_H_
