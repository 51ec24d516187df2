// Strain tensors (core/strain/tensor.hpp): principal strains, maximum shear and volumetric strain.
#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <numbers>
#include <random>

#include <interphase/core/strain/strain.hpp>

#include "assemblies.hpp"
#include "closeness.hpp"

using namespace interphase;
using namespace interphase::strain;
using namespace interphase::testing;

TEST_CASE("Principal strains, maximum shear and volumetric strain of simple shear", "[strain]") {
  const SymmetricStrain e{0.0, 0.0, 0.005};  // du_x/dY = 0.01
  const Principal p = principal(e);
  CHECK_THAT(p.e1, within_abs(0.005, 1e-15));
  CHECK_THAT(p.e2, within_abs(-0.005, 1e-15));
  CHECK_THAT(p.theta1_deg, within_abs(45.0, 1e-12));
  CHECK_THAT(max_shear(e), within_abs(0.01, 1e-15));
  CHECK(volumetric(e) == 0.0);
  CHECK_THAT(principal({-1.0, 1.0, 0.0}).theta1_deg, within_abs(90.0, 1e-12));
}

TEST_CASE("Principal strains and their direction from Mohr's circle equal Eigen's self-adjoint eigensolver",
          "[strain]") {
  // An independent reference: the eigenvalues and the eigenvector of the largest of random
  // plane strain tensors, over four orders of magnitude of strain and every orientation.
  std::mt19937_64 rng(20261223);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), decade(-4.0, 0.0);
  for (int trial = 0; trial < 2000; ++trial) {
    const double scale = std::pow(10.0, decade(rng));
    const SymmetricStrain e{scale * unit(rng), scale * unit(rng), scale * unit(rng)};
    Eigen::Matrix2d m;
    m << e.xx, e.xy, e.xy, e.yy;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(m);
    REQUIRE(solver.info() == Eigen::Success);
    const Principal p = principal(e);
    INFO("exx " << e.xx << ", eyy " << e.yy << ", exy " << e.xy);
    CHECK_THAT(p.e1, within_abs(solver.eigenvalues()(1), 1e-14 * scale));
    CHECK_THAT(p.e2, within_abs(solver.eigenvalues()(0), 1e-14 * scale));
    if (solver.eigenvalues()(1) - solver.eigenvalues()(0) > 1e-6 * scale) {  // a direction to compare
      const Eigen::Vector2d v = solver.eigenvectors().col(1);
      const double theta = std::atan2(v(1), v(0)) * 180.0 / std::numbers::pi;
      double diff = std::fmod(p.theta1_deg - theta, 180.0);  // an axis: +-180 degrees is the same
      if (diff > 90.0) diff -= 180.0;
      if (diff < -90.0) diff += 180.0;
      CHECK_THAT(diff, within_abs(0.0, 1e-6));
    }
  }
}
