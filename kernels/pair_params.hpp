// Effective contact constants of a pair of materials (Hertz E*, Mindlin G*, friction), derived
// once from the physical parameters, and the small table kernels look them up in.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <span>
#include <vector>

namespace interphase {

/// One material's elastic constants, as a scene states them.
struct ElasticMaterial {
  double density = 0.0;        ///< kg/m^3
  double shear_modulus = 0.0;  ///< G, Pa
  double poisson = 0.0;        ///< nu
  [[nodiscard]] double young_modulus() const noexcept { return 2.0 * shear_modulus * (1.0 + poisson); }
};

/// Constants of one material pair, precomputed so the kernel does no divisions on them.
struct PairParams {
  double e_star = 0.0;     ///< E*: 1/E* = (1-nu1^2)/E1 + (1-nu2^2)/E2
  double g_star = 0.0;     ///< G*: 1/G* = (2-nu1)/G1 + (2-nu2)/G2
  double hertz = 0.0;      ///< 4/3 E*, so F_n = hertz sqrt(R*) d^1.5
  double kn_factor = 0.0;  ///< 2 E*, so k_n = dF_n/dd = kn_factor sqrt(R* d)
  double kt_factor = 0.0;  ///< 8 G*, so k_t = kt_factor sqrt(R* d) (Mindlin no-slip)
  double sliding = 0.0;    ///< Coulomb coefficient mu
  double rolling = 0.0;    ///< rolling friction mu_r
};

/// Mindlin's and Hertz's effective moduli of a pair (Johnson 1985, ch. 4 and 7).
inline PairParams make_pair_params(const ElasticMaterial& a, const ElasticMaterial& b, double sliding, double rolling) {
  PairParams p;
  const double ea = a.young_modulus(), eb = b.young_modulus();
  p.e_star = 1.0 / ((1.0 - a.poisson * a.poisson) / ea + (1.0 - b.poisson * b.poisson) / eb);
  p.g_star = 1.0 / ((2.0 - a.poisson) / a.shear_modulus + (2.0 - b.poisson) / b.shear_modulus);
  p.hertz = 4.0 / 3.0 * p.e_star;
  p.kn_factor = 2.0 * p.e_star;
  p.kt_factor = 8.0 * p.g_star;
  p.sliding = sliding;
  p.rolling = rolling;
  return p;
}

/// Symmetric table of PairParams indexed by two material indices, stored as one array per
/// constant so that a vectorised kernel can gather each constant with one instruction.
class PairTable {
 public:
  /// The constants of every pair as arrays indexed by a * materials + b.
  struct View {
    const double *e_star, *g_star, *hertz, *kn_factor, *kt_factor, *sliding, *rolling;
    std::size_t materials;
    [[nodiscard]] PairParams operator()(std::size_t index) const noexcept {
      return {e_star[index],    g_star[index],  hertz[index],  kn_factor[index],
              kt_factor[index], sliding[index], rolling[index]};
    }
  };

  PairTable() = default;
  explicit PairTable(std::size_t materials) : n_(materials) {
    for (auto* a : arrays()) a->assign(materials * materials, 0.0);
  }

  void set(std::size_t a, std::size_t b, const PairParams& p) {
    for (const std::size_t k : {a * n_ + b, b * n_ + a}) {
      e_star_[k] = p.e_star;
      g_star_[k] = p.g_star;
      hertz_[k] = p.hertz;
      kn_[k] = p.kn_factor;
      kt_[k] = p.kt_factor;
      sliding_[k] = p.sliding;
      rolling_[k] = p.rolling;
    }
  }
  [[nodiscard]] PairParams operator()(std::size_t a, std::size_t b) const noexcept { return view()(a * n_ + b); }
  [[nodiscard]] std::size_t materials() const noexcept { return n_; }
  [[nodiscard]] View view() const noexcept {
    return {e_star_.data(), g_star_.data(),  hertz_.data(),   kn_.data(),
            kt_.data(),     sliding_.data(), rolling_.data(), n_};
  }
  /// Every pair's constants (each pair twice, as (a, b) and (b, a)).
  [[nodiscard]] std::vector<PairParams> entries() const {
    std::vector<PairParams> out;
    for (std::size_t k = 0; k < n_ * n_; ++k) out.push_back(view()(k));
    return out;
  }

 private:
  std::array<std::vector<double>*, 7> arrays() {
    return {&e_star_, &g_star_, &hertz_, &kn_, &kt_, &sliding_, &rolling_};
  }

  std::size_t n_ = 0;
  std::vector<double> e_star_, g_star_, hertz_, kn_, kt_, sliding_, rolling_;
};

}  // namespace interphase
