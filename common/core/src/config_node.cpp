#include "dobcsim/config/config_node.h"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>
#include <yaml-cpp/yaml.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <set>
#include <sstream>
#include <string_view>
#include <utility>
#include <vector>

namespace dobcsim::config {
namespace fs = std::filesystem;

std::string SourceLocation::str() const {
  std::string out = file ? *file : std::string("<scenario>");
  if (line > 0) out += ":" + std::to_string(line) + ":" + std::to_string(column);
  return out;
}

ConfigError::ConfigError(const SourceLocation& where, const std::string& key, const std::string& message)
    : std::runtime_error(where.str() + ": " + (key.empty() ? std::string() : key + ": ") + message),
      where_(where),
      key_(key) {}

const ConfigNode* ConfigNode::find(const std::string& key) const {
  for (const auto& [k, v] : entries_) {
    if (k == key) return &v;
  }
  return nullptr;
}

std::string ConfigNode::brief() const {
  switch (kind_) {
    case Kind::Null: return "null";
    case Kind::Scalar: return "'" + text_ + "'";
    case Kind::Sequence: {
      std::string out = "[";
      for (std::size_t i = 0; i < items_.size() && i < 4; ++i) out += (i ? ", " : "") + items_[i].brief();
      return out + (items_.size() > 4 ? ", ...]" : "]");
    }
    case Kind::Map: return "{...}";
  }
  return "?";
}

void ConfigNode::fail(const std::string& message) const { throw ConfigError(where_, path_, message); }

namespace {
std::string file_type(mode_t mode) {
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

// Unterminated quotes. YAML lets a quoted value run over several lines, so a quote left open (`name: "abc`) takes
// in every line up to the next quote of the file: the keys in between vanish (reported, if at all, as missing
// keys elsewhere), or the file ends inside it (yaml-cpp: "illegal EOF in scalar", at the end of the file). A
// scenario holds no quoted value over several lines (text over lines is a block scalar, | or >), so a quote that
// is not closed on its own line is reported where it opens: "malformed YAML: unterminated quote …".

// The offset of the quote that closes the quoted value opening at `open` (the offset of its " or ' in `text`),
// or npos if the text ends first. Escapes: \x in "…", '' in '…'.
std::size_t closing_quote(std::string_view text, std::size_t open) {
  const char q = text[open];
  for (std::size_t i = open + 1; i < text.size(); ++i) {
    if (q == '"' && text[i] == '\\') {
      ++i;
      continue;
    }
    if (text[i] != q) continue;
    if (q == '\'' && i + 1 < text.size() && text[i + 1] == '\'') {
      ++i;
      continue;
    }
    return i;
  }
  return std::string_view::npos;
}

// 1-based line and column of the offset `pos` in `text`.
std::pair<int, int> line_column(std::string_view text, std::size_t pos) {
  int line = 1;
  std::size_t start = 0;
  for (std::size_t i = 0; i < pos && i < text.size(); ++i) {
    if (text[i] == '\n') ++line, start = i + 1;
  }
  return {line, static_cast<int>(pos - start) + 1};
}

// Why the quoted value opening at `open` is unterminated ("" if it closes on its line; also if `open` is no quote).
std::string unterminated_quote(std::string_view text, std::size_t open, const std::string& key) {
  if (open >= text.size() || (text[open] != '"' && text[open] != '\'')) return {};
  const std::size_t close = closing_quote(text, open);
  // Only the value's own text is looked at (a file of one long line with many quoted values stays linear).
  if (close != std::string_view::npos && text.substr(open, close - open).find('\n') == std::string_view::npos) return {};
  const std::string q(1, text[open]);
  const std::string what = "the " + q + " that opens " + (key.empty() ? std::string("a value") : "the value of " + key);
  const std::string fix = "; expected a closing " + q + " on the same line (a quoted value ends on the line where it "
                          "starts; text over several lines is a block scalar: | or >)";
  if (close == std::string_view::npos) return "malformed YAML: unterminated quote: " + what + " is never closed" + fix;
  const auto [line, column] = line_column(text, close);
  return "malformed YAML: unterminated quote: " + what + " is not closed on its line (the next " + q + " is at line " +
         std::to_string(line) + ", column " + std::to_string(column) + ", so every line in between would be part of "
         "the value)" + fix;
}

// Could a quote at `pos` open a quoted value? It must start a token: at the start of a line or after blanks, or
// after the [ { , of a flow collection (a quote inside a plain value, as in `it's`, opens nothing).
bool starts_token(std::string_view text, std::size_t pos) {
  if (pos == 0) return true;
  const char c = text[pos - 1];
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '[' || c == '{' || c == ',';
}

// Every event's mark and the quoted scalars', for finding the quote left open when yaml-cpp's parse failed.
struct QuoteMarks final : YAML::EventHandler {
  std::vector<YAML::Mark> quoted;  // scalars whose tag is "!" (yaml-cpp's non-specific tag of a quoted scalar)
  YAML::Mark last = YAML::Mark::null_mark();
  void OnDocumentStart(const YAML::Mark& m) override { last = m; }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& m, YAML::anchor_t) override { last = m; }
  void OnAlias(const YAML::Mark& m, YAML::anchor_t) override { last = m; }
  void OnScalar(const YAML::Mark& m, const std::string& tag, YAML::anchor_t, const std::string&) override {
    last = m;
    if (tag == "!") quoted.push_back(m);
  }
  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override { last = m; }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override { last = m; }
  void OnMapEnd() override {}
};

// After yaml-cpp failed on `text` at `error`: the offset of a quote left open that explains it, or npos. A quoted
// value it read (an event) that is not closed on its line; else, if the file ended inside a value, the first quote
// after the last event read that starts a token and is not closed (comments skipped).
std::size_t open_quote_before(const std::string& text, const YAML::Mark& error, bool eof_in_scalar) {
  QuoteMarks marks;
  try {
    std::istringstream in(text);
    YAML::Parser parser(in);
    while (parser.HandleNextDocument(marks)) {
    }
  } catch (const std::exception&) {  // the same error again: the marks up to it are what is wanted
  }
  const auto before_error = [&](std::size_t pos) { return error.is_null() || error.pos < 0 || pos <= static_cast<std::size_t>(error.pos); };
  for (const auto& m : marks.quoted) {
    const auto pos = static_cast<std::size_t>(m.pos);
    if (m.pos >= 0 && before_error(pos) && !unterminated_quote(text, pos, "").empty()) return pos;
  }
  if (!eof_in_scalar) return std::string::npos;
  std::size_t i = marks.last.is_null() || marks.last.pos < 0 ? 0 : static_cast<std::size_t>(marks.last.pos);
  while (i < text.size()) {
    const char c = text[i];
    if (c == '#' && starts_token(text, i)) {
      i = text.find('\n', i);
      if (i == std::string::npos) break;
    } else if ((c == '"' || c == '\'') && starts_token(text, i)) {
      const auto close = closing_quote(text, i);
      if (close == std::string::npos) return i;
      i = close;
    }
    ++i;
  }
  return std::string::npos;
}
}  // namespace

struct NodeBuilder {
  const IncludePath& search;  // where relative includes are looked for after the including file's folder
  std::set<fs::path> active;  // files being loaded, for cycle detection
  std::size_t nodes = 0;      // values converted so far, aliases expanded (kMaxNodes)
  std::size_t bytes = 0;      // bytes read so far, includes too (kMaxTotalBytes)
  std::string_view source{};  // the text of the file being converted (check_quote)

  static std::string child_path(const std::string& parent, const std::string& key) {
    return parent.empty() ? key : parent + "." + key;
  }

  // A quoted value (yaml-cpp's tag "!") of the text being converted that is not closed on its line: an error there.
  void check_quote(const YAML::Node& y, const std::shared_ptr<const std::string>& file, const std::string& key) const {
    if (y.Tag() != "!" || y.Mark().pos < 0) return;
    if (const auto why = unterminated_quote(source, static_cast<std::size_t>(y.Mark().pos), key); !why.empty()) {
      throw ConfigError(SourceLocation{file, y.Mark().line + 1, y.Mark().column + 1}, "", why);
    }
  }

  ConfigNode convert(const YAML::Node& y, const std::shared_ptr<const std::string>& file, const std::string& path, int depth = 0) {
    ConfigNode n;
    n.where_ = SourceLocation{file, y.Mark().line + 1, y.Mark().column + 1};
    n.path_ = path;
    if (y.IsScalar()) check_quote(y, file, path);
    if (depth > kMaxDepth) n.fail("nesting deeper than " + std::to_string(kMaxDepth) + " levels");
    if (++nodes > kMaxNodes) {
      n.fail("more than " + std::to_string(kMaxNodes) + " values in the scenario (counting includes, and every use of a "
             "YAML alias as a copy)");
    }
    switch (y.Type()) {
      case YAML::NodeType::Undefined:
      case YAML::NodeType::Null: n.kind_ = ConfigNode::Kind::Null; break;
      case YAML::NodeType::Scalar:
        n.kind_ = ConfigNode::Kind::Scalar;
        n.text_ = y.Scalar();
        break;
      case YAML::NodeType::Sequence: {
        n.kind_ = ConfigNode::Kind::Sequence;
        std::size_t i = 1;
        for (const auto& item : y) n.items_.push_back(convert(item, file, path + "[" + std::to_string(i++) + "]", depth + 1));
        break;
      }
      case YAML::NodeType::Map:
        n.kind_ = ConfigNode::Kind::Map;
        for (const auto& kv : y) {
          if (!kv.first.IsScalar()) {
            throw ConfigError(SourceLocation{file, kv.first.Mark().line + 1, kv.first.Mark().column + 1}, path,
                              "map keys must be plain words");
          }
          const std::string key = kv.first.Scalar();
          check_quote(kv.first, file, "");
          if (n.find(key) != nullptr) {
            throw ConfigError(SourceLocation{file, kv.first.Mark().line + 1, kv.first.Mark().column + 1},
                              child_path(path, key), "duplicate key");
          }
          n.entries_.emplace_back(key, convert(kv.second, file, child_path(path, key), depth + 1));
        }
        break;
    }
    return n;
  }

  // Overlays `top` onto `base`: maps merge key by key, everything else is replaced; a key set to null in `top`
  // removes the included one.
  static void merge(ConfigNode& base, const ConfigNode& top) {
    if (!(base.is_map() && top.is_map())) {
      base = top;
      return;
    }
    for (const auto& [key, value] : top.entries_) {
      if (value.is_null()) {
        std::erase_if(base.entries_, [&k = key](const auto& kv) { return kv.first == k; });
        continue;
      }
      bool merged = false;
      for (auto& [bk, bv] : base.entries_) {
        if (bk == key) {
          merge(bv, value);
          merged = true;
          break;
        }
      }
      if (!merged) base.entries_.emplace_back(key, value);
    }
    base.where_ = top.where_;
  }

  ConfigNode load_text(const std::string& text, const std::shared_ptr<const std::string>& file, const fs::path& dir) {
    YAML::Node root;
    try {
      root = YAML::Load(text);
    } catch (const YAML::DeepRecursion& e) {  // yaml-cpp's own guard, reported as "bad file"
      throw ConfigError(SourceLocation{file, e.mark.line + 1, e.mark.column + 1}, "",
                        "nesting deeper than " + std::to_string(kMaxDepth) + " levels");
    } catch (const YAML::Exception& e) {
      // A quote left open makes yaml-cpp fail later, elsewhere (or at the end of the file): said where it opens.
      const bool eof_in_scalar = e.msg == YAML::ErrorMsg::EOF_IN_SCALAR;
      if (const auto open = open_quote_before(text, e.mark, eof_in_scalar); open != std::string::npos) {
        const auto [line, column] = line_column(text, open);
        throw ConfigError(SourceLocation{file, line, column}, "", unterminated_quote(text, open, ""));
      }
      throw ConfigError(SourceLocation{file, e.mark.line + 1, e.mark.column + 1}, "", "malformed YAML: " + e.msg);
    }
    source = text;  // for check_quote while converting (includes are loaded after)
    ConfigNode doc = convert(root, file, "");
    if (doc.is_null()) doc.kind_ = ConfigNode::Kind::Map;  // an empty file is an empty map
    if (!doc.is_map()) doc.fail("a scenario file must be a map of sections, found " + doc.brief());
    return expand_includes(std::move(doc), dir);
  }

  ConfigNode expand_includes(ConfigNode doc, const fs::path& dir) {
    const ConfigNode* inc = doc.find("include");
    if (inc == nullptr) return doc;
    std::vector<const ConfigNode*> files;
    if (inc->is_scalar()) {
      files.push_back(inc);
    } else if (inc->is_sequence()) {
      for (const auto& item : inc->items_) {
        if (!item.is_scalar()) item.fail("expected a file name, found " + item.brief());
        files.push_back(&item);
      }
    } else {
      inc->fail("expected a file name or a list of file names, found " + inc->brief());
    }
    ConfigNode merged;
    merged.kind_ = ConfigNode::Kind::Map;
    merged.where_ = doc.where_;
    for (const ConfigNode* f : files) merge(merged, load(find_include(dir, *f), f));
    ConfigNode own = doc;
    std::erase_if(own.entries_, [](const auto& kv) { return kv.first == "include"; });
    merge(merged, own);
    return merged;
  }

  // Whether `path` is there to be read: it exists, or something other than its absence (a permission, a symlink
  // loop) stops stat, which read_file then reports. A dangling symlink counts as absent.
  static bool present(const fs::path& path) {
    struct stat st{};
    return ::stat(path.c_str(), &st) == 0 || (errno != ENOENT && errno != ENOTDIR);
  }

  // The file the include entry `entry` names, from the folder `dir` of the including file: an absolute name as it
  // is; a relative one in `dir` first, then in each folder of the search path, the first that has it. Found
  // nowhere: an error at the entry (file:line:column) naming every folder looked in, in order.
  fs::path find_include(const fs::path& dir, const ConfigNode& entry) const {
    const fs::path name = entry.text_;
    if (name.is_absolute()) return name;  // read_file says if it is missing
    if (present(dir / name)) return dir / name;
    for (const auto& d : search.dirs) {
      if (present(d.dir / name)) return d.dir / name;
    }
    std::string tried = fs::absolute(dir).lexically_normal().string() + " (the including file's folder)";
    for (const auto& d : search.dirs) tried += ", " + d.dir.string() + " (" + d.origin + ")";
    entry.fail("included file '" + entry.text_ + "' does not exist; looked in, in order: " + tried +
               "; expected it in one of them (--include-path DIR or $DOBCSIM_PATH add a folder)");
  }

  // The text of a scenario file: a regular file (checked on the open descriptor, so neither a FIFO nor a device
  // is ever read or waited on) within the size limits.
  std::string read_file(const fs::path& path, const ConfigNode* included_from) {
    const std::string what = included_from != nullptr ? "included file '" + path.string() + "'" : "scenario file";
    auto fail = [&](const std::string& message) -> void {
      if (included_from != nullptr) included_from->fail(message);
      throw ConfigError(SourceLocation{std::make_shared<const std::string>(path.string()), 0, 0}, "", message);
    };
    const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) {
      const int e = errno;
      fail(e == ENOENT ? what + " does not exist" : "cannot read " + what + ": " + std::strerror(e));
    }
    struct Closer {
      int fd;
      ~Closer() { ::close(fd); }
    } closer{fd};
    struct stat st{};
    if (::fstat(fd, &st) != 0) fail("cannot read " + what + ": " + std::strerror(errno));
    if (!S_ISREG(st.st_mode)) fail(what + " is " + file_type(st.st_mode) + "; expected a regular file");
    const auto size = static_cast<std::size_t>(st.st_size);
    if (size > kMaxFileBytes) {
      fail(what + " has " + std::to_string(size) + " bytes; a scenario file may have at most " + std::to_string(kMaxFileBytes) +
           " (4 MiB)");
    }
    if (bytes + size > kMaxTotalBytes) {
      fail(what + " brings the scenario and its includes past " + std::to_string(kMaxTotalBytes) + " bytes (16 MiB)");
    }
    std::string text(size, '\0');
    std::size_t got = 0;
    while (got < size) {  // a file that shrinks while read ends early; one that grows is read up to its stat size
      const ssize_t n = ::read(fd, text.data() + got, size - got);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) fail("cannot read " + what + ": " + std::strerror(errno));
      if (n == 0) break;
      got += static_cast<std::size_t>(n);
    }
    text.resize(got);
    bytes += got;
    return text;
  }

  ConfigNode load(const fs::path& path, const ConfigNode* included_from) {
    std::error_code ec;
    fs::path canonical = fs::weakly_canonical(path, ec);  // on error (a symlink loop) read_file says why
    if (ec) canonical = fs::absolute(path).lexically_normal();
    if (active.count(canonical) != 0) {
      included_from->fail("include cycle: '" + path.string() + "' includes itself");
    }
    const std::string text = read_file(path, included_from);
    active.insert(canonical);
    auto file = std::make_shared<const std::string>(path.string());
    ConfigNode out = load_text(text, file, path.parent_path());
    active.erase(canonical);
    return out;
  }
};

ConfigNode ConfigNode::load_file(const std::string& path, const IncludePath& include_path) {
  NodeBuilder builder{include_path, {}};
  return builder.load(fs::path(path), nullptr);
}

ConfigNode ConfigNode::parse(const std::string& text, const std::string& name, const IncludePath& include_path) {
  NodeBuilder builder{include_path, {}};
  return builder.load_text(text, std::make_shared<const std::string>(name), fs::current_path());
}

}  // namespace dobcsim::config
