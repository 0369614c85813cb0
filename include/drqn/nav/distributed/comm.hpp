/// @file comm.hpp  The processes of an MPI run (Open MPI's mpirun, Slurm's srun), or one
/// process: ranks, byte messages by tag, abort. docs/scale-out.md describes the messages.
#pragma once

#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace drqn::nav::distributed {

/// True when this build has MPI (the DRQN_MPI build option).
bool mpiBuilt();

/// True when an MPI launcher started this process (Open MPI's mpirun or a PMI/PMIx launcher
/// such as srun): its environment names a rank.
bool launchedByMpi();

/// Message tags (docs/scale-out.md).
enum Tag : int {
  kStart = 1,      ///< learner → actor: weights, counters, the episode index of each slot
  kWeights = 2,    ///< learner → actor: weights and counters
  kEpisode = 3,    ///< actor → learner: one finished episode (frames as the replay stores them)
  kHeartbeat = 4,  ///< actor → learner: alive (a few bytes, about every second)
  kStop = 5,       ///< learner → actor: finish
  kDone = 6,       ///< actor → learner: finished
  kResults = 7,    ///< evaluation rank → rank 0: the results of its episodes
};

/// Thrown by Comm::poll and Comm::receive when the abandon test gave up on a message under way.
class Abandoned : public std::runtime_error {
 public:
  Abandoned(int source, double waited_s);
  int source;       ///< the sender's rank
  double waited_s;  ///< how long the message had been under way
};

/// MPI_COMM_WORLD when launched by MPI (MPI_Init on construction, MPI_Finalize on
/// destruction), otherwise a world of one process. Not thread-safe: one thread talks.
class Comm {
 public:
  /// Joins the MPI run when launchedByMpi() and mpiBuilt(); otherwise rank 0 of 1.
  Comm(int* argc, char*** argv);
  ~Comm();
  Comm(const Comm&) = delete;
  Comm& operator=(const Comm&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  /// More than one process.
  bool distributed() const { return size_ > 1; }
  /// "rank R of N" (empty for one process), for messages.
  std::string name() const;

  /// Sends `bytes` to `dest` (blocks until MPI has taken the buffer).
  void send(int dest, Tag tag, const std::vector<std::uint8_t>& bytes);
  /// Sends to `dest` without blocking; the buffer is kept until the send completes.
  void isend(int dest, Tag tag, std::vector<std::uint8_t> bytes);
  /// True when every isend to `dest` has completed.
  bool idle(int dest);
  /// Waits up to `timeout_s` seconds for every isend to complete; false if some did not.
  bool wait(double timeout_s);
  /// Receives the next message with `tag` from `source` (-1: any), if one is waiting; its
  /// sender in *from.
  bool poll(Tag tag, std::vector<std::uint8_t>& bytes, int* from = nullptr, int source = -1);
  /// Receives the next message with `tag` from `source` (-1: any), waiting for it.
  void receive(Tag tag, std::vector<std::uint8_t>& bytes, int* from = nullptr, int source = -1);
  /// A test, asked while a matched message is still arriving, with the seconds it has taken so
  /// far: true gives the message up (poll and receive throw Abandoned). Without one a receive
  /// waits for as long as it takes. A sender killed mid-message (shared memory that reads the
  /// sender's pages) leaves its message unfinished for ever: the test is the way out.
  void setAbandon(std::function<bool(double)> test) { abandon_ = std::move(test); }
  /// Ends every process of the run with `code` (MPI_Abort); exit(code) for one process.
  [[noreturn]] void abort(int code);

 private:
  struct Pending;
  int rank_ = 0, size_ = 1;
  bool initialized_ = false;
  std::vector<Pending*> pending_;
  std::function<bool(double)> abandon_;
  std::vector<std::vector<std::uint8_t>> abandoned_;  // buffers of given-up receives, kept for MPI
  void receiveProbed(const void* status, Tag tag, std::vector<std::uint8_t>& bytes, int* from);
};

/// Little-endian byte packing for messages (x86-64 host order).
class Writer {
 public:
  template <typename T>
  void put(const T& v) {
    const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
    bytes.insert(bytes.end(), p, p + sizeof(T));
  }
  template <typename T>
  void putArray(const T* data, std::size_t n) {
    put<std::uint64_t>(n);
    const auto* p = reinterpret_cast<const std::uint8_t*>(data);
    bytes.insert(bytes.end(), p, p + n * sizeof(T));
  }
  void putString(const std::string& s) { putArray(s.data(), s.size()); }
  std::vector<std::uint8_t> bytes;
};

/// Reads what Writer packed; throws std::runtime_error past the end.
class Reader {
 public:
  explicit Reader(const std::vector<std::uint8_t>& bytes) : bytes_(bytes) {}
  template <typename T>
  T get() {
    T v;
    take(&v, sizeof(T));
    return v;
  }
  template <typename T>
  std::vector<T> getArray() {
    const auto n = get<std::uint64_t>();
    if (n > (bytes_.size() - pos_) / sizeof(T)) fail();
    std::vector<T> v(n);
    take(v.data(), n * sizeof(T));
    return v;
  }
  std::string getString() {
    const auto v = getArray<char>();
    return std::string(v.begin(), v.end());
  }
  bool atEnd() const { return pos_ == bytes_.size(); }

 private:
  void take(void* out, std::size_t n);
  [[noreturn]] void fail() const;
  const std::vector<std::uint8_t>& bytes_;
  std::size_t pos_ = 0;
};

}  // namespace drqn::nav::distributed
