#pragma once
/// Scalar constraint rows: the common currency of the constraint kinds and the
/// solver. A row i has C_i(q), its gradient over the position coordinates (at
/// most two nonzero 3-blocks, for particles a_i and b_i), C'_i = J_i q' and the
/// term (J' q')_i of C''_i = J_i q'' + (J' q')_i.
#include <vector>

#include "physim/core/types.hpp"
#include "physim/state/state.hpp"

namespace physim::constraints {

/// Which particles each row touches; fixed for a Model.
struct RowTopology {
  std::vector<int> a;       ///< first particle of each row
  std::vector<int> b;       ///< second particle, or -1
  std::vector<int> source;  ///< the scene constraint the row belongs to
  Index size() const { return static_cast<Index>(a.size()); }
  void add(int first, int second, int scene_index) {
    a.push_back(first);
    b.push_back(second);
    source.push_back(scene_index);
  }
};

/// The rows' values at one state, sized once.
struct RowValues {
  Matrix3Xd ja;        ///< dC_i/dx_a [1], 3 x m
  Matrix3Xd jb;        ///< dC_i/dx_b [1], 3 x m (zero when b = -1)
  VectorXd c;          ///< C [m]
  VectorXd c_dot;      ///< C' = J q' [m/s]
  VectorXd jdot_qdot;  ///< J' q' [m/s^2]

  void resize(Index rows) {
    ja.setZero(3, rows);
    jb.setZero(3, rows);
    c.setZero(rows);
    c_dot.setZero(rows);
    jdot_qdot.setZero(rows);
  }
};

/// The state seen by the kinds: positions [m] and velocities [m/s], 3 x N.
struct KinematicView {
  ConstPoints x;
  ConstPoints v;
};

}  // namespace physim::constraints
