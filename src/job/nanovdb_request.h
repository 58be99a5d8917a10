// `--nanovdb-codec NAME` as bake, merge and convert take it (io/nanovdb_codec.h names the codecs).
#pragma once

#include <string>

#include "io/nanovdb_codec.h"

namespace vdbake::job {

/// The codec `name` names; empty is float. RequestError naming every codec for another name.
NanoCodec requestedNanoCodec(const std::string& name);

}  // namespace vdbake::job
