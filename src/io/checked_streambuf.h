// A std::streambuf over a CheckedWriter, for writers that take a std::ostream (OpenVDB's
// archive, the tradeoff CSV). Seekable, because OpenVDB seeks back to record grid offsets.
// Pair it with os.exceptions(std::ios::badbit) so the first failed write stops the writer.
#pragma once

#include <streambuf>

#include "io/checked_writer.h"

namespace vdbake {

class CheckedStreamBuf : public std::streambuf {
 public:
  explicit CheckedStreamBuf(CheckedWriter& writer) : mWriter(writer) {}

 protected:
  std::streamsize xsputn(const char* s, std::streamsize n) override;
  int_type overflow(int_type c) override;
  pos_type seekoff(off_type off, std::ios_base::seekdir dir, std::ios_base::openmode which) override;
  pos_type seekpos(pos_type pos, std::ios_base::openmode which) override;
  int sync() override;

 private:
  CheckedWriter& mWriter;
};

}  // namespace vdbake
