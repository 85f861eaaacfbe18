#include "apps/shotdyn/sweep_comm.h"

#include <cstdlib>
#include <cstring>

#ifdef SHOTDYN_HAVE_MPI
#include <mpi.h>
#endif

namespace shotdyn {
namespace {
const SweepComm* g_current = nullptr;  // set once by main() before any thread starts
}

const SweepComm* SweepComm::Current() { return g_current; }
void SweepComm::SetCurrent(const SweepComm* comm) { g_current = comm; }

SweepComm::SweepComm([[maybe_unused]] int* argc, [[maybe_unused]] char*** argv) {
#ifdef SHOTDYN_HAVE_MPI
  const bool launched = std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMIX_RANK") || std::getenv("PMI_SIZE");
  if (!launched) return;
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  active_ = true;
#endif
}

SweepComm::~SweepComm() {
#ifdef SHOTDYN_HAVE_MPI
  if (active_) MPI_Finalize();
#endif
}

std::vector<std::pair<int, std::string>> SweepComm::Gather(const std::vector<std::pair<int, std::string>>& mine) const {
  if (!active_) return mine;
#ifdef SHOTDYN_HAVE_MPI
  // Serialised as: index (decimal) ' ' length (decimal) ' ' bytes, repeated.
  std::string packed;
  for (const auto& [index, text] : mine)
    packed.append(std::to_string(index)).append(" ").append(std::to_string(text.size())).append(" ").append(text);
  int length = static_cast<int>(packed.size());
  std::vector<int> lengths(static_cast<size_t>(size_)), offsets(static_cast<size_t>(size_));
  MPI_Gather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::string all;
  if (rank_ == 0) {
    int total = 0;
    for (int r = 0; r < size_; ++r) {
      offsets[static_cast<size_t>(r)] = total;
      total += lengths[static_cast<size_t>(r)];
    }
    all.resize(static_cast<size_t>(total));
  }
  MPI_Gatherv(packed.data(), length, MPI_CHAR, all.data(), lengths.data(), offsets.data(), MPI_CHAR, 0, MPI_COMM_WORLD);
  std::vector<std::pair<int, std::string>> out;
  size_t pos = 0;
  while (rank_ == 0 && pos < all.size()) {
    const size_t sp1 = all.find(' ', pos);
    const size_t sp2 = all.find(' ', sp1 + 1);
    const int index = std::atoi(all.substr(pos, sp1 - pos).c_str());
    const size_t n = std::stoul(all.substr(sp1 + 1, sp2 - sp1 - 1));
    out.emplace_back(index, all.substr(sp2 + 1, n));
    pos = sp2 + 1 + n;
  }
  return out;
#else
  return mine;
#endif
}

bool SweepComm::AnyOf(bool flag) const {
#ifdef SHOTDYN_HAVE_MPI
  if (active_) {
    int in = flag ? 1 : 0, out = 0;
    MPI_Allreduce(&in, &out, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    return out != 0;
  }
#endif
  return flag;
}

void SweepComm::Barrier() const {
#ifdef SHOTDYN_HAVE_MPI
  if (active_) MPI_Barrier(MPI_COMM_WORLD);
#endif
}

}  // namespace shotdyn
