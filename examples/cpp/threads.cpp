// The C API from several std::threads, each with its own handle: solves a scenario once on the
// main thread (the reference), then THREADS threads each open their own handle and solve it
// SOLVES times; every result (status, per robot T, iterations and minimum clearance, the seven
// arrays of toppath_sample at 1 kHz, toppath_result_json with its wall times masked) must equal
// the reference byte for byte. The driver of the sanitizer runs: `make capi-threads`
// (ThreadSanitizer) and `make capi-helgrind` (helgrind, with examples/cpp/threads.supp). The
// Rust test of the same property, with more solves and both scenarios, is tests/capi_threads.rs.
//
// usage: toppath_threads SCENARIO.toml [--threads T] [--solves K]   (defaults 4 and 2)
// Exit code: 0 when every result equals the reference, 1 otherwise, 2 on a usage error.

#include "toppath.h"

#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

namespace {

// Everything a caller reads after a solve. Doubles are compared as bytes (memcmp).
struct Outcome {
  bool ok = false;
  std::string error;
  ToppathStatus status = TOPPATH_STATUS_SOLVER_FAILED;
  std::vector<ToppathStatus> robot_status;
  std::vector<double> duration, clearance;
  std::vector<std::size_t> iterations;
  std::vector<std::vector<double>> samples;  // per robot: t, s, sdot, q, qdot, qddot, tau
  std::string json;
};

std::string last_error() {
  const std::size_t length = toppath_last_error_message(nullptr, 0);
  std::vector<char> buffer(length + 1);
  toppath_last_error_message(buffer.data(), buffer.size());
  return std::string(buffer.data());
}

// The JSON's wall-time values (src/scenario/output.rs: "total_seconds", "solve_seconds")
// replaced by 0, as tests/common/capi_outcome.rs does.
std::string mask_wall_times(std::string text) {
  for (const char* key : {"\"total_seconds\":", "\"solve_seconds\":"}) {
    for (std::size_t at = text.find(key); at != std::string::npos; at = text.find(key, at + 1)) {
      const std::size_t start = at + std::strlen(key);
      std::size_t end = start;
      while (end < text.size() && (std::isalnum(static_cast<unsigned char>(text[end])) ||
                                   std::strchr("+-.", text[end]) != nullptr)) {
        ++end;
      }
      text.replace(start, end - start, "0");
    }
  }
  return text;
}

#define CALL(expr)                                   \
  do {                                               \
    if ((expr) != TOPPATH_CODE_OK) {                 \
      out.error = std::string(#expr) + ": " + last_error(); \
      return out;                                    \
    }                                                \
  } while (0)

Outcome read(ToppathProblem* p) {
  Outcome out;
  std::size_t robots = 0;
  CALL(toppath_status(p, &out.status));
  CALL(toppath_robot_count(p, &robots));
  for (std::size_t r = 0; r < robots; ++r) {
    ToppathStatus status = TOPPATH_STATUS_SOLVER_FAILED;
    double duration = 0.0, clearance = 0.0;
    std::size_t iterations = 0, n = 0, dof = 0;
    CALL(toppath_robot_status(p, r, &status));
    CALL(toppath_robot_duration(p, r, &duration));
    CALL(toppath_robot_iterations(p, r, &iterations));
    CALL(toppath_robot_min_clearance(p, r, &clearance));
    CALL(toppath_sample_count(p, r, 1000.0, &n));
    CALL(toppath_robot_dof(p, r, &dof));
    // One buffer: t, s, sdot (n each), then q, qdot, qddot, tau (n * dof each).
    std::vector<double> all(3 * n + 4 * n * dof);
    double* base = all.data();
    CALL(toppath_sample(p, r, 1000.0, n, dof, base, base + n, base + 2 * n, base + 3 * n,
                        base + 3 * n + n * dof, base + 3 * n + 2 * n * dof,
                        base + 3 * n + 3 * n * dof));
    out.robot_status.push_back(status);
    out.duration.push_back(duration);
    out.clearance.push_back(clearance);
    out.iterations.push_back(iterations);
    out.samples.push_back(std::move(all));
  }
  std::size_t length = 0;
  CALL(toppath_result_json(p, nullptr, 0, &length));
  std::vector<char> buffer(length + 1);
  CALL(toppath_result_json(p, buffer.data(), buffer.size(), &length));
  out.json = mask_wall_times(std::string(buffer.data(), length));
  out.ok = true;
  return out;
}

template <class T>
bool same_bytes(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

// The first difference between a and b, empty when there is none.
std::string difference(const Outcome& a, const Outcome& b) {
  if (!a.ok || !b.ok) return "failed: " + a.error + b.error;
  if (a.status != b.status || !same_bytes(a.robot_status, b.robot_status)) return "status";
  if (!same_bytes(a.duration, b.duration)) return "T";
  if (!same_bytes(a.iterations, b.iterations)) return "iterations";
  if (!same_bytes(a.clearance, b.clearance)) return "min clearance";
  if (a.samples.size() != b.samples.size()) return "robot count";
  for (std::size_t r = 0; r < a.samples.size(); ++r) {
    if (!same_bytes(a.samples[r], b.samples[r])) return "samples of robot " + std::to_string(r);
  }
  if (a.json != b.json) return "result JSON";
  return "";
}

Outcome solve(const char* scenario) {
  Outcome out;
  ToppathProblem* p = nullptr;
  CALL(toppath_problem_from_file(scenario, &p));
  if (toppath_solve(p) != TOPPATH_CODE_OK) {
    out.error = "toppath_solve: " + last_error();
  } else {
    out = read(p);
  }
  toppath_problem_destroy(p);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  const char* scenario = nullptr;
  long threads = 4, solves = 2;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if ((arg == "--threads" || arg == "--solves") && i + 1 < argc) {
      (arg == "--threads" ? threads : solves) = std::strtol(argv[++i], nullptr, 10);
    } else if (scenario == nullptr && arg.rfind("--", 0) != 0) {
      scenario = argv[i];
    } else {
      scenario = nullptr;
      break;
    }
  }
  if (scenario == nullptr || threads < 1 || solves < 1) {
    std::fprintf(stderr, "usage: %s SCENARIO.toml [--threads T] [--solves K]\n", argv[0]);
    return 2;
  }
  const Outcome reference = solve(scenario);
  if (!reference.ok) {
    std::fprintf(stderr, "reference solve: %s\n", reference.error.c_str());
    return 1;
  }
  // Each thread writes only its own slot; the main thread reads them after join().
  std::vector<std::vector<std::string>> differences(threads);
  std::vector<std::thread> workers;
  for (long t = 0; t < threads; ++t) {
    workers.emplace_back([&, t] {
      // The thread's own handle, solved `solves` times.
      ToppathProblem* p = nullptr;
      if (toppath_problem_from_file(scenario, &p) != TOPPATH_CODE_OK) {
        differences[t].push_back("from_file: " + last_error());
        return;
      }
      for (long k = 0; k < solves; ++k) {
        std::string d = toppath_solve(p) == TOPPATH_CODE_OK ? difference(read(p), reference)
                                                            : "toppath_solve: " + last_error();
        if (!d.empty()) differences[t].push_back("solve " + std::to_string(k) + ": " + d);
      }
      toppath_problem_destroy(p);
    });
  }
  for (std::thread& w : workers) w.join();
  long failed = 0;
  for (long t = 0; t < threads; ++t) {
    for (const std::string& d : differences[t]) {
      std::printf("thread %ld: %s differs from the reference\n", t, d.c_str());
      ++failed;
    }
  }
  std::printf("%s: %ld threads x %ld solves, %ld results differ from the serial one (T = %.17g s)\n",
              scenario, threads, solves, failed, reference.duration[0]);
  return failed == 0 ? 0 : 1;
}
