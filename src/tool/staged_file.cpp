// Staged_file: in the viewer's library, so that every executable that writes the viewer's pages
// (the tool, the benchmark) has it.
#include "staged_file.h"

#include <cerrno>
#include <cstdio>
#include <cstring>

#include <unistd.h>

namespace qmp_cli {

Staged_file::Staged_file(std::string target)
    : target_(std::move(target)), temporary_(target_ + ".partial-" + std::to_string(getpid())) {}

Staged_file::Staged_file(Staged_file&& other) noexcept
    : target_(std::move(other.target_)), temporary_(std::move(other.temporary_)), done_(other.done_) {
  other.done_ = true;
}

Staged_file::~Staged_file() {
  if (!done_) std::remove(temporary_.c_str());
}

void Staged_file::commit() {
  if (std::rename(temporary_.c_str(), target_.c_str()) != 0)
    throw Output_error("cannot write " + target_ + ": " + std::strerror(errno));
  done_ = true;
}

}  // namespace qmp_cli
