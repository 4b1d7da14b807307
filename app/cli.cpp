#include "app/cli.h"

#include <cmath>

#include "engine/core/error.h"

namespace pushbench::app {

Vec2 parse_vec2(const std::string& text, const std::string& flag) {
  const auto comma = text.find(',');
  if (comma != std::string::npos) {
    try {
      size_t n1 = 0, n2 = 0;
      const std::string a = text.substr(0, comma), b = text.substr(comma + 1);
      const double x = std::stod(a, &n1), y = std::stod(b, &n2);
      if (n1 == a.size() && n2 == b.size() && std::isfinite(x) && std::isfinite(y)) return {x, y};
    } catch (const std::exception&) {
    }
  }
  throw InputError(flag + ": expected two numbers 'x,y' in metres, got '" + text + "'");
}

GoalTolerance parse_tolerance(const ToleranceFlags& flags, bool has_heading) {
  GoalTolerance t;
  if (!flags.tolerance.empty()) {
    const std::string& text = flags.tolerance;
    const size_t comma = text.find(',');
    double v[2] = {0, 0};
    bool ok = comma != std::string::npos && text.find(',', comma + 1) == std::string::npos;
    for (int i = 0; ok && i < 2; ++i) {
      const std::string part = i == 0 ? text.substr(0, comma) : text.substr(comma + 1);
      try {
        size_t n = 0;
        v[i] = std::stod(part, &n);
        ok = n == part.size() && !part.empty();
      } catch (const std::exception&) {
        ok = false;
      }
    }
    if (!ok)
      throw InputError("--tolerance: expected 'POS_M,ANGLE_DEG' (e.g. 0.005,1.5), got '" + text +
                       "'");
    t.position = v[0];
    t.heading = v[1];
  }
  t.coverage = flags.coverage;
  if (const std::string p = tolerance_problem(t, has_heading, "--"); !p.empty())
    throw InputError(p);
  return t;
}

void add_tolerance_options(CLI::App* c, ToleranceFlags& flags) {
  c->add_option("--tolerance", flags.tolerance,
                "How near counts as there: POS_M,ANGLE_DEG, the marker's distance (m) and, with a "
                "goal heading, the heading (degrees); default 0.022,10 (the paper's rule)");
  c->add_option("--coverage", flags.coverage,
                "Success when the object covers at least this share of its outline placed at the "
                "goal pose, in (0, 1] (e.g. 0.95; needs a goal heading); replaces --tolerance");
}

GoalArg parse_goal(const std::string& text, const std::string& flag) {
  // Split on commas; each part must be a whole finite number.
  std::vector<double> v;
  size_t from = 0;
  bool ok = true;
  while (ok) {
    const size_t comma = text.find(',', from);
    const std::string part = text.substr(from, comma == std::string::npos ? comma : comma - from);
    try {
      size_t n = 0;
      const double x = std::stod(part, &n);
      ok = n == part.size() && std::isfinite(x);
      v.push_back(x);
    } catch (const std::exception&) {
      ok = false;
    }
    if (comma == std::string::npos) break;
    from = comma + 1;
  }
  if (!ok || (v.size() != 2 && v.size() != 3))
    throw InputError(flag + ": expected 'x,y' (m) or 'x,y,theta' (m, m, degrees), got '" + text +
                     "'");
  GoalArg g{{v[0], v[1]}, std::nullopt};
  if (v.size() == 3) {
    if (std::abs(v[2]) > 360.0)
      throw InputError(flag + ": the heading must be in [-360, 360] degrees, got '" + text + "'");
    g.heading = wrap_angle(deg2rad(v[2]));
  }
  return g;
}

CLI::Option* add_seed_option(CLI::App* c, uint64_t& seed, const std::string& help) {
  auto check = [](const std::string& text) -> std::string {
    const bool digits = !text.empty() && text.size() <= 20 &&
                        text.find_first_not_of("0123456789") == std::string::npos;
    // 18446744073709551615 is the largest; compare as text of the same length.
    if (digits && (text.size() < 20 || text <= "18446744073709551615")) return "";
    return "must be a whole number in [0, 18446744073709551615], got '" + text + "'";
  };
  return c->add_option("--seed", seed, help)
      ->check(CLI::Validator(check, "UINT64"))
      ->capture_default_str();
}

std::string empty_flag_value(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--") break;
    if (a.size() > 3 && a.rfind("--", 0) == 0 && a.back() == '=') return a.substr(0, a.size() - 1);
  }
  return "";
}

nlohmann::json pose_json(const Pose2& X) {
  return {{"x", X.p.x}, {"y", X.p.y}, {"theta", X.theta}};
}

CLI::Option* add_scene_option(CLI::App* c, std::string& scene, const std::string& help) {
  return c->add_option("--scene", scene, help)->capture_default_str();
}

CLI::Option* add_object_option(CLI::App* c, std::string& object, bool required,
                               const std::string& help) {
  CLI::Option* o = c->add_option("--object", object, help);
  return required ? o->required() : o->capture_default_str();
}

CLI::Option* add_start_option(CLI::App* c, std::string& start, const std::string& help) {
  return c->add_option("--start", start, help);
}

CLI::Option* add_json_flag(CLI::App* c, bool& json, const std::string& help) {
  return c->add_flag("--json", json, help);
}

void add_regression_options(CLI::App* c, int& k, double& kw, double& offset) {
  c->add_option("--k", k, "Neighbours of the kernel regression")->capture_default_str();
  c->add_option("--kw", kw, "Kernel width Kw (m)")->capture_default_str();
  c->add_option(
       "--offset", offset,
       "Length of the query displacement s (m); 0 = the 90th percentile of the strategy's |s|")
      ->capture_default_str();
}

CLI::Option* add_perturb_option(CLI::App* c, std::string& perturb, const std::string& help) {
  return c->add_option("--perturb", perturb, help)->check([](const std::string& v) {
    return v.empty() ? std::string("give ground=, contact= or com=") : std::string();
  });
}

}  // namespace pushbench::app
