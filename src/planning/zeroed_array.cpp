#include "munes/planning/zeroed_array.hpp"

#include <cstdlib>
#include <new>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace munes::planning::detail {

#if defined(__linux__)
void* allocate_zeroed(std::size_t bytes) {
  if (bytes == 0) return nullptr;
  void* p = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (p == MAP_FAILED) throw std::bad_alloc();
  madvise(p, bytes, MADV_HUGEPAGE);  // a hint; without huge pages it is plain zero pages
  return p;
}

void free_zeroed(void* p, std::size_t bytes) {
  if (p) munmap(p, bytes);
}
#else
void* allocate_zeroed(std::size_t bytes) {
  if (bytes == 0) return nullptr;
  void* p = std::calloc(bytes, 1);
  if (!p) throw std::bad_alloc();
  return p;
}

void free_zeroed(void* p, std::size_t) { std::free(p); }
#endif

}  // namespace munes::planning::detail
