// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// METIS (5.1, GKlib) draws from one process-wide random generator, seeded
// per call from METIS_OPTION_SEED: two partitions running at once take
// numbers from each other's sequence and neither is reproducible. Every
// partition in the project goes through this wrapper, which runs one at a
// time, so that encoding is deterministic however many threads encode.
#ifndef SPLINEMESH_BSPLINE_METIS_LOCK_H_
#define SPLINEMESH_BSPLINE_METIS_LOCK_H_

#include <metis.h>

namespace splinemesh {

// METIS_PartGraphKway, serialized.
int PartGraphKwaySerialized(idx_t* nvtxs, idx_t* ncon, idx_t* xadj, idx_t* adjncy, idx_t* vwgt, idx_t* vsize,
                            idx_t* adjwgt, idx_t* nparts, real_t* tpwgts, real_t* ubvec, idx_t* options,
                            idx_t* objval, idx_t* part);

}  // namespace splinemesh

#endif  // SPLINEMESH_BSPLINE_METIS_LOCK_H_
