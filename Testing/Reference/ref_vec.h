// A small double-precision 3-vector for the reference renderer (independent of glm's
// float types used by the main renderer).
#pragma once

#include <cmath>

namespace vfref
{

struct Vec3
{
  double x = 0.0, y = 0.0, z = 0.0;
};

inline Vec3 operator+(const Vec3& a, const Vec3& b)
{
  return { a.x + b.x, a.y + b.y, a.z + b.z };
}
inline Vec3 operator-(const Vec3& a, const Vec3& b)
{
  return { a.x - b.x, a.y - b.y, a.z - b.z };
}
inline Vec3 operator-(const Vec3& a)
{
  return { -a.x, -a.y, -a.z };
}
inline Vec3 operator*(double s, const Vec3& a)
{
  return { s * a.x, s * a.y, s * a.z };
}
inline double dot(const Vec3& a, const Vec3& b)
{
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
inline Vec3 cross(const Vec3& a, const Vec3& b)
{
  return { a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x };
}
inline double norm(const Vec3& a)
{
  return std::sqrt(dot(a, a));
}
inline Vec3 normalize(const Vec3& a)
{
  return (1.0 / norm(a)) * a;
}

} // namespace vfref
