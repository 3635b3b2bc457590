// Component types register here by name; the deployer creates instances from it.
#pragma once
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "runtime/component.hpp"

namespace safedoor {

class ComponentFactory {
 public:
  using Maker = std::function<std::unique_ptr<Component>(const std::string& instance_name)>;

  static ComponentFactory& instance();

  // Registers `type`; registering the same name twice replaces nothing and returns false.
  bool add(const std::string& type, const std::string& description, Maker make);
  template <typename T>
  bool add(const std::string& type, const std::string& description) {
    return add(type, description, [](const std::string& n) { return std::make_unique<T>(n); });
  }

  bool has(const std::string& type) const { return types_.count(type) != 0; }
  std::vector<std::string> types() const;
  const std::string& description(const std::string& type) const;
  // Throws std::invalid_argument for an unknown type.
  std::unique_ptr<Component> create(const std::string& type, const std::string& instance_name) const;

 private:
  struct Entry {
    std::string description;
    Maker make;
  };
  std::map<std::string, Entry> types_;
};

// Text of `safedoor-deploy --list`: every registered type with its properties, ports and operations.
std::string describe_component_types();

}  // namespace safedoor
