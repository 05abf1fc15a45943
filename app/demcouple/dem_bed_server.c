/* app/demcouple/dem_bed_server.c — burrow-dem-bed: the LIGGGHTS side of the
 * robot in a DEM bed. A separate process (under mpirun for several ranks), so
 * that LIGGGHTS' own error exits end this process, not the co-simulation that
 * holds the run's results.
 *
 *   burrow-dem-bed DIR
 *
 * Rank 0 reads one request per line from the FIFO DIR/to_bed and answers each
 * on DIR/from_bed; every rank executes every request (LIGGGHTS' commands and
 * reductions are collective). LIGGGHTS' log goes to DIR/log.liggghts.
 *   C <command>      one LIGGGHTS command                 -> "OK"
 *   F <file>         a LIGGGHTS input file                 -> "OK <atoms>"
 *   S <k> <a> <12 values>  the coupling step: the variables sv{x,y,z},
 *                    sw{x,y,z}, tv{x,y,z}, tw{x,y,z} set to the 12 values,
 *                    then k DEM steps; a = 1 reads the fix ave/time "wrench",
 *                    a = 0 the stress fixes "shell" and "tip" directly (the
 *                    reference points always from those, where the meshes are)
 *                    -> "OK" and 18 numbers: force, moment, reference point of
 *                    the shell, then of the tip
 *   Q                the end
 * Any failure to read or to start ends the process with status 1. */
#define _POSIX_C_SOURCE 200809L
#include <mpi.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <liggghts/library.h>

#define LINE_MAX_BYTES 65536

/* rank 0's request, the same on every rank; NULL at the end */
static char *next_request(FILE *in, int rank, char *buf) {
  int len = 0;
  if (rank == 0) {
    if (!fgets(buf, LINE_MAX_BYTES, in)) {
      len = 0;
    } else {
      len = (int)strlen(buf);
      if (len > 0 && buf[len - 1] == '\n') buf[--len] = '\0';
      ++len; /* with its terminator */
    }
  }
  MPI_Bcast(&len, 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (len <= 0) return NULL;
  MPI_Bcast(buf, len, MPI_CHAR, 0, MPI_COMM_WORLD);
  return buf;
}

static double fix_value(void *lmp, const char *id, int i) {
  double *p = lammps_extract_fix(lmp, (char *)id, 0, 1, i, 0);
  if (!p) return 0.0 / 0.0;
  double v = *p;
  lammps_free(p);
  return v;
}

static int step(void *lmp, const char *req, FILE *out, int rank, int *first) {
  static const char *const var[12] = {"svx", "svy", "svz", "swx", "swy", "swz",
                                      "tvx", "tvy", "tvz", "twx", "twy", "twz"};
  char *end;
  long k = strtol(req, &end, 10);
  long avg = strtol(end, &end, 10);
  char cmd[256];
  for (int i = 0; i < 12; ++i) {
    double v = strtod(end, &end);
    snprintf(cmd, sizeof cmd, "variable %s equal %.17g", var[i], v);
    lammps_command(lmp, cmd);
  }
  if (k < 1) return 1;
  snprintf(cmd, sizeof cmd, *first ? "run %ld post no" : "run %ld pre no post no", k);
  *first = 0;
  lammps_command(lmp, cmd);
  double r[18];
  for (int p = 0; p < 2; ++p)
    for (int i = 0; i < 9; ++i)
      /* the reference point where the mesh is now, not its mean over the steps */
      r[9 * p + i] = avg && i < 6 ? fix_value(lmp, "wrench", 9 * p + i)
                                  : fix_value(lmp, p == 0 ? "shell" : "tip", i);
  if (rank == 0) {
    fputs("OK", out);
    for (int i = 0; i < 18; ++i) fprintf(out, " %.17g", r[i]);
    fputc('\n', out);
    fflush(out);
  }
  return 0;
}

int main(int argc, char **argv) {
  MPI_Init(&argc, &argv);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (argc != 2) {
    if (rank == 0) fprintf(stderr, "usage: burrow-dem-bed DIR (started by burrow run --model dem)\n");
    MPI_Finalize();
    return 2;
  }
  char path[4096], log[4096], screen[4096];
  FILE *in = NULL, *out = NULL;
  int ok = 1;
  if (rank == 0) {
    /* answers first: burrow holds that FIFO's reading end open before it
     * starts this process, and opens the requests' end once this one is
     * reading, so its first read always finds a writer */
    snprintf(path, sizeof path, "%s/from_bed", argv[1]);
    out = fopen(path, "w");
    snprintf(path, sizeof path, "%s/to_bed", argv[1]);
    in = out ? fopen(path, "r") : NULL;
    ok = in && out;
  }
  MPI_Bcast(&ok, 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (!ok) {
    if (rank == 0) fprintf(stderr, "burrow-dem-bed: cannot open the requests of %s\n", argv[1]);
    MPI_Finalize();
    return 1;
  }
  snprintf(log, sizeof log, "%s/log.liggghts", argv[1]);
  snprintf(screen, sizeof screen, "%s/screen.liggghts", argv[1]);
  /* a screen file, not "none": LIGGGHTS' mesh reader prints to it unchecked */
  char *largs[] = {"liggghts", "-screen", screen, "-log", log};
  void *lmp = NULL;
  lammps_open(5, largs, MPI_COMM_WORLD, &lmp);
  char *buf = malloc(LINE_MAX_BYTES);
  int first = 1, rc = 0;
  char *req;
  while (buf && (req = next_request(in, rank, buf)) != NULL) {
    if (req[0] == 'Q') break;
    if (req[0] == 'C' && req[1] == ' ') {
      lammps_command(lmp, req + 2);
      if (rank == 0) fputs("OK\n", out), fflush(out);
    } else if (req[0] == 'F' && req[1] == ' ') {
      lammps_file(lmp, req + 2);
      if (rank == 0) fprintf(out, "OK %d\n", lammps_get_natoms(lmp)), fflush(out);
    } else if (req[0] == 'S' && req[1] == ' ') {
      if (step(lmp, req + 2, out, rank, &first)) {
        rc = 1;
        break;
      }
    } else {
      rc = 1;
      break;
    }
  }
  free(buf);
  lammps_close(lmp);
  if (in) fclose(in);
  if (out) fclose(out);
  MPI_Finalize();
  return rc;
}
