// SPDX-License-Identifier: MIT
#include "mpi_session.hpp"

#include <cstdint>
#include <cstdlib>
#include <string>

#ifdef PELLETDEM_WITH_MPI
#include <mpi.h>
#endif

namespace pelletdem::cli {
namespace {

MpiSession* g_session = nullptr;

bool launched_by_mpirun() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "MPI_LOCALNRANKS"})
    if (std::getenv(v) != nullptr) return true;
  return false;
}

}  // namespace

struct MpiSession::Window {
#ifdef PELLETDEM_WITH_MPI
  MPI_Win win = MPI_WIN_NULL;
  std::int64_t* base = nullptr;
#endif
};

MpiSession::MpiSession(int* argc, char*** argv) {
#ifdef PELLETDEM_WITH_MPI
  // Only the commands that spread runs over ranks join MPI; their runs are child processes
  // started with the MPI variables removed, so they never do.
  const bool spreads =
      *argc > 1 && (std::string((*argv)[1]) == "sweep" || std::string((*argv)[1]) == "calibrate");
  if (!spreads || !launched_by_mpirun()) return;
  MPI_Init(argc, argv);
  active_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
#else
  (void)argc;
  (void)argv;
#endif
}

MpiSession::~MpiSession() {
#ifdef PELLETDEM_WITH_MPI
  close_counter();
  if (active_) MPI_Finalize();
#endif
}

void MpiSession::barrier() {
#ifdef PELLETDEM_WITH_MPI
  if (active_) MPI_Barrier(MPI_COMM_WORLD);
#endif
}

void MpiSession::open_counter() {
  local_counter_ = 0;
#ifdef PELLETDEM_WITH_MPI
  if (!active_) return;
  window_ = std::make_unique<Window>();
  const MPI_Aint bytes = rank_ == 0 ? sizeof(std::int64_t) : 0;
  MPI_Win_allocate(bytes, sizeof(std::int64_t), MPI_INFO_NULL, MPI_COMM_WORLD, &window_->base,
                   &window_->win);
  if (rank_ == 0) {
    MPI_Win_lock(MPI_LOCK_EXCLUSIVE, 0, 0, window_->win);
    *window_->base = 0;
    MPI_Win_unlock(0, window_->win);
  }
  MPI_Barrier(MPI_COMM_WORLD);
#endif
}

std::size_t MpiSession::take_next() {
#ifdef PELLETDEM_WITH_MPI
  if (active_ && window_) {
    const std::int64_t one = 1;
    std::int64_t got = 0;
    MPI_Win_lock(MPI_LOCK_SHARED, 0, 0, window_->win);
    MPI_Fetch_and_op(&one, &got, MPI_INT64_T, 0, 0, MPI_SUM, window_->win);
    MPI_Win_unlock(0, window_->win);
    return static_cast<std::size_t>(got);
  }
#endif
  return local_counter_++;
}

void MpiSession::close_counter() {
#ifdef PELLETDEM_WITH_MPI
  if (active_ && window_) {
    MPI_Barrier(MPI_COMM_WORLD);
    MPI_Win_free(&window_->win);
  }
#endif
  window_.reset();
}

long long MpiSession::sum(long long value) {
#ifdef PELLETDEM_WITH_MPI
  if (active_) {
    long long total = 0;
    MPI_Allreduce(&value, &total, 1, MPI_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
    return total;
  }
#endif
  return value;
}

void MpiSession::broadcast(std::string& text) {
#ifdef PELLETDEM_WITH_MPI
  if (!active_) return;
  long long size = static_cast<long long>(text.size());
  MPI_Bcast(&size, 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
  text.resize(static_cast<std::size_t>(size));
  MPI_Bcast(text.data(), static_cast<int>(size), MPI_CHAR, 0, MPI_COMM_WORLD);
#else
  (void)text;
#endif
}

void MpiSession::abort(int code) {
#ifdef PELLETDEM_WITH_MPI
  if (active_) MPI_Abort(MPI_COMM_WORLD, code);
#endif
  std::exit(code);
}

MpiSession& mpi() {
  return *g_session;
}
void set_mpi(MpiSession* session) {
  g_session = session;
}

}  // namespace pelletdem::cli
