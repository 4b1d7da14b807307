// pushbench figure strategy|trajectories|learning|table|layout: the paper's Figs. 7-11 as PNG
// (at a size and DPI for a paper) or SVG, from the same drawing description.
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "app/cli.h"
#include "app/commands/figure_parts.h"
#include "app/render_flags.h"
#include "draw/svg.h"
#include "engine/core/atomic_file.h"
#include "engine/experiment/results.h"
#include "engine/fidelity/paths.h"
#include "engine/report/sweeps.h"
#include "engine/scene/assets.h"
#include "engine/strategy/strategy.h"
#include "media/image_io.h"
#include "render/figures/figures.h"
#include "render/gl/raster.h"

namespace fs = std::filesystem;

namespace pushbench::app {

render::FigureStyle style_of(const FigureOptions& o, double w, double h) {
  if (!(o.dpi >= 30.0 && o.dpi <= 1200.0)) throw InputError("--dpi: must be within 30..1200");
  // NaN is neither "given" nor "default": refuse it instead of falling back quietly.
  if (std::isnan(o.width_in) || std::isnan(o.height_in))
    throw InputError("--width/--height: not a number");
  render::FigureStyle st{o.width_in > 0 ? o.width_in : w, o.height_in > 0 ? o.height_in : h, o.dpi};
  if (st.width_in < 1.0 || st.height_in < 1.0 || st.width_in > 40.0 || st.height_in > 40.0)
    throw InputError("--width/--height: figures must be 1..40 inches");
  if (st.width_px() > 16384 || st.height_px() > 16384)
    throw InputError("--dpi: the figure would exceed 16384 px");
  return st;
}

std::string write_figure(const draw::Canvas& c, const FigureOptions& o,
                         const render::FigureStyle& st) {
  const std::string path = o.out.empty() ? "out/fig-" + o.kind + ".png" : o.out;
  const std::string ext = fs::path(path).extension().string();
  if (ext != ".png" && ext != ".svg")
    throw InputError("--out: '" + path + "' must end in .png or .svg");
  if (fs::path(path).has_parent_path()) {
    std::error_code ec;
    fs::create_directories(fs::path(path).parent_path(), ec);
  }
  if (ext == ".svg") {
    write_file_atomically(path, draw::to_svg(c, st.dpi));
  } else {
    render::Rasterizer r(backend_of(o.gl));
    media::write_png(path, r.draw(c), st.dpi);
  }
  std::printf("wrote %s (%d x %d px, %.0f dpi)\n", path.c_str(), c.width, c.height, st.dpi);
  return path;
}

namespace {

int run_coverage(const FigureOptions& o) {
  if (o.strategies.empty()) throw InputError("--strategy: give at least one");
  if (o.strategies.size() > 4) throw InputError("--strategy: at most four");
  std::vector<render::CoveragePanel> panels;
  std::string object = o.object;
  for (const std::string& file : o.strategies) {
    std::string warning;
    const PushStrategy s = load_strategy(file, &warning);
    if (!warning.empty()) spdlog::warn("{}", warning);
    if (s.samples.empty()) throw InputError(file + ": strategy has no samples");
    const auto it = s.meta.find("object");
    if (object.empty()) {
      if (it == s.meta.end())
        throw InputError("--object: required (" + file + " does not name its object)");
      object = it->second;
    } else if (o.object.empty() && it != s.meta.end() && it->second != object) {
      throw InputError(file + ": a strategy for '" + it->second + "', not '" + object +
                       "' (give --object to draw them on one outline anyway)");
    }
    render::CoveragePanel p{fs::path(file).stem().string() + " (" + collection_of(s.meta) + ")",
                            coverage_of(s.samples),
                            {}};
    for (const PushSample& smp : s.samples) p.stances.push_back(smp.p);
    panels.push_back(std::move(p));
  }
  const ObjectDef obj = load_object(resolve_asset(object, "objects"));
  const auto st = style_of(o, 8.0, 4.0 * panels.size());
  write_figure(render::figure_coverage(panels, obj, st), o, st);
  return kOk;
}

int run_pushes(const FigureOptions& o) {
  if (o.paths.empty()) throw InputError("--paths: give at least one");
  // Panels in the order of the first file's pushes; later files add their tracks to them.
  std::vector<render::PushPathPanel> panels;
  std::map<std::string, ObjectDef> objects;
  std::map<std::string, int> colour_of;  // a label keeps its colour
  for (const std::string& file : o.paths) {
    for (PathRun& r : parse_push_paths(read_text_file(file), file)) {
      auto it = std::find_if(panels.begin(), panels.end(),
                             [&](const render::PushPathPanel& p) { return p.title == r.push; });
      if (it == panels.end()) {
        if (!objects.count(r.object))
          objects.emplace(r.object, load_object(resolve_asset(r.object, "objects")));
        panels.push_back({r.push, objects.at(r.object).outline, 0.05, {}});
        it = panels.end() - 1;
      }
      const int colour =
          colour_of.emplace(r.label, static_cast<int>(colour_of.size())).first->second;
      it->tracks.push_back({r.label, std::move(r.object_path), std::move(r.pusher_path), colour});
    }
  }
  if (panels.empty()) throw InputError(o.paths.front() + ": no runs");
  const auto st = style_of(o, 14.0, 9.0);
  write_figure(render::figure_push_paths(panels, st), o, st);
  return kOk;
}

int run_strategy(const FigureOptions& o) {
  std::string warning;
  const PushStrategy s = load_strategy(o.strategy, &warning);
  if (!warning.empty()) spdlog::warn("{}", warning);
  if (s.samples.empty()) throw InputError(o.strategy + ": strategy has no samples");
  std::string object = o.object;
  if (object.empty()) {
    auto it = s.meta.find("object");
    if (it == s.meta.end())
      throw InputError("--object: required (the strategy does not name its object)");
    object = it->second;
  }
  const ObjectDef obj = load_object(resolve_asset(object, "objects"));
  const auto st = style_of(o, 6.0, 5.0);
  write_figure(render::figure_strategy(s.samples, obj, st), o, st);
  return kOk;
}

bool selected(const TrialOutcome& t, const std::vector<std::string>& select) {
  for (const std::string& kv : select) {
    const size_t eq = kv.find('=');
    if (eq == std::string::npos) throw InputError("--select: '" + kv + "' is not key=value");
    const std::string k = kv.substr(0, eq), v = kv.substr(eq + 1);
    const std::string have =
        k == "scene"     ? t.spec.scene
        : k == "object"  ? t.spec.object
        : k == "start"   ? t.spec.start
        : k == "method"  ? t.spec.method
        : k == "trial"   ? std::to_string(t.spec.trial)
        : k == "outcome" ? outcome_name(t.result.outcome)
                         : throw InputError("--select: unknown key '" + k +
                                            "' (scene, object, start, method, trial, outcome)");
    if (have != v) return false;
  }
  return true;
}

int run_trajectories(const FigureOptions& o) {
  const ResultsFile r = load_results(o.trials);
  if (o.max_panels < 1 || o.max_panels > 12) throw InputError("--max: must be within 1..12");
  std::vector<render::TrajectoryPanel> panels;
  std::string trial_scene;  // the scene of the trials drawn, when the file names it per trial
  int with_tracks = 0;
  for (const TrialOutcome& t : r.trials) {
    if (t.result.robot_track.empty()) continue;
    ++with_tracks;
    if (!selected(t, o.select) || static_cast<int>(panels.size()) >= o.max_panels) continue;
    if (!panels.empty() && t.spec.scene != trial_scene)
      throw InputError("--select: the trials chosen are on more than one scene; add scene=NAME");
    trial_scene = t.spec.scene;
    panels.push_back({t.spec.object + " " + t.spec.start + " " +
                          (t.spec.method == "learned" ? "ours" : t.spec.method) + " #" +
                          std::to_string(t.spec.trial),
                      t.result.robot_track, t.result.object_track, t.spec.goal, t.result.success(),
                      t.result.planned_path});
  }
  if (with_tracks == 0)
    throw InputError(o.trials + ": no trial has tracks (run the experiment with --tracks)");
  if (panels.empty()) throw InputError("--select: no trial with tracks matches");
  const std::string scene_name = !o.scene.empty()       ? o.scene
                                 : !trial_scene.empty() ? trial_scene
                                                        : r.scene;
  const SceneDef scene = load_scene(resolve_asset(scene_name, "scenes"));
  const auto st = style_of(o, 9.0, panels.size() > 3 ? 6.0 : 3.6);
  write_figure(render::figure_trajectories(panels, scene.table_size, scene.obstacles, 0.022, st), o,
               st);
  return kOk;
}

int run_learning(const FigureOptions& o) {
  const ResultsFile r = load_results(o.results);
  if (r.kind != "learning")
    throw InputError(o.results + ": a '" + r.kind + "' result, not 'learning'");
  // (object, collection) -> samples -> (ok, n); the collection is the trials' method.
  std::map<std::pair<std::string, std::string>, std::map<int, std::pair<int, int>>> tally;
  std::set<std::string> objects;
  for (const TrialOutcome& t : r.trials) {
    auto& c = tally[{t.spec.object, t.spec.method}][t.spec.samples];
    c.first += t.result.success();
    ++c.second;
    objects.insert(t.spec.object);
  }
  if (tally.empty()) throw InputError(o.results + ": no trials");
  // One series per object; with both collections, a panel per collection, an object keeping
  // its colour in both.
  std::vector<render::Series> random, active;
  for (const auto& [key, counts] : tally) {
    render::Series s{key.first, {}};
    s.colour = static_cast<int>(std::distance(objects.begin(), objects.find(key.first)));
    for (const auto& [n, c] : counts) s.points.push_back({double(n), 100.0 * c.first / c.second});
    (key.second == "active" ? active : random).push_back(s);
  }
  if (!random.empty() && !active.empty()) {
    const auto st = style_of(o, 11.0, 4.0);
    write_figure(render::figure_learning_pair(random, active, st), o, st);
    return kOk;
  }
  const auto& series = random.empty() ? active : random;
  const auto st = style_of(o, 6.0, 4.0);
  write_figure(render::figure_learning(series, st), o, st);
  return kOk;
}

int run_headings(const FigureOptions& o) {
  const ResultsFile r = load_results(o.results);
  if (r.kind != "headings")
    throw InputError(o.results + ": a '" + r.kind + "' result, not 'headings'");
  std::vector<render::Series> series;
  double top = 0.0;
  for (const HeadingCurve& c : heading_curves(r.trials)) {
    render::Series s{c.object, {}};
    for (size_t i = 0; i < c.median.size(); ++i) {
      s.points.push_back({double(i), rad2deg(c.median[i])});
      top = std::max(top, rad2deg(c.median[i]));
    }
    series.push_back(std::move(s));
  }
  if (series.empty())
    throw InputError(o.results +
                     ": no trial has a heading error record (run `experiment headings`)");
  const double step = top > 90.0 ? 30.0 : top > 45.0 ? 15.0 : 10.0;
  const render::LineChart chart{"simulated time (s)",
                                "median heading error (deg)",
                                step * std::ceil(top / step),
                                step,
                                false,
                                10.0,
                                "success: within 10 deg"};
  const auto st = style_of(o, 7.0, 4.0);
  write_figure(render::figure_lines(series, chart, st), o, st);
  return kOk;
}

int run_placement(const FigureOptions& o) {
  const ResultsFile r = load_results(o.results);
  if (r.kind != "placement")
    throw InputError(o.results + ": a '" + r.kind + "' result, not 'placement'");
  const double asked = r.meta.value("coverage", 0.95);
  std::vector<render::Series> series;
  for (const CoverageCurve& c : coverage_curves(r.trials)) {
    render::Series s{object_label(c.object), {}};
    for (size_t i = 0; i < c.mean.size(); ++i) s.points.push_back({double(i), 100.0 * c.mean[i]});
    series.push_back(std::move(s));
  }
  if (series.empty())
    throw InputError(o.results + ": no trial has a coverage record (run `experiment placement`)");
  char label[64];
  std::snprintf(label, sizeof label, "success: %g %% covered", 100.0 * asked);
  const render::LineChart chart{
      "simulated time (s)", "mean coverage (%)", 100.0, 20.0, false, 100.0 * asked, label};
  const auto st = style_of(o, 7.0, 4.0);
  const std::string path = write_figure(render::figure_lines(series, chart, st), o, st);
  // Beside it, PATH-worst.EXT: each object's trial with the least final coverage.
  std::vector<render::PlacementPanel> panels;
  for (const TrialOutcome& t : worst_placements(r.trials)) {
    const ObjectDef object = load_object(resolve_asset(t.spec.object, "objects"));
    char title[160];
    std::snprintf(title, sizeof title, "%s #%d: %.3f (best %.3f)",
                  object_label(t.spec.object).c_str(), t.spec.trial, t.result.coverage,
                  t.result.best_coverage);
    panels.push_back({title,
                      object.marker_footprint(),
                      {t.spec.goal, t.spec.heading.value_or(0.0)},
                      t.result.final_pose});
  }
  FigureOptions worst = o;
  const fs::path p(path);
  worst.out = (p.parent_path() / (p.stem().string() + "-worst" + p.extension().string())).string();
  const auto wst = style_of(o, 9.0, 6.0);
  write_figure(render::figure_placements(panels, wst), worst, wst);
  return kOk;
}

int run_table(const FigureOptions& o) {
  const ResultsFile r = load_results(o.results);
  if (r.kind != "table") throw InputError(o.results + ": a '" + r.kind + "' result, not 'table'");
  if (r.trials.empty()) throw InputError(o.results + ": no trials");
  const std::vector<Table> blocks = table_blocks(r.trials);
  Table table = side_by_side(blocks);
  for (std::string& h : table.header) {
    const size_t sp = h.rfind(' ');
    if (sp != std::string::npos && (h.substr(sp + 1) == "dipole" || h.substr(sp + 1) == "ours"))
      h = h.substr(0, sp) + (h.substr(sp + 1) == "ours" ? "\nours" : "\ndipole");
  }
  const auto st = style_of(o, 12.0, 3.2);
  int ok = 0;
  for (const auto& t : r.trials) ok += t.result.success() && t.spec.method == "learned";
  const std::string caption = "Success rate (%) over " + std::to_string(r.trials.size()) +
                              " trials; seed " + r.meta.value("seed", nlohmann::json(0)).dump();
  const std::string path =
      write_figure(render::figure_table(table.header, table.rows, caption, st), o, st);
  const std::string md_path = (fs::path(path).replace_extension(".md")).string();
  write_file_atomically(md_path, table_markdown(r.trials));
  std::printf("wrote %s (the Markdown of the image)\n", md_path.c_str());
  return kOk;
}

void common(CLI::App* c, FigureOptions& o) {
  c->add_option("--out", o.out, "Output .png or .svg (default out/fig-<figure>.png)");
  c->add_option("--width", o.width_in, "Width (inches; default per figure)");
  c->add_option("--height", o.height_in, "Height (inches; default per figure)");
  c->add_option("--dpi", o.dpi, "Dots per inch: pixel size, stroke and text scale, PNG metadata")
      ->capture_default_str();
  c->add_option("--gl", o.gl, "Off-screen GL backend: osmesa | egl");
}

}  // namespace

namespace {

/// Adds one figure's subcommand to `f`, its options and its run; returns both to add the
/// figure's own options to.
std::pair<CLI::App*, std::shared_ptr<FigureOptions>> add_figure(CLI::App* f, Action& action,
                                                                const char* name, const char* help,
                                                                int (*run)(const FigureOptions&)) {
  auto o = std::make_shared<FigureOptions>();
  o->kind = name;
  CLI::App* c = f->add_subcommand(name, help);
  common(c, *o);
  c->callback([o, run, &action] { action = [o, run] { return run(*o); }; });
  return std::make_pair(c, o);
}

/// The figures drawn from strategies and from trials' tracks.
void register_strategy_figures(CLI::App* f, Action& action) {
  auto add = [&](const char* name, const char* help, int (*run)(const FigureOptions&)) {
    return add_figure(f, action, name, help, run);
  };
  {
    auto [c, o] =
        add("strategy", "Fig. 7: every sample's robot and object displacement around the object.",
            run_strategy);
    c->add_option("--strategy", o->strategy, "Strategy CSV")->required();
    c->add_option("--object", o->object, "Object asset (default: the strategy's)");
  }
  {
    auto [c, o] = add("coverage",
                      "What a strategy covers: where round the object the robot stood, which way "
                      "it pushed and which way the object went (binned in the marker frame); "
                      "give --strategy twice to set two collections side by side.",
                      run_coverage);
    c->add_option("--strategy", o->strategies, "Strategy CSV (up to four)")->required();
    c->add_option("--object", o->object, "Object asset (default: the strategies')");
  }
  {
    auto [c, o] =
        add("trajectories", "Fig. 8: robot and object paths of chosen trials.", run_trajectories);
    c->add_option("--trials", o->trials, "Experiment result JSON made with --tracks")->required();
    c->add_option("--select", o->select,
                  "Filters key=value (scene, object, start, method, trial, outcome)")
        ->delimiter(',');
    c->add_option("--max", o->max_panels, "At most this many panels")->capture_default_str();
    o->scene.clear();
    c->add_option("--scene", o->scene, "Scene for the table size (default: the result's)");
  }
}

/// The figures drawn from sweeps' results, fidelity's paths and a scene.
void register_result_figures(CLI::App* f, Action& action) {
  auto add = [&](const char* name, const char* help, int (*run)(const FigureOptions&)) {
    return add_figure(f, action, name, help, run);
  };
  {
    auto [c, o] =
        add("learning", "Fig. 9: success rate against the number of samples.", run_learning);
    c->add_option("--results", o->results, "Result JSON of `experiment learning`")->required();
  }
  {
    auto [c, o] = add("headings",
                      "How the heading error falls over the deliveries to goals with a heading: "
                      "the median over each object's trials, per simulated second.",
                      run_headings);
    c->add_option("--results", o->results, "Result JSON of `experiment headings`")->required();
  }
  {
    auto [c, o] = add("placement",
                      "Placements to a pose: each object's mean coverage per simulated second, "
                      "and beside it (-worst) each object's worst trial, its end over its goal.",
                      run_placement);
    c->add_option("--results", o->results, "Result JSON of `experiment placement`")->required();
  }
  {
    auto [c, o] = add(
        "table", "Fig. 11 as an image, and the Markdown it came from (beside it, .md).", run_table);
    c->add_option("--results", o->results, "Result JSON of `experiment table`")->required();
  }
  {
    auto [c, o] = add("pushes",
                      "The canonical pushes of `pushbench fidelity`: the object's and the "
                      "pusher's paths in each simulator, one panel per push.",
                      run_pushes);
    c->add_option("--paths", o->paths,
                  "Push paths JSON (pushbench fidelity --paths, pushbench_mujoco_fidelity "
                  "--paths); give it again to overlay another simulator")
        ->required();
  }
  {
    auto [c, o] =
        add("layout", "Fig. 10: the table, the start poses A-F and the goal.", run_layout);
    add_scene_option(c, o->scene);
    c->add_option("--object", o->object, "Object drawn at the starts (default L-shape)");
    c->add_option("--results", o->results,
                  "Result JSON of `experiment obstacles` (e.g. --goals random:N): its goals on "
                  "this scene instead of the scene's, marked delivered, not delivered, or "
                  "refused by the one rule with the reason");
  }
}

}  // namespace

void register_figure(CLI::App& app, Action& action) {
  CLI::App* f = app.add_subcommand(
      "figure",
      "The paper's figures as PNG or SVG: strategy (Fig. 7), trajectories "
      "(Fig. 8), learning (Fig. 9), layout (Fig. 10), table (Fig. 11); headings (the "
      "heading error over deliveries to goals with a heading); placement (coverage over time, "
      "the worst placements); coverage (what a strategy "
      "covers); pushes (each fidelity push's path, in pushbench and MuJoCo).");
  f->require_subcommand(1);
  register_strategy_figures(f, action);
  register_result_figures(f, action);
}

}  // namespace pushbench::app
