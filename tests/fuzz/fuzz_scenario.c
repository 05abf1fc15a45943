/* tests/fuzz/fuzz_scenario.c — libFuzzer harness: the scenario loader and
 * --set. The input is an INI scenario, optionally followed by a line
 * "--set" and one "section.key=value" assignment per line; the spec is then
 * validated and every key formatted back (the path of `burrow run FILE
 * --set ...` up to the run). Any crash, sanitizer report or leak is a bug;
 * rejections (BW_EINPUT with a message) are the expected outcome. */
#define _POSIX_C_SOURCE 200809L
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_file.h"
#include "scenario.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static const char SET_MARK[] = "\n--set\n";

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (size > 1 << 16) return 0;
  char *text = malloc(size + 1);
  if (!text) return 0;
  memcpy(text, data, size);
  text[size] = '\0';
  char *sets = strstr(text, SET_MARK);
  size_t ini_len = sets ? (size_t)(sets - text) + 1 : size;
  char path[512], err[2048];
  static bw_spec s; /* large: not on the stack */
  bw_spec_default(&s);
  if (fuzz_write("scenario", ".ini", data, ini_len, path, sizeof path) == 0 &&
      bw_scenario_load(path, &s, err, sizeof err) == BW_OK) {
    bw_status st = BW_OK;
    if (sets) {
      for (char *line = strtok(sets + sizeof SET_MARK - 1, "\n"); line && st == BW_OK;
           line = strtok(NULL, "\n"))
        st = bw_scenario_set(&s, line, err, sizeof err);
    }
    if (st == BW_OK && bw_spec_validate(&s, err, sizeof err) == BW_OK) {
      char buf[1024];
      int n;
      bw_keys(&n);
      for (int k = 0; k < n; ++k) bw_spec_format_key(&s, k, buf, sizeof buf);
      bw_spec_name(&s, buf, sizeof buf);
      FILE *null = fopen("/dev/null", "w");
      if (null) {
        bw_spec_write_ini(&s, null);
        fclose(null);
      }
    }
  }
  unlink(path);
  free(text);
  return 0;
}
