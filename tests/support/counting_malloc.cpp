// The counting malloc of counting_malloc.hpp: the executable's malloc, calloc and realloc
// interpose glibc's, count while switched on, and forward to __libc_malloc & co.
#include "counting_malloc.hpp"

#include <atomic>
#include <cstddef>

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace

void zmpc::test::start_counting_malloc() {
  g_allocations = 0;
  g_counting = true;
}

long zmpc::test::stop_counting_malloc() {
  g_counting = false;
  return g_allocations.load();
}

#if ZMPC_COUNTING_MALLOC
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* malloc(std::size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) ++g_allocations;
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) ++g_allocations;
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) ++g_allocations;
  return __libc_realloc(p, size);
}
}
#endif
