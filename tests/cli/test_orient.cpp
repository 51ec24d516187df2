// `interphase orient`: the four classical band orientations from the command line.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>
#include <string>

#include "cli_support.hpp"

using namespace interphase::cli_testing;

TEST_CASE("interphase orient prints the four band orientations of Simulation A as one JSON object", "[cli][orient]") {
  const auto r = run_main({"orient", "--phi", "30", "--psi", "4.9", "--beta", "44"});
  INFO(r.err);
  REQUIRE(r.status == 0);
  const auto j = nlohmann::json::parse(r.out);  // throws unless stdout is exactly one JSON value
  REQUIRE(j.is_object());
  CHECK(j.at("phi").get<double>() == 30.0);
  CHECK(j.at("psi").get<double>() == 4.9);
  CHECK(j.at("beta").get<double>() == 44.0);
  CHECK(j.at("units").get<std::string>() == "degrees");
  // The paper's 12.6, 6.5 and 6.3 within their rounding; its theta_R = 1.0 does not follow
  // from these inputs (Eq. 3-7 gives 44 - (45 - 4.9/2) = 1.45; see the list of inconsistent
  // cells in tests/unit/test_orientation.cpp), so the formula's value is checked.
  CHECK_THAT(j.at("theta_C").get<double>(), Catch::Matchers::WithinAbs(12.6, 0.05 + 1e-9));
  CHECK_THAT(j.at("theta_R").get<double>(), Catch::Matchers::WithinAbs(1.45, 1e-9));
  CHECK_THAT(j.at("theta_V").get<double>(), Catch::Matchers::WithinAbs(6.5, 0.05));
  CHECK_THAT(j.at("theta_A").get<double>(), Catch::Matchers::WithinAbs(6.3, 0.05 + 1e-9));
  CHECK(r.err.empty());
}

TEST_CASE("interphase orient takes negative angles, a leading plus and the --opt=value form", "[cli][orient]") {
  const auto r = run_main({"orient", "--phi=+12.2", "--psi", "-2.5", "--beta", "-10"});
  INFO(r.err);
  REQUIRE(r.status == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j.at("psi").get<double>() == -2.5);
  CHECK_THAT(j.at("theta_R").get<double>(), Catch::Matchers::WithinAbs(-10.0 - (45.0 + 1.25), 1e-9));
}

TEST_CASE("interphase orient with a bad or missing angle returns 2 and names the option and the reason",
          "[cli][orient]") {
  struct BadOrient {
    std::vector<std::string> args;
    std::vector<std::string> fragments;
  };
  const auto c = GENERATE_REF(values<BadOrient>({
      {{"--phi", "abc", "--psi", "4.9", "--beta", "44"}, {"--phi: not a number: \"abc\""}},
      {{"--phi", "30", "--psi", "4.9x", "--beta", "44"}, {"--psi: not a number: \"4.9x\""}},
      {{"--phi", "30", "--psi", "4.9", "--beta", ""}, {"--beta: not a number: \"\""}},
      {{"--phi", "nan", "--psi", "4.9", "--beta", "44"}, {"--phi: must be a finite angle in degrees, got nan"}},
      {{"--phi", "30", "--psi", "4.9", "--beta", "inf"}, {"--beta: must be a finite angle in degrees, got inf"}},
      {{"--phi", "95", "--psi", "4.9", "--beta", "44"}, {"--phi: must be in (0, 90) degrees, got 95"}},
      {{"--phi", "30", "--psi", "35", "--beta", "44"}, {"--psi: must be less than --phi = 30 degrees"}},
      {{"--phi", "30", "--psi", "4.9", "--beta", "120"}, {"--beta: must be in [-90, 90] degrees"}},
      {{"--phi", "1e999", "--psi", "4.9", "--beta", "44"}, {"--phi: out of range"}},
      {{"--psi", "4.9", "--beta", "44"}, {"--phi", "required"}},
      {{"--phi", "30", "--beta", "44"}, {"--psi", "required"}},
      {{"--phi", "30", "--psi", "4.9"}, {"--beta", "required"}},
  }));
  std::vector<std::string> args = c.args;
  args.insert(args.begin(), "orient");
  const auto r = run_main(args);
  INFO("stderr: " << r.err);
  CHECK(r.status == 2);
  CHECK(r.out.empty());
  CHECK_THAT(r.err, Contains("interphase: error:"));
  for (const auto& fragment : c.fragments) CHECK_THAT(r.err, Contains(fragment));
}
