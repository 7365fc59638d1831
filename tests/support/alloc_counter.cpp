// Counts a process's heap allocations: every call of malloc, calloc, realloc, aligned_alloc, posix_memalign,
// memalign, valloc and pvalloc (operator new goes through malloc in libstdc++; Eigen calls malloc), for an executable
// linked against this library, whose definitions then replace libc's. dobcsim_alloc_count() reads the count (the
// allocation tests, the core benchmark). Not built under sanitizers (they replace malloc themselves).
#include <atomic>
#include <cstddef>

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void* __libc_valloc(std::size_t);
void* __libc_pvalloc(std::size_t);
}

namespace {
std::atomic<unsigned long long> g_count{0};
void count() { g_count.fetch_add(1, std::memory_order_relaxed); }
}  // namespace

extern "C" {
void* malloc(std::size_t n) {
  count();
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t size) {
  count();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t n) {
  count();
  return __libc_realloc(p, n);
}
void* memalign(std::size_t alignment, std::size_t n) {
  count();
  return __libc_memalign(alignment, n);
}
void* aligned_alloc(std::size_t alignment, std::size_t n) {
  count();
  return __libc_memalign(alignment, n);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t n) {
  count();
  void* p = __libc_memalign(alignment, n);
  if (p == nullptr) return 12;  // ENOMEM
  *out = p;
  return 0;
}
void* valloc(std::size_t n) {
  count();
  return __libc_valloc(n);
}
void* pvalloc(std::size_t n) {
  count();
  return __libc_pvalloc(n);
}
}

/// Allocations so far, for a test or benchmark linked against this library (its malloc then replaces libc's).
extern "C" __attribute__((visibility("default"))) unsigned long long dobcsim_alloc_count() { return g_count.load(); }
