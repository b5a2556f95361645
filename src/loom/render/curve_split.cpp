#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include <loom/render/curve_split.h>

namespace loom::render {

namespace {

/// Power-basis coefficients (rows: 1, u, u^2, u^3) of a uniform cubic B-spline segment
/// from its control points: coefficients = basis * controls.
Eigen::Matrix4f bspline_basis() {
    Eigen::Matrix4f m;
    m << 1, 4, 1, 0, -3, 0, 3, 0, 3, -6, 3, 0, -1, 3, -3, 1;
    return m / 6;
}

Eigen::Matrix4f bezier_basis() {
    Eigen::Matrix4f m;
    m << 1, 0, 0, 0, -3, 3, 0, 0, 3, -6, 3, 0, -1, 3, -3, 1;
    return m;
}

}  // namespace

CubicControls bspline_subsegment(const CubicControls& p, float a, float b) {
    static const Eigen::Matrix4f basis = bspline_basis(), inverse = basis.inverse();
    // (a + h s)^k = sum_j C(k, j) a^(k - j) h^j s^j: row j, column k.
    const float h = b - a;
    Eigen::Matrix4f s = Eigen::Matrix4f::Zero();
    const float binomial[4][4] = {{1, 0, 0, 0}, {1, 1, 0, 0}, {1, 2, 1, 0}, {1, 3, 3, 1}};
    for (int k = 0; k < 4; ++k)
        for (int j = 0; j <= k; ++j)
            s(j, k) = binomial[k][j] * std::pow(a, float(k - j)) * std::pow(h, float(j));
    return inverse * s * basis * p;
}

CubicControls bezier_to_bspline(const CubicControls& bezier) {
    static const Eigen::Matrix4f convert = bspline_basis().inverse() * bezier_basis();
    return convert * bezier;
}

int split_count(const CubicControls& p) {
    float length = 0, radius = 0;
    for (int i = 0; i < 4; ++i) radius = std::max(radius, p(i, 3));
    for (int i = 0; i < 3; ++i)
        length += (p.row(i + 1).head<3>() - p.row(i).head<3>()).norm();
    if (!(radius > 0)) return 1;
    return std::clamp(int(std::ceil(length / (16 * radius))), 1, 8);
}

}  // namespace loom::render
