// The tree walker under --force and the staging folders: links are removed, never followed;
// what is not a plain file or directory is named. Mount points are covered by
// output_safety_test.sh (a real bind mount needs root).
#include "file_tree.h"
#include "safe_output.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;

namespace {

class FileTree : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string tmpl = (fs::temp_directory_path() / "wmr-file-tree-XXXXXX").string();
    ASSERT_NE(::mkdtemp(tmpl.data()), nullptr);
    root_ = tmpl;
    fs::create_directories(root_ / "out/a/b");
    fs::create_directories(root_ / "outside");
    std::ofstream(root_ / "out/a/b/file.txt") << "wmr's";
    std::ofstream(root_ / "outside/precious.txt") << "the user's";
  }
  void TearDown() override { fs::remove_all(root_); }
  fs::path root_;
};

TEST_F(FileTree, PlainTreeIsWmrsAndRemovedWhole) {
  EXPECT_EQ(wmr::ForeignEntry(root_ / "out"), "");
  EXPECT_EQ(wmr::RemoveTree(root_ / "out"), "");
  EXPECT_FALSE(fs::exists(root_ / "out"));
  EXPECT_EQ(wmr::RemoveTree(root_ / "out"), "") << "nothing there is not an error";
}

TEST_F(FileTree, LinkIsNamedAndRemovedNeverFollowed) {
  fs::create_directory_symlink(root_ / "outside", root_ / "out/a/link");
  EXPECT_NE(wmr::ForeignEntry(root_ / "out").find("out/a/link (a symbolic link)"), std::string::npos);
  EXPECT_EQ(wmr::RemoveTree(root_ / "out"), "");
  EXPECT_FALSE(fs::exists(root_ / "out"));
  EXPECT_TRUE(fs::exists(root_ / "outside/precious.txt"));
}

TEST_F(FileTree, LinkAsTheTreeItselfIsRemovedNotItsTarget) {
  fs::create_directory_symlink(root_ / "outside", root_ / "link");
  EXPECT_EQ(wmr::RemoveTree(root_ / "link"), "");
  EXPECT_FALSE(fs::exists(fs::symlink_status(root_ / "link")));
  EXPECT_TRUE(fs::exists(root_ / "outside/precious.txt"));
}

TEST_F(FileTree, FifoIsNamed) {
  ASSERT_EQ(::mkfifo((root_ / "out/a/pipe").c_str(), 0600), 0);
  EXPECT_NE(wmr::ForeignEntry(root_ / "out").find("out/a/pipe (a FIFO)"), std::string::npos);
}

TEST_F(FileTree, DeeperThanWmrWritesIsNamed) {
  fs::path p = root_ / "out";
  for (int i = 0; i <= wmr::kMaxTreeDepth; ++i) p /= "d";
  fs::create_directories(p);
  EXPECT_NE(wmr::ForeignEntry(root_ / "out").find("deeper than"), std::string::npos);
}

// Paths are compared component by component: "..s0" is a name inside its parent, "bc" is not
// inside "b", and a trailing separator changes nothing.
TEST(PathsOverlap, ComparesComponentByComponent) {
  EXPECT_TRUE(wmr::PathsOverlap("/t", "/t/..s0"));
  EXPECT_TRUE(wmr::PathsOverlap("/o1/..merged", "/o1"));
  EXPECT_TRUE(wmr::PathsOverlap("/a/b/", "/a/b"));
  EXPECT_TRUE(wmr::PathsOverlap("/a/b", "/a/b/"));
  EXPECT_FALSE(wmr::PathsOverlap("/a/b", "/a/bc"));
  EXPECT_FALSE(wmr::PathsOverlap("/a/b/..x", "/a/c"));
}

}  // namespace
