// VideoEncoder's writer thread: what reaches ffmpeg is every frame, in order, byte for byte,
// though the caller reuses its buffer at once; an ffmpeg that stops reading is an error that
// leaves no file, and so is one that writes nothing; a stop request ends a wait on an ffmpeg
// that hangs, killing it. ffmpeg is replaced (WMR_FFMPEG) by a script that stores its input raw.
#include <gtest/gtest.h>
#include <stdlib.h>
#include <sys/stat.h>

#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include "encoder.h"
#include "runner.h"
#include "test_support.h"

namespace wmr {
namespace {

namespace fs = std::filesystem;

// A script in dir that acts as ffmpeg: runs `body` with $out the output file (the last argument).
std::string FakeFfmpeg(const std::string& dir, const std::string& name, const std::string& body) {
  const std::string path = dir + "/" + name;
  std::ofstream(path) << "#!/bin/sh\nfor a; do out=\"$a\"; done\n" << body << "\n";
  ::chmod(path.c_str(), 0755);
  return path;
}

TEST(Encoder, EveryFrameReachesFfmpegInOrder) {
  const std::string dir = test::TempDir("encoder");
  ::setenv("WMR_FFMPEG", FakeFfmpeg(dir, "raw", "exec cat > \"$out\"").c_str(), 1);
  const int w = 64, h = 48, frames = 3 * VideoEncoder::kQueue + 2;  // more than the queue holds
  const std::size_t bytes = static_cast<std::size_t>(w) * h * 3;
  std::vector<unsigned char> frame(bytes), expected;
  {
    VideoEncoder enc(dir + "/v.mp4", w, h, 10, 23);
    for (int k = 0; k < frames; ++k) {
      for (std::size_t i = 0; i < bytes; ++i) frame[i] = static_cast<unsigned char>(k * 31 + i % 251);
      enc.Write(frame.data());  // the same buffer, overwritten at once
      expected.insert(expected.end(), frame.begin(), frame.end());
    }
    enc.Finish();
    EXPECT_EQ(enc.frames(), frames);
  }
  ::unsetenv("WMR_FFMPEG");
  std::ifstream in(dir + "/v.mp4", std::ios::binary);
  const std::vector<unsigned char> got((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(got.size(), expected.size());
  EXPECT_TRUE(got == expected);
  for (const auto& e : fs::directory_iterator(dir)) EXPECT_EQ(e.path().string().find("partial"), std::string::npos);
}

TEST(Encoder, FfmpegThatStopsReadingIsAnErrorAndLeavesNoFile) {
  const std::string dir = test::TempDir("encoder");
  // reads one frame's worth, then exits with an error
  ::setenv("WMR_FFMPEG", FakeFfmpeg(dir, "dies", "head -c 9216 > /dev/null; exit 3").c_str(), 1);
  std::vector<unsigned char> frame(64 * 48 * 3, 7);
  bool threw = false;
  try {
    VideoEncoder enc(dir + "/v.mp4", 64, 48, 10, 23);
    for (int k = 0; k < 200; ++k) enc.Write(frame.data());
    enc.Finish();
  } catch (const VideoError&) {
    threw = true;
  }
  ::unsetenv("WMR_FFMPEG");
  EXPECT_TRUE(threw);
  EXPECT_FALSE(fs::exists(dir + "/v.mp4"));
  for (const auto& e : fs::directory_iterator(dir)) EXPECT_EQ(e.path().string().find("partial"), std::string::npos);
}

void ExpectNoVideo(const std::string& dir) {
  EXPECT_FALSE(fs::exists(dir + "/v.mp4"));
  for (const auto& e : fs::directory_iterator(dir)) EXPECT_EQ(e.path().string().find("partial"), std::string::npos);
}

TEST(Encoder, FfmpegThatWritesNothingIsAnError) {
  const std::string dir = test::TempDir("encoder");
  ::setenv("WMR_FFMPEG", FakeFfmpeg(dir, "eats", "cat > /dev/null").c_str(), 1);
  std::vector<unsigned char> frame(64 * 48 * 3, 7);
  std::string what;
  try {
    VideoEncoder enc(dir + "/v.mp4", 64, 48, 10, 23);
    for (int k = 0; k < 5; ++k) enc.Write(frame.data());
    enc.Finish();
  } catch (const VideoError& e) {
    what = e.what();
  }
  ::unsetenv("WMR_FFMPEG");
  EXPECT_NE(what.find("wrote nothing"), std::string::npos) << what;
  ExpectNoVideo(dir);
}

TEST(Encoder, StopRequestEndsTheWaitOnAHungFfmpegAndKillsIt) {
  const std::string dir = test::TempDir("encoder");
  // never reads: Write blocks once the pipe and the queue are full
  ::setenv("WMR_FFMPEG", FakeFfmpeg(dir, "hangs", "echo $$ > \"${0%/*}/pid\"; exec sleep 40").c_str(), 1);
  std::vector<unsigned char> frame(64 * 48 * 3, 7);
  std::string what;
  std::thread stopper([] {
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    RequestStop(SIGINT);
  });
  const auto t0 = std::chrono::steady_clock::now();
  try {
    VideoEncoder enc(dir + "/v.mp4", 64, 48, 10, 23);
    for (int k = 0; k < 10000; ++k) enc.Write(frame.data());  // far more than the pipe holds
    enc.Finish();
  } catch (const VideoError& e) {
    what = e.what();
  }
  stopper.join();
  ClearStop();
  ::unsetenv("WMR_FFMPEG");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_NE(what.find("interrupted"), std::string::npos) << what;
  EXPECT_LT(seconds, 10.0);  // against a 40 s hang: the stop was seen, not waited out
  std::ifstream pid_file(dir + "/pid");
  pid_t pid = -1;
  pid_file >> pid;
  ASSERT_GT(pid, 0);
  EXPECT_NE(::kill(pid, 0), 0);  // killed and reaped
  fs::remove(dir + "/pid");
  ExpectNoVideo(dir);
}

}  // namespace
}  // namespace wmr
