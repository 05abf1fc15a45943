/* app/scenario/budget.c — what a 3D run will need, estimated from its keys before
 * anything is allocated: voxels of the disturbed-soil map, facets of the
 * robot mesh, trajectory samples, snapshot files. What cannot fit in this
 * machine's memory, or cannot give a meaningful result, is rejected naming
 * the key (exit 2); large snapshot output is warned about. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <sys/resource.h>
#include <unistd.h>

#include "spec_defs.h"

/* per-item costs, bytes (measured orders of magnitude, on the high side):
 * an OctoMap leaf with its share of inner nodes and allocator overhead; a
 * facet in the mesh, the kernel's work arrays and the per-facet forces; a
 * trajectory sample (16 doubles and an int); a snapshot facet in a .vtp */
#define BYTES_PER_VOXEL 48.0
#define BYTES_PER_FACET 300.0
#define BYTES_PER_SAMPLE 140.0
#define SNAPSHOT_BYTES_PER_FACET 150.0
#define OCTOMAP_HALF_RANGE 32768.0 /* voxels either side of the origin */

double bw_memory_budget_bytes(void) {
  double phys = (double)sysconf(_SC_PHYS_PAGES) * (double)sysconf(_SC_PAGESIZE);
  if (!(phys > 0)) phys = 4e9;
  struct rlimit rl;
  if (getrlimit(RLIMIT_AS, &rl) == 0 && rl.rlim_cur != RLIM_INFINITY && (double)rl.rlim_cur < phys)
    phys = (double)rl.rlim_cur;
  return 0.75 * phys;
}

bw_status bw_spec_check_budget(const bw_spec *s, int run, char *err, size_t errlen) {
  const double r = s->robot.radius_m, L = s->robot.length_m;
  const double res = s->cosim.disturbed_res_m, edge = s->cosim.mesh_edge_m;
  const double budget = bw_memory_budget_bytes();
  /* the disturbed-soil map: voxel centres must fall inside the robot (a
   * voxel wider than the shell's radius resolves nothing), and the map's
   * +-32768 voxels around the origin must reach the robot */
  if (res > r)
    return bw_spec_key_error(s, "cosim", "disturbed_res_m", err, errlen,
                             "voxels wider than the robot's radius (robot.radius_m = %g m) "
                             "resolve nothing: the map would stay empty; at most %g m",
                             r, r);
  double reach = fabs(s->robot.depth_m) + r + L;
  if (s->container.enabled) {
    double c = fmax(0.5 * s->container.size_m[0], fmax(0.5 * s->container.size_m[1], s->container.size_m[2]));
    reach = fmax(reach, c);
  }
  if (OCTOMAP_HALF_RANGE * res < reach)
    return bw_spec_key_error(s, "cosim", "disturbed_res_m", err, errlen,
                             "the map spans +-%g m around the origin (32768 voxels each way) and "
                             "the robot reaches %g m from it: at least %.3g m",
                             OCTOMAP_HALF_RANGE * res, reach, reach / OCTOMAP_HALF_RANGE);
  const double vbody = BW_PI * r * r * L;
  const double voxels = vbody / (res * res * res); /* at the first pose alone */
  const double vox_bytes = voxels * BYTES_PER_VOXEL;
  /* the mesh the medium sees (a parametric robot; a mesh file is counted
   * when it is read) */
  double facets = 0.0;
  if (!s->robot.mesh[0]) {
    double area = 2.0 * BW_PI * r * L + 2.0 * BW_PI * r * r;
    if (s->robot.fin_length_m > 0) {
      double w = s->robot.fin_width_m > 0 ? s->robot.fin_width_m : 2.0 * r;
      area += 2.0 * s->robot.fin_length_m * w;
    }
    facets = 2.31 * area / (edge * edge); /* equilateral triangles of side edge */
  }
  const double fac_bytes = facets * BYTES_PER_FACET;
  /* the samples and snapshots only of a run (a co-simulation built for its
   * start pose records none) */
  const double samples = run ? floor(s->sim.duration_s * s->sim.sample_hz) + 1.0 : 0.0;
  const double smp_bytes = samples * BYTES_PER_SAMPLE;
  const double total = vox_bytes + fac_bytes + smp_bytes;
  if (total > budget) {
    const char *sec = "cosim", *key = "disturbed_res_m";
    char what[256];
    if (vox_bytes >= fac_bytes && vox_bytes >= smp_bytes) {
      snprintf(what, sizeof what, "%.3g voxels in the robot alone (~%.3g GB)", voxels, vox_bytes / 1e9);
    } else if (fac_bytes >= smp_bytes) {
      key = "mesh_edge_m";
      snprintf(what, sizeof what, "%.3g robot facets (~%.3g GB)", facets, fac_bytes / 1e9);
    } else {
      sec = "sim", key = "sample_hz";
      snprintf(what, sizeof what, "%.3g trajectory samples (~%.3g GB)", samples, smp_bytes / 1e9);
    }
    return bw_spec_key_error(s, sec, key, err, errlen,
                             "the run needs ~%.3g GB (%s) and this machine has ~%.3g GB for it",
                             total / 1e9, what, budget / 1e9);
  }
  /* snapshots: disk, not memory; said once before a long write */
  int stride = bw_spec_snapshot_stride(s);
  if (run && stride > 0) {
    double nsnap = floor((samples - 1.0) / stride) + 1.0;
    double disk = nsnap * facets * SNAPSHOT_BYTES_PER_FACET;
    if (disk > 5e9)
      fprintf(stderr,
              "burrow: warning: %.3g snapshots of %.3g facets will write ~%.3g GB "
              "(cosim.snapshot_every = %d, cosim.snapshot_max = %d)\n",
              nsnap, facets, disk / 1e9, s->cosim.snapshot_every, s->cosim.snapshot_max);
  }
  return BW_OK;
}
