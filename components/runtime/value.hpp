// The host-side value of a property or an operation argument: what XML, the command line and Python set.
#pragma once
#include <Eigen/Dense>
#include <cstdint>
#include <string>
#include <variant>

namespace safedoor {

using Value = std::variant<std::monostate, bool, int64_t, double, std::string, Eigen::MatrixXd>;

std::string value_kind(const Value& v);     // "none", "bool", "int", "double", "string", "matrix"
std::string value_to_text(const Value& v);  // matrices as space-separated values, row-major

}  // namespace safedoor
