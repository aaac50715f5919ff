#include "model_files.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstring>
#include <map>
#include <set>
#include <utility>

#include "fnv1a.h"
#include "mujoco_plant.h"

namespace wmr {

namespace {

constexpr auto npos = std::string::npos;

// The bytes of the regular file `path`, opened without blocking (a FIFO never hangs); false and
// why when it cannot be read.
bool ReadFile(const std::string& path, std::string& out, std::string& why) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    why = std::strerror(errno);
    return false;
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    why = "not a regular file";
    return false;
  }
  out.clear();
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) why = std::strerror(errno);
    if (n <= 0) break;
    out.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return why.empty();
}

std::string Unescape(const std::string& v) {
  static const std::pair<const char*, char> kEntities[] = {
      {"&amp;", '&'}, {"&lt;", '<'}, {"&gt;", '>'}, {"&quot;", '"'}, {"&apos;", '\''}};
  std::string out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    bool replaced = false;
    for (const auto& [entity, c] : kEntities)
      if (v.compare(i, std::strlen(entity), entity) == 0) {
        out += c;
        i += std::strlen(entity) - 1;
        replaced = true;
        break;
      }
    if (!replaced) out += v[i];
  }
  return out;
}

struct Tag {
  std::string name;
  std::map<std::string, std::string> attrs;
};

// The attributes of the start tag at xml[i] (just past its name), up to its '>'.
void ReadAttributes(const std::string& xml, std::size_t& i, Tag& tag) {
  auto space = [&] {
    while (i < xml.size() && std::isspace(static_cast<unsigned char>(xml[i]))) ++i;
  };
  for (;;) {
    space();
    if (i >= xml.size() || xml[i] == '>' || xml[i] == '/') return;
    std::string key;
    while (i < xml.size() && !std::isspace(static_cast<unsigned char>(xml[i])) && xml[i] != '=' && xml[i] != '>' &&
           xml[i] != '/')
      key += xml[i++];
    space();
    if (i >= xml.size() || xml[i] != '=') return;  // not well-formed: MuJoCo refuses it anyway
    ++i;
    space();
    if (i >= xml.size() || (xml[i] != '"' && xml[i] != '\'')) return;
    const std::size_t end = xml.find(xml[i], i + 1);
    if (end == npos) return;
    tag.attrs[key] = Unescape(xml.substr(i + 1, end - i - 1));
    i = end + 1;
  }
}

// The start tags of an XML text in order; comments, CDATA, declarations and end tags skipped.
std::vector<Tag> StartTags(const std::string& xml) {
  std::vector<Tag> tags;
  std::size_t i = 0;
  auto skip_past = [&](const char* end) {
    const std::size_t at = xml.find(end, i);
    i = at == npos ? xml.size() : at + std::strlen(end);
  };
  while ((i = xml.find('<', i)) != npos) {
    if (xml.compare(i, 4, "<!--") == 0) {
      skip_past("-->");
    } else if (xml.compare(i, 9, "<![CDATA[") == 0) {
      skip_past("]]>");
    } else if (xml.compare(i, 2, "<?") == 0) {
      skip_past("?>");
    } else if (xml.compare(i, 2, "<!") == 0 || xml.compare(i, 2, "</") == 0) {
      skip_past(">");
    } else {
      Tag tag;
      for (++i; i < xml.size() && !std::isspace(static_cast<unsigned char>(xml[i])) && xml[i] != '>' && xml[i] != '/'; ++i)
        tag.name += xml[i];
      ReadAttributes(xml, i, tag);
      skip_past(">");
      tags.push_back(std::move(tag));
    }
  }
  return tags;
}

// mjuu_makefullname of MuJoCo 2.2: an absolute file as it is, else below an absolute `dir`, else
// below the model file's folder and `dir`.
std::string FullName(const std::string& model_dir, const std::string& dir, const std::string& file) {
  if (!file.empty() && file[0] == '/') return file;
  const std::string d = dir.empty() || dir.back() == '/' ? dir : dir + "/";
  return !d.empty() && d[0] == '/' ? d + file : model_dir + d + file;
}

struct Scan {
  std::string model_dir;  // with its trailing '/', or empty
  std::vector<std::pair<ModelFile, std::string>> files;  // with their bytes
  std::set<std::string> seen;
  std::string meshdir, texturedir;
  bool strippath = false;
  std::vector<std::pair<std::string, bool>> assets;  // file as written, under meshdir (else texturedir)
};

void ScanFile(Scan& scan, const std::string& name, const std::string& path) {
  if (!scan.seen.insert(path).second) return;
  std::string text, why;
  if (!ReadFile(path, text, why))
    throw ModelError("plant.model", path + ": cannot read the model" + (scan.files.empty() ? "" : "'s include") + ": " + why,
                     ModelError::Cause::kEnvironment);
  scan.files.push_back({{name, path, true}, std::string()});
  const std::size_t at = scan.files.size() - 1;
  for (const Tag& t : StartTags(text)) {
    auto attr = [&](const char* key) {
      const auto it = t.attrs.find(key);
      return it == t.attrs.end() ? std::string() : it->second;
    };
    if (t.name == "include" && !attr("file").empty()) {
      ScanFile(scan, attr("file"), FullName(scan.model_dir, "", attr("file")));
    } else if (t.name == "compiler") {
      if (t.attrs.count("meshdir")) scan.meshdir = attr("meshdir");
      if (t.attrs.count("texturedir")) scan.texturedir = attr("texturedir");
      if (t.attrs.count("strippath")) scan.strippath = attr("strippath") == "true";
    } else if ((t.name == "mesh" || t.name == "skin" || t.name == "hfield") && !attr("file").empty()) {
      scan.assets.push_back({attr("file"), true});
    } else if (t.name == "texture") {
      for (const char* k : {"file", "fileright", "fileleft", "fileup", "filedown", "filefront", "fileback"})
        if (!attr(k).empty()) scan.assets.push_back({attr(k), false});
    }
  }
  scan.files[at].second = std::move(text);
}

std::string BaseName(const std::string& p) {
  const auto slash = p.find_last_of('/');
  return slash == npos ? p : p.substr(slash + 1);
}

Scan ScanModel(const std::string& path) {
  Scan scan;
  const auto slash = path.find_last_of('/');
  scan.model_dir = slash == npos ? "" : path.substr(0, slash + 1);
  ScanFile(scan, BaseName(path), path);
  for (const auto& [file, mesh] : scan.assets) {
    const std::string name = scan.strippath ? BaseName(file) : file;
    const std::string full = FullName(scan.model_dir, mesh ? scan.meshdir : scan.texturedir, name);
    if (!scan.seen.insert(full).second) continue;
    std::string bytes, why;
    const bool found = ReadFile(full, bytes, why);
    scan.files.push_back({{name, full, found}, found ? std::move(bytes) : std::string()});
  }
  return scan;
}

}  // namespace

std::vector<ModelFile> ModelFiles(const std::string& path) {
  std::vector<ModelFile> files;
  for (auto& [file, bytes] : ScanModel(path).files) files.push_back(std::move(file));
  return files;
}

std::string ModelIdentity(const std::string& path) {
  Fnv1a64 h;
  for (const auto& [file, bytes] : ScanModel(path).files) {  // each part with its length: unambiguous
    h.Add(std::to_string(file.name.size()) + ":").Add(file.name);
    if (file.found) h.Add(std::to_string(bytes.size()) + ":").Add(bytes);
    else h.Add("-");
  }
  return h.Hex();
}

}  // namespace wmr
