/// @file Internal: 64-byte aligned malloc for the library's own code (built with DRQN_NATIVE).
///
/// With AVX-512, Eigen 3.4 uses EIGEN_DEFAULT_ALIGN_BYTES = max(64, EIGEN_MAX_ALIGN_BYTES) for its
/// heap blocks and, since 64 > 16, its hand-made aligned allocator (a shifted pointer), which is
/// incompatible with the plain malloc/free that baseline (SSE) code uses for the same Eigen
/// objects: a matrix allocated on one side and freed or resized on the other corrupts the heap.
/// This library is therefore compiled with EIGEN_MALLOC_ALREADY_ALIGNED=1 (plain malloc/free, like
/// its baseline consumers) and this hidden definition of malloc, which binds only the library's
/// own calls, keeps the 64-byte alignment that Eigen's packed GEMM blocks need. Memory from
/// posix_memalign may be released with free() and realloc()ed, so pointers cross freely.
// The symbol is kept out of the dynamic symbol table by the linker version script exports.map
// (a visibility attribute cannot be put on malloc: GCC's built-in declaration wins).
#include <cstddef>
#include <cstdlib>

extern "C" void* malloc(std::size_t size) noexcept {
  void* p = nullptr;
  if (posix_memalign(&p, 64, size == 0 ? 1 : size) != 0) return nullptr;
  return p;
}
