/// @file keys.hpp  One key table per config struct: the struct lists its keys once, in a
/// static `visitKeys(config, visitor)`, and these functions read, write and override it from
/// that list (nav2's declare_parameter: a key is named once, with its unit and meaning).
///
/// A struct C takes part with
///   template <class V> static void visitKeys(C& c, V& v) {
///     v("inflation", c.inflation_m, "m", "cells this near an obstacle are blocked");
///     v.choice("controller", c.controller, {{"dwa", C::Dwa}, {"greedy", C::Greedy}}, "the fallback");
///   }
/// for fields of type bool, int, double or an enum, and `void validate() const` that throws
/// on a value out of its domain.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <initializer_list>
#include <set>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace drqn::core::keys {

/// A bad key or value; the message names the section, the key and the line.
class KeyError : public std::runtime_error {
 public:
  explicit KeyError(const std::string& what) : std::runtime_error(what) {}
};

/// "(line N)" of a YAML node (1-based), empty for a node built in memory.
inline std::string lineOf(const YAML::Node& node) {
  const int line = node.Mark().line;
  return line >= 0 ? " (line " + std::to_string(line + 1) + ")" : std::string();
}

/// The shortest text that reads back to exactly `v`.
inline std::string formatNumber(double v) {
  char buf[32];
  for (int precision = 6; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

/// Throws E("<what>: <field> = <v> must be in [lo, hi]") unless v is finite and within.
template <class E>
void checkRange(const char* what, const char* field, double v, double lo, double hi) {
  if (std::isfinite(v) && v >= lo && v <= hi) return;
  throw E(std::string(what) + ": " + field + " = " + formatNumber(v) + " must be in [" + formatNumber(lo) + ", " +
          formatNumber(hi) + "]");
}

template <class E>
using Choices = std::initializer_list<std::pair<const char*, E>>;

namespace detail {

// Reads the node's keys onto the fields (absent keys keep their values).
class Reader {
 public:
  Reader(const YAML::Node& node, std::string section) : node_(node), section_(std::move(section)) {}

  template <class T>
  void operator()(const char* key, T& field, const char* /*unit*/, const char* /*doc*/) {
    const YAML::Node v = take(key);
    if (!v) return;
    try {
      if constexpr (std::is_same_v<T, bool>) {
        field = v.as<bool>();
      } else if constexpr (std::is_integral_v<T>) {
        const double d = v.as<double>();
        const T i = v.as<T>();
        if (static_cast<double>(i) != d) throw YAML::BadConversion(v.Mark());
        field = i;
      } else {
        field = v.as<T>();
      }
    } catch (const YAML::Exception&) {
      throw KeyError(name(key) + ": bad value '" + (v.IsScalar() ? v.Scalar() : std::string("(not a scalar)")) +
                     "'" + lineOf(v));
    }
  }

  template <class E>
  void choice(const char* key, E& field, Choices<E> choices, const char* /*doc*/) {
    const YAML::Node v = take(key);
    if (!v) return;
    const std::string text = v.IsScalar() ? v.Scalar() : std::string("(not a scalar)");
    std::string names;
    for (const auto& [n, e] : choices) {
      if (text == n) {
        field = e;
        return;
      }
      names += (names.empty() ? "" : ", ") + std::string(n);
    }
    throw KeyError(name(key) + ": bad value '" + text + "', expected one of " + names + lineOf(v));
  }

  /// Throws for a key of the node that no field took.
  void finish() const {
    for (const auto& kv : node_) {
      const std::string k = kv.first.Scalar();
      if (!seen_.count(k)) {
        std::string known;
        for (const auto& s : seen_all_) known += (known.empty() ? "" : ", ") + s;
        throw KeyError(section_ + ": unknown key '" + k + "'" + lineOf(kv.first) + "; known keys: " + known);
      }
    }
  }

 private:
  YAML::Node take(const char* key) {
    seen_all_.push_back(key);
    const YAML::Node v = node_[key];
    if (!v) return YAML::Node(YAML::NodeType::Undefined);
    seen_.insert(key);
    return v;
  }
  std::string name(const char* key) const { return section_.empty() ? key : section_ + "." + key; }

  const YAML::Node& node_;
  std::string section_;
  std::set<std::string> seen_;
  std::vector<std::string> seen_all_;
};

// Writes `key: value` pairs into a YAML map node.
class Writer {
 public:
  explicit Writer(YAML::Node& out) : out_(out) {}
  template <class T>
  void operator()(const char* key, const T& field, const char* /*unit*/, const char* /*doc*/) {
    if constexpr (std::is_same_v<T, bool>) {
      out_[key] = field;
    } else if constexpr (std::is_integral_v<T>) {
      out_[key] = field;
    } else {
      out_[key] = YAML::Load(formatNumber(field));
    }
  }
  template <class E>
  void choice(const char* key, const E& field, Choices<E> choices, const char* /*doc*/) {
    for (const auto& [n, e] : choices)
      if (field == e) out_[key] = std::string(n);
  }

 private:
  YAML::Node& out_;
};

// Lists `key`, `unit`, `doc` and the default of every key.
class Lister {
 public:
  struct Row {
    std::string key, value, unit, doc;
  };
  explicit Lister(std::vector<Row>& rows) : rows_(rows) {}
  template <class T>
  void operator()(const char* key, const T& field, const char* unit, const char* doc) {
    std::string value;
    if constexpr (std::is_same_v<T, bool>) {
      value = field ? "true" : "false";
    } else if constexpr (std::is_integral_v<T>) {
      value = std::to_string(field);
    } else {
      value = formatNumber(field);
    }
    rows_.push_back({key, value, unit, doc});
  }
  template <class E>
  void choice(const char* key, const E& field, Choices<E> choices, const char* doc) {
    std::string value, all;
    for (const auto& [n, e] : choices) {
      if (field == e) value = n;
      all += (all.empty() ? "" : " | ") + std::string(n);
    }
    rows_.push_back({key, value, all, doc});
  }

 private:
  std::vector<Row>& rows_;
};

}  // namespace detail

/// Reads `node` (a map, or null for no change) onto `config`: absent keys keep the values
/// `config` has, so reading onto a config merges into it. An unknown key, a bad value or a
/// config that fails validate() throws KeyError naming `section`, the key and the line.
template <class C>
void read(const YAML::Node& node, const std::string& section, C& config) {
  if (!node || node.IsNull()) return;
  if (!node.IsMap()) throw KeyError((section.empty() ? "config" : section) + ": expected a map" + lineOf(node));
  detail::Reader r(node, section);
  C::visitKeys(config, r);
  r.finish();
  try {
    config.validate();
  } catch (const std::exception& e) {
    throw KeyError(std::string(e.what()) + lineOf(node));
  }
}

/// read() onto a default C, any KeyError rethrown as the module's error type E.
template <class E, class C>
C readAs(const YAML::Node& node, const std::string& section) {
  C c;
  try {
    read(node, section, c);
  } catch (const KeyError& e) {
    throw E(e.what());
  }
  return c;
}

/// The config as a YAML map of all its keys.
template <class C>
YAML::Node write(const C& config) {
  YAML::Node out(YAML::NodeType::Map);
  detail::Writer w(out);
  C::visitKeys(const_cast<C&>(config), w);  // the writer only reads
  return out;
}

/// The key table of a config: key, value, unit (or the choices), meaning.
template <class C>
std::vector<detail::Lister::Row> table(const C& config) {
  std::vector<detail::Lister::Row> rows;
  detail::Lister l(rows);
  C::visitKeys(const_cast<C&>(config), l);  // the lister only reads
  return rows;
}

/// Sets one key of a YAML tree from a dotted path: `assign(root, "planner.inflation", "0.25")`
/// makes root[planner][inflation] the scalar 0.25 (maps are created on the way; a value that
/// is YAML, like `[1, 2]`, is parsed). Throws KeyError for an empty path or a non-map on the way.
inline void assign(YAML::Node& root, const std::string& path, const std::string& value) {
  if (path.empty()) throw KeyError("empty key in '" + path + "=" + value + "'");
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = path.find('.', start);
    parts.push_back(path.substr(start, dot - start));
    if (parts.back().empty()) throw KeyError("'" + path + "': empty key between dots");
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  std::vector<YAML::Node> chain{root};
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node next = chain.back()[parts[i]];
    if (next && !next.IsMap() && !next.IsNull())
      throw KeyError("'" + path + "': '" + parts[i] + "' is a value, not a map");
    if (!next || next.IsNull()) chain.back()[parts[i]] = YAML::Node(YAML::NodeType::Map);
    chain.push_back(chain.back()[parts[i]]);
  }
  YAML::Node parsed;
  try {
    parsed = YAML::Load(value);
  } catch (const YAML::Exception&) {
    parsed = YAML::Node(value);
  }
  if (!parsed || parsed.IsNull()) parsed = YAML::Node(value);
  chain.back()[parts.back()] = parsed;
}

/// Deep merge: the keys of `over` replace those of `base` (maps merge key by key; scalars and
/// sequences are replaced). Neither input changes.
inline YAML::Node merge(const YAML::Node& base, const YAML::Node& over) {
  if (!over || over.IsNull()) return base ? YAML::Clone(base) : YAML::Node();
  if (!base || !base.IsMap() || !over.IsMap()) return YAML::Clone(over);
  YAML::Node out = YAML::Clone(base);
  for (const auto& kv : over) {
    const std::string k = kv.first.Scalar();
    out[k] = merge(out[k], kv.second);
  }
  return out;
}

}  // namespace drqn::core::keys
