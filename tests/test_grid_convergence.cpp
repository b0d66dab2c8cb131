// analysis::gridConvergence (analysis/grid_convergence.hpp) against
// results with a known discretisation error, f(h) = f0 + C h^p: the
// observed order is p, the Richardson extrapolation f0 and the GCI of
// Roache (1994) / Celik et al. (2008) 1.25 |f1 - f2| / |f1| / (r^p - 1),
// all exact for such a series. Oscillating and diverging series have no
// order.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "analysis/grid_convergence.hpp"

using mps2d::analysis::gridConvergence;

TEST(GridConvergence, RecoversOrderAndLimitOfAPowerLaw) {
  for (double p : {1.0, 1.5, 2.0})
    for (double C : {-3.0, 0.7}) {
      const double f0 = 42.0, h1 = 0.01, h2 = 0.02, h3 = 0.04;
      auto f = [&](double h) { return f0 + C * std::pow(h, p); };
      const auto g = gridConvergence(h1, f(h1), h2, f(h2), h3, f(h3));
      EXPECT_TRUE(g.monotone);
      EXPECT_NEAR(g.ratio, 2.0, 1e-15);
      EXPECT_NEAR(g.order, p, 1e-9) << "p " << p << " C " << C;
      EXPECT_NEAR(g.extrapolated, f0, 1e-10);
      // The fine result's error relative to it, with Fs = 1.25: GCI = 1.25 |f1 - f0| / |f1|.
      EXPECT_NEAR(g.gci_fine, 1.25 * std::abs(f(h1) - f0) / std::abs(f(h1)), 1e-10);
      EXPECT_NEAR(g.relative_error, std::abs((f(h1) - f(h2)) / f(h1)), 1e-15);
    }
}

TEST(GridConvergence, OscillatingAndDivergingHaveNoOrder) {
  // f2 above f1, f3 below f2: oscillatory.
  auto g = gridConvergence(0.01, 1.0, 0.02, 1.1, 0.04, 1.05);
  EXPECT_FALSE(g.monotone);
  EXPECT_TRUE(std::isnan(g.order));
  EXPECT_TRUE(std::isnan(g.gci_fine));
  EXPECT_NE(g.remark.find("oscillatory"), std::string::npos);
  // Monotone but the change grows with refinement: diverging.
  g = gridConvergence(0.01, 1.0, 0.02, 1.2, 0.04, 1.3);
  EXPECT_TRUE(std::isnan(g.order));
  EXPECT_NE(g.remark.find("diverging"), std::string::npos);
  g = gridConvergence(0.01, 1.0, 0.02, 1.0, 0.04, 1.3);
  EXPECT_TRUE(std::isnan(g.order));
}

TEST(GridConvergence, RefusesBadSpacings) {
  EXPECT_THROW(gridConvergence(0.02, 1, 0.01, 1, 0.04, 1), std::invalid_argument);
  EXPECT_THROW(gridConvergence(0.01, 1, 0.02, 1, 0.03, 1), std::invalid_argument);  // r not constant
  EXPECT_THROW(gridConvergence(0.01, 0, 0.02, 1, 0.04, 2), std::invalid_argument);  // f1 = 0
}
