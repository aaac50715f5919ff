// The files a MuJoCo model is compiled from, for a sweep's identity: a model edited between two
// shards, or between a sweep and its resume, is another definition.
#pragma once

#include <string>
#include <vector>

namespace wmr {

struct ModelFile {
  std::string name;  // as the model names it (the model file itself: its file name)
  std::string path;  // where MuJoCo 2.2 reads it
  bool found = true; // false: not a readable regular file there
};

// The model file at `path` and what MuJoCo 2.2 reads with it, found by a scan of the XML (comments,
// CDATA and declarations skipped), in document order: every <include file> (nested ones too;
// MuJoCo resolves each against the model file's folder) and every asset file (mesh, skin and
// hfield `file` under compiler/meshdir; texture `file` and its cube faces under texturedir;
// compiler/strippath honoured). Each file once. Throws ModelError (the environment) when the
// model file or an include cannot be read.
std::vector<ModelFile> ModelFiles(const std::string& path);

// FNV-1a 64 (hex) over the name and the bytes of each of ModelFiles(path), in order: a change
// detector of everything the model is compiled from. Throws ModelError as ModelFiles.
std::string ModelIdentity(const std::string& path);

}  // namespace wmr
