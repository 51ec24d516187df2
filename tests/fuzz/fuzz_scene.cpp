// libFuzzer target: the scene loader (tools/scene: scene_loader.cpp and the schemas beside it)
// on arbitrary bytes. Bad input must end in an InputError; any other exception, a crash or a
// sanitizer report is a bug.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "interphase/core/error.hpp"
#include "scene_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // load_scene reads a file (particles_file and profile paths are relative to it).
  static const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("interphase-fuzz-scene-" + std::to_string(::getpid()) + ".toml");
  std::ofstream(file, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  try {
    (void)interphase::cli::load_scene(file);
  } catch (const interphase::InputError&) {
  }
  return 0;
}
