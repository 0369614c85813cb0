/// @file comm.cpp  Comm over MPI (DRQN_HAVE_MPI) or as one process.
#include "drqn/nav/distributed/comm.hpp"

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <thread>

#ifdef DRQN_HAVE_MPI
// The C API only (MPI's C++ bindings would need libmpi_cxx).
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

namespace drqn::nav::distributed {

bool mpiBuilt() {
#ifdef DRQN_HAVE_MPI
  return true;
#else
  return false;
#endif
}

bool launchedByMpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"}) {
    if (std::getenv(v)) return true;
  }
  return false;
}

struct Comm::Pending {
  std::vector<std::uint8_t> bytes;
  int dest = 0;
#ifdef DRQN_HAVE_MPI
  MPI_Request request = MPI_REQUEST_NULL;
#endif
};

Comm::Comm(int* argc, char*** argv) {
#ifdef DRQN_HAVE_MPI
  if (launchedByMpi()) {
    MPI_Init(argc, argv);
    initialized_ = true;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
#else
  (void)argc, (void)argv;
#endif
}

Comm::~Comm() {
  wait(10.0);
#ifdef DRQN_HAVE_MPI
  if (initialized_) MPI_Finalize();
#endif
}

std::string Comm::name() const {
  return distributed() ? "rank " + std::to_string(rank_) + " of " + std::to_string(size_) : std::string();
}

#ifdef DRQN_HAVE_MPI
namespace {
void check(int code, const char* what) {
  if (code != MPI_SUCCESS) throw std::runtime_error(std::string("MPI: ") + what + " failed");
}
}  // namespace
#endif

Abandoned::Abandoned(int source_rank, double waited)
    : std::runtime_error("a message from rank " + std::to_string(source_rank) + " was given up after " +
                         std::to_string(waited) + " s"),
      source(source_rank),
      waited_s(waited) {}

// Receives the message a probe found, without blocking in MPI, so that the abandon test can
// end a receive whose sender died mid-message (its request never completes).
void Comm::receiveProbed(const void* status_ptr, Tag tag, std::vector<std::uint8_t>& bytes, int* from) {
#ifdef DRQN_HAVE_MPI
  const MPI_Status& status = *static_cast<const MPI_Status*>(status_ptr);
  int count = 0;
  MPI_Get_count(&status, MPI_BYTE, &count);
  bytes.resize(static_cast<std::size_t>(count));
  MPI_Request request = MPI_REQUEST_NULL;
  check(MPI_Irecv(bytes.data(), count, MPI_BYTE, status.MPI_SOURCE, tag, MPI_COMM_WORLD, &request), "MPI_Irecv");
  const auto start = std::chrono::steady_clock::now();
  for (long spins = 0;; ++spins) {
    int flag = 0;
    check(MPI_Test(&request, &flag, MPI_STATUS_IGNORE), "MPI_Test");
    if (flag) break;
    if (spins < 1000) continue;
    const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (abandon_ && abandon_(waited)) {
      // The request stays with MPI (freeing it lets MPI finish or drop it); so does its buffer.
      MPI_Request_free(&request);
      abandoned_.push_back(std::move(bytes));
      bytes.clear();
      throw Abandoned(status.MPI_SOURCE, waited);
    }
    std::this_thread::sleep_for(std::chrono::microseconds(50));
  }
  if (from) *from = status.MPI_SOURCE;
#else
  (void)status_ptr, (void)tag, (void)bytes, (void)from;
#endif
}

void Comm::send(int dest, Tag tag, const std::vector<std::uint8_t>& bytes) {
#ifdef DRQN_HAVE_MPI
  if (initialized_) {
    check(MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, dest, tag, MPI_COMM_WORLD), "MPI_Send");
    return;
  }
#endif
  (void)dest, (void)tag, (void)bytes;
  throw std::runtime_error("Comm::send: one process has no one to send to");
}

void Comm::isend(int dest, Tag tag, std::vector<std::uint8_t> bytes) {
#ifdef DRQN_HAVE_MPI
  if (initialized_) {
    auto* p = new Pending{std::move(bytes), dest};
    pending_.push_back(p);
    check(MPI_Isend(p->bytes.data(), static_cast<int>(p->bytes.size()), MPI_BYTE, dest, tag, MPI_COMM_WORLD,
                    &p->request),
          "MPI_Isend");
    return;
  }
#endif
  (void)dest, (void)tag, (void)bytes;
  throw std::runtime_error("Comm::isend: one process has no one to send to");
}

bool Comm::idle(int dest) {
  bool none = true;
  for (auto it = pending_.begin(); it != pending_.end();) {
    Pending* p = *it;
    bool complete = true;
#ifdef DRQN_HAVE_MPI
    int flag = 0;
    MPI_Test(&p->request, &flag, MPI_STATUS_IGNORE);
    complete = flag != 0;
#endif
    if (complete) {
      delete p;
      it = pending_.erase(it);
    } else {
      none = none && p->dest != dest;
      ++it;
    }
  }
  return none;
}

bool Comm::wait(double timeout_s) {
  const auto start = std::chrono::steady_clock::now();
  for (;;) {
    idle(-1);
    if (pending_.empty()) return true;
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > timeout_s) return false;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
}

bool Comm::poll(Tag tag, std::vector<std::uint8_t>& bytes, int* from, int source) {
#ifdef DRQN_HAVE_MPI
  if (initialized_) {
    int flag = 0;
    MPI_Status status;
    check(MPI_Iprobe(source < 0 ? MPI_ANY_SOURCE : source, tag, MPI_COMM_WORLD, &flag, &status), "MPI_Iprobe");
    if (!flag) return false;
    receiveProbed(&status, tag, bytes, from);
    return true;
  }
#endif
  (void)tag, (void)bytes, (void)from, (void)source;
  return false;
}

void Comm::receive(Tag tag, std::vector<std::uint8_t>& bytes, int* from, int source) {
#ifdef DRQN_HAVE_MPI
  if (initialized_) {
    MPI_Status status;
    check(MPI_Probe(source < 0 ? MPI_ANY_SOURCE : source, tag, MPI_COMM_WORLD, &status), "MPI_Probe");
    receiveProbed(&status, tag, bytes, from);
    return;
  }
#endif
  (void)tag, (void)bytes, (void)from, (void)source;
  throw std::runtime_error("Comm::receive: one process has no one to receive from");
}

void Comm::abort(int code) {
#ifdef DRQN_HAVE_MPI
  if (initialized_) MPI_Abort(MPI_COMM_WORLD, code);
#endif
  std::exit(code);
}

void Reader::take(void* out, std::size_t n) {
  if (n > bytes_.size() - pos_) fail();
  if (n) std::memcpy(out, bytes_.data() + pos_, n);
  pos_ += n;
}

void Reader::fail() const { throw std::runtime_error("message: shorter than its contents"); }

}  // namespace drqn::nav::distributed
