// A record: a plain struct whose fields are listed once, in an X-macro. The list gives the host codec
// (the flat vector of doubles a port sample travels in, fields in list order, each vector or matrix
// row-major) and the fields' names, shapes, kinds, units and docs, so that Python reads and writes the
// record by name. Two forms (docs/runtime.md, "Records"):
//
//   #define SAFEDOOR_LINK_STATS_FIELDS(X) X(double, latency, "s", "mean answer delay") ...
//   struct LinkStats { SAFEDOOR_RECORD_MEMBERS(SAFEDOOR_LINK_STATS_FIELDS) };        // the struct
//   SAFEDOOR_TYPED_RECORD(fri::LinkStats, LinkStats, SAFEDOOR_LINK_STATS_FIELDS)    // namespace safedoor
//
//   SAFEDOOR_RECORD(control::CartesianCommand, CartesianCommand, LIST)  // LIST of names: X(velocity) ...
//
// A field is a number, a bool, an enum (named by EnumLabels<E>), a fixed Eigen vector or matrix, an
// Isometry3d (as its 4x4 matrix), or a record, whose fields are flattened in place under their own names.
// RecordCheck<T> may refuse a sample the host writes.
#pragma once
#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <string>
#include <type_traits>
#include <vector>

#include "runtime/host_value.hpp"
#include "runtime/result.hpp"
#include "runtime/type_name.hpp"

namespace safedoor {

// The names of an enum's values 0, 1, ..., for the host (FriQuality: UNACCEPTABLE, BAD, OK, PERFECT).
template <typename E>
struct EnumLabels {
  static std::vector<std::string> get() { return {}; }
};

template <typename T>
struct RecordFields {
  static constexpr bool defined = false;
};

// What a host-written sample must satisfy beyond its shape (for example a command's gains >= 0).
template <typename T>
struct RecordCheck {
  static Result check(const T&) { return Result::success(); }
};

namespace detail {

template <typename F>
struct FieldCodec {
  static constexpr bool supported = std::is_arithmetic_v<F> || std::is_enum_v<F>;
  static constexpr int rows = 1, cols = 1;
  static std::string kind() {
    if constexpr (std::is_same_v<F, bool>) return "bool";
    else if constexpr (std::is_enum_v<F>) return "enum";
    else if constexpr (std::is_integral_v<F>) return "int";
    else return "double";
  }
  static std::vector<std::string> labels() {
    if constexpr (std::is_enum_v<F>) return EnumLabels<F>::get();
    else return {};
  }
  static void put(const F& v, double* out) {
    if constexpr (std::is_enum_v<F>) *out = static_cast<double>(static_cast<std::underlying_type_t<F>>(v));
    else *out = static_cast<double>(v);
  }
  static void get(const double* in, F& v) {
    if constexpr (std::is_same_v<F, bool>) v = *in != 0.0;
    else if constexpr (std::is_enum_v<F>) v = static_cast<F>(static_cast<std::underlying_type_t<F>>(*in));
    else v = static_cast<F>(*in);
  }
};

template <int R, int C, int O, int MR, int MC>
struct FieldCodec<Eigen::Matrix<double, R, C, O, MR, MC>> {
  using M = Eigen::Matrix<double, R, C, O, MR, MC>;
  static constexpr bool supported = R > 0 && C > 0;
  static constexpr int rows = R, cols = C;
  static std::string kind() { return "double"; }
  static std::vector<std::string> labels() { return {}; }
  static void put(const M& v, double* out) {
    for (int r = 0; r < R; ++r)
      for (int c = 0; c < C; ++c) out[r * C + c] = v(r, c);
  }
  static void get(const double* in, M& v) {
    for (int r = 0; r < R; ++r)
      for (int c = 0; c < C; ++c) v(r, c) = in[r * C + c];
  }
};

template <>
struct FieldCodec<Eigen::Isometry3d> {
  static constexpr bool supported = true;
  static constexpr int rows = 4, cols = 4;
  static std::string kind() { return "double"; }
  static std::vector<std::string> labels() { return {}; }
  static void put(const Eigen::Isometry3d& v, double* out) { FieldCodec<Eigen::Matrix4d>::put(v.matrix(), out); }
  static void get(const double* in, Eigen::Isometry3d& v) { FieldCodec<Eigen::Matrix4d>::get(in, v.matrix()); }
};

// Every leaf field of a record, nested records flattened in place: f(name, unit, doc, field).
template <typename Rec, typename F>
void each_leaf(Rec& r, F&& f) {
  RecordFields<std::remove_const_t<Rec>>::each(r, [&f](const char* name, const char* unit, const char* doc,
                                                       auto& field) {
    using Field = std::remove_const_t<std::remove_reference_t<decltype(field)>>;
    if constexpr (RecordFields<Field>::defined) each_leaf(field, f);
    else f(name, unit, doc, field);
  });
}

template <typename T>
int record_size() {
  int n = 0;
  T probe{};
  each_leaf(probe, [&n](const char*, const char*, const char*, auto& f) {
    using FC = FieldCodec<std::decay_t<decltype(f)>>;
    n += FC::rows * FC::cols;
  });
  return n;
}

}  // namespace detail

template <typename T>
inline constexpr bool is_record_v = RecordFields<T>::defined;

// One field of a record as the host sees it: rows x cols doubles from `offset` of the flat vector.
struct HostField {
  std::string name;
  int rows = 1, cols = 1;
  int offset = 0;
  std::string kind;                 // double, int, bool or enum
  std::vector<std::string> labels;  // an enum's value names, value 0 first
  std::string unit;                 // SI unit ("s", "N"), empty for a count, a flag or an enum
  std::string doc;                  // one line: what the field holds
};

template <typename T>
std::vector<HostField> record_fields() {
  std::vector<HostField> out;
  int offset = 0;
  T probe{};
  detail::each_leaf(probe, [&](const char* name, const char* unit, const char* doc, auto& f) {
    using FC = detail::FieldCodec<std::decay_t<decltype(f)>>;
    static_assert(FC::supported, "a record field must be a number, a bool, an enum, a fixed matrix, a frame or a record");
    out.push_back({name, FC::rows, FC::cols, offset, FC::kind(), FC::labels(), unit, doc});
    offset += FC::rows * FC::cols;
  });
  return out;
}

template <typename T>
struct HostCodec<T, std::enable_if_t<is_record_v<T>>> {
  static constexpr bool supported = true;
  static HostMatrix to_host(const T& v) {
    HostMatrix m(detail::record_size<T>(), 1);
    double* out = m.data();
    detail::each_leaf(v, [&out](const char*, const char*, const char*, const auto& f) {
      using FC = detail::FieldCodec<std::decay_t<decltype(f)>>;
      FC::put(f, out);
      out += FC::rows * FC::cols;
    });
    return m;
  }
  // Any shape with the record's number of elements; refused when RecordCheck<T> refuses (v unchanged).
  static Result from_host(const HostMatrix& m, T& v) {
    const int n = detail::record_size<T>();
    if (m.size() != n)
      return Result::failure("expected " + std::to_string(n) + " values (" + TypeName<T>::get() + "), got " +
                             std::to_string(m.size()));
    T candidate = v;
    const double* in = m.data();
    detail::each_leaf(candidate, [&in](const char*, const char*, const char*, auto& f) {
      using FC = detail::FieldCodec<std::decay_t<decltype(f)>>;
      FC::get(in, f);
      in += FC::rows * FC::cols;
    });
    Result r = RecordCheck<T>::check(candidate);
    if (r) v = candidate;
    return r;
  }
};

}  // namespace safedoor

// TYPE as the record NAME whose fields LIST(VISIT) visits, VISIT calling f(name, unit, doc, r.field).
#define SAFEDOOR_RECORD_OF(TYPE, NAME, LIST, VISIT)     \
  template <>                                           \
  struct RecordFields<TYPE> {                           \
    static constexpr bool defined = true;               \
    template <typename Rec, typename F>                 \
    static void each(Rec& r, F&& f) {                   \
      LIST(VISIT)                                       \
    }                                                   \
  };                                                    \
  template <>                                           \
  struct TypeName<TYPE> {                               \
    static std::string get() { return #NAME; }          \
  };

// A record whose list names its fields only, X(name) (the struct declared by hand beside it).
#define SAFEDOOR_RECORD_VISIT(field) f(#field, "", "", r.field);
#define SAFEDOOR_RECORD(TYPE, NAME, LIST) SAFEDOOR_RECORD_OF(TYPE, NAME, LIST, SAFEDOOR_RECORD_VISIT)

// A record declared once by its list X(type, name, unit, doc): the members (value-initialised, so
// zeros and the enums' first values) and the codec both come from it.
#define SAFEDOOR_RECORD_MEMBER(type, name, unit, doc) type name{};
#define SAFEDOOR_RECORD_MEMBERS(LIST) LIST(SAFEDOOR_RECORD_MEMBER)
#define SAFEDOOR_TYPED_RECORD_VISIT(type, name, unit, doc) f(#name, unit, doc, r.name);
#define SAFEDOOR_TYPED_RECORD(TYPE, NAME, LIST) SAFEDOOR_RECORD_OF(TYPE, NAME, LIST, SAFEDOOR_TYPED_RECORD_VISIT)
