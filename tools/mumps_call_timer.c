/* Times every MUMPS call Ipopt makes, by job, and prints the totals when the process exits.
 *
 * Build and use (BENCHMARKS.md, section 5):
 *   gcc -O2 -shared -fPIC tools/mumps_call_timer.c -o /tmp/mumps_call_timer.so -ldl
 *   LD_PRELOAD=/tmp/mumps_call_timer.so ./target/release/examples/bench_collision --repeats 1
 *
 * It wraps `dmumps_c(DMUMPS_STRUC_C *)`: the structure starts with the ints `sym, par, job`,
 * and `job` says what the call does (-1 init, -2 end, 1 analysis, 2 factorisation, 3 solve;
 * Ipopt does not combine them). Nothing else of the structure is read. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <stdio.h>
#include <time.h>

enum { INIT, END, ANALYSIS, FACTORISATION, SOLVE, OTHER, KINDS };
static const char *const kind_name[KINDS] = {"init",          "end",   "analysis",
                                             "factorisation", "solve", "other"};
static double seconds[KINDS];
static long calls[KINDS];

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int kind_of(int job) {
  switch (job) {
  case -1: return INIT;
  case -2: return END;
  case 1: return ANALYSIS;
  case 2: return FACTORISATION;
  case 3: return SOLVE;
  default: return OTHER;
  }
}

void dmumps_c(void *mumps) {
  static void (*real)(void *) = NULL;
  if (real == NULL) {
    real = (void (*)(void *))dlsym(RTLD_NEXT, "dmumps_c");
    if (real == NULL) {
      fprintf(stderr, "mumps_call_timer: dmumps_c not found (is Ipopt linked to MUMPS?)\n");
      return;
    }
  }
  const int kind = kind_of(((const int *)mumps)[2]);
  const double started = now();
  real(mumps);
  seconds[kind] += now() - started;
  calls[kind] += 1;
}

__attribute__((destructor)) static void report(void) {
  for (int k = 0; k < KINDS; k++) {
    if (calls[k] > 0) {
      fprintf(stderr, "MUMPS %-13s %8ld calls %10.3f ms total %9.1f us/call\n", kind_name[k],
              calls[k], 1e3 * seconds[k], 1e6 * seconds[k] / (double)calls[k]);
    }
  }
}
