// sil/maps/png_io.hpp — PNG reading and writing through libpng (host-only).
// Owns: conversion between PNG files and 8-bit RGB rasters. Never: decodes by hand, throws, or
// aborts on a bad file (libpng errors come back as a message naming the file).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "sil/maps/map_loader.hpp"

namespace rdv::sil::maps {

// 8-bit RGB, row 0 at the top, row-major, 3 bytes per pixel.
struct RgbImage {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::vector<std::uint8_t> rgb;
};

// Reads any PNG libpng understands (grey, palette, RGB, with or without alpha, 8 or 16 bits),
// normalised to 8-bit RGB; alpha is dropped.
Loaded<RgbImage> read_png(const std::string& path);
// Writes an 8-bit RGB PNG (maximum zlib compression). Returns "" or the error message.
std::string write_png(const std::string& path, const RgbImage& image);
// The same PNG as bytes in memory (for embedding in an SVG).
std::string encode_png(const RgbImage& image, std::vector<std::uint8_t>& out);

}  // namespace rdv::sil::maps
