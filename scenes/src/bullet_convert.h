// Conversions between Bullet and Eigen at the scenes boundary (private header).
#pragma once

#include <LinearMath/btTransform.h>

#include "fitbench/common/types.h"

namespace fitbench::scenes {

inline btVector3 toBt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
inline Eigen::Vector3d fromBt(const btVector3& v) { return {v.x(), v.y(), v.z()}; }
inline btQuaternion toBtQuat(const Eigen::Quaterniond& q) { return btQuaternion(q.x(), q.y(), q.z(), q.w()); }
inline Eigen::Matrix3d fromBt(const btMatrix3x3& m) {
  Eigen::Matrix3d r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = m[i][j];
  return r;
}
inline btTransform toBt(const Eigen::Isometry3d& X) {
  btMatrix3x3 m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m[i][j] = X.linear()(i, j);
  return btTransform(m, toBt(Eigen::Vector3d(X.translation())));
}
inline Eigen::Isometry3d fromBt(const btTransform& t) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = fromBt(t.getBasis());
  X.translation() = fromBt(t.getOrigin());
  return X;
}

}  // namespace fitbench::scenes
