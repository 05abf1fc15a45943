/* app/demcouple/dem_couple.c — the robot in a DEM bed: the bed's plan around
 * the robot's start pose, and the medium provider that moves the parts'
 * meshes in LIGGGHTS (the burrow-dem-bed process) and reads back the wrench
 * the beads put on them */
#define _POSIX_C_SOURCE 200809L
#include "dem_couple.h"

#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <math.h>
#include <stdarg.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "output.h"
#include "spatial.h"

/* seconds per bead and coupling step of this bed (5 mm beads, Hertz,
 * rolling friction; one DEM step per LIGGGHTS run) measured by
 * bench_dem_couple on one and on two ranks of an idle 2-core machine: about
 * three times a long LIGGGHTS run's cost per particle-step */
#define SPPS_ONE_RANK 8.7e-7
#define SPPS_TWO_RANKS 4.8e-7

bw_dem_couple_def bw_dem_couple_default(void) {
  bw_dem_couple_def d;
  memset(&d, 0, sizeof d);
  d.dem = bw_dem_default();
  d.travel_m = d.dem.travel_m;
  d.couple_steps = 1;
  d.snapshots = d.dem.snapshots;
  d.duration_s = 1.0;
  d.max_beads = 2e5;
  d.max_wall_s = 0.0;
  d.ranks = 1;
  return d;
}

int bw_dem_couple_available(const bw_dem_couple_def *d, char *path, size_t len) {
  char buf[1200];
  if (d && d->server[0]) {
    snprintf(buf, sizeof buf, "%s", d->server);
  } else {
    char self[1024];
    ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
    int found = 0;
    if (n > 0) {
      self[n] = '\0';
      char *slash = strrchr(self, '/');
      if (slash) {
        *slash = '\0';
        snprintf(buf, sizeof buf, "%s/burrow-dem-bed", self);
        found = access(buf, X_OK) == 0;
      }
    }
    if (!found) {
      const char *p = getenv("PATH");
      found = 0;
      while (p && *p && !found) {
        const char *e = strchr(p, ':');
        size_t l = e ? (size_t)(e - p) : strlen(p);
        snprintf(buf, sizeof buf, "%.*s/burrow-dem-bed", (int)l, p);
        found = l > 0 && access(buf, X_OK) == 0;
        p = e ? e + 1 : NULL;
      }
      if (!found) return 0;
    }
  }
  if (access(buf, X_OK) != 0) return 0;
  if (path) snprintf(path, len, "%s", buf);
  return 1;
}

/* ---- small rigid-body helpers (row-major 3 x 3) ---- */

static void mat_vec(const double *R, const double *x, double *y) {
  for (int i = 0; i < 3; ++i) y[i] = R[3 * i] * x[0] + R[3 * i + 1] * x[1] + R[3 * i + 2] * x[2];
}
/* rotation by angle |phi| about phi: the spatial unit's exponential */
static void rot_exp(const double *phi, double *R) {
  const double zero[3] = {0, 0, 0};
  double p[3];
  bw_se3_exp(zero, phi, 1.0, R, p);
}
/* the rotation vector of R (angle < pi) */
static void rot_log(const double *R, double *phi) {
  double c = 0.5 * (R[0] + R[4] + R[8] - 1.0);
  c = c > 1.0 ? 1.0 : c < -1.0 ? -1.0 : c;
  double th = acos(c);
  double v[3] = {R[7] - R[5], R[2] - R[6], R[3] - R[1]};
  double f = th > 1e-9 ? th / (2.0 * sin(th)) : 0.5 + th * th / 12.0;
  for (int i = 0; i < 3; ++i) phi[i] = f * v[i];
}

/* ---- the plan ---- */

/* the tip's pose at roll psi: the shell's frame turned about its own x axis */
static void tip_pose(const bw_pose *shell, double psi, bw_pose *tip) {
  const double c = cos(psi), s = sin(psi);
  const double Rx[9] = {1, 0, 0, 0, c, -s, 0, s, c};
  *tip = *shell;
  bw_mat3_mul(shell->rot, Rx, tip->rot);
}

/* both parts at their poses as one world-frame mesh */
static bw_status world_union(const bw_mesh *const m[2], const bw_pose p[2], bw_mesh *out, char *err,
                             size_t errlen) {
  int nv = m[0]->nvert + m[1]->nvert, nt = m[0]->nfacet + m[1]->nfacet;
  double *v = malloc(sizeof(double) * 3 * (size_t)nv);
  int *t = malloc(sizeof(int) * 3 * (size_t)nt);
  if (!v || !t) {
    free(v), free(t);
    return bw_errorf(BW_ENOMEM, err, errlen, "dem: out of memory");
  }
  int ov = 0, ot = 0;
  for (int b = 0; b < 2; ++b) {
    for (int i = 0; i < m[b]->nvert; ++i) {
      mat_vec(p[b].rot, m[b]->vert + 3 * i, v + 3 * (ov + i));
      for (int k = 0; k < 3; ++k) v[3 * (ov + i) + k] += p[b].pos_m[k];
    }
    for (int i = 0; i < 3 * m[b]->nfacet; ++i) t[3 * ot + i] = m[b]->tri[i] + ov;
    ov += m[b]->nvert;
    ot += m[b]->nfacet;
  }
  bw_status st = bw_mesh_from_triangles(v, nv, t, nt, out, err, errlen);
  free(v), free(t);
  return st;
}

bw_status bw_dem_couple_plan(bw_dem_couple_def *d, const bw_robot_def *r, double surface_z_m,
                             bw_engine_container_def *container, char *err, size_t errlen) {
  if (!(d->couple_steps >= 1 && d->couple_steps <= 1000))
    return bw_errorf(BW_EINPUT, err, errlen,
                     "dem.couple_steps = %d: expected an integer in [1, 1000]", d->couple_steps);
  if (!(d->ranks >= 1 && d->ranks <= 4096))
    return bw_errorf(BW_EINPUT, err, errlen, "--ranks %d: expected 1 to 4096", d->ranks);
  if (d->dir[0] && strpbrk(d->dir, " \t\n\"'&#$*%"))
    return bw_errorf(BW_EINPUT, err, errlen,
                     "%s: LIGGGHTS cannot name files under a folder whose path holds blanks, "
                     "quotes, '&', '#', '$', '*' or '%%': choose another --out",
                     d->dir);
  bw_mesh sh, tp, fs, ft, uni, hull;
  memset(&uni, 0, sizeof uni);
  memset(&hull, 0, sizeof hull);
  char msg[1024];
  bw_status st = bw_robot_meshes(r, &sh, &tp, NULL, msg, sizeof msg);
  if (st != BW_OK) return bw_errorf(st, err, errlen, "dem: the robot's meshes: %s", msg);
  st = bw_robot_facing_meshes(&sh, &tp, &fs, &ft, msg, sizeof msg);
  bw_mesh_free(&sh), bw_mesh_free(&tp);
  if (st != BW_OK) return bw_errorf(st, err, errlen, "dem: the robot's meshes: %s", msg);
  bw_pose p[2];
  st = bw_pose_from_quat(&p[0], r->pos_m, r->quat, msg, sizeof msg);
  if (st == BW_OK) {
    tip_pose(&p[0], bw_roll_at(&r->roll, 0.0, 0.0), &p[1]);
    const bw_mesh *m[2] = {&fs, &ft};
    st = world_union(m, p, &uni, msg, sizeof msg);
  }
  /* the hull of both (with a fin, not the body itself: the pour deletes the
   * beads inside the hull, and settling refills the void beside the fin) */
  if (st == BW_OK) st = bw_dem_body_mesh(&uni, 1.0, &hull, msg, sizeof msg);
  bw_mesh_free(&fs), bw_mesh_free(&ft), bw_mesh_free(&uni);
  if (st != BW_OK) return bw_errorf(st, err, errlen, "dem: the robot's hull: %s", msg);
  bw_dem_def dem = d->dem;
  dem.travel_m = d->travel_m;
  dem.steady_from_m = 0.0;
  dem.sample_m = d->travel_m;
  dem.surface_z_m = surface_z_m;
  bw_dem_case c;
  memset(&c, 0, sizeof c);
  c.mesh = &hull;
  const double zero[3] = {0, 0, 0}, unit[4] = {1, 0, 0, 0};
  bw_pose_from_quat(&c.pose, zero, unit, NULL, 0);
  for (int k = 0; k < 3; ++k) c.v_m_s[k] = p[0].rot[3 * k]; /* 1 m/s along the axis */
  st = bw_dem_plan_make(&dem, &c, &d->plan, err, errlen);
  bw_mesh_free(&hull);
  if (st != BW_OK) return st;
  const bw_dem_plan *P = &d->plan;
  double steps = 2.0 * (double)P->settle_steps + d->duration_s / dem.dt_s;
  double spps = d->ranks >= 2 ? SPPS_TWO_RANKS : SPPS_ONE_RANK;
  d->est_wall_s = P->beads_est * steps * spps;
  if (P->beads_est > d->max_beads)
    return bw_errorf(BW_EINPUT, err, errlen,
                     "dem.travel_m = %g, dem.wall_clearance_m = %g: the bed would hold ~%.3g beads "
                     "(box %.3g x %.3g x %.3g m), more than dem.max_beads = %.3g; ~%.3g h on %d "
                     "rank(s)",
                     d->travel_m, dem.wall_clearance_m, P->beads_est, P->hi_m[0] - P->lo_m[0],
                     P->hi_m[1] - P->lo_m[1], P->hi_m[2] - P->lo_m[2], d->max_beads,
                     d->est_wall_s / 3600.0, d->ranks);
  if (d->max_bytes > 0 && P->beads_est * BW_DEM_BYTES_PER_BEAD > d->max_bytes)
    return bw_errorf(BW_EINPUT, err, errlen,
                     "dem.travel_m = %g, dem.wall_clearance_m = %g: the bed would hold ~%.3g beads, "
                     "~%.3g GB in LIGGGHTS, more than the memory budget %.3g GB",
                     d->travel_m, dem.wall_clearance_m, P->beads_est,
                     P->beads_est * BW_DEM_BYTES_PER_BEAD / 1e9, d->max_bytes / 1e9);
  if (d->max_wall_s > 0 && d->est_wall_s > d->max_wall_s)
    return bw_errorf(BW_EINPUT, err, errlen,
                     "sim.duration_s = %g: ~%.3g beads for %.3g simulated s would take ~%.3g min on "
                     "%d rank(s), more than dem.max_wall_s = %g s",
                     d->duration_s, P->beads_est, d->duration_s, d->est_wall_s / 60.0, d->ranks,
                     d->max_wall_s);
  if (container) {
    /* the bed's box: the robot meets the walls the beads meet */
    container->enabled = 1;
    for (int k = 0; k < 2; ++k) {
      container->size_m[k] = P->hi_m[k] - P->lo_m[k];
      container->top_m[k] = 0.5 * (P->hi_m[k] + P->lo_m[k]);
    }
    container->size_m[2] = surface_z_m - P->lo_m[2];
    container->top_m[2] = surface_z_m;
    container->mu = d->dem.body_friction;
  }
  if (d->report) {
    memset(d->report, 0, sizeof *d->report);
    d->report->plan = *P;
    d->report->est_wall_s = d->est_wall_s;
    d->report->ranks = d->ranks;
  }
  return BW_OK;
}

/* ---- the provider ---- */

typedef struct {
  const bw_dem_couple_def *d;
  const bw_mesh *mesh[2];
  double dt_s;
  pid_t pid;
  FILE *to;            /* requests */
  int from;            /* answers (raw: read with poll, so a stop is seen) */
  char buf[8192];      /* answers read but not yet taken */
  size_t nbuf;
  int started;
  double c[2][3];      /* where LIGGGHTS has each mesh's body origin */
  double R[2][9];      /* and its orientation */
  double rp[2][3];     /* and the reference point of its stress fix */
  double ref0[3];
  char line[4096];
} dem_run;

static unsigned dem_caps(const void *user) {
  (void)user;
  return 0; /* state-dependent: advance */
}

static bw_status dem_open(const void *user, const bw_medium_setup *s, void **inst, char *err,
                          size_t errlen) {
  const bw_dem_couple_def *d = user;
  if (fabs(s->dt_s - d->couple_steps * d->dem.dt_s) > 1e-12 * s->dt_s)
    return bw_errorf(BW_EINPUT, err, errlen,
                     "dem: the engine step %g s must be dem.couple_steps x dem.dt_s = %d x %g s",
                     s->dt_s, d->couple_steps, d->dem.dt_s);
  dem_run *r = calloc(1, sizeof *r);
  if (!r) return BW_ENOMEM;
  r->d = d;
  r->mesh[0] = s->mesh[BW_COSIM_PART_SHELL];
  r->mesh[1] = s->mesh[BW_COSIM_PART_TIP];
  r->dt_s = s->dt_s;
  r->pid = -1;
  r->from = -1;
  *inst = r;
  return BW_OK;
}

/* the last ERROR line of LIGGGHTS' log or screen file (error->one writes
 * only to the screen), or a note that there is none */
static void log_error(const char *dir, char *out, size_t len) {
  char path[1200], buf[1024];
  snprintf(out, len, "it stopped without an ERROR line (see bed.out, log.liggghts and "
                     "screen.liggghts in %s)",
           dir);
  static const char *const files[2] = {"log.liggghts", "screen.liggghts"};
  for (int k = 0; k < 2; ++k) {
    bw_path_join(path, sizeof path, dir, files[k]);
    FILE *f = fopen(path, "r");
    if (!f) continue;
    while (fgets(buf, sizeof buf, f))
      if (strncmp(buf, "ERROR", 5) == 0) {
        buf[strcspn(buf, "\n")] = '\0';
        snprintf(out, len, "%s", buf);
      }
    fclose(f);
  }
}

/* wait up to ms for the bed process; 1 when it has ended (reaped) */
static int reap(dem_run *r, int ms) {
  for (int i = 0; r->pid > 0 && i <= ms / 10; ++i) {
    int status;
    if (waitpid(r->pid, &status, WNOHANG) == r->pid) {
      r->pid = -1;
      return 1;
    }
    struct timespec ts = {0, 10000000};
    nanosleep(&ts, NULL);
  }
  return r->pid <= 0;
}

static void stop_server(dem_run *r, int quit) {
  if (r->to && quit) {
    fputs("Q\n", r->to);
    fflush(r->to);
  }
  if (r->to) fclose(r->to);
  if (r->from >= 0) close(r->from);
  r->to = NULL;
  r->from = -1;
  /* the bed ends on Q or on its closed FIFO (LIGGGHTS' close and MPI's
   * finalize take seconds on a busy machine); a hung one gets SIGTERM, which
   * mpirun forwards to its ranks, then SIGKILL */
  if (r->pid > 0 && !reap(r, 10000)) {
    kill(r->pid, SIGTERM);
    kill(-r->pid, SIGTERM);
    if (!reap(r, 5000)) {
      kill(r->pid, SIGKILL);
      kill(-r->pid, SIGKILL);
      int status;
      waitpid(r->pid, &status, 0);
      r->pid = -1;
    }
  }
  char path[1200];
  bw_path_join(path, sizeof path, r->d->dir, "to_bed");
  unlink(path);
  bw_path_join(path, sizeof path, r->d->dir, "from_bed");
  unlink(path);
}

static void dem_close(void *inst) {
  dem_run *r = inst;
  if (!r) return;
  stop_server(r, 1);
  free(r);
}

/* the next answer line into r->line: 0, or -1 at the bed's end, -2 on a stop */
static int read_answer(dem_run *r) {
  for (;;) {
    char *nl = memchr(r->buf, '\n', r->nbuf);
    if (nl) {
      size_t n = (size_t)(nl - r->buf);
      size_t m = n < sizeof r->line - 1 ? n : sizeof r->line - 1;
      memcpy(r->line, r->buf, m);
      r->line[m] = '\0';
      memmove(r->buf, nl + 1, r->nbuf - n - 1);
      r->nbuf -= n + 1;
      return 0;
    }
    if (r->nbuf == sizeof r->buf) return -1; /* no answer is this long */
    if (r->d->stop && *r->d->stop) return -2;
    struct pollfd p = {r->from, POLLIN, 0};
    int k = poll(&p, 1, 200);
    if (k < 0 && errno == EINTR) continue;
    if (k < 0) return -1;
    if (k == 0) continue;
    ssize_t got = read(r->from, r->buf + r->nbuf, sizeof r->buf - r->nbuf);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) return -1;
    r->nbuf += (size_t)got;
  }
}

/* one request and its answer line ("OK ..."); BW_ESOLVER with LIGGGHTS'
 * error when the bed has gone, BW_EINTERRUPTED (the bed ended) on a stop */
static bw_status request(dem_run *r, const char *req, char *err, size_t errlen) {
  int rc = -1;
  if (r->to && fputs(req, r->to) >= 0 && fputc('\n', r->to) >= 0 && fflush(r->to) == 0)
    rc = read_answer(r);
  if (rc == -2) {
    stop_server(r, 0);
    return bw_errorf(BW_EINTERRUPTED, err, errlen, "interrupted while the DEM bed %s",
                     req[0] == 'F' ? "was poured" : "worked");
  }
  if (rc != 0 || strncmp(r->line, "OK", 2) != 0) {
    char why[1024];
    stop_server(r, 0);
    log_error(r->d->dir, why, sizeof why);
    char what[128];
    if (req[0] == 'S') snprintf(what, sizeof what, "in a coupling step");
    else if (req[0] == 'F') snprintf(what, sizeof what, "pouring the bed");
    else snprintf(what, sizeof what, "at '%.80s'", req + 2);
    return bw_errorf(BW_ESOLVER, err, errlen, "dem: LIGGGHTS stopped %s: %s", what, why);
  }
  return BW_OK;
}

static bw_status command(dem_run *r, char *err, size_t errlen, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
static bw_status command(dem_run *r, char *err, size_t errlen, const char *fmt, ...) {
  char buf[4096] = "C ";
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(buf + 2, sizeof buf - 2, fmt, ap);
  va_end(ap);
  return request(r, buf, err, errlen);
}

/* start burrow-dem-bed (under mpirun for ranks > 1) in its own process group
 * (the terminal's Ctrl-C reaches burrow, which ends the bed itself) and open
 * the two FIFOs */
static bw_status start_server(dem_run *r, char *err, size_t errlen) {
  const bw_dem_couple_def *d = r->d;
  char server[1200], to[1200], from[1200];
  if (!bw_dem_couple_available(d, server, sizeof server))
    return bw_errorf(BW_EINPUT, err, errlen,
                     "--model dem needs burrow-dem-bed, built with LIGGGHTS' library "
                     "(scripts/install-deps --dem, then rebuild)");
  bw_path_join(to, sizeof to, d->dir, "to_bed");
  bw_path_join(from, sizeof from, d->dir, "from_bed");
  unlink(to), unlink(from);
  /* an earlier run's logs would be quoted as this one's error */
  char old[1200];
  bw_path_join(old, sizeof old, d->dir, "log.liggghts");
  unlink(old);
  bw_path_join(old, sizeof old, d->dir, "screen.liggghts");
  unlink(old);
  if (mkfifo(to, 0600) != 0 || mkfifo(from, 0600) != 0)
    return bw_errorf(BW_EIO, err, errlen, "%s: cannot make the bed's FIFOs: %s", d->dir,
                     strerror(errno));
  int rfd = open(from, O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (rfd < 0) return bw_errorf(BW_EIO, err, errlen, "%s: %s", from, strerror(errno));
  char np[16];
  snprintf(np, sizeof np, "%d", d->ranks);
  /* Open MPI as root (set before the fork: the child only execs) */
  if (d->ranks > 1 && geteuid() == 0) {
    setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
    setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
  }
  pid_t pid = fork();
  if (pid < 0) {
    close(rfd);
    return bw_errorf(BW_EIO, err, errlen, "dem: cannot start the bed: %s", strerror(errno));
  }
  if (pid == 0) {
    setpgid(0, 0);
    close(rfd);
    char logp[1200];
    bw_path_join(logp, sizeof logp, d->dir, "bed.out");
    int fd = open(logp, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) dup2(fd, 1), dup2(fd, 2), close(fd);
    if (d->ranks > 1)
      execlp("mpirun", "mpirun", "-np", np, "--oversubscribe", server, d->dir, (char *)NULL);
    else
      execl(server, server, d->dir, (char *)NULL);
    const char *what = d->ranks > 1 ? "mpirun" : server;
    if (write(2, "burrow: cannot start ", 21) < 0 || write(2, what, strlen(what)) < 0 ||
        write(2, "\n", 1) < 0)
      _exit(127);
    _exit(127);
  }
  setpgid(pid, pid);
  r->pid = pid;
  int wfd = -1;
  for (int i = 0; i < 6000 && wfd < 0; ++i) { /* up to 60 s for mpirun to start */
    wfd = open(to, O_WRONLY | O_NONBLOCK | O_CLOEXEC);
    if (wfd >= 0) break;
    int status;
    if (waitpid(pid, &status, WNOHANG) == pid) {
      r->pid = -1;
      close(rfd);
      if (WIFEXITED(status) && WEXITSTATUS(status) == 127)
        return bw_errorf(BW_EINPUT, err, errlen, "dem: cannot start %s (see %s/bed.out)",
                         d->ranks > 1 ? "mpirun" : server, d->dir);
      char why[1024];
      log_error(d->dir, why, sizeof why);
      return bw_errorf(BW_ESOLVER, err, errlen, "dem: the bed process ended at its start (see %s/bed.out): %s",
                       d->dir, why);
    }
    struct timespec ts = {0, 10000000};
    nanosleep(&ts, NULL);
  }
  if (wfd < 0) {
    close(rfd);
    return bw_errorf(BW_ESOLVER, err, errlen, "dem: the bed process did not start in 60 s");
  }
  fcntl(wfd, F_SETFL, fcntl(wfd, F_GETFL) & ~O_NONBLOCK);
  fcntl(rfd, F_SETFL, fcntl(rfd, F_GETFL) & ~O_NONBLOCK);
  r->from = rfd;
  r->nbuf = 0;
  r->to = fdopen(wfd, "w");
  if (!r->to) {
    close(wfd);
    return bw_errorf(BW_ENOMEM, err, errlen, "dem: out of memory");
  }
  return BW_OK;
}

/* pour the bed around the parts at their start poses and set the coupling up */
static bw_status start(dem_run *r, const bw_pose pose[], const double ref[3], char *err,
                       size_t errlen) {
  const bw_dem_couple_def *d = r->d;
  static const char *const name[2] = {"shell", "tip"};
  bw_status st = bw_dem_write_bed(d->dir, &d->dem, &d->plan, 2, name, r->mesh, pose, ref, err, errlen);
  if (st != BW_OK) return st;
  if ((st = start_server(r, err, errlen)) != BW_OK) return st;
  double t0 = bw_wall_time();
  if (d->progress)
    fprintf(stderr, "dem: pouring and settling ~%.0f beads around the robot (box %.3g x %.3g x %.3g m)\n",
            d->plan.beads_est, d->plan.hi_m[0] - d->plan.lo_m[0], d->plan.hi_m[1] - d->plan.lo_m[1],
            d->plan.hi_m[2] - d->plan.lo_m[2]);
  char path[1200], req[1300];
  bw_path_join(path, sizeof path, d->dir, "bed.in");
  snprintf(req, sizeof req, "F %s", path);
  if ((st = request(r, req, err, errlen)) != BW_OK) return st;
  long atoms = strtol(r->line + 2, NULL, 10);
  static const char *const var[12] = {"svx", "svy", "svz", "swx", "swy", "swz",
                                      "tvx", "tvy", "tvz", "twx", "twy", "twz"};
  if ((st = command(r, err, errlen, "reset_timestep 0")) != BW_OK) return st;
  for (int i = 0; i < 12; ++i)
    if ((st = command(r, err, errlen, "variable %s equal 0", var[i])) != BW_OK) return st;
  static const char axis[3] = {'x', 'y', 'z'};
  for (int p = 0; p < 2; ++p) {
    const char c = p == 0 ? 's' : 't';
    memcpy(r->c[p], pose[p].pos_m, sizeof r->c[p]);
    memcpy(r->R[p], pose[p].rot, sizeof r->R[p]);
    memcpy(r->rp[p], ref, sizeof r->rp[p]);
    st = command(r, err, errlen, "fix %cmv all move/mesh mesh %s linear/variable v_%cvx v_%cvy v_%cvz", c,
                 name[p], c, c, c);
    for (int k = 0; st == BW_OK && k < 3; ++k)
      st = command(r, err, errlen,
                   "fix %cr%c all move/mesh mesh %s rotate/variable origin %.17g %.17g %.17g axis %d %d "
                   "%d omega v_%cw%c",
                   c, axis[k], name[p], r->c[p][0], r->c[p][1], r->c[p][2], k == 0, k == 1, k == 2, c,
                   axis[k]);
    if (st != BW_OK) return st;
  }
  memcpy(r->ref0, ref, sizeof r->ref0);
  const int k = d->couple_steps;
  if (k > 1) {
    char vals[600] = "";
    for (int p = 0; p < 2; ++p)
      for (int i = 1; i <= 9; ++i) {
        size_t n = strlen(vals);
        snprintf(vals + n, sizeof vals - n, " f_%s[%d]", name[p], i);
      }
    if ((st = command(r, err, errlen, "fix wrench all ave/time 1 %d %d%s", k, k, vals)) != BW_OK) return st;
  }
  if (d->snapshots > 0) {
    long steps = lround(d->duration_s / d->dem.dt_s);
    long every = (steps + d->snapshots - 1) / d->snapshots;
    if (every < 1) every = 1;
    bw_path_join(path, sizeof path, d->dir, "post");
    mkdir(path, 0755);
    if ((st = command(r, err, errlen,
                      "dump bedvtk all custom/vtk %ld %s/bed_*.vtk id type radius x y z vx vy vz",
                      every, path)) != BW_OK ||
        (st = command(r, err, errlen, "dump meshvtk all mesh/vtk %ld %s/mesh_*.vtk stress vel shell tip",
                      every, path)) != BW_OK)
      return st;
  }
  /* each coupling step is a LIGGGHTS run, which prints its thermo lines: the
   * least of them */
  if ((st = command(r, err, errlen, "echo none")) != BW_OK ||
      (st = command(r, err, errlen, "thermo_style custom step")) != BW_OK ||
      (st = command(r, err, errlen, "thermo 0")) != BW_OK)
    return st;
  if (d->report) {
    d->report->beads = atoms;
    d->report->pour_wall_s = bw_wall_time() - t0;
  }
  if (d->progress)
    fprintf(stderr, "dem: %ld beads settled in %.0f s; coupling\n", atoms, bw_wall_time() - t0);
  r->started = 1;
  return BW_OK;
}

/* the mesh's motion over the coming step: from where LIGGGHTS has it to
 * where the body will be at the step's end with its present twist */
static void command_twist(const dem_run *r, int p, const bw_pose *pose, const bw_twist *tw,
                          const double ref[3], double dt, double v[3], double w[3]) {
  double rel[3], wr[3], co[3], Rs[9], Rstar[9], phi[3], D[9];
  for (int k = 0; k < 3; ++k) rel[k] = pose->pos_m[k] - ref[k];
  bw_cross3(tw->w_rad_s, rel, wr);
  for (int k = 0; k < 3; ++k) co[k] = pose->pos_m[k] + (tw->v_m_s[k] + wr[k]) * dt;
  for (int k = 0; k < 3; ++k) phi[k] = tw->w_rad_s[k] * dt;
  rot_exp(phi, Rs);
  bw_mat3_mul(Rs, pose->rot, Rstar);
  /* D = Rstar R^T */
  double Rt[9];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) Rt[3 * i + j] = r->R[p][3 * j + i];
  bw_mat3_mul(Rstar, Rt, D);
  rot_log(D, phi);
  for (int k = 0; k < 3; ++k) w[k] = phi[k] / dt;
  /* the rotations turn the mesh about its moving origin (below): the origin
   * moves by the linear mover alone */
  for (int k = 0; k < 3; ++k) v[k] = (co[k] - r->c[p][k]) / dt;
}

/* what LIGGGHTS does to a mesh over one DEM step h: the linear mover, then
 * the three rotations about the world axes, in the fixes' order. A
 * rotate/variable mover turns about its origin as the other movers carry it
 * (LIGGGHTS moves every mover's reference point with the mesh): all three
 * origins start at the body origin, so they stay on it */
static void shadow_step(dem_run *r, int p, const double v[3], const double w[3], double h) {
  for (int k = 0; k < 3; ++k) r->c[p][k] += v[k] * h, r->rp[p][k] += v[k] * h;
  for (int a = 0; a < 3; ++a) {
    double phi[3] = {0, 0, 0}, Ra[9], x[3], y[3];
    phi[a] = w[a] * h;
    rot_exp(phi, Ra);
    for (int k = 0; k < 3; ++k) x[k] = r->rp[p][k] - r->c[p][k];
    mat_vec(Ra, x, y);
    for (int k = 0; k < 3; ++k) r->rp[p][k] = r->c[p][k] + y[k];
    bw_mat3_mul(Ra, r->R[p], r->R[p]);
  }
}

static bw_status dem_advance(void *inst, double t_s, double dt_s, const bw_pose pose[],
                             const bw_twist tw[], const double ref_m[3], double force_n[][3],
                             double moment_nm[][3], char *err, size_t errlen) {
  (void)t_s;
  dem_run *r = inst;
  const bw_dem_couple_def *d = r->d;
  bw_status st;
  if (!r->started && (st = start(r, pose, ref_m, err, errlen)) != BW_OK) return st;
  double v[2][3], w[2][3];
  for (int p = 0; p < 2; ++p) {
    /* how far the body is from its mesh before this step re-anchors it (the
     * last step's prediction error: it does not add up) */
    double lag = 0;
    for (int k = 0; k < 3; ++k) lag += (pose[p].pos_m[k] - r->c[p][k]) * (pose[p].pos_m[k] - r->c[p][k]);
    if (d->report && sqrt(lag) > d->report->lag_m) d->report->lag_m = sqrt(lag);
    command_twist(r, p, &pose[p], &tw[p], ref_m, dt_s, v[p], w[p]);
  }
  /* order: sv, sw, tv, tw */
  char req[1024];
  int n = snprintf(req, sizeof req, "S %d %d", d->couple_steps, d->couple_steps > 1);
  for (int p = 0; p < 2; ++p) {
    for (int k = 0; k < 3; ++k) n += snprintf(req + n, sizeof req - (size_t)n, " %.17g", v[p][k]);
    for (int k = 0; k < 3; ++k) n += snprintf(req + n, sizeof req - (size_t)n, " %.17g", w[p][k]);
  }
  double t0 = bw_wall_time();
  if ((st = request(r, req, err, errlen)) != BW_OK) return st;
  double val[18];
  char *s = r->line + 2, *e;
  for (int i = 0; i < 18; ++i) {
    val[i] = strtod(s, &e);
    if (e == s) return bw_errorf(BW_ESOLVER, err, errlen, "dem: a malformed answer from the bed: %.200s", r->line);
    s = e;
  }
  const double h = dt_s / d->couple_steps;
  for (int p = 0; p < 2; ++p)
    for (int j = 0; j < d->couple_steps; ++j) shadow_step(r, p, v[p], w[p], h);
  for (int p = 0; p < 2; ++p) {
    const double *F = val + 9 * p, *M = val + 9 * p + 3, *rp = val + 9 * p + 6;
    double arm[3], mf[3], gap = 0;
    for (int k = 0; k < 3; ++k) arm[k] = rp[k] - ref_m[k];
    bw_cross3(arm, F, mf);
    for (int k = 0; k < 3; ++k) {
      force_n[p][k] = F[k];
      moment_nm[p][k] = M[k] + mf[k];
      gap += (rp[k] - r->rp[p][k]) * (rp[k] - r->rp[p][k]);
    }
    if (d->report && sqrt(gap) > d->report->anchor_err_m) d->report->anchor_err_m = sqrt(gap);
  }
  if (d->report) {
    d->report->couple_wall_s += bw_wall_time() - t0;
    d->report->couplings++;
  }
  return BW_OK;
}

static const bw_medium_provider dem_provider = {"dem", dem_caps, dem_open, dem_close,
                                                NULL, NULL, dem_advance};

const bw_medium_provider *bw_dem_couple_provider(void) { return &dem_provider; }
