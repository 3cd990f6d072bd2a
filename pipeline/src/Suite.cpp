// Offline terrain test suites: parsing, expansion, parallel runs, expectations and JUnit XML.
#include "ridgeline/pipeline/Suite.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <future>
#include <map>
#include <mutex>
#include <thread>

#include "RunOutputs.hpp"
#include "SceneYaml.hpp"
#include "YamlSection.hpp"
#include "ridgeline/grid/Deadline.hpp"
#include "ridgeline/report/Markup.hpp"

namespace ridgeline::pipeline {
namespace {

namespace fs = std::filesystem;
using yaml::Section;

// Merges `overrides` into `target` key by key (mappings recursively, everything else replaced).
void merge(YAML::Node target, const YAML::Node& overrides) {
  for (const auto& kv : overrides) {
    const std::string key = kv.first.as<std::string>();
    YAML::Node existing = target[key];
    if (existing && existing.IsMap() && kv.second.IsMap()) {
      merge(existing, kv.second);
    } else {
      target[key] = YAML::Clone(kv.second);
    }
  }
}

void parse_expect(Section s, Expectations& e) {
  // `key: null` drops an expectation set in `defaults`.
  auto unset = [&s](const char* key) {
    if (s.has(key) && s.node()[key].IsNull()) {
      s.get(key);
      return true;
    }
    return false;
  };
  auto number = [&s, &unset](const char* key, std::optional<double>& out) {
    double v = 0.0;
    if (unset(key)) {
      out.reset();
    } else if (s.number(key, v)) {
      out = v;
    }
  };
  auto count = [&s, &unset](const char* key, std::optional<int>& out) {
    int v = 0;
    if (unset(key)) {
      out.reset();
    } else if (s.integer(key, v, 0, 1000000)) {
      out = v;
    }
  };
  if (unset("reaches_goal")) {
    e.reaches_goal.reset();
  } else if (s.has("reaches_goal")) {
    bool b = true;
    s.boolean("reaches_goal", b);
    e.reaches_goal = b;
  }
  number("time_to_goal_max_s", e.time_to_goal_max_s);
  number("min_clearance_static_m", e.min_clearance_static_m);
  number("min_clearance_moving_m", e.min_clearance_moving_m);
  number("max_slope_deg", e.max_slope_deg);
  number("max_step_m", e.max_step_m);
  number("max_pitch_deg", e.max_pitch_deg);
  number("max_roll_deg", e.max_roll_deg);
  number("energy_max_j", e.energy_max_j);
  number("path_length_max_m", e.path_length_max_m);
  number("path_length_within_pct", e.path_length_within_pct);
  count("replans_max", e.replans_max);
  count("margin_violations_max", e.margin_violations_max);
  number("wall_time_max_s", e.wall_time_max_s);
  if (e.wall_time_max_s && !(*e.wall_time_max_s > 0.0)) {
    s.fail(s.node()["wall_time_max_s"], "`wall_time_max_s` must be positive [s]");
  }
  s.finish();
}

std::string line_of(const std::string& file, const YAML::Node& n) {
  return file + ":" + std::to_string(n.Mark().line + 1);
}

// The case's folder below `check --out`: the name with every character other than letters, digits
// and `-_.=` replaced by `_` (a name of dots only, which would leave the folder, too).
std::string safe_dir_name(const std::string& name) {
  std::string out;
  for (char ch : name) {
    out +=
        (std::isalnum(static_cast<unsigned char>(ch)) || ch == '-' || ch == '_' || ch == '.' || ch == '=') ? ch : '_';
  }
  if (out.find_first_not_of('.') == std::string::npos) {
    out.replace(0, out.size(), out.size(), '_');
  }
  return out;
}

Suite suite_from_yaml(const YAML::Node& root, const std::string& path, const SceneLimits& limits) {
  Suite suite;
  suite.path = path;
  suite.name = fs::path(path).stem().string();
  const std::string base_dir = fs::path(path).parent_path().string();
  Section s(root, "", path);
  s.text("name", suite.name);
  YAML::Node default_overrides;
  Expectations default_expect;
  if (s.has("defaults")) {
    Section d = s.section("defaults");
    if (d.has("overrides")) {
      default_overrides = d.get("overrides");
      if (!default_overrides.IsMap()) {
        d.fail(default_overrides, "`defaults.overrides` must be a mapping of scene keys");
      }
    }
    if (d.has("expect")) {
      parse_expect(d.section("expect"), default_expect);
    }
    d.finish();
  }
  s.require("cases");
  const YAML::Node cases = s.get("cases");
  if (!cases.IsSequence() || cases.size() == 0) {
    s.fail(cases, "`cases` must be a non-empty list");
  }
  std::map<std::string, std::string> names;    // case name -> where it was defined
  std::map<std::string, std::string> folders;  // safe_dir_name -> the case name that has it
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const std::string prefix = "cases[" + std::to_string(i) + "]";
    Section c(cases[i], prefix, path);
    c.require("scene");
    std::string scene_file;
    c.text("scene", scene_file);
    scene_file = yaml::resolve_path(base_dir, scene_file);
    std::string name = fs::path(scene_file).stem().string();
    c.text("name", name);
    Expectations expect = default_expect;
    if (c.has("expect")) {
      parse_expect(c.section("expect"), expect);
    }
    YAML::Node overrides;
    if (c.has("overrides")) {
      overrides = c.get("overrides");
      if (!overrides.IsMap()) {
        c.fail(overrides, "`" + prefix + ".overrides` must be a mapping of scene keys");
      }
    }
    std::vector<std::optional<long long>> seeds{std::nullopt};
    if (const YAML::Node n = c.get("seeds")) {
      if (!n.IsSequence() || n.size() == 0) {
        c.fail(n, "`" + prefix + ".seeds` must be a non-empty list of whole numbers");
      }
      seeds.clear();
      for (const auto& v : n) {
        const long long seed = c.as<long long>(v, "seeds", "a list of whole numbers");
        if (seed < 0) {
          c.fail(v, "`" + prefix + ".seeds` must be >= 0");
        }
        seeds.emplace_back(seed);
      }
    }
    struct Route {
      YAML::Node start, goal;
    };
    std::vector<std::optional<Route>> routes{std::nullopt};
    if (const YAML::Node n = c.get("routes")) {
      if (!n.IsSequence() || n.size() == 0) {
        c.fail(n, "`" + prefix + ".routes` must be a non-empty list of {start: [x, y], goal: [x, y]}");
      }
      routes.clear();
      for (std::size_t k = 0; k < n.size(); ++k) {
        Section r(n[k], prefix + ".routes[" + std::to_string(k) + "]", path);
        r.require("start");
        r.require("goal");
        Eigen::Vector2d probe;
        r.vector("start", probe, 2, "a list of two numbers [x, y] (metres)");
        r.vector("goal", probe, 2, "a list of two numbers [x, y] (metres)");
        r.finish();
        routes.emplace_back(Route{n[k]["start"], n[k]["goal"]});
      }
    }
    c.finish();

    Expected<YAML::Node> scene_root = load_yaml_file(scene_file, "scene", limits.max_yaml_bytes);
    if (!scene_root) {
      c.fail(cases[i]["scene"], scene_root.error().message, scene_root.error().limit);
    }
    for (std::size_t si = 0; si < seeds.size(); ++si) {
      for (std::size_t ri = 0; ri < routes.size(); ++ri) {
        YAML::Node merged = YAML::Clone(*scene_root);
        if (default_overrides) {
          merge(merged, default_overrides);
        }
        if (overrides) {
          merge(merged, overrides);
        }
        std::string case_name = name;
        if (seeds[si]) {
          if (!merged["terrain"] || !merged["terrain"]["generator"]) {
            c.fail(cases[i]["seeds"],
                   "`" + prefix + ".seeds` needs a scene with `terrain: generator:` (" + scene_file + " has none)");
          }
          merged["terrain"]["generator"]["seed"] = *seeds[si];
          case_name += "/seed=" + std::to_string(*seeds[si]);
        }
        if (routes[ri]) {
          merged["start"] = YAML::Clone(routes[ri]->start);
          merged["goal"] = YAML::Clone(routes[ri]->goal);
          case_name += "/route=" + std::to_string(ri);
        }
        const std::string where = line_of(path, cases[i]);
        const bool changed = default_overrides || overrides || seeds[si] || routes[ri];
        Expected<Scene> scene =
            parse_scene_node(merged, changed ? scene_file + " (with the overrides of " + where + ")" : scene_file,
                             fs::path(scene_file).parent_path().string(), limits);
        if (!scene) {
          throw yaml::ParseFailure(scene.error().message, scene.error().limit);
        }
        scene->path = scene_file;
        scene->name = case_name;
        const auto [it, fresh] = names.emplace(case_name, where);
        if (!fresh) {
          c.fail(cases[i], "case name '" + case_name + "' is used twice (first at " + it->second +
                               "); give the cases distinct `name`s");
        } else if (const auto [f, new_folder] = folders.emplace(safe_dir_name(case_name), case_name); !new_folder) {
          c.fail(cases[i], "case names '" + f->second + "' (" + names[f->second] + ") and '" + case_name +
                               "' share the output folder '" + f->first +
                               "' (characters other than letters, digits and -_.= become _); give the cases "
                               "distinct `name`s");
        }
        suite.cases.push_back({case_name, where, std::move(*scene), expect});
      }
    }
  }
  s.finish();
  return suite;
}

std::string fmt(double v, int decimals) {
  if (!std::isfinite(v)) {
    return v > 0 ? "inf" : (v < 0 ? "-inf" : "n/a");
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

// The terrain key two cases share a ground map under: every terrain parameter.
std::string ground_key(const Scene& scene) { return json_text(scene_parameters(scene)["terrain"]); }

}  // namespace

Expected<Suite> load_suite(const std::string& path, const SceneLimits& limits) {
  Expected<YAML::Node> root = load_yaml_file(path, "suite", limits.max_yaml_bytes);
  if (!root) {
    return root.error();
  }
  try {
    return suite_from_yaml(*root, path, limits);
  } catch (const yaml::ParseFailure& e) {
    return e.error();
  } catch (const YAML::Exception& e) {
    return Error{ErrorCode::kParse, path + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg};
  }
}

std::vector<ExpectationResult> evaluate(const Expectations& e, const RunOutcome& outcome) {
  const auto& m = outcome.result.metrics;
  std::vector<ExpectationResult> out;
  // at_most: measured <= limit passes; at_least: measured >= limit passes (NaN fails both).
  auto at_most = [&out](const char* name, double measured, double limit, int decimals) {
    const bool ok = measured <= limit;
    out.push_back(
        {name, ok, measured, limit,
         std::string(name) + ": measured " + fmt(measured, decimals) + (ok ? " <= " : " > ") + fmt(limit, decimals)});
  };
  auto at_least = [&out](const char* name, double measured, double limit, int decimals) {
    const bool ok = measured >= limit;
    out.push_back(
        {name, ok, measured, limit,
         std::string(name) + ": measured " + fmt(measured, decimals) + (ok ? " >= " : " < ") + fmt(limit, decimals)});
  };
  const bool reached = m.status == planning::RunStatus::kReached;
  if (e.reaches_goal) {
    const bool ok = reached == *e.reaches_goal;
    out.push_back({"reaches_goal", ok, reached ? 1.0 : 0.0, *e.reaches_goal ? 1.0 : 0.0,
                   std::string("reaches_goal: ") + planning::to_string(m.status) + " (" + m.reason + ")" +
                       (ok                ? ""
                        : *e.reaches_goal ? ", expected reached"
                                          : ", expected not to reach the goal")});
  }
  if (e.time_to_goal_max_s) {
    at_most("time_to_goal_max_s", reached ? m.time_to_goal_s : std::numeric_limits<double>::infinity(),
            *e.time_to_goal_max_s, 2);
  }
  if (e.min_clearance_static_m) {
    at_least("min_clearance_static_m", m.min_clearance_static_m, *e.min_clearance_static_m, 3);
  }
  if (e.min_clearance_moving_m) {
    at_least("min_clearance_moving_m", m.min_clearance_moving_m, *e.min_clearance_moving_m, 3);
  }
  if (e.max_slope_deg) {
    at_most("max_slope_deg", outcome.max_slope_deg, *e.max_slope_deg, 1);
  }
  if (e.max_step_m) {
    at_most("max_step_m", outcome.max_step_m, *e.max_step_m, 3);
  }
  // Pitch, roll and energy along the driven route need elevation: without it they are NaN, so
  // the expectation fails (n/a) rather than passing silently.
  if (e.max_pitch_deg) {
    at_most("max_pitch_deg", outcome.max_pitch_deg, *e.max_pitch_deg, 1);
  }
  if (e.max_roll_deg) {
    at_most("max_roll_deg", outcome.max_roll_deg, *e.max_roll_deg, 1);
  }
  if (e.energy_max_j) {
    at_most("energy_max_j", outcome.energy_j, *e.energy_max_j, 0);
  }
  if (e.path_length_max_m) {
    at_most("path_length_max_m", m.path_length_m, *e.path_length_max_m, 2);
  }
  if (e.path_length_within_pct) {
    const double pct = outcome.astar_length_m > 0.0 ? 100.0 * (m.path_length_m / outcome.astar_length_m - 1.0)
                                                    : std::numeric_limits<double>::quiet_NaN();
    at_most("path_length_within_pct", pct, *e.path_length_within_pct, 1);
  }
  if (e.replans_max) {
    at_most("replans_max", m.replans, *e.replans_max, 0);
  }
  if (e.margin_violations_max) {
    at_most("margin_violations_max", m.margin_violations, *e.margin_violations_max, 0);
  }
  return out;
}

std::vector<std::size_t> shard_indices(std::size_t case_count, int shard_index, int shard_count) {
  std::vector<std::size_t> out;
  if (shard_count < 1 || shard_index < 1 || shard_index > shard_count) {
    return out;
  }
  for (std::size_t i = static_cast<std::size_t>(shard_index - 1); i < case_count;
       i += static_cast<std::size_t>(shard_count)) {
    out.push_back(i);
  }
  return out;
}

std::vector<CaseResult> run_suite(const Suite& suite, const SuiteOptions& options) {
  const std::vector<std::size_t> mine = shard_indices(suite.cases.size(), options.shard_index, options.shard_count);
  std::vector<std::optional<CaseResult>> results(mine.size());
  std::mutex mutex;  // guards next, done, grounds and the callback
  std::size_t next = 0;
  std::size_t done = 0;
  std::map<std::string, std::shared_future<Expected<std::shared_ptr<const GroundMap>>>> grounds;
  auto cancelled = [&options] { return options.cancel != nullptr && options.cancel->load(); };

  auto run_case = [&](const SuiteCase& c) {
    CaseResult r;
    r.name = c.name;
    const auto t0 = std::chrono::steady_clock::now();
    const double limit_s = c.expect.wall_time_max_s.value_or(options.default_wall_time_max_s);
    auto deadline_from = [limit_s](std::chrono::steady_clock::time_point start) {
      return deadline_after(start, limit_s);
    };
    auto own_start = t0;
    auto deadline = deadline_from(own_start);
    auto past_deadline = [&deadline] { return std::chrono::steady_clock::now() > deadline; };
    SceneRunner runner(c.scene);
    // One ground per distinct terrain: the first case to need it builds it, the others wait.
    std::shared_future<Expected<std::shared_ptr<const GroundMap>>> ground;
    std::promise<Expected<std::shared_ptr<const GroundMap>>> promise;
    bool build = false;
    {
      std::lock_guard<std::mutex> lock(mutex);
      const std::string key = ground_key(c.scene);
      auto it = grounds.find(key);
      if (it == grounds.end()) {
        ground = promise.get_future().share();
        grounds.emplace(key, ground);
        build = true;
      } else {
        ground = it->second;
      }
    }
    bool stopped = false;
    if (build) {
      Status s = runner.setup([&](const char*, double) { return !cancelled() && !past_deadline(); });
      if (s) {
        promise.set_value(runner.shared_ground());  // the others share this runner's ground, not a copy
      } else if (past_deadline()) {
        stopped = true;
        promise.set_value(Error{ErrorCode::kLimitExceeded,
                                c.name + " was stopped at its wall_time_max_s while it prepared this terrain"});
      } else {
        promise.set_value(s.error());
      }
    }
    Expected<std::shared_ptr<const GroundMap>> g = ground.get();
    if (!build) {
      own_start = std::chrono::steady_clock::now();  // the wait was another case's work
      deadline = deadline_from(own_start);
    }
    if (stopped) {
      r.timed_out = true;
    } else if (!g) {
      r.error = g.error().message;
    } else {
      runner.set_ground(*g);
      RunOptions run_options;
      run_options.cancel = options.cancel;
      run_options.deadline = deadline;
      run_options.render = options.render;
      if (!options.out_dir.empty()) {
        run_options.out_dir = (fs::path(options.out_dir) / safe_dir_name(c.name)).string();
      }
      Expected<RunOutcome> outcome = runner.run(run_options);
      if (!outcome && outcome.error().limit == "wall_time") {
        r.timed_out = true;
      } else if (!outcome) {
        r.error = outcome.error().message;
      } else {
        r.outcome = std::move(*outcome);
        r.checks = evaluate(c.expect, r.outcome);
        r.passed = true;
        for (const auto& check : r.checks) {
          r.passed = r.passed && check.passed;
        }
      }
    }
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (r.timed_out) {
      const double own_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - own_start).count();
      r.checks = {{"wall_time_max_s", false, own_s, limit_s,
                   "wall_time_max_s: stopped after " + fmt(own_s, 2) + " s > " + fmt(limit_s, 2)}};
      r.passed = false;
    }
    return r;
  };

  auto worker = [&] {
    for (;;) {
      std::size_t slot = 0;
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (next >= mine.size() || cancelled()) {
          return;
        }
        slot = next++;
      }
      CaseResult r = run_case(suite.cases[mine[slot]]);
      std::lock_guard<std::mutex> lock(mutex);
      ++done;
      if (options.on_case) {
        options.on_case(r, done, mine.size());
      }
      results[slot] = std::move(r);
    }
  };
  const int jobs = std::max(1, std::min<int>(options.jobs, static_cast<int>(std::max<std::size_t>(mine.size(), 1))));
  std::vector<std::thread> threads;
  for (int j = 1; j < jobs; ++j) {
    threads.emplace_back(worker);
  }
  worker();
  for (auto& t : threads) {
    t.join();
  }
  std::vector<CaseResult> out;
  for (auto& r : results) {
    if (r) {
      out.push_back(std::move(*r));
    }
  }
  return out;
}

std::string junit_xml(const Suite& suite, const std::vector<CaseResult>& results) {
  int failures = 0;
  int errors = 0;
  double total = 0.0;
  for (const auto& r : results) {
    failures += (!r.passed && r.error.empty()) ? 1 : 0;
    errors += r.error.empty() ? 0 : 1;
    total += r.seconds;
  }
  std::string x = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  x += "<testsuites name=\"" + report::escape_markup(suite.name) + "\" tests=\"" + std::to_string(results.size()) +
       "\" failures=\"" + std::to_string(failures) + "\" errors=\"" + std::to_string(errors) + "\" time=\"" +
       fmt(total, 3) + "\">\n";
  x += "  <testsuite name=\"" + report::escape_markup(suite.name) + "\" tests=\"" + std::to_string(results.size()) +
       "\" failures=\"" + std::to_string(failures) + "\" errors=\"" + std::to_string(errors) + "\" time=\"" +
       fmt(total, 3) + "\">\n";
  for (const auto& r : results) {
    x += "    <testcase classname=\"" + report::escape_markup(suite.name) + "\" name=\"" +
         report::escape_markup(r.name) + "\" time=\"" + fmt(r.seconds, 3) + "\">\n";
    if (!r.error.empty()) {
      x += "      <error message=\"" + report::escape_markup(r.error) + "\">" + report::escape_markup(r.error) +
           "</error>\n";
    } else if (!r.passed) {
      std::string message;
      std::string body;
      for (const auto& c : r.checks) {
        if (!c.passed) {
          message += (message.empty() ? "" : "; ") + c.text;
        }
        body += std::string(c.passed ? "pass " : "FAIL ") + c.text + "\n";
      }
      x += "      <failure message=\"" + report::escape_markup(message) + "\">" + report::escape_markup(body) +
           "</failure>\n";
    }
    const auto& m = r.outcome.result.metrics;
    if (r.error.empty() && !r.timed_out) {
      x += "      <system-out>" +
           report::escape_markup("status " + std::string(planning::to_string(m.status)) + ", path " +
                                 fmt(m.path_length_m, 2) + " m, time " + fmt(m.time_s, 2) + " s, replans " +
                                 std::to_string(m.replans)) +
           "</system-out>\n";
    }
    x += "    </testcase>\n";
  }
  x += "  </testsuite>\n</testsuites>\n";
  return x;
}

}  // namespace ridgeline::pipeline
