// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
#include "connectivity/topology.h"

#include <string>

#include "container/byte_io.h"
#include "core/huge_pages.h"
#include "entropy/range_coder.h"

namespace splinemesh {

namespace {

struct TopologyModels {
  UIntModel glue_delta;
  BitModel single_copy;
  UIntModel extra_copies;
  BitModel same_as_last;
  BitModel new_copy;
};

// Which copy of its welded vertex each decoded corner uses, coded against
// the copy the previous corner of that vertex used.
class CornerCopyCoder {
 public:
  explicit CornerCopyCoder(uint32_t num_welded) : seen_(num_welded, 0), last_(num_welded, 0) {}

  void Encode(RangeEncoder* e, TopologyModels* m, uint32_t w, uint32_t copies, uint32_t copy) {
    if (copies <= 1) return;
    uint32_t& seen = seen_[w];
    uint32_t& last = last_[w];
    if (seen == 0) {
      seen = 1;
      last = 0;
      return;  // the first corner of a vertex uses copy 0
    }
    const bool same = copy == last;
    e->EncodeBit(&m->same_as_last, same);
    if (!same) {
      const bool is_new = copy == seen;
      if (seen > 1 && seen < copies) e->EncodeBit(&m->new_copy, is_new);
      if (is_new) {
        ++seen;
      } else if (seen > 2) {
        e->EncodeUniform(copy < last ? copy : copy - 1, seen - 1);
      }
    }
    last = copy;
  }

  uint32_t Decode(RangeDecoder* d, TopologyModels* m, uint32_t w, uint32_t copies) {
    if (copies <= 1) return 0;
    uint32_t& seen = seen_[w];
    uint32_t& last = last_[w];
    if (seen == 0) {
      seen = 1;
      last = 0;
      return 0;
    }
    uint32_t copy = last;
    if (!d->DecodeBit(&m->same_as_last)) {
      bool is_new;
      if (seen == 1) {
        is_new = true;
      } else if (seen < copies) {
        is_new = d->DecodeBit(&m->new_copy) != 0;
      } else {
        is_new = false;
      }
      if (is_new) {
        if (seen >= copies) return kInvalidId;
        copy = seen++;
      } else if (seen > 2) {
        const uint32_t idx = d->DecodeUniform(seen - 1);
        copy = idx < last ? idx : idx + 1;
      } else {
        copy = 1 - last;  // seen == 2: the other one
      }
    }
    last = copy;
    return copy;
  }

 private:
  std::vector<uint32_t> seen_, last_;
};

// Builds welded ids of the TG faces (real ones only) into layout.
void AppendTgFaces(const TgConnectivity& tg, Layout* layout) {
  const uint32_t num_tg_faces = uint32_t(tg.faces.size() / 3);
  ReserveHuge(&layout->welded_faces, layout->welded_faces.size() + tg.faces.size());
  ReserveHuge(&layout->tg_face, layout->tg_face.size() + num_tg_faces);
  for (FaceId t = 0; t < num_tg_faces; ++t) {
    const uint32_t a = layout->welded_of[TgVertex(tg.faces[3 * t])].value();
    const uint32_t b = layout->welded_of[TgVertex(tg.faces[3 * t + 1])].value();
    const uint32_t c = layout->welded_of[TgVertex(tg.faces[3 * t + 2])].value();
    if (a == kInvalidId || b == kInvalidId || c == kInvalidId) continue;  // dummy face
    layout->welded_faces.push_back(a);
    layout->welded_faces.push_back(b);
    layout->welded_faces.push_back(c);
    layout->tg_face.push_back(t);
  }
}

}  // namespace

Status EncodeTopology(const TopologyEncoderInput& in, ByteWriter* out, Layout* layout,
                      std::vector<uint32_t>* vertex_map, std::vector<uint32_t>* face_map,
                      std::vector<uint32_t>* welded_input_of) {
  const TgConnectivity& tg = *in.tg;
  Layout& L = *layout;
  TopologyModels models;
  RangeEncoder enc;

  // Welded order: first meeting in TG order, then loose vertices.
  std::vector<uint32_t> order_of_input_welded(in.num_input_welded, kInvalidId);
  std::vector<uint32_t>& input_of = *welded_input_of;
  input_of.clear();
  L.welded_of.assign(tg.num_vertices, WeldedVertex::Invalid());
  std::vector<std::pair<uint32_t, uint32_t>> glue;
  for (VertexId d = 0; d < tg.num_vertices; ++d) {
    if (tg.dummy[d]) continue;
    const uint32_t iw = (*in.welded_of_mesh_vertex)[tg.mesh_vertex[d]];
    if (order_of_input_welded[iw] == kInvalidId) {
      order_of_input_welded[iw] = uint32_t(input_of.size());
      input_of.push_back(iw);
      L.master.push_back(d);
    } else {
      glue.emplace_back(d, order_of_input_welded[iw]);
    }
    L.welded_of[TgVertex(d)] = WeldedVertex(order_of_input_welded[iw]);
  }
  const uint32_t num_masters = uint32_t(input_of.size());
  for (uint32_t iw = 0; iw < in.num_input_welded; ++iw) {
    if (order_of_input_welded[iw] != kInvalidId) continue;
    order_of_input_welded[iw] = uint32_t(input_of.size());
    input_of.push_back(iw);
    L.master.push_back(kInvalidId);
  }
  L.num_welded = uint32_t(input_of.size());
  L.num_loose = L.num_welded - num_masters;
  L.num_glued = uint32_t(glue.size());
  L.num_degenerate = uint32_t(in.degenerate_input->size());

  TopologyHeader{glue.size(), L.num_loose, in.degenerate_input->size()}.Write(out);

  // Glue: (TG vertex delta, master welded id < masters seen so far).
  {
    uint32_t prev = 0, masters_before = 0;
    size_t gi = 0;
    for (VertexId d = 0; d < tg.num_vertices && gi < glue.size(); ++d) {
      if (tg.dummy[d]) continue;
      if (glue[gi].first == d) {
        models.glue_delta.Encode(&enc, d - prev);
        enc.EncodeUniform(glue[gi].second, masters_before);
        prev = d + 1;
        ++gi;
      } else {
        ++masters_before;
      }
    }
  }

  // Degenerate faces in welded ids.
  for (uint32_t f : *in.degenerate_input) {
    for (int k = 0; k < 3; ++k) {
      const uint32_t iv = (*in.input_indices)[3 * f + k];
      enc.EncodeUniform(order_of_input_welded[(*in.welded_of_input)[iv]], L.num_welded);
    }
  }

  // Copies per welded vertex.
  const uint32_t num_input_vertices = uint32_t(in.welded_of_input->size());
  std::vector<uint32_t> copies(L.num_welded, 0);
  for (uint32_t i = 0; i < num_input_vertices; ++i) ++copies[order_of_input_welded[(*in.welded_of_input)[i]]];
  L.first_output.assign(L.num_welded + 1, OutputVertex(0));
  for (uint32_t w = 0; w < L.num_welded; ++w) {
    enc.EncodeBit(&models.single_copy, copies[w] == 1);
    if (copies[w] != 1) models.extra_copies.Encode(&enc, copies[w] - 2);
    L.first_output[WeldedVertex(w + 1)] = L.first_output[WeldedVertex(w)] + copies[w];
  }

  // Decoded faces and the copy each corner uses.
  AppendTgFaces(tg, &L);
  face_map->clear();
  std::vector<uint32_t> input_corner_vertex;  // per decoded corner
  input_corner_vertex.reserve(L.welded_faces.size() + 3 * in.degenerate_input->size());
  for (FaceId t : L.tg_face) {
    CornerId c = tg.mesh_corner[t];
    const uint32_t input_face = (*in.mesh_face_input)[FaceOf(c)];
    face_map->push_back(input_face);
    for (int k = 0; k < 3; ++k, c = NextCorner(c)) {
      input_corner_vertex.push_back((*in.input_indices)[3 * input_face + c % 3]);
    }
  }
  for (uint32_t f : *in.degenerate_input) {
    face_map->push_back(f);
    for (int k = 0; k < 3; ++k) {
      const uint32_t iv = (*in.input_indices)[3 * f + k];
      input_corner_vertex.push_back(iv);
      L.welded_faces.push_back(order_of_input_welded[(*in.welded_of_input)[iv]]);
    }
    L.tg_face.push_back(kInvalidId);
  }

  std::vector<uint32_t> copy_of_input(num_input_vertices, kInvalidId);
  std::vector<uint32_t> seen(L.num_welded, 0);
  CornerCopyCoder copy_coder(L.num_welded);
  AssignHuge(&L.output_faces, L.welded_faces.size(), 0u);
  for (size_t k = 0; k < L.welded_faces.size(); ++k) {
    const uint32_t w = L.welded_faces[k];
    const uint32_t iv = input_corner_vertex[k];
    if (order_of_input_welded[(*in.welded_of_input)[iv]] != w) {
      return Internal("topology encoder: corner and welded vertex disagree");
    }
    if (copy_of_input[iv] == kInvalidId) copy_of_input[iv] = seen[w]++;
    copy_coder.Encode(&enc, &models, w, copies[w], copy_of_input[iv]);
    L.output_faces[k] = L.first_output[WeldedVertex(w)].value() + copy_of_input[iv];
  }
  vertex_map->assign(L.first_output.back().value(), kInvalidId);
  for (uint32_t i = 0; i < num_input_vertices; ++i) {
    const uint32_t w = order_of_input_welded[(*in.welded_of_input)[i]];
    if (copy_of_input[i] == kInvalidId) copy_of_input[i] = seen[w]++;  // unreferenced copies last
    (*vertex_map)[L.first_output[WeldedVertex(w)].value() + copy_of_input[i]] = i;
  }
  out->PutBytes(enc.Finish());
  return Status::Ok();
}

namespace {

// N values per welded vertex -> N per output vertex (every copy).
template <int N, typename T>
std::vector<T> PerOutputVertex(const Layout& layout, const std::vector<T>& welded, uint32_t num_output) {
  std::vector<T> out;
  AssignHuge(&out, size_t(num_output) * N, T(0));
  for (WeldedVertex w(0); w < WeldedVertex(layout.num_welded); ++w) {
    for (OutputVertex v = layout.first_copy(w); v < layout.end_copy(w); ++v) {
      for (int k = 0; k < N; ++k) out[N * size_t(v.value()) + k] = welded[N * size_t(w.value()) + k];
    }
  }
  return out;
}

}  // namespace

std::vector<float> OutputPositions(const Layout& layout, const std::vector<float>& welded, uint32_t num_output) {
  return PerOutputVertex<3>(layout, welded, num_output);
}

std::vector<uint8_t> OutputVertexBytes(const Layout& layout, const std::vector<uint8_t>& welded, uint32_t num_output) {
  return PerOutputVertex<1>(layout, welded, num_output);
}

std::vector<double> OutputNormals(const Layout& layout, const std::vector<double>& welded) {
  return PerOutputVertex<3>(layout, welded, layout.num_output_vertices());
}

std::vector<uint8_t> LaterCopies(const Layout& layout) {
  std::vector<uint8_t> later(layout.num_output_vertices(), 0);
  for (WeldedVertex w(0); w < WeldedVertex(layout.num_welded); ++w) {
    for (OutputVertex v = layout.first_copy(w) + 1; v < layout.end_copy(w); ++v) later[v.value()] = 1;
  }
  return later;
}

void TopologyHeader::Write(ByteWriter* w) const {
  w->PutVarint(num_glued);
  w->PutVarint(num_loose);
  w->PutVarint(num_degenerate);
}

Status TopologyHeader::Read(ByteReader* r, uint64_t max_glued, uint64_t max_loose, uint64_t max_degenerate) {
  SM_RETURN_IF_ERROR(r->GetCount(max_glued, &num_glued, "glue count"));
  SM_RETURN_IF_ERROR(r->GetCount(max_loose, &num_loose, "loose vertex count"));
  SM_RETURN_IF_ERROR(r->GetCount(max_degenerate, &num_degenerate, "degenerate face count"));
  return Status::Ok();
}

Status DecodeTopology(ByteReader* in, const TgConnectivity& tg, uint32_t num_vertices, uint32_t num_faces,
                      uint32_t num_welded, Layout* layout) {
  Layout& L = *layout;
  TopologyHeader h;
  SM_RETURN_IF_ERROR(h.Read(in, tg.num_vertices, num_welded, num_faces));
  const uint64_t num_glue = h.num_glued, num_loose = h.num_loose, num_degenerate = h.num_degenerate;
  const uint8_t* bytes;
  const size_t payload = in->remaining();
  SM_RETURN_IF_ERROR(in->GetBytes(payload, &bytes));
  RangeDecoder dec(bytes, payload);
  TopologyModels models;

  // Glue and welded order of the TG vertices.
  L.welded_of.assign(tg.num_vertices, WeldedVertex::Invalid());
  L.master.clear();
  ReserveHuge(&L.master, tg.num_vertices);
  {
    uint64_t glue_left = num_glue;
    uint64_t next_glue = glue_left > 0 ? uint64_t(models.glue_delta.Decode(&dec)) : UINT64_MAX;
    for (VertexId d = 0; d < tg.num_vertices; ++d) {
      if (tg.dummy[d]) continue;
      if (next_glue == d) {
        const uint32_t masters = uint32_t(L.master.size());
        if (masters == 0) return Corrupt("topology: glue before any vertex");
        L.welded_of[TgVertex(d)] = WeldedVertex(dec.DecodeUniform(masters));
        if (--glue_left > 0) next_glue = uint64_t(d) + 1 + models.glue_delta.Decode(&dec);
        else next_glue = UINT64_MAX;
      } else {
        if (next_glue < d) return Corrupt("topology: glue names a dummy vertex");
        L.welded_of[TgVertex(d)] = WeldedVertex(uint32_t(L.master.size()));
        L.master.push_back(d);
      }
      SM_RETURN_IF_ERROR(DecoderStatus(dec, "topology", false));
    }
    if (glue_left != 0) return Corrupt("topology: glue runs past the last vertex");
  }
  const uint64_t welded = uint64_t(L.master.size()) + num_loose;
  if (welded != num_welded) return Corrupt("topology: welded vertex count differs from the header");
  L.num_welded = num_welded;
  L.num_loose = uint32_t(num_loose);
  L.num_glued = uint32_t(num_glue);
  L.num_degenerate = uint32_t(num_degenerate);
  L.master.resize(num_welded, kInvalidId);

  // Faces: TG faces first, then degenerate ones.
  L.welded_faces.clear();
  L.tg_face.clear();
  AppendTgFaces(tg, &L);
  if (L.tg_face.size() + num_degenerate != num_faces) {
    return Corrupt("topology: face count differs from the header");
  }
  if (num_degenerate > 0 && num_welded == 0) return Corrupt("topology: degenerate faces without vertices");
  for (uint64_t f = 0; f < num_degenerate; ++f) {
    for (int k = 0; k < 3; ++k) L.welded_faces.push_back(dec.DecodeUniform(num_welded));
    L.tg_face.push_back(kInvalidId);
    SM_RETURN_IF_ERROR(DecoderStatus(dec, "topology", false));
  }

  // Copies.
  std::vector<uint32_t> copies(num_welded);
  L.first_output.assign(size_t(num_welded) + 1, OutputVertex(0));
  for (uint32_t w = 0; w < num_welded; ++w) {
    const uint64_t c = dec.DecodeBit(&models.single_copy) ? 1 : uint64_t(models.extra_copies.Decode(&dec)) + 2;
    if (L.first_output[WeldedVertex(w)].value() + c > num_vertices) return Corrupt("topology: more vertex copies than declared vertices");
    copies[w] = uint32_t(c);
    L.first_output[WeldedVertex(w + 1)] = L.first_output[WeldedVertex(w)] + copies[w];
    SM_RETURN_IF_ERROR(DecoderStatus(dec, "topology", false));
  }
  if (L.first_output.back().value() != num_vertices) return Corrupt("topology: vertex copies differ from the header");

  CornerCopyCoder copy_coder(num_welded);
  AssignHuge(&L.output_faces, L.welded_faces.size(), 0u);
  for (size_t k = 0; k < L.welded_faces.size(); ++k) {
    const uint32_t w = L.welded_faces[k];
    const uint32_t copy = copy_coder.Decode(&dec, &models, w, copies[w]);
    if (copy == kInvalidId || copy >= copies[w]) return Corrupt("topology: corner uses a copy that does not exist");
    L.output_faces[k] = L.first_output[WeldedVertex(w)].value() + copy;
  }
  return DecoderStatus(dec, "topology", true);
}

}  // namespace splinemesh
