#pragma once
// MPS weight functions (seed section 2.2) and the reference constants n0 and
// lambda (eqs 5 and 7) computed on a full lattice, square or hexagonal.
#include <string>
#include <vector>

namespace mps2d {

enum class KernelType {
  Linear,     ///< w = (re - r)/re, eq 3 as the seed writes it
  Koshizuka,  ///< w = re/r - 1, Koshizuka and Oka (1996); singular at r -> 0
};

KernelType kernelFromName(const std::string& name);  ///< throws std::invalid_argument
std::vector<std::string> kernelNames();
const char* kernelName(KernelType k);

/// w(r) for 0 <= r; zero from r >= re on. The Koshizuka kernel is capped at
/// r = 1e-3 re so two coincident particles give a large, finite weight.
inline double weight(KernelType k, double r, double re) {
  if (r >= re) return 0.0;
  switch (k) {
    case KernelType::Linear: return (re - r) / re;
    case KernelType::Koshizuka: {
      const double rr = r < 1e-3 * re ? 1e-3 * re : r;
      return re / rr - 1.0;
    }
  }
  return 0.0;
}

/// dw/dr for 0 < r < re (zero from re on), with the Koshizuka kernel's cap
/// at r = 1e-3 re as in weight() (below it w is constant, so its slope is 0).
inline double weightSlope(KernelType k, double r, double re) {
  if (r >= re) return 0.0;
  switch (k) {
    case KernelType::Linear: return -1.0 / re;
    case KernelType::Koshizuka: return r < 1e-3 * re ? 0.0 : -re / (r * r);
  }
  return 0.0;
}

/// The arrangement n0 and lambda are taken on, both with one particle per l0^2.
/// Square is the seed's (its particles start on that lattice). Hexagonal is
/// the close packing the water's interior settles toward once its start
/// lattice has rearranged (docs/pressure.md): at re = 3.1 l0
/// with the linear kernel its n0 is 1.55 % above the square one's, so with
/// the square n0 the density term of eq 9 holds the settled water at that
/// n0 by spreading it over 1.2-1.5 % more area.
enum class ReferenceLattice { Square, Hexagonal };

ReferenceLattice referenceLatticeFromName(const std::string& name);  ///< throws std::invalid_argument
std::vector<std::string> referenceLatticeNames();
const char* referenceLatticeName(ReferenceLattice l);

/// Reference values of the liquid's arrangement: n0 for number density and
/// gradient (radius re_n) and, for the Laplacian (radius re_lap), its own
/// n0_lap and lambda of eq 7. They are taken at the centre of a full lattice
/// with one particle per l0^2 (a square one of spacing l0, or a hexagonal one
/// of spacing l0 sqrt(2/sqrt 3)), so no particle's luck near a boundary
/// enters them.
struct KernelConstants {
  KernelType type = KernelType::Linear;
  double l0 = 0.0;
  double re_n = 0.0;     ///< number density and gradient radius [m]
  double re_lap = 0.0;   ///< Laplacian radius [m]
  double n0 = 0.0;       ///< eq 5 on the lattice with re_n
  double n0_lap = 0.0;   ///< eq 5 on the lattice with re_lap
  double lambda = 0.0;   ///< eq 7 with re_lap [m^2]
  double count0 = 0.0;   ///< neighbours within re_n on the lattice
};

KernelConstants latticeConstants(KernelType type, double l0, double re_n, double re_lap,
                                 ReferenceLattice lattice = ReferenceLattice::Square);

}  // namespace mps2d
