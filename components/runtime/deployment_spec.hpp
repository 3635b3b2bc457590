// What a deployment file says, before anything is created: plain data with the source line of each item.
#pragma once
#include <set>
#include <string>
#include <vector>

#include "runtime/activity.hpp"
#include "runtime/conn_policy.hpp"

namespace safedoor {

struct SourceLocation {
  std::string file;
  int line = 0;
  std::string element;  // the opening tag, e.g. <simple name="Period" type="double">
};

// A problem found in a deployment: "file:line: <element>: message".
struct Problem {
  SourceLocation where;
  std::string message;
  std::string text() const;
};

struct PropertySetting {
  std::string name;
  std::string xml_type;             // the simple's type, or "array" for a struct/sequence of simples
  std::string text;                 // simple value
  std::vector<std::string> items;   // array values
  bool is_array = false;
  SourceLocation where;
};

struct PortSetting {
  std::string port;
  std::string connection;
  SourceLocation where;
};

struct ComponentSpec {
  std::string name;
  std::string type;
  SourceLocation where;
  bool has_activity = false;
  ActivitySpec activity;
  SourceLocation activity_where;
  std::vector<PropertySetting> properties;
  std::vector<PortSetting> ports;
  bool auto_conf = false;
  bool auto_start = false;
};

// An Orocos package named by <simple name="Import">: every component is built in, so the deployer only
// checks that the module is one of those it stands for (deployment.cpp).
struct ImportSpec {
  std::string module;
  SourceLocation where;
};

struct ConnPolicySpec {
  std::string name;  // the connection it applies to
  ConnPolicy policy;
  SourceLocation where;
};

struct DeploymentSpec {
  std::vector<ComponentSpec> components;
  std::vector<ConnPolicySpec> policies;
  std::vector<ImportSpec> imports;
};

// The cpf value types of an integer, a boolean and a real number: RTT 1's names (short, long, boolean, ...)
// and RTT 2's (int, uint, bool, ...). The unsigned ones take no negative value.
extern const std::set<std::string> kCpfIntTypes, kCpfUnsignedTypes, kCpfBoolTypes, kCpfRealTypes;

// Reads a cpf deployment file and its includes. Every problem found is appended to `problems`;
// reading goes on after a problem so that all of them are reported at once.
DeploymentSpec read_deployment_file(const std::string& path, std::vector<Problem>& problems);

}  // namespace safedoor
