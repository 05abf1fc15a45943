/* tests/fuzz/fuzz_mesh.c — libFuzzer harness: the mesh importer (Assimp)
 * and the closed-mesh check. The first byte of the input chooses the
 * format ('O': OBJ, anything else: STL, ASCII or binary), the rest is the
 * file. Assimp is slow (~10 inputs/s): keep the seeds small. Assimp's own
 * leak in its OBJ importer is suppressed (lsan.supp), not ours. */
#define _POSIX_C_SOURCE 200809L
#include <stdint.h>
#include <string.h>

#include "fuzz_file.h"
#include "media.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (size < 1 || size > 1 << 15) return 0;
  const char *ext = data[0] == 'O' ? ".obj" : ".stl";
  char path[512], err[1024];
  if (fuzz_write("mesh", ext, data + 1, size - 1, path, sizeof path) == 0) {
    bw_mesh m;
    memset(&m, 0, sizeof m);
    if (bw_mesh_load(path, 1e-3, &m, err, sizeof err) == BW_OK) bw_mesh_free(&m);
  }
  unlink(path);
  return 0;
}
