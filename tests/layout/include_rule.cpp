#include "tests/layout/include_rule.hpp"

#include <algorithm>
#include <fstream>
#include <regex>
#include <stdexcept>

namespace aerie::layout {
namespace {

std::string trim(std::string s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> cells(const std::string& row) {
  std::vector<std::string> out;
  std::string cell;
  for (std::size_t i = 1; i < row.size(); ++i) {
    if (row[i] == '|') {
      out.push_back(trim(cell));
      cell.clear();
    } else {
      cell += row[i];
    }
  }
  return out;
}

std::string strip_slash(std::string s) {
  while (!s.empty() && s.back() == '/') s.pop_back();
  return s;
}

std::vector<std::string> backticked(const std::string& cell) {
  std::vector<std::string> out;
  static const std::regex tick("`([^`]+)`");
  for (auto it = std::sregex_iterator(cell.begin(), cell.end(), tick); it != std::sregex_iterator();
       ++it)
    out.push_back(strip_slash((*it)[1].str()));
  return out;
}

bool inside(const std::string& path, const std::string& folder) {
  return path == folder ||
         (path.size() > folder.size() && path.starts_with(folder) && path[folder.size()] == '/');
}

// The row with the longest folder containing `path`, or null.
const FolderRule* owner(const std::string& path, const std::vector<FolderRule>& rules) {
  const FolderRule* best = nullptr;
  for (const FolderRule& r : rules)
    if (inside(path, r.folder) && (!best || r.folder.size() > best->folder.size())) best = &r;
  return best;
}

std::string list(const std::vector<std::string>& folders) {
  if (folders.empty()) return "nothing outside itself";
  std::string s;
  for (const std::string& f : folders) s += (s.empty() ? "" : ", ") + f + "/";
  return s;
}

}  // namespace

std::vector<FolderRule> read_rules(const std::filesystem::path& readme) {
  std::ifstream in(readme);
  if (!in) throw std::runtime_error(readme.string() + ": cannot be read");
  std::vector<FolderRule> rules;
  std::string row;
  int line = 0, folder_col = -1, uses_col = -1;
  bool in_table = false;
  while (std::getline(in, row)) {
    ++line;
    const std::string t = trim(row);
    if (!t.starts_with("|")) {
      if (in_table) break;
      continue;
    }
    const std::vector<std::string> c = cells(t);
    if (!in_table) {
      for (std::size_t i = 0; i < c.size(); ++i) {
        if (c[i] == "folder") folder_col = static_cast<int>(i);
        if (c[i] == "may use") uses_col = static_cast<int>(i);
      }
      in_table = folder_col >= 0 && uses_col >= 0;
      continue;
    }
    if (t.find("---") != std::string::npos && t.find('`') == std::string::npos) continue;
    if (static_cast<int>(c.size()) <= std::max(folder_col, uses_col))
      throw std::runtime_error(readme.string() + ":" + std::to_string(line) +
                               ": layout row has too few columns");
    const std::vector<std::string> folder = backticked(c[folder_col]);
    if (folder.size() != 1)
      throw std::runtime_error(readme.string() + ":" + std::to_string(line) +
                               ": the folder cell must be one backticked path, not '" +
                               c[folder_col] + "'");
    FolderRule r;
    r.folder = folder.front();
    r.line = line;
    const std::string& uses = c[uses_col];
    if (uses.starts_with("anything")) {
      r.anything = true;
      r.except = backticked(uses);
    } else {
      r.uses = backticked(uses);
    }
    rules.push_back(std::move(r));
  }
  if (rules.empty())
    throw std::runtime_error(readme.string() +
                             ": no layout table with 'folder' and 'may use' columns");
  return rules;
}

std::vector<Violation> check_tree(const std::filesystem::path& root,
                                  const std::vector<FolderRule>& rules) {
  namespace fs = std::filesystem;
  std::vector<fs::path> files;
  for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator();
       ++it) {
    const std::string name = it->path().filename().string();
    if (it->is_directory() && (name.starts_with(".") || name.starts_with("build"))) {
      it.disable_recursion_pending();
      continue;
    }
    const std::string ext = it->path().extension().string();
    if (it->is_regular_file() && (ext == ".cpp" || ext == ".hpp" || ext == ".h"))
      files.push_back(it->path());
  }
  std::sort(files.begin(), files.end());

  static const std::regex include_re(R"re(^\s*#\s*include\s*"([^"]+)")re");
  std::vector<Violation> out;
  for (const fs::path& p : files) {
    const std::string rel = fs::relative(p, root).generic_string();
    const std::string dir = fs::path(rel).parent_path().generic_string();
    const FolderRule* own = owner(dir, rules);
    if (!own) {
      out.push_back({rel, 0, "",
                     rel + ": its folder " + dir + "/ has no row in the layout table (README.md)"});
      continue;
    }
    std::ifstream in(p);
    std::string text;
    int line = 0;
    while (std::getline(in, text)) {
      ++line;
      std::smatch m;
      if (!std::regex_search(text, m, include_re)) continue;
      const std::string inc = m[1].str();
      if (inc.find('/') == std::string::npos) continue;  // the file's own folder
      const std::string target_path = inc.starts_with("aerie_msgs/") ? "protocol/" + inc : inc;
      const FolderRule* target = owner(fs::path(target_path).parent_path().generic_string(), rules);
      const std::string target_folder =
          target ? target->folder : fs::path(target_path).parent_path().generic_string();
      bool ok = inside(target_folder, own->folder);
      if (!ok && own->anything) {
        ok = std::none_of(own->except.begin(), own->except.end(),
                          [&](const std::string& e) { return inside(target_folder, e); });
      }
      if (!ok) {
        ok = std::any_of(own->uses.begin(), own->uses.end(),
                         [&](const std::string& u) { return inside(target_folder, u); });
      }
      if (ok) continue;
      const std::string allowed =
          own->anything ? "anything but " + list(own->except) : list(own->uses);
      out.push_back({rel, line, inc,
                     rel + ":" + std::to_string(line) + ": includes \"" + inc + "\" (" +
                         target_folder + "/), but " + own->folder + "/ may use " + allowed +
                         " (README.md layout table, line " + std::to_string(own->line) + ")"});
    }
  }
  return out;
}

}  // namespace aerie::layout
