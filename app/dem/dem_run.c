/* app/dem/dem_run.c — finding and running LIGGGHTS on a deck, with progress
 * from its thermo lines. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "dem.h"
#include "output.h"

/* an executable called name on PATH, or NULL */
static const char *on_path(const char *name, char *buf, size_t len) {
  const char *path = getenv("PATH");
  if (!path || !*path) path = "/usr/local/bin:/usr/bin:/bin";
  while (*path) {
    const char *end = strchr(path, ':');
    size_t n = end ? (size_t)(end - path) : strlen(path);
    if (n > 0 && n + strlen(name) + 2 <= len) {
      memcpy(buf, path, n);
      buf[n] = '/';
      strcpy(buf + n + 1, name);
      struct stat st;
      if (stat(buf, &st) == 0 && S_ISREG(st.st_mode) && access(buf, X_OK) == 0) return buf;
    }
    if (!end) break;
    path = end + 1;
  }
  return NULL;
}

const char *bw_dem_liggghts(char *buf, size_t len) { return on_path("liggghts", buf, len); }

typedef struct {
  const bw_dem_plan *p;
  bw_progress bar;
  int tty;          /* the bar is drawn; else one line per phase */
  double base;      /* steps of the phases before this one */
  double phase_len; /* nominal steps of this phase */
  long start;       /* first thermo step of this phase (-1: none yet) */
  double t0;
} progress;

static void on_line(progress *g, const char *line) {
  char name[32];
  long n;
  if (sscanf(line, "BURROW_PHASE %31s %ld", name, &n) == 2) {
    g->base += g->phase_len;
    g->phase_len = (double)n;
    g->start = -1;
    if (!g->tty && strcmp(name, "done") != 0) {
      const char *what = strcmp(name, "pour1") == 0   ? "pour 1 of 2 (below the body), then settle"
                         : strcmp(name, "pour2") == 0 ? "pour 2 of 2 (around the body), then settle"
                                                      : "drag";
      fprintf(stderr, "dem: %-44s %8ld steps  (%.0f s so far)\n", what, n, bw_wall_time() - g->t0);
    }
    return;
  }
  long step;
  char rest;
  if (sscanf(line, " %ld %c", &step, &rest) == 2 && (rest >= '0' && rest <= '9')) {
    if (g->start < 0) g->start = step;
    bw_progress_update(&g->bar, g->base + (double)(step - g->start));
  }
}

bw_status bw_dem_run(const char *dir, const bw_dem_plan *p, int ranks, int progress_force,
                     volatile sig_atomic_t *stop, double *wall_s, char *err, size_t errlen) {
  char exe[1024], mpi[1024];
  if (!bw_dem_liggghts(exe, sizeof exe))
    return bw_errorf(BW_EINPUT, err, errlen,
                     "burrow dem: LIGGGHTS is not installed (no liggghts on PATH): install it with "
                     "scripts/install-deps --dem (Debian package liggghts), or write the deck only "
                     "with --deck-only");
  if (ranks > 1 && !on_path("mpirun", mpi, sizeof mpi))
    return bw_errorf(BW_EINPUT, err, errlen, "burrow dem: --ranks %d needs mpirun (Debian openmpi-bin)", ranks);
  char outpath[1200];
  bw_path_join(outpath, sizeof outpath, dir, "liggghts.out");
  FILE *out = fopen(outpath, "w");
  if (!out) return bw_errorf(BW_EIO, err, errlen, "%s: %s", outpath, strerror(errno));
  int fd[2];
  if (pipe(fd) != 0) {
    fclose(out);
    return bw_errorf(BW_EIO, err, errlen, "burrow dem: pipe: %s", strerror(errno));
  }
  double t0 = bw_wall_time();
  pid_t pid = fork();
  if (pid < 0) {
    fclose(out), close(fd[0]), close(fd[1]);
    return bw_errorf(BW_EIO, err, errlen, "burrow dem: fork: %s", strerror(errno));
  }
  if (pid == 0) {
    /* the child: LIGGGHTS in dir, screen output into the pipe */
    dup2(fd[1], STDOUT_FILENO);
    dup2(fd[1], STDERR_FILENO);
    close(fd[0]), close(fd[1]);
    int devnull = open("/dev/null", O_RDONLY);
    if (devnull >= 0) dup2(devnull, STDIN_FILENO);
    if (chdir(dir) != 0) _exit(126);
    char np[16];
    snprintf(np, sizeof np, "%d", ranks);
    /* LIGGGHTS' screen is a pipe here: line-buffer it (stdbuf) so that an error
     * written just before MPI_Abort reaches liggghts.out */
    char sb[1024];
    const char *stdbuf = on_path("stdbuf", sb, sizeof sb);
    if (ranks > 1) {
      if (getuid() == 0) {
        setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
        setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
      }
      if (stdbuf)
        execl(stdbuf, "stdbuf", "-oL", mpi, "--oversubscribe", "-np", np, exe, "-in", "deck.in", "-log",
              "log.liggghts", "-echo", "none", (char *)NULL);
      execl(mpi, "mpirun", "--oversubscribe", "-np", np, exe, "-in", "deck.in", "-log", "log.liggghts",
            "-echo", "none", (char *)NULL);
    } else {
      if (stdbuf)
        execl(stdbuf, "stdbuf", "-oL", exe, "-in", "deck.in", "-log", "log.liggghts", "-echo", "none",
              (char *)NULL);
      execl(exe, "liggghts", "-in", "deck.in", "-log", "log.liggghts", "-echo", "none", (char *)NULL);
    }
    _exit(127);
  }
  close(fd[1]);
  FILE *in = fdopen(fd[0], "r");
  progress g;
  memset(&g, 0, sizeof g);
  g.p = p;
  g.start = -1;
  g.t0 = t0;
  double total = 2.0 * (double)p->settle_steps + (double)p->drag_steps;
  bw_progress_begin(&g.bar, total, "DEM steps", progress_force);
  g.tty = g.bar.enabled;
  char line[4096];
  int interrupted = 0;
  while (in && fgets(line, sizeof line, in)) {
    fputs(line, out);
    fflush(out); /* liggghts.out follows the run */
    on_line(&g, line);
    if (stop && *stop && !interrupted) {
      kill(pid, SIGTERM);
      interrupted = 1;
    }
  }
  if (in) fclose(in);
  bw_progress_end(&g.bar);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  int werr = ferror(out);
  fclose(out);
  *wall_s = bw_wall_time() - t0;
  if (interrupted) return bw_errorf(BW_EINTERRUPTED, err, errlen, "burrow dem: interrupted");
  if (werr) return bw_errorf(BW_EIO, err, errlen, "%s: write error", outpath);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    if (WIFEXITED(status) && WEXITSTATUS(status) == 127)
      return bw_errorf(BW_EIO, err, errlen, "burrow dem: could not start %s", ranks > 1 ? mpi : exe);
    return bw_errorf(BW_ESOLVER, err, errlen,
                     "burrow dem: LIGGGHTS failed (%s %d): see %s and %s/log.liggghts",
                     WIFEXITED(status) ? "exit status" : "signal",
                     WIFEXITED(status) ? WEXITSTATUS(status) : WTERMSIG(status), outpath, dir);
  }
  return BW_OK;
}
