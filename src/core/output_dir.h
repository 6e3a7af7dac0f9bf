#pragma once
// All-or-nothing output folders (CONVENTIONS.md "Errors"): files are written into a hidden staging
// folder beside the destination and moved into place by Commit(). A run that throws before Commit()
// leaves no file behind; an existing destination is only touched when the whole run succeeded.
#include <filesystem>
#include <string>
#include <vector>

namespace terrainfo {

class OutputDir {
 public:
  explicit OutputDir(const std::filesystem::path& destination);
  ~OutputDir();
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;

  // Path inside the staging folder where the file `name` should be written.
  std::filesystem::path File(const std::string& name) const;
  // Moves every staged file into the destination (created if missing), replacing same-named files.
  void Commit();
  const std::filesystem::path& destination() const { return destination_; }

 private:
  void RemoveCreatedParents();

  std::filesystem::path destination_;
  std::filesystem::path staging_;
  std::vector<std::filesystem::path> created_parents_;  // innermost first
  bool committed_ = false;
};

}  // namespace terrainfo
