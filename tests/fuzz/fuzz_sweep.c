/* tests/fuzz/fuzz_sweep.c — libFuzzer harness: the sweep parser. The input
 * is a sweep file ([sweep] with model, axis.N, metrics, base; other sections
 * override the base scenario); a file that loads has its first, middle and
 * last points resolved (bw_sweep_point), as `burrow sweep` does before
 * running them. A `base =` names a file next to the input or an absolute
 * path: the seed corpus uses absolute paths into scenarios/. */
#define _POSIX_C_SOURCE 200809L
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_file.h"
#include "sweep.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (size > 1 << 16) return 0;
  char path[512], err[2048];
  static bw_sweep sw;
  static bw_spec point;
  memset(&sw, 0, sizeof sw);
  if (fuzz_write("sweep", ".ini", data, size, path, sizeof path) == 0 &&
      bw_sweep_load(path, &sw, err, sizeof err) == BW_OK && sw.npoints > 0) {
    int probe[3] = {0, sw.npoints / 2, sw.npoints - 1};
    for (int i = 0; i < 3; ++i) bw_sweep_point(&sw, probe[i], &point, err, sizeof err);
  }
  unlink(path);
  return 0;
}
