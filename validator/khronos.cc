// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
#include "khronos.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <signal.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <thread>
#include <filesystem>
#include <fstream>
#include <iterator>

extern char** environ;

namespace splinemesh::validator {

namespace {

namespace fs = std::filesystem;

// A folder only this process uses, removed when the object goes.
class TempDir {
 public:
  TempDir() {
    std::error_code ec;
    std::string pattern = (fs::temp_directory_path(ec) / "splinemesh-validate-XXXXXX").string();
    if (ec) pattern = "/tmp/splinemesh-validate-XXXXXX";
    if (mkdtemp(pattern.data()) != nullptr) path_ = pattern;
  }
  ~TempDir() {
    std::error_code ec;
    if (!path_.empty()) fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

bool WriteFile(const std::string& path, const uint8_t* data, size_t size) {
  std::ofstream out(path, std::ios::binary);
  if (size > 0) out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  return bool(out);
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::string FirstLines(const std::string& text, size_t max_chars) {
  std::string t = text.substr(0, max_chars);
  while (!t.empty() && (t.back() == '\n' || t.back() == ' ')) t.pop_back();
  for (char& c : t) {
    if (c == '\n') c = ' ';
  }
  return t;
}

}  // namespace

bool RunKhronosValidator(const KhronosRun& run, Json* report, std::string* why) {
  std::error_code ec;
  const std::string script = (fs::path(run.validator_dir) / "report.js").string();
  if (run.validator_dir.empty() || !fs::exists(script, ec) ||
      !fs::exists(fs::path(run.validator_dir) / "node_modules" / "gltf-validator" / "package.json", ec)) {
    *why = "the Khronos glTF-Validator is not installed in '" + run.validator_dir + "' (run: npm ci --prefix " +
           (run.validator_dir.empty() ? std::string("tools/gltf-validator") : run.validator_dir) + ")";
    return false;
  }
  TempDir dir;
  if (dir.path().empty()) {
    *why = "no temporary folder for the decoded copy could be made";
    return false;
  }
  const std::string asset = dir.path() + "/" + (run.file_name.empty() ? "asset.gltf" : run.file_name);
  Json resources = Json::object();
  for (const auto& [uri, r] : run.resources) {
    resources[uri] = r.path.empty() ? Json{{"error", r.error}} : Json{{"path", r.path}};
  }
  int n = 0;
  bool written = WriteFile(asset, run.data, run.size);
  for (const auto& [uri, bytes] : run.extra_files) {
    const std::string path = dir.path() + "/extra-" + std::to_string(n++) + ".bin";
    written = written && WriteFile(path, bytes->data(), bytes->size());
    resources[uri] = Json{{"path", path}};
  }
  const std::string list = dir.path() + "/resources.json";
  const std::string text = resources.dump(-1, ' ', false, Json::error_handler_t::replace);
  written = written && WriteFile(list, reinterpret_cast<const uint8_t*>(text.data()), text.size());
  if (!written) {
    *why = "cannot write the decoded copy to '" + dir.path() + "'";
    return false;
  }

  const std::string out_path = dir.path() + "/report.json", err_path = dir.path() + "/stderr.txt";
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_addopen(&actions, 2, err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
#if defined(__GLIBC__) && (__GLIBC__ > 2 || (__GLIBC__ == 2 && __GLIBC_MINOR__ >= 34))
  posix_spawn_file_actions_addclosefrom_np(&actions, 3);  // nothing else of ours is inherited
#endif
  std::vector<std::string> args = {run.node, script, asset, list};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, run.node.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) {
    *why = "'" + run.node + "' could not be started (" + std::strerror(spawned) +
           "); install Node.js or give its path with --node";
    return false;
  }
  int status = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(run.timeout_seconds);
  for (;;) {
    const pid_t done = waitpid(pid, &status, WNOHANG);
    if (done == pid) break;
    if (done < 0 && errno != EINTR) {
      *why = "lost the Khronos validator process: " + std::string(std::strerror(errno));
      return false;
    }
    if (std::chrono::steady_clock::now() > deadline) {
      kill(pid, SIGKILL);
      while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
      }
      *why = "the Khronos glTF-Validator did not finish within " + std::to_string(run.timeout_seconds) + " s";
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    *why = "the Khronos glTF-Validator failed (" +
           (WIFEXITED(status) ? "exit status " + std::to_string(WEXITSTATUS(status)) : std::string("killed")) +
           "): " + FirstLines(ReadText(err_path), 300);
    return false;
  }
  *report = Json::parse(ReadText(out_path), nullptr, false);
  if (report->is_discarded() || !report->is_object()) {
    *why = "the Khronos glTF-Validator wrote no report: " + FirstLines(ReadText(err_path), 300);
    return false;
  }
  return true;
}

}  // namespace splinemesh::validator
