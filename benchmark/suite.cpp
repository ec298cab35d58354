#include "suite.h"

#include <cstdio>
#include <cstring>
#include <sstream>

#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

namespace qmp_bench {

namespace {

Json run_guarded(const Case& c, const Options& o, const Progress& progress) {
  try {
    return run_case(c, o, progress);
  } catch (const std::exception& e) {
    return Json{{"mesh", c.name}, {"case", c.index}, {"error", e.what()}};
  }
}

/// A case running in a child process, which writes its JSON object to a pipe and exits.
struct Child {
  pid_t pid = -1;
  int fd = -1;
  std::size_t index = 0;
};

// Starts case `index` in a child; pid -1 if fork failed (the case then runs in this process).
Child start_child(const std::vector<Case>& cases, std::size_t index, const Options& o, const Progress& progress) {
  Child child;
  child.index = index;
  int fds[2];
  if (pipe(fds) != 0) return child;
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid < 0) {
    close(fds[0]);
    close(fds[1]);
    return child;
  }
  if (pid == 0) {
    close(fds[0]);
    const std::string text = run_guarded(cases[index], o, progress).dump();
    for (std::size_t done = 0; done < text.size();) {
      const ssize_t w = write(fds[1], text.data() + done, text.size() - done);
      if (w <= 0) break;
      done += static_cast<std::size_t>(w);
    }
    close(fds[1]);
    _exit(0);
  }
  close(fds[1]);
  child.pid = pid;
  child.fd = fds[0];
  return child;
}

// Reads the rest of the child's result (after `text`, what was read of it already) and reaps it: its JSON object, or
// why it gave none.
Json finish_child(const Child& child, const Case& c, std::string text = std::string()) {
  char buffer[65536];
  for (ssize_t n; (n = read(child.fd, buffer, sizeof buffer)) > 0;) text.append(buffer, static_cast<std::size_t>(n));
  close(child.fd);
  int status = 0;
  waitpid(child.pid, &status, 0);
  if (WIFSIGNALED(status) || text.empty()) {
    std::ostringstream why;
    if (WIFSIGNALED(status))
      why << "crashed: " << strsignal(WTERMSIG(status)) << " (signal " << WTERMSIG(status) << ")";
    else
      why << "the child process gave no result (exit status " << WEXITSTATUS(status) << ")";
    return Json{{"mesh", c.name}, {"case", c.index}, {"error", why.str()}};
  }
  try {
    return Json::parse(text);
  } catch (const std::exception& e) {
    return Json{{"mesh", c.name}, {"case", c.index}, {"error", std::string("unreadable result: ") + e.what()}};
  }
}

// One child at a time: the progress line is the child's.
std::vector<Json> run_one_by_one(const std::vector<Case>& cases, const Options& o) {
  std::vector<Json> meshes;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const Progress progress(o.progress, k + 1, cases.size(), cases[k].name);
    progress("start");
    if (!o.fork) {
      meshes.push_back(run_guarded(cases[k], o, progress));
      continue;
    }
    const Child child = start_child(cases, k, o, progress);
    meshes.push_back(child.pid < 0 ? run_guarded(cases[k], o, progress) : finish_child(child, cases[k]));
  }
  return meshes;
}

// Up to o.jobs children at once: the parent polls their pipes, keeps what each has written, and
// when one closes its pipe (it has written everything) reaps it and starts the next case. The
// results go to their places in the suite's order.
std::vector<Json> run_parallel(const std::vector<Case>& cases, const Options& o) {
  std::vector<Json> meshes(cases.size());
  std::vector<Child> running;
  std::vector<std::string> received;  // per running child
  const Progress quiet(false, 0, 0, "");
  std::size_t next = 0, done = 0;
  while (done < cases.size()) {
    while (next < cases.size() && running.size() < static_cast<std::size_t>(o.jobs)) {
      const Child child = start_child(cases, next, o, quiet);
      if (child.pid < 0) {
        meshes[next] = run_guarded(cases[next], o, quiet);
        ++done;
      } else {
        running.push_back(child);
        received.emplace_back();
      }
      ++next;
    }
    if (running.empty()) continue;
    std::vector<pollfd> fds;
    for (const Child& c : running) fds.push_back({c.fd, POLLIN, 0});
    if (poll(fds.data(), fds.size(), -1) < 0) continue;  // EINTR
    for (std::size_t i = running.size(); i-- > 0;) {
      if (fds[i].revents == 0) continue;
      char buffer[65536];
      const ssize_t n = read(running[i].fd, buffer, sizeof buffer);
      if (n > 0) {
        received[i].append(buffer, static_cast<std::size_t>(n));
        continue;
      }
      meshes[running[i].index] = finish_child(running[i], cases[running[i].index], std::move(received[i]));
      running.erase(running.begin() + static_cast<std::ptrdiff_t>(i));
      received.erase(received.begin() + static_cast<std::ptrdiff_t>(i));
      ++done;
      if (o.progress && isatty(STDERR_FILENO))
        std::fprintf(stderr, "\r\033[K%zu of %zu meshes done (%d jobs)", done, cases.size(), o.jobs);
    }
  }
  return meshes;
}

}  // namespace

std::vector<Json> run_suite(const std::vector<Case>& cases, const Options& o) {
  std::vector<Json> meshes = o.jobs > 1 ? run_parallel(cases, o) : run_one_by_one(cases, o);
  if (o.progress && isatty(STDERR_FILENO)) std::fprintf(stderr, "\r\033[K");
  return meshes;
}

}  // namespace qmp_bench
