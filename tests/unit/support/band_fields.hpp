// Synthetic strain fields for the band tests: simple shear of a given gamma(x, y) on a grid,
// and the unit grid and frame (D50 = 1) they are laid on.
#pragma once

#include <cstddef>
#include <functional>

#include <interphase/core/analysis/shear_band.hpp>
#include <interphase/core/strain/field.hpp>
#include <interphase/core/strain/grid.hpp>

namespace interphase::testing {

/// A strain field on `g` with simple shear of engineering strain gamma(x, y) (so gamma_max is
/// gamma), inside where `inside` holds.
inline strain::StrainField shear_field(
    const strain::Grid& g, const std::function<double(double, double)>& gamma,
    const std::function<bool(double, double)>& inside = [](double, double) { return true; }) {
  strain::StrainField f;
  f.grid = g;
  f.measure = "small";
  f.method = "nearest";
  f.particle_id = {1};
  f.owner.assign(g.size(), strain::Owner{0, 0.5});
  f.inside.resize(g.size());
  f.ux.assign(g.size(), 0.0);
  f.uy.assign(g.size(), 0.0);
  f.strain.resize(g.size());
  for (std::size_t k = 0; k < g.size(); ++k) {
    const double x = g.x_of(k), y = g.y_of(k);
    f.inside[k] = inside(x, y);
    f.strain[k] = f.inside[k]
                      ? strain::SymmetricStrain{0.0, 0.0, 0.5 * gamma(x, y)}
                      : strain::SymmetricStrain{analysis::detail::nan, analysis::detail::nan, analysis::detail::nan};
  }
  return f;
}

/// A unit grid (D50 = 1) of 121 x 41 points over [0, 120] x [0, 40] and its frame: surface
/// top at 0, rough section 10 to 110, box height 40.
inline strain::Grid unit_grid() { return {0.0, 0.0, 1.0, 1.0, 121, 41}; }
inline analysis::BandFrame unit_frame() {
  analysis::BandFrame f;
  f.d50 = 1.0;
  f.surface_top = 0.0;
  f.rough_x0 = 10.0, f.rough_x1 = 110.0;
  f.box_height = 40.0;
  return f;
}

}  // namespace interphase::testing
