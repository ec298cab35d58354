// Outputs written whole or not at all (the tool's outputs, the viewer's pages). No CGAL.
#ifndef QMP_CLI_STAGED_FILE_H
#define QMP_CLI_STAGED_FILE_H

#include <stdexcept>
#include <string>

namespace qmp_cli {

/// An output that cannot be written (exit status 4).
struct Output_error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Writes through a temporary file next to the target (same folder, so that the rename is atomic);
/// `commit()` renames it into place, and an uncommitted file is removed, so that a failing run
/// leaves nothing partial. \throws Output_error from commit().
class Staged_file {
 public:
  explicit Staged_file(std::string target);
  Staged_file(Staged_file&& other) noexcept;
  Staged_file(const Staged_file&) = delete;
  Staged_file& operator=(const Staged_file&) = delete;
  ~Staged_file();
  const std::string& temporary() const { return temporary_; }
  void commit();

 private:
  std::string target_, temporary_;
  bool done_ = false;
};

}  // namespace qmp_cli

#endif  // QMP_CLI_STAGED_FILE_H
