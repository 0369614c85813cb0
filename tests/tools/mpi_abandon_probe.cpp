// Under `mpirun -np 2`: rank 1 starts sending rank 0 a 64 MB message, then its pid, and is
// killed by rank 0 before the large message has crossed; rank 0's receive has to give up
// (Comm::setAbandon) instead of waiting for ever. Prints "given up: ..." or what went otherwise
// (test Mpi.AReceive...).
#include "drqn/nav/distributed/comm.hpp"

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <sys/types.h>
#include <unistd.h>

namespace {
using drqn::nav::distributed::Abandoned;
using drqn::nav::distributed::Comm;
namespace tag = drqn::nav::distributed;

// Gone, or a zombie: its memory can no longer be read.
bool dead(long pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return true;
  const auto paren = line.rfind(')');
  return paren != std::string::npos && paren + 2 < line.size() && line[paren + 2] == 'Z';
}
}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGTERM, SIG_IGN);  // mpirun's SIGTERM once rank 1 dies: rank 0 still has to answer
  Comm c(&argc, &argv);
  if (c.size() != 2) {
    std::printf("needs mpirun -np 2\n");
    return 2;
  }
  std::vector<std::uint8_t> msg;
  if (c.rank() == 1) {
    const auto pid = static_cast<long>(getpid());
    std::vector<std::uint8_t> id(reinterpret_cast<const std::uint8_t*>(&pid),
                                 reinterpret_cast<const std::uint8_t*>(&pid) + sizeof pid);
    // The large message first: its header is matched at rank 0 before the small one after it
    // (MPI keeps one sender's messages in order), so rank 0 holds the header once it has the pid.
    c.isend(0, tag::kEpisode, std::vector<std::uint8_t>(64u << 20, 7));
    c.send(0, tag::kHeartbeat, id);
    std::this_thread::sleep_for(std::chrono::seconds(60));  // killed long before
    return 3;
  }
  c.receive(tag::kHeartbeat, msg, nullptr, 1);
  long pid = 0;
  std::copy(msg.begin(), msg.end(), reinterpret_cast<std::uint8_t*>(&pid));
  kill(static_cast<pid_t>(pid), SIGKILL);
  while (!dead(pid)) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  c.setAbandon([](double waited) { return waited > 1.0; });
  const auto start = std::chrono::steady_clock::now();
  try {
    while (!c.poll(tag::kEpisode, msg)) {
      if (std::chrono::steady_clock::now() - start > std::chrono::seconds(5)) {
        std::printf("no message from rank 1\n");
        std::fflush(stdout);
        std::_Exit(1);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    std::printf("received %zu bytes whole\n", msg.size());
  } catch (const Abandoned& e) {
    std::printf("given up: %s (source %d)\n", e.what(), e.source);
  }
  std::fflush(stdout);
  std::_Exit(0);  // no MPI_Finalize beside a dead peer
}
