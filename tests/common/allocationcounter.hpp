#pragma once
// Counts heap allocations made by this thread: include in exactly one test file, which then
// replaces the global operator new. Used to prove that solve loops allocate nothing.

#include <cstddef>
#include <cstdlib>
#include <new>

namespace marionette::test {

inline thread_local long allocationCount = 0;
inline thread_local bool countingAllocations = false;

// Allocations counted while an instance lives.
class AllocationScope {
public:
    AllocationScope() : m_start(allocationCount) { countingAllocations = true; }
    ~AllocationScope() { countingAllocations = false; }
    long count() const { return allocationCount - m_start; }

private:
    long m_start;
};

} // namespace marionette::test

void* operator new(std::size_t size)
{
    if (marionette::test::countingAllocations)
        ++marionette::test::allocationCount;
    if (void* memory = std::malloc(size ? size : 1))
        return memory;
    throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* memory) noexcept { std::free(memory); }
void operator delete[](void* memory) noexcept { std::free(memory); }
void operator delete(void* memory, std::size_t) noexcept { std::free(memory); }
void operator delete[](void* memory, std::size_t) noexcept { std::free(memory); }
