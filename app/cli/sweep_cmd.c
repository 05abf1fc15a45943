/* app/cli/sweep_cmd.c — `burrow sweep`: one process, MPI ranks, shards, merges.
 *
 * Under MPI every rank runs this function; the steps that may fail on one
 * rank only are followed by an agreement (the largest exit code), so that
 * every rank returns the same code and none waits for a rank that left. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "commands_internal.h"
#include "output.h"
#include "spec_defs.h"
#include "sweep.h"

typedef struct {
  int rank, size, mpi; /* mpi: the ranks talk (MPI is initialised) */
} ranks;

/* the exit code every rank returns: the largest; the message is printed by
 * rank 0, or by the failing rank when rank 0 did not fail */
static int agree(const ranks *R, int rc, const char *msg) {
  if (!R->mpi) {
    if (rc && msg) fprintf(stderr, "burrow: %s\n", msg);
    return rc;
  }
  int rc0 = bw_sweep_mpi_bcast(rc), all = bw_sweep_mpi_max(rc);
  if (rc && msg && R->rank == 0)
    fprintf(stderr, "burrow: %s\n", msg);
  else if (rc && msg && rc0 == 0)
    fprintf(stderr, "burrow (rank %d): %s\n", R->rank, msg);
  return all;
}

/* the MPI ranks on this node (they share its memory): Open MPI's and
 * MPICH's environment, else 1 */
static int local_ranks(void) {
  const char *v = getenv("OMPI_COMM_WORLD_LOCAL_SIZE");
  if (!v) v = getenv("MPI_LOCALNRANKS");
  long n = v ? strtol(v, NULL, 10) : 1;
  return n >= 1 && n <= 100000 ? (int)n : 1;
}

/* "K/N" with 0 <= K < N */
static int parse_shard(const char *text, int *k, int *n) {
  char *end;
  long a = strtol(text, &end, 10), b;
  if (end == text || *end != '/') return 0;
  const char *s = end + 1;
  b = strtol(s, &end, 10);
  if (end == s || *end || b < 1 || b > 1000000 || a < 0 || a >= b) return 0;
  *k = (int)a;
  *n = (int)b;
  return 1;
}

static bw_status write_outputs(const bw_sweep *sw, const bw_sweep_result *res, const char *dir,
                               const int count[BW_POINT_NSTATUS], int resumed, int nshard, const ranks *R,
                               int threads, const bw_sweep_mpi_stats *stats, double wall,
                               char *err, size_t errlen) {
  char path[1200];
  bw_path_join(path, sizeof path, dir, "sweep.csv");
  bw_status st = bw_sweep_write_csv(sw, res, path, err, errlen);
  if (st == BW_OK && sw->spec.output.plots && bw_sweep_plottable(sw)) {
    bw_path_join(path, sizeof path, dir, "sweep.png");
    st = bw_sweep_plot(sw, res, path, err, errlen);
  }
  if (st != BW_OK) return st;
  cJSON *root = cJSON_CreateObject();
  cJSON_AddStringToObject(root, "model", sw->model->name);
  cJSON_AddNumberToObject(root, "points", sw->npoints);
  for (int k = 0; k < BW_POINT_NSTATUS; ++k)
    cJSON_AddNumberToObject(root, bw_point_status_name(k), count[k]);
  cJSON_AddNumberToObject(root, "resumed", resumed);
  if (nshard > 1) {
    cJSON_AddNumberToObject(root, "merged_shards", nshard);
  } else {
    cJSON_AddNumberToObject(root, "ranks", R->size);
    cJSON_AddNumberToObject(root, "threads_per_rank", threads);
    if (R->size > 1) {
      cJSON_AddNumberToObject(root, "points_by_other_ranks", stats->remote_points);
      bw_json_num(root, "master_busy_s", stats->master_busy_s);
    }
  }
  bw_json_num(root, "wall_time_s", wall);
  cJSON_AddItemToObject(root, "base_scenario", bw_spec_to_json(&sw->spec));
  bw_path_join(path, sizeof path, dir, "sweep.json");
  st = bw_json_write(root, path, err, errlen);
  cJSON_Delete(root);
  return st;
}

static int sweep_main(const bw_cli_opts *o, const ranks *R) {
  char err[2048], dir[1024], rec[1200];
  bw_sweep *sw = malloc(sizeof *sw);
  bw_status st = sw ? BW_OK : bw_errorf(BW_ENOMEM, err, sizeof err, "out of memory");
  if (st == BW_OK) st = bw_sweep_load(o->scenario, sw, err, sizeof err);
  for (int i = 0; st == BW_OK && i < o->nset; ++i) st = bw_scenario_set(&sw->spec, o->set[i], err, sizeof err);
  if (st == BW_OK && o->nset) {
    bw_spec t;
    for (int p = 0; st == BW_OK && p < sw->npoints; ++p) st = bw_sweep_point(sw, p, &t, err, sizeof err);
  }
  int rc = agree(R, bw_cli_exit_code(st), err);
  if (rc) {
    free(sw);
    return rc;
  }
  /* the options */
  bw_sweep_opts so = bw_sweep_opts_default();
  so.threads = sw->spec.sim.threads;
  so.progress = o->progress && R->rank == 0;
  const char *tv = bw_cli_named(o, "threads"), *shv = bw_cli_named(o, "shard");
  const char *const *merge;
  int nmerge = bw_cli_named_list(o, "merge", &merge);
  rc = 0;
  if (tv) {
    char *end;
    long v = strtol(tv, &end, 10);
    if (*end || v < 0 || v > 1024) {
      snprintf(err, sizeof err, "sweep --threads %s: expected an integer in [0, 1024]", tv);
      rc = 2;
    }
    so.threads = (int)v;
  }
  if (!rc && shv && !parse_shard(shv, &so.shard, &so.nshard)) {
    snprintf(err, sizeof err, "sweep --shard %s: expected K/N with 0 <= K < N (e.g. --shard 0/4)", shv);
    rc = 2;
  }
  if (!rc && shv && nmerge) {
    snprintf(err, sizeof err, "sweep: --shard runs a part and --merge joins the parts: give one of them");
    rc = 2;
  }
  /* every rank must run the same sweep */
  if (!rc && R->mpi && !bw_sweep_mpi_agree(bw_sweep_hash(sw))) {
    snprintf(err, sizeof err, "%s: the ranks read different sweeps (is the file the same on every node?)",
             sw->path);
    rc = 2;
  }
  /* the runs of every thread are in memory at once, each with its map: the
   * threads times the largest point's estimate must fit (MPI ranks on one
   * node share its memory too); fewer threads when they do not, and each
   * run plans its map with its share */
  if (!rc && !nmerge) {
    const int local = local_ranks();
    const double budget = bw_memory_budget_bytes() / local;
    const int want = bw_sweep_threads(so.threads);
    int fit, wp;
    double worst;
    if (!bw_sweep_threads_in_memory(sw, want, budget, &fit, &worst, &wp)) {
      /* no point fits alone: the first one's own budget check names the key */
      sw->spec.runs_at_once = local;
      st = bw_sweep_check_point(sw, 0, err, sizeof err);
      if (st == BW_OK)
        snprintf(err, sizeof err,
                 "%s: no point of the sweep fits in the ~%.3g GB this process has for its "
                 "runs%s",
                 sw->path, budget / 1e9,
                 local > 1 ? " (the node's memory over its MPI ranks)" : "");
      rc = 2;
    } else if (fit < want) {
      if (R->rank == 0)
        fprintf(stderr,
                "burrow sweep: note: %d threads would hold %d %s runs in memory at once, up to "
                "~%.3g GB each (point %d), more than the ~%.3g GB this %s has for them: running "
                "on %d threads (the results do not depend on it)\n",
                want, want, sw->model->name, worst / 1e9, wp, budget / 1e9,
                local > 1 ? "rank" : "machine", fit);
      so.threads = fit;
    }
    sw->spec.runs_at_once = bw_sweep_threads(so.threads) * local;
  }
  /* the first point's model is built before the folder is made: a base
   * scenario the model refuses (a mesh, a hull, a turn table row) leaves no
   * folder or lock; points further on that it refuses are failed points */
  if (!rc && !nmerge && R->rank == 0 && so.shard < sw->npoints) {
    st = bw_sweep_check_point(sw, so.shard, err, sizeof err);
    if (st != BW_OK) rc = bw_cli_exit_code(st);
  }
  int odrc = 0; /* bw_cli_out_dir prints its own message */
  char lock[64]; /* shards may run at once into one folder: one lock each */
  snprintf(lock, sizeof lock, ".burrow-shard-%d-of-%d.lock", so.shard, so.nshard);
  if (!rc && R->rank == 0)
    odrc = bw_cli_out_dir_lock(o, &sw->spec, so.nshard > 1 ? lock : NULL, dir, sizeof dir);
  if ((rc = agree(R, rc ? rc : odrc, rc ? err : NULL))) {
    free(sw);
    return rc;
  }
  bw_sweep_result *res = NULL;
  if (R->rank == 0) {
    res = calloc((size_t)sw->npoints, sizeof *res);
    if (!res) {
      snprintf(err, sizeof err, "out of memory for the sweep's results (%d points)", sw->npoints);
      rc = 1;
    }
  }
  if ((rc = agree(R, rc, err))) {
    free(sw);
    return rc;
  }
  int resumed = 0, nshard = 1;
  bw_sweep_mpi_stats stats = {0, 0.0};
  double w0 = bw_wall_time();
  if (nmerge) {
    if (R->rank == 0) st = bw_sweep_merge(sw, merge, nmerge, res, &nshard, err, sizeof err);
  } else {
    bw_sweep_record_name(rec, sizeof rec, dir, so.shard, so.nshard);
    so.record = R->rank == 0 ? rec : NULL;
    /* the first Ctrl-C (SIGTERM, or mpirun forwarding either) stops handing
     * out points; points in flight finish or stop; the record keeps every
     * finished one */
    so.stop = &bw_cli_stop;
    bw_cli_graceful = 1;
    if (R->mpi)
      st = bw_sweep_run_mpi(sw, &so, res, &resumed, &stats, err, sizeof err);
    else
      st = bw_sweep_run(sw, &so, res, &resumed, err, sizeof err);
  }
  double wall = bw_wall_time() - w0;
  bw_cli_graceful = 0; /* writing the outputs: a signal ends the process (temporaries removed) */
  if (st == BW_EINTERRUPTED) { /* an incomplete grid: no sweep.csv, json or plot */
    if (R->rank == 0)
      fprintf(stderr, "sweep: %s; the record is %s; rerun the same command to resume\n", err, rec);
    free(res);
    free(sw);
    return agree(R, bw_cli_exit_code(st), NULL);
  }
  int count[BW_POINT_NSTATUS] = {0};
  char counts[512];
  if (R->rank == 0 && st == BW_OK) {
    for (int p = so.shard; p < sw->npoints; p += so.nshard)
      if (res[p].status >= 0 && res[p].status < BW_POINT_NSTATUS) count[res[p].status]++;
    bw_point_counts(count, counts, sizeof counts);
    if (so.nshard > 1) { /* a part: its record is its output */
      if (!o->quiet) {
        int done = 0;
        for (int k = 0; k < BW_POINT_NSTATUS; ++k) done += count[k];
        printf("sweep shard %d/%d: %d of %d points of model %s (%s; %d resumed) in %.3g s\n",
               so.shard, so.nshard, done, sw->npoints, sw->model->name, counts, resumed, wall);
        printf("results: %s; when every shard is done: burrow sweep %s --merge %s\n", rec,
               sw->path, dir);
      }
    } else {
      st = write_outputs(sw, res, dir, count, resumed, nshard, R, bw_sweep_threads(so.threads),
                         &stats, wall, err, sizeof err);
      if (st == BW_OK && !nmerge && !count[3]) bw_sweep_record_remove(rec); /* nothing to resume */
      if (st == BW_OK && !o->quiet) {
        printf("sweep: %d points of model %s (%s; ", sw->npoints, sw->model->name, counts);
        if (nmerge)
          printf("merged from %d shards)\n", nshard);
        else
          printf("%d resumed) in %.3g s on %d rank%s x %d threads\n", resumed, wall, R->size,
                 R->size > 1 ? "s" : "", bw_sweep_threads(so.threads));
        printf("results: %s/{sweep.csv, sweep.json%s}\n", dir,
               sw->spec.output.plots && bw_sweep_plottable(sw) ? ", sweep.png" : "");
        if (count[3] && !nmerge)
          printf("%d failed points are kept as failed in %s: delete it to run them again\n",
                 count[3], rec);
      }
    }
  }
  rc = st != BW_OK ? bw_cli_exit_code(st) : count[3] ? 1 : 0;
  free(res);
  free(sw);
  return agree(R, rc, st != BW_OK ? err : NULL);
}

int bw_cmd_sweep(const bw_cli_command *cmd, const bw_cli_opts *o) {
  (void)cmd;
  char err[512];
  ranks R = {0, 1, 0};
  int launched = bw_sweep_mpi_launched();
  if (launched && bw_sweep_mpi_library()) {
    bw_status st = bw_sweep_mpi_init(&R.rank, &R.size, err, sizeof err);
    if (st != BW_OK) {
      fprintf(stderr, "burrow: %s\n", err);
      return 3;
    }
    R.mpi = 1;
  } else if (launched > 1) {
    fprintf(stderr,
            "burrow: sweep: started as %d MPI ranks, but this burrow is built without MPI (burrow "
            "--version): rebuild with libopenmpi-dev installed, or split the sweep with --shard K/N\n",
            launched);
    return 2;
  }
  int rc = sweep_main(o, &R);
  if (R.mpi) bw_sweep_mpi_finalize();
  return rc;
}
