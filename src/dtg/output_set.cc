#include "dtg/output_set.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <set>
#include <thread>
#include <vector>

#include "dtg/error.h"
#include "dtg/output_target.h"
#include "dtg/temp_files.h"

namespace dtg {

namespace {

// Pieces are gathered to this size before a write(2): few system calls, little memory.
constexpr std::size_t kWriteChunkBytes = 1 << 20;

std::atomic<bool> g_stdout_is_data{false};

// Writes every byte to `fd`; false with errno set on failure.
bool WriteAll(int fd, const char* data, std::size_t size) {
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = ::write(fd, data + done, size - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  return true;
}

// An unlinked scratch file for a stream's bytes until the final step (nothing to clean up after
// any end of the process).
int OpenSpool(const std::string& given) {
  const char* dir = std::getenv("TMPDIR");
  std::string name = std::string(dir && *dir ? dir : "/tmp") + "/dtgcal-spool.XXXXXX";
  const int fd = ::mkstemp(name.data());
  if (fd < 0)
    ThrowBadInput("output.open",
                  given + ": cannot stage its bytes in " + name + ": " + std::strerror(errno));
  ::unlink(name.c_str());
  return fd;
}

// Test hook, for tests/cli/interrupted_output_cli_test.cc only: DTGCAL_TEST_OUTPUT_PAUSE_MS
// holds a command for that long with every temporary file of its set written and fsynced, just
// before the final step, so that a test can signal it in that state. Not for users.
void TestPauseBeforeFinalStep() {
  const char* ms = std::getenv("DTGCAL_TEST_OUTPUT_PAUSE_MS");
  if (!ms || !*ms) return;
  const long n = std::strtol(ms, nullptr, 10);
  if (n > 0) std::this_thread::sleep_for(std::chrono::milliseconds(n));
}

}  // namespace

struct OutputWriter::Target {
  std::string given;  // the caller's spelling, for messages
  OutputTarget where;
  std::string temp;  // a file's TARGET.tmp.PID; empty for a stream
  int fd = -1;       // the temporary file, or a stream's spool
  int slot = -1;     // in the signal handler's registry
  std::string buffer;
  bool finished = false;  // every byte written (a file: fsynced and closed)
  bool renamed = false;
  // The old target while the set is renamed: none existed, kept as a hard link `old`, or not
  // kept (the file system refused the link: that target cannot be rolled back).
  enum class Old { kNone, kKept, kNotKept } old_state = Old::kNone;
  std::string old;
};

OutputWriter::OutputWriter(std::unique_ptr<Target> target) : t_(std::move(target)) {}

OutputWriter::~OutputWriter() { Discard(); }

void OutputWriter::Write(std::string_view bytes) {
  if (t_->finished) ThrowBadInput("output.write", t_->given + ": written after it was finished");
  t_->buffer.append(bytes.data(), bytes.size());
  if (t_->buffer.size() >= kWriteChunkBytes) Flush();
}

void OutputWriter::Flush() {
  if (t_->buffer.empty()) return;
  if (t_->fd < 0 || !WriteAll(t_->fd, t_->buffer.data(), t_->buffer.size()))
    ThrowBadInput("output.write", t_->given + ": write failed: " + std::strerror(errno));
  t_->buffer.clear();
}

void OutputWriter::Finish() {
  if (t_->finished) return;
  Flush();
  t_->buffer.shrink_to_fit();
  t_->finished = true;
  if (t_->temp.empty()) return;
  const int fd = t_->fd;
  t_->fd = -1;
  if (::fsync(fd) != 0) {
    const std::string why = std::strerror(errno);
    ::close(fd);
    ThrowBadInput("output.write", t_->given + ": flush failed: " + why);
  }
  if (::close(fd) != 0)
    ThrowBadInput("output.write", t_->given + ": flush failed: " + std::strerror(errno));
}

void OutputWriter::CopyOut() {
  int out = t_->where.descriptor;
  if (out >= 0) {
    // The process's own text so far comes first.
    if (out == STDOUT_FILENO) std::fflush(stdout);
    if (out == STDERR_FILENO) std::fflush(stderr);
  } else {
    out = ::open(t_->where.path.c_str(), O_WRONLY | O_CLOEXEC);
    if (out < 0)
      ThrowBadInput("output.open", t_->given + ": cannot write: " + std::strerror(errno));
  }
  bool ok = ::lseek(t_->fd, 0, SEEK_SET) == 0;
  std::string chunk(kWriteChunkBytes, '\0');
  while (ok) {
    const ssize_t n = ::read(t_->fd, chunk.data(), chunk.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      ok = n == 0;
      break;
    }
    ok = WriteAll(out, chunk.data(), static_cast<std::size_t>(n));
  }
  const std::string why = std::strerror(errno);
  if (t_->where.descriptor < 0) ::close(out);
  if (!ok) ThrowBadInput("output.write", t_->given + ": write failed: " + why);
}

void OutputWriter::Rename() {
  if (std::rename(t_->temp.c_str(), t_->where.path.c_str()) != 0)
    ThrowBadInput("output.rename", t_->given + ": cannot replace: " + std::strerror(errno));
  t_->renamed = true;
  ForgetTempFile(t_->slot);
  t_->slot = -1;
}

void OutputWriter::KeepOld() {
  t_->old = t_->temp + ".old";
  if (::link(t_->where.path.c_str(), t_->old.c_str()) == 0)
    t_->old_state = Target::Old::kKept;
  else
    t_->old_state = errno == ENOENT ? Target::Old::kNone : Target::Old::kNotKept;
}

void OutputWriter::PutBack() {
  if (!t_->renamed) {
    DropOld();  // this target was not replaced
    return;
  }
  if (t_->old_state == Target::Old::kKept)
    std::rename(t_->old.c_str(), t_->where.path.c_str());
  else if (t_->old_state == Target::Old::kNone)
    ::unlink(t_->where.path.c_str());
  t_->old_state = Target::Old::kNone;
}

void OutputWriter::DropOld() {
  if (t_->old_state == Target::Old::kKept) ::unlink(t_->old.c_str());
  t_->old_state = Target::Old::kNone;
}

void OutputWriter::Discard() {
  if (!t_) return;
  if (t_->fd >= 0) ::close(t_->fd);
  t_->fd = -1;
  if (!t_->temp.empty() && !t_->renamed) ::unlink(t_->temp.c_str());
  ForgetTempFile(t_->slot);
  t_->slot = -1;
}

OutputSet::OutputSet() = default;

OutputSet::~OutputSet() {
  for (auto& w : writers_) w->Discard();
}

void OutputSet::Add(const std::string& path, std::string_view contents) {
  OutputWriter& w = Open(path);
  w.Write(contents);
  w.Finish();
}

OutputWriter& OutputSet::Open(const std::string& path) {
  if (committed_) ThrowBadInput("output.path", path + ": the set of outputs is already written");
  if (path.empty()) ThrowBadInput("output.path", "empty output path");
  auto t = std::make_unique<OutputWriter::Target>();
  t->given = path;
  t->where = ResolveOutput(path);
  const OutputTarget& where = t->where;
  if (where.kind == OutputKind::kOther)
    ThrowBadInput("output.kind", path + ": is a " + where.kind_text +
                                     ", not a file: an output is a regular file, a character "
                                     "device or a FIFO");
  for (const auto& w : writers_) {
    const OutputTarget& other = w->t_->where;
    const bool streams = where.kind == OutputKind::kStream && other.kind == OutputKind::kStream;
    const bool descriptor = where.descriptor >= 0 || other.descriptor >= 0;
    if (where.SameFileAs(other) && (!streams || descriptor))
      ThrowBadInput("output.clash", path + " and " + w->t_->given + " are one file");
  }
  if (where.kind == OutputKind::kStream) {
    t->fd = OpenSpool(path);
    if (where.descriptor == STDOUT_FILENO) g_stdout_is_data.store(true);
  } else {
    SweepStaleTempFiles(where.path);
    t->temp = TempNameFor(where.path);
    // Registered before it exists: a signal at any moment from here on leaves no file behind.
    t->slot = RegisterTempFile(t->temp);
    t->fd = ::open(t->temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (t->fd < 0) {
      const std::string why = std::strerror(errno);
      ForgetTempFile(t->slot);
      ThrowBadInput("output.open", path + ": cannot write: " + why);
    }
  }
  writers_.push_back(std::unique_ptr<OutputWriter>(new OutputWriter(std::move(t))));
  return *writers_.back();
}

void OutputSet::Commit() {
  if (committed_) return;
  for (auto& w : writers_) w->Finish();
  TestPauseBeforeFinalStep();
  for (auto& w : writers_)
    if (w->t_->temp.empty()) w->CopyOut();
  std::set<std::string> directories;
  {
    const SignalsDeferred hold;
    std::vector<OutputWriter*> files;
    for (auto& w : writers_)
      if (!w->t_->temp.empty()) files.push_back(w.get());
    for (OutputWriter* w : files) w->KeepOld();
    try {
      for (OutputWriter* w : files) {
        w->Rename();
        directories.insert(std::filesystem::path(w->t_->where.path).parent_path().string());
      }
    } catch (...) {
      for (OutputWriter* w : files) w->PutBack();
      throw;
    }
    for (OutputWriter* w : files) w->DropOld();
  }
  committed_ = true;
  // The renames themselves made durable (a power loss would otherwise be free to undo them).
  for (const std::string& dir : directories) {
    const int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) continue;
    ::fsync(fd);
    ::close(fd);
  }
}

bool StandardOutputIsData() { return g_stdout_is_data.load(); }

}  // namespace dtg
