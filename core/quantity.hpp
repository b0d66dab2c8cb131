#pragma once
// A named number with its unit, e.g. {"mass", 12.5, "kg/m"}: how a component
// describes itself to the output (a body's geometry and mass properties are
// written to the HDF5 file as scalar datasets with a `units` attribute).
#include <string>

namespace mps2d {

struct Quantity {
  std::string name;  ///< a plain HDF5 link name (no '/')
  double value = 0.0;
  std::string unit;  ///< UDUNITS-style ("m", "kg/m", "rad"); "1" for dimensionless
};

}  // namespace mps2d
