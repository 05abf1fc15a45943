/* app/output/output.c — JSON, plots and progress */
#define _POSIX_C_SOURCE 200809L
#include "output.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <setjmp.h>
#include <stdint.h>
#include <sys/stat.h>
#include <plplot/plplot.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

void bw_path_join(char *buf, size_t len, const char *dir, const char *name) {
  if (!dir || !*dir)
    snprintf(buf, len, "%s", name);
  else
    snprintf(buf, len, "%s/%s", dir, name);
}

bw_status bw_json_write(const cJSON *root, const char *path, char *err, size_t errlen) {
  char *text = cJSON_Print(root);
  if (!text) return bw_errorf(BW_ENOMEM, err, errlen, "%s: out of memory printing JSON", path);
  size_t n = strlen(text);
  bw_outfile f;
  bw_status st = bw_outfile_open(&f, path, err, errlen);
  if (st == BW_OK) {
    fwrite(text, 1, n, f.fp);
    fputc('\n', f.fp);
    st = bw_outfile_commit(&f, err, errlen);
  }
  cJSON_free(text);
  return st;
}

/* cJSON prints a number with 15 significant digits when they read back
 * within a relative DBL_EPSILON, which can be the neighbouring double: the
 * shortest of 15, 16 or 17 digits that reads back exactly is written instead,
 * so a file's numbers are the program's bit for bit */
cJSON *bw_json_num(cJSON *obj, const char *name, double v) {
  if (!isfinite(v)) return cJSON_AddNullToObject(obj, name);
  char buf[40];
  for (int digits = 15; digits <= 17; ++digits) {
    snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (strtod(buf, NULL) == v) break;
  }
  return cJSON_AddRawToObject(obj, name, buf);
}

cJSON *bw_spec_to_json(const bw_spec *s) {
  int n;
  const bw_key *k = bw_keys(&n);
  cJSON *root = cJSON_CreateObject(), *sec = NULL;
  const char *cur = "";
  for (int i = 0; i < n; ++i) {
    if (strcmp(cur, k[i].section) != 0) {
      cur = k[i].section;
      sec = cJSON_AddObjectToObject(root, cur);
    }
    const void *p = (const char *)s + k[i].offset;
    char buf[BW_STR_MAX];
    switch (k[i].type) {
    case BW_KEY_REAL: bw_json_num(sec, k[i].name, *(const double *)p); break;
    case BW_KEY_INT: cJSON_AddNumberToObject(sec, k[i].name, *(const int *)p); break;
    case BW_KEY_BOOL: cJSON_AddBoolToObject(sec, k[i].name, *(const int *)p); break;
    case BW_KEY_VEC3: {
      cJSON *a = cJSON_AddArrayToObject(sec, k[i].name);
      for (int c = 0; c < 3; ++c) cJSON_AddItemToArray(a, cJSON_CreateNumber(((const double *)p)[c]));
      break;
    }
    case BW_KEY_ENUM:
    case BW_KEY_STRING:
      bw_spec_format_key(s, i, buf, sizeof buf);
      cJSON_AddStringToObject(sec, k[i].name, buf);
      break;
    }
  }
  /* obstacles: name -> {key: text} */
  cJSON *obs = cJSON_AddObjectToObject(root, "obstacle");
  k = bw_obstacle_keys(&n);
  for (int j = 0; j < s->nobstacle; ++j) {
    cJSON *o = cJSON_AddObjectToObject(obs, s->obstacle[j].name);
    for (int i = 0; i < n; ++i) {
      char buf[BW_STR_MAX];
      bw_format_value(&k[i], (const char *)&s->obstacle[j] + k[i].offset, buf, sizeof buf);
      cJSON_AddStringToObject(o, k[i].name, buf);
    }
  }
  return root;
}

/* ---- plots ---- */

/* a plot's file: PLplot writes the PNG through a stream of ours into a
 * temporary created like any output (never through a link), which is
 * checked whole (PLplot reports no write error) and renamed */
typedef struct {
  char tmp[BW_TMP_PATH_MAX]; /* "" when the target is a FIFO or device */
  int fd;
} plot_page;

/* PLplot ends the process on errors it cannot return from (plexit: e.g. no
 * room for its temporary file in TMPDIR); its exit handler jumps back to the
 * page being started instead, which reports the message */
static _Thread_local sigjmp_buf *plot_jmp;
static _Thread_local char plot_msg[256];
static int on_plexit(PLCHAR_VECTOR msg) {
  snprintf(plot_msg, sizeof plot_msg, "%s", msg ? msg : "");
  if (plot_jmp) siglongjmp(*plot_jmp, 1);
  return 1;
}

/* PLplot's device on fp (w x h pixels); nonzero when PLplot gave up (its
 * message in plot_msg). Nothing here is used after the jump but the return. */
static int plot_init(FILE *fp, int w, int h) {
  sigjmp_buf jb;
  if (sigsetjmp(jb, 0)) {
    plot_jmp = NULL;
    return 1;
  }
  plot_jmp = &jb;
  plsexit(on_plexit);
  plsdev("pngcairo");
  plsfile(fp);
  plspage(0, 0, w, h, 0, 0);
  plscolbg(255, 255, 255);
  plinit();
  plot_jmp = NULL;
  return 0;
}

/* start a PNG page on a white background with black text */
static bw_status page_begin(plot_page *pg, const char *path, const bw_plot_def *d, char *err,
                            size_t errlen) {
  int w = d->width_px > 0 ? d->width_px : 900, h = d->height_px > 0 ? d->height_px : 650;
  int stream;
  pg->tmp[0] = '\0';
  pg->fd = -1;
  bw_status st = bw_outfile_target(path, &stream, err, errlen);
  if (st != BW_OK) return st;
  if (stream) {
    if ((pg->fd = open(path, O_WRONLY | O_CLOEXEC)) < 0)
      return bw_errorf(BW_EIO, err, errlen, "%s: cannot write: %s", path, strerror(errno));
  } else {
    if ((st = bw_outfile_temp_name(path, pg->tmp, sizeof pg->tmp, err, errlen)) != BW_OK ||
        (st = bw_outfile_temp_create(pg->tmp, &pg->fd, err, errlen)) != BW_OK) {
      pg->tmp[0] = '\0';
      return st;
    }
  }
  /* PLplot closes the stream it is given: a duplicate of the descriptor */
  int fd2 = dup(pg->fd);
  FILE *fp = fd2 >= 0 ? fdopen(fd2, "wb") : NULL;
  if (!fp) {
    int e = errno;
    if (fd2 >= 0) close(fd2);
    close(pg->fd);
    if (pg->tmp[0]) {
      unlink(pg->tmp);
      bw_outfile_track(pg->tmp, 0);
    }
    return bw_errorf(BW_EIO, err, errlen, "%s: cannot write: %s", path, strerror(e));
  }
  if (plot_init(fp, w, h) != 0) {
    close(pg->fd);
    if (pg->tmp[0]) {
      unlink(pg->tmp);
      bw_outfile_track(pg->tmp, 0);
    }
    size_t l = strlen(plot_msg);
    while (l > 0 && (plot_msg[l - 1] == '\n' || plot_msg[l - 1] == ' ')) plot_msg[--l] = '\0';
    return bw_errorf(BW_EIO, err, errlen, "%s: plot not written: PLplot: %s", path,
                     plot_msg[0] ? plot_msg : "failed");
  }
  plscol0(15, 0, 0, 0);    /* index 15 (white by default) becomes black text */
  plscol0(2, 230, 140, 0); /* yellow on white is unreadable: orange */
  plcol0(15);
  plschr(0, 0.85);
  return BW_OK;
}

static uint32_t be32(const unsigned char *p) {
  return (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | (uint32_t)p[3];
}

/* is the file behind fd a whole PNG: the signature, then chunks whose
 * lengths tile the file exactly up to an IEND chunk at its end (a write cut
 * short by a full disk leaves a file without its end) */
static int png_complete(int fd) {
  struct stat st;
  if (fstat(fd, &st) != 0 || st.st_size < 8 + 12 + 12 || st.st_size > (off_t)1 << 30) return 0;
  size_t n = (size_t)st.st_size;
  unsigned char *buf = malloc(n);
  if (!buf) return 0;
  size_t got = 0;
  while (got < n) {
    ssize_t r = pread(fd, buf + got, n - got, (off_t)got);
    if (r <= 0) break;
    got += (size_t)r;
  }
  int ok = got == n && memcmp(buf, "\211PNG\r\n\032\n", 8) == 0;
  size_t at = 8;
  int end = 0;
  while (ok && !end) {
    if (n - at < 12) {
      ok = 0;
      break;
    }
    size_t len = be32(buf + at);
    if (len > n - at - 12) {
      ok = 0;
      break;
    }
    end = memcmp(buf + at + 4, "IEND", 4) == 0;
    at += 12 + len;
  }
  ok = ok && end && at == n;
  free(buf);
  return ok;
}

/* finish the page: the PNG complete and synced under its final name */
static bw_status page_end(plot_page *pg, const char *path, char *err, size_t errlen) {
  plend();
  if (!pg->tmp[0]) {
    if (close(pg->fd) != 0)
      return bw_errorf(BW_EIO, err, errlen, "%s: write failed: %s", path, strerror(errno));
    return BW_OK;
  }
  if (!png_complete(pg->fd)) {
    close(pg->fd);
    unlink(pg->tmp);
    bw_outfile_track(pg->tmp, 0);
    return bw_errorf(BW_EIO, err, errlen,
                     "%s: plot not written completely (a full disk or a write error)", path);
  }
  return bw_outfile_temp_finish(pg->fd, pg->tmp, path, err, errlen);
}

static void bounds(const double *v, int n, double *lo, double *hi) {
  for (int i = 0; i < n; ++i) {
    if (!isfinite(v[i])) continue;
    if (v[i] < *lo) *lo = v[i];
    if (v[i] > *hi) *hi = v[i];
  }
}

static void pad(double *lo, double *hi) {
  if (!(*lo <= *hi)) {
    *lo = 0;
    *hi = 1;
  }
  double span = *hi - *lo, mag = fmax(fabs(*lo), fabs(*hi));
  /* a range at the rounding level of the values (a flat line) gets a visible one:
   * PLplot would otherwise try to label it with ticks 1e-18 apart */
  if (span <= 1e-9 * mag || span <= 1e-300) {
    double mid = 0.5 * (*lo + *hi);
    span = mag > 0 ? 0.1 * mag : 1.0;
    *lo = mid - 0.5 * span;
    *hi = mid + 0.5 * span;
  }
  *lo -= 0.04 * span;
  *hi += 0.04 * span;
}

/* whether series i of ns has a legend entry: labelled, not empty, and not the
 * panel's only series (at most 16 entries: the caller counts) */
static int legend_has(const bw_series *s, int ns, int i) { return ns >= 2 && s[i].n > 0 && s[i].label; }

/* the legend's entries (legend_has, at most 16); *maxlen: the longest label's
 * characters */
static int legend_entries(const bw_series *s, int ns, size_t *maxlen) {
  int nl = 0;
  *maxlen = 0;
  for (int i = 0; i < ns && nl < 16; ++i) {
    if (!legend_has(s, ns, i)) continue;
    *maxlen = strlen(s[i].label) > *maxlen ? strlen(s[i].label) : *maxlen;
    ++nl;
  }
  return nl;
}

/* whether the segment (u0, v0)-(u1, v1) meets the box [ulo, uhi] x [vlo, vhi]
 * (the segment clipped to the box's slabs, Liang-Barsky) */
static int segment_meets(double u0, double v0, double u1, double v1, const double box[4]) {
  const double d[2] = {u1 - u0, v1 - v0}, p0[2] = {u0, v0};
  double t0 = 0, t1 = 1;
  for (int k = 0; k < 2; ++k) {
    const double lo = box[2 * k], hi = box[2 * k + 1];
    if (d[k] == 0) {
      if (p0[k] < lo || p0[k] > hi) return 0;
      continue;
    }
    double ta = (lo - p0[k]) / d[k], tb = (hi - p0[k]) / d[k];
    if (ta > tb) {
      const double t = ta;
      ta = tb;
      tb = t;
    }
    t0 = fmax(t0, ta);
    t1 = fmin(t1, tb);
    if (t0 > t1) return 0;
  }
  return 1;
}

/* the cover of each inside corner of the window under a legend box w x h:
 * points and markers weigh 1e9 each, a line one per segment crossing the
 * corner (a steep line sampled sparsely crosses a corner between its points) */
static void corner_cover(const bw_series *s, int ns, const double *win, double w, double h,
                         double cover[4]) {
  const double box[4][4] = {{0.98 - w, 1, 0.98 - h, 1},
                            {0, 0.02 + w, 0.98 - h, 1},
                            {0.98 - w, 1, 0, 0.02 + h},
                            {0, 0.02 + w, 0, 0.02 + h}};
  const double sx = win[1] - win[0], sy = win[3] - win[2];
  for (int c = 0; c < 4; ++c) cover[c] = 0;
  for (int i = 0; i < ns; ++i) {
    /* points, markers and a one-point line count where they are; a line
     * counts its segments (from point k - 1 to k) */
    const int points = s[i].style == 1 || s[i].style == 3, segments = !points && s[i].n > 1;
    for (int k = segments; k < s[i].n; ++k) {
      const double u = (s[i].x[k] - win[0]) / sx, v = (s[i].y[k] - win[2]) / sy;
      const double u0 = segments ? (s[i].x[k - 1] - win[0]) / sx : u;
      const double v0 = segments ? (s[i].y[k - 1] - win[2]) / sy : v;
      if (!isfinite(u) || !isfinite(v) || !isfinite(u0) || !isfinite(v0)) continue;
      for (int c = 0; c < 4; ++c)
        if (segment_meets(u0, v0, u, v, box[c])) cover[c] += points ? 1e9 : 1;
    }
  }
}

int bw_plot_legend_place(const bw_series *s, int ns, const double win[4], double w, double h,
                         int grow, double *yhi) {
  *yhi = win[3];
  if (!(win[1] > win[0]) || !(win[3] > win[2]) || !(w > 0) || !(h > 0)) return 0;
  double cover[4];
  corner_cover(s, ns, win, w, h, cover);
  int best = 0;
  for (int c = 1; c < 4; ++c)
    if (cover[c] < cover[best]) best = c;
  if (cover[best] > 0 && grow && h < 0.5) {
    /* the data's top (the old window's) at 0.96 - h of the new one: below the
     * box's bottom edge at 0.98 - h */
    *yhi = win[2] + (win[3] - win[2]) / (0.96 - h);
    return 0;
  }
  return best;
}

/* the legend box's size as fractions of the current viewport for nl entries
 * whose longest label has maxlen characters (measured on the pages drawn: an
 * entry about 0.035 of the page high, a character about 0.011 wide, the line's
 * sample 0.1); 0 when the viewport is degenerate */
static int legend_size(int nl, size_t maxlen, double *w, double *h) {
  PLFLT vx0, vx1, vy0, vy1;
  plgvpd(&vx0, &vx1, &vy0, &vy1);
  if (!(vx1 > vx0) || !(vy1 > vy0)) return 0;
  *w = (0.10 + 0.011 * (double)maxlen) / (vx1 - vx0);
  *h = (0.025 + 0.035 * nl) / (vy1 - vy0);
  return 1;
}

/* the legend of a panel's labelled series (legend_entries) at the inside
 * corner where (0 top right, 1 top left, 2 bottom right, 3 bottom left) */
static void legend(const bw_series *s, int ns, int where) {
  static const PLINT corner[4] = {PL_POSITION_TOP | PL_POSITION_RIGHT, PL_POSITION_TOP | PL_POSITION_LEFT,
                                  PL_POSITION_BOTTOM | PL_POSITION_RIGHT,
                                  PL_POSITION_BOTTOM | PL_POSITION_LEFT};
  PLINT opt[16], lcol[16], lsty[16], scol[16], snum[16];
  PLFLT lw[16], ssc[16];
  const char *text[16], *sym[16];
  int nl = 0;
  for (int i = 0; i < ns && nl < 16; ++i) {
    if (!legend_has(s, ns, i)) continue;
    opt[nl] = s[i].style == 1 || s[i].style == 3 ? PL_LEGEND_SYMBOL : PL_LEGEND_LINE;
    lcol[nl] = s[i].color;
    lsty[nl] = s[i].style == 2 ? 2 : 1;
    lw[nl] = 1.6;
    scol[nl] = s[i].color;
    ssc[nl] = s[i].style == 3 ? 1.6 : 1.0;
    snum[nl] = s[i].style == 3 ? 1 : 3;
    sym[nl] = s[i].style == 3 ? "#(840)" : "#(210)";
    text[nl] = s[i].label;
    ++nl;
  }
  if (nl == 0) return;
  PLFLT lwid, lhei;
  PLINT tcol[16];
  for (int i = 0; i < nl; ++i) tcol[i] = 15;
  plcol0(15);
  pllegend(&lwid, &lhei, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX, corner[where] | PL_POSITION_INSIDE, 0.02, 0.02, 0.08, 0, 15, 1, 0, 0, nl, opt, 0.8, 0.9, 2.0, 0.0, tcol, text, NULL, NULL, NULL, NULL, lcol, lsty, lw, scol, ssc, snum, sym);
}

bw_status bw_plot_lines(const char *path, const bw_plot_def *d, const bw_series *s, int ns,
                        char *err, size_t errlen) {
  double xlo = INFINITY, xhi = -INFINITY, ylo = INFINITY, yhi = -INFINITY;
  for (int i = 0; i < ns; ++i) {
    bounds(s[i].x, s[i].n, &xlo, &xhi);
    bounds(s[i].y, s[i].n, &ylo, &yhi);
  }
  pad(&xlo, &xhi);
  pad(&ylo, &yhi);
  if (d->min_yspan > 0 && yhi - ylo < d->min_yspan) {
    double mid = 0.5 * (ylo + yhi);
    ylo = mid - 0.5 * d->min_yspan;
    yhi = mid + 0.5 * d->min_yspan;
  }
  if (d->equal_aspect) {
    /* a nearly straight path: widen the short side so the page keeps a usable
     * height (PLplot refuses viewports thinner than its margins) */
    double sx = xhi - xlo, sy = yhi - ylo, lo_ratio = 0.2;
    if (sy < lo_ratio * sx) {
      double mid = 0.5 * (ylo + yhi);
      ylo = mid - 0.5 * lo_ratio * sx;
      yhi = mid + 0.5 * lo_ratio * sx;
    } else if (sx < lo_ratio * sy) {
      double mid = 0.5 * (xlo + xhi);
      xlo = mid - 0.5 * lo_ratio * sy;
      xhi = mid + 0.5 * lo_ratio * sy;
    }
  }
  plot_page pg;
  bw_status pst = page_begin(&pg, path, d, err, errlen);
  if (pst != BW_OK) return pst;
  pladv(0);
  plvsta();
  if (d->equal_aspect) {
    plvpas(0.1, 0.95, 0.12, 0.9, (yhi - ylo) / (xhi - xlo));
  } else {
    plvpor(0.1, 0.95, 0.12, 0.9);
  }
  /* the legend at the corner hiding the least of the series; when every corner
   * hides some (a curve through all four), the window grows upward until the
   * legend's height above the data is free, so the legend hides nothing (not
   * for equal-aspect pages, whose window is the path's own) */
  size_t maxlen;
  const int nl = legend_entries(s, ns, &maxlen);
  int where = 0;
  double lw, lh;
  if (nl > 0 && legend_size(nl, maxlen, &lw, &lh)) {
    const double win0[4] = {xlo, xhi, ylo, yhi};
    where = bw_plot_legend_place(s, ns, win0, lw, lh, !d->equal_aspect, &yhi);
  }
  plwind(xlo, xhi, ylo, yhi);
  plcol0(7);
  plbox("g", 0, 0, "g", 0, 0);
  plcol0(15);
  plbox("bcnst", 0, 0, "bcnstv", 0, 0);
  pllab(d->xlabel, d->ylabel, d->title);
  for (int i = 0; i < ns; ++i) {
    if (s[i].n <= 0) continue;
    plcol0(s[i].color);
    if (s[i].style == 1) {
      plstring(s[i].n, s[i].x, s[i].y, "#(210)");
    } else if (s[i].style == 3) {
      plschr(0, 1.6);
      plstring(s[i].n, s[i].x, s[i].y, "#(840)");
      plschr(0, 0.85); /* the page's (page_begin) */
    } else {
      pllsty(s[i].style == 2 ? 2 : 1);
      plwidth(1.6);
      plline(s[i].n, s[i].x, s[i].y);
      pllsty(1);
      plwidth(1.0);
    }
  }
  legend(s, ns, where);
  return page_end(&pg, path, err, errlen);
}

bw_status bw_plot_lines3d(const char *path, const bw_plot_def *d, const char *zlabel,
                          const bw_series3 *s, int ns, double alt_deg, double az_deg, char *err,
                          size_t errlen) {
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (int i = 0; i < ns; ++i) {
    bounds(s[i].x, s[i].n, &lo[0], &hi[0]);
    bounds(s[i].y, s[i].n, &lo[1], &hi[1]);
    bounds(s[i].z, s[i].n, &lo[2], &hi[2]);
  }
  /* the same scale on the three axes: a cube around the paths, so a turn
   * looks as sharp as it is and a climb as steep */
  double span = 0;
  for (int k = 0; k < 3; ++k) {
    pad(&lo[k], &hi[k]);
    span = fmax(span, hi[k] - lo[k]);
  }
  for (int k = 0; k < 3; ++k) {
    double mid = 0.5 * (lo[k] + hi[k]);
    lo[k] = mid - 0.5 * span;
    hi[k] = mid + 0.5 * span;
  }
  plot_page pg;
  bw_status pst = page_begin(&pg, path, d, err, errlen);
  if (pst != BW_OK) return pst;
  pladv(0);
  plvpor(0.0, 1.0, 0.0, 0.92);
  plwind(-1.0, 1.0, -0.9, 1.5);
  plw3d(1.0, 1.0, 1.0, lo[0], hi[0], lo[1], hi[1], lo[2], hi[2], alt_deg, az_deg);
  plcol0(15);
  plbox3("bnstu", d->xlabel, 0, 0, "bnstu", d->ylabel, 0, 0, "bcdmnstuv", zlabel, 0, 0);
  bw_series leg[16];
  int nl = 0;
  for (int i = 0; i < ns; ++i) {
    if (s[i].n <= 0) continue;
    plcol0(s[i].color);
    pllsty(s[i].style == 2 ? 2 : 1);
    plwidth(1.6);
    plline3(s[i].n, s[i].x, s[i].y, s[i].z);
    pllsty(1);
    plwidth(1.0);
    /* the start of each path marked */
    plpoin3(1, s[i].x, s[i].y, s[i].z, 4);
    if (nl < 16) leg[nl++] = (bw_series){s[i].x, s[i].y, s[i].n, s[i].label, s[i].color, s[i].style};
  }
  plvpor(0.1, 0.95, 0.12, 0.9);
  legend(leg, nl, 0);
  plcol0(15);
  plmtex("t", 1.0, 0.5, 0.5, d->title);
  return page_end(&pg, path, err, errlen);
}

bw_status bw_plot_map(const char *path, const bw_plot_def *d, const double *x, int nx,
                      const double *y, int ny, const double *z, const unsigned char *mark,
                      const char *zlabel, char *err, size_t errlen) {
  if (nx < 2 || ny < 2)
    return bw_errorf(BW_EINPUT, err, errlen, "%s: a map needs at least 2 x 2 points", path);
  /* each sign scaled to its own extreme, white at 0: forward speeds of a few
   * mm/s beside backward ones of 90 mm/s still show red (a side with no data
   * borrows the other's scale) */
  double zpos = 0, zneg = 0;
  for (int i = 0; i < nx * ny; ++i)
    if (isfinite(z[i])) {
      if (z[i] > zpos) zpos = z[i];
      if (-z[i] > zneg) zneg = -z[i];
    }
  if (zpos == 0) zpos = zneg > 0 ? zneg : 1;
  if (zneg == 0) zneg = zpos;
  PLFLT **zz;
  plAlloc2dGrid(&zz, nx, ny);
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) zz[i][j] = isfinite(z[i * ny + j]) ? z[i * ny + j] : NAN;
  PLcGrid grid;
  grid.xg = (PLFLT *)x;
  grid.yg = (PLFLT *)y;
  grid.nx = nx;
  grid.ny = ny;
  grid.zg = NULL;
  /* 21 shades: 10 per sign and one straddling 0 (white, so a zero reads as
   * neither sign) */
  enum { NLEV = 22 };
  PLFLT lev[NLEV];
  const double h = 0.5 * (NLEV - 1);
  for (int i = 0; i < NLEV; ++i) lev[i] = i < NLEV / 2 ? -zneg * (h - i) / h : zpos * (i - h) / h;

  plot_page pg;
  bw_status pst = page_begin(&pg, path, d, err, errlen);
  if (pst != BW_OK) {
    plFree2dGrid(zz, nx, ny);
    return pst;
  }
  PLFLT pos[3] = {0, 0.5, 1}, r[3] = {0.1, 1, 0.8}, g[3] = {0.2, 1, 0.1}, b[3] = {0.8, 1, 0.1};
  plscmap1l(1, 3, pos, r, g, b, NULL);
  pladv(0);
  plvpor(0.1, 0.8, 0.12, 0.9);
  plwind(x[0], x[nx - 1], y[0], y[ny - 1]);
  plshades((const PLFLT *const *)zz, nx, ny, NULL, x[0], x[nx - 1], y[0], y[ny - 1], lev, NLEV,
           0.0, 0, 0.0, plfill, 1, pltr1, &grid);
  plcol0(15);
  plwidth(2.0);
  PLFLT zero[1] = {0};
  plcont((const PLFLT *const *)zz, nx, ny, 1, nx, 1, ny, zero, 1, pltr1, &grid);
  plwidth(1.0);
  if (mark) {
    for (int i = 0; i < nx; ++i)
      for (int j = 0; j < ny; ++j) {
        if (!mark[i * ny + j]) continue;
        PLFLT px = x[i], py = y[j];
        plcol0(mark[i * ny + j] == 2 ? 15 : 7);
        plstring(1, &px, &py, mark[i * ny + j] == 2 ? "#(228)" : "#(210)");
      }
  }
  plcol0(15);
  plbox("bcnst", 0, 0, "bcnstv", 0, 0);
  pllab(d->xlabel, d->ylabel, d->title);
  /* colour bar */
  PLFLT cw, ch;
  PLINT lab_opts[1] = {PL_COLORBAR_LABEL_RIGHT};
  const char *labels[1] = {zlabel ? zlabel : ""};
  PLINT axis_opts_n = 1;
  const char *axis_opts[1] = {"bcvtm"};
  PLFLT ticks[1] = {0};
  PLINT subticks[1] = {0};
  PLINT nvals[1] = {NLEV};
  const PLFLT *vals[1] = {lev};
  /* ticks by value (the two signs' shades differ in width): shade labels would
   * crowd the smaller sign's */
  plcolorbar(&cw, &ch, PL_COLORBAR_SHADE, PL_POSITION_RIGHT, 0.03, 0.0,
             0.04, 0.78, 0, 15, 1, 0.0, 0.0, 0, 1.0, 1, lab_opts, labels, axis_opts_n, axis_opts,
             ticks, subticks, nvals, vals);
  plFree2dGrid(zz, nx, ny);
  return page_end(&pg, path, err, errlen);
}

/* ---- progress ---- */

void bw_progress_begin(bw_progress *p, double total, const char *unit, int force) {
  memset(p, 0, sizeof *p);
  p->total = total;
  p->unit = unit;
  p->start_wall = p->last_wall = bw_wall_time();
  p->enabled = force || isatty(STDERR_FILENO);
}

void bw_progress_update(bw_progress *p, double done) {
  if (!p->enabled) return;
  double now = bw_wall_time();
  if (now - p->start_wall < 2.0 || now - p->last_wall < 0.2) return;
  p->last_wall = now;
  double frac = p->total > 0 ? done / p->total : 1.0;
  if (frac > 1) frac = 1;
  double el = now - p->start_wall, eta = frac > 0 ? el * (1 - frac) / frac : 0;
  char bar[31];
  int fill = (int)(frac * 30);
  for (int i = 0; i < 30; ++i) bar[i] = i < fill ? '#' : '.';
  bar[30] = '\0';
  if (strcmp(p->unit, "s") == 0)
    fprintf(stderr, "\r[%s] %5.1f%%  t = %.2f / %.2f s  realtime x%.2f  ETA %.0f s   ", bar,
            100 * frac, done, p->total, el > 0 ? done / el : 0.0, eta);
  else
    fprintf(stderr, "\r[%s] %5.1f%%  %.0f / %.0f %s  ETA %.0f s   ", bar, 100 * frac, done,
            p->total, p->unit, eta);
  fflush(stderr);
  p->shown = 1;
}

void bw_progress_end(bw_progress *p) {
  if (p->shown) fputc('\n', stderr);
  p->shown = 0;
}
