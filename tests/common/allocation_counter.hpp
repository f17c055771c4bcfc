// Counts every heap allocation of a test binary: allocation_counter.cpp replaces the global
// operator new and delete (all forms). Add tests/common/allocation_counter.cpp to the
// binary's SOURCES and read spinstrike::test::Allocations() before and after the code that
// must not allocate. (A separate file: GCC's -Wmismatched-new-delete fires when it sees
// the replacement inline.)
#pragma once

namespace spinstrike::test {
long long Allocations();
}  // namespace spinstrike::test
