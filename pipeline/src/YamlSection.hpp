#pragma once
// Strict reading of YAML mappings (private to the pipeline library): every key read is remembered,
// finish() refuses the others, and every failure names the file, the line and the dotted key.
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>

#include "ridgeline/grid/Expected.hpp"
#include "ridgeline/grid/Units.hpp"

namespace ridgeline::pipeline::yaml {

//! Thrown inside the parsers and turned into an Error at their boundary (error()): kParse, or
//! kLimitExceeded naming the limit (Error::limit) when `limit` is set.
struct ParseFailure : std::runtime_error {
  explicit ParseFailure(const std::string& what, std::string limit_name = {})
      : std::runtime_error(what), limit(std::move(limit_name)) {}
  Error error() const { return Error{limit.empty() ? ErrorCode::kParse : ErrorCode::kLimitExceeded, what(), limit}; }
  std::string limit;
};

class Section {
 public:
  Section(const YAML::Node& node, std::string prefix, std::string file)
      : node_(node), prefix_(std::move(prefix)), file_(std::move(file)) {
    if (!node_.IsMap()) {
      fail(node_, prefix_.empty() ? "the file must be a mapping of keys" : "`" + prefix_ + "` must be a mapping");
    }
  }

  [[noreturn]] void fail(const YAML::Node& at, const std::string& what, const std::string& limit = {}) const {
    throw ParseFailure(file_ + ":" + std::to_string(at.Mark().line + 1) + ": " + what, limit);
  }
  std::string name(const std::string& key) const { return prefix_.empty() ? key : prefix_ + "." + key; }
  const std::string& prefix() const { return prefix_; }
  const std::string& file() const { return file_; }
  const YAML::Node& node() const { return node_; }
  bool has(const std::string& key) const { return static_cast<bool>(node_[key]); }

  YAML::Node get(const std::string& key) {
    used_.insert(key);
    return node_[key];
  }
  //! The child mapping `key` as a Section (its keys are checked by its own finish()).
  Section section(const std::string& key) { return Section(get(key), name(key), file_); }

  template <class T>
  T as(const YAML::Node& n, const std::string& key, const char* type) const {
    if (!n.IsScalar()) {
      fail(n, "`" + name(key) + "` must be " + type);
    }
    try {
      return n.as<T>();
    } catch (const YAML::Exception&) {
      fail(n, "`" + name(key) + "` must be " + type + ", got '" + n.Scalar() + "'");
    }
  }

  bool number(const std::string& key, double& out) {
    const YAML::Node n = get(key);
    if (!n) {
      return false;
    }
    out = as<double>(n, key, "a number");
    if (!std::isfinite(out)) {
      fail(n, "`" + name(key) + "` must be finite");
    }
    return true;
  }
  void positive(const std::string& key, double& out) {
    if (number(key, out) && !(out > 0.0)) {
      fail(node_[key], "`" + name(key) + "` must be > 0");
    }
  }
  void angle_deg(const std::string& key, double& out_rad) {
    double deg = out_rad / kDegToRad;
    number(key, deg);
    out_rad = deg * kDegToRad;
  }
  template <class Int>
  bool integer(const std::string& key, Int& out, long long lo, long long hi) {
    const YAML::Node n = get(key);
    if (!n) {
      return false;
    }
    const auto v = as<long long>(n, key, "a whole number");
    if (v < lo || v > hi) {
      fail(n, "`" + name(key) + "` must lie in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                  std::to_string(v));
    }
    out = static_cast<Int>(v);
    return true;
  }
  void boolean(const std::string& key, bool& out) {
    const YAML::Node n = get(key);
    if (n) {
      out = as<bool>(n, key, "true or false");
    }
  }
  bool text(const std::string& key, std::string& out) {
    const YAML::Node n = get(key);
    if (!n) {
      return false;
    }
    out = as<std::string>(n, key, "a string");
    return true;
  }
  template <class E>
  bool choice(const std::string& key, E& out, const std::map<std::string, E>& names) {
    std::string s;
    if (!text(key, s)) {
      return false;
    }
    const auto it = names.find(s);
    if (it == names.end()) {
      std::string all;
      for (const auto& kv : names) {
        all += (all.empty() ? "" : ", ") + kv.first;
      }
      fail(node_[key], "`" + name(key) + "` must be one of " + all + ", got '" + s + "'");
    }
    out = it->second;
    return true;
  }
  //! A list of `count` finite numbers.
  template <class Vec>
  bool vector(const std::string& key, Vec& out, int count, const char* what) {
    const YAML::Node n = get(key);
    if (!n) {
      return false;
    }
    if (!n.IsSequence() || static_cast<int>(n.size()) != count) {
      fail(n, "`" + name(key) + "` must be " + what);
    }
    for (int i = 0; i < count; ++i) {
      out[i] = as<double>(n[i], key, what);
      if (!std::isfinite(out[i])) {
        fail(n, "`" + name(key) + "` must be finite");
      }
    }
    return true;
  }
  void require(const std::string& key) const {
    if (!node_[key]) {
      fail(node_, "missing required key `" + name(key) + "`");
    }
  }
  //! Refuses every key that was not read.
  void finish() const {
    for (const auto& kv : node_) {
      const std::string key = kv.first.as<std::string>("");
      if (used_.count(key) == 0) {
        fail(kv.first, "unknown key `" + name(key) + "`");
      }
    }
  }

 private:
  YAML::Node node_;
  std::string prefix_;
  std::string file_;
  std::set<std::string> used_;
};

//! `p` relative to `base_dir` unless absolute or empty.
std::string resolve_path(const std::string& base_dir, const std::string& p);

}  // namespace ridgeline::pipeline::yaml
