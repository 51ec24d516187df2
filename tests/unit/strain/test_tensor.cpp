// Strain tensors (core/strain/tensor.hpp): principal strains, maximum shear and volumetric strain.
#include <catch2/catch.hpp>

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
