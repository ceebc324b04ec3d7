// A C++17 program on toppath's C API (include/toppath.h): it loads a scenario file, solves it,
// prints per robot the status and T and the first samples of the first robot's trajectory, and
// checks the codes that misuse returns (NULL handle and outputs, a file that does not exist,
// invalid TOML, a string that is not UTF-8, results before the solve, invalid option values,
// too small buffers, wrong sizes, robot indices out of range).
//
// usage: toppath_example SCENARIO.toml [--intervals N] [--rate HZ] [--rows K]
//   --intervals N  override the file's number of path intervals
//   --rate HZ      sampling rate of the trajectory (default 1000)
//   --rows K       samples printed (default 5)
// Exit code: 0 when every call returned the expected code, 1 otherwise, 2 on a usage error.
// `make test` builds it, runs it on scenarios/box_conveyor.toml (tests/capi_cpp.rs compares
// the printed T with the Rust API's), and runs it under valgrind on a small scenario.

#include "toppath.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

namespace {

int failures = 0;

// This thread's last error message (the C API keeps it per thread).
std::string last_error() {
  const std::size_t length = toppath_last_error_message(nullptr, 0);
  std::vector<char> buffer(length + 1);
  toppath_last_error_message(buffer.data(), buffer.size());
  return std::string(buffer.data());
}

// Checks that a call returned `expected`; prints the case, and the message of a failure code.
bool expect(ToppathCode code, ToppathCode expected, const char* what) {
  const bool ok = code == expected;
  std::printf("%-4s %-46s -> %s\n", ok ? "ok" : "FAIL", what, toppath_code_name(code));
  if (code != TOPPATH_CODE_OK) {
    std::printf("       message: %s\n", last_error().c_str());
  }
  if (!ok) {
    std::printf("       expected %s\n", toppath_code_name(expected));
    ++failures;
  }
  return ok;
}

void check(bool condition, const char* what) {
  std::printf("%-4s %s\n", condition ? "ok" : "FAIL", what);
  if (!condition) ++failures;
}

// Frees the handle when it goes out of scope.
struct ProblemDeleter {
  void operator()(ToppathProblem* problem) const { toppath_problem_destroy(problem); }
};
using Problem = std::unique_ptr<ToppathProblem, ProblemDeleter>;

// A string of the C API: ask for the length, then copy.
std::string robot_name(const ToppathProblem* problem, std::size_t robot) {
  std::size_t length = 0;
  if (toppath_robot_name(problem, robot, nullptr, 0, &length) != TOPPATH_CODE_OK) return "?";
  std::vector<char> buffer(length + 1);
  if (toppath_robot_name(problem, robot, buffer.data(), buffer.size(), &length) !=
      TOPPATH_CODE_OK) {
    return "?";
  }
  return std::string(buffer.data());
}

// The misuse cases that need no scenario.
void misuse_without_a_problem() {
  ToppathProblem* raw = nullptr;
  expect(toppath_problem_from_file(nullptr, &raw), TOPPATH_CODE_NULL_POINTER,
         "from_file(path = NULL)");
  expect(toppath_problem_from_file("scenarios/box_conveyor.toml", nullptr),
         TOPPATH_CODE_NULL_POINTER, "from_file(out_problem = NULL)");
  expect(toppath_problem_from_file("no/such/scenario.toml", &raw), TOPPATH_CODE_INVALID_INPUT,
         "from_file(a file that does not exist)");
  check(raw == nullptr, "the handle stays NULL after a failed creation");
  expect(toppath_problem_from_string("version = 1\nrobots = 3\n", ".", "bad.toml", &raw),
         TOPPATH_CODE_INVALID_INPUT, "from_string(robots = 3)");
  expect(toppath_problem_from_string("version = 1\n[problem\n", nullptr, nullptr, &raw),
         TOPPATH_CODE_INVALID_INPUT, "from_string(TOML syntax error)");
  expect(toppath_problem_from_string("version = \"\xff\xfe\"\n", nullptr, nullptr, &raw),
         TOPPATH_CODE_INVALID_UTF8, "from_string(text not UTF-8)");
  expect(toppath_solve(nullptr), TOPPATH_CODE_NULL_POINTER, "solve(problem = NULL)");
  std::size_t count = 0;
  expect(toppath_robot_count(nullptr, &count), TOPPATH_CODE_NULL_POINTER,
         "robot_count(problem = NULL)");
  double duration = 0.0;
  expect(toppath_robot_duration(nullptr, 0, &duration), TOPPATH_CODE_NULL_POINTER,
         "robot_duration(problem = NULL)");
  toppath_problem_destroy(nullptr);  // allowed: nothing happens
  check(toppath_last_error_code() == TOPPATH_CODE_NULL_POINTER,
        "the last error code is that of the last failed call");
}

}  // namespace

int main(int argc, char** argv) {
  const char* scenario = nullptr;
  std::size_t intervals = 0;
  double rate_hz = 1000.0;
  std::size_t rows = 5;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if ((arg == "--intervals" || arg == "--rate" || arg == "--rows") && i + 1 < argc) {
      const char* value = argv[++i];
      if (arg == "--intervals") intervals = std::strtoul(value, nullptr, 10);
      if (arg == "--rate") rate_hz = std::strtod(value, nullptr);
      if (arg == "--rows") rows = std::strtoul(value, nullptr, 10);
    } else if (scenario == nullptr && arg.rfind("--", 0) != 0) {
      scenario = argv[i];
    } else {
      scenario = nullptr;
      break;
    }
  }
  if (scenario == nullptr) {
    std::fprintf(stderr, "usage: %s SCENARIO.toml [--intervals N] [--rate HZ] [--rows K]\n",
                 argv[0]);
    return 2;
  }
  std::printf("toppath %s, scenario %s\n", toppath_version(), scenario);

  misuse_without_a_problem();

  ToppathProblem* raw = nullptr;
  if (!expect(toppath_problem_from_file(scenario, &raw), TOPPATH_CODE_OK, "from_file(scenario)")) {
    return 1;
  }
  const Problem problem(raw);
  ToppathProblem* p = problem.get();

  // Before the solve: the scenario can be inspected, results cannot be read.
  std::size_t robots = 0;
  expect(toppath_robot_count(p, &robots), TOPPATH_CODE_OK, "robot_count");
  expect(toppath_robot_count(p, nullptr), TOPPATH_CODE_NULL_POINTER, "robot_count(count = NULL)");
  double duration = 0.0;
  ToppathStatus status = TOPPATH_STATUS_CERTIFIED;
  expect(toppath_robot_duration(p, 0, &duration), TOPPATH_CODE_NOT_SOLVED,
         "robot_duration before solve");
  expect(toppath_status(p, &status), TOPPATH_CODE_NOT_SOLVED, "status before solve");

  // Options: invalid values are rejected and change nothing.
  expect(toppath_set_intervals(p, 1), TOPPATH_CODE_INVALID_ARGUMENT, "set_intervals(1)");
  expect(toppath_set_eps(p, -0.01), TOPPATH_CODE_INVALID_ARGUMENT, "set_eps(-0.01)");
  expect(toppath_set_print_level(p, 13), TOPPATH_CODE_INVALID_ARGUMENT, "set_print_level(13)");
  if (intervals > 0) {
    expect(toppath_set_intervals(p, intervals), TOPPATH_CODE_OK, "set_intervals(--intervals)");
  }
  expect(toppath_set_print_level(p, 0), TOPPATH_CODE_OK, "set_print_level(0)");

  if (!expect(toppath_solve(p), TOPPATH_CODE_OK, "solve")) return 1;
  expect(toppath_status(p, &status), TOPPATH_CODE_OK, "status");
  std::printf("status: %s\n", toppath_status_name(status));
  check(status == TOPPATH_STATUS_CERTIFIED, "the scenario is certified");

  for (std::size_t r = 0; r < robots; ++r) {
    ToppathStatus robot_status = TOPPATH_STATUS_CERTIFIED;
    std::size_t dof = 0;
    std::size_t iterations = 0;
    double clearance = 0.0;
    expect(toppath_robot_status(p, r, &robot_status), TOPPATH_CODE_OK, "robot_status");
    expect(toppath_robot_dof(p, r, &dof), TOPPATH_CODE_OK, "robot_dof");
    expect(toppath_robot_duration(p, r, &duration), TOPPATH_CODE_OK, "robot_duration");
    expect(toppath_robot_iterations(p, r, &iterations), TOPPATH_CODE_OK, "robot_iterations");
    expect(toppath_robot_min_clearance(p, r, &clearance), TOPPATH_CODE_OK,
           "robot_min_clearance");
    const std::string name = robot_name(p, r);
    std::printf("robot %zu `%s`: %s, %zu joints, T = %.6f s, %zu iterations, min clearance %g m\n",
                r, name.c_str(), toppath_status_name(robot_status), dof, duration, iterations,
                clearance);
    // The line tests/capi_cpp.rs reads.
    std::printf("duration robot=%zu name=%s T=%.17g\n", r, name.c_str(), duration);
  }
  expect(toppath_robot_duration(p, robots, &duration), TOPPATH_CODE_INDEX_OUT_OF_RANGE,
         "robot_duration(robot = robot_count)");

  // The first robot's trajectory at rate_hz into caller-owned arrays.
  std::size_t dof = 0;
  std::size_t count = 0;
  expect(toppath_robot_dof(p, 0, &dof), TOPPATH_CODE_OK, "robot_dof(0)");
  expect(toppath_robot_duration(p, 0, &duration), TOPPATH_CODE_OK, "robot_duration(0)");
  if (!expect(toppath_sample_count(p, 0, rate_hz, &count), TOPPATH_CODE_OK, "sample_count")) {
    return 1;
  }
  std::vector<double> t(count), s(count), sdot(count);
  std::vector<double> q(count * dof), qdot(count * dof), qddot(count * dof), tau(count * dof);
  expect(toppath_sample(p, 0, rate_hz, count - 1, dof, t.data(), s.data(), sdot.data(), q.data(),
                        qdot.data(), qddot.data(), tau.data()),
         TOPPATH_CODE_BUFFER_TOO_SMALL, "sample(samples = count - 1)");
  expect(toppath_sample(p, 0, rate_hz, count, dof + 1, t.data(), s.data(), sdot.data(),
                        q.data(), qdot.data(), qddot.data(), tau.data()),
         TOPPATH_CODE_SIZE_MISMATCH, "sample(joints = dof + 1)");
  expect(toppath_sample(p, 0, 0.0, count, dof, t.data(), nullptr, nullptr, nullptr, nullptr,
                        nullptr, nullptr),
         TOPPATH_CODE_INVALID_ARGUMENT, "sample(rate_hz = 0)");
  expect(toppath_sample(nullptr, 0, rate_hz, count, dof, t.data(), nullptr, nullptr, nullptr,
                        nullptr, nullptr, nullptr),
         TOPPATH_CODE_NULL_POINTER, "sample(problem = NULL)");
  expect(toppath_sample(p, 0, rate_hz, count, dof, t.data(), s.data(), sdot.data(), q.data(),
                        qdot.data(), qddot.data(), tau.data()),
         TOPPATH_CODE_OK, "sample");
  std::printf("%zu samples at %g Hz (%zu joints); the first %zu:\n", count, rate_hz, dof,
              rows < count ? rows : count);
  std::printf("%10s %10s %10s %10s %10s %10s\n", "t [s]", "s", "sdot [1/s]", "q1 [rad]",
              "qdot1", "tau1 [Nm]");
  for (std::size_t i = 0; i < rows && i < count; ++i) {
    std::printf("%10.4f %10.6f %10.5f %10.5f %10.5f %10.4f\n", t[i], s[i], sdot[i], q[i * dof],
                qdot[i * dof], tau[i * dof]);
  }
  check(t[0] == 0.0 && std::fabs(t[count - 1] - duration) < 1e-12,
        "the samples start at 0 and end at T");
  check(std::fabs(s[0]) < 1e-12 && std::fabs(s[count - 1] - 1.0) < 1e-9,
        "the path parameter goes from 0 to 1");

  // Strings: a buffer that is too small, then the result as JSON.
  char small[2];
  std::size_t length = 0;
  expect(toppath_robot_name(p, 0, small, sizeof small, &length), TOPPATH_CODE_BUFFER_TOO_SMALL,
         "robot_name(buffer of 2 bytes)");
  check(small[0] == '\0' && length == robot_name(p, 0).size(),
        "a too small buffer holds an empty string and the length is given");
  char cut[8];
  const std::size_t full = toppath_last_error_message(cut, sizeof cut);
  check(full > sizeof cut - 1 && std::strlen(cut) == sizeof cut - 1,
        "the last error message is cut to the buffer, its full length returned");
  expect(toppath_result_json(p, nullptr, 0, &length), TOPPATH_CODE_OK, "result_json(length)");
  std::string json(length + 1, '\0');
  expect(toppath_result_json(p, &json[0], json.size(), &length), TOPPATH_CODE_OK, "result_json");
  check(json.find("\"certified\":true") != std::string::npos, "the JSON says certified");

  // Setting an option discards the results.
  expect(toppath_set_print_level(p, 0), TOPPATH_CODE_OK, "set_print_level(0) after solve");
  expect(toppath_status(p, &status), TOPPATH_CODE_NOT_SOLVED, "status after an option change");

  std::printf("%s: %d unexpected result(s)\n", failures == 0 ? "passed" : "FAILED", failures);
  return failures == 0 ? 0 : 1;
}
