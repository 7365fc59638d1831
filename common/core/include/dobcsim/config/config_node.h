#pragma once
// A YAML document tree that remembers where every value came from (file, line, column) and its key path,
// so that every error about a scenario names the file, the key, the value and what was expected.
//
// Includes: a map may carry `include: other.yaml` (or a list of files). A relative name is looked for relative to
// the including file first, then in each folder of the IncludePath passed to the loader (include_path.h); an
// absolute one is read as it is. Included documents are merged first, in order; the including file's keys override them (maps are
// merged key by key, recursively; sequences and scalars are replaced; `key: null` removes an included key).
// Include cycles are an error.
//
// Limits (each a ConfigError naming the file, line and column and the limit exceeded): only regular files are read
// (not folders, FIFOs or devices); a file has at most kMaxFileBytes, a scenario with its includes at most
// kMaxTotalBytes and kMaxNodes values (counted after expanding YAML aliases, so an alias bomb stops there), and
// nothing nests deeper than kMaxDepth.
#include "dobcsim/config/include_path.h"

#include <cstddef>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace dobcsim::config {

struct SourceLocation {
  std::shared_ptr<const std::string> file;
  int line = 0;    ///< 1-based; 0 if unknown
  int column = 0;  ///< 1-based
  std::string str() const;  ///< "file:line:column"
};

/// An error in a scenario: "file:line:col: key: message".
class ConfigError : public std::runtime_error {
 public:
  ConfigError(const SourceLocation& where, const std::string& key, const std::string& message);
  const SourceLocation& where() const { return where_; }
  const std::string& key() const { return key_; }

 private:
  SourceLocation where_;
  std::string key_;
};

inline constexpr std::size_t kMaxFileBytes = 4u << 20;    ///< 4 MiB per file
inline constexpr std::size_t kMaxTotalBytes = 16u << 20;  ///< 16 MiB for a scenario and all its includes
inline constexpr std::size_t kMaxNodes = 1'000'000;       ///< values (scalars, lists, maps) in a scenario
inline constexpr int kMaxDepth = 64;                      ///< levels of nested lists and maps

class ConfigNode {
 public:
  enum class Kind { Null, Scalar, Sequence, Map };

  /// Loads and merges a file and its includes, relative includes looked for as include_path.h says. Throws
  /// ConfigError (malformed YAML, a missing, unreadable or non-regular file or include, a cycle, a duplicate key, a
  /// limit exceeded).
  static ConfigNode load_file(const std::string& path, const IncludePath& include_path = {});
  /// Parses text as if it were the file `name` (for tests and for resolved scenarios held in memory); its relative
  /// includes are looked for in the current folder, then in `include_path`.
  static ConfigNode parse(const std::string& text, const std::string& name, const IncludePath& include_path = {});

  Kind kind() const { return kind_; }
  bool is_null() const { return kind_ == Kind::Null; }
  bool is_scalar() const { return kind_ == Kind::Scalar; }
  bool is_sequence() const { return kind_ == Kind::Sequence; }
  bool is_map() const { return kind_ == Kind::Map; }
  const SourceLocation& where() const { return where_; }
  /// Dotted key path from the document root, e.g. "plant.A0[2][1]" (indices 1-based).
  const std::string& path() const { return path_; }
  /// The scalar's text as written (for a scalar; "" otherwise).
  const std::string& text() const { return text_; }
  const std::vector<ConfigNode>& items() const { return items_; }
  const std::vector<std::pair<std::string, ConfigNode>>& entries() const { return entries_; }
  /// The map entry `key`, or nullptr (also when this is not a map).
  const ConfigNode* find(const std::string& key) const;
  /// A short rendering of the value for error messages ("0.5", "[1, 2]", "{...}").
  std::string brief() const;

  /// Throws ConfigError at this node: "<where>: <path>: <message>".
  [[noreturn]] void fail(const std::string& message) const;

 private:
  friend struct NodeBuilder;
  Kind kind_ = Kind::Null;
  SourceLocation where_;
  std::string path_;
  std::string text_;
  std::vector<ConfigNode> items_;
  std::vector<std::pair<std::string, ConfigNode>> entries_;
};

}  // namespace dobcsim::config
