#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include <loom/core/parallel.h>
#include <loom/yarn/gauss_newton.h>

namespace loom::yarn::detail {

namespace {

using V3 = Eigen::Vector3d;
using M3 = Eigen::Matrix3d;
using Triplets = std::vector<Eigen::Triplet<double>>;

/// Adds the 3 x 3 block \p m at nodes (a, b) of an n-node yarn (indices wrap).
void add_block(Triplets& t, int n, int a, int b, const M3& m) {
    const int row0 = 3 * (((a % n) + n) % n), col0 = 3 * (((b % n) + n) % n);
    for (int row = 0; row < 3; ++row)
        for (int col = 0; col < 3; ++col)
            t.emplace_back(row0 + row, col0 + col, m(row, col));
}

}  // namespace

GaussNewtonHessian::GaussNewtonHessian(const Patch& p,
                                       const std::vector<std::vector<double>>& rest,
                                       const RelaxParams& params,
                                       const std::vector<Touch>& touches, double damping,
                                       bool exact)
    : m_params(params),
      m_off(offsets(p)),
      m_touches(touches),
      m_yarns(p.yarns.size()),
      m_damping(damping) {
    parallel_for(p.yarns.size(), [&](std::uint64_t yi) {
        rod_blocks(p.yarns[yi], rest[yi], m_yarns[yi]);
    });
    // Each yarn's side of every contact, in the (fixed) order of the list: blocks on a
    // node and on a node and the next.
    for (std::size_t y = 0; y < m_yarns.size(); ++y) {
        m_yarns[y].contact.assign(p.yarns[y].points.size(), M3::Zero());
        m_yarns[y].contact_next.assign(p.yarns[y].points.size(), M3::Zero());
    }
    auto add_side = [&](const NodeRef& r, double w0, double w1, const M3& nn) {
        Yarn& y = m_yarns[std::size_t(r.yarn)];
        const std::size_t k = std::size_t(r.index), next = (k + 1) % y.contact.size();
        y.contact[k] += w0 * w0 * nn;
        y.contact[next] += w1 * w1 * nn;
        y.contact_next[k] += w0 * w1 * nn;
    };
    for (const Touch& c : m_touches) {
        const M3 nn =
            2 * c.weight * params.contact * c.delta * c.normal * c.normal.transpose();
        add_side(c.a, 1 - c.s, c.s, nn);
        add_side(c.b, 1 - c.t, c.t, nn);
    }
    parallel_for(p.yarns.size(), [&](std::uint64_t yi) { factor(m_yarns[yi]); });
    if (exact) {
        m_blocks.resize(m_touches.size());
        parallel_for(m_touches.size(), [&](std::uint64_t i) {
            m_blocks[i] = contact_hessian(p, m_touches[i]);
        });
    }
    m_diagonal.resize(long(m_off.back()));
    for (std::size_t y = 0; y < m_yarns.size(); ++y)
        m_diagonal.segment(long(m_off[y]), m_yarns[y].diagonal.size()) =
            m_yarns[y].diagonal;
}

long GaussNewtonHessian::index(const NodeRef& r, int step) const {
    const std::size_t y = std::size_t(r.yarn);
    const long n = long(m_off[y + 1] - m_off[y]) / 3;
    return long(m_off[y]) + 3 * ((r.index + step) % n);
}

// Stretching: E = k l0 (l / l0 - 1)^2 has Hessian 2k / l0 along the segment and
// 2k (l - l0) / (l0 l) across it, kept where the segment is stretched. Bending: for a
// small turning angle, theta ~ |P (a - 2b + c)| / l (P the projection across the
// tangent, l the mean segment length), so E = k_b theta^2 / l_bar.
void GaussNewtonHessian::rod_blocks(const PatchYarn& y, const std::vector<double>& rest,
                                    Yarn& out) const {
    const RelaxParams& params = m_params;
    const long n = long(y.points.size());
    out.stretch.resize(std::size_t(n));
    out.bend.resize(std::size_t(n));
    out.plane = 2 * params.plane / double(n);
    out.lane_axis = std::isfinite(y.lane) ? (y.warp ? 0 : 1) : -1;
    for (long k = 0; k < n; ++k) {
        const double l0 = rest[std::size_t(k)] * params.contraction;
        const V3 e = node(y, k + 1) - node(y, k);
        const double l = e.norm();
        const V3 t = e / l;
        const double across = std::max(0.0, 2 * params.stretch * (l - l0) / (l0 * l));
        out.stretch[std::size_t(k)] =
            (2 * params.stretch / l0 - across) * t * t.transpose()
            + across * M3::Identity();
        const V3 before = node(y, k) - node(y, k - 1);
        const double l_bar =
            0.5 * params.contraction
            * (rest[std::size_t((k + n - 1) % n)] + rest[std::size_t(k)]);
        const double l_mean = 0.5 * (before.norm() + l);
        const V3 tangent = (before + e).normalized();
        out.bend[std::size_t(k)] = 2 * params.bend / (l_bar * l_mean * l_mean)
                                   * (M3::Identity() - tangent * tangent.transpose());
    }
}

// A yarn's block: its rod, the diagonal of its mid-plane spring, its side of the
// contacts, and a tiny ridge that keeps it definite where nothing yet holds the yarn.
void GaussNewtonHessian::factor(Yarn& y) const {
    const int n = int(y.stretch.size());
    Triplets triplets;
    triplets.reserve(std::size_t(n) * 9 * 17);
    double largest = 0;
    for (int k = 0; k < n; ++k) {
        const M3& s = y.stretch[std::size_t(k)];
        add_block(triplets, n, k, k, s + y.contact[std::size_t(k)]);
        add_block(triplets, n, k + 1, k + 1, s);
        add_block(triplets, n, k, k + 1, y.contact_next[std::size_t(k)] - s);
        add_block(triplets, n, k + 1, k, y.contact_next[std::size_t(k)].transpose() - s);
        const double stencil[3] = {1, -2, 1};
        for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b)
                add_block(triplets, n, k - 1 + a, k - 1 + b,
                          stencil[a] * stencil[b] * y.bend[std::size_t(k)]);
        largest = std::max(largest, s.trace());
    }
    y.contact = {};
    y.contact_next = {};
    const double ridge = 1e-9 * largest;
    for (int i = 0; i < 3 * n; ++i)
        triplets.emplace_back(i, i,
                              ridge + (i % 3 == 2 || i % 3 == y.lane_axis ? y.plane : 0));
    Eigen::SparseMatrix<double> m(3 * n, 3 * n);
    m.setFromTriplets(triplets.begin(), triplets.end());
    y.diagonal = m_damping * m.diagonal();
    m.diagonal() += y.diagonal;
    y.factor = std::make_unique<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>>(m);
}

void GaussNewtonHessian::apply(const Eigen::VectorXd& v, Eigen::VectorXd& out) const {
    out = m_diagonal.cwiseProduct(v);
    // The rods, mid-plane and lane springs touch only their own yarn's entries.
    parallel_for(m_yarns.size(), [&](std::uint64_t yi) {
        const Yarn& y = m_yarns[yi];
        const long n = long(y.stretch.size()), first = long(m_off[yi]);
        auto at = [&](long k) { return first + 3 * (((k % n) + n) % n); };
        double z_sum = 0, lane_sum = 0;
        for (long k = 0; k < n; ++k) z_sum += v[at(k) + 2];
        if (y.lane_axis >= 0)
            for (long k = 0; k < n; ++k) lane_sum += v[at(k) + y.lane_axis];
        for (long k = 0; k < n; ++k) {
            const long i0 = at(k), i1 = at(k + 1), im = at(k - 1);
            const V3 f =
                y.stretch[std::size_t(k)] * (v.segment<3>(i1) - v.segment<3>(i0));
            out.segment<3>(i1) += f;
            out.segment<3>(i0) -= f;
            const V3 b = y.bend[std::size_t(k)]
                         * (v.segment<3>(im) - 2 * v.segment<3>(i0) + v.segment<3>(i1));
            out.segment<3>(im) += b;
            out.segment<3>(i0) -= 2 * b;
            out.segment<3>(i1) += b;
            out[i0 + 2] += y.plane * z_sum;
            if (y.lane_axis >= 0) out[i0 + y.lane_axis] += y.plane * lane_sum;
        }
    });
    if (!m_blocks.empty()) {
        for (std::size_t i = 0; i < m_touches.size(); ++i) {
            const Touch& c = m_touches[i];
            const long at[4] = {index(c.a, 0), index(c.a, 1), index(c.b, 0),
                                index(c.b, 1)};
            Eigen::Matrix<double, 12, 1> ve;
            for (int j = 0; j < 4; ++j) ve.segment<3>(3 * j) = v.segment<3>(at[j]);
            const Eigen::Matrix<double, 12, 1> fe = m_blocks[i] * ve;
            for (int j = 0; j < 4; ++j) out.segment<3>(at[j]) += fe.segment<3>(3 * j);
        }
        return;
    }
    for (const Touch& c : m_touches) {
        const long a0 = index(c.a, 0), a1 = index(c.a, 1);
        const long b0 = index(c.b, 0), b1 = index(c.b, 1);
        const V3 jv = (1 - c.s) * v.segment<3>(a0) + c.s * v.segment<3>(a1)
                      - (1 - c.t) * v.segment<3>(b0) - c.t * v.segment<3>(b1);
        const V3 f =
            c.normal * (2 * c.weight * m_params.contact * c.delta * c.normal.dot(jv));
        out.segment<3>(a0) += (1 - c.s) * f;
        out.segment<3>(a1) += c.s * f;
        out.segment<3>(b0) -= (1 - c.t) * f;
        out.segment<3>(b1) -= c.t * f;
    }
}

Eigen::Matrix<double, 12, 12> GaussNewtonHessian::contact_hessian(const Patch& p,
                                                                  const Touch& c) const {
    using M12 = Eigen::Matrix<double, 12, 12>;
    using V12 = Eigen::Matrix<double, 12, 1>;
    const PatchYarn &ya = p.yarns[std::size_t(c.a.yarn)],
                    &yb = p.yarns[std::size_t(c.b.yarn)];
    const V3 p0 = node(ya, c.a.index), p1 = node(ya, c.a.index + 1);
    V3 q0 = node(yb, c.b.index), q1 = node(yb, c.b.index + 1);
    const V3 shift = minimum_image(q0 - p0, p) - (q0 - p0);
    q0 += shift;
    q1 += shift;
    const V3 S = contact_scale(ya, yb);
    const V3 a = S.cwiseProduct(p1 - p0), b = S.cwiseProduct(q1 - q0);
    const V3 d = S.cwiseProduct(p0 + (p1 - p0) * c.s - q0 - (q1 - q0) * c.t);
    const double dist = d.norm();
    const V3 n = d / dist;
    const M3 perp = (M3::Identity() - n * n.transpose()) / dist;
    const double w[4] = {1 - c.s, c.s, c.t - 1, -c.t};
    V12 dx;
    M12 hd;
    for (int i = 0; i < 4; ++i) {
        dx.segment<3>(3 * i) = w[i] * n;
        for (int j = 0; j < 4; ++j) hd.block<3, 3>(3 * i, 3 * j) = w[i] * w[j] * perp;
    }
    // The closest points move with the nodes: D(x) = min over the free parameters of
    // D(x, s, t), so its Hessian is D_xx - D_xp D_pp^-1 D_px (p those parameters; for
    // yarns side by side, the one of the segment a node meets).
    const bool side = ya.warp == yb.warp;
    const bool free_s = c.s > 0 && c.s<1, free_t = c.t> 0 && c.t < 1;
    V12 ds, dt;
    const double ws[4] = {-1, 1, 0, 0}, wt[4] = {0, 0, 1, -1};
    for (int i = 0; i < 4; ++i) {
        ds.segment<3>(3 * i) = ws[i] * n + w[i] * (perp * a);
        dt.segment<3>(3 * i) = wt[i] * n - w[i] * (perp * b);
    }
    const double ass = a.dot(perp * a), att = b.dot(perp * b), ast = -a.dot(perp * b);
    if (!side && free_s && free_t) {
        const double det = ass * att - ast * ast;
        if (det > 1e-12 * ass * att)
            hd -= (att * ds * ds.transpose()
                   - ast * (ds * dt.transpose() + dt * ds.transpose())
                   + ass * dt * dt.transpose())
                  / det;
    } else if (free_s && ass > 0 && (!side || c.t == 0)) {
        hd -= ds * ds.transpose() / ass;
    } else if (free_t && att > 0 && (!side || c.s == 0)) {
        hd -= dt * dt.transpose() / att;
    }
    const double k = c.weight * m_params.contact;
    M12 h = 2 * k * c.delta * dx * dx.transpose() - k * c.delta * c.delta * hd;
    for (int i = 0; i < 12; ++i)
        for (int j = 0; j < 12; ++j) h(i, j) *= S[i % 3] * S[j % 3];
    return h;
}

void GaussNewtonHessian::precondition(const Eigen::VectorXd& r,
                                      Eigen::VectorXd& z) const {
    z.resize(r.size());
    parallel_for(m_yarns.size(), [&](std::uint64_t yi) {
        const long begin = long(m_off[yi]), size = long(m_off[yi + 1]) - begin;
        z.segment(begin, size) = m_yarns[yi].factor->solve(r.segment(begin, size));
    });
}

namespace {

/// An approximate solution of H d = b by preconditioned conjugate gradients from d = 0,
/// stopped when the residual falls below \p tolerance |b| (or after \p iterations, or
/// once \p stop is set).
Eigen::VectorXd conjugate_gradients(const GaussNewtonHessian& h, const Eigen::VectorXd& b,
                                    double tolerance, int iterations,
                                    const std::atomic<bool>* stop) {
    Eigen::VectorXd d = Eigen::VectorXd::Zero(b.size()), r = b, z, q, hq;
    h.precondition(r, z);
    q = z;
    double rz = r.dot(z);
    const double target = tolerance * b.norm();
    for (int i = 0; i < iterations && r.norm() > target; ++i) {
        if (stop && stop->load(std::memory_order_relaxed)) break;
        h.apply(q, hq);
        const double curvature = q.dot(hq);
        if (!(curvature > 0)) {
            if (i == 0) d = z;  // negative curvature at once: the preconditioned gradient
            break;
        }
        const double alpha = rz / curvature;
        d += alpha * q;
        r -= alpha * hq;
        h.precondition(r, z);
        const double rz_next = r.dot(z);
        q = z + (rz_next / rz) * q;
        rz = rz_next;
    }
    return d;
}

}  // namespace

RelaxReport relax_gauss_newton(Patch& patch, const std::vector<std::vector<double>>& rest,
                               const RelaxParams& params, const std::atomic<bool>* stop,
                               const std::function<void(const RelaxStep&)>& progress) {
    Patch at = patch, trial = patch;  // the configurations of x and of a trial step
    std::vector<double> gbuf;
    std::vector<Touch> touches, trial_touches;
    auto evaluate = [&](const Eigen::VectorXd& x, Patch& q, Eigen::VectorXd& g,
                        std::vector<Touch>& t) {
        set_patch_vector(x, q);
        const double e = patch_energy(q, rest, params, &gbuf, &t);
        g = Eigen::Map<Eigen::VectorXd>(gbuf.data(), long(gbuf.size()));
        return e;
    };
    RelaxReport report;
    Eigen::VectorXd x = patch_vector(patch), g, x_new, g_new;
    double e = evaluate(x, at, g, touches);
    report.initial_energy = e;
    double damping = 1e-3;
    double max_move = std::numeric_limits<double>::infinity();
    for (const PatchYarn& y : patch.yarns) max_move = std::min(max_move, y.half_width);
    // Whole steps that lowered the energy by much more than the model said, in a row: the
    // model is too stiff (sliding contacts, whose curvature it drops), and near
    // equilibrium, from the fifth on, the contacts' exact Hessian replaces it.
    int too_stiff = 0;
    bool exact = false;
    for (int it = 0; it < params.max_iterations; ++it) {
        if (should_stop(report, g, params, stop)) break;
        const GaussNewtonHessian h(at, rest, params, touches, damping, exact);
        Eigen::VectorXd d = conjugate_gradients(h, -g, 0.05, 200, stop);
        if (!(g.dot(d) < 0)) d = -g;
        // No node moves farther in one trial than the thinnest yarn's half-width: a
        // longer step (the raw gradient, or a direction along which the model is nearly
        // flat) would fling nodes across the patch, where the energy says nothing useful
        // and the contact search, its cells as wide as the longest segment, would pair
        // every node with every other.
        if (const double largest = d.lpNorm<Eigen::Infinity>(); largest > max_move)
            d *= max_move / largest;
        const double slope = g.dot(d);
        // Backtracking to sufficient decrease (Armijo, c1 = 1e-4), ten halvings at most:
        // a direction that needs more is not worth it, a damped one is tried instead.
        bool accepted = false;
        double e_new = e, step_taken = 0;
        for (double step = 1; step > 1e-3 && !accepted; step *= 0.5) {
            if (stop && stop->load(std::memory_order_relaxed)) break;
            x_new = x + step * d;
            e_new = evaluate(x_new, trial, g_new, trial_touches);
            // Below the energy's rounding, Hager and Zhang's (2005) approximate Wolfe
            // test: the slope along d flattened, the energy not risen beyond rounding.
            const double slope_new = g_new.dot(d);
            accepted =
                std::isfinite(e_new)
                && ((e_new <= e + 1e-4 * step * slope && e_new < e)
                    || (e_new <= e + 1e-12 * std::abs(e) && slope_new >= 0.9 * slope
                        && slope_new <= -(1 - 2e-4) * slope));
            step_taken = step;
        }
        report.iterations = it + 1;
        if (!accepted) {
            // No decrease within ten halvings: damp, so that the next direction lies
            // nearer the gradient, until the damping dwarfs the Hessian (then no step
            // decreases the energy).
            if (damping >= 1e6) break;
            damping = std::min(damping * 100, 1e6);
            continue;
        }
        damping =
            step_taken == 1 ? std::max(damping / 3, 1e-9) : std::min(damping * 4, 1e6);
        if (!exact && step_taken == 1) {
            Eigen::VectorXd hd;
            h.apply(d, hd);
            const double predicted = slope + 0.5 * d.dot(hd);
            too_stiff = (e_new - e) < 1.5 * predicted ? too_stiff + 1 : 0;
            exact = too_stiff >= 5 && report.residual < 0.1 * params.stretch;
        }
        std::swap(x, x_new);
        std::swap(g, g_new);
        std::swap(at, trial);
        std::swap(touches, trial_touches);
        e = e_new;
        report.energies.push_back(e);
        if (progress) progress({it + 1, e, g.lpNorm<Eigen::Infinity>()});
    }
    finish(report, x, e, g, params, patch);
    return report;
}

}  // namespace loom::yarn::detail
