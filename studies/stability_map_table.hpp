#pragma once
// The stability map's table (studies/stability_map.cpp): each case folder's
// parameters, process end and result, classified by
// analysis/stability_classify.hpp, merged into OUT/stability_map.{csv,md}.
#include <string>

namespace mps2d::stability_map {

constexpr double kG = 9.81;  ///< [m/s^2] the unit of --kick-g and of the table's accelerations

/// --collect OUT: classify OUT/case_*/ into OUT/stability_map.csv and .md.
/// Exit code; InputError for a folder that holds no finished case.
int collect(const std::string& outdir);

}  // namespace mps2d::stability_map
