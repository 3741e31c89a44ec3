// What the figures say about their statistics (issue 23 §3): every figure's footer gives the simulated time,
// the blocks and the replicas of each run it draws, laid out under the figure's body and never over it; the
// force inset's y range is set by the bins ≥ 1, bin 0 drawn clipped with a break mark.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>

#include "core/error.hpp"
#include "golden.hpp"
#include "render/figure.hpp"
#include "synthetic/synthetic.hpp"

using namespace vb::render;
using vb::test::canvas;
using vb::test::golden_statistics;

namespace {

FieldSet with_stats(std::vector<vb::Field> f, const std::string& name, const RunStatistics& s) {
  FieldSet fs(std::move(f), name);
  fs.set_statistics(s);
  return fs;
}

// The physics attributes a run's fields carry: the paper's bed with host–intruder and intruder–intruder
// restitution e, plus `extra`.
std::map<std::string, double> physics_attrs(double restitution, std::map<std::string, double> extra) {
  extra.insert({{"restitution_host_host", 0.9},
                {"restitution_host_intruder", restitution},
                {"restitution_intruder_intruder", restitution},
                {"restitution_host_floor", 0.9},
                {"restitution_intruder_floor", 0.9},
                {"period_s", 1.0 / 30}});
  return extra;
}

// cluster_sizes [size] for the clustering figure (the synthetic fields have none).
std::vector<vb::Field> cluster_fields(double restitution) {
  vb::Field f;
  f.name = "cluster_sizes";
  f.axes = {{"size", "", {1, 2, 3, 4}, ""}};
  f.value = {0.5, 0.3, 0.15, 0.05};
  f.error = {0.02, 0.02, 0.01, 0.01};
  f.attrs = physics_attrs(restitution, {{"intruders", 16}});
  return {f};
}

// A held pair's fields (issue 24): force_md_mean of its one bin, with the held separation s (m).
std::vector<vb::Field> held_fields(double s, double force, double restitution) {
  vb::Field f;
  f.name = "force_md_mean";
  f.axes = {{"bin", "", {std::floor(s / 0.006)}, ""}};
  f.value = {force};
  f.error = {0.004};
  f.attrs = physics_attrs(restitution, {{"held_separation_m", s}, {"intruder_diameter_m", 0.006}});
  return {f};
}

// The sweep figure's series: held runs at 1.75 … 5.75 D (a decaying attraction) beside the free pair.
std::vector<SweepSeries> sweep_series(const RunStatistics& a, const FieldSet* free) {
  SweepSeries s;
  for (int i = 0; i < 9; ++i) {
    const double d = 1.75 + 0.5 * i;
    s.held.push_back(with_stats(held_fields(d * 0.006, 0.05 * std::exp(-(d - 1.75)), 0.9), "h", a));
  }
  s.free = free;
  return {s};
}

// One figure kind drawn from a run (and another run) with the given statistics.
struct Kind {
  const char* name;
  std::function<vb::io::Image(const RunStatistics&, const RunStatistics&, FigureLayout*)> draw;
};

std::vector<Kind> kinds() {
  using vb::synthetic::synthetic_fields;
  auto map = [](const char* field) {
    return [field](const RunStatistics& a, const RunStatistics&, FigureLayout* l) {
      MapFigureOptions o;
      o.field = field;
      o.width = 512;
      return render_map_figure(canvas(), with_stats(synthetic_fields(0.9), "a", a), o, l);
    };
  };
  PanelFigureOptions po;
  po.width = 512;
  po.height = 340;
  return {
      {"dn1", map("dn1")},
      {"dk2_b3", map("dk2_b3")},
      {"force",
       [](const RunStatistics& a, const RunStatistics& b, FigureLayout* l) {
         ForceFigureOptions o;
         o.width = 512;
         o.height = 340;
         const FieldSet other = with_stats(synthetic_fields(0.7), "b", b);
         return render_force_figure(canvas(), with_stats(synthetic_fields(0.9), "a", a), &other, o, l);
       }},
      {"clusters",
       [](const RunStatistics& a, const RunStatistics& b, FigureLayout* l) {
         ClusterFigureOptions o;
         o.width = 512;
         o.height = 340;
         const FieldSet other = with_stats(cluster_fields(0.7), "b", b);
         return render_cluster_figure(canvas(), with_stats(cluster_fields(0.9), "a", a), &other, o, l);
       }},
      {"halo_profile",
       [po](const RunStatistics& a, const RunStatistics&, FigureLayout* l) {
         return render_halo_profile_figure(canvas(),
                                           with_stats(vb::synthetic::synthetic_halo_fields(), "a", a), po, l);
       }},
      {"separation",
       [po](const RunStatistics& a, const RunStatistics&, FigureLayout* l) {
         return render_separation_figure(canvas(), with_stats(vb::synthetic::synthetic_pair_fields(), "a", a),
                                         po, l);
       }},
      {"sweep",
       [](const RunStatistics& a, const RunStatistics& b, FigureLayout* l) {
         const FieldSet free = with_stats(synthetic_fields(0.9), "b", b);
         return render_sweep_figure(canvas(), sweep_series(a, &free), {512, 340}, l);
       }},
  };
}

bool inside(const Rect& r, int x, int y) {
  return x >= std::floor(r.x) - 1 && x <= std::ceil(r.right()) + 1 && y >= std::floor(r.y) - 1 &&
         y <= std::ceil(r.bottom()) + 1;
}

bool white(const vb::io::Image& im, int x, int y) {
  const std::uint8_t* c = im.at(x, y);
  return c[0] == 255 && c[1] == 255 && c[2] == 255;
}

}  // namespace

TEST(FigureFooter, SaysTimeBlocksAndReplicasAndFirstLook) {
  EXPECT_EQ(statistics_text(golden_statistics(30, 3)),
            "50 s measured, 30 blocks of 50 cycles (1.67 s each), 3 replicas merged");
  // The paper's two09 ensemble (docs/results): 60000 cycles at 30 Hz in 40 blocks of 1500 from 8 replicas.
  RunStatistics two09 = golden_statistics(40, 8);
  two09.block_cycles = 1500;
  two09.cycles = 60000;
  EXPECT_EQ(statistics_text(two09),
            "2000 s measured, 40 blocks of 1500 cycles (50 s each), 8 replicas merged");
  EXPECT_EQ(statistics_text(golden_statistics(5, 1)),
            "8.33 s measured, 5 blocks of 50 cycles (1.67 s each), 1 run; first look: 5 blocks");
  EXPECT_EQ(statistics_text(golden_statistics(10, 1)).find("first look"), std::string::npos);
  RunStatistics none;
  none.period_s = 1.0 / 30;
  EXPECT_EQ(statistics_text(none), "blocks and replicas not recorded");
  const FieldSet a = with_stats(vb::synthetic::synthetic_fields(0.9), "a", golden_statistics(30, 3));
  const FieldSet b = with_stats(vb::synthetic::synthetic_fields(0.7), "b", golden_statistics(5, 1));
  const std::vector<std::string> two = footer_lines(a, &b);
  ASSERT_EQ(two.size(), 2u);
  EXPECT_EQ(two[0].rfind("Statistics, e = 0.9: 50 s measured", 0), 0u) << two[0];
  EXPECT_EQ(two[1].rfind("Statistics, e_HI = e_II = 0.7: 8.33 s measured", 0), 0u) << two[1];
  EXPECT_NE(two[1].find("first look: 5 blocks"), std::string::npos) << two[1];
  EXPECT_EQ(footer_lines(a, nullptr).size(), 1u);
}

// The published runs' summary.json files carry stats.scalars.cycles/blocks/runs and stats.block_cycles.
TEST(FigureFooter, ReadsThePublishedSummaries) {
  const std::string results = std::string(VB_SOURCE_DIR) + "/docs/results";
  // The second campaign's two09 (issue 24), extended to 4 replicas of 725 s: blocks of 1500 cycles, 15 per
  // replica (the last one half full).
  const RunStatistics two09 = read_run_statistics(results + "/two09", 1.0 / 30);
  EXPECT_EQ(two09.cycles, 87000);
  EXPECT_EQ(two09.blocks, 60);
  EXPECT_EQ(two09.runs, 4);
  EXPECT_EQ(two09.block_cycles, 1500);
  EXPECT_NEAR(two09.seconds(), 2900, 1e-9);
  // one07 extended to 3 × 200 s (issue 24): 12 blocks, no longer a first look; with 9 it would say so.
  RunStatistics one07 = read_run_statistics(results + "/one07", 1.0 / 30);
  EXPECT_EQ(one07.blocks, 12);
  EXPECT_EQ(statistics_text(one07).find("first look"), std::string::npos);
  one07.blocks = 9;
  EXPECT_NE(statistics_text(one07).find("first look: 9 blocks"), std::string::npos);
  // two07 extended to 4 × 825 s: 17 blocks of 1500 cycles per replica (the last one half full), 68.
  const FieldSet loaded = FieldSet::load(results + "/two07");
  EXPECT_EQ(loaded.statistics().blocks, 68);
  EXPECT_EQ(loaded.statistics().runs, 4);
  EXPECT_NEAR(loaded.statistics().period_s, 1.0 / 30, 1e-12);

  const std::string d = std::string(VB_OUTPUT_DIR) + "/footer_summary";
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  EXPECT_FALSE(read_run_statistics(d, 1.0 / 30).known());  // no summary.json: not recorded
  vb::io::write_file_atomic(d + "/summary.json", std::string_view("{not json"));
  try {
    read_run_statistics(d, 1.0 / 30);
    ADD_FAILURE() << "a summary.json that is not JSON was read";
  } catch (const vb::Error& e) {
    EXPECT_NE(std::string(e.what()).find(d + "/summary.json is not valid JSON"), std::string::npos)
        << e.what();
  }
}

// Every figure kind: the footer lies inside the image, under the body, and only it changes with the
// statistics (so it is drawn, carries the numbers, and is where the layout says); nothing else of the figure
// reaches into the footer's rows.
TEST(FigureFooter, EveryFigureHasItsFooterUnderTheBodyNotOverIt) {
  const RunStatistics a = golden_statistics(30, 3), a2 = golden_statistics(5, 1);
  RunStatistics b = golden_statistics(40, 8);
  b.block_cycles = 1500;
  b.cycles = 60000;
  RunStatistics b2 = b;
  b2.runs = 6;
  for (const Kind& k : kinds()) {
    SCOPED_TRACE(k.name);
    FigureLayout la, lb;
    const vb::io::Image ia = k.draw(a, a2, &la), ib = k.draw(b, b2, &lb);
    ASSERT_EQ(la.width, ia.width);
    ASSERT_EQ(la.height, ia.height);
    ASSERT_FALSE(la.footer_lines.empty());
    EXPECT_NE(la.footer_lines[0].find("Statistics"), std::string::npos) << la.footer_lines[0];
    EXPECT_GT(la.footer.h, 0);
    EXPECT_GE(la.footer.y, la.body.bottom()) << "the footer starts inside the figure's body";
    EXPECT_LE(la.footer.bottom(), static_cast<float>(la.height)) << "the footer runs off the image";
    EXPECT_LE(la.footer.right(), static_cast<float>(la.width)) << "the footer runs off the image";
    ASSERT_EQ(la.footer_lines.size(), lb.footer_lines.size()) << "the two statistics should wrap alike";
    ASSERT_EQ(ia.width, ib.width);
    ASSERT_EQ(ia.height, ib.height);
    long differ = 0, outside = 0, intruding = 0;
    for (int y = 0; y < ia.height; ++y)
      for (int x = 0; x < ia.width; ++x) {
        const bool d = !std::equal(ia.at(x, y), ia.at(x, y) + 3, ib.at(x, y));
        differ += d;
        outside += d && !inside(la.footer, x, y) && !inside(lb.footer, x, y);
        // The footer's band of rows holds nothing but the footer's text.
        intruding += y >= la.footer.y && !inside(la.footer, x, y) && !white(ia, x, y);
      }
    EXPECT_GT(differ, 50) << "the footer is missing or does not carry the run's numbers";
    EXPECT_EQ(outside, 0) << "the statistics changed pixels outside the footer";
    EXPECT_EQ(intruding, 0) << "something other than the footer is drawn in the footer's rows";
  }
}

// A two-run figure names both runs' statistics: the 0.7 run's own blocks show in its footer line.
TEST(FigureFooter, TwoRunsGiveBothRunsNumbers) {
  FigureLayout l;
  ForceFigureOptions o;
  o.width = 900;
  o.height = 600;
  const FieldSet b = with_stats(vb::synthetic::synthetic_fields(0.7), "b", golden_statistics(5, 1));
  render_force_figure(
      canvas(), with_stats(vb::synthetic::synthetic_fields(0.9), "a", golden_statistics(30, 3)), &b, o, &l);
  std::string all;
  for (const std::string& s : l.footer_lines) all += s + "\n";
  EXPECT_NE(all.find("e = 0.9: 50 s measured, 30 blocks"), std::string::npos) << all;
  EXPECT_NE(all.find("0.7: 8.33 s measured, 5 blocks"), std::string::npos) << all;
  EXPECT_NE(all.find("first look: 5 blocks"), std::string::npos) << all;
}

namespace {
// The synthetic runs with bin 0 of force_md_mean ten times the largest of the other bins (stacked or touching
// intruders, as in the paper's bed: 0.45 W_I against ~0.03).
std::vector<vb::Field> tall_bin0(double restitution, double* bin0, std::vector<double>* rest) {
  std::vector<vb::Field> f = vb::synthetic::synthetic_fields(restitution);
  for (vb::Field& m : f)
    if (m.name == "force_md_mean") {
      double top = 0;
      for (std::size_t i = 1; i < m.value.size(); ++i) top = std::max(top, std::fabs(m.value[i]));
      m.value[0] = 10 * top;
      *bin0 = m.value[0];
      rest->clear();
      for (std::size_t i = 1; i < m.value.size(); ++i) rest->push_back(m.value[i]);
    }
  return f;
}
}  // namespace

TEST(ForceInset, RangeIsSetByTheBinsItIsAboutWithBinZeroBroken) {
  double b09 = 0, b07 = 0;
  std::vector<double> r09, r07;
  const FieldSet run = with_stats(tall_bin0(0.9, &b09, &r09), "a", golden_statistics(30, 3));
  const FieldSet other = with_stats(tall_bin0(0.7, &b07, &r07), "b", golden_statistics(30, 3));
  ASSERT_EQ(r09.size(), r07.size());
  ForceFigureOptions o;  // the default 900 × 600 px
  FigureLayout l;
  render_force_figure(canvas(), run, &other, o, &l);
  ASSERT_GT(l.inset.w, 0);
  // Bin 0 is off the range, every other bin (± its error 0.002) and zero inside it.
  EXPECT_LT(l.inset_y1, std::min(b09, b07));
  EXPECT_EQ(l.inset_off_scale, 2) << "each curve's bin 0 gets a break mark";
  double lo = 0, hi = 0, diff = 0;
  for (std::size_t i = 0; i < r09.size(); ++i) {
    lo = std::min({lo, r09[i] - 0.002, r07[i] - 0.002});
    hi = std::max({hi, r09[i] + 0.002, r07[i] + 0.002});
    diff = std::max(diff, std::fabs(r09[i] - r07[i]));
  }
  EXPECT_LE(l.inset_y0, lo);
  EXPECT_GE(l.inset_y1, hi);
  // Padded by 12 % of the span on each side, and widened where the inset's legend would hide data.
  EXPECT_GE(l.inset_y1 - l.inset_y0, 1.24 * (hi - lo) - 1e-12);
  // So the 0.9-versus-0.7 difference takes a visible share of the inset's height, several times what it
  // took with bin 0 in the range (the old rule: every point, padded alike).
  const double share = diff / (l.inset_y1 - l.inset_y0);
  const double old_share = diff / (1.24 * (std::max(b09, b07) + 0.002 - lo));
  EXPECT_GT(share, 0.25) << diff << " of " << l.inset_y1 - l.inset_y0;
  EXPECT_GT(share, 4 * old_share) << share << " against " << old_share;
}

TEST(ForceInset, RangeFunctionLeavesOutBinZeroOnly) {
  Curve c;
  c.x = {0.5, 1.5, 2.5, 3.5};
  c.y = {1.0, 0.03, -0.02, 0.01};
  c.err = {0.1, 0.01, 0.01, 0.01};
  const Curve cs[] = {c};
  const auto [y0, y1] = inset_y_range(cs, 0.0);
  EXPECT_DOUBLE_EQ(y0, -0.03);
  EXPECT_DOUBLE_EQ(y1, 0.04);
  // Without data beyond bin 0 the range is every point's.
  Curve only = c;
  only.y = {1.0, NAN, NAN, NAN};
  const Curve os[] = {only};
  const auto [z0, z1] = inset_y_range(os, 0.0);
  EXPECT_DOUBLE_EQ(z0, 0.0);
  EXPECT_DOUBLE_EQ(z1, 1.1);
}

// The inset of a bed like the paper's, bin 0 ten times the rest: drawn clipped, a break mark where each
// curve leaves the range, its values noted under the axis.
TEST(GoldenFigure, Fig5InsetWithBinZeroBroken) {
  double b09 = 0, b07 = 0;
  std::vector<double> r09, r07;
  const FieldSet run = with_stats(tall_bin0(0.9, &b09, &r09), "a", golden_statistics(30, 3));
  const FieldSet other = with_stats(tall_bin0(0.7, &b07, &r07), "b", golden_statistics(5, 1));
  ForceFigureOptions o;
  o.width = 512;
  o.height = 340;
  vb::test::expect_golden("figure_force_inset_broken", render_force_figure(canvas(), run, &other, o));
}

// The held-pair sweep (issue 24): the held points in their series' colour, the free pair's binned curve
// beside them, and a folder that is not a held pair refused naming the key that makes one.
TEST(FigureSweep, DrawsHeldPointsBesideTheFreePairAndRefusesAFreeRun) {
  const RunStatistics st = golden_statistics(20, 2);
  const FieldSet free = with_stats(vb::synthetic::synthetic_fields(0.9), "free", st);
  FigureLayout layout;
  const vb::io::Image im = render_sweep_figure(canvas(), sweep_series(st, &free), {600, 400}, &layout);
  ASSERT_EQ(im.width, 600);
  int red = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      const std::uint8_t* c = im.at(x, y);
      red += c[0] > 150 && c[1] < 80 && c[2] < 80;
    }
  EXPECT_GT(red, 200) << "the held points and their line";
  ASSERT_GE(layout.footer_lines.size(), 2u);
  EXPECT_NE(layout.footer_lines[0].find("9 separations"), std::string::npos) << layout.footer_lines[0];
  SweepSeries bad;
  bad.held.push_back(free);
  try {
    render_sweep_figure(canvas(), std::vector<SweepSeries>{bad}, {600, 400});
    ADD_FAILURE() << "a free pair's folder drawn as a held one";
  } catch (const vb::Error& e) {
    EXPECT_NE(std::string(e.what()).find("intruders.held_separation"), std::string::npos) << e.what();
  }
}
