#include "sweep_ranks.hpp"

#include <cstdlib>

#include "sweep_children.hpp"

#ifdef STRAND_MPI
#include <mpi.h>
#endif

namespace strand::runner {

Ranks::Ranks(bool wanted) {
#ifdef STRAND_MPI
  if (wanted && (std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMIX_RANK") || std::getenv("PMI_SIZE"))) {
    MPI_Init(nullptr, nullptr);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
    active_ = true;
  }
#else
  (void)wanted;
#endif
}

Ranks::~Ranks() {
#ifdef STRAND_MPI
  if (!active_) return;
  // Wait for every rank without spinning (a rank done early would otherwise busy-wait in
  // MPI_Finalize, taking a core from the points still running).
  MPI_Request r;
  MPI_Ibarrier(MPI_COMM_WORLD, &r);
  for (int flag = 0; MPI_Test(&r, &flag, MPI_STATUS_IGNORE), !flag;) nap();
  MPI_Finalize();
#endif
}

int Ranks::max(int v) const {
#ifdef STRAND_MPI
  if (active_) MPI_Allreduce(MPI_IN_PLACE, &v, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
#endif
  return v;
}

void Ranks::abort() const {
#ifdef STRAND_MPI
  if (active_) MPI_Abort(MPI_COMM_WORLD, 1);
#endif
  std::exit(1);
}

void Ranks::send(int to, Tag tag, long a, long b, long c) const {
#ifdef STRAND_MPI
  if (!active_) return;
  long m[3] = {a, b, c};
  MPI_Send(m, 3, MPI_LONG, to, tag, MPI_COMM_WORLD);
#else
  (void)to, (void)tag, (void)a, (void)b, (void)c;
#endif
}

std::optional<Ranks::Message> Ranks::receive(bool wait, int from) const {
#ifdef STRAND_MPI
  if (!active_) return std::nullopt;
  const int source = from < 0 ? MPI_ANY_SOURCE : from;
  MPI_Status st;
  if (!wait) {
    int flag = 0;
    MPI_Iprobe(source, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
    if (!flag) return std::nullopt;
  } else {
    MPI_Probe(source, MPI_ANY_TAG, MPI_COMM_WORLD, &st);
  }
  Message msg;
  MPI_Recv(msg.m, 3, MPI_LONG, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  msg.from = st.MPI_SOURCE, msg.tag = st.MPI_TAG;
  return msg;
#else
  (void)wait, (void)from;
  return std::nullopt;
#endif
}

}  // namespace strand::runner
