#include "cli/bake_request_options.h"

namespace vdbake::cli {

void addBakeRequestOptions(CLI::App& cmd, job::BakeRequest& request, job::Commands command) {
  using job::OptionType;
  for (const job::BakeOption& o : job::bakeOptions()) {
    if (!(o.commands & command)) continue;
    const std::string names = std::string(*o.shortFlag ? std::string(o.shortFlag) + "," : "") + o.flag;
    const std::string help = command == job::kFarm && !o.farmNote.empty() ? o.help + " " + o.farmNote : o.help;
    job::BakeRequest::Value& v = request.slot(o.name);
    if (o.type == OptionType::kBool) {
      cmd.add_flag(names, v.on, help);
      continue;
    }
    CLI::Option* option = o.repeatable                   ? cmd.add_option(names, v.list, help)
                          : o.type == OptionType::kInt   ? cmd.add_option(names, v.integer, help)
                          : o.type == OptionType::kFloat ? cmd.add_option(names, v.real, help)
                                                         : cmd.add_option(names, v.text, help);
    if (o.type == OptionType::kChoice) option->check(CLI::IsMember(o.choices()));
    if (o.type == OptionType::kInt && o.max > o.min)
      option->check(CLI::Range(static_cast<int>(o.min), static_cast<int>(o.max)));
    if (o.heldDefault) option->capture_default_str();
  }
}

}  // namespace vdbake::cli
