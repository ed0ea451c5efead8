// Heap allocations counted for the real-time tests (STYLE.md: a real-time path never allocates).
// Include in exactly ONE source file of a test binary: it interposes the C allocator of the whole
// binary (glibc: malloc & co. forward to __libc_*) and counts allocations while counting is on.
// Eigen allocates through malloc, the standard library through operator new, which calls malloc:
// both are seen. Only allocations count, not frees.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdlib>  // the C library's declarations first: the definitions below match them
#if __has_include(<mm_malloc.h>)
#include <mm_malloc.h>  // posix_memalign, as Eigen sees it
#endif

extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* pointer, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void __libc_free(void* pointer);
}

namespace maintbot::testing {

inline std::atomic<bool> g_counting{false};
inline std::atomic<long> g_allocations{0};

inline void count_allocation() noexcept {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
}

// Counts heap allocations between construction and count().
class AllocationGuard {
 public:
  AllocationGuard() {
    g_allocations = 0;
    g_counting = true;
  }
  ~AllocationGuard() { g_counting = false; }
  AllocationGuard(const AllocationGuard&) = delete;
  AllocationGuard& operator=(const AllocationGuard&) = delete;
  long count() {
    g_counting = false;
    return g_allocations.load();
  }
};

// Counting off while it lives (code that is allowed to allocate inside a counted stretch),
// back to what it was after.
class PauseCounting {
 public:
  PauseCounting() : was_(g_counting.exchange(false)) {}
  ~PauseCounting() { g_counting = was_; }
  PauseCounting(const PauseCounting&) = delete;
  PauseCounting& operator=(const PauseCounting&) = delete;

 private:
  bool was_;
};

}  // namespace maintbot::testing

extern "C" {
void* malloc(std::size_t size) {
  maintbot::testing::count_allocation();
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  maintbot::testing::count_allocation();
  return __libc_calloc(count, size);
}
void* realloc(void* pointer, std::size_t size) {
  maintbot::testing::count_allocation();
  return __libc_realloc(pointer, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  maintbot::testing::count_allocation();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** result, std::size_t alignment, std::size_t size) {
  maintbot::testing::count_allocation();
  *result = __libc_memalign(alignment, size);
  return *result != nullptr ? 0 : 12;  // ENOMEM
}
void free(void* pointer) { __libc_free(pointer); }
}
