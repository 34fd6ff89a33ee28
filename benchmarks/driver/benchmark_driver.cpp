// granrt_benchmark BENCHMARK_DIR --granrt BINARY [--out RUN_DIR] [--set KEY=VALUE]...
//
// Runs one benchmark folder (benchmarks/<name>/: case.toml, tolerances.toml, the reference, a
// README) with the built granrt binary into a scratch run directory, measures each quantity of
// tolerances.toml on the run, and prints per quantity the value, the reference, the difference,
// the tolerance and PASS/FAIL. Exit 0 when every quantity passes, 1 otherwise, 2 for a malformed
// folder or a failed run. CTest registers one test benchmark.<name> per folder
// (benchmarks/CMakeLists.txt); a folder whose tolerances.toml declares known_failing is expected
// to fail (label known-failing) and still prints its numbers. --out keeps the run; --set runs the
// case with changed keys (a finer grid: how a tolerance's discretisation error is measured).
#include <unistd.h>
#include <sys/wait.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "benchmark_spec.hpp"
#include "granrt/case.hpp"
#include "reference_value.hpp"
#include "run_measures.hpp"

namespace fs = std::filesystem;
using namespace granrt::benchmarks;

namespace {

int usage() {
  std::fprintf(stderr, "usage: granrt_benchmark BENCHMARK_DIR --granrt BINARY [--out RUN_DIR] [--set KEY=VALUE]...\n");
  return 2;
}

std::string quoted(const std::string& s) { return "'" + s + "'"; }

// The benchmark's granrt command, quiet, without figures; its output goes to `log`.
int run_case(const BenchmarkSpec& b, const std::string& granrt, const std::vector<std::string>& sets, const fs::path& run,
             const fs::path& log) {
  std::string cmd = "GRANRT_PLOT_SCRIPT=/nonexistent OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 " +
                    quoted(granrt) + " " + b.command + " " + quoted((b.dir / "case.toml").string());
  for (const auto& a : b.args) cmd += " " + quoted(a);
  for (const auto& kv : sets) cmd += " --set " + quoted(kv);
  cmd += " --out " + quoted(run.string()) + " --force --quiet > " + quoted(log.string()) + " 2>&1";
  std::printf("[benchmark %s] %s\n", b.name.c_str(), cmd.c_str());
  std::fflush(stdout);
  const int st = std::system(cmd.c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage();
  fs::path dir = argv[1], out;
  std::string granrt;
  std::vector<std::string> sets;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--granrt" && i + 1 < argc) granrt = argv[++i];
    else if (a == "--out" && i + 1 < argc) out = argv[++i];
    else if (a == "--set" && i + 1 < argc) sets.push_back(argv[++i]);
    else return usage();
  }
  if (granrt.empty()) return usage();
  try {
    const BenchmarkSpec b = read_benchmark_spec(dir);
    const char* tag = b.name.c_str();
    const bool scratch = out.empty();
    const fs::path run = scratch ? fs::temp_directory_path() / ("granrt-benchmark-" + b.name + "-" + std::to_string(::getpid())) : out;
    const fs::path log = run.string() + ".log";
    const auto t0 = std::chrono::steady_clock::now();
    const int status = run_case(b, granrt, sets, run, log);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (status != 0) {
      std::printf("[benchmark %s] granrt exited with %d; its output (%s):\n", tag, status, log.c_str());
      std::ifstream in(log);
      std::printf("%s", std::string(std::istreambuf_iterator<char>(in), {}).c_str());
      return 2;
    }
    std::printf("[benchmark %s] run finished in %.1f s wall\n", tag, wall);
    const granrt::Case resolved = granrt::load_case((run / "case.resolved.toml").string());
    std::printf("[benchmark %s] %-32s %14s %14s %12s %12s  %s\n", tag, "quantity", "value", "reference", "difference",
                "tolerance", "result");
    int failed = 0;
    for (const QuantitySpec& q : b.quantities) {
      const double v = run_measure(q.measure, run, b.dir, q.input);
      const ReferenceValue r = reference_value(b, q, resolved);
      const double diff = v - r.value, tol = q.tolerance(r.value);
      const bool pass = q.passes(v, r.value);
      failed += !pass;
      std::printf("[benchmark %s] %-32s %14.6e %14.6e %+12.3e %12.3e  %s\n", tag, q.name.c_str(), v, r.value, diff, tol,
                  pass ? "PASS" : "FAIL");
      std::printf("[benchmark %s]     reference: %s; tolerance: %s\n", tag, r.source.c_str(), q.why.c_str());
    }
    std::printf("[benchmark %s] %s: %d of %zu quantities within tolerance\n", tag, failed ? "FAIL" : "PASS",
                static_cast<int>(b.quantities.size()) - failed, b.quantities.size());
    if (!b.known_failing.empty())
      std::printf("[benchmark %s] known-failing (expected to FAIL; CTest label known-failing): %s\n", tag, b.known_failing.c_str());
    if (scratch) {
      fs::remove_all(run);
      fs::remove(log);
    }
    return failed ? 1 : 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "granrt_benchmark %s: %s\n", dir.c_str(), e.what());
    return 2;
  }
}
