#include "launch/Launcher.h"

#include <fcntl.h>
#include <poll.h>
#include <sched.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>
#include <tuple>

#include "aura/Config.h"
#include "aura/Error.h"

extern char** environ;

namespace aura {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

// A line longer than this is forwarded in pieces rather than buffered forever.
constexpr std::size_t kMaxLineBytes = 64 * 1024;
// After SIGKILL a process normally dies at once; never wait longer than this.
constexpr milliseconds kKillWait{5000};

bool isLocalHost(const std::string& host) { return host == "localhost" || host == "127.0.0.1"; }

bool isWildcard(const std::string& host) {
  return host.empty() || host == "0.0.0.0" || host == "::" || host == "[::]";
}

std::string seconds(milliseconds ms) {
  std::ostringstream s;
  s << double(ms.count()) / 1000.0;
  return s.str();
}

bool validHostName(const std::string& host) {
  // The name goes to ssh as an argument: a leading '-' would be an option.
  if (host.empty() || host[0] == '-') return false;
  return std::all_of(host.begin(), host.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || (c != '\0' && std::strchr("._-:@[]", c));
  });
}

bool isExecutableFile(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0;
}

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

std::vector<HostSlots> ParseHosts(const std::string& text, const std::string& fileName) {
  std::vector<HostSlots> hosts;
  std::istringstream lines(text);
  std::string line;
  for (int lineNo = 1; std::getline(lines, line); ++lineNo) {
    const std::string where = fileName + ":" + std::to_string(lineNo) + ": ";
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream words(line);
    std::string word;
    if (!(words >> word)) continue;
    if (!validHostName(word)) throw LaunchError(where + "bad host name \"" + word + "\"");
    HostSlots h{word, 1};
    bool slotsGiven = false;
    while (words >> word) {
      if (word.rfind("slots=", 0) != 0)
        throw LaunchError(where + "unexpected \"" + word + "\" (expected slots=K)");
      if (slotsGiven) throw LaunchError(where + "slots given twice");
      const std::string value = word.substr(6);
      const bool digits = !value.empty() && value.size() <= 6 &&
                          std::all_of(value.begin(), value.end(), [](char c) { return c >= '0' && c <= '9'; });
      if (!digits || std::stoul(value) == 0)
        throw LaunchError(where + "bad slots value \"" + value + "\" (expected a positive integer)");
      h.slots = unsigned(std::stoul(value));
      slotsGiven = true;
    }
    hosts.push_back(h);
  }
  if (hosts.empty()) throw LaunchError(fileName + ": no hosts");
  return hosts;
}

std::vector<HostSlots> ParseHostFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw LaunchError("cannot read host file " + path);
  std::ostringstream text;
  text << in.rdbuf();
  return ParseHosts(text.str(), path);
}

std::optional<ArsEndpoint> ParseArsAddress(const std::string& hostPort) {
  std::string s = hostPort;
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
  const auto colon = s.rfind(':');
  if (colon == std::string::npos) return std::nullopt;
  const std::string port = s.substr(colon + 1);
  if (port.empty() || port.size() > 5 ||
      !std::all_of(port.begin(), port.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return std::nullopt;
  const unsigned long p = std::stoul(port);
  if (p < 1 || p > 65535) return std::nullopt;
  const std::string host = s.substr(0, colon);
  return ArsEndpoint{isWildcard(host) ? "127.0.0.1" : host, std::to_string(p)};
}

std::vector<ProcessSpec> BuildPlan(const LaunchOptions& o, const ArsEndpoint& ars, const ArsEndpoint& display) {
  if (o.slaves < 1) throw LaunchError("-n must be at least 1 (got " + std::to_string(o.slaves) + ")");
  if (o.master.empty()) throw LaunchError("no master command after --");
  if (!o.outDir.empty() && !o.display) throw LaunchError("--out needs --display (the display server writes the frames)");
  const auto n = unsigned(o.slaves);
  const std::string localArs = "Server.ars=" + ars.host + ":" + ars.port;
  const std::string remoteArs = "Server.ars=" + o.arsHost + ":" + ars.port;
  const std::pair<std::string, std::string> token{"AURA_TOKEN", o.token};
  std::vector<ProcessSpec> plan;
  auto withOverrides = [&o](std::vector<std::string> argv) {
    std::vector<std::string> sets;
    for (const std::string& set : o.overrides) sets.insert(sets.end(), {"--set", set});
    argv.insert(argv.begin() + 3, sets.begin(), sets.end());  // in the given order: a later one wins
    return argv;
  };

  ProcessSpec arsSpec{"ars",
                      withOverrides({"aura-ars", "--config", o.config, "--expect", std::to_string(n), "--port",
                                     std::to_string(o.arsPort)}),
                      {token},
                      ""};
  // Remote slaves must reach the ARS, so it listens on every interface.
  if (!o.hosts.empty()) arsSpec.argv.insert(arsSpec.argv.end(), {"--set", "Server.bind=0.0.0.0"});
  plan.push_back(arsSpec);

  // The display comes second: slaves and master need its address.
  const std::string localDisplay = "Server.display=" + display.host + ":" + display.port;
  const std::string remoteDisplay = "Server.display=" + o.arsHost + ":" + display.port;
  if (o.display) {
    ProcessSpec d{"display",
                  withOverrides({"aura-display", "--config", o.config, "--port", "0", "--expect", std::to_string(n)}),
                  {token},
                  ""};
    if (!o.hosts.empty()) d.argv.insert(d.argv.end(), {"--set", "Server.bind=0.0.0.0"});
    if (!o.outDir.empty()) d.argv.insert(d.argv.end(), {"--out", o.outDir});
    plan.push_back(d);
  }

  // Slave i goes to slot i of the host file's slots (cycled), in file order.
  std::vector<std::string> slotHosts;
  for (const auto& h : o.hosts) slotHosts.insert(slotHosts.end(), h.slots, h.host);
  std::vector<std::string> slaveHost(n);
  std::map<std::string, unsigned> perHost;
  for (unsigned i = 0; i < n; ++i) {
    const std::string host = slotHosts.empty() ? "" : slotHosts[i % slotHosts.size()];
    if (!isLocalHost(host)) slaveHost[i] = host;
    ++perHost[slaveHost[i]];
  }
  // Remote configs are read on the remote host, whose shell starts in $HOME.
  const std::string remoteConfig =
      o.hosts.empty() ? o.config : fs::absolute(o.config).lexically_normal().string();
  const std::string remoteSlave =
      o.remoteBinDir.empty() ? "aura-slave" : (fs::path(o.remoteBinDir) / "aura-slave").string();
  for (unsigned i = 0; i < n; ++i) {
    const bool remote = !slaveHost[i].empty();
    ProcessSpec s{"slave " + std::to_string(i),
                  withOverrides({remote ? remoteSlave : "aura-slave", "--config", remote ? remoteConfig : o.config,
                                 "--set", remote ? remoteArs : localArs, "--rank-hint", std::to_string(i)}),
                  {token},
                  slaveHost[i]};
    if (o.display) s.argv.insert(s.argv.end(), {"--set", remote ? remoteDisplay : localDisplay});
    if (!o.dumpDir.empty()) {
      s.argv.push_back("--dump");
      s.argv.push_back(remote ? o.dumpDir : fs::absolute(o.dumpDir).lexically_normal().string());
    }
    // llvmpipe uses every core for one context: share them among the slaves of a host.
    if (!o.lpNumThreads.empty()) {
      if (remote) s.env.emplace_back("LP_NUM_THREADS", o.lpNumThreads);
    } else {
      s.env.emplace_back("LP_NUM_THREADS", std::to_string(std::max(1u, o.cores / perHost[slaveHost[i]])));
    }
    plan.push_back(s);
  }

  ProcessSpec master{"master",
                     withOverrides({o.master[0], "--config", o.config, "--set", "Server.mode=remote", "--set", localArs}),
                     {token}, "", true};
  if (o.display) master.argv.insert(master.argv.end(), {"--set", localDisplay});
  master.argv.insert(master.argv.end(), o.master.begin() + 1, o.master.end());
  plan.push_back(master);
  return plan;
}

void ResolvePrograms(std::vector<ProcessSpec>& plan, const std::string& binDir) {
  std::vector<fs::path> dirs;
  if (!binDir.empty()) dirs.emplace_back(binDir);
  if (const char* path = std::getenv("PATH")) {
    std::istringstream parts(path);
    std::string dir;
    while (std::getline(parts, dir, ':')) dirs.emplace_back(dir.empty() ? "." : dir);
  }
  const std::string where = binDir.empty() ? "PATH" : binDir + " and PATH";
  for (auto& spec : plan) {
    if (!spec.host.empty()) continue;
    std::string& program = spec.argv[0];
    if (program.find('/') != std::string::npos) {
      if (!isExecutableFile(program)) throw LaunchError("cannot find " + program);
      continue;
    }
    const auto found = std::find_if(dirs.begin(), dirs.end(),
                                    [&](const fs::path& d) { return isExecutableFile(d / program); });
    if (found == dirs.end()) throw LaunchError("cannot find " + program + " (looked in " + where + ")");
    program = (*found / program).string();
  }
}

std::string ShellQuote(const std::string& word) {
  if (word.empty()) return "''";
  const bool plain = std::all_of(word.begin(), word.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || (c != '\0' && std::strchr("_@%+=:,./-", c));
  });
  if (plain) return word;
  if (word.find('\'') == std::string::npos) return "'" + word + "'";
  // Double quotes read better than '\'' escapes when nothing in them expands.
  if (word.find_first_of("$`\\\"!") == std::string::npos) return "\"" + word + "\"";
  std::string quoted = "'";
  for (char c : word) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

std::vector<std::string> ExecArgv(const ProcessSpec& spec) {
  if (spec.host.empty()) return spec.argv;
  // ssh joins its arguments with spaces for the remote shell, so each remote
  // word is quoted for that shell; ssh does not pass the environment on.
  std::vector<std::string> argv{"ssh", "-o", "BatchMode=yes", spec.host};
  if (!spec.env.empty()) argv.emplace_back("env");
  for (const auto& [key, value] : spec.env) argv.push_back(key + "=" + ShellQuote(value));
  for (const auto& word : spec.argv) argv.push_back(ShellQuote(word));
  return argv;
}

std::string CommandLine(const ProcessSpec& spec) {
  std::string line;
  auto add = [&](const std::string& word) { line += (line.empty() ? "" : " ") + word; };
  if (spec.host.empty())
    for (const auto& [key, value] : spec.env) add(key + "=" + ShellQuote(value));
  for (const auto& word : ExecArgv(spec)) add(ShellQuote(word));
  return line;
}

namespace {

// Where the ARS will listen as far as can be known before it starts.
ArsEndpoint expectedEndpoint(const LaunchOptions& o, const Config& config) {
  const std::string bind = o.hosts.empty() ? config.server.bind : "0.0.0.0";
  return {isWildcard(bind) ? "127.0.0.1" : bind, o.arsPort ? std::to_string(o.arsPort) : "<ars-port>"};
}

}  // namespace

std::string DryRun(const LaunchOptions& options, const std::string& binDir) {
  const Config config = LoadConfig(options.config);
  auto plan = BuildPlan(options, expectedEndpoint(options, config));
  ResolvePrograms(plan, binDir);
  std::string text;
  for (const auto& spec : plan) text += CommandLine(spec) + "\n";
  return text;
}

int Launch(const LaunchOptions& options, const std::string& binDir, std::ostream& out, std::ostream& err) {
  std::vector<ProcessSpec> plan;
  try {
    // Checked here once rather than reported by every process.
    const Config config = LoadConfig(options.config);
    plan = BuildPlan(options, expectedEndpoint(options, config));
    ResolvePrograms(plan, binDir);
  } catch (const std::exception& e) {
    err << "aura-launch: " << e.what() << "\n";
    return 1;
  }

  Supervisor supervisor(out, err, options.grace);
  try {
    supervisor.Start(plan[0]);
    const auto line = supervisor.WaitForLine(0, kArsListeningPrefix, options.arsTimeout);
    if (!line) {
      if (!supervisor.Ended())
        supervisor.Fail("ars did not report its port within " + seconds(options.arsTimeout) + " s", 1);
      return supervisor.Run();
    }
    const auto endpoint = ParseArsAddress(*line);
    if (!endpoint) {
      supervisor.Fail("ars reported a bad address \"" + *line + "\" (expected HOST:PORT)", 1);
      return supervisor.Run();
    }
    std::size_t next = 1;
    ArsEndpoint display;
    if (options.display) {
      plan = BuildPlan(options, *endpoint);
      ResolvePrograms(plan, binDir);
      supervisor.Start(plan[1]);
      const auto shown = supervisor.WaitForLine(1, kDisplayListeningPrefix, options.arsTimeout);
      const auto parsed = shown ? ParseArsAddress(*shown) : std::nullopt;
      if (!parsed) {
        if (!supervisor.Ended())
          supervisor.Fail(shown ? "display reported a bad address \"" + *shown + "\" (expected HOST:PORT)"
                                : "display did not report its port within " + seconds(options.arsTimeout) + " s",
                          1);
        return supervisor.Run();
      }
      display = *parsed;
      next = 2;
    }
    plan = BuildPlan(options, *endpoint, display);
    ResolvePrograms(plan, binDir);
    for (std::size_t i = next; i < plan.size() && !supervisor.Ended(); ++i) supervisor.Start(plan[i]);
  } catch (const LaunchError& e) {
    supervisor.Fail(e.what(), 1);
  }
  return supervisor.Run();
}

std::string NewSessionToken() {
  std::ifstream random("/dev/urandom", std::ios::binary);
  unsigned char bytes[16];
  if (!random.read(reinterpret_cast<char*>(bytes), sizeof bytes))
    throw LaunchError("cannot read /dev/urandom for the session token");
  static constexpr char kHex[] = "0123456789abcdef";
  std::string token;
  for (unsigned char b : bytes) {
    token += kHex[b >> 4];
    token += kHex[b & 15];
  }
  return token;
}

unsigned AvailableCores() {
  cpu_set_t set;
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  return unsigned(std::max(1L, sysconf(_SC_NPROCESSORS_ONLN)));
}

std::string ExecutableDirectory() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : exe.parent_path().string();
}

// ---------------------------------------------------------------------------
// Supervisor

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

  int outPipe[2], errPipe[2];
  if (::pipe2(outPipe, O_CLOEXEC) != 0)
    throw LaunchError("cannot start " + spec.label + ": pipe: " + std::strerror(errno));
  if (::pipe2(errPipe, O_CLOEXEC) != 0) {
    const int e = errno;
    ::close(outPipe[0]);
    ::close(outPipe[1]);
    throw LaunchError("cannot start " + spec.label + ": pipe: " + std::strerror(e));
  }
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int e = errno;
    for (int fd : {outPipe[0], outPipe[1], errPipe[0], errPipe[1]}) ::close(fd);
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
    const int devNull = ::open("/dev/null", O_RDONLY);
    if (devNull >= 0) ::dup2(devNull, 0);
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
  stopAll();
  return *result_;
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
    Fail(child->spec.label + " " + describeStatus(status), 1);
  } else if (child->spec.master) {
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
      err_ << "aura-launch: " << c.spec.label << " did not stop within " << seconds(grace_)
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
