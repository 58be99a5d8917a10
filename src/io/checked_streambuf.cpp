#include "io/checked_streambuf.h"

namespace vdbake {

std::streamsize CheckedStreamBuf::xsputn(const char* s, std::streamsize n) {
  return n <= 0 ? 0 : mWriter.write(s, static_cast<size_t>(n)) ? n : 0;
}

CheckedStreamBuf::int_type CheckedStreamBuf::overflow(int_type c) {
  if (traits_type::eq_int_type(c, traits_type::eof())) return traits_type::not_eof(c);
  const char ch = traits_type::to_char_type(c);
  return mWriter.write(&ch, 1) ? c : traits_type::eof();
}

CheckedStreamBuf::pos_type CheckedStreamBuf::seekoff(off_type off, std::ios_base::seekdir dir,
                                                     std::ios_base::openmode which) {
  const off_type base = dir == std::ios_base::beg   ? 0
                        : dir == std::ios_base::cur ? static_cast<off_type>(mWriter.tell())
                                                    : static_cast<off_type>(mWriter.size());
  return seekpos(pos_type(base + off), which);
}

CheckedStreamBuf::pos_type CheckedStreamBuf::seekpos(pos_type pos, std::ios_base::openmode which) {
  if (!(which & std::ios_base::out) || off_type(pos) < 0 || !mWriter.seek(static_cast<uint64_t>(off_type(pos))))
    return pos_type(off_type(-1));
  return pos;
}

int CheckedStreamBuf::sync() { return mWriter.error() ? -1 : 0; }

}  // namespace vdbake
