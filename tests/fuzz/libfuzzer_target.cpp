// The libFuzzer entry point for one target (MARIONETTE_FUZZ_TARGET), built with
// -DMARIONETTE_LIBFUZZER=ON and clang; scripts/fuzz.sh runs it. A FuzzFinding that escapes
// here is reported by libFuzzer as a crash with its input.

#include "fuzz_targets.hpp"

#include <cstdlib>
#include <iostream>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    static const marionette::fuzz::Target* target = [] {
        const auto* found = marionette::fuzz::findTarget(MARIONETTE_FUZZ_TARGET);
        if (!found) {
            std::cerr << "no fuzz target " << MARIONETTE_FUZZ_TARGET << "\n";
            std::abort();
        }
        return found;
    }();
    target->run(data, size);
    return 0;
}
