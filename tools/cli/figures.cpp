// See figures.hpp.
#include "figures.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <system_error>
#include <vector>

#include "shell_quote.hpp"

namespace interphase::cli {

namespace fs = std::filesystem;

namespace {

/// Debian's python3 (matplotlib comes from its packages); another python3 on PATH may lack it.
std::string python() { return fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3"; }

}  // namespace

fs::path plot_directory() {
  if (const char* env = std::getenv("INTERPHASE_PLOT_DIR"); env != nullptr && *env != '\0') return env;
  // The installed tree this code came from: PREFIX/bin/interphase, or the Python module
  // PREFIX/lib/python3/dist-packages/interphase/_interphase*.so, which dladdr names (the
  // process is then python3's).
  std::vector<fs::path> prefixes;
  std::error_code ec;
  if (const fs::path exe = fs::read_symlink("/proc/self/exe", ec); !ec)
    prefixes.push_back(exe.parent_path().parent_path());
  Dl_info info{};
  if (::dladdr(reinterpret_cast<void*>(&plot_directory), &info) != 0 && info.dli_fname != nullptr) {
    const fs::path module = fs::weakly_canonical(info.dli_fname, ec);
    prefixes.push_back(module.parent_path().parent_path().parent_path().parent_path().parent_path());
  }
  for (const fs::path& prefix : prefixes) {
    const fs::path installed = prefix / "share" / "interphase" / "plot";
    if (fs::exists(installed / "interface_shear.py", ec)) return installed;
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
