// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
#include "bspline/metis_lock.h"

#include <mutex>

namespace splinemesh {

int PartGraphKwaySerialized(idx_t* nvtxs, idx_t* ncon, idx_t* xadj, idx_t* adjncy, idx_t* vwgt, idx_t* vsize,
                            idx_t* adjwgt, idx_t* nparts, real_t* tpwgts, real_t* ubvec, idx_t* options,
                            idx_t* objval, idx_t* part) {
  static std::mutex mutex;
  std::lock_guard<std::mutex> lock(mutex);
  return METIS_PartGraphKway(nvtxs, ncon, xadj, adjncy, vwgt, vsize, adjwgt, nparts, tpwgts, ubvec, options, objval,
                             part);
}

}  // namespace splinemesh
