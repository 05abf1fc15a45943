/* media/rft_table.c — RFT coefficients measured by plates: the table of
 * stresses per unit depth, its CSV file, and Li et al.'s Fourier form fitted
 * to it by linear least squares (media.h) */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_multifit.h>

#include "media.h"

static const char *const header =
    "beta_deg,gamma_deg,depth_m,alpha_x_n_cm3,alpha_z_n_cm3,alpha_x_sd_n_cm3,alpha_z_sd_n_cm3";

bw_status bw_rft_table_add(bw_rft_table *t, double beta_rad, double gamma_rad, double depth_m,
                           double alpha_x, double alpha_z, double alpha_x_sd, double alpha_z_sd,
                           char *err, size_t errlen) {
  if (!t) return bw_errorf(BW_EINPUT, err, errlen, "rft table: NULL");
  if (t->n == t->cap) {
    int cap = t->cap > 0 ? 2 * t->cap : 64;
    double **col[7] = {&t->beta_rad, &t->gamma_rad, &t->depth_m,   &t->alpha_x,
                       &t->alpha_z,  &t->alpha_x_sd, &t->alpha_z_sd};
    for (int k = 0; k < 7; ++k) {
      double *p = realloc(*col[k], sizeof(double) * (size_t)cap);
      if (!p) return bw_errorf(BW_ENOMEM, err, errlen, "rft table: out of memory at %d rows", cap);
      *col[k] = p;
    }
    t->cap = cap;
  }
  const int i = t->n++;
  t->beta_rad[i] = beta_rad;
  t->gamma_rad[i] = gamma_rad;
  t->depth_m[i] = depth_m;
  t->alpha_x[i] = alpha_x;
  t->alpha_z[i] = alpha_z;
  t->alpha_x_sd[i] = alpha_x_sd;
  t->alpha_z_sd[i] = alpha_z_sd;
  return BW_OK;
}

void bw_rft_table_free(bw_rft_table *t) {
  if (!t) return;
  free(t->beta_rad);
  free(t->gamma_rad);
  free(t->depth_m);
  free(t->alpha_x);
  free(t->alpha_z);
  free(t->alpha_x_sd);
  free(t->alpha_z_sd);
  memset(t, 0, sizeof *t);
}

/* the basis of α_z (5 functions) and of α_x (4) at (β, γ) */
static void basis_z(double b, double g, double out[5]) {
  out[0] = 1.0;
  out[1] = cos(2 * b);
  out[2] = sin(2 * b + g);
  out[3] = sin(g);
  out[4] = sin(-2 * b + g);
}
static void basis_x(double b, double g, double out[4]) {
  out[0] = cos(2 * b + g);
  out[1] = cos(g);
  out[2] = cos(-2 * b + g);
  out[3] = sin(2 * b);
}

/* a plate moving in its own plane (its normal (sin b, 0, -cos b) normal to
 * the velocity (cos g, 0, -sin g)): its stress is its edges', not a face's */
static int edge_on(double b, double g) { return fabs(sin(b + g)) < 1e-9; }

/* the rows the fit uses (bw_rft_coeffs_fit) */
static int fitted_rows(const bw_rft_table *t) {
  int m = 0;
  for (int i = 0; i < t->n; ++i) m += !edge_on(t->beta_rad[i], t->gamma_rad[i]);
  return m;
}

/* one least-squares fit of column y on p basis functions over the rows that
 * are not edge-on, each weighing the same (bw_rft_coeffs_fit) */
static bw_status fit_one(const bw_rft_table *t, int p, const double *y, double *coef, double *rms,
                         const char *what, char *err, size_t errlen) {
  const size_t n = (size_t)fitted_rows(t);
  gsl_matrix *X = gsl_matrix_alloc(n, (size_t)p);
  gsl_vector *Y = gsl_vector_alloc(n), *c = gsl_vector_alloc((size_t)p);
  gsl_matrix *cov = gsl_matrix_alloc((size_t)p, (size_t)p);
  gsl_multifit_linear_workspace *ws = gsl_multifit_linear_alloc(n, (size_t)p);
  bw_status st = BW_OK;
  if (!X || !Y || !c || !cov || !ws) {
    st = bw_errorf(BW_ENOMEM, err, errlen, "rft fit: out of memory");
    goto out;
  }
  for (size_t i = 0, r = 0; i < (size_t)t->n; ++i) {
    if (edge_on(t->beta_rad[i], t->gamma_rad[i])) continue;
    double f[5];
    if (p == 5) basis_z(t->beta_rad[i], t->gamma_rad[i], f);
    else basis_x(t->beta_rad[i], t->gamma_rad[i], f);
    for (int k = 0; k < p; ++k) gsl_matrix_set(X, r, (size_t)k, f[k]);
    gsl_vector_set(Y, r++, y[i]);
  }
  /* the rank the rows give (SVD inside: a basis they do not determine shows
   * as a rank below p) */
  size_t rank = 0;
  double chisq = 0.0;
  gsl_error_handler_t *old = gsl_set_error_handler_off();
  int rc = gsl_multifit_linear_tsvd(X, Y, 1e-12, c, cov, &chisq, &rank, ws);
  gsl_set_error_handler(old);
  if (rc != GSL_SUCCESS) {
    st = bw_errorf(BW_EINPUT, err, errlen, "rft fit: %s: %s", what, gsl_strerror(rc));
    goto out;
  }
  if (rank < (size_t)p) {
    st = bw_errorf(BW_EINPUT, err, errlen,
                   "rft fit: %s: the %d rows determine %zu of its %d coefficients (angles "
                   "spread too little)",
                   what, t->n, rank, p);
    goto out;
  }
  double ss = 0.0;
  for (size_t i = 0; i < (size_t)t->n; ++i) {
    if (edge_on(t->beta_rad[i], t->gamma_rad[i])) continue;
    double f[5], m = 0.0;
    if (p == 5) basis_z(t->beta_rad[i], t->gamma_rad[i], f);
    else basis_x(t->beta_rad[i], t->gamma_rad[i], f);
    for (int k = 0; k < p; ++k) m += f[k] * gsl_vector_get(c, (size_t)k);
    ss += (y[i] - m) * (y[i] - m);
  }
  if (rms) *rms = sqrt(ss / (double)n);
  for (int k = 0; k < p; ++k) coef[k] = gsl_vector_get(c, (size_t)k);
out:
  gsl_multifit_linear_free(ws);
  gsl_matrix_free(cov);
  gsl_vector_free(c);
  gsl_vector_free(Y);
  gsl_matrix_free(X);
  return st;
}

bw_status bw_rft_coeffs_fit(const bw_rft_table *t, bw_rft_coeffs *out, double *rms_x,
                            double *rms_z, char *err, size_t errlen) {
  if (!t || !out) return bw_errorf(BW_EINPUT, err, errlen, "rft fit: NULL");
  const int m = fitted_rows(t);
  if (m < 5)
    return bw_errorf(BW_EINPUT, err, errlen,
                     "rft fit: %d rows not edge-on (of %d), at least 5 needed", m, t->n);
  double z[5], x[4];
  bw_status st = fit_one(t, 5, t->alpha_z, z, rms_z, "alpha_z", err, errlen);
  if (st == BW_OK) st = fit_one(t, 4, t->alpha_x, x, rms_x, "alpha_x", err, errlen);
  if (st != BW_OK) return st;
  out->a00 = z[0];
  out->a10 = z[1];
  out->b11 = z[2];
  out->b01 = z[3];
  out->bm11 = z[4];
  out->c11 = x[0];
  out->c01 = x[1];
  out->cm11 = x[2];
  out->d10 = x[3];
  return BW_OK;
}

bw_status bw_rft_table_write(const char *path, const bw_rft_table *t, const char *what, char *err,
                             size_t errlen) {
  if (!path || !t) return bw_errorf(BW_EINPUT, err, errlen, "rft table: NULL");
  bw_rft_coeffs c;
  double rx = NAN, rz = NAN;
  int fitted = bw_rft_coeffs_fit(t, &c, &rx, &rz, NULL, 0) == BW_OK;
  bw_outfile f;
  bw_status st = bw_outfile_open(&f, path, err, errlen);
  if (st != BW_OK) return st;
  fprintf(f.fp, "# burrow RFT coefficient table: stress per unit depth of a plate at attack angle\n"
                "# beta and intrusion angle gamma (gamma > 0 downward), N/cm^3 at zeta = 1\n");
  if (what && *what) fprintf(f.fp, "# %s\n", what);
  if (fitted)
    fprintf(f.fp,
            "# Li et al. 2013's Fourier form fitted (medium.rft_coefficients reads this file and\n"
            "# refits): a00 %.6g a10 %.6g b11 %.6g b01 %.6g bm11 %.6g; c11 %.6g c01 %.6g "
            "cm11 %.6g d10 %.6g; rms alpha_x %.3g alpha_z %.3g\n",
            c.a00, c.a10, c.b11, c.b01, c.bm11, c.c11, c.c01, c.cm11, c.d10, rx, rz);
  fprintf(f.fp, "%s\n", header);
  for (int i = 0; i < t->n; ++i)
    fprintf(f.fp, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", t->beta_rad[i] / BW_DEG,
            t->gamma_rad[i] / BW_DEG, t->depth_m[i], t->alpha_x[i], t->alpha_z[i],
            t->alpha_x_sd[i], t->alpha_z_sd[i]);
  return bw_outfile_commit(&f, err, errlen);
}

/* one CSV field as a finite double; *p advanced past it and its comma */
static int field(char **p, double *out) {
  char *end;
  errno = 0;
  *out = strtod(*p, &end);
  if (end == *p || errno == ERANGE || !isfinite(*out)) return 0;
  while (*end == ' ' || *end == '\t') ++end;
  if (*end == ',') ++end;
  else if (*end != '\0') return 0;
  *p = end;
  return 1;
}

bw_status bw_rft_table_read(const char *path, bw_rft_table *t, char *err, size_t errlen) {
  if (!path || !t) return bw_errorf(BW_EINPUT, err, errlen, "rft table: NULL");
  memset(t, 0, sizeof *t);
  FILE *fp = fopen(path, "r");
  if (!fp) return bw_errorf(BW_EIO, err, errlen, "%s: cannot read: %s", path, strerror(errno));
  static const char *const col[7] = {"beta_deg",      "gamma_deg",        "depth_m",
                                     "alpha_x_n_cm3", "alpha_z_n_cm3",    "alpha_x_sd_n_cm3",
                                     "alpha_z_sd_n_cm3"};
  char line[512];
  int lineno = 0, have_header = 0;
  bw_status st = BW_OK;
  while (fgets(line, sizeof line, fp)) {
    ++lineno;
    size_t len = strlen(line);
    if (len == sizeof line - 1 && line[len - 1] != '\n') {
      st = bw_errorf(BW_EINPUT, err, errlen, "%s:%d: line longer than %zu bytes", path, lineno,
                     sizeof line - 2);
      break;
    }
    while (len > 0 && (line[len - 1] == '\n' || line[len - 1] == '\r')) line[--len] = '\0';
    char *p = line;
    while (*p == ' ' || *p == '\t') ++p;
    if (*p == '\0' || *p == '#') continue;
    if (!have_header) {
      if (strcmp(p, header) != 0) {
        st = bw_errorf(BW_EINPUT, err, errlen, "%s:%d: expected the header row '%s'", path, lineno,
                       header);
        break;
      }
      have_header = 1;
      continue;
    }
    double v[7];
    int k = 0;
    for (; k < 7; ++k)
      if (!field(&p, &v[k])) break;
    if (k < 7 || *p != '\0') {
      st = bw_errorf(BW_EINPUT, err, errlen, "%s:%d: %s: expected a finite number%s", path,
                     lineno, col[k < 7 ? k : 6], k < 7 ? "" : " and the end of the row");
      break;
    }
    const char *bad = !(fabs(v[0]) <= 90.0) ? "beta_deg: must be within [-90, 90]"
                      : !(fabs(v[1]) <= 90.0) ? "gamma_deg: must be within [-90, 90]"
                      : !(v[2] > 0.0)        ? "depth_m: must be > 0"
                      : !(v[5] >= 0.0)       ? "alpha_x_sd_n_cm3: must be >= 0"
                      : !(v[6] >= 0.0)       ? "alpha_z_sd_n_cm3: must be >= 0"
                                             : NULL;
    if (bad) {
      st = bw_errorf(BW_EINPUT, err, errlen, "%s:%d: %s", path, lineno, bad);
      break;
    }
    if ((st = bw_rft_table_add(t, v[0] * BW_DEG, v[1] * BW_DEG, v[2], v[3], v[4], v[5], v[6], err,
                               errlen)) != BW_OK)
      break;
  }
  if (st == BW_OK && ferror(fp)) st = bw_errorf(BW_EIO, err, errlen, "%s: read error", path);
  if (st == BW_OK && !have_header)
    st = bw_errorf(BW_EINPUT, err, errlen, "%s: no header row '%s'", path, header);
  fclose(fp);
  if (st != BW_OK) bw_rft_table_free(t);
  return st;
}
