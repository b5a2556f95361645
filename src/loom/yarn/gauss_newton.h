#pragma once

// The yarn relaxation's second-order solver (relax.h's RelaxParams::Solver::GaussNewton);
// not part of the library's interface.

#include <Eigen/Core>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <atomic>
#include <functional>
#include <memory>
#include <vector>

#include <loom/yarn/patch.h>
#include <loom/yarn/relax.h>
#include <loom/yarn/relax_terms.h>

namespace loom::yarn::detail {

/// \brief The Gauss-Newton Hessian of patch_energy() at one configuration, as a product
/// with vectors (it is never assembled whole): stretching's exact Hessian with its
/// compressive part dropped, bending's small-angle one, the mid-plane spring's, and each
/// contact's 2 k delta times the outer product of its distance gradient. Its
/// preconditioner is its block of each yarn's own nodes, factored exactly (sparse LDL^T),
/// the coupling between yarns left to the conjugate gradients.
class GaussNewtonHessian {
public:
    /// At \p patch, whose touching pairs are \p touches (kept by reference), plus
    /// \p damping times its diagonal; with \p exact, each contact's exact Hessian
    /// (contact_hessian) in place of its Gauss-Newton term (the preconditioner keeps
    /// that: definite).
    GaussNewtonHessian(const Patch& patch, const std::vector<std::vector<double>>& rest,
                       const RelaxParams& params, const std::vector<Touch>& touches,
                       double damping = 0, bool exact = false);

    /// out = H v.
    void apply(const Eigen::VectorXd& v, Eigen::VectorXd& out) const;

    /// z = M^-1 r, M the block diagonal of H by yarn.
    void precondition(const Eigen::VectorXd& r, Eigen::VectorXd& z) const;

private:
    struct Yarn {
        std::vector<Eigen::Matrix3d> stretch;  ///< per segment k -> k + 1: d^2 E / d e^2
        /// per node k: c P, with the energy ~ c |P (x_{k-1} - 2 x_k + x_{k+1})|^2 / 2
        std::vector<Eigen::Matrix3d> bend;
        double plane = 0;  ///< 2 k_p / n, every z-z entry of the mid-plane spring
        int lane_axis =
            -1;  ///< the lane spring's axis (its entries are those too), or -1
        /// The yarn's side of its contacts, until factored: per node, and coupling a node
        /// with the next.
        std::vector<Eigen::Matrix3d> contact, contact_next;
        std::unique_ptr<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>> factor;
        Eigen::VectorXd diagonal;  ///< of the yarn's block, damped
    };

    long index(const NodeRef& node, int step) const;
    void rod_blocks(const PatchYarn& yarn, const std::vector<double>& rest,
                    Yarn& out) const;
    void factor(Yarn& yarn) const;

    /// The exact Hessian of one touching pair's energy w k delta^3 / 3 with respect to
    /// its four nodes: 2 w k delta grad D grad D^T - w k delta^2 Hess D, D the contact
    /// distance, whose closest points move with the nodes; indefinite where the yarns can
    /// slide or roll past each other.
    Eigen::Matrix<double, 12, 12> contact_hessian(const Patch& patch,
                                                  const Touch& c) const;

    const RelaxParams& m_params;
    std::vector<Eigen::Matrix<double, 12, 12>> m_blocks;  ///< per touch, if exact
    std::vector<std::size_t> m_off;
    const std::vector<Touch>& m_touches;
    std::vector<Yarn> m_yarns;
    double m_damping;
    Eigen::VectorXd m_diagonal;  ///< damping times the diagonal
};

/// \brief Minimises patch_energy() from \p patch by Gauss-Newton steps: each solves
/// (H + mu D) d = -g by conjugate gradients preconditioned yarn by yarn (H the
/// GaussNewtonHessian, D its diagonal, mu a damping raised where a step must be cut and
/// lowered where it is taken whole; the conjugate gradients stop at a direction of
/// negative curvature), shortens d so that no node moves farther than the thinnest
/// yarn's half-width, and backtracks along it until the energy decreases enough
/// (Armijo). Once five whole steps in a row have lowered the energy by over 1.5 times
/// what the model predicted (it is too stiff: the contacts' dropped curvature) and the
/// largest force is below 0.1 k_s, the contacts' exact Hessian is used: the terminal
/// convergence of Newton's method. Same contract as relax().
RelaxReport relax_gauss_newton(Patch& patch, const std::vector<std::vector<double>>& rest,
                               const RelaxParams& params, const std::atomic<bool>* stop,
                               const std::function<void(const RelaxStep&)>& progress);

}  // namespace loom::yarn::detail
