/* app/cli/commands.c — the model commands of `burrow`: thrust, path, run, force */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "commands_internal.h"
#include "run_files.h"
#include "spec_defs.h"
#include "output.h"
#include "vtk.h"
#include "cosim_cmd.h"


static int fail(bw_status st, const char *err) {
  fprintf(stderr, "burrow: %s\n", err);
  return bw_cli_exit_code(st);
}

/* what a run of s will need, checked before its output folder is created:
 * input refused for its memory leaves no folder behind (the same checks run
 * again where the memory is allocated) */
static int preflight(const bw_spec *s, int model) {
  char err[2048];
  bw_status st = BW_OK;
  if (model == BW_MODEL_COSIM || model == BW_MODEL_DEM)
    st = bw_spec_check_budget(s, 1, err, sizeof err);
  else if (s->reduced.kinematics == BW_KIN_TABLE)
    st = bw_spec_check_budget(s, 0, err, sizeof err); /* the turn table's poses */
  if (st == BW_OK && s->medium.law == BW_LAW_RFT)
    st = bw_spec_check_mesh_budget(s, "cosim", err, sizeof err); /* the drag's mesh */
  return st == BW_OK ? 0 : fail(st, err);
}

/* ---- burrow thrust ---- */

static bw_status write_thrust_files(const char *dir, const bw_spec *s, const bw_thrust_def *d,
                                    const char *drag_source, const bw_thrust_run_opts *o,
                                    const bw_thrust_summary *r, char *err, size_t errlen) {
  char path[1200];
  size_t ns = r->samples < o->sample_cap ? r->samples : o->sample_cap;
  size_t ne = r->events < o->event_cap ? r->events : o->event_cap;
  bw_outfile f;
  bw_path_join(path, sizeof path, dir, "thrust.csv");
  bw_status st = bw_outfile_open(&f, path, err, errlen);
  if (st != BW_OK) return st;
  fputs("t_s,s1_m,s2_m,v1_m_s,v2_m_s,x_m,f_solenoid_n,state\n", f.fp);
  for (size_t i = 0; i < ns; ++i) {
    const bw_thrust_sample *p = &o->samples[i];
    fprintf(f.fp, "%.9g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%s\n", p->t, p->s1, p->s2, p->v1, p->v2,
            p->s1 - p->s2, p->force, bw_thrust_state_name(p->state));
  }
  if ((st = bw_outfile_commit(&f, err, errlen)) != BW_OK) return st;
  bw_path_join(path, sizeof path, dir, "events.csv");
  if ((st = bw_outfile_open(&f, path, err, errlen)) != BW_OK) return st;
  fputs("t_s,kind,state_before,state_after\n", f.fp);
  for (size_t i = 0; i < ne; ++i)
    fprintf(f.fp, "%.15g,%s,%s,%s\n", o->events[i].t, bw_thrust_event_name(o->events[i].kind),
            bw_thrust_state_name(o->events[i].before), bw_thrust_state_name(o->events[i].after));
  if ((st = bw_outfile_commit(&f, err, errlen)) != BW_OK) return st;

  cJSON *root = cJSON_CreateObject();
  char name[256];
  bw_spec_name(s, name, sizeof name);
  cJSON_AddStringToObject(root, "model", "thrust");
  cJSON_AddStringToObject(root, "scenario", name);
  bw_json_num(root, "mean_velocity_m_s", r->diverged ? NAN : r->mean_velocity_m_s);
  bw_json_num(root, "net_displacement_m", r->net_displacement_m);
  cJSON *sf = cJSON_AddObjectToObject(root, "state_fraction");
  for (int k = 0; k < 4; ++k) bw_json_num(sf, bw_thrust_state_name((bw_thrust_state)k), r->state_fraction[k]);
  cJSON_AddNumberToObject(root, "events", (double)r->events);
  cJSON_AddBoolToObject(root, "diverged", r->diverged);
  bw_json_num(root, "diverge_time_s", r->diverge_time_s);
  cJSON_AddNumberToObject(root, "cycles", o->cycles);
  cJSON_AddNumberToObject(root, "skip_cycles", o->skip_cycles);
  bw_json_num(root, "t_end_s", r->t_end_s);
  /* the readings of the paper this run used (docs/reduced-models.md) */
  cJSON_AddStringToObject(root, "stop_side", bw_thrust_stop_side_name(d->stop_side));
  cJSON_AddStringToObject(root, "eq7_sign", bw_thrust_eq7_sign_name(d->eq7_sign));
  cJSON_AddStringToObject(root, "table_i", bw_thrust_table_name(d->table));
  bw_json_num(root, "shell_mass_kg", d->shell_mass_kg);
  bw_json_num(root, "inner_mass_kg", d->inner_mass_kg);
  bw_json_num(root, "inner_friction", d->inner_friction);
  bw_json_num(root, "drag_fwd_n", d->drag_fwd_n);
  bw_json_num(root, "drag_back_n", d->drag_back_n);
  cJSON_AddStringToObject(root, "drag_source", drag_source);
  cJSON *en = cJSON_AddObjectToObject(root, "energy_j");
  bw_json_num(en, "solenoid_work", r->energy.solenoid_work_j);
  bw_json_num(en, "shell_dissipation", r->energy.shell_dissipation_j);
  bw_json_num(en, "inner_dissipation", r->energy.inner_dissipation_j);
  bw_json_num(en, "kinetic_change", r->energy.kinetic_change_j);
  bw_json_num(en, "spring_change", r->energy.spring_change_j);
  bw_thrust_nondim nd;
  bw_thrust_scales sc;
  if (bw_thrust_to_nondim(d, &nd, &sc, NULL, 0) == BW_OK) {
    cJSON *g = cJSON_AddObjectToObject(root, "dimensionless");
    bw_json_num(g, "mu_m2_over_m1", nd.mu);
    bw_json_num(g, "kappa_k2_over_k1", nd.kappa);
    bw_json_num(g, "alpha_fwd", nd.alpha_fwd);
    bw_json_num(g, "alpha_back", nd.alpha_back);
    bw_json_num(g, "beta_inner_friction", nd.beta);
    bw_json_num(g, "a_s_alpha_over_k1", nd.a_s);
    bw_json_num(g, "Omega", nd.omega);
    bw_json_num(g, "duty", nd.duty);
    bw_json_num(g, "chi_gap", nd.gap);
  }
  cJSON_AddItemToObject(root, "resolved_scenario", bw_spec_to_json(s));
  bw_path_join(path, sizeof path, dir, "summary.json");
  st = bw_json_write(root, path, err, errlen);
  cJSON_Delete(root);
  if (st != BW_OK || !s->output.plots || ns < 2) return st;

  /* fig. 5: chi1 = s1 k1 / F_max and chi2 over time */
  double *buf = malloc(sizeof(double) * 3 * ns);
  if (!buf) return bw_errorf(BW_ENOMEM, err, errlen, "out of memory");
  double *t = buf, *c1 = buf + ns, *c2 = buf + 2 * ns, scale = d->spring_n_m / d->fmax_n;
  for (size_t i = 0; i < ns; ++i) {
    t[i] = o->samples[i].t;
    c1[i] = o->samples[i].s1 * scale;
    c2[i] = o->samples[i].s2 * scale;
  }
  char title[300];
  snprintf(title, sizeof title, "%s: f = %g Hz, F#dmax#u = %g N, stop %s, v = %.3g mm/s", name,
           d->freq_hz, d->fmax_n, bw_thrust_stop_side_name(d->stop_side),
           1e3 * r->mean_velocity_m_s);
  bw_series ser[2] = {{t, c1, (int)ns, "#gx#d1#u shell", 9, 0}, {t, c2, (int)ns, "#gx#d2#u inner mass", 1, 0}};
  bw_plot_def pd = {title, "t (s)", "#gx = s k#d1#u / F#dmax#u", 0, 0, 0, 0};
  bw_path_join(path, sizeof path, dir, "thrust.png");
  st = bw_plot_lines(path, &pd, ser, 2, err, errlen);
  free(buf);
  return st;
}

int bw_cmd_thrust(const bw_cli_command *cmd, const bw_cli_opts *o) {
  (void)cmd;
  bw_spec s;
  int rc = bw_cli_load_spec(o, &s);
  if (rc) return rc;
  char err[2048], dir[1024];
  bw_thrust_def d;
  const char *src;
  bw_status st = bw_spec_thrust_def(&s, &d, &src, err, sizeof err);
  if (st != BW_OK) return fail(st, err);
  /* the samples' memory is known before the model runs: refused before it
   * computes (the events, a few per cycle, are counted by a first pass) */
  const double nsamp = floor(s.sim.cycles / d.freq_hz * s.sim.sample_hz) + 1.0;
  const double need = nsamp * (double)sizeof(bw_thrust_sample);
  if (!(need <= bw_memory_budget_bytes()))
    return fail(bw_spec_key_error(&s, "sim", "sample_hz", err, sizeof err,
                                  "%.3g samples over sim.cycles = %d at actuator.freq_hz = %g "
                                  "need ~%.3g GB and this machine has ~%.3g GB for them",
                                  nsamp, s.sim.cycles, d.freq_hz, need / 1e9,
                                  bw_memory_budget_bytes() / 1e9),
                err);
  if ((rc = bw_cli_out_dir(o, &s, dir, sizeof dir))) return rc;
  bw_thrust_run_opts ro = bw_thrust_run_default();
  ro.cycles = s.sim.cycles;
  ro.skip_cycles = s.sim.skip_cycles;
  ro.sample_hz = s.sim.sample_hz;
  bw_thrust_summary r;
  /* a first pass counts the events, so both arrays are allocated once */
  st = bw_thrust_run(&d, &ro, &r, err, sizeof err);
  if (st != BW_OK && st != BW_EDIVERGED) return fail(st, err);
  ro.sample_cap = r.samples;
  ro.event_cap = r.events;
  ro.samples = malloc(sizeof *ro.samples * (r.samples ? r.samples : 1));
  ro.events = malloc(sizeof *ro.events * (r.events ? r.events : 1));
  if (!ro.samples || !ro.events) {
    free(ro.samples), free(ro.events);
    return fail(BW_ENOMEM, "out of memory for the samples");
  }
  bw_status run = bw_thrust_run(&d, &ro, &r, err, sizeof err);
  char runerr[2048];
  snprintf(runerr, sizeof runerr, "%s", err);
  st = write_thrust_files(dir, &s, &d, src, &ro, &r, err, sizeof err);
  free(ro.samples), free(ro.events);
  if (st != BW_OK) return fail(st, err);
  if (!o->quiet) {
    printf("thrust model: f = %g Hz, F_max = %g N, stop %s, f_fwd = %.4g N, f_back = %.4g N\n",
           d.freq_hz, d.fmax_n, bw_thrust_stop_side_name(d.stop_side),
           d.drag_fwd_n, d.drag_back_n);
    if (r.diverged)
      printf("  DIVERGED at t = %.4g s\n", r.diverge_time_s);
    else
      printf("  mean velocity %.6g mm/s over cycles [%d, %d), net displacement %.6g mm, %zu events\n",
             1e3 * r.mean_velocity_m_s, ro.skip_cycles, ro.cycles, 1e3 * r.net_displacement_m, r.events);
    printf("  state fractions: stick-stick %.3f, slip-stick %.3f, stick-slip %.3f, slip-slip %.3f\n",
           r.state_fraction[0], r.state_fraction[1], r.state_fraction[2], r.state_fraction[3]);
    printf("results: %s/{thrust.csv, events.csv, summary.json%s}\n", dir, s.output.plots ? ", thrust.png" : "");
  }
  if (run == BW_EDIVERGED) return fail(run, runerr);
  return 0;
}

/* ---- burrow path ---- */

static const char *kin_name(int k) {
  return k == BW_KIN_BICYCLE ? "bicycle" : k == BW_KIN_TABLE ? "tabulated needle" : k == BW_KIN_POSE ? "pose-dependent needle" : "needle";
}

int bw_cmd_path(const bw_cli_command *cmd, const bw_cli_opts *o) {
  (void)cmd;
  bw_spec s;
  int rc = bw_cli_load_spec(o, &s);
  if (rc) return rc;
  char err[2048], dir[1024], path[1200];
  double speed = s.reduced.speed_m_s;
  const char *speed_src = "reduced.speed_m_s";
  if (isnan(speed)) {
    bw_thrust_def d;
    bw_status st = bw_spec_thrust_def(&s, &d, NULL, err, sizeof err);
    if (st != BW_OK) return fail(st, err);
    bw_thrust_run_opts ro = bw_thrust_run_default();
    ro.cycles = s.sim.cycles;
    ro.skip_cycles = s.sim.skip_cycles;
    bw_thrust_summary r;
    st = bw_thrust_run(&d, &ro, &r, err, sizeof err);
    if (st != BW_OK) return fail(st, err);
    speed = r.mean_velocity_m_s;
    speed_src = "thrust model";
  }
  bw_kin_point roll[BW_ROLL_SCHEDULE_MAX];
  int nroll;
  bw_status st = bw_spec_roll_schedule(&s, roll, BW_ROLL_SCHEDULE_MAX, &nroll, err, sizeof err);
  if (st != BW_OK) return fail(st, err);
  int n = (int)floor(s.sim.duration_s * s.sim.sample_hz + 1e-9) + 1;
  bw_traj t;
  if ((st = bw_traj_alloc(&t, n, err, sizeof err)) != BW_OK) return fail(st, err);
  double *times = malloc(sizeof(double) * (size_t)n);
  if (!times) {
    bw_traj_free(&t);
    return fail(BW_ENOMEM, "out of memory for the samples");
  }
  for (int i = 0; i < n; ++i) times[i] = t.t[i] = i / s.sim.sample_hz;
  t.n = n;
  double radius;
  bw_needle_stop nstop;
  memset(&nstop, 0, sizeof nstop);
  if (s.reduced.kinematics == BW_KIN_BICYCLE) {
    bw_bicycle_def b = bw_bicycle_default();
    b.wheelbase_m = s.robot.constraint_length_m;
    b.steer_rad = s.steering.phi0_deg * BW_DEG;
    b.speed_m_s = speed;
    radius = bw_bicycle_radius(&b);
    bw_kin_point sign[BW_ROLL_SCHEDULE_MAX];
    for (int i = 0; i < nroll; ++i) {
      sign[i].t_s = roll[i].t_s;
      sign[i].value = bw_bicycle_sign_from_roll(roll[i].value);
      if (sign[i].value == 0) {
        free(times), bw_traj_free(&t);
        return fail(bw_spec_key_error(&s, "steering", "schedule", err, sizeof err,
                                      "the bicycle model steers only +-phi0: roll angles of +-90 "
                                      "deg have no planar counterpart"),
                    err);
      }
    }
    bw_bicycle_pose *bp = malloc(sizeof *bp * (size_t)n);
    st = !bp ? bw_errorf(BW_ENOMEM, err, sizeof err, "out of memory for the samples") : bw_bicycle_sample(&b, sign, nroll, times, n, bp, err, sizeof err);
    for (int i = 0; st == BW_OK && i < n; ++i) {
      t.pos[3 * i] = bp[i].x_m;
      t.pos[3 * i + 1] = bp[i].y_m;
      t.pos[3 * i + 2] = -s.robot.depth_m;
      t.quat[4 * i] = cos(0.5 * bp[i].theta_rad);
      t.quat[4 * i + 3] = sin(0.5 * bp[i].theta_rad);
      t.rpy[3 * i + 2] = atan2(sin(bp[i].theta_rad), cos(bp[i].theta_rad));
      t.psi[i] = bp[i].sign > 0 ? 0 : BW_PI;
    }
    free(bp);
  } else {
    bw_needle_def nd = bw_needle_default();
    bw_needle_twist *rows = malloc(sizeof *rows * BW_SPEC_TABLE_MAX);
    st = rows ? bw_spec_needle_def_tab(&s, speed, &nd, rows, err, sizeof err)
              : bw_errorf(BW_ENOMEM, err, sizeof err, "out of memory");
    radius = st == BW_OK && !nd.table ? 1.0 / nd.curvature_per_m : NAN;
    bw_needle_pose *np = malloc(sizeof *np * (size_t)n);
    if (st == BW_OK && !np) st = bw_errorf(BW_ENOMEM, err, sizeof err, "out of memory for the samples");
    /* the path stops where the axis leaves the sand (or the container), as
     * run --model reduced does */
    bw_needle_bounds nb;
    bw_spec_needle_bounds(&s, &nb);
    if (st == BW_OK)
      st = bw_needle_sample_bounded(&nd, &nb, roll, nroll, times, n, np, &nstop, err, sizeof err);
    if (st == BW_OK && nstop.exit != BW_NEEDLE_INSIDE) {
      n = t.n = nstop.nvalid + 1; /* the last sample at the crossing itself */
      t.t[nstop.nvalid] = nstop.t_s;
      fprintf(stderr,
              "burrow: note: the path stopped early: %s at t = %.6g s (axis point at (%.4g, %.4g, "
              "%.4g) m)\n",
              nstop.exit == BW_NEEDLE_BREACHED ? "breached the surface" : "left the container",
              nstop.t_s, nstop.pos_m[0], nstop.pos_m[1], nstop.pos_m[2]);
    }
    for (int i = 0; st == BW_OK && i < n; ++i) {
      memcpy(&t.pos[3 * i], np[i].pos_m, sizeof np[i].pos_m);
      memcpy(&t.quat[4 * i], np[i].quat, sizeof np[i].quat);
      t.rpy[3 * i] = np[i].roll_rad;
      t.rpy[3 * i + 1] = np[i].pitch_rad;
      t.rpy[3 * i + 2] = np[i].yaw_rad;
      t.psi[i] = np[i].psi_rad;
    }
    free(np);
    free(rows);
  }
  free(times);
  if (st != BW_OK) {
    bw_traj_free(&t);
    return fail(st, err);
  }
  for (int i = 0; i < n; ++i) t.v_axial[i] = speed;
  /* the folder once the model (its turn table included) took the input */
  if ((rc = bw_cli_out_dir(o, &s, dir, sizeof dir))) {
    bw_traj_free(&t);
    return rc;
  }
  char what[128], ferr[1024];
  snprintf(what, sizeof what, "the kinematic model (speed %g m/s, %s)", speed, speed_src);
  bw_status fin = bw_traj_check_finite(&t, NULL, what, ferr, sizeof ferr);
  n = t.n;
  bw_outfile f;
  bw_path_join(path, sizeof path, dir, "path.csv");
  if ((st = bw_outfile_open(&f, path, err, sizeof err)) == BW_OK) {
    fputs("t_s,x_m,y_m,z_m,qw,qx,qy,qz,roll_deg,pitch_deg,yaw_deg,psi_deg\n", f.fp);
    for (int i = 0; i < n; ++i)
      fprintf(f.fp, "%.9g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.9g,%.9g,%.9g,%.9g\n", t.t[i],
              t.pos[3 * i], t.pos[3 * i + 1], t.pos[3 * i + 2], t.quat[4 * i], t.quat[4 * i + 1],
              t.quat[4 * i + 2], t.quat[4 * i + 3], t.rpy[3 * i] / BW_DEG, t.rpy[3 * i + 1] / BW_DEG,
              t.rpy[3 * i + 2] / BW_DEG, t.psi[i] / BW_DEG);
    st = bw_outfile_commit(&f, err, sizeof err);
  }
  bw_run_summary sum;
  memset(&sum, 0, sizeof sum);
  if (st == BW_OK) st = bw_spec_fit_segments(&s, &t, &sum, err, sizeof err);
  if (st == BW_OK) bw_run_print_warnings(NULL, &sum);
  if (st == BW_OK && s.output.plots && n > 1) {
    char title[300], name[200];
    bw_spec_name(&s, name, sizeof name);
    double *x = malloc(sizeof(double) * 3 * (size_t)n);
    if (!x) {
      bw_traj_free(&t);
      return fail(BW_ENOMEM, "out of memory for the plot");
    }
    double *y = x + n, *z = y + n;
    bw_spec_path_points(&s, &t, x, y, z);
    if (isnan(radius))
      snprintf(title, sizeof title, "%s: %s model, v = %.3g mm/s", name, kin_name(s.reduced.kinematics),
               1e3 * speed);
    else
      snprintf(title, sizeof title, "%s: %s model, R = L/tan#gf#d0#u = %.3f m, v = %.3g mm/s", name,
               kin_name(s.reduced.kinematics), radius, 1e3 * speed);
    bw_series sr = {x, y, n, NULL, 9, 0};
    bw_plot_def d = {title, "x (m)", "y (m)", 1, 0, 0, 0};
    bw_path_join(path, sizeof path, dir, "path_top.png");
    st = bw_plot_lines(path, &d, &sr, 1, err, sizeof err);
    if (st == BW_OK) {
      sr.y = z;
      d.ylabel = "z (m)";
      d.equal_aspect = 0;
      bw_path_join(path, sizeof path, dir, "path_side.png");
      st = bw_plot_lines(path, &d, &sr, 1, err, sizeof err);
    }
    free(x);
  }
  bw_traj_free(&t);
  if (st != BW_OK) return fail(st, err);
  if (!o->quiet) {
    if (isnan(radius))
      printf("%s model: speed %.6g mm/s with the tip at psi = 0 (%s), turn rates from the steering balance\n",
             kin_name(s.reduced.kinematics), 1e3 * speed, speed_src);
    else
      printf("%s model: speed %.6g mm/s (%s), R = L/tan(phi0) = %.6g m\n", kin_name(s.reduced.kinematics),
             1e3 * speed, speed_src, radius);
    for (int i = 0; i < sum.nseg; ++i)
      printf("  segment %d: t = [%.3g, %.3g] s, psi = %g deg, fitted R = %.6g m\n", i + 1,
             sum.seg[i].t0_s, sum.seg[i].t1_s, sum.seg[i].psi_deg, sum.seg[i].radius_m);
    printf("results: %s/{path.csv%s}\n", dir, s.output.plots ? ", path_top.png, path_side.png" : "");
  }
  if (fin != BW_OK) return fail(fin, ferr);
  return 0;
}

/* ---- burrow run ---- */

static void print_run_summary(const char *dir, const bw_spec *s, const bw_traj *t,
                              const bw_run_summary *sum) {
  char name[256];
  bw_spec_name(s, name, sizeof name);
  if (sum->diverged || sum->interrupted)
    printf("%s (%s model): %s at t = %.6g s of %.6g s (%.3g s wall); results up to there\n",
           name, sum->model, sum->diverged ? "DIVERGED" : "INTERRUPTED", bw_run_stopped_at(t),
           sum->duration_s, sum->wall_time_s);
  else if (sum->stopped)
    printf("%s (%s model): STOPPED at t = %.6g s of %.6g s (%.3g s wall): %s\n", name,
           sum->model, bw_run_stopped_at(t), sum->duration_s, sum->wall_time_s, sum->stop_msg);
  else
    printf("%s (%s model): %.3g s simulated in %.3g s wall\n", name, sum->model, sum->duration_s,
           sum->wall_time_s);
  printf("  net displacement %.6g mm, mean axial speed %.6g mm/s, path length %.6g mm\n",
         1e3 * sum->net_displacement_m, 1e3 * sum->mean_axial_speed_m_s, 1e3 * sum->path_length_m);
  printf("  final position (%.4g, %.4g, %.4g) m, rpy (%.3g, %.3g, %.3g) deg\n",
         sum->final_position_m[0], sum->final_position_m[1], sum->final_position_m[2],
         sum->final_rpy_deg[0], sum->final_rpy_deg[1], sum->final_rpy_deg[2]);
  for (int i = 0; i < sum->nseg; ++i) {
    const bw_segment *g = &sum->seg[i];
    char psi[64];
    if (isnan(g->psi_deg)) snprintf(psi, sizeof psi, "spinning");
    else snprintf(psi, sizeof psi, "psi = %g deg", g->psi_deg);
    if (!g->planar)
      printf("  segment %d: t = [%.3g, %.3g] s, %s: the path is not planar (%.2g mm RMS from its "
             "best-fit plane): no circle fit\n",
             i + 1, g->t0_s, g->t1_s, psi, 1e3 * g->plane_rms_m);
    else
      printf("  segment %d: t = [%.3g, %.3g] s, %s, R = %.4g m, effective phi0 = %.3g deg, fit "
             "rms %.2g mm\n",
             i + 1, g->t0_s, g->t1_s, psi, g->radius_m, g->phi0_deg, 1e3 * g->rms_m);
  }
  if (sum->weight_mode)
    printf("  weight %s, axial resistance %s: time means while sliding %.4g N pure axial, %.4g N "
           "at the steering twist\n",
           sum->weight_mode, sum->axial_mode, sum->axial_pure_mean_n, sum->axial_twist_mean_n);
  if (sum->stopped) printf("  stopped: %s\n", sum->stop_msg);
  int cosim = strcmp(sum->model, "cosim") == 0;
  printf("results: %s/{trajectory.csv, summary.json%s%s%s%s}\n", dir,
         s->output.plots ? ", path_top.png, path_side.png, axial.png, inner.png" : "",
         cosim ? ", disturbed.bt, path.vtp" : "", cosim && s->cosim.snapshot_every > 0 ? ", robot.pvd" : "",
         strcmp(sum->model, "cosim") == 0 && s->nobstacle > 0 ? ", obstacles.vtp" : "");
}

/* the scenario translates into the model's defs (a bad value fails the run
 * with its one-line error, before which nothing else is printed) */
static int spec_translates(const bw_spec *s, int cosim) {
  char e[1024];
  bw_kin_point roll[BW_ROLL_SCHEDULE_MAX];
  int nroll;
  if (bw_spec_validate(s, e, sizeof e) != BW_OK ||
      bw_spec_roll_schedule(s, roll, BW_ROLL_SCHEDULE_MAX, &nroll, e, sizeof e) != BW_OK)
    return 0;
  if (!cosim) return 1;
  bw_spec_cosim *x = malloc(sizeof *x);
  int ok = x && bw_spec_cosim_def(s, x, e, sizeof e) == BW_OK;
  free(x);
  return ok;
}

/* a scenario's model, built before its output folder is made: input the
 * model refuses (a mesh, a hull, a mass, a turn table row) leaves no folder
 * or lock behind */
typedef struct {
  bw_cosim *c;         /* sim.model = cosim, dem */
  bw_spec_reduced *x;  /* sim.model = reduced */
  bw_cli_dem *dem;     /* sim.model = dem: the bed (the provider's model part) */
} prepared;

static void prepared_free(prepared *p) {
  bw_cosim_free(p->c);
  if (p->x) bw_spec_reduced_release(p->x);
  free(p->x);
  bw_cli_dem_free(p->dem);
  p->c = NULL;
  p->x = NULL;
  p->dem = NULL;
}

static bw_status prepare_model(const bw_spec *s, const bw_cli_opts *o, prepared *p, char *err,
                               size_t errlen) {
  memset(p, 0, sizeof *p);
  if (s->sim.model == BW_MODEL_COSIM) return bw_spec_cosim_create(s, &p->c, err, errlen);
  if (s->sim.model == BW_MODEL_DEM) {
    bw_status st = bw_cli_dem_prepare(s, o, &p->dem, &p->c, err, errlen);
    if (st != BW_OK) prepared_free(p);
    return st;
  }
  p->x = malloc(sizeof *p->x);
  bw_status st = p->x ? bw_spec_reduced_def(s, p->x, err, errlen)
                      : bw_errorf(BW_ENOMEM, err, errlen, "out of memory");
  if (st != BW_OK) prepared_free(p);
  return st;
}

void bw_cli_save_cells(const bw_spec *s, const bw_pose_grid *g) {
  char err[1024];
  if (g && bw_spec_pose_grid_save(s, g, err, sizeof err) != BW_OK)
    fprintf(stderr, "burrow: warning: %s\n", err);
}

/* run the scenario's model (cosim or reduced) prepared in p (used up: freed
 * here); traj and sum always set */
static bw_status run_model(const bw_spec *s, prepared *p, const char *dir, const bw_cli_opts *o,
                           bw_traj *t, bw_run_summary *sum, cJSON **extra, char *err,
                           size_t errlen) {
  memset(t, 0, sizeof *t);
  *extra = NULL;
  int cosim = s->sim.model == BW_MODEL_COSIM || s->sim.model == BW_MODEL_DEM;
  /* keys without effect: printed before the run (once its defs are known to
   * be valid), counted in its summary after */
  int early = spec_translates(s, cosim);
  if (early) bw_spec_warn_unused(s, cosim, NULL, stderr);
  bw_status st;
  if (p->dem) {
    st = bw_cli_dem_run(p->dem, s, p->c, dir, o, t, sum, extra, err, errlen);
    p->c = NULL; /* freed by the run */
  } else if (cosim) {
    st = bw_cosim_command_run(s, p->c, dir, o->progress, o->profile, &bw_cli_stop, t, sum, NULL,
                              err, errlen);
    p->c = NULL; /* freed by the run */
  } else {
    st = bw_spec_reduced_run_def(p->x, &bw_cli_stop, t, sum, err, errlen);
    bw_cli_save_cells(s, p->x->grid);
  }
  prepared_free(p);
  int ran = st == BW_OK || st == BW_EDIVERGED || st == BW_EINTERRUPTED;
  bw_spec_warn_unused(s, cosim, sum, !early && ran ? stderr : NULL);
  /* a non-finite result is never written as a number (run and compare alike) */
  if (st == BW_OK)
    st = bw_traj_check_finite(t, sum, cosim ? "the 3D run" : "the reduced model", err, errlen);
  return st;
}

int bw_cmd_run(const bw_cli_command *cmd, const bw_cli_opts *o) {
  (void)cmd;
  bw_spec s;
  int rc = bw_cli_load_spec(o, &s);
  if (rc) return rc;
  if (bw_cli_named(o, "target")) return bw_cmd_run_target(o, &s);
  char err[2048], dir[1024], werr[2048];
  if ((rc = preflight(&s, s.sim.model))) return rc;
  prepared pm;
  bw_status st = prepare_model(&s, o, &pm, err, sizeof err);
  if (st != BW_OK) return fail(st, err);
  if ((rc = bw_cli_out_dir(o, &s, dir, sizeof dir))) {
    prepared_free(&pm);
    return rc;
  }
  bw_cli_graceful = 1; /* the first Ctrl-C stops the run and keeps what it has */
  bw_traj t, ov;
  bw_run_summary sum, osum;
  cJSON *extra = NULL;
  st = run_model(&s, &pm, dir, o, &t, &sum, &extra, err, sizeof err);
  if (st != BW_OK && st != BW_EDIVERGED && st != BW_EINTERRUPTED) {
    cJSON_Delete(extra);
    bw_traj_free(&t);
    return fail(st, err);
  }
  /* the reduced model's path beside the 3D one */
  const bw_traj *overlay = NULL;
  memset(&ov, 0, sizeof ov);
  if (s.sim.model == BW_MODEL_COSIM && st == BW_OK) {
    char oerr[1024];
    bw_status ost = bw_spec_reduced_run(&s, &bw_cli_stop, &ov, &osum, oerr, sizeof oerr);
    if (ost == BW_OK) overlay = &ov;
    if (ost == BW_EINTERRUPTED) {
      /* the 3D results are complete: written without the overlay, exit 130 */
      st = ost;
      snprintf(err, sizeof err, "interrupted during the reduced-model overlay (the 3D run is "
                                "complete and written, without the overlay)");
    }
  }
  /* a diverged or interrupted run still writes what it has; from here a
   * signal ends the process at once (temporaries removed, finished files kept) */
  bw_cli_graceful = 0;
  bw_status wst = bw_run_write_extra(dir, &s, &t, &sum, overlay, "dem_bed", extra, werr, sizeof werr);
  bw_run_print_warnings(NULL, &sum);
  bw_run_print_notes(NULL, &t, &sum);
  if (wst != BW_OK) {
    bw_traj_free(&t), bw_traj_free(&ov);
    return fail(wst, werr);
  }
  if (!o->quiet) print_run_summary(dir, &s, &t, &sum);
  bw_traj_free(&t);
  bw_traj_free(&ov);
  if (st != BW_OK) return fail(st, err);
  return 0;
}

/* ---- burrow force ---- */

int bw_cmd_force(const bw_cli_command *cmd, const bw_cli_opts *o) {
  (void)cmd;
  bw_spec s;
  int rc = bw_cli_load_spec(o, &s);
  if (rc) return rc;
  char err[2048];
  double pos[3], rpy[3], vel[3], omega[3];
  if ((rc = bw_cli_pose_twist("force", o, &s, pos, rpy, vel, omega))) return rc;
  bw_medium med;
  bw_status st = bw_spec_medium(&s, &med, err, sizeof err);
  if (st != BW_OK) return fail(st, err);
  bw_mesh mesh;
  const char *mesh_path = bw_cli_named(o, "mesh");
  if (mesh_path) {
    st = bw_mesh_load(mesh_path, s.robot.mesh_scale, &mesh, err, sizeof err);
    if (st == BW_EIO) st = BW_EINPUT; /* a missing or unreadable --mesh is bad input */
  } else {
    st = bw_spec_robot_mesh(&s, &mesh, err, sizeof err);
  }
  if (st != BW_OK) return fail(st, err);
  bw_medium_work work;
  if ((st = bw_medium_work_init(&work, &mesh, err, sizeof err)) != BW_OK) {
    bw_mesh_free(&mesh);
    return fail(st, err);
  }
  bw_pose pose;
  bw_pose_from_rpy(&pose, pos, rpy[0] * BW_DEG, rpy[1] * BW_DEG, rpy[2] * BW_DEG);
  bw_twist tw;
  memcpy(tw.v_m_s, vel, sizeof vel);
  memcpy(tw.w_rad_s, omega, sizeof omega);
  double *ff = malloc(sizeof(double) * 3 * (size_t)mesh.nfacet);
  bw_medium_result r;
  st = ff ? bw_medium_eval(&med, &mesh, &work, &pose, &tw, pos, NULL, BW_EVAL_AXIAL, ff, &r, err, sizeof err)
          : bw_errorf(BW_ENOMEM, err, sizeof err, "out of memory");
  const char *csv = bw_cli_named(o, "facets"), *vtp = bw_cli_named(o, "vtp");
  if (st == BW_OK && csv) {
    bw_outfile f;
    if ((st = bw_outfile_open(&f, csv, err, sizeof err)) == BW_OK) {
      fputs("facet,cx_m,cy_m,cz_m,area_m2,fx_n,fy_n,fz_n\n", f.fp);
      for (int i = 0; i < mesh.nfacet; ++i) {
        const double c[3] = {mesh.cx[i], mesh.cy[i], mesh.cz[i]};
        double w[3];
        for (int k = 0; k < 3; ++k)
          w[k] = pose.pos_m[k] + pose.rot[3 * k] * c[0] + pose.rot[3 * k + 1] * c[1] + pose.rot[3 * k + 2] * c[2];
        fprintf(f.fp, "%d,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", i, w[0], w[1], w[2], mesh.area[i],
                ff[3 * i], ff[3 * i + 1], ff[3 * i + 2]);
      }
      st = bw_outfile_commit(&f, err, sizeof err);
    }
  }
  if (st == BW_OK && vtp) {
    bw_vtp_piece piece = {&mesh, pose, ff};
    st = bw_vtp_write(vtp, &piece, 1, err, sizeof err);
  }
  if (st == BW_OK) {
    cJSON *root = cJSON_CreateObject();
    char law[32];
    bw_spec_format_key(&s, bw_key_find("medium", "law"), law, sizeof law);
    cJSON_AddStringToObject(root, "law", law);
    cJSON_AddStringToObject(root, "mesh", mesh_path ? mesh_path : s.robot.mesh[0] ? s.robot.mesh : "parametric robot");
    cJSON_AddNumberToObject(root, "facets", mesh.nfacet);
#define VEC(name, a)                                                   \
  do {                                                                 \
    cJSON *arr = cJSON_AddArrayToObject(root, name);                   \
    for (int k = 0; k < 3; ++k) cJSON_AddItemToArray(arr, cJSON_CreateNumber((a)[k])); \
  } while (0)
    VEC("force_n", r.force_n);
    VEC("moment_nm", r.moment_nm);
    VEC("pressure_force_n", r.pressure_force_n);
    VEC("pressure_moment_nm", r.pressure_moment_nm);
#undef VEC
    bw_json_num(root, "buried_area_m2", r.buried_area_m2);
    bw_json_num(root, "buried_volume_m3", r.buried_volume_m3);
    bw_json_num(root, "friction_bound_n", r.friction_bound_n);
    bw_json_num(root, "axial_fwd_n", r.axial_fwd_n);
    bw_json_num(root, "axial_back_n", r.axial_back_n);
    cJSON_AddStringToObject(root, "moment_about", "body origin");
    int rest = vel[0] == 0 && vel[1] == 0 && vel[2] == 0 && omega[0] == 0 && omega[1] == 0 && omega[2] == 0;
    if (rest)
      cJSON_AddStringToObject(root, "note",
                              "at rest friction is set-valued: force_n is the pressure resultant; "
                              "friction_bound_n and axial_*_n are the bounds, not added");
    char *text = cJSON_Print(root);
    printf("%s\n", text);
    cJSON_free(text);
    cJSON_Delete(root);
  }
  free(ff);
  bw_medium_work_free(&work);
  bw_mesh_free(&mesh);
  if (st != BW_OK) return fail(st, err);
  return 0;
}

/* ---- burrow compare ---- */

static void compare_metric_as(cJSON *root, const char *name, const char *la, double a,
                              const char *lb, double b) {
  cJSON *o = cJSON_AddObjectToObject(root, name);
  bw_json_num(o, la, a);
  bw_json_num(o, lb, b);
  double scale = fmax(fabs(a), fabs(b));
  bw_json_num(o, "relative_difference", scale > 0 ? (a - b) / scale : 0.0);
}

static void compare_metric(cJSON *root, const char *name, double a, double b) {
  compare_metric_as(root, name, "cosim", a, "reduced", b);
}

/* compare_error.csv: both errors at every common sample */
static bw_status write_compare_errors(const char *path, const bw_traj *tc, int n, const double *e,
                                      const double *h, char *err, size_t errlen) {
  bw_outfile f;
  bw_status st = bw_outfile_open(&f, path, err, errlen);
  if (st != BW_OK) return st;
  fputs("t_s,position_error_m,heading_error_deg\n", f.fp);
  for (int i = 0; i < n; ++i) fprintf(f.fp, "%.9g,%.9g,%.9g\n", tc->t[i], e[i], h[i]);
  return bw_outfile_commit(&f, err, errlen);
}

/* the errors in compare.json: max, final, RMS and a table of at most
 * COMPARE_ROWS rows evenly spaced in time (the last sample included) */
#define COMPARE_ROWS 101
static void compare_errors_json(cJSON *root, const bw_traj *tc, const bw_path_diff *d,
                                const double *e, const double *h, double path_length_m) {
  cJSON *pe = cJSON_AddObjectToObject(root, "position_error");
  bw_json_num(pe, "max_m", d->max_m);
  bw_json_num(pe, "max_at_s", d->max_t_s);
  bw_json_num(pe, "final_m", d->final_m);
  bw_json_num(pe, "rms_m", d->rms_m);
  bw_json_num(pe, "max_over_cosim_path_length", path_length_m > 0 ? d->max_m / path_length_m : NAN);
  bw_json_num(pe, "end_s", d->t_end_s);
  cJSON_AddNumberToObject(pe, "samples", d->n);
  cJSON *pd = cJSON_AddObjectToObject(root, "position_error_at_equal_distance");
  bw_json_num(pd, "max_m", d->dist_max_m);
  bw_json_num(pd, "rms_m", d->dist_rms_m);
  bw_json_num(pd, "max_over_cosim_path_length", path_length_m > 0 ? d->dist_max_m / path_length_m : NAN);
  cJSON_AddNumberToObject(pd, "samples", d->dist_n);
  cJSON *he = cJSON_AddObjectToObject(root, "heading_error");
  bw_json_num(he, "max_deg", d->heading_max_deg);
  bw_json_num(he, "final_deg", d->heading_final_deg);
  cJSON *tab = cJSON_AddObjectToObject(root, "error_table");
  cJSON *tt = cJSON_AddArrayToObject(tab, "t_s");
  cJSON *te = cJSON_AddArrayToObject(tab, "position_error_m");
  cJSON *th = cJSON_AddArrayToObject(tab, "heading_error_deg");
  int rows = d->n < COMPARE_ROWS ? d->n : COMPARE_ROWS;
  for (int r = 0; r < rows; ++r) {
    int i = rows > 1 ? (int)((long)r * (d->n - 1) / (rows - 1)) : 0;
    cJSON_AddItemToArray(tt, cJSON_CreateNumber(tc->t[i]));
    cJSON_AddItemToArray(te, cJSON_CreateNumber(e[i]));
    cJSON_AddItemToArray(th, cJSON_CreateNumber(h[i]));
  }
}

/* the shell axis's heading change per metre of net travel: yaw and pitch
 * rates (rad/m, pitch as trajectory.csv's) over the chord of the shell
 * origin (a vibro-impact path goes back and forth: its length is not the
 * distance travelled) */
static void turn_per_metre(const bw_traj *t, double *k_yaw, double *k_pitch, double *len) {
  *k_yaw = *k_pitch = NAN;
  *len = 0;
  if (t->n < 2) return;
  *len = bw_dist3(t->pos, t->pos + 3 * (t->n - 1));
  double a[3], b[3];
  bw_traj_point(t, 0, 1.0, a);
  bw_traj_point(t, t->n - 1, 1.0, b);
  double e0[3], e1[3];
  for (int k = 0; k < 3; ++k) e0[k] = a[k] - t->pos[k], e1[k] = b[k] - t->pos[3 * (t->n - 1) + k];
  double yaw0 = atan2(e0[1], e0[0]), yaw1 = atan2(e1[1], e1[0]);
  double p0 = -asin(fmax(-1.0, fmin(1.0, e0[2]))), p1 = -asin(fmax(-1.0, fmin(1.0, e1[2])));
  double dy = remainder(yaw1 - yaw0, 2 * BW_PI);
  if (*len > 0) *k_yaw = dy / *len, *k_pitch = (p1 - p0) / *len;
}

/* burrow compare --against dem: the co-simulation of the scenario (its law
 * and weight mode) beside the same robot in a LIGGGHTS bed */
static int compare_against_dem(const bw_cli_opts *o, const bw_spec *s, const char *dem_dir) {
  char err[2048], dir[1024], sub[1100], path[1200];
  int rc = 0;
  if ((rc = preflight(s, BW_MODEL_COSIM))) return rc;
  bw_spec sc = *s, sd = *s;
  sc.sim.model = BW_MODEL_COSIM;
  sd.sim.model = BW_MODEL_DEM;
  bw_traj tc = {0}, td = {0};
  bw_run_summary rc_, rd;
  cJSON *extra = NULL;
  const bw_spec *spec[2] = {&sc, &sd};
  bw_traj *traj[2] = {&tc, &td};
  bw_run_summary *sum[2] = {&rc_, &rd};
  static const char *const label[2] = {"cosim", "dem"};
  const int nrun = dem_dir ? 1 : 2;
  bw_status st = BW_OK;
  if (dem_dir) {
    /* a DEM run already made (it costs minutes to hours): read back */
    st = bw_run_read(dem_dir, &td, &rd, err, sizeof err);
    if (st == BW_OK && strcmp(rd.model, "dem") != 0)
      st = bw_errorf(BW_EINPUT, err, sizeof err,
                     "--against %s: a %s run, not a DEM run (burrow run --model dem)", dem_dir,
                     rd.model);
    if (st != BW_OK) {
      bw_traj_free(&td);
      return fail(st == BW_EIO ? BW_EINPUT : st, err);
    }
  }
  /* both models built before the folder is made (input they refuse leaves none) */
  prepared pp[2];
  memset(pp, 0, sizeof pp);
  for (int k = 0; k < nrun && st == BW_OK; ++k) st = prepare_model(spec[k], o, &pp[k], err, sizeof err);
  if (st == BW_OK && (rc = bw_cli_out_dir_sub(o, s, "compare_dem", NULL, dir, sizeof dir))) st = BW_EINPUT;
  if (st != BW_OK) {
    prepared_free(&pp[0]), prepared_free(&pp[1]);
    bw_traj_free(&td);
    return rc ? rc : fail(st, err);
  }
  bw_cli_graceful = 1;
  for (int k = 0; k < nrun; ++k) {
    if (st != BW_OK) {
      prepared_free(&pp[k]);
      continue;
    }
    bw_path_join(sub, sizeof sub, dir, label[k]);
    if ((st = bw_mkdirs(sub, err, sizeof err)) != BW_OK) {
      prepared_free(&pp[k]);
      continue;
    }
    st = run_model(spec[k], &pp[k], sub, o, traj[k], sum[k], &extra, err, sizeof err);
    if (st == BW_OK || st == BW_EDIVERGED || st == BW_EINTERRUPTED) {
      /* each run's own files, as burrow run writes them (also a part that ran) */
      char werr[1024];
      bw_status wst = bw_run_write_extra(sub, spec[k], traj[k], sum[k], NULL, "dem_bed", extra,
                                         werr, sizeof werr);
      extra = NULL;
      bw_run_print_warnings(label[k], sum[k]);
      bw_run_print_notes(label[k], traj[k], sum[k]);
      if (wst != BW_OK && st == BW_OK) st = bw_errorf(wst, err, sizeof err, "%s", werr);
    }
    cJSON_Delete(extra);
    extra = NULL;
  }
  bw_cli_graceful = 0;
  if (st != BW_OK) {
    bw_traj_free(&tc), bw_traj_free(&td);
    if (st == BW_EINTERRUPTED || st == BW_EDIVERGED)
      fprintf(stderr, "burrow compare: %s; what ran is in %s; compare.json needs both runs whole\n",
              err, dir);
    return fail(st, err);
  }
  /* the DEM run is the reference: errors of the co-simulation against it */
  const double px = s->robot.length_m;
  double *ebuf = malloc(sizeof(double) * 2 * (size_t)(td.n > 0 ? td.n : 1));
  bw_path_diff pd;
  st = ebuf ? bw_path_compare(&td, &tc, px, ebuf, ebuf + td.n, &pd, err, sizeof err)
            : bw_errorf(BW_ENOMEM, err, sizeof err, "out of memory");
  if (st != BW_OK) {
    free(ebuf), bw_traj_free(&tc), bw_traj_free(&td);
    return fail(st, err);
  }
  const double *perr = ebuf, *herr = ebuf + td.n;
  double ky[2], kp[2], len[2];
  turn_per_metre(&tc, &ky[0], &kp[0], &len[0]);
  turn_per_metre(&td, &ky[1], &kp[1], &len[1]);
  cJSON *root = cJSON_CreateObject();
  char name[256];
  bw_spec_name(s, name, sizeof name);
  cJSON_AddStringToObject(root, "scenario", name);
  cJSON_AddStringToObject(root, "against", "dem");
  cJSON_AddStringToObject(root, "cosim_law", s->medium.law == BW_LAW_RFT ? "rft" : "paper");
  char wm[32];
  bw_spec_format_key(s, bw_key_find("cosim", "weight"), wm, sizeof wm);
  cJSON_AddStringToObject(root, "cosim_weight", wm);
  cJSON_AddStringToObject(root, "reference", "dem: the errors are the co-simulation's against the DEM run");
  if (dem_dir) cJSON_AddStringToObject(root, "dem_run", dem_dir);
  cJSON *m = cJSON_AddObjectToObject(root, "metrics");
  compare_metric_as(m, "mean_axial_speed_m_s", "cosim", rc_.mean_axial_speed_m_s, "dem", rd.mean_axial_speed_m_s);
  compare_metric_as(m, "net_displacement_m", "cosim", rc_.net_displacement_m, "dem", rd.net_displacement_m);
  compare_metric_as(m, "chord_m", "cosim", len[0], "dem", len[1]);
  compare_metric_as(m, "depth_change_m", "cosim", rc_.depth_change_m, "dem", rd.depth_change_m);
  compare_metric_as(m, "turn_yaw_per_m", "cosim", ky[0], "dem", ky[1]);
  compare_metric_as(m, "turn_pitch_per_m", "cosim", kp[0], "dem", kp[1]);
  compare_metric_as(m, "final_pitch_deg", "cosim", rc_.final_rpy_deg[1], "dem", rd.final_rpy_deg[1]);
  compare_metric_as(m, "final_yaw_deg", "cosim", rc_.final_rpy_deg[2], "dem", rd.final_rpy_deg[2]);
  cJSON_AddStringToObject(root, "turn_definition",
                          "the shell axis's yaw and pitch change from the first to the last sample over "
                          "the chord of the shell origin (its net travel: a vibro-impact path goes back "
                          "and forth), rad/m (pitch > 0: nose down, as trajectory.csv's pitch_deg)");
  compare_errors_json(root, &td, &pd, perr, herr, pd.point_length_m);
  if (rc_.stopped) cJSON_AddStringToObject(root, "cosim_stop_message", rc_.stop_msg);
  if (rd.stopped) cJSON_AddStringToObject(root, "dem_stop_message", rd.stop_msg);
  bw_path_join(path, sizeof path, dir, "compare.json");
  st = bw_json_write(root, path, err, sizeof err);
  cJSON_Delete(root);
  bw_path_join(path, sizeof path, dir, "compare_error.csv");
  if (st == BW_OK) st = write_compare_errors(path, &td, pd.n, perr, herr, err, sizeof err);
  char lab[96];
  snprintf(lab, sizeof lab, "co-simulation (%s, %s)", s->medium.law == BW_LAW_RFT ? "rft" : "paper", wm);
  if (st == BW_OK && s->output.plots)
    st = bw_run_plot_paths_as(dir, "compare", s, &td, "DEM bed", &tc, lab, 1, err, sizeof err);
  if (st == BW_OK && !o->quiet) {
    printf("%s: co-simulation (%s, %s) vs DEM\n", name, s->medium.law == BW_LAW_RFT ? "rft" : "paper", wm);
    printf("  mean axial speed %.4g vs %.4g mm/s; depth change %.4g vs %.4g mm\n",
           1e3 * rc_.mean_axial_speed_m_s, 1e3 * rd.mean_axial_speed_m_s, 1e3 * rc_.depth_change_m,
           1e3 * rd.depth_change_m);
    printf("  turn per metre: yaw %.4g vs %.4g, pitch %.4g vs %.4g rad/m\n", ky[0], ky[1], kp[0], kp[1]);
    printf("  position error max %.4g mm, final %.4g mm; heading error max %.4g deg\n", 1e3 * pd.max_m,
           1e3 * pd.final_m, pd.heading_max_deg);
    printf("results: %s/{compare.json, compare_error.csv, compare_{top,side,front,3d}.png, cosim/%s}\n",
           dir, dem_dir ? "" : ", dem/");
  }
  free(ebuf);
  bw_traj_free(&tc), bw_traj_free(&td);
  return st == BW_OK ? 0 : fail(st, err);
}

int bw_cmd_compare(const bw_cli_command *cmd, const bw_cli_opts *o) {
  bw_spec s;
  int rc = bw_cli_load_spec(o, &s);
  if (rc) return rc;
  const char *against = bw_cli_named(o, "against");
  if (against) {
    struct stat sb;
    int is_dir = stat(against, &sb) == 0 && S_ISDIR(sb.st_mode);
    if (strcmp(against, "dem") != 0 && !is_dir) {
      fprintf(stderr,
              "burrow compare: --against %s: expected dem or the folder of a DEM run (without it: "
              "the reduced model)\n",
              against);
      return 2;
    }
    if (bw_cli_switch(cmd, o, "fit-phi0") || bw_cli_switch(cmd, o, "fit")) {
      fprintf(stderr, "burrow compare: --against dem compares unfitted: drop --fit/--fit-phi0\n");
      return 2;
    }
    return compare_against_dem(o, &s, strcmp(against, "dem") == 0 ? NULL : against);
  }
  int fit = bw_cli_switch(cmd, o, "fit-phi0"), fit3d = bw_cli_switch(cmd, o, "fit");
  if (fit && fit3d) {
    fprintf(stderr, "burrow compare: --fit and --fit-phi0: expected one of them (both give the reduced model's steering)\n");
    return 2;
  }
  if ((fit || fit3d) && s.reduced.kinematics == BW_KIN_POSE) {
    fprintf(stderr, "burrow compare: reduced.kinematics = pose is compared unfitted: drop --fit%s\n",
            fit ? "-phi0" : "");
    return 2;
  }
  char err[2048], dir[1024], sub[1100], path[1200];
  if ((rc = preflight(&s, BW_MODEL_COSIM)) || (rc = preflight(&s, BW_MODEL_REDUCED))) return rc;
  bw_spec sc = s, sr = s;
  sc.sim.model = BW_MODEL_COSIM;
  sr.sim.model = BW_MODEL_REDUCED;
  /* both models before the folder (the reduced one is made again with the
   * fitted steering when --fit or --fit-phi0 changes it) */
  prepared pc, pr;
  bw_status st = prepare_model(&sc, o, &pc, err, sizeof err);
  if (st == BW_OK && (st = prepare_model(&sr, o, &pr, err, sizeof err)) != BW_OK) prepared_free(&pc);
  if (st != BW_OK) return fail(st, err);
  /* by default its own folder, out/NAME/compare/: never mixed with a run's files */
  if ((rc = bw_cli_out_dir_sub(o, &s, "compare", NULL, dir, sizeof dir))) {
    prepared_free(&pc), prepared_free(&pr);
    return rc;
  }
  bw_cli_graceful = 1;
  bw_traj tc = {0}, tr = {0};
  bw_run_summary rc_, rr;
  bw_path_join(sub, sizeof sub, dir, "cosim");
  st = bw_mkdirs(sub, err, sizeof err);
  cJSON *extra = NULL;
  if (st == BW_OK) st = run_model(&sc, &pc, sub, o, &tc, &rc_, &extra, err, sizeof err);
  else prepared_free(&pc);
  cJSON_Delete(extra);
  if (st != BW_OK && st != BW_EDIVERGED && st != BW_EINTERRUPTED) {
    prepared_free(&pr);
    bw_traj_free(&tc);
    return fail(st, err);
  }
  /* an interrupted or diverged 3D run keeps what it ran, as burrow run does;
   * the comparison needs the whole run and stops there */
  const bw_status cst = st;
  if (cst != BW_OK) bw_cli_graceful = 0;
  bw_run_print_warnings("3D co-simulation", &rc_);
  bw_run_print_notes("3D co-simulation", &tc, &rc_);
  if ((st = bw_run_write(sub, &sc, &tc, &rc_, NULL, err, sizeof err)) != BW_OK) {
    prepared_free(&pr), bw_traj_free(&tc);
    return fail(st, err);
  }
  if (cst != BW_OK) {
    double tend = tc.n > 0 ? tc.t[tc.n - 1] : 0.0;
    fprintf(stderr,
            "burrow compare: %s at t = %g s: the 3D run's files up to there are in %s; "
            "compare.json and the reduced run need the whole 3D run and were not written\n",
            cst == BW_EINTERRUPTED ? "interrupted" : "the 3D run diverged", tend, sub);
    prepared_free(&pr), bw_traj_free(&tc);
    return bw_cli_exit_code(cst);
  }
  /* the reduced model's steering angle: the scenario's, or fitted to the 3D path */
  double phi0 = s.steering.phi0_deg;
  if (fit) {
    double sum = 0;
    int n = 0;
    for (int i = 0; i < rc_.nseg; ++i)
      if (isfinite(rc_.seg[i].phi0_deg)) sum += rc_.seg[i].phi0_deg, ++n;
    if (n == 0) {
      prepared_free(&pr), bw_traj_free(&tc);
      return fail(BW_EINPUT, "compare --fit-phi0: the 3D path has no fitted segment");
    }
    phi0 = sum / n;
    sr.steering.phi0_deg = phi0;
  }
  /* or, with --fit, the plain needle's curvature and speed fitted to the whole
   * 3D path (from the scenario's curvature and the 3D path's mean speed along
   * itself), and under rft the tabulated model's scale and speed (from 1);
   * the reduced run uses the scenario's reduced.kinematics with its fit */
  const double px = bw_spec_path_point_x(&s);
  bw_needle_fit nf, tf;
  int have_tab = 0;
  if (fit3d) {
    bw_spec_reduced *x = malloc(sizeof *x);
    bw_spec sn = sr;
    if (sn.reduced.kinematics == BW_KIN_TABLE) sn.reduced.kinematics = BW_KIN_NEEDLE;
    st = x ? bw_spec_reduced_def(&sn, x, err, sizeof err) : bw_errorf(BW_ENOMEM, err, sizeof err, "out of memory");
    double tend = tc.n > 0 ? tc.t[tc.n - 1] : 0;
    double v0 = tend > 0 ? copysign(rc_.path_length_m / tend, rc_.net_displacement_m) : 0;
    if (st == BW_OK) st = bw_needle_fit_path(&x->def, &tc, px, x->def.needle.curvature_per_m, v0, &nf, err, sizeof err);
    if (st == BW_OK && s.medium.law == BW_LAW_RFT) {
      sn.reduced.kinematics = BW_KIN_TABLE;
      sn.reduced.table_scale = 1.0;
      bw_spec_reduced_release(x); /* the pose model's cells, when the scenario has them */
      st = bw_spec_reduced_def(&sn, x, err, sizeof err);
      if (st == BW_OK) st = bw_needle_fit_path(&x->def, &tc, px, 1.0, v0, &tf, err, sizeof err);
      have_tab = st == BW_OK;
    }
    if (x) bw_spec_reduced_release(x);
    free(x);
    if (st != BW_OK) {
      prepared_free(&pr), bw_traj_free(&tc);
      return fail(st, err);
    }
    /* the reduced run (and its resolved scenario) with the fitted values */
    if (sr.reduced.kinematics == BW_KIN_TABLE) {
      sr.reduced.table_scale = tf.table_scale;
      sr.reduced.speed_m_s = tf.speed_m_s;
    } else {
      phi0 = atan(nf.curvature_per_m * s.robot.constraint_length_m) / BW_DEG;
      sr.steering.phi0_deg = phi0;
      sr.reduced.speed_m_s = nf.speed_m_s;
    }
  }
  bw_path_join(sub, sizeof sub, dir, "reduced");
  st = bw_mkdirs(sub, err, sizeof err);
  if (st == BW_OK && (fit || fit3d)) { /* the reduced model with the fitted steering */
    prepared_free(&pr);
    st = prepare_model(&sr, o, &pr, err, sizeof err);
  }
  cJSON *rextra = NULL;
  if (st == BW_OK) st = run_model(&sr, &pr, sub, o, &tr, &rr, &rextra, err, sizeof err);
  else prepared_free(&pr);
  cJSON_Delete(rextra);
  if (st == BW_EINTERRUPTED || st == BW_EDIVERGED) {
    /* the reduced run's part is kept too; no comparison of a partial path */
    const bw_status rst = st;
    bw_cli_graceful = 0;
    bw_run_print_warnings("reduced model", &rr);
    st = bw_run_write(sub, &sr, &tr, &rr, NULL, err, sizeof err);
    if (st == BW_OK) {
      fprintf(stderr,
              "burrow compare: %s: the 3D run is complete in %s/cosim, the reduced run's "
              "part in %s; compare.json needs both whole and was not written\n",
              rst == BW_EINTERRUPTED ? "interrupted during the reduced run"
                                     : "the reduced model diverged",
              dir, sub);
      st = rst;
      snprintf(err, sizeof err, "%s", rst == BW_EINTERRUPTED ? "interrupted" : "diverged");
    }
    bw_traj_free(&tc), bw_traj_free(&tr);
    return st == rst ? bw_cli_exit_code(st) : fail(st, err);
  }
  bw_cli_graceful = 0; /* both runs done: a signal while writing ends at once */
  if (st == BW_OK) bw_run_print_warnings("reduced model", &rr);
  if (st == BW_OK) bw_run_print_notes("reduced model", &tr, &rr);
  if (st == BW_OK) st = bw_run_write(sub, &sr, &tr, &rr, NULL, err, sizeof err);
  bw_path_diff pd;
  double *ebuf = NULL;
  if (st == BW_OK) {
    ebuf = malloc(sizeof(double) * 2 * (size_t)(tc.n > 0 ? tc.n : 1));
    st = ebuf ? bw_path_compare(&tc, &tr, px, ebuf, ebuf + tc.n, &pd, err, sizeof err)
              : bw_errorf(BW_ENOMEM, err, sizeof err, "out of memory");
  }
  if (st != BW_OK) {
    free(ebuf);
    bw_traj_free(&tc), bw_traj_free(&tr);
    return fail(st, err);
  }
  const double *perr = ebuf, *herr = ebuf + tc.n;
  cJSON *root = cJSON_CreateObject();
  char name[256];
  bw_spec_name(&s, name, sizeof name);
  cJSON_AddStringToObject(root, "scenario", name);
  const int tab = sr.reduced.kinematics == BW_KIN_TABLE || sr.reduced.kinematics == BW_KIN_POSE;
  const double plen = pd.point_length_m; /* the compared point's path */
  /* ... and its length over the compared window (up to the shorter run's
   * end: a reduced path that breached first is compared that far only) */
  double plen_win = 0;
  for (int i = 1; i < pd.n && i < tc.n; ++i) {
    double a[3], b[3];
    bw_traj_point(&tc, i - 1, px, a);
    bw_traj_point(&tc, i, px, b);
    plen_win += bw_dist3(a, b);
  }
  /* the key's own value (as in reduced/summary.json's resolved scenario) */
  char kin[32];
  bw_spec_format_key(&sr, bw_key_find("reduced", "kinematics"), kin, sizeof kin);
  cJSON_AddStringToObject(root, "reduced_kinematics", kin);
  cJSON_AddStringToObject(root, "reduced_phi0_source",
                          tab     ? (sr.reduced.kinematics == BW_KIN_POSE ? "unused (reduced.kinematics = pose)"
                                                                : "unused (reduced.kinematics = table)")
                          : fit   ? "fitted to the cosim path (--fit-phi0)"
                          : fit3d ? "curvature and speed fitted to the whole cosim path (--fit)"
                                  : "scenario (steering.phi0_deg)");
  bw_json_num(root, "reduced_phi0_deg", phi0);
  if (tab) bw_json_num(root, "reduced_table_scale", sr.reduced.table_scale);
  cJSON *cp = cJSON_AddObjectToObject(root, "compared_point");
  cJSON_AddStringToObject(cp, "name", BW_PATH_POINT_NAME);
  bw_json_num(cp, "body_x_m", px);
  bw_json_num(cp, "cosim_path_length_m", plen);
  bw_json_num(cp, "cosim_path_length_compared_m", plen_win);
  cJSON_AddStringToObject(cp, "definition",
                          "the point robot.length_m ahead of the shell origin (rear face centre) on the "
                          "robot's axis, in both models; the position errors, the fit and the path plots "
                          "follow it");
  cJSON *m = cJSON_AddObjectToObject(root, "metrics");
  compare_metric(m, "net_displacement_m", rc_.net_displacement_m, rr.net_displacement_m);
  compare_metric(m, "mean_axial_speed_m_s", rc_.mean_axial_speed_m_s, rr.mean_axial_speed_m_s);
  compare_metric(m, "path_length_m", rc_.path_length_m, rr.path_length_m);
  compare_metric(m, "final_x_m", rc_.final_position_m[0], rr.final_position_m[0]);
  compare_metric(m, "final_y_m", rc_.final_position_m[1], rr.final_position_m[1]);
  compare_metric(m, "final_z_m", rc_.final_position_m[2], rr.final_position_m[2]);
  compare_metric(m, "final_yaw_deg", rc_.final_rpy_deg[2], rr.final_rpy_deg[2]);
  compare_metric(m, "depth_change_m", rc_.depth_change_m, rr.depth_change_m);
  int nseg = rc_.nseg < rr.nseg ? rc_.nseg : rr.nseg;
  for (int i = 0; i < nseg; ++i) {
    char key[64];
    snprintf(key, sizeof key, "segment_%d_radius_m", i + 1);
    compare_metric(m, key, rc_.seg[i].radius_m, rr.seg[i].radius_m);
  }
  compare_errors_json(root, &tc, &pd, perr, herr, plen_win);
  if (rr.stopped) cJSON_AddStringToObject(root, "reduced_stop_message", rr.stop_msg);
  if (rc_.stopped) cJSON_AddStringToObject(root, "cosim_stop_message", rc_.stop_msg);
  if (fit3d) {
    cJSON *f = cJSON_AddObjectToObject(root, "fit");
    cJSON_AddStringToObject(f, "method",
                            "nonlinear least squares over every sample of the 3D path, sum |p_reduced(t) - "
                            "p_cosim(t)|^2 at the compared point (GSL multifit_nlinear, trust region, "
                            "finite-difference Jacobian), bounded: curvature in [0, 1 / robot length] "
                            "(table scale in [0, 10]), speed between 0 and twice the start (its sign); "
                            "at_bound: the result lies on a bound");
    cJSON_AddNumberToObject(f, "samples", tc.n);
    /* the fit the reduced run applied: the needle's also for the bicycle (its
     * curvature as phi0 = atan(kappa L); the reduced run propagates the needle) */
    cJSON_AddStringToObject(f, "used_by_the_reduced_run", tab ? "table" : "needle");
    for (int k = 0; k < 1 + have_tab; ++k) {
      const bw_needle_fit *g = k ? &tf : &nf;
      cJSON *o = cJSON_AddObjectToObject(f, k ? "table" : "needle");
      if (k) {
        bw_json_num(o, "table_scale", g->table_scale);
        bw_json_num(o, "start_table_scale", g->table_scale0);
      } else {
        bw_json_num(o, "curvature_per_m", g->curvature_per_m);
        bw_json_num(o, "phi0_deg", atan(g->curvature_per_m * s.robot.constraint_length_m) / BW_DEG);
        bw_json_num(o, "start_curvature_per_m", g->curvature0_per_m);
      }
      bw_json_num(o, "speed_m_s", g->speed_m_s);
      bw_json_num(o, "start_speed_m_s", g->speed0_m_s);
      bw_json_num(o, "residual_rms_before_m", g->rms0_m);
      bw_json_num(o, "residual_rms_m", g->rms_m);
      bw_json_num(o, "residual_max_m", g->max_m);
      bw_json_num(o, "residual_max_over_cosim_path_length",
                  plen > 0 ? g->max_m / plen : NAN);
      bw_json_num(o, "bound_max", g->k_max);
      bw_json_num(o, "speed_bound_m_s", g->v_max_m_s);
      cJSON_AddBoolToObject(o, "at_bound", g->at_bound);
      cJSON_AddNumberToObject(o, "iterations", g->iterations);
      cJSON_AddBoolToObject(o, "converged", g->converged);
    }
  }
  bw_path_join(path, sizeof path, dir, "compare.json");
  st = bw_json_write(root, path, err, sizeof err);
  cJSON_Delete(root);
  bw_path_join(path, sizeof path, dir, "compare_error.csv");
  if (st == BW_OK) st = write_compare_errors(path, &tc, pd.n, perr, herr, err, sizeof err);
  if (st == BW_OK && s.output.plots) st = bw_run_plot_paths(dir, "compare", &s, &tc, &tr, 1, err, sizeof err);
  if (st == BW_OK && s.output.plots) {
    double *emm = malloc(sizeof(double) * (size_t)(pd.n > 0 ? pd.n : 1));
    if (!emm) st = bw_errorf(BW_ENOMEM, err, sizeof err, "out of memory");
    for (int i = 0; emm && i < pd.n; ++i) emm[i] = 1e3 * perr[i];
    char title[300];
    snprintf(title, sizeof title, "%s: distance between the two paths at equal times", name);
    bw_series se[2] = {{tc.t, emm, pd.n, "position error (mm)", 9, 0},
                       {tc.t, herr, pd.n, "heading error (deg)", 1, 2}};
    bw_plot_def d = {title, "t (s)", "position error (mm), heading error (deg)", 0, 0, 0, 0};
    bw_path_join(path, sizeof path, dir, "compare_error.png");
    if (emm) st = bw_plot_lines(path, &d, se, 2, err, sizeof err);
    free(emm);
  }
  if (st == BW_OK && !o->quiet) {
    const char *src = fit ? "fitted" : fit3d ? "fitted with the speed" : "scenario";
    if (tab) /* the tabulated model has no phi0 */
      printf("%s: cosim vs reduced (reduced table scale = %.4g, %s)\n", name, sr.reduced.table_scale, src);
    else
      printf("%s: cosim vs reduced (reduced phi0 = %.4g deg, %s)\n", name, phi0, src);
    if (fit3d)
      printf("  fit, needle: curvature %.6g 1/m, speed %.6g mm/s; residual RMS %.4g mm (%.4g mm before), max %.4g mm\n",
             nf.curvature_per_m, 1e3 * nf.speed_m_s, 1e3 * nf.rms_m, 1e3 * nf.rms0_m, 1e3 * nf.max_m);
    if (have_tab)
      printf("  fit, table: scale %.6g, speed %.6g mm/s; residual RMS %.4g mm (%.4g mm before), max %.4g mm\n",
             tf.table_scale, 1e3 * tf.speed_m_s, 1e3 * tf.rms_m, 1e3 * tf.rms0_m, 1e3 * tf.max_m);
    printf("  net displacement %.6g vs %.6g mm; mean axial speed %.6g vs %.6g mm/s\n",
           1e3 * rc_.net_displacement_m, 1e3 * rr.net_displacement_m, 1e3 * rc_.mean_axial_speed_m_s,
           1e3 * rr.mean_axial_speed_m_s);
    printf("  position error max %.4g mm (at %.4g s), final %.4g mm; heading error max %.4g deg, final %.4g deg\n",
           1e3 * pd.max_m, pd.max_t_s, 1e3 * pd.final_m, pd.heading_max_deg, pd.heading_final_deg);
    printf("  at equal distance along the paths: max %.4g mm, RMS %.4g mm\n", 1e3 * pd.dist_max_m,
           1e3 * pd.dist_rms_m);
    for (int i = 0; i < nseg; ++i)
      printf("  segment %d radius %.4g vs %.4g m\n", i + 1, rc_.seg[i].radius_m, rr.seg[i].radius_m);
    printf("results: %s/{compare.json, compare_error.csv, compare_{top,side,front,3d,error}.png, cosim/, reduced/}\n", dir);
  }
  free(ebuf);
  bw_traj_free(&tc), bw_traj_free(&tr);
  if (st != BW_OK) return fail(st, err);
  return 0;
}

/* ---- burrow steer ---- */

int bw_cmd_steer(const bw_cli_command *cmd, const bw_cli_opts *o) {
  (void)cmd;
  bw_spec s;
  int rc = bw_cli_load_spec(o, &s);
  if (rc) return rc;
  char err[2048], dir[1024], path[1200];
  double step = 15.0;
  const char *v = bw_cli_named(o, "step-deg");
  if (v) {
    char *end;
    step = strtod(v, &end);
    if (end == v || *end || !(step >= 1.0 && step <= 180.0)) {
      fprintf(stderr, "burrow steer: --step-deg %s: expected a number of degrees in [1, 180]\n", v);
      return 2;
    }
  }
  if (s.medium.law != BW_LAW_RFT)
    return fail(bw_spec_key_error(&s, "medium", "law", err, sizeof err,
                                  "burrow steer needs rft (the paper law does not steer)"),
                err);
  int n = (int)floor(360.0 / step - 1e-9) + 1;
  double *buf = malloc(sizeof(double) * (size_t)(12 * n + 4 * 181));
  if (!buf) return fail(BW_ENOMEM, "out of memory");
  double *psi = buf, *R = psi + n; /* R: n x 10 (r fwd 4, res fwd, r back 4, res back) */
  double *ty = R + 10 * n, *tz = ty + n, *cy = tz + n, *cz = cy + 181;
  bw_status st = BW_OK;
  for (int i = 0; i < n && st == BW_OK; ++i) {
    psi[i] = i * step;
    bw_spec si = s;
    char a[64];
    snprintf(a, sizeof a, "steering.roll_deg=%.17g", psi[i]);
    st = bw_scenario_set(&si, a, err, sizeof err);
    snprintf(a, sizeof a, "steering.schedule=");
    if (st == BW_OK) st = bw_scenario_set(&si, a, err, sizeof err);
    bw_cosim *c = NULL;
    if (st == BW_OK) st = bw_spec_cosim_create_pose(&si, &c, err, sizeof err);
    for (int d = 0; d < 2 && st == BW_OK; ++d)
      st = bw_cosim_steer_now(c, d, &R[10 * i + 5 * d], &R[10 * i + 5 * d + 4], err, sizeof err);
    bw_cosim_free(c);
    /* the nose turns toward k3 e2 - k2 e3 */
    ty[i] = R[10 * i + 3];
    tz[i] = -R[10 * i + 2];
  }
  if (st != BW_OK) {
    free(buf);
    return fail(st, err);
  }
  /* the folder once every angle's co-simulation took the input */
  if ((rc = bw_cli_out_dir(o, &s, dir, sizeof dir))) {
    free(buf);
    return rc;
  }
  double kappa = tan(s.steering.phi0_deg * BW_DEG) / s.robot.constraint_length_m;
  bw_path_join(path, sizeof path, dir, "steer.csv");
  bw_outfile f;
  if ((st = bw_outfile_open(&f, path, err, sizeof err)) == BW_OK) {
    fputs("psi_deg,s2_fwd,s3_fwd,k2_fwd_1_m,k3_fwd_1_m,residual_fwd_n,s2_back,s3_back,"
          "k2_back_1_m,k3_back_1_m,residual_back_n\n", f.fp);
    for (int i = 0; i < n; ++i) {
      fprintf(f.fp, "%.17g", psi[i]);
      for (int k = 0; k < 10; ++k) fprintf(f.fp, ",%.9g", R[10 * i + k]);
      fputc('\n', f.fp);
    }
    st = bw_outfile_commit(&f, err, sizeof err);
  }
  if (st == BW_OK && s.output.plots) {
    /* close the locus and draw the needle model's circle */
    double *ly = malloc(sizeof(double) * (size_t)(2 * (n + 1)));
    if (!ly) st = bw_errorf(BW_ENOMEM, err, sizeof err, "out of memory");
    else {
      double *lz = ly + n + 1;
      for (int i = 0; i <= n; ++i) ly[i] = ty[i % n], lz[i] = tz[i % n];
      for (int j = 0; j <= 180; ++j) {
        double a = 2.0 * BW_PI * j / 180.0;
        cy[j] = kappa * cos(a), cz[j] = kappa * sin(a);
      }
      char title[256], name[128];
      bw_spec_name(&s, name, sizeof name);
      char wname[32];
      bw_spec_format_key(&s, bw_key_find("cosim", "weight"), wname, sizeof wname);
      snprintf(title, sizeof title, "%s: turn vector over psi (%s), step %g deg", name, wname, step);
      bw_series sr[3] = {{ly, lz, n + 1, "co-simulation balance (forward)", 1, 0},
                         {ty, tz, n, NULL, 1, 1},
                         {cy, cz, 181, "needle model: kappa (cos psi, sin psi)", 9, 2}};
      bw_plot_def pd = {title, "toward e2 (1/m)", "toward e3, up (1/m)", 1, 700, 700, 0};
      bw_path_join(path, sizeof path, dir, "steer_polar.png");
      st = bw_plot_lines(path, &pd, sr, 3, err, sizeof err);
      free(ly);
    }
  }
  if (st == BW_OK && !o->quiet) {
    printf("psi_deg  k2_fwd  k3_fwd  (1/m; the nose turns toward k3 e2 - k2 e3)\n");
    for (int i = 0; i < n; ++i)
      printf("%7.1f %8.4f %8.4f\n", psi[i], R[10 * i + 2], R[10 * i + 3]);
    /* on an even grid over a turn: the mean <k>, what constant spin turns at
     * (docs/cosim.md, the spinning tip) */
    if (fabs(n * step - 360.0) < 1e-9) {
      double m2 = 0.0, m3 = 0.0;
      for (int i = 0; i < n; ++i) m2 += R[10 * i + 2] / n, m3 += R[10 * i + 3] / n;
      printf("   mean %8.4f %8.4f  (<k> over a turn: constant spin's turn vector)\n", m2, m3);
    }
    printf("results: %s/{steer.csv%s}\n", dir, s.output.plots ? ", steer_polar.png" : "");
  }
  free(buf);
  return st == BW_OK ? 0 : fail(st, err);
}
