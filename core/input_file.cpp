#include "core/input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <yaml-cpp/yaml.h>

#include <cctype>
#include <cerrno>
#include <sstream>
#include <set>
#include <system_error>

namespace trotlab {

namespace fs = std::filesystem;

namespace {
std::string sizeText(std::size_t bytes) {
  return bytes >= (std::size_t{1} << 20) ? std::to_string(bytes >> 20) + " MiB"
                                         : std::to_string(bytes) + " bytes";
}
}  // namespace

std::string readInputFile(const fs::path& path, const std::string& what, std::size_t max_bytes) {
  const std::string name = what + ": '" + path.string() + "'";
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    throw InputError(name + ": cannot read it (" +
                     std::error_code(errno, std::generic_category()).message() + ")");
  }
  if (!S_ISREG(st.st_mode)) {
    throw InputError(name + " is " + (S_ISDIR(st.st_mode) ? "a directory" : "not a regular file") +
                     " (only regular files are read)");
  }
  if (static_cast<std::size_t>(st.st_size) > max_bytes) {
    throw InputError(name + " has " + sizeText(static_cast<std::size_t>(st.st_size)) +
                     ", more than the " + sizeText(max_bytes) + " allowed");
  }
  // O_NONBLOCK: should the file be swapped for a FIFO after the check, open does not block.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) {
    throw InputError(name + ": cannot read it (" +
                     std::error_code(errno, std::generic_category()).message() + ")");
  }
  std::string text;
  char buf[65536];
  while (true) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int e = errno;
      ::close(fd);
      throw InputError(name + ": read failed (" +
                       std::error_code(e, std::generic_category()).message() + ")");
    }
    if (n == 0) break;
    text.append(buf, static_cast<std::size_t>(n));
    if (text.size() > max_bytes) {
      ::close(fd);
      throw InputError(name + " is larger than the " + sizeText(max_bytes) + " allowed");
    }
  }
  ::close(fd);
  return text;
}

void checkXmlNesting(const std::string& text, const std::string& what, int max_depth) {
  int depth = 0;
  const std::size_t n = text.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (text[i] != '<') continue;
    auto skipPast = [&](const char* end) {
      const std::size_t e = text.find(end, i);
      i = (e == std::string::npos) ? n : e + std::char_traits<char>::length(end) - 1;
    };
    if (text.compare(i, 4, "<!--") == 0) { skipPast("-->"); continue; }
    if (text.compare(i, 9, "<![CDATA[") == 0) { skipPast("]]>"); continue; }
    if (text.compare(i, 2, "<?") == 0 || text.compare(i, 2, "<!") == 0) { skipPast(">"); continue; }
    if (text.compare(i, 2, "</") == 0) {
      --depth;
      skipPast(">");
      continue;
    }
    // An opening tag: find its end, honouring quoted attribute values.
    char quote = 0;
    std::size_t j = i + 1;
    for (; j < n; ++j) {
      const char c = text[j];
      if (quote) {
        if (c == quote) quote = 0;
      } else if (c == '"' || c == '\'') {
        quote = c;
      } else if (c == '>') {
        break;
      }
    }
    const bool self_closing = j < n && j > i + 1 && text[j - 1] == '/';
    if (!self_closing && ++depth > max_depth) {
      throw InputError(what + ": XML elements nest deeper than " + std::to_string(max_depth) +
                       " levels");
    }
    i = j;
  }
}

namespace {
/// Flow collections ([...], {...}) nested deeper than max_depth, outside quotes and comments.
void checkYamlFlowNesting(const std::string& text, const std::string& what, int max_depth) {
  int depth = 0;
  char quote = 0;
  bool comment = false;
  char prev = '\n';
  for (const char c : text) {
    if (comment) {
      if (c == '\n') comment = false;
    } else if (quote) {
      if (c == quote) quote = 0;
    } else if (c == '#' && (prev == ' ' || prev == '\t' || prev == '\n')) {
      comment = true;
    } else if ((c == '"' || c == '\'') && (depth > 0 || prev == ' ' || prev == '\n' ||
                                           prev == ':' || prev == '-')) {
      quote = c;
    } else if (c == '[' || c == '{') {
      if (++depth > max_depth) {
        throw InputError(what + ": YAML collections nest deeper than " +
                         std::to_string(max_depth) + " levels");
      }
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
    prev = c;
  }
}
/// yaml-cpp keeps the first of two equal keys silently; a config must not say a thing twice.
void checkUniqueKeys(const YAML::Node& node, const std::string& name, int depth = 0) {
  // Also bounds block nesting, and aliases that refer to themselves (&a [*a]).
  if (depth > kMaxNesting) {
    throw InputError(name + ": YAML nests deeper than " + std::to_string(kMaxNesting) +
                     " levels (or an alias refers to itself)");
  }
  if (node.IsMap()) {
    std::set<std::string> seen;
    for (const auto& kv : node) {
      const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : std::string("(a collection)");
      if (!seen.insert(key).second) {
        const auto mark = kv.first.Mark();
        throw InputError(name + ": key '" + key + "' appears twice in one map (line " +
                         std::to_string(mark.line + 1) + ")");
      }
      checkUniqueKeys(kv.second, name, depth + 1);
    }
  } else if (node.IsSequence()) {
    for (const auto& item : node) checkUniqueKeys(item, name, depth + 1);
  }
}
}  // namespace

YAML::Node loadYamlFile(const fs::path& path, const std::string& what, std::size_t max_bytes) {
  const std::string text = readInputFile(path, what, max_bytes);
  const std::string name = what + ": '" + path.string() + "'";
  checkYamlFlowNesting(text, name, kMaxNesting);
  // Documents are counted from their markers: yaml-cpp's LoadAll never returns on some
  // malformed input (a stray ',' at the top), so only Load (the first document) is used.
  int markers = 0;
  bool content = false, content_after_end = false, ended = false;
  int line_no = 0, second_at = 0;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const bool start = line.rfind("---", 0) == 0 && (line.size() == 3 || std::isspace(static_cast<unsigned char>(line[3])));
    const bool end = line.rfind("...", 0) == 0 && (line.size() == 3 || std::isspace(static_cast<unsigned char>(line[3])));
    const std::size_t first = line.find_first_not_of(" \t");
    const bool blank = first == std::string::npos || line[first] == '#';
    if (start) {
      if (content || ++markers > 1) {
        if (!second_at) second_at = line_no;
      }
      continue;
    }
    if (end) {
      ended = true;
      continue;
    }
    if (!blank) {
      content = true;
      if (ended && !second_at) content_after_end = true, second_at = line_no;
    }
  }
  if (second_at || content_after_end) {
    throw InputError(name + " holds a second YAML document (line " + std::to_string(second_at) +
                     "; one document is allowed)");
  }
  YAML::Node doc;
  try {
    doc = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(name + " is not valid YAML: " + e.what());
  }
  if (!doc || doc.IsNull()) {
    // yaml-cpp takes some junk (a stray ',') for an empty document.
    std::istringstream again(text);
    while (std::getline(again, line)) {
      const std::size_t first = line.find_first_not_of(" \t\r");
      if (first == std::string::npos || line[first] == '#') continue;
      const std::string t = line.substr(first, line.find_last_not_of(" \t\r") - first + 1);
      if (t == "---" || t == "..." || t == "~" || t == "null" || t == "Null" || t == "NULL") continue;
      throw InputError(name + " is not valid YAML: '" + t + "' is no value");
    }
    return YAML::Node();
  }
  checkUniqueKeys(doc, name);
  return doc;
}

}  // namespace trotlab
