// cli/args.hpp — a small scanner for the subcommands' arguments.
//
//   Args args(raw, help);
//   auto sets = args.values("--set");          // every --set VALUE (or --set=VALUE)
//   bool quiet = args.flag("--quiet");
//   auto file = args.positionals(1, "PIPELINE")[0];   // what is left; unknown options refused
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"

namespace plexus::cli {

class Args {
 public:
  Args(const std::vector<std::string>& args, const char* help) : args_(args), help_(help) {}

  bool wants_help() const {
    for (const auto& a : args_)
      if (a == "--help" || a == "-h") return true;
    return false;
  }
  const char* help() const { return help_; }

  // Consumes every `--name VALUE` (and `--name=VALUE`).
  std::vector<std::string> values(const std::string& name) {
    std::vector<std::string> out;
    for (std::size_t i = 0; i < args_.size();) {
      if (args_[i] == name) {
        if (i + 1 >= args_.size()) throw UsageError(name + " needs a value");
        out.push_back(args_[i + 1]);
        args_.erase(args_.begin() + long(i), args_.begin() + long(i) + 2);
      } else if (args_[i].rfind(name + "=", 0) == 0) {
        out.push_back(args_[i].substr(name.size() + 1));
        args_.erase(args_.begin() + long(i));
      } else {
        ++i;
      }
    }
    return out;
  }
  std::optional<std::string> value(const std::string& name) {
    auto v = values(name);
    if (v.size() > 1) throw UsageError(name + " given more than once");
    if (v.empty()) return std::nullopt;
    return v.front();
  }
  bool flag(const std::string& name) {
    bool found = false;
    for (std::size_t i = 0; i < args_.size();) {
      if (args_[i] == name) {
        found = true;
        args_.erase(args_.begin() + long(i));
      } else {
        ++i;
      }
    }
    return found;
  }
  // What is left must be exactly `count` positionals.
  std::vector<std::string> positionals(std::size_t count, const char* what) {
    for (const auto& a : args_)
      if (a.size() > 1 && a[0] == '-') throw UsageError("unknown option '" + a + "'");
    if (args_.size() != count)
      throw UsageError(args_.size() < count ? std::string("missing ") + what
                                            : "unexpected argument '" + args_.back() + "'");
    return args_;
  }

 private:
  std::vector<std::string> args_;
  const char* help_;
};

}  // namespace plexus::cli
