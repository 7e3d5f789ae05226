// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// splinemesh_bench assets [--gltf DIR] [--tools DIR]: whole glTF assets next
// to gltf-transform draco, draco_transcoder and gltfpack (assets.cc).
#ifndef SPLINEMESH_BENCH_ASSETS_H_
#define SPLINEMESH_BENCH_ASSETS_H_

namespace splinemesh {

int RunAssets(int argc, char** argv);

}  // namespace splinemesh

#endif  // SPLINEMESH_BENCH_ASSETS_H_
