// See figures.hpp.
#include "figures.hpp"

#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <system_error>

#include "shell_quote.hpp"

namespace interphase::cli {

namespace fs = std::filesystem;

namespace {

/// Debian's python3 (matplotlib comes from its packages); another python3 on PATH may lack it.
std::string python() { return fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3"; }

}  // namespace

fs::path plot_directory() {
  if (const char* env = std::getenv("INTERPHASE_PLOT_DIR"); env != nullptr && *env != '\0') return env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share" / "interphase" / "plot";
    if (fs::exists(installed / "interface_shear.py")) return installed;
  }
  return INTERPHASE_SOURCE_PLOT_DIR;
}

bool run_plot_script(const std::string& name, const fs::path& run_dir, std::ostream& out) {
  const fs::path script = plot_directory() / name;
  if (!fs::exists(script)) {
    std::cerr << "interphase: warning: figures not drawn: " << script.string()
              << " not found (set INTERPHASE_PLOT_DIR)\n";
    return false;
  }
  const std::string command =
      "MPLBACKEND=Agg " + python() + " " + shell_quote(script.string()) + " " + shell_quote(run_dir.string()) + " 2>&1";
  std::FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) {
    std::cerr << "interphase: warning: figures not drawn: cannot start " << python() << "\n";
    return false;
  }
  std::string text;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), static_cast<int>(buf.size()), pipe) != nullptr) text += buf.data();
  const int status = ::pclose(pipe);
  if (status != 0) {
    std::cerr << "interphase: warning: figures not drawn (" << script.filename().string()
              << " failed; is python3-matplotlib installed?):\n"
              << text;
    return false;
  }
  out << text;
  return true;
}

}  // namespace interphase::cli
