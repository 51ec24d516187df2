// Closeness of two numbers, for CHECK_THAT and REQUIRE_THAT: within_abs(target, margin) and
// within_rel(target, tolerance) accept what Catch's WithinAbs and WithinRel accept, and their
// failure message shows both values to every digit, the tolerance and the difference (Catch's
// own prints ten digits or six, too few to see a miss at 1e-12). It needs Catch2 2.13 and
// nothing of interphase, so that any test may use it: link interphase_test_support and
// include "closeness.hpp".
//
//   CHECK_THAT(got.duration, within_rel(expected.duration, 0.01));   // |a - b| <= 0.01 max(|a|, |b|)
//   CHECK_THAT(e.xx, within_abs(0.0, 1e-12));                        // |a - b| <= 1e-12
//
// Each matcher reports the value its last check saw: make one for each check, as above.
#pragma once

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <string>

namespace interphase::testing {

namespace closeness_detail {

/// v with `digits` significant digits (every digit a double has with max_digits10).
inline std::string digits(double v, int digits = std::numeric_limits<double>::max_digits10) {
  std::ostringstream s;
  s << std::setprecision(digits) << v;
  return s.str();
}

}  // namespace closeness_detail

/// |actual - target| <= margin (Catch's WithinAbs).
class WithinAbsMatcher : public Catch::MatcherBase<double> {
 public:
  WithinAbsMatcher(double target, double margin) : rule_(target, margin), target_(target), margin_(margin) {}

  bool match(const double& actual) const override {
    actual_ = actual;
    return rule_.match(actual);
  }

  std::string describe() const override {
    using closeness_detail::digits;
    return "is within " + digits(margin_, 6) + " of " + digits(target_) + " (actual " + digits(actual_) +
           ", difference " + digits(actual_ - target_, 3) + ")";
  }

 private:
  Catch::Matchers::Floating::WithinAbsMatcher rule_;
  double target_, margin_;
  mutable double actual_ = std::numeric_limits<double>::quiet_NaN();
};

/// |actual - target| <= tolerance * max(|actual|, |target|) (Catch's WithinRel).
class WithinRelMatcher : public Catch::MatcherBase<double> {
 public:
  WithinRelMatcher(double target, double tolerance)
      : rule_(target, tolerance), target_(target), tolerance_(tolerance) {}

  bool match(const double& actual) const override {
    actual_ = actual;
    return rule_.match(actual);
  }

  std::string describe() const override {
    using closeness_detail::digits;
    const double difference = actual_ - target_;
    const double relative =
        difference == 0.0 ? 0.0 : std::abs(difference) / std::max(std::abs(actual_), std::abs(target_));
    return "is within " + digits(tolerance_, 6) + " relative of " + digits(target_) + " (actual " + digits(actual_) +
           ", difference " + digits(difference, 3) + ", relative " + digits(relative, 3) + ")";
  }

 private:
  Catch::Matchers::Floating::WithinRelMatcher rule_;
  double target_, tolerance_;
  mutable double actual_ = std::numeric_limits<double>::quiet_NaN();
};

/// The value checked lies within `margin` of `target`.
inline WithinAbsMatcher within_abs(double target, double margin) { return {target, margin}; }

/// The value checked and `target` differ by at most `tolerance` times the larger of the two.
inline WithinRelMatcher within_rel(double target, double tolerance) { return {target, tolerance}; }

}  // namespace interphase::testing
