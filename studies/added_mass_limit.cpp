// The added-mass limit of the equations of motion: for each
// integrator and fixed time step, the body/water density ratio below which
// the staggered coupling of the equation_of_motion body diverges, without
// and with body.NAME.added_mass, and for the passive solid over the same
// ratios.
//
// Two cases (--case), both a rectangle B = 0.2 m wide, H = 0.1 m high in a
// tank 0.6 m wide, free in heave, sway and roll, at l0 = 0.02 m:
//   submerged (default)  the pure added-mass case: water 0.4 m deep, the body
//            centred at (0.3, 0.21) m (edges on lattice lines, so it carves
//            the water without gaps), held down against its buoyancy by a
//            vertical spring k = 2000 N/m from the tank bottom to the middle
//            of its lower face, whose rest length makes that position the
//            equilibrium; released there with an upward speed
//            --release-speed (0.1 m/s). Heave added mass about
//            rho pi B^2/4 = 31 kg/m (more with the walls) against
//            m = 20 r kg/m: m_a > m for every r below about 1.5.
//   floating the bobbing box: water 0.2 m deep, the body centred at its
//            analytic equilibrium depth - r H + H/2 plus --offset l0
//            (default -0.25: pushed in so it starts wet), released at rest.
//            Its draft r H drops below l0 for r < 0.2, so this case mixes
//            the added-mass limit with the resolution of a sub-particle draft.
//
// A run DIVERGED when any of these holds (the first one met is printed):
//   failed   the run's own checks stopped it (a particle escaping the
//            domain, u dt / l0 > 1, energy from nowhere, CG not converging,
//            an integrator failure; core/simulation.hpp HealthSettings);
//   left     the centre moved more than H (0.1 m, 20 times the floating
//            release offset, 10 times the submerged amplitude at m_a =
//            31 kg/m) from its start: the body leapt out of the water, sank
//            or was thrown aside, which a body released this gently does not;
//   growing  the heave's peak-to-peak over the last quarter of the run
//            exceeds both 1.5 times that over the first quarter and l0/4
//            (below that it is the MPS pressure's jitter, not a mode).
// The limit is found by bisection in log(r) between --lo and --hi; it
// assumes that stability is monotonic in r (it is reported as the bracket
// [largest diverged, smallest stable] actually run, so a non-monotonic case
// shows up as a stable run below a diverged one only if the bracket tests
// it — the scan with --scan prints every ratio instead).
//
// Cost of the remedy: at --reference-ratio (default 0.5, where both runs
// are stable), wall time of the run without and with the remedy, and the
// RMS difference of the heave between them relative to the heave's
// peak-to-peak without the remedy,
// and the shift of the mean centre height over the second half (the
// equilibrium, which the remedy must not move).
//
//   added_mass_limit [--case submerged|floating] [--l0 0.02] [--duration 1.0] [--dts 2e-3,1e-3]
//                    [--schemes symplectic_euler,rk4,cvode_bdf]
//                    [--remedies off,estimate] [--bisections 4] [--out DIR]
#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <boost/program_options.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "app/runner.hpp"
#include "app/scene.hpp"
#include "app/wait_policy.hpp"
#include "config/cli.hpp"

namespace po = boost::program_options;
namespace fs = std::filesystem;
using namespace mps2d;

namespace {

constexpr double kWidth = 0.2, kHeight = 0.1, kTankW = 0.6, kSpring = 2000.0;

struct Case {
  std::string kind = "submerged", model = "equation_of_motion", scheme = "symplectic_euler", remedy = "off";
  double l0 = 0.02, dt = 2e-3, ratio = 0.5, duration = 1.0, offset = -0.25, release_speed = 0.1;
  bool submerged() const { return kind == "submerged"; }
  double depth() const { return submerged() ? 0.4 : 0.2; }
};

struct Outcome {
  bool diverged = false;
  std::string why;  // failed / left / growing, with detail
  double wall = 0.0;
  std::vector<double> t, y;
};

std::string sceneText(const Case& c) {
  const double depth = c.depth();
  const double y = c.submerged() ? 0.21 : depth - c.ratio * kHeight + 0.5 * kHeight + c.offset * c.l0;
  std::ostringstream s;
  s.precision(17);
  s << "[domain]\nl0 = " << c.l0 << "\n[fluid]\ndensity = 1000\nviscosity = 1e-6\n"
    << "[time]\nend_time = " << c.duration << "\ndt = " << c.dt << "\n"
    << "[output]\nsnapshot_interval = 0\nstem = heave\n"
    << "[tank.main]\nx = 0\ny = 0\nwidth = " << kTankW << "\nheight = " << depth + 0.2 << "\n"
    << "[water.main]\nx = 0\ny = 0\nwidth = " << kTankW << "\nheight = " << depth << "\n"
    << "[body.box]\nmodel = " << c.model << "\nx = " << 0.5 * kTankW << "\ny = " << y << "\nwidth = " << kWidth
    << "\nheight = " << kHeight << "\ndensity = " << 1000.0 * c.ratio << "\n";
  if (c.submerged()) {
    // Spring from (0.3, 0) to the middle of the lower face, 0.16 m above it,
    // stretched by the net buoyancy (1 - r) rho g B H.
    const double stretch = (1.0 - c.ratio) * 1000.0 * 9.81 * kWidth * kHeight / kSpring;
    s << "vy = " << c.release_speed << "\nsprings = " << 0.5 * kTankW << " 0 0 " << -0.5 * kHeight << " " << kSpring
      << " " << (y - 0.5 * kHeight) - stretch << "\n";
  }
  if (c.model == "equation_of_motion")
    s << "added_mass = " << c.remedy << "\n[body.box.integrator]\nscheme = " << c.scheme << "\n";
  return s.str();
}

Outcome runCase(const Case& c, const fs::path& scratch) {
  const auto d = parseScene(sceneText(c), "added_mass_limit");
  Outcome o;
  double y0 = NAN;
  RunControl ctl;
  ctl.command_line = "added_mass_limit";
  ctl.on_step = [&](const Simulation& sim, const StepReport& st) {
    const double y = sim.bodies().front()->state().centre.y();
    if (std::isnan(y0)) y0 = y;
    o.t.push_back(st.time);
    o.y.push_back(y);
    // Stop a run that has left (saves the rest of it); runScene records the
    // SimulationError as the run's failure, check Other: this study's own
    // criterion, the only one of the run that is neither a health check nor
    // the body's integrator.
    if (!(std::abs(y - y0) <= kHeight))
      throw SimulationError(FailureCheck::Other, st.time, st.step, "left: centre moved more than H from its start");
  };
  const RunSummary sum = runScene(d, scratch, ctl);
  fs::remove_all(scratch);
  o.wall = sum.wall_seconds;
  if (!sum.completed) {
    o.diverged = true;
    o.why = sum.failure_check == FailureCheck::Other ? "left" : "failed: " + sum.failure.substr(0, 120);
    return o;
  }
  if (o.y.empty()) {
    o.diverged = true;
    o.why = "failed: no step";
    return o;
  }
  const std::size_t n = o.y.size(), q = std::max<std::size_t>(1, n / 4);
  auto pp = [&](std::size_t a, std::size_t b) {
    const auto [lo, hi] = std::minmax_element(o.y.begin() + long(a), o.y.begin() + long(b));
    return *hi - *lo;
  };
  const double first = pp(0, q), last = pp(n - q, n);
  if (last > 1.5 * first && last > 0.25 * c.l0) {
    o.diverged = true;
    char buf[96];
    std::snprintf(buf, sizeof buf, "growing: peak-to-peak %.3g -> %.3g m", first, last);
    o.why = buf;
  }
  return o;
}

std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> v;
  std::stringstream ss(s);
  for (std::string x; std::getline(ss, x, ',');)
    if (!x.empty()) v.push_back(x);
  return v;
}

struct Limit {
  double diverged = NAN, stable = NAN;  // largest diverged, smallest stable ratio run
  std::string why;                      // of the largest diverged run
  int runs = 0;
  double wall = 0.0;
};

std::string fmtRatio(double r) {
  if (std::isnan(r)) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", r);
  return b;
}

Limit findLimit(Case c, double lo, double hi, int bisections, const fs::path& scratch, bool verbose) {
  Limit L;
  auto probe = [&](double r) {
    c.ratio = r;
    const Outcome o = runCase(c, scratch);
    ++L.runs;
    L.wall += o.wall;
    if (verbose)
      std::fprintf(stderr, "    r = %-8.4g %s\n", r, o.diverged ? ("DIVERGED (" + o.why + ")").c_str() : "stable");
    if (o.diverged) {
      if (std::isnan(L.diverged) || r > L.diverged) L.diverged = r, L.why = o.why;
    } else if (std::isnan(L.stable) || r < L.stable) {
      L.stable = r;
    }
    return o.diverged;
  };
  if (probe(hi)) return L;   // diverges even at hi: limit above the bracket
  if (!probe(lo)) return L;  // stable even at lo: limit below the bracket
  double a = lo, b = hi;     // a diverged, b stable
  for (int k = 0; k < bisections; ++k) {
    const double m = std::sqrt(a * b);
    (probe(m) ? a : b) = m;
  }
  return L;
}

/// The command line's choices beyond the base case.
struct StudyOptions {
  Case base;
  std::vector<double> dts;
  std::vector<std::string> schemes, remedies;
  std::vector<std::pair<std::string, std::string>> variants;  ///< (model or scheme, remedy)
  double lo = 0.005, hi = 0.5, ref_ratio = 0.5;
  int bisections = 4;
  bool verbose = false, cost_only = false, no_cost = false;
  std::string scan, out;
  fs::path scratch;
};

struct Row {
  std::string model, scheme, remedy;
  double dt;
  Limit limit;
};

/// The case of variant (s, r) at step dt.
Case variantCase(const StudyOptions& o, const std::string& s, const std::string& r, double dt) {
  Case c = o.base;
  c.dt = dt;
  c.model = s == "passive_solid" ? s : "equation_of_motion";
  c.scheme = s, c.remedy = r;
  return c;
}

/// --scan: every listed ratio of every variant, one line each.
int runScan(const StudyOptions& o) {
  std::printf("%-20s %-9s %8s %8s  %s\n", "integrator", "remedy", "dt s", "ratio", "outcome");
  for (double dt : o.dts)
    for (const auto& [s, r] : o.variants)
      for (const auto& x : splitList(o.scan)) {
        Case c = variantCase(o, s, r, dt);
        c.ratio = std::stod(x);
        const Outcome out = runCase(c, o.scratch);
        std::printf("%-20s %-9s %8.1e %8.4g  %s (%.1f s wall)\n", s.c_str(), r.c_str(), dt, c.ratio,
                    out.diverged ? ("DIVERGED " + out.why).c_str() : "stable", out.wall);
        std::fflush(stdout);
      }
  return 0;
}

/// The limit of every variant at every step, printed as a table.
std::vector<Row> findLimits(const StudyOptions& o) {
  std::vector<Row> rows;
  for (double dt : o.dts)
    for (const auto& [s, r] : o.variants) {
      if (o.cost_only) break;
      const Case c = variantCase(o, s, r, dt);
      if (o.verbose) std::fprintf(stderr, "%s %s dt = %g\n", s.c_str(), r.c_str(), dt);
      rows.push_back({c.model, s, r, dt, findLimit(c, o.lo, o.hi, o.bisections, o.scratch, o.verbose)});
    }
  const Case& base = o.base;
  std::printf("\nAdded-mass limit, case %s: a %.2f x %.2f m box in water %.2f m deep, l0 = %g m, %g s per run\n",
              base.kind.c_str(), kWidth, kHeight, base.depth(), base.l0, base.duration);
  std::printf("limit = density ratio r = rho_body/rho_water: runs at r <= 'diverged' diverged, at r >= 'stable' "
              "did not (bracket [%g, %g], %d bisections)\n",
              o.lo, o.hi, o.bisections);
  std::printf("%-20s %-9s %8s %10s %10s %5s %8s  %s\n", "integrator", "remedy", "dt s", "diverged", "stable", "runs",
              "wall s", "why the largest diverged one did");
  for (const auto& w : rows)
    std::printf("%-20s %-9s %8.1e %10s %10s %5d %8.1f  %s\n", w.scheme.c_str(), w.remedy.c_str(), w.dt,
                fmtRatio(w.limit.diverged).c_str(), fmtRatio(w.limit.stable).c_str(), w.limit.runs, w.limit.wall,
                w.limit.why.c_str());
  return rows;
}

/// OUT/limits.csv (written now) and OUT/cost.csv (its header; costComparison
/// adds the rows).
void writeLimits(const StudyOptions& o, const std::vector<Row>& rows, std::ofstream& csv, std::ofstream& cost_csv) {
  fs::create_directories(o.out);
  csv.open(fs::path(o.out) / "limits.csv");
  cost_csv.open(fs::path(o.out) / "cost.csv");
  if (!csv || !cost_csv) throw std::runtime_error("cannot write under " + o.out);
  csv << "model,integrator,added_mass,dt_s,l0_m,largest_diverged_ratio,smallest_stable_ratio,runs,wall_s,why\n";
  for (const auto& w : rows)
    csv << w.model << "," << w.scheme << "," << w.remedy << "," << w.dt << "," << o.base.l0 << ","
        << w.limit.diverged << "," << w.limit.stable << "," << w.limit.runs << "," << w.limit.wall << ",\""
        << w.limit.why << "\"\n";
  cost_csv << "integrator,added_mass,dt_s,ratio,wall_s,wall_off_s,rms_heave_diff_over_off_peak_to_peak,mean_shift_m\n";
}

/// One remedy against none at the reference ratio: wall times, the RMS heave
/// difference over the heave's peak-to-peak without it, the mean-height shift.
void compareCost(const StudyOptions& o, const std::string& s, const std::string& r, double dt, const Outcome& off,
                 std::ofstream& cost_csv) {
  Case c = o.base;
  c.dt = dt, c.ratio = o.ref_ratio, c.scheme = s, c.remedy = r;
  const Outcome on = runCase(c, o.scratch);
  if (off.diverged || on.diverged || on.y.size() != off.y.size()) {
    std::printf("%-20s %-9s %8.1e   (a run diverged: off %s, on %s)\n", s.c_str(), r.c_str(), dt,
                off.diverged ? off.why.c_str() : "stable", on.diverged ? on.why.c_str() : "stable");
    return;
  }
  double se = 0, m_on = 0, m_off = 0;
  const std::size_t n = on.y.size(), h = n / 2;
  for (std::size_t k = 0; k < n; ++k) se += (on.y[k] - off.y[k]) * (on.y[k] - off.y[k]);
  for (std::size_t k = h; k < n; ++k) m_on += on.y[k] / double(n - h), m_off += off.y[k] / double(n - h);
  const auto [lo_y, hi_y] = std::minmax_element(off.y.begin(), off.y.end());
  const double rms = std::sqrt(se / double(n)) / (*hi_y - *lo_y);
  std::printf("%-20s %-9s %8.1e %9.2f %9.2f %12.3f %12.2e\n", s.c_str(), r.c_str(), dt, on.wall, off.wall, rms,
              m_on - m_off);
  if (cost_csv.is_open())
    cost_csv << s << "," << r << "," << dt << "," << o.ref_ratio << "," << on.wall << "," << off.wall << "," << rms
             << "," << (m_on - m_off) << "\n";
}

void costComparison(const StudyOptions& o, std::ofstream& cost_csv) {
  std::printf("\nCost at r = %g (both stable): wall time, and the heave against the run without the remedy "
              "(RMS difference / the run's heave peak-to-peak without it; shift of the mean centre height over the second half)\n",
              o.ref_ratio);
  std::printf("%-20s %-9s %8s %9s %9s %12s %12s\n", "integrator", "remedy", "dt s", "wall s", "off s", "rms/pp_off",
              "mean shift m");
  for (double dt : o.dts)
    for (const auto& s : o.schemes) {
      Case c = o.base;
      c.dt = dt, c.ratio = o.ref_ratio, c.scheme = s, c.remedy = "off";
      const Outcome off = runCase(c, o.scratch);
      for (const auto& r : o.remedies)
        if (r != "off") compareCost(o, s, r, dt, off, cost_csv);
    }
}

}  // namespace

int main(int argc, char** argv) {
  mps2d::preferPassiveOpenMpWaiting(argv);
  StudyOptions o;
  Case& base = o.base;
  std::string dts = "2e-3,1e-3", schemes = "symplectic_euler,rk4,cvode_bdf", remedies = "off,estimate";
  int threads = 1;
  po::options_description desc("added_mass_limit: the density ratio below which the body's coupling diverges");
  desc.add_options()("help,h", "this help")("case", po::value(&base.kind), "submerged (default) or floating")(
      "l0", po::value(&base.l0), "particle spacing [m] (0.02 or 0.01)")(
      "duration", po::value(&base.duration), "simulated time of each run [s] (default 1.0)")(
      "offset", po::value(&base.offset), "floating: release height above equilibrium, in l0 (default -0.25)")(
      "release-speed", po::value(&base.release_speed), "submerged: upward release speed [m/s] (default 0.1)")(
      "dts", po::value(&dts), "fixed time steps [s], comma separated (default 2e-3,1e-3)")(
      "schemes", po::value(&schemes), "integrators (default symplectic_euler,rk4,cvode_bdf)")(
      "remedies", po::value(&remedies), "values of body.box.added_mass (default off,estimate)")(
      "lo", po::value(&o.lo), "lowest density ratio tried (default 0.005)")(
      "hi", po::value(&o.hi), "highest density ratio tried (default 0.5)")(
      "bisections", po::value(&o.bisections), "bisections in log(r) after the bracket (default 4)")(
      "reference-ratio", po::value(&o.ref_ratio), "ratio of the cost comparison (default 0.5)")(
      "no-passive", "skip the passive solid")("no-cost", "skip the cost comparison")(
      "cost-only", "only the cost comparison")(
      "scan", po::value(&o.scan), "instead of bisecting, run these ratios (comma separated) and print each")(
      "threads", po::value(&threads), "OpenMP threads (default 1)")(
      "out", po::value(&o.out), "also write OUT/limits.csv and OUT/cost.csv")("verbose,v", "print every run");
  po::variables_map vm;
  if (const auto stop = mps2d::bench::parseOptions("added_mass_limit", argc, argv, desc, vm)) return *stop;
  const char* bad = !(o.lo > 0 && o.hi > o.lo) || o.bisections < 0 || o.bisections > 20
                        ? "need 0 < lo < hi, 0 <= bisections <= 20"
                    : base.kind != "submerged" && base.kind != "floating" ? "--case must be submerged or floating"
                                                                          : nullptr;
  if (bad) {
    std::cerr << "added_mass_limit: <command line>: " << bad << "\n" << desc;
    return 2;
  }
  omp_set_num_threads(std::max(1, threads));
  o.verbose = vm.count("verbose") > 0;
  o.cost_only = vm.count("cost-only") > 0;
  o.no_cost = vm.count("no-cost") > 0;
  o.scratch = fs::temp_directory_path() / ("added_mass_limit_" + std::to_string(::getpid()));
  return mps2d::bench::exitCodeOf("added_mass_limit", [&]() -> int {
    for (const auto& s : splitList(dts)) o.dts.push_back(std::stod(s));
    o.schemes = splitList(schemes);
    o.remedies = splitList(remedies);
    for (const auto& s : o.schemes)
      for (const auto& r : o.remedies) o.variants.emplace_back(s, r);
    if (!vm.count("no-passive")) o.variants.emplace_back("passive_solid", "-");
    if (!o.scan.empty()) return runScan(o);
    const std::vector<Row> rows = findLimits(o);
    std::ofstream csv, cost_csv;
    if (!o.out.empty()) writeLimits(o, rows, csv, cost_csv);
    if (!o.no_cost) costComparison(o, cost_csv);
    return 0;
  });
}
