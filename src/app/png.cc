#include "png.h"

#include <zlib.h>

#include <stdexcept>
#include <vector>

namespace wmr {

namespace {
void Put32(std::string& out, unsigned long v) {
  for (int s = 24; s >= 0; s -= 8) out += static_cast<char>((v >> s) & 0xff);
}

void Chunk(std::string& out, const char type[4], const std::string& data) {
  Put32(out, data.size());
  const std::string body = std::string(type, 4) + data;
  out += body;
  Put32(out, crc32(0, reinterpret_cast<const Bytef*>(body.data()), body.size()));
}
}  // namespace

std::string EncodePng(const unsigned char* rgb, int width, int height) {
  const std::size_t row = static_cast<std::size_t>(width) * 3;
  std::vector<unsigned char> raw;  // each row after filter type 0 (none)
  raw.reserve((row + 1) * height);
  for (int r = 0; r < height; ++r) {
    raw.push_back(0);
    raw.insert(raw.end(), rgb + r * row, rgb + (r + 1) * row);
  }
  uLongf size = compressBound(raw.size());
  std::string z(size, '\0');
  if (compress2(reinterpret_cast<Bytef*>(z.data()), &size, raw.data(), raw.size(), 6) != Z_OK)
    throw std::runtime_error("png: compression failed");
  z.resize(size);
  std::string ihdr;
  Put32(ihdr, width);
  Put32(ihdr, height);
  ihdr += std::string("\x08\x02\x00\x00\x00", 5);  // 8 bits, RGB, deflate, no filter, no interlace
  std::string out = "\x89PNG\r\n\x1a\n";
  Chunk(out, "IHDR", ihdr);
  Chunk(out, "IDAT", z);
  Chunk(out, "IEND", "");
  return out;
}

}  // namespace wmr
