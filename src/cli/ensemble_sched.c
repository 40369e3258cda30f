/* Scheduling the members of saren ensemble: one process with OpenMP threads,
 * or MPI with rank 0 as a pure scheduler (docs/ensemble.md).
 *
 * Rank 0 computes nothing: it waits for a finished member with MPI_Iprobe and
 * a 1 ms sleep (so it costs ~no CPU and can share a core with a worker: run
 * N + 1 ranks on N cores), journals the result at once and hands the next
 * member to that rank. Members are handed out in index order as ranks finish,
 * so costly members (a switching site) do not hold the others up. */
#define _POSIX_C_SOURCE 200809L /* nanosleep */
#include <gsl/gsl_errno.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "ensemble_cli.h"

/* members already in the journal when this run started: the progress line's rate and
 * ETA count only the members run here */
static int progress_base;

/* the run's progress line on stderr (cli_progress: every few seconds off a terminal,
 * --quiet silences it), started before the first member */
static void progress_start(const ens_ctx *E) {
  progress_base = E->ndone;
  cli_progress("ensemble", 0, E->members - progress_base, "");
}

static void progress(const ens_ctx *E, int m) {
  const saren_ens_result *r = &E->res[(size_t)m * E->nsites];
  double cpu = 0;
  int failed = 0;
  for (int s = 0; s < E->nsites; s++) { cpu += r[s].cpu; failed += r[s].failed; }
  printf("member %4d done (%d/%d): %.2f s CPU%s\n", m, E->ndone, E->members, cpu, failed ? ", failed at a site" : "");
  fflush(stdout);
  char extra[64];
  snprintf(extra, sizeof extra, "(%d/%d members)", E->ndone, E->members);
  cli_progress("ensemble", E->ndone - progress_base, E->members - progress_base, extra);
  if (E->ndone == E->members) cli_progress_end();
}

int ens_run_local(ens_ctx *E, saren_error *err) {
  int *todo = malloc((size_t)E->members * sizeof *todo), n = 0;
  if (!todo) { saren_fail(err, SAREN_ENOMEM, "out of memory"); return 1; }
  for (int m = 0; m < E->members; m++) if (!E->done[m]) todo[n++] = m;
  int threads = cli_threads(E->threads, n), bad = 0;
  /* GSL's error handler is one process-wide pointer that the climate code
   * saves, turns off and restores around its root finds (src/climate/cvode.c,
   * site.c). Two threads doing that at once can leave the default handler
   * (abort) installed while the other relies on error codes; off for the whole
   * run, every save and restore stores the same value. Every GSL status is
   * checked by its caller. */
  if (threads > 1) gsl_set_error_handler_off();
  printf("saren ensemble: %d members to run (%d already in the journal) on %d threads\n", n, E->ndone, threads);
  progress_start(E);
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (int i = 0; i < n; i++) {
    int m = todo[i];
    saren_ens_result *r = &E->res[(size_t)m * E->nsites];
    int stop;
#pragma omp atomic read
    stop = bad;
    if (stop) continue;
    ens_run_member(E, m, r);
#pragma omp critical(ens_journal)
    {
      saren_error e = {0};
      if (!bad && saren_ens_journal_append(E->jr, m, r, &e)) { bad = 1; *err = e; }
      if (!bad) { E->done[m] = 1; E->ndone++; progress(E, m); }
    }
  }
  free(todo);
  return bad;
}

#ifdef SAREN_HAVE_MPI
#include <mpi.h>

enum { TAG_RESULT = 1, TAG_WORK = 2 };

int ens_mpi_bcast_int(int v) {
  MPI_Bcast(&v, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return v;
}

int ens_mpi_init(int *rank, int *size) {
  /* started by mpirun / srun? (Open MPI, MPICH/PMI, PMIx) */
  if (!getenv("OMPI_COMM_WORLD_SIZE") && !getenv("PMI_SIZE") && !getenv("PMIX_RANK")) return 0;
  if (MPI_Init(NULL, NULL) != MPI_SUCCESS) return 0;
  MPI_Comm_rank(MPI_COMM_WORLD, rank);
  MPI_Comm_size(MPI_COMM_WORLD, size);
  return 1;
}

void ens_mpi_finalize(void) { MPI_Finalize(); }

/* worker: ask, run, send back, until told to stop (member -1) */
static void worker(ens_ctx *E) {
  size_t len = sizeof(int) + (size_t)E->nsites * sizeof(saren_ens_result);
  char *buf = calloc(1, len);
  int m = -1;
  if (!buf) MPI_Abort(MPI_COMM_WORLD, 1);
  for (;;) {
    memcpy(buf, &m, sizeof m);
    MPI_Send(buf, (int)len, MPI_BYTE, 0, TAG_RESULT, MPI_COMM_WORLD);
    MPI_Recv(&m, 1, MPI_INT, 0, TAG_WORK, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (m < 0) break;
    ens_run_member(E, m, (saren_ens_result *)(buf + sizeof(int)));
  }
  free(buf);
}

/* rank 0: hand out the members not done, journal each result as it arrives */
static int scheduler(ens_ctx *E, int size, saren_error *err) {
  size_t len = sizeof(int) + (size_t)E->nsites * sizeof(saren_ens_result);
  char *buf = malloc(len);
  int next = 0, active = size - 1, bad = 0;
  if (!buf) MPI_Abort(MPI_COMM_WORLD, 1);
  printf("saren ensemble: %d members to run (%d already in the journal) on %d worker ranks (rank 0 schedules)\n",
         E->members - E->ndone, E->ndone, size - 1);
  progress_start(E);
  const struct timespec nap = {0, 1000000}; /* 1 ms: the scheduler polls, it does not spin */
  while (active > 0) {
    int flag = 0;
    MPI_Status stt;
    MPI_Iprobe(MPI_ANY_SOURCE, TAG_RESULT, MPI_COMM_WORLD, &flag, &stt);
    if (!flag) { nanosleep(&nap, NULL); continue; }
    MPI_Recv(buf, (int)len, MPI_BYTE, stt.MPI_SOURCE, TAG_RESULT, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    int m;
    memcpy(&m, buf, sizeof m);
    if (m >= 0 && !bad) {
      saren_ens_result *r = &E->res[(size_t)m * E->nsites];
      memcpy(r, buf + sizeof(int), (size_t)E->nsites * sizeof *r);
      if (saren_ens_journal_append(E->jr, m, r, err)) bad = 1;
      else { E->done[m] = 1; E->ndone++; progress(E, m); }
    }
    while (next < E->members && E->done[next]) next++;
    int give = (!bad && next < E->members) ? next++ : -1;
    if (give < 0) active--;
    MPI_Send(&give, 1, MPI_INT, stt.MPI_SOURCE, TAG_WORK, MPI_COMM_WORLD);
  }
  free(buf);
  return bad;
}

int ens_run_mpi(ens_ctx *E, int rank, int size, saren_error *err) {
  if (rank == 0) return scheduler(E, size, err);
  worker(E);
  return 0;
}
#else
int ens_mpi_init(int *rank, int *size) {
  *rank = 0; *size = 1;
  return 0;
}
int ens_mpi_bcast_int(int v) { return v; }
void ens_mpi_finalize(void) {}
int ens_run_mpi(ens_ctx *E, int rank, int size, saren_error *err) { (void)rank; (void)size; return ens_run_local(E, err); }
#endif
