// Figures: each carries what the paper's figure shows, where it should be.
#include "render/figures/figures.h"

#include <gtest/gtest.h>

#include "render/figures/figure_parts.h"
#include "tests/frames/render_test_util.h"

namespace pushbench::render {
namespace {

const draw::Text* find_text(const draw::Canvas& c, const std::string& part) {
  for (const draw::Primitive& p : c.items)
    if (const draw::Text* t = std::get_if<draw::Text>(&p);
        t && t->text.find(part) != std::string::npos)
      return t;
  return nullptr;
}

template <class T>
int count(const draw::Canvas& c) {
  int n = 0;
  for (const draw::Primitive& p : c.items) n += std::holds_alternative<T>(p);
  return n;
}

TEST(Figures, StrategyDrawsTwoArrowsPerSampleAndCountsThemInTheCaption) {
  const ObjectDef obj = test::object("L-shape");
  std::vector<PushSample> samples(37);
  for (size_t i = 0; i < samples.size(); ++i) {
    samples[i].p = unit(0.17 * i) * 0.15;
    samples[i].r = unit(0.17 * i) * -0.04;
    samples[i].s = unit(0.17 * i) * -0.02;
    samples[i].source = i < 30 ? SampleSource::kInitial : SampleSource::kSupplemental;
  }
  const FigureStyle st{.width_in = 4, .height_in = 3, .dpi = 150};
  const draw::Canvas c = figure_strategy(samples, obj, st);
  EXPECT_EQ(c.width, 600);
  EXPECT_EQ(c.height, 450);
  const draw::Text* caption = find_text(c, "samples");
  ASSERT_NE(caption, nullptr);
  EXPECT_NE(caption->text.find("37 samples (7 supplemental)"), std::string::npos) << caption->text;
  // Each arrow is a shaft (stroke) and a head (fill): 2 arrows per sample, plus the outline.
  EXPECT_GE(count<draw::Stroke>(c), 2 * 37);
  EXPECT_GE(count<draw::Fill>(c), 2 * 37);
  const draw::Image img = test::rasterizer().draw(c);
  EXPECT_GT(test::ink_pixels(img, 0, 0, img.width, img.height, {255, 255, 255, 255}),
            0.05 * img.width * img.height);
}

TEST(Figures, LearningCurvePutsFullSuccessOnTheTopGridLine) {
  const std::vector<Series> series{{"disk", {{25, 0}, {100, 50}, {400, 100}}},
                                   {"box", {{25, 10}, {400, 90}}}};
  const draw::Canvas c = figure_learning(series, {.width_in = 6, .height_in = 4, .dpi = 100});
  ASSERT_NE(find_text(c, "number of samples"), nullptr);
  const draw::Text* ylabel = find_text(c, "success rate");
  ASSERT_NE(ylabel, nullptr);
  EXPECT_TRUE(ylabel->vertical);
  ASSERT_NE(find_text(c, "disk"), nullptr);  // legend
  // The 100 % tick label and the (400, 100) point share a y.
  const draw::Text* hundred = nullptr;
  for (const draw::Primitive& p : c.items)
    if (const draw::Text* t = std::get_if<draw::Text>(&p);
        t && t->text == "100" && t->anchor == draw::Anchor::kEnd)
      hundred = t;
  ASSERT_NE(hundred, nullptr);
  bool found = false;
  for (const draw::Primitive& p : c.items)
    if (const draw::Disc* d = std::get_if<draw::Disc>(&p);
        d && std::abs(d->centre.y - (hundred->at.y - 4.5)) < 0.5)
      found = true;
  EXPECT_TRUE(found) << "a point at 100 % lies on the 100 % grid line";
}

// Twelve series: the eleventh and twelfth take the first two colours again, dashed, so that no
// two lines look alike; the first ten are solid.
TEST(Figures, SeriesPastTenAreDashedInTheirColour) {
  std::vector<Series> series;
  for (int i = 0; i < 12; ++i)
    series.push_back({"s" + std::to_string(i), {{0.0, 5.0 * i}, {100.0, 5.0 * i + 1.0}}});
  LineChart chart;
  chart.markers = false;
  const draw::Canvas c = figure_lines(series, chart, {.width_in = 6, .height_in = 4, .dpi = 100});
  // Strokes of each series' colour, by series: a solid line is one stroke, a dashed one many.
  auto strokes_of = [&](draw::Rgba col) {
    int n = 0;
    for (const draw::Primitive& p : c.items)
      if (const draw::Stroke* s = std::get_if<draw::Stroke>(&p);
          s && s->colour.r == col.r && s->colour.g == col.g && s->colour.b == col.b &&
          s->width > 1.5)
        ++n;
    return n;
  };
  const draw::Rgba first = figure_detail::line_colour(0), third = figure_detail::line_colour(2);
  EXPECT_EQ(figure_detail::line_colour(10).r, first.r);
  EXPECT_EQ(figure_detail::line_dash(9), 0.0);
  EXPECT_GT(figure_detail::line_dash(10), 0.0);
  // Series 2: its line and its legend swatch. Series 0 and 10 share a colour: 0's two solid
  // strokes, and 10's dashes (14 px every 28) along a plot over 300 px wide and across its swatch.
  EXPECT_EQ(strokes_of(third), 2);
  EXPECT_GE(strokes_of(first), 2 + 10);
}

TEST(Figures, TableTintsNumbersFromRedToGreen) {
  const draw::Canvas c = figure_table({"start", "ours"}, {{"A", "100"}, {"B", "0"}}, "Fig. 11",
                                      {.width_in = 3, .height_in = 2, .dpi = 100});
  const draw::Image img = test::rasterizer().draw(c);
  // Find the cell centres through their text anchors.
  const draw::Text* hi = nullptr;
  const draw::Text* lo = nullptr;
  for (const draw::Primitive& p : c.items)
    if (const draw::Text* t = std::get_if<draw::Text>(&p)) {
      if (t->text == "100") hi = t;
      if (t->text == "0") lo = t;
    }
  ASSERT_TRUE(hi && lo);
  const uint8_t* g = img.pixel(static_cast<int>(hi->at.x) + 18, static_cast<int>(hi->at.y) - 4);
  const uint8_t* r = img.pixel(static_cast<int>(lo->at.x) + 18, static_cast<int>(lo->at.y) - 4);
  EXPECT_GT(g[1], g[0]) << "100 % is green";
  EXPECT_GT(r[0], r[1]) << "0 % is red";
}

TEST(Figures, LayoutLabelsEveryStart) {
  const SceneDef scene = test::scene("fig10");
  const draw::Canvas c = figure_layout(scene, test::object("L-shape"), {});
  for (const std::string s : {"A", "B", "C", "D", "E", "F"}) {
    bool found = false;
    for (const draw::Primitive& p : c.items)
      if (const draw::Text* t = std::get_if<draw::Text>(&p); t && t->text == s) found = true;
    EXPECT_TRUE(found) << s;
  }
  EXPECT_NE(find_text(c, "goal"), nullptr);
}

TEST(Figures, LearningPairPutsEachCollectionInItsPanelWithTheObjectsColours) {
  const std::vector<Series> random{{"box", {{25, 0}, {50, 40}}, 0}, {"disk", {{25, 10}}, 1}};
  const std::vector<Series> active{{"box", {{25, 100}, {50, 100}}, 0}, {"disk", {{25, 90}}, 1}};
  const draw::Canvas c =
      figure_learning_pair(random, active, {.width_in = 10, .height_in = 4, .dpi = 100});
  const draw::Text* left = find_text(c, "random collection");
  const draw::Text* right = find_text(c, "active collection");
  ASSERT_NE(left, nullptr);
  ASSERT_NE(right, nullptr);
  EXPECT_LT(left->at.x, 0.5 * c.width);
  EXPECT_GT(right->at.x, 0.5 * c.width);
  // The box's points: the random ones left of the middle, the active ones right; one colour.
  std::vector<const draw::Disc*> dots;
  for (const draw::Primitive& p : c.items)
    if (const draw::Disc* d = std::get_if<draw::Disc>(&p); d && d->fill.a == 255) dots.push_back(d);
  ASSERT_EQ(dots.size(), 6u);
  int left_dots = 0;
  for (const draw::Disc* d : dots) left_dots += d->centre.x < 0.5 * c.width;
  EXPECT_EQ(left_dots, 3);
  EXPECT_EQ(dots[0]->fill, dots[3]->fill);  // the box in both panels
  EXPECT_NE(dots[0]->fill, dots[2]->fill);  // the box and the disk apart
  // Active's (25, 100) lies above random's (25, 0).
  EXPECT_LT(dots[3]->centre.y, dots[0]->centre.y - 100.0);
}

TEST(Figures, CoverageShadesEveryBinAndMarksTheEmptyOnesRed) {
  const ObjectDef box = test::object("box");
  std::vector<PushSample> samples;
  for (int k = 0; k < 4; ++k) {  // four stances, all pushed straight at the marker
    PushSample s;
    s.p = unit(k * 0.5 * kPi) * 0.15;
    s.r = -s.p * 0.2;
    s.s = -s.p * 0.1;
    samples.push_back(s);
  }
  CoveragePanel panel{"box", coverage_of(samples), {}};
  for (const auto& s : samples) panel.stances.push_back(s.p);
  const draw::Canvas c = figure_coverage({panel}, box, {.width_in = 8, .height_in = 4, .dpi = 100});
  // 36 ring cells and 144 grid cells; 4 of the ring's and 4 of the grid's hold a sample.
  const draw::Rgba empty{250, 215, 210, 255};
  int empty_cells = 0, filled_cells = 0;
  for (const draw::Primitive& p : c.items)
    if (const draw::Fill* f = std::get_if<draw::Fill>(&p)) {
      if (f->colour == empty)
        ++empty_cells;
      else if (f->colour.b > f->colour.r + 20)
        ++filled_cells;
    }
  EXPECT_EQ(empty_cells, 32 + 140);
  EXPECT_EQ(filled_cells, 4 + 4);
  ASSERT_NE(find_text(c, "4 of 36 stance x direction bins filled"), nullptr);
}

}  // namespace
}  // namespace pushbench::render
