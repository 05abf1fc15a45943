/* reduced/traj.c — trajectories, summaries and segment fits (traj.h) */
#include "traj.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fit.h"


bw_status bw_traj_alloc(bw_traj *t, int cap, char *err, size_t errlen) {
  memset(t, 0, sizeof *t);
  size_t c = (size_t)(cap > 0 ? cap : 1);
  t->t = calloc(c, sizeof(double));
  t->pos = calloc(3 * c, sizeof(double));
  t->quat = calloc(4 * c, sizeof(double));
  t->rpy = calloc(3 * c, sizeof(double));
  t->s_rel = calloc(c, sizeof(double));
  t->v_axial = calloc(c, sizeof(double));
  t->f_solenoid = calloc(c, sizeof(double));
  t->psi = calloc(c, sizeof(double));
  t->state = calloc(c, sizeof(int));
  t->cap = (int)c;
  if (!t->t || !t->pos || !t->quat || !t->rpy || !t->s_rel || !t->v_axial || !t->f_solenoid ||
      !t->psi || !t->state) {
    bw_traj_free(t);
    return bw_errorf(BW_ENOMEM, err, errlen, "out of memory for %d samples", cap);
  }
  return BW_OK;
}

void bw_traj_point(const bw_traj *t, int i, double x_m, double p[3]) {
  const double *q = &t->quat[4 * i], *o = &t->pos[3 * i];
  double w = q[0], x = q[1], y = q[2], z = q[3];
  double e[3] = {1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y)};
  for (int k = 0; k < 3; ++k) p[k] = o[k] + x_m * e[k];
}

double bw_dist3(const double a[3], const double b[3]) {
  return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

double bw_traj_point_path(const bw_traj *t, double x_m, double *p, double *s) {
  double len = 0, a[3], b[3];
  for (int i = 0; i < t->n; ++i) {
    bw_traj_point(t, i, x_m, b);
    if (i > 0) len += bw_dist3(b, a);
    if (p) memcpy(&p[3 * i], b, sizeof b);
    if (s) s[i] = len;
    memcpy(a, b, sizeof a);
  }
  return len;
}

double bw_traj_point_length(const bw_traj *t, double x_m) {
  return bw_traj_point_path(t, x_m, NULL, NULL);
}

void bw_traj_free(bw_traj *t) {
  free(t->t);
  free(t->pos);
  free(t->quat);
  free(t->rpy);
  free(t->s_rel);
  free(t->v_axial);
  free(t->f_solenoid);
  free(t->psi);
  free(t->state);
  memset(t, 0, sizeof *t);
}

const char *bw_warning_name(bw_warning w) {
  switch (w) {
  case BW_WARN_CONTACTS: return "contacts_past_max";
  case BW_WARN_SAMPLES: return "samples_past_cap";
  case BW_WARN_SEGMENT_FIT: return "segment_fits_failed";
  case BW_WARN_DEGENERATE: return "contacts_degenerate";
  case BW_WARN_ENGINE_MSG: return "engine_messages";
  case BW_WARN_KEY_IGNORED: return "keys_without_effect";
  default: return "unknown";
  }
}

bw_run_headway bw_run_progress(const bw_run_summary *sum, double t_run_s) {
  double net = sum->net_displacement_m;
  if (!(fabs(net) >= BW_STALL_SPEED_M_S * t_run_s)) return BW_PROGRESS_STALLED;
  return net > 0 ? BW_PROGRESS_FORWARD : BW_PROGRESS_BACKWARD;
}

const char *bw_progress_name(bw_run_headway p) {
  switch (p) {
  case BW_PROGRESS_FORWARD: return "forward";
  case BW_PROGRESS_BACKWARD: return "backward";
  case BW_PROGRESS_STALLED: return "stalled";
  default: return "unknown";
  }
}

const char *bw_stop_kind_name(bw_stop_kind k) {
  switch (k) {
  case BW_STOP_BREACHED: return "breached";
  case BW_STOP_LEFT_CONTAINER: return "left_container";
  case BW_STOP_MAP_MEMORY: return "map_memory";
  case BW_STOP_OUT_OF_MEMORY: return "out_of_memory";
  case BW_STOP_MEDIUM: return "medium_failed";
  default: return "";
  }
}

void bw_run_warn(bw_run_summary *sum, bw_warning w, long n, double t_s, const char *fmt, ...) {
  if (!sum || (int)w < 0 || w >= BW_WARN_COUNT || n <= 0) return;
  bw_warning_stat *ws = &sum->warning[w];
  if (ws->count == 0) {
    ws->first_t_s = t_s;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(ws->first, sizeof ws->first, fmt, ap);
    va_end(ap);
  }
  ws->count += n;
}

void bw_run_finish_summary(const bw_traj *t, bw_run_summary *sum) {
  double len = 0;
  for (int i = 1; i < t->n; ++i) {
    double d[3] = {t->pos[3 * i] - t->pos[3 * i - 3], t->pos[3 * i + 1] - t->pos[3 * i - 2],
                   t->pos[3 * i + 2] - t->pos[3 * i - 1]};
    len += sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  }
  sum->path_length_m = len;
  if (t->n == 0) return;
  int e = t->n - 1;
  double c[3];
  for (int k = 0; k < 3; ++k) {
    sum->final_position_m[k] = t->pos[3 * e + k];
    sum->final_rpy_deg[k] = t->rpy[3 * e + k] / BW_DEG;
    c[k] = t->pos[3 * e + k] - t->pos[k];
  }
  sum->chord_m = sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
  sum->depth_change_m = -(t->pos[3 * e + 2] - t->pos[2]);
}

bw_status bw_run_fit_segments(const bw_kin_point *roll, int nroll, int spinning,
                              double constraint_length_m, const bw_traj *t, bw_run_summary *sum,
                              char *err, size_t errlen) {
  sum->nseg = 0;
  if (t->n < 1) return BW_OK;
  if (nroll < 0 || nroll > BW_ROLL_SCHEDULE_MAX || (nroll > 0 && !roll))
    return bw_errorf(BW_EINPUT, err, errlen, "segment fits: %d roll points (expected 0..%d)", nroll,
                     BW_ROLL_SCHEDULE_MAX);
  double tend = t->t[t->n - 1];
  /* boundaries: 0, the schedule's times inside the run, the end */
  double b[BW_ROLL_SCHEDULE_MAX + 2];
  double psi[BW_ROLL_SCHEDULE_MAX + 2];
  int nb = 0;
  b[nb] = 0;
  psi[nb++] = nroll > 0 ? roll[0].value : 0.0; /* no schedule: psi = 0 */
  for (int i = 0; i < nroll && !spinning; ++i) {
    if (roll[i].t_s <= 0) {
      psi[0] = roll[i].value;
      continue;
    }
    if (roll[i].t_s >= tend) break;
    b[nb] = roll[i].t_s;
    psi[nb++] = roll[i].value;
  }
  b[nb] = tend;
  double *pts = malloc(sizeof(double) * 3 * (size_t)t->n);
  if (!pts) return bw_errorf(BW_ENOMEM, err, errlen, "out of memory");
  for (int k = 0; k < nb; ++k) {
    int m = 0;
    for (int i = 0; i < t->n; ++i)
      if (t->t[i] >= b[k] && t->t[i] <= b[k + 1]) {
        memcpy(&pts[3 * m], &t->pos[3 * i], 3 * sizeof(double));
        ++m;
      }
    if (m < 5) continue;
    if (sum->nseg == BW_MAX_SEGMENTS) {
      bw_run_warn(sum, BW_WARN_SEGMENT_FIT, 1, NAN,
                  "segment t = [%g, %g] s not fitted: more than %d segments", b[k], b[k + 1],
                  BW_MAX_SEGMENTS);
      continue;
    }
    bw_segment *g = &sum->seg[sum->nseg++];
    memset(g, 0, sizeof *g);
    g->t0_s = b[k];
    g->t1_s = b[k + 1];
    g->psi_deg = spinning ? NAN : psi[k] / BW_DEG;
    g->npoints = m;
    bw_circle_fit f;
    char msg[256];
    if (bw_fit_circle(pts, m, &f, msg, sizeof msg) != BW_OK) {
      bw_run_warn(sum, BW_WARN_SEGMENT_FIT, 1, NAN, "segment t = [%g, %g] s: circle fit failed: %s",
                  b[k], b[k + 1], msg);
      g->radius_m = NAN;
      g->phi0_deg = NAN;
      g->rms_m = NAN;
      continue;
    }
    /* a circle means something only for a planar path (a helix has none):
     * its spread off the best-fit plane against its spread in the plane off
     * the best-fit line (the smallest and middle principal axes of the fit) */
    g->plane_rms_m = f.plane_rms_m;
    g->planar = !(f.plane_rms_m > fmax(BW_PLANAR_ABS_M, BW_PLANAR_REL * f.line_rms_m));
    if (!g->planar) {
      g->radius_m = g->phi0_deg = g->rms_m = NAN;
      continue;
    }
    g->radius_m = f.radius_m;
    g->phi0_deg = isfinite(f.radius_m) ? atan(constraint_length_m / f.radius_m) / BW_DEG : 0;
    g->rms_m = f.rms_m;
  }
  free(pts);
  return BW_OK;
}
