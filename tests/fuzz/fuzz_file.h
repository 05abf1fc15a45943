/* tests/fuzz/fuzz_file.h — the harnesses' one helper: the loaders read
 * files, so each input is written to a file of this process (its name fixed
 * per process, under $TMPDIR or /tmp) and read back by the loader */
#ifndef BW_FUZZ_FILE_H
#define BW_FUZZ_FILE_H

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

/* write data to "<tmpdir>/burrow-fuzz-<pid>-<tag><ext>"; the path in buf
 * (size len); 0 on success */
static int fuzz_write(const char *tag, const char *ext, const uint8_t *data, size_t size,
                      char *buf, size_t len) {
  const char *dir = getenv("TMPDIR");
  if (!dir || !dir[0]) dir = "/tmp";
  snprintf(buf, len, "%s/burrow-fuzz-%ld-%s%s", dir, (long)getpid(), tag, ext);
  FILE *fp = fopen(buf, "wb");
  if (!fp) return 1;
  size_t n = size ? fwrite(data, 1, size, fp) : 0;
  int bad = n != size;
  bad |= fclose(fp) != 0;
  return bad;
}

#endif
