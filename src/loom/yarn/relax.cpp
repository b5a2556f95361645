#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <limits>
#include <optional>

#include <fmt/format.h>

#include <loom/core/error.h>
#include <loom/core/parallel.h>
#include <loom/math/autodiff.h>
#include <loom/yarn/contact_grid.h>
#include <loom/yarn/gauss_newton.h>
#include <loom/yarn/relax.h>
#include <loom/yarn/relax_terms.h>

namespace loom::yarn {

using detail::closest_parameters;
using detail::contact_scale;
using detail::minimum_image;
using detail::node;
using detail::offsets;

namespace {

using V3 = Eigen::Vector3d;

/// Discrete-rod bending energy k |kappa b|^2 / l_bar at a node, on any scalar.
template <typename T>
T bending(const Eigen::Matrix<T, 3, 1>& a, const Eigen::Matrix<T, 3, 1>& b,
          const Eigen::Matrix<T, 3, 1>& c, double k, double l_bar) {
    Eigen::Matrix<T, 3, 1> e0 = b - a, e1 = c - b;
    T denom = e0.norm() * e1.norm() + e0.dot(e1);
    Eigen::Matrix<T, 3, 1> kb = e0.cross(e1) * (T(2) / denom);
    return T(k / l_bar) * kb.squaredNorm();
}

}  // namespace

std::pair<double, double> detail::closest_parameters(const V3& p0, const V3& p1,
                                                     const V3& q0, const V3& q1) {
    V3 d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
    double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
    double s = 0, t = 0;
    double c = d1.dot(r), b = d1.dot(d2), denom = a * e - b * b;
    s = denom > 1e-15 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
    t = (b * s + f) / e;
    if (t < 0) {
        t = 0;
        s = std::clamp(-c / a, 0.0, 1.0);
    } else if (t > 1) {
        t = 1;
        s = std::clamp((b - c) / a, 0.0, 1.0);
    }
    return {s, t};
}

namespace {

double segment_distance(const V3& p0, const V3& p1, const V3& q0, const V3& q1) {
    auto [s, t] = closest_parameters(p0, p1, q0, q1);
    return ((p0 + (p1 - p0) * s) - (q0 + (q1 - q0) * t)).norm();
}

/// The longest segment of any yarn, as the patch is now.
double longest_segment(const Patch& p) {
    double longest = 0;
    for (const PatchYarn& y : p.yarns)
        for (long k = 0; k < long(y.points.size()); ++k)
            longest = std::max(longest, (node(y, k + 1) - node(y, k)).norm());
    return longest;
}

}  // namespace

RelaxParams at_scale(const RelaxParams& p, double s) {
    RelaxParams out = p;
    out.bend = p.bend * s * s;
    out.contact = p.contact / (s * s);
    out.plane = p.plane / s;
    return out;
}

void RelaxParams::validate() const {
    const RelaxParams& p = *this;
    auto ok = [](double x, double lo, double hi) {
        return std::isfinite(x) && x >= lo && x <= hi;
    };
    require(ok(p.stretch, 1e-9, 1e9),
            fmt::format("stretch stiffness {} must be in (0, 1e9]", p.stretch), "relax");
    require(ok(p.bend, 0, 1e9),
            fmt::format("bending stiffness {} must be in [0, 1e9]", p.bend), "relax");
    require(ok(p.contact, 1e-9, 1e12),
            fmt::format("contact stiffness {} must be in (0, 1e12]", p.contact), "relax");
    require(ok(p.contact_margin, 0, 0.5), "contact margin must be in [0, 0.5]", "relax");
    require(ok(p.plane, 0, 1e9), "mid-plane stiffness must be in [0, 1e9]", "relax");
    require(ok(p.contraction, 0.5, 1.5),
            fmt::format("contraction {} must be in [0.5, 1.5]", p.contraction), "relax");
    require(p.max_iterations >= 1 && p.max_iterations <= 10000000,
            "iterations must be in [1, 1e7]", "relax");
    require(ok(p.tolerance, 0, 1), "tolerance must be in [0, 1]", "relax");
    require(p.history >= 1 && p.history <= 100, "L-BFGS history must be in [1, 100]",
            "relax");
}

std::vector<std::vector<double>> segment_lengths(const Patch& p) {
    std::vector<std::vector<double>> out;
    for (const PatchYarn& y : p.yarns) {
        std::vector<double> l(y.points.size());
        for (long k = 0; k < long(y.points.size()); ++k)
            l[std::size_t(k)] = (node(y, k + 1) - node(y, k)).norm();
        out.push_back(std::move(l));
    }
    return out;
}

std::vector<std::size_t> detail::offsets(const Patch& p) {
    std::vector<std::size_t> o;
    std::size_t n = 0;
    for (const PatchYarn& y : p.yarns) {
        o.push_back(n);
        n += 3 * y.points.size();
    }
    o.push_back(n);
    return o;
}

double patch_energy(const Patch& p, const std::vector<std::vector<double>>& rest,
                    const RelaxParams& params, std::vector<double>* grad) {
    return detail::patch_energy(p, rest, params, grad, nullptr);
}

double detail::patch_energy(const Patch& p, const std::vector<std::vector<double>>& rest,
                            const RelaxParams& params, std::vector<double>* grad,
                            std::vector<Touch>* listed) {
    const std::vector<std::size_t> off = offsets(p);
    if (grad) grad->assign(off.back(), 0.0);
    auto add = [&](int yarn, long k, const V3& g) {
        if (!grad) return;
        const long n = long(p.yarns[std::size_t(yarn)].points.size());
        const std::size_t i = off[std::size_t(yarn)] + 3 * std::size_t(((k % n) + n) % n);
        for (int c = 0; c < 3; ++c) (*grad)[i + std::size_t(c)] += g[c];
    };
    // Stretching and bending touch only the yarn's own nodes (its ends close onto its own
    // translated copy): each yarn is a unit of its own, writing its own gradient entries.
    std::vector<double> rod(p.yarns.size(), 0.0);
    parallel_for(p.yarns.size(), [&](std::uint64_t unit) {
        const int yi = int(unit);
        const PatchYarn& y = p.yarns[std::size_t(yi)];
        const long n = long(y.points.size());
        double energy = 0;
        for (long k = 0; k < n; ++k) {
            // Stretching of segment k -> k + 1.
            const double l0 = rest[std::size_t(yi)][std::size_t(k)] * params.contraction;
            V3 e = node(y, k + 1) - node(y, k);
            double l = e.norm(), strain = l / l0 - 1;
            energy += params.stretch * l0 * strain * strain;
            V3 g = e * (2 * params.stretch * strain / l);
            add(yi, k + 1, g);
            add(yi, k, -g);
            // Bending at node k, exact gradient by forward-mode dual numbers.
            if (params.bend > 0) {
                const double l_bar =
                    0.5 * params.contraction
                    * (rest[std::size_t(yi)][std::size_t((k + n - 1) % n)]
                       + rest[std::size_t(yi)][std::size_t(k)]);
                V3 a = node(y, k - 1), b = node(y, k), c = node(y, k + 1);
                using D = Dual<9>;
                Eigen::Matrix<D, 3, 1> da, db, dc;
                for (int i = 0; i < 3; ++i) {
                    da[i] = make_variable<9>(a[i], i);
                    db[i] = make_variable<9>(b[i], 3 + i);
                    dc[i] = make_variable<9>(c[i], 6 + i);
                }
                D eb = bending(da, db, dc, params.bend, l_bar);
                energy += eb.value();
                add(yi, k - 1, eb.derivatives().segment<3>(0));
                add(yi, k, eb.derivatives().segment<3>(3));
                add(yi, k + 1, eb.derivatives().segment<3>(6));
            }
        }
        rod[unit] = energy;
    });
    double energy = 0;
    for (double e : rod) energy += e;
    // The mid-plane spring on each yarn's mean height.
    for (int yi = 0; yi < int(p.yarns.size()) && params.plane > 0; ++yi) {
        const PatchYarn& y = p.yarns[std::size_t(yi)];
        double mean = 0;
        for (const V3& q : y.points) mean += q.z() / double(y.points.size());
        energy += params.plane * double(y.points.size()) * mean * mean;
        // And on its mean position across (x of a warp, y of a weft), if it has a lane.
        const int c = y.warp ? 0 : 1;
        double off_lane = 0;
        if (std::isfinite(y.lane)) {
            for (const V3& q : y.points) off_lane += q[c] / double(y.points.size());
            off_lane -= y.lane;
            energy += params.plane * double(y.points.size()) * off_lane * off_lane;
        }
        V3 g(0, 0, 2 * params.plane * mean);
        g[c] = 2 * params.plane * off_lane;
        for (long k = 0; k < long(y.points.size()); ++k) add(yi, k, g);
    }
    // Contact between segments of different yarns: a cubic penalty on how far their
    // centerlines come inside (1 + margin)(w_a + w_b), at the closest points (whose
    // derivative with respect to the end points is the distance gradient shared by the
    // closest-point weights), measured in the pair's contact metric (contact_scale).
    // The grid's rows are the units; each lists its touching pairs, added in row order.
    // Two segments within contact have first nodes within the contact distance plus
    // both their lengths (as they are now: a segment may stretch past its rest length).
    double max_radius = 0;
    for (const PatchYarn& y : p.yarns) max_radius = std::max(max_radius, y.half_width);
    const double reach =
        2 * max_radius * (1 + params.contact_margin) + 2 * longest_segment(p);
    const ContactGrid grid(p, reach);
    std::vector<std::vector<Touch>> touches(std::size_t(grid.rows()));
    parallel_for(std::uint64_t(grid.rows()), [&](std::uint64_t row) {
        grid.visit_row(int(row), [&](const NodeRef& a, const NodeRef& b) {
            const PatchYarn &ya = p.yarns[std::size_t(a.yarn)],
                            &yb = p.yarns[std::size_t(b.yarn)];
            const V3 p0 = node(ya, a.index), p1 = node(ya, a.index + 1);
            V3 q0 = node(yb, b.index), q1 = node(yb, b.index + 1);
            const V3 shift = minimum_image(q0 - p0, p) - (q0 - p0);
            q0 += shift;
            q1 += shift;
            // Most pairs of neighbouring cells are farther apart than that (the metric
            // only lengthens distances).
            if ((q0 - p0).squaredNorm() > reach * reach) return;
            const V3 metric = contact_scale(ya, yb);
            const double reach_ab =
                (ya.half_width + yb.half_width) * (1 + params.contact_margin);
            auto touch = [&](double s, double t, double weight) {
                const V3 d =
                    metric.cwiseProduct((p0 + (p1 - p0) * s) - (q0 + (q1 - q0) * t));
                const double dist = d.norm(), delta = reach_ab - dist;
                if (delta <= 0 || dist <= 0) return;
                touches[row].push_back(
                    {a, b, s, t, delta, metric.cwiseProduct(d / dist), weight});
            };
            if (ya.warp != yb.warp) {
                auto [s, t] =
                    closest_parameters(metric.cwiseProduct(p0), metric.cwiseProduct(p1),
                                       metric.cwiseProduct(q0), metric.cwiseProduct(q1));
                touch(s, t, 1);
                return;
            }
            // Yarns side by side lie near parallel, where the closest points of two
            // segments jump from end to end as they tilt and the force with them. So
            // each segment's first node meets the other segment instead (a distance
            // smooth in every node), each at half weight.
            const V3 mp0 = metric.cwiseProduct(p0), mq0 = metric.cwiseProduct(q0);
            const V3 ma = metric.cwiseProduct(p1 - p0), mb = metric.cwiseProduct(q1 - q0);
            touch(0, std::clamp((mp0 - mq0).dot(mb) / mb.squaredNorm(), 0.0, 1.0), 0.5);
            touch(std::clamp((mq0 - mp0).dot(ma) / ma.squaredNorm(), 0.0, 1.0), 0, 0.5);
        });
    });
    // The list is allocated to its size and each row released once added: an initial
    // layout's hundreds of thousands of touching pairs are then held about twice over
    // at most, not in rows, a list grown by doubling and the solver's previous list.
    if (listed) {
        std::size_t total = 0;
        for (const std::vector<Touch>& row : touches) total += row.size();
        *listed = {};
        listed->reserve(total);
    }
    for (std::vector<Touch>& row : touches) {
        for (const Touch& c : row) {
            energy += c.weight * params.contact * c.delta * c.delta * c.delta / 3;
            const V3 g = c.normal * (-c.weight * params.contact * c.delta * c.delta);
            add(c.a.yarn, c.a.index, g * (1 - c.s));
            add(c.a.yarn, c.a.index + 1, g * c.s);
            add(c.b.yarn, c.b.index, -g * (1 - c.t));
            add(c.b.yarn, c.b.index + 1, -g * c.t);
            if (listed) listed->push_back(c);
        }
        std::vector<Touch>().swap(row);
    }
    return energy;
}

Eigen::VectorXd detail::patch_vector(const Patch& p) {
    const std::vector<std::size_t> off = offsets(p);
    Eigen::VectorXd x(static_cast<Eigen::Index>(off.back()));
    for (std::size_t y = 0; y < p.yarns.size(); ++y)
        for (std::size_t k = 0; k < p.yarns[y].points.size(); ++k)
            x.segment<3>(long(off[y] + 3 * k)) = p.yarns[y].points[k];
    return x;
}

void detail::set_patch_vector(const Eigen::VectorXd& x, Patch& p) {
    long i = 0;
    for (PatchYarn& y : p.yarns)
        for (V3& q : y.points) {
            q = x.segment<3>(i);
            i += 3;
        }
}

bool detail::should_stop(RelaxReport& report, const Eigen::VectorXd& g,
                         const RelaxParams& params, const std::atomic<bool>* stop) {
    report.residual = g.lpNorm<Eigen::Infinity>();
    report.converged = report.residual <= params.tolerance * params.stretch;
    return report.converged || (stop && stop->load(std::memory_order_relaxed));
}

void detail::finish(RelaxReport& report, const Eigen::VectorXd& x, double energy,
                    const Eigen::VectorXd& g, const RelaxParams& params, Patch& patch) {
    report.energy = energy;
    report.residual = g.lpNorm<Eigen::Infinity>();
    report.converged = report.residual <= params.tolerance * params.stretch;
    set_patch_vector(x, patch);
}

namespace {

RelaxReport relax_lbfgs(Patch& p, const std::vector<std::vector<double>>& rest,
                        const RelaxParams& params, const std::atomic<bool>* stop,
                        const std::function<void(const RelaxStep&)>& progress) {
    const std::size_t n = offsets(p).back();
    Patch trial = p;
    std::vector<double> gbuf;
    auto evaluate = [&](const Eigen::VectorXd& x, Eigen::VectorXd& g) {
        detail::set_patch_vector(x, trial);
        double e = patch_energy(trial, rest, params, &gbuf);
        g = Eigen::Map<Eigen::VectorXd>(gbuf.data(), long(n));
        return e;
    };

    RelaxReport report;
    Eigen::VectorXd x = detail::patch_vector(p), g, x_new, g_new;
    double e = evaluate(x, g);
    report.initial_energy = e;
    std::deque<std::pair<Eigen::VectorXd, Eigen::VectorXd>> memory;  // (s, y)
    for (int it = 0; it < params.max_iterations; ++it) {
        if (detail::should_stop(report, g, params, stop)) break;
        // Two-loop recursion: d = -H g.
        Eigen::VectorXd q = g;
        std::vector<double> alpha(memory.size());
        for (std::size_t i = memory.size(); i-- > 0;) {
            const auto& [s, y] = memory[i];
            alpha[i] = s.dot(q) / y.dot(s);
            q -= alpha[i] * y;
        }
        if (!memory.empty()) {
            const auto& [s, y] = memory.back();
            q *= s.dot(y) / y.dot(y);
        } else {
            q *= 1e-3 / std::max(report.residual, 1e-12);  // a small first step
        }
        for (std::size_t i = 0; i < memory.size(); ++i) {
            const auto& [s, y] = memory[i];
            double beta = y.dot(q) / y.dot(s);
            q += s * (alpha[i] - beta);
        }
        Eigen::VectorXd d = -q;
        double slope = g.dot(d);
        if (!(slope < 0)) {  // not a descent direction: restart from steepest descent
            memory.clear();
            d = -g * (1e-3 / std::max(report.residual, 1e-12));
            slope = g.dot(d);
        }
        // Strong Wolfe line search (Nocedal & Wright, Algorithms 3.5-3.6): sufficient
        // decrease, and a slope flattened to c2 of the initial one, so that every (s, y)
        // pair is a good curvature sample. Bracketing by doubling, zoom by bisection.
        const double c1 = 1e-4, c2 = 0.9;
        struct Point {
            double step, energy, slope;
            Eigen::VectorXd x, g;
        };
        auto probe = [&](double step) {
            Point pt{step, 0, 0, x + step * d, {}};
            pt.energy = evaluate(pt.x, pt.g);
            pt.slope = pt.g.dot(d);
            return pt;
        };
        auto armijo = [&](const Point& pt) {
            return std::isfinite(pt.energy) && pt.energy <= e + c1 * pt.step * slope;
        };
        auto curvature = [&](const Point& pt) {
            return std::abs(pt.slope) <= -c2 * slope;
        };
        Point lo{0, e, slope, x, g};
        std::optional<Point> found;
        auto zoom = [&](Point low, Point high) {
            for (int j = 0; j < 30; ++j) {
                Point mid = probe(0.5 * (low.step + high.step));
                if (!armijo(mid) || mid.energy >= low.energy) {
                    high = std::move(mid);
                } else {
                    if (curvature(mid)) return mid;
                    if (mid.slope * (high.step - low.step) >= 0) high = low;
                    low = std::move(mid);
                }
            }
            return low;  // sufficient decrease at least, if low moved
        };
        Point prev = lo;
        double step = 1;
        for (int tries = 0; tries < 30 && !found; ++tries, step *= 2) {
            Point pt = probe(step);
            if (!armijo(pt) || (tries > 0 && pt.energy >= prev.energy))
                found = zoom(prev, std::move(pt));
            else if (curvature(pt))
                found = std::move(pt);
            else if (pt.slope >= 0)
                found = zoom(std::move(pt), prev);
            else
                prev = std::move(pt);
        }
        bool accepted = found && found->step > 0 && found->energy < e;
        if (accepted) {
            Eigen::VectorXd s_vec = found->x - x, y_vec = found->g - g;
            if (s_vec.dot(y_vec) > 1e-16 * s_vec.squaredNorm()) {
                memory.emplace_back(std::move(s_vec), std::move(y_vec));
                if (int(memory.size()) > params.history) memory.pop_front();
            }
            x = std::move(found->x);
            g = std::move(found->g);
            e = found->energy;
        }
        report.iterations = it + 1;
        if (!accepted) {
            if (memory.empty()) break;  // no progress even along the gradient: done
            memory.clear();
            continue;
        }
        report.energies.push_back(e);
        if (progress) progress({it + 1, e, g.lpNorm<Eigen::Infinity>()});
    }
    detail::finish(report, x, e, g, params, p);
    return report;
}

}  // namespace

RelaxReport relax(Patch& p, const RelaxParams& params, const std::atomic<bool>* stop,
                  const std::function<void(const RelaxStep&)>& progress) {
    return relax(p, segment_lengths(p), params, stop, progress);
}

RelaxReport relax(Patch& p, const std::vector<std::vector<double>>& rest,
                  const RelaxParams& params, const std::atomic<bool>* stop,
                  const std::function<void(const RelaxStep&)>& progress) {
    params.validate();
    bool matches = rest.size() == p.yarns.size();
    for (std::size_t y = 0; matches && y < rest.size(); ++y) {
        matches = rest[y].size() == p.yarns[y].points.size();
        for (const double l : rest[y]) matches = matches && std::isfinite(l) && l > 0;
    }
    require(matches, "rest lengths must be positive, one per segment of every yarn",
            "relax");
    return params.solver == RelaxParams::Solver::GaussNewton
               ? detail::relax_gauss_newton(p, rest, params, stop, progress)
               : relax_lbfgs(p, rest, params, stop, progress);
}

namespace {

/// min_clearance over the pairs of segments whose first nodes lie within \p c (w_a +
/// w_b) plus both segments' lengths: exact wherever it is below \p c.
double clearance_below(const Patch& p, double c) {
    double max_sum = 0;
    for (const PatchYarn& y : p.yarns) max_sum = std::max(max_sum, 2 * y.half_width);
    const ContactGrid grid(p, c * max_sum + 2 * longest_segment(p));
    std::vector<double> best(std::size_t(grid.rows()),
                             std::numeric_limits<double>::infinity());
    parallel_for(std::uint64_t(grid.rows()), [&](std::uint64_t row) {
        grid.visit_row(int(row), [&](const NodeRef& a, const NodeRef& b) {
            const PatchYarn &ya = p.yarns[std::size_t(a.yarn)],
                            &yb = p.yarns[std::size_t(b.yarn)];
            const double sum = ya.half_width + yb.half_width;
            const V3 p0 = node(ya, a.index), p1 = node(ya, a.index + 1);
            const V3 q0 = node(yb, b.index), q1 = node(yb, b.index + 1);
            // b's segment moved to its image nearest a's.
            const V3 shift = minimum_image(q0 - p0, p) - (q0 - p0);
            if ((p0 - q0 - shift).norm() > c * sum + (p1 - p0).norm() + (q1 - q0).norm())
                return;
            const V3 metric = contact_scale(ya, yb);
            best[row] =
                std::min(best[row], segment_distance(metric.cwiseProduct(p0),
                                                     metric.cwiseProduct(p1),
                                                     metric.cwiseProduct(q0 + shift),
                                                     metric.cwiseProduct(q1 + shift))
                                        / sum);
        });
    });
    return *std::min_element(best.begin(), best.end());
}

}  // namespace

double min_clearance(const Patch& p) {
    if (p.yarns.size() < 2) return std::numeric_limits<double>::infinity();
    // A relaxed patch's yarns touch: the pairs near contact decide, and only when none
    // comes within 1.5 the farther ones are searched (up to 4, as far as it looks).
    const double near = clearance_below(p, 1.5);
    return near < 1.5 ? near : clearance_below(p, 4);
}

}  // namespace loom::yarn
