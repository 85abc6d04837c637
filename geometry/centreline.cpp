#include "geometry/centreline.hpp"

namespace fiberdem::geometry {

double Centreline::length() const {
    double L = 0.0;
    for (std::size_t i = 1; i < points.size(); ++i) L += (points[i] - points[i - 1]).norm();
    if (closed && points.size() > 1) L += (points.front() - points.back()).norm();
    return L;
}

}  // namespace fiberdem::geometry
