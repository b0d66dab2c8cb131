#include "flume_scene.hpp"

#include <cmath>
#include <cstdio>

#include "waves/damping_zone.hpp"
#include "waves/piston_wavemaker.hpp"
#include "core/sampling.hpp"
#include "waves/wave_theory.hpp"
#include "scene.hpp"

namespace mps2d::flume {

void declareWavemaker(po::options_description& d, const std::string& pre) {
  addRequired<double>(d, pre, "x", "m", "left edge of the paddle at rest");
  addOption<double>(d, pre, "y", 0.0, "m", "bottom edge of the paddle");
  addRequired<double>(d, pre, "width", "m", "paddle thickness (a whole number of l0; >= (1 + floor(re)) l0 advised)");
  addRequired<double>(d, pre, "height", "m", "paddle height (a whole number of l0; above the crests)");
  addOption<int>(d, pre, "wall_layers", 1, "", "outer layers that are wall particles; the rest are dummies");
  addRequired<double>(d, pre, "period", "s", "wave period T (eq 24)");
  addOption<double>(d, pre, "wave_height", 0.0, "m",
                    "target wave height H: the stroke by the Biesel transfer function (needs depth); 0: give stroke");
  addOption<double>(d, pre, "stroke", 0.0, "m", "piston stroke S (peak to peak, S = 2 A0 of eq 24); 0: give wave_height");
  addOption<double>(d, pre, "depth", 0.0, "m", "still-water depth h in front of the paddle (for wave_height, second_order)");
  addOption<double>(d, pre, "stroke_gain", 1.0, "",
                    "factor on the Biesel stroke for wave_height: the flume's calibration, as a laboratory calibrates its "
                    "paddle in the empty flume (flume_sweep --calibrate-from); the second-order term stays that of wave_height");
  addOption<double>(d, pre, "ramp_periods", 2.0, "periods", "half-cosine start ramp duration");
  addOption<bool>(d, pre, "second_order", false, "", "add Madsen's (1971) second-order term to the motion");
}

void declareAbsorber(po::options_description& d, const std::string& pre) {
  addRequired<double>(d, pre, "x_end", "m", "where the damping reaches sigma_max (the end wall's face)");
  addOption<double>(d, pre, "length", 0.0, "m",
                    "zone length; 0: one wavelength from period and depth (or the only wavemaker's)");
  addOption<double>(d, pre, "period", 0.0, "s", "design period for the default length (0: the wavemaker's)");
  addOption<double>(d, pre, "depth", 0.0, "m", "design depth for the default length (0: the wavemaker's)");
  addOption<double>(d, pre, "sigma_max", DampingZoneSettings{}.sigma_max, "1/s", "damping coefficient at x_end (u *= exp(-sigma dt))");
  addOption<double>(d, pre, "exponent", DampingZoneSettings{}.exponent, "", "sigma = sigma_max s^exponent over the zone, s in [0, 1]");
  addOption<std::string>(d, pre, "rises_towards", "+x", "", "+x: zone [x_end - length, x_end]; -x: [x_end, x_end + length]");
}

void declareGauge(po::options_description& d, const std::string& pre) {
  addRequired<double>(d, pre, "x", "m", "position of the gauge");
  addOption<double>(d, pre, "datum", 0.0, "m",
                    "level the elevation is measured from; not given: the level the gauge reads at t = 0");
  d.add_options()(joinKey(pre, "zero_at").c_str(), po::value<double>(),
                  describe("the datum becomes the level the gauge reads at the first series row with t >= "
                           "zero_at, once the lattice has settled; before then elevations are from the level "
                           "of t = 0 (optional; not with datum)",
                           "s")
                      .c_str());
}

void declareProbe(po::options_description& d, const std::string& pre) {
  addRequired<double>(d, pre, "x", "m", "probe position, x");
  addRequired<double>(d, pre, "y", "m", "probe position, y");
  addOption<int>(d, pre, "order", ProbeSettings{}.order, "", "1: linear moving least squares; 0: Shepard average");
  addOption<double>(d, pre, "dry_fraction", ProbeSettings{}.dry_fraction, "", "fluid fraction below which the probe reads 0 (dry)");
}

namespace {

const po::variables_map& vmOf(const SceneDescription& d) { return d.vm; }

}  // namespace

waves::PistonMotion motionOf(const SceneDescription& d, const std::string& pre) {
  const auto& vm = vmOf(d);
  const double g = std::abs(d.sim.gravity.y());
  const double T = getOption<double>(vm, pre, "period"), H = getOption<double>(vm, pre, "wave_height");
  const double h = getOption<double>(vm, pre, "depth");
  const bool second = getOption<bool>(vm, pre, "second_order");
  const double ramp = getOption<double>(vm, pre, "ramp_periods");
  waves::PistonMotion m;
  if (H > 0.0) {
    m = waves::pistonMotionFor(H, T, h, g, second, ramp);
    // The linear transfer function assumes a paddle that seals and a
    // lossless flume; the MPS flume loses some of the wave between paddle
    // and gauge, so a calibrated gain (> 1) restores the target height
    // there. Madsen's term suppresses the free second harmonic of the wave
    // actually made, so it keeps H.
    m.stroke *= getOption<double>(vm, pre, "stroke_gain");
  } else {
    m.stroke = getOption<double>(vm, pre, "stroke");
    m.period = T;
    m.ramp_time = ramp * T;
    // Madsen's term for the wave this stroke makes by the Biesel function.
    if (second) m.second_order = waves::madsenSecondOrderAmplitude(
                    m.stroke * waves::pistonHeightToStroke(waves::wavenumber(T, h, g), h), T, h, g);
  }
  return m;
}

double absorberLength(const SceneDescription& d, const OptionSource& src, const std::string& pre) {
  const auto& vm = vmOf(d);
  const double L = getOption<double>(vm, pre, "length");
  if (L > 0.0) return L;
  double T = getOption<double>(vm, pre, "period"), h = getOption<double>(vm, pre, "depth");
  if ((T <= 0.0 || h <= 0.0) && d.wavemakers.size() == 1) {
    const std::string w = "wavemaker." + d.wavemakers.front();
    if (T <= 0.0) T = getOption<double>(vm, w, "period");
    if (h <= 0.0) h = getOption<double>(vm, w, "depth");
  }
  if (T <= 0.0 || h <= 0.0)
    badValue(src, pre + ".length", L,
             "needs a length, or a period and a depth (given here or by the scene's only wavemaker) for one wavelength");
  return defaultAbsorberLength(T, h, std::abs(d.sim.gravity.y()));
}

namespace {

std::string fmtValue(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

}  // namespace

void validate(const SceneDescription& d, const OptionSource& src) {
  const auto& vm = d.vm;
  const double l0 = d.sim.l0;
  for (const auto& w : d.wavemakers) {
    const std::string pre = "wavemaker." + w;
    getWholeSpacings(vm, src, pre, "width", l0);
    getWholeSpacings(vm, src, pre, "height", l0);
    getInRange<int>(vm, src, pre, "wall_layers", 1, 100);
    getInRange<double>(vm, src, pre, "period", 1e-3, 1e4);
    const double H = getInRange<double>(vm, src, pre, "wave_height", 0.0, 100.0);
    const double S = getInRange<double>(vm, src, pre, "stroke", 0.0, 100.0);
    getInRange<double>(vm, src, pre, "ramp_periods", 0.0, 1e4);
    const double gain = getInRange<double>(vm, src, pre, "stroke_gain", 0.1, 10.0);
    if (S > 0.0 && gain != 1.0)
      badValue(src, pre + ".stroke_gain", gain, "applies to wave_height only; with stroke given, give the stroke itself");
    if ((H > 0.0) == (S > 0.0))
      badValue(src, pre + ".wave_height", H, "give exactly one of wave_height and stroke (stroke = " + std::to_string(S) + ")");
    if (H > 0.0 || getOption<bool>(vm, pre, "second_order"))
      getInRange<double>(vm, src, pre, "depth", 1e-6, 1e4);
  }
  for (const auto& a : d.absorbers) {
    const std::string pre = "absorber." + a;
    getInRange<double>(vm, src, pre, "length", 0.0, 1e6);
    getInRange<double>(vm, src, pre, "period", 0.0, 1e4);
    getInRange<double>(vm, src, pre, "depth", 0.0, 1e4);
    getInRange<double>(vm, src, pre, "sigma_max", 0.0, 1e6);
    getInRange<double>(vm, src, pre, "exponent", 1.0, 16.0);
    getChoice(vm, src, pre, "rises_towards", {"+x", "-x"});
    absorberLength(d, src, pre);
  }
  for (const auto& g : d.gauges) {
    const std::string pre = "gauge." + g;
    const auto z = vm.find(joinKey(pre, "zero_at")), dt = vm.find(joinKey(pre, "datum"));
    if (z == vm.end()) continue;
    const double t_z = z->second.as<double>();
    if (!std::isfinite(t_z) || t_z < 0.0) badValue(src, joinKey(pre, "zero_at"), t_z, "must be a finite time >= 0");
    if (dt != vm.end() && !dt->second.defaulted())
      badValue(src, joinKey(pre, "zero_at"), t_z,
               "measures the datum, and " + joinKey(pre, "datum") + fmtValue(" = %.9g", dt->second.as<double>()) +
                   " gives it: give one of the two");
  }
  for (const auto& p : d.probes) {
    const std::string pre = "probe." + p;
    getInRange<int>(vm, src, pre, "order", 0, 1);
    getInRange<double>(vm, src, pre, "dry_fraction", 0.0, 1.0);
  }
}

void addWavemakers(const SceneDescription& d, Particles& p, std::int32_t& group,
                   std::vector<std::unique_ptr<KinematicDriver>>& drivers) {
  const auto& vm = d.vm;
  const double rho = getOption<double>(vm, "fluid", "density");
  for (const auto& w : d.wavemakers) {
    const std::string pre = "wavemaker." + w;
    PistonGeometry g{getOption<double>(vm, pre, "x"), getOption<double>(vm, pre, "y"),
                     getOption<double>(vm, pre, "width"), getOption<double>(vm, pre, "height"),
                     getOption<int>(vm, pre, "wall_layers")};
    drivers.push_back(addPistonWavemaker(p, pre, g, motionOf(d, pre), d.sim.l0, rho, group++));
  }
}

double maxWavemakerExcursion(const SceneDescription& d) {
  double e = 0.0;
  for (const auto& w : d.wavemakers) {
    const auto m = motionOf(d, "wavemaker." + w);
    e = std::max(e, 0.5 * std::abs(m.stroke) + std::abs(m.second_order));
  }
  return e;
}

void addInstruments(const SceneDescription& d, BuiltScene& out) {
  const auto& vm = d.vm;
  const OptionSource src{d.path};
  for (const auto& a : d.absorbers) {
    const std::string pre = "absorber." + a;
    const double L = absorberLength(d, src, pre), x_end = getOption<double>(vm, pre, "x_end");
    const bool plus = getOption<std::string>(vm, pre, "rises_towards") == "+x";
    DampingZoneSettings s{plus ? x_end - L : x_end + L, x_end, getOption<double>(vm, pre, "sigma_max"),
                          getOption<double>(vm, pre, "exponent")};
    out.sim->addForcing(std::make_unique<DampingZone>(pre, s));
  }
  const auto k = surfaceKernel(d.sim.l0);
  for (const auto& g : d.gauges) {
    const std::string pre = "gauge." + g;
    WaveGauge gauge(g, getOption<double>(vm, pre, "x"), k);
    const auto it = vm.find(joinKey(pre, "datum"));
    gauge.setDatum(it != vm.end() && !it->second.defaulted() ? it->second.as<double>()
                                                              : gauge.level(out.sim->particles()));
    if (const auto z = vm.find(joinKey(pre, "zero_at")); z != vm.end()) gauge.setZeroTime(z->second.as<double>());
    out.gauges.push_back(gauge);
  }
  for (const auto& p : d.probes) {
    const std::string pre = "probe." + p;
    out.probes.emplace_back(p, Vec2(getOption<double>(vm, pre, "x"), getOption<double>(vm, pre, "y")), k,
                            ProbeSettings{getOption<int>(vm, pre, "order"), getOption<double>(vm, pre, "dry_fraction")});
  }
}

namespace {

std::string fmt(const char* f, double a, double b = 0.0, double c = 0.0, double e = 0.0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, a, b, c, e);
  return buf;
}

/// Where absorber `pre` damps: x where sigma = 0, and x_end where it peaks.
std::pair<double, double> absorberZone(const SceneDescription& d, const std::string& pre) {
  const double L = absorberLength(d, OptionSource{d.path}, pre), x_end = getOption<double>(d.vm, pre, "x_end");
  const bool plus = getOption<std::string>(d.vm, pre, "rises_towards") == "+x";
  return {plus ? x_end - L : x_end + L, x_end};
}

}  // namespace

std::vector<std::string> layoutNotes(const SceneDescription& d) {
  std::vector<std::string> notes;
  for (const auto& w : d.wavemakers) {
    const std::string pre = "wavemaker." + w;
    const auto m = motionOf(d, pre);
    const double face = getOption<double>(d.vm, pre, "x") + getOption<double>(d.vm, pre, "width");
    const double reach = 0.5 * std::abs(m.stroke) + std::abs(m.second_order);
    std::string how = getOption<double>(d.vm, pre, "wave_height") > 0.0
                          ? fmt("by the Biesel transfer for H = %.4g m, T = %.4g s, h = %.4g m, times stroke_gain %.4g",
                                getOption<double>(d.vm, pre, "wave_height"), m.period,
                                getOption<double>(d.vm, pre, "depth"), getOption<double>(d.vm, pre, "stroke_gain"))
                          : std::string("as given");
    notes.push_back(pre + ": stroke S = " + fmt("%.4g m (", m.stroke) + how + "); the face at x = " +
                    fmt("%.6g m travels %.4g m either way, so the paddle needs %.4g m clear behind its back", face,
                        reach, reach));
  }
  for (const auto& a : d.absorbers) {
    const auto z = absorberZone(d, "absorber." + a);
    notes.push_back("absorber." + a + fmt(": damps free fluid from x = %.6g m (sigma = 0) to x = %.6g m (sigma_max)",
                                          z.first, z.second));
  }
  return notes;
}

std::string instrumentTable(const SceneDescription& d, const BuiltScene& b) {
  std::string t;
  for (const auto& w : d.wavemakers) {
    const std::string pre = "wavemaker." + w;
    const auto m = motionOf(d, pre);
    t += "wavemaker " + w +
         fmt(" %.9g %.9g\n", getOption<double>(d.vm, pre, "x") + getOption<double>(d.vm, pre, "width"), m.stroke);
  }
  for (const auto& a : d.absorbers) {
    const auto z = absorberZone(d, "absorber." + a);
    t += "absorber " + a + fmt(" %.9g %.9g\n", z.first, z.second);
  }
  for (const auto& g : b.gauges) t += "gauge " + g.name() + fmt(" %.9g %.9g\n", g.x(), g.datum());
  for (const auto& p : b.probes)
    t += "probe " + p.name() + fmt(" %.9g %.9g\n", p.position().x(), p.position().y());
  return t;
}

}  // namespace mps2d::flume
