#pragma once
// The order in which threads evaluate bonds. Bonds are cut into chunks of a fixed number of
// consecutive bonds; chunks whose spheres overlap get different colours. A thread takes whole
// chunks of one colour at a time and adds forces straight into the spheres, with no lock and no
// buffer, and every sphere receives its bonds' forces in the same order on any number of threads
// (colour by colour, bond by bond): the sums are bitwise independent of the thread count.

#include <cstdint>
#include <vector>

#include "lib/state/bonds.hpp"

namespace fiberdem {

struct BondSchedule {
    /// Bonds per chunk: a fiber chain of N bonds gives N/chunk_size chunks in two colours.
    static constexpr std::size_t chunk_size = 128;

    std::size_t chunks = 0;                           ///< ceil(bonds / chunk_size)
    std::vector<std::vector<std::uint32_t>> colours;  ///< chunk indices of each colour, ascending

    /// Greedy interval colouring of the chunks' sphere-index ranges (optimal for intervals):
    /// two colours for fibers stored in sphere order, more where a bond reaches far (rings).
    static BondSchedule of(const Bonds& bonds);
};

}  // namespace fiberdem
