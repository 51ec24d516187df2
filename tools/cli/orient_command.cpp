// The `interphase orient` command; see orient_command.hpp.
#include "orient_command.hpp"

#include <nlohmann/json.hpp>

#include <ostream>
#include <string_view>

#include "interphase/core/analysis/band_orientation.hpp"
#include "interphase/core/error.hpp"
#include "option_number.hpp"

namespace interphase::cli {

namespace {

/// An angle option, or an InputError naming it.
double parse_angle(std::string_view option, std::string_view text) {
  return option_number(option, text, "an angle in degrees, e.g. 30 or 4.9");
}

}  // namespace

CLI::App* add_orient_command(CLI::App& app, OrientArgs& args) {
  CLI::App* orient =
      app.add_subcommand("orient",
                         "Print the Mohr-Coulomb, Roscoe, Vardoulakis and Arthur shear band orientations "
                         "(Eqs. 3-5 to 3-10) as one JSON object, degrees from the horizontal");
  orient->add_option("--phi", args.phi, "Peak friction angle phi_p, degrees, in (0, 90)")->type_name("DEG")->required();
  orient->add_option("--psi", args.psi, "Peak dilation angle psi_p, degrees, in (-90, phi)")
      ->type_name("DEG")
      ->required();
  orient
      ->add_option("--beta", args.beta,
                   "Major principal strain increment direction from the horizontal, degrees, in [-90, 90]")
      ->type_name("DEG")
      ->required();
  return orient;
}

int run_orient(const OrientArgs& args, std::ostream& out) {
  const double phi = parse_angle("--phi", args.phi);
  const double psi = parse_angle("--psi", args.psi);
  const double beta = parse_angle("--beta", args.beta);
  const analysis::BandOrientations o =
      analysis::band_orientations(phi, psi, beta, {.phi = "--phi", .psi = "--psi", .beta = "--beta"});
  nlohmann::ordered_json j;
  j["phi"] = phi;
  j["psi"] = psi;
  j["beta"] = beta;
  j["theta_C"] = o.theta_C;
  j["theta_R"] = o.theta_R;
  j["theta_V"] = o.theta_V;
  j["theta_A"] = o.theta_A;
  j["zeta"] = o.zeta;
  j["units"] = "degrees";
  out << j.dump(2) << '\n';
  return 0;
}

}  // namespace interphase::cli
