/* tests/fuzz/fuzz_keys.c — libFuzzer harness: random combinations of
 * --set values over every scenario key, then what the commands do with an
 * accepted scenario up to their first step: the memory budget, the robot's
 * mesh as force builds it, the thrust model's def (its drag from the mesh
 * under rft) and the 3D co-simulation at its start pose (meshes, the
 * engine's hulls and bodies, the disturbed map). The input is read as
 * records: a byte picks the key, a byte the kind of value (the key's
 * default scaled by a power of ten, an extreme number, an enum choice, or
 * raw text from the input); values are applied with bw_scenario_set, as
 * --set does. Any crash, hang, sanitizer report, leak or memory beyond
 * libFuzzer's -rss_limit_mb is a bug: every bad value must be refused with
 * a message. The memory burrow may plan for is set to 0.25 GB
 * (BURROW_MEMORY_GB), so an estimate that undercounts by 8 times or more
 * shows as a memory failure. */
#define _POSIX_C_SOURCE 200809L
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cosim.h"
#include "scenario.h"
#include "spec_defs.h"

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerInitialize(int *argc, char ***argv) {
  (void)argc, (void)argv;
  setenv("BURROW_MEMORY_GB", "0.25", 1);
  return 0;
}

/* numbers the probe found troublesome, and the edges of doubles */
static const char *const extremes[] = {
    "0",     "-0",     "1",      "-1",     "1e-300", "4.9e-324", "1e-13",  "1e-9",
    "1e-5",  "0.5",    "2",      "37000",  "1e9",    "1e300",    "1.8e308", "nan",
    "inf",   "-inf",   "-1e300", "3.7e-12", "45",     "90",       "360",    "1e-3"};
enum { NEXTREME = sizeof extremes / sizeof extremes[0] };

/* the value of record (kind, arg) for key k into buf */
static void make_value(const bw_key *k, uint8_t kind, uint8_t arg, const uint8_t **raw,
                       const uint8_t *end, char *buf, size_t len) {
  switch (kind % 4) {
  case 0: /* the default scaled by 10^(arg % 25 - 12) */
    if (k->type == BW_KEY_REAL || k->type == BW_KEY_INT) {
      double d = k->def && k->def[0] ? strtod(k->def, NULL) : 1.0;
      if (d == 0) d = 1.0;
      double f = 1.0;
      for (int i = 0; i < arg % 25; ++i) f *= 10.0;
      snprintf(buf, len, k->type == BW_KEY_INT ? "%.0f" : "%.17g", d * f * 1e-12);
      return;
    }
    /* fall through */
  case 1:
    if (k->type == BW_KEY_VEC3) {
      snprintf(buf, len, "%s, %s, %s", extremes[arg % NEXTREME], extremes[(arg / 3) % NEXTREME],
               extremes[(arg / 7) % NEXTREME]);
      return;
    }
    if (k->type == BW_KEY_ENUM && k->choices) {
      /* the (arg % 8)-th choice, or past the last one */
      const char *p = k->choices;
      for (int i = 0; i < arg % 8 && strchr(p, '|'); ++i) p = strchr(p, '|') + 1;
      size_t l = strcspn(p, "|=");
      snprintf(buf, len, "%.*s", (int)l, p);
      return;
    }
    snprintf(buf, len, "%s", extremes[arg % NEXTREME]);
    return;
  default: { /* raw text from the input, up to arg bytes (also long values) */
    size_t n = (size_t)arg * 8;
    if (n > (size_t)(end - *raw)) n = (size_t)(end - *raw);
    if (n >= len) n = len - 1;
    size_t m = 0;
    for (size_t i = 0; i < n; ++i)
      if ((*raw)[i] != '\0' && (*raw)[i] != '\n') buf[m++] = (char)(*raw)[i];
    buf[m] = '\0';
    *raw += n;
    return;
  }
  }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (size > 4096) return 0;
  int nkeys;
  const bw_key *keys = bw_keys(&nkeys);
  static bw_spec s; /* large: not on the stack */
  bw_spec_default(&s);
  char err[4096];
  static char value[4096], assign[4400];
  const uint8_t *p = data, *end = data + size;
  bw_status st = BW_OK;
  for (int rec = 0; rec < 12 && end - p >= 3 && st == BW_OK; ++rec) {
    const bw_key *k = &keys[p[0] % nkeys];
    uint8_t kind = p[1], arg = p[2];
    p += 3;
    make_value(k, kind, arg, &p, end, value, sizeof value);
    snprintf(assign, sizeof assign, "%s.%s=%s", k->section, k->name, value);
    st = bw_scenario_set(&s, assign, err, sizeof err);
  }
  if (st != BW_OK || bw_spec_validate(&s, err, sizeof err) != BW_OK) return 0;
  /* mesh files are fuzz_mesh's: a path from the input could name a device */
  if (s.robot.mesh[0] || s.robot.tip_mesh[0]) return 0;
  /* short runs only: the harness builds, it does not integrate */
  if (bw_spec_check_budget(&s, 1, err, sizeof err) != BW_OK) return 0;
  bw_mesh mesh;
  if (bw_spec_robot_mesh(&s, &mesh, err, sizeof err) == BW_OK) bw_mesh_free(&mesh);
  bw_thrust_def td;
  const char *src;
  if (bw_spec_thrust_def(&s, &td, &src, err, sizeof err) != BW_OK) return 0;
  bw_cosim *c = NULL;
  if (bw_spec_cosim_create_pose(&s, &c, err, sizeof err) == BW_OK) bw_cosim_free(c);
  return 0;
}
