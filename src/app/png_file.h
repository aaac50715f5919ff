// PNG files of RGB pictures (libpng), for `wmr view --screenshot`.
#pragma once

#include <string>

namespace wmr {

// The PNG bytes of width * height * 3 bytes of RGB, top row first.
std::string EncodePng(const unsigned char* rgb, int width, int height);

}  // namespace wmr
