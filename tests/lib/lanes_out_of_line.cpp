// A function that names LanesOf out of line, on purpose: the library that holds it is what
// lanes_all_inlined must catch (tests/lib/CMakeLists.txt, lanes_check_catches_out_of_line).
#include "lib/simd/lanes.hpp"

namespace fiberdem::test {

[[gnu::noinline]] LanesOf<4> lanes_doubled(const LanesOf<4>& x) { return x + x; }

}  // namespace fiberdem::test
