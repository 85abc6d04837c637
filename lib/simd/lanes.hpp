#pragma once
// Four doubles that act as one number: the bond loop runs its kernel (cohesion_fiber_bond.hpp)
// on four bonds at once with Lanes as the scalar of Eigen's vectors and quaternions. Every
// operation is a loop over the four lanes, which the compiler turns into one AVX instruction
// (two SSE2 ones on the portable build); lane k is exactly bond k's arithmetic.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace fiberdem {

struct Lanes {
    static constexpr int width = 4;
    // A GCC vector: every operator is one vector instruction (AVX) or two (SSE2), never a loop
    // the optimiser might keep scalar.
    using Vector = double __attribute__((vector_size(32)));
    Vector v;

    Lanes() = default;
    Lanes(double x) : v{x, x, x, x} {}  // NOLINT: implicit, so that literals and coefficients mix
    explicit Lanes(Vector x) : v(x) {}
    double operator[](int k) const { return v[k]; }
    void set(int k, double x) { v[k] = x; }

    Lanes& operator+=(const Lanes& o) {
        v += o.v;
        return *this;
    }
    Lanes& operator-=(const Lanes& o) {
        v -= o.v;
        return *this;
    }
    Lanes& operator*=(const Lanes& o) {
        v *= o.v;
        return *this;
    }
    Lanes& operator/=(const Lanes& o) {
        v /= o.v;
        return *this;
    }
    friend Lanes operator+(const Lanes& a, const Lanes& b) { return Lanes(a.v + b.v); }
    friend Lanes operator-(const Lanes& a, const Lanes& b) { return Lanes(a.v - b.v); }
    friend Lanes operator*(const Lanes& a, const Lanes& b) { return Lanes(a.v * b.v); }
    friend Lanes operator/(const Lanes& a, const Lanes& b) { return Lanes(a.v / b.v); }
    friend Lanes operator-(const Lanes& a) { return Lanes(-a.v); }
    friend Lanes sqrt(const Lanes& a) {
        return Lanes(
            Vector{std::sqrt(a.v[0]), std::sqrt(a.v[1]), std::sqrt(a.v[2]), std::sqrt(a.v[3])});
    }
};

}  // namespace fiberdem

namespace Eigen {

template <>
struct NumTraits<fiberdem::Lanes> : GenericNumTraits<double> {
    using Real = fiberdem::Lanes;
    using NonInteger = fiberdem::Lanes;
    using Literal = double;
    using Nested = fiberdem::Lanes;
    enum {
        IsComplex = 0,
        IsInteger = 0,
        IsSigned = 1,
        RequireInitialization = 0,
        ReadCost = 4,
        AddCost = 4,
        MulCost = 4
    };
};

}  // namespace Eigen

namespace fiberdem {

/// Four items' values as one: component c of lane k is x(k)[c]. Built from whole vectors, not
/// lane by lane, which would make every lane a store and a reload.
template <class Get>
[[gnu::always_inline]] inline Lanes lanes(Get&& x) {
    return Lanes(Lanes::Vector{x(0), x(1), x(2), x(3)});
}
template <class Get>
[[gnu::always_inline]] inline Eigen::Matrix<Lanes, 3, 1> lanes3(Get&& x) {
    return {lanes([&](int k) { return x(k)[0]; }), lanes([&](int k) { return x(k)[1]; }),
            lanes([&](int k) { return x(k)[2]; })};
}
template <class Get>
[[gnu::always_inline]] inline Eigen::Quaternion<Lanes> lanes_q(Get&& q) {
    return {lanes([&](int k) { return q(k).w(); }), lanes([&](int k) { return q(k).x(); }),
            lanes([&](int k) { return q(k).y(); }), lanes([&](int k) { return q(k).z(); })};
}

/// Lane k of a vector of Lanes.
[[gnu::always_inline]] inline Eigen::Matrix<double, 3, 1> lane(const Eigen::Matrix<Lanes, 3, 1>& x,
                                                               int k) {
    return {x[0][k], x[1][k], x[2][k]};
}

}  // namespace fiberdem
