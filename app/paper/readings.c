/* app/paper/readings.c — the readings factorial (readings.h). The runs are
 * independent; each result goes to its index, so the output does not depend on
 * the thread count. */
#define _POSIX_C_SOURCE 200809L
#include "readings.h"

#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>

#include "spec_defs.h"

bw_readings_plan bw_readings_plan_default(void) {
  bw_readings_plan p;
  p.depth_lo_m = 0.010;
  p.depth_hi_m = 0.065;
  p.ndepth = 12;
  p.map_f_lo_hz = 2.0;
  p.map_f_hi_hz = 20.0;
  p.map_nf = 10;
  p.map_a_lo_n = 0.5;
  p.map_a_hi_n = 5.0;
  p.map_na = 10;
  p.scan_a_lo_n = 0.2;
  p.scan_a_hi_n = 5.0;
  p.scan_n = 25;
  p.tol_m_s = 2e-4;
  p.threads = 0;
  return p;
}

const char *bw_claim_name(int c) {
  return c == BW_CLAIM_FIG5 ? "fig5" : c == BW_CLAIM_FIG67 ? "fig6_7" : "fig10";
}

const char *bw_claim_metric(int c) {
  return c == BW_CLAIM_FIG5    ? "mean_velocity_m_s"
         : c == BW_CLAIM_FIG67 ? "reversal_frequency_hz"
                               : "no_motion_amplitude_n";
}

/* i-th of n points from lo to hi (n = 1: lo) */
static double grid(double lo, double hi, int n, int i) {
  return n > 1 ? lo + (hi - lo) * (double)i / (double)(n - 1) : lo;
}

/* the reading of index r: stop side, inner friction, masses, sign (sign fastest) */
static void reading_of(int r, bw_reading_row *row) {
  row->stop_side = (r >> 3) & 1;
  row->inner_friction = ((r >> 2) & 1) ? 0.0 : bw_thrust_default().inner_friction;
  row->masses = (r >> 1) & 1;
  row->eq7_sign = r & 1;
}

/* the thrust def of one row: the base scenario with the reading's keys set
 * exactly as `burrow thrust --set ...` would */
static bw_status row_def(const bw_spec *base, const bw_reading_row *row, bw_spec *s,
                         bw_thrust_def *d, char *err, size_t errlen) {
  *s = *base;
  char a[6][128];
  snprintf(a[0], sizeof a[0], "robot.stop_side=%s", bw_thrust_stop_side_name(row->stop_side));
  snprintf(a[1], sizeof a[1], "robot.inner_friction=%.17g", row->inner_friction);
  /* (%.17g: the def is the one `burrow thrust --set` gives for readings.csv's numbers,
     which read back as the same doubles) */
  snprintf(a[2], sizeof a[2], "robot.masses=%s", bw_thrust_masses_name(row->masses));
  snprintf(a[3], sizeof a[3], "actuator.eq7_sign=%s", bw_thrust_eq7_sign_name(row->eq7_sign));
  snprintf(a[4], sizeof a[4], "reduced.drag_fwd_n=%.17g", row->drag_n);
  snprintf(a[5], sizeof a[5], "reduced.drag_back_n=%.17g", row->drag_n);
  for (int k = 0; k < 6; ++k) {
    bw_status st = bw_scenario_set(s, a[k], err, errlen);
    if (st != BW_OK) return st;
  }
  bw_status st = bw_scenario_set(s, "actuator.volts=0", err, errlen);
  if (st != BW_OK) return st;
  return bw_spec_thrust_def(s, d, NULL, err, errlen);
}

/* mean velocity at (f, F), NaN when the run diverges or stops */
static double velocity(bw_thrust_def d, const bw_spec *s, double f, double F, int *failed) {
  d.freq_hz = f;
  d.fmax_n = F;
  bw_thrust_run_opts o = bw_thrust_run_default();
  o.cycles = s->sim.cycles;
  o.skip_cycles = s->sim.skip_cycles;
  bw_thrust_summary r;
  if (bw_thrust_run(&d, &o, &r, NULL, 0) != BW_OK) {
    ++*failed;
    return NAN;
  }
  return r.mean_velocity_m_s;
}

static void run_row(const bw_thrust_def *d, const bw_spec *s, const bw_readings_plan *p,
                    bw_reading_row *row) {
  const double tol = p->tol_m_s;
  row->failed = 0;
  /* fig. 5 */
  const double v5 = velocity(*d, s, 10.0, 2.0, &row->failed);
  row->value[BW_CLAIM_FIG5] = v5;
  row->reproduced[BW_CLAIM_FIG5] = v5 > tol;
  /* figs. 6/7: the lowest map frequency with forward and reversed amplitudes */
  row->value[BW_CLAIM_FIG67] = NAN;
  for (int i = 0; i < p->map_nf && isnan(row->value[BW_CLAIM_FIG67]); ++i) {
    const double f = grid(p->map_f_lo_hz, p->map_f_hi_hz, p->map_nf, i);
    int fwd = 0, rev = 0;
    for (int j = 0; j < p->map_na && !(fwd && rev); ++j) {
      const double v = velocity(*d, s, f, grid(p->map_a_lo_n, p->map_a_hi_n, p->map_na, j),
                                &row->failed);
      fwd |= v > tol;
      rev |= v < -tol;
    }
    if (fwd && rev) row->value[BW_CLAIM_FIG67] = f;
  }
  row->reproduced[BW_CLAIM_FIG67] = !isnan(row->value[BW_CLAIM_FIG67]);
  /* fig. 10: reversed below, none at, forward above one amplitude; the lowest
     such amplitude is the first no-motion point after the first reversed one,
     once a forward point follows it */
  const int n = p->scan_n;
  row->value[BW_CLAIM_FIG10] = NAN;
  int rev = 0, zero = -1;
  for (int j = 0; j < n; ++j) {
    const double v = velocity(*d, s, 5.56, grid(p->scan_a_lo_n, p->scan_a_hi_n, n, j), &row->failed);
    if (zero >= 0 && v > tol) {
      row->value[BW_CLAIM_FIG10] = grid(p->scan_a_lo_n, p->scan_a_hi_n, n, zero);
      break;
    }
    if (rev && zero < 0 && fabs(v) <= tol) zero = j;
    rev |= v < -tol;
  }
  row->reproduced[BW_CLAIM_FIG10] = !isnan(row->value[BW_CLAIM_FIG10]);
}

bw_status bw_readings_run(const bw_spec *base, const bw_readings_plan *p, bw_reading_row **rows,
                          int *nrows, char *err, size_t errlen) {
  *rows = NULL;
  *nrows = 0;
  if (p->ndepth < 1 || p->map_nf < 1 || p->map_na < 1 || p->scan_n < 3 ||
      !(p->depth_lo_m > 0 && p->depth_hi_m >= p->depth_lo_m) || !(p->tol_m_s >= 0))
    return bw_errorf(BW_EINPUT, err, errlen,
                     "readings: bad plan (depths %g..%g m x %d, map %d x %d, scan %d: need "
                     "depths > 0, counts >= 1, a scan of 3 or more amplitudes)",
                     p->depth_lo_m, p->depth_hi_m, p->ndepth, p->map_nf, p->map_na, p->scan_n);
  for (int k = 0; k < 2; ++k) {
    const char *name = k ? "inner_mass_kg" : "shell_mass_kg";
    if (base->set[bw_key_find("robot", name)])
      return bw_spec_key_error(base, "robot", name, err, errlen,
                               "the readings choose the masses (robot.masses): leave it unset");
  }
  const int n = BW_NREADING * p->ndepth;
  bw_reading_row *out = calloc((size_t)n, sizeof *out);
  bw_thrust_def *defs = calloc((size_t)n, sizeof *defs);
  bw_spec *s = malloc(sizeof *s);
  if (!out || !defs || !s) {
    free(out), free(defs), free(s);
    return bw_errorf(BW_ENOMEM, err, errlen, "readings: out of memory");
  }
  /* every def first, in order: bad input stops before any run */
  for (int i = 0; i < n; ++i) {
    bw_reading_row *row = &out[i];
    reading_of(i / p->ndepth, row);
    row->depth_m = grid(p->depth_lo_m, p->depth_hi_m, p->ndepth, i % p->ndepth);
    row->drag_n = bw_thrust_cylinder_drag(base->medium.friction, base->medium.gamma,
                                          base->medium.density_kg_m3, base->medium.gravity_m_s2,
                                          row->depth_m, base->robot.radius_m, base->robot.length_m);
    bw_status st = row_def(base, row, s, &defs[i], err, errlen);
    if (st != BW_OK) {
      free(out), free(defs), free(s);
      return st;
    }
  }
  const int cycles = base->sim.cycles, skip = base->sim.skip_cycles;
  bw_spec_default(s);
  s->sim.cycles = cycles;
  s->sim.skip_cycles = skip;
  const int nth = p->threads > 0 ? p->threads : omp_get_num_procs();
#pragma omp parallel for schedule(dynamic, 1) num_threads(nth)
  for (int i = 0; i < n; ++i) run_row(&defs[i], s, p, &out[i]);
  free(defs);
  free(s);
  *rows = out;
  *nrows = n;
  return BW_OK;
}

/* the shortest decimal that reads back as v exactly */
static const char *exact(char *buf, size_t len, double v) {
  for (int prec = 15; prec <= 17; ++prec) {
    snprintf(buf, len, "%.*g", prec, v);
    if (strtod(buf, NULL) == v) break;
  }
  return buf;
}

bw_status bw_readings_write_csv(const char *path, const bw_reading_row *rows, int n, char *err,
                                size_t errlen) {
  bw_outfile f;
  bw_status st = bw_outfile_open(&f, path, err, errlen);
  if (st != BW_OK) return st;
  fprintf(f.fp, "stop_side,inner_friction,masses,solenoid,drag_n,claim,metric,value,reproduced\n");
  for (int i = 0; i < n; ++i) {
    const bw_reading_row *r = &rows[i];
    for (int c = 0; c < BW_NCLAIM; ++c) {
      char val[40] = "", fr[40], dn[40];
      if (!isnan(r->value[c])) exact(val, sizeof val, r->value[c]);
      fprintf(f.fp, "%s,%s,%s,%s,%s,%s,%s,%s,%s\n", bw_thrust_stop_side_name(r->stop_side),
              exact(fr, sizeof fr, r->inner_friction), bw_thrust_masses_name(r->masses),
              bw_thrust_eq7_sign_name(r->eq7_sign), exact(dn, sizeof dn, r->drag_n),
              bw_claim_name(c), bw_claim_metric(c), val, r->reproduced[c] ? "yes" : "no");
    }
  }
  return bw_outfile_commit(&f, err, errlen);
}

/* the depths (mm) at which claim c holds in a reading's rows, as ranges */
static void depth_ranges(char *buf, size_t len, const bw_reading_row *r, int nd, int c) {
  size_t k = 0;
  buf[0] = '\0';
  int any = 0, all = 1;
  for (int j = 0; j < nd; ++j) {
    if (!r[j].reproduced[c]) {
      all = 0;
      continue;
    }
    if (j > 0 && r[j - 1].reproduced[c]) {
      if (j + 1 < nd && r[j + 1].reproduced[c]) continue;
      k += (size_t)snprintf(buf + k, k < len ? len - k : 0, "-%.0f", 1e3 * r[j].depth_m);
      continue;
    }
    k += (size_t)snprintf(buf + k, k < len ? len - k : 0, "%s%.0f", any ? ", " : "",
                          1e3 * r[j].depth_m);
    any = 1;
  }
  if (!any)
    snprintf(buf, len, "none");
  else if (all && nd > 1)
    snprintf(buf, len, "all");
  else if (k < len)
    snprintf(buf + k, len - k, " mm");
}

void bw_readings_table_md(FILE *fp, const bw_reading_row *rows, int n, const bw_readings_plan *p) {
  const int nd = p->ndepth;
  fprintf(fp,
          "| stop_side | inner_friction | masses | solenoid | fig. 5 forward | figs. 6/7 reversal "
          "by amplitude | fig. 10 reversed, none, forward | all three at one depth |\n"
          "|---|---|---|---|---|---|---|---|\n");
  for (int r = 0; r * nd < n; ++r) {
    const bw_reading_row *g = &rows[r * nd];
    char c[BW_NCLAIM][160];
    for (int k = 0; k < BW_NCLAIM; ++k) depth_ranges(c[k], sizeof c[k], g, nd, k);
    int all = 0;
    for (int j = 0; j < nd; ++j)
      all += g[j].reproduced[0] && g[j].reproduced[1] && g[j].reproduced[2];
    fprintf(fp, "| %s | %g | %s | %s | %s | %s | %s | %s |\n",
            bw_thrust_stop_side_name(g->stop_side), g->inner_friction,
            bw_thrust_masses_name(g->masses), bw_thrust_eq7_sign_name(g->eq7_sign), c[0], c[1],
            c[2], all ? "yes" : "no");
  }
}
