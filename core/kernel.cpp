#include "kernel.hpp"

#include <cmath>
#include <stdexcept>

namespace mps2d {

KernelType kernelFromName(const std::string& name) {
  if (name == "linear") return KernelType::Linear;
  if (name == "koshizuka") return KernelType::Koshizuka;
  throw std::invalid_argument("unknown kernel '" + name + "'; valid names are: linear, koshizuka");
}

std::vector<std::string> kernelNames() { return {"linear", "koshizuka"}; }

const char* kernelName(KernelType k) { return k == KernelType::Linear ? "linear" : "koshizuka"; }

ReferenceLattice referenceLatticeFromName(const std::string& name) {
  if (name == "square") return ReferenceLattice::Square;
  if (name == "hexagonal") return ReferenceLattice::Hexagonal;
  throw std::invalid_argument("unknown reference lattice '" + name + "'; valid names are: square, hexagonal");
}

std::vector<std::string> referenceLatticeNames() { return {"square", "hexagonal"}; }

const char* referenceLatticeName(ReferenceLattice l) {
  return l == ReferenceLattice::Square ? "square" : "hexagonal";
}

KernelConstants latticeConstants(KernelType type, double l0, double re_n, double re_lap, ReferenceLattice lattice) {
  KernelConstants c;
  c.type = type;
  c.l0 = l0;
  c.re_n = re_n;
  c.re_lap = re_lap;
  // Lattice vectors e1 = (a, 0), e2 = (a/2, a sqrt(3)/2) for the hexagonal
  // lattice, whose cell a^2 sqrt(3)/2 is l0^2; (l0, 0), (0, l0) for the square.
  const bool hex = lattice == ReferenceLattice::Hexagonal;
  const double a = hex ? l0 * std::sqrt(2.0 / std::sqrt(3.0)) : l0;
  const double e2x = hex ? 0.5 * a : 0.0, e2y = hex ? 0.5 * std::sqrt(3.0) * a : l0;
  // Every point within the radius has |j| e2y < r and |i a| < r + |j| e2x.
  const double rmax = std::max(re_n, re_lap);
  const int mj = static_cast<int>(std::ceil(rmax / e2y)) + 1;
  const int mi = static_cast<int>(std::ceil((rmax + mj * e2x) / a)) + 1;
  double sum_w_lap = 0.0, sum_wr2_lap = 0.0;
  for (int i = -mi; i <= mi; ++i)
    for (int j = -mj; j <= mj; ++j) {
      if (i == 0 && j == 0) continue;
      const double x = i * a + j * e2x, y = j * e2y;
      // The square lattice's distance as it always was, to the bit.
      const double r = hex ? std::sqrt(x * x + y * y) : l0 * std::sqrt(double(i * i + j * j));
      c.n0 += weight(type, r, re_n);
      c.count0 += r < re_n ? 1.0 : 0.0;
      const double wl = weight(type, r, re_lap);
      sum_w_lap += wl;
      sum_wr2_lap += wl * r * r;
    }
  c.n0_lap = sum_w_lap;
  c.lambda = sum_wr2_lap / sum_w_lap;  // eq 7
  return c;
}

}  // namespace mps2d
