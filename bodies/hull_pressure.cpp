#include "bodies/hull_pressure.hpp"

#include <algorithm>
#include <stdexcept>

#include "bodies/rigid_math.hpp"
#include "core/sampling.hpp"

namespace mps2d::bodies {

HullPressure hullPressureFromName(const std::string& name) {
  if (name == "particle") return HullPressure::Particle;
  if (name == "face") return HullPressure::Face;
  if (name == "band") return HullPressure::Band;
  throw std::invalid_argument("unknown hull pressure '" + name + "'; valid names are: particle, face, band");
}

std::vector<std::string> hullPressureNames() { return {"particle", "face", "band"}; }

std::vector<HullFace> hullFaces(const RigidBody& body) {
  const long nx = body.columns(), ny = body.rows();
  std::vector<HullFace> out;
  for (std::size_t k = 0; k < body.referenceShape().size(); ++k) {
    const long i = body.column(k), j = body.row(k);
    if (i == 0) out.push_back({k, Vec2(-1, 0)});
    if (i == nx - 1) out.push_back({k, Vec2(1, 0)});
    if (j == 0) out.push_back({k, Vec2(0, -1)});
    if (j == ny - 1) out.push_back({k, Vec2(0, 1)});
  }
  return out;
}

namespace {
// The free fluid particles within `reach` of the hull's bounding box, in
// increasing index: every particle a face's band estimate can see.
std::vector<std::size_t> fluidNearHull(const Particles& p, const std::vector<std::size_t>& idx, double reach) {
  Vec2 lo = p.pos[idx.front()], hi = lo;
  for (std::size_t i : idx) lo = lo.cwiseMin(p.pos[i]), hi = hi.cwiseMax(p.pos[i]);
  lo.array() -= reach;
  hi.array() += reach;
  std::vector<std::size_t> near;
  for (std::size_t j = p.fluid_begin; j < p.size(); ++j) {
    const Vec2& x = p.pos[j];
    if (p.kind[j] == Kind::Fluid && x.x() > lo.x() && x.y() > lo.y() && x.x() < hi.x() && x.y() < hi.y())
      near.push_back(j);
  }
  return near;
}
}  // namespace

Load hullPressureLoad(const Particles& p, const std::vector<std::size_t>& idx, const std::vector<HullFace>& faces,
                      double l0, double angle, const Vec2& centre, const HullPressureSettings& s) {
  Load l;
  // The band's kernel and candidates only when the band is asked for: this
  // runs every step of every equation-of-motion body.
  const bool band = s.where == HullPressure::Band && !idx.empty();
  const SurfaceKernel band_kernel = band ? surfaceKernel(l0) : SurfaceKernel{};
  const std::vector<std::size_t> near =
      band ? fluidNearHull(p, idx, band_kernel.support() + l0) : std::vector<std::size_t>{};
  for (const auto& f : faces) {
    const std::size_t i = idx[f.k];
    const Vec2 n = rotate(f.normal, angle);
    double P = p.pressure[i];
    Vec2 x = p.pos[i];
    if (s.where == HullPressure::Face) {
      x += 0.5 * l0 * n;
      if (P > 0.0) P = std::max(0.0, P + s.fluid_density * s.gravity.dot(n) * 0.5 * l0);
    } else if (s.where == HullPressure::Band) {
      x += 0.5 * l0 * n;
      P = std::max(0.0, probePressure(p, near, band_kernel, x, ProbeSettings{}));
    }
    const Vec2 df = -P * l0 * n;      // eq 16, outward n
    l.force += df;
    l.moment += cross(x - centre, df);  // eq 17
  }
  return l;
}

}  // namespace mps2d::bodies
