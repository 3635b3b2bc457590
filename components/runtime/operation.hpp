// A named call a component offers (for example `reset`). Callable from C++ and Python; when the
// component runs on a thread of its own the call is executed in that thread between two cycles.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "runtime/value.hpp"

namespace safedoor {

struct OperationArg {
  std::string name;
  std::string description;
};

class Operation {
 public:
  using Function = std::function<Value(const std::vector<Value>&)>;

  Operation(std::string name, Function fn, std::string description, std::vector<OperationArg> args)
      : name_(std::move(name)), fn_(std::move(fn)), description_(std::move(description)), args_(std::move(args)) {}

  const std::string& name() const { return name_; }
  const std::string& description() const { return description_; }
  const std::vector<OperationArg>& args() const { return args_; }
  // Runs in the calling thread. Throws std::invalid_argument on a wrong argument count.
  Value invoke(const std::vector<Value>& args) const;

 private:
  std::string name_;
  Function fn_;
  std::string description_;
  std::vector<OperationArg> args_;
};

}  // namespace safedoor
