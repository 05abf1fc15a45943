/* examples/run_scenario.c — burrow as an installed library: load a scenario
 * with `--set`-style overrides, run its 3D co-simulation and print where the
 * robot went. Build it against the installed library with pkg-config
 *   cc -std=c11 run_scenario.c $(pkg-config --cflags --libs burrow) -o run_scenario
 * or with CMake (this folder's CMakeLists.txt: find_package(burrow)), then
 *   ./run_scenario scenarios/s_curve.ini sim.duration_s=2 cosim.mesh_edge_m=0.008
 * Its last line is the run's last sample as trajectory.csv writes it. */
#include <burrow/burrow.h>

#include <stdio.h>

int main(int argc, char **argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: %s SCENARIO.ini [section.key=value]...\n", argv[0]);
    return 2;
  }
  char err[2048];
  bw_case *c = NULL;
  bw_status st = bw_case_open(argv[1], argc - 2, (const char *const *)(argv + 2), &c, err, sizeof err);
  if (st != BW_OK) {
    fprintf(stderr, "run_scenario: %s\n", err); /* file:line: section.key = value: reason */
    return st == BW_EINPUT ? 2 : 1;
  }
  printf("burrow %s: scenario %s\n", bw_version(), bw_case_name(c));

  bw_cosim *sim = NULL;
  bw_traj t = {0};
  bw_run_summary sum;
  st = bw_case_cosim_create(c, &sim, err, sizeof err);
  if (st == BW_OK) st = bw_cosim_run(sim, &t, &sum, NULL, err, sizeof err);
  if (st == BW_OK) {
    printf("%d samples, net displacement %.6g m, path length %.6g m, %ld steps\n", t.n,
           sum.net_displacement_m, sum.path_length_m, sum.steps);
    int i = t.n - 1;
    const double *p = &t.pos[3 * i], *q = &t.quat[4 * i], *r = &t.rpy[3 * i];
    printf("%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%d,%.9g,%.9g\n", t.t[i],
           p[0], p[1], p[2], q[0], q[1], q[2], q[3], r[0] / BW_DEG, r[1] / BW_DEG, r[2] / BW_DEG,
           t.s_rel[i], t.v_axial[i], t.state[i], t.f_solenoid[i], t.psi[i] / BW_DEG);
  } else {
    fprintf(stderr, "run_scenario: %s\n", err);
  }
  bw_traj_free(&t);
  bw_cosim_free(sim);
  bw_case_free(c);
  return st == BW_OK ? 0 : 1;
}
