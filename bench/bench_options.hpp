// The command line of a bench: options that take a value, each handed to its setter, and flags.
#pragma once
#include <functional>
#include <map>
#include <string>

namespace safedoor::bench {

using ValueOptions = std::map<std::string, std::function<void(const char*)>>;
using FlagOptions = std::map<std::string, std::function<void()>>;

// False for an unknown option or a value missing; the caller prints its usage line.
inline bool parse_options(int argc, char** argv, const ValueOptions& with_value, const FlagOptions& flags = {}) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (auto v = with_value.find(a); v != with_value.end() && i + 1 < argc) v->second(argv[++i]);
    else if (auto f = flags.find(a); f != flags.end()) f->second();
    else return false;
  }
  return true;
}

}  // namespace safedoor::bench
