// huge_pages.cpp — large blocks on huge pages where the system offers them. Linked into every program
// (Makefile), not into the test suite or the sanitizer build; the core (sph.hpp) does not need it.
//
// Why: the first touch of a fresh page is a page fault that zero-fills it, and on a virtual
// machine a 4 kB fault costs about 10 µs (perf: most of it in the hypervisor's interrupt path,
// not in the zeroing). At 10⁶ particles the bar's build writes ~70 MB of fresh memory: 0.2 s of
// faults against 0.1 s of arithmetic, the largest part of what the whole program costs beyond
// its march (docs/speed.md). A 2 MB transparent huge page is one fault instead of 512.
// How: blocks of 4 MB and more are allocated 2 MB-aligned and marked MADV_HUGEPAGE (Linux, with
// /sys/kernel/mm/transparent_hugepage/enabled at "madvise" or "always"; elsewhere, or when the
// system has no huge page free, the hint is ignored and the block is an ordinary one). Everything
// else is plain malloc. Replacing the global operator new is standard C++ (the replaceable
// allocation functions); every form of new and delete the program uses falls back on these two.
#include <cstdlib>
#include <new>
#if defined(__linux__)
#include <sys/mman.h>
#endif

void* operator new(std::size_t n) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::size_t huge = std::size_t(2) << 20;
  if (n >= 2 * huge && n <= std::size_t(-1) - huge) {  // (the rounding up below must not wrap)
    const std::size_t rounded = (n + huge - 1) / huge * huge;
    if (void* p = std::aligned_alloc(huge, rounded)) {
      madvise(p, rounded, MADV_HUGEPAGE);  // a hint: its failure leaves ordinary pages
      return p;
    }
  }
#endif
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
