#pragma once
// W doubles that act as one number: the bond loop runs its kernel (cohesion_fiber_bond.hpp) on
// W bonds at once, and the contact loop its kernel (hertz_mindlin.hpp) on W contacts, with
// LanesOf<W> as the scalar of Eigen's vectors and quaternions. Every operation is a loop over the
// lanes, which the compiler turns into one vector instruction for four lanes with AVX (two with
// SSE2) and for eight with AVX-512; lane k is exactly item k's arithmetic.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <utility>

#include "lib/cpu_dispatch.hpp"

namespace fiberdem {

/// GCC vectors of W doubles (spelled out per W: GCC drops vector_size on a dependent type).
template <int W>
struct VectorOf;
template <>
struct VectorOf<4> {
    using type = double __attribute__((vector_size(32)));
};
template <>
struct VectorOf<8> {
    using type = double __attribute__((vector_size(64)));
};

template <int W>
struct LanesOf {
    static constexpr int width = W;
    // A GCC vector: every operator is one vector instruction (or a few on narrower hardware),
    // never a loop the optimiser might keep scalar. The loops that use LanesOf are compiled for
    // several CPUs (lib/cpu_dispatch.hpp) and must inline all of it: an out-of-line copy is
    // compiled for one CPU and called with the vector convention of another (the plane walls'
    // loop crashed in sqrt so). sqrt and if_greater are forced; forcing every operator too
    // made the bond kernel slower. A test checks that the library holds no LanesOf code.
    using Vector = typename VectorOf<W>::type;
    Vector v;

    LanesOf() = default;
    // NOLINTNEXTLINE: implicit, so that literals and coefficients mix
    LanesOf(double x) : v(Vector{} + x) {}
    explicit LanesOf(Vector x) : v(x) {}
    double operator[](int k) const { return v[k]; }
    void set(int k, double x) { v[k] = x; }

    LanesOf& operator+=(const LanesOf& o) {
        v += o.v;
        return *this;
    }
    LanesOf& operator-=(const LanesOf& o) {
        v -= o.v;
        return *this;
    }
    LanesOf& operator*=(const LanesOf& o) {
        v *= o.v;
        return *this;
    }
    LanesOf& operator/=(const LanesOf& o) {
        v /= o.v;
        return *this;
    }
    friend LanesOf operator+(const LanesOf& a, const LanesOf& b) { return LanesOf(a.v + b.v); }
    friend LanesOf operator-(const LanesOf& a, const LanesOf& b) { return LanesOf(a.v - b.v); }
    friend LanesOf operator*(const LanesOf& a, const LanesOf& b) { return LanesOf(a.v * b.v); }
    friend LanesOf operator/(const LanesOf& a, const LanesOf& b) { return LanesOf(a.v / b.v); }
    friend LanesOf operator-(const LanesOf& a) { return LanesOf(-a.v); }
    /// a > b ? x : y, lane by lane.
    [[gnu::always_inline]] friend LanesOf if_greater(const LanesOf& a, const LanesOf& b,
                                                     const LanesOf& x, const LanesOf& y) {
        return LanesOf(a.v > b.v ? x.v : y.v);
    }
    [[gnu::always_inline]] friend LanesOf sqrt(const LanesOf& a) {
        return sqrt_of(a, std::make_integer_sequence<int, W>{});
    }

  private:
    template <int... K>
    [[gnu::always_inline]] static LanesOf sqrt_of(const LanesOf& a,
                                                  std::integer_sequence<int, K...>) {
        return LanesOf(Vector{std::sqrt(a.v[K])...});
    }
};

}  // namespace fiberdem

namespace Eigen {

template <int W>
struct NumTraits<fiberdem::LanesOf<W>> : GenericNumTraits<double> {
    using Real = fiberdem::LanesOf<W>;
    using NonInteger = fiberdem::LanesOf<W>;
    using Literal = double;
    using Nested = fiberdem::LanesOf<W>;
    enum {
        IsComplex = 0,
        IsInteger = 0,
        IsSigned = 1,
        RequireInitialization = 0,
        ReadCost = W,
        AddCost = W,
        MulCost = W
    };
};

}  // namespace Eigen

namespace fiberdem {

namespace detail {
template <class L, class Get, int... K>
[[gnu::always_inline]] inline L lanes_of(Get&& x, std::integer_sequence<int, K...>) {
    return L(typename L::Vector{x(K)...});
}
}  // namespace detail

/// W items' values as one: component c of lane k is x(k)[c]. Built from whole vectors, not
/// lane by lane, which would make every lane a store and a reload.
template <class L, class Get>
[[gnu::always_inline]] inline L lanes(Get&& x) {
    return detail::lanes_of<L>(x, std::make_integer_sequence<int, L::width>{});
}
template <class L, class Get>
[[gnu::always_inline]] inline Eigen::Matrix<L, 3, 1> lanes3(Get&& x) {
    return {lanes<L>([&](int k) { return x(k)[0]; }), lanes<L>([&](int k) { return x(k)[1]; }),
            lanes<L>([&](int k) { return x(k)[2]; })};
}
template <class L, class Get>
[[gnu::always_inline]] inline Eigen::Quaternion<L> lanes_q(Get&& q) {
    return {lanes<L>([&](int k) { return q(k).w(); }), lanes<L>([&](int k) { return q(k).x(); }),
            lanes<L>([&](int k) { return q(k).y(); }), lanes<L>([&](int k) { return q(k).z(); })};
}

/// Lane k of a vector of lanes.
template <class L>
[[gnu::always_inline]] inline Eigen::Matrix<double, 3, 1> lane(const Eigen::Matrix<L, 3, 1>& x,
                                                               int k) {
    return {x[0][k], x[1][k], x[2][k]};
}

/// A lambda to give in_fastest_lanes: []<class L>() FIBERDEM_LANES_LOOP { ... }. Always
/// inlined, so that the clone that calls it compiles all of it for its CPU.
#define FIBERDEM_LANES_LOOP __attribute__((always_inline))

namespace detail {
/// Four lanes, for any x86-64 (and for AVX2 and AVX-512 in the clones, lib/cpu_dispatch.hpp).
template <class Loop>
FIBERDEM_HOT_LOOP decltype(auto) in_lanes_4(Loop& loop) {
    return loop.template operator()<LanesOf<4>>();
}
#if FIBERDEM_DISPATCH
/// Eight lanes, one AVX-512 instruction per operation, whose 32 registers hold them.
template <class Loop>
FIBERDEM_AVX512_LOOP decltype(auto) in_lanes_8(Loop& loop) {
    return loop.template operator()<LanesOf<8>>();
}
#endif
}  // namespace detail

/// Runs loop.template operator()<L>() in the lanes this CPU runs fastest: L = LanesOf<8> with
/// AVX-512 (eight lanes are one instruction, and its 32 registers hold the kernels' values),
/// LanesOf<4> elsewhere (eight would be two AVX instructions and spill, which made the bond loop
/// slower, docs/performance.md). The width is chosen once per machine, so every thread
/// gets the same bits. The bond, contact and wall loops run this way.
template <class Loop>
decltype(auto) in_fastest_lanes(Loop&& loop) {
#if FIBERDEM_DISPATCH
    if (cpu_runs_avx512()) return detail::in_lanes_8(loop);
#elif defined(__AVX512F__) && defined(__AVX512VL__)
    return loop.template operator()<LanesOf<8>>();
#endif
    return detail::in_lanes_4(loop);
}

}  // namespace fiberdem
