#include "launch/Supervisor.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <sstream>
#include <thread>
#include <tuple>
#include <utility>

#include "aura/Error.h"

extern char** environ;

namespace aura {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

// A line longer than this is forwarded in pieces rather than buffered forever.
constexpr std::size_t kMaxLineBytes = 64 * 1024;
// After SIGKILL a process normally dies at once; never wait longer than this.
constexpr milliseconds kKillWait{5000};

std::string describeStatus(int status) {
  if (WIFSIGNALED(status)) return "killed by signal " + std::to_string(WTERMSIG(status));
  return "exited with status " + std::to_string(WEXITSTATUS(status));
}

int statusCode(int status) {
  return WIFSIGNALED(status) ? 128 + WTERMSIG(status) : WEXITSTATUS(status);
}

// The self-pipe that turns SIGINT, SIGTERM and SIGCHLD into readable bytes for
// poll(); one byte per signal, the signal number.
int gSignalPipe[2] = {-1, -1};
bool gSupervisorActive = false;
struct sigaction gOldInt, gOldTerm, gOldChld;

extern "C" void onSignal(int sig) {
  const int saved = errno;
  const char c = static_cast<char>(sig);
  [[maybe_unused]] const ssize_t n = ::write(gSignalPipe[1], &c, 1);
  errno = saved;
}

void setNonBlocking(int fd) { ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK); }

}  // namespace

std::string SecondsText(milliseconds ms) {
  std::ostringstream s;
  s << double(ms.count()) / 1000.0;
  return s.str();
}

struct Supervisor::Child {
  ProcessSpec spec;
  pid_t pid = -1;
  bool running = true;
  int outFd = -1;
  int errFd = -1;
  std::string outBuffer;
  std::string errBuffer;
};

Supervisor::Supervisor(std::ostream& out, std::ostream& err, milliseconds grace)
    : out_(out), err_(err), grace_(grace) {
  AURA_ASSERT(!gSupervisorActive, "aura::Supervisor::Supervisor(): another Supervisor is active");
  if (::pipe2(gSignalPipe, O_CLOEXEC | O_NONBLOCK) != 0)
    throw LaunchError(std::string("cannot create a pipe: ") + std::strerror(errno));
  gSupervisorActive = true;
  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  ::sigaction(SIGINT, &sa, &gOldInt);
  ::sigaction(SIGTERM, &sa, &gOldTerm);
  sa.sa_flags = SA_RESTART | SA_NOCLDSTOP;
  ::sigaction(SIGCHLD, &sa, &gOldChld);
}

Supervisor::~Supervisor() {
  if (!result_) result_ = 1;
  stopAll();
  ::sigaction(SIGINT, &gOldInt, nullptr);
  ::sigaction(SIGTERM, &gOldTerm, nullptr);
  ::sigaction(SIGCHLD, &gOldChld, nullptr);
  ::close(gSignalPipe[0]);
  ::close(gSignalPipe[1]);
  gSignalPipe[0] = gSignalPipe[1] = -1;
  gSupervisorActive = false;
}

std::size_t Supervisor::Start(const ProcessSpec& spec) {
  AURA_ASSERT(!spec.argv.empty(), "aura::Supervisor::Start(): empty argv");
  const std::vector<std::string> argvStrings = ExecArgv(spec);
  std::vector<char*> argv;
  for (const auto& a : argvStrings) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  // The environment is built here, not in the child, so the child only execs.
  std::vector<std::string> envStrings;
  const auto overridden = [&](const char* entry) {
    return spec.host.empty() && std::any_of(spec.env.begin(), spec.env.end(), [&](const auto& kv) {
             return std::strncmp(entry, kv.first.c_str(), kv.first.size()) == 0 && entry[kv.first.size()] == '=';
           });
  };
  for (char** e = environ; *e; ++e)
    if (!overridden(*e)) envStrings.emplace_back(*e);
  if (spec.host.empty())
    for (const auto& [key, value] : spec.env) envStrings.push_back(key + "=" + value);
  std::vector<char*> envp;
  for (const auto& e : envStrings) envp.push_back(const_cast<char*>(e.c_str()));
  envp.push_back(nullptr);
  const std::string execFailed = "aura-launch: cannot run " + argvStrings[0] + ": ";
  const std::string stdinText = StdinText(spec);

  // A remote process's secrets go on its stdin: a few bytes, which the pipe
  // holds until ssh reads them, so the write below cannot block.
  int inPipe[2] = {-1, -1};
  if (!stdinText.empty() && ::pipe2(inPipe, O_CLOEXEC) != 0)
    throw LaunchError("cannot start " + spec.label + ": pipe: " + std::strerror(errno));
  const auto closeIn = [&] {
    for (int& fd : inPipe)
      if (fd >= 0) ::close(std::exchange(fd, -1));
  };
  int outPipe[2], errPipe[2];
  if (::pipe2(outPipe, O_CLOEXEC) != 0) {
    const int e = errno;
    closeIn();
    throw LaunchError("cannot start " + spec.label + ": pipe: " + std::strerror(e));
  }
  if (::pipe2(errPipe, O_CLOEXEC) != 0) {
    const int e = errno;
    ::close(outPipe[0]);
    ::close(outPipe[1]);
    closeIn();
    throw LaunchError("cannot start " + spec.label + ": pipe: " + std::strerror(e));
  }
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int e = errno;
    for (int fd : {outPipe[0], outPipe[1], errPipe[0], errPipe[1]}) ::close(fd);
    closeIn();
    throw LaunchError("cannot start " + spec.label + ": fork: " + std::strerror(e));
  }
  if (pid == 0) {
    // Own process group, so that stopping reaches the child's children too and
    // a Ctrl-C in the terminal reaches only the launcher.
    ::setpgid(0, 0);
    // If the launcher dies without stopping us, so do we.
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);
    for (int sig : {SIGINT, SIGTERM, SIGCHLD, SIGPIPE}) ::signal(sig, SIG_DFL);
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    const int input = inPipe[0] >= 0 ? inPipe[0] : ::open("/dev/null", O_RDONLY);
    if (input >= 0) ::dup2(input, 0);
    ::dup2(outPipe[1], 1);
    ::dup2(errPipe[1], 2);
    ::execvpe(argv[0], argv.data(), envp.data());
    const std::string message = execFailed + std::strerror(errno) + "\n";
    [[maybe_unused]] const ssize_t n = ::write(2, message.data(), message.size());
    ::_exit(127);
  }
  ::setpgid(pid, pid);  // also here: whichever runs first, the group exists before kill()
  ::close(outPipe[1]);
  ::close(errPipe[1]);
  if (inPipe[1] >= 0) {
    [[maybe_unused]] const ssize_t n = ::write(inPipe[1], stdinText.data(), stdinText.size());
    closeIn();  // then EOF: the process reads nothing else
  }
  setNonBlocking(outPipe[0]);
  setNonBlocking(errPipe[0]);
  children_.push_back(Child{spec, pid, true, outPipe[0], errPipe[0], {}, {}});
  return children_.size() - 1;
}

std::optional<std::string> Supervisor::WaitForLine(std::size_t index, const std::string& prefix,
                                                   milliseconds timeout) {
  AURA_ASSERT(index < children_.size(), "aura::Supervisor::WaitForLine(): no such process");
  watchIndex_ = index;
  watchPrefix_ = prefix;
  watchLine_.reset();
  const auto deadline = Clock::now() + timeout;
  while (!result_ && !watchLine_) {
    const auto left = std::chrono::ceil<milliseconds>(deadline - Clock::now());
    if (left <= milliseconds(0)) break;
    pump(std::min(left, milliseconds(100)));
  }
  watchIndex_.reset();
  if (result_) return std::nullopt;
  return watchLine_;
}

void Supervisor::Fail(const std::string& message, int status) {
  if (result_) return;
  result_ = status;
  if (!message.empty()) err_ << "aura-launch: " << message << "\n" << std::flush;
}

int Supervisor::Run() {
  if (children_.empty()) Fail("", 0);
  while (!result_) pump(milliseconds(200));
  awaitExits();
  stopAll();
  return *result_;
}

void Supervisor::awaitExits() {
  if (!failed_) return;
  const auto waited = [&] {
    return std::any_of(children_.begin(), children_.end(), [](const Child& c) { return c.running && c.spec.label != "ars"; });
  };
  const auto deadline = Clock::now() + failureWait_;
  while (waited() && !signalled_) {
    const auto left = std::chrono::ceil<milliseconds>(deadline - Clock::now());
    if (left <= milliseconds(0)) break;
    pump(std::min(left, milliseconds(50)));
  }
}

void Supervisor::pump(milliseconds wait) {
  std::vector<pollfd> fds{{gSignalPipe[0], POLLIN, 0}};
  for (const auto& c : children_) {
    if (c.outFd >= 0) fds.push_back({c.outFd, POLLIN, 0});
    if (c.errFd >= 0) fds.push_back({c.errFd, POLLIN, 0});
  }
  ::poll(fds.data(), fds.size(), int(wait.count()));

  char signals[64];
  ssize_t n;
  while ((n = ::read(gSignalPipe[0], signals, sizeof signals)) > 0) {
    for (ssize_t i = 0; i < n; ++i) {
      const int sig = signals[i];
      if (sig != SIGINT && sig != SIGTERM) continue;
      if (stopping_) {
        hurry_ = true;
      } else if (result_) {
        signalled_ = true;
      } else {
        Fail(std::string("received ") + (sig == SIGINT ? "SIGINT" : "SIGTERM") + ", stopping", 128 + sig);
      }
    }
  }
  for (auto& c : children_) readOutput(c);
  reap();
}

void Supervisor::readOutput(Child& c) {
  char buffer[8192];
  for (auto [fd, text, isStdout] :
       {std::tuple{&c.outFd, &c.outBuffer, true}, std::tuple{&c.errFd, &c.errBuffer, false}}) {
    while (*fd >= 0) {
      const ssize_t n = ::read(*fd, buffer, sizeof buffer);
      if (n > 0) {
        text->append(buffer, std::size_t(n));
        emitLines(c, *text, isStdout, false);
      } else if (n == 0 || (errno != EINTR && errno != EAGAIN)) {
        emitLines(c, *text, isStdout, true);  // the partial last line
        ::close(*fd);
        *fd = -1;
      } else if (errno == EAGAIN) {
        break;
      }
    }
  }
}

void Supervisor::emitLines(Child& c, std::string& text, bool isStdout, bool all) {
  std::ostream& os = isStdout ? out_ : err_;
  const std::size_t index = std::size_t(&c - children_.data());
  std::size_t start = 0;
  bool wrote = false;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) {
      if (!all && text.size() - start < kMaxLineBytes) break;
      end = std::min(text.size(), start + kMaxLineBytes);
    }
    const std::string line = text.substr(start, end - start);
    os << "[" << c.spec.label << "] " << line << "\n";
    wrote = true;
    if (isStdout && watchIndex_ == index && !watchLine_ && line.rfind(watchPrefix_, 0) == 0)
      watchLine_ = line.substr(watchPrefix_.size());
    start = end < text.size() && text[end] == '\n' ? end + 1 : end;
  }
  text.erase(0, start);
  if (wrote) os.flush();
}

void Supervisor::reap() {
  std::vector<std::pair<const Child*, int>> exited;
  auto collect = [&] {
    for (auto& c : children_) {
      if (!c.running) continue;
      int status = 0;
      if (::waitpid(c.pid, &status, WNOHANG) != c.pid) continue;
      c.running = false;
      readOutput(c);  // its last words come before the report
      exited.emplace_back(&c, status);
    }
  };
  collect();
  if (stopping_ || exited.empty()) return;
  // Name the root cause. A process killed by a signal comes first: the peers
  // that lost it exit 1 moments later, and may even be reaped first, since
  // a killed process closes its sockets before its parent hears of it. So
  // when only such consequences are seen, look again for a little while.
  // Then a failing service, then the master. A service that exits 0 has
  // finished its session: slaves and the display leave once the master said
  // goodbye, often just before the master itself exits.
  auto rank = [](const Child& c, int status) {
    if (!c.spec.master && WIFSIGNALED(status)) return 0;
    if (!c.spec.master && status != 0) return 1;
    return c.spec.master ? 2 : 3;
  };
  auto best = [&] {
    return *std::min_element(exited.begin(), exited.end(), [&](const auto& x, const auto& y) {
      return rank(*x.first, x.second) < rank(*y.first, y.second);
    });
  };
  for (int i = 0; i < 10 && rank(*best().first, best().second) > 0 && best().second != 0; ++i) {
    std::this_thread::sleep_for(milliseconds(30));
    collect();
  }
  const auto [child, status] = best();
  if (!child->spec.master && status != 0) {
    failed_ = !result_;
    Fail(child->spec.label + " " + describeStatus(status), 1);
  } else if (child->spec.master) {
    failed_ = !result_ && status != 0;
    Fail(status == 0 ? "" : "master " + describeStatus(status), statusCode(status));
  }
}

bool Supervisor::anyRunning() const {
  return std::any_of(children_.begin(), children_.end(), [](const Child& c) { return c.running; });
}

void Supervisor::stopAll() {
  if (stopped_) return;
  stopping_ = true;
  // Groups of exited children too: their own children may still run.
  for (const auto& c : children_) ::kill(-c.pid, SIGTERM);
  const auto deadline = Clock::now() + grace_;
  while (anyRunning() && !hurry_) {
    const auto left = std::chrono::ceil<milliseconds>(deadline - Clock::now());
    if (left <= milliseconds(0)) break;
    pump(std::min(left, milliseconds(50)));
  }
  for (const auto& c : children_)
    if (c.running && !hurry_)
      err_ << "aura-launch: " << c.spec.label << " did not stop within " << SecondsText(grace_)
           << " s after SIGTERM; sending SIGKILL\n";
  err_.flush();
  for (const auto& c : children_) ::kill(-c.pid, SIGKILL);
  const auto killDeadline = Clock::now() + kKillWait;
  while (anyRunning() && Clock::now() < killDeadline) pump(milliseconds(50));
  // Whatever is left in the pipes; a grandchild may hold them open, so no
  // waiting for end-of-file.
  for (auto& c : children_) {
    readOutput(c);
    emitLines(c, c.outBuffer, true, true);
    emitLines(c, c.errBuffer, false, true);
    for (int* fd : {&c.outFd, &c.errFd})
      if (*fd >= 0) {
        ::close(*fd);
        *fd = -1;
      }
  }
  stopped_ = true;
}

}  // namespace aura
