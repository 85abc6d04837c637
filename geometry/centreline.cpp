#include "geometry/centreline.hpp"

#include <cmath>
#include <sstream>

namespace fiberdem::geometry {

double Centreline::length() const {
    double L = 0.0;
    for (std::size_t i = 1; i < points.size(); ++i) L += (points[i] - points[i - 1]).norm();
    if (closed && points.size() > 1) L += (points.front() - points.back()).norm();
    return L;
}

GeometryError too_short_error(const std::string& label, double L, double s_0, bool closed,
                              std::size_t n_centres) {
    std::ostringstream message;
    message.precision(6);
    message << label << ": ";
    if (closed) {
        message << "ring of length " << L << " m holds only " << n_centres
                << " spheres at spacing s_0 = " << s_0 << " m; a ring needs at least three";
    } else if (L < s_0) {
        message << "curve length " << L << " m is shorter than one spacing s_0 = " << s_0 << " m";
    } else {
        message << "curve of length " << L << " m stays within one spacing s_0 = " << s_0
                << " m of its start, so no second sphere fits";
    }
    return GeometryError(message.str());
}

std::size_t length_fit_chords(const std::string& label, double L, double s_0, bool closed,
                              std::size_t walked, double remainder) {
    const std::size_t m = walked - 1 + static_cast<std::size_t>(std::lround(remainder / s_0));
    const std::size_t n_centres = closed ? m : m + 1;
    if (n_centres < (closed ? 3u : 2u)) throw too_short_error(label, L, s_0, closed, n_centres);
    return m;
}

}  // namespace fiberdem::geometry
