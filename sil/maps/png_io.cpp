// sil/maps/png_io.cpp — libpng wrappers. libpng reports errors by longjmp; every libpng call is
// made inside a function that owns its setjmp and whose locals are trivially destructible.
#include "sil/maps/png_io.hpp"

#include <png.h>

#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstring>

namespace rdv::sil::maps {
namespace {

struct ErrorBox {
  char message[256] = {};
};

void on_error(png_structp png, png_const_charp msg) {
  auto* box = static_cast<ErrorBox*>(png_get_error_ptr(png));
  if (box != nullptr) std::snprintf(box->message, sizeof box->message, "%s", msg);
  png_longjmp(png, 1);
}
void on_warning(png_structp, png_const_charp) {}

// Decodes into *out. Returns false with box->message set on a libpng error. Only pointers and
// PODs live across setjmp, and none is modified after it (so none needs to be volatile).
bool decode(FILE* f, ErrorBox* box, std::vector<std::uint8_t>* out, std::uint32_t* w_out, std::uint32_t* h_out) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, box, on_error, on_warning);
  if (png == nullptr) {
    std::snprintf(box->message, sizeof box->message, "libpng: out of memory");
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (info == nullptr || setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    if (box->message[0] == '\0') std::snprintf(box->message, sizeof box->message, "libpng: cannot decode");
    return false;
  }
  png_init_io(png, f);
  png_read_info(png, info);
  const png_uint_32 w = png_get_image_width(png, info);
  const png_uint_32 h = png_get_image_height(png, info);
  const int color = png_get_color_type(png, info);
  const int depth = png_get_bit_depth(png, info);
  if (depth == 16) png_set_strip_16(png);
  if (color == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if ((color == PNG_COLOR_TYPE_GRAY || color == PNG_COLOR_TYPE_GRAY_ALPHA) && depth < 8)
    png_set_expand_gray_1_2_4_to_8(png);
  if (png_get_valid(png, info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(png);
  if (color == PNG_COLOR_TYPE_GRAY || color == PNG_COLOR_TYPE_GRAY_ALPHA) png_set_gray_to_rgb(png);
  png_set_strip_alpha(png);
  const int passes = png_set_interlace_handling(png);
  png_read_update_info(png, info);
  if (png_get_rowbytes(png, info) != static_cast<png_size_t>(w) * 3u) {
    std::snprintf(box->message, sizeof box->message, "unexpected row layout after conversion to RGB");
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  out->assign(static_cast<std::size_t>(w) * h * 3u, 0);
  for (int pass = 0; pass < passes; ++pass) {
    for (png_uint_32 y = 0; y < h; ++y) png_read_row(png, out->data() + static_cast<std::size_t>(y) * w * 3u, nullptr);
  }
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  *w_out = w;
  *h_out = h;
  return true;
}

struct MemSink {
  std::vector<std::uint8_t>* bytes;
};
void mem_write(png_structp png, png_bytep data, png_size_t n) {
  auto* sink = static_cast<MemSink*>(png_get_io_ptr(png));
  sink->bytes->insert(sink->bytes->end(), data, data + n);
}
void mem_flush(png_structp) {}

bool encode(const RgbImage* img, FILE* f, MemSink* sink, ErrorBox* box) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, box, on_error, on_warning);
  if (png == nullptr) {
    std::snprintf(box->message, sizeof box->message, "libpng: out of memory");
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (info == nullptr || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    if (box->message[0] == '\0') std::snprintf(box->message, sizeof box->message, "libpng: cannot encode");
    return false;
  }
  if (f != nullptr) {
    png_init_io(png, f);
  } else {
    png_set_write_fn(png, sink, mem_write, mem_flush);
  }
  png_set_compression_level(png, 9);
  png_set_IHDR(png, info, img->width, img->height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (std::uint32_t y = 0; y < img->height; ++y) {
    png_write_row(png, const_cast<png_bytep>(img->rgb.data() + static_cast<std::size_t>(y) * img->width * 3u));
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

Loaded<RgbImage> read_png(const std::string& path) {
  using R = Loaded<RgbImage>;
  FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) return R::failure(path + ": cannot open (" + std::strerror(errno) + ")");
  unsigned char sig[8] = {};
  const std::size_t got = std::fread(sig, 1, sizeof sig, f);
  if (got != sizeof sig || png_sig_cmp(sig, 0, sizeof sig) != 0) {
    std::fclose(f);
    return R::failure(path + ": not a PNG file (bad signature)");
  }
  std::rewind(f);
  ErrorBox box;
  RgbImage img;
  const bool ok = decode(f, &box, &img.rgb, &img.width, &img.height);
  std::fclose(f);
  if (!ok) return R::failure(path + ": " + box.message);
  return R::success(std::move(img));
}

std::string write_png(const std::string& path, const RgbImage& image) {
  if (image.width == 0 || image.height == 0 ||
      image.rgb.size() != static_cast<std::size_t>(image.width) * image.height * 3u) {
    return path + ": image size does not match its pixel count";
  }
  FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return path + ": cannot create (" + std::strerror(errno) + ")";
  ErrorBox box;
  const bool ok = encode(&image, f, nullptr, &box);
  const bool closed = std::fclose(f) == 0;
  if (!ok) return path + ": " + box.message;
  if (!closed) return path + ": write error";
  return {};
}

std::string encode_png(const RgbImage& image, std::vector<std::uint8_t>& out) {
  out.clear();
  if (image.width == 0 || image.height == 0 ||
      image.rgb.size() != static_cast<std::size_t>(image.width) * image.height * 3u) {
    return "image size does not match its pixel count";
  }
  MemSink sink{&out};
  ErrorBox box;
  if (!encode(&image, nullptr, &sink, &box)) return box.message;
  return {};
}

}  // namespace rdv::sil::maps
