/* app/cli/dem_plates_cmd.c — burrow dem-plates: RFT coefficients measured in
 * the DEM bed by Li et al.'s method. One burrow dem case per plate (attack
 * angle beta, intrusion angle gamma, depth) over a grid of (-90, 90]^2; the
 * steady force over the window gives alpha_x, alpha_z per unit depth
 * (bw_dem_plate_alpha), written as a coefficient table (media.h) that
 * medium.rft_coefficients reads, with Li's Fourier form fitted to it. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli.h"
#include "commands_internal.h"
#include "dem.h"
#include "dem_internal.h"
#include "output.h"

static int fail(bw_status st, const char *err) {
  fprintf(stderr, "burrow dem-plates: %s\n", err);
  return st == BW_EINPUT ? 2 : st == BW_EINTERRUPTED ? 130 : 3;
}

/* per attack angle of the table: Li's alpha over gamma (line), the form fitted
 * to the table (dashed) and the rows (points), one panel per component, into
 * DIR/plates_alpha_x.png and plates_alpha_z.png */
enum { PLOT_BETAS = 12, PLOT_N = 181 };
static bw_status plot_alpha(const bw_rft_table *t, const bw_rft_coeffs *c, const char *dir, char *err,
                            size_t errlen) {
  double betas[PLOT_BETAS];
  int nb = 0;
  for (int i = 0; i < t->n; ++i) {
    int seen = 0;
    for (int b = 0; b < nb; ++b) seen |= fabs(betas[b] - t->beta_rad[i]) < 1e-9;
    if (!seen && nb < PLOT_BETAS) betas[nb++] = t->beta_rad[i];
  }
  static const int colors[PLOT_BETAS] = {1, 9, 3, 15, 8, 10, 11, 12, 13, 14, 4, 6};
  static double g[PLOT_N], law[2][PLOT_BETAS][2][PLOT_N];
  double *px = malloc(sizeof(double) * 2 * (size_t)t->n), *py = px ? px + t->n : NULL;
  if (!px) return bw_errorf(BW_ENOMEM, err, errlen, "out of memory");
  const bw_rft_coeffs li = bw_rft_coeffs_li2013();
  char labels[2][PLOT_BETAS][1][64];
  bw_status st = BW_OK;
  for (int comp = 0; comp < 2 && st == BW_OK; ++comp) {
    bw_series se[3 * PLOT_BETAS];
    int ns = 0, np = 0;
    for (int b = 0; b < nb; ++b) {
      for (int k = 0; k < PLOT_N; ++k) {
        g[k] = (-90.0 + k) * BW_DEG;
        law[comp][b][0][k] = comp ? bw_rft_coeffs_alpha_z(&li, betas[b], g[k])
                                  : bw_rft_coeffs_alpha_x(&li, betas[b], g[k]);
        law[comp][b][1][k] = comp ? bw_rft_coeffs_alpha_z(c, betas[b], g[k])
                                  : bw_rft_coeffs_alpha_x(c, betas[b], g[k]);
      }
      for (int k = 0; k < PLOT_N; ++k) g[k] /= BW_DEG;
      snprintf(labels[comp][b][0], 64, "beta %+.0f deg", betas[b] / BW_DEG);
      se[ns++] = (bw_series){g, law[comp][b][0], PLOT_N, labels[comp][b][0], colors[b], 0};
      se[ns++] = (bw_series){g, law[comp][b][1], PLOT_N, NULL, colors[b], 2};
      const int p0 = np;
      for (int i = 0; i < t->n; ++i)
        if (fabs(t->beta_rad[i] - betas[b]) < 1e-9)
          px[np] = t->gamma_rad[i] / BW_DEG, py[np++] = comp ? t->alpha_z[i] : t->alpha_x[i];
      se[ns++] = (bw_series){px + p0, py + p0, np - p0, NULL, colors[b], 3};
    }
    char path[1200];
    bw_path_join(path, sizeof path, dir, comp ? "plates_alpha_z.png" : "plates_alpha_x.png");
    bw_plot_def d = {comp ? "alpha_z: plates (circles), Li's form fitted to them (dashed), Li 2013 (solid)"
                          : "alpha_x: plates (circles), Li's form fitted to them (dashed), Li 2013 (solid)",
                     "intrusion angle gamma, deg (> 0 down)",
                     comp ? "alpha_z, N/cm^3 (zeta = 1)" : "alpha_x, N/cm^3 (zeta = 1)", 0, 0, 0, 0};
    st = bw_plot_lines(path, &d, se, ns, err, errlen);
  }
  free(px);
  return st;
}

/* the table's coefficients fitted and printed, each row beside Li's and the
 * fit, and the plots (plot_alpha) into dir (NULL: none) */
static int print_fit(const bw_rft_table *t, const char *what, const char *dir) {
  bw_rft_coeffs c;
  double rx, rz;
  char err[512];
  bw_status st = bw_rft_coeffs_fit(t, &c, &rx, &rz, err, sizeof err);
  if (st != BW_OK) return fail(st, err);
  const bw_rft_coeffs li = bw_rft_coeffs_li2013();
  printf("%s: %d plate rows (N/cm^3 at zeta = 1):\n", what, t->n);
  printf("  %6s %6s %7s | %8s %8s %8s %7s | %8s %8s %8s %7s\n", "beta", "gamma", "depth", "alpha_x",
         "Li", "fitted", "sd", "alpha_z", "Li", "fitted", "sd");
  for (int i = 0; i < t->n; ++i) {
    const double b = t->beta_rad[i], g = t->gamma_rad[i];
    printf("  %6.1f %6.1f %7.4f | %8.4f %8.4f %8.4f %7.4f | %8.4f %8.4f %8.4f %7.4f\n", b / BW_DEG,
           g / BW_DEG, t->depth_m[i], t->alpha_x[i], bw_rft_coeffs_alpha_x(&li, b, g),
           bw_rft_coeffs_alpha_x(&c, b, g), t->alpha_x_sd[i], t->alpha_z[i],
           bw_rft_coeffs_alpha_z(&li, b, g), bw_rft_coeffs_alpha_z(&c, b, g), t->alpha_z_sd[i]);
  }
  printf("Li et al.'s form fitted (Li 2013 beside):\n");
  printf("  alpha_z: a00 %8.4f (%6.3f)  a10 %8.4f (%6.3f)  b11 %8.4f (%6.3f)  b01 %8.4f (%6.3f)  "
         "bm11 %8.4f (%6.3f)   rms %.3g\n",
         c.a00, li.a00, c.a10, li.a10, c.b11, li.b11, c.b01, li.b01, c.bm11, li.bm11, rz);
  printf("  alpha_x: c11 %8.4f (%6.3f)  c01 %8.4f (%6.3f)  cm11 %8.4f (%6.3f)  d10 %8.4f (%6.3f)   "
         "rms %.3g\n",
         c.c11, li.c11, c.c01, li.c01, c.cm11, li.cm11, c.d10, li.d10, rx);
  if (dir) {
    char perr[512];
    st = bw_mkdirs(dir, perr, sizeof perr);
    if (st == BW_OK) st = plot_alpha(t, &c, dir, perr, sizeof perr);
    if (st != BW_OK) return fail(st, perr);
    printf("plots: %s/plates_alpha_x.png, %s/plates_alpha_z.png\n", dir, dir);
  }
  return 0;
}

/* "d1,d2,..." depths, m, > 0 */
static int parse_depths(const char *v, double *d, int cap, int *n) {
  *n = 0;
  const char *p = v;
  while (*p) {
    char *end;
    double x = strtod(p, &end);
    if (end == p || !(x > 0) || !isfinite(x) || *n == cap) return 0;
    d[(*n)++] = x;
    p = end;
    if (*p == ',') ++p;
    else if (*p) return 0;
  }
  return *n > 0;
}

/* the case's forces.txt into *se when it reaches the end of the drag: 1; 0
 * when there is none; -1 when it stops short or does not read (an
 * interrupted run: *se empty, *reached how far its last sample got) */
static int forces_whole(const char *path, const bw_dem_def *dd, const bw_dem_plan *plan,
                        bw_dem_series *se, double *reached) {
  struct stat sb;
  char err[256];
  *reached = 0.0;
  memset(se, 0, sizeof *se);
  if (stat(path, &sb) != 0 || sb.st_size == 0) return 0;
  if (bw_dem_read_forces(path, dd->dt_s, plan->speed_m_s, se, err, sizeof err) != BW_OK) return -1;
  if (bw_dem_series_reaches(se, dd->travel_m, path, err, sizeof err) == BW_OK) return 1;
  *reached = se->travel_m[se->n - 1];
  bw_dem_series_free(se);
  return -1;
}

int bw_cmd_dem_plates(const bw_cli_command *cmd, const bw_cli_opts *o) {
  (void)cmd;
  char err[2048];
  /* --fit FILE: refit a table written before (no LIGGGHTS needed) */
  const char *fit = bw_cli_named(o, "fit");
  if (fit) {
    bw_rft_table t;
    bw_status st = bw_rft_table_read(fit, &t, err, sizeof err);
    if (st != BW_OK) return fail(st == BW_EIO ? BW_EINPUT : st, err);
    /* the plots beside the table, or into --out */
    char tdir[1024];
    snprintf(tdir, sizeof tdir, "%s", fit);
    char *slash = strrchr(tdir, '/');
    if (slash) *slash = '\0';
    else snprintf(tdir, sizeof tdir, ".");
    int rc = print_fit(&t, fit, o->out ? o->out : tdir);
    bw_rft_table_free(&t);
    return rc;
  }
  bw_spec s;
  int rc = bw_cli_load_spec(o, &s);
  if (rc) return rc;
  double step_deg = 15.0, depth[8] = {0.06, 0.09};
  int ndepth = 2;
  const char *v = bw_cli_named(o, "step-deg");
  if (v) {
    char *end;
    step_deg = strtod(v, &end);
    if (end == v || *end || !(step_deg >= 5.0 && step_deg <= 90.0) ||
        fabs(90.0 / step_deg - floor(90.0 / step_deg + 0.5)) > 1e-9) {
      fprintf(stderr, "burrow dem-plates: --step-deg %s: expected a divisor of 90 in [5, 90]\n", v);
      return 2;
    }
  }
  if ((v = bw_cli_named(o, "depths")) && !parse_depths(v, depth, 8, &ndepth)) {
    fprintf(stderr, "burrow dem-plates: --depths %s: expected up to 8 depths > 0, m, comma separated\n",
            v);
    return 2;
  }
  int ranks = 1;
  if ((v = bw_cli_named(o, "ranks"))) {
    char *end;
    long n = strtol(v, &end, 10);
    if (end == v || *end || n < 1 || n > 4096) {
      fprintf(stderr, "burrow dem-plates: --ranks %s: expected an integer in [1, 4096]\n", v);
      return 2;
    }
    ranks = (int)n;
  }
  const int deck_only = bw_cli_switch(cmd, o, "deck-only");
  char exe[1024];
  if (!deck_only && !bw_dem_liggghts(exe, sizeof exe)) {
    fprintf(stderr, "burrow dem-plates: LIGGGHTS is not installed (no liggghts on PATH): install it "
                    "with scripts/install-deps --dem, or write the decks only with --deck-only\n");
    return 2;
  }
  char dir[1024];
  snprintf(dir, sizeof dir, "%s", o->out ? o->out : "out/dem-plates");
  bw_dem_def dd;
  bw_cli_dem_def(&s, &dd);
  const bw_dem_plate_def pd = bw_dem_plate_default();
  const int nang = (int)lround(180.0 / step_deg); /* (-90, 90] */
  const int ncase = nang * nang * ndepth;
  /* each plate is at its depth at the steady window's centre; the grid's
   * shallowest depth keeps every plate a bead diameter below the surface
   * over its travel (refused here, before any folder is made) */
  const double at_travel = 0.5 * (dd.steady_from_m + dd.travel_m);
  const double rmax = fmax(dd.radius_m[0], fmax(dd.radius_m[1], dd.radius_m[2]));
  double need = 0.0, nb = 0.0, ng = 0.0;
  for (int i = 1; i <= nang; ++i)
    for (int j = 1; j <= nang; ++j) {
      const double bd = -90.0 + i * step_deg, gd = -90.0 + j * step_deg;
      const double m =
          bw_dem_plate_min_depth(&pd, bd * BW_DEG, gd * BW_DEG, dd.travel_m, at_travel, 2 * rmax);
      if (m > need) need = m, nb = bd, ng = gd;
    }
  for (int k = 0; k < ndepth; ++k)
    if (depth[k] < need) {
      fprintf(stderr,
              "burrow dem-plates: --depths: %g m: the %g x %g x %g m plate at beta %g, gamma %g deg, "
              "its centre at that depth after %g m of %g m of travel (the window's centre), comes "
              "within a bead diameter of the surface; expected depths >= %.4g m (or a shorter "
              "dem.travel_m)\n",
              depth[k], pd.length_m, pd.width_m, pd.thickness_m, nb, ng, at_travel, dd.travel_m, need);
      return 2;
    }
  bw_status st = bw_mkdirs(dir, err, sizeof err);
  if (st != BW_OK) return fail(st, err);
  if (!o->quiet)
    printf("dem-plates: %d cases (beta, gamma in (-90, 90] deg every %g deg, %d depths), plate %g x %g x "
           "%g m at %g m/s\n",
           ncase, step_deg, ndepth, pd.length_m, pd.width_m, pd.thickness_m, pd.speed_m_s);
  bw_rft_table t = {0};
  bw_dem_plan *plan = malloc(sizeof *plan);
  if (!plan) return fail(BW_ENOMEM, "out of memory");
  double beads = 0.0, steps = 0.0;
  int done = 0;
  bw_cli_graceful = 1;
  for (int k = 0; k < ndepth && st == BW_OK; ++k)
    for (int i = 1; i <= nang && st == BW_OK; ++i)
      for (int j = 1; j <= nang && st == BW_OK; ++j) {
        const double bd = -90.0 + i * step_deg, gd = -90.0 + j * step_deg;
        bw_mesh mesh;
        bw_dem_case c;
        char msg[1024] = "", cdir[1200], path[1300];
        st = bw_dem_plate_case(&pd, bd * BW_DEG, gd * BW_DEG, depth[k], at_travel,
                               s.medium.surface_z_m, &mesh, &c, err, sizeof err);
        if (st != BW_OK) break;
        st = bw_dem_plan_make(&dd, &c, plan, msg, sizeof msg);
        if (st != BW_OK) {
          bw_errorf(st, err, sizeof err, "beta %g, gamma %g deg, depth %g m: %s", bd, gd, depth[k], msg);
          bw_mesh_free(&mesh);
          break;
        }
        beads += plan->beads_est;
        steps += plan->beads_est * (double)(2 * plan->settle_steps + plan->drag_steps);
        snprintf(cdir, sizeof cdir, "%s/b%+03.0f_g%+03.0f_d%03.0fmm", dir, bd, gd, 1e3 * depth[k]);
        st = bw_mkdirs(cdir, err, sizeof err);
        if (st == BW_OK) st = bw_dem_write_deck(cdir, &dd, &c, plan, err, sizeof err);
        /* a case folder whose forces reach the end of the drag is taken as
         * run (delete it to rerun); one an interrupted run left is rerun */
        bw_path_join(path, sizeof path, cdir, "forces.txt");
        double reached = 0.0;
        bw_dem_series se = {0};
        const int got = st == BW_OK ? forces_whole(path, &dd, plan, &se, &reached) : 0;
        if (got < 0 && !deck_only && !o->quiet)
          printf("  beta %+4.0f gamma %+4.0f depth %.3g m: rerun (its forces.txt ends at %.4g of "
                 "%.4g m of travel or does not read: an interrupted run)\n",
                 bd, gd, depth[k], reached, dd.travel_m);
        if (st == BW_OK && !deck_only && got != 1) {
          double wall = 0.0;
          st = bw_dem_run(cdir, plan, ranks, o->progress, &bw_cli_stop, &wall, err, sizeof err);
          if (st == BW_OK && !o->quiet)
            printf("  beta %+4.0f gamma %+4.0f depth %.3g m: %.0f s\n", bd, gd, depth[k], wall);
          if (st == BW_OK) st = bw_dem_read_forces(path, dd.dt_s, plan->speed_m_s, &se, err, sizeof err);
          if (st == BW_OK && (st = bw_dem_series_reaches(&se, dd.travel_m, path, err, sizeof err)) != BW_OK)
            bw_dem_series_free(&se);
        }
        if (st == BW_OK && (!deck_only || got == 1)) {
          double fx, fz, sx, sz;
          int nx, nz;
          bw_dem_window_stats(&se, se.f, 0, dd.steady_from_m, dd.travel_m, &fx, &sx, &nx);
          bw_dem_window_stats(&se, se.f, 2, dd.steady_from_m, dd.travel_m, &fz, &sz, &nz);
          const double f[3] = {fx, 0.0, fz}, fsd[3] = {sx, 0.0, sz};
          double ax, az, axs, azs;
          bw_dem_plate_alpha(&pd, depth[k], f, &ax, &az);
          bw_dem_plate_alpha(&pd, depth[k], fsd, &axs, &azs);
          st = bw_rft_table_add(&t, bd * BW_DEG, gd * BW_DEG, depth[k], ax, az, fabs(axs),
                                fabs(azs), err, sizeof err);
          ++done;
          bw_dem_series_free(&se);
        }
        bw_mesh_free(&mesh);
      }
  free(plan);
  if (st != BW_OK) {
    bw_rft_table_free(&t);
    return fail(st, err);
  }
  if (!o->quiet)
    printf("dem-plates: ~%.0f beads per case on average, %.3g particle-steps in all (about %.1f h on "
           "one rank at the 2.4e-7 s per particle-step measured on this bed)\n",
           beads / ncase, steps, 2.4e-7 * steps / 3600.0);
  if (deck_only && done < ncase) {
    if (!o->quiet)
      printf("decks: %s/<case>/{deck.in, body.stl}: run each with liggghts -in deck.in in its folder, "
             "then burrow dem-plates again without --deck-only (cases with forces.txt are read, not "
             "rerun)\n",
             dir);
    bw_rft_table_free(&t);
    return 0;
  }
  char path[1200], what[512];
  bw_path_join(path, sizeof path, dir, "plates.csv");
  snprintf(what, sizeof what,
           "burrow dem-plates: plate %g x %g x %g m at %g m/s, beads of radii %g/%g/%g m, walls and "
           "floor %g m from the plate, seed %d, window [%g, %g] m of travel, depth: the plate "
           "centre's at the window's centre; sd: over the window's samples",
           pd.length_m, pd.width_m, pd.thickness_m, pd.speed_m_s, dd.radius_m[0], dd.radius_m[1],
           dd.radius_m[2], dd.wall_clearance_m, dd.seed, dd.steady_from_m, dd.travel_m);
  st = bw_rft_table_write(path, &t, what, err, sizeof err);
  /* a grid too coarse for Li's form still gives its table: say so, exit 0 */
  bw_rft_coeffs c;
  char ferr[512];
  if (st == BW_OK && bw_rft_coeffs_fit(&t, &c, NULL, NULL, ferr, sizeof ferr) != BW_OK) {
    if (!o->quiet) printf("dem-plates: no fit of Li's form to this grid (%s); the table is written\n", ferr);
  } else if (st == BW_OK) {
    rc = print_fit(&t, path, dir);
  }
  bw_rft_table_free(&t);
  if (st != BW_OK) return fail(st, err);
  if (!o->quiet) printf("results: %s (medium.rft_coefficients = %s)\n", path, path);
  return rc;
}
