/* app/sweep/sweep_mpi.c — a sweep over MPI ranks (OpenMPI).
 *
 * Rank 0 is the master: its first thread hands out point indices and receives
 * results; its other threads compute like any worker. Every rank runs
 * `threads` worker threads (OpenMP). A worker thread's message to rank 0
 * carries the result of the point it just finished and asks for the next; the
 * reply is the next index or -1 (none left); after a cheap point a thread asks
 * for its next one before computing the current one (a prefetch), so the
 * round trip hides behind the work. Rank 0 records each result as it
 * arrives, so a job killed at any moment loses only the points in flight.
 * Why a master and not a shared counter (MPI one-sided): the results have to
 * reach rank 0 as they finish anyway, for the record, so a result message that
 * also asks for the next point costs nothing extra, and the master always
 * knows which points are done; a window counter would still need those
 * messages and a second synchronisation to know what a dead rank left.
 * Results travel as raw bytes (doubles bit for bit), so the CSV does not
 * depend on which rank ran a point. */
#define _POSIX_C_SOURCE 200809L
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "sweep_internal.h"

int bw_sweep_mpi_launched(void) {
  /* OpenMPI's mpirun, PMIx (srun --mpi=pmix, OpenMPI 4+), PMI-2 (srun --mpi=pmi2) */
  const char *vars[] = {"OMPI_COMM_WORLD_SIZE", "PMIX_SIZE", "PMI_SIZE"};
  for (size_t i = 0; i < sizeof vars / sizeof vars[0]; ++i) {
    const char *v = getenv(vars[i]);
    if (v && atoi(v) > 0) return atoi(v);
  }
  /* srun with PMIx exports the rank but not always the size */
  if (getenv("PMIX_RANK")) return 1;
  return 0;
}

#ifdef BW_HAVE_MPI
#include <mpi.h>

enum { TAG_RESULT = 1, TAG_REPLY = 100 };

/* a worker thread's message: the point it finished (-1: none) and its result */
typedef struct {
  int point;
  int stopped; /* 1: the stop flag stopped the point: no result, not recorded */
  int want;   /* 1: reply with the next point (or -1: none left) */
  int thread; /* the reply's tag is TAG_REPLY + thread */
  bw_sweep_result result;
} wire;

const char *bw_sweep_mpi_library(void) {
  static char lib[MPI_MAX_LIBRARY_VERSION_STRING];
  int n;
  if (!lib[0]) {
    MPI_Get_library_version(lib, &n); /* callable before MPI_Init */
    lib[strcspn(lib, ",\n")] = '\0';
  }
  return lib;
}

bw_status bw_sweep_mpi_init(int *rank, int *size, char *err, size_t errlen) {
  int provided;
  if (MPI_Init_thread(NULL, NULL, MPI_THREAD_SERIALIZED, &provided) != MPI_SUCCESS)
    return bw_errorf(BW_EIO, err, errlen, "MPI_Init_thread failed");
  MPI_Comm_rank(MPI_COMM_WORLD, rank);
  MPI_Comm_size(MPI_COMM_WORLD, size);
  if (provided < MPI_THREAD_SERIALIZED) {
    MPI_Finalize();
    return bw_errorf(BW_EIO, err, errlen,
                     "the MPI library gives thread level %d, burrow needs MPI_THREAD_SERIALIZED",
                     provided);
  }
  return BW_OK;
}

void bw_sweep_mpi_finalize(void) { MPI_Finalize(); }

int bw_sweep_mpi_max(int v) {
  int out;
  MPI_Allreduce(&v, &out, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  return out;
}

int bw_sweep_mpi_bcast(int v) {
  MPI_Bcast(&v, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return v;
}

int bw_sweep_mpi_agree(unsigned long long v) {
  unsigned long long v0 = v;
  MPI_Bcast(&v0, 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
  return bw_sweep_mpi_max(v != v0) == 0;
}

/* ---- a worker rank's threads ---- */

/* a point cheaper than this is followed by a prefetch: the thread asks for
 * its next point before computing the current one, so that rank 0's reply
 * latency (a nap, a time slice on a shared core, the network) hides behind
 * the computation. Longer points ask after finishing, so that no point waits
 * queued behind a long one while another thread idles at the end. */
#define PREFETCH_BELOW_S 0.05

static void nap(long ns) {
  struct timespec ts = {0, ns};
  nanosleep(&ts, NULL);
}

/* send a message to rank 0; want: ask for a point (the reply is then
 * received blocking, or left pending in *req when req is given) */
static int ask(int point, const bw_sweep_result *r, int want, int *reply, MPI_Request *req) {
  wire w;
  memset(&w, 0, sizeof w);
  w.point = point;
  w.stopped = point >= 0 && !r;
  w.want = want;
  w.thread = omp_get_thread_num();
  if (r) w.result = *r;
  /* MPI_THREAD_SERIALIZED: one thread of this rank in MPI at a time; the
   * reply's tag is this thread's, so no thread takes another's reply */
#pragma omp critical(bw_sweep_mpi)
  {
    MPI_Send(&w, (int)sizeof w, MPI_BYTE, 0, TAG_RESULT, MPI_COMM_WORLD);
    if (want && req)
      MPI_Irecv(reply, 1, MPI_INT, 0, TAG_REPLY + w.thread, MPI_COMM_WORLD, req);
    else if (want)
      MPI_Recv(reply, 1, MPI_INT, 0, TAG_REPLY + w.thread, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  }
  return want ? *reply : -1;
}

static void await(MPI_Request *req) {
  for (int done = 0;;) {
#pragma omp critical(bw_sweep_mpi)
    MPI_Test(req, &done, MPI_STATUS_IGNORE);
    if (done) return;
    nap(20000);
  }
}

static void remote_work(const bw_sweep *sw, volatile sig_atomic_t *stop) {
  int reply, p = ask(-1, NULL, 1, &reply, NULL), cheap = 0;
  while (p >= 0) {
    MPI_Request req;
    int next = -1;
    if (cheap) ask(-1, NULL, 1, &next, &req); /* prefetch */
    bw_sweep_result r;
    char msg[1024];
    const double t0 = bw_wall_time();
    bw_status st = bw_sweep_eval(sw, p, stop, &r, msg, sizeof msg);
    if (st != BW_OK && st != BW_EINTERRUPTED)
      fprintf(stderr, "burrow sweep: point %d failed: %s\n", p, msg);
    const bw_sweep_result *res = st == BW_EINTERRUPTED ? NULL : &r; /* NULL: stopped */
    const int prefetched = cheap;
    cheap = bw_wall_time() - t0 < PREFETCH_BELOW_S;
    if (prefetched) {
      ask(p, res, 0, NULL, NULL);
      await(&req);
    } else {
      ask(p, res, 1, &next, NULL);
    }
    p = next;
  }
}

/* ---- rank 0's first thread: the master ---- */

/* CPU time of the calling thread: the master's own cost, whatever the load */
static double thread_cpu_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* serve the worker threads of the other ranks until each has been told that
 * no point is left. It polls (MPI_Iprobe) and naps when idle rather than
 * blocking in MPI_Recv, which OpenMPI implements as a busy wait that would
 * take a core from this rank's own workers. */
static void master(bw_sweep_local *L, int nremote, bw_sweep_mpi_stats *stats) {
  int stopped = 0, idle = 0, inflight = 0;
  const pid_t launcher = getppid();
  while (stopped < nremote || inflight > 0) {
    /* the launcher (mpirun, orted, slurmstepd) was killed: the job is over.
     * Ranks would otherwise compute on as orphans until OpenMPI notices
     * (seconds), holding the record. Every line written is whole. */
    if (getppid() != launcher) {
      fprintf(stderr, "burrow sweep: the MPI launcher died: stopping (rerun to resume)\n");
      bw_outfile_cleanup_all();
      signal(SIGTERM, SIG_DFL);
      raise(SIGTERM);
      _exit(143);
    }
    int flag;
    MPI_Status s;
    MPI_Iprobe(MPI_ANY_SOURCE, TAG_RESULT, MPI_COMM_WORLD, &flag, &s);
    if (!flag) {
      /* 10 us doubling to 160 us: a reply waits at most that long */
      nap(10000L << (idle < 4 ? idle : 4));
      ++idle;
      continue;
    }
    idle = 0;
    const double t0 = thread_cpu_s();
    wire w;
    MPI_Recv(&w, (int)sizeof w, MPI_BYTE, s.MPI_SOURCE, TAG_RESULT, MPI_COMM_WORLD,
             MPI_STATUS_IGNORE);
    /* a point stopped in flight comes back without a result: not recorded,
     * and no point is handed out after it (that rank had the signal) */
    int next = bw_sweep_local_next(L, w.point, w.point >= 0 && !w.stopped ? &w.result : NULL,
                                   w.want);
    if (w.point >= 0) --inflight, stats->remote_points += !w.stopped;
    if (w.want) {
      MPI_Send(&next, 1, MPI_INT, s.MPI_SOURCE, TAG_REPLY + w.thread, MPI_COMM_WORLD);
      if (next < 0)
        ++stopped; /* each thread is told once: it asks no more */
      else
        ++inflight;
    }
    stats->master_busy_s += thread_cpu_s() - t0;
  }
}

bw_status bw_sweep_run_mpi(const bw_sweep *sw, const bw_sweep_opts *o, bw_sweep_result *results,
                           int *nresumed, bw_sweep_mpi_stats *stats, char *err, size_t errlen) {
  bw_sweep_mpi_stats local_stats;
  if (!stats) stats = &local_stats;
  memset(stats, 0, sizeof *stats);
  int rank, size;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  int threads = bw_sweep_threads(o->threads), total = 0;
  /* how many worker threads rank 0 serves */
  MPI_Reduce(&threads, &total, 1, MPI_INT, MPI_SUM, 0, MPI_COMM_WORLD);
  bw_status st = BW_OK;
  if (rank == 0) {
    bw_sweep_local L;
    st = bw_sweep_local_begin(&L, sw, o, results, nresumed, err, errlen);
    if (bw_sweep_mpi_bcast(st) != BW_OK) return st;
    const int nremote = total - threads;
    /* thread 0 (the one that called MPI_Init) is the only one in MPI here */
#pragma omp parallel num_threads(threads + 1)
    {
      if (omp_get_thread_num() == 0)
        master(&L, nremote, stats);
      else
        bw_sweep_work(sw, &L.base);
    }
    bw_sweep_work(sw, &L.base); /* whatever a short thread team left */
    st = bw_sweep_local_end(&L, err, errlen);
  } else {
    st = (bw_status)bw_sweep_mpi_bcast(0);
    if (st != BW_OK) return bw_errorf(st, err, errlen, "rank 0 could not start the sweep");
#pragma omp parallel num_threads(threads)
    remote_work(sw, o->stop);
  }
  st = (bw_status)bw_sweep_mpi_bcast(st);
  if (st == BW_EINTERRUPTED && rank != 0) return bw_errorf(st, err, errlen, "interrupted");
  if (st != BW_OK && rank != 0) return bw_errorf(st, err, errlen, "rank 0 failed to record the sweep");
  return st;
}

#else /* built without MPI */

const char *bw_sweep_mpi_library(void) { return NULL; }

bw_status bw_sweep_mpi_init(int *rank, int *size, char *err, size_t errlen) {
  *rank = 0;
  *size = 1;
  return bw_errorf(BW_EINPUT, err, errlen, "this burrow is built without MPI (see burrow --version)");
}

void bw_sweep_mpi_finalize(void) {}
int bw_sweep_mpi_max(int v) { return v; }
int bw_sweep_mpi_bcast(int v) { return v; }
int bw_sweep_mpi_agree(unsigned long long v) { return (void)v, 1; }

bw_status bw_sweep_run_mpi(const bw_sweep *sw, const bw_sweep_opts *o, bw_sweep_result *results,
                           int *nresumed, bw_sweep_mpi_stats *stats, char *err, size_t errlen) {
  if (stats) memset(stats, 0, sizeof *stats);
  return bw_sweep_run(sw, o, results, nresumed, err, errlen);
}

#endif
