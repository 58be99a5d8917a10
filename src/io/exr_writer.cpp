#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfOutputFile.h>
#include <Iex.h>

#include <cstring>
#include <stdexcept>

#include "io/atomic_file.h"
#include "io/image_writers.h"

namespace vdbake {
namespace {

// OpenEXR writes the line offset table when the OutputFile is destroyed and swallows errors
// there; writing through our own stream means every byte, that table's included, goes through
// the checked writer, whose sticky error finish() reports after the file object is gone.
class CheckedExrStream : public Imf::OStream {
 public:
  CheckedExrStream(const std::string& shownAs, CheckedWriter& w) : Imf::OStream(shownAs.c_str()), mWriter(w) {}
  void write(const char c[], int n) override {
    if (n > 0 && !mWriter.write(c, static_cast<size_t>(n))) throw Iex::IoExc(std::strerror(mWriter.error()));
  }
  uint64_t tellp() override { return mWriter.tell(); }
  void seekp(uint64_t pos) override {
    if (!mWriter.seek(pos)) throw Iex::IoExc(std::strerror(mWriter.error()));
  }

 private:
  CheckedWriter& mWriter;
};

}  // namespace

void writeExr(AtomicFile& out, const SliceImage& image) {
  try {
    Imf::Header header(image.width, image.height);
    header.compression() = Imf::ZIP_COMPRESSION;
    Imf::FrameBuffer fb;
    for (size_t c = 0; c < image.channels.size(); ++c) {
      header.channels().insert(image.channels[c], Imf::Channel(Imf::FLOAT));
      fb.insert(image.channels[c],
                Imf::Slice(Imf::FLOAT, const_cast<char*>(reinterpret_cast<const char*>(image.data[c].data())),
                           sizeof(float), sizeof(float) * static_cast<size_t>(image.width)));
    }
    CheckedExrStream stream(out.target(), out.open());
    Imf::OutputFile file(stream, header);
    file.setFrameBuffer(fb);
    file.writePixels(image.height);
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    out.fail(e.what());
  }
  if (out.writer()->error()) out.fail("");
}

void writeExr(const std::string& path, const SliceImage& image) {
  AtomicFile out(path);
  writeExr(out, image);
  out.commit();
}

}  // namespace vdbake
