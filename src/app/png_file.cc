#include "png_file.h"

#include <png.h>

#include <stdexcept>

namespace wmr {

std::string EncodePng(const unsigned char* rgb, int width, int height) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  image.width = static_cast<png_uint_32>(width);
  image.height = static_cast<png_uint_32>(height);
  image.format = PNG_FORMAT_RGB;
  png_alloc_size_t size = 0;  // libpng's simplified API: size first, then the bytes
  if (!png_image_write_to_memory(&image, nullptr, &size, 0, rgb, 0, nullptr))
    throw std::runtime_error(std::string("png: ") + image.message);
  std::string out(size, '\0');
  if (!png_image_write_to_memory(&image, out.data(), &size, 0, rgb, 0, nullptr))
    throw std::runtime_error(std::string("png: ") + image.message);
  out.resize(size);
  return out;
}

}  // namespace wmr
