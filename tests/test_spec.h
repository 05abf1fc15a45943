/* tests/test_spec.h — a default scenario with "section.key=value" overrides,
 * for the co-simulation tests. Header-only: each test program includes it once
 * and defines `static char err[2048]` before it. */
#ifndef BW_TEST_SPEC_H
#define BW_TEST_SPEC_H

#include <stdarg.h>
#include <stdio.h>

#include "scenario.h"

/* a default spec with "section.key=value" overrides, NULL-terminated */
static void spec_with(bw_spec *s, ...) {
  bw_spec_default(s);
  va_list ap;
  va_start(ap, s);
  const char *a;
  while ((a = va_arg(ap, const char *)) != NULL) {
    bw_status st = bw_scenario_set(s, a, err, sizeof err);
    if (st != BW_OK) fail_msg("%s: %s", a, err);
  }
  va_end(ap);
}

/* one "section.key=value" override, printf-style (inline: not every test uses it) */
static inline void set(bw_spec *s, const char *fmt, ...) {
  char buf[256];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  bw_status st = bw_scenario_set(s, buf, err, sizeof err);
  if (st != BW_OK) fail_msg("%s: %s", buf, err);
}

#endif
