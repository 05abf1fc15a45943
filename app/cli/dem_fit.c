/* app/cli/dem_fit.c — burrow dem-fit: the medium laws calibrated against a
 * set of DEM cases (GSL nonlinear least squares), the report docs/dem.md with
 * its plots, and the calibrated medium as a scenario fragment. */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <errno.h>
#include <gsl/gsl_blas.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <gsl/gsl_vector.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli.h"
#include "commands_internal.h"
#include "dem.h"
#include "dem_internal.h"
#include "spec_defs.h"
#include "output.h"

#define MAX_CASES 64
#define NRES 4 /* residuals per case: body-frame force x, y, z and the yaw moment */

typedef struct {
  char name[128], what[256], cmd[1024];
  int flat;          /* DIR/<name>.json + DIR/<name>.ini, not a case folder */
  bw_spec spec;
  bw_mesh mesh;
  bw_dem_case c;
  bw_dem_series all; /* every sample's time and travel */
  bw_dem_series win; /* the window's samples */
  bw_dem_bed bed;    /* surface and density (what the laws need) */
  double from_m, to_m;
  bw_dem_stats dem;  /* the DEM's steady statistics */
  double scale_n;    /* |steady body-frame force| */
  double len_m;      /* body length along its x axis */
  double *dem_f;     /* the DEM force series, n x 3 (world) */
  double beads, packing, rho, surface, cover, walls, cost_s, sps;
} fcase;

/* the laws a fit can adjust: paper (gamma, mu), rft (zeta, alpha_y) with either weights */
typedef struct {
  int law;          /* 0 paper, 1 rft superpose, 2 rft fitted */
  double p[2];      /* paper: gamma, friction; rft: zeta, alpha_y */
  double sd[2];     /* one standard deviation (from the Jacobian, scaled by the residual) */
  double rms, rms0; /* RMS of the residuals after and before (defaults) */
  int iter, status;
  double res[MAX_CASES * NRES];
  double res0[MAX_CASES * NRES];
} fit;

typedef struct {
  fcase *cs;
  int n;
  int law;
  char err[1024];
  bw_status st;
} fit_data;

static void read_line_file(const char *path, char *buf, size_t len) {
  buf[0] = '\0';
  FILE *fp = fopen(path, "r");
  if (!fp) return;
  if (fgets(buf, (int)len, fp)) buf[strcspn(buf, "\n")] = '\0';
  fclose(fp);
}

/* n numbers: the array o.name, or o itself when name is NULL */
static int jvec(const cJSON *o, const char *name, double *v, int n) {
  const cJSON *a = name ? cJSON_GetObjectItemCaseSensitive(o, name) : o;
  if (!cJSON_IsArray(a) || cJSON_GetArraySize(a) != n) return 0;
  for (int k = 0; k < n; ++k) {
    const cJSON *e = cJSON_GetArrayItem(a, k);
    v[k] = cJSON_IsNumber(e) ? e->valuedouble : NAN;
  }
  return 1;
}

static double jnum(const cJSON *o, const char *name) {
  const cJSON *e = cJSON_GetObjectItemCaseSensitive(o, name);
  return cJSON_IsNumber(e) ? e->valuedouble : NAN;
}

static void fcase_free(fcase *f) {
  bw_mesh_free(&f->mesh);
  bw_dem_series_free(&f->all);
  bw_dem_series_free(&f->win);
  free(f->dem_f);
}

/* a case's two files: the resolved scenario and the run's dem.json, in its
 * folder (DIR/<name>/case.ini, DIR/<name>/dem.json: burrow dem's --out) or
 * flat (DIR/<name>.ini, DIR/<name>.json: the copies dem-fit writes to its
 * --out, and docs/dem/) */
static void case_paths(const char *dir, const char *name, int flat, char *ini, char *json, size_t len) {
  if (flat) {
    snprintf(ini, len, "%s/%s.ini", dir, name);
    snprintf(json, len, "%s/%s.json", dir, name);
  } else {
    snprintf(ini, len, "%s/%s/case.ini", dir, name);
    snprintf(json, len, "%s/%s/dem.json", dir, name);
  }
}

/* one case: its scenario and dem.json (case_paths) */
static bw_status load_fcase(const char *dir, const char *name, int flat, const bw_cli_opts *o, fcase *f,
                            char *err, size_t errlen) {
  memset(f, 0, sizeof *f);
  snprintf(f->name, sizeof f->name, "%s", name);
  f->flat = flat;
  char path[1400], base[1200], ini[1400];
  snprintf(base, sizeof base, "%s/%s", dir, name);
  snprintf(path, sizeof path, "%s.what", base);
  read_line_file(path, f->what, sizeof f->what);
  snprintf(path, sizeof path, "%s.cmd", base);
  read_line_file(path, f->cmd, sizeof f->cmd);
  bw_spec_default(&f->spec);
  case_paths(dir, name, flat, ini, path, sizeof path);
  bw_status st = bw_scenario_load(ini, &f->spec, err, errlen);
  if (st != BW_OK) return st;
  /* --set: the laws evaluated (and fitted) with these keys over each case's own */
  for (int i = 0; i < o->nset; ++i)
    if ((st = bw_scenario_set(&f->spec, o->set[i], err, errlen)) != BW_OK) return st;
  char *text = bw_read_text(path, err, errlen);
  if (!text) return BW_EIO;
  cJSON *j = cJSON_Parse(text);
  free(text);
  if (!j) return bw_errorf(BW_EINPUT, err, errlen, "%s: not valid JSON", path);
  const cJSON *cs = cJSON_GetObjectItemCaseSensitive(j, "case"), *bd = cJSON_GetObjectItemCaseSensitive(j, "bed"),
              *dm = cJSON_GetObjectItemCaseSensitive(j, "dem"), *win = cJSON_GetObjectItemCaseSensitive(j, "window"),
              *se = cJSON_GetObjectItemCaseSensitive(j, "series"), *co = cJSON_GetObjectItemCaseSensitive(j, "cost");
  double pos[3], rpy[3];
  const cJSON *mp = cJSON_GetObjectItemCaseSensitive(cs, "mesh");
  const cJSON *tt = cJSON_GetObjectItemCaseSensitive(se, "time_s"), *tr = cJSON_GetObjectItemCaseSensitive(se, "travel_m"),
              *ff = cJSON_GetObjectItemCaseSensitive(se, "force_n");
  if (!cs || !bd || !dm || !win || !se || !jvec(cs, "position_m", pos, 3) || !jvec(cs, "rpy_deg", rpy, 3) ||
      !jvec(cs, "velocity_m_s", f->c.v_m_s, 3) || !jvec(cs, "omega_rad_s", f->c.w_rad_s, 3) || !cJSON_IsString(mp) ||
      !cJSON_IsArray(tt) || !cJSON_IsArray(tr) || !cJSON_IsArray(ff) || cJSON_GetArraySize(tt) != cJSON_GetArraySize(tr) ||
      cJSON_GetArraySize(ff) != cJSON_GetArraySize(tt) || !jvec(dm, "force_body_n", f->dem.fb, 3) ||
      !jvec(dm, "force_body_sd_n", f->dem.fb_sd, 3) || !jvec(dm, "moment_nm", f->dem.m, 3) ||
      !jvec(dm, "moment_sd_nm", f->dem.m_sd, 3)) {
    cJSON_Delete(j);
    return bw_errorf(BW_EINPUT, err, errlen, "%s: not a dem.json of burrow dem (missing case, bed, dem, window or series)",
                     path);
  }
  f->bed.surface_z_m = jnum(bd, "surface_z_m");
  f->bed.bulk_density_kg_m3 = jnum(bd, "bulk_density_kg_m3");
  f->beads = jnum(bd, "beads");
  f->packing = jnum(bd, "packing");
  f->rho = f->bed.bulk_density_kg_m3;
  f->surface = f->bed.surface_z_m;
  const cJSON *wd = cJSON_GetObjectItemCaseSensitive(bd, "wall_distance_m");
  f->cover = jnum(wd, "cover");
  f->walls = jnum(wd, "x_minus");
  f->cost_s = jnum(co, "loop_wall_s");
  f->sps = jnum(co, "s_per_particle_step");
  f->from_m = jnum(win, "from_m");
  f->to_m = jnum(win, "to_m");
  int n = cJSON_GetArraySize(tt);
  f->all.n = n;
  f->all.t_s = malloc(sizeof(double) * (size_t)n);
  f->all.travel_m = malloc(sizeof(double) * (size_t)n);
  f->dem_f = malloc(sizeof(double) * 3 * (size_t)n);
  f->win.t_s = malloc(sizeof(double) * (size_t)n);
  f->win.travel_m = malloc(sizeof(double) * (size_t)n);
  st = BW_OK;
  if (!f->all.t_s || !f->all.travel_m || !f->dem_f || !f->win.t_s || !f->win.travel_m)
    st = bw_errorf(BW_ENOMEM, err, errlen, "out of memory");
  for (int i = 0; st == BW_OK && i < n; ++i) {
    f->all.t_s[i] = cJSON_GetArrayItem(tt, i)->valuedouble;
    f->all.travel_m[i] = cJSON_GetArrayItem(tr, i)->valuedouble;
    const cJSON *e = cJSON_GetArrayItem(ff, i);
    if (!jvec(e, NULL, f->dem_f + 3 * i, 3)) st = bw_errorf(BW_EINPUT, err, errlen, "%s: series.force_n[%d] is not 3 numbers", path, i);
  }
  /* the window's samples, and the one before it: the laws run at the middle of
   * each sample's interval, which the previous sample's time gives */
  for (int i = 0; st == BW_OK && i < n; ++i) {
    int next_in = i + 1 < n && f->all.travel_m[i + 1] >= f->from_m - 1e-12 && f->all.travel_m[i + 1] <= f->to_m + 1e-12;
    int in = f->all.travel_m[i] >= f->from_m - 1e-12 && f->all.travel_m[i] <= f->to_m + 1e-12;
    if (in || next_in) {
      f->win.t_s[f->win.n] = f->all.t_s[i];
      f->win.travel_m[f->win.n] = f->all.travel_m[i];
      ++f->win.n;
    }
  }
  char mname[1024];
  snprintf(mname, sizeof mname, "%s", mp->valuestring);
  const double facets = jnum(cs, "facets"), volume = jnum(cs, "body_volume_m3");
  cJSON_Delete(j);
  if (st != BW_OK) return st;
  if (f->win.n < 3) return bw_errorf(BW_EINPUT, err, errlen, "%s: fewer than 2 samples in the window", path);
  /* the body exactly as burrow dem built it */
  bw_mesh raw;
  if (strcmp(mname, "parametric robot") == 0 || strcmp(mname, f->spec.robot.mesh) == 0)
    st = bw_spec_robot_mesh(&f->spec, &raw, err, errlen);
  else
    st = bw_mesh_load(mname, f->spec.robot.mesh_scale, &raw, err, errlen);
  if (st != BW_OK) return st;
  double rmin = fmin(f->spec.dem.radius_m[0], fmin(f->spec.dem.radius_m[1], f->spec.dem.radius_m[2]));
  st = bw_dem_body_mesh(&raw, 0.05 * rmin, &f->mesh, err, errlen);
  bw_mesh_free(&raw);
  if (st != BW_OK) return st;
  /* the scenario must build the body the DEM run drove (its facets and volume) */
  if ((isfinite(facets) && facets != f->mesh.nfacet) ||
      (isfinite(volume) && !(fabs(volume - f->mesh.volume_m3) <= 1e-9 * fabs(volume))))
    return bw_errorf(BW_EINPUT, err, errlen,
                     "%s: the DEM run's body has %.0f facets and %.6g m^3, %s builds one of %d facets and %.6g "
                     "m^3: not the scenario of that run",
                     path, facets, volume, ini, f->mesh.nfacet, f->mesh.volume_m3);
  f->c.mesh = &f->mesh;
  bw_pose_from_rpy(&f->c.pose, pos, rpy[0] * BW_DEG, rpy[1] * BW_DEG, rpy[2] * BW_DEG);
  double lo = INFINITY, hi = -INFINITY;
  for (int v = 0; v < f->mesh.nvert; ++v) lo = fmin(lo, f->mesh.vert[3 * v]), hi = fmax(hi, f->mesh.vert[3 * v]);
  f->len_m = hi - lo;
  f->scale_n = sqrt(f->dem.fb[0] * f->dem.fb[0] + f->dem.fb[1] * f->dem.fb[1] + f->dem.fb[2] * f->dem.fb[2]);
  if (!(f->scale_n > 0)) return bw_errorf(BW_EINPUT, err, errlen, "%s: the DEM force is zero", path);
  return BW_OK;
}

/* a law's steady body-frame force and moment on a case, with parameters p */
static bw_status predict(const fcase *f, int law, const double p[2], bw_dem_stats *out, char *err, size_t errlen) {
  bw_spec t = f->spec;
  if (law == 0) {
    t.medium.gamma = p[0];
    t.medium.friction = p[1];
  } else {
    t.medium.rft_zeta = p[0];
    t.medium.rft_alpha_y = p[1];
  }
  bw_medium med;
  bw_status st = bw_dem_law_medium(&t, law, &f->bed, &med, err, errlen);
  if (st != BW_OK) return st;
  int n = f->win.n;
  double *fm = malloc(sizeof(double) * 6 * (size_t)n);
  if (!fm) return bw_errorf(BW_ENOMEM, err, errlen, "out of memory");
  /* the window's samples: the law at the middle of each one's interval, as
   * burrow dem evaluates it */
  bw_dem_series s = f->win;
  st = bw_dem_law_series(&med, &f->mesh, &f->c, &s, fm, fm + 3 * n, err, errlen);
  if (st == BW_OK) st = bw_dem_steady(&f->c, &s, fm, fm + 3 * n, f->from_m, f->to_m, out);
  free(fm);
  return st;
}

static void residuals(const fcase *f, const bw_dem_stats *law, double *r) {
  for (int k = 0; k < 3; ++k) r[k] = (law->fb[k] - f->dem.fb[k]) / f->scale_n;
  r[3] = (law->m[2] - f->dem.m[2]) / (f->scale_n * f->len_m);
}

static int fit_f(const gsl_vector *x, void *params, gsl_vector *fv) {
  fit_data *d = params;
  double p[2] = {exp(gsl_vector_get(x, 0)), exp(gsl_vector_get(x, 1))};
  for (int i = 0; i < d->n; ++i) {
    bw_dem_stats st;
    double r[NRES];
    if (predict(&d->cs[i], d->law, p, &st, d->err, sizeof d->err) != BW_OK) {
      d->st = BW_EINPUT;
      return GSL_EBADFUNC;
    }
    residuals(&d->cs[i], &st, r);
    for (int k = 0; k < NRES; ++k) gsl_vector_set(fv, (size_t)(NRES * i + k), r[k]);
  }
  return GSL_SUCCESS;
}

static double rms_of(const double *r, int n) {
  double s = 0;
  for (int i = 0; i < n; ++i) s += r[i] * r[i];
  return n ? sqrt(s / n) : NAN;
}

/* fit p of one law in log space (both stay positive) from its defaults */
static bw_status run_fit(fcase *cs, int n, int law, fit *out, char *err, size_t errlen) {
  memset(out, 0, sizeof *out);
  out->law = law;
  double p0[2];
  if (law == 0) {
    p0[0] = cs[0].spec.medium.gamma, p0[1] = cs[0].spec.medium.friction;
  } else {
    p0[0] = isnan(cs[0].spec.medium.rft_zeta) ? BW_RFT_ZETA_PAPER : cs[0].spec.medium.rft_zeta;
    p0[1] = cs[0].spec.medium.rft_alpha_y;
  }
  fit_data d = {cs, n, law, {0}, BW_OK};
  const size_t nr = (size_t)(NRES * n);
  gsl_vector *x = gsl_vector_alloc(2), *f0 = gsl_vector_alloc(nr);
  gsl_vector_set(x, 0, log(p0[0]));
  gsl_vector_set(x, 1, log(p0[1]));
  if (fit_f(x, &d, f0) != GSL_SUCCESS) {
    gsl_vector_free(x), gsl_vector_free(f0);
    return bw_errorf(BW_EINPUT, err, errlen, "%s", d.err);
  }
  for (size_t i = 0; i < nr; ++i) out->res0[i] = gsl_vector_get(f0, i);
  out->rms0 = rms_of(out->res0, (int)nr);
  gsl_multifit_nlinear_fdf fdf = {fit_f, NULL, NULL, nr, 2, &d, 0, 0, 0};
  gsl_multifit_nlinear_parameters prm = gsl_multifit_nlinear_default_parameters();
  gsl_multifit_nlinear_workspace *w = gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &prm, nr, 2);
  int info = 0;
  gsl_multifit_nlinear_init(x, &fdf, w);
  out->status = gsl_multifit_nlinear_driver(200, 1e-10, 1e-10, 1e-12, NULL, NULL, &info, w);
  bw_status st = d.st;
  if (st == BW_OK) {
    gsl_vector *xf = gsl_multifit_nlinear_position(w), *rf = gsl_multifit_nlinear_residual(w);
    gsl_matrix *J = gsl_multifit_nlinear_jac(w), *cov = gsl_matrix_alloc(2, 2);
    gsl_multifit_nlinear_covar(J, 0.0, cov);
    for (size_t i = 0; i < nr; ++i) out->res[i] = gsl_vector_get(rf, i);
    out->rms = rms_of(out->res, (int)nr);
    double dof = nr > 2 ? (double)(nr - 2) : 1.0, chi2 = 0;
    for (size_t i = 0; i < nr; ++i) chi2 += out->res[i] * out->res[i];
    for (int k = 0; k < 2; ++k) {
      out->p[k] = exp(gsl_vector_get(xf, (size_t)k));
      out->sd[k] = out->p[k] * sqrt(gsl_matrix_get(cov, (size_t)k, (size_t)k) * chi2 / dof);
    }
    out->iter = (int)gsl_multifit_nlinear_niter(w);
    gsl_matrix_free(cov);
  } else {
    bw_errorf(st, err, errlen, "%s", d.err);
  }
  gsl_multifit_nlinear_free(w);
  gsl_vector_free(x), gsl_vector_free(f0);
  return st;
}

/* paper: the friction stress scales with gamma x mu, which the data fix even
 * where gamma and mu alone are not (the pressure part may fit best at zero) */
static const char *product(const fit *f) {
  static char buf[64];
  snprintf(buf, sizeof buf, " (gamma x mu = %.4g)", f->p[0] * f->p[1]);
  return buf;
}

static int name_cmp(const void *a, const void *b) { return strcmp(*(char *const *)a, *(char *const *)b); }

static const char *law_title[BW_DEM_NLAW] = {"paper", "rft, superposed weights", "rft, fitted weights"};

/* ---- the report ---- */

static void plot_case(const char *dir, const fcase *f, int comp, const double *law_fb[BW_DEM_NLAW],
                      const double *cal_fb, const char *cal_label, char *png, size_t pnglen) {
  int n = f->all.n;
  double *x = malloc(sizeof(double) * (size_t)n), *y[BW_DEM_NLAW + 2];
  for (int l = 0; l < BW_DEM_NLAW + 2; ++l) y[l] = malloc(sizeof(double) * (size_t)n);
  static const char *cname[3] = {"axial (body x)", "lateral (body y)", "vertical (body z)"};
  for (int i = 0; i < n; ++i) {
    x[i] = 1e3 * f->all.travel_m[i];
    double fb[3];
    bw_pose q;
    bw_dem_pose_at(&f->c, f->all.t_s[i], &q);
    for (int k = 0; k < 3; ++k)
      fb[k] = q.rot[k] * f->dem_f[3 * i] + q.rot[3 + k] * f->dem_f[3 * i + 1] + q.rot[6 + k] * f->dem_f[3 * i + 2];
    y[0][i] = fb[comp];
    for (int l = 0; l < BW_DEM_NLAW; ++l) y[l + 1][i] = law_fb[l][3 * i + comp];
    y[BW_DEM_NLAW + 1][i] = cal_fb ? cal_fb[3 * i + comp] : NAN;
  }
  bw_series s[BW_DEM_NLAW + 2] = {
      {x, y[0], n, "DEM", 15, 0},
      {x, y[1], n, "paper", 3, 2},
      {x, y[2], n, "rft superpose", 9, 2},
      {x, y[3], n, "rft fitted", 1, 2},
      {x, y[4], n, cal_label, 9, 0},
  };
  char title[300], yl[64];
  snprintf(title, sizeof title, "%s", f->what[0] ? f->what : f->name);
  snprintf(yl, sizeof yl, "force %s, N", cname[comp]);
  bw_plot_def d = {title, "travel, mm", yl, 0, 900, 560, 0};
  snprintf(png, pnglen, "%s_%c.png", f->name, "xyz"[comp]);
  char path[1400], err[512];
  snprintf(path, sizeof path, "%s/%s", dir, png);
  if (bw_plot_lines(path, &d, s, cal_fb ? 5 : 4, err, sizeof err) != BW_OK) {
    fprintf(stderr, "burrow dem-fit: %s\n", err);
    png[0] = '\0';
  }
  free(x);
  for (int l = 0; l < BW_DEM_NLAW + 2; ++l) free(y[l]);
}

/* the law's body-frame force over a case's whole series */
static bw_status law_full(const fcase *f, int law, const double *p, double *fb, char *err, size_t errlen) {
  bw_spec t = f->spec;
  if (p) {
    if (law == 0) t.medium.gamma = p[0], t.medium.friction = p[1];
    else t.medium.rft_zeta = p[0], t.medium.rft_alpha_y = p[1];
  }
  bw_medium med;
  bw_status st = bw_dem_law_medium(&t, law, &f->bed, &med, err, errlen);
  int n = f->all.n;
  double *fw = malloc(sizeof(double) * 6 * (size_t)n);
  if (!fw) return BW_ENOMEM;
  if (st == BW_OK) st = bw_dem_law_series(&med, &f->mesh, &f->c, &f->all, fw, fw + 3 * n, err, errlen);
  for (int i = 0; st == BW_OK && i < n; ++i) {
    bw_pose q;
    bw_dem_pose_at(&f->c, f->all.t_s[i], &q);
    for (int k = 0; k < 3; ++k)
      fb[3 * i + k] = q.rot[k] * fw[3 * i] + q.rot[3 + k] * fw[3 * i + 1] + q.rot[6 + k] * fw[3 * i + 2];
  }
  free(fw);
  return st;
}

static void cell_ratio(FILE *fp, double law, double dem, double sd) {
  if (fabs(dem) > sd && dem != 0)
    fprintf(fp, " %.3g (%.2f) |", law, law / dem);
  else
    fprintf(fp, " %.3g (-) |", law);
}

int bw_cmd_dem_fit(const bw_cli_command *cmd, const bw_cli_opts *o) {
  (void)cmd;
  const char *cdir = bw_cli_named(o, "cases");
  if (!cdir) {
    fprintf(stderr, "burrow dem-fit: --cases DIR is required (the folder of burrow dem runs)\n");
    return 2;
  }
  const char *odir = o->out ? o->out : "out/dem-fit";
  const char *report = bw_cli_named(o, "report");
  const char *fragment = bw_cli_named(o, "fragment");
  char err[2048];
  DIR *dp = opendir(cdir);
  if (!dp) {
    fprintf(stderr, "burrow dem-fit: --cases %s: %s\n", cdir, strerror(errno));
    return 2;
  }
  char *names[MAX_CASES];
  int n = 0;
  struct dirent *de;
  /* case folders (<name>/dem.json), or flat pairs <name>.json + <name>.ini */
  while ((de = readdir(dp))) {
    if (de->d_name[0] == '.') continue;
    char p[1400], q[1400], nm[256];
    struct stat sb;
    size_t ln = strlen(de->d_name);
    int flat = ln > 5 && strcmp(de->d_name + ln - 5, ".json") == 0;
    snprintf(nm, sizeof nm, "%.*s", (int)(flat ? ln - 5 : ln), de->d_name);
    case_paths(cdir, nm, flat, q, p, sizeof p);
    if (stat(p, &sb) != 0 || (flat && stat(q, &sb) != 0)) continue;
    if (n == MAX_CASES) break;
    names[n++] = strdup(de->d_name);
  }
  closedir(dp);
  if (n == 0) {
    fprintf(stderr, "burrow dem-fit: --cases %s: no case folder with a dem.json and no <case>.json with its "
                    "<case>.ini\n", cdir);
    return 2;
  }
  qsort(names, (size_t)n, sizeof names[0], name_cmp);
  fcase *cs = calloc((size_t)n, sizeof *cs);
  fit *fits = calloc(BW_DEM_NLAW, sizeof *fits);
  bw_status st = cs && fits ? BW_OK : bw_errorf(BW_ENOMEM, err, sizeof err, "out of memory");
  for (int i = 0; st == BW_OK && i < n; ++i) {
    size_t ln = strlen(names[i]);
    int flat = ln > 5 && strcmp(names[i] + ln - 5, ".json") == 0;
    if (flat) names[i][ln - 5] = '\0';
    st = load_fcase(cdir, names[i], flat, o, &cs[i], err, sizeof err);
  }
  for (int i = 1; st == BW_OK && i < n; ++i)
    if (strcmp(cs[i].name, cs[i - 1].name) == 0)
      st = bw_errorf(BW_EINPUT, err, sizeof err, "--cases %s: case %s is both a folder and a %s.json", cdir,
                     cs[i].name, cs[i].name);
  for (int l = 0; st == BW_OK && l < BW_DEM_NLAW; ++l) st = run_fit(cs, n, l, &fits[l], err, sizeof err);
  if (st == BW_OK) st = bw_mkdirs(odir, err, sizeof err);
  int best = 0;
  for (int l = 1; st == BW_OK && l < BW_DEM_NLAW; ++l)
    if (fits[l].rms < fits[best].rms) best = l;
  double rho = 0;
  for (int i = 0; i < n; ++i) rho += cs[i].rho / n;
  /* the fragment */
  char frag[1200];
  if (fragment) snprintf(frag, sizeof frag, "%s", fragment);
  else bw_path_join(frag, sizeof frag, odir, "dem_5mm.ini");
  if (st == BW_OK) {
    bw_outfile f;
    if ((st = bw_outfile_open(&f, frag, err, sizeof err)) == BW_OK) {
      FILE *fp = f.fp;
      const fit *b = &fits[best];
      fprintf(fp, "; The medium calibrated against the DEM reference set (burrow dem-fit, docs/dem.md):\n"
                  "; a bed of 5 mm glass beads (radii 2.25 / 2.5 / 2.75 mm), walls %.0f mm from the body, %d cases.\n"
                  "; Best of the three laws by RMS residual: %s. Load it over a scenario\n"
                  "; (burrow validate does: depth_*.ini, then this file) or copy its keys.\n"
                  ";\n; Residuals: law minus DEM, body-frame force / |DEM force| and yaw moment /\n"
                  "; (|DEM force| x body length), steady means; RMS over all cases and components:\n",
              1e3 * cs[0].spec.dem.wall_clearance_m, n, law_title[best]);
      for (int l = 0; l < BW_DEM_NLAW; ++l)
        fprintf(fp, ";   %-26s fitted %s = %.4g +- %.2g, %s = %.4g +- %.2g%s: RMS %.3f (defaults: %.3f)\n",
                law_title[l], l == 0 ? "gamma" : "zeta", fits[l].p[0], fits[l].sd[0], l == 0 ? "mu" : "alpha_y",
                fits[l].p[1], fits[l].sd[1], l == 0 ? product(&fits[0]) : "", fits[l].rms, fits[l].rms0);
      fprintf(fp, ";\n; per case (%s, fitted): force x, y, z, yaw moment\n", law_title[best]);
      for (int i = 0; i < n; ++i)
        fprintf(fp, ";   %-20s %+7.3f %+7.3f %+7.3f %+7.3f\n", cs[i].name, b->res[NRES * i], b->res[NRES * i + 1],
                b->res[NRES * i + 2], b->res[NRES * i + 3]);
      fprintf(fp, "[medium]\nlaw = %s\n", best == 0 ? "paper" : "rft");
      if (best == 0)
        fprintf(fp, "gamma = %.6g\nfriction = %.6g\n", b->p[0], b->p[1]);
      else
        fprintf(fp, "rft_zeta = %.6g\nrft_alpha_y = %.6g\nrft_weights = %s\n", b->p[0], b->p[1],
                best == 2 ? "fitted" : "superpose");
      fprintf(fp, "density_kg_m3 = %.6g\n", rho);
      st = bw_outfile_commit(&f, err, sizeof err);
    }
  }
  /* calibration.json */
  if (st == BW_OK) {
    cJSON *root = cJSON_CreateObject();
    cJSON *cl = cJSON_AddArrayToObject(root, "cases");
    for (int i = 0; i < n; ++i) cJSON_AddItemToArray(cl, cJSON_CreateString(cs[i].name));
    cJSON_AddStringToObject(root, "residuals",
                            "per case: (law - DEM) of the steady body-frame force x, y, z over |DEM force|, and of the "
                            "yaw moment over |DEM force| x body length");
    cJSON *fl = cJSON_AddObjectToObject(root, "fits");
    for (int l = 0; l < BW_DEM_NLAW; ++l) {
      cJSON *e = cJSON_AddObjectToObject(fl, bw_dem_law_names[l]);
      bw_json_num(e, l == 0 ? "gamma" : "rft_zeta", fits[l].p[0]);
      bw_json_num(e, l == 0 ? "gamma_sd" : "rft_zeta_sd", fits[l].sd[0]);
      bw_json_num(e, l == 0 ? "friction" : "rft_alpha_y", fits[l].p[1]);
      bw_json_num(e, l == 0 ? "friction_sd" : "rft_alpha_y_sd", fits[l].sd[1]);
      bw_json_num(e, "rms", fits[l].rms);
      bw_json_num(e, "rms_defaults", fits[l].rms0);
      cJSON_AddNumberToObject(e, "iterations", fits[l].iter);
      cJSON_AddStringToObject(e, "gsl_status", gsl_strerror(fits[l].status));
      cJSON *rr = cJSON_AddArrayToObject(e, "residuals"), *r0 = cJSON_AddArrayToObject(e, "residuals_defaults");
      for (int i = 0; i < n; ++i) {
        cJSON_AddItemToArray(rr, cJSON_CreateDoubleArray(fits[l].res + NRES * i, NRES));
        cJSON_AddItemToArray(r0, cJSON_CreateDoubleArray(fits[l].res0 + NRES * i, NRES));
      }
    }
    cJSON_AddStringToObject(root, "best", bw_dem_law_names[best]);
    char p[1200];
    bw_path_join(p, sizeof p, odir, "calibration.json");
    st = bw_json_write(root, p, err, sizeof err);
    cJSON_Delete(root);
  }
  /* the report */
  char rpath[1200];
  if (report) snprintf(rpath, sizeof rpath, "%s", report);
  else bw_path_join(rpath, sizeof rpath, odir, "dem.md");
  /* links from the report's folder to odir: odir's base name when the report
   * sits in odir's parent, else odir as given */
  char link[1100];
  {
    const char *slash = strrchr(rpath, '/');
    size_t rl = slash ? (size_t)(slash - rpath) : 0;
    const char *os = strrchr(odir, '/');
    size_t ol = os ? (size_t)(os - odir) : 0;
    if (report && rl == ol && strncmp(rpath, odir, rl) == 0)
      snprintf(link, sizeof link, "%s/", os ? os + 1 : odir);
    else if (!report)
      link[0] = '\0';
    else
      snprintf(link, sizeof link, "%s/", odir);
  }
  if (st == BW_OK) {
    bw_outfile f;
    if ((st = bw_outfile_open(&f, rpath, err, sizeof err)) == BW_OK) {
      FILE *fp = f.fp;
      /* walls nearer than the default's: the bias docs/dem-convergence.md measures */
      char walls_note[160] = "";
      const double cl_default = bw_dem_default().wall_clearance_m;
      if (cs[0].spec.dem.wall_clearance_m < cl_default)
        snprintf(walls_note, sizeof walls_note,
                 " (`dem.wall_clearance_m`, nearer than the default %.0f mm: docs/dem-convergence.md "
                 "measures what that does to the forces)",
                 1e3 * cl_default);
      fprintf(fp, "# DEM reference: burrow's medium laws against a bed of beads\n\n"
                  "Made by `scripts/dem-reference` (`make dem`): each case below is one `burrow dem` run "
                  "(LIGGGHTS 3.8), then `burrow dem-fit --cases DIR` fitted the medium keys and wrote this "
                  "report. The bed: the `[dem]` keys of each case's case.ini, beads of radii 2.25 / 2.5 / "
                  "2.75 mm (mass fractions 0.24 / 0.33 / 0.43, 2500 kg/m^3), Hertz contact with tangential "
                  "history and rolling friction (E = 5 MPa, nu = 0.3, e = 0.5, bead-bead mu 0.5 and rolling "
                  "0.1, bead-body mu 0.2 and rolling 0.05), dt = 5e-5 s; poured in two stages around the "
                  "body held at its pose and settled %.2g s each; the box walls and floor %.0f mm from the body "
                  "over its whole travel%s. The body is driven %.0f mm; the steady window is the travel from "
                  "%.0f mm to the end (means and standard deviations over its samples of 0.5 mm, each the "
                  "mean over its steps). The laws run on the same closed surface at every sample's pose, "
                  "with the free surface at the bed's measured surface and the density at its measured "
                  "bulk density; `paper` with gamma = %.3g, mu = %.3g, `rft` with zeta = %.4g, alpha_y = "
                  "%.4g (the defaults). The +- below is the spread over one bed's travel, not over "
                  "beds: how far these numbers are converged in wall clearance, settling, travel "
                  "window and bead size, and how much another pour of the same bed moves them, is in "
                  "docs/dem-convergence.md.\n\n",
              cs[0].spec.dem.settle_s, 1e3 * cs[0].spec.dem.wall_clearance_m, walls_note, 1e3 * cs[0].to_m,
              1e3 * cs[0].from_m, cs[0].spec.medium.gamma, cs[0].spec.medium.friction,
              isnan(cs[0].spec.medium.rft_zeta) ? BW_RFT_ZETA_PAPER : cs[0].spec.medium.rft_zeta,
              cs[0].spec.medium.rft_alpha_y);
      if (o->nset > 0) {
        fprintf(fp, "**Every case's medium with `--set`:**");
        for (int i = 0; i < o->nset; ++i) fprintf(fp, "%s `%s`", i ? "," : "", o->set[i]);
        fprintf(fp, " (over the keys of its scenario; the laws' columns \"at the defaults\" below are "
                    "with these keys, and the calibration starts from them).\n\n");
      }
      fprintf(fp, "## The cases\n\n| case | what | beads | bulk density | surface | cover | LIGGGHTS wall time | "
                  "s per particle-step |\n|---|---|---|---|---|---|---|---|\n");
      for (int i = 0; i < n; ++i)
        fprintf(fp, "| %s | %s | %.0f | %.0f kg/m^3 | %+.1f mm | %.1f mm | %.0f s | %.2g |\n", cs[i].name, cs[i].what,
                cs[i].beads, cs[i].rho, 1e3 * cs[i].surface, 1e3 * cs[i].cover, cs[i].cost_s, cs[i].sps);
      /* cases described in DIR (<case>.what) without a dem.json: not run */
      DIR *dq = opendir(cdir);
      char *miss[MAX_CASES];
      int nmiss = 0;
      struct dirent *dm;
      while (dq && (dm = readdir(dq))) {
        size_t ln = strlen(dm->d_name);
        if (ln < 6 || strcmp(dm->d_name + ln - 5, ".what") != 0 || nmiss == MAX_CASES) continue;
        char nm[256];
        snprintf(nm, sizeof nm, "%.*s", (int)(ln - 5), dm->d_name);
        int have = 0;
        for (int i = 0; i < n; ++i) have |= strcmp(cs[i].name, nm) == 0;
        if (!have) miss[nmiss++] = strdup(nm);
      }
      if (dq) closedir(dq);
      qsort(miss, (size_t)nmiss, sizeof miss[0], name_cmp);
      for (int i = 0; i < nmiss; ++i) {
        char w[256], pp[1400];
        snprintf(pp, sizeof pp, "%s/%s.what", cdir, miss[i]);
        read_line_file(pp, w, sizeof w);
        fprintf(fp, "| %s | %s | not run | | | | | |\n", miss[i], w);
        free(miss[i]);
      }
      fprintf(fp, "\n\"surface\": the measured surface height (intended: 0); \"cover\": intended surface above the "
                  "body's highest point.%s Commands (run from the repository's root; each DEM run takes minutes, "
                  "so the docs' test runs them with --deck-only):\n\n"
                  "<!-- docs-commands: dem: append --deck-only -->\n```\n",
              nmiss ? " Cases marked \"not run\" belong to the reference set but have no result in this report." : "");
      for (int i = 0; i < n; ++i) fprintf(fp, "%s\n", cs[i].cmd[0] ? cs[i].cmd : cs[i].name);
      fprintf(fp, "```\n\n## Steady forces: DEM and the laws (law / DEM in brackets)\n\n"
                  "Body-frame force (x along the body's axis, y to its left, z up) and the yaw moment about "
                  "the body origin (the rear face's centre). \"-\": the DEM mean is within one standard "
                  "deviation of zero.\n\n"
                  "| case | component | DEM mean +- sd | paper | rft superpose | rft fitted |\n|---|---|---|---|---|---|\n");
      static const char *comp[NRES] = {"force x, N", "force y, N", "force z, N", "yaw moment, N m"};
      bw_dem_stats lawst[BW_DEM_NLAW];
      for (int i = 0; i < n && st == BW_OK; ++i) {
        for (int l = 0; l < BW_DEM_NLAW && st == BW_OK; ++l) {
          double p[2];
          const fcase *c = &cs[i];
          if (l == 0) p[0] = c->spec.medium.gamma, p[1] = c->spec.medium.friction;
          else p[0] = isnan(c->spec.medium.rft_zeta) ? BW_RFT_ZETA_PAPER : c->spec.medium.rft_zeta, p[1] = c->spec.medium.rft_alpha_y;
          st = predict(c, l, p, &lawst[l], err, sizeof err);
        }
        for (int k = 0; k < NRES && st == BW_OK; ++k) {
          double dm = k < 3 ? cs[i].dem.fb[k] : cs[i].dem.m[2], sd = k < 3 ? cs[i].dem.fb_sd[k] : cs[i].dem.m_sd[2];
          fprintf(fp, "| %s | %s | %.3g +- %.2g |", k == 0 ? cs[i].name : "", comp[k], dm, sd);
          for (int l = 0; l < BW_DEM_NLAW; ++l) cell_ratio(fp, k < 3 ? lawst[l].fb[k] : lawst[l].m[2], dm, sd);
          fputc('\n', fp);
        }
      }
      /* sideslip and rate */
      const fcase *fw = NULL, *s2 = NULL, *s5 = NULL, *a30 = NULL, *a30s = NULL;
      for (int i = 0; i < n; ++i) {
        if (strcmp(cs[i].name, "robot_fwd_45") == 0) fw = &cs[i];
        if (strcmp(cs[i].name, "robot_slip2_45") == 0) s2 = &cs[i];
        if (strcmp(cs[i].name, "robot_slip5_45") == 0) s5 = &cs[i];
        if (strcmp(cs[i].name, "cyl_axial_30") == 0) a30 = &cs[i];
        if (strcmp(cs[i].name, "cyl_axial_30_slow") == 0) a30s = &cs[i];
      }
      if (fw && (s2 || s5)) {
        fprintf(fp, "\n## Sideslip: the robot at 0, 2 and 5 deg\n\n"
                    "Under `rft` an infinitesimal sideslip makes half the shaft \"leading\", so its axial "
                    "resistance and lateral force jump at pure axial motion. The DEM:\n\n"
                    "| sideslip | axial resistance (-force x) DEM | lateral force y DEM | yaw moment DEM | axial: rft superpose / fitted | lateral: rft superpose / fitted |\n|---|---|---|---|---|---|\n");
        const fcase *ss[3] = {fw, s2, s5};
        static const int deg[3] = {0, 2, 5};
        for (int j = 0; j < 3 && st == BW_OK; ++j) {
          if (!ss[j]) continue;
          bw_dem_stats a, b;
          double pa[2] = {isnan(ss[j]->spec.medium.rft_zeta) ? BW_RFT_ZETA_PAPER : ss[j]->spec.medium.rft_zeta,
                          ss[j]->spec.medium.rft_alpha_y};
          st = predict(ss[j], 1, pa, &a, err, sizeof err);
          if (st == BW_OK) st = predict(ss[j], 2, pa, &b, err, sizeof err);
          fprintf(fp, "| %d deg | %.3g +- %.2g N | %.3g +- %.2g N | %.3g +- %.2g N m | %.3g / %.3g N | %.3g / %.3g N |\n",
                  deg[j], -ss[j]->dem.fb[0], ss[j]->dem.fb_sd[0], ss[j]->dem.fb[1], ss[j]->dem.fb_sd[1], ss[j]->dem.m[2],
                  ss[j]->dem.m_sd[2], -a.fb[0], -b.fb[0], a.fb[1], b.fb[1]);
        }
      }
      if (a30 && a30s)
        fprintf(fp, "\n## Rate check: the cylinder at 30 mm, 20 and 10 mm/s\n\n"
                    "| speed | axial resistance (-force x) | force z |\n|---|---|---|\n"
                    "| 20 mm/s | %.3g +- %.2g N | %.3g +- %.2g N |\n| 10 mm/s | %.3g +- %.2g N | %.3g +- %.2g N |\n\n"
                    "Ratio (10 / 20 mm/s) of the axial resistance: %.3f; granular resistance in this regime "
                    "is expected to be rate-independent.\n",
                    -a30->dem.fb[0], a30->dem.fb_sd[0], a30->dem.fb[2], a30->dem.fb_sd[2], -a30s->dem.fb[0],
                    a30s->dem.fb_sd[0], a30s->dem.fb[2], a30s->dem.fb_sd[2], a30s->dem.fb[0] / a30->dem.fb[0]);
      /* calibration */
      fprintf(fp, "\n## Calibration\n\n"
                  "GSL's nonlinear least squares (`gsl_multifit_nlinear`, trust region, finite-difference "
                  "Jacobian) over the parameters' logarithms, from the defaults. Residuals, per case: the "
                  "law's steady body-frame force minus the DEM's, each component over the DEM force's "
                  "magnitude, and the yaw moment's difference over that magnitude times the body length, so "
                  "that every case weighs the same whatever its depth (4 residuals per case, %d in all). "
                  "The two weightings of `rft` (medium.rft_weights) are fitted separately: the choice of "
                  "weights is the better of the two. +- is one standard deviation from the Jacobian, scaled "
                  "by the residual.\n\n| law | fitted parameters | RMS residual | RMS with the defaults |\n|---|---|---|---|\n",
              NRES * n);
      for (int l = 0; l < BW_DEM_NLAW; ++l)
        fprintf(fp, "| %s | %s = %.4g +- %.2g, %s = %.4g +- %.2g%s | %.3f | %.3f |\n", law_title[l],
                l == 0 ? "gamma" : "zeta", fits[l].p[0], fits[l].sd[0], l == 0 ? "mu" : "alpha_y", fits[l].p[1],
                fits[l].sd[1], l == 0 ? product(&fits[0]) : "", fits[l].rms, fits[l].rms0);
      fprintf(fp, "\nBest: **%s**, saved as `%s` (also `%scalibration.json`). Residuals per case of the "
                  "fitted laws (force x, y, z, yaw moment):\n\n| case | paper | rft superpose | rft fitted |\n|---|---|---|---|\n",
              law_title[best], frag, link);
      for (int i = 0; i < n; ++i) {
        fprintf(fp, "| %s |", cs[i].name);
        for (int l = 0; l < BW_DEM_NLAW; ++l)
          fprintf(fp, " %+.2f, %+.2f, %+.2f, %+.2f |", fits[l].res[NRES * i], fits[l].res[NRES * i + 1],
                  fits[l].res[NRES * i + 2], fits[l].res[NRES * i + 3]);
        fputc('\n', fp);
      }
      /* plots */
      fprintf(fp, "\n## Force vs travel\n\nDEM (black), the laws at their defaults (dashed: paper green, rft "
                  "superpose blue, rft fitted red) and the calibrated best law (solid blue).\n\n");
      for (int i = 0; i < n && st == BW_OK; ++i) {
        double *lf[BW_DEM_NLAW], *cal = malloc(sizeof(double) * 3 * (size_t)cs[i].all.n);
        for (int l = 0; l < BW_DEM_NLAW; ++l) lf[l] = malloc(sizeof(double) * 3 * (size_t)cs[i].all.n);
        for (int l = 0; l < BW_DEM_NLAW && st == BW_OK; ++l) st = law_full(&cs[i], l, NULL, lf[l], err, sizeof err);
        if (st == BW_OK) st = law_full(&cs[i], best, fits[best].p, cal, err, sizeof err);
        int comps[3], nc = 0, main = 0;
        for (int k = 1; k < 3; ++k)
          if (fabs(cs[i].dem.fb[k]) > fabs(cs[i].dem.fb[main])) main = k;
        comps[nc++] = main;
        if (strncmp(cs[i].name, "robot", 5) == 0 && main != 1) comps[nc++] = 1;
        for (int j = 0; j < nc && st == BW_OK; ++j) {
          char png[256];
          const double *lc[BW_DEM_NLAW] = {lf[0], lf[1], lf[2]};
          plot_case(odir, &cs[i], comps[j], lc, cal, "calibrated", png, sizeof png);
          if (png[0]) fprintf(fp, "![%s](%s%s)\n", cs[i].name, link, png);
        }
        for (int l = 0; l < BW_DEM_NLAW; ++l) free(lf[l]);
        free(cal);
      }
      fprintf(fp, "\nEach case's dem.json (series, bed, cost, the laws) is in `%s` as `<case>.json`, beside the "
                  "scenario that ran it (`<case>.ini`) and its description and command (`<case>.what`, "
                  "`<case>.cmd`): `burrow dem-fit --cases %s` reruns this fit from them, without LIGGGHTS.\n",
              link[0] ? link : odir, odir);
      if (st == BW_OK) st = bw_outfile_commit(&f, err, sizeof err);
      else bw_outfile_abort(&f);
    }
  }
  /* each case's dem.json and scenario next to the report's data, as the flat
   * pair <name>.json + <name>.ini: dem-fit --cases on that folder reruns the fit */
  for (int i = 0; st == BW_OK && i < n; ++i) {
    char a[2][1400], b[2][1400];
    case_paths(cdir, cs[i].name, cs[i].flat, a[0], a[1], sizeof a[0]);
    case_paths(odir, cs[i].name, 1, b[0], b[1], sizeof b[0]);
    for (int k = 0; st == BW_OK && k < 2; ++k) {
      char *text = bw_read_text(a[k], err, sizeof err);
      if (!text) st = BW_EIO;
      else st = bw_write_file(b[k], text, strlen(text), err, sizeof err), free(text);
    }
    /* its description and command, where the cases have them */
    static const char *ext[2] = {"what", "cmd"};
    for (int k = 0; st == BW_OK && k < 2; ++k) {
      char w[1400], o2[1400];
      snprintf(w, sizeof w, "%s/%s.%s", cdir, cs[i].name, ext[k]);
      snprintf(o2, sizeof o2, "%s/%s.%s", odir, cs[i].name, ext[k]);
      FILE *t = fopen(w, "rb");
      if (!t) continue;
      fclose(t);
      char *text = bw_read_text(w, err, sizeof err);
      if (!text) st = BW_EIO;
      else st = bw_write_file(o2, text, strlen(text), err, sizeof err), free(text);
    }
  }
  if (st == BW_OK && !o->quiet) {
    printf("dem-fit: %d cases; RMS residual paper %.3f, rft superpose %.3f, rft fitted %.3f (defaults %.3f, %.3f, %.3f)\n",
           n, fits[0].rms, fits[1].rms, fits[2].rms, fits[0].rms0, fits[1].rms0, fits[2].rms0);
    printf("best: %s; fragment %s; report %s\n", law_title[best], frag, rpath);
  }
  for (int i = 0; i < n; ++i) {
    if (cs) fcase_free(&cs[i]);
    free(names[i]);
  }
  free(cs), free(fits);
  if (st != BW_OK) {
    fprintf(stderr, "burrow dem-fit: %s\n", err);
    return bw_cli_exit_code(st);
  }
  return 0;
}
