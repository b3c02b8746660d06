// SPDX-License-Identifier: MIT
#pragma once
/// MPI for sweeps: started only when the process was launched by mpirun (and the build has
/// MPI); otherwise one rank of one. The work queue is a counter on rank 0 that every rank
/// increments atomically (MPI_Fetch_and_op), so a rank takes the next run as it finishes one.
#include <cstddef>
#include <memory>
#include <string>

namespace pelletdem::cli {

class MpiSession {
 public:
  MpiSession(int* argc, char*** argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }
  bool active() const { return active_; }
  void barrier();
  /// Starts a shared counter at 0 (collective).
  void open_counter();
  /// The next value of the shared counter.
  std::size_t take_next();
  void close_counter();
  /// Sum over ranks (collective).
  long long sum(long long value);
  /// Rank 0's text on every rank (collective).
  void broadcast(std::string& text);
  /// Ends every rank of the job (an error on one rank must not leave the others waiting).
  [[noreturn]] void abort(int code);

 private:
  bool active_ = false;
  int rank_ = 0, size_ = 1;
  struct Window;
  std::unique_ptr<Window> window_;
  std::size_t local_counter_ = 0;
};

/// The process-wide session (made in main).
MpiSession& mpi();
void set_mpi(MpiSession* session);

}  // namespace pelletdem::cli
