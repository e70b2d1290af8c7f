#pragma once
/// Shape matching (Müller, Heidelberger, Teschner & Gross 2005, "Meshless
/// deformations based on shape matching"), the soft_body model shape_matching,
/// as a projection of pbd and xpbd, after the bending hinges of every iteration.
///
/// Per cluster with rest offsets r_i = x_i^0 - c^0 (c^0 the mass-weighted rest
/// centre) and current positions p_i of masses m_i:
///   c = sum m_i p_i / sum m_i,   A = sum m_i (p_i - c) r_i^T,
///   R = the rotation of A's polar decomposition (from its SVD A = U S V^T:
///       R = U diag(1, 1, det(U V^T)) V^T, so that a reflection never results),
///   g_i = c + R r_i,   p_i += alpha (g_i - p_i).
/// The goals are the best rigid image of the rest shape (least squares, mass
/// weighted), so alpha = 1 restores the rest shape exactly up to a rigid motion.
/// sum m_i (g_i - p_i) = M c + R sum m_i r_i - M c = 0 (sum m_i r_i = 0), so the
/// projection keeps the cluster's centre of mass and thus, with the velocity
/// update of pbd, its linear momentum; it also keeps the angular momentum about
/// c (sum m_i (p_i - c) x (g_i - c) = 0 at the optimal R). alpha is Müller's
/// stiffness per projection: applied in each of n iterations the shape error
/// shrinks by (1 - alpha)^n per substep (pbd and xpbd alike: there is no
/// compliance form). Fixed particles (inverse mass 0) take part in the fit but
/// do not move (then the momentum is not kept: the pins hold the body).
#include <vector>

#include "physim/model/model.hpp"

namespace physim::pbd {

class ShapeMatchingProjector {
 public:
  explicit ShapeMatchingProjector(const Model& model);
  bool active() const { return clusters_.size() > 0; }
  /// Moves every cluster's particles towards their goals once. p: 3 x N positions.
  void project(double* p) const;

 private:
  ShapeMatchingSet clusters_;
  std::vector<double> mass_, inv_mass_;  ///< per particle
};

}  // namespace physim::pbd
