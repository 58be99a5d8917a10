#include "cli/json_bake_events.h"

#include "recipe/recipe_json.h"
#include "util/json.h"

namespace vdbake::cli {

void JsonBakeEvents::line(const std::string& json) {
  std::lock_guard<std::mutex> lock(mMutex);
  std::fputs(json.c_str(), mOut);
  std::fputc('\n', mOut);
  std::fflush(mOut);  // a reader thread waits for each line
}

void JsonBakeEvents::start(const BakeStart& start) {
  const Recipe& recipe = start.recipe;
  json::Writer w;
  w.beginObject().key("event").value("start").key("version").value(VDBAKE_VERSION);
  w.key("recipe").value(recipe.name).key("out").value(start.outDir).key("quality").value(start.quality.preset);
  w.key("frames").beginArray();
  for (int64_t f : start.frames) w.value(f);
  w.end();
  writeAnimationJson(w, recipe);
  w.key("dims").beginArray().value(recipe.domain.dims[0]).value(recipe.domain.dims[1]).value(recipe.domain.dims[2]).end();
  w.key("grids").beginArray();
  for (const auto& g : recipe.grids) w.value(g.name);
  w.end().end();
  line(w.str());
}

void JsonBakeEvents::beginFrame(int64_t frame) {
  std::lock_guard<std::mutex> lock(mMutex);
  mFrame = frame;
}

void JsonBakeEvents::report(const ProgressEvent& e) {
  if (!e.totalKnown && !e.final) return;  // the bounds pass has not said how many leaves remain
  int64_t frame = 0;
  {
    std::lock_guard<std::mutex> lock(mMutex);
    frame = mFrame;
  }
  json::Writer w;
  w.beginObject().key("event").value("progress").key("frame").value(frame);
  w.key("done").value(e.done).key("total").value(e.total).key("phase").value("evaluate");
  w.key("seconds").value(e.seconds).end();
  line(w.str());
}

void JsonBakeEvents::frame(int64_t frame, const OutputPaths& paths, const BakeResult& result,
                           const WriteStats& written) {
  const BakeStats& s = result.stats;
  json::Writer w;
  w.beginObject().key("event").value("frame").key("frame").value(frame).key("vdb").value(paths.vdb);
  w.key("up_to_date").value(false);
  w.key("previews").beginArray();
  for (const auto& p : paths.previews) w.value(p);
  w.end();
  w.key("bake_seconds").value(s.seconds).key("write_seconds").value(written.seconds);
  w.key("bytes").value(written.vdbBytes).key("leaves").value(s.cull.leavesKept);
  w.key("grids").beginArray();
  for (const auto& g : result.grids)
    w.beginObject().key("name").value(g->getName()).key("type").value(g->valueType())
        .key("active_voxels").value(static_cast<uint64_t>(g->activeVoxelCount())).end();
  w.end();
  if (written.nanovdb) {
    w.key("nanovdb").beginObject().key("path").value(paths.nvdb).key("bytes").value(written.nanovdb->bytes);
    w.key("seconds").value(written.nanovdb->seconds).key("grids").beginArray();
    for (const auto& g : written.nanovdb->grids)
      w.beginObject().key("name").value(g.grid).key("stored").value(g.stored).key("max_error").value(g.maxError)
          .key("rmse").value(g.rmse).key("tolerance").value(g.tolerance).end();
    w.end().end();
  }
  w.key("non_finite").value(s.nonFinite).end();
  line(w.str());
}

void JsonBakeEvents::usdLayer(const std::string& path, const UsdVolumeLayer& layer) {
  json::Writer w;
  w.beginObject().key("event").value("usd").key("path").value(path).key("prim").value(usdIdentifier(layer.name));
  w.key("fields").value(static_cast<uint64_t>(layer.fields.size())).key("frames").value(static_cast<uint64_t>(layer.frames.size()));
  w.end();
  line(w.str());
}

void JsonBakeEvents::upToDate(int64_t frame, const OutputPaths& paths) {
  json::Writer w;
  w.beginObject().key("event").value("frame").key("frame").value(frame).key("vdb").value(paths.vdb);
  w.key("up_to_date").value(true).end();
  line(w.str());
}

void JsonBakeEvents::summary(uint64_t baked, uint64_t upToDate, double seconds) {
  json::Writer w;
  w.beginObject().key("event").value("summary").key("frames_baked").value(baked);
  w.key("frames_up_to_date").value(upToDate).key("seconds").value(seconds).end();
  line(w.str());
}

void JsonBakeEvents::error(const std::string& message) {
  json::Writer w;
  w.beginObject().key("event").value("error").key("message").value(message).end();
  line(w.str());
}

}  // namespace vdbake::cli
