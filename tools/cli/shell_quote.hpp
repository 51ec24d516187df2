// A string as one single-quoted POSIX shell word, for commands and job scripts we write.
#pragma once

#include <string>

namespace interphase::cli {

inline std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (const char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace interphase::cli
