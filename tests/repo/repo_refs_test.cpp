// The repository is self-contained: no tracked file refers to notes, issue trackers or folders
// outside the repository. Walks the source tree (build folders, results/ and hidden folders such
// as .git excluded) and fails with every file:line that names one.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

// Spelled in pieces so that this file does not match itself.
const std::vector<std::string>& Forbidden() {
  static const std::vector<std::string> f = {
      std::string("shared") + "/notes", std::string("..") + "/shared", std::string("issue") + " #"};
  return f;
}

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// Folders of the checkout that are not part of the repository (.gitignore): build trees, run
// results, and hidden folders (.git, tool caches). .ci is part of the repository.
bool Skipped(const fs::path& dir, const fs::path& root) {
  const std::string name = dir.filename().string();
  if (name == ".ci") return false;
  if (!name.empty() && name[0] == '.') return true;
  if (name == "__pycache__") return true;
  if (dir.parent_path() == root) return name.rfind("build", 0) == 0 || name == "results";
  return false;
}

}  // namespace

TEST(Repository, NoReferencesOutsideTheRepository) {
  const fs::path root = fs::weakly_canonical(ARTICOVER_SOURCE_DIR);
  ASSERT_TRUE(fs::is_directory(root / "tests")) << root;
  std::vector<std::string> hits;
  int files = 0;
  for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator();
       ++it) {
    if (it->is_directory()) {
      if (Skipped(it->path(), root)) it.disable_recursion_pending();
      continue;
    }
    if (!it->is_regular_file() || it->path().filename() == ".git") continue;  // a worktree's link
    std::ifstream in(it->path(), std::ios::binary);
    std::stringstream buf;
    buf << in.rdbuf();
    const std::string text = buf.str();
    if (text.find('\0') != std::string::npos) continue;  // binary (images, .npy)
    ++files;
    const std::string lower = Lower(text);
    for (const std::string& f : Forbidden()) {
      for (size_t pos = lower.find(f); pos != std::string::npos; pos = lower.find(f, pos + 1)) {
        const auto line = 1 + std::count(lower.begin(), lower.begin() + pos, '\n');
        hits.push_back(fs::relative(it->path(), root).string() + ":" + std::to_string(line) +
                       ": \"" + f + "\"");
      }
    }
  }
  EXPECT_GT(files, 100) << "the walk found too few files under " << root;
  std::string all;
  for (const std::string& h : hits) all += "\n  " + h;
  EXPECT_TRUE(hits.empty()) << hits.size()
                            << " reference(s) to something outside the repository:" << all;
}
