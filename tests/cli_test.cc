// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// The splinemesh executable: exit status 0 on success, 1 on bad input, 2 on
// bad usage; --help for every subcommand.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sys/wait.h>

#include <nlohmann/json.hpp>

#include "khronos_validator.h"
#include "mesh_io.h"
#include "test_meshes.h"
#include "test_paths.h"

namespace splinemesh {
namespace {

namespace fs = std::filesystem;

int RunCli(const std::string& args) {
  const std::string cmd = std::string(SPLINEMESH_CLI) + " " + args + " > /dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

// Runs the CLI with its standard output in `out`.
int RunCliTo(const std::string& args, const std::string& out) {
  const std::string cmd = std::string(SPLINEMESH_CLI) + " " + args + " > " + out + " 2>/dev/null";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    // One directory per test: ctest runs them in parallel processes.
    dir_ = (fs::temp_directory_path() /
            ("splinemesh_cli_test_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name())))
               .string();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    MeshData m;
    const Mesh t = test::Torus(24, 12);
    m.positions = t.positions;
    m.indices = t.indices;
    ASSERT_TRUE(WriteMeshFile(dir_ + "/torus.obj", m).ok());
  }
  std::string dir_;
};

TEST_F(Cli, HelpAndUsage) {
  EXPECT_EQ(RunCli("--help"), 0);
  for (const char* sub : {"encode", "decode", "info", "validate", "compare"}) EXPECT_EQ(RunCli(std::string(sub) + " --help"), 0) << sub;
  EXPECT_EQ(RunCli(""), 2);
  EXPECT_EQ(RunCli("frobnicate"), 2);
  EXPECT_EQ(RunCli("encode " + dir_ + "/torus.obj"), 2);                      // missing output
  EXPECT_EQ(RunCli("encode " + dir_ + "/torus.obj " + dir_ + "/x.obj"), 2);  // not a glTF output
  EXPECT_EQ(RunCli("encode " + dir_ + "/torus.obj " + dir_ + "/x.glb --qp 0"), 2);
  EXPECT_EQ(RunCli("encode " + dir_ + "/torus.obj " + dir_ + "/x.glb --qp 17"), 2);
  EXPECT_EQ(RunCli("encode " + dir_ + "/torus.obj " + dir_ + "/x.glb --mode nope"), 2);
  EXPECT_EQ(RunCli("decode " + dir_ + "/torus.obj " + dir_ + "/x.glb"), 2);    // not a glTF input
  // Rate and error goals exclude each other; errors are fractions in (0, 1].
  EXPECT_EQ(RunCli("encode " + dir_ + "/torus.obj " + dir_ + "/x.glb --bytes 900 --max-error 0.01"), 2);
  EXPECT_EQ(RunCli("encode " + dir_ + "/torus.obj " + dir_ + "/x.glb --bytes 900 --bpv 3"), 2);
  EXPECT_EQ(RunCli("encode " + dir_ + "/torus.obj " + dir_ + "/x.glb --max-error 2"), 2);
  // --layer-bpv places mode bspline's layers and sets the size itself.
  EXPECT_EQ(RunCli("encode " + dir_ + "/torus.obj " + dir_ + "/x.glb --layer-bpv 4,8"), 2);  // mode auto
  EXPECT_EQ(RunCli("encode " + dir_ + "/torus.obj " + dir_ + "/x.glb --mode bspline --layer-bpv 4,8 --bpv 8"), 2);
  EXPECT_EQ(RunCli("encode " + dir_ + "/torus.obj " + dir_ + "/x.glb --mode bspline --layer-bpv 4,8 --layers 2"), 2);
  // --layer-error places them by error (mode bspline), alone.
  EXPECT_EQ(RunCli("encode " + dir_ + "/torus.obj " + dir_ + "/x.glb --layer-error 0.04,0.02"), 2);  // mode auto
  EXPECT_EQ(RunCli("encode " + dir_ + "/torus.obj " + dir_ + "/x.glb --mode bspline --layer-error 0.04,0.02 --bpv 8"), 2);
  EXPECT_EQ(RunCli("encode " + dir_ + "/torus.obj " + dir_ + "/x.glb --mode bspline --layer-error 0.04,0.02 --layer-bpv 4,8"), 2);
  EXPECT_EQ(RunCli("encode " + dir_ + "/torus.obj " + dir_ + "/x.glb --mode bspline --layer-error 0.02,0.04"), 2);  // rising
  const std::string log = dir_ + "/layer_error.txt";
  EXPECT_EQ(RunCliTo("encode " + dir_ + "/torus.obj " + dir_ + "/x.glb --mode bspline --layer-error 0.04,0.02", log), 0);
  std::ifstream l(log);
  const std::string text((std::istreambuf_iterator<char>(l)), {});
  EXPECT_NE(text.find("layers by error"), std::string::npos) << text;  // compressed, not left as it was
  // A bound no plain stream reaches is an error, not an uncompressed file.
  EXPECT_EQ(RunCli("encode " + dir_ + "/torus.obj " + dir_ + "/x.glb --mode bspline --layer-error 0.5,0.0000001"), 1);
}

// A decode of more than 200,000 vertices runs the command again with
// glibc's huge-page tunable (converter/main.cc): it prints its report once
// and writes the same file as a run that may not run again.
TEST_F(Cli, LargeDecodeRunsOnceAndWritesTheSame) {
  MeshData m;
  const Mesh t = test::Torus(500, 420);  // 210,000 vertices
  m.positions = t.positions;
  m.indices = t.indices;
  ASSERT_TRUE(WriteMeshFile(dir_ + "/big.obj", m).ok());
  ASSERT_EQ(RunCli("encode " + dir_ + "/big.obj " + dir_ + "/big.glb --mode tg --no-check -q"), 0);
  const std::string log = dir_ + "/log.txt";
  ASSERT_EQ(RunCliTo("decode " + dir_ + "/big.glb " + dir_ + "/again.ply", log), 0);
  const std::string once = "SPLINEMESH_NO_REEXEC=1 " + std::string(SPLINEMESH_CLI) + " decode " + dir_ +
                           "/big.glb " + dir_ + "/once.ply > /dev/null 2>&1";
  ASSERT_EQ(std::system(once.c_str()), 0);
  std::ifstream a(dir_ + "/again.ply", std::ios::binary), b(dir_ + "/once.ply", std::ios::binary);
  const std::string sa((std::istreambuf_iterator<char>(a)), {}), sb((std::istreambuf_iterator<char>(b)), {});
  EXPECT_FALSE(sa.empty());
  EXPECT_EQ(sa, sb);
  std::ifstream l(log);
  const std::string text((std::istreambuf_iterator<char>(l)), {});
  size_t reports = 0;
  for (size_t at = text.find("splinemesh decode:"); at != std::string::npos; at = text.find("splinemesh decode:", at + 1)) {
    ++reports;
  }
  EXPECT_EQ(reports, 1u) << text;
}

TEST_F(Cli, Compare) {
  const std::string in = dir_ + "/torus.obj", out = dir_ + "/cmp";
  ASSERT_EQ(RunCli("compare " + in + " --out " + out + " --rates 3,6 --codecs splinemesh,tg,draco --jobs 1 -q"), 0);
  for (const char* f : {"results.json", "results.csv", "index.html", "renders/original.png"}) {
    EXPECT_TRUE(std::filesystem::exists(out + "/" + f)) << f;
  }
  EXPECT_EQ(RunCli("compare " + in + " --codecs draco,zip"), 2);
  EXPECT_EQ(RunCli("compare " + in + " --rates 0"), 2);
  EXPECT_EQ(RunCli("compare " + dir_ + "/missing.obj"), 1);
  EXPECT_EQ(RunCli("compare " + dir_ + "/x.txt"), 2);
}

TEST_F(Cli, GoalsAndReports) {
  const std::string in = dir_ + "/torus.obj", out = dir_ + "/g.glb", rep = dir_ + "/g.json";
  // bspline within an error: the report has every layer's surface distortion.
  ASSERT_EQ(RunCli("encode " + in + " " + out + " --mode bspline --patches 6 --grid 8 --max-error 0.03 --report " + rep),
            0);
  nlohmann::json r = nlohmann::json::parse(std::ifstream(rep));
  const auto& p = r["primitives"][0];
  EXPECT_EQ(p["mode"], "bspline");
  ASSERT_TRUE(p.contains("layers"));
  for (const auto& l : p["layers"]) {
    ASSERT_TRUE(l.contains("distortion")) << l.dump();
    EXPECT_GT(l["distortion"]["hausdorff"].get<double>(), 0.0);
  }
  EXPECT_LE(p["layers"].back()["distortion"]["hausdorff"].get<double>(), 0.03);
  EXPECT_TRUE(p["stream"]["bspline"].contains("times_ms"));
  EXPECT_TRUE(p["stream"]["bspline"].contains("patch_faces"));
  EXPECT_EQ(RunCli("validate " + out), 0);
  // tg at a rate: the largest qp that fits.
  ASSERT_EQ(RunCli("encode " + in + " " + out + " --mode tg --bytes 700 --report " + rep), 0);
  r = nlohmann::json::parse(std::ifstream(rep));
  EXPECT_LE(r["primitives"][0]["stream_bytes"].get<int>(), 700);
  EXPECT_EQ(r["primitives"][0]["mode"], "tg");
  EXPECT_TRUE(r["primitives"][0].contains("distortion"));
  // The default is auto: the report says what it chose and why.
  ASSERT_EQ(RunCli("encode " + in + " " + out + " --report " + rep), 0);
  r = nlohmann::json::parse(std::ifstream(rep));
  EXPECT_EQ(r["options"]["mode"], "auto");
  EXPECT_TRUE(r["primitives"][0].contains("choice"));
  // Goals nobody can meet are errors (exit 1), not silent misses.
  EXPECT_EQ(RunCli("encode " + in + " " + out + " --mode bspline --max-error 0.0000001 --no-refine"), 1);
  // Refinement layers take bspline below its surfaces' floor.
  ASSERT_EQ(RunCli("encode " + in + " " + out + " --mode bspline --max-error 0.00001 --report " + rep), 0);
  r = nlohmann::json::parse(std::ifstream(rep));
  EXPECT_GT(r["primitives"][0]["stream"]["bspline"]["refine_layers"].get<int>(), 0);
  EXPECT_LE(r["primitives"][0]["distortion"]["hausdorff"].get<double>(), 0.00001);
  // Explicit refinement goes with mode bspline and without a rate.
  EXPECT_EQ(RunCli("encode " + in + " " + out + " --refine-qp 10"), 2);
  EXPECT_EQ(RunCli("encode " + in + " " + out + " --mode bspline --refine-qp 10 --bpv 8"), 2);
  EXPECT_EQ(RunCli("encode " + in + " " + out + " --mode tg --bytes 20"), 1);
  EXPECT_EQ(RunCli("encode " + in + " " + out + " --mode bspline --bytes 20"), 1);
}

// --progressive keeps auto to embedded streams and the log says which a
// stream is; --tangent-ratio writes local frames (1.6) and info says so.
TEST_F(Cli, ProgressiveAndLocalFrames) {
  const std::string in = dir_ + "/torus.obj", out = dir_ + "/p.glb", log = dir_ + "/log.txt", rep = dir_ + "/p.json";
  ASSERT_EQ(RunCliTo("encode " + in + " " + out + " --progressive --bpv 16 --report " + rep, log), 0);
  nlohmann::json r = nlohmann::json::parse(std::ifstream(rep));
  EXPECT_EQ(r["primitives"][0]["mode"], "bspline");
  EXPECT_TRUE(r["primitives"][0]["progressive"].get<bool>());
  std::ifstream lf(log);
  const std::string text((std::istreambuf_iterator<char>(lf)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("progressive: "), std::string::npos) << text;
  EXPECT_EQ(RunCli("encode " + in + " " + out + " --progressive --mode tg"), 2);
  ASSERT_EQ(RunCli("encode " + in + " " + out + " --mode tg --report " + rep), 0);
  EXPECT_FALSE(nlohmann::json::parse(std::ifstream(rep))["primitives"][0]["progressive"].get<bool>());
  // Local frames.
  for (const char* bad : {"0.5", "65", "-1", "nan"}) {
    EXPECT_EQ(RunCli("encode " + in + " " + out + " --mode tg --tangent-ratio " + bad), 2) << bad;
  }
  ASSERT_EQ(RunCli("encode " + in + " " + out + " --mode tg --qp 11 --tangent-ratio 1.5"), 0);
  ASSERT_EQ(RunCliTo("info " + out, log), 0);
  std::ifstream inf(log);
  const std::string info((std::istreambuf_iterator<char>(inf)), std::istreambuf_iterator<char>());
  EXPECT_NE(info.find("qp 11, local frames, tangential step 1.5x"), std::string::npos) << info;
  EXPECT_EQ(RunCli("validate " + out), 0);
}

// Refinement layers from the command line: --refine-qp writes them, the
// report lists them after the control layers, and `decode --layers k` and
// `decode --prefix-bytes <end of layer k>` give the same mesh; the file
// validates.
TEST_F(Cli, RefinementLayersDecodeByCountAndByPrefix) {
  const std::string in = dir_ + "/torus.obj", out = dir_ + "/r.glb", rep = dir_ + "/r.json";
  ASSERT_EQ(RunCli("encode " + in + " " + out + " --mode bspline --patches 4 --grid 8 --layers 2 --refine-qp 11 "
                   "--refine-splits 1 --refine-sparse 0.01 -q --report " + rep),
            0);
  const nlohmann::json r = nlohmann::json::parse(std::ifstream(rep));
  const auto& layers = r["primitives"][0]["layers"];
  ASSERT_EQ(layers.size(), 5u);  // 2 control, sparse, cells, split
  EXPECT_EQ(layers[1]["kind"], "control");
  EXPECT_EQ(layers[2]["kind"], "refinement");
  EXPECT_EQ(r["primitives"][0]["stream"]["bspline"]["refine_layers"], 3);
  double prev = 1e300;
  for (size_t k = 0; k < layers.size(); ++k) {
    SCOPED_TRACE("layer " + std::to_string(k + 1));
    const double e = layers[k]["vertex_max_error"].get<double>();
    if (k >= 2) {
      EXPECT_LE(e, prev);
    }
    prev = e;
    const std::string a = dir_ + "/a.obj", b = dir_ + "/b.obj";
    ASSERT_EQ(RunCli("decode " + out + " " + a + " -q --layers " + std::to_string(k + 1)), 0);
    ASSERT_EQ(RunCli("decode " + out + " " + b + " -q --prefix-bytes " +
                     std::to_string(layers[k]["prefix_bytes"].get<size_t>())),
              0);
    std::ifstream fa(a), fb(b);
    const std::string sa((std::istreambuf_iterator<char>(fa)), {}), sb((std::istreambuf_iterator<char>(fb)), {});
    EXPECT_FALSE(sa.empty());
    EXPECT_EQ(sa, sb);
  }
  EXPECT_EQ(RunCli("validate " + out), 0);
  EXPECT_EQ(RunCli("encode " + in + " " + out + " --near-lossless 10 -q"), 0);
  EXPECT_EQ(RunCli("encode " + in + " " + out + " --near-lossless 10 --max-error 0.01"), 2);
}

TEST_F(Cli, EncodeDecodeInfoValidate) {
  EXPECT_EQ(RunCli("encode " + dir_ + "/torus.obj " + dir_ + "/t.glb --qp 10 --report " + dir_ + "/r.json"), 0);
  EXPECT_TRUE(fs::exists(dir_ + "/t.glb"));
  EXPECT_GT(fs::file_size(dir_ + "/r.json"), 100u);
  EXPECT_EQ(RunCli("info " + dir_ + "/t.glb"), 0);
  EXPECT_EQ(RunCli("info --json " + dir_ + "/t.glb"), 0);
  EXPECT_EQ(RunCli("validate " + dir_ + "/t.glb"), 0);
  EXPECT_EQ(RunCli("validate --json " + dir_ + "/t.glb"), 0);
  EXPECT_EQ(RunCli("decode " + dir_ + "/t.glb " + dir_ + "/t.obj"), 0);
  EXPECT_EQ(RunCli("decode " + dir_ + "/t.glb " + dir_ + "/t.gltf"), 0);
  EXPECT_EQ(RunCli("decode " + dir_ + "/t.glb " + dir_ + "/t.ply"), 0);
  EXPECT_EQ(RunCli("encode " + dir_ + "/t.gltf " + dir_ + "/t2.gltf"), 0);
}

// validate runs the core glTF rules through the Khronos validator when it can,
// says so when it cannot, and exits 3 then only with --require-core.
TEST_F(Cli, ValidateCoreRulesAndConfiguration) {
  ASSERT_EQ(RunCli("encode " + dir_ + "/torus.obj " + dir_ + "/t.glb --qp 10"), 0);
  const std::string t = dir_ + "/t.glb";
  EXPECT_EQ(RunCli("validate --node /nonexistent/node " + t), 0);
  EXPECT_EQ(RunCli("validate --require-core --node /nonexistent/node " + t), 3);
  EXPECT_EQ(RunCli("validate --require-core --khronos-validator /nonexistent " + t), 3);
  EXPECT_EQ(RunCli("validate --require-core --no-core " + t), 2);  // they exclude each other
  ASSERT_EQ(RunCliTo("validate --json --node /nonexistent/node " + t, dir_ + "/v.json"), 0);
  nlohmann::json j = nlohmann::json::parse(std::ifstream(dir_ + "/v.json"));
  EXPECT_EQ(j["info"]["coreRules"]["checked"], false);
  ASSERT_EQ(j["issues"]["messages"].size(), 1u);
  EXPECT_EQ(j["issues"]["messages"][0]["code"], "CORE_RULES_NOT_CHECKED");
  // The configuration applies to every message, ours included.
  ASSERT_EQ(RunCliTo("validate --json --node /nonexistent/node --ignore CORE_RULES_NOT_CHECKED " + t, dir_ + "/v.json"),
            0);
  j = nlohmann::json::parse(std::ifstream(dir_ + "/v.json"));
  EXPECT_EQ(j["issues"]["numWarnings"], 0);
  EXPECT_EQ(RunCli("validate --node /nonexistent/node --severity CORE_RULES_NOT_CHECKED=error " + t), 1);
  EXPECT_EQ(RunCli("validate --severity CORE_RULES_NOT_CHECKED=fatal " + t), 2);
  EXPECT_EQ(RunCli("validate --severity =error " + t), 2);
  EXPECT_EQ(RunCli("validate --max-issues -1 " + t), 2);
}

// encode checks what it wrote and lists the problems as warnings: here a
// texture bound without the TEXCOORD_0 it needs, carried from the input.
TEST_F(Cli, EncodeWarnsAboutWhatItWrites) {
  if (!test::KhronosValidatorAvailable()) {
    if (test::KhronosValidatorRequired()) FAIL() << "the Khronos glTF-Validator is required but not installed";
    GTEST_SKIP() << "node or npm gltf-validator missing";
  }
  ASSERT_EQ(RunCli("encode " + dir_ + "/torus.obj " + dir_ + "/t.glb"), 0);
  ASSERT_EQ(RunCli("decode " + dir_ + "/t.glb " + dir_ + "/plain.gltf"), 0);
  nlohmann::json g = nlohmann::json::parse(std::ifstream(dir_ + "/plain.gltf"));
  g["materials"] = {{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}};
  g["textures"] = {{{"source", 0}}};
  g["images"] = {{{"uri",
                   "data:image/png;base64,iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAYAAAAfFcSJAAAADUlEQVR42mNk+M9QDwADhgGAWjR9aw"
                   "AAAABJRU5ErkJggg=="}}};
  g["meshes"][0]["primitives"][0]["material"] = 0;
  std::ofstream(dir_ + "/in.gltf") << g.dump();
  ASSERT_EQ(RunCliTo("encode " + dir_ + "/in.gltf " + dir_ + "/o.glb --report " + dir_ + "/r.json", dir_ + "/log"),
            0);
  std::ifstream log_file(dir_ + "/log");
  const std::string log((std::istreambuf_iterator<char>(log_file)), std::istreambuf_iterator<char>());
  EXPECT_NE(log.find("warning: the output has MESH_PRIMITIVE_TOO_FEW_TEXCOORDS (error) at /meshes/0/primitives/0"),
            std::string::npos)
      << log;
  const nlohmann::json r = nlohmann::json::parse(std::ifstream(dir_ + "/r.json"));
  ASSERT_TRUE(r.contains("output_check")) << r.dump(1);
  EXPECT_EQ(r["output_check"]["core_rules_checked"], true);
  EXPECT_GE(r["output_check"]["issues"]["numErrors"], 1);
  // Without the check, nothing is said.
  ASSERT_EQ(RunCliTo("encode --no-check " + dir_ + "/in.gltf " + dir_ + "/o.glb --report " + dir_ + "/r.json",
                     dir_ + "/log"),
            0);
  EXPECT_FALSE(nlohmann::json::parse(std::ifstream(dir_ + "/r.json")).contains("output_check"));
}

// The security corpus (validator/test/corpus/security): every command refuses
// a resource outside the root, naming its URI; with --keep-external an image
// stays a reference, and no output holds a byte of what the URIs name.
TEST_F(Cli, SecurityCorpusReadsNothingOutsideTheRoot) {
  const std::string corpus = test::SourceDir() + "/validator/test/corpus/security";
  const char kSecret[] = "SPLINEMESH-CORPUS-SECRET";
  auto contains_secret = [&](const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    return bytes.find(kSecret) != std::string::npos;
  };
  int cases = 0;
  for (const auto& entry : fs::directory_iterator(corpus + "/root")) {
    const std::string in = entry.path().string();
    if (entry.path().extension() != ".gltf") continue;
    SCOPED_TRACE(in);
    ++cases;
    const bool image = entry.path().filename().string().rfind("image_", 0) == 0;
    const std::string err = dir_ + "/err";
    const std::string cmd = std::string(SPLINEMESH_CLI) + " encode " + in + " " + dir_ + "/o.glb > /dev/null 2> " + err;
    const int rc = std::system(cmd.c_str());
    EXPECT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) == 1);
    std::ifstream ef(err);
    const std::string message((std::istreambuf_iterator<char>(ef)), std::istreambuf_iterator<char>());
    EXPECT_NE(message.find("URI '"), std::string::npos) << message;
    EXPECT_EQ(RunCli("info " + in), 1);
    EXPECT_EQ(RunCli("decode " + in + " " + dir_ + "/d.glb"), 1);
    EXPECT_EQ(RunCli("encode --keep-external " + in + " " + dir_ + "/k.glb"), image ? 0 : 1);
    EXPECT_EQ(RunCli("encode --keep-external " + in + " " + dir_ + "/k.gltf"), image ? 0 : 1);
    for (const auto& written : fs::directory_iterator(dir_)) {
      EXPECT_FALSE(contains_secret(written.path().string())) << written.path();
    }
  }
  EXPECT_GE(cases, 9);
  // A legitimate ../ inside a widened root.
  const std::string shared = corpus + "/scenes/shared_texture.gltf";
  EXPECT_EQ(RunCli("encode --no-check " + shared + " " + dir_ + "/s.glb"), 1);
  EXPECT_EQ(RunCli("encode --no-check --resource-root " + corpus + " " + shared + " " + dir_ + "/s.glb"), 0);
}

// info --json reports what the stream holds, as the encoder's report does.
TEST_F(Cli, InfoReadsTheStructureOffTheStream) {
  const std::string in = dir_ + "/torus.obj", out = dir_ + "/b.glb", rep = dir_ + "/b.json", info = dir_ + "/i.json";
  ASSERT_EQ(RunCli("encode " + in + " " + out + " --mode bspline --patches 6 --grid 8 --report " + rep), 0);
  ASSERT_EQ(RunCliTo("info --json " + out, info), 0);
  const nlohmann::json r = nlohmann::json::parse(std::ifstream(rep))["primitives"][0]["stream"];
  const nlohmann::json i = nlohmann::json::parse(std::ifstream(info))["primitives"][0]["stream"];
  for (const char* key : {"splits", "merges", "jumps", "components", "dummy_vertices", "welded_vertices"}) {
    EXPECT_EQ(i[key], r[key]) << key;
  }
  EXPECT_GT(r["merges"].get<int>(), 0);  // a torus needs a merge
  for (const char* key : {"patches", "grid", "cut_paths", "cut_edges", "tg_components", "patch_faces", "patch_boundary",
                          "layer_codestream_bytes"}) {
    EXPECT_EQ(i["bspline"][key], r["bspline"][key]) << key;
  }
  EXPECT_GT(r["bspline"]["cut_paths"].get<int>(), 0);  // the torus patches need cuts
  // What only the encoder knows is not made up.
  EXPECT_FALSE(i["bspline"].contains("times_ms"));
  EXPECT_FALSE(i["bspline"].contains("patch_fit_max_error"));
}

TEST_F(Cli, BadInputIsExitOne) {
  EXPECT_EQ(RunCli("encode " + dir_ + "/missing.obj " + dir_ + "/x.glb"), 1);
  std::ofstream(dir_ + "/junk.glb") << "glTF this is not a binary glTF";
  EXPECT_EQ(RunCli("decode " + dir_ + "/junk.glb " + dir_ + "/x.gltf"), 1);
  EXPECT_EQ(RunCli("info " + dir_ + "/junk.glb"), 1);
  EXPECT_EQ(RunCli("validate " + dir_ + "/junk.glb"), 1);
  std::ofstream(dir_ + "/bad.obj") << "v 0 0 0\nf 1 2 3\n";
  EXPECT_EQ(RunCli("encode " + dir_ + "/bad.obj " + dir_ + "/x.glb"), 1);
  // A stream whose bytes were damaged: decode fails cleanly.
  ASSERT_EQ(RunCli("encode " + dir_ + "/torus.obj " + dir_ + "/t.glb"), 0);
  std::fstream f(dir_ + "/t.glb", std::ios::in | std::ios::out | std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const size_t at = bytes.find("SPLM");
  ASSERT_NE(at, std::string::npos);
  bytes[at + 4] = 9;  // unknown major version
  f.seekp(0);
  f.write(bytes.data(), std::streamsize(bytes.size()));
  f.close();
  EXPECT_EQ(RunCli("decode " + dir_ + "/t.glb " + dir_ + "/x.gltf"), 1);
  EXPECT_EQ(RunCli("validate " + dir_ + "/t.glb"), 1);
}


// External resources are read only inside the resource root (the input's
// folder by default): a `..` that leaves it, an absolute path, a file: or
// http: URI, a percent-encoded escape and a symbolic link that points out
// are refused with exit 1 by encode, decode and info, and the validator
// does not read such a buffer; `--resource-root` admits a `../textures/`
// beside the scene, `--keep-external` keeps an outside image as a reference.
// No output ever holds the outside file's bytes.
TEST_F(Cli, ResourcesStayInsideTheRoot) {
  const fs::path root = fs::path(dir_) / "root", scenes = root / "scenes";
  fs::create_directories(scenes);
  fs::create_directories(root / "textures");
  const std::string secret = "SECRET-BYTES-0123456789";
  std::ofstream(fs::path(dir_) / "secret.txt") << secret;
  std::ofstream(fs::path(dir_) / "secret.bin") << secret << secret;
  // A PNG signature and a few bytes: the image's content is carried, not decoded.
  const std::string png = std::string("\x89PNG\r\n\x1a\n", 8) + "WOOD-TEXTURE";
  std::ofstream(root / "textures" / "wood.png", std::ios::binary) << png;
  {
    // One triangle: positions (36 bytes) and indices (6 bytes, padded to 8).
    std::ofstream b(scenes / "tri.bin", std::ios::binary);
    const float pos[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    const uint16_t idx[4] = {0, 1, 2, 0};
    b.write(reinterpret_cast<const char*>(pos), sizeof pos);
    b.write(reinterpret_cast<const char*>(idx), sizeof idx);
  }
  auto scene = [&](const std::string& image_uri, const std::string& buffer_uri) {
    const std::string path = (scenes / "scene.gltf").string();
    std::ofstream(path) << R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],)"
                        << R"("meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1,"material":0}]}],)"
                        << R"("materials":[{"pbrMetallicRoughness":{"baseColorTexture":{"index":0}}}],)"
                        << R"("textures":[{"source":0}],"images":[{"uri":")" << image_uri << R"("}],)"
                        << R"("buffers":[{"uri":")" << buffer_uri << R"(","byteLength":44}],)"
                        << R"("bufferViews":[{"buffer":0,"byteLength":36},{"buffer":0,"byteOffset":36,"byteLength":6}],)"
                        << R"("accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3",)"
                        << R"("min":[0,0,0],"max":[1,1,0]},{"bufferView":1,"componentType":5123,"count":3,"type":"SCALAR"}]})";
    return path;
  };
  auto read = [](const std::string& p) {
    std::ifstream f(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  };
  const std::string out = dir_ + "/out.glb";
  const std::string wood = "../textures/wood.png";
  // Beside the scene: refused by default, read inside a widened root.
  std::string in = scene(wood, "tri.bin");
  EXPECT_EQ(RunCli("encode " + in + " " + out), 1);
  EXPECT_EQ(RunCli("info " + in), 1);
  EXPECT_EQ(RunCli("decode " + in + " " + dir_ + "/d.glb"), 1);
  ASSERT_EQ(RunCli("encode " + in + " " + out + " --resource-root " + root.string()), 0);
  EXPECT_NE(read(out).find("WOOD-TEXTURE"), std::string::npos) << "the texture is embedded";
  EXPECT_EQ(RunCli("decode " + in + " " + dir_ + "/d.gltf --resource-root " + root.string()), 0);
  EXPECT_TRUE(fs::exists(dir_ + "/wood.png")) << "written beside the output by name, not at ../textures/";
  // Outside every root.
  fs::create_symlink(fs::path(dir_) / "secret.txt", scenes / "link.png");
  const std::string outside[] = {"../../secret.txt", "..%2F..%2Fsecret.txt", (fs::path(dir_) / "secret.txt").string(),
                                 "file://" + (fs::path(dir_) / "secret.txt").string(), "http://example.com/x.png",
                                 "link.png"};
  for (const std::string& uri : outside) {
    SCOPED_TRACE(uri);
    in = scene(uri, "tri.bin");
    fs::remove(out);
    EXPECT_EQ(RunCli("encode " + in + " " + out + " --resource-root " + root.string()), 1);
    EXPECT_FALSE(fs::exists(out));
    EXPECT_EQ(RunCli("info " + in + " --resource-root " + root.string()), 1);
    // Kept as a reference on request: the output names it and holds none of it.
    ASSERT_EQ(RunCli("encode " + in + " " + out + " --keep-external"), 0);
    const std::string bytes = read(out);
    EXPECT_EQ(bytes.find(secret), std::string::npos);
    EXPECT_NE(bytes.find("\"uri\""), std::string::npos);
  }
  // A buffer outside the root is refused even with --keep-external.
  in = scene(wood, "../../secret.bin");
  EXPECT_EQ(RunCli("encode " + in + " " + out + " --keep-external --resource-root " + root.string()), 1);
  // The validator reads a stream's buffer only inside the root: a copy of
  // a compressed .gltf one folder down, its buffer at "../".
  fs::create_directories(dir_ + "/enc/sub");
  ASSERT_EQ(RunCli("encode " + dir_ + "/torus.obj " + dir_ + "/enc/x.gltf"), 0);
  std::string text = read(dir_ + "/enc/x.gltf");
  const size_t at = text.find("\"x.bin\"");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 7, "\"../x.bin\"");
  std::ofstream(dir_ + "/enc/sub/y.gltf") << text;
  ASSERT_EQ(RunCliTo("validate " + dir_ + "/enc/sub/y.gltf --json", dir_ + "/v.json"), 1);
  EXPECT_NE(read(dir_ + "/v.json").find("outside the resource root"), std::string::npos);
  EXPECT_EQ(RunCli("validate " + dir_ + "/enc/sub/y.gltf --resource-root " + dir_ + "/enc"), 0);
}

}  // namespace
}  // namespace splinemesh
