// The strain computation's OpenMP loops (core/strain/owner.hpp, nearest_method.hpp): one and
// two threads give the same field.
#include <catch2/catch.hpp>

#include <omp.h>

#include <interphase/core/io/grid_writer.hpp>
#include <interphase/core/strain/strain.hpp>

#include "assemblies.hpp"

using namespace interphase;
using namespace interphase::strain;
using namespace interphase::testing;

TEST_CASE("One and two threads give the same field", "[strain][omp]") {
  const Assembly ref = lattice_packing(60, 40, 4);
  const Assembly cur = affinely(ref, {1e-3, 3e-3, -1e-3, 0.0});
  omp_set_num_threads(1);
  const StrainField one = strain_of<GreenStrain>(ref, cur, 0.25),
                    one_os = strain_of<GreenStrain>(ref, cur, 0.5, OSullivan2003{});
  omp_set_num_threads(2);
  const StrainField two = strain_of<GreenStrain>(ref, cur, 0.25),
                    two_os = strain_of<GreenStrain>(ref, cur, 0.5, OSullivan2003{});
  CHECK(one.owner == two.owner);
  CHECK(one.ux == two.ux);
  CHECK(io::grid_csv_text(one) == io::grid_csv_text(two));
  CHECK(io::grid_csv_text(one_os) == io::grid_csv_text(two_os));
}
