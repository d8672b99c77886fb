// The PNG encoder of the figures: 8-bit RGB rows, filter "Up", fast deflate (zlib). Several
// times faster than the pngcairo driver's encoder (which dominated the time of a figure); files
// about 10 % larger.
#pragma once

#include <string>
#include <vector>

namespace wheelset::cli::png {

// The PNG file of a width × height image whose rows of `rgb` (3 bytes a pixel, top row first)
// follow each other. Throws std::runtime_error if zlib fails.
std::string encode_png(int width, int height, const std::vector<unsigned char>& rgb);

}  // namespace wheelset::cli::png
