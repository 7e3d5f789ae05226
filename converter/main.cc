// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// splinemesh: the command line. Parses arguments (CLI11) and calls the
// library; exit status 0 on success, 1 on bad input, 2 on bad usage.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <gnu/libc-version.h>
#include <malloc.h>
#include <sys/stat.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>

#include "commands.h"
#include "compare.h"
#include "compare_command.h"
#include "mesh_io.h"
#include "validate.h"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitBadInput = 1;
constexpr int kExitUsage = 2;
constexpr int kExitCoreNotChecked = 3;  // validate --require-core without the Khronos validator

// A command's failure is about its input (usage errors are caught here,
// before any command runs, and go through Usage).
int Fail(const splinemesh::Status& s) {
  std::cerr << "splinemesh: error: " << s.message() << "\n";
  return kExitBadInput;
}

// The complete validator on a file the encoder wrote: what it will hand the
// user, listed as warnings (problems of the input carried into the output).
splinemesh::OutputCheck CheckOutput(const std::string& output, const std::string& node, const std::string& khronos_dir) {
  namespace v = splinemesh::validator;
  v::ValidateOptions options;
  options.write_timestamp = false;
  options.core_rules = true;
  options.node = node;
  options.khronos_validator = khronos_dir;
  splinemesh::OutputCheck check;
  const auto report = v::ValidateFile(output, options);
  if (!report.ok()) {
    check.summary = "output check: " + report.status().message();
    return check;
  }
  const bool core = report->core.state == v::CoreCheck::State::kChecked;
  const int warnings = report->num_warnings - (core ? 0 : 1);  // CORE_RULES_NOT_CHECKED is the summary's
  check.summary = "output check (" +
                  (core ? "core rules by the Khronos glTF-Validator " + report->core.validator_version + ", "
                        : std::string("core rules NOT checked: ") + report->core.reason + "; ") +
                  "extension rules): " + std::to_string(report->num_errors) + " errors, " +
                  std::to_string(warnings) + " warnings, " + std::to_string(report->num_infos) +
                  " infos" + (report->num_errors + warnings + report->num_infos > 0
                                  ? " (splinemesh validate " + output + " for the full report)"
                                  : "");
  constexpr size_t kListed = 20;
  size_t listed = 0;
  for (const v::ValidationMessage& m : report->messages) {
    if (m.severity == v::Severity::kHint || m.code == "CORE_RULES_NOT_CHECKED") continue;
    if (listed++ == kListed) {
      check.issues.push_back("... and more");
      break;
    }
    std::string severity = v::SeverityName(m.severity);
    for (char& c : severity) c = char(std::tolower(static_cast<unsigned char>(c)));
    check.issues.push_back("the output has " + m.code + " (" + severity + ") at " +
                           (m.pointer ? (m.pointer->empty() ? "/" : *m.pointer) : "@" + std::to_string(*m.offset)) +
                           ": " + m.message);
  }
  const nlohmann::json j = nlohmann::json::parse(v::ReportToJson(*report, -1), nullptr, false);
  if (j.is_object()) {
    nlohmann::json c = {{"core_rules_checked", core}, {"issues", j["issues"]}};
    if (!core) c["reason"] = report->core.reason;
    check.report_json = c.dump();
  }
  return check;
}

int Usage(const std::string& message) {
  std::cerr << "splinemesh: " << message << "\n";
  return kExitUsage;
}

}  // namespace

// One run allocates and frees many large arrays. glibc maps each block
// over 128 KiB afresh and unmaps it on free, so every one costs page faults
// again, and on 4 KiB pages the first touch of a decode's arrays was a
// quarter of its time (perf). So: blocks up to 32 MiB (glibc's largest
// threshold; mallopt refuses more) come from the heap, which keeps what is
// freed and grows in steps of 64 MiB, and the heap is advised for
// transparent huge pages (the kernel's "madvise" mode, Debian's default;
// what the heap grows to later is not). The pad makes each arena reserve
// 64 MiB of address space (not memory) at a time.
// Whole-process decode of the bunny in mode tg to PLY: 58.8 -> 50.7 ms,
// 2,711 -> 1,048 page faults (perf stat -r 10; draco_decoder 49.9 ms).
void UseHeapOnHugePages() {
  constexpr size_t kPad = size_t(64) << 20;
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  mallopt(M_TOP_PAD, int(kPad));
  // Grows the heap: it now reaches kPad past this block. (volatile: the
  // compiler may drop a malloc that nothing uses.) Only what it grew is
  // advised; when it did not grow (sbrk failed and glibc mapped instead,
  // or another allocator), nothing is.
  const uintptr_t before = reinterpret_cast<uintptr_t>(sbrk(0));
  void* volatile first = malloc(size_t(1) << 20);
  free(first);
  const uintptr_t top = reinterpret_cast<uintptr_t>(sbrk(0));
  if (before == uintptr_t(-1) || top == uintptr_t(-1) || top <= before) return;
  const uintptr_t end = top & ~uintptr_t((2 << 20) - 1);
  const uintptr_t begin = (std::max(before, top - std::min<uintptr_t>(top, kPad)) + (2 << 20) - 1) & ~uintptr_t((2 << 20) - 1);
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
}

// glibc puts what its heap grows to and what it maps on transparent huge
// pages itself, but only when the process starts with the tunable
// glibc.malloc.hugetlb=1 (glibc 2.35 and later), read from the environment
// before main. UseHeapOnHugePages advises only the heap's first 64 MiB; a
// 1M-vertex bspline decode touches hundreds of MiB more. So a decode of
// more than kHugeDecodeVertices runs the command again, once, with the
// tunable added, before it decodes or prints anything. The exec costs
// about 11 ms (this binary's start: 40.9 -> 53.0 ms for the bunny in mode
// tg, perf stat -r 20), so smaller decodes do not. Whole-process decode of
// homer split to 1M vertices, to PLY (perf stat -r 5): bspline 3.22 ->
// 2.66 s (74,262 -> 1,843 page faults), tg 0.63 -> 0.53 s. It does not
// run again: when SPLINEMESH_NO_REEXEC is set (to anything); when
// GLIBC_TUNABLES already names the tunable; before glibc 2.35, which
// ignores it; under AddressSanitizer, whose allocator replaces glibc's;
// when the input is not a regular file (a second process could not read a
// pipe again); or when /proc/self/exe is not the program argv[0] names
// (the dynamic loader run by hand, an emulator). Where the exec fails, the
// run goes on as it was. (Valgrind without --trace-children checks only
// the first process.)
constexpr uint64_t kHugeDecodeVertices = 200000;
#if defined(__SANITIZE_ADDRESS__)
#define SPLINEMESH_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SPLINEMESH_ASAN 1
#endif
#endif
void RunAgainWithHugePageMalloc(char** argv, const std::string& input) {
#if defined(__linux__) && defined(__GLIBC__) && !defined(SPLINEMESH_ASAN)
  if (std::getenv("SPLINEMESH_NO_REEXEC") != nullptr) return;
  int major = 0, minor = 0;
  if (std::sscanf(gnu_get_libc_version(), "%d.%d", &major, &minor) != 2 || major < 2 || (major == 2 && minor < 35)) {
    return;
  }
  struct stat in {}, self {}, named {};
  if (stat(input.c_str(), &in) != 0 || !S_ISREG(in.st_mode)) return;
  if (stat("/proc/self/exe", &self) != 0) return;
  if (std::strchr(argv[0], '/') != nullptr &&
      (stat(argv[0], &named) != 0 || named.st_dev != self.st_dev || named.st_ino != self.st_ino)) {
    return;
  }
  const char* old = std::getenv("GLIBC_TUNABLES");
  const std::string before = old != nullptr ? old : "";
  if (before.find("glibc.malloc.hugetlb") != std::string::npos) return;
  const std::string tunables = before + (before.empty() ? "" : ":") + "glibc.malloc.hugetlb=1";
  if (setenv("GLIBC_TUNABLES", tunables.c_str(), 1) != 0 || setenv("SPLINEMESH_NO_REEXEC", "1", 1) != 0) return;
  execv("/proc/self/exe", argv);
  // Still here: no exec. Leave the environment as it was.
  if (old != nullptr) setenv("GLIBC_TUNABLES", before.c_str(), 1);
  else unsetenv("GLIBC_TUNABLES");
  unsetenv("SPLINEMESH_NO_REEXEC");
#else
  (void)argv;
  (void)input;
#endif
}

int main(int argc, char** argv) {
  UseHeapOnHugePages();
  CLI::App app{"splinemesh: glTF mesh compression with EXT_bspline_mesh_compression"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "splinemesh 0.1.0 (stream version " +
                                        std::to_string(splinemesh::kStreamVersionMajor) + "." +
                                        std::to_string(splinemesh::kStreamVersionMinor) + ")");

  splinemesh::EncodeJob enc;
  std::string mode = "auto";
  CLI::App* encode = app.add_subcommand("encode", "Compress the triangle meshes of a glTF/GLB, OBJ, PLY or STL file");
  encode->add_option("input", enc.input, "Input .gltf, .glb, .obj, .ply or .stl")->required();
  encode->add_option("output", enc.output, "Output .glb or .gltf")->required();
  encode->add_option("--mode", mode,
                     "Geometry mode: tg (quantized, predicted), bspline (progressive B-spline patches), or auto "
                     "(per primitive, whichever has the lower surface error at the rate)")
      ->check(CLI::IsMember({"auto", "tg", "bspline"}))
      ->capture_default_str();
  encode->add_option("--patches", enc.options.patches,
                     "bspline: patches requested; 0 (default): 50 from 30000 vertices up, one per 600 vertices below")
      ->check(CLI::Range(0, 100000))
      ->capture_default_str();
  encode->add_option("--grid", enc.options.grid,
                     "bspline: control points per side; 0 (default): 24 with 50 patches, 16 with fewer")
      ->check(CLI::Range(0, 64))
      ->capture_default_str();
  encode->add_option("--degree", enc.options.degree, "bspline: B-spline degree")->check(CLI::Range(1, 5))
      ->capture_default_str();
  auto* layers_opt =
      encode->add_option("--layers", enc.options.layers, "bspline: JPEG 2000 quality layers")->check(CLI::Range(1, 16))
          ->capture_default_str();
  auto* layer_bpv_opt =
      encode
          ->add_option("--layer-bpv", enc.options.layer_bpv,
                       "bspline: where each control layer ends, as whole-stream bits per vertex (comma-separated, "
                       "increasing: the prefixes a progressive loader shows; sets --layers and the size)")
          ->delimiter(',')
          ->check(CLI::Range(0.01, 1e6));
  auto* layer_err_opt =
      encode
          ->add_option("--layer-error", enc.goal.layer_errors,
                       "bspline: where each control layer ends, by error: symmetric Hausdorff bounds as fractions of "
                       "the diagonal, decreasing (0.02,0.01,0.005); the last is the smallest stream within it, each "
                       "earlier layer ends where the measured error crosses its bound")
          ->delimiter(',')
          ->check(CLI::Range(1e-9, 1.0));
  auto* bytes_opt = encode->add_option("--bytes", enc.options.target_bytes,
                                       "Stream bytes per primitive to aim at (tg: the largest qp that fits)")
                        ->check(CLI::PositiveNumber);
  auto* bpv_opt = encode->add_option("--bpv", enc.options.target_bpv,
                                     "Stream bits per vertex to aim at, connectivity included")
                      ->check(CLI::PositiveNumber);
  auto* err_opt = encode->add_option("--max-error", enc.goal.max_error,
                                     "Largest symmetric Hausdorff error as a fraction of the bounding-box diagonal "
                                     "(0.001 = 0.1%): the smallest stream within it")
                      ->check(CLI::Range(1e-9, 1.0));
  bytes_opt->excludes(bpv_opt);
  layer_bpv_opt->excludes(layers_opt)->excludes(bytes_opt)->excludes(bpv_opt);
  err_opt->excludes(bytes_opt)->excludes(bpv_opt);
  layer_bpv_opt->excludes(err_opt);
  layer_err_opt->excludes(layers_opt)->excludes(layer_bpv_opt)->excludes(bytes_opt)->excludes(bpv_opt)->excludes(err_opt);
  encode->add_option("--qp", enc.options.position_bits, "Position bits on the largest side of the bounding box")
      ->check(CLI::Range(1, 16))
      ->capture_default_str();
  auto* tr_opt = encode->add_option("--tangent-ratio", enc.options.tangent_ratio,
                     "tg: code each residual on a local frame (stream 1.6), the tangential step this many times the "
                     "normal one (1 to 64); 0: positions on the box's grid (stream 1.0). Unset: the grid, and at "
                     "--bytes, --bpv or --max-error whichever of the grid and 1.5 measures better")
      ->check(CLI::Number);
  auto* rqp_opt = encode->add_option("--refine-qp", enc.goal.refine_qp,
                     "bspline: refinement layers down to the step of N-bit quantization (as --qp); 0: none, "
                     "unless --max-error or a rate asks for them")
      ->check(CLI::Range(0, 20));
  encode->add_option("--refine-splits", enc.options.refine_splits,
                     "bspline: bit-plane refinement layers after the first full one (each halves the step; more "
                     "layers to stream; each costs 0.05-1.2 bits/vertex more than coding its precision at once, most on "
                     "dense smooth scans such as the bunny)")
      ->check(CLI::Range(0, 8))
      ->capture_default_str();
  auto* rsp_opt = encode->add_option("--refine-sparse", enc.goal.refine_sparse,
                     "bspline: a first sparse refinement layer correcting the vertices farther than this "
                     "fraction of the diagonal")
      ->check(CLI::Range(1e-9, 1.0));
  auto* nl_opt = encode->add_option("--near-lossless", enc.goal.near_lossless_qp,
                                    "Every vertex within the error of N-bit quantization (half a qp-N cell's "
                                    "diagonal): the smallest stream that guarantees it")
                      ->check(CLI::Range(1, 16));
  nl_opt->excludes(err_opt)->excludes(bytes_opt)->excludes(bpv_opt)->excludes(layer_bpv_opt)->excludes(layer_err_opt);
  for (auto* o : {rqp_opt, rsp_opt}) {
    o->excludes(err_opt)->excludes(bytes_opt)->excludes(bpv_opt)->excludes(nl_opt)->excludes(layer_bpv_opt)->excludes(
        layer_err_opt);
  }
  encode->add_flag("--no-refine", enc.goal.no_refine, "bspline: no refinement layers, even where rate control would add them");
  encode->add_flag("--progressive", enc.goal.progressive,
                   "auto: only embedded streams (mode bspline, whose layers a loader shows one after another)");
  encode->add_option("--report", enc.report, "Write a JSON report of sizes and times");
  encode->add_flag("-q,--quiet", enc.quiet, "Print nothing on success");
  encode->add_flag("--keep-unused", enc.keep_unused, "Keep vertices that no triangle uses");
  // Attribute quantization, Draco's names; 0 keeps float values bit for bit.
  const auto bits_check = CLI::Range(0, 24);
  encode->add_option("--qn", enc.attribute_bits.normal, "Normal bits per octahedral coordinate (2..16; 0: exact)")
      ->check(bits_check)->capture_default_str();
  encode->add_option("--qtg", enc.attribute_bits.tangent, "Tangent bits per octahedral coordinate (2..16; 0: exact)")
      ->check(bits_check)->capture_default_str();
  encode->add_option("--qt", enc.attribute_bits.texcoord, "Texture coordinate bits, over their own range (0: exact)")
      ->check(bits_check)->capture_default_str();
  encode->add_option("--qc", enc.attribute_bits.color, "Float colour bits (integer colours are exact; 0: exact)")
      ->check(bits_check)->capture_default_str();
  encode->add_option("--qw", enc.attribute_bits.weights, "Float skin weight bits (0: exact)")
      ->check(bits_check)->capture_default_str();
  encode->add_option("--qg", enc.attribute_bits.generic, "Other float attribute bits (0: exact)")
      ->check(bits_check)->capture_default_str();
  encode->add_option("--predictor", enc.options.attribute_predictors,
                     "Attribute predictions to use, the spec's numbers (0 delta, 1 parallelogram, 2 geometric, 3 "
                     "texture, 4 tangent, 5 tangent from normal, 6 surface normal, 7 texture from (u, v); +128: "
                     "copies first): each attribute the first that applies, the others the smallest")
      ->delimiter(',')
      ->check(CLI::Range(0, 255));
  encode->add_flag("--raw-attributes", enc.raw_attributes,
                   "Keep every attribute but POSITION an ordinary accessor (as before stream 1.3)");
  encode->add_flag("--compress-animation", enc.compress_animation,
                   "Store animation samplers and inverse bind matrices with EXT_meshopt_compression");
  encode->add_option("--qar", enc.animation_bits.rotation,
                     "--compress-animation: rotation bits, quaternion filter (4..16; 0: exact)")
      ->check(CLI::Range(0, 16))->capture_default_str();
  encode->add_option("--qat", enc.animation_bits.translation,
                     "--compress-animation: translation mantissa bits, exponential filter (1..24; 0: exact)")
      ->check(CLI::Range(0, 24))->capture_default_str();
  encode->add_option("--qas", enc.animation_bits.scale,
                     "--compress-animation: scale mantissa bits, exponential filter (1..24; 0: exact)")
      ->check(CLI::Range(0, 24))->capture_default_str();

  splinemesh::DecodeJob dec;
  CLI::App* decode = app.add_subcommand("decode", "Decode EXT_bspline_mesh_compression to plain glTF, OBJ or PLY");
  decode->add_option("input", dec.input, "Input .gltf or .glb")->required();
  decode->add_option("output", dec.output, "Output .glb, .gltf, .obj or .ply")->required();
  decode->add_flag("-q,--quiet", dec.quiet, "Print nothing on success");
  decode->add_option("--layers", dec.layers,
                     "bspline: decode the first K layers, control layers then refinement layers (0: all)")
      ->check(CLI::Range(0, 32));
  decode->add_option("--prefix-bytes", dec.prefix_bytes,
                     "bspline: decode each stream from its first N bytes only, as a progressive loader that "
                     "fetched them (the extension's layers list where each layer ends)")
      ->check(CLI::PositiveNumber);

  bool no_check = false;
  encode->add_flag("--no-check", no_check,
                   "Do not check the written file with the validator (core glTF rules by the Khronos "
                   "glTF-Validator, and the extension's)");
  std::string info_input;
  bool info_json = false;
  CLI::App* info = app.add_subcommand("info", "Bytes and bits per vertex per section and per primitive");
  info->add_option("input", info_input, "Input .gltf or .glb")->required();
  info->add_flag("--json", info_json, "Print JSON");

  std::string validate_input;
  bool validate_json = false, list_issues = false;
  CLI::App* validate = app.add_subcommand("validate", "Check a file that uses EXT_bspline_mesh_compression");
  validate->add_option("input", validate_input, "Input .gltf or .glb");
  validate->add_flag("--json", validate_json, "Print the report as JSON (glTF-Validator format)");
  validate->add_flag("--list-issues", list_issues, "Print the catalogue of issue codes (Markdown) and exit");
  bool no_core = false, require_core = false;
  int max_issues = 0;
  std::vector<std::string> ignored, only, overrides;
  std::string node = "node", khronos_dir;
  if (const char* env = std::getenv("SPLINEMESH_KHRONOS_VALIDATOR")) khronos_dir = env;
#ifdef SPLINEMESH_KHRONOS_VALIDATOR_DIR
  if (khronos_dir.empty()) khronos_dir = SPLINEMESH_KHRONOS_VALIDATOR_DIR;
#endif
  CLI::Option* no_core_flag = validate->add_flag(
      "--no-core", no_core, "Check the extension's rules only, not the core glTF rules (no Khronos validator run)");
  validate
      ->add_flag("--require-core", require_core,
                 "Exit with status 3 when the core rules could not be checked (no node or gltf-validator)")
      ->excludes(no_core_flag);
  for (CLI::App* c : {encode, validate}) {
    c->add_option("--node", node, "The node executable that runs the Khronos validator");
    c->add_option("--khronos-validator", khronos_dir,
                  "Folder with report.js and node_modules/gltf-validator (env SPLINEMESH_KHRONOS_VALIDATOR)")
        ->capture_default_str();
  }
  // One value per occurrence (repeat the option or separate codes by commas),
  // so that the input file after it is not taken for a code.
  validate->add_option("--ignore", ignored, "Leave out messages with these codes (comma-separated)")
      ->delimiter(',')
      ->allow_extra_args(false);
  validate->add_option("--only", only, "Keep only messages with these codes (comma-separated)")
      ->delimiter(',')
      ->allow_extra_args(false);
  validate->add_option("--severity", overrides,
                       "Change a code's severity: CODE=error|warning|information|hint (comma-separated)")
      ->delimiter(',')
      ->allow_extra_args(false);
  validate->add_option("--max-issues", max_issues, "List at most N messages (the counts cover all; 0: all)")
      ->check(CLI::NonNegativeNumber);

  splinemesh::CompareJob cmp;
  CLI::App* compare = app.add_subcommand(
      "compare", "Rate-distortion of splinemesh next to Draco, tg and meshoptimizer on one mesh");
  compare->add_option("input", cmp.input, "Input .gltf, .glb, .obj, .ply or .stl")->required();
  compare->add_option("--out", cmp.out_dir,
                      "Directory for results.json, results.csv, rd.png, rd.svg, renders/ and index.html");
  compare->add_option("--rates", cmp.rates, "Our rates, bits per vertex (comma-separated)")
      ->delimiter(',')
      ->check(CLI::Range(0.01, 1000.0));
  compare->add_option("--codecs", cmp.codecs,
                      "Comma-separated codecs: splinemesh,bspline,tg,draco,meshopt,meshopt+zstd,spectral (the default), "
                      "and paper (mode bspline in the paper's setting: 50 patches of 24x24, no refinement)")
      ->delimiter(',');
  compare->add_option("--jobs", cmp.jobs, "Runs at once (timings are cleanest with 1)")->check(CLI::Range(1, 64));
  compare->add_flag("-q,--quiet", cmp.quiet, "Print nothing on success");

  // Where external resources may be read from, for every command that reads glTF.
  std::string resource_root;
  bool keep_external = false;
  for (CLI::App* c : {encode, decode, info, validate, compare}) {
    c->add_option("--resource-root", resource_root,
                  "Read buffers and images only inside DIR (default: the input file's folder)");
  }
  for (CLI::App* c : {encode, decode, info}) {
    c->add_flag("--keep-external", keep_external,
                "Keep an image outside the resource root as a URI reference (not read) instead of failing");
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitUsage;
  }

  enc.resources = {resource_root, keep_external};
  dec.resources = {resource_root, keep_external};
  cmp.resource_root = resource_root;
  if (encode->parsed()) {
    if (!splinemesh::IsGltfPath(enc.input) && !splinemesh::IsMeshPath(enc.input)) {
      return Usage("encode: input must be .gltf, .glb, .obj, .ply or .stl: " + enc.input);
    }
    if (!splinemesh::IsGltfPath(enc.output)) return Usage("encode: output must be .glb or .gltf: " + enc.output);
    enc.options.mode = mode == "bspline" ? splinemesh::GeometryMode::kBspline : splinemesh::GeometryMode::kTg;
    enc.goal.auto_mode = mode == "auto";
    if (tr_opt->count() > 0) {
      if (enc.options.tangent_ratio != 0 && !(enc.options.tangent_ratio >= 1 && enc.options.tangent_ratio <= 64)) {
        return Usage("encode: --tangent-ratio must be 0 or from 1 to 64");
      }
      enc.goal.tg_local_frames = false;  // the user's choice, at every rate
    }
    if (enc.goal.progressive && mode == "tg") {
      return Usage("encode: --progressive asks for an embedded stream, which mode tg is not: use --mode auto or bspline");
    }
    if (!enc.options.layer_bpv.empty() && mode != "bspline") {
      return Usage("encode: --layer-bpv places the layers of mode bspline: add --mode bspline");
    }
    if (enc.options.layer_bpv.size() > 16) return Usage("encode: --layer-bpv: at most 16 layers");
    if (!enc.goal.layer_errors.empty() && mode != "bspline") {
      return Usage("encode: --layer-error places the layers of mode bspline: add --mode bspline");
    }
    if (enc.goal.layer_errors.size() > 16) return Usage("encode: --layer-error: at most 16 layers");
    for (size_t k = 1; k < enc.goal.layer_errors.size(); ++k) {
      if (!(enc.goal.layer_errors[k] < enc.goal.layer_errors[k - 1])) {
        return Usage("encode: --layer-error: the bounds must decrease (the first layer is the coarsest)");
      }
    }
    if (!enc.options.layer_bpv.empty()) enc.options.layers = int(enc.options.layer_bpv.size());
    if ((enc.goal.refine_qp > 0 || enc.goal.refine_sparse > 0) && mode != "bspline") {
      return Usage("encode: --refine-qp and --refine-sparse add refinement layers to mode bspline: add --mode bspline");
    }
    if (!no_check) enc.check_output = [&](const std::string& output) { return CheckOutput(output, node, khronos_dir); };
    const splinemesh::Status s = splinemesh::RunEncode(enc, std::cout);
    return s.ok() ? kExitOk : Fail(s);
  }
  if (decode->parsed()) {
    if (!splinemesh::IsGltfPath(dec.input)) return Usage("decode: input must be .gltf or .glb: " + dec.input);
    const std::string e = splinemesh::LowercaseExtension(dec.output);
    if (!splinemesh::IsGltfPath(dec.output) && e != ".obj" && e != ".ply") {
      return Usage("decode: output must be .glb, .gltf, .obj or .ply: " + dec.output);
    }
    dec.before_decode = [argv, &dec](uint64_t vertices) {
      if (vertices > kHugeDecodeVertices) RunAgainWithHugePageMalloc(argv, dec.input);
    };
    const splinemesh::Status s = splinemesh::RunDecode(dec, std::cout);
    return s.ok() ? kExitOk : Fail(s);
  }
  if (info->parsed()) {
    if (!splinemesh::IsGltfPath(info_input)) return Usage("info: input must be .gltf or .glb: " + info_input);
    const splinemesh::Status s = splinemesh::RunInfo(info_input, info_json, std::cout, {resource_root, keep_external});
    return s.ok() ? kExitOk : Fail(s);
  }
  if (compare->parsed()) {
    if (!splinemesh::IsGltfPath(cmp.input) && !splinemesh::IsMeshPath(cmp.input)) {
      return Usage("compare: input must be .gltf, .glb, .obj, .ply or .stl: " + cmp.input);
    }
    const std::vector<std::string> known = splinemesh::KnownCompareCodecs();
    for (const std::string& c : cmp.codecs) {
      if (std::find(known.begin(), known.end(), c) == known.end()) return Usage("compare: unknown codec '" + c + "'");
    }
    const splinemesh::Status s = splinemesh::RunCompareCommand(cmp, std::cout);
    return s.ok() ? kExitOk : Fail(s);
  }
  if (validate->parsed()) {
    if (list_issues) {
      std::cout << splinemesh::validator::IssueCatalogMarkdown();
      return kExitOk;
    }
    if (validate_input.empty()) return Usage("validate: an input file is required");
    namespace v = splinemesh::validator;
    v::ValidateOptions options;
    options.resource_root = resource_root;
    options.core_rules = !no_core;
    options.node = node;
    options.khronos_validator = khronos_dir;
    options.ignored_issues = ignored;
    options.only_issues = only;
    options.max_issues = max_issues;
    for (const std::string& o : overrides) {
      const size_t eq = o.find('=');
      const std::string level = eq == std::string::npos ? "" : o.substr(eq + 1);
      const std::map<std::string, v::Severity> kLevels = {{"error", v::Severity::kError},
                                                          {"warning", v::Severity::kWarning},
                                                          {"information", v::Severity::kInformation},
                                                          {"info", v::Severity::kInformation},
                                                          {"hint", v::Severity::kHint}};
      if (eq == 0 || kLevels.count(level) == 0) {
        return Usage("validate: --severity takes CODE=error|warning|information|hint, not '" + o + "'");
      }
      options.severity_overrides.emplace_back(o.substr(0, eq), kLevels.at(level));
    }
    auto report = v::ValidateFile(validate_input, options);
    if (!report.ok()) return Fail(report.status());
    std::cout << (validate_json ? v::ReportToJson(*report) + "\n" : v::ReportToText(*report));
    if (v::HasErrors(*report)) return kExitBadInput;
    if (require_core && report->core.state != v::CoreCheck::State::kChecked) return kExitCoreNotChecked;
    return kExitOk;
  }
  return kExitUsage;
}
