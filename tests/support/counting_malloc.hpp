#pragma once
// A counting malloc for the allocation tests that must see every heap allocation, not only
// operator new (tests/support/counting_malloc.cpp, linked only into the executables that
// use it: it interposes malloc, calloc and realloc for the whole program). glibc only, and
// not under a sanitizer, whose runtime owns malloc: ZMPC_COUNTING_MALLOC is 0 there and
// the tests skip. Counting is off until switched on.

#if defined(__SANITIZE_ADDRESS__)
#define ZMPC_COUNTING_MALLOC 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(memory_sanitizer)
#define ZMPC_COUNTING_MALLOC 0
#endif
#endif
#if !defined(ZMPC_COUNTING_MALLOC)
#include <cstddef>  // defines __GLIBC__ through features.h on glibc
#if defined(__GLIBC__)
#define ZMPC_COUNTING_MALLOC 1
#else
#define ZMPC_COUNTING_MALLOC 0
#endif
#endif

namespace zmpc::test {

/// Starts counting malloc, calloc and realloc calls from zero.
void start_counting_malloc();
/// Stops counting; returns the calls since start_counting_malloc().
long stop_counting_malloc();

}  // namespace zmpc::test
