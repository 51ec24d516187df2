// libFuzzer target: the snapshot CSV reader (core/io/snapshot_reader.hpp) on arbitrary bytes.
// Bad input must end in an InputError; anything else is a bug.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "interphase/core/error.hpp"
#include "interphase/core/io/snapshot_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)interphase::io::parse_snapshot_csv(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.csv");
  } catch (const interphase::InputError&) {
  }
  return 0;
}
