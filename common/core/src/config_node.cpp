#include "dobcsim/config/config_node.h"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/yaml.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <set>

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
}  // namespace

struct NodeBuilder {
  std::set<fs::path> active;  // files being loaded, for cycle detection
  std::size_t nodes = 0;      // values converted so far, aliases expanded (kMaxNodes)
  std::size_t bytes = 0;      // bytes read so far, includes too (kMaxTotalBytes)

  static std::string child_path(const std::string& parent, const std::string& key) {
    return parent.empty() ? key : parent + "." + key;
  }

  ConfigNode convert(const YAML::Node& y, const std::shared_ptr<const std::string>& file, const std::string& path, int depth = 0) {
    ConfigNode n;
    n.where_ = SourceLocation{file, y.Mark().line + 1, y.Mark().column + 1};
    n.path_ = path;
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
      throw ConfigError(SourceLocation{file, e.mark.line + 1, e.mark.column + 1}, "", "malformed YAML: " + e.msg);
    }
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
    for (const ConfigNode* f : files) merge(merged, load(dir / f->text_, f));
    ConfigNode own = doc;
    std::erase_if(own.entries_, [](const auto& kv) { return kv.first == "include"; });
    merge(merged, own);
    return merged;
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

ConfigNode ConfigNode::load_file(const std::string& path) {
  NodeBuilder builder;
  return builder.load(fs::path(path), nullptr);
}

ConfigNode ConfigNode::parse(const std::string& text, const std::string& name) {
  NodeBuilder builder;
  return builder.load_text(text, std::make_shared<const std::string>(name), fs::current_path());
}

}  // namespace dobcsim::config
