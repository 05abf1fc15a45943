/* benchmarks/bench.h — shared helpers for benchmark programs.
 * A benchmark program prints a table on stdout and, when given
 * `--json FILE`, writes a JSON array of records
 *   {"name", "metric", "value", "unit", "repeats", "note"}
 * that benchmarks/run merges into out/bench/results.json. */
#ifndef BW_BENCH_H
#define BW_BENCH_H

#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <string.h>
#include <time.h>

typedef struct {
  FILE *json; /* NULL when --json was not given */
  int first;
} bw_bench;

/* monotonic wall clock, seconds */
static inline double bw_bench_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static inline void bw_bench_open(bw_bench *b, int argc, char **argv) {
  b->json = NULL;
  b->first = 1;
  for (int i = 1; i + 1 < argc; ++i)
    if (strcmp(argv[i], "--json") == 0) b->json = fopen(argv[i + 1], "w");
  if (b->json) fputs("[\n", b->json);
}

/* one result: printed as a table row and stored as a JSON record */
static inline void bw_bench_record(bw_bench *b, const char *name, const char *metric,
                                   double value, const char *unit, int repeats,
                                   const char *note) {
  printf("%-28s %-34s %14.6g %-10s (n=%d) %s\n", name, metric, value, unit, repeats,
         note ? note : "");
  if (!b->json) return;
  fprintf(b->json,
          "%s  {\"name\": \"%s\", \"metric\": \"%s\", \"value\": %.9g, \"unit\": \"%s\", "
          "\"repeats\": %d, \"note\": \"%s\"}",
          b->first ? "" : ",\n", name, metric, value, unit, repeats, note ? note : "");
  b->first = 0;
}

static inline void bw_bench_close(bw_bench *b) {
  if (!b->json) return;
  fputs("\n]\n", b->json);
  fclose(b->json);
  b->json = NULL;
}

/* has --quick been given (fewer repeats, for a smoke run) */
static inline int bw_bench_quick(int argc, char **argv) {
  for (int i = 1; i < argc; ++i)
    if (strcmp(argv[i], "--quick") == 0) return 1;
  return 0;
}

#endif
