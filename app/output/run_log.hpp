// DIR/log.txt: what a run printed, kept beside its results. While a RunLog lives, everything
// written to the process's stdout and stderr (file descriptors 1 and 2: the header, progress,
// warnings, the result: lines, messages of the libraries) still goes to where it went, and a
// copy is kept; keep(folder) then appends the copy to folder/log.txt. On the copy a progress
// line redrawn in place on a terminal ("\r...") keeps its last state only, and the terminal's
// erase-to-end-of-line codes are dropped.
#pragma once
#include <filesystem>
#include <mutex>
#include <string>
#include <thread>

namespace fz::coupling {

// Whether stderr is a terminal, as it was before a RunLog took it over (progress lines redraw in
// place on a terminal).
bool stderr_is_terminal();

class RunLog {
 public:
  RunLog();   // starts copying fds 1 and 2 (if a pipe cannot be made: no copy, no log)
  ~RunLog();  // stops
  RunLog(const RunLog&) = delete;
  RunLog& operator=(const RunLog&) = delete;

  // Stops copying and appends what was printed to folder/log.txt, if the folder exists (a run
  // refused before it wrote anything has none); a resumed run's log follows the stopped one's.
  void keep(const std::filesystem::path& folder);
  // The copy so far (after stop: all of it).
  std::string text() const;
  void stop();

 private:
  struct Tee {
    int fd = -1, saved = -1, read_end = -1;
    std::thread reader;
  };
  void start(Tee& t, int fd);
  void finish(Tee& t);
  void append(const char* data, std::size_t n);
  Tee out_, err_;
  mutable std::mutex mutex_;
  std::string text_;
  bool running_ = false;
};

}  // namespace fz::coupling
