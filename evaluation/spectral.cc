// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
#include "spectral.h"


#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <atomic>
#include <chrono>
#include <thread>

#include "bspline/metis_lock.h"
#include "entropy/range_coder.h"

namespace splinemesh {
namespace {

// Zigzag: 0, -1, 1, -2, ... -> 0, 1, 2, 3, ...
uint32_t Zigzag(int64_t v) { return uint32_t(v >= 0 ? 2 * v : -2 * v - 1); }

}  // namespace

Result<std::vector<SpectralPoint>> SpectralSweep(const Mesh& mesh, int patch_vertices) {
  const uint32_t nv = mesh.num_vertices();
  if (nv == 0 || mesh.num_faces() == 0) return InvalidArgument("spectral: empty mesh");
  const auto t0 = std::chrono::steady_clock::now();
  // Vertex graph.
  std::vector<std::vector<uint32_t>> adj(nv);
  for (size_t f = 0; f + 2 < mesh.indices.size(); f += 3) {
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = mesh.indices[f + k], b = mesh.indices[f + (k + 1) % 3];
      if (a == b) continue;
      adj[a].push_back(b);
      adj[b].push_back(a);
    }
  }
  for (auto& a : adj) {
    std::sort(a.begin(), a.end());
    a.erase(std::unique(a.begin(), a.end()), a.end());
  }
  // Patches: METIS k-way on the vertex graph (vertices no face uses, if
  // any, end up in some part alone; they cost a coefficient each).
  const idx_t parts = std::max<idx_t>(1, idx_t((nv + patch_vertices / 2) / patch_vertices));
  std::vector<idx_t> part(nv, 0);
  if (parts > 1) {
    std::vector<idx_t> xadj(nv + 1, 0), adjncy;
    for (uint32_t v = 0; v < nv; ++v) {
      for (uint32_t w : adj[v]) adjncy.push_back(idx_t(w));
      xadj[v + 1] = idx_t(adjncy.size());
    }
    idx_t n = idx_t(nv), ncon = 1, np = parts, objval = 0;
    idx_t options[METIS_NOPTIONS];
    METIS_SetDefaultOptions(options);
    options[METIS_OPTION_SEED] = 1;
    const int rc = PartGraphKwaySerialized(&n, &ncon, xadj.data(), adjncy.data(), nullptr, nullptr, nullptr, &np, nullptr,
                                       nullptr, options, &objval, part.data());
    if (rc != METIS_OK) return Internal("spectral: METIS failed");
  }
  std::vector<std::vector<uint32_t>> members{size_t(parts)};
  for (uint32_t v = 0; v < nv; ++v) members[size_t(part[v])].push_back(v);

  // Per patch: the Laplacian's eigenvectors and the coefficients of x, y, z.
  struct Patch {
    Eigen::MatrixXd basis;  // n x n, columns by ascending eigenvalue
    Eigen::MatrixXd coeff;  // n x 3
  };
  std::vector<Patch> patches(members.size());
  std::vector<int32_t> local(nv, -1);
  for (const auto& m : members) {
    for (size_t i = 0; i < m.size(); ++i) local[m[i]] = int32_t(i);
  }
  std::atomic<size_t> next{0};
  auto work = [&]() {
    for (size_t p = next++; p < members.size(); p = next++) {
      const std::vector<uint32_t>& m = members[p];
      const Eigen::Index n = Eigen::Index(m.size());
      if (n == 0) continue;
      Eigen::MatrixXd L = Eigen::MatrixXd::Zero(n, n);
      for (Eigen::Index i = 0; i < n; ++i) {
        for (uint32_t w : adj[m[size_t(i)]]) {
          if (part[w] != idx_t(p)) continue;
          L(i, local[w]) = -1;
          L(i, i) += 1;
        }
      }
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(L);
      patches[p].basis = es.eigenvectors();
      Eigen::MatrixXd xyz(n, 3);
      for (Eigen::Index i = 0; i < n; ++i) {
        for (int k = 0; k < 3; ++k) xyz(i, k) = mesh.positions[3 * size_t(m[size_t(i)]) + k];
      }
      patches[p].coeff = patches[p].basis.transpose() * xyz;
    }
  };
  {
    std::vector<std::thread> threads;
    const unsigned n = std::max(1u, std::min(8u, std::thread::hardware_concurrency()));
    for (unsigned t = 1; t < n; ++t) threads.emplace_back(work);
    work();
    for (std::thread& t : threads) t.join();
  }

  const double basis_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  // Connectivity: what mode tg's connectivity and topology sections cost.
  EncodeOptions tgo;
  tgo.mode = GeometryMode::kTg;
  tgo.position_bits = 8;
  SM_ASSIGN_OR_RETURN(EncodedMesh tg, Encode(mesh, tgo));
  size_t connectivity = 0;
  for (const SectionSize& sec : tg.stats.sections) {
    if (sec.name != "geometry") connectivity += sec.bytes;  // header, connectivity, topology
  }

  float lo[3], hi[3];
  for (int k = 0; k < 3; ++k) lo[k] = hi[k] = mesh.positions[k];
  for (uint32_t v = 0; v < nv; ++v) {
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], mesh.positions[3 * v + k]);
      hi[k] = std::max(hi[k], mesh.positions[3 * v + k]);
    }
  }
  const double extent = std::max({double(hi[0]) - lo[0], double(hi[1]) - lo[1], double(hi[2]) - lo[2], 1e-30});

  std::vector<SpectralPoint> out;
  for (double fraction : {0.01, 0.02, 0.035, 0.05, 0.08, 0.12, 0.2, 0.3, 0.5, 1.0}) {
    for (int bits : {6, 8, 10, 12, 14}) {
      const double step = extent / double(1u << bits);
      RangeEncoder enc;
      // Contexts: coordinate x frequency band (a coefficient's index in
      // its patch, in octaves), so the large low-frequency coefficients and
      // the small high-frequency ones keep apart.
      std::vector<UIntModel> models(3 * 16);
      UIntModel count_model;
      SpectralPoint sp;
      sp.fraction = fraction;
      sp.bits = bits;
      sp.basis_ms = basis_ms;
      sp.decoded.indices = mesh.indices;
      sp.decoded.positions.assign(mesh.positions.size(), 0.0f);
      for (size_t p = 0; p < patches.size(); ++p) {
        const std::vector<uint32_t>& m = members[p];
        const Eigen::Index n = Eigen::Index(m.size());
        if (n == 0) continue;
        const Eigen::Index keep = std::clamp<Eigen::Index>(Eigen::Index(std::ceil(fraction * double(n))), 1, n);
        count_model.Encode(&enc, uint32_t(keep));
        Eigen::MatrixXd q = Eigen::MatrixXd::Zero(n, 3);
        for (Eigen::Index i = 0; i < keep; ++i) {
          int band = 0;
          while ((Eigen::Index(2) << band) <= i + 1 && band < 15) ++band;
          for (int k = 0; k < 3; ++k) {
            const int64_t v = std::llround(patches[p].coeff(i, k) / step);
            models[size_t(3 * band + k)].Encode(&enc, Zigzag(v));
            q(i, k) = double(v) * step;
          }
        }
        const Eigen::MatrixXd rec = patches[p].basis.leftCols(keep) * q.topRows(keep);
        for (Eigen::Index i = 0; i < n; ++i) {
          for (int k = 0; k < 3; ++k) sp.decoded.positions[3 * size_t(m[size_t(i)]) + k] = float(rec(i, k));
        }
      }
      const std::vector<uint8_t> bytes = enc.Finish();
      sp.connectivity_bytes = connectivity;
      sp.bytes = connectivity + bytes.size() + 12;  // + box and step
      out.push_back(std::move(sp));
    }
  }
  return out;
}

}  // namespace splinemesh
