#include "job/nanovdb_request.h"

namespace vdbake::job {

NanoCodec namedNanoCodec(const std::string& name) {
  if (name.empty()) return NanoCodec::kFloat;
  const std::optional<NanoCodec> named = nanoCodecNamed(name);
  if (!named) throw RequestError("--nanovdb-codec " + name + ": no such codec; the codecs are " + nanoCodecNames());
  return *named;
}

NanoCodec requestedNanoCodec(const BakeRequest& r) {
  const std::string& name = r.text("nanovdb_codec");
  if (!name.empty() && !r.flag("nanovdb")) throw RequestError("--nanovdb-codec needs --nanovdb");
  return namedNanoCodec(name);
}

}  // namespace vdbake::job
