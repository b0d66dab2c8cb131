#pragma once
// Grid convergence of a result computed at three particle spacings: the
// observed order of accuracy, the Richardson extrapolation and Roache's grid
// convergence index (GCI), in the form of the ASME procedure.
//
// References
// - Roache, P.J. (1994) Perspective: a method for uniform reporting of grid
//   refinement studies, J. Fluids Eng. 116, 405-413.
// - Celik, I.B., Ghia, U., Roache, P.J., Freitas, C.J., Coleman, H. &
//   Raad, P.E. (2008) Procedure for estimation and reporting of uncertainty
//   due to discretization in CFD applications, J. Fluids Eng. 130, 078001.
#include <string>

namespace mps2d::analysis {

struct GridConvergence {
  double ratio = 0.0;          ///< refinement ratio r = h2 / h1 = h3 / h2
  double order = 0.0;          ///< observed order p (NaN when not monotone)
  bool monotone = false;       ///< eps32 / eps21 > 0: the three results converge monotonically
  double extrapolated = 0.0;   ///< Richardson: f1 + (f1 - f2) / (r^p - 1) (NaN when not monotone)
  double relative_error = 0.0; ///< e_a21 = |(f1 - f2) / f1|
  double gci_fine = 0.0;       ///< GCI_21 = Fs e_a21 / (r^p - 1), Fs = 1.25 (NaN when not monotone)
  std::string remark;          ///< why order is NaN, if it is
};

/// f1, f2, f3 on the fine, medium and coarse spacings h1 < h2 < h3 with a
/// constant ratio r = h2 / h1 = h3 / h2 (to 1e-6; std::invalid_argument
/// otherwise, or when r <= 1 or f1 = 0). With eps21 = f2 - f1 and eps32 =
/// f3 - f2: p = ln(eps32 / eps21) / ln r when eps32 / eps21 > 0 (Celik et
/// al. 2008, eq 4 with constant r). Oscillatory or diverging results
/// (eps32 / eps21 <= 0), and results equal on two spacings, have no observed
/// order: order, extrapolated and gci_fine are NaN and remark says which.
GridConvergence gridConvergence(double h1, double f1, double h2, double f2, double h3, double f3,
                                double safety_factor = 1.25);

}  // namespace mps2d::analysis
