#pragma once
// Counts heap allocations in a test by interposing malloc (glibc: the executable's definition
// takes precedence over libc's for every library, Eigen's aligned_malloc and operator new
// included). It defines malloc: include it in one translation unit of a test executable only.
// Under sanitizers, which interpose malloc themselves, and off glibc nothing is counted:
// kCountsAllocations is false and a test skips (RFEKIT_SKIP_UNLESS_COUNTING_ALLOCATIONS).

#include <atomic>
#include <cstddef>

#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || \
    __has_feature(memory_sanitizer)
#define RFEKIT_NO_MALLOC_HOOK 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__) || !defined(__GLIBC__)
#define RFEKIT_NO_MALLOC_HOOK 1
#endif

#ifndef RFEKIT_NO_MALLOC_HOOK
namespace rfekit::testing::internal {
inline std::atomic<bool> g_counting{false};
inline std::atomic<long> g_allocations{0};
}  // namespace rfekit::testing::internal
extern "C" void* __libc_malloc(std::size_t size);
extern "C" void* malloc(std::size_t size) {
  if (rfekit::testing::internal::g_counting.load(std::memory_order_relaxed)) {
    rfekit::testing::internal::g_allocations.fetch_add(1, std::memory_order_relaxed);
  }
  return __libc_malloc(size);
}
#endif

namespace rfekit::testing {

#ifdef RFEKIT_NO_MALLOC_HOOK
inline constexpr bool kCountsAllocations = false;
#else
inline constexpr bool kCountsAllocations = true;
#endif

// The number of allocations while `f()` runs (0 when nothing is counted).
template <typename F>
long Allocations(F&& f) {
#ifdef RFEKIT_NO_MALLOC_HOOK
  f();
  return 0;
#else
  internal::g_allocations = 0;
  internal::g_counting = true;
  f();
  internal::g_counting = false;
  return internal::g_allocations.load();
#endif
}

}  // namespace rfekit::testing

// First statement of a test that counts allocations.
#define RFEKIT_SKIP_UNLESS_COUNTING_ALLOCATIONS()                                   \
  do {                                                                              \
    if (!::rfekit::testing::kCountsAllocations) {                                   \
      GTEST_SKIP() << "malloc is interposed by a sanitizer (or this is not glibc)"; \
    }                                                                               \
  } while (false)
