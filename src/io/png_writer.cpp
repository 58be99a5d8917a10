#include <png.h>

#include <stdexcept>

#include "io/atomic_file.h"
#include "io/image_writers.h"

namespace vdbake {
namespace {

// libpng's own stdio output ignores fwrite's result; these callbacks send every byte through
// the checked writer and stop libpng (png_error longjmps out) at the first failure.
extern "C" void writeToChecked(png_structp png, png_bytep data, png_size_t size) {
  auto* w = static_cast<CheckedWriter*>(png_get_io_ptr(png));
  if (!w->write(data, size)) png_error(png, "write failed");
}
extern "C" void flushNothing(png_structp) {}  // AtomicFile::finish drains and syncs

}  // namespace

void writePng(AtomicFile& out, int width, int height, const std::vector<uint8_t>& rgb) {
  CheckedWriter& w = out.open();
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  // libpng reports errors by longjmp; nothing with a destructor lives between here and there.
  if (!png || !info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    out.fail("libpng error");
  }
  png_set_write_fn(png, &w, writeToChecked, flushNothing);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8,
               PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < height; ++y)
    png_write_row(png, const_cast<png_bytep>(rgb.data() + static_cast<size_t>(y) * width * 3));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  if (w.error()) out.fail("");
}

void writePng(const std::string& path, int width, int height, const std::vector<uint8_t>& rgb) {
  AtomicFile out(path);
  writePng(out, width, height, rgb);
  out.commit();
}

}  // namespace vdbake
