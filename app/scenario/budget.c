/* app/scenario/budget.c — what a 3D run will need, estimated from its keys before
 * anything is allocated: voxels of the disturbed-soil map, facets of the
 * robot mesh, trajectory samples, snapshot files. What cannot fit in this
 * machine's memory, or cannot give a meaningful result, is rejected naming
 * the key (exit 2); large snapshot output is warned about. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <unistd.h>

#include "spec_defs.h"

/* per-item costs, bytes (peak resident memory over the item count of runs
 * dominated by one item, measured in a Release build, rounded up): an
 * OctoMap leaf with its share of inner nodes and allocator overhead; a
 * robot triangle (BW_BYTES_PER_FACET: the built surface, the engine's and
 * the medium's meshes, the kernel's work arrays, per-facet forces, the
 * snapshot layout); a trajectory sample (16 doubles and an int); a snapshot
 * facet in a .vtp */
#define BYTES_PER_VOXEL 48.0
#define BYTES_PER_SAMPLE 140.0
#define SNAPSHOT_BYTES_PER_FACET 150.0
#define OCTOMAP_HALF_RANGE 32768.0 /* voxels either side of the origin */

double bw_memory_budget_bytes(void) {
  double phys = (double)sysconf(_SC_PHYS_PAGES) * (double)sysconf(_SC_PAGESIZE);
  if (!(phys > 0)) phys = 4e9;
  struct rlimit rl;
  if (getrlimit(RLIMIT_AS, &rl) == 0 && rl.rlim_cur != RLIM_INFINITY && (double)rl.rlim_cur < phys)
    phys = (double)rl.rlim_cur;
  /* a batch job's allocation: the cgroup's limit (cgroup v2), when lower */
  FILE *fp = fopen("/sys/fs/cgroup/memory.max", "r");
  if (fp) {
    char b[64];
    if (fgets(b, sizeof b, fp) && strncmp(b, "max", 3) != 0) {
      double v = strtod(b, NULL);
      if (v > 0 && v < phys) phys = v;
    }
    fclose(fp);
  }
  /* the user's own cap, GB */
  const char *e = getenv("BURROW_MEMORY_GB");
  if (e && *e) {
    char *end;
    double g = strtod(e, &end);
    if (end != e && *end == '\0' && g > 0 && isfinite(g)) return g * 1e9;
  }
  return 0.75 * phys;
}

double bw_spec_memory_budget_bytes(const bw_spec *s) {
  const int n = s && s->runs_at_once > 1 ? s->runs_at_once : 1;
  return bw_memory_budget_bytes() / n;
}

/* a numeric key's default, from the key table (1 when it has none) */
static double key_default(const char *sec, const char *name) {
  int n, k = bw_key_find(sec, name);
  const bw_key *keys = bw_keys(&n);
  double v = k >= 0 && keys[k].def[0] ? strtod(keys[k].def, NULL) : 1.0;
  return v > 0 ? v : 1.0;
}

/* the triangles of the parametric robot's mesh at sec.mesh_edge_m (0 for a
 * mesh file), the scratch memory of building it, and the key that makes
 * most of them: sec.mesh_edge_m, or the fin's length or width when the fin
 * has most of the triangles */
static bw_status robot_mesh_count(const bw_spec *s, const char *sec, double *facets,
                                  double *scratch, const char **key, char *err, size_t errlen) {
  *facets = *scratch = 0.0;
  *key = "mesh_edge_m";
  if (s->robot.mesh[0]) return BW_OK;
  bw_robot_geometry_def g;
  bw_status st = bw_spec_geometry(s, &g, err, errlen);
  if (st != BW_OK) return st;
  g.mesh_edge_m = strcmp(sec, "cosim") == 0 ? s->cosim.mesh_edge_m : s->robot.mesh_edge_m;
  bw_robot_mesh_count c;
  char msg[512];
  if (bw_robot_mesh_size(&g, &c, msg, sizeof msg) != BW_OK)
    return bw_spec_key_error(s, sec, "mesh_edge_m", err, errlen, "%s", msg);
  for (int p = 0; p < BW_ROBOT_PART_COUNT; ++p) *facets += c.ntri[p];
  *scratch = c.scratch_bytes;
  if (c.ntri[BW_ROBOT_PART_FIN] > 0.5 * *facets) {
    double w = g.fin_width_m > 0 ? g.fin_width_m : 2.0 * g.radius_m;
    *key = w >= g.fin_length_m && g.fin_width_m > 0 ? "fin_width_m" : "fin_length_m";
  } else {
    /* the body's triangles grow with length / edge and radius / edge: blame
     * the one of the three furthest beyond its default */
    double f_edge = key_default(sec, "mesh_edge_m") / g.mesh_edge_m,
           f_len = g.length_m / key_default("robot", "length_m"),
           f_rad = g.radius_m / key_default("robot", "radius_m");
    if (f_len > f_edge && f_len >= f_rad) *key = "length_m";
    else if (f_rad > f_edge) *key = "radius_m";
  }
  return BW_OK;
}

bw_status bw_spec_check_mesh_budget(const bw_spec *s, const char *sec, char *err,
                                    size_t errlen) {
  double facets, scratch;
  const char *key;
  bw_status st = robot_mesh_count(s, sec, &facets, &scratch, &key, err, errlen);
  if (st != BW_OK) return st;
  double need = facets * BW_BYTES_PER_FACET + scratch;
  const double budget = bw_spec_memory_budget_bytes(s);
  if (need > budget) {
    const char *ksec = strcmp(key, "mesh_edge_m") == 0 ? sec : "robot";
    double edge = strcmp(sec, "cosim") == 0 ? s->cosim.mesh_edge_m : s->robot.mesh_edge_m;
    if (!(facets < 1e300)) facets = 1e300, need = 1e300; /* "inf" says nothing */
    return bw_spec_key_error(s, ksec, key, err, errlen,
                             "the robot's mesh at %s.mesh_edge_m = %g m would have %.3g facets "
                             "(~%.3g GB) and this machine has ~%.3g GB for it",
                             sec, edge, facets, need / 1e9, budget / 1e9);
  }
  return BW_OK;
}

bw_status bw_spec_check_budget(const bw_spec *s, int run, char *err, size_t errlen) {
  bw_status st;
  const double r = s->robot.radius_m, L = s->robot.length_m;
  const double res = s->cosim.disturbed_res_m;
  const double budget = bw_spec_memory_budget_bytes(s);
  /* the disturbed-soil map: voxel centres must fall inside the robot (a
   * voxel wider than the shell's radius resolves nothing), and the map's
   * +-32768 voxels around the origin must reach the robot */
  if (res > r)
    return bw_spec_key_error(s, "cosim", "disturbed_res_m", err, errlen,
                             "voxels wider than the robot's radius (robot.radius_m = %g m) "
                             "resolve nothing: the map would stay empty; at most %g m",
                             r, r);
  /* from the start pose (robot.start_position_m, else robot.depth_m below
   * medium.surface_z_m) and the surface itself: a scenario translated far
   * from the origin must not run with an empty map */
  double pos[3], q[4];
  bw_spec_start_pose(s, pos, q);
  double reach = fmax(fabs(pos[0]), fmax(fabs(pos[1]), fabs(pos[2]))) + r + L;
  reach = fmax(reach, fabs(s->medium.surface_z_m));
  if (s->container.enabled) {
    double c = fmax(0.5 * s->container.size_m[0], fmax(0.5 * s->container.size_m[1], s->container.size_m[2]));
    reach = fmax(reach, c);
  }
  if (OCTOMAP_HALF_RANGE * res < reach)
    return bw_spec_key_error(s, "cosim", "disturbed_res_m", err, errlen,
                             "the map spans +-%g m around the origin (32768 voxels each way) and "
                             "the robot (from its start position) or the surface reaches %g m "
                             "from it: at least %.3g m",
                             OCTOMAP_HALF_RANGE * res, reach, reach / OCTOMAP_HALF_RANGE);
  const double vbody = BW_PI * r * r * L;
  const double voxels = vbody / (res * res * res); /* at the first pose alone */
  const double vox_bytes = voxels * BYTES_PER_VOXEL;
  /* the mesh the medium sees (a parametric robot; a mesh file is counted
   * when it is read) */
  double facets = 0.0, scratch = 0.0;
  const char *mesh_key = "mesh_edge_m";
  st = robot_mesh_count(s, "cosim", &facets, &scratch, &mesh_key, err, errlen);
  if (st != BW_OK) return st;
  const double fac_bytes = facets * BW_BYTES_PER_FACET + scratch;
  /* the samples and snapshots only of a run (a co-simulation built for its
   * start pose records none) */
  const double samples = run ? floor(s->sim.duration_s * s->sim.sample_hz) + 1.0 : 0.0;
  const double smp_bytes = samples * BYTES_PER_SAMPLE;
  double total = vox_bytes + fac_bytes + smp_bytes;
  if (!(total < 1e300)) total = 1e300; /* "inf" says nothing */
  if (total > budget) {
    const char *sec = "cosim", *key = "disturbed_res_m";
    char what[256];
    if (vox_bytes >= fac_bytes && vox_bytes >= smp_bytes) {
      snprintf(what, sizeof what, "%.3g voxels in the robot alone (~%.3g GB)", voxels, vox_bytes / 1e9);
    } else if (fac_bytes >= smp_bytes) {
      key = mesh_key;
      if (strcmp(key, "mesh_edge_m") != 0) sec = "robot";
      snprintf(what, sizeof what, "%.3g robot facets at cosim.mesh_edge_m = %g m (~%.3g GB)",
               facets, s->cosim.mesh_edge_m, fac_bytes / 1e9);
    } else {
      /* samples = duration x rate: blame the one further beyond its default */
      sec = "sim";
      key = s->sim.duration_s / key_default("sim", "duration_s") >
                    s->sim.sample_hz / key_default("sim", "sample_hz")
                ? "duration_s"
                : "sample_hz";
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

double bw_spec_run_bytes(const bw_spec *s, int run, int mesh_only) {
  double facets = 0.0, scratch = 0.0;
  const char *key;
  char err[512];
  if (robot_mesh_count(s, "cosim", &facets, &scratch, &key, err, sizeof err) != BW_OK) return NAN;
  const double mesh = facets * BW_BYTES_PER_FACET + scratch;
  if (mesh_only) return mesh;
  const double r = s->robot.radius_m, L = s->robot.length_m, res = s->cosim.disturbed_res_m;
  const double voxels = BW_PI * r * r * L / (res * res * res);
  const double samples = run ? floor(s->sim.duration_s * s->sim.sample_hz) + 1.0 : 0.0;
  return voxels * BYTES_PER_VOXEL + mesh + samples * BYTES_PER_SAMPLE;
}

double bw_spec_map_budget_bytes(const bw_spec *s) {
  double facets = 0.0, scratch = 0.0;
  const char *key;
  char err[512];
  if (robot_mesh_count(s, "cosim", &facets, &scratch, &key, err, sizeof err) != BW_OK)
    facets = 0.0;
  const double samples = floor(s->sim.duration_s * s->sim.sample_hz) + 1.0;
  const double rest = facets * BW_BYTES_PER_FACET + scratch + samples * BYTES_PER_SAMPLE;
  const double budget = bw_spec_memory_budget_bytes(s);
  /* a tenth of the budget at least: the run was admitted with its own volume */
  return fmax(budget - rest, 0.1 * budget);
}
