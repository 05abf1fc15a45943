/* benchmarks/bench_media.c — cost of the medium kernel per facet (one thread,
 * 500 to 32,000 facets, both laws, fully and partly buried) and of the
 * disturbed-soil map per co-simulation step at the default 2 mm resolution.
 * Usage: bench_media [--quick] [--json FILE] */
#include "bench.h"

#include <math.h>
#include <stdlib.h>

#include "media.h"


/* the robot's shell: a flat-ended cylinder of radius r along x, 0..len, with
 * nseg sides: 4 nseg triangles */
static int shell_mesh(int nseg, double r, double len, bw_mesh *m) {
  int nv = 2 + 2 * nseg, nt = 4 * nseg;
  double *v = malloc(sizeof(double) * 3 * (size_t)nv);
  int *t = malloc(sizeof(int) * 3 * (size_t)nt);
  if (!v || !t) return 1;
  v[0] = 0, v[1] = 0, v[2] = 0, v[3] = len, v[4] = 0, v[5] = 0;
  for (int i = 0; i < nseg; ++i) {
    double th = 2 * BW_PI * i / nseg;
    double *a = v + 3 * (2 + 2 * i);
    a[0] = 0, a[1] = r * cos(th), a[2] = r * sin(th);
    a[3] = len, a[4] = a[1], a[5] = a[2];
  }
  int k = 0;
  for (int i = 0; i < nseg; ++i) {
    int j = (i + 1) % nseg, a = 2 + 2 * i, b = 3 + 2 * i, c = 2 + 2 * j, d = 3 + 2 * j;
    int tri[4][3] = {{a, c, d}, {a, d, b}, {0, c, a}, {1, b, d}};
    for (int q = 0; q < 4; ++q, ++k)
      for (int z = 0; z < 3; ++z) t[3 * k + z] = tri[q][z];
  }
  char err[256];
  bw_status st = bw_mesh_from_triangles(v, nv, t, nt, m, err, sizeof err);
  free(v);
  free(t);
  if (st) fprintf(stderr, "%s\n", err);
  return st != BW_OK;
}

/* this thread's CPU time, s: the machine is shared, and wall time would count
 * the time another process held the core */
static double cpu_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* seconds per call: the minimum over repeats of the mean of a timed batch;
 * -1 (said on stderr) when the evaluation refuses its input */
static double time_eval(const bw_medium *m, const bw_mesh *mesh, bw_medium_work *w,
                        const bw_pose *p, const bw_twist *tw, unsigned flags, int repeats,
                        double batch_s, bw_disturbed *dist) {
  bw_medium_result r;
  char err[256];
  double ref[3] = {p->pos_m[0], p->pos_m[1], p->pos_m[2]}, best = HUGE_VAL;
  if (bw_medium_eval(m, mesh, w, p, tw, ref, dist, flags, NULL, &r, err, sizeof err) != BW_OK) {
    fprintf(stderr, "bench_media: %s\n", err);
    return -1.0;
  }
  int n = 1;
  for (;;) { /* calibrate the batch to about batch_s */
    double t0 = cpu_now();
    for (int i = 0; i < n; ++i) bw_medium_eval(m, mesh, w, p, tw, ref, dist, flags, NULL, &r, err, sizeof err);
    double dt = cpu_now() - t0;
    if (dt > 0.2 * batch_s || n > (1 << 24)) {
      n = (int)fmax(1.0, n * batch_s / fmax(dt, 1e-9));
      break;
    }
    n *= 4;
  }
  for (int rep = 0; rep < repeats; ++rep) {
    double t0 = cpu_now();
    for (int i = 0; i < n; ++i) bw_medium_eval(m, mesh, w, p, tw, ref, dist, flags, NULL, &r, err, sizeof err);
    best = fmin(best, (cpu_now() - t0) / n);
  }
  return best;
}

/* seconds per call of bw_medium_eval_twists with nt twists (one pass), or
 * (lone) of nt bw_medium_eval calls: the same results, bit for bit; -1 (said
 * on stderr) when the evaluation refuses its input */
static double time_twists(const bw_medium *m, const bw_mesh *mesh, bw_medium_work *w,
                          const bw_pose *p, const bw_twist *tw, int nt, int lone, int repeats,
                          double batch_s) {
  bw_medium_result r[BW_MEDIUM_MAX_TWISTS];
  char err[256];
  double ref[3] = {p->pos_m[0], p->pos_m[1], p->pos_m[2]}, best = HUGE_VAL;
  /* once, checked before timing: a refused call would time nothing */
  bw_status st = BW_OK;
  if (lone)
    for (int t = 0; t < nt && st == BW_OK; ++t)
      st = bw_medium_eval(m, mesh, w, p, &tw[t], ref, NULL, 0, NULL, &r[t], err, sizeof err);
  else
    st = bw_medium_eval_twists(m, mesh, w, p, nt, tw, ref, NULL, r, err, sizeof err);
  if (st != BW_OK) {
    fprintf(stderr, "bench_media: %s\n", err);
    return -1.0;
  }
  int n = 1;
  for (int pass = 0;; ++pass) {
    double t0 = cpu_now();
    for (int i = 0; i < n; ++i) {
      if (lone)
        for (int t = 0; t < nt; ++t)
          bw_medium_eval(m, mesh, w, p, &tw[t], ref, NULL, 0, NULL, &r[t], err, sizeof err);
      else
        bw_medium_eval_twists(m, mesh, w, p, nt, tw, ref, NULL, r, err, sizeof err);
    }
    double dt = cpu_now() - t0;
    if (pass >= 1) best = fmin(best, dt / n);
    if (pass == 0) n = (int)fmax(1.0, n * batch_s / fmax(dt, 1e-9));
    if (pass >= repeats) break;
  }
  return best;
}

int main(int argc, char **argv) {
  bw_bench b;
  bw_bench_open(&b, argc, argv);
  int quick = bw_bench_quick(argc, argv);
  int repeats = quick ? 2 : 7;
  double batch = quick ? 0.02 : 0.1;
  const double R = 0.016, L = 0.2;
  const int nfacets[4] = {500, 2000, 8000, 32000};
  char err[256], name[64], note[160];
  printf("%-28s %-34s %14s\n", "case", "metric", "value");
  for (int law = 0; law < 2; ++law) {
    bw_medium_def d = bw_medium_default();
    d.law = law ? BW_LAW_RFT : BW_LAW_PAPER;
    bw_medium m;
    if (bw_medium_init(&m, &d, err, sizeof err)) return fprintf(stderr, "%s\n", err), 1;
    for (int in = 0; in < 4; ++in) {
      bw_mesh mesh;
      bw_medium_work w;
      if (shell_mesh(nfacets[in] / 4, R, L, &mesh)) return 1;
      if (bw_medium_work_init(&w, &mesh, err, sizeof err)) return 1;
      for (int part = 0; part < 2; ++part) {
        /* axis at 45 mm (fully buried) or 5 mm (top third of the shell above the
         * surface, so many facets are clipped) */
        double pos[3] = {0, 0, part ? -0.005 : -0.045};
        bw_pose p;
        bw_pose_from_rpy(&p, pos, 0.1, 0.05, 0.3);
        bw_twist tw = {{0.01 * p.rot[0] + 0.001, 0.01 * p.rot[3], 0.01 * p.rot[6] - 0.0005},
                       {0.0, 0.01, 0.02}};
        double t = time_eval(&m, &mesh, &w, &p, &tw, 0, repeats, batch, NULL);
        if (t < 0) return 1;
        snprintf(name, sizeof name, "kernel_%s_%s_%d", law ? "rft" : "paper",
                 part ? "partial" : "buried", mesh.nfacet);
        bw_medium_result r;
        double ref[3] = {pos[0], pos[1], pos[2]};
        bw_medium_eval(&m, &mesh, &w, &p, &tw, ref, NULL, 0, NULL, &r, err, sizeof err);
        /* the targets at 2,000 facets: fully buried <= 3 ns (paper), <= 6 ns
         * (rft); partly buried <= 8 ns */
        const double target = part ? 8.0 : law ? 6.0 : 3.0;
        snprintf(note, sizeof note, "%d facets, %d clipped, %.2f us/call; target <= %g ns",
                 mesh.nfacet, r.nclipped, t * 1e6, target);
        bw_bench_record(&b, name, "time per facet", t * 1e9 / mesh.nfacet, "ns", repeats, note);
        if (law == 1 && part == 0) {
          double ta = time_eval(&m, &mesh, &w, &p, &tw, BW_EVAL_AXIAL, repeats, batch, NULL);
          if (ta < 0) return 1;
          snprintf(name, sizeof name, "kernel_rft_axial_%d", mesh.nfacet);
          snprintf(note, sizeof note, "with BW_EVAL_AXIAL (3 evaluations), ratio %.2f to plain",
                   ta / t);
          bw_bench_record(&b, name, "time per facet", ta * 1e9 / mesh.nfacet, "ns", repeats, note);
        }
        if (in == 1) {
          /* the co-simulation's holding bounds: ten unit twists at one pose
           * (along e2, e3 and about e, e2, e3, each way) in one pass, beside
           * the ten lone evaluations they replace (the same bits) */
          bw_twist ten[10];
          for (int k = 0, n = 0; k < 3; ++k)
            for (int sg = 0; sg < 2; ++sg)
              for (int q = k ? 0 : 1; q < 2; ++q, ++n)
                for (int i = 0; i < 3; ++i) {
                  const double a = (sg ? -1.0 : 1.0) * p.rot[3 * i + k];
                  ten[n].v_m_s[i] = q ? 0.0 : a;
                  ten[n].w_rad_s[i] = q ? a : 0.0;
                }
          double t1 = time_twists(&m, &mesh, &w, &p, ten, 10, 0, repeats, batch);
          double t10 = time_twists(&m, &mesh, &w, &p, ten, 10, 1, repeats, batch);
          if (t1 < 0 || t10 < 0) return 1;
          snprintf(name, sizeof name, "kernel_%s_twists10_%s_%d", law ? "rft" : "paper",
                   part ? "partial" : "buried", mesh.nfacet);
          snprintf(note, sizeof note,
                   "10 twists in one pass: %.2f us; as 10 lone evaluations: %.2f us (ratio %.2f)",
                   t1 * 1e6, t10 * 1e6, t1 / t10);
          bw_bench_record(&b, name, "time per facet and twist", t1 * 1e8 / mesh.nfacet, "ns",
                          repeats, note);
        }
      }
      bw_medium_work_free(&w);
      bw_mesh_free(&mesh);
    }
  }

  /* rft on coefficients fitted to a plate table (medium.rft_coefficients =
   * FILE) against Li's built-in set: the same kernel, coefficients read from
   * the medium instead of constants; timed interleaved, 2,000 facets buried
   * (target: no slower than 1.2x) */
  {
    bw_rft_table t = {0};
    const bw_rft_coeffs li = bw_rft_coeffs_li2013();
    for (int i = -6; i <= 6; ++i)
      for (int j = -6; j <= 6; ++j) {
        double be = 15.0 * i * BW_DEG, ga = 15.0 * j * BW_DEG;
        if (bw_rft_table_add(&t, be, ga, 0.03, 1.3 * bw_rft_coeffs_alpha_x(&li, be, ga),
                             0.8 * bw_rft_coeffs_alpha_z(&li, be, ga), 0, 0, err, sizeof err))
          return fprintf(stderr, "%s\n", err), 1;
      }
    bw_medium_def d = bw_medium_default();
    d.law = BW_LAW_RFT;
    bw_medium mli, mtab;
    if (bw_medium_init(&mli, &d, err, sizeof err) ||
        bw_rft_coeffs_fit(&t, &d.rft_coeffs, NULL, NULL, err, sizeof err) ||
        bw_medium_init(&mtab, &d, err, sizeof err))
      return fprintf(stderr, "%s\n", err), 1;
    bw_rft_table_free(&t);
    bw_mesh mesh;
    bw_medium_work w;
    if (shell_mesh(500, R, L, &mesh) || bw_medium_work_init(&w, &mesh, err, sizeof err)) return 1;
    double pos[3] = {0, 0, -0.045};
    bw_pose p;
    bw_pose_from_rpy(&p, pos, 0.1, 0.05, 0.3);
    bw_twist tw = {{0.01 * p.rot[0] + 0.001, 0.01 * p.rot[3], 0.01 * p.rot[6] - 0.0005},
                   {0.0, 0.01, 0.02}};
    double tli = HUGE_VAL, ttab = HUGE_VAL;
    for (int rep = 0; rep < 3; ++rep) {
      tli = fmin(tli, time_eval(&mli, &mesh, &w, &p, &tw, 0, repeats, batch, NULL));
      ttab = fmin(ttab, time_eval(&mtab, &mesh, &w, &p, &tw, 0, repeats, batch, NULL));
    }
    if (tli < 0 || ttab < 0) return 1;
    snprintf(note, sizeof note, "%d facets buried; Li's built-in set %.3g ns; target <= 1.2",
             mesh.nfacet, tli * 1e9 / mesh.nfacet);
    bw_bench_record(&b, "kernel_rft_table_coefficients", "time ratio to Li's", ttab / tli, "x",
                    3 * repeats, note);
    /* the overburden on the faces not led (medium.rft_overburden, the
     * values measured in the DEM bed), timed interleaved with the plain law */
    d = bw_medium_default();
    d.law = BW_LAW_RFT;
    d.rft_overburden = 0.0115;
    d.rft_overburden_nz = 0.0101;
    bw_medium mob;
    if (bw_medium_init(&mob, &d, err, sizeof err)) return fprintf(stderr, "%s\n", err), 1;
    double tplain = HUGE_VAL, tob = HUGE_VAL;
    for (int rep = 0; rep < 3; ++rep) {
      tplain = fmin(tplain, time_eval(&mli, &mesh, &w, &p, &tw, 0, repeats, batch, NULL));
      tob = fmin(tob, time_eval(&mob, &mesh, &w, &p, &tw, 0, repeats, batch, NULL));
    }
    if (tplain < 0 || tob < 0) return 1;
    snprintf(note, sizeof note, "%d facets buried; plain rft %.3g ns", mesh.nfacet,
             tplain * 1e9 / mesh.nfacet);
    bw_bench_record(&b, "kernel_rft_overburden", "time ratio to plain rft", tob / tplain, "x",
                    3 * repeats, note);
    bw_medium_work_free(&w);
    bw_mesh_free(&mesh);
  }

  /* the disturbed-soil map at 2 mm: a 32 mm x 0.2 m shell advancing 10 mm/s,
   * steps of 1 ms (10 µm), on a slow turn; it marks every ~200 steps. Both
   * methods over the same poses: the new one (columns) and the original scan
   * of the body's box, which must mark the same voxels */
  bw_disturbed_body body = {R, L, NULL};
  bw_pose p;
  double pos[3];
  bw_disturbed *map = NULL, *scan = NULL;
  int nsteps = quick ? 2000 : 20000;
  double tstep_m[2] = {0, 0};
  for (int meth = 1; meth >= 0; --meth) {
    const char *mname = meth ? "scan" : "columns", *sfx = meth ? "_scan" : "";
    bw_disturbed *mp;
    if (bw_disturbed_create(0.002, &mp, err, sizeof err)) return fprintf(stderr, "%s\n", err), 1;
    bw_disturbed_set_method(mp, meth ? BW_DISTURBED_SCAN : BW_DISTURBED_COLUMNS);
    pos[0] = 0, pos[1] = 0, pos[2] = -0.045;
    bw_pose_from_rpy(&p, pos, 0, 0, 0.2);
    double t0 = cpu_now();
    long nm = 0;
    bw_disturbed_track(mp, &body, &p, &nm, err, sizeof err);
    double tfirst = cpu_now() - t0;
    snprintf(name, sizeof name, "disturbed_first_mark%s", sfx);
    snprintf(note, sizeof note, "whole shell at 2 mm, %ld voxels (%s)", nm, mname);
    bw_bench_record(&b, name, "time", tfirst * 1e3, "ms", 1, note);
    int nevents = 0;
    long nvox = 0;
    double heading = 0.2;
    t0 = cpu_now();
    for (int i = 1; i <= nsteps; ++i) {
      heading += 1e-5; /* a slow turn, radius 1 m */
      pos[0] += 1e-5 * cos(heading);
      pos[1] += 1e-5 * sin(heading);
      bw_pose_from_rpy(&p, pos, 0, 0, heading);
      bw_disturbed_track(mp, &body, &p, &nm, err, sizeof err);
      nevents += nm > 0;
      nvox += nm;
    }
    double tstep = (cpu_now() - t0) / nsteps;
    tstep_m[meth] = tstep;
    snprintf(name, sizeof name, "disturbed_track_per_step%s", sfx);
    snprintf(note, sizeof note, "%d steps of 10 um, %d marking events, %ld new voxels (%s)%s",
             nsteps, nevents, nvox, mname, meth ? "" : "; target <= 1 us");
    bw_bench_record(&b, name, "time per step", tstep * 1e6, "us", 1, note);
    snprintf(name, sizeof name, "disturbed_track_per_event%s", sfx);
    snprintf(note, sizeof note, "sweep of one voxel of motion, %.0f new voxels per event",
             (double)nvox / fmax(nevents, 1));
    bw_bench_record(&b, name, "time per marking", tstep * nsteps / fmax(nevents, 1) * 1e3, "ms",
                    nevents, note);
    if (meth) scan = mp;
    else
      map = mp;
  }
  {
    long only_new = 0, only_scan = 0;
    bw_disturbed_compare(map, scan, &only_new, &only_scan, err, sizeof err);
    snprintf(note, sizeof note, "voxels only in one map: %ld (columns) + %ld (scan); scan / columns %.1fx",
             only_new, only_scan, tstep_m[1] / tstep_m[0]);
    bw_bench_record(&b, "disturbed_methods_agree", "differing voxels", (double)(only_new + only_scan),
                    "voxels", 1, note);
    bw_disturbed_free(scan);
  }
  /* s_curve's motion at its step (dt 0.5 ms, 40,000 steps, 20 s): the shell
   * along an arc of radius 0.62 m at 15 mm/s, in 5 Hz strokes that slide back
   * by up to 1 mm (stick-slip); poses made before timing; per step over the
   * whole run, the first mark included; best of repeats */
  {
    const int n = quick ? 8000 : 40000, reps = quick ? 1 : 5;
    bw_pose *poses = malloc(sizeof *poses * (size_t)(n + 1));
    if (!poses) return 1;
    for (int i = 0; i <= n; ++i) {
      double t = 20.0 * i / 40000, s = 0.015 * t + 0.001 * sin(2 * BW_PI * 5 * t), yaw = s / 0.62;
      double q[3] = {0.62 * sin(yaw), 0.62 * (1 - cos(yaw)), -0.045};
      bw_pose_from_rpy(&poses[i], q, 0, 0, yaw);
    }
    double best = HUGE_VAL;
    long nvox = 0;
    int nev = 0;
    for (int r = 0; r < reps; ++r) {
      bw_disturbed *mp;
      if (bw_disturbed_create(0.002, &mp, err, sizeof err)) return 1;
      long nm = 0;
      nvox = 0, nev = 0;
      double t0 = cpu_now();
      for (int i = 0; i <= n; ++i) {
        bw_disturbed_track(mp, &body, &poses[i], &nm, err, sizeof err);
        nvox += nm;
        nev += i > 0 && nm > 0;
      }
      best = fmin(best, cpu_now() - t0);
      bw_disturbed_free(mp);
    }
    free(poses);
    snprintf(note, sizeof note,
             "%d steps of dt 0.5 ms (%g s), strokes sliding back 1 mm; %d events, %ld voxels; "
             "target <= 1 us",
             n, n * 0.0005, nev, nvox);
    bw_bench_record(&b, "disturbed_track_s_curve", "time per step", best / (n + 1) * 1e6, "us",
                    reps, note);
  }
  /* cost per marking event against the voxels it adds: the shell (axis along
   * a turned heading) moved by j voxels per call, forward and sideways */
  for (int dir = 0; dir < 2; ++dir)
    for (int j = 1; j <= 8; j *= 2) {
      bw_disturbed *mp;
      if (bw_disturbed_create(0.002, &mp, err, sizeof err)) return 1;
      const double hd = 0.2, step = 0.002 * j;
      double q[3] = {0, 0, -0.045};
      bw_pose_from_rpy(&p, q, 0, 0, hd);
      long nm = 0, nvox = 0;
      bw_disturbed_track(mp, &body, &p, &nm, err, sizeof err);
      int nev = quick ? 8 : 32;
      double t0 = cpu_now();
      for (int e = 1; e <= nev; ++e) {
        double ang = dir ? hd + BW_PI / 2 : hd;
        q[0] += step * cos(ang);
        q[1] += step * sin(ang);
        bw_pose_from_rpy(&p, q, 0, 0, hd);
        bw_disturbed_track(mp, &body, &p, &nm, err, sizeof err);
        nvox += nm;
      }
      double te = (cpu_now() - t0) / nev;
      snprintf(name, sizeof name, "disturbed_event_%s_%dvox", dir ? "side" : "axial", j);
      snprintf(note, sizeof note, "%.0f new voxels per event, %.0f ns per new voxel",
               (double)nvox / nev, te * 1e9 / fmax((double)nvox / nev, 1));
      bw_bench_record(&b, name, "time per marking", te * 1e6, "us", nev, note);
      bw_disturbed_free(mp);
    }
  /* cached point queries along the shell */
  int nq = quick ? 100000 : 1000000, hits = 0;
  double t0 = bw_bench_now();
  for (int i = 0; i < nq; ++i) {
    double q[3] = {pos[0] - 0.1 + 0.2 * (i % 1000) / 1000.0, pos[1] + 0.01 * ((i / 1000) % 3 - 1),
                   pos[2]};
    hits += bw_disturbed_query(map, q);
  }
  double tq = (bw_bench_now() - t0) / nq;
  snprintf(note, sizeof note, "%d queries, %d in disturbed soil", nq, hits);
  bw_bench_record(&b, "disturbed_query", "time per query", tq * 1e9, "ns", 1, note);
  /* the kernel with disturbed_factor != 1 on a 2000-facet shell */
  {
    bw_medium_def d = bw_medium_default();
    bw_medium m1, m2;
    bw_medium_init(&m1, &d, err, sizeof err);
    d.disturbed_factor = 0.5;
    bw_medium_init(&m2, &d, err, sizeof err);
    bw_mesh mesh;
    bw_medium_work w;
    if (shell_mesh(500, R, L, &mesh) || bw_medium_work_init(&w, &mesh, err, sizeof err)) return 1;
    bw_twist tw = {{0.01, 0, 0}, {0, 0, 0}};
    double ta = time_eval(&m1, &mesh, &w, &p, &tw, 0, repeats, batch, map);
    double tb = time_eval(&m2, &mesh, &w, &p, &tw, 0, repeats, batch, map);
    if (ta < 0 || tb < 0) return 1;
    snprintf(note, sizeof note, "factor 0.5 vs 1 (no queries): ratio %.1f", tb / ta);
    bw_bench_record(&b, "kernel_paper_disturbed_2000", "time per facet", tb * 1e9 / mesh.nfacet,
                    "ns", repeats, note);
    bw_medium_work_free(&w);
    bw_mesh_free(&mesh);
  }
  double v = bw_disturbed_volume(map);
  snprintf(note, sizeof note, "after %.0f mm of travel", 1e-2 * nsteps);
  bw_bench_record(&b, "disturbed_volume", "volume", v * 1e6, "cm^3", 1, note);
  bw_disturbed_free(map);
  bw_bench_close(&b);
  return 0;
}
