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

  // A module of types registered only when a deployment Imports it (test equipment, say);
  // `types` names what `register_types` adds. Offering a module twice keeps the first.
  void offer_module(const std::string& name, std::vector<std::string> types, std::function<void()> register_types);
  // Registers an offered module's types (the first time); false for a module not offered.
  bool import_module(const std::string& name);
  // The offered module that holds `type` ("" for none), and every offered module's name.
  std::string module_of(const std::string& type) const;
  std::vector<std::string> modules() const;
  const std::vector<std::string>& module_types(const std::string& name) const;  // empty for an unknown module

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
  struct Module {
    std::vector<std::string> types;
    std::function<void()> register_types;
    bool imported = false;
  };
  std::map<std::string, Entry> types_;
  std::map<std::string, Module> modules_;
};

// Text of `safedoor-deploy --list`: every registered type with its properties, ports and operations.
std::string describe_component_types();

}  // namespace safedoor
