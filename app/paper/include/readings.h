/* app/paper/include/readings.h — which readings of the paper reproduce which of its
 * simulation claims (docs/validation.md, "Readings").
 *
 * A factorial over the readings the paper leaves open — the stop side
 * (robot.stop_side), the inner friction (robot.inner_friction: Table II's 0.05
 * or 0, as Sec. III-D neglects it), the mass assignment (robot.masses) and the
 * sign of eq. (7) (actuator.eq7_sign) — and over the drag f1 the paper never
 * fixes (its closed form at axis depths from depth_lo_m to depth_hi_m), each
 * run through the exact thrust model for the paper's three simulation claims:
 *   fig5   10 Hz, 2 N: net forward motion (mean velocity > tol);
 *   fig67  a reversal by amplitude at one fixed frequency somewhere in the map
 *          (forward and reversed points at one map frequency);
 *   fig10  at 5.56 Hz, reversed / no net motion / forward for three increasing
 *          amplitudes (any increasing voltage map gives increasing F_max).
 * Every other key comes from the base scenario. */
#ifndef BW_APP_READINGS_H
#define BW_APP_READINGS_H

#include <stdio.h>

#include "scenario.h"

enum { BW_CLAIM_FIG5 = 0, BW_CLAIM_FIG67 = 1, BW_CLAIM_FIG10 = 2, BW_NCLAIM = 3 };
enum { BW_NREADING = 16 }; /* 2 stop sides x 2 inner frictions x 2 mass assignments x 2 signs */

typedef struct {
  double depth_lo_m, depth_hi_m; /* axis depths of the drag axis, m (0.01, 0.065) */
  int ndepth;                    /* their number, >= 1 (12: every 5 mm) */
  double map_f_lo_hz, map_f_hi_hz; /* fig. 6/7 map frequencies (2, 20) */
  int map_nf;                      /* (10) */
  double map_a_lo_n, map_a_hi_n;   /* amplitudes F_max (0.5, 5) */
  int map_na;                      /* (10) */
  double scan_a_lo_n, scan_a_hi_n; /* fig. 10 amplitudes at 5.56 Hz (0.2, 5) */
  int scan_n;                      /* (25) */
  double tol_m_s;                  /* |v| <= tol is no net motion (2e-4) */
  int threads;                     /* 0 = all cores; the result does not depend on it */
} bw_readings_plan;

bw_readings_plan bw_readings_plan_default(void);

/* one reading x drag: the four readings, the drag and the three claims */
typedef struct {
  int stop_side;        /* bw_thrust_stop_side */
  double inner_friction;
  int masses;           /* bw_thrust_masses */
  int eq7_sign;         /* bw_thrust_eq7_sign */
  double depth_m;       /* where the drag comes from */
  double drag_n;        /* f_fwd = f_back */
  double value[BW_NCLAIM]; /* fig5: mean velocity m/s; fig67: lowest reversal frequency Hz;
                              fig10: no-motion amplitude N; NaN = none / failed */
  int reproduced[BW_NCLAIM];
  int failed;           /* runs that diverged or stopped (left out of the map and scan) */
} bw_reading_row;

/* the claims' names and metrics, for the CSV */
const char *bw_claim_name(int claim);
const char *bw_claim_metric(int claim);

/* run the factorial on the base scenario; *rows (BW_NREADING * ndepth, reading
 * major, then depth) is allocated, free() it. BW_EINPUT when the base sets the
 * masses explicitly (robot.shell_mass_kg / inner_mass_kg: the readings choose
 * them) or the plan is bad. */
bw_status bw_readings_run(const bw_spec *base, const bw_readings_plan *p, bw_reading_row **rows,
                          int *nrows, char *err, size_t errlen);

/* readings.csv (numbers as the shortest decimals that read back exactly):
 * stop_side, inner_friction, masses, solenoid, drag_n, claim,
 * metric, value, reproduced (SI, m/s; empty value = none) */
bw_status bw_readings_write_csv(const char *path, const bw_reading_row *rows, int n, char *err,
                                size_t errlen);

/* the compact markdown table: one line per reading, the depths at which each
 * claim is reproduced */
void bw_readings_table_md(FILE *fp, const bw_reading_row *rows, int n, const bw_readings_plan *p);

#endif
