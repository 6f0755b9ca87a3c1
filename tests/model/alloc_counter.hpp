// Counts heap allocations in the test binary that includes alloc_counter.cpp (the global
// operator new is replaced there), so a test can assert that a hot loop allocates nothing.
#pragma once

#include <cstddef>

namespace tetherplan::testing {
std::size_t AllocationCount();
}  // namespace tetherplan::testing
