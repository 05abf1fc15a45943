/* app/scenario/scenario.c — loading, overriding and validating scenario files.
 *
 * INI parsing is libinih's; this file wraps its fgets-like reader to count
 * lines (Debian builds inih without line numbers in the handler), to reject
 * binary data and over-long lines instead of silently splitting them, and
 * to tell continuation lines (which append to string keys) from duplicated
 * keys. */
#define _XOPEN_SOURCE 700 /* realpath */
#include "scenario.h"

#include <ctype.h>
#include <errno.h>
#include <ini.h>
#include <limits.h>
#include <sys/stat.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#define FIELD_PTR(s, k) ((char *)(s) + (k)->offset)

int bw_key_choice(const bw_key *k, const char *value) {
  /* names first (their position is the value), then aliases "old=name" */
  int idx = 0, found = -1;
  const char *c = k->choices;
  size_t vl = strlen(value);
  while (*c) {
    const char *bar = strchr(c, '|');
    size_t cl = bar ? (size_t)(bar - c) : strlen(c);
    const char *eq = memchr(c, '=', cl);
    if (!eq) {
      if (cl == vl && strncmp(c, value, cl) == 0) found = idx;
      ++idx;
    } else if ((size_t)(eq - c) == vl && strncmp(c, value, vl) == 0) {
      char name[64];
      snprintf(name, sizeof name, "%.*s", (int)(cl - (size_t)(eq - c) - 1), eq + 1);
      return bw_key_choice(k, name);
    }
    c += cl + (bar ? 1 : 0);
  }
  return found;
}

static bw_status set_key(bw_spec *s, int key, const char *value, int file_idx, int line,
                         char *err, size_t errlen);

void bw_spec_default(bw_spec *s) {
  int n;
  const bw_key *k = bw_keys(&n);
  memset(s, 0, sizeof *s);
  for (int i = 0; i < n; ++i) {
    char err[64];
    if (k[i].def[0] == '\0' && k[i].type == BW_KEY_REAL) {
      *(double *)FIELD_PTR(s, &k[i]) = NAN; /* unset: derived at compile time */
      continue;
    }
    set_key(s, i, k[i].def, 0, 0, err, sizeof err);
    s->set[i] = 0;
    s->origin[i].file = 0;
  }
}

int bw_key_find(const char *section, const char *name) {
  int n;
  const bw_key *k = bw_keys(&n);
  for (int i = 0; i < n; ++i)
    if (strcmp(k[i].section, section) == 0 && strcmp(k[i].name, name) == 0) return i;
  return -1;
}

/* Levenshtein distance, capped strings */
static int edit_distance(const char *a, const char *b) {
  int la = (int)strlen(a), lb = (int)strlen(b);
  if (la > 63) la = 63;
  if (lb > 63) lb = 63;
  int d[64][64];
  for (int i = 0; i <= la; ++i) d[i][0] = i;
  for (int j = 0; j <= lb; ++j) d[0][j] = j;
  for (int i = 1; i <= la; ++i)
    for (int j = 1; j <= lb; ++j) {
      int c = d[i - 1][j - 1] + (a[i - 1] != b[j - 1]);
      if (d[i - 1][j] + 1 < c) c = d[i - 1][j] + 1;
      if (d[i][j - 1] + 1 < c) c = d[i][j - 1] + 1;
      d[i][j] = c;
    }
  return d[la][lb];
}

const char *bw_key_suggest(const char *section, const char *name) {
  static _Thread_local char best[160];
  char want[160];
  snprintf(want, sizeof want, "%s.%s", section, name);
  int n, bestd = 1 << 30;
  const bw_key *k = bw_keys(&n);
  for (int i = 0; i < n; ++i) {
    char full[160];
    snprintf(full, sizeof full, "%s.%s", k[i].section, k[i].name);
    /* a right name in the wrong section is the likeliest slip */
    int d = edit_distance(want, full) - (strcmp(k[i].name, name) == 0 ? 8 : 0);
    if (d < bestd) {
      bestd = d;
      snprintf(best, sizeof best, "%s", full);
    }
  }
  return best;
}

static const char *origin_file(const bw_spec *s, int key) {
  int f = s->origin[key].file;
  return f > 0 ? s->files[f - 1] : NULL;
}

static void where(char *buf, size_t len, const char *file, int line) {
  if (file && line > 0)
    snprintf(buf, len, "%s:%d", file, line);
  else if (file)
    snprintf(buf, len, "%s", file);
  else
    snprintf(buf, len, "--set");
}

static int is_blank(const char *v) {
  while (*v && isspace((unsigned char)*v)) ++v;
  return *v == '\0';
}

static const char *range_text(const bw_key *k, char *buf, size_t len) {
  int has_lo = !(k->lo > k->hi) && isfinite(k->lo);
  int has_hi = !(k->lo > k->hi) && isfinite(k->hi);
  if (has_lo && has_hi)
    snprintf(buf, len, "in %s%g, %g%s", k->lo_open ? "(" : "[", k->lo, k->hi, k->hi_open ? ")" : "]");
  else if (has_lo)
    snprintf(buf, len, "%s %g", k->lo_open ? ">" : ">=", k->lo);
  else if (has_hi)
    snprintf(buf, len, "%s %g", k->hi_open ? "<" : "<=", k->hi);
  else
    buf[0] = '\0';
  return buf;
}

static int in_range(const bw_key *k, double v) {
  if (k->lo > k->hi) return 1;
  if (k->lo_open ? !(v > k->lo) : !(v >= k->lo)) return 0;
  if (k->hi_open ? !(v < k->hi) : !(v <= k->hi)) return 0;
  return 1;
}

/* parse value as key k into p; `section` names the section in messages */
static bw_status parse_value(const bw_key *k, const char *section, void *p, const char *value,
                             const char *at, char *err, size_t errlen) {
  char rng[96];
  char *end = NULL;
  switch (k->type) {
  case BW_KEY_VEC3: {
    double v[3];
    const char *q = value;
    for (int i = 0; i < 3; ++i) {
      errno = 0;
      v[i] = strtod(q, &end);
      if (end == q || errno == ERANGE || !isfinite(v[i]))
        return bw_errorf(BW_EINPUT, err, errlen, "%s: %s.%s = %s: expected three finite numbers x, y, z (%s)",
                         at, section, k->name, value, k->unit[0] ? k->unit : "dimensionless");
      q = end;
      while (isspace((unsigned char)*q)) ++q;
      if (i < 2 && *q++ != ',')
        return bw_errorf(BW_EINPUT, err, errlen, "%s: %s.%s = %s: expected three numbers x, y, z",
                         at, section, k->name, value);
      if (!in_range(k, v[i]))
        return bw_errorf(BW_EINPUT, err, errlen, "%s: %s.%s = %s: each must be %s", at, section,
                         k->name, value, range_text(k, rng, sizeof rng));
    }
    if (*q)
      return bw_errorf(BW_EINPUT, err, errlen, "%s: %s.%s = %s: expected three numbers x, y, z",
                       at, section, k->name, value);
    memcpy(p, v, sizeof v);
    break;
  }
  case BW_KEY_REAL: {
    if (is_blank(value))
      return bw_errorf(BW_EINPUT, err, errlen, "%s: %s.%s = %s: expected a real number%s%s", at,
                       section, k->name, value, *range_text(k, rng, sizeof rng) ? " " : "", rng);
    errno = 0;
    double v = strtod(value, &end);
    while (end && isspace((unsigned char)*end)) ++end;
    /* an underflow (4.9e-324, 1e-400) is a number: the range and the checks
     * between keys judge it; an overflow (1e999) is not a real number */
    if (end == value || *end != '\0' || (errno == ERANGE && fabs(v) >= 1.0))
      return bw_errorf(BW_EINPUT, err, errlen, "%s: %s.%s = %s: expected a real number (%s)", at,
                       section, k->name, value, k->unit[0] ? k->unit : "dimensionless");
    if (!isfinite(v))
      return bw_errorf(BW_EINPUT, err, errlen, "%s: %s.%s = %s: must be a finite number", at,
                       section, k->name, value);
    if (!in_range(k, v))
      return bw_errorf(BW_EINPUT, err, errlen, "%s: %s.%s = %s: must be %s", at, section,
                       k->name, value, range_text(k, rng, sizeof rng));
    *(double *)p = v;
    break;
  }
  case BW_KEY_INT: {
    errno = 0;
    long v = strtol(value, &end, 10);
    while (end && isspace((unsigned char)*end)) ++end;
    if (is_blank(value) || end == value || *end != '\0' || errno == ERANGE || v > INT_MAX ||
        v < INT_MIN)
      return bw_errorf(BW_EINPUT, err, errlen, "%s: %s.%s = %s: expected an integer", at,
                       section, k->name, value);
    if (!in_range(k, (double)v))
      return bw_errorf(BW_EINPUT, err, errlen, "%s: %s.%s = %s: must be %s", at, section,
                       k->name, value, range_text(k, rng, sizeof rng));
    *(int *)p = (int)v;
    break;
  }
  case BW_KEY_BOOL: {
    static const char *yes[] = {"true", "yes", "on", "1"}, *no[] = {"false", "no", "off", "0"};
    int v = -1;
    for (int i = 0; i < 4; ++i) {
      if (strcmp(value, yes[i]) == 0) v = 1;
      if (strcmp(value, no[i]) == 0) v = 0;
    }
    if (v < 0)
      return bw_errorf(BW_EINPUT, err, errlen, "%s: %s.%s = %s: expected true or false", at,
                       section, k->name, value);
    *(int *)p = v;
    break;
  }
  case BW_KEY_ENUM: {
    int found = bw_key_choice(k, value);
    if (found < 0)
      return bw_errorf(BW_EINPUT, err, errlen, "%s: %s.%s = %s: expected one of %s", at,
                       section, k->name, value, k->choices);
    *(int *)p = found;
    break;
  }
  case BW_KEY_STRING:
    if (strlen(value) >= k->size)
      return bw_errorf(BW_EINPUT, err, errlen, "%s: %s.%s: value is %zu bytes, longer than %zu",
                       at, section, k->name, strlen(value), k->size - 1);
    snprintf((char *)p, k->size, "%s", value);
    break;
  }
  return BW_OK;
}

static bw_status set_key(bw_spec *s, int key, const char *value, int file_idx, int line,
                         char *err, size_t errlen) {
  const char *file = file_idx > 0 ? s->files[file_idx - 1] : NULL;
  int n;
  const bw_key *k = &bw_keys(&n)[key];
  char at[1200];
  where(at, sizeof at, file, line);
  /* a mesh named in a scenario file is relative to that file (as a sweep's
   * base is), not to the current folder; from --set, to the current folder */
  char joined[2 * BW_STR_MAX];
  if (file && k->type == BW_KEY_STRING && strcmp(k->section, "robot") == 0 &&
      (strcmp(k->name, "mesh") == 0 || strcmp(k->name, "tip_mesh") == 0) && value[0] &&
      value[0] != '/') {
    /* made absolute, so that a scenario written back out (summary.json, a
     * sweep point, a DEM case) still names the same file wherever it is read */
    char dir[BW_STR_MAX], *abs;
    const char *slash = strrchr(file, '/');
    snprintf(dir, sizeof dir, "%.*s", slash ? (int)(slash - file) : 1, slash ? file : ".");
    if (!dir[0]) snprintf(dir, sizeof dir, "/");
    if ((abs = realpath(dir, NULL))) {
      snprintf(joined, sizeof joined, "%s/%s", abs, value);
      free(abs);
      value = joined;
    }
  }
  bw_status st = parse_value(k, k->section, FIELD_PTR(s, k), value, at, err, errlen);
  if (st != BW_OK) return st;
  s->set[key] = 1;
  s->origin[key].file = file_idx;
  s->origin[key].line = line;
  return BW_OK;
}

bw_status bw_spec_set_key(bw_spec *s, int key, const char *value, const char *file, int line,
                          char *err, size_t errlen) {
  int idx = -1;
  if (file) {
    for (int i = 0; i < s->nfiles; ++i)
      if (strcmp(s->files[i], file) == 0) idx = i + 1;
    if (idx < 0) {
      if (s->nfiles == (int)(sizeof s->files / sizeof s->files[0]))
        return bw_errorf(BW_EINPUT, err, errlen, "%s: too many scenario files layered", file);
      snprintf(s->files[s->nfiles], sizeof s->files[0], "%s", file);
      idx = ++s->nfiles;
    }
  }
  return set_key(s, key, value, idx, line, err, errlen);
}

/* ---- the loader ---- */

typedef struct {
  FILE *fp;
  const char *path;
  int file_idx;       /* index of path in the spec's file list */
  int line;           /* line number of the line last handed to inih */
  int continuation;   /* that line starts with blanks (a continuation line) */
  int bad;            /* reader stopped: message in err */
  int nkeys;          /* keys seen */
  int first_line[128]; /* line where each key was first set in this file */
  int last_key;       /* key of the previous name = value line, or -1 */
  int fail_line;      /* line where the handler first failed (0 = none) */
  /* the last key of an extra or obstacle section, for continuation lines */
  char xsec[160], xname[160];
  int xline;
  char xval[BW_STR_MAX];
  bw_spec *spec;
  const char *extra;          /* extra section name, or NULL */
  bw_section_handler handler; /* its handler */
  void *user;
  bw_status st;
  char *err;
  size_t errlen;
} loader;

#define BW_INI_MAX_SECTION 50 /* inih's INI_MAX_SECTION (Debian's build) */

/* fgets-like reader for ini_parse_stream: one whole line per call */
static char *read_line(char *str, int num, void *stream) {
  loader *L = stream;
  if (L->bad) return NULL;
  int len = 0, c;
  while ((c = fgetc(L->fp)) != EOF) {
    if (c == '\0' || (c < 0x20 && c != '\n' && c != '\r' && c != '\t')) {
      L->bad = 1;
      L->st = bw_errorf(BW_EINPUT, L->err, L->errlen,
                        "%s:%d: binary data (byte 0x%02x): expected a text INI file", L->path,
                        L->line + 1, c);
      return NULL;
    }
    if (len < num - 3) str[len] = (char)c;
    ++len;
    if (c == '\n') break;
  }
  if (c == EOF && len == 0) return NULL;
  ++L->line;
  if (len > num - 3) {
    L->bad = 1;
    L->st = bw_errorf(BW_EINPUT, L->err, L->errlen,
                      "%s:%d: line is %d bytes long: expected at most %d (continue a long "
                      "string value on indented lines)",
                      L->path, L->line, len, num - 3);
    return NULL;
  }
  str[len] = '\0';
  L->continuation = (str[0] == ' ' || str[0] == '\t');
  /* inih keeps 49 bytes of a section name and drops the rest silently (two
   * long obstacle names would become one section): refused here */
  const char *b = str;
  while (*b == ' ' || *b == '\t') ++b;
  if (*b == '[') {
    const char *e = strchr(b, ']');
    size_t n = e ? (size_t)(e - b - 1) : strcspn(b + 1, "\r\n");
    if (n >= BW_INI_MAX_SECTION) {
      L->bad = 1;
      L->st = bw_errorf(BW_EINPUT, L->err, L->errlen,
                        "%s:%d: section name of %zu bytes: at most %d ([obstacle.NAME]: NAME of "
                        "at most 47)",
                        L->path, L->line, n, BW_INI_MAX_SECTION - 1);
      return NULL;
    }
  }
  return str;
}

/* the obstacle called name (created on first use), or NULL when full */
static bw_obstacle_spec *obstacle_named(bw_spec *s, const char *name, int file_idx, int line) {
  for (int i = 0; i < s->nobstacle; ++i)
    if (strcmp(s->obstacle[i].name, name) == 0) return &s->obstacle[i];
  if (s->nobstacle == BW_MAX_OBSTACLES) return NULL;
  bw_obstacle_spec *o = &s->obstacle[s->nobstacle++];
  memset(o, 0, sizeof *o);
  snprintf(o->name, sizeof o->name, "%s", name);
  o->line = line;
  o->file = file_idx;
  int n;
  const bw_key *k = bw_obstacle_keys(&n);
  char err[256];
  for (int i = 0; i < n; ++i) parse_value(&k[i], "obstacle", (char *)o + k[i].offset, k[i].def, "", err, sizeof err);
  return o;
}

/* a key of an [obstacle.NAME] section (also from --set obstacle.NAME.key=v) */
static bw_status set_obstacle_key(bw_spec *s, const char *section, const char *name,
                                  const char *value, int file_idx, int line, const char *at,
                                  int dup_check, char *err, size_t errlen) {
  const char *oname = section + 9;
  size_t len = strlen(oname);
  int ok_name = len > 0 && len < sizeof s->obstacle[0].name;
  for (size_t i = 0; ok_name && i < len; ++i)
    ok_name = isalnum((unsigned char)oname[i]) || oname[i] == '_' || oname[i] == '-';
  if (!ok_name)
    return bw_errorf(BW_EINPUT, err, errlen,
                     "%s: [%s]: expected [obstacle.NAME] with NAME of letters, digits, _ or - "
                     "(at most 47)", at, section);
  int n, key = -1;
  const bw_key *k = bw_obstacle_keys(&n);
  for (int i = 0; i < n; ++i)
    if (strcmp(k[i].name, name) == 0) key = i;
  if (key < 0) {
    const char *best = k[0].name;
    int bestd = 1 << 30;
    for (int i = 0; i < n; ++i) {
      int d = edit_distance(name, k[i].name);
      if (d < bestd) bestd = d, best = k[i].name;
    }
    return bw_errorf(BW_EINPUT, err, errlen, "%s: %s.%s = %s: unknown obstacle key (did you mean %s.%s?)",
                     at, section, name, value, section, best);
  }
  bw_obstacle_spec *o = obstacle_named(s, oname, file_idx, line);
  if (!o)
    return bw_errorf(BW_EINPUT, err, errlen, "%s: [%s]: more than %d obstacles", at, section,
                     BW_MAX_OBSTACLES);
  if (dup_check && o->key_line[key] && o->key_line[key] != line && o->file == file_idx)
    return bw_errorf(BW_EINPUT, err, errlen, "%s: %s.%s = %s: duplicated key (first set at line %d)",
                     at, section, name, value, o->key_line[key]);
  bw_status st = parse_value(&k[key], section, (char *)o + k[key].offset, value, at, err, errlen);
  if (st == BW_OK) o->key_line[key] = line > 0 ? line : -1;
  return st;
}

static int on_obstacle_key(loader *L, const char *section, const char *name, const char *value,
                           int line) {
  char at[1200];
  where(at, sizeof at, L->path, L->line);
  L->st = set_obstacle_key(L->spec, section, name, value, L->file_idx, line, at, 1, L->err,
                           L->errlen);
  return L->st == BW_OK;
}

static int on_key_checked(loader *L, const char *section, const char *name, const char *value);

static int on_key(void *user, const char *section, const char *name, const char *value) {
  loader *L = user;
  if (L->st != BW_OK) return 0;
  int ok = on_key_checked(L, section, name, value);
  if (!ok && !L->fail_line) L->fail_line = L->line;
  return ok;
}

static int on_key_checked(loader *L, const char *section, const char *name, const char *value) {
  char full[300];
  ++L->nkeys;
  int extra = L->extra && strcmp(section, L->extra) == 0;
  if (extra || strncmp(section, "obstacle.", 9) == 0) {
    /* an indented line continues the previous key: hand over the joined value,
     * located at the key's first line (handlers take that as no duplicate) */
    char joined[2 * BW_STR_MAX];
    int line = L->line;
    if (L->continuation && L->xline && strcmp(section, L->xsec) == 0 && strcmp(name, L->xname) == 0) {
      snprintf(joined, sizeof joined, "%s %s", L->xval, value);
      line = L->xline;
    } else {
      snprintf(joined, sizeof joined, "%s", value);
      snprintf(L->xsec, sizeof L->xsec, "%s", section);
      snprintf(L->xname, sizeof L->xname, "%s", name);
      L->xline = L->line;
    }
    if (strlen(joined) >= sizeof L->xval) {
      L->st = bw_errorf(BW_EINPUT, L->err, L->errlen, "%s:%d: %s.%s: value longer than %zu bytes",
                        L->path, L->line, section, name, sizeof L->xval - 1);
      return 0;
    }
    snprintf(L->xval, sizeof L->xval, "%s", joined);
    if (extra) {
      L->st = L->handler(L->user, name, joined, L->path, line, L->err, L->errlen);
      return L->st == BW_OK;
    }
    return on_obstacle_key(L, section, name, joined, line);
  }
  int key = bw_key_find(section, name);
  if (key < 0) {
    int n, known_section = 0;
    const bw_key *k = bw_keys(&n);
    for (int i = 0; i < n; ++i) known_section |= strcmp(k[i].section, section) == 0;
    snprintf(full, sizeof full, "%s%s%s", section, section[0] ? "." : "", name);
    if (section[0] == '\0')
      L->st = bw_errorf(BW_EINPUT, L->err, L->errlen,
                        "%s:%d: %s = %s: key outside any [section] (did you mean %s?)", L->path,
                        L->line, name, value, bw_key_suggest(section, name));
    else if (!known_section)
      L->st = bw_errorf(BW_EINPUT, L->err, L->errlen,
                        "%s:%d: %s = %s: unknown section [%s] (did you mean %s?)", L->path,
                        L->line, full, value, section, bw_key_suggest(section, name));
    else
      L->st = bw_errorf(BW_EINPUT, L->err, L->errlen,
                        "%s:%d: %s = %s: unknown key (did you mean %s?)", L->path, L->line, full,
                        value, bw_key_suggest(section, name));
    return 0;
  }
  const bw_key *k = &bw_keys(&(int){0})[key];
  if (L->continuation && key == L->last_key) {
    /* an indented line continues the previous key's value (strings only) */
    if (k->type != BW_KEY_STRING) {
      L->st = bw_errorf(BW_EINPUT, L->err, L->errlen,
                        "%s:%d: %s.%s = %s: continuation line for a key that is not a string",
                        L->path, L->line, section, name, value);
      return 0;
    }
    char joined[2 * BW_STR_MAX];
    snprintf(joined, sizeof joined, "%s %s", (char *)FIELD_PTR(L->spec, k), value);
    L->st = set_key(L->spec, key, joined, L->file_idx, L->first_line[key], L->err, L->errlen);
    return L->st == BW_OK;
  }
  if (L->first_line[key]) {
    L->st = bw_errorf(BW_EINPUT, L->err, L->errlen,
                      "%s:%d: %s.%s = %s: duplicated key (first set at line %d)", L->path,
                      L->line, section, name, value, L->first_line[key]);
    return 0;
  }
  L->first_line[key] = L->line;
  L->last_key = key;
  L->st = set_key(L->spec, key, value, L->file_idx, L->line, L->err, L->errlen);
  return L->st == BW_OK;
}

bw_status bw_scenario_load(const char *path, bw_spec *s, char *err, size_t errlen) {
  return bw_scenario_load_ex(path, s, NULL, NULL, NULL, err, errlen);
}

bw_status bw_scenario_load_ex(const char *path, bw_spec *s, const char *extra,
                              bw_section_handler handler, void *user, char *err, size_t errlen) {
  loader L;
  memset(&L, 0, sizeof L);
  struct stat sb;
  if (stat(path, &sb) == 0 && S_ISDIR(sb.st_mode))
    return bw_errorf(BW_EINPUT, err, errlen, "%s: is a directory: expected a scenario file", path);
  L.fp = fopen(path, "rb");
  if (!L.fp)
    return bw_errorf(errno == ENOENT || errno == EACCES ? BW_EINPUT : BW_EIO, err, errlen,
                     "%s: cannot open: %s", path, strerror(errno));
  /* the spec owns a copy of the path, so origins survive copying the spec */
  if (s->nfiles == (int)(sizeof s->files / sizeof s->files[0])) {
    fclose(L.fp);
    return bw_errorf(BW_EINPUT, err, errlen, "%s: too many scenario files layered", path);
  }
  snprintf(s->files[s->nfiles], sizeof s->files[0], "%s", path);
  L.file_idx = ++s->nfiles;
  snprintf(s->path, sizeof s->path, "%s", path);
  L.path = s->files[L.file_idx - 1];
  L.spec = s;
  L.err = err;
  L.errlen = errlen;
  L.last_key = -1;
  L.extra = extra;
  L.handler = handler;
  L.user = user;
  L.st = BW_OK;
  int rc = ini_parse_stream(read_line, &L, on_key, &L);
  /* inih goes on after a syntax error: an earlier syntax error comes first */
  if (rc > 0 && L.st != BW_OK && !L.bad && L.fail_line > 0 && rc < L.fail_line) L.st = BW_OK;
  int ioerr = ferror(L.fp);
  fclose(L.fp);
  if (L.st != BW_OK) return L.st;
  if (ioerr) return bw_errorf(BW_EIO, err, errlen, "%s: read error", path);
  if (rc > 0)
    return bw_errorf(BW_EINPUT, err, errlen,
                     "%s:%d: syntax error: expected [section], key = value, or a ; comment", path,
                     rc);
  if (rc < 0) return bw_errorf(BW_EIO, err, errlen, "%s: cannot read", path);
  if (L.nkeys == 0)
    return bw_errorf(BW_EINPUT, err, errlen,
                     "%s: empty scenario: expected at least one [section] with key = value", path);
  return BW_OK;
}

bw_status bw_scenario_set(bw_spec *s, const char *assignment, char *err, size_t errlen) {
  const char *eq = strchr(assignment, '=');
  if (!eq)
    return bw_errorf(BW_EINPUT, err, errlen,
                     "--set %s: expected section.key=value (no '=' found)", assignment);
  char lhs[200], value[BW_STR_MAX];
  size_t ll = (size_t)(eq - assignment);
  if (ll >= sizeof lhs)
    return bw_errorf(BW_EINPUT, err, errlen, "--set %.40s...: the key is %zu bytes, longer than %zu",
                     assignment, ll, sizeof lhs - 1);
  memcpy(lhs, assignment, ll);
  lhs[ll] = '\0';
  while (ll > 0 && isspace((unsigned char)lhs[ll - 1])) lhs[--ll] = '\0';
  const char *v = eq + 1;
  while (isspace((unsigned char)*v)) ++v;
  /* refused, not cut: a schedule cut short would silently lose its points */
  if (strlen(v) >= sizeof value)
    return bw_errorf(BW_EINPUT, err, errlen,
                     "--set %s: value is %zu bytes, longer than %zu (as in a scenario file)",
                     lhs, strlen(v), sizeof value - 1);
  snprintf(value, sizeof value, "%s", v);
  char *dot = strchr(lhs, '.');
  if (!dot)
    return bw_errorf(BW_EINPUT, err, errlen,
                     "--set %s: expected section.key=value (no section in '%s')", assignment, lhs);
  if (strncmp(lhs, "obstacle.", 9) == 0) {
    char *last = strrchr(lhs, '.');
    if (last == lhs + 8)
      return bw_errorf(BW_EINPUT, err, errlen, "--set %s: expected obstacle.NAME.key=value", assignment);
    *last = '\0';
    return set_obstacle_key(s, lhs, last + 1, value, 0, 0, "--set", 0, err, errlen);
  }
  *dot = '\0';
  int key = bw_key_find(lhs, dot + 1);
  if (key < 0)
    return bw_errorf(BW_EINPUT, err, errlen, "--set: %s.%s = %s: unknown key (did you mean %s?)",
                     lhs, dot + 1, value, bw_key_suggest(lhs, dot + 1));
  return bw_spec_set_key(s, key, value, NULL, 0, err, errlen);
}

void bw_spec_key_where(const bw_spec *s, int key, char *buf, size_t len) {
  char at[1200], val[BW_STR_MAX];
  int n;
  const bw_key *k = bw_keys(&n);
  if (key < 0 || key >= n) {
    snprintf(buf, len, "?");
    return;
  }
  where(at, sizeof at, origin_file(s, key), s->origin[key].line);
  if (!s->set[key]) snprintf(at, sizeof at, "(default)");
  bw_spec_format_key(s, key, val, sizeof val);
  snprintf(buf, len, "%s: %s.%s = %s", at, k[key].section, k[key].name, val);
}

bw_status bw_spec_key_error(const bw_spec *s, const char *section, const char *name, char *err,
                            size_t errlen, const char *fmt, ...) {
  int key = bw_key_find(section, name);
  char at[1200], val[BW_STR_MAX], reason[512];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(reason, sizeof reason, fmt, ap);
  va_end(ap);
  if (key < 0) return bw_errorf(BW_EINTERNAL, err, errlen, "%s.%s: no such key", section, name);
  where(at, sizeof at, origin_file(s, key), s->origin[key].line);
  if (!s->set[key]) snprintf(at, sizeof at, "(default)");
  bw_spec_format_key(s, key, val, sizeof val);
  return bw_errorf(BW_EINPUT, err, errlen, "%s: %s.%s = %s: %s", at, section, name, val, reason);
}

/* a scenario name becomes a folder under out/: a name, never a path */
static int name_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '-' || c == '.' || c == '+';
}

/* value / the key's default (1 when it has none) */
static double beyond_default(const char *sec, const char *name, double v) {
  int n, k = bw_key_find(sec, name);
  const bw_key *keys = bw_keys(&n);
  double d = k >= 0 && keys[k].def[0] ? strtod(keys[k].def, NULL) : 1.0;
  return d > 0 ? v / d : v;
}

bw_status bw_spec_validate(const bw_spec *s, char *err, size_t errlen) {
  const char *nm = s->scenario.name;
  int bad_name = nm[0] == '.';
  for (const char *c = nm; *c && !bad_name; ++c) bad_name = !name_char(*c);
  if (bad_name)
    return bw_spec_key_error(s, "scenario", "name", err, errlen,
                             "a name, not a path: letters, digits and . _ - + only, not "
                             "starting with '.' (it names the folder out/NAME/)");
  if (s->sim.skip_cycles >= s->sim.cycles)
    return bw_spec_key_error(s, "sim", "skip_cycles", err, errlen, "must be less than sim.cycles");
  if (s->robot.depth_m < s->robot.radius_m)
    return bw_spec_key_error(s, "robot", "depth_m", err, errlen,
                     "must be at least robot.radius_m (the robot must be buried)");
  /* samples are stored: keep their count an int with room to spare. A
   * product of two keys blames the one further beyond its default. */
  if (s->sim.duration_s * s->sim.sample_hz > 1e8)
    return bw_spec_key_error(s, "sim",
                             beyond_default("sim", "duration_s", s->sim.duration_s) >
                                     beyond_default("sim", "sample_hz", s->sim.sample_hz)
                                 ? "duration_s"
                                 : "sample_hz",
                             err, errlen,
                             "sim.duration_s x sim.sample_hz = %g samples: at most 1e8",
                             s->sim.duration_s * s->sim.sample_hz);
  if (s->sim.duration_s / s->sim.dt_s > 2e9)
    return bw_spec_key_error(s, "sim",
                             beyond_default("sim", "duration_s", s->sim.duration_s) >
                                     1.0 / beyond_default("sim", "dt_s", s->sim.dt_s)
                                 ? "duration_s"
                                 : "dt_s",
                             err, errlen,
                             "sim.duration_s / sim.dt_s = %g steps: at most 2e9",
                             s->sim.duration_s / s->sim.dt_s);
  if (s->sim.dt_s >= s->sim.duration_s)
    return bw_spec_key_error(s, "sim", "dt_s", err, errlen, "must be less than sim.duration_s");
  return BW_OK;
}

void bw_spec_format_key(const bw_spec *s, int key, char *buf, size_t len) {
  int n;
  const bw_key *k = &bw_keys(&n)[key];
  bw_format_value(k, (const char *)s + k->offset, buf, len);
}

void bw_format_value(const bw_key *k, const void *p, char *buf, size_t len) {
  switch (k->type) {
  case BW_KEY_REAL: {
    double v = *(const double *)p;
    if (isnan(v))
      snprintf(buf, len, "%s", "");
    else
      snprintf(buf, len, "%.17g", v);
    break;
  }
  case BW_KEY_INT:
    snprintf(buf, len, "%d", *(const int *)p);
    break;
  case BW_KEY_BOOL:
    snprintf(buf, len, "%s", *(const int *)p ? "true" : "false");
    break;
  case BW_KEY_ENUM: {
    int idx = *(const int *)p;
    const char *c = k->choices;
    for (int i = 0; i < idx && c; ++i) {
      c = strchr(c, '|');
      if (c) ++c;
    }
    const char *bar = c ? strchr(c, '|') : NULL;
    snprintf(buf, len, "%.*s", c ? (int)(bar ? (size_t)(bar - c) : strlen(c)) : 0, c ? c : "");
    break;
  }
  case BW_KEY_STRING:
    snprintf(buf, len, "%s", (const char *)p);
    break;
  case BW_KEY_VEC3: {
    const double *v = p;
    snprintf(buf, len, "%.17g, %.17g, %.17g", v[0], v[1], v[2]);
    break;
  }
  }
}

void bw_spec_name(const bw_spec *s, char *buf, size_t len) {
  if (s->scenario.name[0]) {
    snprintf(buf, len, "%s", s->scenario.name);
    return;
  }
  if (!s->path[0]) {
    snprintf(buf, len, "default");
    return;
  }
  const char *b = strrchr(s->path, '/');
  b = b ? b + 1 : s->path;
  const char *dot = strrchr(b, '.');
  snprintf(buf, len, "%.*s", dot && dot != b ? (int)(dot - b) : (int)strlen(b), b);
  /* a file's base name is a name already; characters that are not in a
   * scenario.name (spaces, quotes, a leading '.') become '_' */
  for (char *c = buf; *c; ++c)
    if (!name_char(*c) || (c == buf && *c == '.')) *c = '_';
  if (!buf[0]) snprintf(buf, len, "default");
}

static const char *type_name(bw_key_type t) {
  switch (t) {
  case BW_KEY_REAL: return "real";
  case BW_KEY_INT: return "integer";
  case BW_KEY_BOOL: return "bool";
  case BW_KEY_ENUM: return "choice";
  case BW_KEY_STRING: return "string";
  case BW_KEY_VEC3: return "x,y,z";
  }
  return "?";
}

static void print_key(FILE *fp, int markdown, const bw_key *k) {
  char rng[96];
  range_text(k, rng, sizeof rng);
  if (k->type == BW_KEY_ENUM) snprintf(rng, sizeof rng, "%s", k->choices);
  const char *def = k->def[0] ? k->def : (k->type == BW_KEY_STRING ? "(none)" : "(derived)");
  if (markdown)
    fprintf(fp, "| `%s.%s` | %s | %s | %s | %s | %s |\n", k->section, k->name, type_name(k->type),
            k->unit, def, rng, k->doc);
  else
    fprintf(fp, "  %-22s %-7s %-7s default %-10s %-14s %s\n", k->name, type_name(k->type), k->unit,
            def, rng, k->doc);
}

void bw_keys_print(FILE *fp, int markdown) {
  int n;
  const bw_key *k = bw_keys(&n);
  const char *sec = "";
  if (markdown) {
    fputs("# Scenario keys\n\n"
          "Generated by `burrow help keys --markdown` from the key table in `app/scenario/keys.c`;\n"
          "do not edit by hand. Scenario files are INI; every key can also be set with\n"
          "`--set section.key=value`. A long string value continues on indented lines.\n"
          "An empty default means the value is derived (see the key's text).\n",
          fp);
  }
  for (int i = 0; i < n; ++i) {
    if (strcmp(sec, k[i].section) != 0) {
      sec = k[i].section;
      if (markdown)
        fprintf(fp, "\n## [%s]\n\n| key | type | unit | default | allowed | description |\n"
                    "|---|---|---|---|---|---|\n", sec);
      else
        fprintf(fp, "%s[%s]\n", i ? "\n" : "", sec);
    }
    print_key(fp, markdown, &k[i]);
  }
  k = bw_obstacle_keys(&n);
  if (markdown)
    fprintf(fp, "\n## [obstacle.NAME]\n\nAny number of sections (up to %d), one per static convex "
                "obstacle; NAME is letters, digits, _ or -.\n\n"
                "| key | type | unit | default | allowed | description |\n|---|---|---|---|---|---|\n",
            BW_MAX_OBSTACLES);
  else
    fprintf(fp, "\n[obstacle.NAME]   (one section per static obstacle, up to %d)\n", BW_MAX_OBSTACLES);
  for (int i = 0; i < n; ++i) print_key(fp, markdown, &k[i]);
}

void bw_spec_write_ini(const bw_spec *s, FILE *fp) {
  int n;
  const bw_key *k = bw_keys(&n);
  const char *sec = "";
  for (int i = 0; i < n; ++i) {
    char val[BW_STR_MAX];
    if (strcmp(sec, k[i].section) != 0) {
      sec = k[i].section;
      fprintf(fp, "%s[%s]\n", i ? "\n" : "", sec);
    }
    bw_spec_format_key(s, i, val, sizeof val);
    if (val[0] == '\0')
      fprintf(fp, "; %s = (derived)\n", k[i].name);
    else
      fprintf(fp, "%s = %s\n", k[i].name, val);
  }
  k = bw_obstacle_keys(&n);
  for (int j = 0; j < s->nobstacle; ++j) {
    fprintf(fp, "\n[obstacle.%s]\n", s->obstacle[j].name);
    for (int i = 0; i < n; ++i) {
      char val[BW_STR_MAX];
      bw_format_value(&k[i], (const char *)&s->obstacle[j] + k[i].offset, val, sizeof val);
      if (val[0]) fprintf(fp, "%s = %s\n", k[i].name, val);
    }
  }
}
