#pragma once
// The XDMF 3 index of a run's snapshots (output/output.hpp, "XDMF") and the
// locale-independent number text it shares with the CSV.
#include <cstddef>
#include <string>
#include <vector>

namespace mps2d::xdmf {

/// One snapshot as the index lists it.
struct SnapshotInfo {
  std::string name;  ///< the group under /snapshots
  double time;
  long step;
  std::size_t n;  ///< particles
};

/// printf("%.10g")-like, but independent of the C locale; precision 0: the
/// shortest form that reads back as the same double.
void appendNumber(std::string& out, double v, int precision);

std::string xmlEscape(const std::string& s);

/// The whole XDMF file for the snapshots in `h5name` (already XML-escaped).
std::string xdmfText(const std::string& h5name, const std::vector<SnapshotInfo>& snaps);

}  // namespace mps2d::xdmf
