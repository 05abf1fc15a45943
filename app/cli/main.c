/* app/cli/main.c — the burrow executable */
#include "cli.h"

#if defined(__SANITIZE_ADDRESS__)
/* LeakSanitizer: PLplot's cairo driver loads fontconfig and libltdl, which keep
 * caches alive until exit, and Assimp keeps its importer when a file fails to
 * parse; those are not burrow's leaks */
const char *__lsan_default_suppressions(void);
const char *__lsan_default_suppressions(void) {
  return "leak:libfontconfig.so\nleak:libltdl.so\nleak:libcairo.so\nleak:libpango\n"
         "leak:libassimp.so\n";
}
const char *__lsan_default_options(void);
const char *__lsan_default_options(void) { return "print_suppressions=0"; }
#endif

int main(int argc, char **argv) { return bw_cli_main(argc, argv); }
