// The files a model is compiled from (model_files.h): what a sweep's identity hashes.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "model_files.h"
#include "mujoco_plant.h"
#include "test_support.h"

namespace wmr {
namespace {

using test::SourcePath;
using test::TempDir;

void Write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

// The files' paths below `dir` (the built-in model's: their file names).
std::vector<std::string> Names(const std::vector<ModelFile>& files, const std::string& dir = "") {
  std::vector<std::string> names;
  for (const auto& f : files)
    names.push_back(dir.empty() ? std::filesystem::path(f.path).filename().string() : f.path.substr(dir.size() + 1));
  return names;
}

TEST(ModelFiles, TheBuiltInModelAndItsInclude) {
  EXPECT_EQ(Names(ReadModelFiles(SourcePath("models/scene.xml"))), (std::vector<std::string>{"scene.xml", "wmr3.xml"}));
}

TEST(ModelFiles, NestedIncludesAndAssetsAsMujocoResolvesThem) {
  const std::string d = TempDir("model-files");
  // includes resolve against the model file's folder, nested ones too; a comment is no include
  Write(d + "/main.xml",
        "<mujoco><!-- <include file=\"old.xml\"/> --><compiler meshdir=\"meshes\" texturedir='tex/'/>"
        "<include file=\"sub/a.xml\"/><asset><texture name=\"t\" type=\"cube\" fileright=\"r.png\" file=\"t&amp;1.png\"/>"
        "</asset></mujoco>");
  std::filesystem::create_directories(d + "/sub");
  std::filesystem::create_directories(d + "/meshes");
  Write(d + "/sub/a.xml", "<mujoco><include file='b.xml'/><asset><mesh name='m' file='wheel.stl'/></asset></mujoco>");
  Write(d + "/b.xml", "<mujoco/>");
  Write(d + "/meshes/wheel.stl", "solid");
  // the textures do not exist: MuJoCo names them when it compiles
  EXPECT_EQ(Names(ReadModelFiles(d + "/main.xml"), d),
            (std::vector<std::string>{"main.xml", "sub/a.xml", "b.xml", "meshes/wheel.stl"}));
}

TEST(ModelFiles, IdentityChangesWithAnyFileAndOnlyThen) {
  const std::string d = TempDir("model-files");
  Write(d + "/main.xml", "<mujoco><include file=\"inc.xml\"/></mujoco>");
  Write(d + "/inc.xml", "<mujoco/>");
  const std::string before = ModelIdentity(d + "/main.xml");
  EXPECT_EQ(ModelIdentity(d + "/main.xml"), before);
  Write(d + "/inc.xml", "<mujoco> </mujoco>");
  EXPECT_NE(ModelIdentity(d + "/main.xml"), before);
}

TEST(ModelFiles, AnIncludeThatCannotBeReadIsTheEnvironments) {
  const std::string d = TempDir("model-files");
  Write(d + "/main.xml", "<mujoco><include file=\"gone.xml\"/></mujoco>");
  try {
    ReadModelFiles(d + "/main.xml");
    FAIL() << "a missing include was read";
  } catch (const ModelError& e) {
    EXPECT_EQ(e.cause(), ExternalError::Cause::kEnvironment);
    EXPECT_NE(std::string(e.what()).find("gone.xml"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace wmr
