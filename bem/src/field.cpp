// Field points: the potentials at points in the fluid from a solved frequency.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <optional>
#include <string>

#include "breach/bem/solver.h"
#include "breach/core/error.h"
#include "breach/core/units.h"
#include "mirror.h"
#include "solver_internal.h"

namespace breach::bem {

using core::Vec3;

void BemSolver::CheckFieldPoints(const std::vector<Vec3>& points) const {
  for (std::size_t pi = 0; pi < points.size(); ++pi) {
    const Vec3& x = points[pi];
    if (!(x.z() <= 1e-9))
      throw core::InputError("bem: field point " + std::to_string(pi) + " lies above the free surface z = 0");
    if (finite_depth() && x.z() < -options_.depth_m)
      throw core::InputError("bem: field point " + std::to_string(pi) + " lies below the sea bed");
    // Inside the body, the body and its free-surface image (a closed surface) subtend a solid
    // angle of 4 pi; in the fluid 0 (2 pi on the surface itself).
    double solid = 0.0;
    for (std::size_t k = 0; k < num_body_; ++k)  // thin walls enclose nothing
      solid += SourceIntegral(panels_[k], x, options_.far_ratio).omega +
               SourceIntegral(images_[k], x, options_.far_ratio).omega;
    if (std::abs(solid) > core::kPi)
      throw core::InputError("bem: field point " + std::to_string(pi) + " (" + std::to_string(x.x()) + ", " +
                             std::to_string(x.y()) + ", " + std::to_string(x.z()) +
                             ") m lies inside the body or on its surface (solid angle " +
                             std::to_string(solid / core::kPi) + " pi)");
  }
}

BemSolver::FieldPotentials BemSolver::Field(const FrequencyResult& result, const std::vector<Vec3>& points) const {
  const auto n = static_cast<Eigen::Index>(panels_.size());
  const auto nh = static_cast<Eigen::Index>(options_.headings_rad.size());
  const auto nl = static_cast<Eigen::Index>(lid_.size());
  if (result.potentials.rows() != n + nl || result.potentials.cols() != 6 + nh)
    throw core::InputError("bem: field points need a result solved with keep_potentials on the same mesh");
  const double omega = result.omega_rad_s, g = options_.gravity_m_s2, k0 = result.wavenumber_per_m;
  const double nu = omega * omega / g;
  Eigen::MatrixXcd vn;
  const WaveCondition wc{omega, nu, k0};  // the result's wavenumber, not solved again
  BoundaryData(wc, vn, nullptr, nullptr);
  const auto np = static_cast<Eigen::Index>(points.size());
  FieldPotentials out;
  out.incident.resize(np, nh);
  Eigen::MatrixXcd total(np, 6 + nh);
  CheckFieldPoints(points);
  const std::unique_ptr<FiniteDepthGreen> table = MakeTable(wc, points);
  const WaveTerm wave{nu, table.get(), {}, {}, false};
#pragma omp parallel for schedule(dynamic, 4)
  for (Eigen::Index pi = 0; pi < np; ++pi) {
    const Vec3& x = points[static_cast<std::size_t>(pi)];
    Eigen::RowVectorXcd acc = Eigen::RowVectorXcd::Zero(6 + nh);
    for (Eigen::Index kc = 0; kc < n; ++kc) {
      Complex dip, src;
      Influence(x, static_cast<std::size_t>(kc), wave, dip, src);
      acc += dip * result.potentials.row(kc);
      if (static_cast<std::size_t>(kc) < num_body_) acc -= src * vn.row(kc);  // a thin wall's sources cancel
    }
    for (Eigen::Index l = 0; l < nl; ++l)
      acc -= LidInfluence(x, static_cast<std::size_t>(l), wave, false) * result.potentials.row(n + l);
    total.row(pi) = acc / (4.0 * core::kPi);
    for (Eigen::Index h = 0; h < nh; ++h) {
      Complex phi;
      Eigen::Vector3cd grad;
      detail::Incident(omega, k0, g, options_.depth_m, options_.headings_rad[static_cast<std::size_t>(h)], x, phi,
                       grad);
      out.incident(pi, h) = phi;
    }
  }
  out.radiation = total.leftCols(6);
  out.scattered = total.rightCols(nh);
  return out;
}

}  // namespace breach::bem
