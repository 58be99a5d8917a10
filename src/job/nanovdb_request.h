// The .nvdb a request asks for: `--nanovdb` and `--nanovdb-codec`, checked once for bake and
// farm before anything is written (a farm's merges would otherwise fail after the parts ran), and
// the codec name alone for merge and convert.
#pragma once

#include <string>

#include "io/nanovdb_codec.h"
#include "job/bake_request.h"

namespace vdbake::job {

/// The codec `name` names (float when empty); RequestError naming every codec for another name.
NanoCodec namedNanoCodec(const std::string& name);

/// The codec `--nanovdb-codec` names (float when not given); RequestError for an unknown name or
/// a codec without --nanovdb.
NanoCodec requestedNanoCodec(const BakeRequest& r);

}  // namespace vdbake::job
