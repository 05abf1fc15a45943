// tests/fail_new.cpp — a replacement global operator new that throws
// std::bad_alloc once a given number of allocations has been made: the way
// to make OctoMap (a shared library resolving operator new to this one) run
// out of memory on purpose, without using gigabytes first.
#include <cstdlib>
#include <new>

#include "fail_new.h"

static long budget = -1; // allocations left before failing; -1: never fail
static long count = 0;   // allocations asked for

extern "C" void bw_test_fail_new_after(long n) { budget = n; }
extern "C" long bw_test_new_count(void) { return count; }

void *operator new(std::size_t n) {
  ++count;
  if (budget == 0) throw std::bad_alloc();
  if (budget > 0) --budget;
  void *p = std::malloc(n ? n : 1);
  if (!p) throw std::bad_alloc();
  return p;
}
void *operator new[](std::size_t n) { return operator new(n); }
void *operator new(std::size_t n, const std::nothrow_t &) noexcept {
  try {
    return operator new(n);
  } catch (...) {
    return nullptr;
  }
}
void *operator new[](std::size_t n, const std::nothrow_t &t) noexcept { return operator new(n, t); }
void operator delete(void *p, const std::nothrow_t &) noexcept { std::free(p); }
void operator delete[](void *p, const std::nothrow_t &) noexcept { std::free(p); }
void operator delete(void *p) noexcept { std::free(p); }
void operator delete[](void *p) noexcept { std::free(p); }
void operator delete(void *p, std::size_t) noexcept { std::free(p); }
void operator delete[](void *p, std::size_t) noexcept { std::free(p); }
