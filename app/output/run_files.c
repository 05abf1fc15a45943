/* app/output/run_files.c — a run's files: trajectory.csv, summary.json and the
 * plots, written the same way whichever model made the run */
#define _POSIX_C_SOURCE 200809L
#include "run_files.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "output.h"
#include "spec_defs.h"

static bw_status write_trajectory(const char *path, const bw_traj *t, char *err, size_t errlen) {
  bw_outfile f;
  bw_status st = bw_outfile_open(&f, path, err, errlen);
  if (st != BW_OK) return st;
  fputs("t_s,x_m,y_m,z_m,qw,qx,qy,qz,roll_deg,pitch_deg,yaw_deg,s_rel_m,v_axial_m_s,state,"
        "f_solenoid_n,psi_deg\n",
        f.fp);
  for (int i = 0; i < t->n; ++i) {
    const double *p = &t->pos[3 * i], *q = &t->quat[4 * i], *r = &t->rpy[3 * i];
    fprintf(f.fp, "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%d,%.9g,%.9g\n",
            t->t[i], p[0], p[1], p[2], q[0], q[1], q[2], q[3], r[0] / BW_DEG, r[1] / BW_DEG, r[2] / BW_DEG,
            t->s_rel[i], t->v_axial[i], t->state[i], t->f_solenoid[i], t->psi[i] / BW_DEG);
  }
  return bw_outfile_commit(&f, err, errlen);
}

static int sample_finite(const bw_traj *t, int i) {
  double v[16] = {t->t[i],         t->pos[3 * i],     t->pos[3 * i + 1], t->pos[3 * i + 2],
                  t->quat[4 * i],  t->quat[4 * i + 1], t->quat[4 * i + 2], t->quat[4 * i + 3],
                  t->rpy[3 * i],   t->rpy[3 * i + 1], t->rpy[3 * i + 2], t->s_rel[i],
                  t->v_axial[i],   t->f_solenoid[i],  t->psi[i],         0.0};
  for (int k = 0; k < 16; ++k)
    if (!isfinite(v[k])) return 0;
  return 1;
}

bw_status bw_traj_check_finite(bw_traj *t, bw_run_summary *sum, const char *what, char *err,
                               size_t errlen) {
  int i = 0;
  while (i < t->n && sample_finite(t, i)) ++i;
  if (i == t->n) return BW_OK;
  double at = t->t[i];
  t->n = i;
  bw_status st = bw_errorf(BW_EDIVERGED, err, errlen,
                           "diverged at t = %.9g s (sample %d): %s gave a non-finite position, "
                           "orientation or velocity; the files hold the %d samples before it",
                           at, i, what, i);
  if (sum) {
    sum->diverged = 1;
    snprintf(sum->diverged_msg, sizeof sum->diverged_msg, "%s", err ? err : "diverged");
  }
  return st;
}

const char *bw_run_status_name(const bw_run_summary *sum) {
  return sum->diverged      ? "diverged"
         : sum->interrupted ? "interrupted"
         : sum->stopped     ? "stopped"
                            : "completed";
}

double bw_run_stopped_at(const bw_traj *t) { return t && t->n > 0 ? t->t[t->n - 1] : 0.0; }

static cJSON *summary_json(const bw_spec *s, const bw_traj *t, const bw_run_summary *sum) {
  char name[256];
  bw_spec_name(s, name, sizeof name);
  cJSON *root = cJSON_CreateObject();
  cJSON_AddStringToObject(root, "model", sum->model);
  cJSON_AddStringToObject(root, "scenario", name);
  /* completed, diverged, interrupted or stopped (left the sand or the
   * container); the trajectory ends at stopped_at_s (duration_s is what was
   * asked for) */
  cJSON_AddStringToObject(root, "status", bw_run_status_name(sum));
  bw_json_num(root, "stopped_at_s", bw_run_stopped_at(t));
  /* why it stopped early (breached, left_container) and its overall progress
   * along the axis (forward, backward, stalled: below BW_STALL_SPEED_M_S) */
  if (sum->stopped) cJSON_AddStringToObject(root, "stop_reason", bw_stop_kind_name((bw_stop_kind)sum->stop_kind));
  cJSON_AddStringToObject(root, "progress", bw_progress_name(bw_run_progress(sum, bw_run_stopped_at(t))));
  bw_json_num(root, "duration_s", sum->duration_s);
  bw_json_num(root, "net_displacement_m", sum->net_displacement_m);
  bw_json_num(root, "mean_axial_speed_m_s", sum->mean_axial_speed_m_s);
  bw_json_num(root, "path_length_m", sum->path_length_m);
  bw_json_num(root, "chord_m", sum->chord_m);
  cJSON *segs = cJSON_AddArrayToObject(root, "segments");
  for (int i = 0; i < sum->nseg; ++i) {
    const bw_segment *g = &sum->seg[i];
    cJSON *o = cJSON_CreateObject();
    bw_json_num(o, "start_s", g->t0_s);
    bw_json_num(o, "end_s", g->t1_s);
    bw_json_num(o, "psi_deg", g->psi_deg);
    bw_json_num(o, "radius_m", g->radius_m);
    bw_json_num(o, "effective_phi0_deg", g->phi0_deg);
    bw_json_num(o, "fit_rms_m", g->rms_m);
    cJSON_AddBoolToObject(o, "planar", g->planar);
    bw_json_num(o, "plane_rms_m", g->plane_rms_m);
    cJSON_AddNumberToObject(o, "samples", g->npoints);
    cJSON_AddItemToArray(segs, o);
  }
  cJSON *fp = cJSON_AddArrayToObject(root, "final_position_m");
  cJSON *fr = cJSON_AddArrayToObject(root, "final_rpy_deg");
  for (int k = 0; k < 3; ++k) {
    cJSON_AddItemToArray(fp, cJSON_CreateNumber(sum->final_position_m[k]));
    cJSON_AddItemToArray(fr, cJSON_CreateNumber(sum->final_rpy_deg[k]));
  }
  bw_json_num(root, "depth_change_m", sum->depth_change_m);
  bw_json_num(root, "disturbed_volume_m3", sum->disturbed_volume_m3);
  bw_json_num(root, "wall_time_s", sum->wall_time_s);
  bw_json_num(root, "realtime_factor", sum->realtime_factor);
  if (sum->pose_cells > 0) {
    /* reduced.kinematics = pose: what the pose table cost */
    cJSON *pt = cJSON_AddObjectToObject(root, "pose_table");
    cJSON_AddNumberToObject(pt, "cells_solved", (double)sum->pose_cells);
    cJSON_AddNumberToObject(pt, "rows_clamped", (double)sum->pose_clamped);
    cJSON_AddNumberToObject(pt, "balances_above_floor", (double)sum->pose_above_floor);
    bw_json_num(pt, "solve_wall_time_s", sum->pose_solve_s);
  }
  cJSON_AddNumberToObject(root, "steps", (double)sum->steps);
  cJSON_AddBoolToObject(root, "diverged", sum->diverged);
  if (sum->diverged) cJSON_AddStringToObject(root, "diverged_message", sum->diverged_msg);
  cJSON_AddBoolToObject(root, "stopped", sum->stopped);
  if (sum->stopped) cJSON_AddStringToObject(root, "stop_message", sum->stop_msg);
  cJSON *w = cJSON_AddObjectToObject(root, "warnings");
  for (int k = 0; k < BW_WARN_COUNT; ++k) {
    const bw_warning_stat *ws = &sum->warning[k];
    cJSON *o = cJSON_AddObjectToObject(w, bw_warning_name((bw_warning)k));
    cJSON_AddNumberToObject(o, "count", (double)ws->count);
    if (ws->count > 0) {
      bw_json_num(o, "first_time_s", ws->first_t_s);
      cJSON_AddStringToObject(o, "first", ws->first);
    }
  }
  bw_json_num(root, "axial_resistance_fwd_n", sum->drag_fwd_n);
  bw_json_num(root, "axial_resistance_back_n", sum->drag_back_n);
  if (sum->weight_mode) {
    cJSON *w = cJSON_AddObjectToObject(root, "steering");
    cJSON_AddStringToObject(w, "weight", sum->weight_mode);
    cJSON_AddStringToObject(w, "axial_resistance", sum->axial_mode ? sum->axial_mode : "");
    /* time means over the steps in which the shell slid */
    bw_json_num(w, "axial_resistance_pure_mean_n", sum->axial_pure_mean_n);
    bw_json_num(w, "axial_resistance_twist_mean_n", sum->axial_twist_mean_n);
  }
  if (strcmp(sum->model, "reduced") == 0) {
    cJSON *r = cJSON_AddObjectToObject(root, "reduced");
    bw_json_num(r, "thrust_mean_velocity_m_s", sum->thrust_mean_velocity_m_s);
    bw_json_num(r, "drag_fwd_n", sum->drag_fwd_n);
    bw_json_num(r, "drag_back_n", sum->drag_back_n);
    cJSON_AddStringToObject(r, "drag_source", sum->drag_source ? sum->drag_source : "");
    cJSON_AddStringToObject(r, "stop_side", bw_thrust_stop_side_name((bw_thrust_stop_side)s->robot.stop_side));
  }
  cJSON_AddItemToObject(root, "resolved_scenario", bw_spec_to_json(s));
  return root;
}

void bw_spec_path_points(const bw_spec *s, const bw_traj *t, double *x, double *y, double *z) {
  const double px = bw_spec_path_point_x(s);
  for (int i = 0; i < t->n; ++i) {
    double p[3];
    bw_traj_point(t, i, px, p);
    x[i] = p[0], y[i] = p[1], z[i] = p[2];
  }
}

bw_status bw_run_plot_paths(const char *dir, const char *stem, const bw_spec *s, const bw_traj *t,
                           const bw_traj *ov, int all_views, char *err, size_t errlen) {
  return bw_run_plot_paths_as(dir, stem, s, t, ov ? "3D co-simulation" : "path", ov, "reduced model",
                              all_views, err, errlen);
}

bw_status bw_run_plot_paths_as(const char *dir, const char *stem, const bw_spec *s, const bw_traj *t,
                               const char *label, const bw_traj *ov, const char *ov_label,
                               int all_views, char *err, size_t errlen) {
  char path[1200], file[256];
  int n = t->n, m = ov ? ov->n : 0;
  double *buf = malloc(sizeof(double) * (size_t)(3 * n + 3 * m + 8));
  if (!buf) return bw_errorf(BW_ENOMEM, err, errlen, "out of memory");
  double *x = buf, *y = x + n, *z = y + n, *ox = z + n, *oy = ox + m, *oz = oy + m;
  bw_spec_path_points(s, t, x, y, z);
  if (ov) bw_spec_path_points(s, ov, ox, oy, oz);
  char title[300], name[200];
  bw_spec_name(s, name, sizeof name);
  /* the views: from above (x-y), from the side (x-z), and with all_views from
   * the front (y-z, y along the abscissa, as seen from behind the start
   * looking along +x) */
  const struct {
    const char *suffix, *what, *xlabel, *ylabel;
    const double *h, *v, *oh, *ov; /* abscissa, ordinate: path, overlay */
    int equal_aspect, surface;
  } view[3] = {{"top", "seen from above", "x (m)", "y (m)", x, y, ox, oy, 1, 0},
               {"side", "seen from the side (", "x (m)", "z (m)", x, z, ox, oz, 0, 1},
               {"front", "seen from the front (y-z, ", "y (m)", "z (m)", y, z, oy, oz, 1, 1}};
  bw_status st = BW_OK;
  for (int k = 0; k < (all_views ? 3 : 2) && st == BW_OK; ++k) {
    bw_series sr[2] = {{view[k].h, view[k].v, n, label, 9, 0},
                       {view[k].oh, view[k].ov, m, ov_label, 1, 2}};
    if (!view[k].surface)
      snprintf(title, sizeof title, "%s: path %s", name, view[k].what);
    else
      snprintf(title, sizeof title, "%s: path %ssurface at z = %g m)", name, view[k].what,
               s->medium.surface_z_m);
    /* depth: at least 20 mm shown, so a planar run's micron drift stays flat */
    bw_plot_def d = {title, view[k].xlabel, view[k].ylabel, view[k].equal_aspect, 0, 0,
                     view[k].surface && !view[k].equal_aspect ? 0.02 : 0.0};
    snprintf(file, sizeof file, "%s_%s.png", stem, view[k].suffix);
    bw_path_join(path, sizeof path, dir, file);
    st = bw_plot_lines(path, &d, sr, ov ? 2 : 1, err, errlen);
  }
  if (st == BW_OK && all_views) {
    bw_series3 s3[2] = {{x, y, z, n, label, 9, 0},
                        {ox, oy, oz, m, ov_label, 1, 2}};
    snprintf(title, sizeof title, "%s: both paths in 3D (equal scales)", name);
    bw_plot_def d3 = {title, "x (m)", "y (m)", 0, 900, 750, 0};
    snprintf(file, sizeof file, "%s_3d.png", stem);
    bw_path_join(path, sizeof path, dir, file);
    st = bw_plot_lines3d(path, &d3, "z (m)", s3, ov ? 2 : 1, 30.0, 210.0, err, errlen);
  }
  free(buf);
  return st;
}

static bw_status write_plots(const char *dir, const bw_spec *s, const bw_traj *t,
                             const bw_traj *ov, char *err, size_t errlen) {
  char path[1200], title[300], name[200];
  int n = t->n;
  bw_spec_name(s, name, sizeof name);
  bw_status st = bw_run_plot_paths(dir, "path", s, t, ov, 0, err, errlen);
  double *buf = malloc(sizeof(double) * (size_t)(4 * n + 8));
  if (!buf) return bw_errorf(BW_ENOMEM, err, errlen, "out of memory");
  double *x = buf, *y = x + n, *z = y + n, *w = z + n;
  if (st == BW_OK) {
    /* axial displacement from the positions: each step between samples
     * projected on the mean of the two samples' axes (the axial velocity
     * sampled slower than the strokes aliases them; positions do not) */
    w[0] = 0;
    for (int i = 1; i < n; ++i) {
      double a0[3], a1[3], dp = 0;
      bw_traj_point(t, i - 1, 1.0, a0);
      bw_traj_point(t, i, 1.0, a1);
      for (int k = 0; k < 3; ++k) {
        double e = 0.5 * ((a0[k] - t->pos[3 * (i - 1) + k]) + (a1[k] - t->pos[3 * i + k]));
        dp += (t->pos[3 * i + k] - t->pos[3 * (i - 1) + k]) * e;
      }
      w[i] = w[i - 1] + dp;
    }
    for (int i = 0; i < n; ++i) w[i] *= 1e3;
    bw_series sa = {t->t, w, n, NULL, 9, 0};
    snprintf(title, sizeof title, "%s: axial displacement of the shell", name);
    bw_plot_def da = {title, "t (s)", "displacement along the axis (mm)", 0, 0, 0, 0};
    bw_path_join(path, sizeof path, dir, "axial.png");
    st = bw_plot_lines(path, &da, &sa, 1, err, errlen);
  }
  if (st == BW_OK && n > 1) {
    /* the inner mass over the last three cycles */
    double tend = t->t[n - 1], t0 = tend - 3.0 / s->actuator.freq_hz;
    int i0 = 0;
    while (i0 < n - 1 && t->t[i0] < t0) ++i0;
    int k = n - i0;
    for (int i = 0; i < k; ++i) {
      x[i] = t->t[i0 + i];
      y[i] = 1e3 * t->s_rel[i0 + i];
      z[i] = 1e3 * (w[i0 + i] - w[i0]) / 1e3;
    }
    bw_series si[2] = {{x, y, k, "inner mass relative to shell (mm)", 1, 0},
                       {x, z, k, "shell axial displacement (mm)", 9, 0}};
    snprintf(title, sizeof title, "%s: inner-mass motion, last 3 cycles", name);
    bw_plot_def di = {title, "t (s)", "mm", 0, 0, 0, 0};
    bw_path_join(path, sizeof path, dir, "inner.png");
    st = bw_plot_lines(path, &di, si, 2, err, errlen);
  }
  free(buf);
  return st;
}

bw_status bw_run_write(const char *dir, const bw_spec *s, const bw_traj *t,
                       const bw_run_summary *sum, const bw_traj *overlay, char *err,
                       size_t errlen) {
  return bw_run_write_extra(dir, s, t, sum, overlay, NULL, NULL, err, errlen);
}

bw_status bw_run_write_extra(const char *dir, const bw_spec *s, const bw_traj *t,
                             const bw_run_summary *sum, const bw_traj *overlay,
                             const char *extra_key, cJSON *extra, char *err, size_t errlen) {
  char path[1200];
  bw_path_join(path, sizeof path, dir, "trajectory.csv");
  bw_status st = write_trajectory(path, t, err, errlen);
  if (st != BW_OK) {
    cJSON_Delete(extra);
    return st;
  }
  cJSON *root = summary_json(s, t, sum);
  if (extra && root) cJSON_AddItemToObject(root, extra_key, extra);
  else cJSON_Delete(extra);
  bw_path_join(path, sizeof path, dir, "summary.json");
  st = bw_json_write(root, path, err, errlen);
  cJSON_Delete(root);
  if (st != BW_OK) return st;
  /* after memory ran out the plots are left out: under an address-space
   * limit the plotting libraries end the process when an allocation or a
   * thread fails (GLib aborts), and the data files above are what matters */
  if (s->output.plots && t->n > 1 && sum && sum->stop_kind == BW_STOP_OUT_OF_MEMORY) {
    fprintf(stderr, "burrow: note: %s: the plots were not drawn (memory ran out during the run)\n",
                    dir);
    return st;
  }
  if (s->output.plots && t->n > 1) st = write_plots(dir, s, t, overlay, err, errlen);
  return st;
}

void bw_run_print_warnings(const char *label, const bw_run_summary *sum) {
  for (int k = 0; k < BW_WARN_COUNT; ++k) {
    const bw_warning_stat *ws = &sum->warning[k];
    /* keys without effect are printed each as they are found (bw_spec_warn_unused) */
    if (ws->count == 0 || k == BW_WARN_KEY_IGNORED) continue;
    fprintf(stderr, "burrow: warning: %s%s%s (%s: %ld in the run, counted in summary.json)\n",
            label ? label : "", label ? ": " : "", ws->first, bw_warning_name((bw_warning)k),
            ws->count);
  }
}

void bw_run_print_notes(const char *label, const bw_traj *t, const bw_run_summary *sum) {
  const char *l = label ? label : "", *sep = label ? ": " : "";
  double tr = bw_run_stopped_at(t);
  if (sum->stopped)
    fprintf(stderr, "burrow: note: %s%sthe run stopped early: %s\n", l, sep, sum->stop_msg);
  bw_run_headway p = bw_run_progress(sum, tr);
  if (p == BW_PROGRESS_BACKWARD)
    fprintf(stderr,
            "burrow: note: %s%sthe robot went backward overall: net displacement %.4g mm along "
            "its axis in %.4g s\n",
            l, sep, 1e3 * sum->net_displacement_m, tr);
  else if (p == BW_PROGRESS_STALLED && !sum->diverged)
    fprintf(stderr,
            "burrow: note: %s%sthe robot stalled: net displacement %.3g mm in %.4g s (below %.2g "
            "mm/s on average)\n",
            l, sep, 1e3 * sum->net_displacement_m, tr, 1e3 * BW_STALL_SPEED_M_S);
}

/* ---- reading a run back ---- */

char *bw_read_text(const char *path, char *err, size_t errlen) {
  FILE *f = fopen(path, "rb");
  if (!f) {
    bw_errorf(BW_EIO, err, errlen, "%s: cannot open", path);
    return NULL;
  }
  size_t cap = 1 << 16, n = 0;
  char *buf = malloc(cap);
  while (buf) {
    size_t got = fread(buf + n, 1, cap - n - 1, f);
    n += got;
    if (ferror(f)) {
      free(buf);
      fclose(f);
      bw_errorf(BW_EIO, err, errlen, "%s: read error", path);
      return NULL;
    }
    if (n + 1 < cap) break;
    char *nb = cap < ((size_t)1 << 31) ? realloc(buf, cap * 2) : NULL;
    if (!nb) {
      free(buf);
      buf = NULL;
      break;
    }
    buf = nb, cap *= 2;
  }
  fclose(f);
  if (!buf) bw_errorf(BW_ENOMEM, err, errlen, "%s: out of memory", path);
  else buf[n] = '\0';
  return buf;
}

bw_status bw_run_read(const char *dir, bw_traj *t, bw_run_summary *sum, char *err, size_t errlen) {
  static const char header[] = "t_s,x_m,y_m,z_m,qw,qx,qy,qz,roll_deg,pitch_deg,yaw_deg,s_rel_m,"
                               "v_axial_m_s,state,f_solenoid_n,psi_deg";
  memset(t, 0, sizeof *t);
  memset(sum, 0, sizeof *sum);
  char path[1200];
  bw_path_join(path, sizeof path, dir, "trajectory.csv");
  char *text = bw_read_text(path, err, errlen);
  if (!text) return BW_EIO;
  int lines = 0;
  for (const char *c = text; *c; ++c) lines += *c == '\n';
  bw_status st = bw_traj_alloc(t, lines > 0 ? lines : 1, err, errlen);
  char *save = NULL, *line = st == BW_OK ? strtok_r(text, "\n", &save) : NULL;
  if (st == BW_OK && (!line || strncmp(line, header, sizeof header - 1) != 0))
    st = bw_errorf(BW_EINPUT, err, errlen, "%s:1: not a trajectory.csv header", path);
  int ln = 1;
  while (st == BW_OK && (line = strtok_r(NULL, "\n", &save)) != NULL) {
    ++ln;
    double v[16];
    char *p = line, *e;
    for (int k = 0; k < 16 && st == BW_OK; ++k) {
      v[k] = strtod(p, &e);
      if (e == p || (k < 15 && *e != ',')) {
        st = bw_errorf(BW_EINPUT, err, errlen, "%s:%d: column %d: expected a number", path, ln, k + 1);
        break;
      }
      p = e + (k < 15);
    }
    if (st != BW_OK) break;
    for (int k = 0; k < 16 && st == BW_OK; ++k)
      if (!isfinite(v[k]) || (k == 13 && (v[k] < 0 || v[k] > 64 || v[k] != floor(v[k]))))
        st = bw_errorf(BW_EINPUT, err, errlen, "%s:%d: column %d: %s", path, ln, k + 1,
                       k == 13 ? "expected a state code" : "expected a finite number");
    if (st != BW_OK) break;
    int i = t->n++;
    t->t[i] = v[0];
    for (int k = 0; k < 3; ++k) t->pos[3 * i + k] = v[1 + k], t->rpy[3 * i + k] = v[8 + k] * BW_DEG;
    for (int k = 0; k < 4; ++k) t->quat[4 * i + k] = v[4 + k];
    t->s_rel[i] = v[11], t->v_axial[i] = v[12], t->state[i] = (int)v[13];
    t->f_solenoid[i] = v[14], t->psi[i] = v[15] * BW_DEG;
  }
  free(text);
  if (st != BW_OK) {
    bw_traj_free(t);
    return st;
  }
  bw_path_join(path, sizeof path, dir, "summary.json");
  if (!(text = bw_read_text(path, err, errlen))) {
    bw_traj_free(t);
    return BW_EIO;
  }
  cJSON *j = cJSON_Parse(text);
  free(text);
  const cJSON *m = j ? cJSON_GetObjectItemCaseSensitive(j, "model") : NULL;
  if (!cJSON_IsString(m)) {
    cJSON_Delete(j);
    bw_traj_free(t);
    return bw_errorf(BW_EINPUT, err, errlen, "%s: not a run's summary (no \"model\")", path);
  }
  const cJSON *status = cJSON_GetObjectItemCaseSensitive(j, "status");
  if (!cJSON_IsString(status) ||
      (strcmp(status->valuestring, "completed") != 0 && strcmp(status->valuestring, "stopped") != 0)) {
    bw_errorf(BW_EINPUT, err, errlen, "%s: a run that %s: its trajectory is partial", path,
              cJSON_IsString(status) ? status->valuestring : "has no status");
    cJSON_Delete(j);
    bw_traj_free(t);
    return BW_EINPUT;
  }
  sum->model = strcmp(m->valuestring, "dem") == 0       ? "dem"
               : strcmp(m->valuestring, "reduced") == 0 ? "reduced"
                                                        : "cosim";
  const struct {
    const char *key;
    double *to;
  } nums[] = {{"mean_axial_speed_m_s", &sum->mean_axial_speed_m_s},
              {"net_displacement_m", &sum->net_displacement_m},
              {"path_length_m", &sum->path_length_m},
              {"depth_change_m", &sum->depth_change_m}};
  for (size_t k = 0; k < sizeof nums / sizeof nums[0]; ++k) {
    const cJSON *x = cJSON_GetObjectItemCaseSensitive(j, nums[k].key);
    *nums[k].to = cJSON_IsNumber(x) ? x->valuedouble : NAN;
  }
  const cJSON *fr = cJSON_GetObjectItemCaseSensitive(j, "final_rpy_deg");
  for (int k = 0; k < 3; ++k) {
    const cJSON *x = cJSON_GetArrayItem(fr, k);
    sum->final_rpy_deg[k] = cJSON_IsNumber(x) ? x->valuedouble : NAN;
  }
  const cJSON *sm = cJSON_GetObjectItemCaseSensitive(j, "stop_message");
  if (cJSON_IsString(sm)) {
    sum->stopped = 1;
    snprintf(sum->stop_msg, sizeof sum->stop_msg, "%s", sm->valuestring);
  }
  cJSON_Delete(j);
  return BW_OK;
}
