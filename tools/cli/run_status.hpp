// A run's progress as a small JSON file (`interphase run --status-file FILE`), for the sweep
// runner and schedulers to read while the run goes on:
//   {"stage": "shearing", "shear_mm": 2.1, "of_mm": 6.3}
// stage is "preparing", "shearing", "stopped", "unstable" or "finished". Rewritten whole (renamed into
// place) at most every two seconds, and at each change of stage.
#pragma once

#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>

#include "interphase/core/io/atomic_file.hpp"
#include "json_file.hpp"

namespace interphase::cli {

struct RunStatus {
  std::string stage;
  double shear_mm = 0.0, of_mm = 0.0;
};

class RunStatusFile {
 public:
  /// An empty path writes nothing.
  explicit RunStatusFile(std::filesystem::path file) : file_(std::move(file)) {}

  void update(const RunStatus& s) {
    if (file_.empty()) return;
    const auto now = std::chrono::steady_clock::now();
    if (s.stage == last_stage_ && now - last_ < std::chrono::seconds(2)) return;
    last_ = now;
    last_stage_ = s.stage;
    const nlohmann::json j{{"stage", s.stage}, {"shear_mm", s.shear_mm}, {"of_mm", s.of_mm}};
    io::write_file_atomically(file_, j.dump() + "\n");
  }

 private:
  std::filesystem::path file_;
  std::string last_stage_;
  std::chrono::steady_clock::time_point last_{};
};

/// The status a run last wrote to `file`, or nullopt if there is none (yet) or it is unreadable.
inline std::optional<RunStatus> read_run_status(const std::filesystem::path& file) {
  const nlohmann::json j = try_read_json_file<nlohmann::json>(file);
  if (!j.is_object()) return std::nullopt;
  RunStatus s;
  s.stage = j.value("stage", "");
  s.shear_mm = j.value("shear_mm", 0.0);
  s.of_mm = j.value("of_mm", 0.0);
  return s;
}

}  // namespace interphase::cli
