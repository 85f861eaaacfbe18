#pragma once
// The few collective operations a sweep needs, with MPI when the program was built
// with SHOTDYN_MPI and started by mpirun, otherwise a single process. Keeping MPI
// behind this interface keeps it out of every other file.

#include <string>
#include <utility>
#include <vector>

namespace shotdyn {

class SweepComm {
 public:
  /// Initialises MPI only when built with it and the environment shows an MPI launcher
  /// (OMPI_COMM_WORLD_SIZE, PMIX_RANK or PMI_SIZE); a plain start stays serial.
  SweepComm(int* argc, char*** argv);
  ~SweepComm();
  SweepComm(const SweepComm&) = delete;
  SweepComm& operator=(const SweepComm&) = delete;

  [[nodiscard]] int Rank() const { return rank_; }
  [[nodiscard]] int Size() const { return size_; }
  [[nodiscard]] bool Active() const { return active_; }
  /// Gathers every rank's (run index, text) pairs on rank 0 (others get an empty list).
  [[nodiscard]] std::vector<std::pair<int, std::string>> Gather(const std::vector<std::pair<int, std::string>>& mine) const;
  /// Logical OR of `flag` over all ranks, on every rank.
  [[nodiscard]] bool AnyOf(bool flag) const;
  void Barrier() const;

  /// The communicator of this process, set by main() (nullptr before).
  static const SweepComm* Current();
  static void SetCurrent(const SweepComm* comm);

 private:
  int rank_ = 0;
  int size_ = 1;
  bool active_ = false;
};

}  // namespace shotdyn
