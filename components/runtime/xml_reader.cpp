// The Orocos cpf reader: <properties> with components as <struct name="Instance" type="Type">,
// ConnPolicy structs named after their connection, <simple name="Include"> of other files, and RTT's
// <simple name="Import"> (kept for the deployer to check) and <simple name="Path"> (nothing to do: no
// module is loaded from disk). Value types and activity types are RTT 1's and RTT 2's names.
// A struct of an instance declared in a file this one includes (directly or through others), with the same
// type and nothing but Properties, amends it: its properties replace or add to the first declaration's. So a
// file that includes others can adjust them (door_sim.xml picks the in-process FRI link that way). A second
// struct of the same name in the same file, or in a file that does not include the first, is a duplicate.
#include <tinyxml2.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "runtime/deployment_spec.hpp"
#include "runtime/property.hpp"

namespace safedoor {

namespace fs = std::filesystem;
using tinyxml2::XMLElement;

const std::set<std::string> kCpfIntTypes = {"short", "ushort", "long", "ulong", "llong", "ullong", "octet",
                                             "int", "uint"};
const std::set<std::string> kCpfUnsignedTypes = {"ushort", "ulong", "ullong", "octet", "uint"};
const std::set<std::string> kCpfBoolTypes = {"boolean", "bool"};
const std::set<std::string> kCpfRealTypes = {"double", "float"};

std::string Problem::text() const {
  // Line 0: not a place in a file (a missing file, or a --set option).
  std::string out = where.file + (where.line > 0 ? ":" + std::to_string(where.line) : "") + ": ";
  if (!where.element.empty()) out += where.element + ": ";
  return out + message;
}

namespace {

std::set<std::string> united(std::set<std::string> a, const std::set<std::string>& b) {
  a.insert(b.begin(), b.end());
  return a;
}

// The activity types of RTT 1 and RTT 2 (and this project's EventDrivenActivity), as this runtime's kinds.
// RTT 1's NonPreemptibleActivity and SimulationActivity are periodic (the run mode picks the clock: simulated
// in lockstep); SequentialActivity runs when triggered, as an event-driven one does, though here in a thread
// of its own rather than the triggering one. "Activity" is periodic with a Period above 0 and event-driven
// without one, as RTT 2 has it (read_activity).
const std::map<std::string, ActivityKind> kActivityTypes = {
    {"PeriodicActivity", ActivityKind::Periodic},        {"NonPreemptibleActivity", ActivityKind::Periodic},
    {"SimulationActivity", ActivityKind::Periodic},      {"Activity", ActivityKind::EventDriven},
    {"NonPeriodicActivity", ActivityKind::EventDriven},  {"EventDrivenActivity", ActivityKind::EventDriven},
    {"FileDescriptorActivity", ActivityKind::EventDriven}, {"SequentialActivity", ActivityKind::EventDriven},
    {"SlaveActivity", ActivityKind::Slave}};

// RTT's transport ids (ConnPolicy.transport); 0 is the in-process one, the only one here.
const char* transport_name(int64_t id) {
  switch (id) {
    case 1: return " (CORBA)";
    case 2: return " (POSIX message queues)";
    case 3: return " (ROS)";
    default: return "";
  }
}

std::string attr(const XMLElement* e, const char* name) {
  const char* v = e->Attribute(name);
  return v ? v : "";
}

std::string tag_text(const XMLElement* e) {
  std::string out = std::string("<") + e->Name();
  for (const char* a : {"name", "type"}) {
    if (e->Attribute(a)) out += std::string(" ") + a + "=\"" + e->Attribute(a) + "\"";
  }
  return out + ">";
}

// The entries of a cpf bag, in order: its child elements but the <description>s.
const XMLElement* skip_descriptions(const XMLElement* f) {
  while (f && std::string(f->Name()) == "description") f = f->NextSiblingElement();
  return f;
}
const XMLElement* first_entry(const XMLElement* bag) { return skip_descriptions(bag->FirstChildElement()); }
const XMLElement* next_entry(const XMLElement* f) { return skip_descriptions(f->NextSiblingElement()); }

class Reader {
 public:
  Reader(DeploymentSpec& spec, std::vector<Problem>& problems) : spec_(spec), problems_(problems) {}

  void read_file(const std::string& path, const SourceLocation* included_from) {
    // error_code overloads: a path the filesystem refuses (too long, no permission) is a problem, not a throw.
    std::error_code ec;
    std::string canonical = fs::weakly_canonical(fs::path(path), ec).string();
    if (ec) canonical = path;
    if (std::find(open_.begin(), open_.end(), canonical) != open_.end()) {
      problem(*included_from, "include cycle: " + path + " includes itself, directly or through other files");
      return;
    }
    bool exists = fs::is_regular_file(path, ec);
    if (!exists) {
      std::string why = ec ? " (" + ec.message() + ")" : "";
      if (included_from) problem(*included_from, "include file not found: " + path + why);
      else problems_.push_back({{path, 0, ""}, "deployment file not found" + why});
      return;
    }
    tinyxml2::XMLDocument doc;
    if (doc.LoadFile(path.c_str()) != tinyxml2::XML_SUCCESS) {
      problems_.push_back({{path, doc.ErrorLineNum(), ""}, "XML is not well-formed: " + clean(doc)});
      return;
    }
    file_ = path;
    const XMLElement* root = doc.RootElement();
    if (!root || std::string(root->Name()) != "properties") {
      problem(root, "the root element must be <properties> (an Orocos cpf file)");
      return;
    }
    open_.push_back(canonical);
    for (const XMLElement* e = first_entry(root); e; e = next_entry(e)) read_top(e);
    open_.pop_back();
  }

 private:
  // tinyxml2's message without its "Error=... ErrorID=... Line number=N: " preamble, on one line.
  static std::string clean(const tinyxml2::XMLDocument& doc) {
    std::string detail = doc.ErrorStr() ? doc.ErrorStr() : "";
    auto colon = detail.find(": ", detail.find("Line number="));
    detail = colon == std::string::npos ? "" : detail.substr(colon + 2);
    for (char& c : detail)
      if (c == '\n' || c == '\r') c = ' ';
    std::string name = doc.ErrorName();
    if (name.rfind("XML_ERROR_", 0) == 0) name = name.substr(10);
    for (char& c : name) c = c == '_' ? ' ' : static_cast<char>(std::tolower(c));
    return name + (detail.empty() ? "" : " (" + detail + ")");
  }

  SourceLocation loc(const XMLElement* e) const { return {file_, e ? e->GetLineNum() : 0, e ? tag_text(e) : ""}; }
  void problem(const XMLElement* e, const std::string& msg) { problems_.push_back({loc(e), msg}); }
  void problem(const SourceLocation& l, const std::string& msg) { problems_.push_back({l, msg}); }

  bool is(const XMLElement* e, const char* tag) const { return std::string(e->Name()) == tag; }

  // The text of a simple's <value>; false (with a problem) when it has none.
  bool simple_value(const XMLElement* e, std::string& out) {
    const XMLElement* v = e->FirstChildElement("value");
    if (!v) {
      problem(e, "a <simple> needs a <value>");
      return false;
    }
    out = v->GetText() ? v->GetText() : "";
    return true;
  }

  bool simple_of(const XMLElement* e, const std::set<std::string>& types, const char* what, std::string& out) {
    if (!is(e, "simple")) {
      problem(e, std::string("expected a <simple> holding ") + what);
      return false;
    }
    if (!types.count(attr(e, "type"))) {
      std::string allowed;
      for (auto& t : types) allowed += (allowed.empty() ? "" : ", ") + t;
      problem(e, "wrong value type '" + attr(e, "type") + "' for " + what + " (expected " + allowed + ")");
      return false;
    }
    return simple_value(e, out);
  }

  // An integer simple: any integer type, a number, not negative when the type is unsigned.
  bool int_value(const XMLElement* e, const char* what, int64_t& n) {
    std::string text;
    if (!simple_of(e, kCpfIntTypes, what, text)) return false;
    if (Result r = detail::parse_int(text, n); !r) {
      problem(e, r.message);
      return false;
    }
    if (n < 0 && kCpfUnsignedTypes.count(attr(e, "type"))) {
      problem(e, "'" + text + "' is negative, but its type " + attr(e, "type") + " is unsigned");
      return false;
    }
    return true;
  }

  void read_top(const XMLElement* e) {
    std::string name = attr(e, "name"), type = attr(e, "type");
    if (is(e, "simple") && name == "Include") {
      std::string file;
      if (!simple_of(e, {"string"}, "an include path", file)) return;
      fs::path target = fs::path(file).is_absolute() ? fs::path(file) : fs::path(file_).parent_path() / file;
      SourceLocation here = loc(e);
      std::string saved = file_;
      read_file(target.lexically_normal().string(), &here);
      file_ = saved;
      return;
    }
    if (is(e, "simple") && (name == "Import" || name == "Path")) {
      std::string value;
      if (!simple_of(e, {"string"}, name == "Import" ? "a module name" : "a search path", value)) return;
      if (name == "Import") spec_.imports.push_back({value, loc(e)});
      return;  // Path: where RTT would look for the modules; these are built in
    }
    if (!is(e, "struct")) {
      problem(e, "unexpected element at the top level (expected a component struct, a ConnPolicy, an Include, "
                 "an Import or a Path)");
      return;
    }
    if (name.empty()) {
      problem(e, "a top-level struct needs a name");
      return;
    }
    if (type == "ConnPolicy") read_policy(e);
    else if (!amend_component(e)) read_component(e);
  }

  void read_policy(const XMLElement* e) {
    ConnPolicySpec p;
    p.name = attr(e, "name");
    p.where = loc(e);
    bool size_given = false;
    for (const XMLElement* f = first_entry(e); f; f = next_entry(f)) {
      std::string field = attr(f, "name"), text;
      if (field == "type") {
        if (!simple_of(f, united(kCpfIntTypes, {"string"}), "a connection type", text)) continue;
        if (text == "0" || text == "DATA") p.policy.type = ConnType::Data;
        else if (text == "1" || text == "BUFFER") p.policy.type = ConnType::Buffer;
        else if (text == "2" || text == "CIRCULAR_BUFFER") p.policy.type = ConnType::CircularBuffer;
        else problem(f, "unknown connection type '" + text + "' (0 DATA, 1 BUFFER, 2 CIRCULAR_BUFFER)");
      } else if (field == "size") {
        size_given = true;  // refused or not: one problem about it is enough
        int64_t n = 0;
        if (!int_value(f, "a buffer size", n)) continue;
        if (n < 1 || n > 1000000) problem(f, "buffer size " + std::to_string(n) + " is out of range [1, 1000000]");
        else p.policy.size = static_cast<std::size_t>(n);
      } else if (field == "transport") {
        int64_t n = 0;
        if (!int_value(f, "a transport id", n)) continue;
        if (n != 0)
          problem(f, "transport " + std::to_string(n) + transport_name(n) +
                         " is not available: every connection here is in-process (transport 0)");
      } else if (field == "name_id") {
        simple_of(f, {"string"}, "a stream name", text);  // names a stream of another transport: none here
      } else {
        problem(f, "unknown ConnPolicy field '" + field + "' (supported: type, size, transport, name_id)");
      }
    }
    if (p.policy.type != ConnType::Data && !size_given) problem(e, "a buffered connection needs a size");
    spec_.policies.push_back(p);
  }

  void read_component(const XMLElement* e) {
    ComponentSpec c;
    c.name = attr(e, "name");
    c.type = attr(e, "type");
    c.where = loc(e);
    declared_in_.emplace(c.name, open_);  // the first declaration's chain of files, kept
    for (const XMLElement* f = first_entry(e); f; f = next_entry(f)) {
      std::string field = attr(f, "name"), text;
      if (field == "Activity" && is(f, "struct")) read_activity(f, c);
      else if (field == "Properties" && is(f, "struct")) read_properties(f, c);
      else if (field == "Ports" && is(f, "struct")) read_ports(f, c);
      else if (field == "AutoConf" || field == "AutoStart") {
        if (!simple_of(f, kCpfBoolTypes, field.c_str(), text)) continue;
        bool b = false;
        if (Result r = detail::parse_bool(text, b); !r) problem(f, r.message);
        (field == "AutoConf" ? c.auto_conf : c.auto_start) = b;
      } else {
        problem(f, "unknown element '" + field + "' in component " + c.name +
                       " (expected Activity, Properties, Ports, AutoConf or AutoStart)");
      }
    }
    spec_.components.push_back(std::move(c));
  }

  // True if the file being read includes, directly or through others, the file of name's first declaration.
  bool includes_first_declaration(const std::string& name) const {
    auto chain = declared_in_.find(name);
    if (chain == declared_in_.end() || chain->second.size() < 2) return false;
    return std::find(chain->second.begin(), chain->second.end() - 1, open_.back()) != chain->second.end() - 1;
  }

  // True if e amends an instance declared before (see the top of this file); false: a declaration.
  bool amend_component(const XMLElement* e) {
    const std::string name = attr(e, "name"), type = attr(e, "type");
    ComponentSpec* first = nullptr;
    for (ComponentSpec& c : spec_.components)
      if (c.name == name) first = &c;
    if (!first || first->type != type || !includes_first_declaration(name))
      return false;  // a declaration (or a duplicate, refused by the deployer)
    for (const XMLElement* f = first_entry(e); f; f = next_entry(f))
      if (!(is(f, "struct") && attr(f, "name") == "Properties")) return false;
    ComponentSpec amendment;
    for (const XMLElement* f = e->FirstChildElement("struct"); f; f = f->NextSiblingElement("struct"))
      read_properties(f, amendment);
    std::set<std::string> seen;
    for (PropertySetting& p : amendment.properties) {
      if (!seen.insert(p.name).second) {
        problem(p.where, "property '" + p.name + "' set twice");
        continue;
      }
      auto same = std::find_if(first->properties.begin(), first->properties.end(),
                               [&](const PropertySetting& q) { return q.name == p.name; });
      if (same != first->properties.end()) *same = std::move(p);
      else first->properties.push_back(std::move(p));
    }
    return true;
  }

  void read_activity(const XMLElement* e, ComponentSpec& c) {
    const std::string type = attr(e, "type");
    ActivitySpec& a = c.activity;
    c.has_activity = true;
    c.activity_where = loc(e);
    auto known = kActivityTypes.find(type);
    if (known == kActivityTypes.end()) {
      std::string names;
      for (const auto& [n, kind] : kActivityTypes) names += (names.empty() ? "" : ", ") + n;
      problem(e, "unknown activity type '" + type + "' (" + names + ")");
      c.has_activity = false;
      return;
    }
    a.kind = known->second;
    bool period_given = false;
    for (const XMLElement* f = first_entry(e); f; f = next_entry(f)) {
      const std::string field = attr(f, "name");
      if (field == "Period" || field == "Timeout") read_activity_time(f, field, type, a, period_given);
      else if (field == "Priority" || field == "CpuAffinity") read_activity_int(f, field, a);
      else if (field == "Scheduler") read_scheduler(f, a);
      else if (field == "Master") read_master(f, a);
      else problem(f, "unknown activity field '" + field + "' (Period, Priority, Scheduler, CpuAffinity, Master, Timeout)");
    }
    if (a.kind == ActivityKind::Periodic && !period_given) problem(e, "a periodic activity needs a Period");
    if (a.kind == ActivityKind::Slave && a.master.empty()) problem(e, "a SlaveActivity needs a Master");
    if (a.kind != ActivityKind::Slave && !a.master.empty()) problem(e, "only a SlaveActivity has a Master");
  }

  // Period (an "Activity" with a period is periodic) or Timeout, in seconds.
  void read_activity_time(const XMLElement* f, const std::string& field, const std::string& type, ActivitySpec& a,
                          bool& period_given) {
    std::string text;
    if (!simple_of(f, {"double", "float"}, field.c_str(), text)) return;
    double d = 0;
    if (Result r = detail::parse_double(text, d); !r) {
      problem(f, r.message);
      return;
    }
    if (field == "Period") {
      period_given = true;
      if (d < 0 || d > 10.0 || (a.kind == ActivityKind::Periodic && d <= 0))
        problem(f, "period " + text + " s is out of range (0, 10]");
      a.period_s = d;
      if (type == "Activity" && d > 0) a.kind = ActivityKind::Periodic;
    } else {
      if (d < 0 || d > 3600) problem(f, "timeout " + text + " s is out of range [0, 3600]");
      a.timeout_s = d;
    }
  }

  // Priority or CpuAffinity.
  void read_activity_int(const XMLElement* f, const std::string& field, ActivitySpec& a) {
    int64_t n = 0;
    if (!int_value(f, field.c_str(), n)) return;
    if (field == "Priority") {
      if (n < 0 || n > 99) problem(f, "priority " + std::to_string(n) + " is out of range [0, 99]");
      a.priority = static_cast<int>(n);
    } else {
      if (n < -1 || n > 1023) problem(f, "CPU " + std::to_string(n) + " is out of range [-1, 1023]");
      a.cpu = static_cast<int>(n);
    }
  }

  void read_scheduler(const XMLElement* f, ActivitySpec& a) {
    std::string text;
    if (!simple_of(f, united(kCpfIntTypes, {"string"}), "a scheduler", text)) return;
    if (text == "ORO_SCHED_RT" || text == "1") a.scheduler = "ORO_SCHED_RT";
    else if (text == "ORO_SCHED_OTHER" || text == "0") a.scheduler = "ORO_SCHED_OTHER";
    else problem(f, "unknown scheduler '" + text + "' (ORO_SCHED_RT or ORO_SCHED_OTHER)");
  }

  void read_master(const XMLElement* f, ActivitySpec& a) {
    std::string text;
    if (simple_of(f, {"string"}, "the master's instance name", text)) a.master = text;
  }

  void read_properties(const XMLElement* e, ComponentSpec& c) {
    for (const XMLElement* f = first_entry(e); f; f = next_entry(f)) {
      PropertySetting p;
      p.name = attr(f, "name");
      p.where = loc(f);
      if (p.name.empty()) {
        problem(f, "a property needs a name");
        continue;
      }
      if (is(f, "simple")) {
        p.xml_type = attr(f, "type");
        if (!simple_value(f, p.text)) continue;
      } else if (is(f, "sequence") || (is(f, "struct") && attr(f, "type") == "array")) {
        p.is_array = true;
        p.xml_type = "array";
        bool ok = true;
        for (const XMLElement* item = first_entry(f); item; item = next_entry(item)) {
          std::string text;
          if (!simple_of(item, united(kCpfRealTypes, kCpfIntTypes), "an array element", text)) {
            ok = false;
            continue;
          }
          p.items.push_back(text);
        }
        if (!ok) continue;
      } else {
        problem(f, "a property is a <simple> or an array (<struct type=\"array\"> or <sequence>) of simples");
        continue;
      }
      c.properties.push_back(std::move(p));
    }
  }

  void read_ports(const XMLElement* e, ComponentSpec& c) {
    for (const XMLElement* f = first_entry(e); f; f = next_entry(f)) {
      PortSetting p;
      p.port = attr(f, "name");
      p.where = loc(f);
      if (!simple_of(f, {"string"}, "a connection name", p.connection)) continue;
      if (p.connection.empty()) {
        problem(f, "empty connection name for port " + p.port);
        continue;
      }
      c.ports.push_back(std::move(p));
    }
  }

  DeploymentSpec& spec_;
  std::vector<Problem>& problems_;
  std::string file_;
  std::vector<std::string> open_;  // the files being read, the including one first (canonical paths)
  std::map<std::string, std::vector<std::string>> declared_in_;  // instance -> open_ at its first declaration
};

}  // namespace

DeploymentSpec read_deployment_file(const std::string& path, std::vector<Problem>& problems) {
  DeploymentSpec spec;
  Reader(spec, problems).read_file(path, nullptr);
  return spec;
}

}  // namespace safedoor
