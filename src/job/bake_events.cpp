#include "job/bake_events.h"

namespace vdbake::job {

void BakeEventList::start(const BakeStart& start) {
  for (BakeEvents* c : mConsumers) c->start(start);
}

void BakeEventList::beginFrame(int64_t frame) {
  for (BakeEvents* c : mConsumers) c->beginFrame(frame);
}

void BakeEventList::frame(int64_t frame, const OutputPaths& paths, const BakeResult& result, const WriteStats& written) {
  for (BakeEvents* c : mConsumers) c->frame(frame, paths, result, written);
}

void BakeEventList::upToDate(int64_t frame, const OutputPaths& paths) {
  for (BakeEvents* c : mConsumers) c->upToDate(frame, paths);
}

void BakeEventList::usdLayer(const std::string& path, const UsdVolumeLayer& layer) {
  for (BakeEvents* c : mConsumers) c->usdLayer(path, layer);
}

void BakeEventList::summary(uint64_t baked, uint64_t upToDate, double seconds) {
  for (BakeEvents* c : mConsumers) c->summary(baked, upToDate, seconds);
}

void BakeEventList::error(const std::string& message) {
  for (BakeEvents* c : mConsumers) c->error(message);
}

ProgressSink* BakeEventList::progressSink() const {
  for (BakeEvents* c : mConsumers)
    if (c->showsProgress()) return c;
  return nullptr;
}

}  // namespace vdbake::job
