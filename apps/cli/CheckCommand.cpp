// `ridgeline check SUITE.yaml [--jobs N] [--shard K/N] [--junit FILE] [--timeout S]`: offline terrain test suites.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>

#include "cli/Checks.hpp"
#include "cli/Cli.hpp"
#include "cli/Limits.hpp"
#include "ridgeline/grid/AtomicFile.hpp"
#include "ridgeline/pipeline/Suite.hpp"

namespace ridgeline::cli {
namespace {

struct CheckOptions {
  std::string suite;
  int jobs{0};
  std::string shard{"1/1"};
  std::string junit;
  std::string out;
  double timeout_s{0.0};
  bool render{false};
  bool list{false};
  bool quiet{false};
  InputLimits limits;
};

std::pair<int, int> parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  try {
    if (slash != std::string::npos) {
      std::size_t a = 0;
      std::size_t b = 0;
      const int k = std::stoi(text.substr(0, slash), &a);
      const int n = std::stoi(text.substr(slash + 1), &b);
      if (a == slash && b == text.size() - slash - 1 && n >= 1 && k >= 1 && k <= n) {
        return {k, n};
      }
    }
  } catch (const std::exception&) {
  }
  throw CliError(kExitUsage, "--shard: expected K/N with 1 <= K <= N (e.g. 2/4), got '" + text + "'");
}

int run_check(const CheckOptions& o) {
  const auto [shard_index, shard_count] = parse_shard(o.shard);
  const std::string junit_path = data_output_path(o.junit);
  const pipeline::Suite suite = value_or_exit(pipeline::load_suite(o.suite, scene_limits(o.limits)));
  const auto mine = pipeline::shard_indices(suite.cases.size(), shard_index, shard_count);
  if (o.list) {
    for (std::size_t i : mine) {
      std::printf("%s\t%s\n", suite.cases[i].name.c_str(), suite.cases[i].origin.c_str());
    }
    return kExitOk;
  }
  const int jobs = o.jobs > 0 ? o.jobs : static_cast<int>(std::max(1U, std::thread::hardware_concurrency()));
  InterruptGuard guard;
  pipeline::SuiteOptions options;
  options.jobs = jobs;
  options.shard_index = shard_index;
  options.shard_count = shard_count;
  options.out_dir = o.out;
  options.render = o.render;
  options.cancel = &InterruptGuard::flag();
  options.default_wall_time_max_s = o.timeout_s;
  std::size_t width = 4;
  for (std::size_t i : mine) {
    width = std::max(width, suite.cases[i].name.size());
  }
  if (!o.quiet) {
    std::printf("suite %s: %zu of %zu cases (shard %d/%d), %d jobs\n\n", suite.name.c_str(), mine.size(),
                suite.cases.size(), shard_index, shard_count, jobs);
    std::printf("%-*s  %-11s  %8s  %8s  %s\n", static_cast<int>(width), "case", "status", "path m", "wall s", "result");
  }
  options.on_case = [&](const pipeline::CaseResult& r, std::size_t, std::size_t) {
    if (o.quiet) {
      return;
    }
    const auto& m = r.outcome.result.metrics;
    const std::string status = r.timed_out ? "timed out" : r.error.empty() ? planning::to_string(m.status) : "error";
    std::printf("%-*s  %-11s  %8.2f  %8.2f  %s\n", static_cast<int>(width), r.name.c_str(), status.c_str(),
                m.path_length_m, r.seconds, r.passed ? "PASS" : "FAIL");
    if (!r.error.empty()) {
      std::printf("%-*s    %s\n", static_cast<int>(width), "", r.error.c_str());
    }
    for (const auto& c : r.checks) {
      if (!c.passed) {
        std::printf("%-*s    %s\n", static_cast<int>(width), "", c.text.c_str());
      }
    }
    std::fflush(stdout);
  };
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<pipeline::CaseResult> results = pipeline::run_suite(suite, options);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (InterruptGuard::interrupted()) {
    std::fprintf(stderr, "check: interrupted after %zu of %zu cases; no JUnit file written\n", results.size(),
                 mine.size());
    return kExitInterrupted;
  }
  std::size_t passed = 0;
  for (const auto& r : results) {
    passed += r.passed ? 1 : 0;
  }
  if (!o.junit.empty()) {
    check_or_exit(write_file_atomically(junit_path, pipeline::junit_xml(suite, results)));
  }
  if (!o.quiet || passed != results.size()) {
    std::printf("\n%zu cases: %zu passed, %zu failed in %.1f s%s%s\n", results.size(), passed, results.size() - passed,
                seconds, o.junit.empty() ? "" : "; JUnit XML in ", o.junit.c_str());
  }
  return passed == results.size() ? kExitOk : kExitCheckFailed;
}

}  // namespace

void register_check(CLI::App& app, Runner& run) {
  auto o = std::make_shared<CheckOptions>();
  CLI::App* sub = app.add_subcommand("check", "Run an offline terrain test suite and judge every case");
  sub->add_option("suite", o->suite, "Suite YAML (see docs/running.md, \"Test suites\")")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("--jobs,-j", o->jobs, "Cases run in parallel (default: the number of cores)")
      ->check(CLI::Range(1, 256));
  sub->add_option("--shard", o->shard, "Run the K-th of N equal parts of the suite (K/N, 1-based)");
  sub->add_option("--junit", o->junit, "Write JUnit XML results to this file (`-`: stdout)");
  sub->add_option("--out", o->out, "Write each case's run directory to DIR/<case>")->check(non_empty_path());
  sub->add_option("--timeout", o->timeout_s,
                  "Stop and fail a case after this many wall-clock seconds, unless its expect sets "
                  "wall_time_max_s (default: no limit)")
      ->check(finite_number(NumberRange::kPositive));
  sub->add_flag("--render", o->render, "Also render each case's replay (with --out)");
  sub->add_flag("--list", o->list, "List the shard's cases and where they are defined, run nothing");
  sub->add_flag("--quiet", o->quiet, "Print only failures and the summary line");
  add_limit_options(*sub, o->limits, kLimitYamlSize | kLimitObstacles);
  sub->callback([o, &run] { run = [o] { return run_check(*o); }; });
}

}  // namespace ridgeline::cli
