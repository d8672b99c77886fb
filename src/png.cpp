// The PNG encoder of the figures (png.hpp).
#include "png.hpp"

#include <zlib.h>

#include <cstdint>
#include <cstring>
#include <stdexcept>

namespace wheelset::cli::png {

namespace {

void put_u32(std::string& out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8)
    out.push_back(static_cast<char>((v >> shift) & 0xFF));
}

void put_chunk(std::string& out, const char* type, const std::string& data) {
  put_u32(out, static_cast<std::uint32_t>(data.size()));
  const std::size_t start = out.size();
  out.append(type, 4);
  out += data;
  const auto* bytes = reinterpret_cast<const Bytef*>(out.data() + start);
  put_u32(out, static_cast<std::uint32_t>(crc32(0L, bytes, static_cast<uInt>(out.size() - start))));
}

}  // namespace

std::string encode_png(int width, int height, const std::vector<unsigned char>& rgb) {
  const std::size_t stride = static_cast<std::size_t>(width) * 3;
  std::vector<unsigned char> raw(static_cast<std::size_t>(height) * (stride + 1));
  for (std::size_t r = 0; r < static_cast<std::size_t>(height); ++r) {
    unsigned char* row = &raw[r * (stride + 1)];
    const unsigned char* cur = &rgb[r * stride];
    if (r == 0) {
      row[0] = 0;  // none
      std::memcpy(row + 1, cur, stride);
    } else {
      row[0] = 2;  // up
      const unsigned char* up = cur - stride;
      for (std::size_t i = 0; i < stride; ++i)
        row[i + 1] = static_cast<unsigned char>(cur[i] - up[i]);
    }
  }
  uLongf size = compressBound(static_cast<uLong>(raw.size()));
  std::string z(size, '\0');
  if (compress2(reinterpret_cast<Bytef*>(z.data()), &size, raw.data(),
                static_cast<uLong>(raw.size()), 2) != Z_OK)
    throw std::runtime_error("zlib failed");
  z.resize(size);
  std::string header;
  put_u32(header, static_cast<std::uint32_t>(width));
  put_u32(header, static_cast<std::uint32_t>(height));
  header += std::string("\x08\x02\x00\x00\x00", 5);  // 8 bits, RGB, deflate, no interlace
  std::string png("\x89PNG\r\n\x1a\n", 8);
  put_chunk(png, "IHDR", header);
  put_chunk(png, "IDAT", z);
  put_chunk(png, "IEND", "");
  return png;
}

}  // namespace wheelset::cli::png
