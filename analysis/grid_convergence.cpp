#include "grid_convergence.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace mps2d::analysis {

GridConvergence gridConvergence(double h1, double f1, double h2, double f2, double h3, double f3,
                                double safety_factor) {
  if (!(h1 > 0.0) || !(h2 > h1) || !(h3 > h2))
    throw std::invalid_argument("gridConvergence: needs spacings 0 < h1 < h2 < h3");
  const double r = h2 / h1;
  if (std::abs(h3 / h2 - r) > 1e-6 * r)
    throw std::invalid_argument("gridConvergence: the refinement ratio must be constant (h2/h1 = " +
                                std::to_string(r) + ", h3/h2 = " + std::to_string(h3 / h2) + ")");
  if (f1 == 0.0) throw std::invalid_argument("gridConvergence: the fine result is 0 (no relative error)");
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  GridConvergence g;
  g.ratio = r;
  g.relative_error = std::abs((f1 - f2) / f1);
  g.order = g.extrapolated = g.gci_fine = nan;
  const double e21 = f2 - f1, e32 = f3 - f2;
  if (e21 == 0.0 || e32 == 0.0) {
    g.remark = "equal results on two spacings";
    return g;
  }
  const double q = e32 / e21;
  g.monotone = q > 0.0;
  if (!g.monotone) {
    g.remark = "oscillatory convergence (eps32 / eps21 < 0)";
    return g;
  }
  g.order = std::log(q) / std::log(r);
  if (!(g.order > 0.0)) {
    g.remark = "diverging (|eps32| < |eps21|)";
    g.order = nan;
    return g;
  }
  const double rp = std::pow(r, g.order);
  g.extrapolated = f1 + (f1 - f2) / (rp - 1.0);
  g.gci_fine = safety_factor * g.relative_error / (rp - 1.0);
  return g;
}

}  // namespace mps2d::analysis
