// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
#include "compare_command.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>

#include "commands.h"
#include "compare.h"
#include "gltf_io.h"
#include "gltf_transcode.h"
#include "mesh_convert.h"
#include "mesh_io.h"

namespace splinemesh {

namespace {

std::string Fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, v);
  return buf;
}

void PrintNotes(const std::vector<std::string>& notes, std::ostream& log) {
  for (const std::string& n : notes) log << "  note: " << n << "\n";
}

}  // namespace

Status RunCompareCommand(const CompareJob& job, std::ostream& log) {
  std::vector<std::string> notes;
  MeshData data;
  if (IsGltfPath(job.input)) {
    ResourcePolicy resources;
    resources.root = job.resource_root;
    SM_ASSIGN_OR_RETURN(LoadedModel in, LoadGltf(job.input, resources));
    TranscodeReport report;
    SM_ASSIGN_OR_RETURN(tinygltf::Model decoded, DecodeModel(in.model, &report, 0));
    std::vector<std::string> ignored;  // what OBJ would lose does not matter here
    SM_ASSIGN_OR_RETURN(data, ModelToMesh(decoded, &ignored));
  } else {
    SM_ASSIGN_OR_RETURN(data, ReadMeshFile(job.input));
  }
  // The same input for every codec: positions welded, unused vertices dropped.
  const Mesh mesh = WeldedMesh(data);
  if (mesh.num_faces() == 0) return InvalidArgument(job.input + ": no triangles to compare on");
  CompareOptions o;
  o.rates = job.rates;
  if (!job.codecs.empty()) o.codecs = job.codecs;
  o.jobs = job.jobs;
  const bool tty = isatty(2) != 0 && !job.quiet;
  if (tty) {
    o.progress = [](size_t done, size_t total, const std::string& what) {
      std::fprintf(stderr, "\rcompare: %zu/%zu %-40s", done, total, what.c_str());
      std::fflush(stderr);
    };
  }
  const auto t0 = std::chrono::steady_clock::now();
  SM_ASSIGN_OR_RETURN(CompareResult r, RunCompare(mesh, o));
  r.attributes = CompareAttributes(data);
  r.attribute_vertices = data.num_vertices();
  if (tty) std::fprintf(stderr, "\r%70s\r", "");
  r.input = job.input;
  if (!job.out_dir.empty()) SM_RETURN_IF_ERROR(WriteCompareOutputs(r, mesh, job.out_dir, &notes));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!job.quiet) {
    log << "splinemesh compare: " << job.input << " (" << r.vertices << " vertices, " << r.faces << " triangles), "
        << r.points.size() << " runs in " << Fixed(seconds, 1) << " s\n";
    log << CompareTable(r);
    for (const ComparePoint& p : r.points) {
      if (p.bytes == 0) log << "  " << p.codec << " " << p.parameter << ": " << p.note << "\n";
    }
    if (!job.out_dir.empty()) log << "  wrote " << job.out_dir << "/index.html, results.json, results.csv, rd.png, rd.svg, renders/\n";
    PrintNotes(notes, log);
  }
  return Status::Ok();
}

}  // namespace splinemesh
