#pragma once
// The Table 1 sweep's results (studies/flume_sweep.cpp): one case's
// result.csv as a row, and the sweep's table and grid-convergence study
// made from the case folders.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace mps2d::sweep {

/// One case's result.csv: column name -> value as written.
using Row = std::map<std::string, std::string>;

/// DIR/result.csv. InputError when it is missing or not a result of this
/// version (a column the table needs is absent).
Row readResult(const std::filesystem::path& dir);
/// A column as a number; NaN when absent or empty.
double val(const Row& r, const std::string& k);
/// The stroke gain a result row was run with: 1 for a result from before
/// the column was written (the gain was not settable then).
double strokeGain(const Row& r);

/// --collect OUT: OUT/flume_sweep.csv and .md from OUT/case_K/ (Kt by eq 25
/// against the no-body case's height at 5 m). Exit code.
int collect(const std::string& outdir);
/// --convergence A,B,C: the grid convergence of three sweeps at spacings in
/// a constant ratio into OUTDIR. Exit code.
int convergence(const std::vector<std::string>& dirs, const std::string& outdir);

}  // namespace mps2d::sweep
