// The flume's scene sections (app/flume_scene.hpp): [wavemaker], [absorber],
// [gauge], [probe] parse, check their values (errors name file, key and
// value), build their components, and a run writes gauge_NAME and
// probe_NAME series columns.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/runner.hpp"
#include "app/scene.hpp"
#include "bodies/equation_of_motion.hpp"
#include "bodies/passive_solid.hpp"
#include "bodies/rigid_math.hpp"
#include "waves/damping_zone.hpp"
#include "waves/piston_wavemaker.hpp"
#include "waves/wave_theory.hpp"

using namespace mps2d;

namespace {

std::string flumeText(const std::string& wavemaker_extra = "", const std::string& absorber = "x_end = 2.0\n") {
  return "[domain]\nl0 = 0.04\n[fluid]\nviscosity = 0\n[time]\nend_time = 0.2\ndt = 0.005\n"
         "[tank.main]\nx = -0.2\nwidth = 2.2\nheight = 0.6\n"
         "[wavemaker.paddle]\nx = -0.16\nwidth = 0.16\nheight = 0.56\nperiod = 1.0\n" + wavemaker_extra +
         "[water.w]\nx = 0\ny = 0\nwidth = 2.0\nheight = 0.4\n"
         "[absorber.end]\n" + absorber +
         "[gauge.a]\nx = 0.8\n[gauge.b]\nx = 1.2\ndatum = 0.35\n[probe.bed]\nx = 1.0\ny = 0.0\n";
}

std::string errorOf(const std::string& text) {
  try {
    parseScene(text, "flume.ini");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(FlumeScene, BuildsWavemakerAbsorberGaugesAndProbes) {
  auto d = parseScene(flumeText("wave_height = 0.05\ndepth = 0.4\n"), "flume.ini");
  ASSERT_EQ(d.wavemakers.size(), 1u);
  auto b = buildScene(d);
  ASSERT_EQ(b.sim->drivers().size(), 1u);
  const auto* w = dynamic_cast<const PistonWavemaker*>(b.sim->drivers()[0].get());
  ASSERT_NE(w, nullptr);
  EXPECT_NEAR(w->motion().stroke, waves::pistonStroke(0.05, 1.0, 0.4, 9.81), 1e-15);
  EXPECT_DOUBLE_EQ(w->motion().ramp_time, 2.0);
  EXPECT_EQ(w->motion().second_order, 0.0);
  EXPECT_EQ(w->indices().size(), 4u * 14u);
  // The absorber: one wavelength of the wavemaker's wave, ending at 2.0 m.
  ASSERT_EQ(b.sim->forcings().size(), 1u);
  const auto* z = dynamic_cast<const DampingZone*>(b.sim->forcings()[0].get());
  ASSERT_NE(z, nullptr);
  EXPECT_DOUBLE_EQ(z->settings().x_end, 2.0);
  EXPECT_NEAR(z->settings().x_end - z->settings().x_start, waves::wavelength(1.0, 0.4, 9.81), 1e-12);
  // Gauges: datum the initial level (0.4 m) unless given.
  ASSERT_EQ(b.gauges.size(), 2u);
  EXPECT_NEAR(b.gauges[0].datum(), 0.4, 0.02 * 0.04);
  EXPECT_NEAR(b.gauges[0].elevation(b.sim->particles()), 0.0, 1e-12);
  EXPECT_EQ(b.gauges[1].datum(), 0.35);
  ASSERT_EQ(b.probes.size(), 1u);
  EXPECT_NEAR(b.probes[0].pressure(b.sim->particles()), 0.0, 1e-9);  // pressures are 0 before the first step
  // A given stroke with Madsen's term.
  auto d2 = parseScene(flumeText("stroke = 0.03\ndepth = 0.4\nsecond_order = true\nramp_periods = 3\n"), "flume.ini");
  auto b2 = buildScene(d2);
  const auto* w2 = dynamic_cast<const PistonWavemaker*>(b2.sim->drivers()[0].get());
  EXPECT_EQ(w2->motion().stroke, 0.03);
  EXPECT_NE(w2->motion().second_order, 0.0);
  EXPECT_DOUBLE_EQ(w2->motion().ramp_time, 3.0);
}

TEST(FlumeScene, BadValuesNameFileKeyAndValue) {
  auto has = [](const std::string& s, const std::string& w) { return s.find(w) != std::string::npos; };
  std::string e = errorOf(flumeText("wave_height = 0.05\nstroke = 0.02\ndepth = 0.4\n"));
  EXPECT_TRUE(has(e, "flume.ini") && has(e, "wavemaker.paddle.wave_height") && has(e, "exactly one")) << e;
  e = errorOf(flumeText(""));
  EXPECT_TRUE(has(e, "wavemaker.paddle.wave_height")) << e;
  e = errorOf(flumeText("wave_height = 0.05\n"));
  EXPECT_TRUE(has(e, "wavemaker.paddle.depth") && has(e, "'0'")) << e;
  e = errorOf(flumeText("stroke = 0.02\n"));  // no depth: the absorber cannot find a wavelength
  EXPECT_TRUE(has(e, "absorber.end.length")) << e;
  EXPECT_EQ(errorOf(flumeText("stroke = 0.02\n", "x_end = 2.0\nlength = 0.8\n")), "");
  e = errorOf(flumeText("stroke = 0.02\n", "x_end = 2.0\nlength = 0.8\nrises_towards = up\n"));
  EXPECT_TRUE(has(e, "absorber.end.rises_towards") && has(e, "up")) << e;
  e = errorOf(flumeText("stroke = 0.02\n", "x_end = 2.0\nlength = 0.8\nexponent = 0.5\n"));
  EXPECT_TRUE(has(e, "absorber.end.exponent")) << e;
  e = errorOf(flumeText("stroke = 0.02\ndepth = 0.4\nwidth_of_paddle = 3\n"));
  EXPECT_TRUE(has(e, "unknown key") && has(e, "width_of_paddle")) << e;
  e = errorOf(flumeText("stroke = 0.02\ndepth = 0.4\n") + "[probe.bad]\nx = 1\ny = 0\norder = 2\n");
  EXPECT_TRUE(has(e, "probe.bad.order") && has(e, "'2'")) << e;
  const std::string opts = describeAllOptions();
  for (const char* s : {"[wavemaker.NAME]", "[absorber.NAME]", "[gauge.NAME]", "[probe.NAME]", "wavemaker.NAME.wave_height"})
    EXPECT_TRUE(has(opts, s)) << s;
}

TEST(FlumeScene, RunWritesGaugeAndProbeColumns) {
  auto d = parseScene(flumeText("wave_height = 0.05\ndepth = 0.4\n"), "flume.ini");
  const auto dir = std::filesystem::temp_directory_path() / "mps2d_test_flume_scene";
  std::filesystem::remove_all(dir);
  const auto sum = runScene(d, dir, RunControl{});
  ASSERT_TRUE(sum.completed) << sum.failure;
  std::ifstream in(sum.csv);
  std::string header, row;
  std::getline(in, header);
  EXPECT_NE(header.find("gauge_a,gauge_b,probe_bed"), std::string::npos) << header;
  std::string line;
  while (std::getline(in, line)) row = line;
  std::printf("last row: %s\n", row.c_str());
  // At t = 0.2 s (the paddle barely moving, early in its ramp) the bed probe
  // reads about rho g h = 3924 Pa: this checks the column's wiring; the
  // accuracy is test_flume_gauges' (the start-up transient of this coarse
  // tank, 10 layers, leaves it about 8 % low).
  const double probe = std::stod(row.substr(row.rfind(',') + 1));
  EXPECT_NEAR(probe, 1000.0 * 9.81 * 0.4, 0.12 * 1000.0 * 9.81 * 0.4) << row;
  std::filesystem::remove_all(dir);
}

TEST(FlumeScene, ShippedFlumeSceneBuilds) {
  // data/flume.ini: the seed's "about 25000 particles", the paddle's face at
  // x = 0, the absorber one wavelength (Table 1: 2.498 m) before the end
  // wall, gauges at 4, 5, 6 m.
  auto d = readScene(std::string(MPS2D_SOURCE_DIR) + "/data/flume.ini");
  auto b = buildScene(d);
  const auto& p = b.sim->particles();
  EXPECT_EQ(p.count(Kind::Fluid), 600u * 41u);
  const auto* w = dynamic_cast<const PistonWavemaker*>(b.sim->drivers().at(0).get());
  ASSERT_NE(w, nullptr);
  double face = -1e9;
  for (auto i : w->indices()) face = std::max(face, p.pos[i].x());
  EXPECT_NEAR(face + 0.5 * d.sim.l0, 0.0, 1e-12);
  const auto* z = dynamic_cast<const DampingZone*>(b.sim->forcings().at(0).get());
  ASSERT_NE(z, nullptr);
  EXPECT_NEAR(z->settings().x_end - z->settings().x_start, 2.498, 0.005 * 2.498);
  ASSERT_GE(b.gauges.size(), 3u);
  EXPECT_EQ(b.gauges[0].x(), 4.0);
  EXPECT_EQ(b.gauges[1].x(), 5.0);
  EXPECT_EQ(b.gauges[2].x(), 6.0);
  EXPECT_NEAR(b.gauges[1].datum(), 0.82, 0.02 * d.sim.l0);
}

// data/flume_breakwater.ini is data/flume.ini plus [body.breakwater]: every
// other resolved key is the same (so the no-body and with-body runs of
// Table 1 differ only by the body), and the body is declared the way every
// body scene declares one.
TEST(FlumeScene, BreakwaterSceneIsTheFlumePlusTheBody) {
  const std::string dir = std::string(MPS2D_SOURCE_DIR) + "/data/";
  auto lines = [](const SceneDescription& d) {
    std::istringstream in(d.resolvedOptions());
    std::vector<std::string> out;
    for (std::string l; std::getline(in, l);)
      if (l.rfind("body.", 0) != 0 && l.rfind("output.stem", 0) != 0) out.push_back(l);
    return out;
  };
  const auto flume = readScene(dir + "flume.ini"), bw = readScene(dir + "flume_breakwater.ini");
  EXPECT_EQ(lines(bw), lines(flume));
  ASSERT_EQ(bw.bodies, std::vector<std::string>{"breakwater"});
  EXPECT_TRUE(flume.bodies.empty());
}

// The shipped breakwater builds with both models and both holds; the
// hinge is on the bed under the centre; the mooring lines start taut at the
// design pretension (excess buoyancy rho g B (0.16 - 0.12) shared by two
// lines at 45 degrees, 133.19 N/m each; the file gives L0 to 1e-5 m, i.e.
// 0.15 N/m); the series columns follow the hold.
TEST(FlumeScene, ShippedBreakwaterBuildsForBothModelsAndHolds) {
  const std::string file = std::string(MPS2D_SOURCE_DIR) + "/data/flume_breakwater.ini";
  const double T0 = 1000.0 * 9.81 * 0.48 * (0.16 - 0.12) / (2.0 * std::sin(bodies::kPi / 4));
  for (const std::string model : {"passive_solid", "equation_of_motion"})
    for (const std::string hold : {"hinge", "moorings"}) {
      auto d = readScene(file, {"body.breakwater.model=" + model, "body.breakwater.hold=" + hold});
      auto b = buildScene(d);
      ASSERT_EQ(b.sim->bodies().size(), 1u);
      const auto& body = *b.sim->bodies()[0];
      EXPECT_EQ(body.model(), model);
      EXPECT_EQ(b.sim->particles().count(Kind::Body), 24u * 12u);
      EXPECT_NEAR(body.state().centre.x(), 5.0, 1e-12);
      EXPECT_NEAR(body.state().centre.y(), 0.78, 1e-12);
      const auto cols = body.seriesColumns();
      std::vector<double> row;
      body.appendSeries(row);
      ASSERT_EQ(row.size(), cols.size());
      auto has = [&](const std::string& c) { return std::find(cols.begin(), cols.end(), c) != cols.end(); };
      EXPECT_EQ(has("hinge_Fx") && has("hinge_Fy"), hold == "hinge") << model << " " << hold;
      EXPECT_EQ(has("mooring1_T") && has("mooring2_T"), hold == "moorings") << model << " " << hold;
      const auto* ps = dynamic_cast<const bodies::PassiveSolidBody*>(&body);
      const auto* eom = dynamic_cast<const bodies::EquationOfMotionBody*>(&body);
      const auto& con = ps ? ps->constraints() : eom->constraints();
      EXPECT_EQ(con.hinged(), hold == "hinge");
      if (con.hinged()) {
        EXPECT_EQ(con.hinge(), Vec2(5.0, 0.0));
      }
      if (hold == "moorings") {
        for (std::size_t i = 0; i < cols.size(); ++i)
          if (cols[i] == "mooring1_T" || cols[i] == "mooring2_T") {
            EXPECT_NEAR(row[i], T0, 0.2) << cols[i];
          }
      }
    }
  // `mps2d options` documents the new keys.
  const std::string opts = describeAllOptions();
  for (const char* k : {"body.NAME.moorings", "body.NAME.hold"}) EXPECT_NE(opts.find(k), std::string::npos) << k;
}
