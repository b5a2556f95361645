#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include <loom/core/error.h>
#include <loom/math/bspline.h>
#include <loom/yarn/plies.h>

namespace loom::yarn {

Vec3d parallel_transport(const Vec3d& v, const Vec3d& from, const Vec3d& to) {
    // Rodrigues' rotation about from x to by the angle between them.
    Vec3d axis = cross(from, to);
    double s = length(axis), c = dot(from, to);
    if (s < 1e-15) return c > 0 ? v : v * -1.0;  // parallel; antiparallel is a half turn
    axis = axis * (1 / s);
    return v * c + cross(axis, v) * s + axis * (dot(axis, v) * (1 - c));
}

VertexFrames parallel_transport_frames(std::span<const Vec3d> points, const Vec3d& up) {
    require(points.size() >= 2, "a centerline needs at least 2 points", "plies");
    const std::size_t n = points.size();
    std::vector<Vec3d> segment(n - 1);
    for (std::size_t i = 0; i + 1 < n; ++i) {
        Vec3d d = points[i + 1] - points[i];
        double l = length(d);
        require(l > 0 && std::isfinite(l),
                fmt::format("centerline segment {} has zero or non-finite length", i),
                "plies");
        segment[i] = d * (1 / l);
    }
    VertexFrames f;
    f.tangent.resize(n);
    f.tangent[0] = segment[0];
    f.tangent[n - 1] = segment[n - 2];
    for (std::size_t i = 1; i + 1 < n; ++i) {
        Vec3d m = segment[i - 1] + segment[i];
        require(length(m) > 1e-9, fmt::format("the centerline reverses at point {}", i),
                "plies");
        f.tangent[i] = normalize(m);
    }
    Vec3d n0 = up - f.tangent[0] * dot(up, f.tangent[0]);
    if (length(n0) < 1e-9) {
        const Vec3d& t = f.tangent[0];  // up along the tangent: any perpendicular
        n0 = std::abs(t.x) < 0.9 ? cross(t, Vec3d(1, 0, 0)) : cross(t, Vec3d(0, 1, 0));
    }
    f.normal.resize(n);
    f.binormal.resize(n);
    f.normal[0] = normalize(n0);
    for (std::size_t i = 1; i < n; ++i) {
        Vec3d m = parallel_transport(f.normal[i - 1], f.tangent[i - 1], f.tangent[i]);
        // Re-orthonormalise against rounding drift along long polylines.
        f.normal[i] = normalize(m - f.tangent[i] * dot(m, f.tangent[i]));
    }
    for (std::size_t i = 0; i < n; ++i) f.binormal[i] = cross(f.tangent[i], f.normal[i]);
    return f;
}

std::vector<Vec3d> ply_points(std::span<const Vec3d> centerline,
                              const VertexFrames& frames, const PlyParams& p, int k,
                              int per_turn) {
    require(p.count >= 1 && k >= 0 && k < p.count, "ply index out of range", "plies");
    require(std::isfinite(p.pitch) && p.pitch != 0 && std::isfinite(p.radius)
                && p.radius >= 0 && std::isfinite(p.aspect) && p.aspect > 0,
            "ply pitch must be non-zero, radius >= 0 and aspect > 0", "plies");
    require(per_turn >= 4 && per_turn <= 4096, "samples per turn must be in [4, 4096]",
            "plies");
    const std::size_t n = centerline.size();
    LOOM_DCHECK(frames.tangent.size() == n);
    const double phase0 = p.phase + 2 * Pi * k / p.count;
    const double step = std::abs(p.pitch) / per_turn;
    auto point = [&](std::size_t i, double s, double z) {
        const std::size_t j = std::min(i + 1, n - 1);
        Vec3d t = normalize(frames.tangent[i] * (1 - s) + frames.tangent[j] * s);
        Vec3d m = frames.normal[i] * (1 - s) + frames.normal[j] * s;
        Vec3d nn = normalize(m - t * dot(m, t)), bb = cross(t, nn);
        double angle = 2 * Pi * z / p.pitch + phase0;
        return centerline[i] + (centerline[j] - centerline[i]) * s
               + nn * (p.radius * std::cos(angle))
               + bb * (p.radius * p.aspect * std::sin(angle));
    };
    std::vector<Vec3d> out;
    double z = 0;
    for (std::size_t i = 0; i + 1 < n; ++i) {
        const double len = length(centerline[i + 1] - centerline[i]);
        const int samples = std::max(1, int(std::ceil(len / step)));
        for (int q = 0; q < samples; ++q)
            out.push_back(point(i, double(q) / samples, z + len * q / samples));
        z += len;
    }
    out.push_back(point(n - 1, 0, z));
    return out;
}

namespace {

/// The fit's largest and RMS distance from each point to the curve at its parameter.
void measure(BsplineFit& fit, std::span<const Vec3d> points,
             const std::vector<double>& u) {
    double sq = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
        double e = length(eval_uniform_bspline(fit.control, u[i]) - points[i]);
        fit.max_error = std::max(fit.max_error, e);
        sq += e * e;
    }
    fit.rms_error = std::sqrt(sq / double(points.size()));
}

/// The normal equations of a B-spline fit, built sparse: each point weighs four
/// neighbouring control points, so the matrix is banded (a periodic fit wraps the band
/// round its corners).
class NormalEquations {
public:
    explicit NormalEquations(int n) : m_n(n), m_rhs(Eigen::MatrixXd::Zero(n, 3)) {}

    void add(int row, int col, double value) { m_entries.emplace_back(row, col, value); }
    void add_rhs(int row, const Vec3d& v) {
        m_rhs(row, 0) += v.x;
        m_rhs(row, 1) += v.y;
        m_rhs(row, 2) += v.z;
    }

    /// The least-squares control points: sparse LDL^T, linear in the control points (a
    /// dense factorisation, cubic, took seconds for the 400 control points of each ply
    /// of a 100-crossing patch); a dense pivoting one where the sparse one meets a
    /// control point the points leave free.
    Eigen::MatrixXd solve() const {
        Eigen::SparseMatrix<double> a(m_n, m_n);
        a.setFromTriplets(m_entries.begin(), m_entries.end());
        const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(a);
        if (ldlt.info() == Eigen::Success && (ldlt.vectorD().array() > 0).all())
            return ldlt.solve(m_rhs);
        return Eigen::MatrixXd(a).ldlt().solve(m_rhs);
    }

private:
    int m_n;
    std::vector<Eigen::Triplet<double>> m_entries;
    Eigen::MatrixXd m_rhs;
};

}  // namespace

VertexFrames periodic_frames(std::span<const Vec3d> points, const Vec3d& period,
                             const Vec3d& up) {
    require(points.size() >= 2, "a periodic centerline needs at least 2 points", "plies");
    // The polyline with the first two points of the next period appended.
    std::vector<Vec3d> loop(points.begin(), points.end());
    loop.push_back(points[0] + period);
    loop.push_back(points[1] + period);
    VertexFrames f = parallel_transport_frames(loop, up);
    const std::size_t n = points.size();
    // Vertex n is vertex 0's copy; the transported normal there differs from n_0 by a
    // rotation about the tangent.
    // Vertex 0 of the loop takes the tangent of its copy (both neighbouring segments).
    const Vec3d t0 = f.tangent[n], nn = f.normal[n];
    f.tangent[0] = t0;
    f.normal[0] = normalize(f.normal[0] - t0 * dot(f.normal[0], t0));
    const Vec3d n0 = f.normal[0];
    const double holonomy = std::atan2(dot(cross(n0, nn), t0), dot(n0, nn));
    std::vector<double> s(n + 1, 0.0);
    for (std::size_t i = 1; i <= n; ++i) s[i] = s[i - 1] + length(loop[i] - loop[i - 1]);
    VertexFrames out;
    for (std::size_t i = 0; i < n; ++i) {
        const double a = -holonomy * s[i] / s[n];
        const Vec3d& t = f.tangent[i];
        Vec3d m = f.normal[i] * std::cos(a) + cross(t, f.normal[i]) * std::sin(a);
        out.tangent.push_back(t);
        out.normal.push_back(m);
        out.binormal.push_back(cross(t, m));
    }
    // The frame one period on equals the first one, translated.
    out.tangent.push_back(out.tangent[0]);
    out.normal.push_back(out.normal[0]);
    out.binormal.push_back(out.binormal[0]);
    return out;
}

std::vector<Vec3d> periodic_ply_points(std::span<const Vec3d> points, const Vec3d& period,
                                       const VertexFrames& frames,
                                       const PlyParams& params, int k, int per_turn,
                                       int* turns) {
    std::vector<Vec3d> loop(points.begin(), points.end());
    loop.push_back(points[0] + period);
    LOOM_DCHECK(frames.tangent.size() == loop.size());
    double length_total = 0;
    for (std::size_t i = 0; i + 1 < loop.size(); ++i)
        length_total += length(loop[i + 1] - loop[i]);
    require(std::isfinite(params.pitch) && params.pitch != 0,
            "ply pitch must be non-zero", "plies");
    const int n_turns =
        std::max(1, int(std::lround(length_total / std::abs(params.pitch))));
    if (turns) *turns = n_turns;
    PlyParams p = params;
    p.pitch = std::copysign(length_total / n_turns, params.pitch);
    std::vector<Vec3d> out = ply_points(loop, frames, p, k, per_turn);
    out.pop_back();  // the copy of the first point
    return out;
}

BsplineFit fit_periodic_bspline(std::span<const Vec3d> points, const Vec3d& period,
                                int n_control) {
    require(n_control >= 4, fmt::format("{} control points: need at least 4", n_control),
            "B-spline fit");
    require(
        int(points.size()) >= n_control,
        fmt::format("{} points cannot fix {} control points", points.size(), n_control),
        "B-spline fit");
    const int n = n_control;
    // Chord-length parameters over one period, u in [0, n); the curve is c_j..c_{j+3} on
    // [j, j+1] with the control points of segment j starting at c_{j-1}.
    std::vector<double> u(points.size(), 0.0);
    double total = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
        u[i] = total;
        Vec3d next = i + 1 < points.size() ? points[i + 1] : points[0] + period;
        total += length(next - points[i]);
    }
    for (double& x : u) x *= n / total;
    NormalEquations normal(n);
    for (std::size_t i = 0; i < points.size(); ++i) {
        const int seg = std::clamp(int(std::floor(u[i])), 0, n - 1);
        std::array<double, 4> b = bspline_basis(u[i] - seg);
        int idx[4];
        double shift[4];
        for (int a = 0; a < 4; ++a) {
            int j = seg - 1 + a;  // control index, may leave [0, n)
            int wraps = int(std::floor(double(j) / n));
            idx[a] = j - wraps * n;
            shift[a] = wraps;
        }
        Vec3d target = points[i];
        for (int a = 0; a < 4; ++a) target = target - period * (b[a] * shift[a]);
        for (int a = 0; a < 4; ++a) {
            for (int c = 0; c < 4; ++c) normal.add(idx[a], idx[c], b[a] * b[c]);
            normal.add_rhs(idx[a], target * b[a]);
        }
    }
    const Eigen::MatrixXd x = normal.solve();
    BsplineFit fit;
    // Renderers' form: c_{-1}, c_0, ..., c_{n+1}: segment j (u in [j, j+1]) is control
    // points j..j+3 of this list.
    for (int j = -1; j <= n + 1; ++j) {
        int wraps = int(std::floor(double(j) / n));
        int jj = j - wraps * n;
        fit.control.push_back(Vec3d(x(jj, 0), x(jj, 1), x(jj, 2))
                              + period * double(wraps));
    }
    measure(fit, points, u);
    return fit;
}

Vec3d eval_uniform_bspline(std::span<const Vec3d> control, double u) {
    const int segments = int(control.size()) - 3;
    LOOM_DCHECK(segments >= 1);
    int seg = std::clamp(int(std::floor(u)), 0, segments - 1);
    std::array<Vec3d, 4> p = {control[seg], control[seg + 1], control[seg + 2],
                              control[seg + 3]};
    return bspline_eval(p, u - seg);
}

BsplineFit fit_uniform_bspline(std::span<const Vec3d> points, int n_control) {
    require(n_control >= 4, fmt::format("{} control points: need at least 4", n_control),
            "B-spline fit");
    require(
        int(points.size()) >= n_control,
        fmt::format("{} points cannot fix {} control points", points.size(), n_control),
        "B-spline fit");
    const int segments = n_control - 3;
    // Parameters by chord length, spread over [0, segments].
    std::vector<double> u(points.size(), 0.0);
    for (std::size_t i = 1; i < points.size(); ++i)
        u[i] = u[i - 1] + length(points[i] - points[i - 1]);
    require(u.back() > 0, "the points are all equal", "B-spline fit");
    for (double& x : u) x *= segments / u.back();

    NormalEquations normal(n_control);
    for (std::size_t i = 0; i < points.size(); ++i) {
        int seg = std::clamp(int(std::floor(u[i])), 0, segments - 1);
        std::array<double, 4> b = bspline_basis(u[i] - seg);
        for (int a = 0; a < 4; ++a) {
            for (int c = 0; c < 4; ++c) normal.add(seg + a, seg + c, b[a] * b[c]);
            normal.add_rhs(seg + a, points[i] * b[a]);
        }
    }
    // A light second-difference penalty, relative to the data weight per control point.
    const double lambda = 1e-6 * double(points.size()) / n_control;
    for (int j = 1; j + 1 < n_control; ++j) {
        const int idx[3] = {j - 1, j, j + 1};
        const double w[3] = {1, -2, 1};
        for (int a = 0; a < 3; ++a)
            for (int c = 0; c < 3; ++c) normal.add(idx[a], idx[c], lambda * w[a] * w[c]);
    }
    const Eigen::MatrixXd x = normal.solve();

    BsplineFit fit;
    fit.control.resize(std::size_t(n_control));
    for (int j = 0; j < n_control; ++j) fit.control[j] = Vec3d(x(j, 0), x(j, 1), x(j, 2));
    measure(fit, points, u);
    return fit;
}

}  // namespace loom::yarn
