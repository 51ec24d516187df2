// Grid options shared by the commands that compute fields on a grid (`strain`, `fields`):
// lengths in metres or as multiples of D50 ("0.25d50"), and the spacing DX[,DY].
#pragma once

#include <string>
#include <string_view>

#include "interphase/core/error.hpp"
#include "interphase/core/strain/spacing.hpp"
#include "option_number.hpp"

namespace interphase::cli {

/// A length: a number of metres, or a multiple of D50 written "0.25d50".
struct Length {
  double value;
  bool in_d50;
};

inline Length parse_length(std::string_view option, std::string_view text) {
  const bool d50 = text.size() > 3 && (text.ends_with("d50") || text.ends_with("D50"));
  const std::string_view number = d50 ? text.substr(0, text.size() - 3) : text;
  return {positive_option_number(option, number, "a length in m, or a multiple of D50 such as 0.25d50"), d50};
}

inline strain::Spacing parse_spacing(const std::string& text) {
  if (text.empty()) return strain::RelativeSpacing{};
  const auto comma = text.find(',');
  const Length dx = parse_length("--spacing", std::string_view(text).substr(0, comma));
  const Length dy =
      comma == std::string::npos ? dx : parse_length("--spacing", std::string_view(text).substr(comma + 1));
  if (dx.in_d50 != dy.in_d50)
    throw InputError("--spacing: give both spacings in m or both in D50, got \"" + text + "\"");
  if (dx.in_d50) return strain::RelativeSpacing{dx.value, dy.value};
  return strain::AbsoluteSpacing{dx.value, dy.value};
}

}  // namespace interphase::cli
