// Outputs written whole or not at all (the tool's outputs, the viewer's pages). No CGAL.
#ifndef QMP_CLI_STAGED_FILE_H
#define QMP_CLI_STAGED_FILE_H

#include <cstddef>
#include <stdexcept>
#include <string>

namespace qmp_cli {

/// An output that cannot be written (exit status 4).
struct Output_error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Writes through a temporary file next to the target (same folder, so that the rename is atomic);
/// `commit()` renames it into place, and an uncommitted file is removed, so that a failing run
/// leaves nothing partial. The temporary is also listed for remove_temporaries_on_signals().
/// \throws Output_error from the constructor (more than 64 outputs at once, a path longer than
/// PATH_MAX) and from commit().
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
  std::size_t slot_;  // in the list of temporaries the signal handler removes
  bool done_ = false;
};

/// Installs handlers of SIGINT, SIGTERM and SIGHUP that remove the temporary file of every
/// Staged_file not yet committed and then end the process by the same signal, whose default action
/// they restore (a shell then reports the status 128 + the signal's number: 130, 143, 129). A
/// signal ignored when the program started (`nohup`) stays ignored. Call it once, at the start of
/// main(); the handlers call unlink() and raise() only (async-signal-safe).
void remove_temporaries_on_signals();

}  // namespace qmp_cli

#endif  // QMP_CLI_STAGED_FILE_H
