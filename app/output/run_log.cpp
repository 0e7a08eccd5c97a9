// The run's log (run_log.hpp): fds 1 and 2 go through a pipe each; a reader thread per pipe
// passes every chunk on to the original descriptor and appends it to the copy.
#include "app/output/run_log.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <fstream>

namespace fz::coupling {

namespace {
// Taken once, before any RunLog replaces fd 2.
const bool kStderrIsTerminal = ::isatty(2) != 0;

void write_all(int fd, const char* p, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return;
    p += w;
    n -= static_cast<std::size_t>(w);
  }
}
}  // namespace

bool stderr_is_terminal() { return kStderrIsTerminal; }

RunLog::RunLog() {
  std::fflush(stdout);
  std::fflush(stderr);
  running_ = true;
  start(out_, 1);
  start(err_, 2);
  // Lines reach the log (and a pipe) in the order they were printed.
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
}

RunLog::~RunLog() { stop(); }

void RunLog::start(Tee& t, int fd) {
  int p[2];
  if (::pipe(p) != 0) return;
  t.saved = ::dup(fd);
  if (t.saved < 0 || ::dup2(p[1], fd) < 0) {
    ::close(p[0]);
    ::close(p[1]);
    if (t.saved >= 0) ::close(t.saved);
    t.saved = -1;
    return;
  }
  ::close(p[1]);
  ::fcntl(p[0], F_SETFD, FD_CLOEXEC);
  ::fcntl(t.saved, F_SETFD, FD_CLOEXEC);
  t.fd = fd;
  t.read_end = p[0];
  t.reader = std::thread([this, &t] {
    char buf[4096];
    for (;;) {
      const ssize_t n = ::read(t.read_end, buf, sizeof buf);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) break;
      write_all(t.saved, buf, static_cast<std::size_t>(n));
      append(buf, static_cast<std::size_t>(n));
    }
  });
}

void RunLog::finish(Tee& t) {
  if (t.saved < 0) return;
  // Putting the original back closes the pipe's last write end: the reader drains it and ends.
  ::dup2(t.saved, t.fd);
  if (t.reader.joinable()) t.reader.join();
  ::close(t.read_end);
  ::close(t.saved);
  t.saved = t.read_end = -1;
}

void RunLog::stop() {
  if (!running_) return;
  std::fflush(stdout);
  std::fflush(stderr);
  finish(out_);
  finish(err_);
  running_ = false;
}

void RunLog::append(const char* data, std::size_t n) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (std::size_t k = 0; k < n; ++k) {
    const char c = data[k];
    if (c == '\r') {  // a line redrawn in place: keep its last state
      const auto nl = text_.rfind('\n');
      text_.resize(nl == std::string::npos ? 0 : nl + 1);
    } else if (c == '\x1b' && k + 2 < n && data[k + 1] == '[' && data[k + 2] == 'K') {
      k += 2;  // erase to end of line
    } else {
      text_ += c;
    }
  }
}

std::string RunLog::text() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return text_;
}

void RunLog::keep(const std::filesystem::path& folder) {
  stop();
  std::error_code ec;
  if (folder.empty() || !std::filesystem::is_directory(folder, ec)) return;
  std::ofstream out(folder / "log.txt", std::ios::binary | std::ios::app);
  out << text();
}

}  // namespace fz::coupling
