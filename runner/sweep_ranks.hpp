// runner sweep over MPI (-DSTRAND_MPI=ON), when this process was started by an MPI launcher:
// rank 0 hands out points one at a time as the other ranks ask for them. Without MPI, or when
// not started by mpirun or srun, one rank of one and no messages.
#pragma once

#include <optional>

namespace strand::runner {

class Ranks {
 public:
  enum Tag { request = 1, assign = 2, result = 3, bye = 4 };
  // Initialises MPI when `wanted` and started by mpirun or srun (their environment); a plain
  // `runner sweep` does not (a singleton MPI_Init would start Open MPI's daemon for nothing).
  explicit Ranks(bool wanted);
  ~Ranks();
  Ranks(const Ranks&) = delete;
  Ranks& operator=(const Ranks&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool distributed() const { return size_ > 1; }

  // The largest v over the ranks.
  int max(int v) const;
  [[noreturn]] void abort() const;
  // Messages of three integers.
  void send(int to, Tag tag, long a = 0, long b = 0, long c = 0) const;
  // A message waiting for this rank: its source, tag and content.
  struct Message {
    int from = 0, tag = 0;
    long m[3] = {0, 0, 0};
  };
  // From `from` (any rank when negative); with `wait` blocks until there is one.
  std::optional<Message> receive(bool wait, int from = -1) const;

 private:
  int rank_ = 0, size_ = 1;
  bool active_ = false;
};

}  // namespace strand::runner
