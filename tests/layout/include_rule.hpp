// The dependency rule of the source tree, checked on every `#include "..."`.
//
// The rule is written once, in the layout table of the top-level README.md: a markdown table with
// a "folder" column (a folder in backticks, e.g. `agent/hal/`) and a "may use" column, one of
//   - folders in backticks (`protocol/`, `agent/hal/`): what files of the folder may include;
//   - "—" or empty: nothing outside the folder;
//   - "anything": every folder; "anything but `x/`, `y/`": every folder except those.
// A file belongs to the row with the longest folder that contains it; so does an included path
// (`aerie_msgs/...`, the generated messages, belongs to `protocol/`). An include is allowed when it
// names the file's own folder or a sub-folder of it, or a folder the row may use (or a sub-folder
// of one). An include without a '/' is the file's own folder. System includes (<...>) are not
// checked.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace aerie::layout {

struct FolderRule {
  std::string folder;               // "agent/hal" (no trailing slash)
  bool anything = false;            // may use every folder but `except`
  std::vector<std::string> uses;    // when !anything
  std::vector<std::string> except;  // when anything
  int line = 0;                     // in the README
};

struct Violation {
  std::string file;  // relative to the tree root
  int line = 0;
  std::string included;
  std::string message;  // "agent/main.cpp:22: includes \"sim/remote_hal.hpp\" (sim/): ..."
};

// Reads the layout table from `readme`. @throws std::runtime_error naming the file when there is
// no table with "folder" and "may use" columns, or a row's folder cell is not one backticked path.
std::vector<FolderRule> read_rules(const std::filesystem::path& readme);

// Every violation of `rules` in the .cpp/.hpp/.h files under `root` (build*/ and hidden folders
// skipped), in path and line order. A C++ file in a folder that has no row is a violation too.
std::vector<Violation> check_tree(const std::filesystem::path& root,
                                  const std::vector<FolderRule>& rules);

}  // namespace aerie::layout
