// What the command-line tests share: a temporary directory, the small generic scene whose line
// numbers the input tests cite, interphase_main run in-process with its output captured, and the
// small interface shear test.
#pragma once

#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "cli.hpp"

namespace interphase::cli_testing {

namespace fs = std::filesystem;
using Catch::Matchers::Contains;

/// A fresh, empty directory for one test, removed afterwards.
class TempDir {
 public:
  TempDir() {
    static std::atomic<unsigned> counter{0};
    const auto stamp = std::chrono::steady_clock::now().time_since_epoch().count();
    path_ = fs::temp_directory_path() / ("interphase-test-cli-" + std::to_string(std::random_device{}()) + "-" +
                                         std::to_string(stamp) + "-" + std::to_string(counter++));
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const fs::path& path() const { return path_; }
  fs::path write(const std::string& name, const std::string& text) const {
    const fs::path p = path_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }

 private:
  fs::path path_;
};

// The line numbers in the expectations below refer to this scene: `head` is lines 1-25,
// `inline_particles` lines 26-40, `tail` lines 41-46.
inline const std::string head = R"([model]
rolling = "none"
damping_normal = 0.2
gravity = [0.0, -9.81]

[[materials]]
name = "sand"
density = 2650.0
shear_modulus = 29.0e9
poisson = 0.3

[[materials]]
name = "steel"
density = 7800
shear_modulus = 79e9
poisson = 0.28

[[friction]]
pair = ["sand", "sand"]
sliding = 0.5

[[friction]]
pair = ["steel", "sand"]
sliding = 0.9

)";
inline const std::string inline_particles = R"([[particles]]
id = 1
x = 0.0
y = 0.001
radius = 0.0005
material = "sand"

[[particles]]
id = 2
x = 0.002
y = 0.001
radius = 0.0006
vx = 0.1
material = "sand"

)";
inline const std::string tail = R"([[walls]]
points = [[-0.1, 0.0], [0.0, 0.0], [0.1, 0.0]]
material = "steel"

[time]
steps = 100
)";
inline const std::string base = head + inline_particles + tail;
inline const std::string csv_scene = head + "[particles_file]\npath = \"p.csv\"\n\n" + tail;  // lines 26-27

/// `text` with the first occurrence of `from` replaced by `to`.
inline std::string edit(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

/// Runs interphase_main with `args`, capturing stdout and stderr.
struct MainResult {
  int status;
  std::string out, err;
};
inline MainResult run_main(std::vector<std::string> args) {
  args.insert(args.begin(), "interphase");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::ostringstream out, err;
  auto* old_out = std::cout.rdbuf(out.rdbuf());
  auto* old_err = std::cerr.rdbuf(err.rdbuf());
  int status = -1;
  try {
    status = interphase::cli::interphase_main(static_cast<int>(args.size()), argv.data());
  } catch (...) {
    std::cout.rdbuf(old_out);
    std::cerr.rdbuf(old_err);
    throw;
  }
  std::cout.rdbuf(old_out);
  std::cerr.rdbuf(old_err);
  return {status, out.str(), err.str()};
}

/// The text of a file.
inline std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// tests/cli/tiny-shear.toml: the small interface shear test (about 10 s a run).
inline std::string tiny_shear() { return slurp(INTERPHASE_TINY_SHEAR); }

}  // namespace interphase::cli_testing
