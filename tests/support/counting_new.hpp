#pragma once
// A counting global operator new for the allocation tests (tests/support/counting_new.cpp,
// linked only into the executables that use it: it replaces the global operator new of the
// whole program). Every form of new (plain, array, aligned, nothrow) is counted and served
// by malloc / aligned_alloc; every form of delete frees with free().

namespace zmpc::test {

/// Calls of any operator new since the program started.
long allocation_count();

}  // namespace zmpc::test
