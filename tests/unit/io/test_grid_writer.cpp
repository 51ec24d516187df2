// The strain grid writers (core/io/grid_writer.hpp): the CSV of the contract and the .vti.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstddef>
#include <sstream>
#include <string>
#include <utility>

#include <interphase/core/io/grid_writer.hpp>
#include <interphase/core/strain/strain.hpp>

#include "assemblies.hpp"

using namespace interphase;
using namespace interphase::strain;
using namespace interphase::testing;
using Catch::Matchers::Contains;

TEST_CASE("The grid CSV has the contract's columns and one row per point; the .vti one value per point and component",
          "[io]") {
  const Assembly a = lattice_packing(12, 8, 2);
  const Particles p = a.view();
  const StrainField f =
      compute_strain<GreenStrain>(p, affinely(a, {1e-3, 0, 0, 0}).view(), grid_over(p, RelativeSpacing{}));
  REQUIRE(f.count_inside() < f.size());  // some points masked: NaN in the CSV, 0 in the .vti
  const std::string csv = io::grid_csv_text(f);
  CHECK(csv.rfind("x,y,owner,ux,uy,exx,eyy,exy,gamma_max,e_vol,", 0) == 0);
  CHECK(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')) == f.size() + 1);
  CHECK_THAT(csv, Contains("nan"));
  const std::string vti = io::grid_vti_text(f);
  CHECK_THAT(vti, !Contains("nan"));
  for (const auto& [name, components] : {std::pair{"displacement", 3}, {"gamma_max", 1}, {"owner", 1}, {"inside", 1}}) {
    const auto begin = vti.find('>', vti.find("Name=\"" + std::string(name) + "\"")) + 1;
    std::istringstream values(vti.substr(begin, vti.find("</DataArray>", begin) - begin));
    std::size_t n = 0;
    for (std::string v; values >> v;) ++n;
    CHECK(n == f.size() * static_cast<std::size_t>(components));
  }
}
