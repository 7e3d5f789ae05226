// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// A parallel loop for independent work items (the patches of mode bspline).
// Results are deterministic whatever the thread count as long as fn(i) only
// writes what belongs to item i and callers combine items in index order.
#ifndef SPLINEMESH_CORE_PARALLEL_H_
#define SPLINEMESH_CORE_PARALLEL_H_

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <functional>
#include <thread>
#include <vector>

#include "splinemesh/status.h"

namespace splinemesh {

// Runs fn(i) for every i in [0, n) on up to `threads` threads (0: one per
// hardware thread). Returns the error of the lowest failing i, if any.
inline Status ParallelFor(uint32_t n, int threads, const std::function<Status(uint32_t)>& fn) {
#if defined(__EMSCRIPTEN__) && !defined(__EMSCRIPTEN_PTHREADS__)
  threads = 1;  // WebAssembly without threads: one thread, the same results
#endif
  const uint32_t hw = std::max(1u, std::thread::hardware_concurrency());
  const uint32_t t = std::min<uint32_t>(n, threads > 0 ? uint32_t(threads) : hw);
  std::vector<Status> status(n);
  if (t <= 1) {
    for (uint32_t i = 0; i < n; ++i) {
      status[i] = fn(i);
      if (!status[i].ok()) return status[i];
    }
    return Status::Ok();
  }
  std::atomic<uint32_t> next{0};
  auto worker = [&] {
    for (uint32_t i = next++; i < n; i = next++) status[i] = fn(i);
  };
  std::vector<std::thread> pool;
  for (uint32_t k = 1; k < t; ++k) pool.emplace_back(worker);
  worker();
  for (std::thread& th : pool) th.join();
  for (const Status& s : status) {
    if (!s.ok()) return s;
  }
  return Status::Ok();
}

}  // namespace splinemesh

#endif  // SPLINEMESH_CORE_PARALLEL_H_
