#include "job/nanovdb_request.h"

#include "job/request_error.h"

namespace vdbake::job {

NanoCodec requestedNanoCodec(const std::string& name) {
  if (name.empty()) return NanoCodec::kFloat;
  if (const auto codec = nanoCodecNamed(name)) return *codec;
  throw RequestError("--nanovdb-codec " + name + ": no such codec; the codecs are " + nanoCodecNames());
}

}  // namespace vdbake::job
