#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numeric>

#include <fmt/format.h>

#include <loom/core/error.h>
#include <loom/inverse/uncertainty.h>

namespace loom::inverse {

std::string LooseDirection::describe() const {
    std::string out;
    const double lead = weights.empty() ? 1.0 : weights.front().second;
    for (const auto& [name, w] : weights) {
        const double r = w / lead;
        if (out.empty())
            out = name;
        else
            out += fmt::format(" {} {:.2g} {}", r < 0 ? '-' : '+', std::abs(r), name);
    }
    return fmt::format("{} (+-{:.0f} %)", out, 100 * relative_error);
}

Uncertainty uncertainty(const fit::NormalEquations& normal,
                        std::span<const fit::ParameterSpec> specs,
                        std::span<const double> x, std::span<const double> dx_du) {
    const int n = int(specs.size());
    require(normal.jtj.size() == std::size_t(n * n) && x.size() == std::size_t(n)
                && dx_du.size() == std::size_t(n * n),
            "uncertainty: sizes disagree", "invert");
    using Matrix = Eigen::MatrixXd;
    const Eigen::Map<const Eigen::Matrix<double, -1, -1, Eigen::RowMajor>> jtj(
        normal.jtj.data(), n, n),
        g(dx_du.data(), n, n);
    const double variance = k_tolerated_loss_rise * normal.loss;
    Matrix precision = Matrix(jtj) / std::max(variance, 1e-300);
    precision.diagonal().array() += 0.25;
    const Matrix cov_u = precision.ldlt().solve(Matrix::Identity(n, n));
    const Matrix cov_x = Matrix(g) * cov_u * Matrix(g).transpose();

    Uncertainty out;
    Eigen::VectorXd scale(n);
    for (int i = 0; i < n; ++i) {
        const fit::ParameterSpec& s = specs[std::size_t(i)];
        out.parameters.push_back(
            {s.name, x[std::size_t(i)], std::sqrt(std::max(0.0, cov_x(i, i)))});
        // A signed parameter (a tilt) is judged against a tenth of its box near 0.
        const double floor = (s.lo < 0 && s.hi > 0 ? 0.1 : 0.01) * (s.hi - s.lo);
        scale[i] = std::max(std::abs(x[std::size_t(i)]), floor);
    }
    const Matrix relative =
        scale.cwiseInverse().asDiagonal() * cov_x * scale.cwiseInverse().asDiagonal();
    const Eigen::SelfAdjointEigenSolver<Matrix> eigen(relative);
    for (int k = n - 1; k >= 0; --k) {
        const double error = std::sqrt(std::max(0.0, eigen.eigenvalues()[k]));
        if (error <= k_loose_relative_error) break;
        LooseDirection d;
        d.relative_error = error;
        const Eigen::VectorXd v = eigen.eigenvectors().col(k);
        std::vector<int> order(static_cast<std::size_t>(n));
        std::iota(order.begin(), order.end(), 0);
        std::sort(order.begin(), order.end(),
                  [&](int a, int b) { return std::abs(v[a]) > std::abs(v[b]); });
        for (int i : order)
            if (std::abs(v[i]) >= 0.3)
                d.weights.emplace_back(specs[std::size_t(i)].name, v[i]);
        out.loose.push_back(std::move(d));
    }
    return out;
}

}  // namespace loom::inverse
