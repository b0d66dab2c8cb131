#include "studies/stability_map_table.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "analysis/stability_classify.hpp"
#include "config/cli.hpp"
#include "config/options.hpp"
#include "studies/child_jobs.hpp"

namespace fs = std::filesystem;
namespace st = mps2d::stability;

namespace mps2d::stability_map {

namespace {

using bench::KeyValues;
using bench::num;
using bench::readKeyValues;

double dbl(const KeyValues& kv, const std::string& k) { return bench::kvNumber(kv, k); }
std::string str(const KeyValues& kv, const std::string& k) { return bench::kvText(kv, k); }

std::vector<st::TrackPoint> readTrack(const fs::path& p) {
  std::vector<st::TrackPoint> v;
  std::ifstream f(p);
  std::string line;
  std::getline(f, line);
  while (std::getline(f, line)) {
    st::TrackPoint q;
    if (std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf,%lf", &q.t, &q.x, &q.y, &q.angle, &q.vx, &q.vy, &q.omega) == 7)
      v.push_back(q);
  }
  return v;
}

std::string csvQuote(const std::string& s) {
  std::string q = "\"";
  for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}

/// One case folder's row of the map: its parameters, how its process ended,
/// its result and the classification (analysis/stability_classify.hpp).
KeyValues collectCase(const fs::path& dir, const std::string& n, long k, const std::string& outdir) {
  KeyValues params, proc, res;
  if (!readKeyValues(dir / "params.txt", params))
    throw InputError("<command line>: --collect " + outdir + ": " + n + " has no params.txt (not a stability_map case)");
  st::CaseRecord r;
  if (!readKeyValues(dir / "process.txt", proc))
    throw InputError("<command line>: --collect " + outdir + ": " + n +
                     " has no process.txt: it has not finished (or its supervisor was killed); rerun it with --case " +
                     std::to_string(k));
  const std::string endh = str(proc, "end");
  r.end = endh == "timeout" ? st::ProcessEnd::TimedOut
                            : endh == "signaled" ? st::ProcessEnd::Signaled : st::ProcessEnd::Exited;
  r.exit_code = std::atoi(str(proc, "exit_code").c_str());
  r.signal = std::atoi(str(proc, "signal").c_str());
  r.time_limit_s = dbl(proc, "timeout_s");
  r.have_result = readKeyValues(dir / "result.txt", res);
  r.completed = str(res, "completed") == "1";
  r.failure = str(res, "failure");
  r.failure_check = str(res, "failure_check");  // empty in a result.txt written before it existed
  r.failure_time = dbl(res, "failure_time_s");
  r.sim_time = r.have_result ? dbl(res, "sim_time_s") : 0.0;
  r.end_time = dbl(params, "end_time_s");
  r.track = readTrack(dir / "track.csv");
  st::TankBox box{dbl(params, "tank_x0"), dbl(params, "tank_y0"), dbl(params, "tank_x1"),
                  dbl(params, "tank_y1"),
                  params.count("tank_amplitude_m") ? dbl(params, "tank_amplitude_m") : dbl(params, "amplitude_m"),
                  dbl(params, "period_s")};
  const st::Classification c =
      st::classify(r, box, st::Limits{dbl(params, "capsize_deg"), dbl(params, "kick_accel"), dbl(params, "body_radius_m")});
  KeyValues row = params;
  row["outcome"] = st::outcomeName(c.outcome);
  row["check"] = c.check;
  row["end_s"] = std::isfinite(c.end_time) ? num(c.end_time, 6) : "";
  row["max_abs_angle_deg"] = std::isfinite(c.max_abs_angle_deg) ? num(c.max_abs_angle_deg, 5) : "";
  row["max_accel_g"] = std::isfinite(c.max_accel) ? num(c.max_accel / kG, 4) : "";
  row["wall_s"] = num(dbl(proc, "wall_s"), 4);
  row["steps"] = str(res, "steps");
  row["detail"] = c.detail;
  return row;
}

/// The summary above the table: the classes per body model, what fired.
std::string mapSummary(const std::map<int, KeyValues>& rows,
                       const std::map<std::string, std::map<std::string, int>>& counts,
                       const std::map<std::string, int>& checks, double wall) {
  const std::vector<std::string> classes = {"stable", "diverged", "capsized", "left_tank", "timeout", "crash"};
  std::ostringstream head;
  const auto& first = rows.begin()->second;
  head << "# Stability map of the oscillating tank (seed section 3.1)\n\n"
       << rows.size() << " run(s), l0 = " << first.at("l0_m") << " m, " << first.at("end_time_s")
       << " s each, wall-time limit " << first.at("timeout_s") << " s, capsize beyond " << first.at("capsize_deg")
       << " deg, kick beyond " << num(dbl(first, "kick_accel") / kG, 4) << " g; " << num(wall, 5) << " s of child wall time in all.\n\n"
       << "Classes (analysis/stability_classify.hpp, first that applies): timeout (killed at the wall-time limit), "
          "crash (signal, non-zero exit, no result), diverged/body_kick (the body's acceleration between two steps, "
          "|dv|/dt + r |domega|/dt with r its half diagonal, above the kick limit before any physical event; the run is "
          "stopped), capsized (|angle| > the limit at a step; the run is stopped), "
          "left_tank (the body's centre outside the moving tank's inner box; stopped), diverged (the run stopped with "
          "a diagnostic; check: non_finite, energy_jump, pressure_solve, courant, dt_min, particle_escaped, integrator, "
          "other), stable (reached the end time).\n\n"
       << "| body model | ";
  for (const auto& c : classes) head << c << " |" << (&c == &classes.back() ? "" : " ");
  head << "\n|---|";
  for (std::size_t i = 0; i < classes.size(); ++i) head << "---|";
  head << "\n";
  for (const auto& [b, m] : counts) {
    head << "| " << b << " | ";
    for (const auto& c : classes) head << (m.count(c) ? m.at(c) : 0) << " |" << (&c == &classes.back() ? "" : " ");
    head << "\n";
  }
  head << "\nWhat fired: ";
  bool firstc = true;
  for (const auto& [c, n] : checks) {
    head << (firstc ? "" : ", ") << c << " x" << n;
    firstc = false;
  }
  head << (checks.empty() ? "nothing (every run stable)" : "") << ".\n\n";
  return head.str();
}

}  // namespace

int collect(const std::string& outdir) {
  if (!fs::is_directory(outdir)) throw InputError("<command line>: --collect " + outdir + ": no such folder");
  std::map<int, KeyValues> rows;
  for (const auto& e : fs::directory_iterator(outdir)) {
    const std::string n = e.path().filename().string();
    if (!e.is_directory() || n.rfind("case_", 0) != 0) continue;
    char* end = nullptr;
    const long k = std::strtol(n.c_str() + 5, &end, 10);
    if (*end != '\0') continue;
    rows[int(k)] = collectCase(e.path(), n, k, outdir);
  }
  if (rows.empty()) throw InputError("<command line>: --collect " + outdir + ": no case_K folders in it");
  const std::string csv_path = outdir + "/stability_map.csv", md_path = outdir + "/stability_map.md";
  std::ofstream csv(csv_path), md(md_path);
  if (!csv || !md) throw std::runtime_error("cannot write " + csv_path + " or " + md_path);
  const std::vector<std::string> cols = {"case",   "model",   "integrator", "density_ratio", "forcing", "amplitude_m", "period_s",
                                         "step",   "courant", "dt_s",       "l0_m",          "end_time_s",  "outcome",
                                         "check",  "end_s",   "max_abs_angle_deg", "max_accel_g", "steps", "wall_s", "detail"};
  for (std::size_t i = 0; i < cols.size(); ++i) csv << (i ? "," : "") << cols[i];
  csv << "\n";
  std::map<std::string, std::map<std::string, int>> counts;  // body -> outcome -> n
  std::map<std::string, int> checks;
  double wall = 0;
  std::ostringstream tab;
  tab << "| case | model | integrator | rho_b/rho | A0 or H m | T s | step | outcome | check | end s | max abs angle deg | max accel g | wall s |\n"
      << "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& [k, r] : rows) {
    for (std::size_t i = 0; i < cols.size(); ++i) {
      const std::string& v = r.count(cols[i]) ? r.at(cols[i]) : std::string();
      csv << (i ? "," : "") << (cols[i] == "detail" || cols[i] == "integrator" ? csvQuote(v) : v);
    }
    csv << "\n";
    const std::string body = r.at("integrator").empty() ? r.at("model") : r.at("model") + ":" + r.at("integrator");
    const std::string step = r.at("step") == "courant" ? "C = " + r.at("courant") : "dt = " + r.at("dt_s");
    counts[body][r.at("outcome")]++;
    if (!r.at("check").empty()) checks[r.at("outcome") + ": " + r.at("check")]++;
    wall += dbl(r, "wall_s");
    auto dash = [](const std::string& s) { return s.empty() ? std::string("-") : s; };
    tab << "| " << k << " | " << r.at("model") << " | " << dash(r.at("integrator")) << " | " << r.at("density_ratio")
        << " | " << r.at("amplitude_m") << " | " << r.at("period_s") << " | " << step << " | " << r.at("outcome")
        << " | " << dash(r.at("check")) << " | " << dash(r.at("end_s")) << " | " << dash(r.at("max_abs_angle_deg"))
        << " | " << dash(r.at("max_accel_g")) << " | " << r.at("wall_s") << " |\n";
  }
  const std::string head = mapSummary(rows, counts, checks, wall);
  md << head << tab.str();
  std::cout << head;
  std::cout << "wrote " << csv_path << " and " << md_path
            << "; plot: /usr/bin/python3 studies/plot_stability_map.py " << outdir << "\n";
  return 0;
}

}  // namespace mps2d::stability_map
