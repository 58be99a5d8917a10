#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>

#include <stdexcept>

#include "io/atomic_file.h"
#include "io/image_writers.h"

namespace vdbake {

void writeExr(const std::string& path, const SliceImage& image) {
  AtomicFile out(path);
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
    Imf::OutputFile file(out.tempPath().c_str(), header);
    file.setFrameBuffer(fb);
    file.writePixels(image.height);
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot write " + path + ": " + e.what());
  }
  out.commit();
}

}  // namespace vdbake
