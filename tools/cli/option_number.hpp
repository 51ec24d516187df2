// Numbers given as option values (`--phi 30`, `--spacing 0.25d50`): the whole text must be one
// decimal number, else an InputError naming the option. One reader for every command.
#pragma once

#include <charconv>
#include <cmath>
#include <string>
#include <string_view>
#include <system_error>

#include "interphase/core/error.hpp"

namespace interphase::cli {

/// The whole of `text` as a number (an optional sign, digits, a point, an exponent; "nan" and
/// "inf" are read and left to the caller's range check). `expected`, when given, is shown in
/// the error: `--phi: not a number: "abc" (expected an angle in degrees, e.g. 30 or 4.9)`.
inline double option_number(std::string_view option, std::string_view text, std::string_view expected = {}) {
  std::string_view digits = text;
  if (digits.starts_with('+')) digits.remove_prefix(1);  // from_chars takes '-' but not '+'
  double value = 0.0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  const bool whole = !digits.empty() && end == digits.data() + digits.size();
  if (ec == std::errc::invalid_argument || !whole || (text.starts_with('+') && digits.starts_with('-')))
    throw InputError(std::string(option) + ": not a number: \"" + std::string(text) + "\"" +
                     (expected.empty() ? "" : " (expected " + std::string(expected) + ")"));
  if (ec == std::errc::result_out_of_range)
    throw InputError(std::string(option) + ": out of range of a double: \"" + std::string(text) + "\"");
  return value;
}

/// The same, and it must be positive and finite.
inline double positive_option_number(std::string_view option, std::string_view text, std::string_view expected = {}) {
  const double v = option_number(option, text, expected);
  if (!(v > 0.0) || !std::isfinite(v))
    throw InputError(std::string(option) + ": must be a positive number, got " + std::string(text));
  return v;
}

}  // namespace interphase::cli
