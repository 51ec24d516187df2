// The strain grid writers (core/io/grid_writer.hpp): the CSV of the contract and the .vti.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <interphase/core/io/grid_writer.hpp>
#include <interphase/core/strain/strain.hpp>

#include "assemblies.hpp"
#include "vtk_appended.hpp"

using namespace interphase;
using namespace interphase::strain;
using namespace interphase::testing;
using Catch::Matchers::Contains;

// Named, not anonymous: the files of io/ compile as one translation unit.
namespace grid_vti_reading {

/// True for equal doubles or two NaN.
[[nodiscard]] bool same(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

}  // namespace grid_vti_reading

TEST_CASE("The grid CSV has the contract's columns and one row per point; the .vti one tuple per point and array",
          "[io]") {
  using namespace grid_vti_reading;
  const Assembly a = lattice_packing(12, 8, 2);
  const Particles p = a.view();
  const StrainField f =
      compute_strain<GreenStrain>(p, affinely(a, {1e-3, 0, 0, 0}).view(), grid_over(p, RelativeSpacing{}));
  REQUIRE(f.count_inside() < f.size());  // some points masked: NaN in the CSV and in the .vti
  const std::string csv = io::grid_csv_text(f);
  CHECK(csv.rfind("x,y,owner,ux,uy,exx,eyy,exy,gamma_max,e_vol,", 0) == 0);
  CHECK(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')) == f.size() + 1);
  CHECK_THAT(csv, Contains("nan"));
  const AppendedFile vti(io::grid_vti_text(f));
  CHECK(attribute(vti.xml.substr(vti.xml.find("<VTKFile")), "header_type") == "UInt64");
  CHECK(attribute(vti.xml.substr(vti.xml.find("<ImageData")), "WholeExtent") ==
        "0 " + std::to_string(f.grid.nx - 1) + " 0 " + std::to_string(f.grid.ny - 1) + " 0 0");
  CHECK(attribute(vti.xml.substr(vti.xml.find("<PointData")), "Scalars") == "gamma_max");
  struct Expected {
    const char* name;
    const char* type;
    int components;
    std::size_t value_size;
  };
  for (const auto& [name, type, components, value_size] : {Expected{"displacement", "Float64", 3, 8},
                                                           {"exx", "Float64", 1, 8},
                                                           {"eyy", "Float64", 1, 8},
                                                           {"exy", "Float64", 1, 8},
                                                           {"gamma_max", "Float64", 1, 8},
                                                           {"e_vol", "Float64", 1, 8},
                                                           {"e1", "Float64", 1, 8},
                                                           {"e2", "Float64", 1, 8},
                                                           {"theta1_deg", "Float64", 1, 8},
                                                           {"ratio", "Float64", 1, 8},
                                                           {"owner", "Int64", 1, 8},
                                                           {"inside", "UInt8", 1, 1}}) {
    INFO(name);
    CHECK(attribute(data_array(vti.xml, name), "type") == type);
    CHECK(attribute(data_array(vti.xml, name), "NumberOfComponents") == std::to_string(components));
    CHECK(vti.count_of(name) == f.size() * static_cast<std::size_t>(components) * value_size);
  }
  const std::vector<double> gamma = vti.values_of<double>("gamma_max"), u = vti.values_of<double>("displacement");
  const std::vector<std::int64_t> owner = vti.values_of<std::int64_t>("owner");
  const std::vector<std::uint8_t> inside = vti.values_of<std::uint8_t>("inside");
  std::size_t agree = 0;
  for (std::size_t k = 0; k < f.size(); ++k)
    agree += same(gamma[k], f.at(k).gamma_max) && std::isnan(gamma[k]) == (f.inside[k] == 0) && u[3 * k] == f.ux[k] &&
             u[3 * k + 1] == f.uy[k] && u[3 * k + 2] == 0.0 && owner[k] == f.owner_id(k) && inside[k] == f.inside[k];
  CHECK(agree == f.size());
}

TEST_CASE("The .vti of a small field holds its grid and, in binary, its values with NaN where masked", "[io]") {
  using namespace grid_vti_reading;
  StrainField f;
  f.grid = Grid{1.0, 2.0, 0.5, 0.25, 3, 2};
  f.owner = {{0, 0.5}, {1, 0.25}, {-1, std::numeric_limits<double>::infinity()}, {0, 1.0}, {1, 0.0}, {0, 0.75}};
  f.particle_id = {40, 41};
  f.inside = {1, 1, 0, 1, 1, 1};
  f.ux = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6};
  f.uy = {-0.1, -0.2, -0.3, -0.4, -0.5, -0.6};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  f.strain = {{1e-3, 0, 0}, {2e-3, 0, 0}, {nan, nan, nan}, {0, 1e-3, 0}, {0, 0, 5e-4}, {-1e-3, 1e-3, 0}};
  const AppendedFile vti(io::grid_vti_text(f));
  const std::string_view image = vti.xml.substr(vti.xml.find("<ImageData"));
  CHECK(attribute(image, "WholeExtent") == "0 2 0 1 0 0");
  CHECK(attribute(image, "Origin") == "1 2 0");
  CHECK(attribute(image, "Spacing") == "0.5 0.25 0.5");
  const std::vector<double> exx = vti.values_of<double>("exx"), expected_exx{1e-3, 2e-3, nan, 0, 0, -1e-3};
  REQUIRE(exx.size() == expected_exx.size());
  for (std::size_t k = 0; k < exx.size(); ++k) CHECK(same(exx[k], expected_exx[k]));
  CHECK(std::isnan(vti.values_of<double>("theta1_deg")[2]));
  CHECK(vti.values_of<double>("e_vol")[5] == 0.0);
  CHECK(vti.values_of<double>("gamma_max")[4] == Approx(1e-3));
  CHECK(vti.values_of<double>("ratio")[1] == 0.25);
  CHECK(std::isinf(vti.values_of<double>("ratio")[2]));
  CHECK(vti.values_of<std::int64_t>("owner") == std::vector<std::int64_t>{40, 41, -1, 40, 41, 40});
  CHECK(vti.values_of<std::uint8_t>("inside") == f.inside);
  const std::vector<double> u = vti.values_of<double>("displacement");
  REQUIRE(u.size() == 18);
  CHECK(u[3 * 5] == 0.6);
  CHECK(u[3 * 5 + 1] == -0.6);
  CHECK(u[3 * 5 + 2] == 0.0);
}
