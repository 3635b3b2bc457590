// Readable type names for port type checks and error messages.
#pragma once
#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <string>
#include <typeinfo>

namespace safedoor {

template <typename T>
struct TypeName {
  static std::string get() { return typeid(T).name(); }
};
#define SAFEDOOR_TYPE_NAME(T, text) \
  template <>                       \
  struct TypeName<T> {              \
    static std::string get() { return text; } \
  };
SAFEDOOR_TYPE_NAME(bool, "bool")
SAFEDOOR_TYPE_NAME(int, "int")
SAFEDOOR_TYPE_NAME(int64_t, "int64")
SAFEDOOR_TYPE_NAME(uint32_t, "uint32")
SAFEDOOR_TYPE_NAME(double, "double")
SAFEDOOR_TYPE_NAME(Eigen::Isometry3d, "Frame")
#undef SAFEDOOR_TYPE_NAME

template <int R, int C>
struct TypeName<Eigen::Matrix<double, R, C>> {
  static std::string get() {
    return C == 1 ? "Vector" + std::to_string(R) : "Matrix" + std::to_string(R) + "x" + std::to_string(C);
  }
};

template <std::size_t N>
struct TypeName<std::array<double, N>> {
  static std::string get() { return "array<double," + std::to_string(N) + ">"; }
};

}  // namespace safedoor
