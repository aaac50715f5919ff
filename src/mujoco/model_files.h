// The files a MuJoCo model reads, read by wmr and handed to MuJoCo's compiler in memory (a
// virtual file system), so the compiler opens none of them itself: a FIFO, device or directory
// named by the model, one of its <include>s or an asset (mesh, texture, height field, skin)
// fails at once, naming it, instead of blocking the process.
#pragma once

#include <string>
#include <vector>

#include "mujoco_plant.h"  // UniqueMjModel, ModelError

namespace wmr {

struct ModelFile {
  std::string path;  // as MuJoCo 2.2 resolves it
  std::string role;  // "model", "include", "asset"
  std::string text;
};

// The model file `path`, every <include> (MuJoCo 2.2 takes each include's file against the
// folder of the model named on the command line, nested ones too) and every existing asset file
// an element names (file, fileright, ..., filename attributes; against that folder and the
// compiler's meshdir and texturedir). Throws ModelError naming the file that is not a regular
// file, or the XML error.
std::vector<ModelFile> ReadModelFiles(const std::string& path);

// Compiles the model at `path` from `files` (ReadModelFiles). Throws ModelError.
// (A model file or include that is missing or unreadable is the environment's ModelError: moved
// away, an editor's rewrite; one that is not a regular file, or bad XML, is the input's.)
UniqueMjModel CompileModelFiles(const std::string& path, const std::vector<ModelFile>& files);

// FNV-1a 64 (hex) over the path and the bytes of each file, in order: a change detector of
// everything a model is compiled from, for a sweep's identity (a model edited between two shards,
// or between a sweep and its resume, is another definition).
std::string ModelIdentity(const std::vector<ModelFile>& files);
std::string ModelIdentity(const std::string& path);  // of ReadModelFiles(path); throws as it

}  // namespace wmr
