// Staged_file: in the viewer's library, so that every executable that writes the viewer's pages
// (the tool, the benchmark) has it.
#include "staged_file.h"

#include <atomic>
#include <cerrno>
#include <climits>
#include <csignal>
#include <cstdio>
#include <cstring>

#include <unistd.h>

namespace qmp_cli {

namespace {

// The temporaries that exist or are about to, for the signal handler: a fixed table in static
// storage, which it reads without allocating or locking. A slot is free, being filled, or ready;
// the handler removes the files of the ready ones.
constexpr std::size_t max_temporaries = 64;
enum Slot_state : int { slot_free, slot_filling, slot_ready };
struct Temporary_slot {
  std::atomic<int> state{slot_free};
  char path[PATH_MAX];
};
Temporary_slot temporaries[max_temporaries];
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler reads the slots' states");

std::size_t list_temporary(const std::string& path) {
  if (path.size() >= PATH_MAX) throw Output_error("cannot write " + path + ": the path is too long");
  for (std::size_t i = 0; i < max_temporaries; ++i) {
    int expected = slot_free;
    if (temporaries[i].state.compare_exchange_strong(expected, slot_filling)) {
      std::memcpy(temporaries[i].path, path.c_str(), path.size() + 1);
      temporaries[i].state.store(slot_ready);
      return i;
    }
  }
  throw Output_error("cannot write " + path + ": more than " + std::to_string(max_temporaries) + " outputs at once");
}

void unlist_temporary(std::size_t slot) {
  if (slot < max_temporaries) temporaries[slot].state.store(slot_free);
}

extern "C" void remove_temporaries_and_end(int signal) {
  for (Temporary_slot& t : temporaries)
    if (t.state.load() == slot_ready) ::unlink(t.path);
  // SA_RESETHAND restored the default action: the signal, pending until this handler returns, then
  // ends the process
  std::raise(signal);
}

}  // namespace

Staged_file::Staged_file(std::string target)
    : target_(std::move(target)),
      temporary_(target_ + ".partial-" + std::to_string(getpid())),
      slot_(list_temporary(temporary_)) {}

Staged_file::Staged_file(Staged_file&& other) noexcept
    : target_(std::move(other.target_)),
      temporary_(std::move(other.temporary_)),
      slot_(other.slot_),
      done_(other.done_) {
  other.done_ = true;
  other.slot_ = max_temporaries;
}

Staged_file::~Staged_file() {
  if (!done_) std::remove(temporary_.c_str());
  unlist_temporary(slot_);
}

void Staged_file::commit() {
  if (std::rename(temporary_.c_str(), target_.c_str()) != 0)
    throw Output_error("cannot write " + target_ + ": " + std::strerror(errno));
  done_ = true;
  unlist_temporary(slot_);
  slot_ = max_temporaries;
}

void remove_temporaries_on_signals() {
  for (int signal : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction old = {};
    if (sigaction(signal, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;
    struct sigaction action = {};
    action.sa_handler = remove_temporaries_and_end;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESETHAND;
    sigaction(signal, &action, nullptr);
  }
}

}  // namespace qmp_cli
