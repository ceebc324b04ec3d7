// A C++17 controller loop on toppath's online re-planning (include/toppath.h): the box of
// scenarios/box_conveyor.toml really moves at 0.65 m/s while the file (and the first estimate)
// says 0.5 m/s. Every 50 ms cycle the controller, one cycle ahead of the robot,
//   1. measures the box (its true position, noiseless, at 20 Hz) and estimates its velocity
//      from the last two positions (before the second measurement: the file's 0.5 m/s),
//   2. re-plans from the state (t, s, sdot) that the plan being executed has at the next cycle
//      t, where the new plan takes over,
//   3. sends the new plan's setpoints for [t, t + 50 ms) (sampled at 1 kHz) and reads its state
//      at t + 50 ms, where the next re-plan starts,
// and prints t, s, sdot, the status, the solver iterations and the solve time per cycle, until
// the plan reaches s = 1.
//
// usage: toppath_replan [SCENARIO.toml] [--cycles N] [--budget SECONDS]
//   SCENARIO.toml  default scenarios/box_conveyor.toml (its obstacle `box` is estimated)
//   --cycles N     stop after N re-plans (e.g. for valgrind)
//   --budget S     wall-time budget of one re-plan (default: none, so the output does not
//                  depend on the machine; a real controller gives it less than the cycle)
// Exit code: 0 when s reached 1 (or N cycles ran), 1 on an API error, an unsafe re-plan or
// no arrival within 20 s, 2 on a usage error.

#include "toppath.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

namespace {

constexpr double kCycle = 0.05;                         // s: re-plan and measurement period
constexpr double kBoxStart[3] = {0.2, 0.15, 0.3};       // m: the file's box at t = 0
constexpr double kTrueVelocity[3] = {0.65, 0.0, 0.0};   // m/s: how the box really moves
constexpr double kPriorVelocity[3] = {0.5, 0.0, 0.0};   // m/s: the first estimate (the file's)
constexpr double kMargin = 0.005;                       // m: kept on top of the file's eps
constexpr double kMaxTime = 20.0;                       // s: give up without arrival
constexpr double kRateHz = 1000.0;                      // setpoint rate

std::string last_error() {
  std::vector<char> buffer(toppath_last_error_message(nullptr, 0) + 1);
  toppath_last_error_message(buffer.data(), buffer.size());
  return buffer.data();
}

// `true` for TOPPATH_CODE_OK; otherwise prints the failed call and its message.
bool ok(ToppathCode code, const char* call) {
  if (code == TOPPATH_CODE_OK) return true;
  std::fflush(stdout);
  std::fprintf(stderr, "%s failed: %s: %s\n", call, toppath_code_name(code), last_error().c_str());
  return false;
}

struct ProblemDeleter {
  void operator()(ToppathProblem* problem) const { toppath_problem_destroy(problem); }
};

// The true box position at time t (what the sensor measures).
void true_box(double t, double out[3]) {
  for (int i = 0; i < 3; ++i) out[i] = kBoxStart[i] + kTrueVelocity[i] * t;
}

}  // namespace

int main(int argc, char** argv) {
  const char* scenario = "scenarios/box_conveyor.toml";
  long max_cycles = -1;
  double budget = INFINITY;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if ((arg == "--cycles" || arg == "--budget") && i + 1 < argc) {
      if (arg == "--cycles") max_cycles = std::strtol(argv[++i], nullptr, 10);
      if (arg == "--budget") budget = std::strtod(argv[++i], nullptr);
    } else if (arg.rfind("--", 0) != 0) {
      scenario = argv[i];
    } else {
      std::fprintf(stderr, "usage: %s [SCENARIO.toml] [--cycles N] [--budget SECONDS]\n", argv[0]);
      return 2;
    }
  }

  ToppathProblem* raw = nullptr;
  if (!ok(toppath_problem_from_file(scenario, &raw), "toppath_problem_from_file")) return 1;
  const std::unique_ptr<ToppathProblem, ProblemDeleter> problem(raw);
  ToppathProblem* p = problem.get();
  // The offline solve: the scenes the re-plans start from (and the file's plan).
  double offline_t = 0.0;
  std::size_t dof = 0;
  if (!ok(toppath_solve(p), "toppath_solve") ||
      !ok(toppath_robot_duration(p, 0, &offline_t), "toppath_robot_duration") ||
      !ok(toppath_robot_dof(p, 0, &dof), "toppath_robot_dof")) {
    return 1;
  }
  std::printf("%s: offline T = %.4f s for a 0.5 m/s box; the box moves at 0.65 m/s\n", scenario,
              offline_t);
  std::printf("%7s %7s %8s  %-32s %5s %9s\n", "t [s]", "s", "sdot", "status", "iter", "solve ms");

  std::vector<double> q(dof), setpoints;
  double velocity[3] = {kPriorVelocity[0], kPriorVelocity[1], kPriorVelocity[2]};
  double position[3] = {0.0, 0.0, 0.0};
  double measured_at = -INFINITY;
  double t = 0.0, s = 0.0, sdot = 0.0;  // the state at which the next plan takes over
  for (long cycle = 0; max_cycles < 0 || cycle < max_cycles; ++cycle) {
    // 1. The latest measurement (one cycle before `t`; the first plan is made at rest at
    // t = 0) and the velocity from the last two.
    const double now = std::max(0.0, t - kCycle);
    if (now > measured_at) {
      double measured[3];
      true_box(now, measured);
      for (int i = 0; i < 3; ++i) {
        if (std::isfinite(measured_at)) {
          velocity[i] = (measured[i] - position[i]) / (now - measured_at);
        }
        position[i] = measured[i];
      }
      measured_at = now;
    }
    if (!ok(toppath_set_obstacle_estimate(p, "box", position, velocity, measured_at, kMargin),
            "toppath_set_obstacle_estimate")) {
      return 1;
    }
    // 2. The re-plan from the state at `t`.
    ToppathReplanStatus status = TOPPATH_REPLAN_STATUS_UNSAFE;
    std::size_t iterations = 0;
    double seconds = 0.0;
    if (!ok(toppath_replan(p, 0, t, s, sdot, budget, &status), "toppath_replan") ||
        !ok(toppath_replan_iterations(p, 0, &iterations), "toppath_replan_iterations") ||
        !ok(toppath_replan_seconds(p, 0, &seconds), "toppath_replan_seconds")) {
      return 1;
    }
    std::printf("%7.3f %7.4f %8.4f  %-32s %5zu %9.1f\n", t, s, sdot,
                toppath_replan_status_name(status), iterations, 1e3 * seconds);
    if (status == TOPPATH_REPLAN_STATUS_UNSAFE) {
      // No motion is handed out (the handle keeps the previous plan); a controller would
      // raise an alarm here.
      ToppathUnsafeReport report;
      std::size_t length = 0;
      if (ok(toppath_replan_unsafe_report(p, 0, &report), "toppath_replan_unsafe_report") &&
          ok(toppath_replan_message(p, 0, nullptr, 0, &length), "toppath_replan_message")) {
        std::vector<char> message(length + 1);
        toppath_replan_message(p, 0, message.data(), message.size(), &length);
        std::fflush(stdout);
        std::fprintf(stderr, "unsafe: at t = %.3f s, s = %.4f: distance %.4f m, needs %.4f m: %s\n",
                     report.t, report.s, report.distance, report.eps, message.data());
      }
      return 1;
    }
    // 3. The setpoints until the next plan takes over, and the state there.
    const double next = t + kCycle;
    setpoints.clear();
    for (long k = 0; k < std::lround(kCycle * kRateHz); ++k) {
      if (!ok(toppath_plan_sample(p, 0, t + k / kRateHz, dof, nullptr, nullptr, nullptr, q.data(),
                                  nullptr, nullptr, nullptr),
              "toppath_plan_sample")) {
        return 1;
      }
      setpoints.insert(setpoints.end(), q.begin(), q.end());  // sent to the robot
    }
    if (!ok(toppath_plan_sample(p, 0, next, dof, &s, &sdot, nullptr, nullptr, nullptr, nullptr,
                                nullptr),
            "toppath_plan_sample")) {
      return 1;
    }
    t = next;
    if (s >= 1.0) {
      double end_time = 0.0;
      if (!ok(toppath_plan_end_time(p, 0, &end_time), "toppath_plan_end_time")) return 1;
      std::printf("reached s = 1 at t = %.4f s after %ld re-plans\n", end_time, cycle + 1);
      return 0;
    }
    if (t > kMaxTime) {
      std::fprintf(stderr, "no arrival within %.0f s\n", kMaxTime);
      return 1;
    }
  }
  std::printf("stopped after %ld cycles at t = %.3f s, s = %.4f\n", max_cycles, t, s);
  return 0;
}
